"""Fixed-step explicit time integration of M u'' = F(t, u, u'): Zhai's two-step method.

Zhai's "new fast explicit method" advances displacement ``u`` and velocity ``v`` with the
accelerations of the two previous steps,

    u_{n+1} = u_n + v_n dt + (1/2 + psi) a_n dt^2 - psi a_{n-1} dt^2
    v_{n+1} = v_n + (1 + phi) a_n dt - phi a_{n-1} dt
    a_{n+1} = acceleration(t_{n+1}, u_{n+1}, v_{n+1}),

with ``psi = phi = 0`` on the start-up step (no ``a_{-1}``) and ``psi = phi = 1/2`` by default.
The user's ``acceleration`` applies ``M^-1`` itself, so the method needs no matrix
factorisation and no iteration: one acceleration evaluation per step.

Properties of the default ``psi = phi = 1/2`` (derived below from the amplification matrix and
checked in the tests): for forces that depend on ``u`` only, eliminating ``v`` gives
``u_{n+1} - 2 u_n + u_{n-1} = dt^2 a_n``, the central-difference recurrence, so the displacement
is second-order accurate, free of numerical damping on an undamped oscillator (spectral radius
exactly 1) and stable for ``omega dt <= 2``; the velocity is the two-step Adams-Bashforth
integral of the acceleration.

First-order states ``w' = g(t, u, v, w)`` (e.g. the deflection of a spring in series with a
damper) ride along as the last ``first_order`` entries of ``v``, with ``g`` returned in the
matching entries of the acceleration: the velocity update steps them with the same two-step
Adams-Bashforth rule, ``w_{n+1} = w_n + dt ((1 + phi) g_n - phi g_{n-1})``, and their ``u``
entries are held. For ``w' = -w / tau`` that rule is stable for ``dt < tau`` (``phi = 1/2``:
the real-axis interval of AB2), a bound the caller checks against its own relaxation times.

Implicit damping (``implicit_damping=True``). A stiff linear damping ``-M^-1 C v`` inside the
acceleration bounds the explicit step like a first-order state (``gamma dt < 1`` for a damping
rate ``gamma``). The caller may hand its ``C`` (of the state of each evaluation) to the
integrator, which then steps with the *filtered* acceleration

    a~_n = a~_{n-1} + (I + (dt/2) M^-1 C_n)^-1 (a_n - a~_{n-1}),   a~_0 = a_0,

in place of ``a_n`` in both updates, i.e. ``M a~_n = f_n - (dt/2) C_n (a~_n - a~_{n-1})``: the
damping force is taken at the velocity ``v_n + (dt/2) (a~_n - a~_{n-1})``. The correction is of
the order ``dt^2 C a'``, so the scheme stays second-order (for any ``C``, exact or not). On
``u'' = -omega^2 u - gamma u'`` with ``C`` exact (``Omega = omega dt``, ``x = gamma dt``) the
characteristic polynomial of the default ``psi = phi = 1/2`` becomes
``lambda ((2 + x) lambda^2 + (2 Omega^2 - 4) lambda + (2 - x))``, i.e.

    (u_{n+1} - 2 u_n + u_{n-1}) / dt^2 = -omega^2 u_n - gamma (u_{n+1} - u_{n-1}) / (2 dt),

the central-difference method with centred damping: stable for ``Omega <= 2`` at *every*
damping rate (the roots have product ``(2 - x) / (2 + x)``), where the explicit update needs
``x < 1``. With an inexact ``C~ = C x~ / x`` the polynomial is ``(2 + x~) lambda^3 + (2 Omega^2 +
3 x - 3 x~ - 4) lambda^2 + (2 - 4 x + 3 x~) lambda + (x - x~)`` (:func:`amplification_matrix`,
``implicit_zeta``): ``C~`` must neither exceed ``C`` much (it amplifies undamped motion) nor fall
far below it (it leaves the explicit bound). The caller applies ``(I + s M^-1 C)^-1`` itself,
cheaply when ``C`` is of low rank (Woodbury).

Implicit diagonal stiffness (``stiffness_filter``). The stiff, lightly coupled DOFs of a model
(the high modes of a modal rail, a very stiff elastic mode) bound the explicit step by their own
frequency, far above the band of interest. Taking the diagonal part ``K_d`` of their stiffness at
the displacement the central-difference recurrence reaches with weights ``(beta, 1 - 2 beta,
beta)`` over ``(u_{n+1}, u_n, u_{n-1})`` (Newmark's average of the displacement; ``u_n + beta dt^2
a~_n`` in the recurrence ``u_{n+1} - 2 u_n + u_{n-1} = dt^2 a~_n`` of ``psi = phi = 1/2``) gives
``(M + beta dt^2 K_d) a~_n = f_n - K_d u_n``, i.e. the plain acceleration scaled per DOF:

    a~_n = D a_n,    D_i = 1 / (1 + beta_i omega_i^2 dt^2),    omega_i^2 = K_ii / M_ii.

On a DOF's own stiffness the recurrence becomes ``delta^2 u = -Omega^2 / (1 + beta Omega^2) u``
(``Omega = omega_i dt``): stable for any ``Omega`` when ``beta >= 1/4``, with the effective
``Omega_eff = Omega / sqrt(1 + beta Omega^2) < 1 / sqrt(beta)``, which leaves the explicit rest
(couplings, contact) the margin up to 2. Static displacements are exact (``delta^2 u = 0`` gives
``K u = f``). :func:`implicit_stiffness_filter` builds ``D`` with ``beta_i = beta`` on the DOFs
with ``Omega_i`` above a threshold (1: the DOFs below it, e.g. everything below 2.5 kHz at 62.5
us, keep the plain scheme and its ``Omega^2 / 24`` frequency error) and 0 elsewhere. Under
``implicit_damping`` the filter and the damping combine as ``(M + beta dt^2 K_d + (dt/2) C)``:
``a~_n = a~_{n-1} + (I + (dt/2) D M^-1 C)^-1 (D a_n - a~_{n-1})``, so the caller's solver must
apply ``D M^-1`` in place of ``M^-1``.

Numerical damping of the filtered DOFs (``filter_damping``). Their numerical frequencies are
compressed below ``1 / sqrt(beta)`` per step (2-5 kHz at 62.5 us), where without damping they
ring: a kick (a moving track section's shift) leaves them ringing near a quarter of the step
rate, and an output sampled every fourth step aliases that into the lowest frequencies (measured
at 62.5 us, 500 km/h: 0.8 N RMS of vertical force at 10-40 Hz against 0.09 N on the fixed
section). A stiffness-proportional damping of those DOFs alone, ``c_i = epsilon dt K_ii``
(:func:`filtered_damping_rate`, ``epsilon = 0.05``), removes it (0.09 N). A filtered DOF then
steps as the plain scheme at ``Omega_eff = Omega sqrt(D)`` with the explicit damping ratio
``zeta = epsilon Omega sqrt(D) / 2 <= epsilon / (2 sqrt(beta)) = 0.046``: its spectral radius
(:func:`spectral_radius`) stays below 1 at every ``Omega`` (0.79 per step at ``Omega = 4``),
approaching 1 as ``Omega`` grows, where ``Omega_eff -> 1 / sqrt(beta) = 1.83`` meets the
explicitly damped scheme's bound (about 1.83 at that ``zeta``): ``epsilon`` has no room to grow
(0.1 is unstable from ``Omega`` of about 5). It vanishes with ``dt`` and touches no DOF below the
threshold.

Centred velocity. The velocity of the update is the two-step Adams-Bashforth integral of the
acceleration, which lags the displacement recurrence's own, centred, velocity ``(u_{n+1} -
u_{n-1}) / (2 dt) = v_n + (dt / 2)(a~_n - a~_{n-1})`` (from the two updates) by about ``dt^2 /
2`` times the rate of the acceleration; the implicit damping takes its forces at the centred one.
:func:`integrate` hands the centred velocity to ``callback`` (and stores it): a velocity-dependent
output (a creep force) recorded at it is the force of the step, the implicit damping included.

The module knows nothing about railways: it integrates any first-order-in-time pair
``(u, v)`` of equal-length float arrays.

References
----------
Zhai, W. (1996). Two simple fast integration methods for large-scale dynamic problems in
engineering. Int. J. Numer. Meth. Engng 39, 4199-4214 (key ``zhai1996``), eqs. for the
"new fast explicit method"; start-up and parameter choice as in the reference notes, section 7.
Newmark, N. M. (1959). A method of computation for structural dynamics. J. Eng. Mech. Div. ASCE
85, 67-94: the ``beta`` average of the displacement, unconditionally stable for ``beta >= 1/4``.
"""

