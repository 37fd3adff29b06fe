"""Rule plot_wear: the wear loop's figures from results/analysis/wear.nc.

* growth rate per order: (a) RW, EW and the floor pair's EW (bending modes x50) at 300 km/h with
  their standard errors (and the braked pair, dotted, where configured), (b) the speed series,
  (c) the diameter series, (d) the metro-style case; the model's frequencies marked as the orders
  they meet (dotted) and sleeper passing (dash-dot);
* waterfall: roughness level by order over the iterations, RW and EW of the comparison;
* constant frequency: the passing frequency n f_rot of the dominant and of the peak order
  (``analyse_wear``), and the orders, against speed.
"""

import logging

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from analysis.style import STYLE
from pipeline.io import save_figure
from pipeline.provenance import add_provenance
from pipeline.rule import rule_errors_logged

MARKER_STYLE = {"color": "0.35", "ls": ":", "lw": 1.0}


def _growth(ax, ds, case, **style):
    c = ds.sel(case=case)
    n = c["order"].values
    ax.plot(n, c["growth_rate"], **style)
    ax.fill_between(
        n,
        c["growth_rate"] - c["growth_rate_se"],
        c["growth_rate"] + c["growth_rate_se"],
        color=style["color"],
        alpha=0.15,
        lw=0,
    )


def _markers(ax, ds, case, labels=True):
    c = ds.sel(case=case)
    top = float(c["order"].max())
    for marker, order in zip(ds["marker"].values, c["marked_order"].values):
        if order <= top:
            ax.axvline(order, **MARKER_STYLE)
            if labels:
                ax.text(
                    order,
                    1.0,
                    f" {marker}",
                    transform=ax.get_xaxis_transform(),
                    rotation=90,
                    va="top",
                    fontsize=6,
                    color="0.3",
                )
    ax.axvline(float(c["sleeper_order"]), color="0.35", ls="-.", lw=1.0)
    if labels:
        ax.text(
            float(c["sleeper_order"]),
            1.0,
            " sleeper passing",
            transform=ax.get_xaxis_transform(),
            rotation=90,
            va="top",
            fontsize=6,
            color="0.3",
        )


def _label(ds, case):
    c = ds.sel(case=case)
    return f"{case}: {float(c['speed']) * 3.6:.0f} km/h, {2 * float(c['wheel_radius']) * 1e3:.0f} mm"


def growth_figure(ds, comparisons):
    fig, axes = plt.subplots(2, 2, figsize=(11.0, 7.5), constrained_layout=True)
    (a, b), (c, d) = axes
    pair, floor = comparisons["comparison"], comparisons["floor"]
    _growth(a, ds, pair["rigid"], **STYLE["rigid"])
    _growth(a, ds, pair["elastic"], **STYLE["elastic"])
    _growth(a, ds, floor["elastic"], color="C2", ls="-.", label="EW, bending modes x50 (floor)")
    if "braking" in comparisons:
        braking = comparisons["braking"]
        _growth(a, ds, braking["rigid"], color="C0", ls=":", label="RW braked (mu_t < 0)")
        _growth(a, ds, braking["elastic"], color="C1", ls=":", label="EW braked (mu_t < 0)")
    _markers(a, ds, pair["rigid"])
    a.set_title(f"(a) {_label(ds, pair['rigid'])}", fontsize=9)
    for ax, key, title in ((b, "speed_series", "(b) speeds"), (c, "diameter_series", "(c) wheel diameters")):
        for k, (rigid, elastic) in enumerate(zip(comparisons[key]["rigid"], comparisons[key]["elastic"])):
            colour = f"C{k + 3}"
            _growth(ax, ds, elastic, color=colour, ls="-", label=f"EW {_label(ds, elastic)}")
            _growth(ax, ds, rigid, color=colour, ls="--", label="RW, same")
        ax.set_title(f"{title}: EW solid, RW dashed", fontsize=9)
    metro = comparisons["metro"]
    _growth(d, ds, metro["rigid"], **STYLE["rigid"])
    _growth(d, ds, metro["elastic"], **STYLE["elastic"])
    _markers(d, ds, metro["rigid"])
    d.set_title(f"(d) metro-style: {_label(ds, metro['rigid'])}", fontsize=9)
    for ax in axes.flat:
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xlabel("order (waves per wheel circumference)")
        ax.set_ylabel("growth [dB per 1000 km]")
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=6.5, loc="lower left")
    return fig


