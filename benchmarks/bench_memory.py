"""Peak memory and build time of the coupled model against the simulated duration.

The track section is as long as the run (``dynamics.track.required_length``: speed x (lead-in +
duration) + vehicle + end margins), so its size grows with the duration. For sections of 1, 2, 4,
8, 16 and 60 s at 500 km/h (the production settings of ``workflow/config/config.yaml``: modes per
bay, vertical rail field, lead-in, end margins) it prints, each size in a fresh subprocess:

* ``track``: the :class:`dynamics.track.Track` and what ``dynamics.simulate.build`` asks of it
  (``residual_vertical_compliance``, ``static_solver`` with its ``stiffness_diagonal``, a static
  deflection under the eight static wheel loads, ``max_frequency``, ``lateral_point_mass``);
* ``case``: the whole ``dynamics.simulate.build`` of the 500 km/h harmonic case (rigid wheelsets;
  the elastic ones change only the vehicle's few DOFs), as ``benchmarks/bench_dynamics.py``;
* ``window``: the same build with the moving section of :data:`WINDOW` m
  (``dynamics.track_window``), of a size independent of the duration;

with the build time, the peak of the memory traced by ``tracemalloc`` (Python and numpy
allocations) and the peak resident set size (``ru_maxrss``, including the interpreter and the
imported libraries, printed alone as ``imports``), and two results that a change of the build's
algorithms must keep: the track's ``max_frequency`` and the static rail deflection under the
first wheel (``track``: 70 kN per wheel; ``case``: the static equilibrium). A child whose
resident set exceeds ``--limit-gib`` is stopped and reported as above it. Then, once, the memory
that ``run`` keeps per output sample (the slope of its traced peak over two short runs on the
1 s section), extrapolated to the output of each duration, for a run that keeps its samples in
memory. ``--run CASE SECONDS WINDOW DTYPE`` builds and runs a whole case in a child (e.g.
``harmonic_v200 60 65 float64``: 60 s at 200 km/h on the 65 m window, float64 records,
``dynamics.output_dtype``), its samples written to a NetCDF file as the run goes (as the
pipeline's runs do, ``dynamics.simulate.run``'s ``path``), and prints its build and run wall time
and peak resident set.

Measured (2 shared cores): the 1 s, 500 km/h build 279 MiB RSS on the 230 m section and 280 MiB
on the 65 m window (the imports alone 199 MiB); 60 s at 200 km/h on the window (1114 shifts),
62.5 us step, 4 kHz output written as it goes: 332 MiB peak with float64 samples (454 MiB of
samples, 295 MiB compressed on disk), 330 MiB with float32; 311 MiB for 15 s. Kept in memory
they would add 2.0 KiB per sample at the peak (the samples and the dataset made of them): 536 MiB
for the 60 s in float32.

Run: ``OMP_NUM_THREADS=1 python benchmarks/bench_memory.py [--durations 1 2 4] [--limit-gib 4]
[--run harmonic_v200 60 65 float32]``
"""

import argparse
import dataclasses
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
import tracemalloc

import numpy as np
import psutil
from configured import CONFIG, REPOSITORY, parameter_path

from dynamics.contact.profiles import load_profile
from dynamics.simulate import build, case_speed, run
from dynamics.track import Track, n_sleepers_for_length, required_length
from parameters import load_parameter_set

CASE = "harmonic_v500"
WINDOW = 65.0  # m, the moving section of ``window`` and ``--run`` (dynamics.track_window)
MIB = 2.0**20


def _values():
    return {k: load_parameter_set(parameter_path(k)).values for k in ("vehicle", "track", "contact", "wheelset")}


def _length(values, duration):
    """Section length [m] of a run of ``duration`` [s] of :data:`CASE` with the production lead-in."""
    vehicle, dynamics = values["vehicle"], CONFIG["dynamics"]
    return required_length(
        case_speed(CASE, CONFIG["cases"][CASE]),
        dynamics["lead_in"] + duration,
        2 * (vehicle["half_bogie_centre_distance"] + vehicle["half_wheelbase"]),
        dynamics["end_margin"],
    )


def _build_case(values, duration, settings=None, case_name=CASE):
    case = dict(CONFIG["cases"][case_name], duration=duration)
    return build(
        case_name,
        case,
        dict(CONFIG["dynamics"]) if settings is None else settings,
        vehicle_values=values["vehicle"],
        track_values=values["track"],
        contact_values=values["contact"],
        wheelset_values=values["wheelset"],
        wheel=load_profile(REPOSITORY / CONFIG["profiles"]["wheel"]),
        rail=load_profile(REPOSITORY / CONFIG["profiles"]["rail"]),
        model="rigid",
    )


