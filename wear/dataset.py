"""The wear loop's iterations as an xarray dataset, and the state a loop resumes from.

Dimensions ``iteration``, ``wheel``, ``order`` (1..N) and ``angle`` (the wear grid). Iteration k
holds the out-of-roundness the dynamics of iteration k ran with and what its records gave (growth
rate, wear rate, the step taken after it); the dataset's last iteration is the state after the
last step, with the record quantities NaN, so that a loop resumes from it
(:func:`loop_state`) and blocks of iterations join end to start (:func:`join_blocks`).
"""

import numpy as np
import xarray as xr

from wear.loop import DB_PER_NEPER
from wear.roughness import REFERENCE_ROUGHNESS, WheelOutOfRoundness, angle_grid, level_from_amplitude


def _wheel_coordinates(wheelset, side):
    return {
        "wheelset": ("wheel", np.asarray(wheelset), {"long_name": "wheelset number from the front"}),
        "side": ("wheel", np.asarray(side, dtype=str), {"long_name": "vehicle side, looking forward"}),
    }


def polygon_dataset(records, wheels, distance, *, wheelset, side, points):
    """Dataset of the :class:`wear.loop.Iteration` ``records`` and the ``wheels`` after them, at
    running ``distance`` [m]; ``wheelset``, ``side``: labels of each wheel; ``points``: the wear grid."""
    states = [r.wheels for r in records] + [tuple(wheels)]
    index = [r.index for r in records] + [records[-1].index + 1]
    n_orders = states[0][0].max_order
    n_wheels = len(states[0])
    nan_orders = np.full((1, n_wheels, n_orders), np.nan)
    amplitude = np.array([[w.amplitudes for w in s] for s in states])
    phase = np.array([[w.phases for w in s] for s in states])
    angle = angle_grid(points)
    deviation = np.array([[w.deviation(angle) for w in s] for s in states])
    radius = np.array([[w.radius for w in s] for s in states])
    wear_rate = np.concatenate([np.array([r.wear_rate for r in records]), nan_orders + 0j])
    growth = np.concatenate([np.array([r.growth_rate for r in records]), nan_orders])
    per_wheel = np.full((1, n_wheels), np.nan)
    rolled = np.concatenate([np.array([r.rolled for r in records]), per_wheel])
    volume = np.concatenate([np.array([r.volume_rate for r in records]), per_wheel])
    start = np.array([r.distance for r in records] + [float(distance)])
    step = np.array([r.step for r in records] + [np.nan])
    orders = np.arange(1, n_orders + 1)
    io, iwo, iwa, iw = (
        ("iteration",),
        ("iteration", "wheel", "order"),
        ("iteration", "wheel", "angle"),
        ("iteration", "wheel"),
    )
    data = {
        "distance": (io, start, {"units": "m", "long_name": "running distance at the start of the iteration"}),
        "step_distance": (
            io,
            step,
            {"units": "m", "long_name": "wear step: running distance the iteration's wear rate is applied over"},
        ),
        "rolled_distance": (
            iw,
            rolled,
            {"units": "m", "long_name": "distance rolled in the iteration's dynamics records"},
        ),
        "amplitude": (iwo, amplitude, {"units": "m", "long_name": "peak amplitude of the order's radius deviation"}),
        "phase": (iwo, phase, {"units": "rad", "long_name": "phase of the order's radius deviation"}),
        "roughness_level": (
            iwo,
            level_from_amplitude(amplitude),
            {"units": "dB", "long_name": f"roughness level of the order, dB re {REFERENCE_ROUGHNESS:g} m rms"},
        ),
        "radius_deviation": (iwa, deviation, {"units": "m", "long_name": "radius deviation around the circumference"}),
        "nominal_radius": (iw, radius, {"units": "m", "long_name": "mean rolling radius of the wheel"}),
        "growth_rate": (
            iwo,
            growth,
            {"units": "m-1", "long_name": "growth rate of the order's amplitude per metre of running, (dA/ds)/A"},
        ),
        "growth_rate_db": (
            iwo,
            growth * DB_PER_NEPER * 1e6,
            {"units": "dB", "long_name": "growth of the order's roughness level per 1000 km of running"},
        ),
        "wear_rate_amplitude": (
            iwo,
            np.abs(wear_rate),
            {"units": "1", "long_name": "order amplitude of the wear depth per metre of running"},
        ),
        "wear_rate_phase": (
            iwo,
            np.angle(wear_rate),
            {"units": "rad", "long_name": "order phase of the wear depth per metre of running"},
        ),
        "volume_rate": (iw, volume, {"units": "m2", "long_name": "worn volume per metre of running"}),
    }
    coords = {
        "iteration": ("iteration", np.array(index), {"long_name": "wear iteration"}),
        "order": ("order", orders, {"long_name": "out-of-roundness order (waves per circumference)"}),
        "angle": ("angle", angle, {"units": "rad", "long_name": "angle on the wheel from its mark"}),
        **_wheel_coordinates(wheelset, side),
    }
    return xr.Dataset(data, coords=coords)


def loop_state(dataset):
    """``(wheels, distance, next_iteration)`` of a dataset's last iteration: the state to resume from."""
    last = dataset.isel(iteration=-1)
    wheels = tuple(
        WheelOutOfRoundness(float(r), a, p)
        for r, a, p in zip(last["nominal_radius"].values, last["amplitude"].values, last["phase"].values)
    )
    return wheels, float(last["distance"]), int(last["iteration"])


def join_blocks(blocks):
    """One dataset of consecutive blocks: each block's last iteration (its end state) is the next
    block's first; ``ValueError`` when a block does not start where the one before ends."""
    parts = []
    for k, block in enumerate(blocks):
        if k + 1 < len(blocks):
            following = blocks[k + 1]
            first, last = following.isel(iteration=0), block.isel(iteration=-1)
            if int(first["iteration"]) != int(last["iteration"]) or not np.array_equal(
                first["amplitude"].values, last["amplitude"].values
            ):
                raise ValueError(
                    f"wear blocks {k} and {k + 1}: block {k + 1} does not start from the state block {k} ends with "
                    f"(iteration {int(last['iteration'])})"
                )
            block = block.isel(iteration=slice(None, -1))
        parts.append(block)
    return xr.concat(parts, dim="iteration", data_vars="minimal", coords="minimal", compat="override")
