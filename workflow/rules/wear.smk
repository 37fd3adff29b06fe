# Polygonal wear of the wheels (config wear): per wear case, blocks of iterations of the wear loop
# (rule wear_block, one block per job, each resuming from the block before), joined into
# results/wear/{case}/polygon.nc; analyse_wear draws the growth rates. `snakemake wear` makes them.

WEAR_SETTINGS = {key: value for key, value in config.get("wear", {}).items() if key != "cases"}
"""Config ``wear`` without its cases: a block's settings (adding a case reruns no other case)."""
WEAR_CASES = list(config.get("wear", {}).get("cases", {}))
WEAR_POLYGONS = expand("results/wear/{case}/polygon.nc", case=WEAR_CASES)
WEAR = bool(WEAR_CASES) and archive_holds(WEAR_POLYGONS)
"""Whether the wear loop is run and reported: with wear cases, but with use_archive only from an
archive that holds their polygon datasets."""
WEAR_FIGURES = [
    "results/figures/wear_growth_rate.png",
    "results/figures/wear_waterfall.png",
    "results/figures/wear_constant_frequency.png",
]
if WEAR_CASES and not WEAR:
    from snakemake.logging import logger

    logger.warning(
        "use_archive=true: the archive holds no wear loop (results/wear/*/polygon.nc); the report leaves its "
        "section out: rebuild the archive (rule build_archive) from a full run to include it"
    )


rule wear_block:
    input:
        unpack(wear_block_inputs),
        kernels=KERNELS,
    output:
        "results/wear/{case}/blocks/{block}.nc",
    wildcard_constraints:
        case="[^/]+",
        block=r"\d+",
    params:
        library=library_source("wear_block.py"),
        case=wear_case,
        wear=WEAR_SETTINGS,
        dynamics=config["dynamics"],
    message:
        "wear loop of case {wildcards.case}, block {wildcards.block}"
    log:
        "results/logs/wear_block/{case}/{block}.log",
    benchmark:
        "results/benchmarks/wear_block/{case}/{block}.tsv"
    script:
        "../scripts/wear_block.py"


rule join_wear_blocks:
    input:
        lambda wildcards: wear_blocks(wildcards.case),
    output:
        "results/wear/{case}/polygon.nc",
    wildcard_constraints:
        case="[^/]+",
    params:
        library=library_source("join_wear_blocks.py"),
    message:
        "join the wear blocks of case {wildcards.case} -> {output}"
    log:
        "results/logs/join_wear_blocks/{case}.log",
    script:
        "../scripts/join_wear_blocks.py"


rule analyse_wear:
    input:
        **MODEL_DATA,
        polygons=stage_input(WEAR_POLYGONS) if WEAR else [],
    output:
        "results/analysis/wear.nc",
    params:
        library=library_source("analyse_wear.py"),
        cases=config.get("wear", {}).get("cases", {}),
        comparisons=config["analysis"].get("wear", {}),
        position=config["analysis"]["receptance_position"],
    message:
        "growth rates of the wheel polygons -> {output}"
    log:
        "results/logs/analyse_wear.log",
    script:
        "../scripts/analyse_wear.py"


rule plot_wear:
    input:
        "results/analysis/wear.nc",
    output:
        growth=report(WEAR_FIGURES[0], caption="../report/wear_growth_rate.rst", category="Wear"),
        waterfall=report(WEAR_FIGURES[1], caption="../report/wear_waterfall.rst", category="Wear"),
        constant_frequency=report(WEAR_FIGURES[2], caption="../report/wear_constant_frequency.rst", category="Wear"),
    params:
        library=library_source("plot_wear.py"),
        comparisons=config["analysis"].get("wear", {}),
    message:
        "wear figures -> {output}"
    log:
        "results/logs/plot_wear.log",
    script:
        "../scripts/plot_wear.py"


rule wear:
    input:
        *(["results/analysis/wear.nc", *WEAR_FIGURES] if WEAR else []),
    message:
        "the wear loop's cases, their analysis and figures are up to date"
