"""Multi-point wheel/rail contact for the time loop: every local minimum of the gap a Hertz patch.

:class:`MultiPointContact` has the interface of :class:`dynamics.contact.model.WheelRailContact`
but searches the contact online, in one compiled loop (numba) over the wheels, instead of
interpolating one contact point from a table: the global minimum of the gap jumps across the
wheel where two minima have the same depth (S1002 on UIC60 1:40 near the centred wheel, at the
flange root and at the flange), and a table blends the two contacts inside the cell of the
jump, through points of the wheel that touch nothing.

Profiles. Sampled once, at build time, every 1 um: the wheel's height h = r0 - r, slope and
second derivative of its spline, each with its derivative, interpolated by cubic Hermite
polynomials; the rail's height (the spline on its valid range, the point polyline outside, as
:func:`dynamics.contact.geometry.wheel_rail_contact`) and the spline's slope and second
derivative at the position clipped to the valid range, likewise; the rail height also every
10 um for the search grid. Measured against the splines: heights within 1.1e-12 m, slopes
3e-9, curvatures 2e-5 m-1 (10 MB of tables).

Search, for the wheel's pose relative to its rail (eta, zeta, relative roll, as
:class:`dynamics.contact.geometry.ContactTable`): the vertical gap along the rail's vertical
and its slope on a wheel grid every 0.75 mm over the part of the wheel that can lie over the
rail in the ranges. A minimum or maximum lies in each cell where the slope changes sign, a
minimum at an end of the rail where the gap rises inwards; a cell whose ends slope alike but
whose cubic (gaps and slopes at the ends) has two stationary points inside is sampled every
0.1 mm for a dip narrower than the cell. Each extremum is the root of the gap's slope in its
bracket (the slope of the interpolated gap, its derivative from the curvature columns), found
by Newton's method safeguarded by bisection to 1e-12 m; where the tables' slopes do not change
sign across the bracket (a minimum at an end of the rail) it is refined as in
:func:`dynamics.contact.geometry.wheel_rail_contacts`: samples every 0.1 mm in its bracket,
then five successive parabolic steps from the best one. The roots lie within 4.5e-11 m of the
splines' own (99 % within 2.1e-12 m; the parabolic steps 2.7e-10 m, 99 % 9.9e-11 m), after
five to seven slope evaluations instead of 23 gap samples. The minima are merged by the
reference's rule (a
minimum whose barrier, the largest gap between it and a deeper neighbouring minimum, exceeds
it by less than the merge tolerance is dropped), the ``max_patches`` deepest become the
patches, ordered by their position on the wheel, and the largest maximum between two of them
is their barrier. Curvature sums as in the geometry module: A = 0.5 cos(delta) / r,
B = 0.5 (k_w + k_r).

Shared interpenetration. Hertz on each minimum's own interpenetration -separation would make
the loads jump where a minimum appears or vanishes (a fold of the gap) while the wheel is
pressed into the rail: near the centred S1002/UIC60 wheel, held at the height of 50 um
interpenetration at eta0 - 0.3 mm, the total normal force falls from 187 kN to 56 kN between
two poses 2 um apart, where the tread minimum vanishes 70 um deep. Where the gap at the barrier
between two minima is negative, their interpenetration regions have joined: each patch keeps
its depth below the barrier, and the interpenetration above it, -barrier, is counted once and
shared in proportion to the squares of those depths (more patches level by level: going up
the gap's levels, the sets of minima whose regions have joined are raised together from one
barrier to the next, each rise shared in proportion to the squares of the shares held). The
patch interpenetrations p_i are continuous in the pose: a vanishing minimum's p_i goes to
zero with its depth below the barrier, and a minimum dropped by the merge tolerance (1e-7 m)
held a fraction of order (1e-7 m / the other's depth)**2 of the joined part. Patches
separated by a barrier above the rail have p_i = max(-separation_i, 0), and one patch the law
of :class:`~dynamics.contact.model.WheelRailContact`.

Normal and tangential contact per patch, with its p_i, as :mod:`dynamics.contact.model`:
N = K p**(3/2), K = C_H(A, B) cos(gamma_r)**(3/2) with gamma_r the contact angle relative to
the rail; a = a_1 N**(1/3), b = b_1 N**(1/3); f11 = G a b C11, f22 = G a b C22,
f23 = G (a b)**(3/2) C23, f33 = G (a b)**2 C33; friction limit mu N. C_H and the semi-axes
a_1, b_1 at 1 N depend on A and B through B/A and the scale A + B only (C_H ~ (A + B)**(-1/2),
a_1, b_1 ~ (A + B)**(-1/3)), and through B/A only via the ellipse's axis ratio k, which the
normal module finds by linear interpolation in ln(B/A) of its own inversion table
(:func:`dynamics.contact.normal._axis_ratio_table`). The kernel reads k from that table in the
same way and interpolates C_H, a_1, b_1, tabulated at build time from
:func:`normal.hertz_constant` and :func:`normal.hertz_ellipse` at A + B = 1 every 0.001 in
ln k (smooth in ln k), by cubic Hermite polynomials: largest relative error against the
general modules 1e-10 (linear interpolation on 8001 points uniform in ln(B/A) gives 1.1e-7,
too coarse to reproduce the single-point model to 1e-9 at its nodes). Kalker's C_ij
(:func:`dynamics.contact.creep.kalker_coefficients`), piecewise linear in the table coordinate
of a/b = a_1/b_1 with kinks at its 19 rows and jumps of a few per cent where the asymptotes
take over (a/b < 0.1 or > 10), are interpolated in that coordinate between the rows, as the
creep module does, and on the asymptotes as ln C_ij every 0.001 in ln(a/b): largest error
1.5e-8. A curvature ratio B/A outside 1e-4 ... 1e4 (a curvature sum B <= 0 included: no
Hertz contact, as at a minimum on the end of a concave rail) is clamped into that range and
counted in :attr:`MultiPointContact.clamped_curvatures`; the returned B is the clamped one.

Series compliance c (the rail's residual vertical compliance, one spring per wheel under the
total vertical load W = sum_j cos(gamma_r,j) N_j of its patches) lowers the rail by c W: the
patch interpenetrations are those of the gap raised by c W, and W = sum_j cos(gamma_r,j) N_j(W)
is solved by Newton's method, safeguarded by bisection, to 1e-12 relative. With one patch this
is the law of :class:`~dynamics.contact.model.WheelRailContact`.

Accuracy against the spline-exact search of every minimum with Hertz from the general modules
(``tests/dynamics/contact/test_multipoint.py``; S1002 on UIC60, 1000 random poses over
eta0 +- 10 mm, +- 3 mrad, the deepest point 20-100 um into the rail): total normal force
within 7.4e-10 (median), 1.2e-7 (99 %), 4.4e-5 (largest), loaded patches alike; the
reference's own parabolic steps lie up to 2.7e-10 m from the splines' stationary points. Cost:
``evaluate`` and ``creep_forces`` of eight wheels about 30 us on one core on new poses
(``benchmarks/bench_contact.py``), three quarters of it the kernel.

References
----------
Johnson (1985), Contact Mechanics, section 4.2 (Hertz); Kalker (1990), Shen, Hedrick & Elkins
(1983) (creep forces, :mod:`dynamics.contact.creep`); Zhai (2009) (approach from the vertical
interpenetration).
"""

