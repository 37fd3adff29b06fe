"""dynamics.vehicle: suspension assembly against hand-built springs, static sag and bounce modes."""

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla

from dynamics.vehicle import GRAVITY, YAW_DAMPER_KEYS, Vehicle
from parameters import load_parameter_set

PARAMETERS = Path(__file__).resolve().parents[2] / "workflow" / "config" / "parameters"
R0 = 0.46


@pytest.fixture(scope="module")
def params():
    return load_parameter_set(PARAMETERS / "vehicle_huo2019.yaml").values


@pytest.fixture(scope="module")
def vehicle(params):
    return Vehicle(params, R0)


def wheelset_dofs(vehicle):
    return np.concatenate([np.arange(vehicle.n_dof)[vehicle.slices[f"wheelset_{i}"]] for i in range(1, 5)])


def test_matrices_symmetric_and_semidefinite(vehicle):
    for A in (vehicle.K, vehicle.C):
        np.testing.assert_allclose(A, A.T, atol=1e-9 * np.abs(A).max())
        assert np.linalg.eigvalsh(A).min() > -1e-9 * np.abs(A).max()


def test_free_vehicle_mechanisms(vehicle):
    # Without longitudinal DOFs: the whole vehicle translates laterally and vertically, rolls and
    # yaws freely (4 mechanisms), and each wheelset spins freely (4): 8 zero-stiffness modes.
    w = np.linalg.eigvalsh(vehicle.K)
    assert np.sum(np.abs(w) < 1e-9 * w.max()) == 8


def test_static_sag_on_clamped_wheelsets(vehicle, params):
    # Wheelsets held; carbody sinks by its weight over the four secondary springs plus the frame sag,
    # frames by (carbody + 2 frames) weight over the eight primary springs.
    free = np.setdiff1d(np.arange(vehicle.n_dof), wheelset_dofs(vehicle))
    u = np.linalg.solve(vehicle.K[np.ix_(free, free)], vehicle.gravity[free])
    u_full = np.zeros(vehicle.n_dof)
    u_full[free] = u
    p = params
    frame_sag = (p["carbody_mass"] + 2 * p["frame_mass"]) * GRAVITY / (8 * p["primary_stiffness_vertical"])
    car_sag = frame_sag + p["carbody_mass"] * GRAVITY / (4 * p["secondary_stiffness_vertical"])
    assert u_full[vehicle.dof("frame_1.vertical")] == pytest.approx(-frame_sag, rel=1e-9)
    assert u_full[vehicle.dof("carbody.vertical")] == pytest.approx(-car_sag, rel=1e-9)
    # symmetric load: no roll, no lateral motion, no pitch
    for name in ("carbody.roll", "carbody.lateral", "carbody.pitch", "frame_1.roll", "frame_2.pitch"):
        assert abs(u_full[vehicle.dof(name)]) < 1e-12


def test_bounce_frequencies_match_two_mass_model(vehicle, params):
    # In-phase bounce of carbody on both frames (wheelsets clamped): the 2-DOF chain
    # Mc - 4 ksz - (2 Mt) - 8 kpz - ground has two exact frequencies that the full model must contain.
    p = params
    free = np.setdiff1d(np.arange(vehicle.n_dof), wheelset_dofs(vehicle))
    K = vehicle.K[np.ix_(free, free)]
    M = np.diag(vehicle.mass[free])
    w2 = sla.eigh(K, M, eigvals_only=True)
    ks, kp = 4 * p["secondary_stiffness_vertical"], 8 * p["primary_stiffness_vertical"]
    K2 = np.array([[ks, -ks], [-ks, ks + kp]])
    M2 = np.diag([p["carbody_mass"], 2 * p["frame_mass"]])
    for target in sla.eigh(K2, M2, eigvals_only=True):
        assert np.min(np.abs(w2 - target)) / target < 1e-9


def test_lateral_spring_height_couples_lateral_and_roll(vehicle, params):
    # Carbody: secondary lateral springs sit carbody_cog_above_secondary below the CoG, so a
    # lateral carbody displacement y produces a roll moment +4 ksy h y (K[y, roll] = 4 ksy h).
    h = params["carbody_cog_above_secondary"]
    ksy = params["secondary_stiffness_lateral"]
    k = vehicle.K[vehicle.dof("carbody.lateral"), vehicle.dof("carbody.roll")]
    assert k == pytest.approx(4 * ksy * h, rel=1e-12)