def waterfall_figure(ds, comparisons):
    pair = comparisons["comparison"]
    fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.2), sharey=True, constrained_layout=True)
    levels = ds["level"].sel(case=[pair["rigid"], pair["elastic"]])
    vmin, vmax = float(np.nanmin(levels)), float(np.nanmax(levels))
    for ax, model in zip(axes, ("rigid", "elastic")):
        c = ds.sel(case=pair[model])
        km = c["distance"].values / 1e3
        valid = np.isfinite(km)
        mesh = ax.pcolormesh(
            c["order"].values,
            km[valid],
            c["level"].values[valid],
            shading="nearest",
            vmin=vmin,
            vmax=vmax,
            cmap="viridis",
        )
        ax.set_title(f"{STYLE[model]['label']}: {_label(ds, pair[model])}", fontsize=9)
        ax.set_xlabel("order (waves per wheel circumference)")
    axes[0].set_ylabel("running distance [km]")
    fig.colorbar(mesh, ax=axes, label="roughness level [dB re 1 um]")
    return fig


def constant_frequency_figure(ds, comparisons):
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.0, 6.5), sharex=True, constrained_layout=True)
    series = comparisons["speed_series"]
    for model in ("rigid", "elastic"):
        c = ds.sel(case=series[model])
        v = c["speed"].values * 3.6
        style = {**STYLE[model], "label": f"{STYLE[model]['label']}, dominant order"}
        top.plot(v, c["dominant_frequency"], marker="o", **style)
        bottom.plot(v, c["dominant_order"], marker="o", **style)
        style = {**STYLE[model], "label": f"{STYLE[model]['label']}, peak order", "lw": 0.8}
        top.plot(v, c["peak_frequency"], marker="s", mfc="none", **style)
        bottom.plot(v, c["peak_order"], marker="s", mfc="none", **style)
    c = ds.sel(case=series["elastic"])
    v = c["speed"].values * 3.6
    f_bend = float(ds["marked_frequency"].sel(marker="wheelset first bending"))
    top.axhline(f_bend, **MARKER_STYLE, label=f"wheelset first bending {f_bend:.0f} Hz")
    bottom.plot(v, f_bend / c["rotation_frequency"], **MARKER_STYLE, label="order meeting the first bending")
    top.set_ylabel("order x f_rot [Hz]")
    bottom.set_ylabel("order")
    bottom.set_xlabel("speed [km/h]")
    for ax in (top, bottom):
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=8)
    top.set_title("Constant-frequency law: the polygon orders' passing frequency against speed", fontsize=9)
    return fig


def main(input_path, outputs, comparisons, log_path, rule="plot_wear"):
    logging.basicConfig(filename=log_path, level=logging.INFO, force=True)
    with xr.open_dataset(input_path) as ds:
        ds = ds.load()
    figures = {
        "growth": (growth_figure, "Growth rate of the wheel polygons per order"),
        "waterfall": (waterfall_figure, "Roughness level by order over the wear iterations"),
        "constant_frequency": (constant_frequency_figure, "Dominant polygon order and its frequency against speed"),
    }
    for key, (draw, title) in figures.items():
        fig = draw(ds, comparisons)
        data = add_provenance(ds, rule=rule, title=title, config={"comparisons": comparisons}, inputs=(input_path,))
        save_figure(fig, outputs[key], data=data)
        plt.close(fig)
        logging.info("wrote %s", outputs[key])


if __name__ == "__main__":
    sm = snakemake  # noqa: F821
    with rule_errors_logged(sm.log[0]):
        main(sm.input[0], sm.output, sm.params.comparisons, sm.log[0], rule=sm.rule)
