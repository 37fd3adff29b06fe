# Analysis of the coupled runs (RW rigid, EW elastic wheelset; DIFF = EW - RW) and figures 7-11.
# Settings come from config "analysis" through params, so a changed setting reruns only these rules.




HARMONIC_CASES = analysis_cases(config["analysis"]["harmonic"]["cases"], "analysis.harmonic.cases")
WHITE_NOISE_CASES = analysis_cases(config["analysis"]["white_noise"]["cases"], "analysis.white_noise.cases")
FIGURE_CASES = analysis_cases(config["analysis"]["figures"]["harmonic_cases"], "analysis.figures.harmonic_cases")
# DECOMPOSITION_CASES and DECOMPOSITION_MODELS: dynamics.smk (rule simulate_case_models)
DECOMPOSITION_RUNS = [
    f"results/dynamics/{case}/{model}.nc" for case in DECOMPOSITION_CASES for model in DECOMPOSITION_MODELS
]
DECOMPOSITION = archive_holds(DECOMPOSITION_RUNS)
"""Whether the decomposition is analysed: always, but with use_archive from an archive without its
runs (one built before it; a warning says so, and the report leaves its rows out)."""
if not DECOMPOSITION:
    from snakemake.logging import logger

    logger.warning(
        "use_archive=true: the archive holds no DIFF decomposition runs (analysis.decomposition); the report "
        "leaves its rows out: rebuild the archive (rule build_archive) from a full run to include them"
    )
CREEPAGE_CASE = analysis_cases([config["analysis"]["figures"]["creepage_case"]], "analysis.figures.creepage_case")[0]

MODEL_DATA = {
    "wheelset_modes": stage_input("results/fem/wheelset_modes.nc"),
    "track_modes": stage_input("results/fem/track_modes.nc"),
    "receptance": stage_input("results/track/receptance.nc"),
    "track": parameter_file("track"),
    "vehicle": parameter_file("vehicle"),
}


rule analyse_harmonic:
    input:
        **MODEL_DATA,
        rigid=stage_input(expand("results/dynamics/{case}/rigid.nc", case=HARMONIC_CASES)),
        elastic=stage_input(expand("results/dynamics/{case}/elastic.nc", case=HARMONIC_CASES)),
    output:
        "results/analysis/harmonic.nc",
    params:
        library=library_source("analyse_harmonic.py"),
        settings=analysis_settings("harmonic"),
    message:
        "analyse the harmonic runs -> {output}"
    log:
        "results/logs/analyse_harmonic.log",
    benchmark:
        "results/benchmarks/analyse_harmonic.tsv"
    script:
        "../scripts/analyse_harmonic.py"


WHITE_NOISE_SEEDS = list(config["analysis"]["white_noise"]["ensemble"]["seeds"])
WHITE_NOISE_RUNS = [run for case in WHITE_NOISE_CASES for run in white_noise_ensemble()[case]]
"""Run case names of the white-noise ensembles, case by case, realisation by realisation."""
if not archive_holds([f"results/dynamics/{run}/{m}.nc" for run in WHITE_NOISE_RUNS for m in ("rigid", "elastic")]):
    from snakemake.logging import logger

    logger.warning(
        "use_archive=true: the archive holds only the first realisation of the white-noise ensembles "
        "(analysis.white_noise.ensemble); the analysis uses that one: rebuild the archive (rule build_archive) "
        "from a full run to include them all"
    )
    WHITE_NOISE_SEEDS = WHITE_NOISE_SEEDS[:1]
    WHITE_NOISE_RUNS = WHITE_NOISE_CASES


rule analyse_white_noise:
    input:
        **MODEL_DATA,
        rigid=stage_input(expand("results/dynamics/{case}/rigid.nc", case=WHITE_NOISE_RUNS)),
        elastic=stage_input(expand("results/dynamics/{case}/elastic.nc", case=WHITE_NOISE_RUNS)),
    output:
        "results/analysis/white_noise.nc",
    params:
        library=library_source("analyse_white_noise.py"),
        settings={
            **analysis_settings("white_noise"),
            "ensemble": {**config["analysis"]["white_noise"]["ensemble"], "seeds": WHITE_NOISE_SEEDS},
        },
    message:
        "analyse the white-noise runs -> {output}"
    log:
        "results/logs/analyse_white_noise.log",
    benchmark:
        "results/benchmarks/analyse_white_noise.tsv"
    script:
        "../scripts/analyse_white_noise.py"


