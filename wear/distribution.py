"""Wear depth around the wheel circumference from the time histories of one contact, and the wear step.

Per sample j of a :class:`wear.history.ContactHistory` (time step dt) the wear law gives the
removed volume dV_j = (dV/dt)_j dt [m3]. It is spread

* along the circumference over the patch length, -a_j < x < a_j about the contact point, with the
  Hertz line load shape q(x) = 3 / (4 a) (1 - x^2 / a^2) (``patch_shape="hertz"``, default: the
  Hertz pressure p0 sqrt(1 - x^2/a^2 - y^2/b^2) integrated across the width; local Archard wear at
  a uniform slip is proportional to the pressure) or uniformly, 1 / (2 a) (``"uniform"``); and over
  the arc the contact point sweeps during the sample, from midway after the previous sample's wheel
  angle to midway before the next (a box), so that consecutive samples tile the tread. Each grid
  cell receives the exact integral of the patch shape convolved with the box over the cell;
* across the width as a mean depth over a band of width W_j: the declared ``band_width`` (e.g. the
  band the contact wanders over), or by default the patch width 2 b_j of the sample.

On the grid theta_i = 2 pi i / M (``wear.roughness.angle_grid``), cells of arc R dtheta,

    depth_i = sum_j dV_j w_ij / (W_j R dtheta),    sum_i w_ij = 1,

so with one band width W, sum_i depth_i W R dtheta = sum_j dV_j: the removed volume is conserved.

Wear step. A record that rolled the distance s gives the depth per metre of running depth / s; a
step of S metres removes depth S / s (:func:`wear_step`, refused beyond the rim allowance), and
:func:`adaptive_step` gives the longest step in which no order's amplitude changes by more than a
set fraction.
"""

from dataclasses import dataclass

import numpy as np

from wear.checks import non_negative, non_negative_scalar, positive_integer, positive_scalar
from wear.roughness import angle_grid, fourier_coefficients

PATCH_SHAPES = ("hertz", "uniform")
"""Distributions of a sample's wear along the patch length (module docstring)."""

_CHUNK = 1 << 20  # cells handled at once (samples per chunk x cells per sample)


def _cdf(u, shape):
    """Cumulative fraction F(u) of the patch shape at u = x / a."""
    u = np.clip(u, -1.0, 1.0)
    if shape == "hertz":
        return 0.5 + (3.0 * u - u**3) / 4.0
    return 0.5 * (u + 1.0)


def _cdf_integral(u, shape):
    """G(u) = integral of F from -1 to u, in units of a: 0 for u <= -1, u for u >= 1."""
    v = np.clip(u, -1.0, 1.0)
    if shape == "hertz":
        inside = 0.5 * (v + 1.0) + 0.375 * (v**2 - 1.0) - (v**4 - 1.0) / 16.0
    else:
        inside = 0.25 * (v + 1.0) ** 2
    return np.where(u > 1.0, u, inside)


def _swept_fraction(edge, half_length, box, shape):
    """Fraction of a sample's wear before the arc position ``edge`` (relative to the box centre):
    the patch shape convolved with a box of length ``box``, both centred at 0; exactly 0 and 1
    outside the reach a + box/2."""
    u = edge / half_length
    beta = box / half_length
    moving = beta > 1e-6
    swept = (_cdf_integral(u + 0.5 * beta, shape) - _cdf_integral(u - 0.5 * beta, shape)) / np.where(moving, beta, 1.0)
    fraction = np.clip(np.where(moving, swept, _cdf(u, shape)), 0.0, 1.0)
    reach = 1.0 + 0.5 * beta
    return np.where(u >= reach, 1.0, np.where(u <= -reach, 0.0, fraction))


