"""Wheel out-of-roundness and traction in the coupled model (dynamics.system, dynamics.simulate).

Rigid track, perfect rails, rigid wheelsets at 200 km/h: an order-20 radius deviation of one wheel
(wavelength 2 pi r0 / 20 = 0.145 m, 384 Hz) against the closed form of the wheelset on its two
Hertz springs, its phase against the wheel's angle (spin perturbation included), the round limit,
and its equivalence with a rail irregularity along the wheels' paths; then a powered run of the
pipeline's model (ballasted track, multi-point contact) for the traction and the dataset.
"""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import yaml

from dynamics.excitation import HarmonicIrregularity
from dynamics.integrate import integrate
from dynamics.simulate import build, run, wheel_rail_contact_model
from dynamics.system import N_WHEELS, SIDE_SIGN, CoupledSystem
from dynamics.track import RigidTrack
from dynamics.vehicle import Vehicle
from tests.shipped import build_inputs
from wear.roughness import WheelOutOfRoundness

REPOSITORY = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((REPOSITORY / "workflow" / "config" / "config.yaml").read_text())
SPEED = 200.0 / 3.6  # m s-1
ORDER, AMPLITUDE = 20, 2.0e-6  # order n, peak amplitude [m]: 5 % of the 59 um static Hertz deflection
DT, STRIDE, DURATION, SETTLED = 2.5e-5, 4, 0.2, 0.1  # s; the fits use t >= SETTLED


@pytest.fixture(scope="module")
def inputs():
    return build_inputs()


@pytest.fixture(scope="module")
def table(inputs):
    """The single-point contact table of the pipeline's profiles: ``(contact, geometry)``."""
    contact, _, geometry = wheel_rail_contact_model(
        inputs["wheel"],
        inputs["rail"],
        inputs["contact_values"],
        inputs["wheelset_values"],
        inputs["track_values"],
        CONFIG["dynamics"],
        model="table",
    )
    return contact, geometry


def order_wheel(radius, phase=0.0, amplitude=AMPLITUDE):
    """A wheel with the one order ``ORDER`` of ``amplitude`` [m] and ``phase`` [rad]."""
    amplitudes, phases = np.zeros(ORDER), np.zeros(ORDER)
    amplitudes[-1], phases[-1] = amplitude, phase
    return WheelOutOfRoundness(radius, amplitudes, phases)


def rigid_system(inputs, table, excitation=None, **kwargs):
    contact, geometry = table
    return CoupledSystem(
        Vehicle(inputs["vehicle_values"], geometry.nominal_radius),
        RigidTrack(),
        contact,
        HarmonicIrregularity(1.0, 0.0) if excitation is None else excitation,
        geometry,
        speed=SPEED,
        start=20.0,
        **kwargs,
    )


def simulate(system, start=None):
    """The run from ``start = (u0, v0)`` (default the static equilibrium), every ``STRIDE`` steps:
    ``t`` (time,) [s]; per wheel (time, 8) the vertical force ``force`` [N], ``deviation`` [m] and
    the longitudinal and lateral creepages ``xi_x``, ``xi_y`` [1]; the wheelsets' ``angle`` (time, 4) [rad]."""
    u0, v0 = system.static_equilibrium()[:2] if start is None else start
    out = {name: [] for name in ("t", "force", "deviation", "xi_x", "xi_y", "angle")}

    def store(time, u, v, a):
        c = system.contact_state(time, u, v)
        for name, value in (
            ("t", time),
            ("force", c.wheel_force()[:, 2]),
            ("deviation", c.radius_deviation),
            ("xi_x", c.creepage_longitudinal[:, 0]),
            ("xi_y", c.creepage_lateral[:, 0]),
            ("angle", system.wheel_angle(time, u)),
        ):
            out[name].append(value)

    integrate(system.acceleration, u0, v0, (0.0, DURATION), DT, stride=STRIDE, save=(), callback=store)
    return SimpleNamespace(**{name: np.array(value) for name, value in out.items()})


def passing_frequency(t, angle):
    """``n`` times the wheelsets' mean rotation frequency [Hz] over the record: ``n Omega / 2 pi``."""
    return ORDER * float(np.mean(angle[-1] - angle[0])) / (t[-1] - t[0]) / (2 * np.pi)


def harmonic_fit(t, x, frequency, settled=SETTLED):
    """Complex amplitude ``X`` of ``x = Re(X exp(i 2 pi f t)) + const``, least squares on t >= settled."""
    keep = t >= settled
    w = 2 * np.pi * frequency * t[keep]
    basis = np.column_stack([np.cos(w), np.sin(w), np.ones_like(w)])
    c = np.linalg.lstsq(basis, x[keep], rcond=None)[0]
    return c[0] - 1j * c[1]


