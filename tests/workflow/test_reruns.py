"""What Snakemake schedules: a changed analysis setting reruns only the analysis, figure and report
rules; a changed dynamics setting reruns the simulations; the SLURM profile dry-runs.

The results tree is a copy of the repository in a temporary folder with every output present as
an empty file, registered by ``snakemake --touch --forceall`` (which records Snakemake's
metadata: the params, code and input of each job, so that the params trigger can fire).
"""

import importlib.util
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPOSITORY = Path(__file__).resolve().parents[2]
TARGETS = ("all", "results/report.md")
DOCUMENTED_WHEELSET = "workflow/config/parameters/wheelset_crh3_assumed.yaml"
"""The documented 92.7 Hz wheelset set (no calibration rule upstream)."""
COMPUTE = re.compile(r"^(compute_\w+|simulate_\w+)$")


def workflow_copy(destination):
    """Copy the repository's tracked and untracked-but-not-ignored files to ``destination`` (symbolic
    links as links)."""
    listed = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
        cwd=REPOSITORY,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    for name in filter(None, listed.split("\0")):
        source = REPOSITORY / name
        if source.is_symlink():  # profiles -> workflow/profiles and the links of .test/, kept as links
            (destination / name).parent.mkdir(parents=True, exist_ok=True)
            (destination / name).symlink_to(source.readlink())
        elif source.is_file():
            (destination / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, destination / name)
    return destination


def snakemake(root, *args, targets=TARGETS):
    """Run Snakemake in ``root`` on ``targets`` (given first: ``--quiet`` takes several values)."""
    command = [sys.executable, "-m", "snakemake", *targets, *args]
    return subprocess.run(command, cwd=root, capture_output=True, text=True)


def scheduled(run):
    """``{rule: count}`` from the job-stats table of a dry run."""
    assert run.returncode == 0, run.stdout + run.stderr
    jobs = {}
    for line in run.stdout.splitlines():
        m = re.match(r"^(\w+)\s+(\d+)$", line.strip())
        if m and m.group(1) != "total":
            jobs[m.group(1)] = int(m.group(2))
    return jobs


def scheduled_runs(jobs, config):
    """Coupled runs under results/dynamics/ (the sensitivity's aside) that the jobs of a dry run
    make: one per job of simulate_coupled, several per job of a series rule
    (workflow/rules/dynamics.smk)."""
    per_job = {
        "simulate_coupled": 1,
        "simulate_case_models": 5,  # rigid, elastic, elastic_qs and the stiff pair
        "simulate_realisations": len(config["analysis"]["white_noise"]["ensemble"]["seeds"]),
        "simulate_sweep": len(config["sweep"]["speeds_kmh"]),
        "simulate_variants": len(config["analysis"]["variants"]["variants"]),
    }
    return sum(jobs.get(rule, 0) * runs for rule, runs in per_job.items())


def study_runs(config):
    """The study's coupled runs: RW and EW of every case, sweep speed and further white-noise
    realisation, EW-qs and the stiff pair of the decomposition cases, EW and EW-qs of each model
    variant."""
    white_noise = config["analysis"]["white_noise"]
    realisations = len(white_noise["cases"]) * (len(white_noise["ensemble"]["seeds"]) - 1)
    return (
        2 * (len(config["cases"]) + len(config["sweep"]["speeds_kmh"]) + realisations)
        + 3 * len(config["analysis"]["decomposition"]["cases"])
        + 2 * len(config["analysis"]["variants"]["variants"])
    )


def assert_series_jobs(jobs, config):
    """Every run of the study is a job of a series rule: one per decomposition case, per
    white-noise case and model, per model of the sweep and of the variants; none of
    simulate_coupled."""
    assert jobs.get("simulate_case_models") == len(config["analysis"]["decomposition"]["cases"]), jobs
    assert jobs.get("simulate_realisations") == 2 * len(config["analysis"]["white_noise"]["cases"]), jobs
    assert jobs.get("simulate_sweep") == 2 and jobs.get("simulate_variants") == 2, jobs
    assert "simulate_coupled" not in jobs, jobs


@pytest.fixture(scope="module")
def touched(tmp_path_factory):
    """A workflow copy whose outputs all exist and are up to date with recorded metadata."""
    root = workflow_copy(tmp_path_factory.mktemp("workflow"))
    summary = snakemake(root, "--summary")
    assert summary.returncode == 0, summary.stderr
    outputs = [line.split("\t")[0] for line in summary.stdout.splitlines()[1:] if line.strip()]
    assert any(o.startswith("results/dynamics/") for o in outputs), summary.stdout
    for name in outputs:
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).touch()
    run = snakemake(root, "--touch", "--forceall", "--cores", "1", "--quiet")
    assert run.returncode == 0, run.stderr
    assert scheduled(snakemake(root, "-n", "--quiet", "rules")) == {}  # all up to date
    return root


