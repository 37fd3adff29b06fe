"""Linear stability of the vehicle on a perfect track: eigenvalues against speed, critical speed.

The coupled model of :mod:`dynamics.system` (rigid wheelsets, no irregularity) on rails that are
rigid and immovable (``rails="rigid"``, :class:`dynamics.track.RigidTrack`) or laterally
flexible (``rails="flexible"``: the lumped rails of :mod:`dynamics.track.lumped`, the ballasted
track's lateral and roll point stiffness, damping and mass under each wheelset, rigid
vertically) is linearised about its steady centred rolling
(:meth:`CoupledSystem.static_equilibrium`) by central differences of its acceleration function,
so the linear model is the time-domain model's own tangent: contact geometry at the centred
position (rolling-radius difference and contact-angle slopes of the tabulated profile pair, i.e.
the tangent conicity there, and the gravitational stiffness), Kalker's creep coefficients of the
static loads (Shen-Hedrick-Elkins at the steady spin creepage), suspension, yaw dampers (Maxwell
states), gyroscopic terms and the rails. With the state ``x = (q, q_dot, e)`` (displacements and
velocities of the vehicle and rails, Maxwell series-spring deflections), ``x_dot = A x`` and each
eigenvalue ``s = -zeta omega_n + i omega_d`` is a mode of frequency ``omega_d / 2 pi`` and damping
ratio ``zeta = -Re(s) / |s|``.

A mode is lateral when more than half of its kinetic energy ``sum_j m_j |q_j|^2`` lies in the
lateral, roll and yaw DOFs (the rails' DOFs are all lateral); it is named after what carries
most of that energy: ``carbody hunting`` (the carbody), ``rail lateral`` (the rails),
``wheelset roll`` (the wheelsets' roll, on the vertical contact stiffness: a mode of a few
hundred Hz) or ``bogie hunting`` (frames and wheelsets otherwise). The linear critical speed is
the lowest speed at which the least-damped lateral mode's damping ratio falls to zero (bracketed
on the speed list, then located by Brent's method).

The tangent holds for motion that stays within the contact geometry's first jump of the contact
point: for the S1002/UIC60 1:40 pair of the pipeline about 0.25 mm (equivalent conicity 0.11
at 0.2 mm amplitude, 0.78 at 0.3 mm, 0.19 at 3 mm); larger motion is the nonlinear model's.

Nonlinear stability: every wheelset released off centre on a rigid, perfect track with the
configured contact (:func:`offset_response`), at each speed and offset (:func:`offset_sweep`); a
run ends in a sustained limit cycle or decays (:func:`limit_cycle`, with an amplitude floor), and
the lowest speed with a sustained cycle is the nonlinear critical speed of the list. The
equivalent conicity against amplitude (:func:`equivalent_conicity_curve`, harmonic
linearisation) shows why the two critical speeds differ: it jumps from the tangent value to about
seven times that at the contact-point jump, so small-amplitude limit cycles exist below the linear
critical speed (subcritical hunting). Rule compute_nonlinear_stability and
``benchmarks/bench_stability.py`` run these.

References
----------
Wickens (2003), Fundamentals of Rail Vehicle Dynamics, chapters 2-4 (linear hunting stability);
Zhai (2009), chapter 2 (vehicle equations); Kalker (1990) (creep coefficients).
"""

from dataclasses import dataclass

import numpy as np
import scipy.optimize
import xarray as xr

from dynamics.contact.geometry import equivalent_conicity, track_wheelset_contact
from dynamics.excitation import HarmonicIrregularity
from dynamics.integrate import integrate
from dynamics.system import CoupledSystem
from dynamics.track import RigidTrack, lumped_rails
from dynamics.vehicle import YAW_DAMPER_KEYS, Vehicle

#: DOF kinds of the lateral plane; the rest (vertical, pitch, spin) are the vertical plane.
LATERAL_DOFS = ("lateral", "roll", "yaw")
#: Bodies of the participation; "rails": the track's DOFs (all lateral-plane in the lumped rails).
BODIES = ("carbody", "frame_1", "frame_2", "wheelset_1", "wheelset_2", "wheelset_3", "wheelset_4", "rails")
#: Rail models of the linear analysis (module docstring).
RAILS = ("rigid", "flexible")
DIFFERENCE_STEP = 1.0e-7  # [m, rad, m s-1, rad s-1] central-difference step of the Jacobian


def check_speeds(speeds, key="stability.speeds_kmh"):
    """Speeds as a float array, refused (naming ``key``) unless non-empty, positive and increasing."""
    v = np.asarray(speeds, dtype=float)
    if v.ndim != 1 or v.size == 0:
        raise ValueError(f"{key}: expected a non-empty list of speeds, got {speeds!r}")
    if not (np.all(np.isfinite(v)) and np.all(v > 0)):
        raise ValueError(f"{key}: every speed must be a positive number, got {speeds!r}")
    if np.any(np.diff(v) <= 0):
        raise ValueError(f"{key}: speeds must be strictly increasing, got {speeds!r}")
    return v