@pytest.fixture(scope="module")
def excited(inputs, table):
    """Order ``ORDER`` on wheelset 1's left wheel, phase 1 rad, all other wheels round."""
    r0 = table[1].nominal_radius
    wheels = [order_wheel(r0, phase=1.0)] + [order_wheel(r0, amplitude=0.0)] * (N_WHEELS - 1)
    system = rigid_system(inputs, table, out_of_roundness=wheels)
    return system, wheels, simulate(system)


def test_order_drives_the_wheel_force_as_the_wheelset_on_its_hertz_springs(inputs, table, excited):
    # Above the bounce (190 Hz) and roll (246 Hz) modes on the Hertz springs, the deviation
    # A cos(n phi + p) at the left wheel is a displacement excitation of a rigid wheelset (mass M,
    # roll inertia I, wheels at +-b, linearised Hertz stiffness k, the suspension negligible at
    # 384 Hz): (2k - M w^2) z = k A, (2 k b^2 - I w^2) theta = k b A; the left wheel's force is
    # k (A - z - b theta), the right's -k (z - b theta). Measured 1.3 % and 8 % below it (the right
    # wheel's force is the difference of two near terms, and the lateral creep forces of the rolling
    # wheels damp the roll: a few % of its moment at 200 km/h); the other wheelsets see nothing of
    # it (through the bogie: 1e-4 of it).
    system, _, r = excited
    t, force = r.t, r.force
    f = passing_frequency(t, r.angle)  # n f_rot, f_rot = V / (2 pi r) at the rolling radius r
    assert f == pytest.approx(ORDER * SPEED / (2 * np.pi * system.geometry.nominal_radius), rel=1e-3)
    left, right = (abs(harmonic_fit(t, force[:, k], f)) for k in (0, 1))
    u0, v0, _ = system.static_equilibrium()
    step = np.zeros(N_WHEELS)
    step[0] = 1e-8
    k = (
        system.contact_state(0.0, u0, v0, -step).normal_force[0, 0]
        - system.contact_state(0.0, u0, v0, step).normal_force[0, 0]
    ) / 2e-8
    c = system.contact_state(0.0, u0, v0)
    b = system.geometry.wheel_lateral + c.wheel_contact_y[0, 0]
    p = inputs["vehicle_values"]
    omega = 2 * np.pi * f
    z = k * AMPLITUDE / (2 * k - p["wheelset_mass"] * omega**2)
    theta = k * b * AMPLITUDE / (2 * k * b**2 - p["wheelset_roll_inertia"] * omega**2)
    assert left == pytest.approx(k * (AMPLITUDE - z - b * theta), rel=0.03)
    assert right == pytest.approx(abs(k * (z - b * theta)), rel=0.12)
    others = [abs(harmonic_fit(t, force[:, j], f)) for j in range(2, N_WHEELS)]
    assert max(others) < 1e-3 * left
    # a spectral line at n f_rot: the Hann periodogram's peak there, ten times the bins 3-10 away
    keep = t >= SETTLED
    x = force[keep, 0] - force[keep, 0].mean()
    spectrum = np.abs(np.fft.rfft(x * np.hanning(x.size)))
    bins = np.fft.rfftfreq(x.size, t[1] - t[0])
    line = int(np.argmax(spectrum))
    assert abs(bins[line] - f) <= bins[1]
    near = np.r_[line - 10 : line - 2, line + 3 : line + 11]
    assert spectrum[line] > 10 * spectrum[near].max()


