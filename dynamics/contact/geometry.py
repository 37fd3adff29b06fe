"""Wheel/rail contact geometry: contact point, rolling radius, contact angle, curvature sums.

Frames and signs
----------------
Profiles follow :mod:`dynamics.contact.profiles`: lateral ``y`` positive towards the field side,
``z`` upward, wheel ``z = r0 - r``.  The per-wheel functions work in the **side frame** of one
rail: origin on the track centreline at the top of the undisplaced rails, ``y`` outward (towards
that rail's field side), ``z`` upward, roll angles counter-clockwise in the ``(y, z)`` plane
(positive roll raises the field side).  A wheel is placed by the centre of its nominal rolling
circle (the point of its axis in the plane of that circle), its roll and its yaw; a rail by its
profile origin and its roll.

Track frame (``rigid_wheelset_contact``): ``x`` along the track, ``y`` to the left, ``z``
upward.  Lateral displacement positive to the left; wheelset roll positive when the left wheel
rises; the left side frame has ``y_side = y``, the right one ``y_side = -y`` and roll ``-roll``.

Contact search
--------------
The wheel surface seen along the (straight, prismatic) rail is its silhouette: for a surface
of revolution ``r(s)`` yawed by ``psi`` the points whose normal is perpendicular to the track
(``cos theta = -r' tan psi``) project to

    y = s cos(psi) - r r' tan(psi) sin(psi),   z = -r sqrt(1 - r'^2 tan^2 psi)

relative to the rolling-circle centre, with ``r' = dr/ds``, and lie ahead of the axle by
``x = -(s + r r') sin psi`` (the contact-point lead).  Rolling the silhouette about ``x``
is a rotation in the cross-section, so the projected profile is exact for a straight rail
(yaw applied before roll).  The contact point is the minimum over the silhouette of the
vertical (rail-frame) distance to the rail surface; its value is the separation, negative
for interpenetration.  The minimum on a grid of wheel points (0.1 mm) is refined by successive
parabolic interpolation.  For a multi-point contact, ``wheel_rail_contacts`` keeps every local
minimum of the gap on that grid, each refined in the same way, less those whose barrier (the
largest gap between a minimum and a deeper neighbouring one) exceeds them by less than a
tolerance, and the refined barriers between neighbouring minima.

Curvatures (convex positive, 1/m): wheel profile ``k_w``, wheel rolling direction
``cos(delta)/r`` (Meusnier, delta = angle between the wheel's surface normal and its radius),
rail profile ``k_r``, rail rolling direction 0.  Hertz sums A = 0.5 cos(delta)/r,
B = 0.5 (k_w + k_r); yaw enters the curvatures at second order and is neglected there.

References
----------
J. J. Kalker, Wheel-rail rolling contact theory, Wear 144 (1991) 243-261 (contact geometry).
A. A. Shabana, K. E. Zaazaa, H. Sugiyama, Railroad Vehicle Dynamics, CRC 2008, ch. 4 (profile
geometry, contact-point lead of a yawed wheel).
EN 15302:2008+A1:2010, Railway applications - Method for determining the equivalent conicity.
"""

from dataclasses import dataclass, fields

import numpy as np
import xarray as xr

from dynamics.contact.checks import finite
from dynamics.contact.profiles import ProfileError, check_orientation

SIDES = ("left", "right")
WHEEL_SAMPLE_SPACING = 1.0e-4  # m, grid of the global search before refinement
ROLL_BRACKET = 0.05  # rad, largest wheelset roll searched by rigid_wheelset_contact
MERGE_TOLERANCE = 1.0e-7  # m, barrier below which wheel_rail_contacts merges a local minimum of the gap


class ContactGeometryError(ValueError):
    """A pose or profile pair for which no contact point can be defined."""


@dataclass(frozen=True)
class ContactPoint:
    """Contact between one wheel and one rail; every field an array over the contacts.

    Attributes
    ----------
    wheel_contact_y : lateral position on the wheel profile from the nominal rolling circle [m]
    rail_contact_y : lateral position on the rail profile from its origin [m]
    contact_y, contact_z : contact point on the rail surface in the side frame [m]
    contact_x : longitudinal position ahead of the wheel's axle (yaw lead) [m]
    rolling_radius : wheel radius at the contact point [m]
    contact_angle : angle of the contact plane, positive falling towards the track centre [rad]
    separation : vertical distance wheel-rail, negative for interpenetration [m]
    wheel_curvature_lateral, wheel_curvature_rolling : principal curvatures of the wheel [m-1]
    rail_curvature_lateral : profile curvature of the rail [m-1] (rolling direction: 0)
    A, B : Hertz curvature sums in the rolling and lateral directions [m-1]
    valid : True where the contact point lies inside the valid ranges of both splines
    """

    wheel_contact_y: np.ndarray
    rail_contact_y: np.ndarray
    contact_y: np.ndarray
    contact_z: np.ndarray
    contact_x: np.ndarray
    rolling_radius: np.ndarray
    contact_angle: np.ndarray
    separation: np.ndarray
    wheel_curvature_lateral: np.ndarray
    wheel_curvature_rolling: np.ndarray
    rail_curvature_lateral: np.ndarray
    A: np.ndarray
    B: np.ndarray
    valid: np.ndarray