import functools
import math
from collections import namedtuple

import numba
import numpy as np

from dynamics.contact import creep, normal
from dynamics.contact.checks import finite, positive
from dynamics.contact.geometry import MERGE_TOLERANCE, WHEEL_SAMPLE_SPACING, _check_pair, _rail_height
from dynamics.contact.model import _FIELDS, WheelRailContact, _compliances

PROFILE_SPACING = 1.0e-6  # [m] node spacing of the sampled profiles
SEARCH_PROFILE_SPACING = 1.0e-5  # [m] node spacing of the rail heights read by the search grid
SEARCH_SPACING = 7.5e-4  # [m] wheel grid of the search before refinement
CURVATURE_RATIO_LIMIT = 1.0e4  # B/A clamped into [1/limit, limit]
_HERTZ_SPACING = 1.0e-3  # ln k spacing of the tabulated Hertz factors
_KALKER_LOG_SPACING = 1.0e-3  # ln(a/b) spacing of the tabulated asymptotes
_KALKER_ROWS = np.linspace(0.1, 1.9, 19)  # Kalker's table coordinate of its rows (creep module)
_REFINEMENTS = 5  # parabolic steps, brackets h ... h / 4**4, as the reference search
_STATIONARY_TOLERANCE = 1.0e-12  # [m] last Newton step on the gap's slope
_STATIONARY_ITERATIONS = 30  # Newton/bisection steps before the sampled refinement takes over
_NEWTON_TOLERANCE = 1.0e-12  # relative, total vertical load under a series compliance
_EDGE_TOLERANCE = 1.0e-9  # relative to the range, rounding accepted at the range edges
_EMPTY = np.empty(0)
_N_FIELDS = len(_FIELDS)
(_WHEEL_Y, _RAIL_Y, _RADIUS, _ANGLE, _SEPARATION, _A, _B, _SEMI_A, _SEMI_B) = range(9)
_F11, _F22, _F23, _F33, _NORMAL_FORCE, _FRICTION = range(9, 15)

_Tables = namedtuple(
    "_Tables",
    [
        # arrays, 2-D
        "wheel",  # (n, 6): h, dw h', h', dw h'', h'', dw h''' at the wheel nodes (spacing dw)
        "rail",  # (n, 6): z, dr z', slope, dr z'', z'', dr z''' at the rail nodes (spacing dr), see _rail_table
        "rail_search",  # (n, 2): z, dr z' at the coarser nodes read by the search grid
        "search",  # (n, 3): wheel position s, h - r0 and h' at the search points
        "axis",  # (n, 2): ln(B'/A') >= 0 and ln k at the nodes of the normal module's axis-ratio table
        "hertz",  # (n, 6): ln C_H, dl (ln C_H)', ln a_1, dl (ln a_1)', ln b_1, dl (ln b_1)' on ln k nodes, spacing dl
        "kalker_rows",  # (19, 4): C11, C22, C23, C33 at Kalker's rows
        "kalker_short",  # (n, 4): ln C_ij on the asymptotes for a/b < 0.1, uniform in ln(a/b) up to ln 0.1
        "kalker_long",  # (n, 4): ln C_ij on the asymptotes for a/b > 10, uniform in ln(a/b) from ln 10
        # scalars
        "wheel_origin",
        "wheel_scale",  # 1 / dw
        "rail_origin",
        "rail_scale",  # 1 / dr
        "rail_search_scale",
        "hertz_origin",
        "hertz_scale",  # 1 / dl
        "kalker_short_origin",
        "kalker_long_origin",
        "kalker_step",
        "nominal_radius",
        "refine_step",  # [m] spacing of the points sampled before the refinement
        "lateral_min",  # [m]
        "lateral_max",
        "roll_min",  # [rad]
        "roll_max",
        "merge_tolerance",
        "shear_modulus",
        "friction_coefficient",
    ],
)
_N_ARRAYS = 9
# rows of the scratch arrays: floats, then integers
_G, _DG, _LOWER, _UPPER, _WHERE, _VALUE, _S_MIN, _G_MIN, _G_BAR = range(9)
_PATCH, _KALKER, _SHARE, _RATE, _FORMED = 9, 13, 17, 18, 19
_N_WORK = 20
_KEPT, _LABEL, _MEMBERS, _CLAMPED = range(4)


def _pack(tables):
    """``tables`` (a :class:`_Tables` of arrays and floats) as one float array for the kernel:
    (offset, rows, columns) of each array, the scalars, then the arrays' values."""
    arrays = [np.asarray(a, float) for a in tables[:_N_ARRAYS]]
    offset = 3 * _N_ARRAYS + len(tables) - _N_ARRAYS
    header = []
    for a in arrays:
        header += [offset, *a.shape]
        offset += a.size
    return np.concatenate([header, tables[_N_ARRAYS:], *(a.ravel() for a in arrays)])


@numba.njit(cache=True)
def _array(data, j):
    """Array ``j`` of the packed tables, a view of ``data``."""
    start, rows, columns = int(data[3 * j]), int(data[3 * j + 1]), int(data[3 * j + 2])
    return data[start : start + rows * columns].reshape((rows, columns))


@numba.njit(cache=True)
def _unpack(data):
    """The :class:`_Tables` packed by :func:`_pack`, as views of ``data``."""
    s = data[3 * _N_ARRAYS :]
    return _Tables(
        _array(data, 0), _array(data, 1), _array(data, 2), _array(data, 3), _array(data, 4),
        _array(data, 5), _array(data, 6), _array(data, 7), _array(data, 8),
        s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], s[8], s[9], s[10], s[11], s[12], s[13],
        s[14], s[15], s[16], s[17], s[18],
    )  # fmt: skip


@numba.njit(cache=True, inline="always")
def _hermite(table, column, x):
    """Cubic Hermite interpolation of ``table[:, column]`` with the scaled derivatives in ``column + 1``.

    ``x`` is the position in node units, clamped to the table.
    """
    x = min(max(x, 0.0), table.shape[0] - 1.0)
    i = min(int(x), table.shape[0] - 2)
    t = x - i
    t1 = 1.0 - t
    return t1 * t1 * ((1.0 + 2.0 * t) * table[i, column] + t * table[i, column + 1]) + t * t * (
        (3.0 - 2.0 * t) * table[i + 1, column] - t1 * table[i + 1, column + 1]
    )


@numba.njit(cache=True, inline="always")
def _gap(k, s, eta, zeta, cos_roll, sin_roll):
    """Vertical gap wheel-rail in the rail frame at wheel point ``s`` [m]; +inf where no rail."""
    zs = _hermite(k.wheel, 0, (s - k.wheel_origin) * k.wheel_scale) - k.nominal_radius
    u = eta + cos_roll * s - sin_roll * zs
    x = (u - k.rail_origin) * k.rail_scale
    if not 0.0 <= x <= k.rail.shape[0] - 1.0:
        return np.inf
    return zeta + sin_roll * s + cos_roll * zs - _hermite(k.rail, 0, x)


