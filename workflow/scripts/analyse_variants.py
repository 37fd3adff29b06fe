"""Rule analyse_variants: model variants of one case, each switching one modelling choice.

For the case of config ``analysis.variants`` as configured (``base``) and each variant (the case
with the variant's settings), from its EW and EW-qs runs on the analysed wheel (config
``analysis.channel``): the amplitude (half peak-to-peak) of DIFF_dyn = EW - EW-qs of the vertical
force, the peak-to-peak range of the EW contact position on the wheel, and the amplitude of the
first vertical bending coordinate of the analysed wheelset; each with its change from the base.
"""

import logging

import numpy as np
import xarray as xr

from analysis.runs import channel, load_run
from analysis.spectra import difference
from pipeline.io import write_netcdf
from pipeline.provenance import add_provenance
from pipeline.rule import rule_errors_logged

BASE = "base"
BENDING_MODE = "first_bending_vertical"
QUANTITIES = {
    "dynamic_difference_amplitude": ("N", "amplitude (half peak-to-peak) of DIFF_dyn = EW - EW-qs, vertical force"),
    "contact_position_range": ("m", "peak-to-peak range of the EW contact position on the wheel"),
    "bending_amplitude": ("kg1/2 m", f"amplitude (half peak-to-peak) of the EW {BENDING_MODE} coordinate"),
}


def half_peak_to_peak(x):
    return float((x.max() - x.min()) / 2)


def variant_quantities(elastic, quasi_static, wheel, name):
    """The :data:`QUANTITIES` of one variant from its EW and EW-qs runs."""
    if BENDING_MODE not in elastic["elastic_mode"].values:
        raise ValueError(f"analysis.variants: the EW run of {name} has no {BENDING_MODE!r} coordinate")
    force = difference(
        channel(elastic, "vertical_force", wheel, name), channel(quasi_static, "vertical_force", wheel, name)
    )
    position = channel(elastic, "wheel_contact_y", wheel, name)
    bending = elastic["modal_coordinate"].sel(wheelset=wheel["wheelset"], elastic_mode=BENDING_MODE)
    return {
        "dynamic_difference_amplitude": half_peak_to_peak(force),
        "contact_position_range": float(position.max() - position.min()),
        "bending_amplitude": half_peak_to_peak(bending),
    }


def analyse(runs, settings, wheel, log):
    """Dataset over ``variant`` (``base`` first); ``runs[variant] = {"elastic": p, "elastic_qs": p}``."""
    names = [BASE, *settings["variants"]]
    missing = [n for n in names if n not in runs]
    if missing:
        raise ValueError(f"analysis.variants: no runs of {missing} (runs of {sorted(runs)})")
    values, described = [], []
    for name in names:
        elastic = load_run(runs[name]["elastic"], name, "elastic")
        quasi_static = load_run(runs[name]["elastic_qs"], name, "elastic_qs")
        values.append(variant_quantities(elastic, quasi_static, wheel, name))
        described.append(
            "as configured" if name == BASE else ", ".join(f"{k}: {v}" for k, v in settings["variants"][name].items())
        )
        log.info("variant %s: %s", name, values[-1])
    data = {}
    for key, (units, long_name) in QUANTITIES.items():
        x = np.array([v[key] for v in values])
        data[key] = ("variant", x, {"units": units, "long_name": long_name})
        data[f"{key}_change"] = (
            "variant",
            x / x[0] - 1.0,
            {"units": "1", "long_name": f"relative change from the base: {long_name}"},
        )
    return xr.Dataset(
        data,
        coords={
            "variant": ("variant", names, {"long_name": "model variant (base: the case as configured)"}),
            "settings": ("variant", described, {"long_name": "case settings the variant changes"}),
        },
        attrs={
            "case": settings["case"],
            "channel": f"wheelset {wheel['wheelset']}, {wheel['side']} wheel",
        },
    )


def main(runs, output, settings, log_path, rule="analyse_variants"):
    logging.basicConfig(filename=log_path, level=logging.INFO, format="%(asctime)s %(message)s", force=True)
    log = logging.getLogger("analyse_variants")
    ds = analyse(runs, settings, settings["channel"], log)
    ds = add_provenance(
        ds,
        rule=rule,
        title=f"Model variants of case {settings['case']}: bending dynamics, contact position, bending amplitude",
        config=dict(settings),
        references=("zhong2013",),
    )
    write_netcdf(ds, output)


if __name__ == "__main__":  # true when Snakemake runs the script; false on import
    sm = snakemake  # noqa: F821
    with rule_errors_logged(sm.log[0]):
        names = [BASE, *sm.params.settings["variants"]]
        main(
            {n: {"elastic": e, "elastic_qs": q} for n, e, q in zip(names, sm.input.elastic, sm.input.elastic_qs)},
            sm.output[0],
            sm.params.settings,
            sm.log[0],
            rule=sm.rule,
        )
