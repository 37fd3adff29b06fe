"""dynamics.stability: linear modes of the vehicle on rigid and lumped flexible rails against closed
forms and the time domain."""

import numpy as np
import pytest
import scipy.optimize
import scipy.signal
import xarray as xr

from dynamics import stability
from dynamics.contact.model import centred_contact
from dynamics.integrate import integrate
from dynamics.system import RailGeometry
from dynamics.track.lumped import lumped_rails
from dynamics.vehicle import YAW_DAMPER_KEYS, Vehicle
from tests.shipped import CONFIG, build_inputs


@pytest.fixture(scope="module")
def model():
    """Vehicle values, contact, rail geometry and nominal radius of the shipped sets."""
    inputs = build_inputs()
    c, ws = inputs["contact_values"], inputs["wheelset_values"]
    ct = CONFIG["dynamics"]["contact_table"]
    r0, b0 = c["nominal_rolling_radius"], ws["rolling_circle_y"]
    contact, eta0, (rail_y, rail_z) = centred_contact(
        inputs["wheel"],
        inputs["rail"],
        c,
        rolling_circle_y=b0,
        lateral_half_range=ct["lateral_half_range"],
        roll_half_range=ct["roll_half_range"],
        n_lateral=ct["n_lateral"],
        n_roll=ct["n_roll"],
    )
    geometry = RailGeometry(rail_y, rail_z, b0, r0, inputs["track_values"]["rail_centroid_below_head"])
    return dict(
        values=dict(inputs["vehicle_values"].values),
        contact=contact,
        eta0=eta0,
        geometry=geometry,
        track_values=inputs["track_values"],
    )


@pytest.fixture(scope="module")
def rails(model):
    return lumped_rails(model["track_values"])


def test_free_wheelset_kinematic_mode_at_klingels_frequency(model):
    # Wheelsets without longitudinal and lateral guidance at 10 m/s: the linear model's
    # lateral wheelset mode is Klingel's kinematic oscillation, omega = V sqrt(lambda / (r0 b0)),
    # with lambda the tangent conicity of the centred contact (the linear model's), and nearly
    # undamped. Within 5 % (as the time-domain Klingel test): inertia, the gravitational stiffness
    # and the spin creep shift it (measured +4 %).
    values = dict(model["values"])
    for key in ("primary_stiffness_longitudinal", "primary_stiffness_lateral", "primary_damping_lateral"):
        values[key] = 0.0
    g = model["geometry"]
    V = 10.0
    m, _, _ = stability.linear_modes(Vehicle(values, g.nominal_radius), model["contact"], g, V)
    lam = stability.centred_conicity(model["contact"], model["eta0"])
    f_klingel = V * np.sqrt(lam / (g.nominal_radius * g.wheel_lateral)) / (2 * np.pi)
    wheelset = m.participation[:, 3:].sum(axis=1) > 0.5 * m.lateral_share
    k = np.flatnonzero(wheelset & m.is_lateral() & (m.frequency > 0))
    nearest = k[np.argmin(np.abs(m.frequency[k] - f_klingel))]
    assert m.frequency[nearest] == pytest.approx(f_klingel, rel=0.05)
    assert abs(m.damping_ratio[nearest]) < 0.05


def test_conicity_contact_has_its_conicity_and_keeps_the_rest(model):
    contact, eta0 = model["contact"], model["eta0"]
    quasi = stability.ConicityContact(contact, 0.3, eta0)
    assert stability.centred_conicity(quasi, eta0) == pytest.approx(0.3, rel=1e-6)
    # at the centred pose and at the model's own conicity it is the model
    pose = dict(wheel_vertical=0.0, wheel_roll=0.0, rail_lateral=0.0, rail_vertical=0.0, rail_roll=0.0)
    y = eta0 + np.array([-2e-4, 0.0, 3e-4])
    base, same = (
        contact.evaluate(y, **pose),
        stability.ConicityContact(contact, quasi.tangent, eta0).evaluate(y, **pose),
    )
    for name in base:
        np.testing.assert_allclose(same[name], base[name], rtol=1e-12, atol=1e-15, err_msg=name)
    changed = quasi.evaluate(y, **pose)
    assert changed["rolling_radius"][1] == base["rolling_radius"][1]
    assert np.array_equal(changed["normal_force"], base["normal_force"])
    for conicity in (0.0, 0.5 * quasi.tangent, np.nan):
        with pytest.raises(ValueError, match="conicity: expected a number at or above the contact's own conicity"):
            stability.ConicityContact(contact, conicity, eta0)