@numba.njit(cache=True, inline="always")
def _hermite_and_slope(table, x):
    """Value and derivative [per node unit] of the interpolant of :func:`_hermite` of column 0 at
    ``x``, inside the table."""
    i = min(int(x), table.shape[0] - 2)
    t = x - i
    t1 = 1.0 - t
    p0, m0, p1, m1 = table[i, 0], table[i, 1], table[i + 1, 0], table[i + 1, 1]
    value = t1 * t1 * ((1.0 + 2.0 * t) * p0 + t * m0) + t * t * ((3.0 - 2.0 * t) * p1 - t1 * m1)
    return value, 6.0 * t * t1 * (p1 - p0) + t1 * (1.0 - 3.0 * t) * m0 + t * (3.0 * t - 2.0) * m1


@numba.njit(cache=True)
def _refine(k, sign, lower, upper, eta, zeta, cos_roll, sin_roll):
    """Minimum (sign +1) or maximum (sign -1) of the gap in ``[lower, upper]`` [m], as ``wheel_rail_contacts``.

    The gap is sampled in the bracket on the wheel grid of the reference search (0.1 mm) and
    the extreme sample refined by the successive parabolic steps of
    :func:`dynamics.contact.geometry._refine`, kept within its 0.1 mm neighbours.
    """
    h = k.refine_step
    s, best = lower, np.inf
    for j in range(int((upper - lower) / h + 0.5) + 1):
        x = min(lower + j * h, upper)
        value = sign * _gap(k, x, eta, zeta, cos_roll, sin_roll)
        if value < best:
            s, best = x, value
    lower, upper = s - h, s + h
    for _ in range(_REFINEMENTS):
        gm = sign * _gap(k, min(max(s - h, lower), upper), eta, zeta, cos_roll, sin_roll)
        g0 = sign * _gap(k, s, eta, zeta, cos_roll, sin_roll)
        gp = sign * _gap(k, min(max(s + h, lower), upper), eta, zeta, cos_roll, sin_roll)
        curv = gp - 2.0 * g0 + gm
        step = -0.5 * h * (gp - gm) / curv if curv > 0.0 else 0.0
        if not np.isfinite(step):
            step = 0.0
        s = min(max(s + min(max(step, -h), h), lower), upper)
        h *= 0.25
    return s


@numba.njit(cache=True, inline="always")
def _gap_slopes(k, s, eta, cos_roll, sin_roll):
    """Slope and second derivative [m-1] of the gap of :func:`_gap` at wheel point ``s`` [m]:
    ``g' = sin + cos h' - z'(u) u'`` with ``u' = cos - sin h'`` (h', z' the derivatives of the
    interpolants of :func:`_gap`) and ``g'' = cos h'' - z''(u) u'^2 + sin z'(u) h''`` (h'', z''
    interpolated from the curvature columns); NaN where no rail lies under the point."""
    xw = (s - k.wheel_origin) * k.wheel_scale
    xw = min(max(xw, 0.0), k.wheel.shape[0] - 1.0)
    height, slope_w = _hermite_and_slope(k.wheel, xw)
    slope_w *= k.wheel_scale
    u = eta + cos_roll * s - sin_roll * (height - k.nominal_radius)
    x = (u - k.rail_origin) * k.rail_scale
    if not 0.0 <= x <= k.rail.shape[0] - 1.0:
        return np.nan, np.nan
    _, slope_r = _hermite_and_slope(k.rail, x)
    slope_r *= k.rail_scale
    curv_w, curv_r = _hermite(k.wheel, 4, xw), _hermite(k.rail, 4, x)
    du = cos_roll - sin_roll * slope_w
    slope = sin_roll + cos_roll * slope_w - slope_r * du
    return slope, cos_roll * curv_w - curv_r * du * du + sin_roll * slope_r * curv_w


@numba.njit(cache=True)
def _stationary(k, sign, lower, upper, eta, cos_roll, sin_roll):
    """The minimum (sign +1) or maximum (sign -1) of the gap in ``[lower, upper]`` [m] as the root of
    its slope (:func:`_gap_slopes`), where the slope changes sign across the bracket as it should
    (``sign g'`` negative at ``lower``, positive at ``upper``): Newton's method, a bisection where
    a step leaves the bracket that the iterates narrow, to ``_STATIONARY_TOLERANCE``
    (Press et al. 2007, Numerical Recipes, section 9.4, ``rtsafe``). NaN where the slopes do not
    bracket the extremum or the iteration does not converge (the caller samples instead)."""
    d_lower, _ = _gap_slopes(k, lower, eta, cos_roll, sin_roll)
    d_upper, _ = _gap_slopes(k, upper, eta, cos_roll, sin_roll)
    if not (sign * d_lower < 0.0 < sign * d_upper):  # NaN included
        return np.nan
    s = lower - d_lower * (upper - lower) / (d_upper - d_lower)  # regula falsi start
    for _ in range(_STATIONARY_ITERATIONS):
        d, dd = _gap_slopes(k, s, eta, cos_roll, sin_roll)
        if not np.isfinite(d):
            return np.nan
        if sign * d < 0.0:
            lower = s
        else:
            upper = s
        new = s - d / dd
        if not lower < new < upper:  # NaN included
            new = 0.5 * (lower + upper)
        if abs(new - s) <= _STATIONARY_TOLERANCE:
            return new
        s = new
    return np.nan


@numba.njit(cache=True)
def _extrema(k, g, slope, eta, zeta, cos_roll, sin_roll, bracket):
    """Brackets [m] of the extrema of the gap ``g`` (slope ``slope``) at the search points into ``bracket``.

    Over the search points where the gap is finite (one run: the wheel's rail-frame position
    rises along it), a minimum or a maximum lies in each cell where the slope changes sign and
    a minimum at an end where the gap rises inwards. A cell whose ends slope alike may hold a
    dip narrower than itself, a minimum and a maximum: where the cubic through the gaps and
    slopes at its ends has both inside it, the gap is sampled on the grid of the reference
    search (0.1 mm) across the cell and the dip taken where the samples show it. The extrema
    alternate, minima first and last. Returns their number.
    """
    s = k.search[:, 0]
    first, last = -1, -1
    for i in range(g.size):
        if np.isfinite(g[i]):
            if first < 0:
                first = i
            last = i
    count = 0
    if first < 0:
        return count
    if slope[first] >= 0.0:
        bracket[count, 0], bracket[count, 1] = s[first], s[min(first + 1, last)]
        count += 1
    for i in range(first + 1, last + 1):
        if (slope[i - 1] < 0.0) != (slope[i] < 0.0):
            bracket[count, 0], bracket[count, 1] = s[i - 1], s[i]
            count += 1
        elif _cubic_dip(s[i] - s[i - 1], g[i - 1], g[i], slope[i - 1], slope[i]):
            count += _sampled_dip(k, s[i - 1], s[i], slope[i] < 0.0, eta, zeta, cos_roll, sin_roll, bracket[count:])
    if slope[last] < 0.0:
        bracket[count, 0], bracket[count, 1] = s[max(last - 1, first)], s[last]
        count += 1
    return count


