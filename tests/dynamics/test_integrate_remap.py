"""The integrator's remap hook: a linear change of coordinates applied at the checks."""

import numpy as np

from dynamics.integrate import integrate


def test_remap_at_the_checks_is_a_change_of_coordinates():
    # u'' = -omega^2 u with the coordinates negated at every check (a symmetry of the system):
    # the stored trajectory is the plain one times (-1)^(checks passed); a sample at a check is of
    # the state before that check's remap (the state its step computed)
    omega, dt, n = 3.0, 1e-3, 1000

    def acceleration(t, u, v):
        return -(omega**2) * u

    calls = []

    def remap(t, u, v, a, a_prev):
        calls.append(t)
        for x in (u, v, a, a_prev):
            x *= -1.0
        return True

    plain = integrate(acceleration, [1.0], [0.5], (0.0, n * dt), dt, stride=50, save=("u",))
    flipped = integrate(acceleration, [1.0], [0.5], (0.0, n * dt), dt, stride=50, save=("u",), remap=remap)
    np.testing.assert_allclose(calls, dt * np.arange(100, n + 1, 100))
    steps = np.arange(plain.t.size) * 50
    sign = (-1.0) ** (np.maximum(steps - 1, 0) // 100)
    np.testing.assert_allclose(flipped.u[:, 0], sign * plain.u[:, 0], rtol=0, atol=1e-15)