from dataclasses import dataclass

import numba
import numpy as np
from tqdm import tqdm


@numba.njit(cache=True)
def _zhai_update(u, v, a, a_prev, dt, psi, phi, n_second):
    """One displacement and velocity update of Zhai's method, in place (module docstring); the
    entries from ``n_second`` on are first-order states (velocity update only)."""
    ca, cp = (0.5 + psi) * dt * dt, psi * dt * dt
    va, vp = (1.0 + phi) * dt, phi * dt
    for i in range(n_second):
        u[i] += v[i] * dt + ca * a[i] - cp * a_prev[i]
    for i in range(u.size):
        v[i] += va * a[i] - vp * a_prev[i]


@numba.njit(cache=True)
def _filtered(a, D, gain, v, previous, out):
    """``out = D a - gain v``: the stiffness filter's scaling and its numerical damping, one pass;
    minus ``previous`` unless it is empty (the increment that the implicit creep damping solves for)."""
    if previous.size:
        for i in range(out.size):
            out[i] = (a[i] * D[i] - gain[i] * v[i]) - previous[i]
    else:
        for i in range(out.size):
            out[i] = a[i] * D[i] - gain[i] * v[i]


@numba.njit(cache=True)
def _centred(v, a, a_prev, half_step, n_second, out):
    """``out = v + half_step (a - a_prev)`` on the first ``n_second`` entries, ``v`` beyond (the
    centred velocity, :meth:`ZhaiIntegrator.centred_velocity`)."""
    for i in range(n_second):
        out[i] = v[i] + half_step * (a[i] - a_prev[i])
    for i in range(n_second, v.size):
        out[i] = v[i]