def _swept_arcs(wheel_angle, radius):
    """Centre and length [m] of the arc of the tread each sample's contact sweeps (module docstring)."""
    theta = np.unwrap(wheel_angle)
    edges = np.empty(theta.size + 1)
    edges[1:-1] = 0.5 * (theta[:-1] + theta[1:])
    edges[0] = theta[0] - 0.5 * (theta[1] - theta[0])
    edges[-1] = theta[-1] + 0.5 * (theta[-1] - theta[-2])
    return radius * 0.5 * (edges[:-1] + edges[1:]), radius * np.abs(np.diff(edges))


@dataclass(frozen=True, eq=False)
class WearDistribution:
    """Mean wear depth [m] on the wheel's angle grid after one contact record.

    ``depth`` on ``angle_grid(len(depth))``; ``volume`` the removed volume [m3]; ``distance`` the
    distance rolled [m]; ``band_width`` [m] the band the depth is a mean over, ``None`` for each
    sample's patch width 2b.
    """

    radius: float
    depth: np.ndarray
    volume: float
    distance: float
    band_width: float | None

    def __post_init__(self):
        depth = non_negative("depth", self.depth).copy()
        if depth.ndim != 1:
            raise ValueError(f"depth: expected a 1-D array on the wheel's angle grid, got shape {depth.shape}")
        depth.setflags(write=False)
        object.__setattr__(self, "radius", positive_scalar("radius", self.radius))
        object.__setattr__(self, "depth", depth)
        object.__setattr__(self, "volume", non_negative_scalar("volume", self.volume))
        object.__setattr__(self, "distance", non_negative_scalar("distance", self.distance))
        if self.band_width is not None:
            object.__setattr__(self, "band_width", positive_scalar("band_width", self.band_width))

    @property
    def angle(self):
        """Wheel angles of the grid [rad]."""
        return angle_grid(self.depth.size)


def _whole_revolutions(centre, box, radius):
    """Weights [1] of the samples' arcs that keep the largest whole number of revolutions from the
    first arc's start, the last kept arc cut where that ends: ``(weights, centre, box)``."""
    circumference = 2.0 * np.pi * radius
    start = centre[0] - 0.5 * box[0]
    covered = np.cumsum(box)
    revolutions = np.floor(covered[-1] / circumference * (1.0 + 1e-12))
    if revolutions < 1:
        raise ValueError(
            f"wheel_angle: the record covers {covered[-1] / circumference:.3g} revolutions; whole "
            "revolutions need at least one"
        )
    end = revolutions * circumference
    kept = np.clip((end - (covered - box)) / np.where(box > 0, box, 1.0), 0.0, 1.0)
    kept[box <= 0] = (covered[box <= 0] <= end).astype(float)
    lower = start + covered - box
    box = kept * box
    return kept, lower + 0.5 * box, box


