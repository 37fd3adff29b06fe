"""The multi-timescale loop of polygonal wear: short dynamics records, long wear steps.

Iteration k, for wheels j = 1..J with out-of-roundness c_{j,n} (orders n = 1..N):

1. dynamics: ``simulate(wheels, k, p)`` runs pass p = 1..P over a short distance with the current
   out-of-roundness and returns each wheel's :class:`wear.history.ContactHistory`;
2. wear: each pass' histories give the depth around each circumference over the record's whole
   revolutions (:func:`wear.distribution.distribute_wear`); the passes add (depth, volume, distance), so the
   depth per metre of running d'_j(theta) = depth / distance is the passes' mean;
3. step: one distance S_k for all wheels, the longest in which no order of any wheel changes by
   more than a set fraction of its amplitude (:func:`wear.distribution.adaptive_step`, capped at
   ``max_step``) and no wheel loses more than its rim allowance (:func:`wear.distribution.wear_step`);
4. update: r_j <- r_j - S_k d'_j (:meth:`WheelOutOfRoundness.worn`).

Growth rate of order n of wheel j, from the order-n coefficient d'_{j,n} of the depth per metre
(the wear removes material, c_n <- c_n - S d'_n):

    g_{j,n} = (1 / A_n) dA_n/ds = -Re(d'_{j,n} / c_{j,n})   [1/m],

the part of the wear in phase with the order's own out-of-roundness (> 0: the order grows); it is
independent of the amplitude where the dynamics are linear in the out-of-roundness, and undefined
(NaN) for an order of zero amplitude. In dB per 1000 km: 20 log10(e) x 1e6 x g.

With ``law=None`` the wear is switched off: the out-of-roundness is left unchanged and each step
is ``max_step``.
"""

from dataclasses import dataclass

import numpy as np

from wear.checks import non_negative_scalar, positive_integer, positive_scalar
from wear.distribution import PATCH_SHAPES, WearDistribution, adaptive_step, distribute_wear, wear_step
from wear.roughness import fourier_coefficients

DB_PER_NEPER = 20.0 / np.log(10.0)
"""dB of amplitude per neper: a growth rate g [1/m] is DB_PER_NEPER x g dB per metre."""


@dataclass(frozen=True)
class LoopSettings:
    """Settings of the wear loop (module docstring).

    ``points``: angles M of the wear grid around the circumference; ``passes``: dynamics runs P per
    iteration; ``max_fraction``, ``amplitude_floor`` [m], ``max_step`` [m]: the adaptive step;
    ``rim_allowance`` [m]: the radial material each wheel may lose in all; ``band_width`` [m] or
    ``None`` and ``patch_shape``: the distribution of the wear (:func:`distribute_wear`).
    """

    points: int
    max_fraction: float
    amplitude_floor: float
    max_step: float
    rim_allowance: float
    passes: int = 1
    band_width: float | None = None
    patch_shape: str = "hertz"

    def __post_init__(self):
        object.__setattr__(self, "points", positive_integer("points", self.points))
        object.__setattr__(self, "passes", positive_integer("passes", self.passes))
        for name in ("max_fraction", "amplitude_floor", "max_step", "rim_allowance"):
            object.__setattr__(self, name, positive_scalar(name, getattr(self, name)))
        if self.max_fraction > 1:
            raise ValueError(f"max_fraction: expected a fraction in (0, 1], got {self.max_fraction!r}")
        if self.band_width is not None:
            object.__setattr__(self, "band_width", positive_scalar("band_width", self.band_width))
        if self.patch_shape not in PATCH_SHAPES:
            raise ValueError(f"patch_shape: expected one of {PATCH_SHAPES}, got {self.patch_shape!r}")


@dataclass(frozen=True, eq=False)
class Iteration:
    """One iteration of the loop: the wheels it started from and what their records gave.

    ``wheels``: the out-of-roundness before the step; ``distance``: running distance before it [m];
    ``rolled``: distance rolled in the records, per wheel [m]; ``wear_rate``: complex order
    coefficients d'_n of the depth per metre, (wheels, N) [m/m]; ``growth_rate`` g_n (wheels, N)
    [1/m]; ``volume_rate``: removed volume per metre, per wheel [m3/m]; ``step``: the wear step S
    taken after it [m].
    """

    index: int
    wheels: tuple
    distance: float
    rolled: np.ndarray
    wear_rate: np.ndarray
    growth_rate: np.ndarray
    volume_rate: np.ndarray
    step: float