_NONE = np.empty(0)  # no previous acceleration for _filtered

CHECK_EVERY = 100
"""Default steps between two instability checks of :func:`integrate` (and its ``remap`` calls)."""


class NumericalInstabilityError(RuntimeError):
    """A state value became NaN/inf or exceeded the displacement bound.

    Attributes
    ----------
    time : float
        Time [s] of the first step at which the value was bad.
    dof : int
        Index of the degree of freedom.
    dof_name : str
        Its name (``dof_names[dof]``, or ``"dof <index>"`` without names).
    quantity : str
        ``"displacement"``, ``"velocity"`` or ``"acceleration"``.
    value : float
        The offending value.
    """

    def __init__(self, message, *, time, dof, dof_name, quantity, value):
        super().__init__(message)
        self.time = time
        self.dof = dof
        self.dof_name = dof_name
        self.quantity = quantity
        self.value = value


# --------------------------------------------------------------------------------------------
# Linear stability of the scheme on the undamped oscillator u'' = -omega^2 u
# --------------------------------------------------------------------------------------------


def amplification_matrix(Omega, psi=0.5, phi=0.5, zeta=0.0, implicit_zeta=0.0):
    """Amplification matrix of Zhai's method on ``u'' = -omega^2 u - 2 zeta omega u'``.

    With ``Omega = omega dt``, the state ``x_n = (u_n, dt v_n, dt^2 a~_{n-1})`` and
    ``dt^2 a_n = -Omega^2 u_n - 2 zeta Omega (dt v_n)``, one step is ``x_{n+1} = A x_n``. The
    stepped acceleration is ``a~_n = a~_{n-1} + f (a_n - a~_{n-1})`` with
    ``f = 1 / (1 + zeta~ Omega)`` for a damping ``C~`` of ratio ``zeta~ = implicit_zeta`` handed
    to the integrator (module docstring, "Implicit damping"); ``implicit_zeta = 0`` (``f = 1``,
    ``a~ = a``) is the plain explicit method. For ``zeta = implicit_zeta = 0``

        A = [[1 - (1/2 + psi) Omega^2,  1,  -psi],
             [-(1 + phi) Omega^2,       1,  -phi],
             [-Omega^2,                 0,   0  ]],

    whose characteristic polynomial is
    ``lambda^3 + ((1/2 + psi) Omega^2 - 2) lambda^2 + (1 + (1/2 + phi - 2 psi) Omega^2) lambda
    + (psi - phi) Omega^2``.

    Parameters
    ----------
    Omega : float or array_like [1]
        Non-dimensional time step ``omega dt``.
    psi, phi : float [1]
        Zhai's parameters.
    zeta : float or array_like [1]
        Viscous damping ratio of the acceleration (explicit unless ``implicit_zeta`` is given).
    implicit_zeta : float or array_like [1]
        Damping ratio of the ``C`` handed to the integrator (``implicit_damping``); equal to
        ``zeta`` when it is exact.

    Returns
    -------
    ndarray, shape ``broadcast(Omega, zeta, implicit_zeta).shape + (3, 3)``
    """
    W, zeta, implicit_zeta = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (Omega, zeta, implicit_zeta)))
    W2, D = W**2, 2.0 * zeta * W
    f = 1.0 / (1.0 + implicit_zeta * W)  # filter gain: (1 + (dt / 2) C~ / m)^-1
    # dt^2 a~_n = f (-Omega^2 u_n - D dt v_n) + (1 - f) dt^2 a~_{n-1}
    row = np.stack([-f * W2, -f * D, 1.0 - f], axis=-1)
    A = np.zeros(W.shape + (3, 3))
    A[..., 0, :] = (0.5 + psi) * row
    A[..., 0, 0] += 1.0
    A[..., 0, 1] += 1.0
    A[..., 0, 2] -= psi
    A[..., 1, :] = (1.0 + phi) * row
    A[..., 1, 1] += 1.0
    A[..., 1, 2] -= phi
    A[..., 2, :] = row
    return A


def spectral_radius(Omega, psi=0.5, phi=0.5, zeta=0.0, implicit_zeta=0.0):
    """Largest eigenvalue modulus of :func:`amplification_matrix` [1].

    For ``zeta = 0``, ``rho < 1`` means numerical damping of a mode with ``omega dt = Omega``
    and ``rho > 1`` growth.
    """
    A = amplification_matrix(Omega, psi, phi, zeta, implicit_zeta)
    return np.abs(np.linalg.eigvals(A)).max(axis=-1)


