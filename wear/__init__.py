"""Wheel out-of-roundness and wear around the circumference: the library of polygonal-wear growth.

``roughness``: the radius deviation of a wheel as harmonic orders, roughness levels in dB re 1 um;
``filter``: the contact filter and the order limit it sets; ``history``: the time histories of
one contact; ``archard``: the wear laws (Archard with a wear map, T-gamma); ``distribution``: the
wear depth per passage around the circumference and the wear step; ``loop``: the multi-timescale
loop of dynamics records and wear steps; ``dataset``: its iterations as a dataset, and the state
a loop resumes from.
"""

from wear.archard import ArchardWear, TGammaWear, WearMap
from wear.distribution import WearDistribution, adaptive_step, distribute_wear, wear_step
from wear.filter import check_orders, contact_filter, contact_filter_level, filter_limit_order, filtered
from wear.history import ContactHistory
from wear.roughness import WheelOutOfRoundness, angle_grid, order_spectrum

__all__ = [
    "ArchardWear",
    "ContactHistory",
    "TGammaWear",
    "WearDistribution",
    "WearMap",
    "WheelOutOfRoundness",
    "adaptive_step",
    "angle_grid",
    "check_orders",
    "contact_filter",
    "contact_filter_level",
    "distribute_wear",
    "filter_limit_order",
    "filtered",
    "order_spectrum",
    "wear_step",
]
