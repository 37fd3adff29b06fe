"""Zhai's explicit method against closed forms, its own stability analysis and solve_ivp."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dynamics.integrate import (
    NumericalInstabilityError,
    ZhaiIntegrator,
    amplification_matrix,
    check_time_step,
    filtered_damping_rate,
    implicit_stiffness_filter,
    integrate,
    spectral_radius,
    stability_limit,
)

OMEGA = 2 * np.pi * 10.0  # rad/s, test oscillator


def oscillator(omega, zeta=0.0):
    """u'' = -omega^2 u - 2 zeta omega u'."""
    return lambda t, u, v: -(omega**2) * u - 2 * zeta * omega * v


def damped_exact(t, omega, zeta):
    """u(0) = 1, u'(0) = 0."""
    wd = omega * np.sqrt(1 - zeta**2)
    return np.exp(-zeta * omega * t) * (np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t))


def test_undamped_oscillator_error_is_the_central_difference_phase_error():
    dt, T = 1e-4, 1.0
    r = integrate(oscillator(OMEGA), [1.0], [0.0], (0.0, T), dt)
    error = np.abs(r.u[:, 0] - np.cos(OMEGA * r.t)).max()
    # psi = phi = 1/2 makes u follow the central-difference recurrence, whose frequency is
    # (2/dt) arcsin(omega dt / 2) ~ omega (1 + Omega^2 / 24): phase error omega T Omega^2 / 24
    expected = OMEGA * T * (OMEGA * dt) ** 2 / 24
    assert 0.8 < error / expected < 1.2


@pytest.mark.parametrize(
    ("psi", "phi", "order"),
    [(0.5, 0.5, 2), (0.6, 0.5, 2), (0.6, 0.6, 1), (0.5, 0.6, 1)],
)
def test_convergence_order(psi, phi, order):
    # Taylor expansion of the velocity update: local error (phi - 1/2) a' dt^2, so the method
    # is second order only for phi = 1/2 (psi enters u at O(dt^3) only)
    errors = []
    for dt in (2e-4, 1e-4):
        r = integrate(oscillator(OMEGA), [1.0], [0.0], (0.0, 1.0), dt, psi=psi, phi=phi)
        errors.append(np.abs(r.u[:, 0] - np.cos(OMEGA * r.t)).max())
    ratio = errors[0] / errors[1]
    assert ratio == pytest.approx(2.0**order, rel=0.05)  # asymptotic range: Omega <= 0.013


def test_no_energy_drift_over_many_periods():
    # 1000 periods at Omega = 0.5: the discrete invariant of the central-difference recurrence,
    # Q = u_n^2 - (2 - Omega^2) u_n u_{n-1} + u_{n-1}^2, is conserved to rounding, and the
    # physical energy oscillates about its initial value without secular drift
    Omega, periods = 0.5, 1000
    dt = Omega / OMEGA
    n = int(round(periods * 2 * np.pi / Omega))
    r = integrate(oscillator(OMEGA), [1.0], [0.0], (0.0, n * dt), dt)
    u = r.u[:, 0]
    Q = u[1:] ** 2 - (2 - Omega**2) * u[1:] * u[:-1] + u[:-1] ** 2
    assert np.abs(Q / Q[0] - 1).max() < 1e-10  # rounding over 1.3e4 steps
    E = 0.5 * r.v[:, 0] ** 2 + 0.5 * OMEGA**2 * u**2
    E = E / E[0]
    assert np.abs(E - 1).max() < Omega**2  # bounded ripple (0.77 Omega^2 measured)
    # secular drift: change of the least-squares line over the run; the ripple sampled at
    # incommensurate phases scatters this estimate at the 1e-5 level (measured)
    drift = np.polyfit(r.t, E, 1)[0] * r.t[-1]
    assert abs(drift) < 1e-4


@pytest.mark.parametrize("Omega", [0.3, 1.0, 1.9])
def test_spectral_radius_one_for_default_parameters(Omega):
    # no numerical dissipation for psi = phi = 1/2 below the stability limit
    assert spectral_radius(Omega) == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize("Omega", [0.3, 1.0])