def _check_pair(wheel, rail):
    if wheel.kind != "wheel" or rail.kind != "rail":
        raise ProfileError(
            f"expected a wheel and a rail profile, got {wheel.kind} {wheel.name!r} and {rail.kind} {rail.name!r}"
        )
    check_orientation(wheel)
    check_orientation(rail)


def _silhouette(wheel, s, nominal_radius, yaw):
    """Wheel silhouette (y, z) relative to the rolling-circle centre, lead x, and r, r' at ``s``."""
    r = nominal_radius - wheel.height(s)
    dr = -wheel.slope(s)
    t = np.tan(yaw)
    q = dr * t
    if np.any(np.abs(q) >= 1.0):
        raise ContactGeometryError(
            f"yaw {np.max(np.abs(yaw)):.3g} rad: wheel profile slope times tan(yaw) reaches 1, "
            "the projected profile is undefined"
        )
    y = s * np.cos(yaw) - r * q * np.sin(yaw)
    z = -r * np.sqrt(1.0 - q**2)
    x = -(s + r * dr) * np.sin(yaw)
    return y, z, x, r, dr


def _rail_height(rail, u):
    """Rail surface height [m] at rail-frame ``u``: spline inside its range, polyline outside."""
    inside = (u >= rail.y_min) & (u <= rail.y_max)
    polyline = np.interp(u, rail.points_y, rail.points_z, left=-np.inf, right=-np.inf)
    return np.where(inside, rail.height(np.clip(u, rail.y_min, rail.y_max)), polyline), inside


def _gaps(wheel, rail, s, r0, yaw, rel_y, rel_z, rel_roll):
    """Vertical gap in the rail frame for wheel points ``s`` and the wheel's relative pose."""
    ys, zs, *_ = _silhouette(wheel, s, r0, yaw)
    c, sn = np.cos(rel_roll), np.sin(rel_roll)
    u = rel_y + c * ys - sn * zs
    w = rel_z + sn * ys + c * zs
    height, _ = _rail_height(rail, u)
    return w - height


def _grid_gaps(wheel, rail, s, r0, yaw, rel_y, rel_z, rel_roll):
    """Gaps (n, m) on the wheel grid ``s`` (m,), rail heights interpolated from its dense table."""
    if np.all(yaw == yaw.flat[0]):
        yaw = yaw.flat[0]  # one silhouette for all contacts
    ys, zs, *_ = _silhouette(wheel, s, r0, yaw)
    c, sn = np.cos(rel_roll), np.sin(rel_roll)
    u = rel_y + c * ys - sn * zs
    w = rel_z + sn * ys + c * zs
    y_table, z_table = rail.table
    return w - np.interp(u, y_table, z_table, left=-np.inf, right=-np.inf)


def wheel_rail_contact(
    wheel,
    rail,
    wheel_lateral,
    wheel_vertical,
    wheel_roll=0.0,
    wheel_yaw=0.0,
    rail_lateral=0.0,
    rail_vertical=0.0,
    rail_roll=0.0,
    *,
    nominal_radius,
):
    """Contact point between one wheel and one rail, vectorised over poses (side frame).

    Parameters
    ----------
    wheel, rail : Profile
    wheel_lateral, wheel_vertical : array_like
        Position of the centre of the wheel's nominal rolling circle in the side frame [m].
    wheel_roll, wheel_yaw : array_like
        Wheel roll (counter-clockwise in the side frame) and yaw [rad].
    rail_lateral, rail_vertical : array_like
        Position of the rail profile origin in the side frame [m].
    rail_roll : array_like
        Rail roll [rad], e.g. a cant ``+1/40`` turns the rail top towards the track centre.
    nominal_radius : float
        Nominal rolling radius r0 [m].

    Returns
    -------
    ContactPoint
        Arrays of the broadcast shape of the poses.  ``separation`` is measured along the rail's
        own vertical (the track vertical for an unrolled rail).

    Raises
    ------
    ValueError
        NaN or infinite pose.
    ContactGeometryError
        No point of the wheel lies laterally over the rail.
    ProfileError
        Profiles of the wrong kind or orientation.
    """
    _check_pair(wheel, rail)
    names = ("wheel_lateral", "wheel_vertical", "wheel_roll", "wheel_yaw", "rail_lateral", "rail_vertical", "rail_roll")
    values = [wheel_lateral, wheel_vertical, wheel_roll, wheel_yaw, rail_lateral, rail_vertical, rail_roll]
    pose = np.broadcast_arrays(*[finite(n, v) for n, v in zip(names, values)])
    shape = pose[0].shape
    wy, wz, wr, psi, ry, rz, rr = (p.reshape(-1, 1) for p in pose)
    c, sn = np.cos(rr), np.sin(rr)
    rel_y = c * (wy - ry) + sn * (wz - rz)
    rel_z = -sn * (wy - ry) + c * (wz - rz)
    rel_roll = wr - rr
    point = _search(wheel, rail, nominal_radius, psi, rel_y, rel_z, rel_roll)
    contact_angle = point.pop("rail_contact_angle") + rr[:, 0]
    u, h = point["rail_contact_y"], point.pop("rail_height")
    point["contact_y"] = ry[:, 0] + c[:, 0] * u - sn[:, 0] * h
    point["contact_z"] = rz[:, 0] + sn[:, 0] * u + c[:, 0] * h
    point["contact_angle"] = contact_angle
    return ContactPoint(**{f.name: point[f.name].reshape(shape) for f in fields(ContactPoint)})


