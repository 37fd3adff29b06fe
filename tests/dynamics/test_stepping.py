"""The compiled time loop (dynamics.stepping) against the steps from Python.

The compiled loop runs the same kernels on the same operands as :meth:`ZhaiIntegrator.step` with
the coupled system's acceleration and creep-damping solver, so every output must agree to the bit:
the pipeline's model (ballasted track on a moving section, multi-point contact, implicit creep
damping, stiffness filter) with a harmonic and a sampled (white-noise) irregularity, the quasi-static
elastic wheelset (held DOFs), the wear runs' out-of-roundness with traction, and the vehicle alone on
rigid rails (the nonlinear stability's runs). A step the compiled loop cannot take raises what the
Python step raises.
"""

import dataclasses

import numba
import numpy as np
import pytest

from dynamics import stepping
from dynamics.excitation import HarmonicIrregularity, SampledIrregularity, at_rails_kernel, excitation_from_config
from dynamics.simulate import ContactTableExit, build, run
from dynamics.stepping import CompiledStepping
from dynamics.system import N_WHEELS
from tests.shipped import CONFIG, build_inputs
from wear.roughness import WheelOutOfRoundness


@pytest.fixture(scope="module")
def inputs():
    return build_inputs()


def _runs(built, settings):
    """The dataset stepped in Python and compiled, and the clamped curvature ratios counted by each."""
    out = []
    for compiled in (False, True):
        contact = built.system.contact
        before = contact.clamped_curvatures
        ds = run(built, settings, compiled=compiled)
        out.append((ds, contact.clamped_curvatures - before))
    return out


def _assert_identical(python, compiled):
    (a, clamped_a), (b, clamped_b) = python, compiled
    assert set(a.data_vars) == set(b.data_vars)
    differing = [name for name in a.data_vars if not np.array_equal(a[name].values, b[name].values, equal_nan=True)]
    assert not differing
    assert clamped_a == clamped_b


@pytest.mark.parametrize(
    ("case_name", "model"), [("harmonic_v500", "rigid"), ("white_noise_v300", "rigid"), ("harmonic_v400", "elastic_qs")]
)
def test_compiled_steps_give_the_python_steps_bit_for_bit(inputs, case_name, model):
    case = dict(CONFIG["cases"][case_name], duration=0.03)
    settings = dict(CONFIG["dynamics"], lead_in=0.02)
    if model == "elastic_qs":
        from fem.dataset import wheelset_modes_dataset
        from fem.wheelset import geometry_from_parameters, wheelset_modes

        geometry = geometry_from_parameters(inputs["wheelset_values"])
        modes = wheelset_modes(geometry, max_frequency=200.0, refinement=0, n_axle_samples=221)
        inputs = dict(inputs, wheelset_modes=wheelset_modes_dataset(modes, geometry, refinement=0))
    built = build(case_name, case, settings, **inputs, model=model)
    assert CompiledStepping.applies(built.system)
    if model == "elastic_qs":
        assert built.frozen.size
    # 0.05 s at the window's 3 m shifts: the section moves on (remaps between the compiled calls)
    python, compiled = _runs(built, settings)
    assert compiled[0].attrs["track_window_shifts"] > 0
    _assert_identical(python, compiled)


def test_compiled_steps_with_out_of_roundness_and_traction(inputs):
    # the wear runs: an order-20 deviation on one wheel, a driving torque
    case = {
        "speed_kmh": 300.0,
        "duration": 0.03,
        "time_step": 6.25e-5,
        "traction_coefficient": -0.05,
        "excitation": {"type": "harmonic", "wavelength": 1.0, "amplitude": 0.0},
    }
    settings = dict(CONFIG["dynamics"], lead_in=0.02)
    r0 = inputs["contact_values"]["nominal_rolling_radius"]
    amplitudes = np.zeros(20)
    amplitudes[-1] = 1e-5
    wheels = [WheelOutOfRoundness(r0, amplitudes, np.full(20, 0.3))]
    wheels += [WheelOutOfRoundness.round(r0, 20)] * (N_WHEELS - 1)
    built = build("oor", case, settings, **inputs, out_of_roundness=wheels, initial_wheel_angle=[0.1, 0.2, 0.3, 0.4])
    assert CompiledStepping.applies(built.system)
    python, compiled = _runs(built, settings)
    assert np.ptp(compiled[0].wheel_radius_deviation.sel(wheelset=1, side="left").values) > 1e-5
    _assert_identical(python, compiled)


