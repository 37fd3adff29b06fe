"""Coupled vehicle/track system: state layout, wheel/rail coupling and the acceleration function.

State ``u = [vehicle DOFs | track DOFs | Maxwell states]`` with diagonal mass: the vehicle of
:mod:`dynamics.vehicle` (rigid or elastic wheelsets) and the track of :mod:`dynamics.track`.
The acceleration ``a = M^-1 (f_gravity + f_contact - f_maxwell - K u - (C + G) v)`` is what
:func:`dynamics.integrate.integrate` steps; ``G`` is the wheelsets' gyroscopic matrix at the
spin rate ``V / r0`` (:meth:`Vehicle.gyroscopic_matrix`). The last ``n_first_order`` entries
are first-order states, the series-spring deflections ``e`` of the yaw dampers: their value is
held in ``v`` and their rate ``e_dot`` returned in place of an acceleration (``integrate(...,
first_order=n_first_order)``); their ``u`` entries are unused.

Frames. The vehicle frame has x forward, y to the left, z up; the track model works with y to
the right and z down (Zhai's convention) and the contact library in one side frame per rail
(y outward, towards the field side; z up; roll positive raising the field side). For a wheel on
side ``s`` (+1 left, -1 right): ``y_side = s y``, ``roll_side = s roll``; and
``y_track = -y``, ``z_track = -z`` (roll is about +x in all frames).

Wheel/rail coupling, for each of the eight wheels at its own track position
``x_k(t) = x_k0 + V t``:

1. the rolling-circle centre's displacement ``d = T u_v`` and the wheel's rotation
   ``theta = R u_v`` (:mod:`dynamics.wheelset`: rigid motion plus, for an elastic wheelset, the
   deflection and slope of the axle at the wheel centre);
2. the rail head: the rail axis state at ``x_k`` (:meth:`Track.rail_state_at`), carried to the
   head, ``h_r`` above the axis, plus the irregularity at ``x_k``;
3. contact geometry, normal force (Hertz) and creep coefficients from the precomputed
   :class:`dynamics.contact.model.WheelRailContact` for the relative pose;
4. creepages from the relative velocity of the wheel and rail material points at the contact,
   in the contact-plane axes (Kalker 1990; Zhai 2009): the wheel point moves with
   ``(V, 0, 0) + d_dot + omega x arm``, ``omega = (V / r0) a_y + theta_dot`` with ``a_y`` the
   rolled and yawed axle direction; the rail point with the rail's velocity. On a vertically
   sloped rail surface the contact point leads the wheel centre by ``r0 dz/ds``, which the arm
   (no longitudinal component) leaves out: to first order that removes ``V dz_irr/ds`` from the
   vertical relative velocity. A lateral irregularity needs no such term: the wheel's yaw, in
   ``omega x arm``, already gives the slip of a wheel that follows the rail's lateral kink (zero
   when it follows it exactly, tested);
5. Shen-Hedrick-Elkins creep forces; the force on the wheel ``F = N e_n + Fx e_x + Fy e_y`` and
   the spin moment ``Mz e_n`` enter the vehicle as ``T^T F + R^T (arm x F + M)`` and the rail,
   reversed, at the contact point (lever about the rail axis included).

Wheel out-of-roundness. Wheelset ``i`` turns by ``phi_i(t) = phi_i0 + V t / r0 + beta_i(t)``,
``beta_i`` its spin perturbation (about +y, the sense of rolling forward: ``omega_y = V / r0 +
beta_dot`` in item 4), and wheel ``k`` touches the rail at the material angle ``theta = phi_i``
(convention of ``wear.roughness``). Its radius deviation there, ``Delta r = r_k(phi_i)``, enters
as a rail irregularity of ``+Delta r`` under that wheel alone: ``z_irr + Delta r`` in the rail
head's height (item 2) and the rate ``d Delta r / dt = (V / r0 + beta_dot) dr/dtheta`` where
``V dz_irr/ds`` enters (item 4); the wheel's rolling radius at the contact is ``r + Delta r``
(the whole profile of that section moves out radially), in the arm, hence in the longitudinal
creepage ``(V - omega_y (r + Delta r)) / V`` and in the creep forces' moment about the axle. First
order in ``Delta r``; neglected, as for the rail irregularity, are the shift of the contact point
along x by ``dr/dtheta`` (the moment ``N dr/dtheta`` of the normal force about the axle, ``n N /
f11`` of the creep moment at order ``n``) and the tilt of the contact normal by ``dr / (R
dtheta)``.

Traction. A driving torque ``mu_t W_i r0`` about +y on the spin of wheelset ``i`` (``W_i`` its
static load, :meth:`CoupledSystem.static_equilibrium`): the wheels turn faster than rolling
(``xi_x < 0``) and the creep force ``Fx = mu_t W_i r0 / r`` drives the wheels forward; ``mu_t < 0``
brakes them (``xi_x > 0``). The speed stays kinematic (no longitudinal DOFs).

Implicit creep damping. The lateral creep force of a patch depends on the rates through
``xi_y = g . u_dot / V + ...`` and acts through the same vector, ``f = g Fy``: with
``tau = -dFy / dxi_y`` (``f22`` unsaturated) it is a dashpot ``C = (tau / V) g g^T`` between the
wheel and the rail head. On the very light rail head (a few kg of modal mass at a point,
:meth:`Track.point_inverse_mass`) its rate ``gamma = tau / (V m)`` reaches 1e5 s-1, above the
explicit bound ``gamma dt < 1`` of the integrator at the contact and track step. In the vehicle
frame of item 4, per patch (yaw ``psi``, contact angle ``delta``, arm ``(0, a_y, a_z)``, lever
``l`` about the rail axis, head height ``h``), ``g`` has the entries

    wheel rates (d_dot; theta_dot):  (-cos delta sin psi, cos delta cos psi, s sin delta;
                                      a_y s sin delta - a_z cos delta cos psi,
                                      -a_z cos delta sin psi, a_y cos delta sin psi),
    rail axis rates (z_dot, y_dot, phi_dot) at x_k (track frame, :meth:`Track.rail_state_at`):
                                     (s sin delta, cos delta cos psi,
                                      h cos delta cos psi - l s sin delta),

mapped to the state by ``T, R`` and the rail shapes. :meth:`CoupledSystem.acceleration_and_damping`
returns the solver of ``(I + s M^-1 C)^-1`` for ``C`` summed over the patches (rank 8 P, one
small dense solve), with which :func:`dynamics.integrate.integrate` (``implicit_damping=True``)
steps the damping implicitly (central-difference damping, stable at any rate; module docstring
of :mod:`dynamics.integrate`). The rest of the creep law (longitudinal and spin creepages, the
coupling through the saturation) stays explicit.

Implicit diagonal stiffness. The integrator may step the stiff DOFs' own stiffness implicitly
(:func:`dynamics.integrate.implicit_stiffness_filter` of :meth:`CoupledSystem.stiffness_rate`, the
high rail modes and a very stiff elastic mode): it scales the acceleration by ``D``, and the
creep damping's solver then applies ``D M^-1`` (:meth:`CoupledSystem.set_stiffness_filter`).
"""

import operator
from collections import namedtuple
from dataclasses import dataclass

import numba
import numpy as np

from dynamics.contact.model import _FIELDS, she_creep_force
from dynamics.track.kernels import load_rails, sample_gram, sample_rail, sample_rails, track_forces
from dynamics.vehicle import N_WHEELSETS, _maxwell_terms

SIDE_SIGN = np.tile([1.0, -1.0], N_WHEELSETS)  # wheels: ws1 L, ws1 R, ...
# read-only, as numba types a global array inside a kernel: a kernel called from Python with it and
# from a kernel that reads it as a global then compiles once, not once per flag
SIDE_SIGN.setflags(write=False)
N_WHEELS = 2 * N_WHEELSETS


_FIELD = {name: i for i, name in enumerate(_FIELDS)}  # rows of the contact models' evaluate_poses
_WHEEL_Y, _RAIL_Y, _RADIUS, _ANGLE = (
    _FIELD[k] for k in ("wheel_contact_y", "rail_contact_y", "rolling_radius", "contact_angle")
)
_F11, _F22, _F23, _F33, _LIMIT = (_FIELD[k] for k in ("f11", "f22", "f23", "f33", "friction_limit"))
_NORMAL = _FIELD["normal_force"]


@numba.njit(cache=True)
def _contact_poses(side, disp, rail_vertical, rail_lateral, rail_roll, z_irr, y_irr, geometry, pose):
    """Side-frame poses (6, wheels) of the wheels and rail heads for the contact models (module
    docstring, "Frames"): wheel ``(b0 + s d_y, r0 + d_z, s theta_x)``; rail head, ``h`` above the
    rail axis and raised by the irregularity, ``(y_r + s head_y, z_r + head_z, s phi)`` with
    ``head_y = -y - h phi + y_irr``, ``head_z = -z + z_irr`` (track-frame rail state). ``geometry``:
    ``(b0, r0, y_r, z_r, h)`` of :class:`RailGeometry`."""
    wheel_lateral, nominal_radius, rail_y, rail_z, h = geometry[0], geometry[1], geometry[2], geometry[3], geometry[4]
    for k in range(side.size):
        s = side[k]
        pose[0, k] = wheel_lateral + s * disp[k, 1]
        pose[1, k] = nominal_radius + disp[k, 2]
        pose[2, k] = s * disp[k, 3]
        pose[3, k] = rail_y + s * (-rail_lateral[k] - rail_roll[k] * h + y_irr[k])
        pose[4, k] = rail_z + (-rail_vertical[k] + z_irr[k])
        pose[5, k] = s * rail_roll[k]


