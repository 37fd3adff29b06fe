"""Rule build_archive: compact, checksummed copies of the datasets the analysis, figures and report need.

The archive ``results/archive/`` mirrors ``results/``: ``fem/wheelset_modes.nc``,
``track/receptance.nc`` and ``contact/geometry.nc`` are byte copies; ``fem/track_modes.nc``
keeps every per-mode quantity but the rail deflection along the track only for the two
bogie-related modes of figure 12 (NaN elsewhere), and drops the lateral/roll rail shapes and the
sleeper and ballast participations, which nothing downstream reads; each run
``dynamics/{case}/{model}.nc`` keeps, on the analysed wheelset, only the signals and wheels its
consumers read (:func:`run_selection`; the sweep cases also the elastic runs' modal
coordinates), on the whole time base (the spectra need the full output
rate). The wheelset sensitivity (config ``sensitivity``) keeps its FE modes
``fem/wheelset_sensitivity/wheelset_modes.nc`` as a byte copy and its EW runs
``dynamics/wheelset_sensitivity/{case}/elastic.nc`` with the vertical force of the analysed wheel;
the DIFF decomposition's EW-qs and stiff-pair runs and the model variants' runs
``dynamics/{case}/{model}.nc`` (:data:`EXTRA_RUN_VARIABLES`) that force, the contact position and the
modal coordinates of the analysed wheel.
``MANIFEST.sha256`` lists every file in ``sha256sum`` format, relative to the archive folder
(``cd results/archive && sha256sum -c MANIFEST.sha256``). ``LIBRARY.sha256`` lists, in the same
format, the library-source hash (``library_sha256`` attribute) of each rule whose datasets were
archived, read from those datasets: ``use_archive`` compares it with the current source.
"""

import datetime
import logging
import shutil
from pathlib import Path

import numpy as np
import xarray as xr

from analysis.frequencies import bogie_related_modes
from pipeline.io import atomic_write, write_netcdf, write_text
from pipeline.provenance import file_hash
from pipeline.rule import rule_errors_logged

SIDES = ("left", "right")
COPIED = {
    "wheelset_modes": "fem/wheelset_modes.nc",
    "receptance": "track/receptance.nc",
    "geometry": "contact/geometry.nc",
}
TRACK_MODES = "fem/track_modes.nc"
RUN = "dynamics/{case}/{model}.nc"
STABILITY = "stability/{name}"
WEAR = "wear/{case}/polygon.nc"
SENSITIVITY_MODES = "fem/wheelset_sensitivity/wheelset_modes.nc"
SENSITIVITY_RUN = "dynamics/wheelset_sensitivity/{case}/elastic.nc"
EXTRA_RUN_VARIABLES = ("vertical_force", "wheel_contact_y", "modal_coordinate")
"""Signals kept of the decomposition's and the variants' runs (analyse_decomposition, analyse_variants)."""
MANIFEST = "MANIFEST.sha256"
LIBRARY = "LIBRARY.sha256"
PRODUCING_RULE = {
    "wheelset_modes": "compute_wheelset_modes",
    "track_modes": "compute_track_modes",
    "receptance": "compute_track_receptance",
    "geometry": "compute_contact_geometry",
    "runs": "simulate_coupled",
}
"""The script that wrote each archived kind of dataset (the sensitivity's rules share these scripts)."""
STABILITY_RULE = {"eigen.nc": "compute_stability", "nonlinear.nc": "compute_nonlinear_stability"}
"""The script that wrote each archived stability dataset."""


