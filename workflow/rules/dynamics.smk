# Coupled vehicle/track simulations: one run per case and wheelset model (rigid, elastic, and the
# decomposition's elastic_qs and stiff pair), results/dynamics/{case}/{model}.nc.
#
# Rule simulate_coupled makes one run per job. The series rules make the runs the reproduction
# asks for several to a job, one after the other in one process (Python, the compiled kernels and
# the wheelset modes are loaded once: about 2 s less per run), each file as a job of
# simulate_coupled would write it (its own inputs, settings and provenance):
#   simulate_case_models    the five models of a decomposition case (analysis.decomposition)
#   simulate_realisations   a white-noise ensemble's realisations, per model (analysis.white_noise)
#   simulate_sweep          the speed sweep, per model (sweep)
#   simulate_variants       the model variants, per model (analysis.variants)
#   simulate_sensitivity    the wheelset sensitivity's EW runs (sensitivity.smk)
# Where a series rule makes a file, it takes precedence over simulate_coupled (the rule order at
# the end); any other run, e.g. of a case added to config cases alone, is a job of
# simulate_coupled. Their helpers: common.smk.
#
# Every rule that steps the coupled model (here, the wear blocks, the nonlinear stability) takes the
# output of compile_kernels (KERNELS) as an input: it compiles the numba kernels into their cache
# once, beside the FE stage, so that the first jobs do not each compile them. Its inputs, settings
# and library are those of the runs, so it reruns where they rerun; an edit of its own script
# reruns them too.


rule compile_kernels:
    input:
        vehicle=parameter_file("vehicle"),
        track=parameter_file("track"),
        contact=parameter_file("contact"),
        # any wheelset set serves (the kernels do not depend on its values): the documented set
        # the calibration starts from, which the pipeline does not compute first
        wheelset=config["fem"]["wheelset"]["calibration"]["parameter_set"],
        wheel=config["profiles"]["wheel"],
        rail=config["profiles"]["rail"],
    output:
        KERNELS,
    params:
        library=library_source("compile_kernels.py"),
        settings=SIMULATION_SETTINGS,
    priority: 50  # first: every run waits for it
    message:
        "compile the time loop's kernels into their cache -> {output}"
    log:
        "results/logs/compile_kernels.log",
    benchmark:
        "results/benchmarks/compile_kernels.tsv"
    script:
        "../scripts/compile_kernels.py"


rule simulate_coupled:
    input:
        unpack(simulation_inputs),
        kernels=KERNELS,
    output:
        "results/dynamics/{case}/{model}.nc",
    wildcard_constraints:
        case="[^/]+",
        model="rigid|elastic|elastic_qs|elastic_stiff|elastic_stiff_qs",  # dynamics.simulate.WHEELSET_MODELS
    params:
        library=library_source("simulate_coupled.py"),
        runs=lambda wildcards: [run_entry(wildcards.case, wildcards.model)],
        settings=SIMULATION_SETTINGS,
    message:
        "simulate case {wildcards.case}, {wildcards.model} wheelsets (progress: tail -f {log})"
    log:
        "results/logs/simulate_coupled/{case}/{model}.log",
    benchmark:
        "results/benchmarks/simulate_coupled/{case}/{model}.tsv"
    script:
        "../scripts/simulate_coupled.py"


if DECOMPOSITION_CASES:

    rule simulate_case_models:
        input:
            unpack(lambda wildcards: series_inputs([(wildcards.case, m) for m in DECOMPOSITION_MODELS])),
            kernels=KERNELS,
        output:
            expand("results/dynamics/{{case}}/{model}.nc", model=DECOMPOSITION_MODELS),
        wildcard_constraints:
            case=alternatives(DECOMPOSITION_CASES),
        params:
            library=library_source("simulate_coupled.py"),
            runs=lambda wildcards: [run_entry(wildcards.case, m) for m in DECOMPOSITION_MODELS],
            settings=SIMULATION_SETTINGS,
        message:
            "simulate case {wildcards.case}, its five wheelset models in turn (progress: tail -f {log})"
        log:
            "results/logs/simulate_case_models/{case}.log",
        benchmark:
            "results/benchmarks/simulate_case_models/{case}.tsv"
        script:
            "../scripts/simulate_coupled.py"


if ENSEMBLE_CASES:

    rule simulate_realisations:
        input:
            unpack(lambda wildcards: series_inputs([(run, wildcards.model) for run in realisation_runs(wildcards.case)])),
            kernels=KERNELS,
        output:
            "results/dynamics/{case}/{model}.nc",
            *(
                f"results/dynamics/{{case}}{REALISATION_SEPARATOR}{seed}/{{model}}.nc"
                for seed in config["analysis"]["white_noise"]["ensemble"]["seeds"][1:]
            ),
        wildcard_constraints:
            case=alternatives(ENSEMBLE_CASES),
            model="rigid|elastic",
        params:
            library=library_source("simulate_coupled.py"),
            runs=lambda wildcards: [run_entry(run, wildcards.model) for run in realisation_runs(wildcards.case)],
            settings=SIMULATION_SETTINGS,
        message:
            "simulate the realisations of case {wildcards.case}, {wildcards.model} wheelsets, in turn (progress: tail -f {log})"
        log:
            "results/logs/simulate_realisations/{case}/{model}.log",
        benchmark:
            "results/benchmarks/simulate_realisations/{case}/{model}.tsv"
        script:
            "../scripts/simulate_coupled.py"


if sweep_cases():

    rule simulate_sweep:
        input:
            unpack(lambda wildcards: series_inputs([(case, wildcards.model) for case in sweep_cases()])),
            kernels=KERNELS,
        output:
            expand("results/dynamics/{case}/{{model}}.nc", case=sweep_cases()),
        wildcard_constraints:
            model="rigid|elastic",
        params:
            library=library_source("simulate_coupled.py"),
            runs=lambda wildcards: [run_entry(case, wildcards.model) for case in sweep_cases()],
            settings=SIMULATION_SETTINGS,
        message:
            "simulate the speed sweep, {wildcards.model} wheelsets, speed by speed (progress: tail -f {log})"
        log:
            "results/logs/simulate_sweep/{model}.log",
        benchmark:
            "results/benchmarks/simulate_sweep/{model}.tsv"
        script:
            "../scripts/simulate_coupled.py"


if variant_cases():

    rule simulate_variants:
        input:
            unpack(lambda wildcards: series_inputs([(case, wildcards.model) for case in variant_cases()])),
            kernels=KERNELS,
        output:
            expand("results/dynamics/{case}/{{model}}.nc", case=list(variant_cases())),
        wildcard_constraints:
            model="elastic|elastic_qs",
        params:
            library=library_source("simulate_coupled.py"),
            runs=lambda wildcards: [run_entry(case, wildcards.model) for case in variant_cases()],
            settings=SIMULATION_SETTINGS,
        message:
            "simulate the model variants, {wildcards.model} wheelsets, one after the other (progress: tail -f {log})"
        log:
            "results/logs/simulate_variants/{model}.log",
        benchmark:
            "results/benchmarks/simulate_variants/{model}.tsv"
        script:
            "../scripts/simulate_coupled.py"


# the series rules of this config first, simulate_coupled last (a ruleorder directive cannot
# name a rule the config leaves out)
workflow.ruleorder(
    *(
        name
        for name, present in (
            ("simulate_case_models", DECOMPOSITION_CASES),
            ("simulate_realisations", ENSEMBLE_CASES),
            ("simulate_sweep", sweep_cases()),
            ("simulate_variants", variant_cases()),
        )
        if present
    ),
    "simulate_coupled",
)