def _stability_conditions(psi, phi):
    """Jury conditions of the characteristic cubic as polynomials ``p_i(W) >= 0``, ``W = Omega^2``.

    For ``lambda^3 + a2 lambda^2 + a1 lambda + a0`` (see :func:`amplification_matrix`) all roots
    lie in the closed unit disk when ``P(1) >= 0``, ``-P(-1) >= 0``, ``|a0| <= 1`` and
    ``|a0 a2 - a1| <= 1 - a0^2``; each becomes a polynomial in ``W`` (ascending coefficients).
    """
    d = psi - phi
    return (
        (0.0, 1.0),  # P(1) = W
        (4.0, 2.0 * phi - 4.0 * psi),  # -P(-1)
        (1.0, -d),  # 1 - a0
        (1.0, d),  # 1 + a0
        (2.0, 0.5 - phi, -d * (0.5 + 2.0 * psi - phi)),  # 1 - a0^2 - (a0 a2 - a1)
        (0.0, phi - 0.5, d * (0.5 + phi)),  # 1 - a0^2 + (a0 a2 - a1)
    )


def _first_negative(coefficients):
    """Smallest ``W > 0`` beyond which the polynomial turns negative (0: negative at once; inf: never)."""
    c = np.trim_zeros(np.asarray(coefficients, dtype=float), "b")
    if c.size == 0:
        return np.inf  # identically zero: marginal everywhere
    lowest = c[np.flatnonzero(c)[0]]
    if lowest < 0:
        return 0.0
    roots = np.polynomial.polynomial.polyroots(c) if c.size > 1 else np.array([])
    crossings = []
    for r in roots[(np.abs(roots.imag) < 1e-12) & (roots.real > 0)].real:
        h = 1e-9 * r
        if np.polynomial.polynomial.polyval(r + h, c) < 0:  # a sign change, not a tangency
            crossings.append(r)
    return min(crossings, default=np.inf)


def stability_limit(psi=0.5, phi=0.5):
    """Stability limit ``Omega_max`` of Zhai's method: bounded for ``0 < omega dt <= Omega_max``.

    From the Jury conditions on the characteristic polynomial of the amplification matrix
    (:func:`amplification_matrix`), with ``W = Omega^2`` and ``d = psi - phi``:

        W <= 2 / (2 psi - phi)                                 (from P(-1); if 2 psi > phi)
        |d| W <= 1                                             (|a0| <= 1)
        2 - (phi - 1/2) W - d (1/2 + 2 psi - phi) W^2 >= 0
        (phi - 1/2) W + d (1/2 + phi) W^2 >= 0.

    ``Omega_max`` is the square root of the smallest ``W > 0`` at which one of them fails. The
    last condition shows that ``phi >= 1/2`` is needed at small ``Omega`` (and ``psi >= 1/2``
    when ``phi = 1/2``); otherwise the scheme amplifies slowly at every step size and the
    function returns 0. For ``psi = phi = 1/2`` the limit is 2 (the central-difference bound),
    for ``psi = phi >= 1/2`` it is ``min(sqrt(2 / psi), sqrt(2 / (psi - 1/2)))``.

    Parameters
    ----------
    psi, phi : float [1]
        Zhai's parameters.

    Returns
    -------
    float [1]
        ``Omega_max``; 0 if unstable for arbitrarily small ``Omega``; inf if never unstable.

    References
    ----------
    Zhai (1996), stability of the new explicit method (key ``zhai1996``); Jury's stability test
    for discrete-time polynomials.
    """
    W = min(_first_negative(p) for p in _stability_conditions(float(psi), float(phi)))
    return float(np.sqrt(W))


def check_time_step(dt, omega_max, psi=0.5, phi=0.5):
    """Refuse a time step above the stability limit of Zhai's method.

    Parameters
    ----------
    dt : float [s]
        Time step.
    omega_max : float [rad s-1]
        Highest natural angular frequency of the (linearised) system.
    psi, phi : float [1]
        Zhai's parameters.

    Returns
    -------
    float [1]
        ``omega_max dt / Omega_max``, the used fraction of the stability limit.

    Raises
    ------
    ValueError
        If ``omega_max dt > Omega_max``; the message gives the bound, the highest frequency and
        the largest admissible time step. The bound is that of the undamped system; viscous
        damping, handled explicitly, lowers it: for ``psi = phi = 1/2`` the limit is about 1.81
        at a damping ratio of 0.05 and 1.35 at 0.2 (``spectral_radius(..., zeta=...)``), so
        keep a margin for heavily damped modes.
    """
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"time step dt must be a positive number [s], got {dt}")
    if not (np.isfinite(omega_max) and omega_max >= 0):
        raise ValueError(f"omega_max must be a non-negative angular frequency [rad/s], got {omega_max}")
    Omega_max = stability_limit(psi, phi)
    if Omega_max == 0.0:
        raise ValueError(f"Zhai's method with psi={psi}, phi={phi} is unstable for every time step")
    Omega = omega_max * dt
    if Omega > Omega_max:
        raise ValueError(
            f"time step dt = {dt:.6g} s is above the stability limit of Zhai's method "
            f"(psi={psi}, phi={phi}): omega_max dt = {Omega:.4g} > Omega_max = {Omega_max:.4g} "
            f"for the highest frequency omega_max = {omega_max:.6g} rad/s "
            f"({omega_max / (2 * np.pi):.6g} Hz); use dt <= {Omega_max / omega_max:.6g} s"
        )
    return Omega / Omega_max