def test_numerical_dissipation_matches_spectral_radius(Omega):
    # psi = phi = 0.6 damps: the amplitude decays per step as the spectral radius rho
    psi = phi = 0.6
    dt = Omega / OMEGA
    n = 400
    r = integrate(oscillator(OMEGA), [1.0], [0.0], (0.0, n * dt), dt, psi=psi, phi=phi)
    u, v = r.u[:, 0], r.v[:, 0]
    amplitude = np.sqrt(u**2 + (v / OMEGA) ** 2)
    k = np.arange(n + 1)
    late = k > 100  # after the start-up transient of the non-dominant eigenvalues
    slope = np.polyfit(k[late], np.log(amplitude[late]), 1)[0]
    rho = spectral_radius(Omega, psi, phi)
    assert rho < 1
    # the fitted log-amplitude per step against log(rho): the ripple of the amplitude
    # estimate (non-circular orbit) limits the agreement to a few per cent of log(rho)
    assert slope == pytest.approx(np.log(rho), rel=0.05)


def test_damped_oscillator_decay_rate():
    zeta = 0.05
    rates = []
    for dt in (2e-4, 1e-4):
        r = integrate(oscillator(OMEGA, zeta), [1.0], [0.0], (0.0, 1.0), dt)
        wd = OMEGA * np.sqrt(1 - zeta**2)
        u, v = r.u[:, 0], r.v[:, 0]
        amplitude = np.sqrt(u**2 + ((v + zeta * OMEGA * u) / wd) ** 2)  # exp(-zeta omega t) exactly
        rate = -np.polyfit(r.t, np.log(amplitude), 1)[0]
        error = abs(rate / (zeta * OMEGA) - 1)
        assert error < (OMEGA * dt) ** 2  # second-order scheme: error C Omega^2, C ~ 1/2 measured
        rates.append(error)
        assert np.abs(u - damped_exact(r.t, OMEGA, zeta)).max() < OMEGA * (OMEGA * dt) ** 2 / 24
    assert rates[0] / rates[1] == pytest.approx(4.0, rel=0.05)


def hertz_oscillator():
    """Wheel mass on a Hertz spring over a harmonic rail: m u'' = P - kH <u - z(t)>^(3/2)."""
    m, P, kH = 500.0, 80e3, 9.4e10  # kg, N, N m^-3/2: wheel-like values
    d0 = (P / kH) ** (2 / 3)  # static penetration [m]
    omega = np.sqrt(1.5 * kH * np.sqrt(d0) / m)  # linearised contact frequency (~260 Hz)
    A, f = 0.8 * d0, 150.0  # rail amplitude large enough to lose contact (~11 % of the time)

    def acc(t, u, v):
        d = u - A * np.sin(2 * np.pi * f * t)
        return (P - kH * np.maximum(d, 0.0) ** 1.5) / m

    return acc, d0, omega, A, f


def test_hertz_contact_with_loss_of_contact_against_solve_ivp():
    acc, d0, omega, A, f = hertz_oscillator()
    T = 0.05
    ref = solve_ivp(
        lambda t, y: [y[1], float(acc(t, y[0], y[1]))],
        (0.0, T),
        [d0, 0.0],
        method="DOP853",
        rtol=1e-12,
        atol=1e-16,
        dense_output=True,
    )
    assert ref.success
    errors = []
    for dt in (2e-5, 1e-5):
        r = integrate(acc, [d0], [0.0], (0.0, T), dt)
        u = r.u[:, 0]
        gap = u - A * np.sin(2 * np.pi * f * r.t)
        assert 0.05 < np.mean(gap < 0) < 0.2  # the wheel does leave the rail
        error = np.abs(u - ref.sol(r.t)[0]).max()
        # second order in units of the static penetration; measured constant ~2.5
        assert error / d0 < 5 * (omega * dt) ** 2
        errors.append(error)
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.1)  # kink in u'' at contact loss