def run_selection(cases, channel):
    """Signals and wheels kept for each archived case.

    Parameters
    ----------
    cases : dict
        ``harmonic``, ``white_noise``, ``figures`` (lists of case names) and ``creepage`` (one
        name): config ``analysis.harmonic.cases``, the runs of every realisation of
        ``analysis.white_noise.cases`` (its ensemble),
        ``analysis.figures.harmonic_cases`` and ``analysis.figures.creepage_case``; optionally
        ``sweep`` (list): the speed-sweep cases ``sweep_v{speed}`` and ``sweep.resonance_case``.
    channel : dict
        ``{"wheelset": int, "side": str}``, config ``analysis.channel``.

    Returns
    -------
    dict
        ``{case: {"variables": [...], "sides": [...]}}``: harmonic analysis cases keep the
        vertical force (analyse_harmonic) and the contact position on both wheels (report);
        white-noise cases the vertical and lateral forces of the channel's wheel
        (analyse_white_noise); figure cases the contact position on both wheels (figure 9); the
        creepage case the lateral creepage on both wheels (figure 10); sweep cases the vertical
        force of the channel's wheel and, under ``elastic_variables`` (elastic runs only), the
        modal coordinates (analyse_sweep).
    """
    if channel["side"] not in SIDES:
        raise ValueError(f"analysis.channel.side: {channel['side']!r}, expected one of {SIDES}")
    roles = [
        (cases["harmonic"], ("vertical_force", "wheel_contact_y"), SIDES),
        (cases["white_noise"], ("vertical_force", "lateral_force"), (channel["side"],)),
        (cases["figures"], ("wheel_contact_y",), SIDES),
        ([cases["creepage"]], ("creepage_lateral",), SIDES),
    ]
    selection = {}
    for names, variables, sides in roles:
        for case in names:
            entry = selection.setdefault(case, {"variables": [], "sides": []})
            entry["variables"] += [v for v in variables if v not in entry["variables"]]
            entry["sides"] = [s for s in SIDES if s in entry["sides"] or s in sides]
    for case in cases.get("variants", []):  # the variants' base case: its EW modal coordinates
        entry = selection.setdefault(case, {"variables": [], "sides": []})
        entry["variables"] += [v for v in ("vertical_force", "wheel_contact_y") if v not in entry["variables"]]
        entry["sides"] = [s for s in SIDES if s in entry["sides"] or s == channel["side"]]
        entry["elastic_variables"] = ["modal_coordinate"]
    for case in cases.get("sweep", []):
        entry = selection.setdefault(case, {"variables": [], "sides": []})
        entry["variables"] += [] if "vertical_force" in entry["variables"] else ["vertical_force"]
        entry["sides"] = [s for s in SIDES if s in entry["sides"] or s == channel["side"]]
        entry["elastic_variables"] = ["modal_coordinate"]
    return selection


def archive_attributes(ds, source, comment):
    """Global attributes of an archived dataset: the source's, plus where it came from."""
    now = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
    history = "\n".join(
        h for h in (ds.attrs.get("history", ""), f"{now} rule build_archive (workflow/scripts/build_archive.py)") if h
    )
    return {
        **ds.attrs,
        "history": history,
        "archive_source": str(source),
        "archive_source_sha256": file_hash(source),
        "archive_comment": comment,
    }


def reduce_run(ds, source, *, variables, wheelset, sides):
    """Archived copy of a run: ``variables`` of one ``wheelset`` and ``sides``, whole time base."""
    missing = [v for v in variables if v not in ds.data_vars]
    if missing:
        raise ValueError(f"{source}: run has no variable(s) {missing}, needed by the archive")
    if wheelset not in ds["wheelset"].values:
        raise ValueError(f"{source}: no wheelset {wheelset} (wheelsets {ds['wheelset'].values.tolist()})")
    out = ds[list(variables)].sel(wheelset=[wheelset], side=list(sides))
    kept = {
        "archive_variables": ", ".join(variables),
        "archive_wheelset": int(wheelset),
        "archive_sides": ", ".join(sides),
        "archive_time_decimation": 1,
        "archive_output_step": float(ds.attrs["output_step"]),
    }
    out.attrs = {
        **archive_attributes(
            ds,
            source,
            (
                f"compact copy of {Path(source).name}: variables {kept['archive_variables']} of wheelset "
                f"{wheelset}, side(s) {kept['archive_sides']}; time base kept whole (decimation 1, output "
                f"step {kept['archive_output_step']} s), as the spectra need the full output rate"
            ),
        ),
        **kept,
    }
    return out


def reduce_track_modes(ds, source):
    """Archived track modes: per-mode data of every mode, rail deflection of the figure-12 modes only."""
    plotted = bogie_related_modes(ds)
    dropped = [
        name
        for name, var in ds.data_vars.items()
        if name != "rail_vertical_deflection" and ({"x", "sleeper"} & set(var.dims))
    ]
    out = ds.drop_vars(dropped)
    keep = xr.DataArray(np.isin(np.arange(ds.sizes["mode"]), plotted), dims="mode")
    out["rail_vertical_deflection"] = ds["rail_vertical_deflection"].where(keep)
    out["rail_vertical_deflection"].attrs = dict(ds["rail_vertical_deflection"].attrs)
    out.attrs = {
        **archive_attributes(
            ds,
            source,
            (
                f"compact copy of {Path(source).name}: rail_vertical_deflection only for modes "
                f"{plotted.tolist()} (figure 12), NaN for the others; dropped {', '.join(dropped)}"
            ),
        ),
        "archive_plotted_modes": ", ".join(str(k) for k in plotted),
        "archive_dropped": ", ".join(dropped),
    }
    return out


