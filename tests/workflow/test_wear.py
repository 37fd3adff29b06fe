"""The wear stage's scripts: a block of the loop on the coupled model, bad input, the analysis."""

import copy
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from tests.scripts import load_script
from tests.shipped import parameter_path
from tests.wear.contacts import ARCHARD
from tests.wear.test_loop import SETTINGS, closed_form_growth, linear_wheel, rough_wheels
from wear.dataset import loop_state, polygon_dataset
from wear.loop import run_loop

REPOSITORY = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((REPOSITORY / "workflow" / "config" / "config.yaml").read_text())
wear_block = load_script("wear_block")
analyse_wear = load_script("analyse_wear")
CASE = {"speed_kmh": 300.0, "model": "rigid"}


def inputs():
    """The rule's inputs for a rigid case (the vehicle set's wheelset: no FE modes needed)."""
    return {
        **{k: str(parameter_path(k)) for k in ("vehicle", "track", "contact", "wheelset", "wear")},
        **{k: str(REPOSITORY / v) for k, v in CONFIG["profiles"].items()},
    }


def short_wear(**changes):
    """Config ``wear`` cut to one-revolution records and two iterations per block."""
    wear = {k: copy.deepcopy(v) for k, v in CONFIG["wear"].items() if k != "cases"}
    wear.update(iterations=4, block=2, record_revolutions=1, max_order=20, points=512)
    wear.update(changes)
    return wear


def run_block(tmp_path, wear, block=0, extra=None, name="block.nc"):
    paths = {**inputs(), **(extra or {})}
    output = tmp_path / name
    wear_block.main(paths, str(output), "probe", CASE, wear, CONFIG["dynamics"], block, str(tmp_path / "b.log"))
    return output


@pytest.mark.slow
def test_a_block_of_the_loop_on_the_coupled_model_and_its_resumption(tmp_path):
    wear = short_wear()
    first = run_block(tmp_path, wear, 0, name="0.nc")
    with xr.open_dataset(first) as ds:
        ds = ds.load()
    assert list(ds["iteration"].values) == [0, 1, 2]
    assert ds.sizes == {"iteration": 3, "wheel": 8, "order": 20, "angle": 512}
    # one revolution per record at every wheel; the steps add to the distance
    radius = ds.attrs["wheel_radius"]
    np.testing.assert_allclose(ds["rolled_distance"][:2], 2 * np.pi * radius, rtol=0.01)
    np.testing.assert_allclose(ds["distance"][1:], np.cumsum(ds["step_distance"][:2]), rtol=1e-12)
    assert (ds["step_distance"][:2] > 0).all() and np.isfinite(ds["growth_rate"][:2]).all()
    # the wear of a driven wheel lowers its mean radius, never raises it
    assert (ds["nominal_radius"][-1] < ds["nominal_radius"][0]).all()
    second = run_block(tmp_path, wear, 1, extra={"previous": str(first)}, name="1.nc")
    with xr.open_dataset(second) as resumed:
        assert list(resumed["iteration"].values) == [2, 3, 4]
        np.testing.assert_array_equal(resumed["amplitude"][0], ds["amplitude"][-1])


@pytest.mark.slow
def test_wear_switched_off_leaves_the_wheels_as_they_started(tmp_path):
    with xr.open_dataset(run_block(tmp_path, short_wear(law="none", iterations=1, block=1))) as ds:
        np.testing.assert_array_equal(ds["amplitude"][-1], ds["amplitude"][0])
        np.testing.assert_array_equal(ds["nominal_radius"][-1], ds["nominal_radius"][0])
        assert float(ds["step_distance"][0]) == CONFIG["wear"]["step"]["max_step"]


def test_orders_above_the_contact_filter_are_refused_before_any_run(tmp_path):
    with pytest.raises(ValueError, match=r"max_order = 400: orders above \d+ are beyond the contact-filter limit"):
        run_block(tmp_path, short_wear(max_order=400))
    assert not any(tmp_path.glob("*.nc"))


