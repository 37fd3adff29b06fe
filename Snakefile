# Wheelset bending and wheel/rail contact: full reproduction pipeline.
# Run from the repository root: `snakemake` (settings of workflow/profiles/default, e.g. every core;
# `--cores N` overrides); figures and report from the committed archive only:
# `snakemake --config use_archive=true`; the reduced reproduction (outputs in .test/results/):
# `snakemake --profile .test`.
from snakemake.utils import validate

from parameters.config import check_finite


configfile: "workflow/config/config.yaml"


# Snakemake's own report (snakemake --report results/snakemake_report.html): this description,
# then every figure with its caption (workflow/report/), the rule, code and runtime that made it.
report: "workflow/report/workflow.rst"


validate(config, "workflow/schemas/config.schema.yaml")
check_finite(config, "config (workflow/config/config.yaml and --config/--configfile overrides)")


include: "workflow/rules/common.smk"
include: "workflow/rules/fem.smk"
include: "workflow/rules/contact.smk"
include: "workflow/rules/track.smk"
include: "workflow/rules/dynamics.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/analysis.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/wear.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/archive.smk"


rule all:
    input:
        *computed_targets(
            [
                "results/fem/wheelset_modes.nc",
                "results/fem/track_modes.nc",
                "results/contact/geometry.nc",
                "results/track/receptance.nc",
                *expand("results/dynamics/{case}/{model}.nc", case=[*config["cases"], *sweep_cases()],
                        model=["rigid", "elastic"]),
                *SENSITIVITY_OUTPUTS,
                *DECOMPOSITION_RUNS,
                *VARIANT_RUNS,
                *(WEAR_POLYGONS if WEAR else []),
            ]
        ),
        "results/figures/fig03_wheelset_bending.png",
        "results/figures/fig12_track_modes.png",
        "results/figures/contact_geometry.png",
        "results/figures/track_receptance.png",
        "results/analysis/harmonic.nc",
        "results/analysis/white_noise.nc",
        *(["results/analysis/decomposition.nc"] if DECOMPOSITION else []),
        *(["results/analysis/variants.nc"] if VARIANTS else []),
        "results/figures/fig07_vertical_force.png",
        "results/figures/fig08_force_psd.png",
        "results/figures/fig09_contact_position.png",
        "results/figures/fig10_lateral_creepage.png",
        "results/figures/fig11_white_noise_spectra.png",
        "results/analysis/sweep.nc",
        "results/figures/fig13_resonance_sweep.png",
        *(["results/analysis/wheelset_sensitivity.nc"] if SENSITIVITY_CASES else []),
        "results/stability/eigen.nc",
        "results/figures/stability_root_locus.png",
        *(["results/stability/nonlinear.nc", "results/figures/stability_limit_cycles.png"] if NONLINEAR_STABILITY else []),
        *(["results/analysis/wear.nc", *WEAR_FIGURES] if WEAR else []),
        "results/report.md",
        "results/report.html",
        "results/README.md",
    default_target: True
    message:
        "every output of the reproduction is up to date"