def rail_model(rails, track_values=None):
    """Track stand-in of ``rails`` (:data:`RAILS`): :class:`RigidTrack`, or the lumped rails of
    the ballasted track with ``track_values`` (:func:`dynamics.track.lumped.lumped_rails`)."""
    if rails not in RAILS:
        raise ValueError(f"rails: expected one of {list(RAILS)}, got {rails!r}")
    if rails == "rigid":
        return RigidTrack()
    if track_values is None:
        raise ValueError("rails: 'flexible' needs the track parameters (track_values)")
    return lumped_rails(track_values)


def perfect_track_system(vehicle, contact, geometry, speed, *, gyroscopic="rigid", track=None):
    """The vehicle on a perfect track at ``speed`` [m s-1] (a :class:`CoupledSystem`): ``track``
    a stand-in of :func:`rail_model` (default rigid)."""
    return CoupledSystem(
        vehicle,
        RigidTrack() if track is None else track,
        contact,
        HarmonicIrregularity(1.0, 0.0),
        geometry,
        speed=speed,
        start=0.0,
        gyroscopic=gyroscopic,
    )


def state_matrix(system, u0, v0, step=DIFFERENCE_STEP):
    """``A`` of ``x_dot = A (x - x0)`` about the steady state ``(u0, v0)`` of a perfect-track system.

    ``x = (q, q_dot, e)``: the ``n`` mechanical DOFs (vehicle, then track), their velocities and
    the ``m`` Maxwell states (module docstring); ``A`` is (2n + m) square, from central
    differences of ``system.acceleration`` with ``step``.
    """
    n, m = system.n_vehicle + system.track.n_dof, system.n_first_order
    x0 = np.concatenate([u0[:n], v0[:n], v0[n : n + m]])

    def rate(x):
        u, v = u0.copy(), v0.copy()
        u[:n], v[:n], v[n : n + m] = x[:n], x[n : 2 * n], x[2 * n :]
        a = system.acceleration(0.0, u, v)
        return np.concatenate([x[n : 2 * n], a[:n], a[n : n + m]])

    A = np.empty((x0.size, x0.size))
    for j in range(x0.size):
        dx = np.zeros_like(x0)
        dx[j] = step
        A[:, j] = (rate(x0 + dx) - rate(x0 - dx)) / (2 * step)
    return A


@dataclass(frozen=True)
class Modes:
    """Eigenvalues of a state matrix, one per mode (``Im(s) >= 0``), sorted by frequency.

    Attributes
    ----------
    eigenvalue : ndarray, complex [s-1]
    frequency : ndarray [Hz], damped frequency ``Im(s) / 2 pi``
    damping_ratio : ndarray [1], ``-Re(s) / |s|``
    participation : ndarray (mode, body) [1]
        Share of the mode's kinetic energy in the lateral-plane DOFs of each body of :data:`BODIES`.
    lateral_share : ndarray [1], share of the kinetic energy in the lateral-plane DOFs
    roll_share : ndarray [1], share of the kinetic energy in the wheelsets' roll
    shape : ndarray (mode, n) complex, displacement part of the eigenvector
    vector : ndarray (mode, 2n + m) complex, the whole eigenvector
    """

    eigenvalue: np.ndarray
    frequency: np.ndarray
    damping_ratio: np.ndarray
    participation: np.ndarray
    lateral_share: np.ndarray
    roll_share: np.ndarray
    shape: np.ndarray
    vector: np.ndarray

    def is_lateral(self):
        """Lateral modes (more than half of the kinetic energy in lateral, roll and yaw)."""
        return self.lateral_share > 0.5

    def kind(self, k):
        """Name of mode ``k`` (module docstring): ``"carbody hunting"``, ``"rail lateral"``,
        ``"wheelset roll"``, ``"bogie hunting"``, or ``"vertical"`` for a mode that is not lateral."""
        if not self.is_lateral()[k]:
            return "vertical"
        if self.participation[k, 0] > 0.5 * self.lateral_share[k]:
            return "carbody hunting"
        if self.participation[k, BODIES.index("rails")] > 0.5 * self.lateral_share[k]:
            return "rail lateral"
        if self.roll_share[k] > 0.5 * self.lateral_share[k]:
            return "wheelset roll"
        return "bogie hunting"


def modes(A, system, *, zero_tolerance=1e-6):
    """Modes of the state matrix ``A`` of :func:`state_matrix` of ``system`` (:class:`Modes`).

    Eigenvalues with ``|s| < zero_tolerance`` [s-1] (the cyclic spin angles) are dropped.
    """
    n_track = system.track.n_dof
    names = system.vehicle.dof_names + [f"rails.{i}" for i in range(n_track)]
    mass = system.mass[: system.n_vehicle + n_track]
    n = mass.size
    s, X = np.linalg.eig(A)
    keep = (s.imag >= 0) & (np.abs(s) > zero_tolerance)
    s, X = s[keep], X[:, keep]
    order = np.lexsort((s.real, s.imag))
    s, X = s[order], X[:, order]
    q = X[:n].T
    energy = mass * np.abs(q) ** 2
    total = energy.sum(axis=1)
    total[total == 0] = 1.0
    body = np.array([name.split(".")[0] for name in names])
    lateral = np.array([name.split(".")[1] in LATERAL_DOFS for name in system.vehicle.dof_names] + [True] * n_track)
    wheelset_roll = np.array([n.startswith("wheelset_") and n.endswith(".roll") for n in names])
    participation = np.stack([(energy[:, lateral & (body == b)]).sum(axis=1) / total for b in BODIES], axis=1)
    return Modes(
        eigenvalue=s,
        frequency=s.imag / (2 * np.pi),
        damping_ratio=-s.real / np.abs(s),
        participation=participation,
        lateral_share=energy[:, lateral].sum(axis=1) / total,
        roll_share=energy[:, wheelset_roll].sum(axis=1) / total,
        shape=q,
        vector=X.T,
    )