def test_a_step_the_compiled_loop_cannot_take_raises_as_in_python(inputs):
    # wheelset 3 thrown sideways at 20 m/s leaves the contact search's lateral range within a few
    # milliseconds: the compiled run stops at the same step with the same error as the Python one
    case = dict(CONFIG["cases"]["harmonic_v500"], duration=0.01)
    settings = dict(CONFIG["dynamics"], lead_in=0.005)
    built = build("harmonic_v500", case, settings, **inputs, model="rigid")
    v0 = built.v0.copy()
    v0[built.system.wheelset_lateral_dofs[2]] = 20.0
    built = dataclasses.replace(built, v0=v0)
    messages = []
    for compiled in (False, True):
        with pytest.raises(ContactTableExit) as error:
            run(built, settings, compiled=compiled)
        messages.append(str(error.value))
    assert "wheelset 3 left the contact table" in messages[0]
    assert messages[1] == messages[0]


@pytest.mark.parametrize(
    "options",
    [
        {},
        {"shape": "cosine", "lead_in": 0.3, "ramp_length": 0.5},
        {"direction": "lateral", "ramp_length": 0.2},
    ],
)
def test_at_rails_kernel_is_at_rails_for_a_harmonic_irregularity(options):
    irregularity = HarmonicIrregularity(1.18, 5e-5, **options)
    s = np.linspace(-0.2, 3.0, 41)
    right = np.arange(s.size) % 2 == 1
    out = np.empty((4, s.size))
    assert at_rails_kernel(irregularity.kernel_operands(), s, right, out)
    np.testing.assert_array_equal(out, np.array(irregularity.at_rails(s, right)))


def test_at_rails_kernel_is_at_rails_for_a_sampled_irregularity():
    settings = {"type": "white_noise", "level": 1e-10, "max_frequency": 500.0, "seed": 3, "rails": "independent"}
    irregularity = excitation_from_config(settings, 300 / 3.6, 40.0)
    assert isinstance(irregularity, SampledIrregularity)
    s = np.linspace(0.0, 40.0, 57)
    right = np.arange(s.size) % 3 == 0
    out = np.empty((4, s.size))
    assert at_rails_kernel(irregularity.kernel_operands(), s, right, out)
    np.testing.assert_array_equal(out, np.array(irregularity.at_rails(s, right)))
    assert not at_rails_kernel(irregularity.kernel_operands(), np.array([41.0]), np.array([False]), out[:, :1])


def test_rigid_rails_step_compiled_as_in_python(inputs, monkeypatch):
    # The nonlinear stability's runs: the vehicle on rigid perfect rails (a track without modes in
    # the compiled loop) released 3 mm off centre at 250 km/h, where it settles on a limit cycle:
    # the compiled steps give the Python steps' lateral motion to the bit.
    from dynamics import stability
    from dynamics.simulate import wheel_rail_contact_model
    from dynamics.vehicle import Vehicle

    c, settings = inputs["contact_values"], CONFIG["dynamics"]
    contact, _, geometry = wheel_rail_contact_model(
        inputs["wheel"], inputs["rail"], c, inputs["wheelset_values"], inputs["track_values"], settings,
        model=settings["contact_model"],
    )  # fmt: skip
    vehicle = Vehicle(dict(inputs["vehicle_values"].values), c["nominal_rolling_radius"])
    system = stability.perfect_track_system(vehicle, contact, geometry, 250.0 / 3.6)
    assert CompiledStepping.applies(system)
    runs = []
    for compiled in (True, False):
        if not compiled:
            monkeypatch.setattr(CompiledStepping, "applies", staticmethod(lambda system: False))
        runs.append(stability.offset_response(vehicle, contact, geometry, 250.0 / 3.6, 3e-3, 0.1, 1e-4))
    (t, y), (t_python, y_python) = runs
    assert y.shape == (1001 // 10 + 1, 4) and np.array_equal(t, t_python)
    assert np.abs(y - 3e-3).max() > 1e-5  # the wheelsets moved
    assert np.array_equal(y, y_python)


def test_rigid_rails_take_the_modal_tracks_compiled_loop(inputs):
    # the operands of rigid rails have the numba types of the modal track's, so that the nonlinear
    # stability's runs use the loop the simulations compiled instead of compiling their own
    built = build(
        "harmonic_v300", dict(CONFIG["cases"]["harmonic_v300"], duration=0.01), dict(CONFIG["dynamics"], lead_in=0.01),
        model="rigid", **inputs,
    )  # fmt: skip
    assert numba.typeof(stepping._NO_TRACK_FORCES) == numba.typeof(built.system.track.force_operands)
