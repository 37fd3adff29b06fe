"""Rule compile_kernels: the time loop's numba kernels compiled into their cache, once, before the runs.

Every kernel is ``cache=True``: the first process to call one compiles it and writes it to the
``__pycache__`` beside its module, later processes load it in under a second. The compiled step
and the kernels called from Python take about 55 s to compile on one core, so the jobs that start
together on an empty cache (a fresh clone, two series of runs on two cores) would each spend that
time on the same kernels. This rule compiles them once, beside the FE stage (it needs no results
of other rules), and every rule that steps the coupled model (the simulations, the wear blocks,
the nonlinear stability) takes its output as an input. It builds and steps the smallest runs that
take the compiled loop's paths: rigid wheelsets at 300 km/h under the harmonic and the sampled
(white-noise) irregularity, a few steps of lead-in and of output each; the elastic wheelset, the
out-of-round wheels and rigid rails take the same compiled kernels. numba keys its cache on each
module's source (and the package drops it after any edit of its sources, ``dynamics._refresh_kernel_cache``)
and on the machine's CPU: a job on another CPU, or after an edit, compiles what it needs itself. No
result depends on this rule; its output records the runs and their wall times.
"""

import logging
import platform
import time

import numba

from dynamics.contact.profiles import load_profile
from dynamics.simulate import build, run
from parameters import load_parameter_set
from pipeline.io import write_text
from pipeline.rule import rule_errors_logged

EXCITATIONS = (
    {"type": "harmonic", "wavelength": 1.18, "amplitude": 5.0e-5},
    {"type": "white_noise", "level": 1.0e-10, "max_frequency": 500.0, "seed": 1},
)
SPEED_KMH = 300.0
STEPS = 8  # time steps of lead-in and of output each: enough for the loop, its samples and a check


def main(inputs, output, settings, log_path):
    logging.basicConfig(filename=log_path, level=logging.INFO, force=True)
    values = {
        f"{name}_values": load_parameter_set(inputs[name]) for name in ("vehicle", "track", "contact", "wheelset")
    }
    wheel, rail = load_profile(inputs.wheel), load_profile(inputs.rail)
    dt = float(settings["time_step"])
    settings = dict(settings, lead_in=STEPS * dt, output_step=dt)
    lines = [f"numba {numba.__version__}, {platform.machine()}, Python {platform.python_version()}"]
    for excitation in EXCITATIONS:
        start = time.perf_counter()
        case = {"speed_kmh": SPEED_KMH, "time_step": dt, "duration": STEPS * dt, "excitation": excitation}
        built = build(
            "compile_kernels", dict(case, wheelset_mass="vehicle"), settings, wheel=wheel, rail=rail, **values
        )
        run(built, settings).close()
        lines.append(f"rigid wheelsets, {excitation['type']} irregularity: {time.perf_counter() - start:.1f} s")
        logging.info(lines[-1])
    write_text(output, "\n".join(lines) + "\n")


if __name__ == "__main__":  # true when Snakemake runs the script; false on import
    sm = snakemake  # noqa: F821
    with rule_errors_logged(sm.log[0]):
        main(sm.input, sm.output[0], sm.params.settings, sm.log[0])