def test_free_wheelset_on_a_conicity_contact_at_klingels_frequency(model):
    # the quasi-linear contact of conicity 0.3: the free wheelset's kinematic mode at Klingel's
    # frequency of that conicity (within 5 %, as for the model's own conicity above)
    values = dict(model["values"])
    for key in ("primary_stiffness_longitudinal", "primary_stiffness_lateral", "primary_damping_lateral"):
        values[key] = 0.0
    g, V, lam = model["geometry"], 10.0, 0.3
    quasi = stability.ConicityContact(model["contact"], lam, model["eta0"])
    m, _, _ = stability.linear_modes(Vehicle(values, g.nominal_radius), quasi, g, V)
    f_klingel = V * np.sqrt(lam / (g.nominal_radius * g.wheel_lateral)) / (2 * np.pi)
    wheelset = m.participation[:, 3:].sum(axis=1) > 0.5 * m.lateral_share
    k = np.flatnonzero(wheelset & m.is_lateral() & (m.frequency > 0))
    assert m.frequency[k[np.argmin(np.abs(m.frequency[k] - f_klingel))]] == pytest.approx(f_klingel, rel=0.05)


def test_quasi_linear_critical_speed_falls_with_conicity(model):
    # on rigid rails: at the model's own conicity the linear critical speed of the model; above it
    # lower, the bogie hunting (Wickens 2003: V_c falls with the conicity)
    g, contact, eta0 = model["geometry"], model["contact"], model["eta0"]
    vehicle = Vehicle(model["values"], g.nominal_radius)
    speeds = np.arange(100.0, 1300.0, 100.0) / 3.6
    tangent = stability.centred_conicity(contact, eta0)
    own, higher, highest = stability.quasi_linear_critical_speeds(
        vehicle, contact, eta0, g, [tangent, 0.2, 0.4], speeds
    )
    _, zeta = stability.speed_sweep(vehicle, contact, g, speeds)
    reference = stability.critical_speed(vehicle, contact, g, speeds, zeta)
    assert own.speed == pytest.approx(reference.speed, abs=0.1)
    assert reference.speed > higher.speed > highest.speed
    assert higher.mode_kind == highest.mode_kind == "bogie hunting"
    # the speeds are taken up to the first unstable one: the result of the whole sweep, to the bit
    quasi = stability.ConicityContact(contact, 0.4, eta0)
    _, zeta = stability.speed_sweep(vehicle, quasi, g, speeds)
    first = np.flatnonzero(zeta <= 0)[0]
    assert 0 < first < zeta.size - 1  # a crossing inside the list, with speeds after it
    assert stability.critical_speed(vehicle, quasi, g, speeds, zeta) == highest


def _time_domain_mode(model, values, V, mode, duration, dt, track=None):
    """Frequency [Hz] and decay rate [s-1] of the coupled model on a perfect track (``track``:
    rigid by default) started in ``mode`` of the linear model (the real part of its eigenvector,
    largest displacement 10 um)."""
    g = model["geometry"]
    vehicle = Vehicle(values, g.nominal_radius)
    m, system, (u0, v0) = stability.linear_modes(vehicle, model["contact"], g, V, track=track)
    k = mode(m)
    n, nm, nv = system.n_vehicle + system.track.n_dof, system.n_first_order, system.n_vehicle
    X = m.vector[k]
    X = X * np.exp(-1j * np.angle(X[np.argmax(np.abs(X[:nv]))]))  # largest vehicle displacement real
    x = X.real * 1e-5 / np.abs(X[:nv]).max()
    u, v = u0.copy(), v0.copy()
    u[:n] += x[:n]
    v[:n] += x[n : 2 * n]
    v[n : n + nm] += x[2 * n :]
    r = integrate(system.acceleration, u, v, (0.0, duration), dt, save=("u",), first_order=nm)
    dof = int(np.argmax(np.abs(m.shape[k]) * np.sqrt(system.mass[:n])))
    y = r.u[:, dof] - u0[dof]
    s = m.eigenvalue[k]

    def model_signal(t, a, b, sigma, omega):
        return np.exp(sigma * t) * (a * np.cos(omega * t) + b * np.sin(omega * t))

    guess = (y[0], 0.0, 0.9 * s.real, 1.1 * s.imag)  # started off the linear values
    (_, _, sigma, omega), _ = scipy.optimize.curve_fit(model_signal, r.t, y, p0=guess, maxfev=20000)
    return m, k, omega / (2 * np.pi), -sigma


