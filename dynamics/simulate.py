"""Build the coupled vehicle/track system of one case from parameters, run it, return a dataset.

A case (``workflow/config/config.yaml``, ``cases``) gives the speed, duration, excitation and
the model (``rigid`` or ``elastic``); numerical settings (time step, lead-in, output step,
track discretisation, contact table) come from the ``dynamics`` block. The run starts from the
static equilibrium of :meth:`CoupledSystem.static_equilibrium` (the vehicle's weight already on
the track) and integrates Zhai's explicit method (:mod:`dynamics.integrate`); the first
``lead_in`` seconds are discarded from the output.

Output conventions (dataset variables, dimensions ``time``, ``wheelset`` 1-4, ``side``):
forces are those of the wheel on the rail; ``vertical_force`` positive downward,
``lateral_force`` positive towards the field side of that rail; ``wheel_contact_y`` positive
towards the field side, from the nominal rolling circle; body displacements in the vehicle
frame (x forward, y left, z up); rail displacements under the wheels positive downward
(vertical) and towards the field side (lateral).
"""

import dataclasses
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from dynamics.contact.geometry import rail_placement
from dynamics.contact.model import centred_contact, contact_tangent_stiffness
from dynamics.contact.multipoint import MultiPointContact
from dynamics.excitation import SampledIrregularity, excitation_from_config
from dynamics.gyroscopic import gyroscopic_coefficients
from dynamics.integrate import (
    CHECK_EVERY,
    check_time_step,
    filtered_damping_rate,
    implicit_stiffness_filter,
    integrate,
)
from dynamics.output import OUTPUT_DTYPES, Records, SpooledRecords, modal_mask, sample
from dynamics.stability import lateral_growth
from dynamics.stepping import CompiledStepping
from dynamics.system import CoupledSystem, RailGeometry
from dynamics.track import Track, TrackWindow, n_sleepers_for_length, required_length, window_size
from dynamics.track.window import DEFAULT_SHIFT
from dynamics.vehicle import GYROSCOPIC_OPTIONS, N_WHEELSETS, Vehicle
from dynamics.wheelset import ElasticWheelset, RigidWheelset

KMH = 1.0 / 3.6  # m s-1 per km/h


class CaseError(ValueError):
    """A simulation case or setting that cannot be run, naming the key and what is expected."""


class ContactTableExit(RuntimeError):
    """A run whose wheel left the contact table: names the wheelset, its lateral displacement and
    the time, and says "lateral instability" when the growth detector fired on the run so far."""


@dataclass(frozen=True, eq=False)
class BuiltCase:
    """A case ready to integrate (:func:`build`): the coupled system, its initial state, run settings."""

    system: CoupledSystem
    """The coupled vehicle/track system."""
    u0: np.ndarray
    """Initial displacements (n_dof,): the static equilibrium [m, rad, modal units]."""
    v0: np.ndarray
    """Initial velocities (n_dof,) [m s-1, rad s-1, modal units]: zero but the wheelset spins."""
    wheel_load: np.ndarray
    """Static wheel loads (8,), positive in compression [N]."""
    speed: float
    """Running speed [m s-1]."""
    duration: float
    """Simulated time after the lead-in, kept in the output [s]."""
    lead_in: float
    """Simulated time before the output starts [s]."""
    time_step: float
    """Integration time step [s]."""
    excitation: dict
    """The case's excitation settings (``first_bending`` wavelength resolved to metres)."""
    track: Track
    """The track model of the section."""
    vehicle: Vehicle
    """The vehicle model."""
    model: str
    """Wheelset model, a key of :data:`WHEELSET_MODELS`."""
    omega_max: float
    """Highest angular frequency of the stability check of the time step [rad s-1]."""
    wheelset_mass_record: dict
    """Run attributes of the wheelset's rigid-body mass and inertias: their source (FE dataset or
    vehicle set), both values and the difference (:func:`wheelset_rigid_body`)."""
    frozen: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0, dtype=int))
    """DOFs held at their static values (the modal coordinates of a quasi-static model)."""
    modal_frequency_factor: float = 1.0
    """Factor on the elastic modes' natural frequencies (the stiff limit of the numerical floor)."""
    contact_model: str = "table"
    """Wheel/rail contact of the time loop, a name of :data:`CONTACT_MODELS`."""
    creep_damping: str = "implicit"
    """``implicit``: the lateral creep damping stepped implicitly (:data:`EXPLICIT_CREEP_FRACTION`);
    ``explicit``: all of the acceleration explicit."""
    window: TrackWindow | None = None
    """The moving track section (``dynamics.track_window``), None for the full-length one."""
    stiffness_filter: np.ndarray | None = None
    """``D`` (n_dof,) of the implicit diagonal stiffness at the time step
    (:func:`dynamics.integrate.implicit_stiffness_filter`), None when no DOF needs it."""
    filter_damping: np.ndarray | None = None
    """The filtered DOFs' numerical damping rates [s-1] (:func:`dynamics.integrate.filtered_damping_rate`)."""