@numba.njit(cache=True, inline="always")
def _cubic_dip(h, g0, g1, d0, d1):
    """Whether the cubic Hermite p(t), t in [0, 1], through gaps ``g0``, ``g1`` with slopes ``d0``,
    ``d1`` of one sign over a cell of width ``h`` has two stationary points inside.

    p'(t) = a t^2 + b t + h d0 takes the ends' sign at both ends, so it has two roots inside
    where its vertex t = -b / (2a) lies inside and takes the other sign (b^2 > 4 a h d0).
    """
    m0, m1, rise = h * d0, h * d1, g1 - g0
    a, b = 3.0 * (m0 + m1) - 6.0 * rise, 6.0 * rise - 4.0 * m0 - 2.0 * m1
    inside = (a < 0.0 and 0.0 < b < -2.0 * a) if m0 < 0.0 else (a > 0.0 and -2.0 * a < b < 0.0)
    return inside and b * b > 4.0 * a * m0


@numba.njit(cache=True)
def _sampled_dip(k, lower, upper, falling, eta, zeta, cos_roll, sin_roll, bracket):
    """Brackets of a dip of the gap in [lower, upper] [m] seen on the 0.1 mm grid (one sample beyond
    each end): a minimum then a maximum where the gap falls across the cell, a maximum then a
    minimum where it rises. Returns 2, or 0 where the samples show no dip."""
    h = k.refine_step
    n = int((upper - lower) / h + 0.5) + 3
    sign = 1.0 if falling else -1.0  # the first extreme a minimum of sign * gap
    found, previous, here = 0, np.inf, sign * _gap(k, lower - h, eta, zeta, cos_roll, sin_roll)
    for j in range(1, n):
        ahead = sign * _gap(k, min(lower + (j - 1) * h, upper + h), eta, zeta, cos_roll, sin_roll)
        x = lower + (j - 2) * h
        if j > 1 and here <= previous and here < ahead:
            bracket[found, 0], bracket[found, 1] = x - h, x + h
            found += 1
            if found == 2:
                return 2
            sign, previous, here, ahead = -sign, -previous, -here, -ahead
        previous, here = here, ahead
    return 0


@numba.njit(cache=True)
def _kept_minima(value, count, tolerance, kept):
    """Indices (even) of the kept minima of ``count`` alternating extrema ``value`` into ``kept``; returns their number.

    The rule of :func:`dynamics.contact.geometry._gap_minima` on the refined extrema: a minimum
    is dropped when its barrier towards a deeper neighbouring minimum, the largest maximum
    between them, exceeds it by less than ``tolerance``.
    """
    n = 0
    for j in range(0, count, 2):
        barrier = np.inf
        highest = value[j]
        for m in range(j - 1, -1, -1):
            if m % 2 == 1:
                highest = max(highest, value[m])
            elif value[m] < value[j]:
                barrier = highest
                break
        highest = value[j]
        for m in range(j + 1, count):
            if m % 2 == 1:
                highest = max(highest, value[m])
            elif value[m] < value[j]:
                barrier = min(barrier, highest)
                break
        if barrier - value[j] >= tolerance:
            kept[n] = j
            n += 1
    return n


@numba.njit(cache=True)
def _raise(members, share, rate, d):
    """Raise the set of minima ``members`` (mask) by ``d`` > 0: add ``d`` to their shares in
    proportion to the squares of the shares they hold (equally where they hold none); the
    fraction each receives into ``rate``."""
    held, count = 0.0, 0
    for m in range(members.size):
        if members[m]:
            held += share[m] * share[m]
            count += 1
    for m in range(members.size):
        if members[m]:
            rate[m] = share[m] * share[m] / held if held > 0.0 else 1.0 / count
            share[m] += d * rate[m]


@numba.njit(cache=True)
def _shares(gap, barrier, n, level, share, rate, label, members, formed):
    """Patch interpenetrations ``share`` of ``n`` minima ``gap`` cut at ``level`` [m], in place.

    ``barrier[j]`` is the largest gap between minima j and j + 1. Going up the gap's levels,
    the sets of minima whose regions have joined merge at the barriers below ``level``; each set is
    raised from the level where it formed to the next barrier it meets (or to ``level``) by
    :func:`_raise`, a single minimum's share being the depth it is raised by. ``rate`` receives
    the derivative of each share with respect to ``level``.
    """
    for i in range(n):
        share[i], rate[i], label[i], formed[i] = 0.0, 0.0, i, gap[i]
    while True:
        lowest = -1
        for j in range(n - 1):
            if label[j] != label[j + 1] and barrier[j] < level and (lowest < 0 or barrier[j] < barrier[lowest]):
                lowest = j
        if lowest < 0:
            break
        left, right = label[lowest], label[lowest + 1]
        for side in (left, right):
            for m in range(n):
                members[m] = label[m] == side
            _raise(members[:n], share, rate, barrier[lowest] - formed[side])
        for m in range(n):
            if label[m] == right:
                label[m] = left
        formed[left] = barrier[lowest]
    for i in range(n):
        if label[i] == i and formed[i] < level:
            for m in range(n):
                members[m] = label[m] == i
            _raise(members[:n], share, rate, level - formed[i])


@numba.njit(cache=True, inline="always")
def _linear(table, x, out):
    """Linear interpolation of every column of ``table`` at ``x`` [node units], clamped, into ``out``."""
    x = min(max(x, 0.0), table.shape[0] - 1.0)
    i = min(int(x), table.shape[0] - 2)
    t = x - i
    for c in range(table.shape[1]):
        out[c] = table[i, c] + t * (table[i + 1, c] - table[i, c])


@numba.njit(cache=True)
def _axis_ratio(k, log_ratio):
    """ln k of the Hertz ellipse (k = short/long axis) at |ln(B/A)| = ``log_ratio``: the linear
    interpolation of :func:`dynamics.contact.normal._axis_ratio_table`, as the normal module does."""
    axis = k.axis
    lo, hi = 0, axis.shape[0] - 1
    if log_ratio >= axis[hi, 0]:
        return axis[hi, 1]
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if axis[mid, 0] <= log_ratio:
            lo = mid
        else:
            hi = mid
    return axis[lo, 1] + (log_ratio - axis[lo, 0]) * (axis[hi, 1] - axis[lo, 1]) / (axis[hi, 0] - axis[lo, 0])