@numba.njit(cache=True)
def _radius_deviation(angle, coefficient, deviation, slope):
    """Radius deviation ``r_k = Re sum_n c_kn z^n`` and its slope ``dr_k/dtheta = -Im sum_n n c_kn z^n``,
    ``z = exp(i phi_k)``, of every wheel at its angle ``phi_k`` (wheels,), into ``deviation`` and
    ``slope``: orders n = 1..N of the complex coefficients ``c = A exp(i p)`` (wheels, N), ``A cos(n
    phi + p)`` of ``wear.roughness``, the powers ``z^n`` by recurrence (one complex product an order)."""
    for k in range(angle.size):
        c, s = np.cos(angle[k]), np.sin(angle[k])
        zr, zi, r, dr = 1.0, 0.0, 0.0, 0.0
        for j in range(coefficient.shape[1]):
            zr, zi = zr * c - zi * s, zr * s + zi * c
            a = coefficient[k, j]
            r += a.real * zr - a.imag * zi
            dr -= (j + 1.0) * (a.real * zi + a.imag * zr)
        deviation[k], slope[k] = r, dr


@numba.njit(cache=True)
def _patch_loads(
    side,
    disp,
    rate,
    contact,
    rail_velocity,
    vertical_slope,
    speed,
    nominal_radius,
    head_height,
    spin_moment,
    creepage,
    creep,
    arm,
    lever_y,
    force,
    moment,
):
    """Creepages, creep forces and loads of every contact patch (wheels, patches), in place.

    ``contact`` (fields, wheels, patches) from the contact model's ``evaluate_poses``;
    ``rail_velocity`` (3, wheels): the rail axis' ``z_dot, y_dot, phi_dot`` (track frame).

    Creepages into ``creepage`` (3, ...), per patch (side sign ``s``, rotations ``theta =
    disp[3:]``, yaw ``psi``, roll ``phi``, contact angle ``delta``): contact-plane axes in the
    vehicle frame ``e_x = (cos psi, sin psi, 0)``, ``e_n = (s sin delta sin psi, -s sin delta cos
    psi, cos delta)``, ``e_y = e_n x e_x``; arm from the rolling-circle centre to the contact
    point, the wheel rolled by ``s phi``; wheel angular velocity ``omega = (V / r0) (-psi, 1, phi)
    + theta_dot`` (spin about the rolled, yawed axle); slip = wheel material point velocity
    ``(V, 0, 0) + d_dot + omega x arm`` minus the rail's (axis velocity, roll rate times the lever,
    and, vertically, ``V`` times the irregularity slope: module docstring, item 4); ``xi = slip .
    (e_x, e_y) / V``, ``xi_spin = omega . e_n / V`` (Kalker 1990; Zhai 2009). Shen-Hedrick-Elkins
    forces ``Fx, Fy`` and spin moment ``Mz`` into ``creep`` (3, ...)
    (:func:`~dynamics.contact.model.she_creep_force`); the force ``N e_n + Fx e_x + Fy e_y`` and
    moment ``Mz e_n`` on the wheel, vehicle frame, into ``force`` and ``moment`` (..., 3), the arm
    into ``arm`` and the lever of the contact point about the rail axis into ``lever_y``.
    """
    V, h = speed, head_height
    spin = V / nominal_radius
    for k in range(side.size):
        s, psi, roll = side[k], disp[k, 5], disp[k, 3]
        cp, sp = np.cos(psi), np.sin(psi)
        cr, sr = np.cos(s * roll), np.sin(s * roll)
        wx = rate[k, 3] - spin * psi
        wy_ = rate[k, 4] + spin
        wz = rate[k, 5] + spin * roll
        zd, yd, phid = rail_velocity[0, k], rail_velocity[1, k], rail_velocity[2, k]
        for j in range(contact.shape[2]):
            delta = contact[_ANGLE, k, j]
            cd, sd = np.cos(delta), np.sin(delta)
            ssd = s * sd
            wy, r = contact[_WHEEL_Y, k, j], contact[_RADIUS, k, j]
            arm_y = s * (wy * cr + r * sr)
            arm_z = wy * sr - r * cr
            lever = s * contact[_RAIL_Y, k, j]
            slip_x = V + rate[k, 0] + wy_ * arm_z - wz * arm_y
            slip_y = rate[k, 1] - wx * arm_z - (-yd - phid * h)
            slip_z = rate[k, 2] + wx * arm_y - (-zd + phid * lever + V * vertical_slope[k])
            xi_x = (slip_x * cp + slip_y * sp) / V
            xi_y = (cd * (slip_y * cp - slip_x * sp) + slip_z * ssd) / V
            xi_spin = (ssd * (wx * sp - wy_ * cp) + wz * cd) / V
            creepage[0, k, j], creepage[1, k, j], creepage[2, k, j] = xi_x, xi_y, xi_spin
            arm[k, j, 0], arm[k, j, 1], arm[k, j, 2] = 0.0, arm_y, arm_z
            lever_y[k, j] = lever
            Fx, Fy, Mz = she_creep_force(
                contact[_F11, k, j],
                contact[_F22, k, j],
                contact[_F23, k, j],
                contact[_F33, k, j],
                contact[_LIMIT, k, j],
                xi_x,
                xi_y,
                xi_spin,
                spin_moment,
            )
            creep[0, k, j], creep[1, k, j], creep[2, k, j] = Fx, Fy, Mz
            N = contact[_NORMAL, k, j]
            force[k, j, 0] = N * ssd * sp + Fx * cp - Fy * cd * sp
            force[k, j, 1] = Fx * sp + Fy * cd * cp - N * ssd * cp
            force[k, j, 2] = N * cd + Fy * ssd
            moment[k, j, 0], moment[k, j, 1], moment[k, j, 2] = Mz * ssd * sp, -Mz * ssd * cp, Mz * cd


@numba.njit(cache=True)
def _wheel_loads(force, moment, arm, lever_y, head_height, wheel_load, rail_load):
    """Loads of each wheel's patches summed: on the wheel ``(F, M + arm x F)`` into ``wheel_load``
    (wheels, 6), ``arm = (0, arm_y, arm_z)``; on the rail axis, reversed, ``(F_z, F_y, Mx)`` into
    ``rail_load`` (3, wheels) with ``Mx = -(lever_y F_z - h F_y) - M_x`` (lever about the axis)."""
    h = head_height
    for k in range(force.shape[0]):
        for i in range(6):
            wheel_load[k, i] = 0.0
        rail_load[0, k], rail_load[1, k], rail_load[2, k] = 0.0, 0.0, 0.0
        for j in range(force.shape[1]):
            F, M, a = force[k, j], moment[k, j], arm[k, j]
            wheel_load[k, 0] += F[0]
            wheel_load[k, 1] += F[1]
            wheel_load[k, 2] += F[2]
            wheel_load[k, 3] += M[0] + a[1] * F[2] - a[2] * F[1]
            wheel_load[k, 4] += M[1] + a[2] * F[0]
            wheel_load[k, 5] += M[2] - a[1] * F[0]
            rail_load[0, k] += F[2]
            rail_load[1, k] += F[1]
            rail_load[2, k] += -(lever_y[k, j] * F[2] - h * F[1]) - M[0]


@numba.njit(cache=True)
def _creep_damping(side, yaw, contact, lever_y, arm, creepage, speed, head_height, wheel, rail):
    """Square-root factors of the lateral creep damping of every patch, in place.

    ``C = sum_patches e e^T``, ``e = sqrt(tau / V) g`` (module docstring, "Implicit creep damping"),
    with ``tau = -dFy / dxi_y`` the tangent of the creep law (one-sided difference, step 1e-8)
    and ``g = V d xi_y / d(rates)``, which is also ``d(load) / dFy``: into ``wheel`` (6, wheels,
    patches) the coefficients of the wheel rates ``(d_dot, theta_dot)`` (vehicle frame), into
    ``rail`` (3, ...) those of the rail axis rates ``(z_dot, y_dot, phi_dot)`` (track frame) at
    the wheel's position. ``contact`` as in :func:`_patch_loads`, ``creepage`` (3, wheels,
    patches) the creepages it returned.
    """
    step = 1.0e-8
    for k in range(side.size):
        s, cp, sp = side[k], np.cos(yaw[k]), np.sin(yaw[k])
        for j in range(contact.shape[2]):
            xi_x, xi_y, xi_spin = creepage[0, k, j], creepage[1, k, j], creepage[2, k, j]
            f11, f22, f23, f33 = contact[_F11, k, j], contact[_F22, k, j], contact[_F23, k, j], contact[_F33, k, j]
            limit = contact[_LIMIT, k, j]
            Fy = she_creep_force(f11, f22, f23, f33, limit, xi_x, xi_y, xi_spin, False)[1]
            Fy_step = she_creep_force(f11, f22, f23, f33, limit, xi_x, xi_y + step, xi_spin, False)[1]
            scale = np.sqrt(max(Fy - Fy_step, 0.0) / (step * speed))
            delta = contact[_ANGLE, k, j]
            ccp, ssd, csp = np.cos(delta) * cp, s * np.sin(delta), np.cos(delta) * sp
            a_y, a_z = arm[k, j, 1], arm[k, j, 2]
            wheel[0, k, j] = -scale * csp
            wheel[1, k, j] = scale * ccp
            wheel[2, k, j] = scale * ssd
            wheel[3, k, j] = scale * (a_y * ssd - a_z * ccp)
            wheel[4, k, j] = -scale * a_z * csp
            wheel[5, k, j] = scale * a_y * csp
            rail[0, k, j] = scale * ssd
            rail[1, k, j] = scale * ccp
            rail[2, k, j] = scale * (head_height * ccp - lever_y[k, j] * ssd)


