"""Compiled time stepping of the coupled system: the steps between two checks in one call, with their samples.

:func:`dynamics.integrate.integrate` steps any ``acceleration(t, u, v)`` from Python, one call
per step. On the modal track with the multi-point contact search (the study's model) the whole
step compiles: :func:`_advance` runs Zhai's update (:func:`dynamics.integrate._zhai_update`),
the coupled acceleration (:func:`_modal_acceleration`: the wheels' positions, the irregularity
and the out-of-roundness under them, the rail modes' sines, the poses, the contact patches, the
loads, :func:`dynamics.system._coupled_accelerations`), the held DOFs, the stiffness filter and
the implicit creep damping's solve (:func:`dynamics.system._creep_damping_correction`), for as
many steps as the integrator asks between its checks (``integrate(..., advance=)``), and after
every stored step the output sample (:func:`_store`, the quantities of
:func:`dynamics.output.sample`) into a block that goes to the run's records at the end of the
call. The numbers are those of the Python step and sample to the bit: the same compiled kernels in
the same order on the same operands (tested).

A step the compiled loop cannot complete (a wheel off the track section, an irregularity outside
its sampled range, a pose outside the contact search's ranges or not finite) ends the call; the
integrator then evaluates that step in Python, which raises the error naming the quantity.
"""

import numba
import numpy as np

from dynamics.contact.multipoint import _CLAMPED, MultiPointContact, _evaluate_patches
from dynamics.excitation import at_rails_kernel
from dynamics.integrate import _centred, _filtered, _zhai_update
from dynamics.output import _MEAN_ROWS, WHEEL_QUANTITIES, _sample_rows
from dynamics.system import (
    _RADIUS,
    N_WHEELS,
    SIDE_SIGN,
    _coupled_accelerations,
    _creep_damping_correction,
    _posed_rates,
    _radius_deviation,
    _wheel_poses,
)
from dynamics.track.kernels import shifted_sines

_OFF_SECTION, _OFF_IRREGULARITY, _OFF_CONTACT = 1, 2, 3  # why a compiled step stopped


@numba.njit(cache=True)
def _modal_acceleration(t, u, v, origin, operands, work, a):
    """The coupled acceleration on the modal track into ``a``, the steps of
    :meth:`CoupledSystem._sampled_acceleration` in one compiled pass; the poses, patches and loads
    stay in ``work``. Returns 0, or why the step cannot be taken (a wheel off the section, the
    irregularity outside its range, a pose outside the contact search's)."""
    kinematics, excitation, sampling, contact, coupled = operands
    x0, speed, r0, initial_angle, spin_dofs, wheelset, orders, right = kinematics
    length, scale, six_rows, rail_rows, amp = sampling[:5]
    compliance, data, contact_work, iwork, clamped = contact
    geometry, head_height, spin_moment, TR, layout, track_operands, track_mass, vehicle_operands, maxwell = coupled
    x, irr, seen, angle, deviation, slope, S, disp, rate, rail, pose, patches = work[:12]
    creepage, creep, arm, lever_y, force, moment = work[12:]
    n_vehicle, n_rows, n_modes = layout[0], layout[1], layout[2]
    for k in range(x.size):
        x[k] = x0[k] + speed * t
    if not at_rails_kernel(excitation, x, right, irr):
        return _OFF_IRREGULARITY
    z_seen, dz_seen = irr[0], irr[1]
    if orders.shape[1]:  # out-of-roundness: a rail irregularity under its wheel alone
        for i in range(angle.size):
            angle[i] = initial_angle[i] + speed * t / r0 + u[spin_dofs[i]]
        _radius_deviation(angle[wheelset], orders, deviation, slope)
        for k in range(x.size):
            seen[0, k] = irr[0, k] + deviation[k]
            seen[1, k] = irr[1, k] + (speed / r0 + v[spin_dofs[wheelset[k]]]) * slope[k] / speed
        z_seen, dz_seen = seen[0], seen[1]
    if not shifted_sines(x, origin, scale, length, S):
        return _OFF_SECTION
    n_rail = n_rows * n_modes
    ru = u[n_vehicle : n_vehicle + n_rail].reshape(n_rows, n_modes)
    rv = v[n_vehicle : n_vehicle + n_rail].reshape(n_rows, n_modes)
    _wheel_poses(
        TR, u[:n_vehicle], v[:n_vehicle], ru, rv, six_rows, rail_rows, amp, S, SIDE_SIGN, z_seen, irr[2], geometry,
        disp, rate, rail, pose,
    )  # fmt: skip
    iwork[_CLAMPED, 0] = 0
    if _evaluate_patches(pose, compliance, data, contact_work, iwork, patches) >= 0:
        return _OFF_CONTACT
    clamped[0] += iwork[_CLAMPED, 0]
    if orders.shape[1]:
        for k in range(x.size):
            for j in range(patches.shape[2]):
                patches[_RADIUS, k, j] += deviation[k]
    _coupled_accelerations(
        SIDE_SIGN, disp, rate, patches, rail, dz_seen, speed, r0, head_height, spin_moment, TR, six_rows, rail_rows,
        amp, S, u, v, layout, track_operands, track_mass, vehicle_operands, maxwell, creepage, creep, arm, lever_y,
        force, moment, a,
    )  # fmt: skip
    return 0