def with_override(root, tmp_path, text):
    path = tmp_path / "override.yaml"
    path.write_text(text)
    return snakemake(root, "-n", "--quiet", "rules", "--configfile", str(path))


def test_psd_segment_length_reruns_only_analysis_figures_and_report(touched, tmp_path):
    jobs = scheduled(with_override(touched, tmp_path, "analysis:\n  harmonic:\n    psd: {segment_duration: 0.25}\n"))
    assert not [rule for rule in jobs if COMPUTE.match(rule)], jobs
    # the harmonic analysis (params changed), the figures drawn from it and the report
    assert {"analyse_harmonic", "plot_fig07_vertical_force", "plot_fig08_force_psd", "build_report"} <= set(jobs)
    assert "analyse_white_noise" not in jobs and "plot_fig09_contact_position" not in jobs


def test_dynamics_setting_reruns_the_simulations(touched, tmp_path):
    # the converse: the output step is a param of every run (study cases and speed sweep,
    # rigid and elastic)
    config = yaml.safe_load((REPOSITORY / "workflow" / "config" / "config.yaml").read_text())
    jobs = scheduled(with_override(touched, tmp_path, "dynamics:\n  output_step: 5.0e-4\n"))
    assert scheduled_runs(jobs, config) == study_runs(config) and "compute_wheelset_modes" not in jobs
    assert_series_jobs(jobs, config)
    assert {"analyse_harmonic", "analyse_white_noise", "build_report"} <= set(jobs)


def test_mtime_trigger_alone_ignores_a_params_change(touched, tmp_path):
    path = tmp_path / "override.yaml"
    path.write_text("analysis:\n  harmonic:\n    psd: {segment_duration: 0.25}\n")
    run = snakemake(touched, "-n", "--quiet", "rules", "--rerun-triggers", "mtime", "--configfile", str(path))
    assert scheduled(run) == {}


@pytest.mark.skipif(
    importlib.util.find_spec("snakemake_executor_plugin_slurm") is None,
    reason="snakemake-executor-plugin-slurm not installed (pip install -r environment.txt)",
)
def test_slurm_profile_dry_run(tmp_path):
    root = workflow_copy(tmp_path)
    # a rule's message: takes the place of Snakemake's job block, which lists the resources: drop
    # the messages in the copy to read them
    for rules in (root / "workflow" / "rules").glob("*.smk"):
        rules.write_text(re.sub(r"\n +message:\n +\"[^\n]*\"", "", rules.read_text()))
    run = snakemake(root, "-n", "--profile", "workflow/profiles/slurm")
    assert "workflow specific profile profiles/default" in run.stderr  # both profiles apply
    assert run.returncode == 0, run.stdout + run.stderr
    blocks = run.stdout.split("\nrule ")
    profile = yaml.safe_load((root / "workflow/profiles/slurm/config.yaml").read_text())
    for rule in (
        "compile_kernels",
        "simulate_case_models",
        "simulate_realisations",
        "simulate_sweep",
        "simulate_variants",
    ):
        simulate = next(b for b in blocks if b.startswith(f"{rule}:"))
        wanted = profile["set-resources"][rule]
        assert f"mem_mb={wanted['mem_mb']}," in simulate and f"runtime={wanted['runtime']}," in simulate, rule
        assert "cpus_per_task=1" in simulate
    plot = next(b for b in blocks if b.startswith("plot_fig03_wheelset_bending:"))
    default = profile["default-resources"]
    assert f"mem_mb={default['mem_mb']}," in plot and f"runtime={default['runtime']}," in plot
    assert wanted != {k: default[k] for k in wanted}  # the rule's own resources are seen, not the defaults


@pytest.fixture
def edited(touched):
    """Append a comment line to a library module of the workflow copy; restore it afterwards."""
    originals = {}

    def edit(relative):
        path = touched / relative
        originals[path] = path.read_bytes()
        path.write_bytes(originals[path] + b"# edited\n")

    yield edit
    for path, content in originals.items():
        path.write_bytes(content)


def test_track_library_edit_reruns_the_simulations_not_the_fe_stage(touched, edited):
    config = yaml.safe_load((REPOSITORY / "workflow" / "config" / "config.yaml").read_text())
    edited("dynamics/track/model.py")
    jobs = scheduled(snakemake(touched, "-n", "--quiet", "rules"))
    assert scheduled_runs(jobs, config) == study_runs(config)
    assert_series_jobs(jobs, config)
    assert jobs.get("simulate_sensitivity") == 1  # the EW runs of the sensitivity, one job
    assert jobs.get("compute_track_receptance") == 1  # the receptance is of the same track model
    fe = {"compute_wheelset_modes", "compute_sensitivity_wheelset_modes", "compute_track_modes"}
    assert not {*fe, "compute_contact_geometry"} & set(jobs), jobs
    assert {"analyse_harmonic", "analyse_white_noise", "analyse_sweep", "analyse_sensitivity", "build_report"} <= set(
        jobs
    )


