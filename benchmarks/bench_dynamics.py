"""Cost of the coupled vehicle/track model: wall seconds per simulated second and peak memory.

Builds the 500 km/h harmonic case of ``workflow/config/config.yaml`` at the production time step
and on the production track section (long enough for the case's lead-in and duration), rigid and
elastic wheelsets in the same run (the elastic modes come from a coarse FE solution of
the configured wheelset), integrates ``--duration`` simulated seconds of each ``--repeat`` times
and prints the median rate and each run's, the peak resident memory and where the time goes
(the compiled step's kernels timed one by one), with the machine. Setup includes the compilation of the numba kernels
when their cache (``__pycache__``) is empty.

``--track-window 65 none`` compares the moving track section (``dynamics.track_window``, m) with
the full-length one (the profile is of the last one).

``--python-steps`` times each model also stepped from Python (``dynamics.simulate.run(...,
compiled=False)``, every step a Python call) and prints the ratio of the compiled loop to it.

``--time-step`` runs the case at other steps than its configured one (several: compared in one
run, under the same machine load); ``--explicit-time-step`` adds runs with the lateral creep
damping explicit (the scheme before it was stepped implicitly, which needs about 1.25e-5 s at
200 km/h), for comparison.

Run: ``OMP_NUM_THREADS=1 python benchmarks/bench_dynamics.py [--duration 0.2]``, e.g.
``--case white_noise_v200 --time-step 2.5e-5 --explicit-time-step 1.25e-5``
"""

import argparse
import os
import platform
import resource
import time

import numpy as np
from configured import CONFIG, REPOSITORY, parameter_path

import dynamics.simulate
from dynamics import stepping, system
from dynamics.contact.multipoint import _evaluate_patches
from dynamics.contact.profiles import load_profile
from dynamics.integrate import ZhaiIntegrator, integrate
from dynamics.simulate import build, case_speed, run
from dynamics.track import required_length
from dynamics.track.kernels import shifted_sines, track_forces
from fem.dataset import wheelset_modes_dataset
from fem.wheelset import geometry_from_parameters, wheelset_modes
from parameters import load_parameter_set


def _explicit_integrate(acceleration, *args, implicit_damping, advance, **kwargs):
    """``integrate`` with the solver of the creep damping dropped: the damping stays explicit
    (stepped in Python, the compiled loop steps the damping implicitly)."""
    return integrate(lambda t, u, v: acceleration(t, u, v)[0], *args, **kwargs)


def measure(args, case, settings, values, wheel, rail, modes, model, dt, explicit, compiled=True):
    """Build the case at step ``dt`` and time ``args.repeat`` runs; print them, return the median
    rate [wall s per simulated s] and the built case. ``explicit``: the lateral creep damping
    stepped explicitly; ``settings["track_window"]``: the moving section; ``compiled=False``: every
    step from Python (``dynamics.simulate.run``), the loop before the compiled steps."""
    start = time.perf_counter()
    built = build(
        args.case,
        dict(case, time_step=dt),
        settings,
        vehicle_values=values["vehicle"],
        track_values=values["track"],
        contact_values=values["contact"],
        wheelset_values=values["wheelset"],
        wheel=wheel,
        rail=rail,
        wheelset_modes=modes,
        model=model,
    )
    setup = time.perf_counter() - start
    walls = []
    for _ in range(args.repeat):  # the machine's speed varies from run to run: several runs, the median
        start = time.perf_counter()
        if explicit:
            dynamics.simulate.integrate = _explicit_integrate
        try:
            run(built, settings, compiled=compiled)
        finally:
            dynamics.simulate.integrate = integrate
        walls.append(time.perf_counter() - start)
    wall = float(np.median(walls))
    simulated = settings["lead_in"] + args.duration
    steps = int(round(simulated / built.time_step))
    rate = wall / simulated
    window = f" (window, {built.window.shift:g} m shifts)" if built.window is not None else ""
    print(
        f"\n{model}{'' if compiled else ', steps from Python'}: {built.system.n_dof} DOFs, "
        f"track {built.track.length:.0f} m{window}, dt {built.time_step:g} s"
        f"{' (explicit creep damping)' if explicit else ''}, setup {setup:.1f} s; median {wall:.1f} s wall for "
        f"{simulated:.2f} s simulated = {rate:.1f} wall s per simulated s ({wall / steps * 1e6:.0f} us per step); "
        f"the {len(walls)} runs: {', '.join(f'{w / simulated:.1f}' for w in walls)} wall s per simulated s"
    )
    return rate, built