@numba.njit(cache=True)
def _store(t, u, v, a, a_prev, half_step, n_second, operands, work, scratch, block, index):
    """Output sample ``index`` of ``block`` (times, wheel rows, wheel angles, vehicle state, yaw damper
    forces, patches) after a step, from the poses and patches of its acceleration in ``work``: the
    centred velocity (:func:`dynamics.integrate._centred`), the wheels' and rails' rates and, with
    out-of-roundness, the slope the wheel sees at it (as :meth:`CoupledSystem.posed_state`), the
    rows of :func:`dynamics.output._sample_rows` (as :func:`dynamics.output.sample`)."""
    kinematics, sampling, coupled = operands[0], operands[2], operands[4]
    speed, r0, initial_angle, spin_dofs, wheelset, orders = kinematics[1:7]
    six_rows, rail_rows, amp = sampling[2], sampling[3], sampling[4]
    head_height, spin_moment, TR, layout = coupled[1], coupled[2], coupled[3], coupled[4]
    track_mass, maxwell = coupled[6], coupled[8]
    irr, seen, deviation, slope, S = work[1], work[2], work[4], work[5], work[6]
    disp, rail, patches = work[7], work[9], work[11]
    centred, rate, rates = scratch
    times, wheels, angles, vehicle, damper, patch = block
    n_vehicle, n_rows, n_modes = layout[0], layout[1], layout[2]
    _centred(v, a, a_prev, half_step, n_second, centred)
    rates[:] = rail
    n_rail = n_rows * n_modes
    rail_block = centred[n_vehicle : n_vehicle + n_rail].reshape(n_rows, n_modes)
    _posed_rates(TR, centred[:n_vehicle], rail_block, six_rows, rail_rows, amp, S, rate, rates)
    dz_seen = irr[1]
    if orders.shape[1]:
        for k in range(wheelset.size):
            seen[1, k] = irr[1, k] + (speed / r0 + centred[spin_dofs[wheelset[k]]]) * slope[k] / speed
        dz_seen = seen[1]
    _sample_rows(
        SIDE_SIGN, disp, rate, patches, rates, dz_seen, speed, r0, head_height, spin_moment, irr[0], deviation,
        _MEAN_ROWS, wheels[index], patch[index],
    )  # fmt: skip
    times[index] = t
    for i in range(spin_dofs.size):
        angles[index, i] = initial_angle[i] + speed * t / r0 + u[spin_dofs[i]]
    vehicle[index] = u[:n_vehicle]
    first_order = n_vehicle + track_mass.size
    for i in range(damper.shape[1]):
        damper[index, i] = maxwell[1][i] * centred[first_order + i]


