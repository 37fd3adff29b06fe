"""Rule simulate_coupled's script: bad inputs stop a run before it starts, naming the file."""

import hashlib
import io
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from dynamics.simulate import CaseError
from parameters import ParameterError
from tests.scripts import load_script
from tests.shipped import parameter_path

REPOSITORY = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((REPOSITORY / "workflow" / "config" / "config.yaml").read_text())
simulate_coupled = load_script("simulate_coupled")


def shipped_inputs():
    """The rule's inputs for a rigid run of the shipped configuration."""
    return {
        **{k: str(parameter_path(k)) for k in CONFIG["parameters"]},
        **{k: str(REPOSITORY / v) for k, v in CONFIG["profiles"].items()},
    }


def without(tmp_path, name, key):
    """Copy of the shipped parameter file ``name`` with ``key`` removed, in a folder laid out like
    ``workflow/config`` (the bibliography beside the parameter folder)."""
    data = yaml.safe_load((parameter_path(name)).read_text())
    del data["entries"][key]
    path = tmp_path / "parameters" / f"{name}_short.yaml"
    path.parent.mkdir(exist_ok=True)
    path.write_text(yaml.safe_dump(data))
    (tmp_path / "references.bib").write_bytes((REPOSITORY / "workflow" / "config" / "references.bib").read_bytes())
    return str(path)


def run_main(tmp_path, inputs, case):
    simulate_coupled.main(
        inputs, str(tmp_path / "run.nc"), "probe", case, CONFIG["dynamics"], "rigid", str(tmp_path / "run.log")
    )


@pytest.mark.parametrize("name, key", [("vehicle", "wheelset_mass"), ("track", "ballast_mass")])
def test_missing_vehicle_or_track_key_names_the_file(tmp_path, name, key):
    # the vehicle and track models name the missing key but not the file: the script requires them first
    inputs = {**shipped_inputs(), name: without(tmp_path, name, key)}
    with pytest.raises(ParameterError, match=rf"{name}_short\.yaml: missing key\(s\) '{key}'"):
        run_main(tmp_path, inputs, CONFIG["cases"]["harmonic_v300"])
    assert not (tmp_path / "run.nc").exists()


def irregularity_file(path, length, step=0.5):
    """A file irregularity (distance, vertical left/right, lateral left/right) over 0..length m."""
    rows = [f"{s:g} {1e-5 * np.sin(s):.6g} {1e-5 * np.sin(s):.6g} 0 0" for s in np.arange(0.0, length + step / 2, step)]
    path.write_text("# distance vertical_left vertical_right lateral_left lateral_right\n" + "\n".join(rows) + "\n")
    return path


def file_case(path, duration):
    return {
        "speed_kmh": 300.0,
        "time_step": 1.5625e-5,
        "duration": duration,
        "excitation": {"type": "file", "path": str(path)},
    }


def test_too_short_irregularity_file_is_refused_before_the_run(tmp_path):
    # 300 km/h, 0.2 s lead-in + 1 s (plus one step): the wheels cover 20 m (end margin) to 20 + 20 + 100 m
    path = irregularity_file(tmp_path / "short.txt", 100.0)
    expected = (
        rf"case 'probe': the irregularity {path} covers 0 to 100 m, but the run needs 20 to 140\.001 m "
        r"\(four wheelsets over 0\.2 s lead-in \+ 1 s at 83\.33 m/s\)"
    )
    with pytest.raises(CaseError, match=expected):
        run_main(tmp_path, shipped_inputs(), file_case(path, 1.0))
    assert not (tmp_path / "run.nc").exists()


def test_irregularity_file_hash_is_recorded(tmp_path):
    path = irregularity_file(tmp_path / "track.txt", 80.0)
    inputs = {**shipped_inputs(), "irregularity": str(path)}
    table = {**CONFIG["dynamics"]["contact_table"], "n_lateral": 121}
    settings = {**CONFIG["dynamics"], "lead_in": 0.002, "contact_table": table}
    simulate_coupled.main(
        inputs, str(tmp_path / "run.nc"), "probe", file_case(path, 0.002), settings, "rigid", str(tmp_path / "run.log")
    )
    with xr.open_dataset(tmp_path / "run.nc") as ds:
        recorded = dict(item.split(":") for item in ds.attrs["input_sha256"].split("; "))
    assert recorded["track.txt"] == hashlib.sha256(path.read_bytes()).hexdigest()