def test_a_negative_wear_coefficient_is_refused(tmp_path):
    data = yaml.safe_load(parameter_path("wear").read_text())
    data["entries"]["archard_coefficient_mild"]["value"] = -5e-4
    folder = tmp_path / "parameters"
    folder.mkdir()
    path = folder / "wear_negative.yaml"
    path.write_text(yaml.safe_dump(data))
    (tmp_path / "references.bib").write_bytes((REPOSITORY / "workflow" / "config" / "references.bib").read_bytes())
    with pytest.raises(ValueError, match=r"archard_coefficient_mild|wear coefficient 'mild'"):
        run_block(tmp_path, short_wear(), extra={"wear": str(path)})
    assert not any(tmp_path.glob("*.nc"))


def test_an_initial_profile_of_the_wrong_circumference_is_refused(tmp_path):
    # samples over half a revolution: not a wheel's circumference
    angle = np.linspace(0.0, np.pi, 200, endpoint=False)
    profile = tmp_path / "half.csv"
    profile.write_text("angle,deviation\n" + "\n".join(f"{a:.9g},{1e-6 * np.cos(3 * a):.6g}" for a in angle))
    with pytest.raises(ValueError, match=r"half\.csv"):
        run_block(tmp_path, short_wear(initial={"source": "file", "path": str(profile)}))
    assert not any(tmp_path.glob("*.nc"))


@pytest.mark.slow
def test_a_step_beyond_the_rim_is_refused_and_nothing_written(tmp_path):
    with pytest.raises(ValueError, match=r"rim_allowance = 1e-12 m|more than rim_allowance"):
        run_block(tmp_path, short_wear(rim_allowance=1e-12, iterations=1, block=1))
    assert not any(tmp_path.glob("*.nc"))


def synthetic_polygon(case, model, iterations=3, seed=3):
    wheels = rough_wheels(8, seed)
    records, final = run_loop(wheels, linear_wheel, ARCHARD, SETTINGS, iterations)
    ds = polygon_dataset(
        records,
        final,
        records[-1].distance + records[-1].step,
        wheelset=np.repeat([1, 2, 3, 4], 2),
        side=np.tile(["left", "right"], 4),
        points=SETTINGS.points,
    )
    return ds.assign_attrs(case=case, model=model, speed=83.0, wheel_radius=0.46)


def test_the_analysis_finds_the_dominant_order_and_a_vanishing_floor():
    polygons = {name: synthetic_polygon(name, model) for name, model in (("rw", "rigid"), ("ew", "elastic"))}
    polygons["ews"] = polygons["ew"].copy().assign_attrs(case="ews", model="elastic_stiff")
    cases = {name: {"model": p.attrs["model"]} for name, p in polygons.items()}
    comparisons = {
        "comparison": {"rigid": "rw", "elastic": "ew"},
        "floor": {"rigid": "ew", "elastic": "ews"},
        "speed_series": {"rigid": ["rw", "rw"], "elastic": ["ew", "ew"]},
        "diameter_series": {"rigid": ["rw", "rw"], "elastic": ["ew", "ew"]},
        "metro": {"rigid": "rw", "elastic": "ew"},
    }
    frequencies = {
        "bending_frequency": 117.0,
        "wheel_track_resonance": 37.0,
        "track_modes": {analyse_wear.TRACK_MODE: 420.0},
    }
    receptance = xr.Dataset({"pinned_pinned_frequency": 1135.0})
    ds = analyse_wear.analyse(polygons, cases, comparisons, frequencies, receptance, sleeper_spacing=0.6)
    orders = np.arange(1, ds.sizes["order"] + 1)
    expected = closed_form_growth(orders)
    assert int(ds["dominant_order"].sel(case="rw")) == orders[np.argmax(expected)]
    # dB per 1000 km of the closed-form growth rate per metre, within the loop's scatter
    np.testing.assert_allclose(ds["growth_rate"].sel(case="rw"), 20 / np.log(10) * 1e6 * expected, rtol=0.01, atol=1e-3)
    assert float(np.abs(ds["floor_difference"]).max()) == 0.0
    f_rot = 83.0 / (2 * np.pi * 0.46)
    np.testing.assert_allclose(ds["marked_order"].sel(case="rw"), np.array([117.0, 37.0, 420.0, 1135.0]) / f_rot)
    assert float(ds["sleeper_order"].sel(case="rw")) == pytest.approx(2 * np.pi * 0.46 / 0.6)


