# Coupled vehicle/track simulations: one run per case and wheelset model (rigid or elastic).


rule simulate_coupled:
    input:
        unpack(simulation_inputs),
    output:
        "results/dynamics/{case}/{model}.nc",
    wildcard_constraints:
        case="[^/]+",
        model="rigid|elastic|elastic_qs|elastic_stiff|elastic_stiff_qs",  # dynamics.simulate.WHEELSET_MODELS
    params:
        library=library_source("simulate_coupled.py"),
        case=case_config,
        settings=config["dynamics"],
    message:
        "simulate case {wildcards.case}, {wildcards.model} wheelsets (progress: tail -f {log})"
    log:
        "results/logs/simulate_coupled/{case}/{model}.log",
    benchmark:
        "results/benchmarks/simulate_coupled/{case}/{model}.tsv"
    script:
        "../scripts/simulate_coupled.py"
