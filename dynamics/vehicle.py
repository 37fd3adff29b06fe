"""Vehicle: one carbody, two bogie frames and four wheelsets joined by linear spring-dampers.

Carbody and frames have lateral, vertical, roll, pitch and yaw DOFs; wheelsets are objects of
:mod:`dynamics.wheelset` (rigid or elastic). Every suspension element is a three-directional
spring-damper between a point of body ``a`` and a point of body ``b`` at its real position
(lateral span, height, semi-wheelbase, bogie-centre distance), so that lateral, roll and yaw couple
as in the real vehicle. With ``G = [T_a, -T_b]`` the map from the DOFs to the relative displacement
of the two points, the element adds ``G.T k G`` to the stiffness and ``G.T c G`` to the damping
(small rotations, linear kinematics; Zhai 2009, chapter 2). Gravity acts in -z.

No body has a longitudinal DOF (as in the study's model), so a pitch of the whole vehicle is not
a mechanism: it stretches the longitudinal springs, whose real counterparts (traction rods, axle
guidance) hold the bodies longitudinally anyway.

Anti-yaw (yaw) dampers, one on each side of each bogie when the set has the keys of
:data:`YAW_DAMPER_KEYS`, are Maxwell elements: a damper in series with its end stiffness
``k_s`` (rubber bushes and the damper's own compliance), acting longitudinally between the frame
and the carbody at ``y = +-half_yaw_damper_span`` and the height of the secondary springs. With
``delta = G q`` the element's elongation and ``e`` the deflection of its series spring, the
force is ``F = k_s e`` and the damper stroke rate ``delta_dot - e_dot`` is the one at which the
damper's force-velocity law gives ``F``:

    e_dot = delta_dot - v_d(k_s e),

``v_d`` the inverse of the piecewise-linear law :func:`damper_force` (damping ``c`` up to the
blow-off force, ``c_2`` beyond). ``e`` is a first-order state of the coupled model; the forces
``-G.T F`` enter the bodies' equations. Its relaxation rate ``k_s / c`` bounds the time step of
an explicit scheme (:meth:`Vehicle.maxwell_time_step_bound`).

Positions: x forward from the carbody centre, y to the left, z up from the top of the rail.
Wheelsets are numbered 1-4 from the front: wheelsets 1, 2 in the front bogie (frame 1).

References
----------
Zhai (2009), chapter 2 (suspension forces; wheelset gyroscopic moments I_y Omega); yaw damper
values of the generic passenger car of Math. Probl. Eng. 2019, Art. 7163732, Table 2 (series
stiffness, damping, blow-off).
"""

from dataclasses import dataclass

import numba
import numpy as np

from dynamics.wheelset import RigidWheelset

GRAVITY = 9.81  # m s-2

#: Wheelsets of the vehicle, numbered 1 ... N_WHEELSETS from the front, two per bogie.
N_WHEELSETS = 4

BODY_DOF_NAMES = ("lateral", "vertical", "roll", "pitch", "yaw")

VEHICLE_KEYS = (
    "carbody_mass",
    "carbody_roll_inertia",
    "carbody_pitch_inertia",
    "carbody_yaw_inertia",
    "frame_mass",
    "frame_roll_inertia",
    "frame_pitch_inertia",
    "frame_yaw_inertia",
    "wheelset_mass",
    "wheelset_roll_inertia",
    "wheelset_spin_inertia",
    "wheelset_yaw_inertia",
    "primary_stiffness_longitudinal",
    "primary_stiffness_lateral",
    "primary_stiffness_vertical",
    "primary_damping_longitudinal",
    "primary_damping_lateral",
    "primary_damping_vertical",
    "secondary_stiffness_longitudinal",
    "secondary_stiffness_lateral",
    "secondary_stiffness_vertical",
    "secondary_damping_longitudinal",
    "secondary_damping_lateral",
    "secondary_damping_vertical",
    "half_bogie_centre_distance",
    "half_wheelbase",
    "half_primary_spring_span",
    "half_secondary_spring_span",
    "carbody_cog_above_secondary",
    "secondary_above_frame_cog",
    "frame_cog_above_axle",
    "primary_spring_above_axle",
)

#: Keys of the yaw dampers (Maxwell elements); a set has all of them or none.
YAW_DAMPER_KEYS = (
    "yaw_damper_series_stiffness",
    "yaw_damper_damping",
    "yaw_damper_blowoff_force",
    "yaw_damper_blowoff_damping",
    "half_yaw_damper_span",
)

