"""The production time step (62.5 us, the stiff rail modes' stiffness implicit) against the scheme
before it at a quarter of its 25 us step (6.25 us, where no DOF is filtered): the accuracy that
the larger step must keep (wheel/rail forces, DIFF, the sleeper-passing line)."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from dynamics.simulate import build, run
from tests.dynamics.test_track_window import line_amplitude
from tests.shipped import build_inputs

REPOSITORY = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((REPOSITORY / "workflow" / "config" / "config.yaml").read_text())
REFERENCE_STEP = 6.25e-6  # s, a quarter of the 25 us step of the scheme before the filter


@pytest.fixture(scope="module")
def inputs():
    from fem.dataset import wheelset_modes_dataset
    from fem.wheelset import geometry_from_parameters, wheelset_modes

    values = build_inputs()
    geometry = geometry_from_parameters(values["wheelset_values"])
    fe = wheelset_modes(geometry, max_frequency=200.0, refinement=0, n_axle_samples=221)
    return {**values, "wheelset_modes": wheelset_modes_dataset(fe, geometry, refinement=0)}


def _run(inputs, name, model, time_step, duration=0.3):
    case = dict(CONFIG["cases"][name], duration=duration, time_step=time_step)
    settings = dict(CONFIG["dynamics"])
    built = build(name, case, settings, **inputs, model=model)
    return built, run(built, settings)


def _relative_error(reference, result, name):
    """Per wheel, the RMS difference over the RMS of the reference's dynamic part."""
    a, b = reference[name].values, result[name].values
    dynamic = np.sqrt(np.mean((a - a.mean(axis=0)) ** 2, axis=0))
    return np.sqrt(np.mean((a - b) ** 2, axis=0)) / dynamic


@pytest.mark.slow
def test_production_step_keeps_forces_diff_and_the_sleeper_line_of_a_quarter_of_the_old_step(inputs):
    # 500 km/h harmonic, RW and EW, 0.3 s: forces within 1 % RMS of their dynamic part, DIFF = EW -
    # RW at v / lambda and the sleeper-passing line v / d within 2 %. Measured: vertical 0.10 %,
    # lateral 0.25 % (EW); DIFF and sleeper line within 0.2 %
    step = CONFIG["cases"]["harmonic_v500"]["time_step"]
    assert step >= 2.5 * 2.5e-5  # the larger step is what is tested
    runs = {}
    for model in ("rigid", "elastic"):
        built, runs[model, "step"] = _run(inputs, "harmonic_v500", model, step)
        assert built.stiffness_filter is not None and built.omega_max * step < 1.7
        reference, runs[model, "reference"] = _run(inputs, "harmonic_v500", model, REFERENCE_STEP)
        assert reference.stiffness_filter is None  # the plain scheme at the reference step
        for name in ("vertical_force", "lateral_force"):
            error = _relative_error(runs[model, "reference"], runs[model, "step"], name)
            np.testing.assert_array_less(error, 0.01, err_msg=f"{model} {name}")
    t = runs["rigid", "step"]["time"].values
    speed = runs["rigid", "step"].attrs["speed"]
    passing = speed / CONFIG["cases"]["harmonic_v500"]["excitation"]["wavelength"]
    sleeper = speed / inputs["track_values"]["sleeper_spacing"]

    def diff(which):
        return runs["elastic", which]["vertical_force"].values - runs["rigid", which]["vertical_force"].values

    np.testing.assert_allclose(
        line_amplitude(t, diff("step"), passing), line_amplitude(t, diff("reference"), passing), rtol=0.02
    )
    for model in ("rigid", "elastic"):
        np.testing.assert_allclose(
            line_amplitude(t, runs[model, "step"]["vertical_force"].values, sleeper),
            line_amplitude(t, runs[model, "reference"]["vertical_force"].values, sleeper),
            rtol=0.02,
        )


@pytest.mark.slow
def test_production_step_keeps_the_forces_under_white_noise_on_independent_rails(inputs):
    # 300 km/h, independent white-noise roughness 0-500 Hz on the two rails (roll and lateral
    # excitation, the lateral creep damping implicit), RW, 0.3 s: forces within 1 % RMS of their
    # dynamic part. Measured: vertical 0.46 %, lateral 0.80 % (1.9 % with the creep forces recorded
    # at the update's velocity instead of the centred one; 0.9 % / 1.4 % at 83.3 us)
    step = CONFIG["cases"]["white_noise_independent_v300"]["time_step"]
    built, result = _run(inputs, "white_noise_independent_v300", "rigid", step)
    assert built.creep_damping == "implicit"
    _, reference = _run(inputs, "white_noise_independent_v300", "rigid", REFERENCE_STEP)
    for name in ("vertical_force", "lateral_force"):
        np.testing.assert_array_less(_relative_error(reference, result, name), 0.01, err_msg=name)


@pytest.mark.slow
def test_window_shifts_at_the_production_step_leave_no_low_frequency_ringing(inputs):
    # 500 km/h harmonic, RW, 1 s: the vertical force between 10 and 40 Hz on the moving section
    # (55 shifts) against the fixed full-length one at the same step. Without the filtered DOFs'
    # numerical damping (dynamics.integrate, filter_damping) each shift left the filtered rail
    # modes ringing near a quarter of the step rate, aliased by the 4 kHz output into this band:
    # 0.79 N RMS against 0.084 N. Measured with it: 0.094 N (0.087 N at 25 us)
    from scipy.signal import welch

    def band(settings):
        case = dict(CONFIG["cases"]["harmonic_v500"])
        built = build("harmonic_v500", case, settings, **inputs, model="rigid")
        ds = run(built, settings)
        x = ds.vertical_force.sel(wheelset=1, side="left").values
        f, P = welch(x - x.mean(), fs=1.0 / settings["output_step"], nperseg=2000)
        inside = (f >= 10.0) & (f <= 40.0)
        return np.sqrt(np.trapezoid(P[inside], f[inside])), ds.attrs.get("track_window_shifts", 0)

    moving, shifts = band(dict(CONFIG["dynamics"]))
    fixed, _ = band({**CONFIG["dynamics"], "track_window": None})
    assert shifts > 50 and fixed < 0.2
    assert moving < 1.3 * fixed
