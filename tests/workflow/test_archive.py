"""Archive: manifest against the files, plain-xarray reading, lossless selection (the analysis of
archived runs equals that of the full runs), and the use_archive switch in Snakemake: no FE or
dynamics job, checksum mismatch and missing cases named."""

import hashlib
import re
import shutil
import subprocess

import numpy as np
import pytest
import xarray as xr
import yaml

from analysis.frequencies import bogie_related_modes
from tests.scripts import load_script
from tests.shipped import CONFIG
from tests.workflow.test_report import (
    HARMONIC,
    LIBRARY,
    PARAMETERS,
    SETTINGS,
    WHITE_NOISE,
    harmonic_signals,
    white_noise_signals,
    write_model_data,
    write_run,
    write_study_tree,
)
from tests.workflow.test_reruns import COMPUTE, scheduled, scheduled_runs, snakemake, workflow_copy

analyse_harmonic = load_script("analyse_harmonic")
build_archive = load_script("build_archive")

CHANNEL = {"wheelset": 1, "side": "left"}
CASES = {
    "harmonic": list(HARMONIC),
    "white_noise": list(WHITE_NOISE),
    "figures": list(HARMONIC)[:3],
    "creepage": "harmonic_v500",
}


SENSITIVITY_CASES = ["harmonic_v400", "harmonic_v500"]


def build(results, tree, root):
    """The archive of the synthetic tree, with a wheelset sensitivity standing in the tree's own
    wheelset modes and EW runs."""
    selection = build_archive.run_selection(CASES, CHANNEL)
    sensitivity = {
        "wheelset_modes": tree["paths"]["wheelset_modes"],
        "elastic": {case: tree["runs"][case]["elastic"] for case in SENSITIVITY_CASES},
    }
    build_archive.main(
        tree["paths"], tree["runs"], root, selection, CHANNEL, results / "logs" / "archive.log", sensitivity=sensitivity
    )
    return selection


@pytest.fixture(scope="module")
def archive(tmp_path_factory):
    results = tmp_path_factory.mktemp("results")
    tree = write_study_tree(results)
    root = results / "archive"
    root.mkdir()
    (root / "stale.nc").write_bytes(b"left over from an earlier archive")
    selection = build(results, tree, root)
    return results, tree, root, selection


def test_manifest_matches_the_files(archive):
    _, _, root, _ = archive
    manifest = (root / "MANIFEST.sha256").read_text().splitlines()
    listed = {line.split("  ", 1)[1]: line.split("  ", 1)[0] for line in manifest}
    files = {p.relative_to(root).as_posix() for p in root.rglob("*") if p.is_file() and p.name != "MANIFEST.sha256"}
    assert set(listed) == files and "stale.nc" not in files  # the stale file was removed
    for name, digest in listed.items():
        assert hashlib.sha256((root / name).read_bytes()).hexdigest() == digest
    if shutil.which("sha256sum"):  # the format is sha256sum's own
        check = subprocess.run(["sha256sum", "--check", "--quiet", "MANIFEST.sha256"], cwd=root, capture_output=True)
        assert check.returncode == 0, check.stdout + check.stderr


def test_runs_open_with_plain_xarray_and_keep_the_selected_signals_exactly(archive):
    _, tree, root, selection = archive
    assert selection["harmonic_v500"]["variables"] == ["vertical_force", "wheel_contact_y", "creepage_lateral"]
    assert selection["white_noise_v250"] == {"variables": ["vertical_force", "lateral_force"], "sides": ["left"]}
    for case, entry in selection.items():
        for model in ("rigid", "elastic"):
            with (
                xr.open_dataset(root / "dynamics" / case / f"{model}.nc") as small,
                xr.open_dataset(tree["runs"][case][model]) as full,
            ):
                assert sorted(small.data_vars) == sorted(entry["variables"])
                assert small.attrs["archive_time_decimation"] == 1 and small.attrs["model"] == model
                assert small.attrs["archive_sides"] == ", ".join(entry["sides"])
                for name in entry["variables"]:  # lossless: float64, whole time base
                    expected = full[name].sel(wheelset=[1], side=entry["sides"])
                    np.testing.assert_array_equal(small[name].values, expected.values)
                np.testing.assert_array_equal(small["time"].values, full["time"].values)