def write_manifest(root, paths):
    """Write ``root/MANIFEST.sha256`` (``sha256sum`` format, paths relative to ``root``) atomically."""
    root = Path(root)
    lines = [f"{file_hash(p)}  {Path(p).relative_to(root).as_posix()}" for p in sorted(map(Path, paths))]
    write_text(root / MANIFEST, "\n".join(lines) + "\n")
    return root / MANIFEST


def library_record(sources):
    """``sha256sum``-style lines ``<library_sha256>  <rule>`` from ``{rule: [dataset paths]}``.

    A rule whose datasets carry different hashes (results from two library versions) is listed
    once per hash; a dataset without the attribute is refused (it predates the record).
    """
    lines = set()
    for rule, paths in sources.items():
        for path in paths:
            with xr.open_dataset(path) as ds:
                digest = ds.attrs.get("library_sha256")
            if digest is None:
                raise ValueError(f"{path}: no library_sha256 attribute; rerun rule {rule} before archiving it")
            lines.add(f"{digest}  {rule}")
    return "\n".join(sorted(lines, key=lambda line: line[66:])) + "\n"


def archive_sensitivity(root, sensitivity, channel):
    """Archive the sensitivity's FE modes (byte copy) and EW runs (vertical force of the analysed
    wheel, whole time base); returns the written paths."""
    target = root / SENSITIVITY_MODES
    atomic_write(target, lambda tmp: shutil.copyfile(sensitivity["wheelset_modes"], tmp))
    written = [target]
    for case, source in sensitivity["elastic"].items():
        target = root / SENSITIVITY_RUN.format(case=case)
        write_netcdf(force_of_channel(source, channel), target)
        written.append(target)
    return written


def extra_runs(paths):
    """``{case: {model: path}}`` from run paths ``.../dynamics/{case}/{model}.nc``."""
    runs = {}
    for path in map(Path, paths):
        runs.setdefault(path.parent.name, {})[path.stem] = path
    return runs


def force_of_channel(source, channel):
    """Archived copy of a run with the vertical force of the analysed wheel only."""
    with xr.open_dataset(source) as ds:
        return reduce_run(
            ds.load(), source, variables=["vertical_force"], wheelset=channel["wheelset"], sides=[channel["side"]]
        )


def reduce_polygon(ds):
    """A wear loop's polygon dataset without ``radius_deviation`` around the circumference, which its
    order amplitudes and phases give (``wear.roughness.WheelOutOfRoundness.deviation``) and which
    nothing downstream reads: 85 % of the file."""
    out = ds.drop_vars("radius_deviation").drop_dims("angle")
    out.attrs["archive_reduction"] = "radius_deviation dropped: sum_n amplitude cos(n angle + phase)"
    return out


