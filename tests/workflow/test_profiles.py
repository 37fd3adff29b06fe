"""Snakemake profiles: plain ``snakemake`` takes the default workflow profile (every core, the
documented rerun triggers), a command-line option overrides it, and a profile with an unknown key is
refused rather than ignored."""

import re

import yaml
from snakemake.utils import available_cpu_count

from tests.workflow.test_reruns import REPOSITORY, snakemake, workflow_copy

TOUCH = ("results/contact/geometry.nc",)
"""A target whose job ``--touch`` 'runs' in no time: enough for Snakemake to report its cores."""


def provided_cores(run):
    found = re.search(r"^Provided cores: (\d+)\b", run.stdout + run.stderr, re.MULTILINE)
    assert found, run.stdout + run.stderr
    return int(found.group(1))


def test_profiles_link_points_snakemake_at_workflow_profiles():
    # Snakemake looks for profiles/default beside the Snakefile; the link keeps the profile in workflow/
    link = REPOSITORY / "profiles"
    assert link.is_symlink() and link.readlink().as_posix() == "workflow/profiles"
    assert (link / "default" / "config.yaml").resolve() == REPOSITORY / "workflow/profiles/default/config.yaml"


def test_plain_snakemake_runs_with_every_core_and_cores_overrides_it(tmp_path):
    root = workflow_copy(tmp_path)
    (root / TOUCH[0]).parent.mkdir(parents=True)
    (root / TOUCH[0]).touch()
    run = snakemake(root, "--touch", "--forceall", targets=TOUCH)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "Using workflow specific profile profiles/default" in run.stderr
    assert provided_cores(run) == available_cpu_count()  # cores: all
    assert provided_cores(snakemake(root, "--touch", "--forceall", "--cores", "1", targets=TOUCH)) == 1
    # a plain run of the up-to-date target: nothing to do with the profile; without it Snakemake
    # stops, asking for the cores the profile supplies
    run = snakemake(root, targets=TOUCH)
    assert run.returncode == 0 and "Nothing to be done" in run.stdout + run.stderr, run.stdout + run.stderr
    bare = snakemake(root, "--workflow-profile", "none", targets=TOUCH)
    assert bare.returncode != 0 and "cores have to be specified" in bare.stdout + bare.stderr


def test_default_profile_sets_the_documented_rerun_triggers():
    profile = yaml.safe_load((REPOSITORY / "workflow/profiles/default/config.yaml").read_text())
    assert profile["rerun-triggers"] == ["mtime", "params", "input", "software-env", "code"]
    readme = (REPOSITORY / "README.md").read_text()
    assert "--rerun-triggers mtime params input software-env code" in readme


def test_profile_with_an_unknown_key_is_refused(tmp_path):
    profile = tmp_path / "profile"
    profile.mkdir()
    text = (REPOSITORY / "workflow/profiles/default/config.yaml").read_text()
    (profile / "config.yaml").write_text(text + "corez: 2\n")
    run = snakemake(REPOSITORY, "-n", "--workflow-profile", str(profile), targets=TOUCH)
    assert run.returncode != 0
    assert "unrecognized arguments: --corez=2" in run.stderr