WHEELSET_MODELS = {
    "rigid": {"elastic": False, "quasi_static": False, "stiff": False},
    "elastic": {"elastic": True, "quasi_static": False, "stiff": False},
    "elastic_qs": {"elastic": True, "quasi_static": True, "stiff": False},
    "elastic_stiff": {"elastic": True, "quasi_static": False, "stiff": True},
    "elastic_stiff_qs": {"elastic": True, "quasi_static": True, "stiff": True},
}
"""Wheelset models of a run. RW ``rigid``; EW ``elastic``; EW-qs ``elastic_qs``, the modal
coordinates held at their static values (the static bending of the operating point, no bending
dynamics); ``elastic_stiff`` and ``elastic_stiff_qs``, the same pair with the elastic modes'
frequencies multiplied by ``dynamics.floor_frequency_factor``: their difference, where the bending
dynamics vanish, is the numerical floor of DIFF_dyn = EW - EW-qs."""

FLOOR_FREQUENCY_FACTOR = 50.0  # default of config dynamics.floor_frequency_factor [1]

EXPLICIT_CREEP_FRACTION = 0.8
"""Fraction [1] of the explicit creep-damping bound ``gamma dt < 1`` (lateral creep damping
``f22 / V`` on the rail head's point mass) from which a run steps the lateral creep damping
implicitly (:func:`dynamics.integrate.integrate`, ``implicit_damping``): below it the explicit
step is stable with margin and costs less (no damping solve, about 0.3 of a step's time)."""

MODAL_STEP_LIMIT = 1.6
"""Largest ``omega dt`` [1] of an elastic wheelset mode as stepped, ``omega dt sqrt(D)`` with the
implicit diagonal stiffness ``D`` (:func:`dynamics.integrate.implicit_stiffness_filter`; ``D = 1``
below ``omega dt = 1``). The undamped bound of Zhai's method is 2, but a mode coupled to the contact
(creep damping and the patches' stiffness on the tread) sees those explicitly: with its own
stiffness explicit, the stiff pair at ``omega dt = 1.84`` (frequencies x 100 at 25 us) was measured
unstable at 400 km/h (floor 268 N against 0.035 N at half the step); with it implicit, the pair x 50
at 83.3 us (``omega dt = 2.45``, stepped 1.57) gave the floor of 25 us at 500 km/h (0.049 N RMS
against 0.048 N)."""

WHEEL_KINEMATICS = ("fe_tread", "axle_slope")
"""How an elastic wheelset moves its wheels (:mod:`dynamics.wheelset`): with the FE tread motion
at the nominal contact point, or rigid and perpendicular to the axle (the study's assumption).
A case's ``wheel_kinematics``, else ``dynamics.wheel_kinematics``, else ``axle_slope``."""


CONTACT_MODELS = ("multipoint", "table")
"""Wheel/rail contact of the time loop: ``multipoint``, every local minimum of the wheel/rail gap
a Hertz patch of its own, found by an online search of the profiles
(:class:`dynamics.contact.multipoint.MultiPointContact`); ``table``, one contact point
interpolated from a table over the relative pose (:class:`dynamics.contact.model.WheelRailContact`),
which blends the contacts on both sides of a jump of the contact point. A case's
``contact_model``, else ``dynamics.contact_model``, else ``table``."""


def wheel_rail_contact_model(wheel, rail, contact_values, wheelset_values, track_values, settings, *, model="table"):
    """The coupled model's wheel/rail contact from the parameter sets and the ``dynamics`` settings.

    The rail is placed by :func:`dynamics.contact.geometry.rail_placement` (gauge, gauge height
    and cant of ``contact_values``), the nominal rolling circle at the wheelset's
    ``rolling_circle_y``; the relative lateral position is admitted over
    ``contact_table.lateral_half_range`` about the centred one and the relative roll over
    ``contact_table.roll_half_range`` (the table's grid for ``model="table"``).

    Returns
    -------
    contact : WheelRailContact or MultiPointContact
        One of :data:`CONTACT_MODELS`.
    eta0 : float
        Relative lateral position of the centred wheel [m].
    geometry : RailGeometry
    """
    if model not in CONTACT_MODELS:
        raise CaseError(f"contact_model (case or dynamics setting): expected one of {CONTACT_MODELS}, got {model!r}")
    ct = settings["contact_table"]
    b0, r0 = wheelset_values["rolling_circle_y"], contact_values["nominal_rolling_radius"]
    if model == "table":
        contact, eta0, (rail_y, rail_z) = centred_contact(
            wheel,
            rail,
            contact_values,
            rolling_circle_y=b0,
            lateral_half_range=ct["lateral_half_range"],
            roll_half_range=ct["roll_half_range"],
            n_lateral=ct["n_lateral"],
            n_roll=ct["n_roll"],
        )
    else:
        c = contact_values
        rail_y, rail_z = rail_placement(
            rail, gauge=c["gauge"], gauge_height=c["gauge_height"], rail_cant=c["rail_cant"]
        )
        eta0 = b0 - rail_y
        contact = MultiPointContact.build(
            wheel,
            rail,
            nominal_radius=r0,
            lateral_range=(eta0 - ct["lateral_half_range"], eta0 + ct["lateral_half_range"]),
            roll_range=(-ct["roll_half_range"], ct["roll_half_range"]),
            youngs_modulus=c["youngs_modulus"],
            poisson_ratio=c["poisson_ratio"],
            friction_coefficient=c["friction_coefficient"],
        )
    return contact, eta0, RailGeometry(rail_y, rail_z, b0, r0, track_values["rail_centroid_below_head"])