def main(
    inputs,
    runs,
    root,
    selection,
    channel,
    log_path,
    parameter_sets=(),
    sensitivity=None,
    extra_runs=None,
    stability=(),
    wear=(),
):
    """Write the archive under ``root``.

    ``inputs``: paths of wheelset_modes, track_modes, receptance, geometry; ``runs``:
    ``{case: {"rigid": path, "elastic": path}}``; ``selection`` from :func:`run_selection`;
    ``sensitivity``: ``{"wheelset_modes": path, "elastic": {case: path}}`` or None;
    ``extra_runs``: ``{case: {model: path}}`` of the decomposition's EW-qs and stiff-pair runs and
    the model variants' runs, or None; ``stability``: paths of the stability datasets
    (``results/stability/*.nc``), copied whole, and ``wear`` those of the wear loop
    (``results/wear/{case}/polygon.nc``), without the radius deviation (:func:`reduce_polygon`).
    """
    logging.basicConfig(filename=log_path, level=logging.INFO, format="%(asctime)s %(message)s", force=True)
    root = Path(root)
    written = []
    for name, relative in COPIED.items():
        target = root / relative
        atomic_write(target, lambda tmp, source=inputs[name]: shutil.copyfile(source, tmp))
        written.append(target)
    for path in stability:
        target = root / STABILITY.format(name=Path(path).name)
        atomic_write(target, lambda tmp, source=path: shutil.copyfile(source, tmp))
        written.append(target)
    for path in wear:
        target = root / WEAR.format(case=Path(path).parent.name)
        with xr.open_dataset(path) as ds:
            write_netcdf(reduce_polygon(ds.load()), target)
        written.append(target)
    for path in parameter_sets:  # pipeline-written parameter sets, byte copies in the same layout
        target = root / Path(path).resolve().relative_to(root.resolve().parent)
        atomic_write(target, lambda tmp, source=path: shutil.copyfile(source, tmp))
        written.append(target)
    with xr.open_dataset(inputs["track_modes"]) as ds:
        write_netcdf(reduce_track_modes(ds.load(), inputs["track_modes"]), root / TRACK_MODES)
    written.append(root / TRACK_MODES)
    for case, entry in selection.items():
        if case not in runs:
            raise ValueError(f"archive: case {case!r} has no runs among the inputs {sorted(runs)}")
        for model, source in runs[case].items():
            with xr.open_dataset(source) as ds:
                variables = entry["variables"] + (entry.get("elastic_variables", []) if model == "elastic" else [])
                out = reduce_run(
                    ds.load(), source, variables=variables, wheelset=channel["wheelset"], sides=entry["sides"]
                )
            target = root / RUN.format(case=case, model=model)
            write_netcdf(out, target)
            written.append(target)
    sources = {PRODUCING_RULE[name]: [inputs[name]] for name in (*COPIED, "track_modes")}
    for path in stability:
        sources[STABILITY_RULE[Path(path).name]] = [path]
    sources["simulate_coupled"] = [path for case in selection for path in runs[case].values()]
    if wear:
        sources["wear_block"] = list(wear)  # each polygon carries its blocks' library source
    if sensitivity is not None:
        written += archive_sensitivity(root, sensitivity, channel)
        sources["compute_wheelset_modes"].append(sensitivity["wheelset_modes"])
        sources["simulate_coupled"] += list(sensitivity["elastic"].values())
    for case, models in (extra_runs or {}).items():
        for model, source in models.items():
            target = root / RUN.format(case=case, model=model)
            with xr.open_dataset(source) as ds:
                out = reduce_run(
                    ds.load(),
                    source,
                    variables=EXTRA_RUN_VARIABLES,
                    wheelset=channel["wheelset"],
                    sides=[channel["side"]],
                )
            write_netcdf(out, target)
            written.append(target)
            sources["simulate_coupled"].append(source)
    write_text(root / LIBRARY, library_record(sources))
    written.append(root / LIBRARY)
    stale = [p for p in root.rglob("*.nc") if p not in set(written)]
    for path in stale:
        path.unlink()
        logging.info("removed %s (not part of this archive)", path)
    manifest = write_manifest(root, written)
    size = sum(p.stat().st_size for p in written)
    logging.info("archive %s: %d files, %.2f MB; manifest %s", root, len(written), size / 1e6, manifest)


if __name__ == "__main__":  # true when Snakemake runs the script; false on import
    sm = snakemake  # noqa: F821
    with rule_errors_logged(sm.log[0]):
        cases = list(sm.params.run_cases)
        main(
            {k: sm.input[k] for k in ("wheelset_modes", "track_modes", "receptance", "geometry")},
            {c: {"rigid": r, "elastic": e} for c, r, e in zip(cases, sm.input.rigid, sm.input.elastic)},
            Path(sm.output.manifest).parent,
            run_selection(sm.params.cases, sm.params.channel),
            sm.params.channel,
            sm.log[0],
            parameter_sets=list(sm.input.parameter_sets),
            sensitivity={
                "wheelset_modes": sm.input.sensitivity_modes[0],
                "elastic": dict(zip(sm.params.sensitivity_cases, sm.input.sensitivity_elastic)),
            }
            if sm.params.sensitivity_cases
            else None,
            extra_runs=extra_runs(list(sm.input.extra_runs)),
            stability=list(sm.input.stability),
            wear=list(sm.input.wear),
        )