@numba.njit(cache=True)
def _kalker(k, log_ratio, out):
    """Kalker's C11, C22, C23, C33 at ln(a/b) = ``log_ratio`` into ``out`` (4,), as the creep module.

    Between Kalker's rows linear in the table coordinate s = a/b (a <= b) or 2 - b/a (a > b),
    beyond them (a/b < 0.1 or > 10) the tabulated asymptotes, ln C_ij linear in ln(a/b).
    """
    if log_ratio < math.log(0.1) or log_ratio > math.log(10.0):
        short = log_ratio < 0.0
        table = k.kalker_short if short else k.kalker_long
        _linear(table, (log_ratio - (k.kalker_short_origin if short else k.kalker_long_origin)) / k.kalker_step, out)
        for c in range(4):
            out[c] = math.exp(out[c])
    else:
        g = math.exp(log_ratio)
        _linear(k.kalker_rows, ((g if g <= 1.0 else 2.0 - 1.0 / g) - 0.1) / 0.1, out)


@numba.njit(cache=True)
def _vertical_load(patch, share, n):
    """Total vertical load sum cos(gamma_r) K p**1.5 [N] of ``n`` patches."""
    load = 0.0
    for m in range(n):
        load += patch[m, 0] * patch[m, 1] * share[m] ** 1.5
    return load


@numba.njit(cache=True)
def _compliant_shares(gap, barrier, n, compliance, patch, share, rate, label, members, formed):
    """Shares with the rail lowered by c W under the total vertical load W, in place.

    W solves F(W) = W - sum_m cos(gamma_r,m) K_m p_m(W)**1.5 = 0, F increasing (every share
    falls with the cut level -c W at its ``rate``); Newton's method from W = 0
    inside the bracket [0, W(c = 0)], bisection when a step leaves it, to 1e-12 relative.
    """
    _shares(gap, barrier, n, 0.0, share, rate, label, members, formed)
    lo, hi = 0.0, _vertical_load(patch, share, n)
    load = 0.0
    for _ in range(100):
        residual, slope = load - _vertical_load(patch, share, n), 1.0
        for m in range(n):
            if share[m] > 0.0:
                slope += 1.5 * patch[m, 0] * patch[m, 1] * np.sqrt(share[m]) * compliance * rate[m]
        if residual > 0.0:
            hi = load
        else:
            lo = load
        new = load - residual / slope
        if not lo <= new <= hi:
            new = 0.5 * (lo + hi)
        converged = abs(new - load) <= _NEWTON_TOLERANCE * new
        load = new
        _shares(gap, barrier, n, -compliance * load, share, rate, label, members, formed)
        if converged:
            break


@numba.njit(cache=True)
def _evaluate_patches(pose, compliance, data, work, iwork, out):
    """Contact patches of each column of ``pose`` into ``out`` (fields, contacts, patches), in place.

    ``pose`` rows as :func:`dynamics.contact.model._evaluate_contacts`; ``compliance``
    (contacts,) or empty; ``data`` the packed tables (:func:`_pack`); ``work``, ``iwork`` float
    and integer scratch rows, ``iwork[_CLAMPED, 0]`` counting clamped curvature ratios. Returns
    the first contact outside the ranges (or with a non-finite pose, or with no wheel point over
    the rail), -1 if none.
    """
    k = _unpack(data)
    n_slots = out.shape[2]
    g, dg, bracket = work[_G, : k.search.shape[0]], work[_DG, : k.search.shape[0]], work[_LOWER : _UPPER + 1].T
    where, value, s_min, g_min, g_bar = work[_WHERE], work[_VALUE], work[_S_MIN], work[_G_MIN], work[_G_BAR]
    patch, kalker = work[_PATCH : _PATCH + 4, :n_slots].T, work[_KALKER : _KALKER + 4, :n_slots].T
    share, rate, formed = work[_SHARE], work[_RATE], work[_FORMED]
    kept, label, members = iwork[_KEPT], iwork[_LABEL], iwork[_MEMBERS]
    ratio_min = 1.0 / CURVATURE_RATIO_LIMIT
    lat_tol, rol_tol = _EDGE_TOLERANCE * (k.lateral_max - k.lateral_min), _EDGE_TOLERANCE * (k.roll_max - k.roll_min)
    for c in range(out.shape[1]):
        cos_r, sin_r = np.cos(pose[5, c]), np.sin(pose[5, c])
        dy, dz = pose[0, c] - pose[3, c], pose[1, c] - pose[4, c]
        eta, zeta = dy * cos_r + dz * sin_r, dz * cos_r - dy * sin_r
        roll = pose[2, c] - pose[5, c]
        if not (
            k.lateral_min - lat_tol <= eta <= k.lateral_max + lat_tol
            and k.roll_min - rol_tol <= roll <= k.roll_max + rol_tol
        ):
            return c
        cp, sp = np.cos(roll), np.sin(roll)
        # gap and its slope at the search points (the wheel there sampled at build time)
        scale = k.rail_search_scale
        offset, last = (eta - k.rail_origin) * scale, k.rail_search.shape[0] - 1.0
        for i in range(g.size):
            s, zs, slope_w = k.search[i, 0], k.search[i, 1], k.search[i, 2]
            x = offset + (cp * s - sp * zs) * scale
            if 0.0 <= x <= last:
                height, slope = _hermite_and_slope(k.rail_search, x)
                g[i] = zeta + sp * s + cp * zs - height
                dg[i] = sp + cp * slope_w - slope * scale * (cp - sp * slope_w)
            else:
                g[i] = np.inf
        count = _extrema(k, g, dg, eta, zeta, cp, sp, bracket)
        if count == 0:  # no wheel point over the rail
            return c
        for j in range(count):
            sign = 1.0 if j % 2 == 0 else -1.0
            s = _stationary(k, sign, bracket[j, 0], bracket[j, 1], eta, cp, sp)
            if not np.isfinite(s):  # a minimum at the rail's end, or no sign change of the slope
                s = _refine(k, sign, bracket[j, 0], bracket[j, 1], eta, zeta, cp, sp)
            where[j], value[j] = s, _gap(k, s, eta, zeta, cp, sp)
        n = _kept_minima(value, count, k.merge_tolerance, kept)
        for m in range(n):
            s_min[m], g_min[m] = where[kept[m]], value[kept[m]]
            if m > 0:  # barrier: the largest maximum between the two minima
                g_bar[m - 1] = -np.inf
                for j in range(kept[m - 1] + 1, kept[m], 2):
                    g_bar[m - 1] = max(g_bar[m - 1], value[j])
        while n > n_slots:  # drop the shallowest minimum; its two barriers become one
            drop = 0
            for m in range(1, n):
                if g_min[m] > g_min[drop]:
                    drop = m
            gone = drop
            if drop == n - 1:
                gone = n - 2
            elif drop > 0:
                g_bar[drop - 1] = max(g_bar[drop - 1], g_bar[drop])
            for m in range(drop, n - 1):
                s_min[m], g_min[m] = s_min[m + 1], g_min[m + 1]
            for m in range(gone, n - 2):
                g_bar[m] = g_bar[m + 1]
            n -= 1
        deepest = 0
        for m in range(n):
            s = s_min[m]
            xw = (s - k.wheel_origin) * k.wheel_scale
            height, slope_w, curv_w = _hermite(k.wheel, 0, xw), _hermite(k.wheel, 2, xw), _hermite(k.wheel, 4, xw)
            radius = k.nominal_radius - height
            u = eta + cp * s + sp * radius
            xr = (u - k.rail_origin) * k.rail_scale
            slope_r, curv_r = _hermite(k.rail, 2, xr), _hermite(k.rail, 4, xr)
            A = 0.5 / (radius * np.sqrt(1.0 + slope_w * slope_w))
            B = 0.5 * (curv_w / (1.0 + slope_w * slope_w) ** 1.5 - curv_r / (1.0 + slope_r * slope_r) ** 1.5)
            if not ratio_min * A <= B <= CURVATURE_RATIO_LIMIT * A:
                B = min(max(B, ratio_min * A), CURVATURE_RATIO_LIMIT * A) if np.isfinite(B) else ratio_min * A
                iwork[_CLAMPED, 0] += 1
            gamma = np.arctan(slope_r)
            out[_WHEEL_Y, c, m] = s
            out[_RAIL_Y, c, m] = u
            out[_RADIUS, c, m] = radius
            out[_ANGLE, c, m] = gamma + pose[5, c]
            out[_SEPARATION, c, m] = g_min[m]
            out[_A, c, m] = A
            out[_B, c, m] = B
            sigma = A + B
            log_ratio = np.log(B / A)
            ell = _axis_ratio(k, abs(log_ratio))
            xh = (ell - k.hertz_origin) * k.hertz_scale
            log_c, log_long, log_short = _hermite(k.hertz, 0, xh), _hermite(k.hertz, 2, xh), _hermite(k.hertz, 4, xh)
            if log_ratio < 0.0:  # B < A: the long axis lies along y
                log_long, log_short = log_short, log_long
            cos_g = np.cos(gamma)
            scale = sigma ** (-1.0 / 3.0)
            patch[m, 0] = cos_g
            patch[m, 1] = math.exp(log_c) / math.sqrt(sigma) * cos_g**1.5  # K
            patch[m, 2] = math.exp(log_long) * scale  # a_1
            patch[m, 3] = math.exp(log_short) * scale  # b_1
            _kalker(k, log_long - log_short, kalker[m])
            if g_min[m] < g_min[deepest]:
                deepest = m
        if compliance.size and compliance[c] > 0.0:
            _compliant_shares(g_min, g_bar, n, compliance[c], patch, share, rate, label, members, formed)
        else:
            _shares(g_min, g_bar, n, 0.0, share, rate, label, members, formed)
        G = k.shear_modulus
        for m in range(n):
            N = patch[m, 1] * share[m] ** 1.5
            growth = N ** (1.0 / 3.0)
            a, b = patch[m, 2] * growth, patch[m, 3] * growth
            ab = a * b
            out[_SEMI_A, c, m] = a
            out[_SEMI_B, c, m] = b
            out[_F11, c, m] = G * ab * kalker[m, 0]
            out[_F22, c, m] = G * ab * kalker[m, 1]
            out[_F23, c, m] = G * ab**1.5 * kalker[m, 2]
            out[_F33, c, m] = G * ab * ab * kalker[m, 3]
            out[_NORMAL_FORCE, c, m] = N
            out[_FRICTION, c, m] = k.friction_coefficient * N
        for m in range(n, n_slots):  # unused slots: the deepest patch's geometry, no load
            for f in range(_SEMI_A):
                out[f, c, m] = out[f, c, deepest]
            out[_SEPARATION, c, m] = np.inf
            for f in range(_SEMI_A, out.shape[0]):
                out[f, c, m] = 0.0
    return -1