def _positive(case_name, key, value):
    if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
        raise CaseError(f"case '{case_name}': '{key}' must be a positive number, got {value!r}")
    return float(value)


def case_speed(case_name, case):
    """Running speed [m s-1] of a case, given in the config as ``speed_kmh``."""
    if "speed_kmh" not in case:
        raise CaseError(f"case '{case_name}': missing key 'speed_kmh' (running speed in km/h)")
    return _positive(case_name, "speed_kmh", case["speed_kmh"]) * KMH


WHEELSET_MASS_TOLERANCE = 0.05  # default of config dynamics.wheelset_mass_tolerance [1]
RIGID_BODY_QUANTITIES = (  # vehicle parameter key, FE dataset variable
    ("wheelset_mass", "rigid_body_mass"),
    ("wheelset_roll_inertia", "rigid_body_roll_inertia"),
    ("wheelset_spin_inertia", "rigid_body_spin_inertia"),
    ("wheelset_yaw_inertia", "rigid_body_yaw_inertia"),
)


def wheelset_rigid_body(case_name, case, settings, vehicle_values, wheelset_modes):
    """Vehicle values with the wheelset's rigid-body mass and inertias taken from their source.

    The source is the case's ``wheelset_mass``: ``fe`` (default when a wheelset modal dataset is
    given) takes ``rigid_body_mass`` and the roll, spin and yaw inertias of the FE dataset
    (``fem.dataset.mass_property_variables``: the assembled FE wheelset with the attachments it
    carries); ``vehicle`` (default without a dataset) keeps the vehicle set's values. Returns
    ``(values, record)``: ``values`` is ``vehicle_values`` with the four wheelset keys replaced
    (a ``ParameterSet`` stays one, naming its file), ``record`` the run's dataset attributes:
    the source, both values of each quantity (``wheelset_mass_fe``, ``wheelset_mass_vehicle``, ...)
    and their difference vehicle - FE. With the ``fe`` source, a mass difference above the
    case's ``wheelset_mass_tolerance``, else ``dynamics.wheelset_mass_tolerance`` (relative to the
    FE mass, default 5 %), raises :class:`CaseError` naming both sources; a case that means the
    vehicle set's values says ``wheelset_mass: vehicle``, one that means the FE values whatever
    the vehicle set says lifts the tolerance. The inertias are recorded, not bounded.
    """
    source = case.get("wheelset_mass", "fe" if wheelset_modes is not None else "vehicle")
    if source not in ("fe", "vehicle"):
        raise CaseError(f"case '{case_name}': 'wheelset_mass' must be 'fe' or 'vehicle', got {source!r}")
    vehicle_file = getattr(vehicle_values, "path", "vehicle parameters")
    record = {"wheelset_mass_source": source}
    for key, _ in RIGID_BODY_QUANTITIES:
        record[f"{key}_vehicle"] = float(vehicle_values[key])
    if wheelset_modes is None:
        if source == "fe":
            raise CaseError(f"case '{case_name}': 'wheelset_mass: fe' needs the wheelset modal dataset")
        return vehicle_values, record
    modes_source = wheelset_modes.attrs.get("source", "wheelset modal dataset")
    missing = [name for _, name in RIGID_BODY_QUANTITIES if name not in wheelset_modes.data_vars]
    if missing:
        if source == "fe":
            raise CaseError(
                f"case '{case_name}': {modes_source} has no {missing} (written by "
                "compute_wheelset_modes since the FE mass properties were added): rerun it"
            )
        return vehicle_values, record
    fe = {key: float(wheelset_modes[name]) for key, name in RIGID_BODY_QUANTITIES}
    for key, _ in RIGID_BODY_QUANTITIES:
        record[f"{key}_fe"] = fe[key]
        record[f"{key}_difference"] = record[f"{key}_vehicle"] - fe[key]
    if source == "vehicle":
        return vehicle_values, record
    bound = case.get("wheelset_mass_tolerance", settings.get("wheelset_mass_tolerance", WHEELSET_MASS_TOLERANCE))
    if not (isinstance(bound, (int, float)) and bound > 0):
        raise CaseError(f"case '{case_name}': wheelset_mass_tolerance must be a positive fraction, got {bound!r}")
    record["wheelset_mass_tolerance"] = float(bound)
    difference = record["wheelset_mass_difference"]
    if abs(difference) > bound * fe["wheelset_mass"]:
        raise CaseError(
            f"case '{case_name}': the wheelset mass of {vehicle_file} ('wheelset_mass' = "
            f"{record['wheelset_mass_vehicle']:g} kg) and of the FE wheelset of {modes_source} "
            f"('rigid_body_mass' = {fe['wheelset_mass']:g} kg) differ by {difference:+g} kg, more than "
            f"wheelset_mass_tolerance = {bound:g} (case, else dynamics) of the FE mass; set the case's "
            "'wheelset_mass: vehicle' to run with the vehicle set's values, or add the missing "
            "attachments to the FE model (fem.wheelset.attachments)"
        )
    if isinstance(vehicle_values, dict):
        return {**vehicle_values, **fe}, record
    return dataclasses.replace(vehicle_values, values={**vehicle_values.values, **fe}), record


