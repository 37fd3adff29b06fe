"""Point receptances of the track model and closed-form estimates of its resonances.

:func:`point_receptance` (vertical, one rail) and :func:`point_receptance_matrix` (vertical,
lateral and roll of both rails at a section) solve the frequency-domain problem with the same
``M``, ``C``, ``K`` as the time-domain model (:mod:`dynamics.track.model`,
:mod:`dynamics.track.assembly`); :func:`pinned_pinned_frequency` and :func:`lumped_frequencies`
are the closed-form estimates of the vertical receptance's resonances.
"""

import numpy as np
import scipy.fft
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from dynamics.track.assembly import drop_rounding
from dynamics.track.layout import check_track_values
from dynamics.track.model import Track, timoshenko_blocks


def pinned_pinned_frequency(values):
    """Lower Timoshenko frequency [Hz] of the free rail at the wavelength ``2 d``.

    The rail mode ``sin(pi x / d)`` has its nodes at the sleepers, so the pads do not move: in
    this model (point pads, no rail damping) it is an undamped mode of the whole track, at the
    peak of the mid-span receptance and near the antiresonance above a sleeper.
    """
    check_track_values(values)
    p = values
    Kqq, Kqp, Kpp = timoshenko_blocks(
        np.pi / p["sleeper_spacing"],
        p["rail_youngs_modulus"] * p["rail_second_moment_vertical"],
        p["rail_shear_coefficient_vertical"] * p["rail_shear_modulus"] * p["rail_area"],
        p["rail_mass_per_length"],
        p["rail_density"] * p["rail_second_moment_vertical"],
    )
    lam = 0.5 * (Kqq + Kpp) - np.sqrt(0.25 * (Kqq - Kpp) ** 2 + Kqp**2)
    return float(np.sqrt(lam) / (2.0 * np.pi))


def lumped_frequencies(values):
    """Natural frequencies [Hz] of the uniform vertical motion of the track (wavenumber zero).

    Rail mass of one bay ``m d``, half sleeper ``m_s`` and ballast block ``m_b`` in series on
    ``k_pv``, ``k_b`` and ``k_f`` (the ballast shear springs do not deform): the cut-on
    frequencies of the track resonance (lowest) and of the rail-on-pad resonance (second).
    """
    check_track_values(values)
    p = values
    M = np.array([p["rail_mass_per_length"] * p["sleeper_spacing"], p["sleeper_half_mass"], p["ballast_mass"]])
    kp, kb, kf = p["pad_stiffness_vertical"], p["ballast_stiffness"], p["subgrade_stiffness"]
    K = np.array([[kp, -kp, 0.0], [-kp, kp + kb, -kb], [0.0, -kb, kb + kf]])
    Minv = 1.0 / np.sqrt(M)
    lam = np.linalg.eigvalsh(Minv[:, None] * K * Minv[None, :])
    return np.sqrt(lam) / (2.0 * np.pi)


def point_receptance(track_values, x, frequency, n_sleepers=100, n_modes=None, side="left", timoshenko_branches="both"):
    """Vertical point receptance [m N-1] of the modelled track at rail positions ``x``.

    Solves ``(K - omega^2 M + i omega C) u = f`` with a unit vertical force at each ``x`` on rail
    ``side`` and returns the vertical displacement of the rail there (``exp(i omega t)``
    convention: the phase of a lagging response is negative).

    Parameters
    ----------
    track_values : mapping
        Track parameter values (keys :data:`TRACK_KEYS`).
    x : array [m]
        Rail positions (e.g. ``Track.x_sleepers`` entries and mid-spans).
    frequency : array [Hz]
    n_sleepers : int
    n_modes : int, optional
        Default ``2 (n_sleepers + 1)``.
    side : "left" or "right"
    timoshenko_branches : {"both", "lower"}
        Vertical rail field of the :class:`Track`.

    Returns
    -------
    array (frequency, x), complex [m N-1]
    """
    n_modes = 2 * (n_sleepers + 1) if n_modes is None else n_modes
    track = Track(track_values, n_sleepers, n_modes, timoshenko_branches)
    x = np.atleast_1d(np.asarray(x, dtype=float))
    # the lateral fields (rail lateral bending, sleeper lateral) do not couple to vertical loads
    lateral = ("rail_lateral_left", "rail_lateral_right", "sleeper_lateral")
    keep = np.concatenate([np.arange(sl.start, sl.stop) for f, sl in track.slices.items() if f not in lateral])
    F = np.stack([track.contact_load([xi], side, 1.0, 0.0, 0.0)[keep] for xi in x], axis=1)
    n_rail = keep.size - 4 * n_sleepers  # rail coordinates ahead of the four sleeper fields
    K = _in_sleeper_sine_basis(track, track.stiffness_matrix()[keep][:, keep], n_rail, 4)
    C = _in_sleeper_sine_basis(track, track.damping_matrix()[keep][:, keep], n_rail, 4)
    M = sp.diags(track.mass[keep])  # uniform per sleeper field: unchanged by the basis change
    H = np.empty((len(np.atleast_1d(frequency)), len(x)), dtype=complex)
    for i, f in enumerate(np.atleast_1d(frequency)):
        omega = 2.0 * np.pi * f
        # K and C are symmetric: the minimum-degree ordering of A^T + A keeps the fill of the
        # factors about 20 times below that of the default column ordering
        A = (K - omega**2 * M + 1j * omega * C).tocsc()
        U = spla.splu(A, permc_spec="MMD_AT_PLUS_A").solve(F.astype(complex))
        H[i] = np.einsum("dp,dp->p", F, U)  # F is the virtual-work sampling of w at x
    return H