@dataclass(frozen=True)
class ContactPatches(ContactPoint):
    """Contact patches between one wheel and one rail: the fields of :class:`ContactPoint` with a
    last axis of patch slots, ordered by ``wheel_contact_y``, and the barriers between them.

    Attributes
    ----------
    barrier : largest gap between the patches of slots k and k + 1 [m], shape (..., slots - 1),
        +inf where either slot is unused
    """

    barrier: np.ndarray


def wheel_rail_contacts(
    wheel,
    rail,
    wheel_lateral,
    wheel_vertical,
    wheel_roll=0.0,
    rail_lateral=0.0,
    rail_vertical=0.0,
    rail_roll=0.0,
    *,
    nominal_radius,
    max_patches=3,
    merge_tolerance=MERGE_TOLERANCE,
):
    """Every local minimum of the wheel/rail gap, one contact patch each, vectorised over poses (no yaw).

    The spline-exact gap on the wheel grid of :func:`wheel_rail_contact` (0.1 mm) has its local
    minima merged (:func:`_gap_minima`) and each remaining one refined as there, kept within
    its grid neighbours; of these the ``max_patches`` deepest are returned, ordered by
    ``wheel_contact_y``. The barrier between two neighbouring patches is the largest gap
    between them, its grid maximum refined in the same way.

    Parameters
    ----------
    wheel, rail, wheel_lateral, wheel_vertical, wheel_roll, rail_lateral, rail_vertical, rail_roll, nominal_radius
        As :func:`wheel_rail_contact` (side frame, [m] and [rad]).
    max_patches : int
        Largest number of patches per pose, at least 1.
    merge_tolerance : float
        [m], >= 0: a minimum whose barrier to a deeper neighbouring minimum exceeds it by less
        is merged into that minimum.

    Returns
    -------
    ContactPatches
        Arrays of the broadcast shape of the poses plus a last axis of ``max_patches`` slots;
        unused slots (at the end) have ``separation = +inf``, ``valid`` False and NaN elsewhere.

    Raises
    ------
    ValueError
        NaN or infinite pose, bad ``max_patches`` or ``merge_tolerance``.
    ContactGeometryError
        No point of the wheel lies laterally over the rail.
    ProfileError
        Profiles of the wrong kind or orientation.
    """
    _check_pair(wheel, rail)
    if int(max_patches) != max_patches or max_patches < 1:
        raise ValueError(f"max_patches: expected an integer >= 1, got {max_patches!r}")
    if not merge_tolerance >= 0.0:
        raise ValueError(f"merge_tolerance: expected a length >= 0 [m], got {merge_tolerance!r}")
    names = ("wheel_lateral", "wheel_vertical", "wheel_roll", "rail_lateral", "rail_vertical", "rail_roll")
    values = [wheel_lateral, wheel_vertical, wheel_roll, rail_lateral, rail_vertical, rail_roll]
    pose = np.broadcast_arrays(*[finite(n, v) for n, v in zip(names, values)])
    shape, n_slots = pose[0].shape, int(max_patches)
    wy, wz, wr, ry, rz, rr = (p.reshape(-1, 1) for p in pose)
    c, sn = np.cos(rr), np.sin(rr)
    rel_y = c * (wy - ry) + sn * (wz - rz)
    rel_z = -sn * (wy - ry) + c * (wz - rz)
    rel_roll = wr - rr
    n_grid = int(np.ceil((wheel.y_max - wheel.y_min) / WHEEL_SAMPLE_SPACING)) + 1
    s_grid = np.linspace(wheel.y_min, wheel.y_max, n_grid)
    g = _gaps(wheel, rail, s_grid, nominal_radius, 0.0, rel_y, rel_z, rel_roll)
    _check_meet(g, rel_y, rel_roll)
    minima = [_gap_minima(row, merge_tolerance) for row in g]
    owner = np.repeat(np.arange(len(minima)), [k.size for k in minima])
    k = np.concatenate(minima)
    # the grid maximum between each minimum and the next one of its pose
    follows = np.nonzero(owner[1:] == owner[:-1])[0]
    top = np.array([k[i] + np.argmax(g[owner[i], k[i] : k[i + 1] + 1]) for i in follows], dtype=int)
    at, who = np.r_[k, top], np.r_[owner, owner[follows]]
    sign = np.r_[np.ones(k.size), -np.ones(top.size)]  # minima, then barriers (maxima of the gap)
    args = (nominal_radius, 0.0, rel_y[who, 0], rel_z[who, 0], rel_roll[who, 0])
    s = _refine(
        lambda s: sign * _gaps(wheel, rail, s, *args),
        s_grid[at],
        s_grid[1] - s_grid[0],
        s_grid[np.maximum(at - 1, 0)],
        s_grid[np.minimum(at + 1, n_grid - 1)],
    )
    point = _contact_at(wheel, rail, s, *args)
    barrier = np.maximum(point["separation"][k.size :], g[owner[follows], top])
    rail_angle, u, h = point.pop("rail_contact_angle"), point["rail_contact_y"], point.pop("rail_height")
    point["contact_y"] = ry[who, 0] + c[who, 0] * u - sn[who, 0] * h
    point["contact_z"] = rz[who, 0] + sn[who, 0] * u + c[who, 0] * h
    point["contact_angle"] = rail_angle + rr[who, 0]
    # per pose the deepest n_slots minima, in the order of the grid (of wheel_contact_y), and
    # the barriers between neighbouring kept ones: the largest of those between them
    kept, slot = [], []
    between = np.full((len(minima), n_slots - 1), np.inf)
    first = 0
    for pose_index, found in enumerate(minima):
        index = first + np.sort(np.argsort(point["separation"][first : first + found.size], kind="stable")[:n_slots])
        kept.extend(index)
        slot.extend(range(index.size))
        # this pose's barriers (every pose has one barrier fewer than minima)
        gaps_between = barrier[first - pose_index : first - pose_index + found.size - 1]
        for j in range(index.size - 1):
            between[pose_index, j] = gaps_between[index[j] - first : index[j + 1] - first].max()
        first += found.size
    kept, slot = np.array(kept, dtype=int), np.array(slot, dtype=int)
    out = {}
    for f in fields(ContactPoint):
        fill = {"separation": np.inf, "valid": False}.get(f.name, np.nan)
        a = np.full((len(minima), n_slots), fill, dtype=bool if f.name == "valid" else float)
        a[owner[kept], slot] = point[f.name][kept]
        out[f.name] = a.reshape(shape + (n_slots,))
    return ContactPatches(**out, barrier=between.reshape(shape + (n_slots - 1,)))