class MultiPointContact:
    """Multi-point normal and tangential wheel/rail contact, searched online, for the time loop.

    Build with :meth:`build`; :meth:`evaluate` gives the contact patches of any number of
    wheels (arrays of one shape, e.g. the eight wheels of a vehicle, plus a last axis of
    ``max_patches`` slots) and :meth:`creep_forces` the Shen-Hedrick-Elkins creep forces per
    patch. Equations and accuracy: module docstring. The interface is that of
    :class:`dynamics.contact.model.WheelRailContact`.

    The arrays it returns are new on every call; the scratch arrays of the search belong to
    the instance, so one instance serves one thread at a time.

    Attributes
    ----------
    max_patches : int
        Patch slots P per wheel.
    youngs_modulus, poisson_ratio, shear_modulus : float
        E [Pa], nu [1] and G = E / (2 (1 + nu)) [Pa] of wheel and rail.
    friction_coefficient : float
        mu [1].
    spin_moment : bool
        Whether :meth:`creep_forces` returns the (saturated) spin moment or zero.
    lateral_range, roll_range : (float, float)
        Accepted relative lateral position eta [m] and relative roll [rad].
    clamped_curvatures : int
        Patches evaluated so far whose curvature ratio B/A was clamped into
        [1 / CURVATURE_RATIO_LIMIT, CURVATURE_RATIO_LIMIT].
    """

    FIELDS = _FIELDS
    """Names of the contact fields, in the order of the rows of :meth:`evaluate_poses`."""

    def __init__(self, tables, *, max_patches, youngs_modulus, poisson_ratio, spin_moment):
        """Use :meth:`build`; ``tables`` is a :class:`_Tables`."""
        self.max_patches = int(max_patches)
        self.youngs_modulus = float(youngs_modulus)
        self.poisson_ratio = float(poisson_ratio)
        self.shear_modulus = float(tables.shear_modulus)
        self.friction_coefficient = float(tables.friction_coefficient)
        self.spin_moment = bool(spin_moment)
        self.lateral_range = (float(tables.lateral_min), float(tables.lateral_max))
        self.roll_range = (float(tables.roll_min), float(tables.roll_max))
        self.clamped_curvatures = 0
        self._data = _pack(tables)  # one array: the kernel's arguments are unboxed on every call
        n = 2 * tables.search.shape[0] + 2  # extrema: at most two per search cell and the ends
        self._work = np.empty((_N_WORK, max(n, self.max_patches)))
        self._iwork = np.zeros((_CLAMPED + 1, max(n, self.max_patches)), np.int64)

    @classmethod
    def build(
        cls,
        wheel,
        rail,
        *,
        nominal_radius,
        lateral_range,
        roll_range,
        youngs_modulus,
        poisson_ratio,
        friction_coefficient,
        spin_moment=True,
        max_patches=3,
        search_spacing=SEARCH_SPACING,
        merge_tolerance=MERGE_TOLERANCE,
    ):
        """Sample the profiles and tabulate the Hertz and Kalker factors.

        Parameters
        ----------
        wheel, rail : Profile
            Wheel and rail profiles (:mod:`dynamics.contact.profiles`).
        nominal_radius : float
            Nominal rolling radius r0 [m].
        lateral_range : (float, float)
            Accepted wheel lateral position relative to the rail profile origin, in the rail
            frame [m] (as :meth:`WheelRailContact.build`).
        roll_range : (float, float)
            Accepted wheel roll relative to the rail [rad].
        youngs_modulus : float
            E [Pa] of wheel and rail steel.
        poisson_ratio : float
            nu [1], 0 <= nu < 0.5.
        friction_coefficient : float
            mu [1], positive.
        spin_moment : bool
            Return the saturated spin moment from :meth:`creep_forces` (True) or zero.
        max_patches : int
            Patch slots per wheel, at least 1.
        search_spacing : float
            Spacing of the search grid on the wheel [m] (module docstring).
        merge_tolerance : float
            [m]: a local minimum whose barrier to a deeper neighbouring minimum exceeds it by
            less is merged into that minimum (as :func:`wheel_rail_contacts`).

        Raises
        ------
        ValueError
            Bad material data, range or search setting, naming the argument.
        ProfileError
            Profiles of the wrong kind or orientation.
        """
        _check_pair(wheel, rail)
        E = float(positive("youngs_modulus", youngs_modulus))
        nu = float(finite("poisson_ratio", poisson_ratio))
        if not 0.0 <= nu < 0.5:
            raise ValueError(f"poisson_ratio: expected a Poisson's ratio in [0, 0.5), got {poisson_ratio!r}")
        mu = float(positive("friction_coefficient", friction_coefficient))
        r0 = float(positive("nominal_radius", nominal_radius))
        if int(max_patches) != max_patches or max_patches < 1:
            raise ValueError(f"max_patches: expected an integer >= 1, got {max_patches!r}")
        spacing = float(positive("search_spacing", search_spacing))
        tolerance = float(finite("merge_tolerance", merge_tolerance))
        if tolerance < 0.0:
            raise ValueError(f"merge_tolerance: expected a length >= 0 [m], got {merge_tolerance!r}")
        ranges = {}
        for name, value in (("lateral_range", lateral_range), ("roll_range", roll_range)):
            lo, hi = finite(name, value)
            if not lo < hi:
                raise ValueError(f"{name}: expected (low, high) with low < high, got {value!r}")
            ranges[name] = np.array([lo, hi])
        wheel_nodes, wheel_table = _wheel_table(wheel)
        rail_nodes, rail_table = _rail_table(rail, PROFILE_SPACING)
        rail_search_nodes, rail_search = _rail_table(rail, SEARCH_PROFILE_SPACING)
        search = _search_grid(wheel, r0, rail_nodes, spacing, **ranges)
        hertz_nodes, hertz, axis = _hertz_table(E, nu)
        kalker = _kalker_tables(np.r_[hertz[:, 2] - hertz[:, 4], hertz[:, 4] - hertz[:, 2]], nu)
        tables = _Tables(
            wheel=wheel_table,
            wheel_origin=wheel_nodes[0],
            wheel_scale=1.0 / (wheel_nodes[1] - wheel_nodes[0]),
            rail=rail_table,
            rail_origin=rail_nodes[0],
            rail_scale=1.0 / (rail_nodes[1] - rail_nodes[0]),
            rail_search=np.ascontiguousarray(rail_search[:, :2]),
            rail_search_scale=1.0 / (rail_search_nodes[1] - rail_search_nodes[0]),
            axis=axis,
            hertz=hertz,
            hertz_origin=hertz_nodes[0],
            hertz_scale=1.0 / (hertz_nodes[1] - hertz_nodes[0]),
            **kalker,
            nominal_radius=r0,
            search=search,
            refine_step=WHEEL_SAMPLE_SPACING,
            lateral_min=ranges["lateral_range"][0],
            lateral_max=ranges["lateral_range"][1],
            roll_min=ranges["roll_range"][0],
            roll_max=ranges["roll_range"][1],
            merge_tolerance=tolerance,
            shear_modulus=E / (2.0 * (1.0 + nu)),
            friction_coefficient=mu,
        )
        return cls(tables, max_patches=max_patches, youngs_modulus=E, poisson_ratio=nu, spin_moment=spin_moment)

    def evaluate(
        self, wheel_lateral, wheel_vertical, wheel_roll, rail_lateral, rail_vertical, rail_roll, compliance=None
    ):
        """Contact patches of wheels posed as in :func:`dynamics.contact.geometry.wheel_rail_contact`.

        Side-frame poses (no yaw), as :meth:`WheelRailContact.evaluate`; ``wheel_lateral`` sets
        the shape of the result (plus the patch axis) and the other arguments broadcast to it.

        ``compliance`` [m N-1], optional, scalar or per wheel: the linear vertical compliance
        of the rail in series with the Hertz contacts of a wheel, under their total vertical
        load (module docstring). The pose arguments are those of :meth:`WheelRailContact.evaluate`.

        Returns
        -------
        dict
            The fields of :meth:`WheelRailContact.evaluate`, each of shape
            ``np.shape(wheel_lateral) + (max_patches,)``: per wheel the patches ordered by
            ``wheel_contact_y``, then the unused slots with ``separation = +inf``, the
            geometry of the deepest patch and zero ``a``, ``b``, ``f11`` ... ``f33``,
            ``normal_force``, ``friction_limit``. ``contact_angle`` is in the side frame; a
            patch with a positive separation (or no share of the interpenetration) carries
            no load.

        Raises
        ------
        ValueError
            A relative lateral position or roll outside the ranges, or a pose that is not
            finite (every argument enters one of the two), naming the quantity.
        """
        shape = np.shape(wheel_lateral)
        poses = np.empty((6,) + shape)
        poses[0], poses[1], poses[2] = wheel_lateral, wheel_vertical, wheel_roll  # broadcast
        poses[3], poses[4], poses[5] = rail_lateral, rail_vertical, rail_roll
        out = self.evaluate_poses(poses.reshape(6, -1), _compliances(compliance, shape))
        return dict(zip(_FIELDS, out.reshape((_N_FIELDS,) + shape + (self.max_patches,))))

    def evaluate_poses(self, pose, compliance=_EMPTY):
        """Contact patches of the wheels of ``pose`` (6, wheels), rows as
        :meth:`WheelRailContact.evaluate_poses`: the fields of :meth:`evaluate` in the order of
        ``FIELDS``, shape (fields, wheels, max_patches). ``compliance`` (wheels,) or empty."""
        out = np.empty((_N_FIELDS, pose.shape[1], self.max_patches))
        self._iwork[_CLAMPED, 0] = 0
        outside = _evaluate_patches(pose, compliance, self._data, self._work, self._iwork, out)
        self.clamped_curvatures += int(self._iwork[_CLAMPED, 0])
        if outside >= 0:
            raise self._outside(pose)
        return out

    # the law of the single-point model, applied per patch: Fx, Fy, Mz of the state's shape
    creep_forces = WheelRailContact.creep_forces

    def _outside(self, pose):
        """The error for poses (rows as in :func:`_evaluate_patches`) outside the ranges, naming the quantity."""
        c, s = np.cos(pose[5]), np.sin(pose[5])
        eta = (pose[0] - pose[3]) * c + (pose[1] - pose[4]) * s
        for name, unit, value, (lo, hi) in (
            ("relative lateral position", "m", eta, self.lateral_range),
            ("relative roll", "rad", pose[2] - pose[5], self.roll_range),
        ):
            tolerance = _EDGE_TOLERANCE * (hi - lo)
            inside = (value >= lo - tolerance) & (value <= hi + tolerance)
            if not inside.all():
                return ValueError(
                    f"contact table: {name} {value[~inside]} {unit} outside [{lo}, {hi}] {unit} "
                    f"(or the pose is not finite) at contact(s) {np.argwhere(~inside).tolist()}"
                )
        return ValueError("contact table: no wheel point lies over the rail at a pose within the ranges")