def _build_track(values, duration):
    """The track of a ``duration`` [s] section and the calls that ``simulate.build`` makes on it.

    Returns the track, the static wheel positions [m] and sides, and the static deflection.
    """
    tv, dynamics = values["track"], CONFIG["dynamics"]
    n_sleepers = n_sleepers_for_length(_length(values, duration), tv["sleeper_spacing"])
    track = Track(
        tv,
        n_sleepers,
        dynamics["track_modes_per_bay"] * (n_sleepers + 1),
        timoshenko_branches=dynamics["timoshenko_branches"],
    )
    track.residual_vertical_compliance()
    lc, lt = values["vehicle"]["half_bogie_centre_distance"], values["vehicle"]["half_wheelbase"]
    x = np.repeat(dynamics["end_margin"] + 2 * np.array([0.0, lt, lc, lc + lt]), 2)  # the car's four axles
    side = np.tile([0, 1], 4)
    u = track.static_deflection(x, side, np.full(8, 70e3))
    track.lateral_point_mass(tv["rail_centroid_below_head"])
    return track, x, side, u


def _build_case_track(values, duration, window=None):
    """:func:`_build_case`'s track, static wheel positions and sides, and track state ``u0``;
    ``window`` [m]: the moving section of that length (``dynamics.track_window``)."""
    built = _build_case(values, duration, dict(CONFIG["dynamics"], track_window=window))
    system = built.system
    return built.track, system.positions(0.0), system.side_index, built.u0[system.track_slice]


def child_run(case_name, duration, window, dtype):
    """Build and run ``duration`` [s] of ``case_name`` in this process, windowed (``window`` [m])
    or not, recording ``dtype`` to a NetCDF file as the run goes (the pipeline's runs,
    ``dynamics.simulate.run``'s ``path``); print one JSON line: build and run wall time, peak RSS,
    the samples and their size in memory and on disk."""
    values = _values()
    settings = dict(CONFIG["dynamics"], track_window=window, output_dtype=dtype)
    start = time.perf_counter()
    built = _build_case(values, duration, settings, case_name)
    built_at = time.perf_counter()
    with tempfile.TemporaryDirectory() as spool:
        path = os.path.join(spool, "run.nc")
        with run(built, settings, path=path) as dataset:
            done = time.perf_counter()
            _print_run(built, settings, duration, dataset, start, built_at, done, os.path.getsize(path))


def _print_run(built, settings, duration, dataset, start, built_at, done, file_size):
    simulated = settings["lead_in"] + duration
    print(
        json.dumps(
            dict(
                build=built_at - start,
                run=done - built_at,
                rate=(done - built_at) / simulated,
                rss=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                dofs=built.track.n_dof,
                length=built.track.length,
                samples=dataset.sizes["time"],
                dataset=dataset.nbytes / MIB,
                file=file_size / MIB,
                shifts=int(dataset.attrs.get("track_window_shifts", 0)),
            )
        )
    )


def child(what, duration):
    """Measure one build in this process; print one JSON line."""
    values = _values()
    imports = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    tracemalloc.start()
    start = time.perf_counter()
    if what == "track":
        track, x, side, u = _build_track(values, duration)
    else:
        track, x, side, u = _build_case_track(values, duration, WINDOW if what == "window" else None)
    max_frequency = track.max_frequency  # by the track calls of both builds
    seconds = time.perf_counter() - start
    traced = tracemalloc.get_traced_memory()[1] / MIB
    tracemalloc.stop()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    record = dict(
        length=track.length,
        sleepers=track.n_sleepers,
        modes=track.n_modes,
        dofs=track.n_dof,
        seconds=seconds,
        traced=traced,
        rss=rss,
        imports=imports,
        max_frequency=max_frequency,
        deflection=float(track.rail_state_at(x, side, u, u)[0][0]),
    )
    print(json.dumps(record))


def child_records(durations):
    """Traced peak of ``run`` on the 1 s section for two short durations: memory per output sample."""
    values = _values()
    settings = dict(CONFIG["dynamics"], lead_in=0.005)
    built = _build_case(values, 1.0, settings)
    run(dataclasses.replace(built, duration=durations[0]), settings)  # first calls: compilation, caches
    peaks, sizes = [], []
    for duration in durations:
        tracemalloc.start()
        dataset = run(dataclasses.replace(built, duration=duration), settings)
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
        sizes.append((dataset.sizes["time"], dataset.nbytes))
    (n0, b0), (n1, b1) = sizes
    print(json.dumps(dict(per_sample=(peaks[1] - peaks[0]) / (n1 - n0), dataset_per_sample=(b1 - b0) / (n1 - n0))))