def _gap_minima(g, merge_tolerance):
    """Grid indices of the local minima of the gaps ``g`` (m,) that are kept, increasing.

    A local minimum is a finite ``g[k] <= g[k - 1]`` with ``g[k] < g[k + 1]`` (one neighbour at
    the ends). Its barrier towards each side is the largest gap between it and the nearest
    lower grid point on that side, i.e. the largest gap between it and the deeper neighbouring
    minimum there (infinite without one); the minimum is merged into that neighbour, and
    dropped, when the lower barrier exceeds it by less than ``merge_tolerance``. The deepest
    minimum is always kept, and the outcome does not depend on the order of the merges.
    """
    left, right = np.r_[np.inf, g[:-1]], np.r_[g[1:], np.inf]
    kept = []
    for k in np.nonzero(np.isfinite(g) & (g <= left) & (g < right))[0]:
        barrier = np.inf
        lower = np.nonzero(g[:k] < g[k])[0]
        if lower.size:
            barrier = g[lower[-1] + 1 : k + 1].max()
        lower = np.nonzero(g[k + 1 :] < g[k])[0]
        if lower.size:
            barrier = min(barrier, g[k : k + 1 + lower[0]].max())
        if barrier - g[k] >= merge_tolerance:
            kept.append(k)
    return np.array(kept, dtype=int)


def _search(wheel, rail, r0, yaw, rel_y, rel_z, rel_roll):
    """Global grid search and parabolic refinement of the minimum gap (rail frame), shape (n, 1)."""
    n_grid = int(np.ceil((wheel.y_max - wheel.y_min) / WHEEL_SAMPLE_SPACING)) + 1
    s_grid = np.linspace(wheel.y_min, wheel.y_max, n_grid)
    g = _grid_gaps(wheel, rail, s_grid, r0, yaw, rel_y, rel_z, rel_roll)
    _check_meet(g, rel_y, rel_roll)
    args = (r0, yaw[:, 0], rel_y[:, 0], rel_z[:, 0], rel_roll[:, 0])
    s = _refine(
        lambda s: _gaps(wheel, rail, s, *args),
        s_grid[np.argmin(g, axis=1)],
        s_grid[1] - s_grid[0],
        wheel.y_min,
        wheel.y_max,
    )
    return _contact_at(wheel, rail, s, *args)


def _check_meet(g, rel_y, rel_roll):
    """Raise :class:`ContactGeometryError` for a pose (row of the grid gaps ``g``) with no wheel point over the rail."""
    meet = np.isfinite(g).any(axis=1)
    if not np.all(meet):
        bad = int(np.argmin(meet))
        raise ContactGeometryError(
            f"wheel and rail never meet: no wheel point over the rail for relative lateral "
            f"position {rel_y[bad, 0]:.4f} m, relative roll {rel_roll[bad, 0]:.4f} rad"
        )


def _refine(gap, s, h, lower, upper):
    """Minimum of ``gap`` near the grid point ``s`` (grid spacing ``h``) by successive parabolic interpolation.

    Five steps to the vertex of the parabola through ``gap(s - h), gap(s), gap(s + h)``, each
    limited to the bracket, with brackets h, h/4, ...: the vertex converges quadratically.
    Every point is kept in ``[lower, upper]`` (scalars or arrays of the shape of ``s``).
    """
    for _ in range(5):
        gm, g0, gp = (gap(np.clip(s + d, lower, upper)) for d in (-h, 0.0, h))
        curv = gp - 2.0 * g0 + gm
        with np.errstate(invalid="ignore", divide="ignore"):
            step = np.where(curv > 0.0, -0.5 * h * (gp - gm) / curv, 0.0)
        step = np.where(np.isfinite(step), np.clip(step, -h, h), 0.0)
        s = np.clip(s + step, lower, upper)
        h *= 0.25
    return s