def test_wheelset_fe_edit_reruns_the_fe_rules_and_what_follows(touched, edited):
    edited("fem/wheelset.py")
    jobs = scheduled(snakemake(touched, "-n", "--quiet", "rules"))
    # the calibration solves the FE model: the calibrated set, and so every rule reading it (the
    # track-with-bogie modes take the rolling-circle position from it, every run the set)
    assert jobs.get("calibrate_wheelset") == 1 and jobs.get("compute_wheelset_modes") == 1
    assert jobs.get("compute_sensitivity_wheelset_modes") == 1 and jobs.get("simulate_sensitivity", 0) > 0
    assert {"plot_fig03_wheelset_bending", "analyse_harmonic", "build_report", "compute_track_modes"} <= set(jobs)
    assert jobs.get("simulate_case_models", 0) > 0
    assert not {"compute_contact_geometry", "compute_track_receptance"} & set(jobs), jobs


def test_analysis_library_edit_reruns_only_analysis_figures_and_report(touched, edited):
    edited("analysis/spectra.py")
    jobs = scheduled(snakemake(touched, "-n", "--quiet", "rules"))
    assert not [rule for rule in jobs if COMPUTE.match(rule)], jobs
    assert {"analyse_harmonic", "analyse_white_noise", "analyse_sweep", "build_report"} <= set(jobs)


def test_irregularity_file_is_an_input_of_its_run(tmp_path):
    # a case with a file irregularity: editing the file's contents reruns that run
    root = workflow_copy(tmp_path / "workflow")
    (root / "irregularity.txt").write_text("".join(f"{s} 0 0 0 0\n" for s in range(0, 400, 2)))
    override = tmp_path / "override.yaml"
    # wheelset_mass: vehicle, as the shipped cases: the rigid run does not read the FE modes
    override.write_text(
        f"parameters: {{wheelset: {DOCUMENTED_WHEELSET}}}\n"
        "cases:\n  file_v300:\n    speed_kmh: 300.0\n    duration: 1.0\n"
        "    wheelset_mass: vehicle\n"
        "    excitation: {type: file, path: irregularity.txt}\n"
    )
    target, config = ("results/dynamics/file_v300/rigid.nc",), ("--configfile", str(override))
    made = (*target, "results/kernels/compiled.txt")  # the run, and the kernels it waits for (compile_kernels)
    for path in made:
        (root / path).parent.mkdir(parents=True, exist_ok=True)
        (root / path).touch()
    assert snakemake(root, "--touch", "--cores", "1", "--quiet", *config, targets=made).returncode == 0
    assert scheduled(snakemake(root, "-n", "--quiet", "rules", *config, targets=target)) == {}
    with (root / "irregularity.txt").open("a") as f:
        f.write("400 1e-5 1e-5 0 0\n")
    jobs = scheduled(snakemake(root, "-n", "--quiet", "rules", *config, targets=target))
    assert jobs == {"simulate_coupled": 1}


@pytest.mark.parametrize(
    "source, needs_modes", [("", True), ("    wheelset_mass: fe\n", True), ("    wheelset_mass: vehicle\n", False)]
)
def test_rigid_run_taking_the_fe_wheelset_mass_reads_the_wheelset_modes(tmp_path, source, needs_modes):
    # a case takes the rigid-body wheelset from the FE dataset unless it says wheelset_mass:
    # vehicle (dynamics.simulate.wheelset_rigid_body): its rigid run then needs the modes too
    root = workflow_copy(tmp_path / "workflow")
    override = tmp_path / "override.yaml"
    override.write_text(
        f"parameters: {{wheelset: {DOCUMENTED_WHEELSET}}}\n"
        "cases:\n  mass_v300:\n    speed_kmh: 300.0\n    duration: 1.0\n"
        + source
        + "    excitation: {type: harmonic, wavelength: 1.18, amplitude: 5.0e-5}\n"
    )
    jobs = scheduled(
        snakemake(
            root,
            "-n",
            "--quiet",
            "rules",
            "--configfile",
            str(override),
            targets=("results/dynamics/mass_v300/rigid.nc",),
        )
    )
    # in the fresh copy the run waits for the kernels too (compile_kernels)
    expected = {"compile_kernels": 1, "simulate_coupled": 1}
    assert jobs == ({**expected, "compute_wheelset_modes": 1} if needs_modes else expected)