@pytest.mark.parametrize(
    ("psi", "phi", "expected"),
    [
        (0.5, 0.5, 2.0),  # central-difference bound
        (1.0, 1.0, np.sqrt(2.0)),  # psi = phi: min(sqrt(2/psi), sqrt(2/(psi-1/2)))
        (0.6, 0.6, np.sqrt(2 / 0.6)),
        (0.4, 0.4, 0.0),  # product of roots 1 + (1/2 - psi) Omega^2 > 1
        (0.5, 0.4, 0.0),  # phi < 1/2: amplifies at small Omega
        (0.4, 0.5, 0.0),  # phi = 1/2, psi < 1/2: amplifies at O(Omega^4)
    ],
)
def test_stability_limit_closed_forms(psi, phi, expected):
    assert stability_limit(psi, phi) == pytest.approx(expected, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize(("psi", "phi"), [(0.5, 0.5), (0.6, 0.5), (0.5, 0.7), (0.8, 0.6), (0.7, 0.9)])
def test_stability_limit_against_spectral_radius(psi, phi):
    # independent check: eigenvalues of the amplification matrix either side of the bound
    Omega_max = stability_limit(psi, phi)
    below = np.linspace(0.01, 0.999, 200) * Omega_max
    assert spectral_radius(below, psi, phi).max() <= 1 + 1e-9  # eigenvalue rounding
    assert spectral_radius(1.001 * Omega_max, psi, phi) > 1 + 1e-5


@pytest.mark.parametrize(("psi", "phi"), [(0.5, 0.5), (0.6, 0.5)])
def test_just_below_the_limit_stays_bounded_just_above_grows(psi, phi):
    Omega_max = stability_limit(psi, phi)
    dt = 1e-4
    rho = spectral_radius(1.01 * Omega_max, psi, phi)
    steps = {0.99: 5000, 1.01: int(np.ceil(np.log(1e8) / np.log(rho)))}  # above: rho^n = 1e8
    peaks = {}
    for factor, n in steps.items():
        omega = factor * Omega_max / dt
        r = integrate(oscillator(omega), [1.0], [0.0], (0.0, n * dt), dt, psi=psi, phi=phi)
        peaks[factor] = np.abs(r.u[:, 0]).max()
    # below: bounded by the eigenvector conditioning near the double root at -1 (~10 at 0.99)
    assert peaks[0.99] < 30
    assert peaks[1.01] > 1e6  # grows as rho^n = 1e8, up to the eigenvector projection


def test_check_time_step_refuses_a_step_above_the_bound():
    omega_max = 2 * np.pi * 2000.0  # e.g. a Hertz spring at 2 kHz
    assert check_time_step(1e-4, omega_max) == pytest.approx(omega_max * 1e-4 / 2)
    with pytest.raises(ValueError, match=r"Omega_max = 2.*2000 Hz.*dt <= 0.000159"):
        check_time_step(2e-4, omega_max)
    with pytest.raises(ValueError, match="above the stability limit"):
        integrate(oscillator(omega_max), [1.0], [0.0], (0.0, 0.01), 2e-4, omega_max=omega_max)
    with pytest.raises(ValueError, match="unstable for every time step"):
        check_time_step(1e-5, omega_max, psi=0.4, phi=0.4)


def test_nan_names_time_and_dof_exactly_despite_sparse_checks():
    dt, t_bad = 1e-4, 0.0123
    names = ["car_body.z", "bogie.z", "wheelset.z"]

    def acc(t, u, v):
        a = -(OMEGA**2) * u
        if t > t_bad:
            a[1] = np.nan
        return a

    with pytest.raises(NumericalInstabilityError, match="bogie.z") as info:
        integrate(acc, np.ones(3), np.zeros(3), (0.0, 0.1), dt, dof_names=names, check_every=100)
    err = info.value
    # the first step after t_bad gives a NaN acceleration; the replay finds that very step
    assert err.time == pytest.approx(np.ceil(t_bad / dt + 1e-9) * dt, abs=1e-12)
    assert (err.dof, err.dof_name, err.quantity) == (1, "bogie.z", "acceleration")
    assert np.isnan(err.value)


def test_runaway_names_time_and_dof():
    # u'' = +omega^2 u on DOF 2: u = cosh(omega t) crosses the bound at arccosh(bound)/omega
    dt, bound = 1e-5, 1e3
    omega = 2 * np.pi * 5.0
    sign = np.array([-1.0, -1.0, 1.0])
    with pytest.raises(NumericalInstabilityError, match="'dof 2'.*exceeds the bound") as info:
        integrate(lambda t, u, v: sign * omega**2 * u, np.ones(3), np.zeros(3), (0.0, 1.0), dt, max_displacement=bound)
    err = info.value
    assert (err.dof, err.quantity) == (2, "displacement")
    t_cross = np.arccosh(bound) / omega
    # first step beyond the crossing; the scheme's relative error ~(omega t)(omega dt)^2 shifts
    # the crossing by far less than one step
    assert t_cross <= err.time < t_cross + dt


def test_stride_and_callback_store_every_kth_step():
    dt, k = 1e-4, 7
    full = integrate(oscillator(OMEGA), [1.0], [0.0], (0.0, 0.07), dt, save=("u", "v", "a"))
    seen = []
    strided = integrate(
        oscillator(OMEGA),
        [1.0],
        [0.0],
        (0.0, 0.07),
        dt,
        stride=k,
        save=("u",),
        callback=lambda t, u, v, a: seen.append((t, u[0])),
        progress=True,
    )
    np.testing.assert_array_equal(strided.u, full.u[::k])
    np.testing.assert_allclose(strided.t, full.t[::k], rtol=0, atol=1e-15)
    assert strided.v is None and len(seen) == len(strided.t)
    np.testing.assert_allclose(full.a[:, 0], -(OMEGA**2) * full.u[:, 0], rtol=1e-14)


def test_integrator_step_is_in_place_and_starts_with_psi_phi_zero():
    solver = ZhaiIntegrator(oscillator(OMEGA), 0.0, [1.0], [0.0], 1e-3)
    u_buffer = solver.u
    solver.step()
    assert solver.u is u_buffer  # no reallocation of the state
    Omega2 = (OMEGA * 1e-3) ** 2
    assert solver.u[0] == pytest.approx(1 - Omega2 / 2, rel=1e-14)  # u0 + v0 dt + a0 dt^2 / 2
    assert solver.v[0] == pytest.approx(-(OMEGA**2) * 1e-3, rel=1e-14)  # v0 + a0 dt


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"t_span": (0.0, 0.00105)}, "whole number of time steps"),
        ({"stride": 0}, "stride"),
        ({"save": ("x",)}, "save"),
        ({"dof_names": ["a", "b"]}, "dof_names"),
        ({"max_displacement": -1.0}, "max_displacement"),
    ],
)
def test_bad_arguments_are_refused(kwargs, message):
    args = {"t_span": (0.0, 0.001)} | kwargs
    with pytest.raises(ValueError, match=message):
        integrate(oscillator(OMEGA), [1.0], [0.0], dt=1e-4, **args)


