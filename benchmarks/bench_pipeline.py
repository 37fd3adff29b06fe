"""Where a pipeline run's time went: the jobs' wall times by rule, and the coupled runs' share.

Reads what a finished ``snakemake`` run leaves in its results folder: the ``benchmark:`` file of
every job (``results/benchmarks/<rule>/...tsv``, Snakemake's wall seconds ``s``) and the logs of
the coupled runs and wear blocks (``results/logs/simulate_*/``, one log per job of
simulate_coupled or of a series rule: "built in", "integrated ... s in ... s wall" per run;
``results/logs/wear_block/<case>/<block>.log``: "... s simulated in ... s wall"). Prints per rule
the jobs, their total and largest wall time; for the coupled runs the simulated seconds, the time
integrating and building and the rest (starting Python, loading the kernels, writing the files),
and the spread of their wall seconds per simulated second; for the wear blocks the time in their
coupled runs. The sum over the jobs, halved, is the run's wall time
on two cores where both stay busy.

Run after a full reproduction: ``python benchmarks/bench_pipeline.py [results folder]`` (default
the repository's ``results``; ``.test/results`` for the reduced reproduction).
"""

import argparse
import re
from collections import defaultdict
from pathlib import Path

import numpy as np
from configured import REPOSITORY

BUILT = re.compile(r"built in ([0-9.]+) s")
INTEGRATED = re.compile(r"integrated ([0-9.]+) s in ([0-9.]+) s wall")
WEAR_RUN = re.compile(r": ([0-9.]+) s simulated in ([0-9.]+) s wall")


def job_times(results):
    """``{rule: [wall seconds of each job]}`` from the jobs' benchmark files."""
    times = defaultdict(list)
    for path in sorted((results / "benchmarks").rglob("*.tsv")):
        rule = path.relative_to(results / "benchmarks").parts[0].removesuffix(".tsv")
        header, row = path.read_text().splitlines()[:2]
        times[rule].append(float(row.split("\t")[header.split("\t").index("s")]))
    return times


def log_files(logs, rule):
    """The log files of a rule's jobs: ``<logs>/<rule>.log`` of a job without wildcards, else those
    under ``<logs>/<rule>/``."""
    single = logs / f"{rule}.log"
    return [single] if single.is_file() else sorted((logs / rule).rglob("*.log"))


def log_values(paths, pattern):
    """The groups of ``pattern`` (floats) in every line of the log files ``paths`` that matches it."""
    found = []
    for path in paths:
        for line in path.read_text().splitlines():
            match = pattern.search(line)
            if match:
                found.append([float(g) for g in match.groups()])
    return np.array(found).reshape(-1, pattern.groups)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", nargs="?", type=Path, default=REPOSITORY / "results")
    args = parser.parse_args()
    times = job_times(args.results)
    if not times:
        raise SystemExit(f"{args.results / 'benchmarks'}: no job benchmark files (run the pipeline first)")
    total = sum(sum(t) for t in times.values())
    print(f"{sum(len(t) for t in times.values())} jobs, {total / 60:.1f} min of wall time in all")
    for rule, t in sorted(times.items(), key=lambda item: -sum(item[1])):
        print(f"  {rule:40s} {len(t):4d} jobs {sum(t):8.1f} s, largest {max(t):6.1f} s")
    logs = args.results / "logs"
    rules = sorted(rule for rule in times if rule.startswith("simulate_"))
    coupled = sum(sum(times[rule]) for rule in rules)
    files = [path for rule in rules for path in log_files(logs, rule)]
    built, integrated = log_values(files, BUILT), log_values(files, INTEGRATED)
    if len(integrated):
        rate = integrated[:, 1] / integrated[:, 0]
        building, integrating = built[:, 0].sum(), integrated[:, 1].sum()
        print(
            f"coupled runs: {len(integrated)} runs, {integrated[:, 0].sum():.1f} s simulated; {coupled:.1f} s in all: "
            f"{integrating:.1f} s integrating, {building:.1f} s building, {coupled - integrating - building:.1f} s the "
            f"rest ({(coupled - integrating - building) / len(integrated):.2f} s a run)"
        )
        print(
            "  wall s per simulated s: median {:.2f}, 10-90 % {:.2f}-{:.2f}, largest {:.2f}".format(
                np.median(rate), *np.percentile(rate, [10, 90]), rate.max()
            )
        )
    wear = log_values(log_files(logs, "wear_block"), WEAR_RUN)
    if len(wear):
        print(
            f"wear blocks: {sum(times.get('wear_block', [])):.1f} s in all, {wear[:, 1].sum():.1f} s of it in their "
            f"{len(wear)} coupled runs ({wear[:, 0].sum():.1f} s simulated, builds included)"
        )


if __name__ == "__main__":
    main()