def linear_modes(vehicle, contact, geometry, speed, *, gyroscopic="rigid", track=None):
    """Modes of the vehicle at ``speed`` [m s-1] on a perfect track (``track``: a stand-in of
    :func:`rail_model`, default rigid); also the system and steady state."""
    system = perfect_track_system(vehicle, contact, geometry, speed, gyroscopic=gyroscopic, track=track)
    u0, v0, _ = system.static_equilibrium()
    return modes(state_matrix(system, u0, v0), system), system, (u0, v0)


def least_damped_lateral(m):
    """Index of the least-damped lateral mode of :class:`Modes` ``m``."""
    lateral = np.flatnonzero(m.is_lateral())
    if lateral.size == 0:
        raise ValueError("no lateral mode found")
    return int(lateral[np.argmin(m.damping_ratio[lateral])])


@dataclass(frozen=True)
class CriticalSpeed:
    """Result of :func:`critical_speed`.

    Attributes
    ----------
    speed : float [m s-1], or nan when every speed of the list is stable
    mode_kind : str, name of the mode that loses stability (``""`` if none)
    frequency : float [Hz], its frequency at the critical speed (nan if none)
    """

    speed: float
    mode_kind: str
    frequency: float


def critical_speed(vehicle, contact, geometry, speeds, minimum_damping, *, gyroscopic="rigid", track=None, xtol=0.05):
    """Lowest speed [m s-1] at which the least-damped lateral mode's damping ratio crosses zero.

    ``speeds`` [m s-1] and ``minimum_damping`` (the least lateral damping ratio at each, from
    :func:`least_damped_lateral`) bracket the first sign change; Brent's method locates it to
    ``xtol`` [m s-1]. Unstable at the first speed: that speed is returned. ``track`` as for
    :func:`linear_modes`.
    """
    zeta = np.asarray(minimum_damping, dtype=float)
    below = np.flatnonzero(zeta <= 0)
    if below.size == 0:
        return CriticalSpeed(np.nan, "", np.nan)

    def least(V):
        m, _, _ = linear_modes(vehicle, contact, geometry, V, gyroscopic=gyroscopic, track=track)
        return m, least_damped_lateral(m)

    def least_damping(V):
        m, k = least(V)
        return m.damping_ratio[k]

    i = below[0]
    V = float(speeds[0]) if i == 0 else scipy.optimize.brentq(least_damping, speeds[i - 1], speeds[i], xtol=xtol)
    m, k = least(V)
    return CriticalSpeed(float(V), m.kind(k), float(m.frequency[k]))


def centred_conicity(contact, eta0, step=1.0e-6):
    """Tangent conicity ``d r / d y`` [1] of the tabulated contact at the centred wheel position ``eta0`` [m].

    For a symmetric pair the rolling-radius difference of the wheelset is ``2 (dr/dy) y`` to first
    order, so this is the conicity of the linear model (central difference over ``+-step``).
    """
    pose = dict(wheel_vertical=0.0, wheel_roll=0.0, rail_lateral=0.0, rail_vertical=0.0, rail_roll=0.0)
    r = [float(contact.evaluate(eta0 + d, **pose)["rolling_radius"]) for d in (step, -step)]
    return (r[0] - r[1]) / (2 * step)