def elastic_wheelset(
    modes,
    labels,
    vehicle_values,
    damping_ratio,
    *,
    wheel_y,
    journal_y,
    frequency_factor=1.0,
    kinematics="axle_slope",
    rolling_radius=None,
    gyroscopic="rigid",
):
    """:class:`ElasticWheelset` from a wheelset modal dataset (``compute_wheelset_modes``).

    The modes named in ``labels`` must exist and be mass-normalised; the dataset's wheel and
    journal positions must match the vehicle's (``wheel_y``, ``journal_y`` [m]) within 5 mm.
    ``frequency_factor`` multiplies the natural frequencies (stiff limit, :data:`WHEELSET_MODELS`);
    ``kinematics`` is one of :data:`WHEEL_KINEMATICS` (``fe_tread`` reads the dataset's
    ``tread_displacement`` and ``tread_rotation``, with the nominal ``rolling_radius`` [m]);
    ``gyroscopic="rigid_and_elastic"`` adds the spinning elastic modes' gyroscopic coefficients
    (:func:`dynamics.gyroscopic.gyroscopic_coefficients`).
    """
    if kinematics not in WHEEL_KINEMATICS:
        raise CaseError(f"wheel_kinematics: expected one of {WHEEL_KINEMATICS}, got {kinematics!r}")
    source = modes.attrs.get("source", "wheelset modal dataset")
    available = [str(v) for v in modes["label"].values]
    missing = [name for name in labels if name not in available]
    if missing:
        raise CaseError(f"{source}: no mode labelled {missing}; available: {available}")
    index = [available.index(name) for name in labels]
    modal_mass = modes["modal_mass"].values[index]
    if not np.allclose(modal_mass, 1.0, rtol=1e-6):
        raise CaseError(f"{source}: modes {labels} are not mass-normalised (modal_mass {modal_mass} kg)")
    points = dict(zip([str(p) for p in modes["point"].values], modes["y"].values))
    for name, expected in (("left_wheel", wheel_y), ("left_journal", journal_y)):
        if abs(abs(points[name]) - expected) > 5e-3:
            raise CaseError(
                f"{source}: {name} at |y| = {abs(points[name]):.4f} m, but the vehicle parameters put it "
                f"at {expected:.4f} m: the FE wheelset and the vehicle disagree"
            )
    y = modes["axle_position"].values
    deflection = modes["deflection"].values[index]  # (mode, y, direction x/z)
    slope = modes["slope"].values[index]
    directions = [str(d) for d in modes["direction"].values]
    ix, iz = directions.index("x"), directions.index("z")
    splines = [
        CubicSpline(y, a, axis=1) for a in (deflection[..., iz], deflection[..., ix], slope[..., iz], slope[..., ix])
    ]

    def shapes(yq):
        return tuple(s(yq) for s in splines)

    tread = None
    if kinematics == "fe_tread":
        if "tread_displacement" not in modes.data_vars:
            raise CaseError(
                f"{source}: no tread_displacement / tread_rotation (a dataset written before the tread "
                "kinematics were exported): rerun compute_wheelset_modes, or set wheel_kinematics: axle_slope"
            )
        wheel_side = np.sign(modes["wheel_y"].values)
        displacement = modes["tread_displacement"].values[index]  # (mode, wheel, axis)
        rotation = modes["tread_rotation"].values[index]
        by_side = {
            float(side): (displacement[:, w, :].T.copy(), rotation[:, w, :].T.copy())
            for w, side in enumerate(wheel_side)
        }

        def tread(side):
            return by_side[float(side)]

    coefficients = None
    if gyroscopic == "rigid_and_elastic":
        try:
            coefficients = gyroscopic_coefficients(modes, list(labels))
        except ValueError as exc:
            raise CaseError(f"gyroscopic: rigid_and_elastic: {exc}") from exc
    p = vehicle_values
    return ElasticWheelset(
        p["wheelset_mass"],
        p["wheelset_roll_inertia"],
        p["wheelset_spin_inertia"],
        p["wheelset_yaw_inertia"],
        frequency=frequency_factor * modes["frequency"].values[index],
        damping_ratio=damping_ratio,
        shapes=shapes,
        mode_names=list(labels),
        tread=tread,
        rolling_radius=rolling_radius,
        gyroscopic_coefficients=coefficients,
    )


