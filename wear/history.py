"""Time histories of one wheel/rail contact and the contact quantities the wear laws need.

The coupled model records, per wheel and at a uniform time step dt, the normal force N [N], the
longitudinal and lateral creepages xi_x, xi_y [1], the creep forces F_x, F_y [N], the contact
ellipse semi-axes a (rolling direction) and b (lateral) [m], the speed V [m/s] and the wheel
rotation angle phi [rad] (``wear.roughness`` angle convention). Sample j stands for the interval
t_j - dt/2 < t < t_j + dt/2.

Derived per sample:

    sliding velocity   v_slip = V sqrt(xi_x^2 + xi_y^2)            [m/s]
    patch area         A = pi a b                                   [m2]
    mean pressure      p = N / A                                    [Pa]
    T gamma            T gamma = |F_x xi_x + F_y xi_y|              [N]

The sliding velocity is the rigid slip of the whole patch: the adhesion zone and the spin are
not resolved (a FASTSIM-type local slip would replace it). Where N = 0 the wheel is out of
contact: A, p and T gamma are 0 there, and a, b may be 0.
"""

from dataclasses import dataclass

import numpy as np

from wear.checks import finite, non_negative, positive_scalar

SERIES = (
    "normal_force",
    "creepage_x",
    "creepage_y",
    "creep_force_x",
    "creep_force_y",
    "semi_axis_a",
    "semi_axis_b",
    "speed",
    "wheel_angle",
)
"""The time series of a :class:`ContactHistory`, in its field order after ``time_step``."""


@dataclass(frozen=True, eq=False)
class ContactHistory:
    """Uniformly sampled time histories of one contact (module docstring); arrays of equal length >= 2."""

    time_step: float
    normal_force: np.ndarray
    creepage_x: np.ndarray
    creepage_y: np.ndarray
    creep_force_x: np.ndarray
    creep_force_y: np.ndarray
    semi_axis_a: np.ndarray
    semi_axis_b: np.ndarray
    speed: np.ndarray
    wheel_angle: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "time_step", positive_scalar("time_step", self.time_step))
        check = dict.fromkeys(("normal_force", "semi_axis_a", "semi_axis_b", "speed"), non_negative)
        arrays = {name: check.get(name, finite)(name, getattr(self, name)).copy() for name in SERIES}
        shapes = {name: x.shape for name, x in arrays.items()}
        if len(set(shapes.values())) != 1 or arrays["normal_force"].ndim != 1 or arrays["normal_force"].size < 2:
            raise ValueError(f"contact history: expected 1-D arrays of one length >= 2, got shapes {shapes}")
        contact = arrays["normal_force"] > 0
        for name in ("semi_axis_a", "semi_axis_b"):
            if not (arrays[name][contact] > 0).all():
                raise ValueError(f"{name}: expected a positive semi-axis wherever normal_force > 0")
        for name, x in arrays.items():
            x.setflags(write=False)
            object.__setattr__(self, name, x)

    @property
    def in_contact(self):
        """True where N > 0."""
        return self.normal_force > 0

    @property
    def rolled_distance(self):
        """Distance rolled over the record [m]: sum_j V_j dt."""
        return float(self.speed.sum() * self.time_step)

    @property
    def sliding_velocity(self):
        """v_slip = V sqrt(xi_x^2 + xi_y^2) [m/s]."""
        return self.speed * np.hypot(self.creepage_x, self.creepage_y)

    @property
    def patch_area(self):
        """A = pi a b [m2], 0 out of contact."""
        return np.where(self.in_contact, np.pi * self.semi_axis_a * self.semi_axis_b, 0.0)

    @property
    def mean_pressure(self):
        """p = N / (pi a b) [Pa], 0 out of contact."""
        area = self.patch_area
        return np.divide(self.normal_force, area, out=np.zeros_like(area), where=area > 0)

    @property
    def tgamma(self):
        """T gamma = |F_x xi_x + F_y xi_y| [N], 0 out of contact."""
        return np.where(
            self.in_contact, np.abs(self.creep_force_x * self.creepage_x + self.creep_force_y * self.creepage_y), 0.0
        )


RUN_VARIABLES = {
    "normal_force": "normal_force",
    "creepage_x": "creepage_longitudinal",
    "creepage_y": "creepage_lateral",
    "creep_force_x": "creep_force_longitudinal",
    "creep_force_y": "creep_force_lateral",
    "semi_axis_a": "contact_semi_axis_a",
    "semi_axis_b": "contact_semi_axis_b",
}
"""Variables (time, wheelset, side) of a coupled run's dataset (``dynamics.simulate``) that give
each series of a :class:`ContactHistory`; the wheel angle is the run's ``wheel_angle`` (time,
wheelset) and the speed its ``speed`` attribute [m/s]."""


def contact_histories(run):
    """The :class:`ContactHistory` of every wheel of a coupled run dataset, wheelset by wheelset and
    side by side in the dataset's order; the sample step is the run's output step."""
    time = run["time"].values
    dt = float(np.mean(np.diff(time)))
    if not np.allclose(np.diff(time), dt, rtol=1e-6, atol=0):
        raise ValueError("run: expected uniformly spaced output times")
    histories = []
    for wheelset in run["wheelset"].values:
        for side in run["side"].values:
            at = {"wheelset": wheelset, "side": side}
            series = {name: run[var].sel(at).values.astype(float) for name, var in RUN_VARIABLES.items()}
            series["speed"] = np.full(time.size, float(run.attrs["speed"]))
            series["wheel_angle"] = run["wheel_angle"].sel(wheelset=wheelset).values.astype(float)
            histories.append(ContactHistory(dt, **series))
    return histories