@numba.njit(cache=True)
def _damped_patches(wheel, rail, out):
    """Flat indices ``k P + j`` of the patches with a non-zero factor of :func:`_creep_damping`
    into ``out``, in order; returns their number. The others (no load, or the creep force
    saturated) have zero columns in ``Q`` and add nothing to the Woodbury solve."""
    n_wheels, n_patches = wheel.shape[1], wheel.shape[2]
    count = 0
    for k in range(n_wheels):
        for j in range(n_patches):
            damped = False
            for a in range(wheel.shape[0]):
                damped = damped or wheel[a, k, j] != 0.0
            for q in range(rail.shape[0]):
                damped = damped or rail[q, k, j] != 0.0
            if damped:
                out[count] = k * n_patches + j
                count += 1
    return count


@numba.njit(cache=True)
def _damping_gram(wheel, inverse_mass, rail, rail_inverse_mass, damped, out):
    """``out = Q^T M^-1 Q`` over the ``damped`` patches (flat indices ``k P + j``) for the factors
    of :func:`_creep_damping`: ``wheel^T (W wheel)`` with the wheels' inverse mass ``W`` (8, 6, 8,
    6), the product ``W wheel`` formed once per patch, plus ``rail^T G rail`` with the rail's,
    ``G`` (3, 8, 8) (:meth:`Track.point_inverse_mass`; none if empty). Symmetric: the upper
    triangle mirrored."""
    n_wheels, n_patches = wheel.shape[1], wheel.shape[2]
    n = damped.size
    rates = np.empty((n, n_wheels, 6))  # W wheel: the wheels' rates under a unit load of patch c
    for c in range(n):
        m, i = damped[c] // n_patches, damped[c] % n_patches
        for k in range(n_wheels):
            for a in range(6):
                value = 0.0
                for b in range(6):
                    value += inverse_mass[k, a, m, b] * wheel[b, m, i]
                rates[c, k, a] = value
    for r in range(n):
        k, j = damped[r] // n_patches, damped[r] % n_patches
        for c in range(r, n):
            m, i = damped[c] // n_patches, damped[c] % n_patches
            value = 0.0
            for a in range(6):
                value += wheel[a, k, j] * rates[c, k, a]
            if rail_inverse_mass.shape[0]:
                for q in range(3):
                    value += rail[q, k, j] * rail_inverse_mass[q, k, m] * rail[q, m, i]
            out[r, c] = value
            out[c, r] = value


@numba.njit(cache=True)
def _damping_solve(wheel, rail, gram, damped, s, wheel_rates, rail_rates, wheel_load, rail_load):
    """The small solve of Woodbury's identity over the ``damped`` patches (flat indices ``k P +
    j``): ``y = (I / s + Q^T M^-1 Q)^-1 Q^T r`` from the wheel and rail rates of ``r`` (6 wheels
    x 6 ``wheel_rates``, (3, wheels) ``rail_rates``; ``gram`` = ``Q^T M^-1 Q`` of
    :func:`_damping_gram`), and the loads ``Q y`` on the wheels (wheels, 6) and on the rails (3,
    wheels). The matrix is symmetric positive definite (a Gram matrix plus ``I / s``): Cholesky's
    factorisation of its lower triangle, then the two triangular solves."""
    n_patches = wheel.shape[2]
    n = damped.size
    L = np.zeros((n, n))
    for j in range(n):
        d = gram[j, j] + 1.0 / s
        for q in range(j):
            d -= L[j, q] * L[j, q]
        L[j, j] = np.sqrt(d)
        for i in range(j + 1, n):
            value = gram[i, j]
            for q in range(j):
                value -= L[i, q] * L[j, q]
            L[i, j] = value / L[j, j]
    b = np.zeros(n)
    for r in range(n):
        k, j = damped[r] // n_patches, damped[r] % n_patches
        value = 0.0
        for a in range(6):
            value += wheel[a, k, j] * wheel_rates[k, a]
        for q in range(rail_rates.shape[0]):
            value += rail[q, k, j] * rail_rates[q, k]
        b[r] = value
    y = np.empty(n)
    for i in range(n):  # L z = b
        value = b[i]
        for q in range(i):
            value -= L[i, q] * y[q]
        y[i] = value / L[i, i]
    for i in range(n - 1, -1, -1):  # L^T y = z
        value = y[i]
        for q in range(i + 1, n):
            value -= L[q, i] * y[q]
        y[i] = value / L[i, i]
    wheel_load[:] = 0.0
    rail_load[:] = 0.0
    for r in range(n):
        k, j = damped[r] // n_patches, damped[r] % n_patches
        for a in range(6):
            wheel_load[k, a] += wheel[a, k, j] * y[r]
        for q in range(rail_load.shape[0]):
            rail_load[q, k] += rail[q, k, j] * y[r]


@numba.njit(cache=True)
def _resultants(values, weight, separation, out):
    """``out[f, k]``: the patch values ``values[f][k, :]`` of wheel ``k`` averaged with the weights
    ``weight[k, :]`` (normal forces), or, where they sum to zero, the value of the deepest patch
    (smallest ``separation``, the first of equals); with one patch, its value: :meth:`ContactState.resultant`
    of many fields at once (``values`` one array per field, stacked or a tuple)."""
    n_patches = weight.shape[1]
    for k in range(weight.shape[0]):
        total, deepest = 0.0, 0
        for j in range(n_patches):
            total += weight[k, j]
            if separation[k, j] < separation[k, deepest]:
                deepest = j
        for f in range(len(values)):
            if n_patches == 1:
                out[f, k] = values[f][k, 0]
            elif total > 0.0:
                value = 0.0
                for j in range(n_patches):
                    value += weight[k, j] * values[f][k, j]
                out[f, k] = value / total
            else:
                out[f, k] = values[f][k, deepest]


@numba.njit(cache=True)
def _creep_damping_correction(
    side,
    yaw,
    contact,
    lever_y,
    arm,
    creepage,
    speed,
    head_height,
    inverse_mass,
    TR,
    stepped_mass,
    sampling,
    s,
    rv,
    rail_block,
):
    """``r <- (I + s M^-1 C)^-1 r`` in place for the lateral creep damping ``C = Q Q^T`` of the
    patches (Woodbury; :meth:`CoupledSystem.acceleration_and_damping`): the factors of
    :func:`_creep_damping`, the Gram matrix of :func:`_damping_gram` (the rail's part from the
    ``sampling`` of :meth:`Track.point_sampling`, none when it is empty: a rigid track) over the
    damped patches (:func:`_damped_patches`), the rates
    ``Q^T r`` of the vehicle part ``rv`` (``TR rv``) and of the rail block ``rail_block`` (rows,
    n_modes) of the track part, :func:`_damping_solve`, and the loads back: ``rv -= TR^T y_w /
    m`` with the masses the integrator steps (``stepped_mass``), ``rail_block -= `` the loads on
    the rails. One compiled pass."""
    n_wheels, n_patches = side.size, contact.shape[2]
    wheel, rail = np.empty((6, n_wheels, n_patches)), np.empty((3, n_wheels, n_patches))
    _creep_damping(side, yaw, contact, lever_y, arm, creepage, speed, head_height, wheel, rail)
    S, six_rows, rail_rows, amp, amp_gram, amp_load = sampling
    n_rail = 3 if S.shape[0] else 0
    G = np.empty((n_rail, n_wheels, n_wheels))
    if n_rail:
        sample_gram(six_rows, rail_rows, amp_gram, S, G)
    damped = np.empty(n_wheels * n_patches, np.int64)
    damped = damped[: _damped_patches(wheel, rail, damped)]
    H = np.empty((damped.size, damped.size))
    _damping_gram(wheel, inverse_mass, rail, G, damped, H)
    wheel_rates = np.dot(TR, rv).reshape(n_wheels, 6)
    rail_rates = np.zeros((n_rail, n_wheels))
    if n_rail:
        sample_rail(rail_block, six_rows, rail_rows, amp, S, rail_rates)
    wheel_load, rail_load = np.empty((n_wheels, 6)), np.empty((n_rail, n_wheels))
    _damping_solve(wheel, rail, H, damped, s, wheel_rates, rail_rates, wheel_load, rail_load)
    back = np.dot(wheel_load.reshape(-1), TR)
    for i in range(rv.size):
        rv[i] -= back[i] / stepped_mass[i]
    if n_rail:
        load_rails(-rail_load, six_rows, rail_rows, amp_load, S, rail_block)


@numba.njit(cache=True)
def _track_acceleration(f_contact, f_internal, mass, out):
    """``out = (f_contact - f_internal) / mass``: the track's accelerations, in one pass."""
    for i in range(out.size):
        out[i] = (f_contact[i] - f_internal[i]) / mass[i]