#: Gyroscopic models of the spinning wheelsets (:meth:`Vehicle.gyroscopic_matrix`).
GYROSCOPIC_OPTIONS = ("none", "rigid", "rigid_and_elastic")


def rigid_body_point_transform(offset):
    """``T`` (3 x 5) of a point at ``offset = (rx, ry, rz)`` [m] of a body with DOFs
    (lateral, vertical, roll, pitch, yaw): ``d = u + theta x r``."""
    rx, ry, rz = offset
    return np.array(
        [
            [0.0, 0.0, 0.0, rz, -ry],
            [1.0, 0.0, -rz, 0.0, rx],
            [0.0, 1.0, ry, -rx, 0.0],
        ]
    )


def damper_force(velocity, damping, blowoff_force, blowoff_damping):
    """Force [N] of a damper with a blow-off at stroke rate ``velocity`` [m s-1].

    ``F = c v`` up to ``|F| = F_0`` (``|v| <= v_0 = F_0 / c``), ``F = sign(v) (F_0 + c_2 (|v| - v_0))``
    beyond: ``damping`` c and ``blowoff_damping`` c_2 [N s m-1], ``blowoff_force`` F_0 [N].
    """
    v = np.asarray(velocity, dtype=float)
    v0 = blowoff_force / damping
    return np.where(np.abs(v) <= v0, damping * v, np.sign(v) * (blowoff_force + blowoff_damping * (np.abs(v) - v0)))


def damper_velocity(force, damping, blowoff_force, blowoff_damping):
    """Stroke rate [m s-1] at which :func:`damper_force` gives ``force`` [N] (its inverse), of
    arrays that broadcast (:func:`_stroke_rate` of each)."""
    values = (force, damping, blowoff_force, blowoff_damping)
    arrays = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in values))
    out = np.empty(arrays[0].shape)
    _stroke_rates(*(np.ravel(a) for a in arrays), out.reshape(-1))
    return out


@numba.njit(cache=True)
def _stroke_rate(F, c, F0, c2):
    """Stroke rate of one damper under force ``F``: ``F / c`` up to the blow-off force ``F0``, beyond
    it ``sign(F) (F0 / c + (|F| - F0) / c2)``."""
    if abs(F) <= F0:
        return F / c
    return np.sign(F) * (F0 / c + (abs(F) - F0) / c2)


@numba.njit(cache=True)
def _stroke_rates(F, c, F0, c2, out):
    """:func:`_stroke_rate` of each element into ``out``."""
    for i in range(out.size):
        out[i] = _stroke_rate(F[i], c[i], F0[i], c2[i])


@numba.njit(cache=True)
def _maxwell_terms(G, series_stiffness, damping, blowoff_force, blowoff_damping, velocity, deflection, load, rate):
    """The Maxwell elements' generalised force on the bodies, ``-G^T k_s e``, added into ``load``
    (n_dof,) and their rates ``e_dot = G q_dot - v_d(k_s e)`` into ``rate`` (elements,), in one pass
    (:meth:`Vehicle.maxwell_rates`, :func:`damper_velocity`)."""
    for m in range(G.shape[0]):
        F = series_stiffness[m] * deflection[m]
        stroke = _stroke_rate(F, damping[m], blowoff_force[m], blowoff_damping[m])
        value = 0.0
        for i in range(G.shape[1]):
            value += G[m, i] * velocity[i]
            load[i] -= G[m, i] * F
        rate[m] = value - stroke


def maxwell_complex_stiffness(omega, series_stiffness, damping):
    """Complex stiffness ``k_s c i omega / (k_s + c i omega)`` [N m-1] of a linear Maxwell element
    (spring ``k_s`` [N m-1] in series with a damper ``c`` [N s m-1]) at ``omega`` [rad s-1]."""
    iw = 1j * np.asarray(omega, dtype=float)
    return series_stiffness * damping * iw / (series_stiffness + damping * iw)


@dataclass(frozen=True)
class MaxwellDamper:
    """Damper in series with its end stiffness between ``offset_a`` of body ``a`` and ``offset_b`` of ``b``.

    Acts along the vehicle axis ``axis`` (0 longitudinal, 1 lateral, 2 vertical): series
    stiffness [N m-1], damping, blow-off damping [N s m-1] and blow-off force [N] as in
    :func:`damper_force`.
    """

    name: str
    body_a: str
    offset_a: tuple
    body_b: str
    offset_b: tuple
    axis: int
    series_stiffness: float
    damping: float
    blowoff_force: float
    blowoff_damping: float