def test_sensitivity_keeps_its_modes_and_the_analysed_wheel_force(archive):
    _, tree, root, _ = archive
    copied = root / "fem" / "wheelset_sensitivity" / "wheelset_modes.nc"
    assert copied.read_bytes() == tree["paths"]["wheelset_modes"].read_bytes()
    for case in SENSITIVITY_CASES:
        with (
            xr.open_dataset(root / "dynamics" / "wheelset_sensitivity" / case / "elastic.nc") as small,
            xr.open_dataset(tree["runs"][case]["elastic"]) as full,
        ):
            assert list(small.data_vars) == ["vertical_force"] and small.attrs["model"] == "elastic"
            expected = full["vertical_force"].sel(wheelset=[CHANNEL["wheelset"]], side=[CHANNEL["side"]])
            np.testing.assert_array_equal(small["vertical_force"].values, expected.values)


def test_analysis_of_archived_runs_equals_the_full_analysis(archive, tmp_path):
    results, tree, root, _ = archive
    runs = {c: {m: root / "dynamics" / c / f"{m}.nc" for m in ("rigid", "elastic")} for c in HARMONIC}
    inputs = {
        "wheelset_modes": root / "fem" / "wheelset_modes.nc",
        "track_modes": root / "fem" / "track_modes.nc",
        "receptance": root / "track" / "receptance.nc",
        "track": PARAMETERS["track"],
        "vehicle": PARAMETERS["vehicle"],
    }
    analyse_harmonic.main(runs, inputs, tmp_path / "harmonic.nc", SETTINGS["harmonic"], tmp_path / "h.log")
    archived = xr.load_dataset(tmp_path / "harmonic.nc")
    full = xr.load_dataset(tree["analysis"] / "harmonic.nc")
    for name in (
        "vertical_force_psd",
        "vertical_force_difference_psd",
        "difference_amplitude",
        "peak_frequency",
        "known_frequency",
        "wheel_track_resonance",
    ):
        xr.testing.assert_identical(archived[name].drop_attrs(), full[name].drop_attrs())


def test_track_modes_keep_every_mode_and_the_figure_12_shapes(archive):
    _, tree, root, _ = archive
    full = xr.load_dataset(tree["paths"]["track_modes"])
    small = xr.load_dataset(root / "fem" / "track_modes.nc")
    plotted = bogie_related_modes(full)
    np.testing.assert_array_equal(bogie_related_modes(small), plotted)
    for name in ("frequency", "energy_fraction", "mirror_symmetry", "wheelset_vertical", "hertz_stiffness"):
        np.testing.assert_array_equal(small[name].values, full[name].values)
    w = small["rail_vertical_deflection"]
    np.testing.assert_array_equal(
        w.isel(mode=plotted).values, full["rail_vertical_deflection"].isel(mode=plotted).values
    )
    others = np.setdiff1d(np.arange(full.sizes["mode"]), plotted)
    assert np.all(np.isnan(w.isel(mode=others).values))
    assert "rail_roll" not in small and "sleeper_vertical" not in small
    assert small.attrs["archive_plotted_modes"] == ", ".join(map(str, plotted))


def test_missing_variable_is_named(tmp_path):
    run = write_run(tmp_path / "run.nc", "rigid", 50.0, white_noise_signals(200, "rigid", 1), "white_noise", 0.01)
    with xr.open_dataset(run) as ds:
        with pytest.raises(ValueError, match=r"run\.nc: run has no variable\(s\) \['wheel_roll'\]"):
            build_archive.reduce_run(
                ds.load(), run, variables=["vertical_force", "wheel_roll"], wheelset=1, sides=["left"]
            )


