# Reproduction report: the study's quantitative statements against this pipeline, the figures and
# the parameter sets (results/report.md and results/report.html); results/README.md, the datasets
# of the results tree with their variables and the rules that made them.

REPORT_CASES = analysis_cases(config["analysis"]["harmonic"]["cases"], "analysis.harmonic.cases")
REPORT_FIGURES = [
    "fig03_wheelset_bending", "fig07_vertical_force", "fig08_force_psd", "fig09_contact_position",
    "fig10_lateral_creepage", "fig11_white_noise_spectra", "fig12_track_modes", "contact_geometry",
    "track_receptance",
]


rule build_report:
    input:
        harmonic="results/analysis/harmonic.nc",
        white_noise="results/analysis/white_noise.nc",
        **({"decomposition": "results/analysis/decomposition.nc"} if DECOMPOSITION else {}),
        **({"variants": "results/analysis/variants.nc"} if VARIANTS else {}),
        **({"nonlinear_stability": stage_input(NONLINEAR_STABILITY_DATASET)} if NONLINEAR_STABILITY else {}),
        **({"wear": "results/analysis/wear.nc"} if WEAR else {}),
        wheelset_modes=stage_input("results/fem/wheelset_modes.nc"),
        track_modes=stage_input("results/fem/track_modes.nc"),
        rigid=stage_input(expand("results/dynamics/{case}/rigid.nc", case=REPORT_CASES)),
        elastic=stage_input(expand("results/dynamics/{case}/elastic.nc", case=REPORT_CASES)),
        figures=[*expand("results/figures/{name}.png", name=REPORT_FIGURES), *(WEAR_FIGURES if WEAR else [])],
        wheelset=parameter_file("wheelset"),
        vehicle=parameter_file("vehicle"),
        track=parameter_file("track"),
        contact=parameter_file("contact"),
        **(
            {
                "sensitivity": "results/analysis/wheelset_sensitivity.nc",
                "sensitivity_wheelset": config["sensitivity"]["wheelset"],
            }
            if SENSITIVITY_CASES
            else {}
        ),
    output:
        markdown="results/report.md",
        html="results/report.html",
    params:
        library=library_source("build_report.py"),
        cases=REPORT_CASES,
        settings={
            **config["report"],
            "report": config["report"],
            "sensitivity": config.get("sensitivity"),
            "wheelset": config["analysis"]["channel"]["wheelset"],
            "passing_periods": config["analysis"]["figures"]["passing_periods"],
        },
        config={key: value for key, value in config.items() if key != "use_archive"},
    message:
        "reproduction report -> {output.markdown}, {output.html}"
    log:
        "results/logs/build_report.log",
    benchmark:
        "results/benchmarks/build_report.tsv"
    script:
        "../scripts/build_report.py"


DESCRIBED_FIGURES = [*REPORT_FIGURES, "fig13_resonance_sweep"]
"""Figures results/README.md lists, each drawn by rule plot_<name> with its data beside it."""


rule describe_results:
    input:
        unpack(result_datasets),
        figures=expand("results/figures/{name}.png", name=DESCRIBED_FIGURES),
    output:
        "results/README.md",
    params:
        library=library_source("describe_results.py"),
        figure_rules=expand("plot_{name}", name=DESCRIBED_FIGURES),  # in the order of input.figures
    message:
        "description of the datasets -> {output}"
    log:
        "results/logs/describe_results.log",
    benchmark:
        "results/benchmarks/describe_results.tsv"
    script:
        "../scripts/describe_results.py"