IMPLICIT_BETA = 0.3
"""Newmark ``beta`` [1] of the implicit diagonal stiffness (module docstring): above the 1/4 of
unconditional stability, so that a stiff DOF keeps ``Omega_eff < 1 / sqrt(0.3) = 1.83``."""

IMPLICIT_THRESHOLD = 1.0
"""``omega dt`` [1] above which a DOF's diagonal stiffness is taken implicitly (module docstring)."""


FILTER_DAMPING = 0.05
"""``epsilon`` [1] of the filtered DOFs' numerical damping ``c_i = epsilon dt K_ii`` (module docstring)."""


def filtered_damping_rate(stiffness_rate, dt, stiffness_filter, epsilon=FILTER_DAMPING):
    """``c_i / M_ii = epsilon dt omega_i^2`` [s-1] on the DOFs the ``stiffness_filter`` filters
    (``D_i < 1``), 0 elsewhere: the numerical damping of the module docstring."""
    rate = np.asarray(stiffness_rate, dtype=float)
    return np.where(np.asarray(stiffness_filter) < 1.0, epsilon * dt * rate, 0.0)


def implicit_stiffness_filter(stiffness_rate, dt, beta=IMPLICIT_BETA, threshold=IMPLICIT_THRESHOLD):
    """Per-DOF factor ``D = 1 / (1 + beta_i omega_i^2 dt^2)`` of the implicit diagonal stiffness.

    Parameters
    ----------
    stiffness_rate : array_like (n,) [s-2]
        ``omega_i^2 = K_ii / M_ii``, the diagonal of ``M^-1 K`` (0 for a DOF without stiffness or a
        first-order state).
    dt : float [s]
    beta : float [1]
        Newmark's ``beta`` on the DOFs above the threshold (at least 1/4).
    threshold : float [1]
        ``omega_i dt`` from which a DOF is filtered; below it ``D_i = 1`` (the plain scheme).

    Returns
    -------
    ndarray (n,) [1], in (0, 1]
    """
    rate = np.asarray(stiffness_rate, dtype=float)
    if not (np.all(np.isfinite(rate)) and np.all(rate >= 0)):
        raise ValueError("stiffness_rate must be finite and non-negative [s-2]")
    if not beta >= 0.25:
        raise ValueError(f"beta must be at least 1/4 for an unconditionally stable stiffness, got {beta}")
    Omega2 = rate * dt * dt
    return 1.0 / (1.0 + np.where(Omega2 > threshold**2, beta, 0.0) * Omega2)


# --------------------------------------------------------------------------------------------
# The integrator
# --------------------------------------------------------------------------------------------