@pytest.mark.slow
def test_hertz_contact_convergence_study():
    # three halvings against the tight solve_ivp reference: the error ratio stays ~4 throughout
    acc, d0, omega, A, f = hertz_oscillator()
    T = 0.05
    ref = solve_ivp(
        lambda t, y: [y[1], float(acc(t, y[0], y[1]))],
        (0.0, T),
        [d0, 0.0],
        method="DOP853",
        rtol=1e-12,
        atol=1e-16,
        dense_output=True,
    )
    errors = []
    for dt in (4e-5, 2e-5, 1e-5, 5e-6):
        r = integrate(acc, [d0], [0.0], (0.0, T), dt)
        errors.append(np.abs(r.u[:, 0] - ref.sol(r.t)[0]).max())
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    np.testing.assert_allclose(ratios, 4.0, rtol=0.15)  # kink in u'' at each loss of contact


def test_explicit_damping_lowers_the_stability_limit():
    # the damped amplification matrix predicts growth at Omega = 1.9 < 2 for zeta = 0.2 ...
    zeta, Omega, dt = 0.2, 1.9, 1e-4
    rho = spectral_radius(Omega, zeta=zeta)
    assert rho > 1.05
    omega = Omega / dt
    n = int(np.ceil(np.log(1e8) / np.log(rho)))
    r = integrate(oscillator(omega, zeta), [1.0], [0.0], (0.0, n * dt), dt)
    assert np.abs(r.u[:, 0]).max() > 1e5  # ... and the run grows: rho^n = 1e8
    # well inside the bound the per-step decay is exp(-zeta Omega), to O(Omega^3) = 1e-6
    assert spectral_radius(0.01, zeta=zeta) == pytest.approx(np.exp(-zeta * 0.01), rel=1e-6)


def test_first_order_state_decays_at_its_rate_and_is_stable_below_tau():
    # w' = -w / tau carried as the last entry of v (first_order=1) beside an oscillator: w follows
    # exp(-t / tau) to the AB2 error (second order: relative error ~ (dt / tau)^2 t / tau), its u
    # entry is held; the AB2 update of w is stable for dt < tau and grows beyond (real-axis
    # interval (-1, 0) of the two-step Adams-Bashforth method).
    tau = 0.02

    def acc(t, u, v):
        return np.array([-(OMEGA**2) * u[0], -v[1] / tau])

    dt = tau / 50
    r = integrate(acc, [1.0, 0.0], [0.0, 1.0], (0.0, 5 * tau), dt, first_order=1)
    np.testing.assert_allclose(r.v[:, 1], np.exp(-r.t / tau), rtol=5 * 5 * (dt / tau) ** 2, atol=1e-12)
    np.testing.assert_array_equal(r.u[:, 1], 0.0)
    np.testing.assert_allclose(r.u[:, 0], np.cos(OMEGA * r.t), atol=1e-3)
    for factor, grows in ((0.95, False), (1.05, True)):
        dt = factor * tau
        r = integrate(acc, [0.0, 0.0], [0.0, 1.0], (0.0, 400 * dt), dt, first_order=1)
        assert bool(abs(r.v[-1, 1]) > 1.0) == grows