@pytest.fixture(scope="module")
def archived_workflow(tmp_path_factory):
    """A workflow copy holding only an archive (of short synthetic runs of every configured case)."""
    root = workflow_copy(tmp_path_factory.mktemp("workflow"))
    config = yaml.safe_load((root / "workflow" / "config" / "config.yaml").read_text())
    analysis = config["analysis"]
    cases = {
        "harmonic": analysis["harmonic"]["cases"],
        "white_noise": analysis["white_noise"]["cases"],
        "figures": analysis["figures"]["harmonic_cases"],
        "creepage": analysis["figures"]["creepage_case"],
    }
    source = tmp_path_factory.mktemp("source")
    paths = write_model_data(source)
    runs = {}
    for case in config["cases"]:
        harmonic = config["cases"][case]["excitation"]["type"] == "harmonic"
        signals = harmonic_signals(500, "rigid", 0) if harmonic else white_noise_signals(300, "rigid", 0)
        runs[case] = {
            m: write_run(source / case / f"{m}.nc", m, 100.0, signals, "harmonic" if harmonic else "white_noise", 0.01)
            for m in ("rigid", "elastic")
        }
    (root / "results" / "logs").mkdir(parents=True)
    # the calibrated wheelset set the pipeline writes, here a copy of the documented set, beside its bibliography
    calibrated = root / config["parameters"]["wheelset"]
    calibrated.parent.mkdir(parents=True)
    shutil.copyfile(root / config["fem"]["wheelset"]["calibration"]["parameter_set"], calibrated)
    shutil.copyfile(root / "workflow" / "config" / "references.bib", calibrated.parent.parent / "references.bib")
    stability = []
    for rule, name in (("compute_stability", "eigen.nc"), ("compute_nonlinear_stability", "nonlinear.nc")):
        (source / "stability").mkdir(exist_ok=True)
        xr.Dataset(attrs={"library_sha256": LIBRARY[rule]}).to_netcdf(source / "stability" / name)
        stability.append(source / "stability" / name)
    build_archive.main(
        paths,
        runs,
        root / "results" / "archive",
        build_archive.run_selection(cases, analysis["channel"]),
        analysis["channel"],
        root / "results" / "logs" / "archive.log",
        parameter_sets=[calibrated, calibrated.parent.parent / "references.bib"],
        stability=stability,
    )
    shutil.rmtree(root / "results" / "config")  # only the archive: use_archive must read its copy
    return root


FIGURES = [
    "results/figures/fig03_wheelset_bending.png",
    "results/figures/fig09_contact_position.png",
    "results/figures/fig11_white_noise_spectra.png",
    "results/figures/fig12_track_modes.png",
    "results/figures/contact_geometry.png",
    "results/figures/track_receptance.png",
]


def test_use_archive_schedules_no_fe_or_dynamics_job(archived_workflow):
    targets = ["results/report.md", *FIGURES]
    jobs = scheduled(
        snakemake(archived_workflow, "-n", "--quiet", "rules", "--config", "use_archive=true", targets=targets)
    )
    assert not [rule for rule in jobs if COMPUTE.match(rule)], jobs
    assert {"analyse_harmonic", "analyse_white_noise", "build_report", "plot_fig12_track_modes"} <= set(jobs)
    # without the switch the same targets need the FE and dynamics stages
    jobs = scheduled(snakemake(archived_workflow, "-n", "--quiet", "rules", targets=targets))
    # (RW and EW of the report's harmonic cases and of every realisation of its white-noise cases,
    # EW-qs and the stiff pair of the decomposition cases, EW and EW-qs of each model variant)
    analysis = CONFIG["analysis"]
    runs = len(analysis["harmonic"]["cases"]) + len(analysis["white_noise"]["cases"]) * len(
        analysis["white_noise"]["ensemble"]["seeds"]
    )
    floor = 3 * len(analysis["decomposition"]["cases"])
    expected = 2 * runs + floor + 2 * len(analysis["variants"]["variants"])
    assert scheduled_runs(jobs, CONFIG) == expected and "compute_track_modes" in jobs


