"""Rule describe_results's script: results/README.md names each dataset's rules (from its history),
dimensions and variables with units, groups the runs by model and says which variables only some
runs hold."""

import numpy as np
import pytest
import xarray as xr

from tests.scripts import load_script

describe_results = load_script("describe_results")


def write(path, variables, *rules, title="a dataset"):
    path.parent.mkdir(parents=True, exist_ok=True)
    history = "\n".join(f"2026-01-01T00:00:00+00:00 rule {rule} (workflow/scripts/{rule}.py)" for rule in rules)
    ds = xr.Dataset(
        {name: (("time",), np.zeros(size), {"units": units}) for name, (units, size) in variables.items()},
        attrs={"title": title, "history": history},
    )
    ds.to_netcdf(path)
    return path


@pytest.fixture
def tree(tmp_path):
    results = tmp_path / "results"
    stage = write(results / "fem" / "modes.nc", {"frequency": ("Hz", 3)}, "compute_modes", title="FE modes")
    runs = [
        write(results / "dynamics/a/rigid.nc", {"force": ("N", 4), "creepage": ("1", 4)}, "simulate", "archive"),
        write(results / "dynamics" / "b" / "rigid.nc", {"force": ("N", 8)}, "simulate", "archive"),
        write(results / "dynamics" / "a" / "elastic.nc", {"force": ("N", 4), "q": ("kg1/2 m", 4)}, "simulate"),
    ]
    analysis = write(results / "analysis" / "h.nc", {"psd": ("N2 Hz-1", 5)}, "analyse_h", title="PSDs")
    figure = results / "figures" / "fig01.png"
    write(figure.with_suffix(".nc"), {"psd": ("N2 Hz-1", 5)}, "analyse_h")
    figure.write_bytes(b"png")
    return results, [stage], runs, [analysis], {figure: "plot_fig01"}


def test_page_names_rules_dimensions_and_variables_with_units(tree):
    results, stages, runs, analysis, figures = tree
    page = describe_results.describe(stages, runs, analysis, figures, results)
    assert "### `fem/modes.nc`\n\nFE modes; rule `compute_modes`." in page
    assert "Dimensions: time (3)." in page and "Variables: `frequency` [Hz]." in page
    assert "### `analysis/h.nc`\n\nPSDs; rule `analyse_h`." in page
    # runs grouped by model, every rule of the history in order, sizes as a range over the runs
    assert "Rigid wheelsets, 2 runs (cases a, b); rule `simulate` then `archive`." in page
    assert "Dimensions: time (4-8)." in page
    assert "Variables: `force` [N], `creepage` [1] (only a)." in page
    assert "Elastic wheelsets, 1 run (cases a); rule `simulate`." in page
    # the figure's rule is the one that drew it, not the history of its data (here the analysis)
    assert "| `figures/fig01.png` | `plot_fig01` | `psd` |" in page


def test_main_writes_the_page_and_a_missing_figure_data_file_is_named(tree, tmp_path):
    results, stages, runs, analysis, figures = tree
    output = results / "README.md"
    describe_results.main(stages, runs, analysis, figures, output, tmp_path / "describe.log")
    assert output.read_text().startswith("# Results\n")
    figure = next(iter(figures))
    figure.with_suffix(".nc").unlink()
    missing = r"fig01\.nc: the data file of figure .*fig01\.png \(rule plot_fig01\) is missing"
    with pytest.raises(ValueError, match=missing):
        describe_results.main(stages, runs, analysis, figures, output, tmp_path / "describe.log")


def test_a_file_that_is_not_a_run_is_refused(tree):
    results, stages, runs, analysis, figures = tree
    with pytest.raises(ValueError, match=r"modes\.nc: not a coupled run"):
        describe_results.describe(stages, [*runs, stages[0]], analysis, figures, results)
