"""Coupled vehicle/track model: static loads, rest on a perfect track, harmonic response, time step."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import yaml

from dynamics.contact.model import _FIELDS
from dynamics.simulate import CaseError, ContactTableExit, _contact_exit_message, build, run
from dynamics.system import ContactState, _patch_loads
from dynamics.vehicle import GRAVITY
from parameters import ParameterError, load_parameter_set
from tests.shipped import build_inputs, parameter_path
from wear.roughness import WheelOutOfRoundness

REPOSITORY = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((REPOSITORY / "workflow" / "config" / "config.yaml").read_text())


@pytest.fixture(scope="module")
def inputs():
    return build_inputs()


def short_case(speed_kmh, duration, amplitude=5.0e-5, wavelength=1.18, **settings):
    case = {
        "speed_kmh": speed_kmh,
        "duration": duration,
        "excitation": {"type": "harmonic", "wavelength": wavelength, "amplitude": amplitude},
    }
    same_speed = [c for c in CONFIG["cases"].values() if c["speed_kmh"] == speed_kmh and "time_step" in c]
    if same_speed:  # the configured step of this speed (creep-damping bound)
        case["time_step"] = same_speed[0]["time_step"]
    return case, {**CONFIG["dynamics"], "lead_in": 0.05, **settings}


def test_static_wheel_loads_are_the_weight_share(inputs):
    case, settings = short_case(300.0, 0.01)
    built = build("static", case, settings, **inputs)
    p = inputs["vehicle_values"]
    mass = p["carbody_mass"] + 2 * p["frame_mass"] + 4 * p["wheelset_mass"]
    share = mass * GRAVITY / 8
    np.testing.assert_allclose(built.wheel_load, share, rtol=5e-3)  # issue: within 0.5 %
    # and the coupled system starts in equilibrium: the vertical forces on the wheelsets balance to
    # well under 0.1 % of a wheel load (residual of the relaxed fixed-point solution)
    system = built.system
    a = system.acceleration(0.0, built.u0, built.v0)
    veh = system.vehicle
    for i in range(1, 5):
        k = veh.dof(f"wheelset_{i}.vertical")
        assert abs(a[k] * veh.mass[k]) < 1e-3 * share


def test_vehicle_stays_at_rest_on_a_perfect_track(inputs):
    # No irregularity (amplitude 1e-12 m): symmetric vehicle, symmetric track. No lateral motion
    # may appear; the wheel loads keep the static share on average and vary only with the
    # track stiffness under the moving wheels, i.e. at the sleeper-passing frequency v / d.
    case, settings = short_case(300.0, 0.2, amplitude=1e-12, lead_in=0.1)
    built = build("rest", case, settings, **inputs)
    ds = run(built, settings)
    assert np.abs(ds.wheelset_lateral).max() < 1e-9
    assert np.abs(ds.carbody_lateral).max() < 1e-9 and np.abs(ds.carbody_roll).max() < 1e-9
    share = built.wheel_load.mean()
    assert abs(float(ds.normal_force.mean()) / share - 1) < 3e-3
    force = ds.normal_force.sel(wheelset=1, side="left").values
    d = inputs["track_values"]["sleeper_spacing"]
    assert dominant_frequency(force, float(ds.time[1] - ds.time[0])) == pytest.approx(built.speed / d, abs=1.0)
    drift = ds.carbody_vertical.values
    assert abs(drift[-1] - drift[0]) < 1e-5  # m over 0.2 s
    # the run records its gyroscopic model and growth detector
    assert ds.attrs["gyroscopic"] == "rigid" and ds.attrs["yaw_dampers"] == 4
    # (round-off-level lateral motion: the detector's rate is recorded whatever its amplitude)
    assert ds.attrs["lateral_growth_amplitude"] < 1e-9 and isinstance(ds.attrs["lateral_instability"], str)
    # only the pitch of frames and carbody moves the damper ends longitudinally (their height
    # differs from the bodies' centres): the same small force left and right, no yaw moment
    force = ds.yaw_damper_force.values
    assert np.abs(force).max() < 10.0  # N
    np.testing.assert_allclose(force[:, 0], force[:, 1], atol=1e-5)  # N; 2e-6 measured (contact search rounding)


def dominant_frequency(signal, dt):
    """Peak of the zero-padded Hann periodogram, refined by a parabola through its three bins."""
    n = 16 * len(signal)
    spectrum = np.abs(np.fft.rfft((signal - signal.mean()) * np.hanning(len(signal)), n))
    f = np.fft.rfftfreq(n, dt)
    k = int(np.argmax(spectrum))
    a, b, c = np.log(spectrum[k - 1 : k + 2])
    return f[k] + 0.5 * (a - c) / (a - 2 * b + c) * (f[1] - f[0])


def test_harmonic_irregularity_drives_the_force_at_the_passing_frequency(inputs):
    # 300 km/h over a 1.18 m harmonic: the vertical force oscillates at v / lambda = 70.6 Hz. The
    # peak of the zero-padded periodogram of a 0.4 s record, refined by a parabola through the
    # three highest bins, locates a clean line to far better than 1 Hz (the sleeper-passing line
    # at 139 Hz is weaker).
    case, settings = short_case(300.0, 0.4)
    built = build("harmonic", case, settings, **inputs)
    ds = run(built, settings)
    force = ds.vertical_force.sel(wheelset=1, side="left").values
    peak = dominant_frequency(force, float(ds.time[1] - ds.time[0]))
    assert abs(peak - built.speed / 1.18) < 1.0


def test_spooled_run_writes_the_samples_it_would_hold(inputs, tmp_path, monkeypatch):
    # A run whose samples go to a file in blocks (the pipeline's runs, memory independent of the
    # duration) gives the dataset of the run that holds them: every variable and coordinate to the
    # bit, the same attributes; time is the file's unlimited dimension, the variables compressed.
    # Blocks of 96 samples: 0.1 s at 4 kHz is 401 samples, four full blocks and a partial one.
    monkeypatch.setattr("dynamics.output.SPOOL_BLOCK", 96)
    case, settings = short_case(300.0, 0.1, lead_in=0.02)
    built = build("spool", case, settings, **inputs)
    held = run(built, settings)
    with run(built, settings, path=tmp_path / "run.nc") as spooled:
        assert held.sizes["time"] == 401 and set(spooled.variables) == set(held.variables)
        for name, var in held.variables.items():
            np.testing.assert_array_equal(spooled[name].values, var.values, err_msg=name)
            assert spooled[name].attrs == var.attrs, name
        assert spooled.attrs.keys() == held.attrs.keys()
        for key, value in held.attrs.items():
            np.testing.assert_array_equal(spooled.attrs[key], value, err_msg=key)
        assert spooled.encoding["unlimited_dims"] == {"time"}
        assert spooled["vertical_force"].encoding["zlib"] and spooled["vertical_force"].encoding["chunksizes"][0] == 96
    with pytest.raises(CaseError, match="dynamics.output_dtype: expected one of.*'float16'"):
        run(built, {**settings, "output_dtype": "float16"}, path=tmp_path / "bad.nc")
    assert not (tmp_path / "bad.nc").exists()


def test_compiled_acceleration_is_that_of_the_contact_state(inputs):
    # On the modal track an acceleration runs in two compiled passes around the contact model; it
    # must give the numbers of the general path (contact_state, contact_forces, the track's and
    # the vehicle's forces) bit for bit, accelerations and creep-damping solve alike, at a
    # perturbed state under white noise that differs between the rails
    case, settings = short_case(200.0, 0.01)
    case["excitation"] = {"type": "white_noise", "level": 1e-10, "max_frequency": 500.0, "seed": 3}
    case["excitation"]["rails"] = "independent"
    built = build("compiled", case, settings, **inputs)
    system = built.system
    rng = np.random.default_rng(7)
    u = built.u0 * (1.0 + 0.05 * rng.standard_normal(built.u0.size)) + 1e-6 * rng.standard_normal(built.u0.size)
    v = built.v0 + 1e-3 * rng.standard_normal(built.v0.size)
    r = 1e-3 * rng.standard_normal(u.size)
    results = []
    for compiled in (True, False):
        system._sampled_track = compiled
        a, solve = system.acceleration_and_damping(0.0123, u, v)
        results.append((a, solve(r.copy(), 3e-5)))
    (a, solved), (a_general, solved_general) = results
    np.testing.assert_array_equal(a, a_general)
    np.testing.assert_array_equal(solved, solved_general)
    assert np.abs(solved - r).max() > 1e-6 * np.abs(r).max()  # the solve does something


def test_sample_at_the_steps_poses_is_the_sample_evaluated_anew(inputs):
    # An output sample after a step keeps that step's poses and patches (posed_at) and evaluates
    # only the velocity-dependent parts at its (centred) velocity: the contact state of the
    # general evaluation bit for bit, out-of-roundness included; the poses are those of the
    # last acceleration's time only, and none after forget_posed (a window remap)
    case, settings = short_case(300.0, 0.01)
    wheels = [WheelOutOfRoundness(0.46, np.array([0.0, 2e-5, 1e-5]), np.array([0.0, 0.3, 1.1]))] * 8
    built = build("posed", case, settings, **inputs, out_of_roundness=wheels)
    system = built.system
    rng = np.random.default_rng(5)
    u = built.u0 * (1.0 + 0.05 * rng.standard_normal(built.u0.size)) + 1e-6 * rng.standard_normal(built.u0.size)
    v = built.v0 + 1e-3 * rng.standard_normal(built.v0.size)
    system.acceleration(0.0123, u, v)
    assert system.posed_at(0.0124) is None
    posed = system.posed_at(0.0123)
    centred = v + 1e-3 * rng.standard_normal(v.size)
    kept, anew = system.contact_state(0.0123, u, centred, posed=posed), system.contact_state(0.0123, u, centred)
    for name in ("normal_force", "creepage_lateral", "creepage_spin", "creep_force_lateral", "force", "rail_lateral"):
        np.testing.assert_array_equal(getattr(kept, name), getattr(anew, name), err_msg=name)
    assert not np.array_equal(kept.creepage_lateral, system.contact_state(0.0123, u, v).creepage_lateral)
    system.forget_posed()
    assert system.posed_at(0.0123) is None


def test_time_step_above_the_stability_bound_is_refused(inputs):
    # the highest track mode (4 modes per bay: 9.3 kHz) no longer bounds the step near 34 us: the
    # rail modes above omega dt = 1 take their stiffness implicitly (dynamics.integrate), and the
    # stepped system's highest frequency, the wheel's Hertz spring over the rail modes as stepped
    # (2.2 kHz), bounds it near 147 us ...
    case, settings = short_case(300.0, 0.01)
    with pytest.raises(ValueError, match=r"time step dt = 0.0002 s is above the stability limit.*use dt <= 0.00016"):
        build("unstable", {**case, "time_step": 2.0e-4}, {**settings, "output_step": 8e-4}, **inputs)
    # ... nor does the creep damping on the rail head, f22 / V: it is implicit (24.9 us at 300 km/h
    # explicitly; tests/dynamics/test_creep_damping.py)
    built = build("stable", {**case, "time_step": 6.25e-5}, settings, **inputs)
    assert built.omega_max * 6.25e-5 < 1.7 and built.creep_damping == "implicit"


def test_leaving_the_contact_table_names_wheelset_time_and_displacement(inputs, tmp_path):
    # A 30 mm lateral (alignment) step of both rails 45 m into the section, reached by the front
    # wheelset after 0.06 s: the wheelsets cannot follow and leave the +-12 mm contact table;
    # the error names the wheelset, the time and its lateral displacement. No exponential growth
    # preceded it, so it does not say "lateral instability".
    case, settings = short_case(300.0, 0.2, lead_in=0.02)
    case["excitation"] = {
        "type": "harmonic",
        "wavelength": 4.0,
        "amplitude": 0.03,
        "direction": "lateral",
        "lead_in": 45.0,
    }
    built = build("step", case, settings, **inputs)
    with pytest.raises(
        ContactTableExit, match=r"wheelset \d left the contact table at t = [\d.]+ s with a lateral"
    ) as error:
        run(built, settings)
    assert "lateral instability" not in str(error.value)
    # a run writing its samples to a file says the same, from the samples read back
    with pytest.raises(ContactTableExit) as spooled:
        run(built, settings, path=tmp_path / "step.nc")
    assert str(spooled.value) == str(error.value)


def test_contact_exit_after_growth_says_lateral_instability():
    # The message of a run whose lateral envelope grew exponentially before it left the table.
    t = np.arange(0.0, 1.0, 2.5e-4)
    y = 1e-6 * np.exp(6.9 * t) * np.sin(2 * np.pi * 6.0 * t)
    history = (t, np.column_stack([y, 0.5 * y, 0 * y, 0 * y]))
    failure = {"t": 1.0, "y": np.array([0.0121, 0.006, 0.0, 0.0])}
    message = _contact_exit_message(failure, history, ValueError("relative lateral position outside"))
    assert message.startswith("lateral instability: wheelset 1 left the contact table at t = 1 s")
    assert "12.1 mm" in message and "grows at 6.9 1/s" in message


def test_gyroscopic_option_the_model_lacks_is_refused(inputs):
    case, settings = short_case(300.0, 0.01)
    with pytest.raises(CaseError, match="gyroscopic.*expected one of.*'eulerian'"):
        build("bad", case, {**settings, "gyroscopic": "eulerian"}, **inputs)


def test_bad_cases_name_the_key(inputs):
    case, settings = short_case(300.0, 0.01)
    with pytest.raises(CaseError, match="speed_kmh"):
        build("bad", {**case, "speed_kmh": -5.0}, settings, **inputs)
    with pytest.raises(CaseError, match="model"):
        build("bad", case, settings, **inputs, model="flexible")
    with pytest.raises(ValueError, match="type"):
        build("bad", {**case, "excitation": {"type": "sinusoid"}}, settings, **inputs)
    with pytest.raises(CaseError, match="track_length = 30.0 m is too short.*at least"):
        build("bad", case, {**settings, "track_length": 30.0}, **inputs)


@pytest.mark.parametrize(
    "name, key", [("contact", "gauge"), ("wheelset", "rolling_circle_y"), ("track", "rail_centroid_below_head")]
)
def test_missing_parameter_names_file_and_key(inputs, tmp_path, name, key):
    # build reads these keys from the ParameterSet, whose lookup names the file (a plain dict of
    # its values gave a bare KeyError)
    data = yaml.safe_load((parameter_path(name)).read_text())
    del data["entries"][key]
    path = tmp_path / f"{name}_short.yaml"
    path.write_text(yaml.safe_dump(data))
    case, settings = short_case(300.0, 0.01)
    with pytest.raises(ParameterError, match=rf"{name}_short\.yaml: missing key '{key}'"):
        build(
            "short",
            case,
            settings,
            **{
                **inputs,
                f"{name}_values": load_parameter_set(
                    path, references=REPOSITORY / "workflow" / "config" / "references.bib"
                ),
            },
        )


@pytest.mark.slow
def test_four_seconds_at_500_kmh_complete_with_bounded_lateral_motion(inputs):
    # Issue 12: the landed model (no yaw dampers) left the contact table 2 min into a 4 s run at
    # 500 km/h. With the yaw dampers and gyroscopic terms a run from a 1 mm lateral offset of
    # every wheelset on a perfect track completes, its lateral motion inside the contact table
    # (+-12 mm) and the run's growth detector recorded.
    case, settings = short_case(500.0, 4.0, amplitude=1e-12)
    built = build("offset", case, settings, **inputs)
    for i in range(1, 5):
        built.u0[built.vehicle.dof(f"wheelset_{i}.lateral")] += 1e-3
    ds = run(built, settings)
    assert float(ds.time[-1]) == pytest.approx(settings["lead_in"] + 4.0, abs=1e-3)
    assert float(np.abs(ds.wheelset_lateral).max()) < settings["contact_table"]["lateral_half_range"]
    assert np.isfinite(ds.attrs["lateral_growth_rate"])


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_a_wheel_following_the_irregular_rail_does_not_creep(side):
    # A wheel that follows a lateral kink of the rail exactly (lateral velocity V y', yawed by
    # y') and rolls over a vertical slope z' (vertical velocity V z') slips nowhere: no creepage,
    # and the lateral irregularity slope must not enter the slip a second time.
    V, r0, h = 80.0, 0.46, 0.1
    y_slope, z_slope = 2.0e-3, 1.5e-3
    disp = np.zeros((1, 6))
    disp[0, 5] = y_slope  # yaw
    rate = np.zeros((1, 6))
    rate[0, 1], rate[0, 2] = V * y_slope, V * z_slope
    contact = np.zeros((len(_FIELDS), 1, 1))  # zero contact angle, no load
    contact[_FIELDS.index("rolling_radius")] = r0
    creepage, creep, lever = np.empty((3, 1, 1)), np.empty((3, 1, 1)), np.empty((1, 1))
    arm, force, moment = np.empty((1, 1, 3)), np.empty((1, 1, 3)), np.empty((1, 1, 3))
    _patch_loads(
        np.array([side]),
        disp,
        rate,
        contact,
        np.zeros((3, 1)),
        np.array([z_slope]),
        V,
        r0,
        h,
        True,
        creepage,
        creep,
        arm,
        lever,
        force,
        moment,
    )
    np.testing.assert_allclose(creepage[:2, 0, 0], 0.0, atol=1e-12)


def test_patch_resultants_conserve_the_load_and_weight_by_it():
    # Two wheels with two patch slots: wheel 0 shares 30 kN / 10 kN between a tread and a flange
    # patch, wheel 1 carries nothing (its deepest patch is the second). Forces add up; positions
    # are the load-weighted mean (the centre of the normal pressure), the deepest patch without load.
    n, P = 2, 2
    fields = {f.name: np.zeros((n, P)) for f in dataclasses.fields(ContactState)}
    fields.update(force=np.zeros((n, P, 3)), moment=np.zeros((n, P, 3)), arm=np.zeros((n, P, 3)))
    fields["normal_force"] = np.array([[30e3, 10e3], [0.0, 0.0]])
    fields["wheel_contact_y"] = np.array([[0.004, -0.030], [0.002, -0.010]])
    fields["separation"] = np.array([[-5e-5, -2e-5], [3e-5, 1e-5]])
    fields["force"][..., 2] = fields["normal_force"]
    c = ContactState(**fields)
    np.testing.assert_allclose(c.total("normal_force"), [40e3, 0.0])
    np.testing.assert_allclose(c.wheel_force()[:, 2], [40e3, 0.0])
    np.testing.assert_allclose(c.resultant("wheel_contact_y"), [(30e3 * 0.004 - 10e3 * 0.030) / 40e3, -0.010])
    # one patch per wheel: the patch itself
    one = ContactState(**{k: v[:, :1] for k, v in fields.items()})
    np.testing.assert_array_equal(one.resultant("wheel_contact_y"), fields["wheel_contact_y"][:, 0])
