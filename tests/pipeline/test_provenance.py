"""pipeline.provenance and pipeline.io: global attributes, lossless compression, the atomic write."""

import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest
import xarray as xr

from pipeline.io import atomic_target, write_netcdf
from pipeline.provenance import add_provenance, config_hash
from pipeline.source import library_sha256


def small_dataset():
    return xr.Dataset(
        {"frequency": ("mode", np.array([0.0, 117.3]), {"units": "Hz", "long_name": "natural frequency"})},
        coords={"mode": ("mode", [0, 1]), "label": ("mode", ["rigid_vertical", "first_bending_vertical"])},
    )


def test_provenance_attributes_and_round_trip(tmp_path):
    config = {"b": 2, "a": [1, 2]}
    ds = add_provenance(small_dataset(), rule="compute_wheelset_modes", title="t", config=config)
    for key in ("Conventions", "source", "history", "commit", "config_sha256", "creation_time"):
        assert ds.attrs[key]
    # The hash does not depend on key order.
    assert ds.attrs["config_sha256"] == config_hash({"a": [1, 2], "b": 2})
    path = tmp_path / "out" / "modes.nc"
    write_netcdf(ds, path)
    with xr.open_dataset(path) as back:
        np.testing.assert_array_equal(back.frequency.values, ds.frequency.values)  # lossless
        assert back.frequency.encoding["zlib"] and back.frequency.attrs["units"] == "Hz"
        assert list(back.label.values) == ["rigid_vertical", "first_bending_vertical"]
    assert [p.name for p in path.parent.iterdir()] == ["modes.nc"]  # no temporary file left


def test_failed_write_leaves_nothing(tmp_path):
    ds = small_dataset()
    ds["bad"] = ("mode", np.array([object(), object()]))  # not serialisable
    path = tmp_path / "modes.nc"
    with pytest.raises(ValueError, match="cannot serialize"):
        write_netcdf(ds, path)
    assert list(tmp_path.iterdir()) == []


def test_library_hash_recorded_where_the_rule_script_is_found(tmp_path, monkeypatch):
    repository = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    monkeypatch.chdir(repository)
    ds = add_provenance(small_dataset(), rule="compute_wheelset_modes", title="t", config={})
    assert ds.attrs["library_sha256"] == library_sha256("workflow/scripts/compute_wheelset_modes.py", root=repository)
    monkeypatch.chdir(tmp_path)  # no workflow here: nothing to hash, no attribute
    assert (
        "library_sha256"
        not in add_provenance(small_dataset(), rule="compute_wheelset_modes", title="t", config={}).attrs
    )


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o002, 0o664), (0o077, 0o600)])
def test_written_dataset_has_the_mode_open_gives_under_the_umask(tmp_path, umask, mode):
    previous = os.umask(umask)
    try:
        write_netcdf(small_dataset(), tmp_path / "modes.nc")
    finally:
        os.umask(previous)
    assert (tmp_path / "modes.nc").stat().st_mode & 0o777 == mode


def test_orphan_of_a_killed_writer_is_removed_by_the_next_write(tmp_path):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    orphan = tmp_path / f".modes.nc.{dead.pid}.tmp.nc"
    orphan.write_bytes(b"half-written")
    alive = tmp_path / f".modes.nc.{os.getppid()}.tmp.nc"  # a writer that still runs: kept
    alive.write_bytes(b"in progress")
    write_netcdf(small_dataset(), tmp_path / "modes.nc")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["modes.nc", alive.name])


WRITER = textwrap.dedent("""
    import os, signal, sys
    import numpy as np, xarray as xr
    from pipeline.io import write_netcdf
    from pipeline.rule import rule_errors_logged

    ds = xr.Dataset({"x": ("n", np.arange(2_000_000.0))})
    original = xr.Dataset.to_netcdf

    def interrupted(self, *args, **kwargs):  # the signal arrives in the middle of the write
        os.kill(os.getpid(), getattr(signal, sys.argv[2]))
        return original(self, *args, **kwargs)

    xr.Dataset.to_netcdf = interrupted
    with rule_errors_logged(sys.argv[3]):
        write_netcdf(ds, sys.argv[1])
        print("not reached")
""")


def test_a_failed_writer_of_a_temporary_target_leaves_nothing(tmp_path):
    # a long writer (a run spooling its samples) fails or is interrupted half-way: no file is left
    for error in (RuntimeError("the run failed"), KeyboardInterrupt()):
        with pytest.raises(type(error)):
            with atomic_target(tmp_path / "run.nc") as tmp:
                tmp.write_bytes(b"half-written")
                raise error
        assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name, code", [("SIGINT", -signal.SIGINT), ("SIGTERM", 128 + signal.SIGTERM)])
def test_interrupt_during_a_write_ends_cleanly_without_a_temporary_file(tmp_path, name, code):
    target, log = tmp_path / "run.nc", tmp_path / "rule.log"
    run = subprocess.run(
        [sys.executable, "-c", WRITER, str(target), name, str(log)], capture_output=True, text=True, timeout=120
    )
    assert run.returncode == code, run.stderr
    assert "not reached" not in run.stdout
    # the write completed before the signal was acted on; no temporary file is left
    assert [p.name for p in tmp_path.iterdir() if p.name != "rule.log"] == ["run.nc"]
    with xr.open_dataset(target) as back:
        assert back.sizes["n"] == 2_000_000
    assert "interrupted" in log.read_text()


def test_rule_log_holds_the_full_error(tmp_path):
    log = tmp_path / "logs" / "rule.log"
    script = textwrap.dedent("""
        import sys
        from pipeline.rule import rule_errors_logged

        def load(key):
            raise KeyError(key)

        with rule_errors_logged(sys.argv[1]):
            load("wheelset_mass")
    """)
    run = subprocess.run([sys.executable, "-c", script, str(log)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 1
    text = log.read_text()
    assert "Traceback" in text and "in load" in text and "KeyError: 'wheelset_mass'" in text