class ZhaiIntegrator:
    """Zhai's explicit two-step method, one fixed step at a time.

    Contract
    --------
    * ``acceleration(t, u, v) -> a``: ``t`` [s] a float, ``u``, ``v`` float arrays of shape
      ``(n,)``; returns an array of shape ``(n,)`` (a fresh array or a buffer the function
      reuses: it is copied at once). ``M^-1`` is applied inside. ``u`` and ``v`` are the
      integrator's own state arrays: read them, do not modify them or keep references to them.
    * The state ``t``, ``u``, ``v``, ``a`` (and ``a_prev``) lives in attributes that
      :meth:`step` updates *in place*; copy them if you need them later. No array is allocated
      per step apart from what ``acceleration`` returns.
    * The first step uses ``psi = phi = 0`` (no ``a_{-1}``), the following ones ``psi``, ``phi``.
    * ``t_n = t0 + n dt`` is computed, not accumulated.
    * With ``implicit_damping=True``, ``acceleration`` returns a pair ``(a, solve)``: ``solve(r,
      s)`` returns ``(I + s M^-1 C)^-1 r`` (it may overwrite ``r`` and return it) for the
      damping ``C`` of that state, and the integrator steps with the filtered acceleration of
      the module docstring ("Implicit damping"); ``a`` and ``a_prev`` then hold filtered values.
    * With a ``stiffness_filter`` ``D``, the integrator steps with ``D a`` (module docstring,
      "Implicit diagonal stiffness"), and ``solve`` must return ``(I + s D M^-1 C)^-1 r``.

    Parameters
    ----------
    acceleration : callable
        ``acceleration(t, u, v) -> a``, see above.
    t0 : float [s]
        Initial time.
    u0, v0 : array_like, shape (n,)
        Initial displacement and velocity (any units; ``v0`` in units of ``u0`` per second).
    dt : float [s]
        Fixed time step.
    psi, phi : float [1]
        Zhai's parameters (default 1/2, 1/2).
    first_order : int
        Number of trailing entries that are first-order states (module docstring).
    implicit_damping : bool
        Whether ``acceleration`` also returns the solver of its damping (see above).
    stiffness_filter : array_like (n,), optional
        ``D`` of :func:`implicit_stiffness_filter` for this ``dt``; None: the plain scheme.
    filter_damping : array_like (n,), optional
        ``c_i / M_ii`` [s-1] of :func:`filtered_damping_rate`, taken with the filter: ``a~ = D (a -
        (c / M) v)``; needs ``stiffness_filter``.

    Attributes
    ----------
    t : float [s]
    n : int
        Number of steps taken.
    u, v, a, a_prev : ndarray
        Displacement, velocity, acceleration at ``t`` and acceleration one step earlier.
    """

    def __init__(
        self,
        acceleration,
        t0,
        u0,
        v0,
        dt,
        psi=0.5,
        phi=0.5,
        first_order=0,
        implicit_damping=False,
        stiffness_filter=None,
        filter_damping=None,
    ):
        if not (np.isfinite(dt) and dt > 0):
            raise ValueError(f"time step dt must be a positive number [s], got {dt}")
        for name, value in (("psi", psi), ("phi", phi)):
            if not np.isfinite(value):
                raise ValueError(f"{name} must be a finite number, got {value}")
        self.u = np.array(u0, dtype=float).ravel()
        self.v = np.array(v0, dtype=float).ravel()
        if self.u.shape != self.v.shape:
            raise ValueError(f"u0 and v0 must have the same length, got {self.u.size} and {self.v.size}")
        if int(first_order) != first_order or not 0 <= first_order <= self.u.size:
            raise ValueError(f"first_order must be an integer from 0 to {self.u.size}, got {first_order!r}")
        self.n_second = self.u.size - int(first_order)
        self.fun = acceleration
        self.t0 = float(t0)
        self.t = self.t0
        self.dt = float(dt)
        self.psi = float(psi)
        self.phi = float(phi)
        self.n = 0
        self.implicit_damping = bool(implicit_damping)
        self.stiffness_filter = None
        if stiffness_filter is not None:
            D = np.array(stiffness_filter, dtype=float).ravel()
            if D.shape != self.u.shape or not np.all((D > 0) & (D <= 1)):
                raise ValueError(f"stiffness_filter must hold {self.u.size} factors in (0, 1], got shape {D.shape}")
            self.stiffness_filter = D
        self._damping_gain = None  # D c / M of the filtered DOFs' numerical damping
        if filter_damping is not None:
            rate = np.array(filter_damping, dtype=float).ravel()
            if self.stiffness_filter is None or rate.shape != self.u.shape or not np.all(rate >= 0):
                raise ValueError(
                    f"filter_damping must hold {self.u.size} non-negative rates [s-1] and come with a stiffness_filter"
                )
            self._damping_gain = self.stiffness_filter * rate
        self.a = self._evaluate(self.t, np.empty_like(self.u), None)
        self.a_prev = self.a.copy()

    def _evaluate(self, t, out, previous):
        """The acceleration at the current state into ``out``; filtered against ``previous``
        (``a~_{n-1}``, None on the first evaluation) under ``implicit_damping``."""
        a = self.fun(t, self.u, self.v)
        if self.implicit_damping:
            a, solve = a
        if np.shape(a) != self.u.shape:
            raise ValueError(f"acceleration(t, u, v) returned shape {np.shape(a)}, expected {self.u.shape}")
        increment = self.implicit_damping and previous is not None  # the creep damping solves for a - a~_{n-1}
        if self.stiffness_filter is None:
            np.copyto(out, a)
        elif self._damping_gain is None:
            np.multiply(a, self.stiffness_filter, out=out)
        else:  # with the increment formed in the same pass
            _filtered(a, self.stiffness_filter, self._damping_gain, self.v, previous if increment else _NONE, out)
        if not increment:
            return out
        if self._damping_gain is None:
            np.subtract(out, previous, out=out)
        correction = solve(out, 0.5 * self.dt)
        np.add(previous, correction, out=out)
        return out

    def step(self):
        """Advance the state by one time step ``dt`` in place."""
        psi, phi = (0.0, 0.0) if self.n == 0 else (self.psi, self.phi)
        _zhai_update(self.u, self.v, self.a, self.a_prev, self.dt, psi, phi, self.n_second)
        a, a_prev = self.a, self.a_prev
        # a_{n+1} overwrites the buffer of a_{n-1}, which is no longer needed
        self.n += 1
        self.t = self.t0 + self.n * self.dt
        self.a, self.a_prev = self._evaluate(self.t, a_prev, a), a

    def centred_velocity(self):
        """``v_n + (dt / 2)(a_n - a_{n-1})`` of the second-order entries, the centred velocity
        ``(u_{n+1} - u_{n-1}) / (2 dt)`` of the displacement recurrence (module docstring, ``psi
        = phi = 1/2``; ``v_0`` at the start); the first-order states as they are. A new array."""
        w = np.empty_like(self.v)
        _centred(self.v, self.a, self.a_prev, 0.5 * self.dt if self.n else 0.0, self.n_second, w)
        return w

    def snapshot(self):
        """Copy of the state ``(n, u, v, a, a_prev)``, to :meth:`restore` later."""
        return self.n, self.u.copy(), self.v.copy(), self.a.copy(), self.a_prev.copy()

    def restore(self, state):
        """Return to a state saved by :meth:`snapshot`."""
        n, u, v, a, a_prev = state
        self.n, self.t = n, self.t0 + n * self.dt
        np.copyto(self.u, u)
        np.copyto(self.v, v)
        np.copyto(self.a, a)
        np.copyto(self.a_prev, a_prev)