def _contact_at(wheel, rail, s, r0, yaw, rel_y, rel_z, rel_roll):
    """Contact quantities (rail frame) at the wheel points ``s`` of poses given as 1-D arrays."""
    ys, zs, xs, r, dr = _silhouette(wheel, s, r0, yaw)
    c, sn = np.cos(rel_roll), np.sin(rel_roll)
    u = rel_y + c * ys - sn * zs
    w = rel_z + sn * ys + c * zs
    height, inside = _rail_height(rail, u)
    u_spline = np.clip(u, rail.y_min, rail.y_max)
    on_wheel = (s > wheel.y_min) & (s < wheel.y_max)
    k_wheel = wheel.convex_curvature(s)
    k_rail = rail.convex_curvature(u_spline)
    k_rolling = 1.0 / (r * np.sqrt(1.0 + dr**2))
    return {
        "wheel_contact_y": s,
        "rail_contact_y": u,
        "rail_height": height,
        "contact_x": xs,
        "rolling_radius": r,
        "rail_contact_angle": np.arctan(rail.slope(u_spline)),
        "separation": w - height,
        "wheel_curvature_lateral": k_wheel,
        "wheel_curvature_rolling": k_rolling,
        "rail_curvature_lateral": k_rail,
        "A": 0.5 * k_rolling,
        "B": 0.5 * (k_wheel + k_rail),
        "valid": inside & on_wheel,
    }


def rail_placement(rail, *, gauge, gauge_height=0.014, rail_cant=0.0):
    """Side-frame position of the rail profile origin for a track of given gauge.

    The rail, rolled by ``rail_cant`` about its origin, is placed with its highest point at
    ``z = 0`` and its gauge face, ``gauge_height`` below that point, at ``y = gauge / 2``.  The
    gauge face is found on the polyline of all profile points (gauge faces are steeper than the
    spline's valid range).

    Returns
    -------
    (float, float)
        Lateral and vertical position of the rail profile origin [m].
    """
    c, sn = np.cos(rail_cant), np.sin(rail_cant)
    y = c * rail.points_y - sn * rail.points_z
    z = sn * rail.points_y + c * rail.points_z
    i_top = int(np.argmax(z))
    depth = z[i_top] - gauge_height
    gauge_side = np.nonzero(z[: i_top + 1] <= depth)[0]
    if gauge_side.size == 0:
        raise ProfileError(f"{rail.name}: gauge face does not reach {gauge_height * 1e3:.1f} mm below the rail top")
    i = gauge_side[-1]
    y_gauge = y[i] + (depth - z[i]) * (y[i + 1] - y[i]) / (z[i + 1] - z[i])
    return 0.5 * gauge - y_gauge, -z[i_top]


def _wheel_poses(y, roll, vertical, half_spacing):
    """Side-frame rolling-circle centres and rolls of the left and right wheels."""
    c, sn = np.cos(roll), np.sin(roll)
    left = (y + half_spacing * c, vertical + half_spacing * sn, roll)
    right = (half_spacing * c - y, vertical - half_spacing * sn, -roll)
    return left, right