class ConicityContact:
    """A contact model whose wheelset has the conicity ``conicity`` [1] at the centred position.

    The rolling radius of ``contact`` gets ``(conicity - tangent) (y - eta0)``, with ``y`` the
    wheel's lateral position relative to its rail, ``eta0`` [m] the centred one and ``tangent``
    the model's own conicity there (:func:`centred_conicity`); every other contact quantity is the
    model's. Linearised at the centred position, the vehicle then runs on the equivalent
    conicity ``conicity``: the quasi-linear (describing-function) stability analysis, in which
    the critical speed at ``lambda_eq(A)`` is the speed of a limit cycle of amplitude ``A`` of
    the nonlinear profile pair (Wickens 2003, key ``wickens2003``: equivalent linearisation of the
    wheel/rail geometry; EN 15302, key ``en15302``: the equivalent conicity).

    Only conicities at or above the model's own are accepted: the contact-angle and roll terms
    stay those of the profiles, which a smaller conicity does not match (measured: a divergent
    carbody mode at 0.05 and 0.09 on the lumped flexible rails, none at 0.107 or above); the
    equivalent conicity of a profile pair does not fall below its tangent value anyway.
    """

    def __init__(self, contact, conicity, eta0):
        self.tangent = centred_conicity(contact, eta0)
        if not (np.isfinite(conicity) and conicity >= self.tangent * (1 - 1e-9)):
            raise ValueError(
                f"conicity: expected a number at or above the contact's own conicity {self.tangent:.4g}, "
                f"got {conicity!r}"
            )
        self._contact, self.conicity, self.eta0 = contact, float(conicity), float(eta0)

    def __getattr__(self, name):
        """Everything else (``FIELDS``, ``spin_moment``, ``max_patches``) is the model's."""
        if name == "_contact":  # not yet set: no recursion
            raise AttributeError(name)
        return getattr(self._contact, name)

    def _radius_change(self, wheel_lateral, rail_lateral):
        """``(conicity - tangent) (y - eta0)`` [m] of the class docstring."""
        y = np.asarray(wheel_lateral, dtype=float) - np.asarray(rail_lateral, dtype=float) - self.eta0
        return (self.conicity - self.tangent) * y

    def evaluate(
        self, wheel_lateral, wheel_vertical, wheel_roll, rail_lateral, rail_vertical, rail_roll, compliance=None
    ):
        """The model's contact state (``evaluate``) with the rolling radius of the class docstring."""
        c = self._contact.evaluate(
            wheel_lateral, wheel_vertical, wheel_roll, rail_lateral, rail_vertical, rail_roll, compliance=compliance
        )
        c["rolling_radius"] = c["rolling_radius"] + self._radius_change(wheel_lateral, rail_lateral)
        return c

    def evaluate_poses(self, pose, compliance):
        """The model's ``evaluate_poses`` (rows ``FIELDS``, then wheels, patches) with the rolling
        radius of the class docstring."""
        out = self._contact.evaluate_poses(pose, compliance)
        out[self._contact.FIELDS.index("rolling_radius")] += self._radius_change(pose[0], pose[3])[:, None]
        return out


def quasi_linear_critical_speeds(
    vehicle, contact, eta0, geometry, conicities, speeds, *, gyroscopic="rigid", track=None
):
    """Critical speed [m s-1] (:func:`critical_speed`) of the vehicle at each equivalent conicity
    of ``conicities`` [1] (:class:`ConicityContact` on the table model ``contact`` centred at
    ``eta0`` [m]), bracketed on ``speeds`` [m s-1], taken in turn up to the first unstable one;
    NaN where every speed is stable. Also the name and frequency [Hz] of the mode that loses
    stability."""
    speeds = check_speeds(speeds, key="speeds")
    out = []
    for conicity in np.asarray(conicities, dtype=float):
        quasi = ConicityContact(contact, conicity, eta0)
        zeta = []  # up to the first unstable speed: the lowest crossing is all critical_speed reads
        for V in speeds:
            m = linear_modes(vehicle, quasi, geometry, V, gyroscopic=gyroscopic, track=track)[0]
            zeta.append(m.damping_ratio[least_damped_lateral(m)])
            if zeta[-1] <= 0:
                break
        kept = speeds[: len(zeta)]
        out.append(critical_speed(vehicle, quasi, geometry, kept, zeta, gyroscopic=gyroscopic, track=track))
    return out


def speed_sweep(vehicle, contact, geometry, speeds, *, gyroscopic="rigid", track=None):
    """:class:`Modes` at each of ``speeds`` [m s-1] and the least lateral damping ratio at each
    (``track`` as for :func:`linear_modes`)."""
    result = [linear_modes(vehicle, contact, geometry, V, gyroscopic=gyroscopic, track=track)[0] for V in speeds]
    return result, np.array([m.damping_ratio[least_damped_lateral(m)] for m in result])


#: Model variants of :func:`stability_dataset`: (name, yaw dampers kept, gyroscopic model; None: as configured).
VARIANTS = (
    ("configured", True, None),
    ("without yaw dampers", False, None),
    ("without gyroscopic terms", True, "none"),
    ("without yaw dampers and gyroscopic terms", False, "none"),
)