@numba.njit(cache=True)
def _wheel_poses(
    TR, uv, vv, ru, rv, six_rows, rail_rows, amp, S, side, z_seen, y_irr, geometry, disp, rate, rail, pose
):
    """The first half of an acceleration, one compiled pass: the wheels' displacements and rates
    ``TR u_v``, ``TR v_v`` into ``disp``, ``rate`` (wheels, 6); the rail axis state at the wheels
    (:func:`~dynamics.track.kernels.sample_rails` of the rail blocks ``ru``, ``rv`` with the
    sampling ``six_rows, rail_rows, amp, S``) into ``rail`` (6, wheels); the poses of
    :func:`_contact_poses` into ``pose``."""
    disp[:] = np.dot(TR, uv).reshape(disp.shape)
    rate[:] = np.dot(TR, vv).reshape(rate.shape)
    sample_rails(ru, rv, six_rows, rail_rows, amp, S, rail)
    _contact_poses(side, disp, rail[0], rail[1], rail[2], z_seen, y_irr, geometry, pose)


@numba.njit(cache=True)
def _posed_rates(TR, vv, rv, six_rows, rail_rows, amp, S, rate, rail):
    """The rates of :func:`_wheel_poses` alone: ``TR v_v`` into ``rate`` (wheels, 6) and the rail
    axis rates at the wheels into ``rail[3:]``."""
    rate[:] = np.dot(TR, vv).reshape(rate.shape)
    sample_rail(rv, six_rows, rail_rows, amp, S, rail[3:])


@numba.njit(cache=True)
def _contact_loads(
    side,
    disp,
    rate,
    contact,
    rail,
    vertical_slope,
    speed,
    nominal_radius,
    head_height,
    spin_moment,
    TR,
    six_rows,
    rail_rows,
    amp,
    S,
    f_internal,
    track_mass,
    creepage,
    creep,
    arm,
    lever_y,
    force,
    moment,
    f_vehicle,
    a_track,
):
    """The contact's part of the second half (:func:`_coupled_accelerations`): creepages, creep
    forces and patch loads (:func:`_patch_loads`, the rail velocities ``rail[3:]``), the wheels' loads summed
    (:func:`_wheel_loads`), their generalised force on the vehicle ``TR^T`` into ``f_vehicle``,
    on the rail modes (:func:`~dynamics.track.kernels.load_rails`, the rows of ``rail_rows``) and
    the track's accelerations ``(f_rail - f_internal) / m`` into ``a_track``."""
    _patch_loads(
        side, disp, rate, contact, rail[3:], vertical_slope, speed, nominal_radius, head_height, spin_moment,
        creepage, creep, arm, lever_y, force, moment,
    )  # fmt: skip
    n_wheels = side.size
    wheel_load, rail_load = np.empty((n_wheels, 6)), np.empty((3, n_wheels))
    _wheel_loads(force, moment, arm, lever_y, head_height, wheel_load, rail_load)
    f_vehicle[:] = np.dot(wheel_load.reshape(-1), TR)
    f_rail = np.zeros((rail_rows.max() + 1, S.shape[1]))
    load_rails(rail_load, six_rows, rail_rows, amp, S, f_rail)
    n_rail = f_rail.size
    flat = f_rail.reshape(-1)
    for i in range(a_track.size):
        f = flat[i] if i < n_rail else 0.0
        a_track[i] = (f - f_internal[i]) / track_mass[i]


@numba.njit(cache=True)
def _coupled_accelerations(
    side, disp, rate, contact, rail, vertical_slope, speed, nominal_radius, head_height, spin_moment, TR, six_rows,
    rail_rows, amp, S, u, v, layout, track_operands, track_mass, vehicle_operands, maxwell_operands, creepage, creep,
    arm, lever_y, force, moment, a,
):  # fmt: skip
    """The second half of an acceleration on the modal track in one compiled pass: the track's
    linear forces (:func:`~dynamics.track.kernels.track_forces` with ``track_operands``), the
    contact loads and the track's accelerations (:func:`_contact_loads`), the Maxwell elements'
    terms (:func:`~dynamics.vehicle._maxwell_terms` with ``maxwell_operands``, none if empty)
    and the vehicle's accelerations (:func:`_vehicle_accelerations` with ``vehicle_operands`` =
    gravity, K, C, masses, drive), into ``a``. ``layout`` = (vehicle DOFs, rail rows, modes per
    row, first sleeper-block entry of the track, sleepers)."""
    n_vehicle, n_rows, n_modes, block, n_sleepers = layout
    n_track = track_mass.size
    ut, vt = u[n_vehicle : n_vehicle + n_track], v[n_vehicle : n_vehicle + n_track]
    f_internal = np.empty(n_track)
    n_rail = n_rows * n_modes
    if n_track:  # (rigid rails: none)
        track_forces(
            ut[:n_rail].reshape(n_rows, n_modes), vt[:n_rail].reshape(n_rows, n_modes),
            ut[block:].reshape(-1, n_sleepers), vt[block:].reshape(-1, n_sleepers), *track_operands,
            f_internal[:n_rail].reshape(n_rows, n_modes), f_internal[block:].reshape(-1, n_sleepers),
        )  # fmt: skip
    f_vehicle = np.empty(n_vehicle)
    _contact_loads(
        side, disp, rate, contact, rail, vertical_slope, speed, nominal_radius, head_height, spin_moment, TR,
        six_rows, rail_rows, amp, S, f_internal, track_mass, creepage, creep, arm, lever_y, force, moment, f_vehicle,
        a[n_vehicle : n_vehicle + n_track],
    )  # fmt: skip
    if len(maxwell_operands[0]):
        _maxwell_terms(*maxwell_operands, v[:n_vehicle], v[n_vehicle + n_track :], f_vehicle, a[n_vehicle + n_track :])
    gravity, K, C, mass, drive = vehicle_operands
    _vehicle_accelerations(gravity, f_vehicle, drive, K, u[:n_vehicle], C, v[:n_vehicle], mass, a[:n_vehicle])


@numba.njit(cache=True)
def _vehicle_accelerations(gravity, load, drive, K, uv, C, vv, mass, out):
    """``out = (f_gravity + (f + f_drive) - K u - C v) / m`` (``drive`` empty: none), one pass."""
    stiffness, damping = np.dot(K, uv), np.dot(C, vv)
    for i in range(out.size):
        f = load[i] + drive[i] if drive.size else load[i]
        out[i] = (gravity[i] + f - stiffness[i] - damping[i]) / mass[i]


@dataclass(frozen=True)
class RailGeometry:
    """Placement of the rail profiles and of the wheels in the contact library's side frame.

    Attributes
    ----------
    rail_lateral, rail_vertical : float [m]
        Side-frame position of the undisplaced rail profile origin (``rail_placement``).
    wheel_lateral : float [m]
        Side-frame lateral position of the nominal rolling circle of a centred wheelset
        (half the rolling-circle spacing).
    nominal_radius : float [m]
    head_height : float [m]
        Height of the rail head (profile origin) above the rail axis of the track model.
    """

    rail_lateral: float
    rail_vertical: float
    wheel_lateral: float
    nominal_radius: float
    head_height: float


_Patches = namedtuple("_Patches", "contact creepage lever_y arm yaw position sampling")
Posed = namedtuple("Posed", "time x sampling disp rate rail z_irr dz_irr dz_seen deviation contact")
"""The wheels' poses and contact patches at one state (:meth:`CoupledSystem.posed_at`): time, track
positions, rail sampling (None on a track stand-in), wheel displacements and rates (8, 6), rail axis
states and rates (6, 8), vertical irregularity and its slope, the slope seen by the wheel, the
radius deviation, the contact model's patches (fields, 8, P)."""
"""The patch arrays of an acceleration that the creep damping's solver needs: the contact fields
(fields, wheels, patches), the creepages (3, wheels, patches), levers, arms, the wheels' yaw (8,)
and track positions (8,), and the rail sampling there with the stiffness filter
(:meth:`Track.point_sampling`), None where the solver is to ask for it."""