def test_missing_parameter_named(params):
    values = dict(params)
    del values["half_wheelbase"]
    with pytest.raises(KeyError, match="half_wheelbase"):
        Vehicle(values, R0)


def test_undamped_vehicle_conserves_energy(params):
    # Suspension dampers removed, wheelsets held: free vibration from an initial bounce/roll/yaw
    # offset. Zhai's scheme with psi = phi = 1/2 has no numerical dissipation below its stability
    # limit: the mechanical energy 1/2 v.M v + 1/2 u.K u of the discrete solution ripples by at
    # most about 0.77 (omega_max dt)^2 (the scheme's velocity lags half a step; omega_max = 174
    # rad/s, frame roll) and does not drift: the mean over the last second equals the mean over
    # the first to 1e-6.
    from dynamics.integrate import integrate

    values = {k: (0.0 if "damping" in k else v) for k, v in params.items() if k not in YAW_DAMPER_KEYS}
    veh = Vehicle(values, R0)
    free = np.setdiff1d(np.arange(veh.n_dof), wheelset_dofs(veh))
    K, m = veh.K[np.ix_(free, free)], veh.mass[free]
    u0 = np.zeros(len(free))
    for name, value in (
        ("carbody.vertical", 0.01),
        ("carbody.roll", 0.005),
        ("frame_1.yaw", 0.002),
        ("frame_2.lateral", 0.003),
    ):
        u0[list(free).index(veh.dof(name))] = value

    def acceleration(t, u, v):
        return -(K @ u) / m

    dt = 2.0e-4
    omega_max = np.sqrt(np.linalg.eigvals(K / m[:, None]).real.max())
    result = integrate(acceleration, u0, np.zeros_like(u0), (0.0, 3.0), dt)
    energy = 0.5 * np.einsum("ti,i,ti->t", result.v, m, result.v) + 0.5 * np.einsum(
        "ti,ij,tj->t", result.u, K, result.u
    )
    assert np.ptp(energy) / energy[0] < 0.77 * (omega_max * dt) ** 2
    second = int(round(1.0 / dt))
    assert abs(energy[-second:].mean() - energy[:second].mean()) / energy[0] < 1e-6


# ---------------------------------------------------------------- yaw dampers (Maxwell elements)


def _maxwell_response(vehicle, omega, amplitude, periods=6):
    """Force of yaw damper 1 left under a prescribed frame-1 yaw making its elongation
    ``amplitude sin(omega t)``, integrated with the Maxwell state of :meth:`Vehicle.maxwell_rates`."""
    from dynamics.integrate import integrate

    e = vehicle.yaw_dampers[0]
    column = vehicle.dof("frame_1.yaw")
    arm = vehicle.maxwell_G[0, column]  # elongation per frame yaw [m rad-1]
    tau = e.damping / e.series_stiffness
    T = 2 * np.pi / omega
    dt = min(tau, T) / 400
    duration = 10 * tau + periods * T
    n = int(np.ceil(duration / dt))

    def rate(t, u, v):
        velocity = np.zeros(vehicle.n_dof)
        velocity[column] = amplitude * omega * np.cos(omega * t) / arm
        return vehicle.maxwell_rates(velocity, v)

    zeros = np.zeros(vehicle.n_maxwell)
    r = integrate(rate, zeros, zeros, (0.0, n * dt), dt, first_order=vehicle.n_maxwell, save=("v",))
    last = r.t >= r.t[-1] - periods * T + 0.5 * dt  # whole periods at the end
    return r.t[last], vehicle.maxwell_forces(r.v[last])[:, 0], dt


def test_maxwell_element_complex_stiffness_and_dissipation(vehicle, params):
    # Harmonic elongation delta0 sin(wt), slow enough that the damper stays below its blow-off
    # (|v| <= 3.1e-3 m/s < 0.01 m/s): the steady force is Re(K* delta0 e^{iwt}) with
    # K* = k_s c i w / (k_s + c i w) (closed form), and the energy dissipated per cycle is
    # pi delta0^2 Im K*. 0.1-50 Hz; to 2e-3 (the AB2 error at 400 steps per period or per
    # relaxation time, and the 10 tau transient, e^-10).
    from dynamics.vehicle import maxwell_complex_stiffness

    assert vehicle.n_maxwell == 4
    delta0 = 1.0e-5
    k_s, c = params["yaw_damper_series_stiffness"], params["yaw_damper_damping"]
    for f in (0.1, 1.0, 5.0, 20.0, 50.0):
        w = 2 * np.pi * f
        t, F, dt = _maxwell_response(vehicle, w, delta0)
        K = maxwell_complex_stiffness(w, k_s, c)
        expected = (K * delta0 * np.exp(1j * w * t)).imag  # delta = Im(delta0 e^{iwt})
        np.testing.assert_allclose(F, expected, atol=2e-3 * abs(K) * delta0)
        work = np.sum(F * delta0 * w * np.cos(w * t)) * dt  # integral of F d(delta) over the periods
        periods = round((t[-1] - t[0]) * f)
        assert work / periods == pytest.approx(np.pi * delta0**2 * K.imag, rel=2e-3)