def elastic_basis(case_name, case, settings, modes):
    """Labels of the elastic wheelset modes of a case: ``dynamics.elastic_modes``, or the case's
    ``elastic_basis: {modes: [...], static_correction: true|false}``.

    With ``static_correction: true`` the static correction modes of the FE dataset
    (``mode_kind == 'static_correction'``, :mod:`fem.static_correction`) of every plane with a
    kept mode are added; they are computed against a given set of kept modes (the dataset's
    ``static_correction_kept_modes``, from ``fem.wheelset.static_correction_modes``), which
    must be the case's ``modes``.

    Raises
    ------
    CaseError
        A malformed ``elastic_basis``, a mode the dataset lacks, or static corrections the
        dataset does not have for these modes, naming the case and what the dataset offers.
    """
    basis = case.get("elastic_basis")
    if basis is None:
        return list(settings["elastic_modes"])
    if not isinstance(basis, dict) or set(basis) - {"modes", "static_correction"}:
        raise CaseError(
            f"case '{case_name}': 'elastic_basis' must be a mapping with keys 'modes' (list of FE mode "
            f"labels) and 'static_correction' (true/false), got {basis!r}"
        )
    labels = basis.get("modes", settings["elastic_modes"])
    correction = basis.get("static_correction", False)
    if not (isinstance(labels, list) and labels and all(isinstance(x, str) for x in labels)):
        raise CaseError(
            f"case '{case_name}': 'elastic_basis.modes' must be a non-empty list of FE mode labels, got {labels!r}"
        )
    if not isinstance(correction, bool):
        raise CaseError(
            f"case '{case_name}': 'elastic_basis.static_correction' must be true or false, got {correction!r}"
        )
    source = modes.attrs.get("source", "wheelset modal dataset")
    available = [str(v) for v in modes["label"].values]
    kind = [str(v) for v in modes["mode_kind"].values] if "mode_kind" in modes.coords else ["normal"] * len(available)
    normal = [label for label, k in zip(available, kind, strict=True) if k == "normal"]
    missing = [label for label in labels if label not in normal]
    if missing:
        raise CaseError(
            f"case '{case_name}': elastic_basis.modes {missing} are not eigenmodes of {source}; available: {normal}"
        )
    if not correction:
        return list(labels)
    corrections = [label for label, k in zip(available, kind, strict=True) if k == "static_correction"]
    kept = [x.strip() for x in modes.attrs.get("static_correction_kept_modes", "").split(",") if x.strip()]
    if not corrections or sorted(kept) != sorted(labels):
        raise CaseError(
            f"case '{case_name}': static_correction needs the correction modes of {source} computed against the "
            f"case's modes {labels}; the dataset has {len(corrections)} correction mode(s), computed against "
            f"{kept}: set fem.wheelset.static_correction_modes to {labels} (config) and rerun compute_wheelset_modes"
        )
    planes = {label.rsplit("_", 1)[-1] for label in labels}
    return list(labels) + [label for label in corrections if label.rsplit("_", 1)[-1] in planes]


def longitudinal_creep_rate(system, c):
    """Largest rate ``gamma`` [s-1] of the longitudinal creep damping on a wheel at contact state ``c``.

    A patch's longitudinal creepage moves with the wheel rates through ``b = (1, 0, 0, 0, a_z,
    -a_y)`` (vehicle frame, ``(d_dot, theta_dot)``, no yaw; :func:`dynamics.system._patch_loads`),
    so its creep force ``-f11 xi_x`` damps the wheel at the rate ``f11 b^T W b / V``, ``W`` the
    wheel's inverse mass (:meth:`CoupledSystem.wheel_inverse_mass`); summed over the patches of a
    wheel, the largest over the wheels.
    """
    W = system.wheel_inverse_mass()
    b = np.zeros(c.arm.shape[:2] + (6,))
    b[..., 0], b[..., 4], b[..., 5] = 1.0, c.arm[..., 2], -c.arm[..., 1]
    k = np.arange(b.shape[0])
    mobility = np.einsum("kja,kab,kjb->kj", b, W[k, :, k, :], b)
    return float(np.max(np.sum(c.f11 * mobility, axis=1)) / system.speed)


