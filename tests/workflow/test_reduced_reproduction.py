"""The reduced reproduction (``snakemake --profile .test``) end to end: it runs from a copy of the
repository, its datasets open and carry the expected variables with units and finite values, every
figure and both reports are written, the full run's results/ is untouched, and Snakemake's native
report builds from it with the captions.

Slow tier (about 2 minutes on 2 cores): the fixture runs the reduced reproduction in a copy of the
repository. With ``REDUCED_REPRODUCTION=<folder>`` it checks the outputs of a reduced reproduction
already run in that folder instead (``.ci/run``: ``REDUCED_REPRODUCTION=.``).
"""

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from tests.workflow.test_reruns import REPOSITORY, workflow_copy

pytestmark = pytest.mark.slow

CONFIG = yaml.safe_load((REPOSITORY / ".test" / "config" / "config.yaml").read_text())
RUN_VARIABLES = {
    "normal_force", "vertical_force", "lateral_force", "wheel_contact_y", "creepage_lateral", "contact_angle"
}  # fmt: skip
EXPECTED = {
    "fem/wheelset_modes.nc": {"frequency", "deflection", "slope", "point_deflection", "rigid_body_mass"},
    "fem/track_modes.nc": {"rail_vertical_deflection", "energy_fraction", "wheelset_phase", "hertz_stiffness"},
    "contact/geometry.nc": {"rolling_radius_difference", "contact_angle_difference", "wheel_contact_y"},
    "track/receptance.nc": {"receptance_magnitude", "receptance_phase", "track_resonance_frequency"},
    "analysis/harmonic.nc": {"vertical_force_difference", "vertical_force_psd", "difference_amplitude"},
    "analysis/white_noise.nc": {"lateral_force_psd", "vertical_force_psd_band", "peak_frequency"},
    "analysis/sweep.nc": {"difference_amplitude", "bending_amplitude", "passing_frequency"},
    "analysis/wear.nc": {"growth_rate", "growth_rate_se", "level", "rotation_frequency", "dominant_frequency"},
    **{
        f"wear/{case}/polygon.nc": {"amplitude", "roughness_level", "growth_rate", "radius_deviation", "distance"}
        for case in CONFIG["wear"]["cases"]
    },
}
RUN_CASES = [*CONFIG["cases"], *(f"sweep_v{speed}" for speed in CONFIG["sweep"]["speeds_kmh"])]
FIGURES = [
    *re.findall(r'"results/figures/(\w+)\.png"', (REPOSITORY / "Snakefile").read_text()),
    *re.findall(r'"results/figures/(\w+)\.png"', (REPOSITORY / "workflow" / "rules" / "wear.smk").read_text()),
]


def snakemake(root, *args):
    # the copy's own packages, not the installed ones
    env = {**os.environ, "PYTHONPATH": str(root)}
    command = [sys.executable, "-m", "snakemake", "--profile", ".test", *args]
    return subprocess.run(command, cwd=root, capture_output=True, text=True, env=env)


@pytest.fixture(scope="module")
def reduced(tmp_path_factory):
    """``(root, results)``: the folder the reduced reproduction ran in and its results folder."""
    given = os.environ.get("REDUCED_REPRODUCTION")
    if given:
        root = Path(given).resolve()
        return root, root / ".test" / "results"
    root = workflow_copy(tmp_path_factory.mktemp("workflow"))
    run = snakemake(root)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    assert not (root / "results" / "fem").exists()  # the full run's results/ holds only the archive
    return root, root / ".test" / "results"


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_stage_and_analysis_datasets_carry_their_variables(reduced, name):
    _, results = reduced
    with xr.open_dataset(results / name) as ds:
        assert EXPECTED[name] <= set(ds.data_vars), sorted(ds.data_vars)
        for variable in EXPECTED[name]:
            assert "units" in ds[variable].attrs, variable
            values = ds[variable].values
            if np.issubdtype(values.dtype, np.number):
                assert np.isfinite(values).any(), variable
        assert ds.attrs["config_sha256"] and ds.attrs["commit"]


@pytest.mark.parametrize("model", ["rigid", "elastic"])
@pytest.mark.parametrize("case", RUN_CASES)
def test_runs_carry_their_signals_over_the_configured_duration(reduced, case, model):
    _, results = reduced
    duration = CONFIG["cases"][case]["duration"] if case in CONFIG["cases"] else CONFIG["sweep"]["duration"]
    with xr.open_dataset(results / "dynamics" / case / f"{model}.nc") as ds:
        expected = RUN_VARIABLES | ({"modal_coordinate"} if model == "elastic" else set())
        assert expected <= set(ds.data_vars), sorted(ds.data_vars)
        assert ds.sizes["time"] == round(duration / CONFIG["dynamics"]["output_step"]) + 1
        force = ds["vertical_force"].values
        assert np.isfinite(force).all() and (force > 0).all()  # wheels on the rails throughout
        assert ds["vertical_force"].attrs["units"] == "N"
        assert ds.attrs["library_sha256"]  # the links in .test/ let provenance find the packages


def test_figures_and_reports_are_written(reduced):
    _, results = reduced
    for figure in FIGURES:
        png = results / "figures" / f"{figure}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", png
        assert (results / "figures" / f"{figure}.nc").is_file()
    report = (results / "report.md").read_text()
    assert "| statement | study | this pipeline | ratio | explanation |" in report
    assert "| first bending frequency of the wheelset [Hz] | 117 |" in report
    # the stability section has the nonlinear and quasi-linear lines of results/stability/nonlinear.nc
    assert "- nonlinear critical speed (offsets" in report or "- nonlinear stability (offsets" in report
    assert "- quasi-linear (critical speed at the equivalent conicity)" in report
    # the wear section: a row per wear case, the comparison beside its floor
    assert "## Polygonal wear of the wheels (beyond the study)" in report
    for case in CONFIG["wear"]["cases"]:
        assert f"| {case} |" in report, case
    assert "- floor (EW with bending modes x50) - RW" in report
    assert (results / "report.html").read_text().lstrip().startswith("<")
    readme = (results / "README.md").read_text()
    for name in EXPECTED:
        assert f"`{name}`" in readme, name
    assert "`dynamics/<case>/elastic.nc`" in readme and "`modal_coordinate`" in readme


def test_native_report_builds_with_the_captions(reduced):
    root, results = reduced
    run = snakemake(root, "--report", "results/snakemake_report.html")
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    html = (results / "snakemake_report.html").read_text()
    for category in ("FE", "Contact", "Track", "Study figures", "Sweep", "Wear"):
        assert f'"{category}"' in html, category
    for figure in FIGURES:
        assert f"{figure}.png" in html, figure
    assert html.count("Reproduces <strong>figure") == 7  # the captions of the study's figures 3, 7-12
    assert 'href=\\"report.html\\"' in html or 'href="report.html"' in html  # the reproduction report