def test_progress_bar_goes_to_the_log_not_the_console(tmp_path, capfd):
    # the rule runs with progress=True: the bar must not reach the console (two jobs' bars interleave there)
    path = irregularity_file(tmp_path / "track.txt", 80.0)
    inputs = {**shipped_inputs(), "irregularity": str(path)}
    table = {**CONFIG["dynamics"]["contact_table"], "n_lateral": 121}
    settings = {**CONFIG["dynamics"], "lead_in": 0.002, "contact_table": table}
    log = tmp_path / "run.log"
    simulate_coupled.main(
        inputs, str(tmp_path / "run.nc"), "probe", file_case(path, 0.002), settings, "rigid", str(log), progress=True
    )
    console = capfd.readouterr()
    assert "simulated time" not in console.err + console.out
    lines = log.read_text().splitlines()
    assert "\r" not in log.read_text()
    bars = [line for line in lines if line.startswith("simulated time")]
    assert bars and "100%" in bars[-1], lines
    assert any("integrated" in line for line in lines)  # the logging records are still there


def test_progress_lines_write_at_most_one_line_per_interval_and_the_last_state():
    out, now = io.StringIO(), [0.0]
    lines = simulate_coupled.ProgressLines(out, interval=5.0, clock=lambda: now[0])
    for t in range(23):  # a redraw per second of wall time, as tqdm writes it, then the closing newline
        now[0] = float(t)
        lines.write(f"\rsimulated time: {t}/22 ")
    lines.write("\n")
    assert out.getvalue().splitlines() == [f"simulated time: {t}/22" for t in (0, 5, 10, 15, 20, 22)]


def test_a_series_writes_each_run_as_a_job_of_its_own_would(tmp_path):
    # a series rule's job (main_series) makes its runs one after the other in one process: each
    # file must hold the numbers and provenance of the single run, and each run must see only its
    # own inputs (the file irregularity is the second run's alone)
    path = irregularity_file(tmp_path / "track.txt", 80.0)
    table = {**CONFIG["dynamics"]["contact_table"], "n_lateral": 121}
    settings = {**CONFIG["dynamics"], "lead_in": 0.002, "contact_table": table}
    harmonic = {**file_case(path, 0.002), "excitation": {"type": "harmonic", "wavelength": 1.18, "amplitude": 5.0e-5}}
    runs = [
        {"case": "probe_harmonic", "model": "rigid", "config": harmonic, "inputs": sorted(shipped_inputs())},
        {"case": "probe_file", "model": "rigid", "config": file_case(path, 0.002),
         "inputs": sorted([*shipped_inputs(), "irregularity"])},
    ]  # fmt: skip
    inputs = {**shipped_inputs(), "irregularity": str(path)}
    series = [str(tmp_path / f"series_{k}.nc") for k in range(2)]
    simulate_coupled.main_series(inputs, series, runs, settings, str(tmp_path / "series.log"))
    for k, run in enumerate(runs):
        single = tmp_path / f"single_{k}.nc"
        own = {name: inputs[name] for name in run["inputs"]}
        simulate_coupled.main(own, str(single), run["case"], run["config"], settings, "rigid", str(tmp_path / "s.log"))
        with xr.open_dataset(series[k]) as a, xr.open_dataset(single) as b:
            assert a.identical(b.assign_attrs({key: a.attrs[key] for key in VARYING if key in a.attrs}))
            assert ("track.txt" in a.attrs["input_sha256"]) == (k == 1)
    with pytest.raises(ValueError, match="rule simulate_coupled: 2 runs for 1 outputs"):
        simulate_coupled.main_series(inputs, series[:1], runs, settings, str(tmp_path / "series.log"))


VARYING = ("creation_time", "history", "wall_seconds_per_simulated_second")
"""Attributes that differ between two runs of the same case: when and how fast it ran."""