def stability_dataset(
    values, nominal_radius, contact, geometry, speeds, *, gyroscopic="rigid", rails="rigid", track_values=None
):
    """Eigenvalue analysis against speed as an ``xr.Dataset`` (no provenance).

    Dimensions ``speed`` x ``mode`` (modes of one speed sorted by frequency, padded with NaN),
    ``body`` (:data:`BODIES`) and ``variant`` (:data:`VARIANTS`: the critical speed of the vehicle
    as configured, and without its yaw dampers and/or gyroscopic terms).

    Parameters
    ----------
    values : mapping, vehicle parameters (:data:`dynamics.vehicle.VEHICLE_KEYS`, yaw dampers optional)
    nominal_radius : float [m]
    contact : WheelRailContact, geometry : RailGeometry
    speeds : array [m s-1], checked by :func:`check_speeds`
    gyroscopic : {"rigid", "none"}
    rails : {"rigid", "flexible"}, :func:`rail_model`
    track_values : mapping, track parameters (``rails="flexible"``)
    """
    speeds = check_speeds(speeds, key="speeds")
    track = rail_model(rails, track_values)
    vehicle = Vehicle(values, nominal_radius)
    sweep, least = speed_sweep(vehicle, contact, geometry, speeds, gyroscopic=gyroscopic, track=track)
    n_modes = max(m.eigenvalue.size for m in sweep)
    shape = (speeds.size, n_modes)
    eigenvalue = np.full(shape, np.nan + 1j * np.nan)
    participation = np.full(shape + (len(BODIES),), np.nan)
    lateral_share = np.full(shape, np.nan)
    kind = np.full(shape, "", dtype=object)
    least_index = np.empty(speeds.size, dtype=int)
    for i, m in enumerate(sweep):
        n = m.eigenvalue.size
        eigenvalue[i, :n] = m.eigenvalue
        participation[i, :n] = m.participation
        lateral_share[i, :n] = m.lateral_share
        kind[i, :n] = [m.kind(k) for k in range(n)]
        least_index[i] = least_damped_lateral(m)
    rows = np.arange(speeds.size)
    critical = []
    for name, yaw_dampers, variant_gyroscopic in VARIANTS:
        model_gyroscopic = gyroscopic if variant_gyroscopic is None else variant_gyroscopic
        if name == "configured":
            result = critical_speed(vehicle, contact, geometry, speeds, least, gyroscopic=model_gyroscopic, track=track)
        else:
            variant = Vehicle(
                {k: v for k, v in values.items() if yaw_dampers or k not in YAW_DAMPER_KEYS}, nominal_radius
            )
            _, zeta = speed_sweep(variant, contact, geometry, speeds, gyroscopic=model_gyroscopic, track=track)
            result = critical_speed(variant, contact, geometry, speeds, zeta, gyroscopic=model_gyroscopic, track=track)
        critical.append(result)
    ds = xr.Dataset(
        {
            "frequency": (
                ("speed", "mode"),
                eigenvalue.imag / (2 * np.pi),
                {"units": "Hz", "long_name": "damped natural frequency"},
            ),
            "damping_ratio": (
                ("speed", "mode"),
                -eigenvalue.real / np.abs(eigenvalue),
                {"units": "1", "long_name": "modal damping ratio -Re(s)/|s|"},
            ),
            "decay_rate": (
                ("speed", "mode"),
                -eigenvalue.real,
                {"units": "s-1", "long_name": "decay rate -Re(s) (negative: growth)"},
            ),
            "participation": (
                ("speed", "mode", "body"),
                participation,
                {
                    "units": "1",
                    "long_name": "share of the mode's kinetic energy in the body's lateral, roll and yaw motion",
                },
            ),
            "lateral_share": (
                ("speed", "mode"),
                lateral_share,
                {"units": "1", "long_name": "share of the mode's kinetic energy in lateral, roll and yaw motion"},
            ),
            "mode_kind": (
                ("speed", "mode"),
                kind.astype(str),
                {"long_name": "mode name (carbody hunting, bogie hunting, rail lateral, wheelset roll, vertical)"},
            ),
            "least_damped_lateral_mode": (
                ("speed",),
                least_index,
                {"units": "1", "long_name": "index of the least-damped lateral mode"},
            ),
            "least_lateral_damping_ratio": (
                ("speed",),
                least,
                {"units": "1", "long_name": "damping ratio of the least-damped lateral mode"},
            ),
            "least_damped_lateral_frequency": (
                ("speed",),
                eigenvalue.imag[rows, least_index] / (2 * np.pi),
                {"units": "Hz", "long_name": "frequency of the least-damped lateral mode"},
            ),
            "critical_speed": (
                ("variant",),
                [c.speed for c in critical],
                {"units": "m s-1", "long_name": "linear critical speed (NaN: stable over the speed list)"},
            ),
            "critical_mode_kind": (
                ("variant",),
                [c.mode_kind for c in critical],
                {"long_name": "mode that loses stability"},
            ),
            "critical_frequency": (
                ("variant",),
                [c.frequency for c in critical],
                {"units": "Hz", "long_name": "frequency of that mode at the critical speed"},
            ),
        },
        coords={
            "speed": ("speed", speeds, {"units": "m s-1", "long_name": "running speed"}),
            "mode": ("mode", np.arange(n_modes), {"long_name": "mode number at one speed, by frequency"}),
            "body": ("body", list(BODIES), {"long_name": "body"}),
            "variant": ("variant", [v[0] for v in VARIANTS], {"long_name": "model variant"}),
        },
    )
    ds.attrs.update(
        gyroscopic=gyroscopic,
        rails=rails,
        yaw_dampers=vehicle.n_maxwell,
        critical_speed=critical[0].speed,
        critical_speed_kmh=critical[0].speed * 3.6,
        hunting_mode=critical[0].mode_kind,
        hunting_frequency=critical[0].frequency,
        highest_speed_kmh=speeds[-1] * 3.6,
    )
    return ds