if DECOMPOSITION:

    rule analyse_decomposition:
        input:
            runs=stage_input(DECOMPOSITION_RUNS),
        output:
            "results/analysis/decomposition.nc",
        params:
            library=library_source("analyse_decomposition.py"),
            settings={**config["analysis"]["decomposition"], "channel": config["analysis"]["channel"]},
        message:
            "split DIFF into operating point, bending dynamics and floor -> {output}"
        log:
            "results/logs/analyse_decomposition.log",
        benchmark:
            "results/benchmarks/analyse_decomposition.tsv"
        script:
            "../scripts/analyse_decomposition.py"


VARIANT_CASES = variant_cases()
VARIANT_RUN_CASES = (
    [config["analysis"]["variants"]["case"], *VARIANT_CASES] if VARIANT_CASES else []
)
"""Run case names of the model variants: the base case first, then ``{case}-{variant}``."""
VARIANT_RUNS = [f"results/dynamics/{c}/{m}.nc" for c in VARIANT_CASES for m in ("elastic", "elastic_qs")]
"""The variants' own runs (the base case's are the decomposition's or the harmonic cases')."""
VARIANTS = bool(VARIANT_CASES) and archive_holds(VARIANT_RUNS)
if VARIANT_CASES and not VARIANTS:
    from snakemake.logging import logger

    logger.warning(
        "use_archive=true: the archive holds no model-variant runs (analysis.variants); the report leaves "
        "its table out: rebuild the archive (rule build_archive) from a full run to include it"
    )

if VARIANTS:

    rule analyse_variants:
        input:
            elastic=stage_input([f"results/dynamics/{c}/elastic.nc" for c in VARIANT_RUN_CASES]),
            elastic_qs=stage_input([f"results/dynamics/{c}/elastic_qs.nc" for c in VARIANT_RUN_CASES]),
        output:
            "results/analysis/variants.nc",
        params:
            library=library_source("analyse_variants.py"),
            settings={**config["analysis"]["variants"], "channel": config["analysis"]["channel"]},
        message:
            "analyse the model variants -> {output}"
        log:
            "results/logs/analyse_variants.log",
        benchmark:
            "results/benchmarks/analyse_variants.tsv"
        script:
            "../scripts/analyse_variants.py"


rule plot_fig07_vertical_force:
    input:
        "results/analysis/harmonic.nc",
    output:
        report(
            "results/figures/fig07_vertical_force.png",
            caption="../report/fig07_vertical_force.rst",
            category="Study figures",
            subcategory="harmonic irregularity",
        ),
    params:
        library=library_source("plot_fig07_vertical_force.py"),
        cases=FIGURE_CASES,
        passing_periods=config["analysis"]["figures"]["passing_periods"],
    message:
        "figure 7, vertical wheel/rail force -> {output}"
    log:
        "results/logs/plot_fig07_vertical_force.log",
    benchmark:
        "results/benchmarks/plot_fig07_vertical_force.tsv"
    script:
        "../scripts/plot_fig07_vertical_force.py"


rule plot_fig08_force_psd:
    input:
        "results/analysis/harmonic.nc",
    output:
        report(
            "results/figures/fig08_force_psd.png",
            caption="../report/fig08_force_psd.rst",
            category="Study figures",
            subcategory="harmonic irregularity",
        ),
    params:
        library=library_source("plot_fig08_force_psd.py"),
        cases=FIGURE_CASES,
        max_frequency=config["analysis"]["figures"]["max_frequency"],
    message:
        "figure 8, PSD of the vertical force -> {output}"
    log:
        "results/logs/plot_fig08_force_psd.log",
    benchmark:
        "results/benchmarks/plot_fig08_force_psd.tsv"
    script:
        "../scripts/plot_fig08_force_psd.py"


