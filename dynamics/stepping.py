"""Compiled time stepping of the coupled system: the steps between two checks in one call, with their samples.

:func:`dynamics.integrate.integrate` steps any ``acceleration(t, u, v)`` from Python, one call
per step. On the modal track with the multi-point contact search (the study's model), and on rigid
rails (a track without modes: the nonlinear stability's runs), the whole step compiles:
:func:`_advance` runs Zhai's update (:func:`dynamics.integrate._zhai_update`), the coupled
acceleration (:func:`_modal_acceleration`: the wheels' positions, the irregularity and the
out-of-roundness under them, the rail modes' sines, the poses, the contact patches, the loads,
:func:`dynamics.system._coupled_accelerations`), the held DOFs, the stiffness filter and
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

from collections import namedtuple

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
from dynamics.track import RigidTrack
from dynamics.track.kernels import shifted_sines

_OFF_SECTION, _OFF_IRREGULARITY, _OFF_CONTACT = 1, 2, 3  # why a compiled step stopped

# The operands of the compiled loop, named (numba takes namedtuples as typed tuples)
_Operands = namedtuple("_Operands", "kinematics excitation sampling contact coupled")
"""What :func:`_modal_acceleration` reads: the wheels' kinematics, the irregularity's
:func:`~dynamics.excitation.at_rails_kernel` operands, the rail sampling, the contact search and
the coupled system's terms."""
_Kinematics = namedtuple("_Kinematics", "x0 speed r0 initial_angle spin_dofs wheelset orders right")
"""The wheels' positions at t = 0 [m], the speed [m s-1], the nominal rolling radius [m], the
wheelsets' angles at t = 0 [rad] and spin DOFs, each wheel's wheelset, the out-of-roundness orders
(wheels, orders; no columns: round wheels) and each wheel's side (right)."""
_Sampling = namedtuple("_Sampling", "length scale six_rows rail_rows amp")
"""The section's length [m] and ``pi / length``, and the rail sampling of :meth:`Track.point_sampling`."""
_Contact = namedtuple("_Contact", "compliance data work iwork clamped")
"""The contact search's residual compliance, packed tables and work arrays, and the count of
clamped curvature ratios."""
_Coupled = namedtuple(
    "_Coupled", "geometry head_height spin_moment TR layout track_operands track_mass vehicle_operands maxwell"
)
"""The terms of :func:`dynamics.system._coupled_accelerations`."""
_Work = namedtuple(
    "_Work",
    "x irr seen angle deviation slope S disp rate rail pose patches creepage creep arm lever_y force moment",
)
"""The arrays an acceleration fills: the wheels' positions, the irregularity and what the wheels
see of it with their out-of-roundness, the wheel angles, radius deviations and slopes, the rail
modes' sines, the wheels' displacements and rates, the rail state at them, the poses, the patches,
and per patch the creepages, creep forces, arms, lateral levers, forces and moments."""
_Schedule = namedtuple("_Schedule", "t0 dt psi phi n_second")
"""Zhai's scheme as the integrator steps it: start time, step, parameters, second-order entries."""
_Solver = namedtuple("_Solver", "D gain held implicit inverse_mass stepped_mass amp_gram amp_load")
"""The stiffness filter and its damping gain (empty: none), the held DOFs, whether the creep
damping is implicit, the inverse masses of its solve and the rail sampling's weights."""
_Recording = namedtuple("_Recording", "stride first scratch")
"""Every ``stride``-th step from step ``first`` is stored (stride 0: none); ``scratch`` of :func:`_store`."""
_Block = namedtuple("_Block", "time wheels wheel_angle vehicle yaw_damper_force patches")
"""The samples of one call of :func:`_advance`."""