def test_checksum_mismatch_names_the_file(archived_workflow, tmp_path):
    root = workflow_copy(tmp_path)
    shutil.rmtree(root / "results" / "archive", ignore_errors=True)  # the committed archive, if any
    shutil.copytree(archived_workflow / "results" / "archive", root / "results" / "archive")
    target = root / "results" / "archive" / "dynamics" / "harmonic_v300" / "rigid.nc"
    data = bytearray(target.read_bytes())
    data[-1] ^= 0xFF  # one flipped byte
    target.write_bytes(bytes(data))
    run = snakemake(root, "-n", "--config", "use_archive=true", targets=["results/report.md"])
    assert run.returncode != 0
    assert re.search(
        r"archive checksum mismatch: results/archive/dynamics/harmonic_v300/rigid\.nc", run.stdout + run.stderr
    ), run.stdout + run.stderr


def test_case_not_archived_or_not_simulated_is_named(archived_workflow, tmp_path):
    override = tmp_path / "override.yaml"
    override.write_text(
        "cases:\n  harmonic_v250:\n    speed_kmh: 250.0\n    duration: 1.0\n"
        "    excitation: {type: harmonic, wavelength: 1.18, amplitude: 5.0e-5}\n"
        "analysis:\n  harmonic:\n    cases: [harmonic_v250, harmonic_v300]\n"
    )
    run = snakemake(
        archived_workflow,
        "-n",
        "--config",
        "use_archive=true",
        "--configfile",
        str(override),
        targets=["results/analysis/harmonic.nc"],
    )
    assert run.returncode != 0
    assert "results/dynamics/harmonic_v250/rigid.nc has no archived copy" in run.stdout + run.stderr
    override.write_text("analysis:\n  harmonic:\n    cases: [harmonic_v300, harmonic_v999]\n")
    run = snakemake(archived_workflow, "-n", "--configfile", str(override), targets=["results/analysis/harmonic.nc"])
    assert run.returncode != 0
    assert re.search(
        r"analysis\.harmonic\.cases: case\(s\) \['harmonic_v999'\] are not simulation cases", run.stdout + run.stderr
    ), run.stdout + run.stderr


def test_archive_records_its_library_source_and_use_archive_warns_when_it_differs(archived_workflow, tmp_path):
    record = (archived_workflow / "results" / "archive" / "LIBRARY.sha256").read_text().splitlines()
    assert {line.split("  ")[1] for line in record} == {
        "compute_wheelset_modes",
        "compute_track_modes",
        "compute_track_receptance",
        "compute_contact_geometry",
        "simulate_coupled",
        "compute_stability",
        "compute_nonlinear_stability",
    }
    assert "LIBRARY.sha256" in (archived_workflow / "results" / "archive" / "MANIFEST.sha256").read_text()
    targets = ["results/figures/fig03_wheelset_bending.png"]
    run = snakemake(archived_workflow, "-n", "--config", "use_archive=true", targets=targets)
    assert run.returncode == 0 and "other library source" not in run.stdout + run.stderr
    root = workflow_copy(tmp_path)
    shutil.rmtree(root / "results" / "archive", ignore_errors=True)
    shutil.copytree(archived_workflow / "results" / "archive", root / "results" / "archive")
    track = root / "dynamics" / "track" / "model.py"
    track.write_text(track.read_text() + "# edited\n")
    run = snakemake(root, "-n", "--config", "use_archive=true", targets=targets)
    assert run.returncode == 0  # a warning, not an error
    text = run.stdout + run.stderr
    assert "archived results of rule simulate_coupled were computed by other library source" in text
    assert "rule compute_wheelset_modes" not in text  # the FE source is unchanged
