# Analysis of the coupled runs (RW rigid, EW elastic wheelset; DIFF = EW - RW) and figures 7-11.
# Settings come from config "analysis" through params, so a changed setting reruns only these rules.




HARMONIC_CASES = analysis_cases(config["analysis"]["harmonic"]["cases"], "analysis.harmonic.cases")
WHITE_NOISE_CASES = analysis_cases(config["analysis"]["white_noise"]["cases"], "analysis.white_noise.cases")
FIGURE_CASES = analysis_cases(config["analysis"]["figures"]["harmonic_cases"], "analysis.figures.harmonic_cases")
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


rule analyse_white_noise:
    input:
        **MODEL_DATA,
        rigid=stage_input(expand("results/dynamics/{case}/rigid.nc", case=WHITE_NOISE_CASES)),
        elastic=stage_input(expand("results/dynamics/{case}/elastic.nc", case=WHITE_NOISE_CASES)),
    output:
        "results/analysis/white_noise.nc",
    params:
        library=library_source("analyse_white_noise.py"),
        settings=analysis_settings("white_noise"),
    message:
        "analyse the white-noise runs -> {output}"
    log:
        "results/logs/analyse_white_noise.log",
    benchmark:
        "results/benchmarks/analyse_white_noise.tsv"
    script:
        "../scripts/analyse_white_noise.py"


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