def _nodes(lo, hi, spacing):
    """Uniform nodes [m] from ``lo`` to ``hi``, at most ``spacing`` apart, and their spacing."""
    nodes = np.linspace(lo, hi, int(np.ceil((hi - lo) / spacing)) + 1)
    return nodes, nodes[1] - nodes[0]


def _hermite_columns(spline, y, step, orders):
    """Hermite data of the spline at ``y``: per derivative order, its value and ``step`` times the next."""
    columns = []
    for order in orders:
        columns += [spline(y, order), step * spline(y, order + 1)]
    return columns


def _read_only(*arrays):
    """``arrays``, each marked read-only: the tables of a profile are shared by the contact models
    built from it in one process."""
    for a in arrays:
        a.setflags(write=False)
    return arrays


@functools.lru_cache(maxsize=4)
def _wheel_table(wheel):
    """Wheel nodes over the spline range and h, dw h', h', dw h'', h'', dw h''' there; sampled
    once per profile (a frozen :class:`~dynamics.contact.profiles.Profile`) in a process."""
    s, step = _nodes(wheel.y_min, wheel.y_max, PROFILE_SPACING)
    return _read_only(s, np.ascontiguousarray(np.stack(_hermite_columns(wheel.spline, s, step, (0, 1, 2)), axis=1)))


