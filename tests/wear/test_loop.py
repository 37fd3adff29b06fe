"""The wear loop against a linear wheel model whose growth rates are known in closed form."""

import numpy as np
import pytest

from tests.wear.contacts import ARCHARD, HARDNESS, RADIUS
from wear import ContactHistory, WheelOutOfRoundness
from wear.dataset import join_blocks, loop_state, polygon_dataset
from wear.loop import LoopSettings, growth_rate, run_loop

SPEED = 83.0  # m/s
MASS, STIFFNESS, DAMPING = 600.0, 1.4e9, 2.0e4  # wheel mass [kg], Hertz spring [N/m] and its damping [N s/m]
LOAD, CREEPAGE, BAND = 7e4, 1e-3, 0.02  # static load [N], steady longitudinal creepage [1], band width [m]
A, B = 2e-3, 1.2e-2  # patch semi-axes [m]: mean pressure 0.93 GPa, in the mild region
ORDERS = 30
DT = 2e-5
SAMPLES = int(round(4 * 2 * np.pi * RADIUS / (SPEED * DT)))  # about four revolutions
SETTINGS = LoopSettings(
    points=1024, max_fraction=0.1, amplitude_floor=1e-7, max_step=1e8, rim_allowance=0.03, band_width=BAND
)


def dynamic_force(omega):
    """Normal force per radius deviation [N/m] of a wheel mass on a damped Hertz spring over a rigid
    rail: m w'' = N - N_0, N - N_0 = (k + i omega c)(r - w)."""
    spring = STIFFNESS + 1j * omega * DAMPING
    return -MASS * omega**2 * spring / (spring - MASS * omega**2)


def closed_form_growth(orders):
    """g_n = -alpha Q(n a / R) Re K(n V / R), alpha = k xi / (H W 2 pi R), Q the Hertz patch transform."""
    u = orders * A / RADIUS
    patch = 3.0 * (np.sin(u) - u * np.cos(u)) / u**3
    alpha = ARCHARD.wear_map.mild * CREEPAGE / (HARDNESS * BAND * 2.0 * np.pi * RADIUS)
    return -alpha * patch * np.real(dynamic_force(orders * SPEED / RADIUS))


def linear_wheel(wheels, index, p):
    """Contact histories of each wheel rolling from an angle that changes with iteration and pass."""
    histories = []
    for j, wheel in enumerate(wheels):
        angle = 0.7 * (index + 1) + 1.3 * p + 0.5 * j + SPEED * DT * np.arange(SAMPLES) / wheel.radius
        n = wheel.orders
        force = LOAD + np.real(
            np.exp(1j * np.multiply.outer(angle, n)) @ (dynamic_force(n * SPEED / wheel.radius) * wheel.coefficients)
        )
        constant = np.ones(SAMPLES)
        histories.append(
            ContactHistory(
                DT,
                force,
                CREEPAGE * constant,
                0 * constant,
                -1e3 * constant,
                0 * constant,
                A * constant,
                B * constant,
                SPEED * constant,
                angle,
            )  # fmt: skip
        )
    return histories


def rough_wheels(count=2, seed=3):
    rng = np.random.default_rng(seed)
    return tuple(
        WheelOutOfRoundness(RADIUS, rng.uniform(0.5e-6, 2e-6, ORDERS), rng.uniform(0, 2 * np.pi, ORDERS))
        for _ in range(count)
    )


def test_growth_rate_of_every_order_is_the_closed_form():
    records, _ = run_loop(rough_wheels(), linear_wheel, ARCHARD, SETTINGS, 1)
    expected = closed_form_growth(np.arange(1, ORDERS + 1))
    for g in records[0].growth_rate:  # both wheels, whatever their starting angle
        np.testing.assert_allclose(g, expected, rtol=2e-3, atol=1e-4 * np.abs(expected).max())
    # the wheel mass rides over the long orders (force out of phase with the bumps: they grow) and
    # presses into the short ones above the contact resonance (they are worn away)
    f_contact = np.sqrt(STIFFNESS / MASS) / (2 * np.pi)
    orders = np.arange(1, ORDERS + 1)
    resonance = orders * SPEED / (2 * np.pi * RADIUS)
    assert (expected[resonance < 0.9 * f_contact] > 0).all() and (expected[resonance > 1.1 * f_contact] < 0).all()


