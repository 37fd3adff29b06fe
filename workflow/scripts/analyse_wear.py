"""Rule analyse_wear: growth rates of the wheel polygons of every wear case, and their comparisons.

Per case, the growth rate of each order (``growth_rate_db`` of ``wear.loop``, dB per 1000 km) is
averaged over the loop's iterations and the eight wheels, with its standard error (the spread of
those samples over the root of their number: each iteration starts from new random wheel angles
and each wheel from its own phases, so the wear not locked to an order's own out-of-roundness
scatters between them). The dominant order is the one of the highest mean growth rate; where
every order decays that is the one decaying least, and the peak order, the most prominent local
maximum of the growth rate over the orders (``scipy.signal.find_peaks``, prominence in dB per
1000 km, orders 2..N-1), is the order a mechanism singles out against its neighbours. Their
frequencies n f_rot, f_rot = V / (2 pi R), are what the constant-frequency law compares across
speeds. Frequencies of the model (wheelset first bending, wheel/track resonance, track modes with
the bogie, rail pinned-pinned) are marked as the orders f / f_rot they meet, and sleeper passing
as 2 pi R / d (the same at every speed). The floor of the RW-EW comparison is the same
comparison with the EW's bending modes x50 (``ews``), where the bending dynamics vanish.
"""

import logging

import numpy as np
import xarray as xr
from scipy.signal import find_peaks

from analysis.frequencies import model_frequencies
from analysis.runs import model_inputs
from pipeline.io import write_netcdf
from pipeline.provenance import add_provenance
from pipeline.rule import rule_errors_logged

TRACK_MODE = "track mode, rails symmetric"  # of analysis.frequencies.model_frequencies
MARKERS = ("wheelset first bending", "wheel/track resonance", TRACK_MODE, "rail pinned-pinned")


def peak_order(orders, growth):
    """``(order, prominence)`` of the most prominent local maximum of ``growth`` over ``orders``
    (NaN, 0 without one)."""
    finite = np.isfinite(growth)
    peaks, properties = find_peaks(np.where(finite, growth, np.nanmin(growth)), prominence=0.0)
    if peaks.size == 0:
        return np.nan, 0.0
    k = int(np.argmax(properties["prominences"]))
    return float(orders[peaks[k]]), float(properties["prominences"][k])


def case_growth(polygon):
    """Mean and standard error over iterations and wheels of the growth rate [dB/1000 km] per order."""
    g = polygon["growth_rate_db"].isel(iteration=slice(None, -1))  # the last iteration is the end state
    samples = g.stack(sample=("iteration", "wheel"))
    n = samples.notnull().sum("sample")
    return samples.mean("sample"), samples.std("sample", ddof=1) / np.sqrt(n)


def wheel_level(polygon):
    """Roughness level [dB re 1 um] of the wheels' mean-square amplitude, per iteration and order."""
    mean_square = (0.5 * polygon["amplitude"] ** 2).mean("wheel")
    with np.errstate(divide="ignore"):
        return 10.0 * np.log10(mean_square / 1e-12)


def marked_frequencies(frequencies, receptance):
    """The model's frequencies [Hz] marked in the growth-rate figure (:data:`MARKERS`)."""
    return np.array(
        [
            frequencies["bending_frequency"],
            frequencies["wheel_track_resonance"],
            frequencies["track_modes"][TRACK_MODE],
            float(receptance["pinned_pinned_frequency"]),
        ]
    )


