"""Rule analyse_harmonic: vertical wheel/rail force under the harmonic irregularity, RW, EW and DIFF.

For each harmonic case: the vertical force of one wheel (config ``analysis.channel``, the front
wheelset's left wheel) in the rigid-wheelset (RW) and elastic-wheelset (EW) runs, the difference
DIFF = EW - RW on a common time base, their Welch PSDs, the labelled peak tables of the three
PSDs and the amplitudes (half peak-to-peak) of the forces and of DIFF.
"""

import logging

import numpy as np
import xarray as xr

from analysis.frequencies import known_dataset, known_for, model_frequencies
from analysis.peaks import peak_table, peak_variables
from analysis.runs import MODELS, channel, check_cases, load_run, model_inputs
from analysis.spectra import difference, welch_psd
from pipeline.io import write_netcdf
from pipeline.provenance import add_provenance
from pipeline.rule import rule_errors_logged

SPECTRA = ("rigid", "elastic", "difference")


def half_peak_to_peak(x):
    """Amplitude (max - min) / 2 of a signal along time."""
    return float((x.max("time") - x.min("time")) / 2)


def analyse_case(case, rigid, elastic, settings, frequencies, sleeper_spacing):
    """Per-case dataset (dims model, spectrum, time, frequency, peak) and the known frequencies."""
    if rigid.attrs.get("excitation") != "harmonic":
        raise ValueError(f"case {case}: excitation is {rigid.attrs.get('excitation')!r}, expected 'harmonic'")
    speed, dt = float(rigid.attrs["speed"]), float(rigid.attrs["output_step"])
    wavelength = float(rigid.attrs["excitation_wavelength"])
    wheel = settings["channel"]
    F_R = channel(rigid, "vertical_force", wheel, case)
    F_E = channel(elastic, "vertical_force", wheel, case)
    D = difference(F_E, F_R)
    F_E = F_E.sel(time=D["time"])
    F_R = F_E - D  # the rigid force on the common time base (interpolated if the bases differ)

    psd = settings["psd"]
    spectra = {}
    for name, x in zip(SPECTRA, (F_R, F_E, D)):
        try:
            spectra[name] = welch_psd(
                x, dt, segment_duration=psd["segment_duration"], overlap=psd["overlap"], window=psd["window"], units="N"
            )
        except ValueError as error:
            raise ValueError(f"case {case}, analysis.harmonic.psd: {error}") from error
    known = known_for(
        speed,
        frequencies,
        sleeper_spacing=sleeper_spacing,
        wavelength=wavelength,
        passing_harmonics=settings["passing_harmonics"],
    )
    peaks = settings["peaks"]
    tables = [
        peak_table(
            spectra[s],
            known,
            max_frequency=settings["max_frequency"],
            prominence=peaks["prominence"],
            max_peaks=peaks["max_peaks"],
        )
        for s in SPECTRA
    ]

    t0 = float(D["time"][0])
    relative = np.arange(D.sizes["time"]) * dt
    on_relative = {"time": relative}
    time_attrs = {"units": "s", "long_name": "time since the start of the analysed record"}
    force_attrs = {"units": "N", "long_name": F_R.attrs.get("long_name", "vertical wheel/rail force")}
    forces = xr.concat([F_R.assign_coords(on_relative), F_E.assign_coords(on_relative)], dim="model")
    G = xr.concat([spectra["rigid"], spectra["elastic"]], dim="model")
    ds = xr.Dataset(
        {
            "vertical_force": (("model", "time"), forces.values, force_attrs),
            "vertical_force_difference": (
                ("time",),
                D.values,
                {
                    "units": "N",
                    "long_name": "DIFF = EW - RW of the vertical wheel/rail force",
                    "time_base": D.attrs["time_base"],
                },
            ),
            "vertical_force_psd": (
                ("model", "frequency"),
                G.values,
                {**spectra["rigid"].attrs, "long_name": "PSD of the vertical wheel/rail force"},
            ),
            "vertical_force_difference_psd": (
                ("frequency",),
                spectra["difference"].values,
                {**spectra["difference"].attrs, "long_name": "PSD of DIFF = EW - RW of the vertical force"},
            ),
            "vertical_force_amplitude": (
                ("model",),
                [half_peak_to_peak(F_R), half_peak_to_peak(F_E)],
                {"units": "N", "long_name": "amplitude (half peak-to-peak) of the vertical force"},
            ),
            "difference_amplitude": (
                (),
                half_peak_to_peak(D),
                {"units": "N", "long_name": "amplitude (half peak-to-peak) of DIFF = EW - RW"},
            ),
            "difference_rms": (
                (),
                float(np.sqrt((D**2).mean())),
                {"units": "N", "long_name": "root mean square of DIFF = EW - RW"},
            ),
            "speed": ((), speed, {"units": "m s-1", "long_name": "train speed"}),
            "excitation_wavelength": (
                (),
                wavelength,
                {"units": "m", "long_name": "wavelength of the harmonic irregularity"},
            ),
            "static_wheel_load": (
                (),
                float(rigid.attrs["static_wheel_load"]),
                {"units": "N", "long_name": "static wheel load"},
            ),
            "record_start": ((), t0, {"units": "s", "long_name": "simulation time of the first analysed sample"}),
        },
        coords={
            "model": ("model", list(MODELS), {"long_name": "wheelset model (RW rigid, EW elastic)"}),
            "time": ("time", relative, time_attrs),
            "frequency": spectra["rigid"]["frequency"],
        },
    )
    peaks_ds = peak_variables(tables, ("spectrum",), {"spectrum": ("spectrum", list(SPECTRA))}, "N2 Hz-1")
    return xr.merge([ds, peaks_ds], combine_attrs="drop_conflicts"), known