def build(
    case_name,
    case,
    settings,
    *,
    vehicle_values,
    track_values,
    contact_values,
    wheelset_values,
    wheel,
    rail,
    wheelset_modes=None,
    model="rigid",
    out_of_roundness=None,
    initial_wheel_angle=None,
    traction_coefficient=None,
):
    """Coupled system, initial state and run parameters of one case, a :class:`BuiltCase`;
    ``model`` one of :data:`WHEELSET_MODELS`.

    ``out_of_roundness``: ``None`` (round wheels) or 8 objects with ``deviation(angle)`` and
    ``derivative(angle)`` [m, m rad-1], ws1 left, ws1 right, ws2 left, ... (e.g.
    ``wear.roughness.WheelOutOfRoundness``); ``initial_wheel_angle`` (4,) [rad] the wheelsets'
    rotation angles at t = 0 (default 0); ``traction_coefficient`` ``mu_t`` [1] of the driving
    torque ``mu_t W_i r0`` on each wheelset (default the case's ``traction_coefficient``, else 0),
    below the friction coefficient (:class:`dynamics.system.CoupledSystem`, module docstring of
    :mod:`dynamics.system`). The static equilibrium carries the torque: the run starts at the
    creepage it needs.
    """
    if model not in WHEELSET_MODELS:
        raise CaseError(f"case '{case_name}': model must be one of {list(WHEELSET_MODELS)}, got {model!r}")
    variant = WHEELSET_MODELS[model]
    factor = float(settings.get("floor_frequency_factor", FLOOR_FREQUENCY_FACTOR)) if variant["stiff"] else 1.0
    if not (np.isfinite(factor) and factor >= 1.0):
        raise CaseError(f"dynamics.floor_frequency_factor = {factor!r}: expected a number >= 1")
    gyroscopic = case.get("gyroscopic", settings.get("gyroscopic", "rigid"))
    if gyroscopic not in GYROSCOPIC_OPTIONS:
        raise CaseError(
            f"case '{case_name}': gyroscopic (case or dynamics setting): expected one of "
            f"{list(GYROSCOPIC_OPTIONS)}, got {gyroscopic!r}"
        )
    vehicle_values, mass_record = wheelset_rigid_body(case_name, case, settings, vehicle_values, wheelset_modes)
    speed = case_speed(case_name, case)
    duration = _positive(case_name, "duration", case.get("duration"))
    dt = _positive(case_name, "time_step", case.get("time_step", settings["time_step"]))
    lead_in = _positive("dynamics", "lead_in", settings["lead_in"])
    r0 = contact_values["nominal_rolling_radius"]
    b0 = wheelset_values["rolling_circle_y"]

    if variant["elastic"]:
        if wheelset_modes is None:
            raise CaseError(f"case '{case_name}': the {model} model needs the wheelset modal dataset")
        labels = elastic_basis(case_name, case, settings, wheelset_modes)
        kinematics = case.get("wheel_kinematics", settings.get("wheel_kinematics", "axle_slope"))
        if kinematics not in WHEEL_KINEMATICS:
            raise CaseError(
                f"case '{case_name}': wheel_kinematics (case or dynamics setting) must be one of "
                f"{WHEEL_KINEMATICS}, got {kinematics!r}"
            )
        wheelsets = [
            elastic_wheelset(
                wheelset_modes,
                labels,
                vehicle_values,
                wheelset_values["modal_damping_ratio"],
                wheel_y=b0,
                journal_y=vehicle_values["half_primary_spring_span"],
                frequency_factor=factor,
                kinematics=kinematics,
                rolling_radius=r0,
                gyroscopic=gyroscopic,
            )
            for _ in range(N_WHEELSETS)
        ]
    else:
        p = vehicle_values
        wheelsets = [
            RigidWheelset(
                p["wheelset_mass"], p["wheelset_roll_inertia"], p["wheelset_spin_inertia"], p["wheelset_yaw_inertia"]
            )
            for _ in range(N_WHEELSETS)
        ]
    if variant["elastic"]:
        omega = float(np.sqrt(np.max(np.diag(wheelsets[0].stiffness))))  # modal block: omega^2
        omega_dt = omega * dt * float(np.sqrt(implicit_stiffness_filter([omega**2], dt)[0]))  # as stepped
        if omega_dt > MODAL_STEP_LIMIT:
            raise CaseError(
                f"case '{case_name}', model {model}: the elastic wheelset's highest mode "
                f"({omega / (2.0 * np.pi):.6g} Hz, frequency factor {factor:g}) is stepped at omega dt = "
                f"{omega_dt:.3g} at dt = {dt:g} s, above {MODAL_STEP_LIMIT:g}; lower "
                "dynamics.floor_frequency_factor or the case's time_step"
            )
    vehicle = Vehicle(vehicle_values, r0, wheelsets)

    lc, lt = vehicle_values["half_bogie_centre_distance"], vehicle_values["half_wheelbase"]
    margin = settings["end_margin"]
    length = required_length(speed, lead_in + duration, 2 * (lc + lt), margin)
    if settings.get("track_length") is not None:
        if settings["track_length"] < length:
            raise CaseError(
                f"case '{case_name}': dynamics.track_length = {settings['track_length']} m is too short: "
                f"{lead_in + duration:g} s at {speed:.2f} m/s with a {2 * (lc + lt):g} m vehicle and "
                f"{margin:g} m end margins need at least {length:.1f} m"
            )
        length = settings["track_length"]
    n_sleepers = n_sleepers_for_length(length, track_values["sleeper_spacing"])
    section_length = (n_sleepers + 1) * track_values["sleeper_spacing"]  # the excitation's, windowed or not
    window, shift_bays = settings.get("track_window"), None
    if window is not None:  # a section of fixed length moving with the vehicle (dynamics.track.window)
        try:
            n_sleepers, shift_bays = window_size(
                window,
                settings.get("track_window_shift", DEFAULT_SHIFT),
                track_values["sleeper_spacing"],
                vehicle_length=2 * (lc + lt),
                end_margin=margin,
                travel=speed * dt * CHECK_EVERY,
            )
        except ValueError as exc:
            raise CaseError(f"case '{case_name}': {exc}") from None
    track = Track(
        track_values,
        n_sleepers,
        settings["track_modes_per_bay"] * (n_sleepers + 1),
        timoshenko_branches=settings.get("timoshenko_branches", "both"),
    )
    track_window = None if shift_bays is None else TrackWindow(track, shift_bays, margin)

    excitation_settings = dict(case["excitation"])
    if excitation_settings.get("type") == "harmonic" and excitation_settings.get("wavelength") == "first_bending":
        if wheelset_modes is None:
            raise CaseError(f"case '{case_name}': wavelength 'first_bending' needs the wheelset modal dataset")
        labels = [str(v) for v in wheelset_modes["label"].values]
        f_bend = float(wheelset_modes["frequency"].values[labels.index("first_bending_vertical")])
        excitation_settings["wavelength"] = speed / f_bend
    start = margin + lc + lt
    excitation = excitation_from_config(excitation_settings, speed, section_length)
    # the wheels run from the rear one's start to the front one's end (one step of rounding more)
    first, last = margin, start + lc + lt + speed * (lead_in + duration + dt)
    covered = (excitation.distance[0], excitation.distance[-1]) if isinstance(excitation, SampledIrregularity) else None
    if covered and not covered[0] <= first < last <= covered[1]:
        raise CaseError(
            f"case '{case_name}': the irregularity {excitation.source} covers {covered[0]:g} to "
            f"{covered[1]:g} m, but the run needs {first:g} to {last:.6g} m (four wheelsets over "
            f"{lead_in:g} s lead-in + {duration:g} s at {speed:.2f} m/s)"
        )

    contact_model = case.get("contact_model", settings.get("contact_model", "table"))
    contact, eta0, geometry = wheel_rail_contact_model(
        wheel, rail, contact_values, wheelset_values, track_values, settings, model=contact_model
    )
    compliance = track.residual_vertical_compliance() if settings.get("residual_compliance", True) else None
    if traction_coefficient is None:
        traction_coefficient = case.get("traction_coefficient", 0.0)
    friction = contact_values["friction_coefficient"]
    if not (isinstance(traction_coefficient, (int, float)) and abs(traction_coefficient) < friction):
        raise CaseError(
            f"case '{case_name}': traction_coefficient must be a number of magnitude below the friction coefficient "
            f"{friction:g}, got {traction_coefficient!r}"
        )
    try:
        system = CoupledSystem(
            vehicle,
            track,
            contact,
            excitation,
            geometry,
            speed=speed,
            start=start,
            compliance=compliance,
            gyroscopic=gyroscopic,
            out_of_roundness=out_of_roundness,
            initial_wheel_angle=initial_wheel_angle,
            traction_coefficient=float(traction_coefficient),
        )
    except ValueError as exc:  # the out-of-roundness objects or the initial wheel angles
        raise CaseError(f"case '{case_name}': {exc}") from exc
    u0, v0, wheel_load = system.static_equilibrium()

    # the DOFs above the step's band (omega dt > 1: the high rail modes, a very stiff elastic mode)
    # take their own stiffness implicitly (dynamics.integrate, "Implicit diagonal stiffness")
    stiffness_rate = system.stiffness_rate()
    stiffness_filter = implicit_stiffness_filter(stiffness_rate, dt)
    filter_damping = filtered_damping_rate(stiffness_rate, dt, stiffness_filter)  # their numerical damping
    if np.all(stiffness_filter == 1.0):
        stiffness_filter = filter_damping = None
    system.set_stiffness_filter(stiffness_filter)
    track_filter = None if stiffness_filter is None else stiffness_filter[system.track_slice]

    # stability, as stepped: the track's highest mode, and the wheel on its Hertz spring over the
    # rail modes (each rail mode's inverse mass times its D)
    static = system.contact_state(0.0, u0, v0)
    k_hertz = contact_tangent_stiffness(contact, 2.0 * np.max(wheel_load), relative_lateral=eta0).normal_stiffness
    m_wheel = 0.5 * vehicle_values["wheelset_mass"]
    omega_contact = np.sqrt(k_hertz * (1.0 / m_wheel + track.vertical_point_inverse_mass(track_filter)))
    vehicle_rate = np.diag(vehicle.K) / vehicle.mass
    if stiffness_filter is None:
        f_track = track.max_frequency
    else:
        f_track = track.filtered_max_frequency(track_filter)
        vehicle_rate = vehicle_rate * stiffness_filter[system.vehicle_slice]
    omega_max = max(2 * np.pi * f_track, omega_contact, np.sqrt(np.max(vehicle_rate)))
    check_time_step(dt, omega_max, 0.5, 0.5)
    # the creep forces damp the light rail head laterally like a dashpot f22 / V; the velocity
    # update of Zhai's scheme (psi = phi = 1/2) is two-step Adams-Bashforth, stable for a damper
    # of rate gamma only while gamma dt < 1 (real-axis interval of AB2): from
    # EXPLICIT_CREEP_FRACTION of that bound on, the lateral creep damping (wheel and rail head) is
    # implicit in the integration (run; dynamics.system "Implicit creep damping")
    head_mass = track.lateral_point_mass(track_values["rail_centroid_below_head"], track_filter)
    lateral_rate = np.max(static.total("f22")) / (speed * head_mass)  # a wheel's patches share the rail head
    creep_damping = "implicit" if lateral_rate * dt >= EXPLICIT_CREEP_FRACTION else "explicit"
    # the longitudinal one, f11 / V on the wheels' longitudinal and spin motion, is always explicit
    gamma = longitudinal_creep_rate(system, static)
    if gamma * dt >= 1.0:
        raise ValueError(
            f"case '{case_name}': time step dt = {dt:g} s is above the creep-damping stability bound "
            f"1 / gamma = {1.0 / gamma:.3g} s of Zhai's method (longitudinal creep damping f11 / V of the "
            f"wheels, explicit, at {speed:.2f} m/s); set the case's time_step < {1.0 / gamma:.3g} s"
        )

    # the yaw dampers' series-spring deflections relax at k_s / c under the same AB2 update
    maxwell_bound = vehicle.maxwell_time_step_bound()
    if dt >= maxwell_bound:
        raise ValueError(
            f"case '{case_name}': time step dt = {dt:g} s is above the yaw-damper stability bound "
            f"c / k_s = {maxwell_bound:.3g} s of Zhai's method (Maxwell element relaxation); set the "
            f"case's time_step < {maxwell_bound:.3g} s"
        )

    return BuiltCase(
        system=system,
        u0=u0,
        v0=v0,
        wheel_load=wheel_load,
        speed=speed,
        duration=duration,
        lead_in=lead_in,
        time_step=dt,
        excitation=excitation_settings,
        track=track,
        vehicle=vehicle,
        model=model,
        omega_max=omega_max,
        wheelset_mass_record=mass_record,
        frozen=np.flatnonzero(modal_mask(vehicle)) if variant["quasi_static"] else np.zeros(0, dtype=int),
        modal_frequency_factor=factor,
        contact_model=contact_model,
        creep_damping=creep_damping,
        window=track_window,
        stiffness_filter=stiffness_filter,
        filter_damping=filter_damping,
    )