@numba.njit(cache=True)
def _modal_acceleration(t, u, v, origin, operands, work, a):
    """The coupled acceleration on the modal track into ``a``, the steps of
    :meth:`CoupledSystem._sampled_acceleration` in one compiled pass; the poses, patches and loads
    stay in ``work`` (a :data:`_Work`; ``operands`` an :data:`_Operands`). Returns 0, or why the
    step cannot be taken (a wheel off the section, the irregularity outside its range, a pose
    outside the contact search's)."""
    k, sampling, contact, c, w = operands.kinematics, operands.sampling, operands.contact, operands.coupled, work
    n_vehicle, n_rows, n_modes = c.layout[0], c.layout[1], c.layout[2]
    for p in range(w.x.size):
        w.x[p] = k.x0[p] + k.speed * t
    if not at_rails_kernel(operands.excitation, w.x, k.right, w.irr):
        return _OFF_IRREGULARITY
    z_seen, dz_seen = w.irr[0], w.irr[1]
    if k.orders.shape[1]:  # out-of-roundness: a rail irregularity under its wheel alone
        for i in range(w.angle.size):
            w.angle[i] = k.initial_angle[i] + k.speed * t / k.r0 + u[k.spin_dofs[i]]
        _radius_deviation(w.angle[k.wheelset], k.orders, w.deviation, w.slope)
        for p in range(w.x.size):
            w.seen[0, p] = w.irr[0, p] + w.deviation[p]
            w.seen[1, p] = w.irr[1, p] + (k.speed / k.r0 + v[k.spin_dofs[k.wheelset[p]]]) * w.slope[p] / k.speed
        z_seen, dz_seen = w.seen[0], w.seen[1]
    if w.S.shape[1] and not shifted_sines(w.x, origin, sampling.scale, sampling.length, w.S):
        return _OFF_SECTION  # (rigid rails have no modes, and no section to leave)
    n_rail = n_rows * n_modes
    ru = u[n_vehicle : n_vehicle + n_rail].reshape(n_rows, n_modes)
    rv = v[n_vehicle : n_vehicle + n_rail].reshape(n_rows, n_modes)
    _wheel_poses(
        c.TR, u[:n_vehicle], v[:n_vehicle], ru, rv, sampling.six_rows, sampling.rail_rows, sampling.amp, w.S,
        SIDE_SIGN, z_seen, w.irr[2], c.geometry, w.disp, w.rate, w.rail, w.pose,
    )  # fmt: skip
    contact.iwork[_CLAMPED, 0] = 0
    if _evaluate_patches(w.pose, contact.compliance, contact.data, contact.work, contact.iwork, w.patches) >= 0:
        return _OFF_CONTACT
    contact.clamped[0] += contact.iwork[_CLAMPED, 0]
    if k.orders.shape[1]:
        for p in range(w.x.size):
            for j in range(w.patches.shape[2]):
                w.patches[_RADIUS, p, j] += w.deviation[p]
    _coupled_accelerations(
        SIDE_SIGN, w.disp, w.rate, w.patches, w.rail, dz_seen, k.speed, k.r0, c.head_height, c.spin_moment, c.TR,
        sampling.six_rows, sampling.rail_rows, sampling.amp, w.S, u, v, c.layout, c.track_operands, c.track_mass,
        c.vehicle_operands, c.maxwell, w.creepage, w.creep, w.arm, w.lever_y, w.force, w.moment, a,
    )  # fmt: skip
    return 0


@numba.njit(cache=True)
def _store(t, u, v, a, a_prev, half_step, n_second, operands, work, scratch, block, index):
    """Output sample ``index`` of ``block`` (times, wheel rows, wheel angles, vehicle state, yaw damper
    forces, patches) after a step, from the poses and patches of its acceleration in ``work``: the
    centred velocity (:func:`dynamics.integrate._centred`), the wheels' and rails' rates and, with
    out-of-roundness, the slope the wheel sees at it (as :meth:`CoupledSystem.posed_state`), the
    rows of :func:`dynamics.output._sample_rows` (as :func:`dynamics.output.sample`)."""
    k, sampling, c, w = operands.kinematics, operands.sampling, operands.coupled, work
    centred, rate, rates = scratch
    n_vehicle, n_rows, n_modes = c.layout[0], c.layout[1], c.layout[2]
    _centred(v, a, a_prev, half_step, n_second, centred)
    rates[:] = w.rail
    n_rail = n_rows * n_modes
    rail_block = centred[n_vehicle : n_vehicle + n_rail].reshape(n_rows, n_modes)
    _posed_rates(
        c.TR, centred[:n_vehicle], rail_block, sampling.six_rows, sampling.rail_rows, sampling.amp, w.S, rate, rates
    )
    dz_seen = w.irr[1]
    if k.orders.shape[1]:
        for p in range(k.wheelset.size):
            w.seen[1, p] = w.irr[1, p] + (k.speed / k.r0 + centred[k.spin_dofs[k.wheelset[p]]]) * w.slope[p] / k.speed
        dz_seen = w.seen[1]
    _sample_rows(
        SIDE_SIGN, w.disp, rate, w.patches, rates, dz_seen, k.speed, k.r0, c.head_height, c.spin_moment, w.irr[0],
        w.deviation, _MEAN_ROWS, block.wheels[index], block.patches[index],
    )  # fmt: skip
    block.time[index] = t
    for i in range(k.spin_dofs.size):
        block.wheel_angle[index, i] = k.initial_angle[i] + k.speed * t / k.r0 + u[k.spin_dofs[i]]
    block.vehicle[index] = u[:n_vehicle]
    first_order = n_vehicle + c.track_mass.size
    for i in range(block.yaw_damper_force.shape[1]):
        block.yaw_damper_force[index, i] = c.maxwell[1][i] * centred[first_order + i]


