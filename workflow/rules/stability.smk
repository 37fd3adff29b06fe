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