def rigid_wheelset_contact(
    wheel,
    rail,
    lateral_displacement,
    yaw=0.0,
    *,
    nominal_radius,
    back_to_back,
    gauge,
    gauge_height=0.014,
    rail_cant=0.0,
):
    """Contact geometry of a rigid wheelset on a rigid track, both wheels touching.

    For each lateral displacement ``y`` the wheelset roll ``phi`` and the height of its centre
    ``z`` solve ``g_left(y, z, phi) = g_right(y, z, phi) = 0``: a vertical shift changes both
    gaps equally, so ``phi`` is the root of ``g_left - g_right`` (monotonic in ``phi``; bracketed
    Illinois iteration) and ``z`` follows from ``g_left = 0``.

    Parameters
    ----------
    wheel, rail : Profile
        The same profiles on both sides (mirrored for the right side).
    lateral_displacement : float or array_like
        Wheelset lateral displacement, positive to the left [m].
    yaw : float
        Wheelset yaw [rad] (enters through the projected wheel profile).
    nominal_radius : float
        Nominal rolling radius r0 [m].
    back_to_back : float
        Distance between the inner faces of the wheels [m]; the nominal rolling circles lie
        ``-wheel.back_face_y`` outside them.
    gauge : float
        Track gauge [m], measured between the gauge faces ``gauge_height`` [m] below the rail top.
    rail_cant : float
        Rail inclination [rad] applied to the rail profile, positive towards the track centre
        (0 for a profile supplied already canted).

    Returns
    -------
    xarray.Dataset
        Dimension ``side`` (``left``, ``right``) and, for an array input, ``lateral_displacement``.
        Per side: ``wheel_contact_y`` (from the nominal rolling circle, positive towards the field
        side), ``rail_contact_y`` (from the rail profile origin, same sense), ``contact_y``
        (track frame, positive to the left), ``rolling_radius``, ``contact_angle`` (positive when
        the contact plane falls towards the track centre), curvatures, ``A``, ``B``.  Per
        wheelset: ``roll`` (positive left wheel up), ``vertical_position`` (centre height above
        the rail tops), ``rolling_radius_difference`` (left minus right) and
        ``contact_angle_difference`` (left minus right).

    Raises
    ------
    ContactGeometryError
        No roll within +-0.05 rad brings both wheels into contact, or a contact point falls
        outside the valid range of a profile spline (e.g. flange climbing).
    """
    y_in = finite("lateral_displacement", lateral_displacement)
    yaw = float(finite("yaw", yaw))
    for key, value in dict(
        nominal_radius=nominal_radius, back_to_back=back_to_back, gauge=gauge, gauge_height=gauge_height
    ).items():
        if not np.isfinite(value) or value <= 0.0:
            raise ValueError(f"{key}: expected a positive number, got {value!r}")
    _check_pair(wheel, rail)
    y = np.atleast_1d(y_in).ravel()
    half_spacing = 0.5 * back_to_back - wheel.back_face_y
    rail_y, rail_z = rail_placement(rail, gauge=gauge, gauge_height=gauge_height, rail_cant=rail_cant)

    def contacts(roll, vertical):
        left, right = _wheel_poses(y, roll, vertical, half_spacing)
        return tuple(
            wheel_rail_contact(wheel, rail, wy, wz, wr, yaw, rail_y, rail_z, rail_cant, nominal_radius=nominal_radius)
            for wy, wz, wr in (left, right)
        )

    def mismatch(roll):
        left, right = contacts(roll, np.full_like(y, nominal_radius))
        return left.separation - right.separation

    lo, hi = np.full_like(y, -ROLL_BRACKET), np.full_like(y, ROLL_BRACKET)
    f_lo, f_hi = mismatch(lo), mismatch(hi)
    if np.any(f_lo * f_hi > 0.0):
        i = int(np.argmax(f_lo * f_hi > 0.0))
        raise ContactGeometryError(
            f"lateral displacement {y[i]:.4f} m: no wheelset roll within "
            f"+-{ROLL_BRACKET} rad with both wheels in contact"
        )
    roll = lo
    for _ in range(60):  # Illinois variant of regula falsi, superlinear
        roll = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        f = mismatch(roll)
        if np.all(np.abs(f) < 1e-12):
            break
        left_side = f * f_lo > 0.0
        lo, f_lo, f_hi = (
            np.where(left_side, roll, lo),
            np.where(left_side, f, f_lo),
            np.where(left_side, 0.5 * f_hi, f_hi),
        )
        hi, f_hi, f_lo = (
            np.where(left_side, hi, roll),
            np.where(left_side, f_hi, f),
            np.where(left_side, f_lo, 0.5 * f_lo),
        )
    left0, _ = contacts(roll, np.full_like(y, nominal_radius))
    vertical = nominal_radius - left0.separation
    left, right = contacts(roll, vertical)
    for side, point in zip(SIDES, (left, right)):
        if not point.valid.all():
            i = int(np.argmin(point.valid))
            raise ContactGeometryError(
                f"lateral displacement {y[i]:.4f} m: {side} contact point outside the valid "
                f"range of a profile (wheel y = {point.wheel_contact_y[i] * 1e3:.2f} mm, rail "
                f"y = {point.rail_contact_y[i] * 1e3:.2f} mm)"
            )
    return _wheelset_dataset(y, y_in.ndim == 0, roll, vertical, left, right)


_SIDE_VARIABLES = {
    "wheel_contact_y": ("m", "contact point on the wheel, lateral from the nominal rolling circle"),
    "rail_contact_y": ("m", "contact point on the rail, lateral from the rail profile origin"),
    "contact_y": ("m", "contact point, lateral position in the track frame"),
    "contact_z": ("m", "contact point, height above the rail top"),
    "rolling_radius": ("m", "rolling radius at the contact point"),
    "contact_angle": ("rad", "contact angle, positive falling towards the track centre"),
    "wheel_curvature_lateral": ("m-1", "wheel profile curvature at the contact, convex positive"),
    "wheel_curvature_rolling": ("m-1", "wheel curvature in the rolling direction"),
    "rail_curvature_lateral": ("m-1", "rail profile curvature at the contact, convex positive"),
    "A": ("m-1", "Hertz curvature sum, rolling direction"),
    "B": ("m-1", "Hertz curvature sum, lateral direction"),
}


WHEELSET_TRACK_KEYS = ("nominal_rolling_radius", "back_to_back", "gauge", "gauge_height", "rail_cant")
"""Keys of a contact parameter set that place a rigid wheelset on its track."""


def track_wheelset_contact(wheel, rail, lateral_displacement, contact_values, yaw=0.0):
    """:func:`rigid_wheelset_contact` with the wheelset and track of a contact parameter set
    (:data:`WHEELSET_TRACK_KEYS`: nominal rolling radius, back-to-back, gauge, gauge height, cant)."""
    c = contact_values
    return rigid_wheelset_contact(
        wheel,
        rail,
        lateral_displacement,
        yaw,
        nominal_radius=c["nominal_rolling_radius"],
        back_to_back=c["back_to_back"],
        gauge=c["gauge"],
        gauge_height=c["gauge_height"],
        rail_cant=c["rail_cant"],
    )