@numba.njit(cache=True)
def _advance(n_steps, n_done, schedule, u, v, a, a_prev, raw, origin, operands, solver, work, recording, block):
    """``n_steps`` steps of :meth:`dynamics.integrate.ZhaiIntegrator.step` with the coupled
    acceleration of :func:`_modal_acceleration`, in place; ``schedule`` = (t0, dt, psi, phi,
    second-order entries), ``n_done`` the steps taken before. Per step: Zhai's update, the
    acceleration into ``raw``, the ``held`` DOFs' set to zero, ``D a - (c / M) v`` of the
    stiffness filter (``D``, ``gain`` empty: none) into the buffer of ``a_{n-1}``, and under
    implicit creep damping the increment on ``a~_{n-1}`` solved with ``(I + (dt/2) D M^-1 C)^-1``.
    After every ``stride``-th step from ``first`` (``recording`` = stride, first, scratch; stride 0:
    none) the output sample into ``block`` (:func:`_store`). Returns ``(steps completed, 0,
    samples)``, or with the reason of :func:`_modal_acceleration` the steps before the one that
    failed (whose update of ``u``, ``v`` is done); the accelerations' buffers are swapped once per
    completed step."""
    t0, dt, psi, phi, n_second = schedule
    D, gain, held, implicit, inverse_mass, stepped_mass, amp_gram, amp_load = solver
    sampling = operands[2]
    length, scale, six_rows, rail_rows, amp = sampling[:5]
    head_height, TR, layout = operands[4][1], operands[4][3], operands[4][4]
    speed = operands[0][1]
    n_vehicle, n_rows, n_modes = layout[0], layout[1], layout[2]
    n_rail = n_rows * n_modes
    S, disp, patches = work[6], work[7], work[11]
    creepage, arm, lever_y = work[12], work[14], work[15]
    rails = (S, six_rows, rail_rows, amp, amp_gram, amp_load)
    stride, first_stored, scratch = recording
    stored = 0
    for step in range(n_steps):
        first = n_done == 0
        _zhai_update(u, v, a, a_prev, dt, 0.0 if first else psi, 0.0 if first else phi, n_second)
        n_done += 1
        status = _modal_acceleration(t0 + n_done * dt, u, v, origin, operands, work, raw)
        if status:
            return step, status, stored
        for i in held:
            raw[i] = 0.0
        out, previous = a_prev, a
        if D.size == 0:
            out[:] = raw
        elif gain.size == 0:
            for i in range(out.size):
                out[i] = raw[i] * D[i]
        else:
            _filtered(raw, D, gain, v, previous if implicit else D[:0], out)
        if implicit:
            if gain.size == 0:
                for i in range(out.size):
                    out[i] -= previous[i]
            rail_block = out[n_vehicle : n_vehicle + n_rail].reshape(n_rows, n_modes)
            _creep_damping_correction(
                SIDE_SIGN, disp[:, 5], patches, lever_y, arm, creepage, speed, head_height, inverse_mass, TR,
                stepped_mass, rails, 0.5 * dt, out[:n_vehicle], rail_block,
            )  # fmt: skip
            for i in range(out.size):
                out[i] = previous[i] + out[i]
        a, a_prev = out, a
        if stride and n_done % stride == 0 and n_done >= first_stored:
            _store(t0 + n_done * dt, u, v, a, a_prev, 0.5 * dt, n_second, operands, work, scratch, block, stored)
            stored += 1
    return n_steps, 0, stored