def test_first_order_count_is_checked():
    with pytest.raises(ValueError, match="first_order"):
        integrate(oscillator(OMEGA), [1.0], [0.0], (0.0, 1e-3), 1e-4, first_order=2)


def test_per_dof_displacement_bound():
    # a drifting cyclic coordinate (u1 = t) is exempt with an infinite bound; a bounded one is reported
    def acc(t, u, v):
        return np.array([-(OMEGA**2) * u[0], 0.0])

    r = integrate(acc, [1.0, 0.0], [0.0, 1.0], (0.0, 2.0), 1e-4, max_displacement=[1.5, np.inf])
    assert r.u[-1, 1] == pytest.approx(2.0)
    with pytest.raises(NumericalInstabilityError, match="'dof 1'.*bound 1.5"):
        integrate(acc, [1.0, 0.0], [0.0, 1.0], (0.0, 2.0), 1e-4, max_displacement=[np.inf, 1.5])


# ------------------------------------------------------------------ implicit damping


def damped_with_solver(omega, gamma, stabiliser=None):
    """``u'' = -omega^2 u - gamma u'`` returning ``(a, solve)`` for ``implicit_damping=True``;
    the solver uses the damping rate ``stabiliser`` (default: exact)."""
    rate = gamma if stabiliser is None else stabiliser

    def acceleration(t, u, v):
        return -(omega**2) * u - gamma * v, lambda r, s: r / (1.0 + s * rate)

    return acceleration


@pytest.mark.parametrize("x", [0.0, 0.5, 1.0, 3.0, 10.0])
@pytest.mark.parametrize("Omega", [0.05, 0.7, 1.5, 1.99])
def test_implicit_damping_amplification_is_the_closed_form(Omega, x):
    # eigenvalues of the amplification matrix = roots of lambda ((2 + x) lambda^2 +
    # (2 Omega^2 - 4) lambda + (2 - x)) (module docstring), x = gamma dt = 2 zeta Omega
    zeta = x / (2 * Omega)
    eigenvalues = np.sort_complex(np.linalg.eigvals(amplification_matrix(Omega, zeta=zeta, implicit_zeta=zeta)))
    roots = np.sort_complex(np.append(np.roots([2 + x, 2 * Omega**2 - 4, 2 - x]), 0.0))
    np.testing.assert_allclose(eigenvalues, roots, atol=1e-7)
    # inside the unit disk up to the undamped bound 2, at any damping
    assert np.abs(roots).max() <= 1.0 + 1e-12
    # the mismatched form with x~ = x / 2 (a solver at half the damping)
    xt = 0.5 * x
    eigenvalues = np.sort_complex(
        np.linalg.eigvals(amplification_matrix(Omega, zeta=zeta, implicit_zeta=xt / (2 * Omega)))
    )
    roots = np.sort_complex(np.roots([2 + xt, 2 * Omega**2 + 3 * x - 3 * xt - 4, 2 - 4 * x + 3 * xt, x - xt]))
    np.testing.assert_allclose(eigenvalues, roots, atol=1e-7)


def test_implicit_damping_stable_to_omega_dt_two_at_every_damping_rate():
    # explicit: the damping alone bounds the step (gamma dt < 1 for the velocity update); implicit:
    # the bound is Omega <= 2 whatever gamma dt (here up to 100)
    x = np.array([0.1, 1.0, 2.0, 5.0, 10.0, 100.0])
    for Omega in (1e-3, 0.5, 1.0, 1.9, 2.0):
        rho = spectral_radius(Omega, zeta=x / (2 * Omega), implicit_zeta=x / (2 * Omega))
        assert np.all(rho <= 1.0 + 1e-9), (Omega, rho)
    assert spectral_radius(2.02, zeta=1.0 / 2.02, implicit_zeta=1.0 / 2.02) > 1.0
    explicit = spectral_radius(1e-3, zeta=x / 2e-3)
    assert np.all(explicit[x >= 2.0] > 1.0)


@pytest.mark.parametrize("x", [0.5, 3.0, 10.0])
def test_implicit_damping_integrator_follows_central_difference_with_centred_damping(x):
    # the integrator with a solver: u_{n+1} - 2 u_n + u_{n-1} = -Omega^2 u_n - x (u_{n+1} - u_{n-1}) / 2
    # from the second step on; bounded at gamma dt = 10, where the explicit update blows up
    Omega, dt = 1.2, 1e-3
    omega, gamma = Omega / dt, x / dt
    r = integrate(damped_with_solver(omega, gamma), [1.0], [0.0], (0.0, 400 * dt), dt, implicit_damping=True)
    u = r.u[:, 0]
    residual = (1 + x / 2) * u[3:] - (2 - Omega**2) * u[2:-1] + (1 - x / 2) * u[1:-2]
    np.testing.assert_allclose(residual, 0.0, atol=1e-12)
    assert np.abs(u).max() <= 1.0 + 1e-12
    if x > 2:
        with pytest.raises(NumericalInstabilityError):
            integrate(oscillator(omega, gamma / (2 * omega)), [1.0], [0.0], (0.0, 400 * dt), dt, max_displacement=10.0)