def _wheelset_dataset(y, scalar, roll, vertical, left, right):
    dims = ("side", "lateral_displacement")
    data = {}
    for name, (units, long_name) in _SIDE_VARIABLES.items():
        values = np.stack([getattr(left, name), getattr(right, name)])
        if name in ("contact_y",):
            values = values * np.array([[1.0], [-1.0]])  # side frames to the track frame
        data[name] = (dims, values, {"units": units, "long_name": long_name})
    per_wheelset = {
        "roll": (roll, "rad", "wheelset roll angle, positive left wheel up"),
        "vertical_position": (vertical, "m", "height of the wheelset centre above the rail tops"),
        "rolling_radius_difference": (
            left.rolling_radius - right.rolling_radius,
            "m",
            "rolling radius difference, left minus right",
        ),
        "contact_angle_difference": (
            left.contact_angle - right.contact_angle,
            "rad",
            "contact angle difference, left minus right",
        ),
    }
    for name, (values, units, long_name) in per_wheelset.items():
        data[name] = (dims[1:], values, {"units": units, "long_name": long_name})
    coords = {
        "side": ("side", list(SIDES)),
        "lateral_displacement": (
            "lateral_displacement",
            y,
            {"units": "m", "long_name": "wheelset lateral displacement, positive to the left"},
        ),
    }
    ds = xr.Dataset(data, coords=coords)
    return ds.isel(lateral_displacement=0) if scalar else ds


def equivalent_conicity(lateral_displacement, rolling_radius_difference, amplitude, n_phase=721):
    """Equivalent conicity by harmonic linearisation of the rolling-radius difference.

    For a sinusoidal wheelset motion ``y = a sin(theta)`` the first harmonic of ``dr(y)`` gives

        lambda_e(a) = 1 / (2 pi a) * int_0^{2 pi} dr(a sin theta) sin(theta) d theta,

    which is the slope of the least-squares line ``dr = 2 lambda y`` along that motion and is
    exact (``lambda_e = lambda``) for a linear ``dr = 2 lambda y``.  EN 15302 defines the
    equivalent conicity from the wavelength of the kinematic (Klingel) oscillation of amplitude
    ``a``; its Annex C regresses ``dr`` over the motion in this way, Annex B integrates the
    nonlinear Klingel equation; they coincide to first harmonic order.

    Parameters
    ----------
    lateral_displacement, rolling_radius_difference : array_like
        Tabulated ``dr(y)`` [m], ``y`` increasing; linear interpolation between points.
    amplitude : float or array_like
        Amplitude ``a`` [m] (EN 15302 reports 3 mm), within the tabulated range.
    n_phase : int
        Trapezoidal points over one period.

    Returns
    -------
    ndarray or float
        Equivalent conicity [1].

    References
    ----------
    EN 15302:2008+A1:2010, sections 4-5 and Annexes B, C.  A. Gelb, W. E. Vander Velde,
    Multiple-input describing functions and nonlinear system design, McGraw-Hill 1968, ch. 2.
    """
    y = finite("lateral_displacement", lateral_displacement)
    dr = finite("rolling_radius_difference", rolling_radius_difference)
    a = finite("amplitude", amplitude)
    if y.ndim != 1 or y.shape != dr.shape or np.any(np.diff(y) <= 0.0):
        raise ValueError("lateral_displacement must be increasing and match rolling_radius_difference")
    if np.any(a <= 0.0) or np.any(a > min(-y[0], y[-1])):
        raise ValueError(f"amplitude: expected 0 < a <= {min(-y[0], y[-1])} m (tabulated range), got {amplitude!r}")
    theta = np.linspace(0.0, 2.0 * np.pi, n_phase)
    a_col = np.atleast_1d(a)[:, None]
    integrand = np.interp(a_col * np.sin(theta), y, dr) * np.sin(theta)
    lam = np.trapezoid(integrand, theta, axis=1) / (2.0 * np.pi * a_col[:, 0])
    return lam.reshape(np.shape(a))


FLANGE_CONTACT_ANGLE = np.radians(45.0)
"""Contact angle [rad] above which a contact counts as flange contact."""


def flange_contact_onset(lateral_displacement, wheel_contact_y, contact_angle, min_angle=FLANGE_CONTACT_ANGLE):
    """Smallest positive lateral displacement [m] with the flanging wheel in flange contact.

    Flange contact: contact angle above ``min_angle`` (default 45 deg: treads run below about
    10 deg, the flange root at 20-30 deg, the flange face of new profiles at 60-70 deg), reached
    at a jump of the contact point towards the flange (negative ``wheel_contact_y``).

    Parameters
    ----------
    lateral_displacement : array_like
        Increasing wheelset displacements [m] (the resolution of the result).
    wheel_contact_y : array_like
        Contact position on the flanging wheel (the left wheel for positive displacement) [m].
    contact_angle : array_like
        Contact angle on that wheel [rad].
    min_angle : float
        Contact angle counted as flange contact [rad].

    Returns
    -------
    float or None
        The first displacement in flange contact, or None when there is none in the range.
    """
    y = finite("lateral_displacement", lateral_displacement)
    s = finite("wheel_contact_y", wheel_contact_y)
    gamma = finite("contact_angle", contact_angle)
    if not y.shape == s.shape == gamma.shape or np.any(np.diff(y) <= 0.0):
        raise ValueError("lateral_displacement must be increasing and match the contact arrays")
    flange = np.nonzero((gamma > min_angle) & (y > 0.0) & (s < 0.0))[0]
    return float(y[flange[0]]) if flange.size else None


