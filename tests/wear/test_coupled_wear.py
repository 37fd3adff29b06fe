"""Wear of the coupled model's records: a round wheel stays round, a polygon's own order is worn.

Rigid track, perfect rails, rigid wheelsets with a traction torque (the steady creepage the wear
needs) at 200 km/h, single-point contact: the contact histories of the run, recorded every step
over whole revolutions after the wheelsets settle, go through the wear distribution.
"""

from pathlib import Path

import numpy as np
import pytest
import yaml

from dynamics.excitation import HarmonicIrregularity
from dynamics.integrate import integrate
from dynamics.simulate import wheel_rail_contact_model
from dynamics.system import N_WHEELS, CoupledSystem
from dynamics.track import RigidTrack
from dynamics.vehicle import Vehicle
from tests.shipped import build_inputs
from tests.wear.contacts import ARCHARD
from wear import ContactHistory, WheelOutOfRoundness, distribute_wear
from wear.loop import growth_rate
from wear.roughness import fourier_coefficients

CONFIG = yaml.safe_load((Path(__file__).resolve().parents[2] / "workflow" / "config" / "config.yaml").read_text())
SPEED, DT, SETTLED, REVOLUTIONS = 200.0 / 3.6, 2.5e-5, 0.1, 3
ORDER, AMPLITUDE, TRACTION, POINTS = 20, 2.0e-6, 0.03, 1024


@pytest.fixture(scope="module")
def model():
    inputs = build_inputs()
    contact, _, geometry = wheel_rail_contact_model(
        inputs["wheel"],
        inputs["rail"],
        inputs["contact_values"],
        inputs["wheelset_values"],
        inputs["track_values"],
        CONFIG["dynamics"],
        model="table",
    )
    return inputs, contact, geometry


def histories(model, wheels):
    """The eight wheels' contact histories over ``REVOLUTIONS`` turns after ``SETTLED`` seconds."""
    inputs, contact, geometry = model
    system = CoupledSystem(
        Vehicle(inputs["vehicle_values"], geometry.nominal_radius),
        RigidTrack(),
        contact,
        HarmonicIrregularity(1.0, 0.0),
        geometry,
        speed=SPEED,
        start=20.0,
        out_of_roundness=wheels,
        traction_coefficient=TRACTION,
    )
    u0, v0, _ = system.static_equilibrium()
    names = ("normal_force", "creepage_x", "creepage_y", "creep_force_x", "creep_force_y", "a", "b", "angle")
    out = {name: [] for name in names}

    def store(t, u, v, a):
        if t < SETTLED - 0.5 * DT:
            return
        c = system.contact_state(t, u, v)
        for name, value in zip(
            names,
            (
                c.total("normal_force"),
                c.resultant("creepage_longitudinal"),
                c.resultant("creepage_lateral"),
                c.total("creep_force_longitudinal"),
                c.total("creep_force_lateral"),
                c.resultant("a"),
                c.resultant("b"),
                system.wheel_angle(t, u)[system.wheelset_of_wheel],
            ),
        ):
            out[name].append(value)

    duration = DT * np.ceil((SETTLED + (REVOLUTIONS + 0.3) * 2 * np.pi * geometry.nominal_radius / SPEED) / DT)
    integrate(system.acceleration, u0, v0, (0.0, duration), DT, save=(), callback=store)
    x = {name: np.array(value) for name, value in out.items()}
    speed = np.full(len(x["angle"]), SPEED)
    return [
        ContactHistory(DT, *(x[name][:, k] for name in names[:-1]), speed, x["angle"][:, k]) for k in range(N_WHEELS)
    ]


def wear_orders(history, radius):
    wear = distribute_wear(history, ARCHARD, radius, POINTS, whole_revolutions=True)
    return wear, fourier_coefficients(wear.angle, wear.depth, 2 * ORDER) / wear.distance


def test_a_round_wheel_is_worn_round_and_an_order_wears_its_own_order(model):
    radius = model[2].nominal_radius
    rounds = [WheelOutOfRoundness.round(radius, ORDER)] * N_WHEELS
    amplitudes = np.zeros(ORDER)
    amplitudes[-1] = AMPLITUDE
    polygon = WheelOutOfRoundness(radius, amplitudes, np.full(ORDER, 0.4))
    round_wear, round_orders = wear_orders(histories(model, rounds)[0], radius)
    polygon_wear, polygon_orders = wear_orders(histories(model, [polygon, *rounds[1:]])[0], radius)
    mean_rate = round_wear.depth.mean() / round_wear.distance
    assert mean_rate > 0  # the traction's steady creepage wears the tread
    # round wheel: no order beyond numerical noise (1e-6 of the mean depth)
    assert np.abs(round_orders).max() < 1e-6 * mean_rate
    # the polygon: its own order is worn 1e4 times above the round wheel's noise, in phase with the
    # polygon (the wheelset above its bounce mode on the Hertz springs presses into the crests:
    # the order decays); orders it does not have stay two decades below, but order 10, where the
    # bounce mode (190 Hz = 9.9 f_rot) still rings from the start on the undamped rigid track
    # (measured 3 %), and the second harmonic 40 of the force's nonlinearity (5 %)
    own = np.abs(polygon_orders[ORDER - 1])
    assert own > 1e4 * np.abs(round_orders).max()
    assert growth_rate(polygon, polygon_orders[:ORDER])[ORDER - 1] < 0
    bounce, harmonic = 10, 2 * ORDER
    others = np.delete(np.abs(polygon_orders), [bounce - 1, ORDER - 1, harmonic - 1])
    assert others.max() < 1e-2 * own
    assert np.abs(polygon_orders[[bounce - 1, harmonic - 1]]).max() < 0.1 * own
