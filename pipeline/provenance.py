"""Global dataset attributes: commit, configuration hash, input and library-source hashes.

Conventions follow CF-1.11 (section 2.6): ``title``, ``institution``, ``source`` (pipeline, rule,
git commit), ``history`` (ISO time, rule, script), ``references`` (keys of
``workflow/config/references.bib``) and ``config_sha256``, the SHA-256 of
``json.dumps(config, sort_keys=True)`` of the configuration the rule used; ``library_sha256``,
the hash of the project modules the rule's script imports (:mod:`pipeline.source`, the value of
the rule's ``params: library``), where the script is found under the working directory.
"""

import datetime
import functools
import hashlib
import json
import subprocess
from pathlib import Path

from pipeline.source import library_sha256

REPOSITORY = Path(__file__).resolve().parents[1]


def git_commit():
    """Commit hash of the repository, with ``-dirty`` if tracked files differ from it."""
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=REPOSITORY, capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=REPOSITORY,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return commit + ("-dirty" if dirty else "")


def config_hash(config):
    """SHA-256 of the JSON form (sorted keys) of a configuration block."""
    return hashlib.sha256(json.dumps(config, sort_keys=True, default=str).encode()).hexdigest()


def file_hash(path):
    """SHA-256 of a file's bytes (parameter files, profiles)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@functools.cache
def _library_digest(script, root):
    """:func:`pipeline.source.library_sha256` of a rule's script, once per process: a series rule
    records it in each of its runs, and the sources do not change while a rule runs."""
    return library_sha256(script, root=root)


def add_provenance(ds, *, rule, title, config, references=(), inputs=(), script=None):
    """Return ``ds`` with the global provenance attributes set.

    ``script`` names the rule's script (``workflow/scripts/<script>.py``) where it differs from the
    rule's name (several rules sharing one script); default ``rule``.

    ``inputs`` are files (parameter sets, profiles) whose SHA-256 is recorded as
    ``input_sha256`` so that a dataset can be matched to the exact files that made it.
    """
    now = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
    commit = git_commit()
    ds = ds.copy()
    ds.attrs.update(
        Conventions="CF-1.11",
        title=title,
        institution="wheelset-dynamics project",
        source=f"wheelset-dynamics Snakemake pipeline, rule {rule}, commit {commit}",
        history=f"{now} rule {rule} (workflow/scripts/{script or rule}.py)",
        references=", ".join(references),
        commit=commit,
        config_sha256=config_hash(config),
        creation_time=now,
    )
    path = Path("workflow", "scripts", f"{script or rule}.py")
    if path.is_file():
        ds.attrs["library_sha256"] = _library_digest(path, Path.cwd())
    if inputs:
        ds.attrs["input_sha256"] = "; ".join(f"{Path(p).name}:{file_hash(p)}" for p in inputs)
    return ds
