"""Rule analyse_decomposition: DIFF = EW - RW split into the operating point and the bending dynamics.

For each case of config ``analysis.decomposition.cases``, on the analysed wheel's vertical force
(config ``analysis.channel``), from five runs (``dynamics.simulate.WHEELSET_MODELS``):

- DIFF = EW - RW, the study's difference;
- DIFF_static = EW-qs - RW: the modal coordinates held at their static values, so only the
  operating point moved by the static axle bending (contact position, rolling radius, Hertz
  constant) differs from RW;
- DIFF_dyn = EW - EW-qs: the bending dynamics alone;
- floor = EW_stiff - EW_stiff_qs: the same pair with the modal frequencies multiplied by
  ``dynamics.floor_frequency_factor``, where the bending dynamics vanish: the numerical floor of
  DIFF_dyn.

DIFF = DIFF_static + DIFF_dyn holds sample by sample. Each component's amplitude (half
peak-to-peak), RMS about its mean and mean are written, with the floor relative to DIFF_dyn.
"""

import logging

import numpy as np
import xarray as xr

from analysis.runs import channel, check_cases, load_run
from analysis.spectra import difference
from pipeline.io import write_netcdf
from pipeline.provenance import add_provenance
from pipeline.rule import rule_errors_logged

DECOMPOSITION_MODELS = ("rigid", "elastic", "elastic_qs", "elastic_stiff", "elastic_stiff_qs")
COMPONENTS = {
    "total": ("elastic", "rigid", "DIFF = EW - RW"),
    "static": ("elastic_qs", "rigid", "DIFF_static = EW-qs - RW (operating point of the static bending)"),
    "dynamic": ("elastic", "elastic_qs", "DIFF_dyn = EW - EW-qs (bending dynamics)"),
    "floor": ("elastic_stiff", "elastic_stiff_qs", "numerical floor: EW - EW-qs with stiff modes"),
}
"""Component: (minuend model, subtrahend model, description)."""


def component_statistics(signals):
    """Amplitude (half peak-to-peak), RMS about the mean and mean [N] of each component."""
    stats = {}
    for name, (a, b, _) in COMPONENTS.items():
        d = difference(signals[a], signals[b]).values
        stats[name] = ((d.max() - d.min()) / 2, np.sqrt(np.mean((d - d.mean()) ** 2)), d.mean())
    return stats


def analyse(runs, cases, wheel, log):
    """Dataset (case x component) of the decomposition; ``runs[case][model]`` are run paths."""
    check_cases(cases, runs, "analysis.decomposition.cases")
    rows, factors, speeds, wavelengths = [], [], [], []
    for case in cases:
        missing = [m for m in DECOMPOSITION_MODELS if m not in runs[case]]
        if missing:
            raise ValueError(f"analysis.decomposition: case {case} has no {missing} run(s)")
        signals, attrs = {}, {}
        for model in DECOMPOSITION_MODELS:
            ds = load_run(runs[case][model], case, model)
            signals[model] = channel(ds, "vertical_force", wheel, case)
            attrs[model] = ds.attrs
        stats = component_statistics(signals)
        rows.append([stats[c] for c in COMPONENTS])
        factors.append(float(attrs["elastic_stiff"]["modal_frequency_factor"]))
        speeds.append(float(attrs["rigid"]["speed"]))
        wavelengths.append(float(attrs["rigid"].get("excitation_wavelength", np.nan)))
        log.info(
            "case %s: amplitudes total %.2f N, static %.2f N, dynamic %.2f N, floor %.4f N (%.2e of dynamic)",
            case,
            *(stats[c][0] for c in COMPONENTS),
            stats["floor"][0] / stats["dynamic"][0],
        )
    values = np.array(rows)  # (case, component, statistic)
    dims = ("case", "component")
    ds = xr.Dataset(
        {
            "amplitude": (dims, values[..., 0], {"units": "N", "long_name": "amplitude (half peak-to-peak)"}),
            "rms": (dims, values[..., 1], {"units": "N", "long_name": "root mean square about the mean"}),
            "mean": (dims, values[..., 2], {"units": "N", "long_name": "mean"}),
            "floor_ratio": (
                ("case",),
                values[:, 3, 0] / values[:, 2, 0],
                {"units": "1", "long_name": "amplitude of the numerical floor over that of DIFF_dyn"},
            ),
            "speed": (("case",), speeds, {"units": "m s-1", "long_name": "train speed"}),
            "excitation_wavelength": (
                ("case",),
                wavelengths,
                {"units": "m", "long_name": "wavelength of the harmonic irregularity"},
            ),
            "floor_frequency_factor": (
                ("case",),
                factors,
                {"units": "1", "long_name": "factor on the modal frequencies of the floor pair"},
            ),
        },
        coords={
            "case": ("case", list(cases), {"long_name": "simulation case"}),
            "component": ("component", list(COMPONENTS), {"long_name": "component of the vertical-force difference"}),
            "component_description": ("component", [c[2] for c in COMPONENTS.values()]),
        },
        attrs={
            "channel": f"wheelset {wheel['wheelset']}, {wheel['side']} wheel",
            "comment": "vertical wheel/rail force, positive downward on the rail; total = static + dynamic",
        },
    )
    return ds


def main(runs, output, settings, log_path, rule="analyse_decomposition"):
    """``runs``: ``{case: {model: path}}`` for the models of :data:`DECOMPOSITION_MODELS`."""
    logging.basicConfig(filename=log_path, level=logging.INFO, format="%(asctime)s %(message)s", force=True)
    log = logging.getLogger("analyse_decomposition")
    ds = analyse(runs, list(settings["cases"]), settings["channel"], log)
    ds = add_provenance(
        ds,
        rule=rule,
        title="DIFF = EW - RW of the vertical force split into operating point, bending dynamics and numerical floor",
        config=dict(settings),
        references=("zhong2013",),
    )
    write_netcdf(ds, output)


if __name__ == "__main__":  # true when Snakemake runs the script; false on import
    sm = snakemake  # noqa: F821
    with rule_errors_logged(sm.log[0]):
        cases = list(sm.params.settings["cases"])
        n = len(DECOMPOSITION_MODELS)
        paths = list(sm.input.runs)
        main(
            {c: dict(zip(DECOMPOSITION_MODELS, paths[i * n : (i + 1) * n])) for i, c in enumerate(cases)},
            sm.output[0],
            sm.params.settings,
            sm.log[0],
            rule=sm.rule,
        )
