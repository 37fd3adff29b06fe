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


analyse_variants = load_script("analyse_variants")


def variant_run(path, model, force_amplitude, contact_range, bending_amplitude):
    """A run with the variables analyse_variants reads: a bending line in the vertical force, the
    contact position and the first vertical bending coordinate."""
    t = 0.2 + 2.5e-4 * np.arange(4001)
    line = np.sin(2 * np.pi * BENDING * t)
    shape = (t.size, 4, 2)
    force = np.broadcast_to((6.0e4 + force_amplitude * line)[:, None, None], shape)
    contact = np.broadcast_to((3e-3 + contact_range / 2 * line)[:, None, None], shape)
    modal = np.zeros((t.size, 4, 2))
    modal[:, :, 0] = bending_amplitude * line[:, None]
    xr.Dataset(
        {
            "vertical_force": (("time", "wheelset", "side"), force.copy(), {"units": "N"}),
            "wheel_contact_y": (("time", "wheelset", "side"), contact.copy(), {"units": "m"}),
            "modal_coordinate": (("time", "wheelset", "elastic_mode"), modal, {"units": "kg1/2 m"}),
        },
        coords={
            "time": t,
            "wheelset": [1, 2, 3, 4],
            "side": ["left", "right"],
            "elastic_mode": ["first_bending_vertical", "first_bending_lateral"],
        },
        attrs={"model": model},
    ).to_netcdf(path)
    return path


def test_variants_give_each_change_against_the_base(tmp_path):
    # base: DIFF_dyn 900 N, contact range 0.2 mm, bending 4e-3; the variant: 450 N, 0.5 mm, 6e-3
    built = {"base": (900.0, 2e-4, 4e-3), "axle_slope": (450.0, 5e-4, 6e-3)}
    runs = {}
    for name, (force, contact, bending) in built.items():
        runs[name] = {
            "elastic": variant_run(tmp_path / f"{name}_ew.nc", "elastic", force, contact, bending),
            "elastic_qs": variant_run(tmp_path / f"{name}_qs.nc", "elastic_qs", 0.0, 0.0, 0.0),
        }
    settings = {
        "case": "harmonic_v500",
        "variants": {"axle_slope": {"wheel_kinematics": "axle_slope"}},
        "channel": CHANNEL,
    }
    analyse_variants.main(runs, tmp_path / "variants.nc", settings, tmp_path / "v.log")
    with xr.open_dataset(tmp_path / "variants.nc") as ds:
        v = ds.sel(variant="axle_slope")
        # sampled sines: crests within 1 - cos(pi f dt) = 0.1 % at 117 Hz
        assert float(v.dynamic_difference_amplitude) == pytest.approx(450.0, rel=2e-3)
        assert float(v.dynamic_difference_amplitude_change) == pytest.approx(-0.5, abs=2e-3)
        assert float(v.contact_position_range_change) == pytest.approx(1.5, abs=5e-3)
        assert float(v.bending_amplitude_change) == pytest.approx(0.5, abs=2e-3)
        assert str(v.settings.values) == "wheel_kinematics: axle_slope"
        lines = build_report.variants_section(ds.load())
    row = next(line for line in lines if line.startswith("| axle_slope"))
    assert "| -50.0 % |" in row and "+150.0 %" in row
