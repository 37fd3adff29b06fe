# Finite element modal stage: the calibrated wheelset, free-free wheelset modes and modes of the
# track carrying a bogie.

CALIBRATED_WHEELSET = "results/config/parameters/wheelset_calibrated.yaml"


rule calibrate_wheelset:
    input:
        wheelset=config["fem"]["wheelset"]["calibration"]["parameter_set"],
        references="workflow/config/references.bib",
    output:
        wheelset=CALIBRATED_WHEELSET,
        references="results/config/references.bib",
    params:
        library=library_source("calibrate_wheelset.py"),
        settings={
            **config["fem"]["wheelset"]["calibration"],
            "refinement": config["fem"]["wheelset"]["refinement"],
            "attachments": config["fem"]["wheelset"]["attachments"],
        },
    message:
        "calibrate the wheelset to the target first bending frequency -> {output.wheelset}"
    log:
        "results/logs/calibrate_wheelset.log",
    benchmark:
        "results/benchmarks/calibrate_wheelset.tsv"
    script:
        "../scripts/calibrate_wheelset.py"


rule compute_wheelset_modes:
    input:
        wheelset=parameter_file("wheelset"),
    output:
        "results/fem/wheelset_modes.nc",
    params:
        library=library_source("compute_wheelset_modes.py"),
        settings=config["fem"]["wheelset"],
    message:
        "FE modes of the free-free wheelset -> {output}"
    log:
        "results/logs/compute_wheelset_modes.log",
    benchmark:
        "results/benchmarks/compute_wheelset_modes.tsv"
    script:
        "../scripts/compute_wheelset_modes.py"


rule compute_track_modes:
    input:
        track=parameter_file("track"),
        vehicle=parameter_file("vehicle"),
        contact=parameter_file("contact"),
        wheelset=parameter_file("wheelset"),
        wheel=config["profiles"]["wheel"],
        rail=config["profiles"]["rail"],
    output:
        "results/fem/track_modes.nc",
    params:
        library=library_source("compute_track_modes.py"),
        settings=config["fem"]["track"],
    message:
        "FE modes of the track carrying a bogie -> {output}"
    log:
        "results/logs/compute_track_modes.log",
    benchmark:
        "results/benchmarks/compute_track_modes.tsv"
    script:
        "../scripts/compute_track_modes.py"


rule plot_fig03_wheelset_bending:
    input:
        stage_input("results/fem/wheelset_modes.nc"),
    output:
        report(
            "results/figures/fig03_wheelset_bending.png",
            caption="../report/fig03_wheelset_bending.rst",
            category="FE",
            subcategory="wheelset",
        ),
    params:
        library=library_source("plot_fig03_wheelset_bending.py"),
    message:
        "figure 3, wheelset bending modes -> {output}"
    log:
        "results/logs/plot_fig03_wheelset_bending.log",
    benchmark:
        "results/benchmarks/plot_fig03_wheelset_bending.tsv"
    script:
        "../scripts/plot_fig03_wheelset_bending.py"


rule plot_fig12_track_modes:
    input:
        stage_input("results/fem/track_modes.nc"),
    output:
        report(
            "results/figures/fig12_track_modes.png",
            caption="../report/fig12_track_modes.rst",
            category="FE",
            subcategory="track with bogie",
        ),
    params:
        library=library_source("plot_fig12_track_modes.py"),
    message:
        "figure 12, track-with-bogie modes -> {output}"
    log:
        "results/logs/plot_fig12_track_modes.log",
    benchmark:
        "results/benchmarks/plot_fig12_track_modes.tsv"
    script:
        "../scripts/plot_fig12_track_modes.py"