def test_implicit_damping_is_second_order():
    # a lightly damped oscillator (zeta 0.2) with implicit damping: the error falls fourfold per halved step
    zeta = 0.2
    errors = []
    for dt in (4e-4, 2e-4, 1e-4):
        r = integrate(damped_with_solver(OMEGA, 2 * zeta * OMEGA), [1.0], [0.0], (0.0, 0.5), dt, implicit_damping=True)
        errors.append(np.abs(r.u[:, 0] - damped_exact(r.t, OMEGA, zeta)).max())
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.1)
    assert errors[1] / errors[2] == pytest.approx(4.0, rel=0.05)


def test_implicit_damping_of_a_light_mass_on_a_heavy_one():
    # a small system: a light mass (1 kg, on a spring of omega dt = 1.5) tied to a heavy one
    # (1000 kg) by a dashpot c of rate c / m = 10 / dt; the solver applies (I + s M^-1 C)^-1 for
    # C = c g g^T, g = (1, -1) (Woodbury). The one-step amplification matrix, from the integrator
    # column by column of the state (u, v, a~_{n-1}), has its spectrum within the unit disk; the
    # explicit method at the same step grows.
    dt, c = 1e-4, 1e5
    m = np.array([1.0, 1000.0])
    k = np.array([(1.5 / dt) ** 2, 1000.0 * (0.01 / dt) ** 2])
    g = np.array([1.0, -1.0])

    def acceleration(t, u, v):
        def solve(r, s):
            return r - (g / m) * (g @ r) / (1.0 / (s * c) + g @ (g / m))

        return (-k * u - c * g * (g @ v)) / m, solve

    def explicit(t, u, v):
        return acceleration(t, u, v)[0]

    def one_step(state, implicit):
        u, v, a_prev = state[:2], state[2:4], state[4:]
        solver = ZhaiIntegrator(acceleration if implicit else explicit, 0.0, u, v, dt, implicit_damping=implicit)
        solver.n, solver.a_prev[:] = 1, a_prev  # a step of the recurrence, not the start-up one
        if implicit:  # a~_n filtered against a~_{n-1}
            a, solve = acceleration(0.0, u, v)
            solver.a[:] = a_prev + solve(a - a_prev, 0.5 * dt)
        solver.step()
        return np.concatenate([solver.u, solver.v, solver.a_prev])

    scale = np.array([1.0, 1.0, 1 / dt, 1 / dt, 1 / dt**2, 1 / dt**2])  # (u, dt v, dt^2 a) in units of u
    for implicit, bounded in ((True, True), (False, False)):
        A = np.column_stack([one_step(e * scale, implicit) / scale for e in np.eye(6)])
        rho = np.abs(np.linalg.eigvals(A)).max()
        assert (rho <= 1.0 + 1e-9) == bounded, rho
    # and a free run stays bounded
    r = integrate(acceleration, [1e-3, 0.0], [0.0, 0.0], (0.0, 0.2), dt, implicit_damping=True, save=("u",))
    assert np.abs(r.u).max() <= 1e-3 * (1 + 1e-9)


# --------------------------------------------------------------------------------------------
# Implicit diagonal stiffness (stiffness_filter) and the centred velocity
# --------------------------------------------------------------------------------------------


def test_stiffness_filter_is_newmark_beta_above_the_threshold_only():
    dt = 1e-4
    omega = np.array([0.0, 0.5, 1.0, 1.01, 5.0, 100.0]) / dt
    D = implicit_stiffness_filter(omega**2, dt, beta=0.3, threshold=1.0)
    Omega = omega * dt
    expected = np.where(Omega > 1.0, 1.0 / (1.0 + 0.3 * Omega**2), 1.0)
    np.testing.assert_allclose(D, expected, rtol=1e-15)
    with pytest.raises(ValueError, match="at least 1/4"):
        implicit_stiffness_filter(omega**2, dt, beta=0.2)
    with pytest.raises(ValueError, match="stiffness_rate"):
        implicit_stiffness_filter([-1.0], dt)