@dataclass(slots=True)
class ContactState:
    """Contact quantities of the eight wheels at one state (:meth:`CoupledSystem.contact_state`).

    Wheels in the order ws1 left, ws1 right, ws2 left, ...; the contact quantities have one
    column per contact patch, shape ``(8, P)`` (``(8, P, 3)`` where noted) with ``P`` the contact
    model's ``max_patches`` (1 for the single-point table, up to 3 for the multi-point search; an
    unused patch carries no load), the rail and wheel states shape ``(8,)`` (``(8, 3)``). Side
    frame: y towards the field side, z up; vehicle frame: x forward, y left, z up; track frame: y
    right, z down (module docstring, "Frames").
    """

    wheel_contact_y: np.ndarray
    """Contact point on the wheel from the nominal rolling circle, side frame [m]."""
    rail_contact_y: np.ndarray
    """Contact point on the rail from the rail profile origin, side frame [m]."""
    rolling_radius: np.ndarray
    """Wheel rolling radius at the contact point, the radius deviation included [m]."""
    contact_angle: np.ndarray
    """Contact angle, side frame (positive with the contact plane falling towards the track centre) [rad]."""
    separation: np.ndarray
    """Separation along the rail's vertical, negative for interpenetration [m]."""
    A: np.ndarray
    """Hertz curvature sum in the rolling direction [m-1]."""
    B: np.ndarray
    """Hertz curvature sum in the lateral direction [m-1]."""
    a: np.ndarray
    """Hertz semi-axis in the rolling direction [m]."""
    b: np.ndarray
    """Hertz semi-axis in the lateral direction [m]."""
    f11: np.ndarray
    """Kalker's longitudinal creep coefficient [N]."""
    f22: np.ndarray
    """Kalker's lateral creep coefficient [N]."""
    f23: np.ndarray
    """Kalker's lateral/spin creep coefficient [N m]."""
    f33: np.ndarray
    """Kalker's spin creep coefficient [N m2]."""
    normal_force: np.ndarray
    """Hertz normal force [N] (zero without contact)."""
    friction_limit: np.ndarray
    """Traction bound mu N [N]."""
    position: np.ndarray
    """Track position of the wheel along the section [m]."""
    arm: np.ndarray
    """(8, P, 3): contact point from the rolling-circle centre, vehicle frame [m]."""
    force: np.ndarray
    """(8, P, 3): contact force ``N e_n + Fx e_x + Fy e_y`` on the wheel, vehicle frame [N]."""
    moment: np.ndarray
    """(8, P, 3): spin moment ``Mz e_n`` on the wheel, vehicle frame [N m]."""
    creepage_longitudinal: np.ndarray
    """Longitudinal creepage [1]."""
    creepage_lateral: np.ndarray
    """Lateral creepage [1]."""
    creepage_spin: np.ndarray
    """Spin creepage [m-1]."""
    creep_force_longitudinal: np.ndarray
    """Creep force on the wheel along the contact plane's rolling axis [N]."""
    creep_force_lateral: np.ndarray
    """Creep force on the wheel along the contact plane's lateral axis [N]."""
    spin_moment: np.ndarray
    """Spin moment on the wheel about the contact normal [N m]."""
    rail_vertical: np.ndarray
    """Vertical displacement of the rail axis under the wheel, track frame (down) [m]."""
    rail_lateral: np.ndarray
    """Lateral displacement of the rail axis under the wheel, track frame (right) [m]."""
    rail_roll: np.ndarray
    """Roll of the rail under the wheel, about +x [rad]."""
    lever_y: np.ndarray
    """(8, P): lateral lever of the contact point about the rail axis (``s`` times ``rail_contact_y``) [m]."""
    wheel_displacement: np.ndarray
    """(8, 3): displacement of the rolling-circle centre, vehicle frame [m]."""
    wheel_rotation: np.ndarray
    """(8, 3): rotation of the wheel (roll, spin, yaw; rigid motion plus deformation), vehicle frame [rad]."""
    irregularity_vertical: np.ndarray
    """Vertical irregularity under the wheel, positive raising the rail head [m]."""
    radius_deviation: np.ndarray
    """Radius deviation of the wheel at the contact, ``Delta r`` (module docstring), zero for round wheels [m]."""

    def wheel_force(self):
        """(8, 3): resultant contact force on each wheel, the sum over its patches [N]."""
        return self.force.sum(axis=1)

    def total(self, name):
        """(8,): the sum over each wheel's patches of the patch quantity ``name`` (a force)."""
        return getattr(self, name).sum(axis=1)

    def resultant(self, name):
        """(8,): the patch quantity ``name`` averaged over each wheel's patches, weighted by their
        normal forces; a wheel without load takes the value of its deepest patch (smallest
        separation). With one patch, that patch's value (:func:`_resultants`)."""
        return self.resultants((name,))[0]

    def resultants(self, names):
        """(len(names), 8): :meth:`resultant` of each patch quantity in ``names``, in one pass."""
        out = np.empty((len(names), self.normal_force.shape[0]))
        _resultants(tuple(getattr(self, name) for name in names), self.normal_force, self.separation, out)
        return out