def analyse(polygons, cases, comparisons, frequencies, receptance, sleeper_spacing):
    names = list(polygons)
    first = polygons[names[0]]
    orders = first["order"].values
    n_iter = max(p.sizes["iteration"] for p in polygons.values())
    mean, se, level, distance = [], [], [], []
    for name in names:
        p = polygons[name]
        m, s = case_growth(p)
        mean.append(m.values)
        se.append(s.values)
        lv = np.full((n_iter, orders.size), np.nan)
        lv[: p.sizes["iteration"]] = wheel_level(p).values
        level.append(lv)
        d = np.full(n_iter, np.nan)
        d[: p.sizes["iteration"]] = p["distance"].values
        distance.append(d)
    mean, se = np.array(mean), np.array(se)
    speed = np.array([polygons[n].attrs["speed"] for n in names])
    radius = np.array([polygons[n].attrs["wheel_radius"] for n in names])
    f_rot = speed / (2.0 * np.pi * radius)
    dominant = orders[np.nanargmax(mean, axis=1)]
    peak, prominence = np.array([peak_order(orders, m) for m in mean]).T
    marked = marked_frequencies(frequencies, receptance)
    ds = xr.Dataset(
        {
            "growth_rate": (
                ("case", "order"),
                mean,
                {"units": "dB", "long_name": "mean growth of the order's roughness level per 1000 km"},
            ),
            "growth_rate_se": (
                ("case", "order"),
                se,
                {"units": "dB", "long_name": "standard error of the mean growth per 1000 km"},
            ),
            "level": (
                ("case", "iteration", "order"),
                np.array(level),
                {"units": "dB", "long_name": "roughness level of the wheels' mean-square amplitude, dB re 1 um"},
            ),
            "distance": (
                ("case", "iteration"),
                np.array(distance),
                {"units": "m", "long_name": "running distance at the start of the iteration"},
            ),
            "speed": (("case",), speed, {"units": "m s-1", "long_name": "running speed"}),
            "wheel_radius": (("case",), radius, {"units": "m", "long_name": "nominal rolling radius"}),
            "rotation_frequency": (
                ("case",),
                f_rot,
                {"units": "Hz", "long_name": "wheel rotation frequency V / (2 pi R)"},
            ),
            "model": (("case",), np.array([cases[n]["model"] for n in names]), {"long_name": "wheelset model"}),
            "dominant_order": (("case",), dominant, {"long_name": "order of the highest mean growth rate"}),
            "dominant_frequency": (
                ("case",),
                dominant * f_rot,
                {"units": "Hz", "long_name": "passing frequency n f_rot of the dominant order"},
            ),
            "peak_order": (
                ("case",),
                peak,
                {"long_name": "order of the most prominent local maximum of the growth rate"},
            ),
            "peak_prominence": (
                ("case",),
                prominence,
                {"units": "dB", "long_name": "prominence of that maximum over its neighbours, per 1000 km"},
            ),
            "peak_frequency": (
                ("case",),
                peak * f_rot,
                {"units": "Hz", "long_name": "passing frequency n f_rot of the peak order"},
            ),
            "dominant_growth_rate": (
                ("case",),
                np.nanmax(mean, axis=1),
                {"units": "dB", "long_name": "growth of the dominant order per 1000 km"},
            ),
            "marked_frequency": (
                ("marker",),
                marked,
                {"units": "Hz", "long_name": "frequency of the model marked as an order"},
            ),
            "marked_order": (
                ("case", "marker"),
                marked[None, :] / f_rot[:, None],
                {"long_name": "order f / f_rot of the marked frequency"},
            ),
            "sleeper_order": (
                ("case",),
                2.0 * np.pi * radius / sleeper_spacing,
                {"long_name": "sleeper passing as an order, 2 pi R / d"},
            ),
        },
        coords={
            "case": ("case", names),
            "order": ("order", orders, {"long_name": "out-of-roundness order"}),
            "iteration": ("iteration", np.arange(n_iter), {"long_name": "wear iteration"}),
            "marker": ("marker", list(MARKERS)),
        },
    )
    for key in ("comparison", "floor"):
        pair = comparisons[key]
        difference = ds["growth_rate"].sel(case=pair["elastic"]) - ds["growth_rate"].sel(case=pair["rigid"])
        error = np.hypot(ds["growth_rate_se"].sel(case=pair["elastic"]), ds["growth_rate_se"].sel(case=pair["rigid"]))
        ds[f"{key}_difference"] = difference.drop_vars("case", errors="ignore").assign_attrs(
            units="dB", long_name=f"growth per 1000 km, {pair['elastic']} - {pair['rigid']}"
        )
        ds[f"{key}_difference_se"] = error.drop_vars("case", errors="ignore").assign_attrs(
            units="dB", long_name="its standard error"
        )
        ds.attrs[f"{key}_cases"] = f"{pair['elastic']} - {pair['rigid']}"
        ds.attrs[f"{key}_max_difference"] = float(np.nanmax(np.abs(difference)))
        ds.attrs[f"{key}_max_difference_units"] = "dB per 1000 km"
    for key in ("speed_series", "diameter_series", "metro", "braking"):
        for model, value in comparisons.get(key, {}).items():
            ds.attrs[f"{key}_{model}"] = value if isinstance(value, str) else ", ".join(value)
    ds.attrs["growth_rate_statistic"] = "mean over iterations and the eight wheels; standard error std / sqrt(samples)"
    return ds


def main(inputs, output, cases, comparisons, position, log_path, rule="analyse_wear"):
    logging.basicConfig(filename=log_path, level=logging.INFO, force=True)
    polygons = {}
    for path in inputs["polygons"]:
        with xr.open_dataset(path) as ds:
            polygons[ds.attrs["case"]] = ds.load()
    named = [v for pair in comparisons.values() for v in pair.values()]
    missing = sorted({n for v in named for n in ([v] if isinstance(v, str) else v)} - set(polygons))
    if missing:
        raise ValueError(f"analysis.wear names wear cases without a loop: {missing}; expected names of wear.cases")
    datasets, sleeper_spacing, wheel_mass = model_inputs(inputs)
    frequencies = model_frequencies(*datasets, wheel_mass=wheel_mass, position=position)
    ds = analyse(polygons, cases, comparisons, frequencies, datasets[2], sleeper_spacing)
    for name in ds["case"].values:
        c = ds.sel(case=name)
        logging.info(
            "%s: dominant order %d (%.1f Hz), %.2f dB per 1000 km; peak order %g (%.1f Hz, prominence %.2f dB)",
            name, int(c["dominant_order"]), float(c["dominant_frequency"]), float(c["dominant_growth_rate"]),
            float(c["peak_order"]), float(c["peak_frequency"]), float(c["peak_prominence"]),
        )  # fmt: skip
    ds = add_provenance(
        ds,
        rule=rule,
        title="Growth rates of the wheel polygons: rigid against elastic wheelsets, speeds, diameters, metro",
        config={"cases": cases, "comparisons": comparisons},
        references=("archard1953", "jendel2002", "tao2020"),
        inputs=[*inputs["polygons"], inputs["track"], inputs["vehicle"]],
    )
    write_netcdf(ds, output)


if __name__ == "__main__":
    sm = snakemake  # noqa: F821
    with rule_errors_logged(sm.log[0]):
        main(
            sm.input, sm.output[0], sm.params.cases, sm.params.comparisons, sm.params.position, sm.log[0], rule=sm.rule
        )
