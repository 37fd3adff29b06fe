"""analyse_decomposition: DIFF = EW - RW split into the operating point (EW-qs - RW), the bending
dynamics (EW - EW-qs) and the numerical floor (the stiff pair), from constructed runs."""

import numpy as np
import pytest
import xarray as xr

from tests.scripts import load_script
from tests.workflow.test_report import write_run

analyse_decomposition = load_script("analyse_decomposition")
build_report = load_script("build_report")

SPEED = 500 / 3.6  # m s-1
STATIC, DYNAMIC, FLOOR = 40.0, 900.0, 0.05  # N, amplitudes of the constructed components
BENDING = 117.0  # Hz
CHANNEL = {"wheelset": 1, "side": "left"}


def force(model):
    """Vertical force of each model: RW, plus a static-bending line (all elastic models but the
    stiff pair), plus a bending line (EW only) or a tiny one (the stiff EW)."""
    f_p = SPEED / 1.18

    def vertical(t, side):
        f = 6.0e4 + 8.0e3 * np.sin(2 * np.pi * f_p * t)
        if model in ("elastic", "elastic_qs"):
            f = f + STATIC * np.sin(2 * np.pi * f_p * t + 1.0)
        if model == "elastic":
            f = f + DYNAMIC * np.sin(2 * np.pi * BENDING * t)
        if model == "elastic_stiff":
            f = f + FLOOR * np.sin(2 * np.pi * BENDING * t)
        return f

    zero = lambda t, side: 0 * t  # noqa: E731
    return {
        "normal_force": vertical,
        "vertical_force": vertical,
        "lateral_force": zero,
        "wheel_contact_y": zero,
        "creepage_lateral": zero,
    }


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("dynamics")
    return {
        "harmonic_v500": {
            model: write_run(
                root / f"{model}.nc",
                model,
                SPEED,
                force(model),
                "harmonic",
                1.0,
                modal_frequency_factor=100.0 if "stiff" in model else 1.0,
            )
            for model in analyse_decomposition.DECOMPOSITION_MODELS
        }
    }


def test_components_have_the_constructed_amplitudes(runs, tmp_path):
    output = tmp_path / "decomposition.nc"
    settings = {"cases": ["harmonic_v500"], "channel": CHANNEL}
    analyse_decomposition.main(runs, output, settings, tmp_path / "d.log")
    with xr.open_dataset(output) as ds:
        a = ds["amplitude"].sel(case="harmonic_v500")
        # sampled sines at 4 kHz: crests missed by at most 1 - cos(pi f dt) = 0.1 % at 117 Hz
        assert float(a.sel(component="static")) == pytest.approx(STATIC, rel=2e-3)
        assert float(a.sel(component="dynamic")) == pytest.approx(DYNAMIC, rel=2e-3)
        assert float(a.sel(component="floor")) == pytest.approx(FLOOR, rel=2e-3)
        assert float(ds["floor_ratio"].sel(case="harmonic_v500")) == pytest.approx(FLOOR / DYNAMIC, rel=5e-3)
        assert ds["amplitude"].attrs["units"] == "N" and "commit" in ds.attrs


def test_a_missing_model_run_is_named(runs, tmp_path):
    partial = {"harmonic_v500": {m: p for m, p in runs["harmonic_v500"].items() if m != "elastic_qs"}}
    with pytest.raises(ValueError, match=r"case harmonic_v500 has no \['elastic_qs'\] run"):
        analyse_decomposition.main(
            partial, tmp_path / "d.nc", {"cases": ["harmonic_v500"], "channel": CHANNEL}, tmp_path / "d.log"
        )
    assert not (tmp_path / "d.nc").exists()


def test_report_rows_give_the_dynamic_ratio_and_the_floor():
    cases = ["harmonic_v200", "harmonic_v300", "harmonic_v500"]
    components = list(analyse_decomposition.COMPONENTS)
    amplitude = np.array([[110.0, 10.0, 100.0, 0.01], [160.0, 10.0, 150.0, 0.02], [1310.0, 10.0, 1300.0, 0.5]])
    ds = xr.Dataset(
        {
            "amplitude": (("case", "component"), amplitude),
            "speed": ("case", [200 / 3.6, 300 / 3.6, 500 / 3.6]),
            "floor_frequency_factor": ("case", [100.0] * 3),
            "excitation_wavelength": ("case", [1.18] * 3),
        },
        coords={"case": cases, "component": components},
    )
    rows = build_report.decomposition_rows(ds, cases[:2], cases[2:], f_b=117.0, sleeper_spacing=0.6)
    ratio = next(r for r in rows if r.statement.startswith("DIFF_dyn amplitude, harmonic_v500"))
    assert ratio.pipeline.startswith(f"{1300 / 125:.2f} (1300 N / 125 N)")
    # 200 km/h: v/d = 92.6 Hz, -21 % from 117 Hz; 300 km/h: v/d = 138.9 Hz, +19 %: both off resonance
    assert "harmonic_v200 nearest line v/d = 92.6 Hz (-21 %)" in ratio.explanation
    assert "harmonic_v300 nearest line v/d = 138.9 Hz (+19 %)" in ratio.explanation
    assert "NOT off resonance" not in ratio.explanation
    # with a 92 Hz bending frequency, 200 km/h is resonant with the sleeper passing
    ratio = next(
        r
        for r in build_report.decomposition_rows(ds, cases[:2], cases[2:], f_b=92.0, sleeper_spacing=0.6)
        if r.statement.startswith("DIFF_dyn")
    )
    assert "harmonic_v200 nearest line v/d = 92.6 Hz (+1 %, within 15 %: NOT off resonance)" in ratio.explanation
    floor = rows[-1]
    # the largest floor (0.5 N, harmonic_v500) over the resonant DIFF_dyn (1300 N)
    assert floor.pipeline.startswith(f"{100 * 0.5 / 1300:.3g} %") and "met" in floor.explanation
    assert "NOT" not in floor.explanation