def test_maxwell_element_blowoff_at_a_constant_stroke_rate(vehicle, params):
    # A constant elongation rate V above the blow-off velocity v0 = F0 / c: the damper force
    # settles at F0 + c2 (V - v0), approached with the relaxation time c2 / k_s of the blow-off branch.
    from dynamics.integrate import integrate
    from dynamics.vehicle import damper_force, damper_velocity

    c, c2, F0 = params["yaw_damper_damping"], params["yaw_damper_blowoff_damping"], params["yaw_damper_blowoff_force"]
    k_s = params["yaw_damper_series_stiffness"]
    v0 = F0 / c
    assert v0 == pytest.approx(0.01)  # the blow-off velocity printed in Set C
    assert damper_force(v0, c, F0, c2) == pytest.approx(F0)
    assert damper_force(-3 * v0, c, F0, c2) == pytest.approx(-(F0 + c2 * 2 * v0))
    v = np.linspace(-0.1, 0.1, 41)
    np.testing.assert_allclose(damper_velocity(damper_force(v, c, F0, c2), c, F0, c2), v, atol=1e-15)

    V = 0.05
    column = vehicle.dof("frame_1.yaw")
    velocity = np.zeros(vehicle.n_dof)
    velocity[column] = V / vehicle.maxwell_G[0, column]
    dt = 1.0e-5
    zeros = np.zeros(vehicle.n_maxwell)
    r = integrate(
        lambda t, u, e: vehicle.maxwell_rates(velocity, e), zeros, zeros, (0.0, 0.05), dt, first_order=4, save=("v",)
    )
    F = vehicle.maxwell_forces(r.v)[:, 0]
    assert F[-1] == pytest.approx(F0 + c2 * (V - v0), rel=1e-6)
    # beyond F0 the force relaxes exponentially with c2 / k_s = 2 ms
    beyond = F > 1.2 * F0
    t, gap = r.t[beyond], F0 + c2 * (V - v0) - F[beyond]
    keep = gap > 1e-6 * gap[0]
    rate = -np.polyfit(t[keep], np.log(gap[keep]), 1)[0]
    assert rate == pytest.approx(k_s / c2, rel=1e-3)
    assert vehicle.maxwell_time_step_bound() == pytest.approx(c2 / k_s)


@pytest.mark.parametrize(
    "key, value, error",
    [
        ("yaw_damper_damping", -1.0e3, "yaw_damper_damping"),
        ("yaw_damper_series_stiffness", 0.0, "yaw_damper_series_stiffness"),
        ("yaw_damper_blowoff_force", float("nan"), "yaw_damper_blowoff_force"),
    ],
)
def test_bad_yaw_damper_refused(params, key, value, error):
    with pytest.raises(ValueError, match=error):
        Vehicle({**params, key: value}, R0)


def test_incomplete_yaw_damper_set_refused(params):
    with pytest.raises(KeyError, match="half_yaw_damper_span"):
        Vehicle({k: v for k, v in params.items() if k != "half_yaw_damper_span"}, R0)


# ---------------------------------------------------------------- gyroscopic terms