@numba.njit(cache=True)
def _advance(n_steps, n_done, schedule, u, v, a, a_prev, raw, origin, operands, solver, work, recording, block):
    """``n_steps`` steps of :meth:`dynamics.integrate.ZhaiIntegrator.step` with the coupled
    acceleration of :func:`_modal_acceleration`, in place; ``schedule`` a :data:`_Schedule`,
    ``solver`` a :data:`_Solver`, ``n_done`` the steps taken before. Per step: Zhai's update, the
    acceleration into ``raw``, the ``held`` DOFs' set to zero, ``D a - (c / M) v`` of the
    stiffness filter (``D``, ``gain`` empty: none) into the buffer of ``a_{n-1}``, and under
    implicit creep damping the increment on ``a~_{n-1}`` solved with ``(I + (dt/2) D M^-1 C)^-1``.
    After every ``stride``-th step from ``first`` (``recording``, a :data:`_Recording`) the output
    sample into ``block`` (a :data:`_Block`, :func:`_store`). Returns ``(steps completed, 0,
    samples)``, or with the reason of :func:`_modal_acceleration` the steps before the one that
    failed (whose update of ``u``, ``v`` is done); the accelerations' buffers are swapped once per
    completed step."""
    z, f, w, sampling, c = schedule, solver, work, operands.sampling, operands.coupled
    n_vehicle, n_rows, n_modes = c.layout[0], c.layout[1], c.layout[2]
    n_rail = n_rows * n_modes
    rails = (w.S, sampling.six_rows, sampling.rail_rows, sampling.amp, f.amp_gram, f.amp_load)
    stored = np.int64(0)  # typed int64 from the start: _store compiles for it alone, not also for a literal 0
    for step in range(n_steps):
        first = n_done == 0
        _zhai_update(u, v, a, a_prev, z.dt, 0.0 if first else z.psi, 0.0 if first else z.phi, z.n_second)
        n_done += 1
        status = _modal_acceleration(z.t0 + n_done * z.dt, u, v, origin, operands, work, raw)
        if status:
            return step, status, stored
        for i in f.held:
            raw[i] = 0.0
        out, previous = a_prev, a
        if f.D.size == 0:
            out[:] = raw
        elif f.gain.size == 0:
            for i in range(out.size):
                out[i] = raw[i] * f.D[i]
        else:
            _filtered(raw, f.D, f.gain, v, previous if f.implicit else f.D[:0], out)
        if f.implicit:
            if f.gain.size == 0:
                for i in range(out.size):
                    out[i] -= previous[i]
            rail_block = out[n_vehicle : n_vehicle + n_rail].reshape(n_rows, n_modes)
            _creep_damping_correction(
                SIDE_SIGN, w.disp[:, 5], w.patches, w.lever_y, w.arm, w.creepage, operands.kinematics.speed,
                c.head_height, f.inverse_mass, c.TR, f.stepped_mass, rails, 0.5 * z.dt, out[:n_vehicle], rail_block,
            )  # fmt: skip
            for i in range(out.size):
                out[i] = previous[i] + out[i]
        a, a_prev = out, a
        if recording.stride and n_done % recording.stride == 0 and n_done >= recording.first:
            _store(
                z.t0 + n_done * z.dt, u, v, a, a_prev, 0.5 * z.dt, z.n_second, operands, work, recording.scratch,
                block, stored,
            )  # fmt: skip
            stored += 1
    return n_steps, 0, stored


