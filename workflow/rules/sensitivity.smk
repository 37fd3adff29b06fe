# Sensitivity to the wheelset (config "sensitivity"): the harmonic cases with the elastic wheelset
# of another wheelset set (the documented 92.7 Hz one), analysed against the study's RW runs.

SENSITIVITY_FE = "results/fem/wheelset_sensitivity/wheelset_modes.nc"
SENSITIVITY_RUN = "results/dynamics/wheelset_sensitivity/{case}/elastic.nc"
SENSITIVITY_CASES = sensitivity_cases()
SENSITIVITY_OUTPUTS = [SENSITIVITY_FE, *expand(SENSITIVITY_RUN, case=SENSITIVITY_CASES)] if SENSITIVITY_CASES else []
"""The sensitivity's FE modes and EW runs; none without config ``sensitivity``."""


if SENSITIVITY_CASES:

    rule compute_sensitivity_wheelset_modes:
        input:
            wheelset=config["sensitivity"]["wheelset"],
        output:
            SENSITIVITY_FE,
        params:
            library=library_source("compute_wheelset_modes.py"),
            settings=config["fem"]["wheelset"],
        message:
            "free-free modes of the sensitivity's wheelset set -> {output}"
        log:
            "results/logs/compute_sensitivity_wheelset_modes.log",
        benchmark:
            "results/benchmarks/compute_sensitivity_wheelset_modes.tsv"
        script:
            "../scripts/compute_wheelset_modes.py"


    rule simulate_sensitivity:
        input:
            unpack(
                lambda wildcards: series_inputs(
                    [(case, "elastic") for case in SENSITIVITY_CASES], sensitivity_simulation_inputs
                )
            ),
            kernels=KERNELS,
        output:
            expand(SENSITIVITY_RUN, case=SENSITIVITY_CASES),
        params:
            library=library_source("simulate_coupled.py"),
            runs=[run_entry(case, "elastic", sensitivity_simulation_inputs) for case in SENSITIVITY_CASES],
            settings=SIMULATION_SETTINGS,
        message:
            "simulate the sensitivity's cases with its elastic wheelset, one after the other (progress: tail -f {log})"
        log:
            "results/logs/simulate_sensitivity.log",
        benchmark:
            "results/benchmarks/simulate_sensitivity.tsv"
        script:
            "../scripts/simulate_coupled.py"


    rule analyse_sensitivity:
        input:
            **{**MODEL_DATA, "wheelset_modes": stage_input(SENSITIVITY_FE)},
            rigid=stage_input(expand("results/dynamics/{case}/rigid.nc", case=SENSITIVITY_CASES)),
            elastic=stage_input(expand(SENSITIVITY_RUN, case=SENSITIVITY_CASES)),
        output:
            "results/analysis/wheelset_sensitivity.nc",
        params:
            library=library_source("analyse_harmonic.py"),
            settings={**analysis_settings("harmonic"), "cases": SENSITIVITY_CASES},
        message:
            "analyse the wheelset sensitivity -> {output}"
        log:
            "results/logs/analyse_sensitivity.log",
        benchmark:
            "results/benchmarks/analyse_sensitivity.tsv"
        script:
            "../scripts/analyse_harmonic.py"