def test_halving_the_wear_step_changes_the_dominant_growth_by_less_than_5_percent():
    wheels = rough_wheels(1)
    growth = []
    for fraction, iterations in ((0.2, 6), (0.1, 12)):
        settings = LoopSettings(**{**SETTINGS.__dict__, "max_fraction": fraction})
        records, final = run_loop(wheels, linear_wheel, ARCHARD, settings, iterations)
        distance = sum(r.step for r in records)
        growth.append(np.log(final[0].amplitudes / wheels[0].amplitudes) / distance)
    dominant = int(np.argmax(growth[1]))
    assert dominant == int(np.argmax(closed_form_growth(np.arange(1, ORDERS + 1))))
    assert abs(growth[0][dominant] / growth[1][dominant] - 1.0) < 0.05


def test_wear_switched_off_leaves_every_wheel_unchanged():
    wheels = rough_wheels()
    records, final = run_loop(wheels, linear_wheel, None, SETTINGS, 3)
    assert all(f is w for f, w in zip(final, wheels))
    assert [r.step for r in records] == [SETTINGS.max_step] * 3
    assert all((r.wear_rate == 0).all() and (r.growth_rate == 0).all() for r in records)


def test_an_interrupted_loop_resumes_to_the_same_iterations():
    wheels = rough_wheels()
    labels = dict(wheelset=[1, 1], side=["left", "right"], points=SETTINGS.points)
    whole, end = run_loop(wheels, linear_wheel, ARCHARD, SETTINGS, 4)
    first, middle = run_loop(wheels, linear_wheel, ARCHARD, SETTINGS, 2)
    block_0 = polygon_dataset(first, middle, first[-1].distance + first[-1].step, **labels)
    resumed_wheels, distance, start = loop_state(block_0)
    second, end_resumed = run_loop(resumed_wheels, linear_wheel, ARCHARD, SETTINGS, 2, start=start, distance=distance)
    block_1 = polygon_dataset(second, end_resumed, second[-1].distance + second[-1].step, **labels)
    joined = join_blocks([block_0, block_1])
    reference = polygon_dataset(whole, end, whole[-1].distance + whole[-1].step, **labels)
    assert list(joined["iteration"].values) == [0, 1, 2, 3, 4]
    for name in ("amplitude", "phase", "growth_rate", "distance", "step_distance", "radius_deviation"):
        np.testing.assert_allclose(joined[name].values, reference[name].values, rtol=1e-12, atol=0, err_msg=name)
    with pytest.raises(ValueError, match="wear blocks 0 and 1: block 1 does not start from the state"):
        join_blocks([block_0, reference])


def test_growth_rate_is_undefined_for_an_order_of_zero_amplitude():
    wheel = WheelOutOfRoundness(RADIUS, np.array([1e-6, 0.0]), np.array([0.3, 0.0]))
    rate = growth_rate(wheel, np.array([-2e-12 * np.exp(0.3j), 1e-12]))
    assert rate[0] == pytest.approx(2e-6, rel=1e-12) and np.isnan(rate[1])


def test_the_loop_refuses_a_wheel_without_rim_or_a_wrong_record():
    wheels = rough_wheels()
    worn_down = tuple(WheelOutOfRoundness(RADIUS - 0.031, w.amplitudes, w.phases) for w in wheels)
    with pytest.raises(ValueError, match=r"rim_allowance = 0.03 m: wheel 1 has lost 0.031 m of radius"):
        run_loop(worn_down, linear_wheel, ARCHARD, SETTINGS, 1, initial_radius=[RADIUS, RADIUS])
    with pytest.raises(ValueError, match=r"simulate: expected 2 contact histories \(one per wheel\), got 1"):
        run_loop(wheels, lambda w, k, p: linear_wheel(w, k, p)[:1], ARCHARD, SETTINGS, 1)
    with pytest.raises(ValueError, match=r"max_fraction: expected a fraction in \(0, 1\]"):
        LoopSettings(**{**SETTINGS.__dict__, "max_fraction": 2.0})
