"""Rule wear_block: one block of iterations of the polygonal-wear loop of a wear case.

Each iteration runs the coupled model (``dynamics.simulate``) with the current out-of-roundness of
the eight wheels, seen through the contact filter (``wear.filter.filtered``, semi-axis a of the
static contact), over whole wheel revolutions after the lead-in, and each pass from random wheel
angles (seeded by case seed, iteration and pass), so that wear not fixed to the wheel (sleeper
passing) averages out over iterations instead of locking to one angle; the wear loop
(``wear.loop``) turns the records into a wear step. Block 0 starts from the configured initial
out-of-roundness, block b > 0 from the state block b - 1 ends with (``wear.dataset.loop_state``):
a loop interrupted in a block resumes with that block.
"""

import logging
import math
import time

import numpy as np
import xarray as xr

from dynamics.contact.profiles import load_profile
from dynamics.simulate import build, run
from dynamics.track import TRACK_KEYS
from dynamics.vehicle import VEHICLE_KEYS
from parameters import load_parameter_set
from pipeline.io import write_netcdf
from pipeline.provenance import add_provenance
from pipeline.rule import rule_errors_logged
from wear import ArchardWear, TGammaWear, WheelOutOfRoundness, check_orders, filtered
from wear.dataset import loop_state, polygon_dataset
from wear.history import contact_histories
from wear.loop import LoopSettings, run_loop

KMH = 1.0 / 3.6
N_WHEELSETS = 4
SIDES = ("left", "right")
LAWS = {"archard": ArchardWear, "tgamma": TGammaWear}


def wear_law(name, parameters):
    """The configured wear law (``wear.law``) from the wear parameter set; ``None`` for ``none``."""
    if name == "none":
        return None
    if name not in LAWS:
        raise ValueError(f"wear.law: expected one of {[*LAWS, 'none']}, got {name!r}")
    return LAWS[name].from_parameters(parameters)


def loop_settings(wear):
    """:class:`wear.loop.LoopSettings` of config ``wear``."""
    step, distribution = wear["step"], wear["distribution"]
    return LoopSettings(
        points=wear["points"],
        max_fraction=step["max_fraction"],
        amplitude_floor=step["amplitude_floor"],
        max_step=step["max_step"],
        rim_allowance=wear["rim_allowance"],
        passes=wear["passes"],
        band_width=distribution["band_width"],
        patch_shape=distribution["patch_shape"],
    )


def wheel_radius(case_name, case, contact_values):
    """Nominal rolling radius [m] of a wear case: half its ``wheel_diameter``, else the contact set's."""
    if "wheel_diameter" in case:
        diameter = case["wheel_diameter"]
        if not (isinstance(diameter, (int, float)) and 0.5 < diameter < 1.5):
            raise ValueError(
                f"wear case '{case_name}': wheel_diameter = {diameter!r}: expected a diameter in m (0.5-1.5)"
            )
        return 0.5 * float(diameter)
    return float(contact_values["nominal_rolling_radius"])


def record_duration(case, wear, radius):
    """Output duration [s] of a record: ``wear.record_revolutions`` whole revolutions and one sample more."""
    speed = case["speed_kmh"] * KMH
    return wear["record_revolutions"] * 2.0 * math.pi * radius / speed + wear["output_step"]


def initial_wheels(initial, radius, max_order, n_wheels):
    """Out-of-roundness of every wheel at iteration 0 (config ``wear.initial``): ``none``, ``levels``
    (a roughness level [dB re 1 um] for every order, phases seeded per wheel) or ``file``."""
    source = initial["source"]
    if source == "none":
        return tuple(WheelOutOfRoundness.round(radius, max_order) for _ in range(n_wheels))
    if source == "levels":
        levels = np.full(max_order, float(initial["level"]))
        return tuple(
            WheelOutOfRoundness.from_levels(radius, levels, seed=[initial["seed"], j]) for j in range(n_wheels)
        )
    if source == "file":
        wheel = WheelOutOfRoundness.from_csv(initial["path"], radius, max_order)
        return tuple(wheel for _ in range(n_wheels))
    raise ValueError(f"wear.initial.source: expected one of ['none', 'levels', 'file'], got {source!r}")