@pytest.mark.parametrize("Omega", [1.5, 3.0, 10.0, 1000.0])
def test_filtered_stiff_oscillator_follows_newmark_and_stays_bounded(Omega):
    # far above the explicit bound Omega = 2: the recurrence is u_{n+1} - 2 u_n + u_{n-1} =
    # -Omega^2 (beta u_{n+1} + (1 - 2 beta) u_n + beta u_{n-1}), Newmark's average, from the second
    # step on; its amplitude is conserved (|lambda| = 1: the cosine of the step angle is
    # 1 - Omega_eff^2 / 2 with Omega_eff^2 = Omega^2 / (1 + beta Omega^2) < 1 / beta)
    dt, beta = 1e-3, 0.3
    omega = Omega / dt
    D = implicit_stiffness_filter([omega**2], dt, beta=beta)
    r = integrate(oscillator(omega), [1.0], [0.0], (0.0, 2000 * dt), dt, stiffness_filter=D)
    u = r.u[:, 0]
    W2 = Omega**2
    residual = (1 + beta * W2) * (u[3:] + u[1:-2]) - (2 - (1 - 2 * beta) * W2) * u[2:-1]
    np.testing.assert_allclose(residual, 0.0, atol=1e-13 * (1 + beta * W2))
    assert np.abs(u).max() < 2.0
    if Omega > 2.0:  # beyond the explicit bound the plain scheme grows
        with pytest.raises(NumericalInstabilityError):
            integrate(oscillator(omega), [1.0], [0.0], (0.0, 2000 * dt), dt, max_displacement=10.0)


def test_filter_keeps_the_static_displacement_and_leaves_slow_dofs_bit_identical():
    # a stiff DOF (Omega = 20) under a constant force with damping settles at F / k exactly; a
    # slow DOF (Omega = 0.1) beside it, D = 1, steps as without the filter, to the last bit
    dt = 1e-3
    omega = np.array([20.0, 0.1]) / dt
    F = np.array([3.0, 0.0])

    def acceleration(t, u, v):
        return F - omega**2 * u - 0.05 * omega * v

    D = implicit_stiffness_filter(omega**2, dt)
    assert D[1] == 1.0 and D[0] < 0.01
    filtered = integrate(acceleration, [0.0, 1.0], [0.0, 0.0], (0.0, 4.0), dt, stiffness_filter=D)
    slow_only = np.array([0.0, 1.0])
    plain = integrate(lambda t, u, v: acceleration(t, u, v) * slow_only, [0.0, 1.0], [0.0, 0.0], (0.0, 4.0), dt)
    assert filtered.u[-1, 0] == pytest.approx(F[0] / omega[0] ** 2, rel=1e-9)
    np.testing.assert_array_equal(filtered.u[:, 1], plain.u[:, 1])


def test_filtered_scheme_is_second_order_below_the_threshold_and_consistent_above_it():
    # a 10 Hz oscillator with the filter forced on (threshold 0): the filter's own error is
    # O(Omega^2) as the plain scheme's, so the error falls fourfold per halved step
    errors = []
    for dt in (4e-3, 2e-3, 1e-3):
        D = implicit_stiffness_filter([OMEGA**2], dt, threshold=0.0)
        r = integrate(oscillator(OMEGA), [1.0], [0.0], (0.0, 0.5), dt, stiffness_filter=D)
        errors.append(np.abs(r.u[:, 0] - np.cos(OMEGA * r.t)).max())
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.1)
    assert errors[1] / errors[2] == pytest.approx(4.0, rel=0.05)


def test_filter_with_implicit_damping_on_a_stiff_light_mass():
    # the light mass of test_implicit_damping_of_a_light_mass_on_a_heavy_one on a spring of
    # omega dt = 30, far above the explicit bound, with its dashpot c = 10 m / dt: filtered
    # stiffness and implicit damping together (the solver applying D M^-1) stay bounded and settle
    # at the static deflection under a constant force; the solver applying M^-1 instead (D left
    # out, C seen too large) is not that scheme
    dt, c = 1e-4, 1e5
    m = np.array([1.0, 1000.0])
    k = np.array([(30.0 / dt) ** 2, 1000.0 * (0.01 / dt) ** 2])
    g = np.array([1.0, -1.0])
    F = np.array([1e3, 0.0])
    D = implicit_stiffness_filter(k / m, dt)
    assert D[0] < 1e-2 and D[1] == 1.0

    def acceleration(t, u, v):
        def solve(r, s):
            w = D / m
            return r - (w * g) * (g @ r) / (1.0 / (s * c) + g @ (w * g))

        return (F - k * u - c * g * (g @ v)) / m, solve

    r = integrate(acceleration, [0.0, 0.0], [0.0, 0.0], (0.0, 1.0), dt, implicit_damping=True, stiffness_filter=D)
    assert np.all(np.isfinite(r.u))
    np.testing.assert_allclose(r.u[-1], np.linalg.solve(np.diag(k), F), rtol=1e-6, atol=1e-12)