@pytest.mark.parametrize(
    "which, duration, dt",
    [("least damped lateral", 0.1, 1.0e-5), ("least damped hunting", 4.0, 1.0e-4)],
)
def test_linear_modes_match_the_time_domain_at_300_kmh(model, which, duration, dt):
    # The coupled time-domain model started in one linear mode (10 um) keeps to it: its frequency
    # and decay rate agree with the eigenvalue within 5 % (issue 12). The least-damped lateral
    # mode is the wheelsets' roll on the contact stiffness (about 245 Hz); the least-damped
    # hunting mode, of the carbody (about 0.6 Hz).
    def mode(m):
        lateral = np.flatnonzero(m.is_lateral())
        if which == "least damped hunting":
            lateral = [k for k in lateral if m.kind(k).endswith("hunting")]
        return lateral[int(np.argmin(m.damping_ratio[lateral]))]

    m, k, f, decay = _time_domain_mode(model, model["values"], 300 / 3.6, mode, duration, dt)
    s = m.eigenvalue[k]
    assert f == pytest.approx(s.imag / (2 * np.pi), rel=0.05)
    assert decay == pytest.approx(-s.real, rel=0.05)


@pytest.mark.parametrize(
    "which, duration, dt",
    [("least damped lateral", 0.1, 1.0e-5), ("least damped hunting", 4.0, 1.0e-4)],
)
def test_flexible_rails_linear_modes_match_the_time_domain_at_300_kmh(model, rails, which, duration, dt):
    # The same check on the lumped flexible rails (16 rail DOFs): the least-damped lateral mode is
    # the wheelsets' roll (about 241 Hz, decaying at 16 1/s: the rails' lateral and roll
    # flexibility takes three quarters of the rigid track's 64 1/s), the least-damped hunting mode
    # the carbody's (0.63 Hz, 0.33 1/s against 0.40 1/s on the rigid track); within 5 % (measured
    # 2.6 % on the roll mode's decay rate, below 0.1 % otherwise).
    def mode(m):
        lateral = np.flatnonzero(m.is_lateral())
        if which == "least damped hunting":
            lateral = [k for k in lateral if m.kind(k).endswith("hunting")]
        return lateral[int(np.argmin(m.damping_ratio[lateral]))]

    m, k, f, decay = _time_domain_mode(model, model["values"], 300 / 3.6, mode, duration, dt, track=rails)
    s = m.eigenvalue[k]
    assert m.kind(k) == ("wheelset roll" if which == "least damped lateral" else "carbody hunting")
    assert f == pytest.approx(s.imag / (2 * np.pi), rel=0.05)
    assert decay == pytest.approx(-s.real, rel=0.05)


def test_yaw_dampers_raise_the_critical_speed(model):
    # Without yaw dampers the shipped vehicle hunts (bogie mode) from about 320 km/h on this
    # rigid track (the time-domain sweep of issue 12 found the growth changing sign near 350 km/h
    # on the flexible track); with them the damping ratio of every lateral mode stays positive
    # to 600 km/h.
    g = model["geometry"]
    speeds = np.array([250.0, 300.0, 350.0, 400.0, 600.0]) / 3.6
    result = {}
    for label, values in (
        ("without", {k: v for k, v in model["values"].items() if k not in YAW_DAMPER_KEYS}),
        ("with", model["values"]),
    ):
        vehicle = Vehicle(values, g.nominal_radius)
        zeta = []
        for V in speeds:
            m, _, _ = stability.linear_modes(vehicle, model["contact"], g, V)
            zeta.append(m.damping_ratio[stability.least_damped_lateral(m)])
        result[label] = stability.critical_speed(vehicle, model["contact"], g, speeds, zeta)
    assert 280 / 3.6 < result["without"].speed < 380 / 3.6
    assert result["without"].mode_kind == "bogie hunting"
    assert np.isnan(result["with"].speed)


@pytest.mark.parametrize("speeds, error", [([], "non-empty"), ([300, 200], "increasing"), ([0, 100], "positive")])
def test_bad_speed_list_refused(speeds, error):
    with pytest.raises(ValueError, match=f"stability.speeds_kmh.*{error}"):
        stability.check_speeds(speeds)