@dataclass
class ZhaiResult:
    """Output of :func:`integrate`, one row per stored step.

    Attributes
    ----------
    t : ndarray, shape (m,) [s]
        Stored times (every ``stride``-th step, first and last included when on the stride).
    u, v, a : ndarray, shape (m, n) or None
        Stored displacement, velocity, acceleration; None when not in ``save``.
    n_steps : int
        Number of steps taken.
    dt : float [s]
        Time step.
    """

    t: np.ndarray
    u: np.ndarray | None
    v: np.ndarray | None
    a: np.ndarray | None
    n_steps: int
    dt: float


def _dof_name(dof_names, i):
    return str(dof_names[i]) if dof_names is not None else f"dof {i}"


def _find_bad_value(solver, max_displacement):
    """``(quantity, index, value)`` of the first bad state value, or None if all are fine."""
    bound = np.inf if max_displacement is None else max_displacement
    for quantity, x, limit in (
        ("displacement", solver.u, bound),
        ("velocity", solver.v, np.inf),
        ("acceleration", solver.a, np.inf),
    ):
        excess = np.abs(x) / limit
        if not np.max(excess) < 1.0:  # True for NaN, inf and a runaway
            finite = np.isfinite(x)
            i = int(np.argmin(finite)) if not finite.all() else int(np.argmax(excess))
            return quantity, i, float(x[i])
    return None


def _raise_instability(solver, bad, dof_names, max_displacement):
    quantity, i, value = bad
    name = _dof_name(dof_names, i)
    if np.isfinite(value):
        what = f"exceeds the bound {np.broadcast_to(max_displacement, solver.u.shape)[i]:g} (value {value:.6g})"
    else:
        what = f"is {value}"
    raise NumericalInstabilityError(
        f"numerical instability at t = {solver.t:.9g} s (step {solver.n}, dt = {solver.dt:g} s): "
        f"{quantity} of degree of freedom '{name}' (index {i}) {what}; check the time step "
        f"against the stability limit and the model for a missing restoring force",
        time=solver.t,
        dof=i,
        dof_name=name,
        quantity=quantity,
        value=value,
    )