def test_force_peaks_where_the_deviation_maximum_is_at_the_contact(inputs, table, excited):
    # Above resonance the wheel moves against the excitation, so the force is in phase with the
    # deviation at the contact r(theta = phi(t)) (0.1 rad ahead: the roll's lateral creep damping):
    # the fitted phase of the force is that of A cos(n Omega t + p), p = 1 rad (rolling backward,
    # phi = -Omega t, would give -p); Omega = V / r at the wheels' rolling radius r. A half
    # wavelength more of initial wheel angle (pi / n) flips the force's line at n f_rot (to 1 %:
    # the Hertz law's even harmonics and the start's transient do not flip); a spin perturbation of
    # pi / (2 n) is the same as that much initial angle (the perturbation turns the wheel in the
    # sense of rolling forward): the same contact state and, from there, the same run.
    system, wheels, r = excited
    t, force, deviation, angle = r.t, r.force, r.deviation, r.angle
    f = passing_frequency(t, angle)
    assert f > 0  # the angle grows rolling forward
    np.testing.assert_allclose(deviation[:, 0], wheels[0].deviation(angle[:, 0]), rtol=0, atol=1e-18)
    phase = np.angle(harmonic_fit(t, force[:, 0], f))
    assert abs(np.angle(harmonic_fit(t, deviation[:, 0], f)) - 1.0) < 1e-3
    assert abs(np.angle(np.exp(1j * (phase - 1.0)))) < 0.15
    shift = np.pi / ORDER
    flipped = simulate(
        rigid_system(inputs, table, out_of_roundness=wheels, initial_wheel_angle=np.full(4, shift))
    ).force
    line = harmonic_fit(t, force[:, 0], f)
    assert abs(harmonic_fit(t, flipped[:, 0], f) + line) < 0.01 * abs(line)
    turned = rigid_system(inputs, table, out_of_roundness=wheels, initial_wheel_angle=np.full(4, shift / 2))
    u0, v0, _ = turned.static_equilibrium()
    u = u0.copy()
    u[turned.spin_dofs] += shift / 2
    perturbed = rigid_system(inputs, table, out_of_roundness=wheels)
    by_angle, by_spin = turned.contact_state(0.0, u0, v0), perturbed.contact_state(0.0, u, v0)
    np.testing.assert_allclose(by_spin.normal_force, by_angle.normal_force, rtol=1e-12)
    np.testing.assert_allclose(simulate(perturbed, start=(u, v0)).force, simulate(turned).force, rtol=0, atol=1e-3)


def test_round_wheels_give_the_results_of_no_out_of_roundness(inputs, table):
    # zero amplitudes of every order: bit-identical forces to out_of_roundness=None
    r0 = table[1].nominal_radius
    round_wheels = [WheelOutOfRoundness.round(r0, 40)] * N_WHEELS
    with_objects = simulate(rigid_system(inputs, table, out_of_roundness=round_wheels))
    without = simulate(rigid_system(inputs, table))
    for name in ("force", "xi_x", "xi_y", "angle"):
        np.testing.assert_array_equal(getattr(with_objects, name), getattr(without, name))
    assert not with_objects.deviation.any() and not without.deviation.any()


def test_out_of_roundness_and_wheel_angles_are_checked(inputs, table):
    r0 = table[1].nominal_radius
    with pytest.raises(ValueError, match="out_of_roundness: expected 8 objects"):
        rigid_system(inputs, table, out_of_roundness=[order_wheel(r0)] * 4)
    with pytest.raises(ValueError, match="out_of_roundness: expected 8 objects"):
        rigid_system(inputs, table, out_of_roundness=[np.zeros(3)] * N_WHEELS)
    with pytest.raises(ValueError, match="initial_wheel_angle: expected 4 finite angles"):
        rigid_system(inputs, table, initial_wheel_angle=[0.0, 1.0])
    with pytest.raises(ValueError, match="traction_coefficient"):
        rigid_system(inputs, table, traction_coefficient=np.nan)


class LeftRailHarmonic:
    """Vertical irregularity ``A cos(q s)`` of the left rail only (``at_rails`` interface)."""

    def __init__(self, amplitude, wavenumber):
        self.amplitude, self.wavenumber = amplitude, wavenumber

    def at_rails(self, s, right):
        left = ~np.asarray(right, dtype=bool)
        z = np.where(left, self.amplitude * np.cos(self.wavenumber * s), 0.0)
        dz = np.where(left, -self.amplitude * self.wavenumber * np.sin(self.wavenumber * s), 0.0)
        return z, dz, np.zeros_like(z), np.zeros_like(z)