def test_lateral_growth_detector():
    # An exponentially growing oscillation at 6.9 1/s (the landed model's hunting at 500 km/h,
    # from round-off level) is flagged with its rate (to 1e-3: periods shorter than the segments,
    # the record median as the centre line); a decaying one and a stationary random response (a
    # forced run on an irregular track) are not.
    t = np.arange(0.0, 1.0, 2.5e-4)
    rng = np.random.default_rng(5)
    hunting = 1e-13 * np.exp(6.9 * t) * np.sin(2 * np.pi * 6.0 * t)
    decaying = 1e-3 * np.exp(-1.6 * t) * np.sin(2 * np.pi * 5.0 * t)
    forced = 1e-4 * rng.standard_normal(t.size)
    g = stability.lateral_growth(t, np.column_stack([decaying, hunting, forced]))
    assert g.unstable and g.column == 1
    assert g.rate == pytest.approx(6.9, rel=1e-3)
    assert g.factor == pytest.approx(np.exp(6.9 * 0.5), rel=0.05)  # the growth over the window
    assert "lateral instability" in g.message(["wheelset 1", "wheelset 2", "wheelset 3"])
    for y in (decaying, forced, np.zeros_like(t)):
        assert not stability.lateral_growth(t, y[:, None]).unstable


def test_stationary_band_limited_response_is_not_growth():
    # random lateral motion of the hunting and bogie band (3-30 Hz), 0.5-3 s records as the
    # runs': the segment maxima scatter, the growth factor stays below 3, none is flagged
    sos = scipy.signal.butter(4, [3.0, 30.0], btype="band", fs=4000.0, output="sos")
    rng = np.random.default_rng(11)
    for duration in (0.5, 1.0, 3.0):
        t = np.arange(0.0, duration, 2.5e-4)
        for _ in range(40):
            y = 1e-5 * scipy.signal.sosfilt(sos, rng.standard_normal((t.size + 8000, 4)), axis=0)[8000:]
            g = stability.lateral_growth(t, y)
            assert not g.unstable and g.factor < stability.GROWTH_FACTOR


def test_growth_needs_a_larger_factor_at_round_off_level():
    # growth at 3 1/s over the last 0.5 s: a factor of about 4 above the earlier motion, flagged
    # above the round-off amplitude, not below it (bursts of rounding noise reach such factors)
    t = np.arange(0.0, 1.0, 2.5e-4)
    shape = np.exp(3.0 * np.maximum(t - 0.5, 0.0)) * np.sin(2 * np.pi * 8.0 * t)
    assert stability.lateral_growth(t, 1e-6 * shape[:, None]).unstable
    low = stability.lateral_growth(t, 1e-13 * shape[:, None])
    assert not low.unstable and low.rate > 1.0 and low.factor > stability.GROWTH_FACTOR


def test_limit_cycle_measure():
    # half peak-to-peak over the last quarter: a steady offset does not count, a decaying
    # oscillation is not sustained, a constant one is, with its amplitude
    t = np.linspace(0.0, 4.0, 4001)
    steady = 2e-3 + 1e-4 * np.sin(2 * np.pi * 5.0 * t)
    decaying = 3e-3 * np.exp(-3.0 * t) * np.sin(2 * np.pi * 5.0 * t)
    amplitude, sustained = stability.limit_cycle(t, steady[:, None])
    assert sustained and amplitude == pytest.approx(1e-4, rel=1e-3)
    assert not stability.limit_cycle(t, decaying[:, None])[1]


def test_limit_cycle_amplitude_floor():
    # A slow decay (0.5 1/s: the ratio over the record is 0.37, above decay_ratio) is sustained by
    # the ratio alone; below the 0.01 mm floor it counts as decayed (the 1.7e-4 mm "limit cycle"
    # of the offset runs), above it as sustained, and a floor of 0 restores the ratio test.
    t = np.linspace(0.0, 4.0, 4001)
    shape = np.exp(-0.5 * t) * np.sin(2 * np.pi * 5.0 * t)
    assert stability.AMPLITUDE_FLOOR == pytest.approx(1e-5)
    tiny, sustained = stability.limit_cycle(t, 1e-6 * shape[:, None])
    assert not sustained and tiny < stability.AMPLITUDE_FLOOR
    assert stability.limit_cycle(t, 1e-6 * shape[:, None], floor=0.0)[1]
    amplitude, sustained = stability.limit_cycle(t, 1e-3 * shape[:, None])
    assert sustained and 1e-3 * np.exp(-0.5 * 4.0) < amplitude < 1e-3 * np.exp(-0.5 * 3.0)