def run(built, settings, *, progress=False, path=None, compiled=True):
    """Integrate a built case and return its output dataset (:mod:`dynamics.output`).

    The steps between two of the integrator's checks, and their samples, run in one compiled call
    where the system allows (:class:`dynamics.stepping.CompiledStepping`); ``compiled=False`` steps
    and samples in Python, the same numbers (the reference of the compiled loop).

    With ``path``, the samples are written to that NetCDF file as the run goes
    (:class:`dynamics.output.SpooledRecords`) and the dataset returned is opened from it: the run's
    memory is then independent of its duration. The caller closes the dataset and owns the file
    (incomplete after a failed run). Without it, the samples are kept in memory.
    """
    system, dt = built.system, built.time_step
    stride = max(1, int(round(settings["output_step"] / dt)))
    n_lead = int(round(built.lead_in / dt))
    n_total = n_lead + int(round(built.duration / dt))
    n_lead = (n_lead // stride) * stride
    dtype = settings.get("output_dtype", "float64")
    if dtype not in OUTPUT_DTYPES:
        raise CaseError(f"dynamics.output_dtype: expected one of {OUTPUT_DTYPES}, got {dtype!r}")
    if path is None:
        records = Records(built, (n_total - n_lead) // stride + 1, dtype)
    else:
        records = SpooledRecords(built, path, dtype)

    def store(t, u, v, a):  # the sample after a step at that step's poses and patches (posed_at)
        if t >= n_lead * dt - 0.5 * dt:
            records.append(sample(system, t, u, v, system.posed_at(t)))

    failure = {}
    frozen = built.frozen  # quasi-static model: the held DOFs keep u0 (zero velocity, no acceleration)
    implicit = built.creep_damping == "implicit"

    def acceleration(t, u, v):
        try:
            if implicit:
                a, solve = system.acceleration_and_damping(t, u, v, held=frozen)
            else:
                a, solve = system.acceleration(t, u, v), None
        except ValueError as exc:
            if "contact table" not in str(exc):
                raise
            failure.update(t=t, y=u[system.wheelset_lateral_dofs].copy())
            raise ContactTableExit(str(exc)) from exc
        if frozen.size:
            a[frozen] = 0.0
        return (a, solve) if implicit else a

    names = (
        system.vehicle.dof_names
        + [f"track.{i}" for i in range(system.track.n_dof)]
        + [f"{e.name}.deflection" for e in system.vehicle.yaw_dampers]
    )
    # 1 m or rad bounds a runaway; the spin-perturbation angles are cyclic and drift freely
    # wherever the mean rolling radius differs from r0 (a wheelset off centre, hunting)
    bound = np.where([name.endswith(".spin") for name in names], np.inf, 1.0)
    remap = None
    if built.window is not None:  # the track section moves on with the rear wheel
        built.window.reset()
        ts = system.track_slice

        def remap(t, u, v, a, a_prev):
            moved = built.window.follow(system.positions(t).min(), (u[ts], v[ts], a[ts], a_prev[ts]))
            if moved:  # the track's state remapped: the step's poses are not those of the sample
                system.forget_posed()
            return moved

    advance = None
    if compiled and CompiledStepping.applies(system):  # the samples from step n_lead on, in the loop
        advance = CompiledStepping(system, frozen, implicit, records, stride, max(n_lead, stride))
    try:
        integrate(
            acceleration,
            built.u0,
            built.v0,
            (0.0, n_total * dt),
            dt,
            stride=stride,
            save=(),
            callback=store,
            dof_names=names,
            max_displacement=bound,
            omega_max=built.omega_max,
            progress=progress,
            first_order=system.n_first_order,
            implicit_damping=implicit,
            remap=remap,
            stiffness_filter=built.stiffness_filter,
            filter_damping=built.filter_damping,
            advance=advance,
        )
    except ContactTableExit as exc:
        message = _contact_exit_message(failure, records.lateral_history(), exc)
        records.close()
        raise ContactTableExit(message) from exc.__cause__
    except BaseException:
        records.close()
        raise
    window = {}
    if built.window is not None:
        window = {"track_window_shift": built.window.shift, "track_window_shifts": built.window.shifts}
    return records.dataset(stride * dt, window)


def _contact_exit_message(failure, history, exc):
    """What :class:`ContactTableExit` says: the wheelset furthest off centre, the time, the growth of
    ``history`` (time, wheelset lateral displacements) before it."""
    y = failure["y"]
    k = int(np.argmax(np.abs(y)))
    message = (
        f"wheelset {k + 1} left the contact table at t = {failure['t']:.6g} s with a lateral displacement "
        f"of {y[k] * 1e3:.3g} mm ({exc})"
    )
    if len(history[0]) >= 6:
        growth = lateral_growth(*history)
        if growth.unstable:
            return f"lateral instability: {message}; {growth.message([f'wheelset {i}' for i in range(1, 5)])}"
        return f"{message}; no exponential growth of the lateral motion detected before (rate {growth.rate:.3g} 1/s)"
    return message
