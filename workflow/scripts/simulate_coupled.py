"""Rules simulate_coupled and its series: coupled vehicle/track runs (case, model) to NetCDF.

Rule simulate_coupled makes one run; a series rule (simulate_case_models, simulate_realisations,
simulate_sweep, simulate_variants, simulate_sensitivity) makes several in one process, one after
the other (:func:`main_series`), so that Python, the compiled kernels and the wheelset modes are
loaded once for all of them. Each run's file is the one a job of simulate_coupled would write.

A run's progress bar (tqdm, in simulated time) goes to its job's log, a line every few seconds,
not to the console: ``tail -f results/logs/<rule>/...log`` (e.g.
``results/logs/simulate_case_models/harmonic_v500.log``) follows a job while Snakemake's console
keeps one entry per job.
"""

import contextlib
import logging
import re
import time

import xarray as xr

from dynamics.contact.profiles import load_profile
from dynamics.output import set_attributes
from dynamics.simulate import build, run
from dynamics.track import TRACK_KEYS
from dynamics.vehicle import VEHICLE_KEYS
from parameters import load_parameter_set
from pipeline.io import atomic_target
from pipeline.provenance import add_provenance
from pipeline.rule import rule_errors_logged


class ProgressLines:
    """File for a tqdm bar that writes its updates to ``file`` as whole lines, at most one per
    ``interval`` seconds of wall time, and always the bar's last state when it closes.

    tqdm redraws its bar in place (a carriage return before each update): in a log file that
    makes one endless line. Here each redraw replaces a pending line, written out when
    ``interval`` has passed since the last one and at the bar's closing newline.
    """

    def __init__(self, file, interval=5.0, clock=time.monotonic):
        self.file = file
        self.interval = interval
        self.clock = clock
        self.pending = ""
        self.written = None  # clock time of the last line written

    def write(self, text):
        for part in re.split(r"(\n)|\r", text):  # the captured newline closes a line
            if part == "\n":
                self._emit()
            elif part:
                self.pending = part.rstrip()
                if self.written is None or self.clock() - self.written >= self.interval:
                    self._emit()
        return len(text)

    def _emit(self):
        if self.pending:
            self.file.write(self.pending + "\n")
            self.file.flush()
            self.written = self.clock()
        self.pending = ""

    def flush(self):
        self.file.flush()


def read_modes(path):
    """The wheelset modal dataset at ``path``, loaded into memory."""
    with xr.open_dataset(path) as ds:
        return ds.load()


def read_input(path, reader, loaded=None):
    """``reader(path)``, or the object a run before it in the process read from ``path``
    (``loaded``: ``{path: object}``, filled): a series reads its parameter sets, profiles and modes
    once (none of them is changed by a run), and its contact models share the profiles' sampled
    tables."""
    if loaded is None:
        return reader(path)
    if path not in loaded:
        loaded[path] = reader(path)
    return loaded[path]


def main(
    inputs, output, case_name, case, settings, model, log_path, progress=False, rule="simulate_coupled", loaded=None
):
    """One run of ``case`` with ``model`` wheelsets into ``output``; ``loaded`` as for
    :func:`read_input`."""
    logging.basicConfig(filename=log_path, level=logging.INFO, force=True)
    log = logging.getLogger("simulate_coupled")
    # ParameterSets, not their values: a key missing from a file is named with the file
    names = ("vehicle", "track", "contact", "wheelset")
    params = {name: read_input(inputs[name], load_parameter_set, loaded) for name in names}
    params["vehicle"].require(*VEHICLE_KEYS)  # the vehicle and track models check these without the file
    params["track"].require(*TRACK_KEYS)
    modes = read_input(inputs["wheelset_modes"], read_modes, loaded) if "wheelset_modes" in inputs.keys() else None
    start = time.perf_counter()
    built = build(
        case_name,
        case,
        settings,
        vehicle_values=params["vehicle"],
        track_values=params["track"],
        contact_values=params["contact"],
        wheelset_values=params["wheelset"],
        wheel=read_input(inputs["wheel"], load_profile, loaded),
        rail=read_input(inputs["rail"], load_profile, loaded),
        wheelset_modes=modes,
        model=model,
    )
    record = built.wheelset_mass_record
    log.info(
        "case %s: rigid-body wheelset from the %s values: vehicle set %s kg, FE %s kg",
        case_name,
        record.get("wheelset_mass_source"),
        record.get("wheelset_mass_vehicle"),
        record.get("wheelset_mass_fe", "n/a"),
    )
    log.info(
        "case %s, model %s: %d DOFs, track %.1f m, static wheel load %.1f N, built in %.1f s",
        case_name,
        model,
        built.system.n_dof,
        built.track.length,
        built.wheel_load.mean(),
        time.perf_counter() - start,
    )
    start = time.perf_counter()
    # the samples go to the output's temporary file as the run goes (memory independent of the
    # duration); the bar (tqdm writes to stderr) as lines of the log, next to the logging records
    with atomic_target(output) as spool:
        with open(log_path, "a") as log_file, contextlib.redirect_stderr(ProgressLines(log_file)):
            ds = run(built, settings, progress=progress, path=spool)
        wall = time.perf_counter() - start
        simulated = built.lead_in + built.duration
        log.info("integrated %.2f s in %.1f s wall (%.1f s per simulated s)", simulated, wall, wall / simulated)
        ds.attrs["wall_seconds_per_simulated_second"] = wall / simulated
        attrs = add_provenance(
            ds,
            rule=rule,
            script="simulate_coupled",
            title=f"Coupled vehicle/track run: case {case_name}, {model} wheelsets",
            config={"case": case, "settings": settings, "model": model},
            references=("zhong2013", "zhai2009", "zhai2007", "zhai1996", "kalker1990", "shen1983"),
            inputs=[
                inputs[k]
                for k in ("vehicle", "track", "contact", "wheelset", "wheel", "rail", "irregularity")
                if k in inputs.keys()
            ],
        ).attrs
        ds.close()
        set_attributes(spool, attrs)


def main_series(inputs, outputs, runs, settings, log_path, progress=False, rule="simulate_coupled"):
    """The runs of a series rule, in order, each into its output; ``runs`` (one per output):
    ``{"case": name, "model": model, "config": case config, "inputs": [input names it reads]}``.

    The inputs are those of all the runs; each run is given only its own (``inputs``), the ones
    a job of simulate_coupled for it would have, so that its file is that job's."""
    if len(runs) != len(outputs):
        raise ValueError(f"rule {rule}: {len(runs)} runs for {len(outputs)} outputs; expected one run per output")
    loaded = {}
    for entry, output in zip(runs, outputs):
        own = {name: inputs[name] for name in entry["inputs"]}
        main(own, output, entry["case"], entry["config"], settings, entry["model"], log_path, progress, rule, loaded)


if __name__ == "__main__":
    sm = snakemake  # noqa: F821
    with rule_errors_logged(sm.log[0]):
        main_series(sm.input, sm.output, sm.params.runs, sm.params.settings, sm.log[0], progress=True, rule=sm.rule)
