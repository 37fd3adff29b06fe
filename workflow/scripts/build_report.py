"""Rule build_report: the study's quantitative statements against this pipeline's results.

``results/report.md`` (and ``results/report.html``, converted with Python-Markdown) holds one
table row per statement of Zhong et al. (2013), "study value | this pipeline | ratio |
explanation", with every pipeline value computed from the analysis datasets, the FE datasets and
the runs behind figure 9; the figures, embedded by relative path; and every entry of the
parameter sets with its value, units, status and source. Explanations are templates filled
with computed comparisons; they state what the numbers show and nothing more.
"""

import datetime
import logging
from dataclasses import dataclass
from pathlib import Path

import markdown
import numpy as np
import xarray as xr
import yaml

from analysis.frequencies import BENDING_LABEL, bogie_related_modes
from analysis.frequencies import TARGET as TRACK_MODE_TARGET
from analysis.runs import MODELS, channel, load_run, passing_window
from parameters import load_parameter_set
from pipeline.io import write_text
from pipeline.provenance import config_hash, git_commit
from pipeline.rule import rule_errors_logged

STUDY = {
    "first_bending_frequency": 117.0,  # Hz, FE (ANSYS) first bending mode of the wheelset
    "difference_ratio": 6.0,  # DIFF amplitude at 500 km/h over 200-400 km/h, "about 6 times"
    "wavelength": 1.18,  # m, harmonic irregularity
    "passing_frequency": {200: 46.0, 300: 69.0, 400: 92.0, 500: 117.0},  # Hz, PSD peaks v / lambda
    "system_frequency": 31.0,  # Hz, PSD peak of the wheel/rail system
    "contact_fluctuation_ratio": 5.0,  # EW contact-position fluctuation, 500 km/h over 200-400 km/h
    "track_bogie_resonance": 380.0,  # Hz, track with bogie, white noise, RW and EW
}
"""Quantitative statements of zhong2013 (abstract, sections 3-4), values as the study gives them."""

PASSING_LABEL = "v/lambda (irregularity passing)"
SLEEPER_LABELS = ("v/d (sleeper passing)", "2v/d (sleeper passing, 2nd harmonic)")
BENDING_PEAK = "wheelset first bending"
AGREEMENT = 0.2
"""Relative deviation from the study's value within which a row says "agrees" (20 %)."""
REPORT_INPUTS = (
    "harmonic",
    "wear",
    "white_noise",
    "decomposition",
    "variants",
    "wheelset_modes",
    "track_modes",
    "sensitivity",
    "nonlinear_stability",
)
"""Datasets the report reads (decomposition, variants and sensitivity where the workflow has them)."""


@dataclass
class Row:
    """One statement of the study: its value, this pipeline's, their ratio and a line of explanation."""

    statement: str
    study: str
    pipeline: str
    ratio: float
    explanation: str


def comparison(value, study):
    """ "agrees within 20 %" or "N times the study's value", for a positive pair of numbers."""
    if not (np.isfinite(value) and value > 0):
        return "no value to compare"
    ratio = value / study
    if abs(ratio - 1) <= AGREEMENT:
        return f"agrees with the study within {100 * AGREEMENT:.0f} % ({100 * (ratio - 1):+.1f} %)"
    return f"{ratio:.2f} times the study's value"


def speed_kmh(ds):
    return 3.6 * float(ds["speed"])


def bending_frequency(wheelset_modes):
    """FE first vertical bending frequency [Hz] of ``wheelset_modes.nc``."""
    labels = wheelset_modes["label"].values.astype(str).tolist()
    if BENDING_LABEL not in labels:
        raise ValueError(f"wheelset modes: no mode labelled {BENDING_LABEL!r} (labels {labels})")
    return float(wheelset_modes["frequency"].values[labels.index(BENDING_LABEL)])


def bending_row(f_b, status):
    statuses = ", ".join(f"{n} {s}" for s, n in sorted(status.items()))
    return Row(
        "first bending frequency of the wheelset [Hz]",
        f"{STUDY['first_bending_frequency']:.0f}",
        f"{f_b:.1f}",
        f_b / STUDY["first_bending_frequency"],
        f"FE modes of the wheelset parameter set ({statuses} entries); "
        f"{comparison(f_b, STUDY['first_bending_frequency'])}",
    )


def check_cases(ds, cases, setting):
    missing = [c for c in cases if c not in ds["case"].values]
    if missing:
        raise ValueError(
            f"config {setting}: case(s) {missing} are not in the analysis dataset (cases {ds['case'].values.tolist()})"
        )


def difference_rows(harmonic, reference_cases, resonance_cases, f_b):
    """DIFF amplitude at each resonance case over its mean at the reference cases."""
    check_cases(harmonic, [*reference_cases, *resonance_cases], "report")
    A = harmonic["difference_amplitude"]
    A_ref = float(A.sel(case=list(reference_cases)).mean())
    rows = []
    for case in resonance_cases:
        c = harmonic.sel(case=case)
        ratio = float(A.sel(case=case)) / A_ref
        f_p = float(c["speed"] / c["excitation_wavelength"])
        rows.append(
            Row(
                f"DIFF amplitude, {case} over {', '.join(reference_cases)}",
                f"{STUDY['difference_ratio']:.0f}",
                f"{ratio:.2f} ({float(A.sel(case=case)):.0f} N / {A_ref:.0f} N)",
                ratio / STUDY["difference_ratio"],
                f"{speed_kmh(c):.0f} km/h, lambda = {float(c['excitation_wavelength']):.3f} m: "
                f"v/lambda = {f_p:.1f} Hz, "
                f"{f_p - f_b:+.1f} Hz from the FE bending frequency; {comparison(ratio, STUDY['difference_ratio'])}",
            )
        )
    return rows


