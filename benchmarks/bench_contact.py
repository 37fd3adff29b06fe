"""Cost of one evaluation of the eight wheel/rail contacts of a vehicle (four wheelsets).

Geometry from a precomputed :class:`dynamics.contact.geometry.ContactTable` (S1002 on UIC60
1:40, the benchmark set-up of ``contact_s1002_uic60.yaml``), then Hertz normal force and
ellipse (``dynamics.contact.normal``) and Kalker/Shen-Hedrick-Elkins creep forces
(``dynamics.contact.creep``); and the same with the time-loop model
:class:`dynamics.contact.model.WheelRailContact` (requirement: at most 50 us for
``evaluate`` + ``creep_forces`` of the eight contacts), with its largest deviation from the
general modules at the benchmark poses; and the multi-point model
:class:`dynamics.contact.multipoint.MultiPointContact`, searched online on new poses at every call (target: about 40 us
for the eight contacts, three patch slots each).  Prints the cost per evaluation (median and
fastest block of 200 calls: the median includes interference from other processes) and the
machine.

Run: ``OMP_NUM_THREADS=1 python benchmarks/bench_contact.py``
"""

import itertools
import os
import platform
import time
from pathlib import Path

import numpy as np

from dynamics.contact import creep, normal
from dynamics.contact.geometry import ContactTable, rail_placement
from dynamics.contact.model import WheelRailContact
from dynamics.contact.multipoint import MultiPointContact
from dynamics.contact.profiles import load_profile
from dynamics.vehicle import N_WHEELSETS
from parameters import load_parameter_set

REPOSITORY = Path(__file__).resolve().parents[1]


def timed(function, repeats):
    """Median and smallest wall time of ``function()`` [s] over ``repeats`` blocks of 200 calls."""
    blocks = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(200):
            function()
        blocks.append((time.perf_counter() - start) / 200)
    return float(np.median(blocks)), float(np.min(blocks))


def main():
    p = load_parameter_set(REPOSITORY / "workflow/config/parameters/contact_s1002_uic60.yaml")
    profiles = REPOSITORY / "workflow/resources/profiles"
    wheel = load_profile(profiles / "MBench_S1002_v3.prw")
    rail = load_profile(profiles / "MBench_UIC60_v3.prr")
    r0 = p["nominal_rolling_radius"]
    rail_y, rail_z = rail_placement(rail, gauge=p["gauge"], gauge_height=p["gauge_height"], rail_cant=p["rail_cant"])
    eta0 = 0.5 * p["back_to_back"] - wheel.back_face_y - rail_y
    start = time.perf_counter()
    table = ContactTable.build(
        wheel,
        rail,
        nominal_radius=r0,
        lateral_range=(eta0 - 0.012, eta0 + 0.012),
        roll_range=(-0.01, 0.01),
        n_lateral=481,
        n_roll=21,
    )
    build = time.perf_counter() - start
    start = time.perf_counter()
    model = WheelRailContact.build(
        wheel,
        rail,
        nominal_radius=r0,
        lateral_range=(eta0 - 0.012, eta0 + 0.012),
        roll_range=(-0.01, 0.01),
        n_lateral=481,
        n_roll=21,
        youngs_modulus=p["youngs_modulus"],
        poisson_ratio=p["poisson_ratio"],
        friction_coefficient=p["friction_coefficient"],
    )
    build_model = time.perf_counter() - start
    start = time.perf_counter()
    multipoint = MultiPointContact.build(
        wheel,
        rail,
        nominal_radius=r0,
        lateral_range=(eta0 - 0.012, eta0 + 0.012),
        roll_range=(-0.01, 0.01),
        youngs_modulus=p["youngs_modulus"],
        poisson_ratio=p["poisson_ratio"],
        friction_coefficient=p["friction_coefficient"],
    )
    build_multipoint = time.perf_counter() - start

    rng = np.random.default_rng(0)
    n = 2 * N_WHEELSETS  # two wheels each
    wheel_y = eta0 + rail_y + rng.uniform(-0.004, 0.004, n)
    wheel_z = r0 + rng.uniform(-1e-4, -2e-5, n)
    wheel_roll = rng.uniform(-2e-3, 2e-3, n)
    rail_pose = (np.full(n, rail_y), np.full(n, rail_z), np.zeros(n))
    E, nu, mu = p["youngs_modulus"], p["poisson_ratio"], p["friction_coefficient"]
    G = E / (2.0 * (1.0 + nu))
    xi_x, xi_y, spin = rng.normal(0, 1e-3, n), rng.normal(0, 1e-3, n), rng.normal(0, 0.05, n)

    def geometry():
        return table.evaluate(wheel_y, wheel_z, wheel_roll, *rail_pose)

    def full():
        c = geometry()
        gamma = c["contact_angle"] - rail_pose[2]  # contact angle relative to the rail
        delta = np.maximum(-c["separation"], 0.0) * np.cos(gamma)
        N = normal.normal_force(delta, normal.hertz_constant(c["A"], c["B"], E, nu))
        a, b = normal.hertz_ellipse(c["A"], c["B"], N, E, nu)
        return N, a, b, creep.creep_forces(xi_x, xi_y, spin, N, a, b, G=G, nu=nu, mu=mu)

    def fast():
        state = model.evaluate(wheel_y, wheel_z, wheel_roll, *rail_pose)
        return state, model.creep_forces(state, xi_x, xi_y, spin)

    patch_creepages = [np.repeat(x[:, None], multipoint.max_patches, axis=1) for x in (xi_x, xi_y, spin)]

    # new lateral positions on every call: the multi-point model returns the patches of the last
    # poses again without a search
    shifted = itertools.cycle(wheel_y + rng.uniform(-1e-5, 1e-5, (199, n)))

    def multi():
        state = multipoint.evaluate(next(shifted), wheel_z, wheel_roll, *rail_pose)
        return state, multipoint.creep_forces(state, *patch_creepages)  # creepages per patch

    start = time.perf_counter()
    multi()
    compile_multipoint = time.perf_counter() - start
    N, a, b, forces = full()
    state, fast_forces = fast()
    deviation = max(
        np.max(np.abs(x - y) / np.maximum(np.abs(y), 1e-300))
        for x, y in zip((state["normal_force"], state["a"], state["b"], *fast_forces), (N, a, b, *forces))
    )
    t_geometry = timed(geometry, 7)
    t_full = timed(full, 7)
    t_fast = timed(fast, 7)
    t_multi = timed(multi, 7)
    print(
        f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, numpy {np.__version__}, "
        f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')}"
    )
    print(f"contact table build ({table.lateral.size} x {table.roll.size}): {build:.2f} s")
    print(f"WheelRailContact build ({table.lateral.size} x {table.roll.size}): {build_model:.2f} s")
    print(
        f"MultiPointContact build: {build_multipoint:.2f} s, first call (compilation or loading the cached "
        f"kernel): {compile_multipoint:.2f} s"
    )
    for label, (median, fastest) in (
        ("geometry (table)", t_geometry),
        ("geometry + Hertz + creep (SHE), general modules", t_full),
        ("WheelRailContact evaluate + creep_forces", t_fast),
        (f"MultiPointContact evaluate + creep_forces ({multipoint.max_patches} slots)", t_multi),
    ):
        print(f"8 contacts, {label}: {median * 1e6:.1f} us per evaluation (fastest block {fastest * 1e6:.1f} us)")
    print(
        f"WheelRailContact vs general modules on the interpolated geometry: largest relative deviation "
        f"of N, a, b, Fx, Fy, Mz {deviation:.2g}"
    )


if __name__ == "__main__":
    main()