def test_order_equals_a_rail_irregularity_along_the_wheels_path(inputs, table):
    # A left-rail irregularity A cos(q s) meets every left wheel; the same order on the four left
    # wheels, phased by their track positions (p_k = q x_k0), meets each wheel as the rail does when
    # q = n Omega / V, Omega the wheels' rotation rate (V / r at their rolling radius r, 2e-4 from
    # V / r0: a rail wave of 2 pi r0 / n would drift 0.1 rad off in 0.2 s). The vertical forces of
    # all eight wheels agree to 1 % of the dynamic force, the lateral creepages (the rate of the
    # deviation on the inclined contact plane) to 2 % of theirs (the longitudinal creepages differ:
    # the next test). With the first wheel's phase on all four (no position term) the trailing
    # wheels differ.
    r0 = table[1].nominal_radius
    round_system = rigid_system(inputs, table)
    _, v0, _ = round_system.static_equilibrium()
    q = ORDER * (SPEED / r0 + v0[round_system.spin_dofs[0]]) / SPEED
    rail = simulate(rigid_system(inputs, table, excitation=LeftRailHarmonic(AMPLITUDE, q)))
    x0 = round_system.x0

    def wheels(phases):
        return [order_wheel(r0, phases[k], AMPLITUDE if SIDE_SIGN[k] > 0 else 0.0) for k in range(N_WHEELS)]

    phased = simulate(rigid_system(inputs, table, out_of_roundness=wheels(q * x0)))

    def dynamic(x):
        return np.abs(x - x.mean(axis=0)).max()

    assert dynamic(rail.force) > 1e3  # N
    np.testing.assert_allclose(phased.force, rail.force, rtol=0, atol=0.01 * dynamic(rail.force))
    np.testing.assert_allclose(phased.xi_y, rail.xi_y, rtol=0, atol=0.02 * dynamic(rail.xi_y))
    same = simulate(rigid_system(inputs, table, out_of_roundness=wheels(np.full(N_WHEELS, q * x0[0])))).force
    np.testing.assert_allclose(same[:, 0], rail.force[:, 0], rtol=0, atol=0.01 * dynamic(rail.force))
    assert np.abs(same[:, 2] - rail.force[:, 2]).max() > 0.3 * dynamic(rail.force)


class InstantRail:
    """Vertical irregularity ``z`` and slope ``dz`` (8,) of the eight wheels' rails at one instant."""

    def __init__(self, z, dz):
        self.z, self.dz = z, dz

    def at_rails(self, s, right):
        return self.z, self.dz, np.zeros(N_WHEELS), np.zeros(N_WHEELS)


def test_larger_wheel_turns_the_contact_faster_than_the_same_rail_irregularity(inputs, table, excited):
    # At one state (t = 12.3 ms, spin perturbation rate 0.5 rad/s): the deviation at the contact is
    # r(phi) at phi = V t / r0 + beta, its rate (V / r0 + beta_dot) dr/dtheta; the round wheel on a
    # rail raised by them has the same normal forces and lateral creepages, but the larger wheel's
    # surface moves at Omega (r + Delta r): its longitudinal creepage is lower by Omega Delta r / V.
    system, wheels, _ = excited
    r0 = system.geometry.nominal_radius
    u, v, _ = system.static_equilibrium()
    v[system.spin_dofs] += 0.5
    t = 0.0123
    deviation, rate = system.radius_deviation(t, u, v)
    phi = SPEED * t / r0 + u[system.spin_dofs[0]]
    omega = SPEED / r0 + v[system.spin_dofs[0]]
    assert deviation[0] == pytest.approx(wheels[0].deviation(phi), rel=1e-9)
    assert rate[0] == pytest.approx(omega * wheels[0].derivative(phi), rel=1e-9)
    assert abs(deviation[0]) > 0.5 * AMPLITUDE and not deviation[1:].any() and not rate[1:].any()
    # objects without amplitudes and phases: their deviation(angle) and derivative(angle) methods
    functions = [SimpleNamespace(deviation=w.deviation, derivative=w.derivative) for w in wheels]
    by_methods = rigid_system(inputs, table, out_of_roundness=functions).radius_deviation(t, u, v)
    np.testing.assert_allclose(by_methods, (deviation, rate), rtol=1e-9, atol=1e-18)
    larger = system.contact_state(t, u, v)
    raised = rigid_system(inputs, table, excitation=InstantRail(deviation, rate / SPEED)).contact_state(t, u, v)
    np.testing.assert_allclose(larger.normal_force, raised.normal_force, rtol=1e-12)
    np.testing.assert_allclose(larger.creepage_lateral, raised.creepage_lateral, rtol=0, atol=1e-15)
    np.testing.assert_allclose(larger.rolling_radius - raised.rolling_radius, deviation[:, None], rtol=0, atol=1e-15)
    change = (larger.creepage_longitudinal - raised.creepage_longitudinal)[:, 0]
    np.testing.assert_allclose(change, -omega * deviation / SPEED, rtol=1e-6, atol=1e-15)