def _tabulated_pair(monkeypatch, dr):
    """Replace the contact search of :func:`stability.equivalent_conicity_curve` by ``dr(y)``."""

    def fake(wheel, rail, y, contact_values):
        return xr.Dataset({"rolling_radius_difference": (("y",), dr(np.asarray(y)))})

    monkeypatch.setattr(stability, "track_wheelset_contact", fake)


def test_equivalent_conicity_of_a_conical_pair_is_its_cone_angle(monkeypatch):
    # dr = 2 lambda y: the first harmonic of dr(A sin wt) over 2 A is lambda at every amplitude
    lam = 0.15
    _tabulated_pair(monkeypatch, lambda y: 2 * lam * y)
    amplitudes = np.linspace(0.1, 8.0, 80) * 1e-3
    assert stability.equivalent_conicity_curve(None, None, {}, amplitudes) == pytest.approx(lam, rel=1e-9)


def test_equivalent_conicity_of_a_cubic_pair_is_its_describing_function(monkeypatch):
    # dr = 2 (lambda y + c y^3): (1/pi) int dr(A sin t) sin t dt / (2 A) = lambda + 3/4 c A^2
    # (the describing function of the cubic, Gelb and Vander Velde 1968); c such that the
    # conicity triples by 8 mm. Linear interpolation on the 0.01 mm grid: within 1e-5.
    lam, c = 0.1, 0.2 / (0.75 * 0.008**2)
    _tabulated_pair(monkeypatch, lambda y: 2 * (lam * y + c * y**3))
    a = np.array([0.1, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0]) * 1e-3
    assert stability.equivalent_conicity_curve(None, None, {}, a) == pytest.approx(lam + 0.75 * c * a**2, rel=1e-5)


def test_equivalent_conicity_of_the_profile_pair(model):
    # S1002 on UIC60 1:40: below the contact-point jump (0.1 mm) the tangent conicity of the
    # linear model (within 5 %, measured 3 %: the curvature of dr within 0.1 mm); at the jump the
    # conicity peaks (0.78 at 0.3 mm); at the EN 15302 amplitude of 3 mm about 0.185, the value
    # of compute_contact_geometry's dataset.
    inputs = build_inputs()
    a = np.array([0.1, 0.3, 3.0]) * 1e-3
    lam = stability.equivalent_conicity_curve(inputs["wheel"], inputs["rail"], inputs["contact_values"], a)
    assert lam[0] == pytest.approx(stability.centred_conicity(model["contact"], model["eta0"]), rel=0.05)
    assert lam[1] > 5 * lam[0]
    assert lam[2] == pytest.approx(0.185, abs=0.005)


@pytest.mark.parametrize("values", [[], None, [0.0, 1.0], [-1.0], [np.nan]])
def test_check_positive_names_the_key(values):
    with pytest.raises(ValueError, match="stability.nonlinear.offsets_mm"):
        stability.check_positive(values, "stability.nonlinear.offsets_mm")


def test_nonlinear_critical_speed_is_the_lowest_sustained_speed():
    speeds = np.array([200.0, 250.0, 300.0])
    assert stability.nonlinear_critical_speed(speeds, [[0, 0], [0, 1], [1, 1]]) == 250.0
    assert np.isnan(stability.nonlinear_critical_speed(speeds, [0, 0, 0]))


def test_dominant_frequency_of_a_sine():
    t = np.arange(0.0, 1.0, 1e-4)
    y = np.column_stack([1e-4 * np.sin(2 * np.pi * 3.0 * t), 2e-3 + 1e-3 * np.sin(2 * np.pi * 5.1 * t + 0.3)])
    assert stability.dominant_frequency(t, y) == pytest.approx(5.1, rel=1e-3)


