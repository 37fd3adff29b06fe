# Archive of the datasets the analysis, figures and report need (results/archive/, in git), built
# from a full results tree. With `--config use_archive=true` the rule is left out: the archive is
# then an input (checked against MANIFEST.sha256 in common.smk), never rebuilt from missing runs.

ARCHIVE_CASES = {
    "harmonic": config["analysis"]["harmonic"]["cases"],
    "white_noise": [run for runs in white_noise_ensemble().values() for run in runs],
    "figures": config["analysis"]["figures"]["harmonic_cases"],
    "creepage": config["analysis"]["figures"]["creepage_case"],
    "sweep": [*sweep_cases(), config["sweep"]["resonance_case"]],
    "variants": [config["analysis"]["variants"]["case"]] if "variants" in config["analysis"] else [],
}
ARCHIVE_RUN_CASES = analysis_cases(
    list(dict.fromkeys([*ARCHIVE_CASES["harmonic"], *white_noise_ensemble(),
                        *ARCHIVE_CASES["figures"], ARCHIVE_CASES["creepage"], config["sweep"]["resonance_case"]])),
    "analysis (cases archived by build_archive)",
) + sweep_cases() + list(realisation_cases())

PIPELINE_PARAMETER_SETS = [path for path in config["parameters"].values() if path.startswith("results/config/")]
"""Parameter sets the pipeline writes (the calibrated wheelset), archived with the bibliography beside them."""
if PIPELINE_PARAMETER_SETS:
    PIPELINE_PARAMETER_SETS.append("results/config/references.bib")

ARCHIVE_DECOMPOSITION_MODELS = [m for m in DECOMPOSITION_MODELS if m not in ("rigid", "elastic")]
ARCHIVE_DECOMPOSITION_RUNS = [
    f"results/dynamics/{case}/{model}.nc" for case in DECOMPOSITION_CASES for model in ARCHIVE_DECOMPOSITION_MODELS
]
ARCHIVE_EXTRA_RUNS = list(dict.fromkeys([*ARCHIVE_DECOMPOSITION_RUNS, *VARIANT_RUNS]))
"""The decomposition's EW-qs and stiff-pair runs (its RW and EW runs are the harmonic cases') and
the model variants' runs."""

ARCHIVE_STABILITY = ["results/stability/eigen.nc", *([NONLINEAR_STABILITY_DATASET] if NONLINEAR_STABILITY else [])]
"""The stability datasets (linear, and nonlinear when configured), archived whole: the report reads them."""

if not use_archive():

    rule build_archive:
        input:
            wheelset_modes="results/fem/wheelset_modes.nc",
            track_modes="results/fem/track_modes.nc",
            receptance="results/track/receptance.nc",
            geometry="results/contact/geometry.nc",
            rigid=expand("results/dynamics/{case}/rigid.nc", case=ARCHIVE_RUN_CASES),
            elastic=expand("results/dynamics/{case}/elastic.nc", case=ARCHIVE_RUN_CASES),
            parameter_sets=PIPELINE_PARAMETER_SETS,
            sensitivity_modes=SENSITIVITY_OUTPUTS[:1],
            sensitivity_elastic=SENSITIVITY_OUTPUTS[1:],
            extra_runs=ARCHIVE_EXTRA_RUNS,
            stability=ARCHIVE_STABILITY,
            wear=WEAR_POLYGONS if WEAR else [],
        output:
            manifest="results/archive/MANIFEST.sha256",
            library="results/archive/LIBRARY.sha256",
            datasets=[
                "results/archive/fem/wheelset_modes.nc",
                "results/archive/fem/track_modes.nc",
                "results/archive/track/receptance.nc",
                "results/archive/contact/geometry.nc",
                *expand("results/archive/dynamics/{case}/{model}.nc", case=ARCHIVE_RUN_CASES, model=["rigid", "elastic"]),
                *(path.replace("results/", "results/archive/", 1) for path in PIPELINE_PARAMETER_SETS),
                *(path.replace("results/", "results/archive/", 1) for path in SENSITIVITY_OUTPUTS),
                *(path.replace("results/", "results/archive/", 1) for path in ARCHIVE_EXTRA_RUNS),
                *(path.replace("results/", "results/archive/", 1) for path in ARCHIVE_STABILITY),
                *(path.replace("results/", "results/archive/", 1) for path in (WEAR_POLYGONS if WEAR else [])),
            ],
        params:
            library=library_source("build_archive.py"),
            run_cases=ARCHIVE_RUN_CASES,
            sensitivity_cases=SENSITIVITY_CASES,

            cases=ARCHIVE_CASES,
            channel=config["analysis"]["channel"],
        message:
            "archive of the datasets behind the figures and the report -> results/archive/"
        log:
            "results/logs/build_archive.log",
        benchmark:
            "results/benchmarks/build_archive.tsv"
        script:
            "../scripts/build_archive.py"