def test_centred_velocity_is_the_displacement_recurrence_s_and_more_accurate_than_the_update_s():
    # the stored (callback) velocity is (u_{n+1} - u_{n-1}) / (2 dt) of the recurrence. The
    # recurrence from u_0 = 1, v_0 = 0 is u_n = cos(w t_n) exactly, w = (2 / dt) arcsin(Omega / 2):
    # against that trajectory's derivative -w sin(w t) the centred velocity errs by Omega^2 / 6
    # relative, the Adams-Bashforth update's velocity, which lags it by (dt / 2)(a_n - a_{n-1}), by
    # Omega^2 / 3
    dt = 2e-3
    r = integrate(oscillator(OMEGA), [1.0], [0.0], (0.0, 1.0), dt, save=("u", "v"))
    np.testing.assert_allclose(r.v[1:-1, 0], (r.u[2:, 0] - r.u[:-2, 0]) / (2 * dt), rtol=0, atol=1e-12)
    w = 2.0 / dt * np.arcsin(OMEGA * dt / 2.0)
    np.testing.assert_allclose(r.u[:, 0], np.cos(w * r.t), atol=1e-12)
    solver = ZhaiIntegrator(oscillator(OMEGA), 0.0, [1.0], [0.0], dt)
    update = []
    for _ in range(200):
        solver.step()
        update.append(solver.v[0])
    exact = -w * np.sin(w * r.t[1:201])
    centred_error = np.abs(r.v[1:201, 0] - exact).max() / w
    assert centred_error == pytest.approx((OMEGA * dt) ** 2 / 6, rel=0.02)
    assert np.abs(np.array(update) - exact).max() / w == pytest.approx((OMEGA * dt) ** 2 / 3, rel=0.02)


def test_filtered_damping_damps_the_stiff_dof_alone_at_its_predicted_rate():
    # a stiff DOF (Omega = 4, filtered) and a slow one (Omega = 0.1) side by side, undamped. With
    # the filter, the stiff DOF steps as the plain scheme at Omega_eff = Omega sqrt(D) and, with the
    # numerical damping c = epsilon dt k, at the damping ratio zeta_eff = epsilon Omega sqrt(D) / 2
    # (its acceleration D (-k u - c v) / m): its envelope falls as the spectral radius of that
    # scheme per step (0.794: 8.9e-36 after 350 steps), within a factor 3; without the damping it
    # rings on; the slow DOF is bit-identical to the run without; and the damped filtered mode is
    # stable at every Omega
    dt, beta, epsilon = 1e-3, 0.3, 0.05
    omega = np.array([4.0, 0.1]) / dt
    rate = omega**2
    D = implicit_stiffness_filter(rate, dt, beta=beta)
    c = filtered_damping_rate(rate, dt, D, epsilon=epsilon)
    np.testing.assert_allclose(c, [epsilon * dt * rate[0], 0.0])
    u0 = [1.0, 1.0]
    damped = integrate(oscillator(omega), u0, [0.0, 0.0], (0.0, 400 * dt), dt, stiffness_filter=D, filter_damping=c)
    plain = integrate(oscillator(omega), u0, [0.0, 0.0], (0.0, 400 * dt), dt, stiffness_filter=D)
    np.testing.assert_array_equal(damped.u[:, 1], plain.u[:, 1])
    assert np.abs(plain.u[-50:, 0]).max() > 0.9
    rho = spectral_radius(4.0 * np.sqrt(D[0]), zeta=epsilon * 4.0 * np.sqrt(D[0]) / 2)
    assert rho == pytest.approx(0.794, abs=1e-3)
    measured = np.abs(damped.u[-50:, 0]).max()
    assert rho**350 / 3 < measured < 3 * rho**350
    for Omega in np.geomspace(1.001, 1e4, 60):
        d = 1.0 / (1.0 + beta * Omega**2)
        assert spectral_radius(Omega * np.sqrt(d), zeta=epsilon * Omega * np.sqrt(d) / 2) <= 1.0 + 1e-12
    with pytest.raises(ValueError, match="filter_damping"):
        integrate(oscillator(omega), u0, [0.0, 0.0], (0.0, 10 * dt), dt, filter_damping=c)