rule plot_fig09_contact_position:
    input:
        rigid=stage_input(expand("results/dynamics/{case}/rigid.nc", case=FIGURE_CASES)),
        elastic=stage_input(expand("results/dynamics/{case}/elastic.nc", case=FIGURE_CASES)),
    output:
        report(
            "results/figures/fig09_contact_position.png",
            caption="../report/fig09_contact_position.rst",
            category="Study figures",
            subcategory="harmonic irregularity",
        ),
    params:
        library=library_source("plot_fig09_contact_position.py"),
        cases=FIGURE_CASES,
        wheelset=config["analysis"]["channel"]["wheelset"],
        passing_periods=config["analysis"]["figures"]["passing_periods"],
    message:
        "figure 9, contact position -> {output}"
    log:
        "results/logs/plot_fig09_contact_position.log",
    benchmark:
        "results/benchmarks/plot_fig09_contact_position.tsv"
    script:
        "../scripts/plot_fig09_contact_position.py"


rule plot_fig10_lateral_creepage:
    input:
        rigid=stage_input(f"results/dynamics/{CREEPAGE_CASE}/rigid.nc"),
        elastic=stage_input(f"results/dynamics/{CREEPAGE_CASE}/elastic.nc"),
    output:
        report(
            "results/figures/fig10_lateral_creepage.png",
            caption="../report/fig10_lateral_creepage.rst",
            category="Study figures",
            subcategory="harmonic irregularity",
        ),
    params:
        library=library_source("plot_fig10_lateral_creepage.py"),
        case=CREEPAGE_CASE,
        wheelset=config["analysis"]["channel"]["wheelset"],
        passing_periods=config["analysis"]["figures"]["passing_periods"],
    message:
        "figure 10, lateral creepage -> {output}"
    log:
        "results/logs/plot_fig10_lateral_creepage.log",
    benchmark:
        "results/benchmarks/plot_fig10_lateral_creepage.tsv"
    script:
        "../scripts/plot_fig10_lateral_creepage.py"


rule plot_fig11_white_noise_spectra:
    input:
        "results/analysis/white_noise.nc",
    output:
        report(
            "results/figures/fig11_white_noise_spectra.png",
            caption="../report/fig11_white_noise_spectra.rst",
            category="Study figures",
            subcategory="white noise",
        ),
    params:
        library=library_source("plot_fig11_white_noise_spectra.py"),
        max_frequency=config["analysis"]["figures"]["max_frequency"],
    message:
        "figure 11, white-noise force spectra -> {output}"
    log:
        "results/logs/plot_fig11_white_noise_spectra.log",
    benchmark:
        "results/benchmarks/plot_fig11_white_noise_spectra.tsv"
    script:
        "../scripts/plot_fig11_white_noise_spectra.py"


# Speed sweep (config "sweep"; cases sweep_v{speed} plus the resonance case) and figure 13. The
# inputs are functions so that a missing sweep in the archive only matters when figure 13 is asked for.
SWEEP_SETTINGS = {
    "cases": sweep_cases(),
    "resonance_case": analysis_cases([config["sweep"]["resonance_case"]], "sweep.resonance_case")[0],
    "channel": config["analysis"]["channel"],
}


rule analyse_sweep:
    input:
        unpack(sweep_inputs),
    output:
        "results/analysis/sweep.nc",
    params:
        library=library_source("analyse_sweep.py"),
        settings=SWEEP_SETTINGS,
    message:
        "analyse the speed sweep -> {output}"
    log:
        "results/logs/analyse_sweep.log",
    benchmark:
        "results/benchmarks/analyse_sweep.tsv"
    script:
        "../scripts/analyse_sweep.py"


rule plot_fig13_resonance_sweep:
    input:
        "results/analysis/sweep.nc",
    output:
        report(
            "results/figures/fig13_resonance_sweep.png",
            caption="../report/fig13_resonance_sweep.rst",
            category="Sweep",
        ),
    params:
        library=library_source("plot_fig13_resonance_sweep.py"),
    message:
        "figure 13, resonance speed sweep -> {output}"
    log:
        "results/logs/plot_fig13_resonance_sweep.log",
    benchmark:
        "results/benchmarks/plot_fig13_resonance_sweep.tsv"
    script:
        "../scripts/plot_fig13_resonance_sweep.py"