_TABLE_FIELDS = ("wheel_contact_y", "rail_contact_y", "rolling_radius", "contact_angle", "separation", "A", "B")


TABLE_BLOCK_POSES = 1024
"""Poses per call of :func:`wheel_rail_contact` in :meth:`ContactTable.build` (memory bound)."""


@dataclass(frozen=True, eq=False)
class ContactTable:
    """Contact quantities tabulated over the wheel's pose relative to its rail.

    The relative pose is exact for any rail displacement and roll: the wheel's rolling-circle
    centre in the rail frame, ``(eta, zeta) = R(-phi_r) (c_w - o_r)``, and the relative roll
    ``phi_w - phi_r``.  A vertical shift changes only the separation, by exactly the shift, so
    the table spans ``eta`` and the relative roll at ``zeta = r0`` and is interpolated
    bilinearly; yaw is not tabulated (it enters the cross-section at second order, see the
    module docstring).  Jumps of the contact point are smeared over one lateral cell.

    Attributes
    ----------
    lateral, roll : ndarray
        Uniform grids of ``eta`` [m] and relative roll [rad].
    values : ndarray
        Shape (n_lateral, n_roll, 7): ``wheel_contact_y`` [m], ``rail_contact_y`` [m],
        ``rolling_radius`` [m], contact angle in the rail frame [rad], separation at
        ``zeta = r0`` [m], ``A`` and ``B`` [m-1].
    nominal_radius : float
    """

    lateral: np.ndarray
    roll: np.ndarray
    values: np.ndarray
    nominal_radius: float

    @classmethod
    def build(cls, wheel, rail, *, nominal_radius, lateral_range, roll_range, n_lateral=401, n_roll=21):
        """Tabulate :func:`wheel_rail_contact` on ``lateral_range`` x ``roll_range`` [m, rad].

        In blocks of lateral positions of at most :data:`TABLE_BLOCK_POSES` poses: the search's
        temporaries (poses x profile samples) stay bounded (the whole 481 x 21 grid at once
        peaked at 401 MiB traced); each pose is searched on its own, so the table is the same.
        """
        lateral = np.linspace(*lateral_range, n_lateral)
        roll = np.linspace(*roll_range, n_roll)
        eta, phi = np.meshgrid(lateral, roll, indexing="ij")
        values = np.empty((n_lateral, n_roll, len(_TABLE_FIELDS)))
        rows = max(1, TABLE_BLOCK_POSES // n_roll)
        for i in range(0, n_lateral, rows):
            block, r0 = slice(i, i + rows), nominal_radius
            point = wheel_rail_contact(wheel, rail, eta[block], r0, phi[block], nominal_radius=r0)
            if not point.valid.all():
                raise ContactGeometryError(
                    "contact table: poses outside the valid profile ranges; narrow lateral_range or roll_range"
                )
            values[block] = np.stack([getattr(point, name) for name in _TABLE_FIELDS], axis=-1)
        return cls(lateral, roll, values, float(nominal_radius))

    def evaluate(self, wheel_lateral, wheel_vertical, wheel_roll, rail_lateral, rail_vertical, rail_roll):
        """Contact of wheels posed as in :func:`wheel_rail_contact` (no yaw), by interpolation.

        Returns
        -------
        dict
            Arrays of the input shape: ``wheel_contact_y``, ``rail_contact_y``,
            ``rolling_radius``, ``contact_angle`` (side frame), ``separation`` [m, rad] and the
            Hertz sums ``A``, ``B`` [m-1].

        Raises
        ------
        ValueError
            A pose outside the table (NaN included), naming the quantity.
        """
        c, sn = np.cos(rail_roll), np.sin(rail_roll)
        dy, dz = np.subtract(wheel_lateral, rail_lateral), np.subtract(wheel_vertical, rail_vertical)
        eta = c * dy + sn * dz
        zeta = c * dz - sn * dy
        phi = np.subtract(wheel_roll, rail_roll)
        lat, rol = self.lateral, self.roll
        fi = (eta - lat[0]) / (lat[1] - lat[0])
        fj = (phi - rol[0]) / (rol[1] - rol[0])
        if not (np.all((fi >= 0.0) & (fi <= lat.size - 1)) and np.all((fj >= 0.0) & (fj <= rol.size - 1))):
            raise ValueError(
                f"contact table: relative lateral position {eta} m or relative roll {phi} rad outside "
                f"[{lat[0]}, {lat[-1]}] m x [{rol[0]}, {rol[-1]}] rad (or not finite)"
            )
        i = np.minimum(fi.astype(int), lat.size - 2)
        j = np.minimum(fj.astype(int), rol.size - 2)
        u, v = (fi - i)[..., None], (fj - j)[..., None]
        T = self.values
        out = (T[i, j] * (1.0 - v) + T[i, j + 1] * v) * (1.0 - u) + (T[i + 1, j] * (1.0 - v) + T[i + 1, j + 1] * v) * u
        result = dict(zip(_TABLE_FIELDS, np.moveaxis(out, -1, 0)))
        result["contact_angle"] = result["contact_angle"] + rail_roll
        result["separation"] = result["separation"] + (zeta - self.nominal_radius)
        return result