OFF_RESONANCE = 0.15
"""A reference case is off resonance when no excitation line (v/lambda, v/d, 2v/d) lies within
this fraction of the bending frequency."""


def nearest_line(speed, wavelength, sleeper_spacing, f_b):
    """The excitation line (v/lambda, v/d, 2v/d) [Hz] nearest the bending frequency, its name and
    relative distance."""
    lines = {"v/lambda": speed / wavelength, "v/d": speed / sleeper_spacing, "2v/d": 2 * speed / sleeper_spacing}
    name = min(lines, key=lambda k: abs(lines[k] - f_b))
    return name, lines[name], (lines[name] - f_b) / f_b


def decomposition_rows(decomposition, reference_cases, resonance_cases, f_b=None, sleeper_spacing=None):
    """DIFF split per case (DIFF_static, DIFF_dyn, floor), DIFF_dyn at resonance over the
    references, and the largest floor over the resonant DIFF_dyn (analyse_decomposition). With
    ``f_b`` [Hz] and ``sleeper_spacing`` [m], the ratio rows say how far each reference's nearest
    excitation line lies from the bending frequency (:data:`OFF_RESONANCE`)."""
    check_cases(decomposition, [*reference_cases, *resonance_cases], "report (analysis.decomposition.cases)")
    A = decomposition["amplitude"]
    rows = []
    for case in decomposition["case"].values.tolist():
        a = A.sel(case=case)
        rows.append(
            Row(
                f"DIFF decomposition, {case} (amplitudes)",
                "–",
                f"static {float(a.sel(component='static')):.1f} N, dynamic {float(a.sel(component='dynamic')):.1f} N, "
                f"floor {float(a.sel(component='floor')):.3g} N",
                float("nan"),
                f"{3.6 * float(decomposition['speed'].sel(case=case)):.0f} km/h; DIFF = EW - RW "
                f"{float(a.sel(component='total')):.1f} N; static: EW-qs - RW (operating point of the static "
                "bending), dynamic: EW - EW-qs (bending dynamics), floor: the same pair with the modal "
                f"frequencies x {float(decomposition['floor_frequency_factor'].sel(case=case)):g}",
            )
        )
    dynamic = A.sel(component="dynamic")
    reference = float(dynamic.sel(case=list(reference_cases)).mean())
    references = ""
    if f_b is not None and sleeper_spacing is not None:
        checks = []
        for case in reference_cases:
            c = decomposition.sel(case=case)
            name, f, distance = nearest_line(float(c["speed"]), float(c["excitation_wavelength"]), sleeper_spacing, f_b)
            flag = "" if abs(distance) > OFF_RESONANCE else f", within {100 * OFF_RESONANCE:.0f} %: NOT off resonance"
            checks.append(f"{case} nearest line {name} = {f:.1f} Hz ({100 * distance:+.0f} %{flag})")
        references = "; references: " + ", ".join(checks)
    for case in resonance_cases:
        ratio = float(dynamic.sel(case=case)) / reference
        rows.append(
            Row(
                f"DIFF_dyn amplitude, {case} over {', '.join(reference_cases)}",
                f"{STUDY['difference_ratio']:.0f}",
                f"{ratio:.2f} ({float(dynamic.sel(case=case)):.0f} N / {reference:.0f} N)",
                ratio / STUDY["difference_ratio"],
                f"the bending dynamics alone; {comparison(ratio, STUDY['difference_ratio'])}{references}",
            )
        )
    floor = A.sel(component="floor")
    worst = str(floor.idxmax("case").values)
    resonant = float(dynamic.sel(case=list(resonance_cases)).max())
    share = float(floor.max()) / resonant
    rows.append(
        Row(
            "numerical floor of DIFF_dyn, largest case over the resonant DIFF_dyn",
            "–",
            f"{100 * share:.3g} % ({float(floor.max()):.3g} N, {worst}; {resonant:.0f} N)",
            float("nan"),
            f"required <= 1 %: {'met' if share <= 0.01 else 'NOT met'}",
        )
    )
    return rows


