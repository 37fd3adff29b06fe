"""Zhai-type triple-layer discretely supported ballasted track for the time-domain dynamics.

Two rails on discrete pads at ``N`` equally spaced sleepers, rigid sleepers, one ballast block
under each rail seat, subgrade springs (Zhai, Wang & Lin 2004; Zhai 2009, ch. 2).

Coordinates and signs
---------------------
``x`` along the track from the left end of the section, ``y`` lateral to the right, ``z``
vertically **downward** (Zhai's convention: a wheel load pushes the rail to positive ``z``), roll
about ``+x`` (a positive roll lowers the right-hand side). Sides are ``0 = "left"`` (rail seat at
``y = -b``) and ``1 = "right"`` (``y = +b``), with ``2 b`` the rail centre distance. Rail
displacements refer to the rail's section axis; the caller carries them to the contact point
(e.g. lateral head displacement ``y - h phi``) and gives the contact moment ``Mx`` about that axis.

Modules (each imports only those above it)
------------------------------------------
* :mod:`~dynamics.track.layout`: parameter keys and their check, state fields, section length
  and sleeper count (:func:`required_length`, :func:`n_sleepers_for_length`);
* :mod:`~dynamics.track.kernels`: the compiled (numba) loops of the matrix-free operations;
* :mod:`~dynamics.track.assembly`: the springs and dampers of the supports, as per-sleeper gains
  and as sparse ``K`` and ``C``;
* :mod:`~dynamics.track.statics`: the static solution ``K u = f`` (conjugate gradients);
* :mod:`~dynamics.track.model`: :class:`Track`, the modal rails, the state layout and the
  interface used by the coupled system;
* :mod:`~dynamics.track.receptance`: :func:`point_receptance`, :func:`point_receptance_matrix`
  and the closed-form estimates :func:`pinned_pinned_frequency`, :func:`lumped_frequencies`;
* :mod:`~dynamics.track.window`: :class:`TrackWindow`, a section of fixed length moving with the
  vehicle by whole sleeper bays (the state remapped), and its size (:func:`window_size`);
* :mod:`~dynamics.track.rigid`: :class:`RigidTrack`, a rigid track with the same interface;
* :mod:`~dynamics.track.lumped`: :class:`LumpedRails`, the track's lateral and roll point
  stiffness, damping and mass lumped under each wheelset, with the same interface (linear
  stability).

References
----------
Zhai W., Wang K., Lin J. (2004), Modelling and experiment of railway ballast vibrations,
J. Sound Vib. 270, 673-683 (triple-layer support, ballast shear coupling).
Zhai W. (2007/2009), Vehicle-Track Coupled Dynamics, Science Press (modal rail with
``Z_k = sqrt(2 / (m l)) sin(k pi x / l)``, Timoshenko rail, pad and sleeper model).
"""

from dynamics.track.layout import (
    SIDES,
    STATE_FIELDS,
    TIMOSHENKO_BRANCHES,
    TRACK_KEYS,
    check_track_values,
    n_sleepers_for_length,
    required_length,
)
from dynamics.track.lumped import LumpedRails, lumped_rails
from dynamics.track.model import Track, timoshenko_blocks, timoshenko_lower_branch
from dynamics.track.receptance import (
    lumped_frequencies,
    pinned_pinned_frequency,
    point_receptance,
    point_receptance_matrix,
)
from dynamics.track.rigid import RigidTrack
from dynamics.track.window import TrackWindow, window_size

__all__ = [
    "SIDES",
    "LumpedRails",
    "STATE_FIELDS",
    "TIMOSHENKO_BRANCHES",
    "TRACK_KEYS",
    "RigidTrack",
    "Track",
    "TrackWindow",
    "check_track_values",
    "lumped_frequencies",
    "n_sleepers_for_length",
    "pinned_pinned_frequency",
    "lumped_rails",
    "point_receptance",
    "point_receptance_matrix",
    "required_length",
    "timoshenko_blocks",
    "timoshenko_lower_branch",
    "window_size",
]
