"""Rule compute_wheelset_modes: free-free wheelset modes (axisymmetric solid) to NetCDF."""

import logging

from fem.dataset import wheelset_modes_dataset, with_static_correction
from fem.static_correction import static_correction_modes
from fem.wheelset import geometry_from_parameters, wheelset_modes
from parameters import load_parameter_set
from pipeline.io import write_netcdf
from pipeline.provenance import add_provenance
from pipeline.rule import rule_errors_logged


def main(wheelset, output, settings, log_path, rule="compute_wheelset_modes"):
    """Validate the wheelset parameter file, solve its modes and write ``output`` atomically."""
    logging.basicConfig(filename=log_path, level=logging.INFO, force=True)
    logging.getLogger("skfem").setLevel(logging.WARNING)
    geometry = geometry_from_parameters(load_parameter_set(wheelset), attachments=settings.get("attachments", False))
    modes = wheelset_modes(
        geometry,
        max_frequency=settings["max_frequency"],
        refinement=settings["refinement"],
        n_axle_samples=settings["n_axle_samples"],
    )
    for f, label in zip(modes.frequency, modes.label):
        logging.info("%8.2f Hz  %s", f, label)
    logging.info(
        "total mass %.1f kg (attachments %.1f kg), wheel mass %.1f kg",
        modes.total_mass,
        modes.attached_mass,
        modes.wheel["mass"],
    )
    ds = wheelset_modes_dataset(modes, geometry, refinement=settings["refinement"])
    kept = settings.get("static_correction_modes") or []
    if kept:
        corrections = static_correction_modes(
            geometry,
            kept,
            refinement=settings["refinement"],
            n_axle_samples=settings["n_axle_samples"],
            max_frequency=settings["max_frequency"],
        )
        for f, label in zip(corrections.frequency, corrections.label, strict=True):
            logging.info("%8.2f Hz  %s (Rayleigh quotient; against %s)", f, label, ", ".join(kept))
        ds = with_static_correction(ds, corrections)
    ds = add_provenance(
        ds,
        rule=rule,
        script="compute_wheelset_modes",
        title="Free-free modes of the wheelset (axisymmetric solid finite element model)",
        config=settings,
        references=("zhong2013", "parameter_notes"),
        inputs=(wheelset,),
    )
    write_netcdf(ds, output)


if __name__ == "__main__":  # true when Snakemake runs the script; false on import
    sm = snakemake  # noqa: F821
    with rule_errors_logged(sm.log[0]):
        main(sm.input.wheelset, sm.output[0], dict(sm.params.settings), sm.log[0], rule=sm.rule)