def variants_section(variants):
    """Markdown lines of the model-variant table (rule analyse_variants): each variant against the
    case as configured."""
    lines = [
        f"## Model variants at {variants.attrs.get('case', '')}",
        "",
        "Each row switches one modelling choice of the case as configured (base); EW and EW-qs runs of "
        f"each, channel {variants.attrs.get('channel', '')}. DIFF_dyn = EW - EW-qs of the vertical force.",
        "",
        "| variant | settings | DIFF_dyn amplitude [N] | change | EW contact-position range [mm] | change | "
        "first bending amplitude [kg1/2 mm] | change |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name in variants["variant"].values.tolist():
        v = variants.sel(variant=name)
        lines.append(
            f"| {name} | {v['settings'].item()} | {float(v['dynamic_difference_amplitude']):.1f} | "
            f"{100 * float(v['dynamic_difference_amplitude_change']):+.1f} % | "
            f"{1e3 * float(v['contact_position_range']):.3f} | "
            f"{100 * float(v['contact_position_range_change']):+.1f} % | "
            f"{1e3 * float(v['bending_amplitude']):.3f} | {100 * float(v['bending_amplitude_change']):+.1f} % |"
        )
    return [*lines, ""]


def sensitivity_section(harmonic, sensitivity, f_b, settings, descriptions):
    """Markdown lines of the wheelset sensitivity: DIFF amplitude per harmonic case with the
    study's wheelset and with the sensitivity's (same RW runs), and the ratio rows of each set.

    ``sensitivity`` is the sensitivity's harmonic analysis (rule analyse_sensitivity),
    ``settings`` config ``sensitivity`` and ``report``, ``descriptions`` the two sets' descriptions.
    """
    cases = list(settings["sensitivity"]["cases"])
    check_cases(sensitivity, cases, "sensitivity.cases")
    f_s = float(sensitivity["bending_frequency"])
    lines = [
        "## Sensitivity to the wheelset",
        "",
        f"The harmonic cases with the EW runs of a second wheelset set, {descriptions['sensitivity']} "
        f"(FE first bending {f_s:.1f} Hz), against the same RW runs as the rows above "
        f"(wheelset set {descriptions['study']}, {f_b:.1f} Hz). DIFF = EW - RW, channel "
        f"{sensitivity.attrs.get('channel', '')}.",
        "",
        f"| case | speed [km/h] | v/lambda [Hz] | DIFF amplitude, {f_b:.1f} Hz wheelset [N] | "
        f"DIFF amplitude, {f_s:.1f} Hz wheelset [N] |",
        "|---|---|---|---|---|",
    ]
    for case in cases:
        c = sensitivity.sel(case=case)
        study = f"{float(harmonic['difference_amplitude'].sel(case=case)):.0f}" if case in harmonic["case"] else "–"
        lines.append(
            f"| {case} | {speed_kmh(c):.0f} | {float(c['speed'] / c['excitation_wavelength']):.1f} | {study} | "
            f"{float(c['difference_amplitude']):.0f} |"
        )
    sets = (
        (harmonic, settings["report"], f_b),
        (sensitivity, settings["sensitivity"], f_s),
    )
    rows = [
        Row(f"{f:.1f} Hz wheelset: {r.statement}", r.study, r.pipeline, r.ratio, r.explanation)
        for ds, choice, f in sets
        for r in difference_rows(ds, choice["reference_cases"], choice["resonance_cases"], f)
    ]
    return [*lines, "", *statement_table(rows), ""]


def peaks(table, label=None, prefix=None):
    """``[(frequency, value), ...]`` of the peaks of one table whose label matches."""
    found = []
    for f, v, name in zip(table["peak_frequency"].values, table["peak_value"].values, table["peak_label"].values):
        name = str(name)
        if name and (name == label or (prefix is not None and name.startswith(prefix))):
            found.append((float(f), float(v)))
    return found


def passing_rows(harmonic):
    """PSD peak at v / lambda of the rigid run, one row per study speed at the study's wavelength."""
    rows = []
    for kmh, f_study in STUDY["passing_frequency"].items():
        match = [
            c
            for c in harmonic["case"].values
            if round(speed_kmh(harmonic.sel(case=c))) == kmh
            and np.isclose(float(harmonic["excitation_wavelength"].sel(case=c)), STUDY["wavelength"])
        ]
        statement = f"PSD peak at v/lambda, {kmh} km/h [Hz]"
        if not match:
            rows.append(
                Row(
                    statement,
                    f"{f_study:.0f}",
                    "no case",
                    np.nan,
                    f"no harmonic analysis case at {kmh} km/h with lambda = {STUDY['wavelength']} m",
                )
            )
            continue
        c = harmonic.sel(case=match[0])
        f_p = float(c["speed"] / c["excitation_wavelength"])
        found = peaks(c.sel(spectrum="rigid"), PASSING_LABEL)
        if not found:
            rows.append(
                Row(
                    statement,
                    f"{f_study:.0f}",
                    "no peak",
                    np.nan,
                    f"{match[0]}: no RW PSD peak labelled v/lambda ({f_p:.1f} Hz)",
                )
            )
            continue
        f = found[0][0]
        df = float(harmonic["vertical_force_psd"].attrs["frequency_resolution"])
        rows.append(
            Row(
                statement,
                f"{f_study:.0f}",
                f"{f:.1f}",
                f / f_study,
                f"{match[0]}, RW PSD ({df:g} Hz bins); v/lambda = {f_p:.1f} Hz, the study's value is "
                f"{100 * (f_study / f_p - 1):+.1f} % from it",
            )
        )
    return rows


def system_frequency_row(harmonic):
    """The RW/EW PSD peak nearest the study's wheel/rail system frequency, over all harmonic cases."""
    f_s = STUDY["system_frequency"]
    best = None
    for case in harmonic["case"].values:
        for model in MODELS:
            table = harmonic.sel(case=case, spectrum=model)
            for f, label in zip(table["peak_frequency"].values, table["peak_label"].values):
                if label and (best is None or abs(f - f_s) < abs(best[0] - f_s)):
                    best = (float(f), str(label), str(case), model)
    f0, fm = float(harmonic["wheel_track_resonance"]), float(harmonic["wheel_track_mode"])
    models = f"wheel/track resonance (receptance coupling) {f0:.1f} Hz, lowest wheel-dominated track mode {fm:.1f} Hz"
    if best is None:
        return Row("PSD peak of the wheel/rail system [Hz]", f"{f_s:.0f}", "no peak", np.nan, f"no PSD peaks; {models}")
    f, label, case, model = best
    return Row(
        "PSD peak of the wheel/rail system [Hz]",
        f"{f_s:.0f}",
        f"{f:.1f}",
        f / f_s,
        f"nearest RW/EW PSD peak: {case} {model}, labelled '{label}'; {models}",
    )


def bending_peak_row(harmonic, f_b):
    """Peaks labelled with the bending frequency in the harmonic PSDs."""
    where = {
        s: [str(c) for c in harmonic["case"].values if peaks(harmonic.sel(case=c, spectrum=s), BENDING_PEAK)]
        for s in ("rigid", "elastic", "difference")
    }
    found = [
        f for c in harmonic["case"].values for f, _ in peaks(harmonic.sel(case=c, spectrum="difference"), BENDING_PEAK)
    ]
    n = harmonic.sizes["case"]
    counts = ", ".join(f"{s} {len(cases)}/{n}" for s, cases in where.items())
    f = float(np.mean(found)) if found else np.nan
    return Row(
        "PSD peak at the bending frequency, harmonic [Hz]",
        f"{STUDY['first_bending_frequency']:.0f}",
        f"{f:.1f}" if found else "no peak",
        f / STUDY["first_bending_frequency"],
        f"peaks labelled bending (FE {f_b:.1f} Hz) in the cases' PSDs: {counts}; value: mean DIFF peak",
    )


def contact_statistics(runs, cases, wheelset, passing_periods):
    """Mean and range [m] of the contact position on the wheel, ``(case, model, side)``, last periods."""
    mean, spread = {}, {}
    for case in cases:
        loaded = {model: load_run(runs[case][model], case, model) for model in MODELS}
        rigid = loaded["rigid"]
        mask = passing_window(
            rigid["time"].values,
            float(rigid.attrs["speed"]),
            float(rigid.attrs["excitation_wavelength"]),
            passing_periods,
        )
        t = rigid["time"].values[mask]
        for model, run in loaded.items():
            for side in run["side"].values:
                y = channel(run, "wheel_contact_y", {"wheelset": wheelset, "side": side}, case).interp(time=t)
                mean[case, model, str(side)] = float(y.mean())
                spread[case, model, str(side)] = float(y.max() - y.min())
    return mean, spread


def contact_rows(mean, spread, reference_cases, resonance_cases):
    """Field-side shift of the EW contact points and the growth of their fluctuation at resonance."""
    rows = []
    sides = sorted({side for _, _, side in mean})
    for case in resonance_cases:
        shift = {s: mean[case, "elastic", s] - mean[case, "rigid", s] for s in sides}
        field = [s for s in sides if shift[s] > 0]
        ew_mean = ", ".join(f"{1e3 * mean[case, 'elastic', s]:.3f}" for s in sides)
        rows.append(
            Row(
                f"EW contact points towards the field side, {case} (EW - RW mean) [mm]",
                "field side (no value)",
                ", ".join(f"{s} {1e3 * shift[s]:+.3f}" for s in sides),
                np.nan,
                f"positive = field side: field-side shift on {len(field)} of {len(sides)} wheels "
                f"(EW mean {ew_mean} mm)",
            )
        )
        ratio = {
            s: spread[case, "elastic", s] / np.mean([spread[c, "elastic", s] for c in reference_cases]) for s in sides
        }
        value = float(np.mean(list(ratio.values())))
        rigid = np.mean(
            [spread[case, "rigid", s] / np.mean([spread[c, "rigid", s] for c in reference_cases]) for s in sides]
        )
        rows.append(
            Row(
                f"EW contact-position range, {case} over {', '.join(reference_cases)}",
                f"{STUDY['contact_fluctuation_ratio']:.0f}",
                f"{value:.2f} ({', '.join(f'{s} {ratio[s]:.2f}' for s in sides)})",
                value / STUDY["contact_fluctuation_ratio"],
                f"peak-to-peak over the last passing periods, mean of the wheels (RW: {rigid:.2f}); "
                f"{comparison(value, STUDY['contact_fluctuation_ratio'])}",
            )
        )
    return rows


def white_noise_rows(white_noise, f_b, track_modes):
    """Bending peak (EW only), sleeper passing (dominant for RW) and the track-with-bogie modes."""
    cases, forces = white_noise["case"].values, white_noise["force"].values
    n = cases.size * forces.size

    def tables(model):
        return [white_noise.sel(case=c, force=f, model=model) for c in cases for f in forces]

    bending = {m: [p for t in tables(m) for p in peaks(t, BENDING_PEAK)] for m in MODELS}
    count = {m: sum(bool(peaks(t, BENDING_PEAK)) for t in tables(m)) for m in MODELS}
    f_bend = float(np.mean([f for f, _ in bending["elastic"]])) if bending["elastic"] else np.nan
    known = white_noise["known_frequency"]
    coincident = [
        str(c)
        for c in cases
        if any(
            abs(float(known.sel(case=c, known=label)) - f_b) <= float(white_noise["peak_tolerance"].sel(case=c).max())
            for label in SLEEPER_LABELS
        )
    ]
    overlap = (
        f"; v/d or 2v/d within the peak tolerance of the bending frequency in {', '.join(coincident)}"
        if coincident
        else ""
    )
    rows = [
        Row(
            "white noise: peak at the bending frequency, EW only [Hz]",
            f"{STUDY['first_bending_frequency']:.0f} (EW only)",
            f"{f_bend:.1f}" if bending["elastic"] else "no EW peak",
            f_bend / STUDY["first_bending_frequency"],
            f"spectra with a peak labelled bending (FE {f_b:.1f} Hz): EW {count['elastic']}/{n}, "
            f"RW {count['rigid']}/{n} (cases x lateral, vertical force){overlap}",
        )
    ]

    def dominant(table):
        top = np.nanargmax(np.where(table["peak_label"].values != "", table["peak_value"].values, np.nan))
        return str(table["peak_label"].values[top]) in SLEEPER_LABELS

    has_peaks = {m: [t for t in tables(m) if np.any(t["peak_label"].values != "")] for m in MODELS}
    dominated = {m: sum(dominant(t) for t in has_peaks[m]) for m in MODELS}
    present = {m: sum(any(peaks(t, label) for label in SLEEPER_LABELS) for t in tables(m)) for m in MODELS}
    rows.append(
        Row(
            "white noise: sleeper passing v/d, 2v/d highest peak, RW",
            "dominant for RW",
            f"RW {dominated['rigid']}/{n}, EW {dominated['elastic']}/{n}",
            np.nan,
            f"spectra whose highest peak is v/d or 2v/d; a v/d or 2v/d peak at all: "
            f"RW {present['rigid']}/{n}, EW {present['elastic']}/{n}",
        )
    )

    modes = bogie_related_modes(track_modes)
    f_modes = track_modes["frequency"].values[modes]
    track = {m: [f for t in tables(m) for f, _ in peaks(t, prefix="track mode")] for m in MODELS}
    found = {m: sum(bool(peaks(t, prefix="track mode")) for t in tables(m)) for m in MODELS}
    all_peaks = track["rigid"] + track["elastic"]
    f_track = float(np.mean(all_peaks)) if all_peaks else float(np.mean(f_modes))
    rows.append(
        Row(
            f"track-with-bogie resonance near {TRACK_MODE_TARGET:.0f} Hz, RW and EW [Hz]",
            f"{STUDY['track_bogie_resonance']:.0f}",
            f"{f_track:.1f}" + ("" if all_peaks else " (modes; no spectral peak)"),
            f_track / STUDY["track_bogie_resonance"],
            f"bogie-related track modes {', '.join(f'{f:.1f}' for f in f_modes)} Hz; spectra with a peak "
            f"labelled with them: RW {found['rigid']}/{n}, EW {found['elastic']}/{n}",
        )
    )
    return rows


def statement_table(rows):
    lines = ["| statement | study | this pipeline | ratio | explanation |", "|---|---|---|---|---|"]
    for r in rows:
        ratio = f"{r.ratio:.2f}" if np.isfinite(r.ratio) else "–"
        lines.append(f"| {r.statement} | {r.study} | {r.pipeline} | {ratio} | {r.explanation} |")
    return lines


def parameter_section(paths):
    """One table per parameter set: key, value, units, status, source."""
    lines = []
    for path in paths:
        p = load_parameter_set(path)
        lines += [
            "",
            f"### `{Path(path).name}`",
            "",
            p.title,
            "",
            "| key | value | units | status | source |",
            "|---|---|---|---|---|",
        ]
        lines += [f"| {k} | {v:.6g} | {p.units[k]} | {p.status[k]} | {p.sources[k]} |" for k, v in p.values.items()]
    return lines


def figure_section(figures, report_dir):
    lines = []
    for path in figures:
        relative = Path(path).relative_to(report_dir).as_posix()
        lines += [
            f"![{Path(path).stem}]({relative})",
            "",
            f"*{Path(path).stem}* ([PDF]({Path(relative).with_suffix('.pdf')}), "
            f"[data]({Path(relative).with_suffix('.nc')}))",
            "",
        ]
    return lines


STABILITY_MARGIN = 1.1
"""The stability target: stable to this factor times the highest case speed."""


def stability_target(config):
    """Speed [km/h] the vehicle should be stable to: :data:`STABILITY_MARGIN` times the highest
    case speed of ``config`` (None without cases)."""
    speeds = [case["speed_kmh"] for case in config.get("cases", {}).values()]
    return STABILITY_MARGIN * max(speeds) if speeds else None


def nonlinear_stability_line(ds):
    """Line on the nonlinear critical speed of ``results/stability/nonlinear.nc`` (rule
    compute_nonlinear_stability) against the linear one."""
    offsets = ", ".join(f"{o * 1e3:g}" for o in ds.offset.values)
    kmh = ds.speed.values * 3.6
    where = (
        f"{ds.attrs['contact_model']} contact, rigid perfect track, {ds.attrs['duration']:g} s at "
        f"{kmh[0]:.0f}-{kmh[-1]:.0f} km/h"
    )
    rails = ds.attrs["linear_rails"]
    linear = f"linear critical speed {ds.attrs['linear_critical_speed_kmh']:.0f} km/h ({rails} rails)"
    critical = float(ds.attrs["critical_speed"])
    if not np.isfinite(critical):
        return f"- nonlinear stability (offsets {offsets} mm, {where}): no sustained oscillation; {linear}"
    i = int(np.flatnonzero(ds.speed.values == critical)[0])
    amplitude = float(ds.limit_cycle_amplitude.isel(speed=i).where(ds.sustained.isel(speed=i) == 1).max())
    subcritical = " (subcritical: below the linear one)" if critical < ds.attrs["linear_critical_speed"] else ""
    return (
        f"- nonlinear critical speed (offsets {offsets} mm, {where}): {critical * 3.6:.0f} km/h{subcritical}, "
        f"limit cycle of {amplitude * 1e3:.2g} mm there and {float(ds.limit_cycle_amplitude[-1].max()) * 1e3:.2g} mm "
        f"at {kmh[-1]:.0f} km/h; {linear}"
    )


def quasi_linear_line(ds, target_kmh):
    """Line on the quasi-linear analysis of ``results/stability/nonlinear.nc``: the critical speed
    at the peak of the pair's equivalent conicity in tread contact (the onset it predicts) and the
    largest conicity at which the vehicle is stable to ``target_kmh``, on each rails model."""
    lam_max = float(ds.attrs["tread_conicity_peak"])
    a_max = float(ds.attrs["tread_conicity_peak_amplitude"]) * 1e3
    parts = []
    for rails in ds.rails.values:
        v = ds.quasi_linear_critical_speed.sel(rails=rails).values * 3.6
        lam = ds.conicity.values
        known = np.isfinite(v)
        onset = np.interp(lam_max, lam[known], v[known], left=np.nan, right=np.nan)
        # V_c falls with the conicity: the conicity at the target speed, interpolated on the reversed curve
        bound = np.interp(target_kmh, v[known][::-1], lam[known][::-1], left=np.nan, right=np.nan)
        onset_text = f"{onset:.0f} km/h" if np.isfinite(onset) else "outside the conicities"
        bound_text = f"{bound:.3f}" if np.isfinite(bound) else "outside the conicities"
        parts.append(f"{rails} rails: onset {onset_text}, stable to {target_kmh:.0f} km/h up to conicity {bound_text}")
    return (
        "- quasi-linear (critical speed at the equivalent conicity): the pair's conicity peak in tread contact "
        f"{lam_max:.2f} (at {a_max:.2g} mm, tangent {ds.attrs['tangent_conicity']:.3f}); " + "; ".join(parts)
    )


def stability_section(runs, nonlinear=None, target_kmh=None):
    """Lines on the lateral growth detector of every run (dynamics.stability.lateral_growth), a
    warning first for each run it flagged; runs written before the detector say so; then the
    nonlinear critical speed of the dataset ``nonlinear`` (:func:`nonlinear_stability_line`), if given."""
    flagged, recorded, older = [], 0, []
    for case, models in runs.items():
        for model, path in models.items():
            with xr.open_dataset(path) as ds:
                attrs = dict(ds.attrs)
            if "lateral_instability" not in attrs:
                older.append(f"{case}/{model}")
                continue
            recorded += 1
            if attrs["lateral_instability"] != "none":
                flagged.append(f"- **warning**, {case}/{model}: {attrs['lateral_instability']}")
    lines = ["## Lateral stability of the runs", "", *flagged]
    lines.append(f"- {recorded - len(flagged)} of {recorded} runs with the growth detector: no exponential growth")
    if older:
        lines.append(f"- no growth detector in the runs {', '.join(older)} (written before it was added)")
    if nonlinear is not None:
        lines.append(nonlinear_stability_line(nonlinear))
        if "quasi_linear_critical_speed" in nonlinear and target_kmh is not None:
            lines.append(quasi_linear_line(nonlinear, target_kmh))
    return [*lines, ""]


FIELD_ORDERS = {
    "high-speed": "orders 10-30 dominant, wavelengths 90-288 mm, the most severe 100-178 mm (30 500 wheels of "
    "Chinese high-speed lines, 2011-2020)",
    "metro": "orders 6-8 at 50-70 Hz at 65-75 km/h, and 9th-order polygons meeting the first bending",
}
"""Field observations of polygonal wear the wear loop is compared with (the issue's statistics)."""


def _dominant(wear, case):
    c = wear.sel(case=case)
    n = int(c["dominant_order"])
    return n, float(c["dominant_frequency"]), float(c["dominant_growth_rate"]), float(c["growth_rate_se"].sel(order=n))


def wear_section(wear):
    """Lines on the wear loop (``results/analysis/wear.nc``): the dominant order of each case, the
    RW-EW comparison beside its floor, the constant-frequency test and the field orders."""
    first = wear["case"].values[0]
    distance = float(np.nanmax(wear["distance"].sel(case=first))) / 1e3
    lines = [
        "## Polygonal wear of the wheels (beyond the study)",
        "",
        f"Wear loop (rules wear_block, analyse_wear): {wear.sizes['iteration'] - 1} iterations per case, "
        f"{distance:.0f} km of running in case {first}; growth rates in dB of roughness level per 1000 km, mean over "
        "the iterations and the eight wheels ± standard error. Orders meeting the wheelset's first bending: "
        "f_bend / f_rot.",
        "",
        "| case | model | speed [km/h] | wheel [mm] | f_rot [Hz] | f_bend / f_rot | dominant order | "
        "n f_rot [Hz] | growth [dB/1000 km] | peak order | n f_rot [Hz] | prominence [dB/1000 km] |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for case in wear["case"].values:
        c = wear.sel(case=case)
        n, f, g, se = _dominant(wear, case)
        bend = float(c["marked_order"].sel(marker="wheelset first bending"))
        lines.append(
            f"| {case} | {c['model'].item()} | {float(c['speed']) * 3.6:.0f} | {2e3 * float(c['wheel_radius']):.0f} | "
            f"{float(c['rotation_frequency']):.2f} | {bend:.1f} | {n} | {f:.0f} | {g:.3g} ± {se:.2g} | "
            f"{float(c['peak_order']):.0f} | {float(c['peak_frequency']):.0f} | {float(c['peak_prominence']):.2g} |"
        )
    lines.append("")
    for key, what in (("comparison", "EW - RW"), ("floor", "floor (EW with bending modes x50) - RW")):
        d, e = wear[f"{key}_difference"], wear[f"{key}_difference_se"]
        k = int(np.nanargmax(np.abs(d.values)))
        lines.append(
            f"- {what} ({wear.attrs[f'{key}_cases']}): largest difference of growth {float(d[k]):.3g} ± "
            f"{float(e[k]):.2g} dB/1000 km at order {int(wear['order'][k])}; "
            f"{int((np.abs(d) > 2 * e).sum())} of {d.size} orders differ by more than two standard errors"
        )
    for model in ("rigid", "elastic"):
        cases = wear.attrs[f"speed_series_{model}"].split(", ")
        speeds = ", ".join(f"{float(wear['speed'].sel(case=c)) * 3.6:.0f}" for c in cases)
        for kind in ("dominant", "peak"):
            n = [int(wear[f"{kind}_order"].sel(case=c)) for c in cases]
            f = np.array([float(wear[f"{kind}_frequency"].sel(case=c)) for c in cases])
            lines.append(
                f"- constant-frequency law, {model} ({speeds} km/h), {kind} orders {n}: n f_rot = "
                f"{', '.join(f'{x:.0f}' for x in f)} Hz (spread {100 * np.ptp(f) / f.mean():.0f} % of the mean)"
            )
    if "braking_rigid" in wear.attrs:
        pair = wear.attrs["comparison_cases"].split(" - ")[::-1]
        braked = [wear.attrs["braking_rigid"], wear.attrs["braking_elastic"]]
        mean = [float(wear["growth_rate"].sel(case=c).mean()) for c in [*pair, *braked]]
        lines.append(
            f"- braked against driven ({', '.join(braked)} against {', '.join(pair)}): growth averaged over the "
            f"orders RW {mean[2]:.3g} against {mean[0]:.3g}, EW {mean[3]:.3g} against {mean[1]:.3g} dB/1000 km"
        )
    lines += [
        f"- field, high-speed: {FIELD_ORDERS['high-speed']}; field, metro: {FIELD_ORDERS['metro']}",
        "- limits: tangent track with perfectly smooth rails, a constant traction coefficient, Archard wear of "
        "the patch as a whole (mean pressure, rigid slip), one wheel profile across the tread, the wear "
        "of each record scaled to the wear step, the wheelset's own FE modes at every diameter; the metro-style "
        "case runs this high-speed vehicle, track and wheelset at metro speed and wheel size",
        "",
    ]
    return lines


def build(inputs, runs, settings, config, figures, parameters, report_dir):
    """Markdown text of the report."""
    with xr.open_dataset(inputs["harmonic"]) as ds:
        harmonic = ds.load()
    with xr.open_dataset(inputs["white_noise"]) as ds:
        white_noise = ds.load()
    with xr.open_dataset(inputs["wheelset_modes"]) as ds:
        f_b = bending_frequency(ds.load())
    with xr.open_dataset(inputs["track_modes"]) as ds:
        track_modes = ds.load()
    decomposition = None
    if "decomposition" in inputs:
        with xr.open_dataset(inputs["decomposition"]) as ds:
            decomposition = ds.load()
    status = {}
    for s in load_parameter_set(parameters["wheelset"]).status.values():
        status[s] = status.get(s, 0) + 1
    reference, resonance = list(settings["reference_cases"]), list(settings["resonance_cases"])
    missing = [c for c in [*reference, *resonance] if c not in runs]
    if missing:
        raise ValueError(
            f"config report: case(s) {missing} are not harmonic analysis cases with runs (cases {sorted(runs)})"
        )
    mean, spread = contact_statistics(runs, [*reference, *resonance], settings["wheelset"], settings["passing_periods"])
    rows = [
        bending_row(f_b, status),
        *difference_rows(harmonic, reference, resonance, f_b),
        *passing_rows(harmonic),
        system_frequency_row(harmonic),
        bending_peak_row(harmonic, f_b),
        *contact_rows(mean, spread, reference, resonance),
        *(
            decomposition_rows(decomposition, reference, resonance, f_b, float(harmonic["sleeper_spacing"]))
            if decomposition is not None
            else []
        ),
        *white_noise_rows(white_noise, f_b, track_modes),
    ]
    variant_lines = []
    if "variants" in inputs:
        with xr.open_dataset(inputs["variants"]) as ds:
            variant_lines = variants_section(ds.load())
    sensitivity_lines = []
    if "sensitivity" in inputs:
        with xr.open_dataset(inputs["sensitivity"]) as ds:
            sensitivity = ds.load()
        descriptions = {
            "study": f"`{parameters['wheelset']}`",
            "sensitivity": wheelset_set_description(parameters["sensitivity_wheelset"]),
        }
        sensitivity_lines = sensitivity_section(harmonic, sensitivity, f_b, settings, descriptions)
    nonlinear = None
    if "nonlinear_stability" in inputs:
        with xr.open_dataset(inputs["nonlinear_stability"]) as ds:
            nonlinear = ds.load()
    wear_lines = []
    if "wear" in inputs:
        with xr.open_dataset(inputs["wear"]) as ds:
            wear_lines = wear_section(ds.load())
    now = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
    source = "results/archive/ (use_archive)" if "results/archive/" in str(inputs["wheelset_modes"]) else "results/"
    lines = [
        "# Reproduction report: Zhong et al. (2013), first bending resonance of a high-speed wheelset",
        "",
        f"- commit: `{git_commit()}`",
        f"- config SHA-256: `{config_hash(config)}`",
        f"- FE and dynamics datasets read from: `{source}`",
        f"- wheelset parameter set of every row: {wheelset_set_description(parameters['wheelset'])}",
        f"- created: {now}",
        "",
        "## Statements of the study",
        "",
        "Study values as given in zhong2013; pipeline values computed from `results/analysis/*.nc`, the FE "
        "datasets and the runs. RW rigid, EW elastic wheelset, DIFF = EW - RW; channel "
        f"{harmonic.attrs.get('channel', '')}. Ratio = pipeline / study.",
        "",
        *statement_table(rows),
        "",
        *variant_lines,
        *sensitivity_lines,
        *stability_section(runs, nonlinear, stability_target(config)),
        *wear_lines,
        "## Figures",
        "",
        *figure_section(figures, report_dir),
        "## Parameter sets",
        *parameter_section(parameters.values()),
        "",
    ]
    return "\n".join(lines), rows


def wheelset_set_description(path):
    """Which wheelset set the rows used: the file, and for a calibrated set its target and result."""
    calibration = yaml.safe_load(Path(path).read_text()).get("calibration")
    if not calibration:
        return f"`{path}` (documented, uncalibrated)"
    moved = ", ".join(
        f"{key} {entry['uncalibrated']:g} -> {entry['calibrated']:.4g} m"
        for key, entry in calibration["parameters"].items()
    )
    return (
        f"`{path}`, calibrated from `{calibration['uncalibrated_set']}` to the first bending frequency "
        f"{calibration['target_first_bending']:g} Hz of {calibration['target_source']} "
        f"(FE {calibration['first_bending']:.3f} Hz; {moved})"
    )


def main(inputs, runs, settings, config, figures, parameters, outputs, log_path):
    """Write ``outputs["markdown"]`` and ``outputs["html"]``; ``runs``: ``{case: {"rigid": p, "elastic": p}}``."""
    logging.basicConfig(filename=log_path, level=logging.INFO, format="%(asctime)s %(message)s", force=True)
    md_path = Path(outputs["markdown"])
    text, rows = build(inputs, runs, settings, config, figures, parameters, md_path.parent)
    for r in rows:
        logging.info("%s: study %s, pipeline %s, ratio %.3g", r.statement, r.study, r.pipeline, r.ratio)
    write_text(md_path, text)
    body = markdown.markdown(text, extensions=["tables"])
    write_text(
        outputs["html"],
        '<!DOCTYPE html>\n<html><head><meta charset="utf-8"><title>Reproduction report</title>'
        "<style>table{border-collapse:collapse}td,th{border:1px solid #999;padding:2px 6px}"
        "img{max-width:100%}</style></head><body>\n" + body + "\n</body></html>\n",
    )


if __name__ == "__main__":  # true when Snakemake runs the script; false on import
    sm = snakemake  # noqa: F821
    with rule_errors_logged(sm.log[0]):
        cases = list(sm.params.cases)
        main(
            {k: sm.input[k] for k in REPORT_INPUTS if k in sm.input.keys()},
            {c: {"rigid": r, "elastic": e} for c, r, e in zip(cases, sm.input.rigid, sm.input.elastic)},
            sm.params.settings,
            sm.params.config,
            list(sm.input.figures),
            {
                k: sm.input[k]
                for k in ("wheelset", "vehicle", "track", "contact", "sensitivity_wheelset")
                if k in sm.input.keys()
            },
            {"markdown": sm.output.markdown, "html": sm.output.html},
            sm.log[0],
        )
