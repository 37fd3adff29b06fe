r"""A track section that moves with the vehicle: a window of fixed length shifted by whole bays.

The window is a :class:`~dynamics.track.model.Track` of ``N`` sleepers and length
``L = (N + 1) d`` whose left end lies at ``o`` (``Track.origin``) in the positions of the run.
When the rear wheel has passed ``o + rear_margin + s``, ``s = n_s d`` (``n_s`` bays), the window
moves on by ``s`` (``o -> o + s``) and the track state is carried to the new window:

* sleeper and ballast fields by index, ``z'_j = z_{j + n_s}``; the ``n_s`` sleepers entering at
  the front start at rest at zero, the static state of a track without wheel load (the state is
  measured from the equilibrium under the track's own weight);
* rail fields by the orthogonality of the sine basis: the old field on the overlap (old
  coordinates ``[s, L]``), zero on the entering part, projected on the new shapes. With the
  mass-normalised ``Z_k = sqrt(2 / (m L)) sin(beta_k x)``, ``beta_k = k pi / L``, the new
  coordinates are ``q' = T q`` with

  .. math::

     T_{jk} = \frac{2}{L} \int_0^{L - s} \sin(\beta_k (\xi + s)) \sin(\beta_j \xi)\, d\xi
            = \frac{1}{L} (F^-_{jk} - F^+_{jk}),

     F^\pm_{jk} = \int_0^{L - s} \cos((\beta_k \pm \beta_j) \xi + \beta_k s)\, d\xi
                = \frac{\pm(-1)^{k \pm j} \sin(\beta_j s) - \sin(\beta_k s)}{\beta_k \pm \beta_j},
     \quad F^-_{kk} = (L - s) \cos(\beta_k s)

  (lateral and roll fields alike; the same amplitudes cancel). The vertical field of the lower
  Timoshenko branch, ``w = c_k Z_k a_k``, maps as ``a' = c^{-1} T c a``; the rotation field of
  the two-branch rail (shapes ``cos(beta_k x)``) with ``(F^- + F^+) / L``.

The map is linear, so it is applied alike to the displacements, the velocities and the
accelerations of the two steps that Zhai's method carries (:func:`dynamics.integrate.integrate`,
``remap``). The ends are simply supported: they stay non-reflecting by lying far enough from the
wheels that a wave the wheels send there and back is damped by the pads and the ballast (the
margins, ``dynamics.end_margin``; measured against the full-length section in
``tests/dynamics/test_track_window.py``).
"""

import numpy as np

from dynamics.track.layout import n_sleepers_for_length


def projection_matrices(n_modes, n_sleepers, n_shift):
    """``T`` (sine shapes) and ``C`` (cosine shapes) of the shift by ``n_shift`` bays (module
    docstring), ``(n_modes, n_modes)``, new coordinates from old: ``q' = T q``.

    The angles ``beta_k s = pi k n_s / (N + 1)`` are reduced exactly in integers.
    """
    M, n = n_sleepers + 1, n_modes
    k = np.arange(1, n + 1)
    phase = np.pi * ((k * n_shift) % (2 * M)) / M
    sin_s, cos_s = np.sin(phase), np.cos(phase)
    j, kk = k[:, None], k[None, :]  # rows: new j, columns: old k
    parity = np.where((kk - j) % 2, -1.0, 1.0)  # (-1)^(k - j) = (-1)^(k + j)
    unit = np.pi / M  # beta times the bay length d: the d of L = M d and s = n_s d cancels
    difference = kk - j
    with np.errstate(divide="ignore", invalid="ignore"):
        minus = (parity * sin_s[:, None] - sin_s[None, :]) / (unit * difference)
    minus[difference == 0] = (M - n_shift) * cos_s
    plus = (-parity * sin_s[:, None] - sin_s[None, :]) / (unit * (kk + j))
    return (minus - plus) / M, (minus + plus) / M