def analyse(runs, datasets, settings, sleeper_spacing, wheel_mass, log):
    """Dataset of all harmonic cases; ``datasets`` are the wheelset modes, track modes and receptance."""
    cases = list(settings["cases"])
    check_cases(cases, runs, "analysis.harmonic.cases")
    frequencies = model_frequencies(*datasets, wheel_mass=wheel_mass, position=settings["receptance_position"])
    log.info("model frequencies: %s", frequencies)
    per_case, known, steps = [], {}, {}
    for case in cases:
        rigid = load_run(runs[case]["rigid"], case, "rigid")
        elastic = load_run(runs[case]["elastic"], case, "elastic")
        steps[case] = float(rigid.attrs["output_step"])
        ds, known[case] = analyse_case(case, rigid, elastic, settings, frequencies, sleeper_spacing)
        log.info(
            "case %s: DIFF amplitude %.1f N, peaks RW %s, EW %s, DIFF %s",
            case,
            float(ds.difference_amplitude),
            *(
                list(
                    zip(
                        np.round(ds.peak_frequency.sel(spectrum=s).values, 1).tolist(),
                        ds.peak_label.sel(spectrum=s).values.tolist(),
                    )
                )
                for s in SPECTRA
            ),
        )
        per_case.append(ds.expand_dims(case=[case]))
    if len(set(steps.values())) > 1:
        raise ValueError(
            f"analysis.harmonic.cases: output steps differ between cases {steps}; "
            "expected one sampling for all harmonic runs"
        )
    ds = xr.concat(per_case, dim="case", join="outer", combine_attrs="drop_conflicts")
    ds = xr.merge([ds, known_dataset(known)], combine_attrs="override")
    ds["case"].attrs["long_name"] = "simulation case"
    ds["spectrum"].attrs["long_name"] = "signal of the spectrum (RW, EW or DIFF = EW - RW)"
    ds["peak"].attrs["long_name"] = "peak index, by frequency"
    scalars = {
        "bending_frequency": (
            frequencies["bending_frequency"],
            "Hz",
            "FE first vertical bending frequency of the wheelset",
        ),
        "wheel_track_resonance": (
            frequencies["wheel_track_resonance"],
            "Hz",
            "lowest vertical wheel/track resonance (receptance coupling)",
        ),
        "wheel_track_mode": (
            frequencies["wheel_track_mode"],
            "Hz",
            "lowest track-with-bogie mode with most of its energy in the wheelsets",
        ),
        "contact_stiffness": (frequencies["contact_stiffness"], "N m-1", "linearised Hertz stiffness"),
        "wheel_mass": (wheel_mass, "kg", "unsprung mass per wheel (half the wheelset mass)"),
        "sleeper_spacing": (sleeper_spacing, "m", "sleeper spacing"),
    }
    for name, (value, units, long_name) in scalars.items():
        ds[name] = ((), value, {"units": units, "long_name": long_name})
    ds.attrs = {
        "channel": f"wheelset {settings['channel']['wheelset']}, {settings['channel']['side']} wheel",
        "psd_segment_duration": float(settings["psd"]["segment_duration"]),
        "psd_overlap": float(settings["psd"]["overlap"]),
        "psd_window": str(settings["psd"]["window"]),
        "peak_prominence": float(settings["peaks"]["prominence"]),
        "peak_max_frequency": float(settings["max_frequency"]),
        "passing_harmonics": int(settings["passing_harmonics"]),
        "receptance_position": settings["receptance_position"],
        "comment": "DIFF = EW - RW; RW rigid, EW elastic wheelset; force positive downward on the rail",
    }
    return ds


def main(runs, inputs, output, settings, log_path, rule="analyse_harmonic"):
    """``runs``: ``{case: {"rigid": path, "elastic": path}}``; ``inputs``: wheelset_modes,
    track_modes, receptance (NetCDF) and track, vehicle (parameter files)."""
    logging.basicConfig(filename=log_path, level=logging.INFO, format="%(asctime)s %(message)s", force=True)
    log = logging.getLogger("analyse_harmonic")
    datasets, sleeper_spacing, wheel_mass = model_inputs(inputs)
    ds = analyse(runs, datasets, dict(settings), sleeper_spacing, wheel_mass, log)
    ds = add_provenance(
        ds,
        rule=rule,
        script="analyse_harmonic",
        title="Vertical wheel/rail force under the harmonic irregularity: RW, EW, DIFF and PSDs",
        config=dict(settings),
        references=("zhong2013", "welch1967", "harris1978", "thompson2009"),
        inputs=(inputs["track"], inputs["vehicle"]),
    )
    write_netcdf(ds, output)


if __name__ == "__main__":  # true when Snakemake runs the script; false on import
    sm = snakemake  # noqa: F821
    with rule_errors_logged(sm.log[0]):
        cases = list(sm.params.settings["cases"])
        main(
            {c: {"rigid": r, "elastic": e} for c, r, e in zip(cases, sm.input.rigid, sm.input.elastic)},
            {k: sm.input[k] for k in ("wheelset_modes", "track_modes", "receptance", "track", "vehicle")},
            sm.output[0],
            sm.params.settings,
            sm.log[0],
            rule=sm.rule,
        )