class CompiledStepping:
    """The compiled steps of a coupled system (:func:`_advance`), for
    :func:`dynamics.integrate.integrate`'s ``advance``, with the output samples of the steps.

    Parameters
    ----------
    system : CoupledSystem
        On the modal track with the multi-point contact (:meth:`applies`).
    held : array of int
        DOFs kept at rest (their acceleration set to zero, infinitely heavy in the solve).
    implicit : bool
        Whether the creep damping is stepped implicitly (``integrate(..., implicit_damping=True)``).
    records : dynamics.output.Records, optional
        Where the samples go (:meth:`~dynamics.output.Records.extend`), those of
        :func:`dynamics.output.sample`: after every ``stride``-th step from step ``first``.
    """

    def __init__(self, system, held, implicit, records=None, stride=1, first=0):
        if not self.applies(system):
            raise ValueError(
                "CompiledStepping: needs the modal track, the multi-point contact and an irregularity with "
                "kernel_operands"
            )
        self.system = system
        self.held = np.asarray(held, dtype=np.int64)
        self.implicit = bool(implicit)
        track, veh, g, s = system.track, system.vehicle, system.geometry, system
        P = s.n_patches
        orders = np.zeros((N_WHEELS, 0), complex) if s._orders is None else s._orders
        kinematics = (
            s.x0, s.speed, g.nominal_radius, s.initial_wheel_angle, np.asarray(s.spin_dofs, np.int64),
            s.wheelset_of_wheel.astype(np.int64), orders, s._right,
        )  # fmt: skip
        S, six_rows, rail_rows, amp, amp_gram, amp_load = track.point_sampling(s.x0, s.side_index, s._filters[1])
        self._weighted = amp_gram, amp_load
        sampling = (track.length, np.pi / track.length, six_rows, rail_rows, amp)
        c = system.contact
        self._clamped = np.zeros(1, np.int64)  # clamped curvature ratios counted by the compiled steps
        contact = (s._compliance, c._data, c._work, c._iwork, self._clamped)
        drive = s._no_drive if s._drive is None else s._drive
        coupled = (
            s._geometry, g.head_height, c.spin_moment, s._TR, s._layout, track.force_operands, track.mass,
            (veh.gravity, veh.K, s.damping, veh.mass, drive), s._maxwell_operands,
        )  # fmt: skip
        self.operands = (kinematics, system.excitation.kernel_operands(), sampling, contact, coupled)
        n_fields = len(c.FIELDS)
        self.work = (
            np.empty(N_WHEELS), np.empty((4, N_WHEELS)), np.empty((2, N_WHEELS)), np.empty(len(s.spin_dofs)),
            np.zeros(N_WHEELS), np.empty(N_WHEELS), np.empty_like(S), np.empty((N_WHEELS, 6)),
            np.empty((N_WHEELS, 6)), np.empty((6, N_WHEELS)), np.empty((6, N_WHEELS)),
            np.empty((n_fields, N_WHEELS, P)), np.empty((3, N_WHEELS, P)), np.empty((3, N_WHEELS, P)),
            np.empty((N_WHEELS, P, 3)), np.empty((N_WHEELS, P)), np.empty((N_WHEELS, P, 3)),
            np.empty((N_WHEELS, P, 3)),
        )  # fmt: skip
        self._raw = np.empty(s.n_dof)
        self._solver = None  # the integrator bound last (_bind)
        self.records = records
        scratch = (np.empty(s.n_dof), np.empty((N_WHEELS, 6)), np.empty((6, N_WHEELS)))
        self._recording = (int(stride) if records is not None else 0, int(first), scratch)
        self._block = None  # the samples of one call (_sample_block)

    @staticmethod
    def applies(system):
        """Whether a system's steps compile: the modal track, the multi-point contact search and an
        irregularity with ``kernel_operands`` (the others step in Python)."""
        return (
            system._sampled_track
            and type(system.contact) is MultiPointContact
            and hasattr(system.excitation, "kernel_operands")
            and (system.out_of_roundness is None or system._orders is not None)
        )

    def __call__(self, solver, n_steps):
        """Advance ``solver`` (:class:`dynamics.integrate.ZhaiIntegrator`) by ``n_steps`` steps, as
        as many calls of its ``step`` would, the samples of the stored steps among them appended to
        ``records``; a step that fails is left to ``step``'s Python evaluation, which raises."""
        s = self.system
        if solver is not self._solver:
            self._bind(solver)
        self._clamped[0] = 0
        block = self._sample_block(n_steps // self._recording[0] + 1 if self._recording[0] else 1)
        done, status, stored = _advance(
            n_steps, solver.n, self._schedule, solver.u, solver.v, solver.a, solver.a_prev, self._raw,
            float(s.track.origin), self.operands, self._solve, self.work, self._recording, block,
        )  # fmt: skip
        s.contact.clamped_curvatures += int(self._clamped[0])
        s.forget_posed()
        if stored:
            times, wheels, angles, vehicle, damper, patches = (x[:stored] for x in block)
            samples = {"time": times, "wheels": wheels, "wheel_angle": angles, "vehicle": vehicle}
            samples["yaw_damper_force"] = damper
            if s.n_patches > 1:
                samples["patch_normal_force"], samples["patch_wheel_contact_y"] = patches[:, 0], patches[:, 1]
            self.records.extend(samples)
        if done % 2:
            solver.a, solver.a_prev = solver.a_prev, solver.a
        solver.n += done
        solver.t = solver.t0 + solver.n * solver.dt
        if status:  # the failed step's acceleration in Python: raises, naming the quantity
            solver.n += 1
            solver.t = solver.t0 + solver.n * solver.dt
            solver.a, solver.a_prev = solver._evaluate(solver.t, solver.a_prev, solver.a), solver.a
            raise RuntimeError(f"the compiled step {solver.n} failed (reason {status}) where the Python step did not")

    def _sample_block(self, capacity):
        """Arrays for ``capacity`` samples of :func:`_store`, kept for the next calls."""
        if self._block is None or self._block[0].size < capacity:
            s = self.system
            P, n_maxwell = s.n_patches, s.n_first_order
            self._block = (
                np.empty(capacity), np.empty((capacity, len(WHEEL_QUANTITIES), N_WHEELS)),
                np.empty((capacity, len(s.spin_dofs))), np.empty((capacity, s.n_vehicle)),
                np.empty((capacity, n_maxwell)), np.empty((capacity, 2, N_WHEELS, P)),
            )  # fmt: skip
        return self._block

    def _bind(self, solver):
        """The integrator's constants for :func:`_advance`: its schedule, stiffness filter and numerical
        damping, and the creep damping's inverse masses of the system as stepped (``D M^-1``, the
        held DOFs infinitely heavy)."""
        inverse_mass, stepped_mass = np.empty((0, 0, 0, 0)), _EMPTY
        if self.implicit:
            inverse_mass, stepped_mass = self.system._stepped_inverse_mass(self.held)
        D = solver.stiffness_filter if solver.stiffness_filter is not None else _EMPTY
        gain = solver._damping_gain if solver._damping_gain is not None else _EMPTY
        self._schedule = (solver.t0, solver.dt, solver.psi, solver.phi, solver.n_second)
        self._solve = (D, gain, self.held, self.implicit, inverse_mass, stepped_mass, *self._weighted)
        self._solver = solver


_EMPTY = np.empty(0)
