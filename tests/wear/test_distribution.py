"""wear.distribution: removed volume conserved, a uniform wear leaves a round wheel round, a wheel
flat grows the orders as the patch's Fourier transform, and the wear step and its limits."""

import numpy as np
import pytest

from tests.wear.contacts import ARCHARD, HARDNESS, RADIUS, constant_contact, whole_revolutions
from wear import ContactHistory, WearDistribution, WheelOutOfRoundness, adaptive_step, distribute_wear, wear_step
from wear.roughness import fourier_coefficients

POINTS = 1024
CELL = 2.0 * np.pi * RADIUS / POINTS


def varying_contact(samples=3000, time_step=1e-4):
    """A contact whose load, patch, creepage and speed vary, with a loss of contact."""
    t = time_step * np.arange(samples)
    normal_force = np.maximum(7e4 * (1.0 + 1.2 * np.sin(2.0 * np.pi * 117.0 * t)), 0.0)
    a = np.where(normal_force > 0, 6e-3 * np.cbrt(normal_force / 7e4), 0.0)
    speed = 83.0 + 2.0 * np.sin(2.0 * np.pi * 3.0 * t)
    creepage = 1e-3 + 3e-3 * np.sin(2.0 * np.pi * 40.0 * t) ** 2
    angle = np.cumsum(speed * time_step) / RADIUS
    return ContactHistory(
        time_step, normal_force, creepage, 0.2 * creepage, -3e5 * creepage, 0.0 * t, a, 4e-3 + 0.0 * t, speed, angle
    )


@pytest.mark.parametrize("shape", ["hertz", "uniform"])
def test_removed_volume_is_conserved_over_a_band(shape):
    history, band = varying_contact(), 0.02
    wear = distribute_wear(history, ARCHARD, RADIUS, POINTS, band_width=band, patch_shape=shape)
    assert wear.volume == pytest.approx((ARCHARD.volume_rate(history) * history.time_step).sum(), rel=1e-14)
    assert (wear.depth * band * CELL).sum() == pytest.approx(wear.volume, rel=1e-12)


def test_removed_volume_is_conserved_over_the_patch_width():
    history = varying_contact()  # b = 4 mm throughout: the band is the patch width 8 mm
    wear = distribute_wear(history, ARCHARD, RADIUS, POINTS)
    assert (wear.depth * 8e-3 * CELL).sum() == pytest.approx(wear.volume, rel=1e-12)


@pytest.mark.parametrize("shape", ["hertz", "uniform"])
@pytest.mark.parametrize("samples", [997, 5003])  # sample spacing 8.7 mm (> patch length) and 1.7 mm
def test_uniform_wear_keeps_a_round_wheel_round(shape, samples):
    # A steady contact over exactly three revolutions removes the same depth everywhere,
    # V_removed / (2b 2 pi R), and creates no order beyond rounding.
    history = constant_contact(samples, whole_revolutions(3, samples))
    wear = distribute_wear(history, ARCHARD, RADIUS, POINTS, patch_shape=shape)
    mean = wear.volume / (8e-3 * 2.0 * np.pi * RADIUS)
    np.testing.assert_allclose(wear.depth, mean, rtol=1e-11)
    worn = WheelOutOfRoundness.round(RADIUS, 100).worn(wear.depth)
    assert worn.amplitudes.max() < 1e-11 * mean
    assert worn.radius == pytest.approx(RADIUS - mean, rel=1e-15)


@pytest.mark.parametrize(
    "shape, transform",
    [
        ("hertz", lambda x: 3.0 * (np.sin(x) - x * np.cos(x)) / x**3),  # of 3/(4a) (1 - x^2/a^2)
        ("uniform", lambda x: np.sin(x) / x),  # of 1/(2a) on -a < x < a
    ],
)
def test_wheel_flat_grows_every_order_as_the_patch_transform(shape, transform):
    # A locked wheel skidding (V = 10 m/s, the wheel angle fixed at theta_0) wears one patch
    # length: depth(theta) = D_mean 2 pi R q(R (theta - theta_0)), whose order n has the amplitude
    # 2 D_mean Q(n a / R), Q the Fourier transform of the patch shape, and the phase -n theta_0; the
    # grid's cell averages multiply it by sinc(n dtheta / 2).
    a, theta_0, band, orders = 6e-3, 1.0, 0.03, 80
    history = constant_contact(50, 1e-3, creepage=(1.0, 0.0), speed=10.0, wheel_angle=theta_0)
    wear = distribute_wear(history, ARCHARD, RADIUS, 2048, band_width=band, patch_shape=shape)
    mean = wear.volume / (band * 2.0 * np.pi * RADIUS)
    n = np.arange(1, orders + 1)
    c = fourier_coefficients(wear.angle, wear.depth, orders)
    np.testing.assert_allclose(np.abs(c), 2.0 * mean * transform(n * a / RADIUS) * np.sinc(n / 2048), rtol=1e-3)
    np.testing.assert_allclose(np.exp(1j * np.angle(c)), np.exp(-1j * n * theta_0), atol=1e-3)
    flat = WheelOutOfRoundness.round(RADIUS, orders).worn(wear.depth)  # the wheel now has every order
    np.testing.assert_allclose(flat.amplitudes, np.abs(c), rtol=1e-12)


