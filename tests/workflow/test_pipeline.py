"""The Snakemake pipeline: the config validates, the DAG builds, the lint finds only the accepted note."""

import re
import subprocess
import sys
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[2]


def snakemake(*args):
    return subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=REPOSITORY, capture_output=True, text=True)


def test_dry_run_lists_every_rule_of_the_full_pipeline(tmp_path):
    # A dry run against an empty results tree must schedule each stage once.
    run = snakemake("-n", "--forceall", "--quiet", "rules")
    assert run.returncode == 0, run.stderr + run.stdout
    for rule in (
        "compute_wheelset_modes",
        "compute_track_modes",
        "plot_fig03_wheelset_bending",
        "plot_fig12_track_modes",
        "compute_contact_geometry",
        "plot_contact_geometry",
        "compute_track_receptance",
        "plot_track_receptance",
    ):
        assert re.search(rf"\b{rule}\b", run.stdout), f"{rule} not scheduled:\n{run.stdout}"


def test_lint_raises_only_the_accepted_environment_note():
    # Each lint is a line "    * <title>:"; the only accepted one asks for a conda env/container.
    run = snakemake("--lint")
    titles = [line.strip() for line in (run.stdout + run.stderr).splitlines() if line.startswith("    * ")]
    assert titles, run.stdout + run.stderr  # the lint ran and reported the accepted note
    problems = [t for t in titles if "conda environment or container" not in t]
    assert problems == []


def test_config_validation_names_the_bad_key(tmp_path):
    config = tmp_path / "bad.yaml"
    text = (REPOSITORY / "workflow" / "config" / "config.yaml").read_text()
    config.write_text(text.replace("n_lateral: 401", "n_lateral: -3"))
    run = snakemake("-n", "--configfile", str(config))
    assert run.returncode != 0
    assert "n_lateral" in run.stdout + run.stderr


def test_non_finite_config_value_stops_the_dry_run_with_its_key_path(tmp_path):
    # the schema's exclusiveMinimum lets NaN through; the Snakefile refuses it before any job
    override = tmp_path / "nan.yaml"
    override.write_text("dynamics:\n  output_step: .nan\n  track_length: .inf\n")
    run = snakemake("-n", "--configfile", str(override))
    assert run.returncode != 0
    assert (
        "expected finite numbers, got dynamics.output_step = nan, dynamics.track_length = inf"
        in run.stdout + run.stderr
    )


def test_sensitivity_refuses_a_case_whose_rigid_run_depends_on_the_wheelset(tmp_path):
    # resonance_v500's wavelength is v / f_bend of the study's FE wheelset: its RW run is not the
    # sensitivity's, so the case is refused with the reason
    override = tmp_path / "sensitivity.yaml"
    override.write_text(
        "sensitivity:\n  cases: [harmonic_v200, resonance_v500]\n"
        "  reference_cases: [harmonic_v200]\n  resonance_cases: [resonance_v500]\n"
    )
    run = snakemake("-n", "--configfile", str(override))
    assert run.returncode != 0
    assert "config sensitivity.cases: case 'resonance_v500' must have a harmonic excitation with a wavelength" in (
        run.stdout + run.stderr
    )
    override.write_text("sensitivity:\n  resonance_cases: [harmonic_v999]\n")
    run = snakemake("-n", "--configfile", str(override))
    assert run.returncode != 0
    assert "config sensitivity.resonance_cases: case(s) ['harmonic_v999'] are not in sensitivity.cases" in (
        run.stdout + run.stderr
    )


def test_config_failing_the_schema_stops_a_real_run_before_any_job(tmp_path):
    # not a dry run: plain snakemake with the default profile (every core) and a bad --configfile
    from tests.workflow.test_reruns import workflow_copy

    root = workflow_copy(tmp_path / "workflow")
    config = tmp_path / "bad.yaml"
    text = (REPOSITORY / "workflow" / "config" / "config.yaml").read_text()
    config.write_text(text.replace("n_lateral: 401", "n_lateral: -3"))
    run = subprocess.run(
        [sys.executable, "-m", "snakemake", "--configfile", str(config)], cwd=root, capture_output=True, text=True
    )
    output = run.stdout + run.stderr
    assert run.returncode != 0
    assert "On instance['contact_geometry']['n_lateral']" in output and "-3 is less than the minimum of 11" in output
    assert "Execute" not in output and "Job " not in output  # no job started
    assert sorted(p.name for p in (root / "results").iterdir()) == ["archive"]  # nothing written


def test_white_noise_ensemble_seeds_are_checked_before_any_job(tmp_path):
    # an empty ensemble, a repeated seed and a first seed that is not the cases' own: each stops
    # the dry run naming the key
    override = tmp_path / "ensemble.yaml"
    for seeds, message in (
        ("[]", "config analysis.white_noise.ensemble.seeds: ensemble size 0, expected at least one seed"),
        ("[20130296, 7, 7]", "config analysis.white_noise.ensemble.seeds: seeds [7] appear more than once"),
        ("[7, 20130296]", "the first seed, 7, must be the seed of case 'white_noise_v200'"),
    ):
        override.write_text(f"analysis:\n  white_noise:\n    ensemble: {{seeds: {seeds}, band: [0.05, 0.95]}}\n")
        run = snakemake("-n", "--configfile", str(override))
        assert run.returncode != 0
        assert message in run.stdout + run.stderr, run.stdout + run.stderr


def test_a_white_noise_realisation_is_a_run_only_for_a_seed_of_the_ensemble(tmp_path):
    # the realisation of a listed seed is scheduled as a run of its ensemble's series; another seed is no case (the
    # analysis checks each run's recorded seed against the list: tests/workflow/test_analysis.py)
    run = snakemake("results/dynamics/white_noise_v300-seed20130299/rigid.nc", "-n", "--forceall")
    assert run.returncode == 0, run.stdout + run.stderr
    assert re.search(r"\bsimulate_realisations\b", run.stdout)
    run = snakemake("results/dynamics/white_noise_v300-seed1/rigid.nc", "-n", "--forceall")
    assert run.returncode != 0
    assert "unknown simulation case 'white_noise_v300-seed1'" in run.stdout + run.stderr
