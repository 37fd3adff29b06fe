"""Rule describe_results: ``results/README.md``, one page on the datasets of the results tree.

For each dataset (FE, contact and track stages, the coupled runs, the analysis): its path
relative to ``results/``, its title, the rule(s) that wrote it (from the file's own ``history``
attribute, one line per writing rule), its dimensions and its variables with units; the coupled
runs grouped by wheelset model, their cases listed once; for each figure, the rule that drew it
and the variables of the data file beside it. Everything is read from the files, not from config.
"""

import logging
import re
from pathlib import Path

import xarray as xr

from pipeline.io import write_text
from pipeline.rule import rule_errors_logged

RUN = re.compile(r"dynamics/(?P<case>[^/]+)/(?P<model>rigid|elastic|elastic_qs|elastic_stiff|elastic_stiff_qs)\.nc$")
MODELS = ("rigid", "elastic", "elastic_qs", "elastic_stiff", "elastic_stiff_qs")
"""Wheelset models of the runs, in the order listed (dynamics.simulate.WHEELSET_MODELS)."""


def writing_rules(ds):
    """Rules that wrote ``ds``, in order, from its ``history`` lines ('<time> rule <name> (...)')."""
    return re.findall(r"\brule (\w+)", ds.attrs.get("history", "")) or ["(not recorded)"]


def variable_entry(name, var):
    """```name` [units]``; a variable without units attribute says so."""
    return f"`{name}` [{var.attrs.get('units', 'no units')}]"


def dataset_section(heading, ds, summary=None, sizes=None, variables=None):
    """Markdown lines of one dataset: heading, summary (default its title) and the rules that
    wrote it, dimensions (``sizes``: text per dimension, default the sizes of ``ds``), variables
    with units (``variables``: the entries, default those of ``ds``)."""
    rules = " then ".join(f"`{rule}`" for rule in writing_rules(ds))
    sizes = sizes or {dim: str(size) for dim, size in ds.sizes.items()}
    dimensions = ", ".join(f"{dim} ({size})" for dim, size in sizes.items()) or "none"
    if variables is None:
        variables = [variable_entry(name, var) for name, var in ds.data_vars.items()]
    lines = [f"### {heading}", "", f"{summary or ds.attrs.get('title', '(no title)')}; rule {rules}.", ""]
    return lines + [f"Dimensions: {dimensions}.", "", f"Variables: {', '.join(variables)}.", ""]


def run_group_section(heading, model, runs):
    """Section of the coupled runs of one wheelset model, ``runs`` ``[(case, path), ...]``: the
    variables of every run, then those only some runs hold (an archive keeps per case only what
    the figures need) with their cases; dimension sizes as their range over the runs."""
    holders, entries, sizes = {}, {}, {}
    for case, path in runs:
        with xr.open_dataset(path) as ds:
            for name, var in ds.data_vars.items():
                holders.setdefault(name, []).append(case)
                entries.setdefault(name, variable_entry(name, var))
            for dim, size in ds.sizes.items():
                sizes.setdefault(dim, []).append(size)
    cases = [case for case, _ in runs]
    variables = [entries[name] for name, held in holders.items() if len(held) == len(cases)]
    partial = {name: held for name, held in holders.items() if len(held) < len(cases)}
    variables += [f"{entries[name]} (only {', '.join(held)})" for name, held in partial.items()]
    ranges = {dim: f"{min(n)}" if min(n) == max(n) else f"{min(n)}-{max(n)}" for dim, n in sizes.items()}
    summary = f"{model.capitalize()} wheelsets, {len(cases)} run{'s' * (len(cases) != 1)} (cases {', '.join(cases)})"
    with xr.open_dataset(runs[0][1]) as ds:
        return dataset_section(heading, ds, summary=summary, sizes=ranges, variables=variables)


def relative_to(path, results):
    path = Path(path)
    try:
        return path.relative_to(results).as_posix()
    except ValueError:
        return path.as_posix()


def describe(stages, runs, analysis, figures, results):
    """The page as a string. ``figures``: ``{figure path: rule that drew it}``; ``results``: the
    folder the paths are given relative to."""
    lines = [
        "# Results",
        "",
        "Written by rule `describe_results` from the files themselves: every dataset of this folder,",
        "the rule that wrote it (its `history` attribute), its dimensions and variables with units",
        "(their long names are in the files: `ncdump -h <file>` or `xarray.open_dataset`).",
        "Every dataset also carries the provenance attributes `source`, `history`, `commit`,",
        "`config_sha256` and `creation_time` (and `input_sha256`, `library_sha256` where they apply).",
        "Each job's log is under `logs/`, its wall time and memory under `benchmarks/`.",
        "",
        "## FE, contact and track stages",
        "",
    ]
    for path in stages:
        with xr.open_dataset(path) as ds:
            lines += dataset_section(f"`{relative_to(path, results)}`", ds)

    lines += ["## Coupled runs", ""]
    by_model = {}
    for path in runs:
        match = RUN.search(Path(path).as_posix())
        if match is None:
            raise ValueError(f"{path}: not a coupled run (expected dynamics/<case>/<model>.nc, model one of {MODELS})")
        by_model.setdefault(match["model"], []).append((match["case"], path))
    for model in MODELS:
        if model in by_model:
            first = by_model[model][0][1]
            heading = f"`{relative_to(Path(first).parent.parent, results)}/<case>/{model}.nc`"
            lines += run_group_section(heading, model, by_model[model])

    lines += ["## Analysis", ""]
    for path in analysis:
        with xr.open_dataset(path) as ds:
            lines += dataset_section(f"`{relative_to(path, results)}`", ds)

    lines += ["## Figures", "", "Each figure `<name>.png` (and `.pdf`) has its data beside it, `<name>.nc`.", ""]
    lines += ["| figure | rule | variables of the data file |", "|---|---|---|"]
    for figure, rule in figures.items():
        data = Path(figure).with_suffix(".nc")
        if not data.is_file():
            raise ValueError(f"{data}: the data file of figure {figure} (rule {rule}) is missing")
        with xr.open_dataset(data) as ds:
            names = ", ".join(f"`{name}`" for name in ds.data_vars)
        lines.append(f"| `{relative_to(figure, results)}` | `{rule}` | {names} |")
    return "\n".join(lines) + "\n"


def main(stages, runs, analysis, figures, output, log_path):
    logging.basicConfig(filename=log_path, level=logging.INFO, force=True)
    results = Path(output).parent
    text = describe(stages, runs, analysis, figures, results)
    write_text(output, text)
    logging.getLogger("describe_results").info(
        "%s: %d stage datasets, %d runs, %d analysis datasets, %d figures",
        output,
        len(stages),
        len(runs),
        len(analysis),
        len(figures),
    )


if __name__ == "__main__":
    sm = snakemake  # noqa: F821
    with rule_errors_logged(sm.log[0]):
        main(
            list(sm.input.stages),
            list(sm.input.runs),
            list(sm.input.analysis),
            dict(zip(sm.input.figures, sm.params.figure_rules)),
            sm.output[0],
            sm.log[0],
        )