def test_rotating_wheelset_whirl_frequencies(vehicle, params):
    # A wheelset spinning at Omega on its primary suspension, frame held: roll and yaw springs
    # k_r = 2 kz d^2, k_y = 2 kx d^2 (d the half spring span), inertias I_x, I_z, spin inertia
    # I_y. The gyroscopic coupling splits each pair into forward and backward whirl:
    # det(K - w^2 M + i w G) = 0 -> (k_r - I_x w^2)(k_y - I_z w^2) = (I_y Omega w)^2, a quadratic
    # in w^2 (for I_x = I_z, k_r = k_y the rotating disc's w = (+-I_y Omega + sqrt((I_y Omega)^2 +
    # 4 I k)) / 2 I). Eigenvalues of the vehicle's K and G restricted to the two DOFs, to 1e-9.
    ws = [vehicle.dof("wheelset_1.roll"), vehicle.dof("wheelset_1.yaw")]
    M = np.diag(vehicle.mass[ws])
    K = vehicle.K[np.ix_(ws, ws)]
    d = params["half_primary_spring_span"]
    k_r, k_y = 2 * params["primary_stiffness_vertical"] * d**2, 2 * params["primary_stiffness_longitudinal"] * d**2
    np.testing.assert_allclose(np.diag(K), [k_r, k_y], rtol=1e-12)
    I_x, I_z, I_y = params["wheelset_roll_inertia"], params["wheelset_yaw_inertia"], params["wheelset_spin_inertia"]
    for Omega in (0.0, 500 / 3.6 / R0, 2000.0):
        G = vehicle.gyroscopic_matrix(Omega)[np.ix_(ws, ws)]
        A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, K), -np.linalg.solve(M, G)]])
        w = np.sort(np.abs(np.linalg.eigvals(A).imag))[::2]
        h = I_y * Omega
        a, b, cc = I_x * I_z, -(k_r * I_z + k_y * I_x + h**2), k_r * k_y
        w2 = (-b + np.array([-1.0, 1.0]) * np.sqrt(b**2 - 4 * a * cc)) / (2 * a)
        np.testing.assert_allclose(w, np.sqrt(w2), rtol=1e-9)
        if Omega:
            assert abs(G[0, 1]) == pytest.approx(I_y * Omega, rel=1e-12)


def test_gyroscopic_terms_do_no_work(vehicle):
    # G is skew-symmetric (v.G v = 0 for any velocity); integrated on the free spinning wheelset of
    # the test above with Zhai's scheme, the energy 1/2 v.M v + 1/2 q.K q of the undamped system
    # does not drift with the gyroscopic coupling on (it oscillates at O((w dt)^2) as without).
    from dynamics.integrate import integrate

    G = vehicle.gyroscopic_matrix(2000.0)
    v = np.random.default_rng(12).standard_normal(vehicle.n_dof)
    assert abs(v @ G @ v) < 1e-12 * np.abs(G).max() * v @ v
    np.testing.assert_array_equal(G, -G.T)
    ws = [vehicle.dof("wheelset_1.roll"), vehicle.dof("wheelset_1.yaw")]
    m, K, Gw = vehicle.mass[ws], vehicle.K[np.ix_(ws, ws)], G[np.ix_(ws, ws)]
    dt = 2e-5
    r = integrate(lambda t, q, qd: -(K @ q + Gw @ qd) / m, [1e-3, 0.0], [0.0, 0.0], (0.0, 1.0), dt)
    energy = 0.5 * np.einsum("ti,i,ti->t", r.v, m, r.v) + 0.5 * np.einsum("ti,ij,tj->t", r.u, K, r.u)
    n = len(energy) // 10
    assert abs(energy[-n:].mean() - energy[:n].mean()) / energy[0] < 1e-5


def test_gyroscopic_options(vehicle):
    # rigid wheelsets have no elastic modes: 'rigid_and_elastic' is the rigid coupling; an unknown
    # option is refused
    both = vehicle.gyroscopic_matrix(100.0, "rigid_and_elastic")
    np.testing.assert_array_equal(both, vehicle.gyroscopic_matrix(100.0))
    with pytest.raises(ValueError, match="gyroscopic: expected one of"):
        vehicle.gyroscopic_matrix(100.0, "euler")
    assert not vehicle.gyroscopic_matrix(100.0, "none").any()


def test_compiled_maxwell_terms_are_the_element_rates_and_forces(vehicle):
    # Vehicle.maxwell_terms (one compiled pass) against maxwell_rates and -G^T maxwell_forces, with
    # deflections on both sides of the blow-off force (3 kN): to rounding
    rng = np.random.default_rng(4)
    velocity = rng.standard_normal(vehicle.n_dof)
    deflection = np.array([0.5, -1.0, 2.0, -3.0]) * 3000.0 / vehicle.maxwell_series_stiffness
    load, rate = rng.standard_normal(vehicle.n_dof), np.empty(vehicle.n_maxwell)
    expected_load = load - vehicle.maxwell_G.T @ vehicle.maxwell_forces(deflection)
    vehicle.maxwell_terms(velocity, deflection, load, rate)
    np.testing.assert_allclose(rate, vehicle.maxwell_rates(velocity, deflection), rtol=1e-13)
    np.testing.assert_allclose(load, expected_load, rtol=1e-13, atol=1e-9 * np.abs(expected_load).max())