class TrackWindow:
    """Moves a track section with the vehicle by whole bays (module docstring).

    Parameters
    ----------
    track : Track
        The window's section; its ``origin`` is moved.
    shift_bays : int
        Bays ``n_s`` per shift.
    rear_margin : float [m]
        Distance from the window's left end to the rear wheel after a shift.
    """

    def __init__(self, track, shift_bays, rear_margin):
        if int(shift_bays) != shift_bays or not 1 <= shift_bays < track.n_sleepers:
            raise ValueError(f"TrackWindow: expected 1 <= shift_bays < {track.n_sleepers}, got {shift_bays}")
        self.track, self.shift_bays = track, int(shift_bays)
        self.shift = self.shift_bays * track.d
        self.rear_margin = float(rear_margin)
        self.shifts, self._origin = 0, track.origin
        T, C = projection_matrices(track.n_modes, track.n_sleepers, self.shift_bays)
        nr = track._n_rail_rows
        maps = [T] * nr
        if nr == 6:  # lower Timoshenko branch: w = c_k Z_k a_k
            c = track._amp_vertical / track._a_w
            maps[0] = maps[1] = T * (c[None, :] / c[:, None])
        else:  # rows w_L, psi_L, w_R, psi_R: the rotations on cosine shapes
            maps[1] = maps[3] = C
        self._maps = maps

    def reset(self):
        """Back to the first window (the origin at construction, no shift)."""
        self.shifts = 0
        self.track.origin = self._origin

    def remap(self, x):
        """Track state ``x`` (n_dof,) on the window moved on by one shift, a new array."""
        out = np.array(x, dtype=float)
        self._remap_in_place([out])
        return out

    def _remap_in_place(self, states):
        """:meth:`remap` of each track state of ``states`` in place; the rail rows that share a
        projection, of every state, in one matrix product."""
        track, n, N, ns = self.track, self.track.n_modes, self.track.n_sleepers, self.shift_bays
        rows = len(self._maps)
        rails = [x[: rows * n].reshape(rows, n) for x in states]
        for T in {id(T): T for T in self._maps}.values():
            same = [r for r, other in enumerate(self._maps) if other is T]
            stacked = np.concatenate([rail[same] for rail in rails]).T  # (n, rows x states)
            mapped = (T @ stacked).T
            for i, rail in enumerate(rails):
                rail[same] = mapped[i * len(same) : (i + 1) * len(same)]
        block = track._sleeper_block
        for x in states:
            sleepers = x[block].reshape(5, N)
            sleepers[:, : N - ns] = sleepers[:, ns:].copy()
            sleepers[:, N - ns :] = 0.0

    def follow(self, rear, states):
        """Shift while the rear wheel at ``rear`` [m] lies ``rear_margin + shift`` or more past the
        window's left end, remapping each track state of ``states`` in place; True if it moved."""
        moved = False
        while rear - self.track.origin >= self.rear_margin + self.shift:
            self._remap_in_place(states)
            self.shifts += 1
            self.track.origin = self._origin + self.shifts * self.shift
            moved = True
        return moved


#: Default distance [m] the window moves per shift (``dynamics.track_window_shift``).
DEFAULT_SHIFT = 3.0


def window_size(window, shift, sleeper_spacing, *, vehicle_length, end_margin, travel):
    """Sleepers ``N`` and shift bays ``n_s`` of a moving window (``dynamics.track_window`` [m],
    ``dynamics.track_window_shift`` [m]).

    The window holds the vehicle (extreme axles ``vehicle_length`` apart), ``end_margin`` behind
    the rear and ahead of the front wheel, the shift and the ``travel`` [m] of the wheels between
    two calls of :meth:`TrackWindow.follow`: ``L >= vehicle_length + 2 end_margin + shift +
    travel``. ``N + 1`` is the next 5-smooth bay count (:func:`~dynamics.track.layout.n_sleepers_for_length`).

    Raises
    ------
    ValueError
        A shift that is not a positive whole number of bays, or a window too short, naming the
        setting and what is expected.
    """
    d = float(sleeper_spacing)
    bays = shift / d if isinstance(shift, (int, float)) and not isinstance(shift, bool) else np.nan
    if not (bays >= 1 and abs(bays - round(bays)) <= 1e-9 * bays):
        raise ValueError(
            f"dynamics.track_window_shift = {shift!r} m: expected a positive whole number of sleeper bays "
            f"(multiples of the sleeper spacing {d:g} m, e.g. {5 * d:g} m)"
        )
    needed = vehicle_length + 2.0 * end_margin + shift + travel
    if not (isinstance(window, (int, float)) and not isinstance(window, bool) and window >= needed):
        raise ValueError(
            f"dynamics.track_window = {window:g} m is too short: the {vehicle_length:g} m vehicle, "
            f"{end_margin:g} m end margins (dynamics.end_margin), a {shift:g} m shift "
            f"(dynamics.track_window_shift) and {travel:.3g} m of travel between two shifts need at "
            f"least {needed:.2f} m (or null: the full-length section)"
        )
    return n_sleepers_for_length(window, d), int(round(bays))