def main(inputs, output, case_name, case, wear, dynamics, block, log_path, rule="wear_block"):
    logging.basicConfig(filename=log_path, level=logging.INFO, force=True)
    log = logging.getLogger("wear_block")
    params = {name: load_parameter_set(inputs[name]) for name in ("vehicle", "track", "contact", "wheelset", "wear")}
    params["vehicle"].require(*VEHICLE_KEYS)
    params["track"].require(*TRACK_KEYS)
    modes = None
    if "wheelset_modes" in inputs.keys():
        with xr.open_dataset(inputs["wheelset_modes"]) as ds:
            modes = ds.load()
    law = wear_law(wear["law"], params["wear"])
    settings = loop_settings(wear)
    radius = wheel_radius(case_name, case, params["contact"])
    contact_values = {**params["contact"].values, "nominal_rolling_radius": radius}
    dynamics_settings = {**dynamics, "output_step": wear["output_step"]}
    dynamics_case = {
        "speed_kmh": case["speed_kmh"],
        "duration": record_duration(case, wear, radius),
        "excitation": wear["excitation"],
        "wheelset_mass": wear["wheelset_mass"],
    }
    profiles = {"wheel": load_profile(inputs["wheel"]), "rail": load_profile(inputs["rail"])}
    model = case["model"]
    traction = case.get("traction_coefficient", wear["traction_coefficient"])

    def built_case(wheels=None, angle=None):
        return build(
            case_name,
            dynamics_case,
            dynamics_settings,
            vehicle_values=params["vehicle"],
            track_values=params["track"],
            contact_values=contact_values,
            wheelset_values=params["wheelset"],
            wheelset_modes=modes,
            model=model,
            out_of_roundness=wheels,
            initial_wheel_angle=angle,
            traction_coefficient=traction,
            **profiles,
        )

    # the contact filter's semi-axis: the static contact of round wheels (smallest of the eight)
    round_case = built_case()
    static = round_case.system.contact_state(0.0, round_case.u0, round_case.v0)
    semi_axis_a = float(np.min(static.resultant("a")))
    check_orders(wear["max_order"], radius, semi_axis_a, wear["filter_min_level"])

    n_blocks = math.ceil(wear["iterations"] / wear["block"])
    if not 0 <= block < n_blocks:
        raise ValueError(f"wear block {block}: expected 0..{n_blocks - 1} (wear.iterations / wear.block)")
    n_wheels = 2 * N_WHEELSETS
    if block == 0:
        wheels, distance, start = initial_wheels(wear["initial"], radius, wear["max_order"], n_wheels), 0.0, 0
    else:
        with xr.open_dataset(inputs["previous"]) as previous:
            wheels, distance, start = loop_state(previous.load())
        if start != block * wear["block"]:
            raise ValueError(
                f"{inputs['previous']}: ends at iteration {start}, block {block} starts at {block * wear['block']}"
            )
    iterations = min(wear["block"], wear["iterations"] - start)
    initial_radius = np.full(n_wheels, radius)

    def simulate(wheels, index, p):
        angle = np.random.default_rng([wear["initial"].get("seed", 0), index, p]).uniform(0.0, 2.0 * np.pi, N_WHEELSETS)
        t0 = time.perf_counter()
        built = built_case([filtered(w, semi_axis_a) for w in wheels], angle)
        ds = run(built, dynamics_settings)
        log.info(
            "iteration %d pass %d: %.3f s simulated in %.1f s wall",
            index,
            p,
            built.lead_in + built.duration,
            time.perf_counter() - t0,
        )
        return contact_histories(ds)

    records, final = run_loop(
        wheels, simulate, law, settings, iterations, start=start, distance=distance, initial_radius=initial_radius
    )
    for r in records:
        level = 20 * np.log10(np.sqrt(0.5) * np.array([w.amplitudes for w in r.wheels]).max() / 1e-6)
        log.info("iteration %d: step %.4g m, highest order level %.1f dB", r.index, r.step, level)
    ds = polygon_dataset(
        records,
        final,
        records[-1].distance + records[-1].step,
        wheelset=np.repeat(np.arange(1, N_WHEELSETS + 1), 2),
        side=np.tile(SIDES, N_WHEELSETS),
        points=settings.points,
    )
    ds.attrs.update(
        case=case_name,
        model=model,
        speed=case["speed_kmh"] * KMH,
        speed_units="m s-1",
        wheel_radius=radius,
        wheel_radius_units="m",
        contact_semi_axis_a=semi_axis_a,
        contact_semi_axis_a_units="m",
        rotation_frequency=case["speed_kmh"] * KMH / (2.0 * math.pi * radius),
        rotation_frequency_units="Hz",
        wear_law=wear["law"],
        traction_coefficient=traction,
        record_revolutions=wear["record_revolutions"],
        passes=wear["passes"],
        block=block,
        max_fraction=settings.max_fraction,
        amplitude_floor=settings.amplitude_floor,
        max_step=settings.max_step,
        rim_allowance=settings.rim_allowance,
        band_width="patch width 2b" if settings.band_width is None else settings.band_width,
        patch_shape=settings.patch_shape,
        filter_min_level=wear["filter_min_level"],
    )
    ds = add_provenance(
        ds,
        rule=rule,
        script="wear_block",
        title=f"Polygonal wear loop: case {case_name}, {model} wheelsets, block {block}",
        config={"case": case, "wear": wear, "dynamics": dynamics},
        references=("archard1953", "jendel2002", "lewis2004", "braghin2006", "tao2020", "zhai2009"),
        inputs=[inputs[k] for k in ("vehicle", "track", "contact", "wheelset", "wear", "wheel", "rail")],
    )
    write_netcdf(ds, output)


if __name__ == "__main__":
    sm = snakemake  # noqa: F821
    with rule_errors_logged(sm.log[0]):
        main(
            sm.input,
            sm.output[0],
            sm.wildcards.case,
            sm.params.case,
            sm.params.wear,
            sm.params.dynamics,
            int(sm.wildcards.block),
            sm.log[0],
            rule=sm.rule,
        )