def test_wear_step_scales_with_distance_and_respects_the_rim():
    history = constant_contact(997, whole_revolutions(3, 997))
    wear = distribute_wear(history, ARCHARD, RADIUS, POINTS)
    per_metre = wear.depth.mean() / wear.distance
    step = wear_step(wear, 1e6, rim_allowance=0.03)  # 1000 km
    np.testing.assert_allclose(step, per_metre * 1e6, rtol=1e-11)
    with pytest.raises(
        ValueError, match=r"step_distance = 1e\+09 m would remove up to .* more than rim_allowance = 0.03 m"
    ):
        wear_step(wear, 1e9, rim_allowance=0.03)


def test_adaptive_step_limits_the_change_of_every_order():
    # Wear in phase with order 5 (amplitude 10 um) at 1e-12 m of order-5 depth per metre, and a
    # little order 12 on a wheel without it (held by the 1 um floor).
    angle = np.arange(POINTS) * 2.0 * np.pi / POINTS
    depth = 2e-9 + 1e-9 * np.cos(5 * angle) + 1e-11 * np.cos(12 * angle)
    wear = WearDistribution(RADIUS, depth, 0.0, 1000.0, None)
    amplitudes = np.zeros(20)
    amplitudes[4] = 10e-6
    oor = WheelOutOfRoundness(RADIUS, amplitudes, np.zeros(20))
    step = adaptive_step(oor, wear, max_fraction=0.1, amplitude_floor=1e-6, max_step=1e9)
    assert step == pytest.approx(min(0.1 * 10e-6 / 1e-12, 0.1 * 1e-6 / 1e-14), rel=1e-10)
    worn = oor.worn(wear_step(wear, step, rim_allowance=0.03))
    change = np.abs(worn.amplitudes - oor.amplitudes) / np.maximum(oor.amplitudes, 1e-6)
    assert change.max() == pytest.approx(0.1, rel=1e-9)
    assert adaptive_step(oor, wear, 0.1, 1e-6, max_step=1e3) == 1e3


def test_bad_wear_settings_are_refused():
    history = constant_contact(10, 1e-3)
    with pytest.raises(ValueError, match=r"patch_shape: expected one of \('hertz', 'uniform'\)"):
        distribute_wear(history, ARCHARD, RADIUS, POINTS, patch_shape="elliptic")
    with pytest.raises(ValueError, match=r"band_width: expected a positive number"):
        distribute_wear(history, ARCHARD, RADIUS, POINTS, band_width=-0.01)
    with pytest.raises(
        ValueError, match=r"semi_axis_a: patch half-length .* expected less than half the wheel circumference"
    ):
        distribute_wear(constant_contact(10, 1e-3, semi_axes=(2.0, 4e-3)), ARCHARD, 0.46, POINTS)
    wear = distribute_wear(history, ARCHARD, RADIUS, POINTS)
    with pytest.raises(ValueError, match=r"max_fraction: expected a fraction in \(0, 1\]"):
        adaptive_step(WheelOutOfRoundness.round(RADIUS, 10), wear, 1.5, 1e-6, 1e6)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"normal_force": -np.ones(5)}, r"normal_force: expected values >= 0"),
        ({"speed": np.full(5, np.nan)}, r"speed: expected finite values"),
        ({"semi_axis_a": np.zeros(5)}, r"semi_axis_a: expected a positive semi-axis wherever normal_force > 0"),
        ({"wheel_angle": np.zeros(4)}, r"contact history: expected 1-D arrays of one length >= 2"),
        ({"time_step": 0.0}, r"time_step: expected a positive number"),
    ],
)
def test_bad_contact_history_is_refused(change, message):
    base = constant_contact(5, 1e-3)
    fields = {name: getattr(base, name) for name in base.__dataclass_fields__} | change
    with pytest.raises(ValueError, match=message):
        ContactHistory(**fields)


def test_archard_wear_depth_of_a_steady_contact_in_closed_form():
    # Depth over the patch width after rolling s: k N xi s / (H 2b 2 pi R).
    history = constant_contact(997, whole_revolutions(3, 997))
    wear = distribute_wear(history, ARCHARD, RADIUS, POINTS)
    s = 3 * 2.0 * np.pi * RADIUS
    assert wear.distance == pytest.approx(s, rel=1e-14)
    np.testing.assert_allclose(wear.depth, 5e-4 * 7e4 * 1e-3 * s / (HARDNESS * 8e-3 * 2.0 * np.pi * RADIUS), rtol=1e-11)


def test_whole_revolutions_leave_a_steady_wear_uniform():
    # 3.37 revolutions of a steady contact: the partial revolution would wear 37 % of the tread
    # once more (order 1 at 12 % of the mean); cut at 3 revolutions the depth is uniform.
    samples = 1201
    history = constant_contact(samples, whole_revolutions(3.37, samples))
    partial = distribute_wear(history, ARCHARD, RADIUS, POINTS)
    whole = distribute_wear(history, ARCHARD, RADIUS, POINTS, whole_revolutions=True)
    mean = whole.depth.mean()
    assert np.abs(fourier_coefficients(partial.angle, partial.depth, 1))[0] > 0.1 * mean
    np.testing.assert_allclose(whole.depth, mean, rtol=1e-9)
    assert whole.distance == pytest.approx(3 * 2.0 * np.pi * RADIUS, rel=1e-12)
    assert whole.volume == pytest.approx(partial.volume * 3 / 3.37, rel=1e-9)
    with pytest.raises(ValueError, match=r"wheel_angle: the record covers 0.5 revolutions; whole revolutions need"):
        distribute_wear(
            constant_contact(101, whole_revolutions(0.5, 101)), ARCHARD, RADIUS, POINTS, whole_revolutions=True
        )