class CoupledSystem:
    """Vehicle on track, coupled through eight wheel/rail contacts.

    Parameters
    ----------
    vehicle : dynamics.vehicle.Vehicle
    track : dynamics.track.Track
    contact : dynamics.contact.model.WheelRailContact
    excitation : object with ``at_rails(s, right)`` (dynamics.excitation)
    geometry : RailGeometry
    speed : float [m s-1]
    start : float [m]
        Position of the carbody centre along the track section at t = 0.
    compliance : float [m N-1], optional
        Vertical compliance in series with each Hertz contact: the static compliance of the rail
        modes the track model leaves out (:meth:`Track.residual_vertical_compliance`).
    gyroscopic : {"rigid", "none", "rigid_and_elastic"}
        Gyroscopic terms of the spinning wheelsets (:meth:`Vehicle.gyroscopic_matrix`,
        :data:`dynamics.vehicle.GYROSCOPIC_OPTIONS`): the rigid-body roll/yaw coupling, none, or
        that plus the elastic wheelsets' modal coupling (their ``gyroscopic_coefficients``).
    out_of_roundness : sequence of 8 objects with ``deviation(angle)`` and ``derivative(angle)``, optional
        Radius deviation [m] and ``dr/dtheta`` [m rad-1] of each wheel (ws1 left, ws1 right, ...)
        at material angles [rad] (``wear.roughness.WheelOutOfRoundness``; objects with
        ``amplitudes`` and ``phases`` of orders 1..N are evaluated from those); ``None``: round.
    initial_wheel_angle : array (4,) [rad], optional
        Rotation angle ``phi_i0`` of each wheelset at t = 0 (module docstring), default 0.
    traction_coefficient : float [1]
        ``mu_t`` of the driving torque ``mu_t W_i r0`` on each wheelset (module docstring, "Traction");
        the torque is set by :meth:`static_equilibrium` from its loads (``driving_torque``).
    """

    def __init__(
        self,
        vehicle,
        track,
        contact,
        excitation,
        geometry,
        *,
        speed,
        start,
        compliance=None,
        gyroscopic="rigid",
        out_of_roundness=None,
        initial_wheel_angle=None,
        traction_coefficient=0.0,
    ):
        if not speed > 0:
            raise ValueError(f"speed: expected a positive value in m/s, got {speed}")
        self.vehicle, self.track, self.contact, self.excitation = vehicle, track, contact, excitation
        self.geometry, self.speed, self.compliance = geometry, float(speed), compliance
        self.gyroscopic = gyroscopic
        self.damping = vehicle.C + vehicle.gyroscopic_matrix(self.speed / geometry.nominal_radius, gyroscopic)
        self.n_vehicle = vehicle.n_dof
        self.n_first_order = vehicle.n_maxwell
        n_mechanical = vehicle.n_dof + track.n_dof
        self.n_dof = n_mechanical + self.n_first_order
        self.mass = np.concatenate([vehicle.mass, track.mass, np.ones(self.n_first_order)])
        self.vehicle_slice = slice(0, self.n_vehicle)
        self.track_slice = slice(self.n_vehicle, n_mechanical)
        self.maxwell_slice = slice(n_mechanical, self.n_dof)

        g = geometry
        self.wheelset_of_wheel = np.repeat(np.arange(N_WHEELSETS), 2)
        self.side_index = np.tile([0, 1], N_WHEELSETS)
        x_wheelset = np.array([vehicle.position[f"wheelset_{i + 1}"][0] for i in range(N_WHEELSETS)])
        self.x0 = start + x_wheelset[self.wheelset_of_wheel]
        # rolling-circle centre transforms T_k and wheel rotations R_k, stacked (8, 3, n_vehicle)
        T, R = [], []
        for k in range(N_WHEELS):
            name = f"wheelset_{self.wheelset_of_wheel[k] + 1}"
            ws = vehicle.wheelsets[self.wheelset_of_wheel[k]]
            y_wheel = SIDE_SIGN[k] * g.wheel_lateral
            Tk = np.zeros((3, self.n_vehicle))
            Rk = np.zeros((3, self.n_vehicle))
            Tk[:, vehicle.slices[name]] = ws.point_transform((0.0, y_wheel, 0.0), spinning=True, wheel_y=y_wheel)
            Rk[:, vehicle.slices[name]] = ws.rotation_transform(y_wheel, wheel=True)
            T.append(Tk)
            R.append(Rk)
        self.T = np.array(T)
        self.R = np.array(R)
        self._TR = np.concatenate([self.T, self.R], axis=1).reshape(N_WHEELS * 6, self.n_vehicle)
        self._right = self.side_index == 1
        self.n_patches = int(getattr(contact, "max_patches", 1))  # contact patches per wheel
        self._geometry = np.array([g.wheel_lateral, g.nominal_radius, g.rail_lateral, g.rail_vertical, g.head_height])
        self._compliance = np.empty(0) if compliance is None else np.full(N_WHEELS, float(compliance))
        self.wheelset_lateral_dofs = [vehicle.dof(f"wheelset_{i + 1}.lateral") for i in range(N_WHEELSETS)]
        self.spin_dofs = np.array([vehicle.dof(f"wheelset_{i + 1}.spin") for i in range(N_WHEELSETS)])
        self._inverse_mass = None  # (held key, inverse mass, masses) of _stepped_inverse_mass
        # the empty sampling of a rigid track for _creep_damping_correction
        empty, rows = np.empty((0, 0)), np.empty((3, 0), dtype=np.int64)
        self._no_sampling = (empty, rows, rows, empty, empty, empty)
        self.stiffness_filter = None  # the integrator's D (set_stiffness_filter)
        self._filters = None, None  # its vehicle and track parts
        # the last contact state's stacked arrays and their rows, the fields of a state (_contact_arrays)
        self._stacked = None, None, ()
        stacked = (*_FIELDS, "creepage_longitudinal", "creepage_lateral", "creepage_spin")
        self._stacked_fields = operator.attrgetter(*stacked)
        # the modal track's sampled rails (the compiled path of _acceleration) and its rail block
        self._sampled_track = hasattr(track, "point_sampling")
        self._rail_entries = track.slices["sleeper_vertical"].start if self._sampled_track else 0
        if self._sampled_track:  # the state's layout for the compiled acceleration (_coupled_accelerations)
            rows = self._rail_entries // track.n_modes
            self._layout = (self.n_vehicle, rows, track.n_modes, self._rail_entries, track.n_sleepers)
        veh = vehicle
        self._maxwell_operands = (
            veh.maxwell_G, veh.maxwell_series_stiffness, veh.maxwell_damping, veh.maxwell_blowoff_force,
            veh.maxwell_blowoff_damping,
        )  # fmt: skip
        self._set_out_of_roundness(out_of_roundness, initial_wheel_angle)
        if not np.isfinite(traction_coefficient):
            raise ValueError(f"traction_coefficient: expected a finite number, got {traction_coefficient!r}")
        self.traction_coefficient = float(traction_coefficient)
        self.driving_torque = np.zeros(N_WHEELSETS)  # [N m] about +y, mu_t W_i r0 (static_equilibrium)
        self._drive = None  # its generalised force on the vehicle, None without traction
        self._last_posed = None  # the poses of the last acceleration (posed_at)
        self._no_drive = np.zeros(0)

    def _set_out_of_roundness(self, wheels, initial_wheel_angle):
        angle = np.zeros(N_WHEELSETS) if initial_wheel_angle is None else np.asarray(initial_wheel_angle, float)
        if angle.shape != (N_WHEELSETS,) or not np.isfinite(angle).all():
            raise ValueError(f"initial_wheel_angle: expected {N_WHEELSETS} finite angles, got {initial_wheel_angle!r}")
        self.initial_wheel_angle = angle
        self.out_of_roundness, self._orders = None, None
        if wheels is None:
            return
        wheels = tuple(wheels)
        methods = ("deviation", "derivative")
        if len(wheels) != N_WHEELS or not all(callable(getattr(w, m, None)) for w in wheels for m in methods):
            raise ValueError(
                f"out_of_roundness: expected {N_WHEELS} objects (ws1 left, ws1 right, ws2 left, ...) with methods "
                f"deviation(angle) and derivative(angle), got {wheels!r}"
            )
        self.out_of_roundness = wheels
        if all(hasattr(w, "amplitudes") and hasattr(w, "phases") for w in wheels):
            coefficient = np.zeros((N_WHEELS, max(np.size(w.amplitudes) for w in wheels)), dtype=complex)
            for k, w in enumerate(wheels):
                coefficient[k, : np.size(w.amplitudes)] = np.asarray(w.amplitudes) * np.exp(1j * np.asarray(w.phases))
            self._orders = coefficient

    def stiffness_rate(self):
        """``K_ii / M_ii`` (n_dof,) [s-2]: the diagonal of ``M^-1 K`` of the vehicle and of the
        track, 0 for the Maxwell states; the input of
        :func:`dynamics.integrate.implicit_stiffness_filter`."""
        track = self.track.stiffness_diagonal() / self.track.mass if self.track.n_dof else np.zeros(0)
        return np.concatenate([np.diag(self.vehicle.K) / self.vehicle.mass, track, np.zeros(self.n_first_order)])

    def set_stiffness_filter(self, D):
        """The integrator's stiffness filter ``D`` (n_dof,), or None, for the creep damping's solver,
        which then applies ``D M^-1`` (:meth:`acceleration_and_damping`)."""
        self.stiffness_filter = None if D is None else np.asarray(D, dtype=float)
        if self.stiffness_filter is None:
            self._filters = None, None
        else:
            self._filters = self.stiffness_filter[self.vehicle_slice], self.stiffness_filter[self.track_slice]
        self._inverse_mass = None

    # ------------------------------------------------------------------ kinematics
    def positions(self, t):
        """Track positions [m] of the eight wheels at time ``t`` [s]."""
        return self.x0 + self.speed * t

    def wheel_angle(self, t, u):
        """Rotation angles (4,) [rad] of the wheelsets, unwrapped, positive rolling forward:
        ``phi_i = phi_i0 + V t / r0 + beta_i`` (module docstring, "Wheel out-of-roundness")."""
        return self.initial_wheel_angle + self.speed * t / self.geometry.nominal_radius + u[self.spin_dofs]

    def radius_deviation(self, t, u, v):
        """Radius deviation ``Delta r`` (8,) [m] of each wheel at its contact and its rate ``(V / r0 +
        beta_dot) dr/dtheta`` (8,) [m s-1]; zeros for round wheels (``out_of_roundness=None``)."""
        if self.out_of_roundness is None:
            return np.zeros(N_WHEELS), np.zeros(N_WHEELS)
        ws = self.wheelset_of_wheel
        angle = self.wheel_angle(t, u)[ws]
        if self._orders is not None:
            deviation, slope = np.empty(N_WHEELS), np.empty(N_WHEELS)
            _radius_deviation(angle, self._orders, deviation, slope)
        else:
            deviation = np.array([float(w.deviation(a)) for w, a in zip(self.out_of_roundness, angle)])
            slope = np.array([float(w.derivative(a)) for w, a in zip(self.out_of_roundness, angle)])
        spin = self.speed / self.geometry.nominal_radius + v[self.spin_dofs]
        return deviation, spin[ws] * slope

    def _posed_contact(self, t, u, v, vertical_offset=0.0, hertz_only=False):
        """What an acceleration and a contact state share: the wheels' positions, the irregularity
        under them (the out-of-roundness added), the wheels' displacements and rates, the rail axis
        state at the wheels, the poses and the contact model's patches; on the modal track through
        :func:`_wheel_poses`. Returns a :data:`Posed`: ``sampling`` that of
        :meth:`Track.point_sampling` with the stiffness filter (None on a track stand-in), ``rail``
        (6, wheels) the rail axis' ``z, y, phi`` and their rates, ``dz_seen`` the slope of the rail
        as the wheel sees it. Arguments as :meth:`contact_state`."""
        uv, ut = u[self.vehicle_slice], u[self.track_slice]
        vv, vt = v[self.vehicle_slice], v[self.track_slice]
        x = self.positions(t)
        z_irr, dz_irr, y_irr, _ = self.excitation.at_rails(x, self._right)  # vehicle frame
        z_seen, dz_seen = z_irr, dz_irr  # the rail as the wheel sees it: out-of-roundness added
        deviation, deviation_rate = self.radius_deviation(t, u, v)
        if self.out_of_roundness is not None:
            z_seen, dz_seen = z_irr + deviation, dz_irr + deviation_rate / self.speed
        pose = np.empty((6, N_WHEELS))
        if self._sampled_track:
            sampling = self.track.point_sampling(x, self.side_index, self._filters[1])
            S, six_rows, rail_rows, amp = sampling[:4]
            disp, rate, rail = np.empty((N_WHEELS, 6)), np.empty((N_WHEELS, 6)), np.empty((6, N_WHEELS))
            rows, n = self._rail_entries, self.track.n_modes
            _wheel_poses(
                self._TR, uv, vv, ut[:rows].reshape(-1, n), vt[:rows].reshape(-1, n), six_rows, rail_rows, amp, S,
                SIDE_SIGN, z_seen, y_irr, self._geometry, disp, rate, rail, pose,
            )  # fmt: skip
        else:
            sampling = None
            disp = (self._TR @ uv).reshape(N_WHEELS, 6)
            rate = (self._TR @ vv).reshape(N_WHEELS, 6)
            rail = np.array(self.track.rail_state_at(x, self.side_index, ut, vt)).reshape(6, N_WHEELS)
            _contact_poses(SIDE_SIGN, disp, rail[0], rail[1], rail[2], z_seen, y_irr, self._geometry, pose)
        pose[1] += vertical_offset
        contact = self.contact.evaluate_poses(pose, np.empty(0) if hertz_only else self._compliance)
        if self.out_of_roundness is not None:
            contact[_RADIUS] += deviation[:, None]
        return Posed(t, x, sampling, disp, rate, rail, z_irr, dz_irr, dz_seen, deviation, contact)

    def _moved_contact(self, posed, u, v):
        """``posed`` (on the modal track, at the same positions ``u``) at the velocities ``v``: the
        wheels' rates, the rail axis' rates at the wheels (:func:`_posed_rates`) and the slope the
        wheel sees (out-of-roundness) anew; the poses and patches depend on the positions only."""
        vt = v[self.track_slice]
        S, six_rows, rail_rows, amp = posed.sampling[:4]
        rate, rail = np.empty((N_WHEELS, 6)), posed.rail.copy()
        rows, n = self._rail_entries, self.track.n_modes
        _posed_rates(self._TR, v[self.vehicle_slice], vt[:rows].reshape(-1, n), six_rows, rail_rows, amp, S, rate, rail)
        dz_seen = posed.dz_seen
        if self.out_of_roundness is not None:
            dz_seen = posed.dz_irr + self.radius_deviation(posed.time, u, v)[1] / self.speed
        return posed._replace(rate=rate, rail=rail, dz_seen=dz_seen)

    def posed_at(self, t):
        """The poses and patches of the last acceleration (:data:`Posed`) if it was at time ``t`` and
        not forgotten since (:meth:`forget_posed`), else None: an output sample at the same
        positions reuses them (:meth:`contact_state`, ``posed``)."""
        posed = self._last_posed
        return posed if posed is not None and posed.time == t else None

    def forget_posed(self):
        """Drop the last acceleration's poses (the state was changed in place at the same time: a
        remap of the track window)."""
        self._last_posed = None

    def posed_state(self, t, u, v, posed=None, vertical_offset=0.0, hertz_only=False):
        """The :data:`Posed` of state ``(u, v)`` at time ``t``: ``posed`` (the :meth:`posed_at` of the
        same time and positions) with the rates at ``v`` (:meth:`_moved_contact`), else evaluated
        anew (:meth:`_posed_contact`, arguments as :meth:`contact_state`)."""
        if posed is None:
            return self._posed_contact(t, u, v, vertical_offset, hertz_only)
        return self._moved_contact(posed, u, v)

    def contact_state(self, t, u, v, vertical_offset=0.0, hertz_only=False, posed=None):
        """All contact quantities of the eight wheels at state ``(u, v)``, a :class:`ContactState`.

        ``vertical_offset`` [m] raises each wheel above its state and ``hertz_only`` drops the
        series compliance (both for the static solution only). ``posed``: the :meth:`posed_at` of
        the same time and positions ``u`` (an output sample after its step), whose poses and
        patches are kept and only the velocity-dependent parts evaluated anew.
        """
        g = self.geometry
        posed = self.posed_state(t, u, v, posed, vertical_offset, hertz_only)
        _, x, _, disp, rate, rail, z_irr, _, dz_seen, deviation, contact = posed
        P = self.n_patches
        creepage, creep, lever_y = np.empty((3, N_WHEELS, P)), np.empty((3, N_WHEELS, P)), np.empty((N_WHEELS, P))
        arm, force, moment = np.empty((N_WHEELS, P, 3)), np.empty((N_WHEELS, P, 3)), np.empty((N_WHEELS, P, 3))
        _patch_loads(
            SIDE_SIGN,
            disp,
            rate,
            contact,
            rail[3:],
            dz_seen,
            self.speed,
            g.nominal_radius,
            g.head_height,
            self.contact.spin_moment,
            creepage,
            creep,
            arm,
            lever_y,
            force,
            moment,
        )
        rows = (*contact, *creepage)
        self._stacked = (contact, creepage, rows)
        n_fields = contact.shape[0]
        return ContactState(
            **dict(zip(self.contact.FIELDS, rows[:n_fields])),
            position=x,
            arm=arm,
            force=force,
            moment=moment,
            creepage_longitudinal=rows[n_fields],
            creepage_lateral=rows[n_fields + 1],
            creepage_spin=rows[n_fields + 2],
            creep_force_longitudinal=creep[0],
            creep_force_lateral=creep[1],
            spin_moment=creep[2],
            rail_vertical=rail[0],
            rail_lateral=rail[1],
            rail_roll=rail[2],
            lever_y=lever_y,
            wheel_displacement=disp[:, :3],
            wheel_rotation=disp[:, 3:],
            irregularity_vertical=z_irr,
            radius_deviation=deviation,
        )

    # ------------------------------------------------------------------ forces
    def contact_forces(self, c):
        """Generalised contact forces on the vehicle and on the track from a contact state
        (the loads of each wheel's patches summed, :func:`_wheel_loads`)."""
        wheel_load, rail_load = np.empty((N_WHEELS, 6)), np.empty((3, N_WHEELS))
        _wheel_loads(c.force, c.moment, c.arm, c.lever_y, self.geometry.head_height, wheel_load, rail_load)
        f_vehicle = wheel_load.reshape(-1) @ self._TR  # T^T F + R^T moment of every wheel
        # track frame: z down, y right -> the reversed force has components (F_z, F_y) there
        f_track = self.track.contact_load(c.position, self.side_index, *rail_load)
        return f_vehicle, f_track

    def acceleration(self, t, u, v):
        """``M^-1 (f_gravity + f_contact - f_maxwell - K u - (C + G) v)`` of the coupled system,
        and the rates of the Maxwell states (module docstring)."""
        return self._acceleration(t, u, v)[0]

    def acceleration_and_damping(self, t, u, v, held=None):
        """:meth:`acceleration` and the solver of the creep damping at that state, the pair that
        :func:`dynamics.integrate.integrate` steps with ``implicit_damping=True``.

        ``solve(r, s)`` returns ``(I + s M^-1 C)^-1 r`` in place for the linearised lateral creep
        damping ``C`` of the contact patches (module docstring, "Implicit creep damping"), by
        Woodbury's identity: ``r - M^-1 Q (I / s + Q^T M^-1 Q)^-1 Q^T r`` with ``C = Q Q^T`` of
        rank (wheels x patches). The vehicle DOFs ``held`` (indices; kept at rest by the caller)
        count as infinitely heavy. With a stiffness filter (:meth:`set_stiffness_filter`) ``D M^-1``
        takes the place of ``M^-1``.
        """
        a, patches = self._acceleration(t, u, v)
        return a, self._creep_damping_solver(patches, held)

    def _creep_damping_solver(self, patches, held):
        """``solve(r, s)`` of :meth:`acceleration_and_damping`: one call of the compiled
        :func:`_creep_damping_correction` with the patch arrays ``patches`` (:class:`_Patches`)."""
        contact, creepage, lever_y, arm, yaw, position, sampling = patches
        inverse_mass, stepped_mass = self._stepped_inverse_mass(held)
        rows = self._rail_entries  # the rail block's entries, none on a rigid track
        if self.track.n_dof:  # the rail's inverse mass at the wheels, unit modal masses
            if sampling is None:
                sampling = self.track.point_sampling(position, self.side_index, self._filters[1])
        else:  # rigid track: the wheels alone
            sampling = self._no_sampling

        def solve(r, s):
            rt = r[self.track_slice]
            rail_block = rt[:rows].reshape(-1, self.track.n_modes) if rows else self._no_sampling[0]
            _creep_damping_correction(
                SIDE_SIGN,
                yaw,
                contact,
                lever_y,
                arm,
                creepage,
                self.speed,
                self.geometry.head_height,
                inverse_mass,
                self._TR,
                stepped_mass,
                sampling,
                s,
                r[self.vehicle_slice],
                rail_block,
            )
            return r

        return solve

    def _contact_arrays(self, c):
        """The contact fields (fields, wheels, patches) and creepages (3, wheels, patches) of ``c``
        stacked: the arrays of the last :meth:`contact_state` while ``c``'s fields are still their
        rows (the same objects), else stacked anew."""
        contact, creepage, rows = self._stacked
        fields = self._stacked_fields(c)
        if contact is not None and all(map(operator.is_, fields, rows)):
            return contact, creepage
        n_fields = len(_FIELDS)
        return np.array(fields[:n_fields]), np.array(fields[n_fields:])

    def _vehicle_mass(self, held):
        """The vehicle's masses, ``inf`` at the ``held`` DOFs, divided by the stiffness filter's
        ``D`` (the mass the integrator steps, ``M / D``)."""
        mass = self.vehicle.mass
        if self._filters[0] is not None:
            mass = mass / self._filters[0]
        if held is not None and len(held):
            mass = mass.copy()
            mass[np.asarray(held)] = np.inf
        return mass

    def wheel_inverse_mass(self, held=None):
        """``T M^-1 T^T`` of the wheels' ``(d, theta)`` (8, 6, 8, 6), ``held`` DOFs infinitely
        heavy, ``D M^-1`` with a stiffness filter; constant, kept for the last ``held``."""
        return self._stepped_inverse_mass(held)[0]

    def _stepped_inverse_mass(self, held):
        """:meth:`wheel_inverse_mass` and the vehicle masses it used (:meth:`_vehicle_mass`, the
        masses the integrator steps), kept together for the last ``held``."""
        key = None if held is None else np.asarray(held, dtype=int).tobytes()
        if self._inverse_mass is None or self._inverse_mass[0] != key:
            mass = self._vehicle_mass(held)
            TR = self._TR / np.sqrt(mass)
            self._inverse_mass = key, (TR @ TR.T).reshape(N_WHEELS, 6, N_WHEELS, 6), mass
        return self._inverse_mass[1:]

    def _acceleration(self, t, u, v):
        """:meth:`acceleration` and the arrays of its contact patches (:class:`_Patches`): on the
        modal track in two compiled passes around the contact model (:meth:`_sampled_acceleration`),
        on a track stand-in (rigid, lumped rails) through :meth:`contact_state`."""
        if self._sampled_track:
            return self._sampled_acceleration(t, u, v)
        c = self.contact_state(t, u, v)
        f_vehicle, f_track = self.contact_forces(c)
        uv, vv = u[self.vehicle_slice], v[self.vehicle_slice]
        a = np.empty(self.n_dof)
        self._vehicle_acceleration(uv, vv, v, f_vehicle, a)
        f_internal = self.track.internal_force(u[self.track_slice], v[self.track_slice])
        _track_acceleration(f_track, f_internal, self.track.mass, a[self.track_slice])
        contact, creepage = self._contact_arrays(c)
        return a, _Patches(contact, creepage, c.lever_y, c.arm, c.wheel_rotation[:, 2], c.position, None)

    def _sampled_acceleration(self, t, u, v):
        """:meth:`_acceleration` on the modal track: the steps of :meth:`contact_state` and
        :meth:`contact_forces` in :meth:`_posed_contact` and :func:`_coupled_accelerations` (the
        same numbers, fewer calls)."""
        track, veh, g = self.track, self.vehicle, self.geometry
        posed = self._last_posed = self._posed_contact(t, u, v)
        _, x, sampling, disp, rate, rail, _, _, dz_seen, _, contact = posed
        S, six_rows, rail_rows, amp = sampling[:4]
        P = self.n_patches
        creepage, creep, lever_y = np.empty((3, N_WHEELS, P)), np.empty((3, N_WHEELS, P)), np.empty((N_WHEELS, P))
        arm, force, moment = np.empty((N_WHEELS, P, 3)), np.empty((N_WHEELS, P, 3)), np.empty((N_WHEELS, P, 3))
        a = np.empty(self.n_dof)
        drive = self._no_drive if self._drive is None else self._drive
        _coupled_accelerations(
            SIDE_SIGN, disp, rate, contact, rail, dz_seen, self.speed, g.nominal_radius, g.head_height,
            self.contact.spin_moment, self._TR, six_rows, rail_rows, amp, S, u, v, self._layout,
            track.force_operands, track.mass, (veh.gravity, veh.K, self.damping, veh.mass, drive),
            self._maxwell_operands, creepage, creep, arm, lever_y, force, moment, a,
        )  # fmt: skip
        return a, _Patches(contact, creepage, lever_y, arm, disp[:, 5], x, sampling)

    def _vehicle_acceleration(self, uv, vv, v, f_vehicle, a):
        """The vehicle's accelerations ``(f_gravity + f + f_drive - K u - (C + G) v) / m`` and the
        Maxwell states' rates into ``a``, the elements' forces added into ``f_vehicle``."""
        veh = self.vehicle
        if self.n_first_order:
            veh.maxwell_terms(vv, v[self.maxwell_slice], f_vehicle, a[self.maxwell_slice])
        drive = self._no_drive if self._drive is None else self._drive
        _vehicle_accelerations(
            veh.gravity, f_vehicle, drive, veh.K, uv, self.damping, vv, veh.mass, a[self.vehicle_slice]
        )

    # ------------------------------------------------------------------ statics
    def static_equilibrium(self, n_iterations=30, relaxation=0.5):
        """State of steady rolling on the track without irregularity: ``(u0, v0, wheel_load)``.

        The vehicle's weight is carried by the eight wheels: a constrained static solution of the
        vehicle (rolling-circle centres held vertically, Lagrange multipliers = wheel loads) gives
        the loads; the track deflects under the full contact forces of the rolling wheels
        (normal forces along the inclined contact normals, the steady creep forces of the
        rolling-radius and spin creepages), each wheel at the height at which the vertical
        contact force of its patches carries its load (:meth:`carrying_offset`); the
        vehicle is solved again with those heights. Each wheelset spins at the rate ``V / r`` of
        its mean rolling radius, so that no net longitudinal creep torque acts on it; with a
        ``traction_coefficient`` the driving torque ``mu_t W_i r0`` is set from the loads and the
        spin rate raised until the creep forces' moment balances it (a Newton step per iteration
        on the linear creep law's tangent ``sum f11 r^2 / V``). The round rolling radius is used
        (``rolling_radius - radius_deviation``): the deviation at t = 0 does not bias the spin.
        Lateral and yaw DOFs stay zero (vehicle and track are symmetric). Iterated
        ``n_iterations`` times (the loads change only by the small differences of track stiffness
        under the wheels).

        Returns
        -------
        u0, v0 : ndarray (n_dof,)
        wheel_load : ndarray (8,) [N], positive in compression
        """
        veh = self.vehicle
        keep = np.array(
            [not any(name.endswith(sfx) for sfx in (".lateral", ".yaw", ".spin")) for name in veh.dof_names]
        )
        K = veh.K[np.ix_(keep, keep)]
        C = self.T[:, 2, keep]  # vertical displacement of the rolling-circle centres
        n = K.shape[0]
        saddle = np.block([[K, C.T], [C, np.zeros((N_WHEELS, N_WHEELS))]])
        if self.track.n_dof:
            solve_track = self.track.static_solver()
        else:  # rigid track

            def solve_track(f):
                return f

        spin_dofs = [veh.dof(f"wheelset_{i + 1}.spin") for i in range(N_WHEELSETS)]
        target = np.zeros(N_WHEELS)
        u, v = np.zeros(self.n_dof), np.zeros(self.n_dof)

        def solve_vehicle(target):
            sol = np.linalg.solve(saddle, np.concatenate([veh.gravity[keep], target]))
            u[: self.n_vehicle] = 0.0
            u[np.nonzero(keep)[0]] = sol[:n]
            return -sol[n:]

        excess = np.zeros(N_WHEELSETS)  # spin rate above rolling that carries the driving torque
        for _ in range(n_iterations):
            load = solve_vehicle(target)
            c = self.contact_state(0.0, u, v)
            radius = (c.resultant("rolling_radius") - c.radius_deviation).reshape(N_WHEELSETS, 2).mean(axis=1)
            v[spin_dofs] = self.speed / radius - self.speed / self.geometry.nominal_radius + excess
            # track under the contact forces of wheels that carry exactly their loads
            carried = self.contact_state(0.0, u, v, self.carrying_offset(u, v, load))
            f_vehicle, f_track = self.contact_forces(carried)
            u[self.track_slice] += relaxation * (solve_track(f_track) - u[self.track_slice])
            if self.traction_coefficient:
                self._set_driving_torque(load)
                residual = f_vehicle[spin_dofs] + self.driving_torque
                excess += residual / self._spin_creep_stiffness(carried)
            # wheel heights that carry those loads over the deflected rails
            target = target + self.carrying_offset(u, v, load)
        load = solve_vehicle(target)
        if np.any(load <= 0):
            raise RuntimeError(f"static equilibrium: non-positive wheel load {load} N")
        if self.traction_coefficient:
            v[spin_dofs] += residual / self._spin_creep_stiffness(carried)  # the last Newton step
            if np.any(np.abs(residual) > 1e-6 * np.abs(self.driving_torque)):
                raise RuntimeError(
                    f"static equilibrium: the creep forces do not carry the driving torque {self.driving_torque} N m "
                    f"(residual {residual} N m): traction_coefficient {self.traction_coefficient:g} too close to "
                    "the friction limit"
                )
        return u, v, load

    def _set_driving_torque(self, load):
        """``driving_torque = mu_t W_i r0`` from the wheel loads (8,) [N], and its generalised force."""
        self.driving_torque = (
            self.traction_coefficient * load.reshape(N_WHEELSETS, 2).sum(axis=1) * self.geometry.nominal_radius
        )
        self._drive = np.zeros(self.n_vehicle)
        self._drive[self.spin_dofs] = self.driving_torque

    def _spin_creep_stiffness(self, c):
        """``sum f11 r^2 / V`` (4,) [N m s]: the creep moment about the axle per unit spin rate (linear law)."""
        return (c.f11 * c.rolling_radius**2).sum(axis=1).reshape(N_WHEELSETS, 2).sum(axis=1) / self.speed

    def carrying_offset(self, u, v, load, rtol=1e-8, max_iterations=50):
        """Vertical offsets (8,) [m] of the wheels from state ``(u, v)`` at which the vertical
        contact force on each wheel (its patches' normal and creep forces) equals ``load`` (8,) [N].

        Secant iteration on ``W(offset)**(2/3) - load**(2/3)``, linear in the offset for one Hertz
        contact (``N ~ p**(3/2)``), started from 0.1 and 0.2 mm interpenetration of the deepest
        patch, to ``rtol`` of ``load**(2/3)`` or until the offsets stop changing (1e-14 m: the
        rounding of the contact search); the series compliance is included (the contact model's law).
        """

        def carried(offset):
            c = self.contact_state(0.0, u, v, offset)
            return np.maximum(c.wheel_force()[:, 2], 0.0) ** (2.0 / 3.0)

        goal = np.asarray(load, dtype=float) ** (2.0 / 3.0)
        deepest = self.contact_state(0.0, u, v).separation.min(axis=1)
        a, b = -1.0e-4 - deepest, -2.0e-4 - deepest
        fa, fb = carried(a) - goal, carried(b) - goal
        for _ in range(max_iterations):
            if np.all(np.abs(fb) <= rtol * goal):
                return b
            moving = (fb != fa) & (np.abs(b - a) > 1.0e-14)
            if not moving.any():
                break
            step = np.where(moving, fb * (b - a) / np.where(moving, fb - fa, 1.0), 0.0)
            a, fa = b, fb
            b = b - step
            fb = carried(b) - goal
        if np.all(np.abs(fb) <= 1e3 * rtol * goal):
            return b
        raise RuntimeError(
            f"static equilibrium: the wheel heights that carry the loads {load} N did not converge "
            f"(residual {fb / goal} of load**(2/3))"
        )
