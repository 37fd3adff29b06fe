"""The implicit lateral creep damping of the coupled model (dynamics.system, dynamics.integrate).

The solver of ``(I + s M^-1 C)^-1`` against the linearised creep forces, the time-step bound that
remains, and (slow) the forces at 25 us at 200 and 300 km/h against the explicit scheme at a
quarter of the step it needs.
"""

from pathlib import Path

import numpy as np
import pytest
import yaml

from dynamics.simulate import build, longitudinal_creep_rate, run
from tests.shipped import build_inputs

REPOSITORY = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((REPOSITORY / "workflow" / "config" / "config.yaml").read_text())


@pytest.fixture(scope="module")
def inputs():
    return build_inputs()


def case_at(speed_kmh, time_step, duration=0.01, lead_in=0.02, **excitation):
    case = {
        "speed_kmh": speed_kmh,
        "duration": duration,
        "time_step": time_step,
        "excitation": {"type": "harmonic", "wavelength": 1.18, "amplitude": 5.0e-5, **excitation},
    }
    return case, {**CONFIG["dynamics"], "lead_in": lead_in}


def test_solver_is_the_linearised_lateral_creep_damping(inputs):
    # (r - solve(r, s)) / s -> M^-1 C r for s -> 0; C r is minus the change of the generalised contact
    # forces with the rates along r (central differences). Rates of the rails and of the wheelsets'
    # lateral motion change the lateral creepage only (no yaw at rest: the longitudinal one stays),
    # so on the rails the lateral creep force is all of it; the wheels' rows also see the spin
    # moment's share of the lateral creepage (f23 xi_y, explicit): within 2 %. With the implicit
    # diagonal stiffness of the stiff rail modes the solver applies D M^-1 (dynamics.integrate)
    case, settings = case_at(200.0, 2.5e-5)
    built = build("damping", case, settings, **inputs)
    system = built.system
    u, v = built.u0, built.v0
    rng = np.random.default_rng(3)
    r = np.zeros(system.n_dof)
    r[system.wheelset_lateral_dofs] = 1e-4 * rng.standard_normal(4)
    rails = system.track.slices
    for field in ("rail_vertical_left", "rail_lateral_left", "rail_lateral_right", "rail_roll_right"):
        rows = slice(system.n_vehicle + rails[field].start, system.n_vehicle + rails[field].stop)
        r[rows] = 1e-5 * rng.standard_normal(rows.stop - rows.start)
    _, solve = system.acceleration_and_damping(0.0, u, v)
    s = 1e-10
    D = system.stiffness_filter
    assert D is not None and 0 < np.sum(D < 1) < system.track.n_dof  # the rail modes above 6.4 kHz
    damped = (r - solve(r.copy(), s)) / s * system.mass / D  # C r

    def forces(sign):
        f_vehicle, f_track = system.contact_forces(system.contact_state(0.0, u, v + sign * 1e-3 * r))
        return np.concatenate([f_vehicle, f_track])

    linearised = -(forces(1.0) - forces(-1.0)) / 2e-3
    track = system.track_slice
    np.testing.assert_allclose(damped[track], linearised[track], rtol=0, atol=1e-5 * np.abs(linearised[track]).max())
    vehicle = system.vehicle_slice
    assert np.abs(damped[vehicle] - linearised[vehicle]).max() < 0.02 * np.abs(linearised[vehicle]).max()
    assert np.abs(linearised[track]).max() > 1.0  # N at these 1e-5 to 1e-4 m/s: a real force, not rounding


def test_time_step_of_the_explicit_creep_bound_now_runs_and_the_longitudinal_one_is_refused(inputs):
    # 25 us at 200 km/h: the explicit lateral creep damping on the rail head refused it (its
    # bound was 16.6 us); with the damping implicit it builds and runs stably
    case, settings = case_at(200.0, 2.5e-5, duration=0.03)
    built = build("creep", case, settings, **inputs)
    ds = run(built, settings)
    assert np.isfinite(ds.lateral_force.values).all()
    assert np.abs(ds.creepage_lateral.values).max() < 1e-3  # no two-step oscillation (was +-2.4e-3)
    # the longitudinal creep damping of the wheels stays explicit: rate f11 b^T W b / V, refused
    # at gamma dt >= 1 with the bound in the message; at walking pace (0.5 km/h) it binds at 25 us
    static = built.system.contact_state(0.0, built.u0, built.v0)
    gamma = longitudinal_creep_rate(built.system, static)
    assert 1.0 / gamma > 1e-3  # s: far above the contact and track bound at 200 km/h
    slow, settings = case_at(0.5, 2.5e-5, duration=0.01)
    with pytest.raises(ValueError, match=r"creep-damping stability bound 1 / gamma = [\d.e-]+ s"):
        build("slow", slow, settings, **inputs)