def integrate(
    acceleration,
    u0,
    v0,
    t_span,
    dt,
    *,
    psi=0.5,
    phi=0.5,
    stride=1,
    save=("u", "v"),
    callback=None,
    dof_names=None,
    max_displacement=None,
    check_every=CHECK_EVERY,
    omega_max=None,
    progress=False,
    first_order=0,
    implicit_damping=False,
    remap=None,
    stiffness_filter=None,
    filter_damping=None,
    advance=None,
):
    """Integrate ``u'' = acceleration(t, u, u')`` over ``t_span`` with Zhai's method.

    Every ``check_every`` steps the state is tested (NaN/inf in ``u``, ``v``, ``a``, or
    ``|u| > max_displacement``); the state at the last good check is kept, so on failure the
    steps since then are replayed one by one to find the first bad step and degree of freedom.
    The replay assumes ``acceleration`` is a function of its arguments only (no hidden history).

    Parameters
    ----------
    acceleration : callable
        ``acceleration(t, u, v) -> a``; contract in :class:`ZhaiIntegrator`.
    u0, v0 : array_like, shape (n,)
        Initial displacement and velocity.
    t_span : (float, float) [s]
        Start and end time; their difference must be a whole number of steps ``dt``.
    dt : float [s]
        Fixed time step.
    psi, phi : float [1]
        Zhai's parameters (default 1/2, 1/2).
    stride : int
        Store (and call ``callback``) every ``stride``-th step, starting with step 0.
    save : sequence of {"u", "v", "a"}
        Quantities to store in the result (``v`` the centred velocity); ``()`` stores times only
        (use ``callback``).
    callback : callable, optional
        ``callback(t, u, v, a)`` at each stored step; ``u``, ``a`` are the live state (copy them
        to keep them), ``v`` the centred velocity (:meth:`ZhaiIntegrator.centred_velocity`).
    dof_names : sequence of str, optional
        Names of the degrees of freedom, used in error messages.
    max_displacement : float or array_like (n,), optional
        Bound on ``|u|`` (in the units of ``u``; per entry for an array, ``inf`` for none) above
        which the run counts as a runaway.
    check_every : int
        Steps between two instability checks.
    omega_max : float [rad s-1], optional
        Highest natural angular frequency; if given, the time step is checked with
        :func:`check_time_step` before the run.
    progress : bool
        Show a tqdm progress bar in simulated time (rate in simulated seconds per second).
    first_order : int
        Number of trailing entries of ``v`` that are first-order states (module docstring).
    implicit_damping : bool
        ``acceleration`` returns ``(a, solve)`` and its damping is stepped implicitly
        (:class:`ZhaiIntegrator`, module docstring "Implicit damping").
    remap : callable, optional
        ``remap(t, u, v, a, a_prev) -> bool``: a linear change of the state's coordinates (e.g. a
        track section moving with the vehicle, :class:`dynamics.track.window.TrackWindow`),
        applied in place to the displacement, the velocity and the two accelerations that the
        next step uses, True if it changed them. Called at each check once the state passed it,
        so that the replay after a failed check starts from a state in the coordinates in force.
    stiffness_filter : array_like (n,), optional
        ``D`` of :func:`implicit_stiffness_filter`: the implicit diagonal stiffness (module
        docstring); ``omega_max`` is then that of the filtered system.
    filter_damping : array_like (n,), optional
        The filtered DOFs' numerical damping rates (:func:`filtered_damping_rate`).
    advance : callable, optional
        ``advance(solver, k)``: ``k`` calls of ``solver.step()`` (:class:`ZhaiIntegrator`) with the
        same numbers in one call (a compiled loop, :class:`dynamics.stepping.CompiledStepping`),
        called for the steps up to the next check; it stores the samples of the stored steps among
        them itself, ``callback`` is called at step 0 only and ``save`` must be empty. The replay
        after a failed check steps one by one.

    Returns
    -------
    ZhaiResult

    Raises
    ------
    NumericalInstabilityError
        On NaN/inf or a runaway, naming the time and the degree of freedom.
    ValueError
        On bad arguments, or a time step above the stability limit when ``omega_max`` is given.
    """
    t0, t1 = (float(x) for x in t_span)
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"time step dt must be a positive number [s], got {dt}")
    n_float = (t1 - t0) / dt
    n_steps = int(round(n_float))
    if n_steps < 1 or abs(n_float - n_steps) > 1e-6:
        raise ValueError(
            f"t_span = ({t0}, {t1}) s must span a positive whole number of time steps dt = {dt} s "
            f"(got {n_float:.9g} steps)"
        )
    if int(stride) != stride or stride < 1:
        raise ValueError(f"stride must be a positive integer, got {stride}")
    if int(check_every) != check_every or check_every < 1:
        raise ValueError(f"check_every must be a positive integer, got {check_every}")
    unknown = set(save) - {"u", "v", "a"}
    if unknown:
        raise ValueError(f"save: unknown quantities {sorted(unknown)}; expected a subset of ('u', 'v', 'a')")
    if max_displacement is not None and not np.all(np.asarray(max_displacement) > 0):
        raise ValueError(f"max_displacement must be positive, got {max_displacement}")
    if advance is not None and save:
        raise ValueError(f"save must be empty with advance (which stores its samples itself), got {tuple(save)}")
    if omega_max is not None:
        check_time_step(dt, omega_max, psi, phi)
    solver = ZhaiIntegrator(
        acceleration, t0, u0, v0, dt, psi, phi, first_order, implicit_damping, stiffness_filter, filter_damping
    )
    if dof_names is not None and len(dof_names) != solver.u.size:
        raise ValueError(f"dof_names has {len(dof_names)} names for {solver.u.size} degrees of freedom")

    bad = _find_bad_value(solver, max_displacement)
    if bad is not None:
        _raise_instability(solver, bad, dof_names, max_displacement)

    n_out = n_steps // stride + 1
    t_out = t0 + dt * stride * np.arange(n_out)
    stores = {q: np.empty((n_out, solver.u.size)) for q in save}

    def record(k):
        v = solver.centred_velocity()
        for q, store in stores.items():
            store[k] = v if q == "v" else getattr(solver, q)
        if callback is not None:
            callback(solver.t, solver.u, v, solver.a)

    record(0)
    good = solver.snapshot()
    update_every, next_update = max(1, n_steps // 1000), 0
    n = 0
    # overflow and invalid operations are not warned about: the checks below report them
    with (
        np.errstate(over="ignore", invalid="ignore"),
        tqdm(total=t1 - t0, unit="s", desc="simulated time", disable=not progress) as bar,
    ):
        while n < n_steps:
            if advance is None:
                solver.step()
                n += 1
            else:  # up to the next check in one call, storing its samples
                target = min(n_steps, (n // check_every + 1) * check_every)
                advance(solver, target - n)
                n = target
            checked = n % check_every == 0 or n == n_steps
            if checked:
                if _find_bad_value(solver, max_displacement) is not None:
                    detected = solver.snapshot()
                    solver.restore(good)
                    while solver.n < detected[0]:
                        solver.step()
                        bad = _find_bad_value(solver, max_displacement)
                        if bad is not None:
                            _raise_instability(solver, bad, dof_names, max_displacement)
                    solver.restore(detected)  # replay did not reproduce: report the detection
                    _raise_instability(solver, _find_bad_value(solver, max_displacement), dof_names, max_displacement)
            if advance is None and n % stride == 0:
                record(n // stride)
            if checked:  # a sample at a check is of the state before the remap
                if remap is not None:
                    remap(solver.t, solver.u, solver.v, solver.a, solver.a_prev)
                good = solver.snapshot()
            if n >= next_update or n == n_steps:
                bar.update(solver.t - t0 - bar.n)
                next_update = n + update_every
    return ZhaiResult(t=t_out, u=stores.get("u"), v=stores.get("v"), a=stores.get("a"), n_steps=n_steps, dt=dt)