@functools.lru_cache(maxsize=8)
def _rail_table(rail, spacing):
    """Rail nodes over the point polyline and, there, the height z (the spline on its valid range,
    the polyline outside), dr z' (the sampled polyline's slope outside), and the spline's slope,
    dr z'', z'', dr z''' at the position clipped to the valid range (constant beyond it); sampled
    once per profile and spacing in a process."""
    u, step = _nodes(rail.points_y[0], rail.points_y[-1], spacing)
    height, inside = _rail_height(rail, u)
    clipped = np.clip(u, rail.y_min, rail.y_max)
    columns = _hermite_columns(rail.spline, clipped, step, (1, 2))
    columns[1] *= inside  # constant beyond the range
    columns[3] *= inside
    slope = np.where(inside, columns[0], np.gradient(height, step))
    return _read_only(u, np.ascontiguousarray(np.stack([height, step * slope, *columns], axis=1)))


def _search_grid(wheel, r0, rail_nodes, spacing, *, lateral_range, roll_range):
    """Search points (s, h - r0, h') every ``spacing`` [m] over the part of the wheel that can lie
    over the rail, one more at each end.

    The rail-frame position u = eta + cos(phi) s + sin(phi) r of wheel point s rises with eta
    and with phi (r >> |s| tan(phi)), so the extreme poses of the ranges bound it.
    """
    s, _ = _nodes(wheel.y_min, wheel.y_max, PROFILE_SPACING)
    radius = r0 - wheel.height(s)
    (eta_lo, eta_hi), (phi_lo, phi_hi) = lateral_range, roll_range
    u_lo = eta_lo + np.cos(phi_lo) * s + np.sin(phi_lo) * radius
    u_hi = eta_hi + np.cos(phi_hi) * s + np.sin(phi_hi) * radius
    over = np.nonzero((u_hi >= rail_nodes[0]) & (u_lo <= rail_nodes[-1]))[0]
    if over.size == 0:
        raise ValueError("lateral_range: no wheel point lies over the rail in the range")
    s = np.arange(max(s[over[0]] - spacing, wheel.y_min), min(s[over[-1]] + spacing, wheel.y_max), spacing)
    return np.ascontiguousarray(np.stack([s, wheel.height(s) - r0, wheel.slope(s)], axis=1))


def _hertz_table(E, nu):
    """ln k nodes and Hermite data of ln C_H, ln a_1, ln b_1 there, at A + B = 1 and B >= A.

    From :mod:`dynamics.contact.normal`: for each axis ratio k the curvature ratio B/A that its
    own inversion table (:func:`normal._axis_ratio_table`, linear in ln(B/A)) maps to k, and
    the Hertz constant and semi-axes at 1 N there; derivatives by central differences.
    """
    x, ln_k = normal._axis_ratio_table()
    ell, step = _nodes(float(np.interp(np.log(CURVATURE_RATIO_LIMIT), x, ln_k)) - _HERTZ_SPACING, 0.0, _HERTZ_SPACING)

    def factors(ell):
        B = 1.0 / (1.0 + np.exp(-np.interp(ell, ln_k[::-1], x[::-1])))
        a_1, b_1 = normal.hertz_ellipse(1.0 - B, B, 1.0, E, nu)
        return np.stack([np.log(normal.hertz_constant(1.0 - B, B, E, nu)), np.log(a_1), np.log(b_1)])

    h = 1.0e-6  # [1] in ln k; one-sided at the circle, k = 1
    at, below, further = factors(ell), factors(ell - h), factors(ell - 2.0 * h)
    derivative = np.where(ell < 0.0, (factors(np.minimum(ell + h, 0.0)) - below) / (2.0 * h), 0.0)
    derivative[:, -1] = (3.0 * at[:, -1] - 4.0 * below[:, -1] + further[:, -1]) / (2.0 * h)
    table = np.stack([at[0], step * derivative[0], at[1], step * derivative[1], at[2], step * derivative[2]], axis=1)
    return ell, table, np.stack([x, ln_k], axis=1)


def _kalker_tables(log_ratio, nu):
    """Kalker's coefficients (:func:`dynamics.contact.creep.kalker_coefficients`) at its 19 rows and
    their logarithms every 0.001 in ln(a/b) over the range of ``log_ratio`` on its two asymptotic
    branches."""
    rows = np.where(_KALKER_ROWS <= 1.0, _KALKER_ROWS, 1.0 / (2.0 - _KALKER_ROWS))
    short_n = int(np.ceil((np.log(0.1) - log_ratio.min()) / _KALKER_LOG_SPACING)) + 2
    long_n = int(np.ceil((log_ratio.max() - np.log(10.0)) / _KALKER_LOG_SPACING)) + 2
    short = np.log(0.1) - _KALKER_LOG_SPACING * np.arange(short_n)[::-1]
    long = np.log(10.0) + _KALKER_LOG_SPACING * np.arange(long_n)
    branch = 1.0e-12  # nudge the branch ends onto the asymptotes (the creep module switches there)

    def coefficients(g):
        return np.ascontiguousarray(np.stack(creep.kalker_coefficients(g, nu), axis=1))

    return dict(
        kalker_rows=coefficients(rows),
        kalker_short=np.log(coefficients(np.minimum(np.exp(short), 0.1 * (1.0 - branch)))),
        kalker_short_origin=short[0],
        kalker_long=np.log(coefficients(np.maximum(np.exp(long), 10.0 * (1.0 + branch)))),
        kalker_long_origin=long[0],
        kalker_step=_KALKER_LOG_SPACING,
    )
