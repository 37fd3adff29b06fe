"""Cost of the coupled vehicle/track model: wall seconds per simulated second and peak memory.

Builds the 500 km/h harmonic case of ``workflow/config/config.yaml`` at the production time step
and on the production track section (long enough for the case's lead-in and duration), rigid and
elastic wheelsets in the same run (the elastic modes come from a coarse FE solution of
the configured wheelset), integrates ``--duration`` simulated seconds of each ``--repeat`` times
and prints the median rate and each run's, the peak resident memory and where the time goes
(cProfile, top functions), with the machine. Setup includes the compilation of the numba kernels
when their cache (``__pycache__``) is empty.

``--track-window 65 none`` compares the moving track section (``dynamics.track_window``, m) with
the full-length one (the profile is of the last one).

``--time-step`` runs the case at other steps than its configured one (several: compared in one
run, under the same machine load); ``--explicit-time-step`` adds runs with the lateral creep
damping explicit (the scheme before it was stepped implicitly, which needs about 1.25e-5 s at
200 km/h), for comparison.

Run: ``OMP_NUM_THREADS=1 python benchmarks/bench_dynamics.py [--duration 0.2]``, e.g.
``--case white_noise_v200 --time-step 2.5e-5 --explicit-time-step 1.25e-5``
"""

import argparse
import cProfile
import os
import platform
import pstats
import resource
import time

import numpy as np
from configured import CONFIG, REPOSITORY, parameter_path

import dynamics.simulate
from dynamics.contact.profiles import load_profile
from dynamics.integrate import integrate
from dynamics.simulate import build, case_speed, run
from dynamics.track import required_length
from fem.dataset import wheelset_modes_dataset
from fem.wheelset import geometry_from_parameters, wheelset_modes
from parameters import load_parameter_set


def _explicit_integrate(acceleration, *args, implicit_damping, **kwargs):
    """``integrate`` with the solver of the creep damping dropped: the damping stays explicit."""
    return integrate(lambda t, u, v: acceleration(t, u, v)[0], *args, **kwargs)


def measure(args, case, settings, values, wheel, rail, modes, model, dt, explicit):
    """Build the case at step ``dt`` and time ``args.repeat`` runs; print them, return the median
    rate [wall s per simulated s] and the built case. ``explicit``: the lateral creep damping
    stepped explicitly; ``settings["track_window"]``: the moving section."""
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
            run(built, settings)
        finally:
            dynamics.simulate.integrate = integrate
        walls.append(time.perf_counter() - start)
    wall = float(np.median(walls))
    simulated = settings["lead_in"] + args.duration
    steps = int(round(simulated / built.time_step))
    rate = wall / simulated
    window = f" (window, {built.window.shift:g} m shifts)" if built.window is not None else ""
    print(
        f"\n{model}: {built.system.n_dof} DOFs, track {built.track.length:.0f} m{window}, dt {built.time_step:g} s"
        f"{' (explicit creep damping)' if explicit else ''}, setup {setup:.1f} s; median {wall:.1f} s wall for "
        f"{simulated:.2f} s simulated = {rate:.1f} wall s per simulated s ({wall / steps * 1e6:.0f} us per step); "
        f"the {len(walls)} runs: {', '.join(f'{w / simulated:.1f}' for w in walls)} wall s per simulated s"
    )
    return rate, built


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
                rates[model, dt, explicit, window], built = measure(
                    args, case, dict(settings, track_window=window), values, wheel, rail, modes, model, dt, explicit
                )
        if built.window is not None:  # the runs left the section moved on: back to where the state is
            built.window.reset()
        profile = cProfile.Profile()
        profile.enable()
        for k in range(2000):  # where the time goes: the acceleration function, profiled
            built.system.acceleration_and_damping(k * built.time_step, built.u0, built.v0)[1](built.v0.copy(), 1e-5)
        profile.disable()
        pstats.Stats(profile).sort_stats("tottime").print_stats(8)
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