class CompiledStepping:
    """The compiled steps of a coupled system (:func:`_advance`), for
    :func:`dynamics.integrate.integrate`'s ``advance``, with the output samples of the steps.

    Parameters
    ----------
    system : CoupledSystem
        On the modal track or on rigid rails, with the multi-point contact (:meth:`applies`).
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
                "CompiledStepping: needs the modal track or rigid rails, the multi-point contact and an "
                "irregularity with kernel_operands"
            )
        self.system = system
        self.held = np.asarray(held, dtype=np.int64)
        self.implicit = bool(implicit)
        track, veh, g, s = system.track, system.vehicle, system.geometry, system
        P = s.n_patches
        orders = np.zeros((N_WHEELS, 0), complex) if s._orders is None else s._orders
        kinematics = _Kinematics(
            s.x0, s.speed, g.nominal_radius, s.initial_wheel_angle, np.asarray(s.spin_dofs, np.int64),
            s.wheelset_of_wheel.astype(np.int64), orders, s._right,
        )  # fmt: skip
        if s._sampled_track:
            S, six_rows, rail_rows, amp, amp_gram, amp_load = track.point_sampling(s.x0, s.side_index, s._filters[1])
            force_operands, track_mass, layout = track.force_operands, track.mass, s._layout
        else:  # rigid rails: a track without modes, DOFs or forces (of the types of the modal track's)
            S, amp = np.empty((N_WHEELS, 0)), np.empty((6, 0))
            six_rows = rail_rows = np.zeros((3, N_WHEELS), np.int64)
            amp_gram = amp_load = amp
            force_operands, track_mass, layout = _NO_TRACK_FORCES, np.zeros(0), (s.n_vehicle, 0, 0, 0, 0)
        self._weighted = amp_gram, amp_load
        sampling = _Sampling(track.length, np.pi / track.length, six_rows, rail_rows, amp)
        c = system.contact
        self._clamped = np.zeros(1, np.int64)  # clamped curvature ratios counted by the compiled steps
        contact = _Contact(s._compliance, c._data, c._work, c._iwork, self._clamped)
        drive = s._no_drive if s._drive is None else s._drive
        coupled = _Coupled(
            s._geometry, g.head_height, c.spin_moment, s._TR, layout, force_operands, track_mass,
            (veh.gravity, veh.K, s.damping, veh.mass, drive), s._maxwell_operands,
        )  # fmt: skip
        self.operands = _Operands(kinematics, system.excitation.kernel_operands(), sampling, contact, coupled)
        n_fields = len(c.FIELDS)
        self.work = _Work(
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
        self._recording = _Recording(int(stride) if records is not None else 0, int(first), scratch)
        self._block = None  # the samples of one call (_sample_block)

    @staticmethod
    def applies(system):
        """Whether a system's steps compile: the modal track or rigid rails, the multi-point contact
        search and an irregularity with ``kernel_operands`` (the others step in Python)."""
        return (
            (system._sampled_track or type(system.track) is RigidTrack)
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
        stride = self._recording.stride
        block = self._sample_block(n_steps // stride + 1 if stride else 1)
        done, status, stored = _advance(
            n_steps, solver.n, self._schedule, solver.u, solver.v, solver.a, solver.a_prev, self._raw,
            float(s.track.origin) if s._sampled_track else 0.0, self.operands, self._solve, self.work,
            self._recording, block,
        )  # fmt: skip
        s.contact.clamped_curvatures += int(self._clamped[0])
        s.forget_posed()
        if stored:
            samples = {name: values[:stored] for name, values in block._asdict().items()}
            patches = samples.pop("patches")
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
        if self._block is None or self._block.time.size < capacity:
            s = self.system
            P, n_maxwell = s.n_patches, s.n_first_order
            self._block = _Block(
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
        self._schedule = _Schedule(solver.t0, solver.dt, solver.psi, solver.phi, solver.n_second)
        self._solve = _Solver(D, gain, self.held, self.implicit, inverse_mass, stepped_mass, *self._weighted)
        self._solver = solver


_EMPTY = np.empty(0)
# track_forces' operands of a track without modes or sleepers (never called: no track DOFs), of
# the numba types of Track.force_operands, so that the loop compiles once for both (tested); the
# pad reaction Fortran-ordered as the track's, which an empty array cannot be (it is both orders)
_NO_TRACK_FORCES = (
    np.zeros(0, np.int64),
    _EMPTY,
    _EMPTY,
    _EMPTY,
    np.empty((0, 0)),
    np.zeros((0, 4), np.int64),
    _EMPTY,
    np.empty((0, 0)),
    np.zeros((2, 2), order="F"),
    np.empty((0, 0)),
    _EMPTY,
)