def _check_yaw_damper_values(p):
    present = [k for k in YAW_DAMPER_KEYS if k in p]
    if present and len(present) < len(YAW_DAMPER_KEYS):
        missing = [k for k in YAW_DAMPER_KEYS if k not in p]
        raise KeyError(f"vehicle parameters: yaw dampers need all of {list(YAW_DAMPER_KEYS)}; missing {missing}")
    for key in present:
        if not (np.isfinite(p[key]) and p[key] > 0):
            raise ValueError(f"vehicle parameters: '{key}' must be a positive number, got {p[key]!r}")
    return bool(present)


@dataclass(frozen=True)
class SpringDamper:
    """Three-directional spring-damper between point ``offset_a`` of body ``a`` and ``offset_b`` of ``b``.

    ``stiffness`` and ``damping`` are (kx, ky, kz) [N/m] and (cx, cy, cz) [N s/m].
    """

    name: str
    body_a: str
    offset_a: tuple
    body_b: str
    offset_b: tuple
    stiffness: tuple
    damping: tuple


class Vehicle:
    """Linear vehicle model: DOF layout, diagonal mass, suspension K and C, gravity load.

    Parameters
    ----------
    values : dict
        Parameter values by the names of :data:`VEHICLE_KEYS` (SI units).
    nominal_radius : float [m]
        Height of the axle centres above the rail top.
    wheelsets : sequence of four wheelset objects, optional
        Default: :class:`dynamics.wheelset.RigidWheelset` from ``values``.
    """

    def __init__(self, values, nominal_radius, wheelsets=None):
        missing = [k for k in VEHICLE_KEYS if k not in values]
        if missing:
            raise KeyError(f"vehicle parameters: missing {missing}")
        p = values
        if wheelsets is None:
            wheelsets = [
                RigidWheelset(
                    p["wheelset_mass"],
                    p["wheelset_roll_inertia"],
                    p["wheelset_spin_inertia"],
                    p["wheelset_yaw_inertia"],
                )
                for _ in range(N_WHEELSETS)
            ]
        self.wheelsets = list(wheelsets)
        z_axle = nominal_radius
        z_frame = z_axle + p["frame_cog_above_axle"]
        z_secondary = z_frame + p["secondary_above_frame_cog"]
        z_carbody = z_secondary + p["carbody_cog_above_secondary"]
        z_primary = z_axle + p["primary_spring_above_axle"]
        lc, lt = p["half_bogie_centre_distance"], p["half_wheelbase"]

        # body name -> (x, z) of its reference point; DOF slices
        self.position = {"carbody": (0.0, z_carbody), "frame_1": (lc, z_frame), "frame_2": (-lc, z_frame)}
        wheelset_x = [lc + lt, lc - lt, -lc + lt, -lc - lt]
        for i, x in enumerate(wheelset_x):
            self.position[f"wheelset_{i + 1}"] = (x, z_axle)
        self.slices, self.dof_names, mass, start = {}, [], [], 0
        bodies = {
            "carbody": ("carbody", len(BODY_DOF_NAMES)),
            "frame_1": ("frame", len(BODY_DOF_NAMES)),
            "frame_2": ("frame", len(BODY_DOF_NAMES)),
        }
        for name, (kind, n) in bodies.items():
            self.slices[name] = slice(start, start + n)
            self.dof_names += [f"{name}.{d}" for d in BODY_DOF_NAMES]
            mass += [
                p[f"{kind}_mass"],
                p[f"{kind}_mass"],
                p[f"{kind}_roll_inertia"],
                p[f"{kind}_pitch_inertia"],
                p[f"{kind}_yaw_inertia"],
            ]
            start += n
        for i, ws in enumerate(self.wheelsets):
            name = f"wheelset_{i + 1}"
            self.slices[name] = slice(start, start + ws.n_dof)
            self.dof_names += [f"{name}.{d}" for d in ws.dof_names]
            mass += list(ws.mass)
            start += ws.n_dof
        self.n_dof = start
        self.mass = np.asarray(mass, dtype=float)

        self.elements = []
        for i in range(N_WHEELSETS):
            frame = f"frame_{1 if i < 2 else 2}"
            x_ws, _ = self.position[f"wheelset_{i + 1}"]
            x_fr, _ = self.position[frame]
            for side, sign in (("left", 1.0), ("right", -1.0)):
                y = sign * p["half_primary_spring_span"]
                self.elements.append(
                    SpringDamper(
                        f"primary_{i + 1}_{side}",
                        f"wheelset_{i + 1}",
                        (0.0, y, z_primary - z_axle),
                        frame,
                        (x_ws - x_fr, y, z_primary - z_frame),
                        (
                            p["primary_stiffness_longitudinal"],
                            p["primary_stiffness_lateral"],
                            p["primary_stiffness_vertical"],
                        ),
                        (
                            p["primary_damping_longitudinal"],
                            p["primary_damping_lateral"],
                            p["primary_damping_vertical"],
                        ),
                    )
                )
        for frame in ("frame_1", "frame_2"):
            x_fr, _ = self.position[frame]
            for side, sign in (("left", 1.0), ("right", -1.0)):
                y = sign * p["half_secondary_spring_span"]
                self.elements.append(
                    SpringDamper(
                        f"secondary_{frame[-1]}_{side}",
                        frame,
                        (0.0, y, z_secondary - z_frame),
                        "carbody",
                        (x_fr, y, z_secondary - z_carbody),
                        (
                            p["secondary_stiffness_longitudinal"],
                            p["secondary_stiffness_lateral"],
                            p["secondary_stiffness_vertical"],
                        ),
                        (
                            p["secondary_damping_longitudinal"],
                            p["secondary_damping_lateral"],
                            p["secondary_damping_vertical"],
                        ),
                    )
                )
        self.yaw_dampers = []
        if _check_yaw_damper_values(p):
            for frame in ("frame_1", "frame_2"):
                x_fr, _ = self.position[frame]
                for side, sign in (("left", 1.0), ("right", -1.0)):
                    y = sign * p["half_yaw_damper_span"]
                    self.yaw_dampers.append(
                        MaxwellDamper(
                            f"yaw_damper_{frame[-1]}_{side}",
                            frame,
                            (0.0, y, z_secondary - z_frame),
                            "carbody",
                            (x_fr, y, z_secondary - z_carbody),
                            0,
                            p["yaw_damper_series_stiffness"],
                            p["yaw_damper_damping"],
                            p["yaw_damper_blowoff_force"],
                            p["yaw_damper_blowoff_damping"],
                        )
                    )
        self.n_maxwell = len(self.yaw_dampers)
        self.maxwell_G = np.array(
            [
                (self.point_transform(e.body_a, e.offset_a) - self.point_transform(e.body_b, e.offset_b))[e.axis]
                for e in self.yaw_dampers
            ]
        ).reshape(self.n_maxwell, self.n_dof)
        for name in ("series_stiffness", "damping", "blowoff_force", "blowoff_damping"):
            setattr(self, f"maxwell_{name}", np.array([getattr(e, name) for e in self.yaw_dampers], dtype=float))
        self.K, self.C = self._assemble()
        self.gravity = np.zeros(self.n_dof)
        for name in self.position:
            vertical = self.slices[name].start + 1  # lateral, vertical, ... for every body
            self.gravity[vertical] = -self.mass[vertical] * GRAVITY

    def point_transform(self, body, offset):
        """Global ``G`` (3 x n_dof): displacement of the point at ``offset`` from ``body``'s reference."""
        G = np.zeros((3, self.n_dof))
        if body.startswith("wheelset_"):
            ws = self.wheelsets[int(body.split("_")[1]) - 1]
            G[:, self.slices[body]] = ws.point_transform(offset, spinning=False)
        else:
            G[:, self.slices[body]] = rigid_body_point_transform(offset)
        return G

    def _assemble(self):
        K = np.zeros((self.n_dof, self.n_dof))
        C = np.zeros((self.n_dof, self.n_dof))
        for ws_index, ws in enumerate(self.wheelsets):
            s = self.slices[f"wheelset_{ws_index + 1}"]
            K[s, s] += ws.stiffness
            C[s, s] += ws.damping
        for e in self.elements:
            G = self.point_transform(e.body_a, e.offset_a) - self.point_transform(e.body_b, e.offset_b)
            K += G.T @ np.diag(e.stiffness) @ G
            C += G.T @ np.diag(e.damping) @ G
        return K, C

    def maxwell_forces(self, deflection):
        """Forces ``k_s e`` [N] of the Maxwell elements from their series-spring deflections [m]."""
        return self.maxwell_series_stiffness * deflection

    def maxwell_rates(self, velocity, deflection):
        """``e_dot = G q_dot - v_d(k_s e)`` [m s-1] of the Maxwell elements (module docstring)."""
        F = self.maxwell_forces(deflection)
        stroke = damper_velocity(F, self.maxwell_damping, self.maxwell_blowoff_force, self.maxwell_blowoff_damping)
        return self.maxwell_G @ velocity - stroke

    def maxwell_terms(self, velocity, deflection, load, rate):
        """:meth:`maxwell_rates` into ``rate`` and the elements' generalised force on the bodies,
        ``-G^T k_s e``, *added* into ``load`` (n_dof,), in one compiled pass (:func:`_maxwell_terms`)."""
        _maxwell_terms(
            self.maxwell_G,
            self.maxwell_series_stiffness,
            self.maxwell_damping,
            self.maxwell_blowoff_force,
            self.maxwell_blowoff_damping,
            velocity,
            deflection,
            load,
            rate,
        )

    def maxwell_time_step_bound(self):
        """Largest stable step [s] of the Maxwell states under the two-step Adams-Bashforth update
        of Zhai's velocities: ``dt < c / k_s`` with the lowest branch damping (``inf`` without)."""
        if not self.n_maxwell:
            return np.inf
        c = np.minimum(self.maxwell_damping, self.maxwell_blowoff_damping)
        return float(np.min(c / self.maxwell_series_stiffness))

    def gyroscopic_matrix(self, spin_rate, model="rigid"):
        """Gyroscopic matrix ``G`` (n_dof x n_dof) [N m s rad-1] of the wheelsets spinning at ``spin_rate``.

        The angular momentum ``I_y Omega a_y`` of a wheelset about its rolled and yawed axle
        ``a_y = (-yaw, 1, roll)`` changes at ``I_y Omega (-yaw_dot, 0, roll_dot)``, so the roll and
        yaw equations read ``I_x roll'' - I_y Omega yaw' = M_x``, ``I_z yaw'' + I_y Omega roll' = M_z``:
        ``G`` is skew-symmetric (``v.T G v = 0``: no work) and enters as ``M a + (C + G) v + K q = f``.
        ``model``: ``"none"`` (zero), ``"rigid"`` (the rigid-body roll/yaw coupling of every
        wheelset, elastic ones included), ``"rigid_and_elastic"`` (that, plus ``Omega`` times each
        elastic wheelset's ``gyroscopic_coefficients``: its bending modes' coupling with each other
        and with the rigid roll and yaw, :mod:`dynamics.gyroscopic`).

        References
        ----------
        Zhai (2009), wheelset equations of motion (terms I_wy V / R0).
        """
        if model not in GYROSCOPIC_OPTIONS:
            raise ValueError(f"gyroscopic: expected one of {list(GYROSCOPIC_OPTIONS)}, got {model!r}")
        G = np.zeros((self.n_dof, self.n_dof))
        if model == "none":
            return G
        for i, ws in enumerate(self.wheelsets):
            name = f"wheelset_{i + 1}"
            roll, yaw, spin = (self.dof(f"{name}.{d}") for d in ("roll", "yaw", "spin"))
            h = self.mass[spin] * spin_rate
            G[roll, yaw] -= h
            G[yaw, roll] += h
            if model == "rigid_and_elastic":
                if ws.gyroscopic_coefficients is None:
                    raise ValueError(
                        f"gyroscopic: 'rigid_and_elastic' needs the gyroscopic coefficients of the elastic modes of "
                        f"{name} (ElasticWheelset(gyroscopic_coefficients=...), from "
                        "dynamics.gyroscopic.gyroscopic_coefficients); use 'rigid' or 'none'"
                    )
                s = self.slices[name]
                G[s, s] += spin_rate * ws.gyroscopic_coefficients
        return G

    def total_mass(self):
        """Mass of all bodies [kg]."""
        return sum(self.mass[self.slices[name].start] for name in self.position)

    def dof(self, name):
        """Index of the DOF called ``name`` (e.g. ``"frame_1.roll"``)."""
        return self.dof_names.index(name)
