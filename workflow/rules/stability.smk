# Linear stability of the vehicle: eigenvalues against speed on a rigid track, critical speed.


rule compute_stability:
    input:
        vehicle=parameter_file("vehicle"),
        contact=parameter_file("contact"),
        wheelset=parameter_file("wheelset"),
        track=parameter_file("track"),
        wheel=config["profiles"]["wheel"],
        rail=config["profiles"]["rail"],
    output:
        eigen="results/stability/eigen.nc",
        figure=report(
            "results/figures/stability_root_locus.png",
            caption="../report/stability_root_locus.rst",
            category="Vehicle",
            subcategory="stability",
        ),
    params:
        library=library_source("compute_stability.py"),
        settings=config.get("stability", {}),
        dynamics=config["dynamics"],
        contact_geometry=config["contact_geometry"],
    message:
        "linear stability of the vehicle against speed -> {output}"
    log:
        "results/logs/compute_stability.log",
    benchmark:
        "results/benchmarks/compute_stability.tsv"
    script:
        "../scripts/compute_stability.py"


# Nonlinear stability (config stability.nonlinear; without that block the rule is not requested):
# offset runs of the coupled model on a rigid perfect track with the configured contact, limit
# cycles against speed, the nonlinear critical speed and the equivalent conicity against amplitude.
NONLINEAR_STABILITY_DATASET = "results/stability/nonlinear.nc"
NONLINEAR_STABILITY = "nonlinear" in config.get("stability", {}) and archive_holds([NONLINEAR_STABILITY_DATASET])
"""Whether the nonlinear stability is computed and reported: with a ``stability.nonlinear`` block,
but with use_archive only from an archive that holds its dataset (one built before it; a warning
says so, and the report leaves its lines out)."""
if "nonlinear" in config.get("stability", {}) and not NONLINEAR_STABILITY:
    from snakemake.logging import logger

    logger.warning(
        "use_archive=true: the archive holds no nonlinear stability (results/stability/nonlinear.nc); the report "
        "leaves its lines out: rebuild the archive (rule build_archive) from a full run to include it"
    )


rule compute_nonlinear_stability:
    input:
        vehicle=parameter_file("vehicle"),
        contact=parameter_file("contact"),
        wheelset=parameter_file("wheelset"),
        track=parameter_file("track"),
        wheel=config["profiles"]["wheel"],
        rail=config["profiles"]["rail"],
        eigen="results/stability/eigen.nc",
        kernels=KERNELS,
    output:
        nonlinear="results/stability/nonlinear.nc",
        figure=report(
            "results/figures/stability_limit_cycles.png",
            caption="../report/stability_limit_cycles.rst",
            category="Vehicle",
            subcategory="stability",
        ),
    params:
        library=library_source("compute_nonlinear_stability.py"),
        settings=config.get("stability", {}).get("nonlinear", {}),
        linear={k: v for k, v in config.get("stability", {}).items() if k != "nonlinear"},
        dynamics=config["dynamics"],
    message:
        "nonlinear stability of the vehicle: offset runs against speed -> {output}"
    log:
        "results/logs/compute_nonlinear_stability.log",
    benchmark:
        "results/benchmarks/compute_nonlinear_stability.tsv"
    script:
        "../scripts/compute_nonlinear_stability.py"