@pytest.fixture(scope="module")
def powered(inputs):
    """The pipeline's model (ballasted track, multi-point contact) at 300 km/h with mu_t = 0.05 and
    a 10 um order-20 deviation on wheelset 1's left wheel."""
    case = {
        "speed_kmh": 300.0,
        "duration": 0.05,
        "time_step": 2.5e-5,
        "traction_coefficient": 0.05,
        "excitation": {"type": "harmonic", "wavelength": 1.0, "amplitude": 0.0},
    }
    settings = {**CONFIG["dynamics"], "lead_in": 0.05}
    r0 = inputs["contact_values"]["nominal_rolling_radius"]
    wheels = [order_wheel(r0, amplitude=1e-5)] + [WheelOutOfRoundness.round(r0, ORDER)] * (N_WHEELS - 1)
    built = build(
        "powered", case, settings, **inputs, out_of_roundness=wheels, initial_wheel_angle=[0.1, 0.2, 0.3, 0.4]
    )
    return built, wheels, run(built, settings)


def test_traction_gives_the_mean_creep_force_of_the_driving_torque(powered):
    # the driving torque mu_t W r0 on each wheelset: the mean longitudinal creep force on its wheels
    # is mu_t W (within 1 %; 0.015 % measured, the run starts in balance), forward on the wheels,
    # from a negative creepage (-2.5e-4: the wheels turn faster than rolling, the angle gains on
    # V t / r0)
    built, _, ds = powered
    mu = 0.05
    W = built.wheel_load.reshape(4, 2).sum(axis=1)
    mean_force = ds.creep_force_longitudinal.sum("side").mean("time").values
    np.testing.assert_allclose(mean_force, mu * W, rtol=0.01)
    assert (ds.creepage_longitudinal.mean("time") < 0).all()
    np.testing.assert_allclose(built.system.driving_torque, mu * W * built.system.geometry.nominal_radius)
    turned = ds.wheel_angle.isel(time=-1) - ds.wheel_angle.isel(time=0)
    rolled = built.speed * float(ds.time[-1] - ds.time[0]) / built.system.geometry.nominal_radius
    assert (turned > rolled).all()
    assert ds.attrs["traction_coefficient"] == mu


def test_braking_gives_the_mean_creep_force_of_the_braking_torque(inputs, table):
    # mu_t < 0 brakes: on the rigid track the static equilibrium carries the torque with a positive
    # creepage (the wheels turn slower than rolling) and the creep force pulls the wheels back
    system = rigid_system(inputs, table, traction_coefficient=-0.05)
    u0, v0, load = system.static_equilibrium()
    c = system.contact_state(0.0, u0, v0)
    W = load.reshape(4, 2).sum(axis=1)
    np.testing.assert_allclose(c.total("creep_force_longitudinal").reshape(4, 2).sum(axis=1), -0.05 * W, rtol=1e-3)
    assert (c.resultant("creepage_longitudinal") > 0).all()
    np.testing.assert_allclose(system.driving_torque, -0.05 * W * system.geometry.nominal_radius)


def test_dataset_records_angle_deviation_and_contact_ellipse(powered):
    built, wheels, ds = powered
    r0 = built.system.geometry.nominal_radius
    angle = ds.wheel_angle.values
    assert ds.wheel_angle.attrs["units"] == "rad" and ds.wheel_angle.dims == ("time", "wheelset")
    np.testing.assert_allclose(angle[0] - ds.time.values[0] * built.speed / r0, [0.1, 0.2, 0.3, 0.4], atol=0.05)
    deviation = ds.wheel_radius_deviation
    np.testing.assert_allclose(deviation.sel(wheelset=1, side="left"), wheels[0].deviation(angle[:, 0]), atol=1e-15)
    assert not deviation.where((deviation.wheelset != 1) | (deviation.side != "left"), 0.0).any()
    for name in ("contact_semi_axis_a", "contact_semi_axis_b"):
        axis = ds[name]
        assert axis.attrs["units"] == "m" and axis.dims == ("time", "wheelset", "side")
        assert ((axis > 1e-3) & (axis < 1e-2)).all()  # a few mm under a 62 kN wheel
    # the deviation's line at n f_rot in the excited wheel's force; the rail carries a fifth of it to
    # the next wheelset, 2.5 m behind on the same rail, less to the other wheels
    t, force = ds.time.values - float(ds.time[0]), ds.vertical_force.values.reshape(-1, N_WHEELS)
    f = passing_frequency(t, angle)
    line = np.array([abs(harmonic_fit(t, force[:, k], f, settled=0.0)) for k in range(N_WHEELS)])
    assert line[0] > 3 * line[1:].max()
    assert ds.attrs["out_of_roundness"] == f"orders 1-{ORDER}"
    assert ds.attrs["out_of_roundness_max_amplitude"] == 1e-5
