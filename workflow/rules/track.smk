# Ballasted track model of the time-domain dynamics: vertical point receptance.


rule compute_track_receptance:
    input:
        track=parameter_file("track"),
    output:
        "results/track/receptance.nc",
    params:
        library=library_source("compute_track_receptance.py"),
        settings=config["track"]["receptance"],
    message:
        "track point receptance -> {output}"
    log:
        "results/logs/compute_track_receptance.log",
    benchmark:
        "results/benchmarks/compute_track_receptance.tsv"
    script:
        "../scripts/compute_track_receptance.py"


rule plot_track_receptance:
    input:
        stage_input("results/track/receptance.nc"),
    output:
        report(
            "results/figures/track_receptance.png",
            caption="../report/track_receptance.rst",
            category="Track",
        ),
    params:
        library=library_source("plot_track_receptance.py"),
    message:
        "track receptance figure -> {output}"
    log:
        "results/logs/plot_track_receptance.log",
    benchmark:
        "results/benchmarks/plot_track_receptance.tsv"
    script:
        "../scripts/plot_track_receptance.py"
