"""Moving track window: the remap of the state, the receptance at the wheels, a windowed run
against the full-length section, and the settings' checks."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from dynamics.integrate import integrate
from dynamics.simulate import CaseError, build, run
from dynamics.track import Track, TrackWindow, point_receptance, window_size
from dynamics.track.window import projection_matrices
from parameters import load_parameter_set
from tests.dynamics.test_track import pinned_pinned
from tests.shipped import build_inputs

REPOSITORY = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((REPOSITORY / "workflow" / "config" / "config.yaml").read_text())


@pytest.fixture(scope="module")
def values():
    from tests.conftest import PARAMETERS

    return dict(load_parameter_set(PARAMETERS / "track_zhai2004.yaml").values)


def test_projection_is_the_identity_without_shift_and_exact_on_a_shifted_sine_series():
    T, C = projection_matrices(160, 39, 0)
    np.testing.assert_allclose(T, np.eye(160), atol=1e-13)
    np.testing.assert_allclose(C, np.eye(160), atol=1e-13)
    # a field of the old basis that vanishes near the ends: its shifted samples, by the new basis
    M, n, shift = 40, 160, 5
    T, C = projection_matrices(n, M - 1, shift)
    x = np.linspace(0.0, M, 3001)
    beta = np.pi * np.arange(1, n + 1) / M
    for shapes, P, field in (
        (np.sin, T, np.exp(-(((x - 22.0) / 1.2) ** 2))),
        (np.cos, C, -2 * (x - 22.0) / 1.2**2 * np.exp(-(((x - 22.0) / 1.2) ** 2))),  # a slope: zero mean
    ):
        q = (2.0 / M) * np.trapezoid(field[:, None] * shapes(np.outer(x, beta)), x, axis=0)
        inside = x[x <= M - shift]
        np.testing.assert_allclose(
            shapes(np.outer(inside, beta)) @ (P @ q), shapes(np.outer(inside + shift, beta)) @ q, atol=1e-12
        )


@pytest.mark.parametrize("branches", ["both", "lower"])
def test_remap_conserves_a_static_deflection(values, branches):
    # the static deflection under the eight wheels of the car, its rear wheel at the shift point
    # (rear margin 20 m + 3 m shift) of a 72 m window (119 sleepers), remapped onto the window
    # moved on by 5 bays. The modal rail's static field has an algebraic tail (the ringing of
    # the truncated sine series at the loads, ~1e-5 of the peak 20 m away) that the remap must
    # cut at the dropped rear bays and at the old pinned end: measured, the vertical and lateral
    # deflections are kept within 1.0e-6 and 2.8e-7 of their peaks along the car (20-46 m),
    # 3.7e-6 at the rear and 2.5e-5 at the old front end; roll 6.6e-6, 2.4e-5, 1.6e-4
    N = 119
    track = Track(values, N, 4 * (N + 1), timoshenko_branches=branches)
    x_wheels, sides = np.repeat([23.0, 25.5, 40.5, 43.0], 2), np.tile([0, 1], 4)
    loads = (np.full(8, 70e3), np.full(8, 5e3), np.full(8, 100.0))
    u = track.static_deflection(x_wheels, sides, *loads)
    window = TrackWindow(track, 5, 20.0)
    x = np.linspace(window.shift + 1e-3, track.length - 1e-3, 1201)  # the overlap, positions of the run
    before = np.array([track.rail_state_at(x, side, u, u)[:3] for side in (0, 1)])
    sleepers_before = u[track._sleeper_block].reshape(5, N)[:, window.shift_bays :]
    states = (u.copy(), u.copy())
    assert window.follow(20.0 + window.shift - 0.01, states) is False  # not yet past rear margin + shift
    assert window.follow(20.0 + window.shift + 0.01, states) is True
    assert track.origin == pytest.approx(window.shift) and window.shifts == 1
    after = np.array([track.rail_state_at(x, side, states[0], states[0])[:3] for side in (0, 1)])
    error = np.abs(after - before).max(axis=0) / np.abs(before).max(axis=(0, 2))[:, None]
    car = (x >= 20.0) & (x <= 46.0)
    np.testing.assert_array_less(error[:, car].max(axis=1), [1.5e-6, 1.5e-6, 1e-5])
    np.testing.assert_array_less(error.max(axis=1), [5e-5, 5e-5, 3e-4])
    sleepers_after = states[0][track._sleeper_block].reshape(5, N)
    np.testing.assert_array_equal(sleepers_after[:, : N - window.shift_bays], sleepers_before)
    assert not sleepers_after[:, N - window.shift_bays :].any()  # the entering sleepers at rest
    np.testing.assert_array_equal(states[0], states[1])
    window.reset()
    assert track.origin == 0.0 and window.shifts == 0


@pytest.mark.parametrize("branches", ["both", "lower"])
def test_undamped_window_conserves_energy_through_its_shifts(values, branches):
    # The undamped track (no pad or ballast dampers), a moving wave packet around mid-window: the
    # static deflection under the car's eight wheel loads and a velocity of the same shape (300 u,
    # the energy about half kinetic). The energy 1/2 (v M v + u K u) on the window moved on by one
    # shift equals the one before to 8.6e-7 (measured, both Timoshenko variants: the algebraic tail
    # of the modal rail cut at the dropped rear bays). Free vibration by Zhai's method (5 us, the
    # top mode at omega dt = 0.29), the window shifted three times in 6 ms: its energy follows that
    # of the same run on the fixed window to 1.0e-5 (two branches; 1.8e-6 lower branch), within the
    # scheme's own oscillation of the energy (2.4e-5), so the shifts neither add nor remove energy
    # beyond the cut tails
    from tests.dynamics.test_track import undamped

    N = 119
    track = Track(undamped(values), N, 4 * (N + 1), timoshenko_branches=branches)
    x_wheels, sides = np.repeat([25.0, 27.5, 42.5, 45.0], 2), np.tile([0, 1], 4)
    u0 = track.static_deflection(x_wheels, sides, np.full(8, 70e3), np.full(8, 5e3), np.full(8, 100.0))
    v0 = 300.0 * u0
    zero = np.zeros(track.n_dof)

    def energy(u, v):
        return 0.5 * v @ (track.mass * v) + 0.5 * u @ track.internal_force(u, zero)

    window = TrackWindow(track, 5, 20.0)
    initial = energy(u0, v0)
    states = (u0.copy(), v0.copy())
    assert window.follow(20.0 + window.shift + 0.01, states)
    assert abs(energy(*states) / initial - 1) < 2e-6

    def acceleration(t, u, v):
        return -track.internal_force(u, zero) / track.mass

    def remap(t, u, v, a, a_prev):
        return window.follow(20.0 + window.shift - 0.01 + 1500.0 * t, (u, v, a, a_prev))

    energies = {}
    for moving in (False, True):
        window.reset()
        record = []

        def store(t, u, v, a, record=record):
            record.append(energy(u, v))

        integrate(
            acceleration,
            u0,
            v0,
            (0.0, 0.006),
            5e-6,
            save=(),
            stride=20,
            callback=store,
            remap=remap if moving else None,
        )
        energies[moving] = np.array(record)
    assert window.shifts == 3
    oscillation = np.abs(energies[False] / initial - 1).max()
    assert 1e-5 < oscillation < 5e-5  # the scheme's own, O((omega dt)^2)
    assert np.abs(energies[True] / energies[False] - 1).max() < 0.8 * oscillation
    window.reset()


def test_receptance_of_the_window_at_the_wheels_is_that_of_the_long_track(values):
    # the 65 m window (72 m: 119 sleepers) at its extreme wheel positions (rear wheel 20 m past
    # the left end, front wheel 20 m before the right end) against a point mid-way along a 150 m
    # track at the same place relative to the sleepers, both with the production rail (4 modes
    # per bay, lower branch); the undamped pinned-pinned mode (its modal amplitude falls as 1/L)
    # is excluded within +-2 %. Measured: below 4e-4 up to 3 kHz (with 2 modes per bay the
    # different truncations of the two lengths give 2.5 % at 3 kHz)
    d = values["sleeper_spacing"]
    N, _ = window_size(65.0, 3.0, d, vehicle_length=20.0, end_margin=20.0, travel=0.35)
    x_window = np.array([20.0, (N + 1) * d - 20.0])
    x_long = x_window + np.round((75.0 - x_window) / d) * d
    f_pp = pinned_pinned(values)
    f = np.r_[np.geomspace(10, 3000, 13), np.linspace(1000, 1300, 7)]
    f = f[np.abs(f / f_pp - 1) > 0.02]
    Hw = point_receptance(values, x_window, f, n_sleepers=N, n_modes=4 * (N + 1), timoshenko_branches="lower")
    Hl = point_receptance(values, x_long, f, n_sleepers=249, n_modes=4 * 250, timoshenko_branches="lower")
    np.testing.assert_array_less(np.abs(Hw / Hl - 1), 1e-3)


def test_window_settings_are_checked_and_named():
    with pytest.raises(ValueError, match=r"dynamics.track_window = 50 m is too short.*at least 63.35 m"):
        window_size(50, 3.0, 0.6, vehicle_length=20.0, end_margin=20.0, travel=0.35)
    for shift in (3.1, 0.0, -1.2, "3"):
        with pytest.raises(ValueError, match=r"dynamics.track_window_shift.*whole number of sleeper bays"):
            window_size(80, shift, 0.6, vehicle_length=20.0, end_margin=20.0, travel=0.35)
    assert window_size(80, 3.0, 0.6, vehicle_length=20.0, end_margin=20.0, travel=0.35) == (134, 5)


@pytest.fixture(scope="module")
def inputs():
    return build_inputs()


def test_build_refuses_a_short_window_naming_the_setting(inputs):
    case = dict(CONFIG["cases"]["harmonic_v300"], duration=0.01)
    settings = {**CONFIG["dynamics"], "lead_in": 0.01, "track_window": None}
    with pytest.raises(CaseError, match=r"case 'bad': dynamics.track_window = 40 m is too short"):
        build("bad", case, {**settings, "track_window": 40.0}, **inputs)
    with pytest.raises(CaseError, match=r"dynamics.track_window_shift = 1.0 m"):
        build("bad", case, {**settings, "track_window": 80.0, "track_window_shift": 1.0}, **inputs)
    assert build("default", case, settings, **inputs).window is None


@pytest.mark.slow
def test_windowed_run_matches_the_full_length_track(inputs):
    # 500 km/h harmonic case, production step, rigid wheelsets, 0.3 s after a 0.2 s lead-in: the
    # wheel/rail forces of a 65 m window against the full-length section within 1 % RMS of
    # their dynamic part, per wheel
    case = dict(CONFIG["cases"]["harmonic_v500"], duration=0.3)
    settings = {**CONFIG["dynamics"], "track_window": None}  # the full-length section
    full = run(build("full", case, settings, **inputs), settings)
    windowed_settings = {**settings, "track_window": 65.0}
    built = build("window", case, windowed_settings, **inputs)
    assert built.track.length < 0.6 * full.attrs["track_length"]
    windowed = run(built, windowed_settings)
    assert windowed.attrs["track_window_shifts"] == 23
    np.testing.assert_array_equal(windowed["time"], full["time"])
    for name in ("vertical_force", "lateral_force"):
        a, b = full[name].values, windowed[name].values
        dynamic = np.sqrt(np.mean((a - a.mean(axis=0)) ** 2, axis=0))
        error = np.sqrt(np.mean((a - b) ** 2, axis=0))
        np.testing.assert_array_less(error, 0.01 * dynamic, err_msg=name)


def test_float32_records_keep_the_time_in_float64():
    from dynamics.output import Records

    records = Records(None, 3, "float32")
    for k in range(3):
        records.append({"time": 1.0 + k * 2.5e-4 + 1e-12, "vertical_force": np.full(8, 70e3 + k / 3)})
    assert records["time"].dtype == np.float64 and records["time"][1] == 1.0 + 2.5e-4 + 1e-12
    assert records["vertical_force"].dtype == np.float32
    np.testing.assert_allclose(records["vertical_force"][:, 0], 70e3 + np.arange(3) / 3, rtol=1e-7)


def line_amplitude(t, x, frequency):
    """Amplitude of the component of ``x`` (time, ...) at ``frequency`` [Hz], least squares with a mean."""
    w = 2 * np.pi * frequency * t
    basis = np.column_stack([np.cos(w), np.sin(w), np.ones_like(w)])
    c = np.linalg.lstsq(basis, x.reshape(len(t), -1), rcond=None)[0]
    return np.hypot(c[0], c[1])


@pytest.mark.slow
def test_window_keeps_diff_the_sleeper_passing_line_and_the_slow_lateral_forces(inputs):
    # The accuracy, window (65 m) against the full section: DIFF = EW - RW of the vertical
    # force at v / lambda within 2 % at 500 km/h (0.3 s), the sleeper-passing line v / d of the
    # vertical force within 2 %, and at 200 km/h under white noise (implicit creep damping) the
    # vertical and lateral forces within 1 % RMS of their dynamic part
    from fem.dataset import wheelset_modes_dataset
    from fem.wheelset import geometry_from_parameters, wheelset_modes

    geometry = geometry_from_parameters(inputs["wheelset_values"])
    fe = wheelset_modes(geometry, max_frequency=200.0, refinement=0, n_axle_samples=221)
    modes = wheelset_modes_dataset(fe, geometry, refinement=0)
    settings = {**CONFIG["dynamics"], "track_window": None}  # the full-length section
    windowed = {**settings, "track_window": 65.0}

    def runs(case, chosen, models):
        return {m: run(build("w", case, chosen, **inputs, wheelset_modes=modes, model=m), chosen) for m in models}

    case = dict(CONFIG["cases"]["harmonic_v500"], duration=0.3)
    full, window = runs(case, settings, ("rigid", "elastic")), runs(case, windowed, ("rigid", "elastic"))
    t = full["rigid"]["time"].values
    speed = full["rigid"].attrs["speed"]
    passing, sleeper = speed / case["excitation"]["wavelength"], speed / inputs["track_values"]["sleeper_spacing"]

    def diff(r):
        return r["elastic"]["vertical_force"].values - r["rigid"]["vertical_force"].values

    np.testing.assert_allclose(
        line_amplitude(t, diff(window), passing), line_amplitude(t, diff(full), passing), rtol=0.02
    )
    for model in ("rigid", "elastic"):
        np.testing.assert_allclose(
            line_amplitude(t, window[model]["vertical_force"].values, sleeper),
            line_amplitude(t, full[model]["vertical_force"].values, sleeper),
            rtol=0.02,
        )
    case = dict(CONFIG["cases"]["white_noise_v200"], duration=0.3)
    full, window = runs(case, settings, ("rigid",)), runs(case, windowed, ("rigid",))
    assert window["rigid"].attrs["creep_damping"] == "implicit"
    for name in ("vertical_force", "lateral_force"):
        a, b = full["rigid"][name].values, window["rigid"][name].values
        dynamic = np.sqrt(np.mean((a - a.mean(axis=0)) ** 2, axis=0))
        np.testing.assert_array_less(np.sqrt(np.mean((a - b) ** 2, axis=0)), 0.01 * dynamic, err_msg=name)