@pytest.mark.slow
def test_subcritical_limit_cycle_of_the_offset_runs():
    # The configured (multi-point) contact on a rigid perfect track, 3 mm offset, 2 s: at
    # 225 km/h the motion decays below the amplitude floor (onto the centred, linear conicity,
    # stable there); at 250 km/h, far below the linear critical speed (581 km/h), it settles on a
    # limit cycle of about 0.45 mm (measured 0.452 mm, also from 1 mm, and over 4 s), the amplitude
    # at which the equivalent conicity is several times the centred one (0.62 at 0.5 mm).
    from dynamics.simulate import wheel_rail_contact_model

    inputs = build_inputs()
    c, ws, track = inputs["contact_values"], inputs["wheelset_values"], inputs["track_values"]
    settings = CONFIG["dynamics"]
    contact, _, geometry = wheel_rail_contact_model(
        inputs["wheel"], inputs["rail"], c, ws, track, settings, model=settings["contact_model"]
    )
    vehicle = Vehicle(dict(inputs["vehicle_values"].values), c["nominal_rolling_radius"])
    speeds = np.array([225.0, 250.0]) / 3.6
    sweep = stability.offset_sweep(
        vehicle, contact, geometry, speeds, [3e-3], 2.0, 1e-4, gyroscopic=settings.get("gyroscopic", "rigid")
    )
    assert list(sweep.sustained[:, 0]) == [False, True]
    assert sweep.amplitude[0, 0] < stability.AMPLITUDE_FLOOR
    assert sweep.amplitude[1, 0] == pytest.approx(4.5e-4, rel=0.05)
    assert sweep.critical_speed == pytest.approx(250.0 / 3.6)


@pytest.mark.slow
def test_quasi_linear_analysis_predicts_the_limit_cycle_at_300_kmh(model):
    # Describing-function consistency: on the falling branch of the pair's conicity curve (past
    # its tread-contact peak), the amplitude whose equivalent conicity has its linear critical
    # speed at 300 km/h is the amplitude of the nonlinear model's limit cycle there, within 25 %
    # (measured: about 0.9 mm quasi-linear against 0.81 mm simulated; the quasi-linear contact
    # keeps the profiles' contact angle and creep coefficients at the centre).
    from dynamics.simulate import wheel_rail_contact_model

    inputs = build_inputs()
    c, ws, track = inputs["contact_values"], inputs["wheelset_values"], inputs["track_values"]
    settings = CONFIG["dynamics"]
    g = model["geometry"]
    vehicle = Vehicle(model["values"], g.nominal_radius)
    V = 300.0 / 3.6
    amplitudes = np.linspace(0.4e-3, 3.0e-3, 27)
    lam = stability.equivalent_conicity_curve(inputs["wheel"], inputs["rail"], c, amplitudes)
    assert np.all(np.diff(lam) < 0)  # the falling branch between the jump and flange contact
    conicities = [0.25, 0.3, 0.4, 0.5]
    speeds = np.arange(100.0, 1300.0, 100.0) / 3.6
    critical = [
        r.speed
        for r in stability.quasi_linear_critical_speeds(vehicle, model["contact"], model["eta0"], g, conicities, speeds)
    ]
    lam_at_V = np.interp(V, critical[::-1], conicities[::-1])  # V_c falls with the conicity
    predicted = np.interp(lam_at_V, lam[::-1], amplitudes[::-1])
    contact, _, geometry = wheel_rail_contact_model(
        inputs["wheel"], inputs["rail"], c, ws, track, settings, model=settings["contact_model"]
    )
    t, y = stability.offset_response(vehicle, contact, geometry, V, 1e-3, 3.0, 1e-4)
    simulated, sustained = stability.limit_cycle(t, y)
    assert sustained
    assert simulated == pytest.approx(predicted, rel=0.25)


@pytest.mark.slow
def test_round_off_lateral_motion_of_a_symmetric_run_is_stationary():
    # A symmetric harmonic run at 300 km/h on the full track, 3 s: the lateral motion is the
    # rounding of the left/right sums, about 1e-13 m, and stays so (the full model is stable there,
    # as the linear analysis says); the growth detector does not flag it.
    from dynamics.simulate import build, run

    inputs = build_inputs()
    case = {
        "speed_kmh": 300.0,
        "duration": 3.0,
        "wheelset_mass": "vehicle",
        "excitation": {"type": "harmonic", "wavelength": 1.18, "amplitude": 5e-5},
        "time_step": CONFIG["cases"]["harmonic_v300"]["time_step"],
    }
    settings = dict(CONFIG["dynamics"])
    ds = run(build("roundoff", case, settings, **inputs, model="rigid"), settings)
    y = ds.wheelset_lateral.values
    quarter = len(y) // 4
    envelope = [np.abs(y[i * quarter : (i + 1) * quarter]).max() for i in range(4)]
    assert max(envelope) < 1e-11
    assert envelope[-1] < 3 * envelope[0]
    assert ds.attrs["lateral_instability"] == "none"