#: Growth rate [s-1] of the lateral envelope above which a run is flagged as laterally unstable
#: (e-fold in 1 s; the landed model's hunting grew at 2.7-6.9 s-1 at 380-500 km/h).
GROWTH_RATE_LIMIT = 1.0
MIN_GROWTH_WINDOW = 0.1  # s, shortest window judged by :func:`lateral_growth`
#: Factor [1] by which the envelope at the end of a record must exceed the largest motion before
#: its window for the growth to count: a stationary response (round-off-level motion on a perfect
#: track, a forced response on an irregular one) stays within about 2 of its earlier maxima
#: (measured: 1.1-4.3e-13 m over 3 s at 300 km/h, round-off motion; 0.006-0.021 mm on
#: independent-rails roughness), exponential growth at rate ``r`` over a window ``w`` gives
#: ``exp(r w)``.
GROWTH_FACTOR = 3.0
#: Amplitude [m] below which lateral motion is round-off level: a perfect track's symmetric run
#: carries it at 1e-13 m, driven by the rounding of the left/right sums, which follows the vertical
#: dynamics and so bursts with the roughness (measured: factors of 3-6.4 at 4.7-15 s-1 in 4 of 187
#: runs whose 3 s counterpart stays at 1-4e-13 m). Such motion must grow by
#: :data:`ROUND_OFF_GROWTH_FACTOR` within the window to count.
ROUND_OFF_AMPLITUDE = 1.0e-9
ROUND_OFF_GROWTH_FACTOR = 30.0


@dataclass(frozen=True)
class LateralGrowth:
    """Result of :func:`lateral_growth`.

    Attributes
    ----------
    rate : float [s-1], growth rate of the envelope over the window (nan: no motion)
    window : float [s], length of the analysed end of the record
    unstable : bool, ``rate > limit`` and the end envelope ``factor`` times the earlier motion
    column : int, index of the fastest-growing column
    amplitude : float [m], its envelope over the last segment
    factor : float [1], that envelope over the column's largest motion before the window
    """

    rate: float
    window: float
    unstable: bool
    column: int
    amplitude: float = np.nan
    factor: float = np.nan

    def message(self, names, limit=GROWTH_RATE_LIMIT):
        """One sentence for the run's attributes."""
        if not self.unstable:
            return "none"
        return (
            f"lateral instability: the lateral envelope of {names[self.column]} grows at {self.rate:.3g} 1/s "
            f"(limit {limit:g} 1/s) over the last {self.window:.3g} s of the run, to {self.amplitude:.3g} m, "
            f"{self.factor:.3g} times its motion before"
        )


def lateral_growth(
    t,
    y,
    *,
    fraction=0.5,
    n_segments=3,
    limit=GROWTH_RATE_LIMIT,
    min_window=MIN_GROWTH_WINDOW,
    min_factor=GROWTH_FACTOR,
    round_off=ROUND_OFF_AMPLITUDE,
    round_off_factor=ROUND_OFF_GROWTH_FACTOR,
):
    """Exponential growth of lateral motion over the last ``fraction`` of a record.

    The window is cut into ``n_segments`` equal segments of length ``h``; the envelope of each
    column of ``y`` (times ``t`` [s], shape (time, column), e.g. the wheelsets' lateral
    displacement [m]) in a segment is its largest ``|y - median|`` (over the record), and the
    growth rate the least-squares slope of the envelope's logarithm against the segments' mid
    times: exact for an exponentially growing or decaying oscillation whose period is shorter
    than ``h`` (a sixth of the record by default). The run is unstable when the fastest rate
    exceeds ``limit`` [s-1] and that column's envelope in the last segment is at least
    ``min_factor`` times its largest motion before the window (:data:`GROWTH_FACTOR`;
    ``round_off_factor`` times while that envelope is below ``round_off`` [m], round-off-level
    motion, :data:`ROUND_OFF_AMPLITUDE`), over a
    window of at least ``min_window`` [s] (a shorter one cannot tell a forced transient from an
    instability: its rate is reported, not flagged). The factor tells growth from the scatter of a
    stationary random response, whose segment maxima rise and fall by up to about 2 (2.15 at most
    in 600 band-limited random records of 0.5-3 s with a fitted rate above 1 s-1); a record
    then shows growth faster than ``ln(min_factor) / window`` only (2.2 s-1 over the last 0.5 s
    of a 1 s run). The rate is that of the motion whatever its size: growth of round-off-level
    motion on a perfect track is an instability too.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float).reshape(t.size, -1)
    start = t[-1] - fraction * (t[-1] - t[0])
    h = (t[-1] - start) / n_segments
    segment = np.minimum(((t - start) // h).astype(int), n_segments - 1)
    deviation = np.abs(y - np.median(y, axis=0))
    envelope = np.array([deviation[segment == k].max(axis=0) for k in range(n_segments)])
    before = deviation[segment < 0].max(axis=0) if np.any(segment < 0) else np.full(y.shape[1], np.nan)
    window = float(t[-1] - start)
    moving = np.all(envelope > 0, axis=0)
    if not moving.any():
        return LateralGrowth(np.nan, window, False, 0)
    mid = start + h * (np.arange(n_segments) + 0.5)
    with np.errstate(divide="ignore"):
        logs = np.log(envelope)
    rates = np.full(y.shape[1], np.nan)
    rates[moving] = np.polyfit(mid, logs[:, moving], 1)[0]
    j = int(np.nanargmax(rates))
    with np.errstate(divide="ignore", invalid="ignore"):
        factor = float(envelope[-1, j] / before[j])
    needed = min_factor if envelope[-1, j] >= round_off else round_off_factor
    flagged = rates[j] > limit and factor >= needed and window >= min_window
    return LateralGrowth(float(rates[j]), window, bool(flagged), j, float(envelope[-1, j]), factor)


class _LateralRecord:
    """The wheelsets' lateral displacements in the samples of :class:`CompiledStepping` (its ``records``)."""

    def __init__(self, dofs):
        self.dofs, self.y = dofs, []

    def extend(self, samples):
        self.y.append(samples["vehicle"][:, self.dofs].copy())


