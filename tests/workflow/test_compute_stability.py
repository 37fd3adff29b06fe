"""Rule compute_stability's script: the eigenvalue dataset and its figure; bad speed lists write nothing."""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from tests.scripts import load_script
from tests.shipped import CONFIG, REPOSITORY, parameter_path

compute_stability = load_script("compute_stability")


def inputs():
    return {
        **{k: str(parameter_path(k)) for k in ("vehicle", "contact", "wheelset", "track")},
        **{k: str(REPOSITORY / v) for k, v in CONFIG["profiles"].items()},
    }


def run(tmp_path, speeds):
    outputs = {"eigen": str(tmp_path / "eigen.nc"), "figure": str(tmp_path / "root_locus.png")}
    compute_stability.main(
        inputs(),
        outputs,
        {"speeds_kmh": speeds},
        CONFIG["dynamics"],
        CONFIG["contact_geometry"],
        str(tmp_path / "log"),
    )
    return outputs


def test_eigen_dataset_is_self_describing(tmp_path):
    # Three speeds bracketing no crossing: the critical speed of the configured vehicle is NaN
    # (stable over the list), the one without yaw dampers lies between 300 and 350 km/h.
    outputs = run(tmp_path, [250.0, 300.0, 350.0])
    with xr.open_dataset(outputs["eigen"]) as ds:
        for name, var in {**ds.data_vars, **ds.coords}.items():
            assert "long_name" in var.attrs, name
            if np.issubdtype(var.dtype, np.floating):
                assert "units" in var.attrs, name
        assert ds.speed.attrs["units"] == "m s-1"
        assert np.isnan(ds.attrs["critical_speed"])
        without = float(ds.critical_speed.sel(variant="without yaw dampers")) * 3.6
        assert 300 < without < 350
        assert str(ds.critical_mode_kind.sel(variant="without yaw dampers").values) == "bogie hunting"
        assert ds.attrs["gyroscopic"] == CONFIG["dynamics"]["gyroscopic"]
        assert "config_sha256" in ds.attrs
    assert Path(outputs["figure"]).is_file() and Path(outputs["figure"]).with_suffix(".nc").is_file()


@pytest.mark.parametrize("speeds, error", [([], "non-empty"), ([300.0, 250.0], "increasing"), (None, "non-empty")])
def test_bad_speed_list_writes_nothing(tmp_path, speeds, error):
    with pytest.raises(ValueError, match=f"stability.speeds_kmh.*{error}"):
        run(tmp_path, speeds)
    assert not any(tmp_path.glob("eigen*")) and not any(tmp_path.glob("root_locus*"))