def distribute_wear(history, law, radius, points, band_width=None, patch_shape="hertz", whole_revolutions=False):
    """Wear depth around the circumference of a wheel of ``radius`` [m] on ``points`` angles.

    ``law`` is a wear law with ``volume_rate(history)`` [m3/s] (``wear.archard``); ``band_width``
    and ``patch_shape`` as in the module docstring. With ``whole_revolutions`` only the largest
    whole number of wheel revolutions from the record's start is kept (the sample in which it ends
    counted by the fraction of its arc before the end), so that a steady wear leaves no partial
    revolution on the tread; the distance is then the kept part's. Returns a :class:`WearDistribution`.
    """
    radius = positive_scalar("radius", radius)
    points = positive_integer("points", points)
    if patch_shape not in PATCH_SHAPES:
        raise ValueError(f"patch_shape: expected one of {PATCH_SHAPES}, got {patch_shape!r}")
    if band_width is not None:
        band_width = positive_scalar("band_width", band_width)
    removed = non_negative("volume_rate", law.volume_rate(history)) * history.time_step
    centre, box = _swept_arcs(history.wheel_angle, radius)
    distance = history.rolled_distance
    if whole_revolutions:
        kept, centre, box = _whole_revolutions(centre, box, radius)
        removed = removed * kept
        distance = float((history.speed * kept).sum() * history.time_step)
    wearing = removed > 0
    dv, centre, box = removed[wearing], centre[wearing], box[wearing]
    half_length = history.semi_axis_a[wearing]
    width = np.full(dv.size, band_width) if band_width is not None else 2.0 * history.semi_axis_b[wearing]
    circumference = 2.0 * np.pi * radius
    reach = half_length + 0.5 * box
    if (reach >= 0.5 * circumference).any():
        raise ValueError(
            f"semi_axis_a: patch half-length plus half the swept arc reaches {reach.max():.4g} m; expected less "
            f"than half the wheel circumference ({0.5 * circumference:.4g} m)"
        )
    cell = circumference / points
    centre = np.mod(centre, circumference)
    first = np.floor((centre - reach) / cell + 0.5).astype(int)
    span = int((np.floor((centre + reach) / cell + 0.5).astype(int) - first).max(initial=0)) + 1
    density = dv / (width * cell)
    depth = np.zeros(points)
    step = max(1, _CHUNK // span)
    offsets = np.arange(span)
    for start in range(0, dv.size, step):
        part = slice(start, start + step)
        index = first[part, None] + offsets
        lower = (index - 0.5) * cell - centre[part, None]
        a, b = half_length[part, None], box[part, None]
        fraction = _swept_fraction(lower + cell, a, b, patch_shape) - _swept_fraction(lower, a, b, patch_shape)
        weights = np.maximum(fraction, 0.0) * density[part, None]
        depth += np.bincount(np.mod(index, points).ravel(), weights=weights.ravel(), minlength=points)
    return WearDistribution(radius, depth, float(removed.sum()), distance, band_width)


def wear_step(distribution, step_distance, rim_allowance):
    """Depth [m] removed in ``step_distance`` metres of running at the record's wear rate,
    depth S / s; ``ValueError`` if its maximum exceeds ``rim_allowance`` [m], the radial material
    left above the wheel's wear limit."""
    step = positive_scalar("step_distance", step_distance)
    allowance = positive_scalar("rim_allowance", rim_allowance)
    if not distribution.distance > 0:
        raise ValueError("distribution: the record rolled no distance; a wear step cannot be scaled from it")
    depth = distribution.depth * (step / distribution.distance)
    deepest = depth.max()
    if deepest > allowance:
        raise ValueError(
            f"step_distance = {step:g} m would remove up to {deepest:.4g} m of the rim, more than "
            f"rim_allowance = {allowance:g} m allows"
        )
    return depth


def adaptive_step(out_of_roundness, distribution, max_fraction, amplitude_floor, max_step):
    """Longest step S [m], at most ``max_step``, in which no order n = 1..N changes by more than
    ``max_fraction`` of its amplitude:

        S = min_n max_fraction max(A_n, A_floor) / |d_n'|,

    d_n' the order-n coefficient of the wear depth per metre of running and ``amplitude_floor``
    A_floor [m] the amplitude below which an order is held to the change max_fraction A_floor
    (a round wheel would otherwise allow no step)."""
    fraction = positive_scalar("max_fraction", max_fraction)
    if fraction > 1:
        raise ValueError(f"max_fraction: expected a fraction in (0, 1], got {max_fraction!r}")
    floor = positive_scalar("amplitude_floor", amplitude_floor)
    longest = positive_scalar("max_step", max_step)
    if not distribution.distance > 0:
        raise ValueError("distribution: the record rolled no distance; a wear rate per metre cannot be formed")
    oor = out_of_roundness
    rate = np.abs(fourier_coefficients(distribution.angle, distribution.depth, oor.max_order)) / distribution.distance
    allowed = fraction * np.maximum(oor.amplitudes, floor)
    with np.errstate(divide="ignore"):
        steps = np.where(rate > 0, allowed / rate, np.inf)
    return float(min(steps.min(), longest))