def dynamic_error(x, reference):
    """Largest over the wheels of RMS(x - reference) / RMS(reference - its mean), time on axis 0."""
    dynamic = reference - reference.mean(axis=0)
    return float(np.max(np.sqrt(np.mean((x - reference) ** 2, axis=0) / np.mean(dynamic**2, axis=0))))


@pytest.mark.slow
@pytest.mark.parametrize("case_name, explicit_step", [("white_noise_v200", 1.25e-5), ("harmonic_v300", 1.5625e-5)])
def test_forces_at_25_us_match_the_explicit_scheme_at_a_quarter_of_its_step(inputs, case_name, explicit_step):
    # Reference: the explicit scheme at a quarter of the step it needed below the creep-damping
    # bound (12.5 us at 200 km/h, 15.6 us at 300 km/h; at 3.1 and 3.9 us the run steps the lateral
    # creep damping explicitly by itself); 0.05 s lead-in and 0.25 s of output. At 25 us, where the
    # run steps it implicitly, the wheel/rail forces are within 1 % of the RMS of their dynamic part
    # on every wheel, and the elastic-minus-rigid vertical force within 2 % (measured at 200 km/h:
    # vertical 0.07 %, lateral 0.34 %, difference 0.18 %).
    from fem.dataset import wheelset_modes_dataset
    from fem.wheelset import geometry_from_parameters, wheelset_modes

    geometry = geometry_from_parameters(inputs["wheelset_values"])
    fe = wheelset_modes(geometry, max_frequency=200.0, refinement=0, n_axle_samples=221)
    modes = wheelset_modes_dataset(fe, geometry, refinement=0)
    settings = {**CONFIG["dynamics"], "lead_in": 0.05}
    configured = CONFIG["cases"][case_name]

    def forces(model, dt, creep_damping):
        case = {**configured, "duration": 0.25, "time_step": dt}
        built = build(case_name, case, settings, **inputs, wheelset_modes=modes, model=model)
        assert built.creep_damping == creep_damping
        ds = run(built, settings)
        assert ds.attrs["creep_damping"] == creep_damping
        return ds.vertical_force.values, ds.lateral_force.values

    new = {model: forces(model, 2.5e-5, "implicit") for model in ("rigid", "elastic")}
    reference = {model: forces(model, explicit_step / 4, "explicit") for model in ("rigid", "elastic")}
    for model in ("rigid", "elastic"):
        for x, ref in zip(new[model], reference[model]):
            assert dynamic_error(x, ref) < 0.01, model
    diff_new = new["elastic"][0] - new["rigid"][0]
    diff_reference = reference["elastic"][0] - reference["rigid"][0]
    assert dynamic_error(diff_new, diff_reference) < 0.02


def test_stacked_contact_arrays_are_those_of_the_state_given(inputs):
    # the general path of an acceleration (track stand-ins) reuses the stacked arrays of the last
    # contact_state while the state's fields are theirs: a state computed earlier, or one with a
    # field replaced, is stacked anew, bit for bit
    case, settings = case_at(200.0, 2.5e-5)
    system = build("damping", case, settings, **inputs).system
    u, v = system.static_equilibrium()[:2]
    first = system.contact_state(0.0, u, v)
    contact, creepage = (x.copy() for x in system._contact_arrays(first))
    system.contact_state(1e-3, u, v + 1e-2)  # a later state
    again = system._contact_arrays(first)
    np.testing.assert_array_equal(again[0], contact)
    np.testing.assert_array_equal(again[1], creepage)
    first.f22 = 2.0 * first.f22
    assert not np.array_equal(system._contact_arrays(first)[0], contact)