def test_the_loop_state_of_a_block_is_its_last_iteration():
    ds = synthetic_polygon("rw", "rigid", iterations=2)
    wheels, distance, start = loop_state(ds)
    assert start == 2 and distance == pytest.approx(float(ds["distance"][-1]))
    np.testing.assert_array_equal(np.array([w.amplitudes for w in wheels]), ds["amplitude"][-1].values)


def test_the_report_section_lists_every_case_and_the_floor_beside_the_comparison():
    build_report = load_script("build_report")
    polygons = {
        name: synthetic_polygon(name, model, iterations=2) for name, model in (("rw", "rigid"), ("ew", "elastic"))
    }
    cases = {name: {"model": p.attrs["model"]} for name, p in polygons.items()}
    pair = {"rigid": "rw", "elastic": "ew"}
    series = {"rigid": ["rw", "rw"], "elastic": ["ew", "ew"]}
    comparisons = {"comparison": pair, "floor": pair, "speed_series": series, "diameter_series": series, "metro": pair}
    track_modes = {analyse_wear.TRACK_MODE: 420.0}
    frequencies = {"bending_frequency": 117.0, "wheel_track_resonance": 37.0, "track_modes": track_modes}
    receptance = xr.Dataset({"pinned_pinned_frequency": 1135.0})
    ds = analyse_wear.analyse(polygons, cases, comparisons, frequencies, receptance, sleeper_spacing=0.6)
    text = "\n".join(build_report.wear_section(ds))
    assert "## Polygonal wear of the wheels (beyond the study)" in text
    for name in ("rw", "ew"):
        row = next(line for line in text.splitlines() if line.startswith(f"| {name} |"))
        assert f"| {int(ds['dominant_order'].sel(case=name))} |" in row
    assert "- EW - RW (ew - rw): largest difference of growth" in text
    assert "- floor (EW with bending modes x50) - RW (ew - rw)" in text
    assert "constant-frequency law, rigid" in text and "peak orders" in text


def test_the_archived_polygon_drops_only_what_its_orders_give():
    from wear import WheelOutOfRoundness

    ds = synthetic_polygon("rw", "rigid", iterations=2)
    reduced = load_script("build_archive").reduce_polygon(ds)
    assert "radius_deviation" not in reduced and "angle" not in reduced.dims
    for name in ("amplitude", "phase", "growth_rate_db", "distance", "nominal_radius"):
        np.testing.assert_array_equal(reduced[name].values, ds[name].values)
    last = reduced.isel(iteration=-1, wheel=0)
    wheel = WheelOutOfRoundness(float(last["nominal_radius"]), last["amplitude"].values, last["phase"].values)
    np.testing.assert_allclose(
        wheel.deviation(ds["angle"].values), ds["radius_deviation"].isel(iteration=-1, wheel=0), rtol=0, atol=1e-18
    )


@pytest.mark.slow
def test_halving_the_wear_step_changes_the_dominant_growth_by_less_than_5_percent(tmp_path):
    # The coupled loop with braked wheels (mu_t = -0.03: the orders grow) and the step limit
    # max_fraction 0.2 against 0.1: the first iteration is the same run (same state, same wheel
    # angles), the second starts from a step or half a step of wear, with the same angles: the mean
    # growth rate of the dominant order over the eight wheels differs by less than 5 % (measured:
    # order 18, 0.09 %)
    case = {"speed_kmh": 300.0, "model": "rigid", "traction_coefficient": -0.03}
    rates = []
    for fraction in (0.2, 0.1):
        wear = short_wear(
            iterations=2, block=2, record_revolutions=2, step={**CONFIG["wear"]["step"], "max_fraction": fraction}
        )
        output = tmp_path / f"{fraction}.nc"
        wear_block.main(inputs(), str(output), "probe", case, wear, CONFIG["dynamics"], 0, str(tmp_path / "b.log"))
        with xr.open_dataset(output) as ds:
            rates.append(ds["growth_rate"].isel(iteration=slice(0, 2)).mean("wheel").values)
            steps = ds["step_distance"].values
    np.testing.assert_array_equal(rates[0][0], rates[1][0])
    dominant = int(np.argmax(rates[0][0]))
    assert rates[0][0][dominant] > 0
    assert abs(rates[1][1][dominant] / rates[0][1][dominant] - 1.0) < 0.05
    assert steps[0] > 0