def point_receptance_matrix(track, x, frequency):
    """Receptance matrix of both rails at the sections ``x`` [m] of ``track`` (a :class:`Track`).

    Loads and responses in the order ``(z, y, phi)`` of the left rail, then of the right rail,
    at the rail axis in the track frame (z down, y right, roll about +x; :mod:`dynamics.track`):
    entry ``[f, p, i, j]`` is response ``i`` at section ``x[p]`` to a unit load ``j`` (force
    [N] or roll moment [N m]) at the same section, at ``frequency[f]`` [Hz], from
    ``(K - omega^2 M + i omega C) u = f`` (``exp(i omega t)`` convention; frequency 0 is the
    static flexibility). The loads are :meth:`Track.contact_load`, the responses their adjoint
    :meth:`Track.rail_state_at`, so the matrix is symmetric.

    Returns
    -------
    array (frequency, x, 6, 6), complex [m N-1, rad N-1, m (N m)-1, rad (N m)-1]
    """
    x = np.atleast_1d(np.asarray(x, dtype=float))
    unit = np.eye(3)
    F = np.stack([track.contact_load([xp], [side], *unit[j]) for xp in x for side in (0, 1) for j in range(3)], axis=1)
    n_rail = track.n_dof - 5 * track.n_sleepers  # rail coordinates ahead of the five sleeper fields
    K = _in_sleeper_sine_basis(track, track.stiffness_matrix(), n_rail, 5)
    C = _in_sleeper_sine_basis(track, track.damping_matrix(), n_rail, 5)
    F = _sleeper_sine_transform(track, n_rail, 5) @ F
    M = sp.diags(track.mass)  # uniform per sleeper field: unchanged by the basis change
    frequency = np.atleast_1d(np.asarray(frequency, dtype=float))
    H = np.empty((frequency.size, x.size, 6, 6), dtype=complex)
    for i, f in enumerate(frequency):
        omega = 2.0 * np.pi * f
        # the structure is symmetric: a minimum-degree ordering of A^T + A keeps the fill small
        lu = spla.splu((K - omega**2 * M + 1j * omega * C).tocsc(), permc_spec="MMD_AT_PLUS_A")
        U = lu.solve(F.astype(complex))
        H[i] = (F.T @ U).reshape(x.size, 6, x.size, 6)[np.arange(x.size), :, np.arange(x.size), :]
    return H


def _sleeper_sine_transform(track, n_rail, n_fields):
    """``T``: identity on the first ``n_rail`` coordinates, the orthonormal DST-I on each of the
    ``n_fields`` sleeper fields that follow (symmetric and orthogonal)."""
    Q = scipy.fft.dst(np.eye(track.n_sleepers), type=1, norm="ortho")
    return sp.block_diag([sp.identity(n_rail)] + [sp.csr_matrix(Q)] * n_fields, format="csr")


def _in_sleeper_sine_basis(track, A, n_rail, n_fields):
    """``T A T`` with ``T`` of :func:`_sleeper_sine_transform`.

    The rail modes couple to the sleeper sine coordinates one bin at a time, so ``T A T`` is
    sparse up to rounding (except for the rank-one end terms of the ballast shear), which keeps
    the sparse factorisation cheap. ``n_rail`` [1] is the number of rail coordinates, which come
    first in ``A``, followed by ``n_fields`` sleeper fields (four in the vertical subsystem, five
    in the whole track).
    """
    T = _sleeper_sine_transform(track, n_rail, n_fields)
    return drop_rounding(T @ A @ T)