def offset_response(vehicle, contact, geometry, speed, offset, duration, dt, *, gyroscopic="rigid", stride=10):
    """Lateral wheelset motion of the nonlinear model on a rigid, perfect track after an offset.

    Every wheelset starts ``offset`` [m] to the left of its steady centred position; Zhai's
    method (:func:`dynamics.integrate.integrate`) with step ``dt`` [s] over ``duration`` [s], the
    steps in the compiled loop (:class:`dynamics.stepping.CompiledStepping`, rigid rails as a track
    without modes) where the contact model allows, else from Python.

    Returns
    -------
    t : ndarray [s], every ``stride``-th step
    y : ndarray (time, wheelset) [m], lateral displacement of the four wheelsets
    """
    from dynamics.stepping import CompiledStepping  # here: stepping imports output, which imports this module

    system = perfect_track_system(vehicle, contact, geometry, speed, gyroscopic=gyroscopic)
    u0, v0, _ = system.static_equilibrium()
    dofs = system.wheelset_lateral_dofs
    u0[dofs] += offset
    record, advance = _LateralRecord(dofs), None
    if CompiledStepping.applies(system):
        advance = CompiledStepping(system, np.zeros(0, np.int64), False, record, stride, stride)
    r = integrate(
        system.acceleration,
        u0,
        v0,
        (0.0, duration),
        dt,
        stride=stride,
        save=() if advance else ("u",),
        first_order=system.n_first_order,
        omega_max=None,
        advance=advance,
    )
    if advance is None:
        return r.t, r.u[:, dofs]
    return r.t, np.vstack([u0[dofs], *record.y])


#: Amplitude [m] below which a free response counts as decayed whatever the ratio of
#: :func:`limit_cycle`: 0.01 mm, a tenth of the smallest amplitude of the conicity curve and about a
#: thirtieth of the contact-point jump of the S1002/UIC60 1:40 pair (about 0.3 mm) that makes the
#: pair's conicity amplitude-dependent.
AMPLITUDE_FLOOR = 1.0e-5


