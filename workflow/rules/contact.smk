# Wheel/rail contact geometry of the configured wheel and rail profiles.


rule compute_contact_geometry:
    input:
        wheel=config["profiles"]["wheel"],
        rail=config["profiles"]["rail"],
        contact=parameter_file("contact"),
    output:
        "results/contact/geometry.nc",
    params:
        library=library_source("compute_contact_geometry.py"),
        settings=config["contact_geometry"],
    message:
        "wheel/rail contact geometry -> {output}"
    log:
        "results/logs/compute_contact_geometry.log",
    benchmark:
        "results/benchmarks/compute_contact_geometry.tsv"
    script:
        "../scripts/compute_contact_geometry.py"


rule plot_contact_geometry:
    input:
        geometry=stage_input("results/contact/geometry.nc"),
        wheel=config["profiles"]["wheel"],
        rail=config["profiles"]["rail"],
    output:
        report(
            "results/figures/contact_geometry.png",
            caption="../report/contact_geometry.rst",
            category="Contact",
        ),
    params:
        library=library_source("plot_contact_geometry.py"),
    message:
        "contact geometry figure -> {output}"
    log:
        "results/logs/plot_contact_geometry.log",
    benchmark:
        "results/benchmarks/plot_contact_geometry.tsv"
    script:
        "../scripts/plot_contact_geometry.py"