def _combined(distributions):
    """The passes of one wheel as one record: depth, volume and distance added."""
    first = distributions[0]
    return WearDistribution(
        first.radius,
        np.sum([d.depth for d in distributions], axis=0),
        sum(d.volume for d in distributions),
        sum(d.distance for d in distributions),
        first.band_width,
    )


def growth_rate(wheel, wear_rate):
    """g_n = -Re(d'_n / c_n) [1/m] of each order of ``wheel`` (module docstring), NaN where A_n = 0."""
    c = wheel.coefficients
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(wheel.amplitudes > 0, -np.real(wear_rate / np.where(c != 0, c, 1.0)), np.nan)


def iterate(wheels, simulate, law, settings, index, distance, initial_radius):
    """One iteration from ``wheels`` at running ``distance`` [m]: the :class:`Iteration` and the
    wheels after its step. ``initial_radius`` (per wheel) [m] bounds the rim wear."""
    wheels = tuple(wheels)
    n_wheels, n_orders = len(wheels), wheels[0].max_order
    records = [[] for _ in wheels]
    for p in range(settings.passes):
        histories = simulate(wheels, index, p)
        if len(histories) != n_wheels:
            raise ValueError(f"simulate: expected {n_wheels} contact histories (one per wheel), got {len(histories)}")
        for j, (wheel, history) in enumerate(zip(wheels, histories)):
            if law is None:
                depth = np.zeros(settings.points)
                records[j].append(WearDistribution(wheel.radius, depth, 0.0, history.rolled_distance, None))
            else:
                records[j].append(
                    distribute_wear(
                        history,
                        law,
                        wheel.radius,
                        settings.points,
                        settings.band_width,
                        settings.patch_shape,
                        whole_revolutions=True,
                    )
                )
    combined = [_combined(r) for r in records]
    rolled = np.array([d.distance for d in combined])
    wear_rate = np.array([fourier_coefficients(d.angle, d.depth, n_orders) / d.distance for d in combined])
    growth = np.array([growth_rate(w, r) for w, r in zip(wheels, wear_rate)])
    volume_rate = np.array([d.volume / d.distance for d in combined])
    if law is None:
        step = settings.max_step
        after = wheels
    else:
        step = min(
            adaptive_step(w, d, settings.max_fraction, settings.amplitude_floor, settings.max_step)
            for w, d in zip(wheels, combined)
        )
        after = []
        for j, (wheel, d) in enumerate(zip(wheels, combined)):
            allowance = settings.rim_allowance - (initial_radius[j] - wheel.radius)
            if not allowance > 0:
                raise ValueError(
                    f"rim_allowance = {settings.rim_allowance:g} m: wheel {j + 1} has lost "
                    f"{initial_radius[j] - wheel.radius:.4g} m of radius by {distance:.6g} m; no rim is left"
                )
            after.append(wheel.worn(wear_step(d, step, allowance)))
    record = Iteration(index, wheels, float(distance), rolled, wear_rate, growth, volume_rate, float(step))
    return record, tuple(after)


def run_loop(wheels, simulate, law, settings, iterations, *, start=0, distance=0.0, initial_radius=None):
    """``iterations`` iterations from ``wheels`` (the state after iteration ``start - 1``, at running
    ``distance`` [m]); returns the :class:`Iteration` records and the final wheels.

    ``initial_radius`` [m], per wheel, is the radius the rim allowance counts from (default: the
    wheels' radii now). A loop interrupted after iteration k resumes with ``start = k + 1`` from the
    wheels and distance written after it, and gives the same iterations as one uninterrupted loop.
    """
    wheels = tuple(wheels)
    iterations = positive_integer("iterations", iterations)
    distance = non_negative_scalar("distance", distance)
    radius0 = np.array([w.radius for w in wheels] if initial_radius is None else initial_radius, dtype=float)
    if len({w.max_order for w in wheels}) != 1:
        raise ValueError("wheels: expected the same highest order N on every wheel")
    records = []
    for index in range(start, start + iterations):
        record, wheels = iterate(wheels, simulate, law, settings, index, distance, radius0)
        records.append(record)
        distance += record.step
    return records, wheels
