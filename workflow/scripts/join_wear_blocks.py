"""Rule join_wear_blocks: the blocks of a wear case's loop as one dataset, ``polygon.nc``."""

import xarray as xr

from pipeline.io import write_netcdf
from pipeline.provenance import add_provenance
from pipeline.rule import rule_errors_logged
from wear.dataset import join_blocks

CASE_ATTRIBUTES = (
    "case",
    "model",
    "speed",
    "wheel_radius",
    "rotation_frequency",
    "wear_law",
    "traction_coefficient",
    "library_sha256",
)
"""Attributes every block of a case must share (the library source too: no loop of mixed code)."""


def main(paths, output, rule="join_wear_blocks"):
    blocks = []
    for path in paths:
        with xr.open_dataset(path) as ds:
            blocks.append(ds.load())
    for name in CASE_ATTRIBUTES:
        values = {str(b.attrs.get(name)) for b in blocks}
        if len(values) != 1:
            raise ValueError(f"wear blocks {list(paths)}: attribute {name} differs between blocks: {sorted(values)}")
    joined = join_blocks(blocks)
    joined.attrs = {k: v for k, v in blocks[-1].attrs.items() if k != "block"}  # provenance renewed below
    joined.attrs["blocks"] = len(blocks)
    joined = add_provenance(
        joined,
        rule=rule,
        title=f"Polygonal wear loop of case {joined.attrs['case']}: {joined.sizes['iteration'] - 1} iterations",
        config={"blocks": [str(p) for p in paths]},
        references=("archard1953", "jendel2002", "tao2020"),
        inputs=list(paths),
    )
    joined.attrs["library_sha256"] = blocks[-1].attrs["library_sha256"]  # of wear_block, the blocks' rule
    write_netcdf(joined, output)


if __name__ == "__main__":
    sm = snakemake  # noqa: F821
    with rule_errors_logged(sm.log[0]):
        main(list(sm.input), sm.output[0], rule=sm.rule)