def spawn(args, limit):
    """Run this script with ``args`` in a fresh process; its JSON line and the peak RSS seen [MiB]."""
    process = subprocess.Popen(
        [sys.executable, __file__, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    watched, peak = psutil.Process(process.pid), 0.0
    while process.poll() is None:
        try:
            peak = max(peak, watched.memory_info().rss / MIB)
        except psutil.NoSuchProcess:
            break
        if peak > limit * 1024:
            process.kill()
            process.wait()
            return None, peak
        time.sleep(0.02)
    out, err = process.communicate()
    if process.returncode:
        raise RuntimeError(f"bench_memory child {args} failed:\n{err}")
    return json.loads(out.strip().splitlines()[-1]), peak


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--durations", type=float, nargs="+", default=[1, 2, 4, 8, 16, 60])
    parser.add_argument("--what", nargs="+", choices=("track", "case", "window"), default=["track", "case", "window"])
    parser.add_argument(
        "--run",
        nargs=4,
        metavar=("CASE", "SECONDS", "WINDOW", "DTYPE"),
        action="append",
        default=[],
        help="also build and run a case for SECONDS (WINDOW m or none; DTYPE float64/float32), e.g. "
        "harmonic_v200 60 65 float32",
    )
    parser.add_argument("--limit-gib", type=float, default=6.0, help="stop a child above this resident set")
    parser.add_argument("--child", nargs=2, metavar=("WHAT", "DURATION"), help=argparse.SUPPRESS)
    parser.add_argument("--child-records", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--child-run", nargs=4, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        return child(args.child[0], float(args.child[1]))
    if args.child_run:
        case_name, seconds, window, dtype = args.child_run
        return child_run(case_name, float(seconds), None if window == "none" else float(window), dtype)
    if args.child_records:
        return child_records([0.02, 0.08])
    print(
        f"machine: {platform.machine()} {platform.processor() or ''}, {os.cpu_count()} cores, "
        f"{psutil.virtual_memory().total / 2**30:.1f} GiB, {platform.system()} {platform.release()}, "
        f"Python {platform.python_version()}, numpy {np.__version__}, "
        f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')}"
    )
    dynamics = CONFIG["dynamics"]
    print(
        f"case {CASE}: {dynamics['track_modes_per_bay']} modes per bay, timoshenko_branches "
        f"{dynamics['timoshenko_branches']}, lead-in {dynamics['lead_in']} s"
    )
    for what in args.what:  # compiles the numba kernels if their cache is empty
        spawn(["--child", what, "0.1"], args.limit_gib)
    print(
        f"{'what':>6} {'duration s':>10} {'run m':>9} {'track m':>8} {'sleepers':>8} {'modes':>6} {'DOFs':>7} "
        f"{'build s':>8} {'traced MiB':>10} {'RSS MiB':>8} {'imports MiB':>11} {'f_max Hz':>17} {'w_1 mm':>17}"
    )
    values = _values()
    for what in args.what:
        for duration in args.durations:
            record, seen = spawn(["--child", what, repr(duration)], args.limit_gib)
            head = f"{what:>6} {duration:10g} {_length(values, duration):9.0f}"
            if record is None:
                print(f"{head}  stopped: resident set above {args.limit_gib:g} GiB ({seen:.0f} MiB seen)")
                continue
            print(
                f"{head} {record['length']:8.0f} {record['sleepers']:8d} {record['modes']:6d} {record['dofs']:7d} "
                f"{record['seconds']:8.2f} {record['traced']:10.1f} {record['rss']:8.0f} {record['imports']:11.0f} "
                f"{record['max_frequency']:17.12f} {record['deflection'] * 1e3:17.14f}"
            )
    for case_name, seconds, window, dtype in args.run:
        record, seen = spawn(["--child-run", case_name, seconds, window, dtype], args.limit_gib)
        head = f"run {case_name} {seconds} s, track_window {window}, output_dtype {dtype}:"
        if record is None:
            print(f"{head} stopped: resident set above {args.limit_gib:g} GiB ({seen:.0f} MiB seen)")
            continue
        print(
            f"{head} track {record['length']:.0f} m, {record['dofs']} DOFs, {record['shifts']} shifts; build "
            f"{record['build']:.1f} s, run {record['run']:.0f} s = {record['rate']:.2f} wall s per simulated s; "
            f"peak RSS {record['rss']:.0f} MiB ({seen:.0f} MiB seen); {record['samples']} samples, dataset "
            f"{record['dataset']:.0f} MiB written as the run went ({record['file']:.0f} MiB compressed on disk)"
        )
    record, _ = spawn(["--child-records"], args.limit_gib)
    step = dynamics["output_step"]
    print(
        f"\nrun: {record['per_sample'] / 1024:.2f} KiB traced per output sample at its peak (the records kept "
        f"until the end and the dataset made of them; the dataset alone {record['dataset_per_sample'] / 1024:.2f} "
        f"KiB), output step {step:g} s; for the output of each duration: "
        + ", ".join(f"{d:g} s {d / step * record['per_sample'] / MIB:.0f} MiB" for d in args.durations)
    )


if __name__ == "__main__":
    main()