def limit_cycle(t, y, *, tail=0.25, decay_ratio=0.1, floor=AMPLITUDE_FLOOR):
    """``(amplitude, sustained)`` of a free response ``y`` (time, column) [m].

    ``amplitude`` is the largest half peak-to-peak value of a column over the last ``tail`` of the
    record (a steady offset does not count); the oscillation is sustained when that is at least
    ``floor`` [m] (default :data:`AMPLITUDE_FLOOR`, 0.01 mm) and at least ``decay_ratio`` of the
    same measure over the record's second quarter.

    The floor is needed because the ratio alone judges a slow decay: a response that decays at
    less than ``ln(1 / decay_ratio) / (0.5 duration)`` (1.15 s-1 over 4 s) passes the ratio test
    whatever its size, so a record that has decayed to 1.7e-4 mm was called sustained. Motion far
    below the contact-point jump of the profile pair (a few tenths of a millimetre) is on the
    linear, centred conicity, which is stable below the linear critical speed; it is not a limit
    cycle of the nonlinear contact.
    """
    y = np.asarray(y, dtype=float).reshape(len(t), -1)
    n = len(t)
    end = 0.5 * np.ptp(y[int((1 - tail) * n) :], axis=0).max()
    early = 0.5 * np.ptp(y[n // 4 : n // 2], axis=0).max()
    return float(end), bool(end >= floor and early > 0 and end >= decay_ratio * early)


def check_positive(values, key):
    """``values`` as a float array (a scalar stays 0-d), refused (naming ``key``) unless non-empty,
    finite and positive."""
    v = np.asarray(values if values is not None else [], dtype=float)
    if v.size == 0:
        raise ValueError(f"{key}: expected a positive number or a non-empty list of them, got {values!r}")
    if not (np.all(np.isfinite(v)) and np.all(v > 0)):
        raise ValueError(f"{key}: every value must be a positive number, got {values!r}")
    return v


def equivalent_conicity_curve(wheel, rail, contact_values, amplitudes, *, spacing=1.0e-5):
    """Equivalent conicity [1] of the profile pair against the amplitude ``amplitudes`` [m].

    The rolling-radius difference ``dr(y)`` of the wheelset on the track
    (:func:`dynamics.contact.geometry.track_wheelset_contact`: rails placed by the gauge, gauge
    height and cant of ``contact_values``, the wheelset's roll found at each lateral displacement)
    is tabulated every ``spacing`` [m] (default 0.01 mm, a thirtieth of the pair's contact-point
    jump) over the largest amplitude, and reduced by harmonic linearisation
    (:func:`dynamics.contact.geometry.equivalent_conicity`):

        lambda_eq(A) = 1 / (2 A) * (1 / pi) int_0^{2 pi} dr(A sin theta) sin(theta) d theta,

    the first Fourier coefficient of ``dr`` along the motion ``y = A sin(omega t)`` over ``2 A``,
    i.e. the describing function of ``dr / 2`` (Gelb and Vander Velde 1968, ch. 2). EN 15302
    (Annex C) regresses ``dr`` along that motion in the same way; for a purely conical pair,
    ``dr = 2 lambda y``, it returns ``lambda`` at every amplitude.
    """
    a = check_positive(amplitudes, "amplitudes")
    check_positive(spacing, "spacing")
    half = float(a.max())
    n = int(np.ceil(half / spacing))
    y = np.linspace(-n * spacing, n * spacing, 2 * n + 1)
    pair = track_wheelset_contact(wheel, rail, y, contact_values)
    return equivalent_conicity(y, pair.rolling_radius_difference.values, a)


def nonlinear_critical_speed(speeds, sustained):
    """Lowest of ``speeds`` with a sustained oscillation (``sustained`` per speed, or (speed,
    offset): any offset); NaN when none."""
    sustained = np.asarray(sustained, dtype=bool).reshape(len(speeds), -1).any(axis=1)
    return float(np.asarray(speeds, dtype=float)[sustained][0]) if sustained.any() else np.nan


def dominant_frequency(t, y):
    """Frequency [Hz] of the column of ``y`` with the largest half peak-to-peak value, from its
    upward zero crossings (about its mean) over the record; NaN with fewer than two."""
    y = np.asarray(y, dtype=float).reshape(len(t), -1)
    column = y[:, int(np.argmax(np.ptp(y, axis=0)))]
    z = column - column.mean()
    up = np.flatnonzero((z[:-1] < 0) & (z[1:] >= 0))
    if up.size < 2:
        return np.nan
    crossing = t[up] - z[up] * (t[up + 1] - t[up]) / (z[up + 1] - z[up])
    return float((up.size - 1) / (crossing[-1] - crossing[0]))


@dataclass(frozen=True)
class OffsetSweep:
    """Result of :func:`offset_sweep`; arrays (speed, offset).

    Attributes
    ----------
    speeds : ndarray [m s-1], offsets : ndarray [m]
    amplitude : limit-cycle amplitude [m] (:func:`limit_cycle`)
    sustained : bool, the oscillation sustained (:func:`limit_cycle`)
    growth_rate : growth rate [s-1] of the lateral envelope over the second half (:func:`lateral_growth`)
    frequency : frequency [Hz] of the oscillation over the last ``tail`` (:func:`dominant_frequency`)
    critical_speed : float [m s-1], lowest speed with a sustained oscillation at any offset (NaN: none)
    """

    speeds: np.ndarray
    offsets: np.ndarray
    amplitude: np.ndarray
    sustained: np.ndarray
    growth_rate: np.ndarray
    frequency: np.ndarray
    critical_speed: float


def offset_sweep(
    vehicle,
    contact,
    geometry,
    speeds,
    offsets,
    duration,
    dt,
    *,
    gyroscopic="rigid",
    tail=0.25,
    floor=AMPLITUDE_FLOOR,
    report=None,
):
    """Offset runs (:func:`offset_response`) at each of ``speeds`` [m s-1] and ``offsets`` [m],
    judged by :func:`limit_cycle` (``tail``, ``floor``) and :func:`lateral_growth`
    (:class:`OffsetSweep`). ``report(speed, offset, amplitude, sustained, rate)``, if given, is
    called after each run."""
    speeds = check_speeds(speeds, key="speeds")
    offsets = check_positive(offsets, "offsets").reshape(-1)
    shape = (speeds.size, offsets.size)
    amplitude, rate, frequency = np.full(shape, np.nan), np.full(shape, np.nan), np.full(shape, np.nan)
    sustained = np.zeros(shape, dtype=bool)
    for i, V in enumerate(speeds):
        for j, offset in enumerate(offsets):
            t, y = offset_response(vehicle, contact, geometry, V, offset, duration, dt, gyroscopic=gyroscopic)
            amplitude[i, j], sustained[i, j] = limit_cycle(t, y, tail=tail, floor=floor)
            rate[i, j] = lateral_growth(t, y).rate
            last = t >= t[-1] - tail * (t[-1] - t[0])
            frequency[i, j] = dominant_frequency(t[last], y[last])
            if report is not None:
                report(V, offset, amplitude[i, j], sustained[i, j], rate[i, j])
    return OffsetSweep(
        speeds, offsets, amplitude, sustained, rate, frequency, nonlinear_critical_speed(speeds, sustained)
    )