def _per_call(function, repeat=2000):
    """Median of 5 timings of ``repeat`` calls of ``function`` [us per call]."""
    function()
    times = []
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(repeat):
            function()
        times.append((time.perf_counter() - start) / repeat * 1e6)
    return float(np.median(times))


def kernel_times(built):
    """Where a compiled step's time goes: its kernels timed one by one at the static equilibrium
    plus 100 steps (:mod:`dynamics.stepping`), printed in us per call."""
    s = built.system
    held, implicit = built.frozen, built.creep_damping == "implicit"
    solver = ZhaiIntegrator(
        lambda t, u, v: s.acceleration_and_damping(t, u, v, held=held) if implicit else s.acceleration(t, u, v),
        0.0, built.u0, built.v0, built.time_step, first_order=s.n_first_order, implicit_damping=implicit,
        stiffness_filter=built.stiffness_filter, filter_damping=built.filter_damping,
    )  # fmt: skip
    loop = stepping.CompiledStepping(s, held, implicit)
    loop(solver, 100)
    operands, w, f = loop.operands, loop.work, loop._solve
    sampling, contact, c = operands.sampling, operands.contact, operands.coupled
    raw, origin = np.empty(s.n_dof), float(s.track.origin)
    u, v, t = solver.u, solver.v, solver.t
    n_vehicle, n_rows, n_modes, block, n_sleepers = c.layout
    n_rail = n_rows * n_modes
    ut, vt = u[n_vehicle : n_vehicle + c.track_mass.size], v[n_vehicle : n_vehicle + c.track_mass.size]
    forces = np.empty(c.track_mass.size)
    rails = (w.S, sampling.six_rows, sampling.rail_rows, sampling.amp, f.amp_gram, f.amp_load)
    r = raw.copy()

    def track():
        track_forces(
            ut[:n_rail].reshape(n_rows, n_modes), vt[:n_rail].reshape(n_rows, n_modes),
            ut[block:].reshape(-1, n_sleepers), vt[block:].reshape(-1, n_sleepers), *c.track_operands,
            forces[:n_rail].reshape(n_rows, n_modes), forces[block:].reshape(-1, n_sleepers),
        )  # fmt: skip

    def second_pass():
        system._coupled_accelerations(
            system.SIDE_SIGN, w.disp, w.rate, w.patches, w.rail, w.irr[1], s.speed, s.geometry.nominal_radius,
            c.head_height, c.spin_moment, c.TR, sampling.six_rows, sampling.rail_rows, sampling.amp, w.S, u, v,
            c.layout, c.track_operands, c.track_mass, c.vehicle_operands, c.maxwell, w.creepage, w.creep, w.arm,
            w.lever_y, w.force, w.moment, raw,
        )  # fmt: skip

    def solve():
        system._creep_damping_correction(
            system.SIDE_SIGN, w.disp[:, 5], w.patches, w.lever_y, w.arm, w.creepage, s.speed, c.head_height,
            f.inverse_mass, c.TR, f.stepped_mass, rails, 0.5 * built.time_step, r[:n_vehicle],
            r[n_vehicle : n_vehicle + n_rail].reshape(n_rows, n_modes),
        )  # fmt: skip

    stepping._modal_acceleration(t, u, v, origin, loop.operands, w, raw)
    loaded = (w.patches[system._NORMAL] > 0).sum(axis=1)
    rows = [
        (
            "whole acceleration (_modal_acceleration)",
            lambda: stepping._modal_acceleration(t, u, v, origin, loop.operands, w, raw),
        ),
        ("  sines of the rail modes", lambda: shifted_sines(w.x, origin, sampling.scale, sampling.length, w.S)),
        (
            "  contact search and patches",
            lambda: _evaluate_patches(
                w.pose.copy(), contact.compliance, contact.data, contact.work, contact.iwork, w.patches
            ),
        ),
        ("  second pass (track, contact loads, vehicle)", second_pass),
        ("    of it the track forces", track),
    ]
    if implicit:
        rows.append(("creep-damping solve", solve))
    print(f"\nkernels at t = {t:.4f} s ({built.model}; loaded patches per wheel {loaded.tolist()}), us per call:")
    for label, function in rows:
        print(f"  {label:48s} {_per_call(function):7.1f}")
    snapshot = solver.snapshot()

    def steps():
        solver.restore(snapshot)
        loop(solver, 100)

    print(f"  {'a step of the compiled loop (100 per call)':48s} {_per_call(steps, 20) / 100:7.1f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=0.2, help="simulated seconds per model")
    parser.add_argument("--case", default="harmonic_v500")
    parser.add_argument("--repeat", type=int, default=3, help="runs per model; the median rate is reported")
    parser.add_argument("--time-step", type=float, nargs="*", help="steps [s] (default: the case's)")
    parser.add_argument(
        "--explicit-time-step",
        type=float,
        nargs="*",
        default=[],
        help="steps [s] with the lateral creep damping explicit",
    )
    parser.add_argument(
        "--track-window",
        nargs="+",
        default=None,
        help="dynamics.track_window [m] of the runs, 'none' for the full-length section (several: compared); "
        "default the configured one",
    )
    parser.add_argument(
        "--python-steps",
        action="store_true",
        help="also time every model stepped from Python (compiled=False) and print the compiled loop's ratio to it",
    )
    args = parser.parse_args()
    config = CONFIG
    values = {k: load_parameter_set(parameter_path(k)) for k in ("vehicle", "track", "contact", "wheelset")}
    print(f"wheelset parameter set: {parameter_path('wheelset').relative_to(REPOSITORY)}")
    geometry = geometry_from_parameters(values["wheelset"])
    modes = wheelset_modes_dataset(
        wheelset_modes(geometry, max_frequency=200.0, refinement=0, n_axle_samples=221), geometry, refinement=0
    )
    production = config["cases"][args.case]
    speed = case_speed(args.case, production)
    vehicle = values["vehicle"]
    # the production section (its lead-in and duration), whatever the benchmarked duration
    length = required_length(
        speed,
        config["dynamics"]["lead_in"] + production["duration"],
        2 * (vehicle["half_bogie_centre_distance"] + vehicle["half_wheelbase"]),
        config["dynamics"]["end_margin"],
    )
    case = dict(production, duration=args.duration)
    settings = dict(config["dynamics"], lead_in=0.02, track_length=length)
    wheel = load_profile(REPOSITORY / config["profiles"]["wheel"])
    rail = load_profile(REPOSITORY / config["profiles"]["rail"])
    print(
        f"machine: {platform.machine()} {platform.processor() or ''}, {os.cpu_count()} cores, "
        f"{platform.system()} {platform.release()}, Python {platform.python_version()}, numpy {np.__version__}, "
        f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')}"
    )
    steps = [(dt, False) for dt in (args.time_step or [production["time_step"]])]
    steps += [(dt, True) for dt in args.explicit_time_step]
    if args.track_window is None:
        windows = [CONFIG["dynamics"].get("track_window")]
    else:
        windows = [None if w == "none" else float(w) for w in args.track_window]
    rates = {}
    for model in ("rigid", "elastic"):
        for window in windows:
            for dt, explicit in steps:
                run_settings = dict(settings, track_window=window)
                rates[model, dt, explicit, window], built = measure(
                    args, case, run_settings, values, wheel, rail, modes, model, dt, explicit
                )
                if args.python_steps and not explicit:
                    python_rate = measure(
                        args, case, run_settings, values, wheel, rail, modes, model, dt, False, compiled=False
                    )[0]
                    print(
                        f"{model}: compiled steps / steps from Python = "
                        f"{rates[model, dt, explicit, window] / python_rate:.2f}"
                    )
        if built.window is not None:  # the runs left the section moved on: back to where the state is
            built.window.reset()
        kernel_times(built)
    for window in windows:
        for dt, explicit in steps:
            key = ("rigid", dt, explicit, window), ("elastic", dt, explicit, window)
            print(
                f"elastic / rigid cost at dt {dt:g} s{' (explicit creep damping)' if explicit else ''}, track_window "
                f"{window}: {rates[key[1]] / rates[key[0]]:.2f}"
            )
    print(f"peak resident memory: {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB")


if __name__ == "__main__":
    main()
