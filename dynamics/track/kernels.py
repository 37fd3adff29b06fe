"""Compiled (numba) loops of the track model's matrix-free operations (:mod:`dynamics.track.model`).

Folding of the sine modes onto the DST-I bins of the sleeper grid and back (the rail/sleeper
coupling of :meth:`Track.internal_force`), the sines of many mode numbers at moving points by
rotation, the sampling of the rails at the contact points, its adjoint (the contact loads) and
their product (the points' inverse mass), and the forces of the springs of the sleeper blocks.
All ``cache=True``: compiled once into ``__pycache__``.
"""

import numba
import numpy as np
import scipy.fft  # compiled in the kernels through rocket-fft (numba's extension for scipy.fft)


@numba.njit(cache=True)
def fold_add(X, rows, scale, amp, runs, run_signs, out):
    """``out[r, bin_k] += sign_k (scale[r] amp[r, k]) X[rows[r], k]``: modes onto the DST-I bins.

    Mode k (1-based) samples at the sleepers as ``sin(k pi j / (N+1))``, which equals
    ``sign_k sin(r_k pi j / (N+1))`` with ``r_k = k mod 2(N+1)`` reflected into 1 ... N (sign 0
    at the nodes r = 0, N + 1): a signed many-to-one map of modes onto bins ``bin_k = r_k - 1``,
    given as runs of modes (:func:`fold_runs`). The gain of row ``r`` is its shape amplitudes
    ``amp[r]`` times ``scale[r]``. The runs are taken in the order of the modes, so each bin
    sums its modes in that order.
    """
    for r in range(rows.size):
        x, a, g, o = X[rows[r]], scale[r], amp[r], out[r]
        for m in range(runs.shape[0]):
            k0, k1, b0, sign = runs[m, 0], runs[m, 1], runs[m, 2], run_signs[m]
            count = k1 - k0
            xm, gm = x[k0:k1], g[k0:k1]
            if runs[m, 3] > 0:
                om = o[b0 : b0 + count]
                for i in range(count):
                    om[i] += sign * (a * gm[i]) * xm[i]
            else:
                om = o[b0 - count + 1 : b0 + 1]
                for i in range(count):
                    om[count - 1 - i] += sign * (a * gm[i]) * xm[i]


@numba.njit(cache=True)
def unfold_add(B, rows, scale, amp, runs, run_signs, out):
    """``out[rows[r], k] += sign_k (scale[r] amp[r, k]) B[r, bin_k]``: transpose of :func:`fold_add`."""
    for r in range(rows.size):
        b, a, g, o = B[r], scale[r], amp[r], out[rows[r]]
        for m in range(runs.shape[0]):
            k0, k1, b0, sign = runs[m, 0], runs[m, 1], runs[m, 2], run_signs[m]
            count = k1 - k0
            om, gm = o[k0:k1], g[k0:k1]
            if runs[m, 3] > 0:
                bm = b[b0 : b0 + count]
                for i in range(count):
                    om[i] += sign * (a * gm[i]) * bm[i]
            else:
                bm = b[b0 - count + 1 : b0 + 1]
                for i in range(count):
                    om[i] += sign * (a * gm[i]) * bm[count - 1 - i]


def fold_runs(bins, signs):
    """Runs of consecutive modes whose bins step by +1 or -1 with one sign, for :func:`fold_add`.

    Returns ``runs`` (m, 4) ``[first mode, end mode, first bin, step]`` (0-based modes, end
    excluded) and ``run_signs`` (m,); a node (sign 0) is a run of its own.
    """
    runs, run_signs = [], []
    for k in range(bins.size):
        if runs and signs[k] != 0.0 and signs[k] == run_signs[-1]:
            first, end, b0, step = runs[-1]
            moved = bins[k] - (b0 + step * (end - 1 - first))
            if end - first == 1 and moved in (1, -1):
                runs[-1] = [first, k + 1, b0, moved]
                continue
            if moved == step:
                runs[-1][1] = k + 1
                continue
        runs.append([k, k + 1, int(bins[k]), 1])
        run_signs.append(float(signs[k]))
    return np.array(runs, dtype=np.int64).reshape(-1, 4), np.array(run_signs)


@numba.njit(cache=True)
def fold_pads(ru, rv, rows, k_scale, c_scale, amp, runs, run_signs, out):
    """The rail side of the pad forces at the DST-I bins, ``k w + c w_dot``: :func:`fold_add` of
    the displacements ``ru`` with the gains ``k_scale``, then of the velocities ``rv`` with
    ``c_scale``, in one call."""
    fold_add(ru, rows, k_scale, amp, runs, run_signs, out)
    fold_add(rv, rows, c_scale, amp, runs, run_signs, out)


@numba.njit(cache=True)
def track_forces(
    ru, rv, us, vs, rows, k_scale, c_scale, back_scale, amp, runs, run_signs, gain, pad_reaction, rail_stiffness,
    coupling, fr, fs,
):  # fmt: skip
    """The track's linear forces ``K u + C v`` (:meth:`Track.internal_force`) in one pass: the rail
    side of the pad forces at the DST-I bins (:func:`fold_pads` of the rail blocks ``ru``, ``rv``),
    one forward DST-I to the sleepers, the sleeper-block springs (:func:`sleeper_forces` of the
    block states ``us``, ``vs`` into ``fs``), the rails' own stiffness ``rail_stiffness * ru`` into
    ``fr`` (with the deflection/rotation ``coupling`` of two-branch Timoshenko blocks: 8 rows),
    and the pad forces back onto the modes (one inverse DST-I, :func:`unfold_add`)."""
    pads = np.zeros((rows.size, us.shape[1]))
    fold_pads(ru, rv, rows, k_scale, c_scale, amp, runs, run_signs, pads)
    pads = scipy.fft.dst(pads, type=1, axis=-1)
    sleeper_forces(us, vs, gain, pad_reaction, pads, fs)
    for r in range(fr.shape[0]):
        for k in range(fr.shape[1]):
            fr[r, k] = rail_stiffness[r, k] * ru[r, k]
    if fr.shape[0] == 8:
        for r in range(0, 4, 2):
            for k in range(fr.shape[1]):
                fr[r, k] += coupling[k] * ru[r + 1, k]
        for r in range(1, 4, 2):
            for k in range(fr.shape[1]):
                fr[r, k] += coupling[k] * ru[r - 1, k]
    unfold_add(scipy.fft.dst(pads, type=1, axis=-1), rows, back_scale, amp, runs, run_signs, fr)


@numba.njit(cache=True)
def shifted_sines(x, origin, scale, length, out):
    """:func:`rotated_sines` of ``theta = (x - origin) scale`` into ``out``, if every ``x - origin``
    lies in ``[0, length]``; returns whether they do (False for NaN), ``out`` untouched if not."""
    theta = np.empty(x.size)
    for p in range(x.size):
        shifted = x[p] - origin
        if not (0.0 <= shifted <= length):
            return False
        theta[p] = shifted * scale
    rotated_sines(theta, out)
    return True


@numba.njit(cache=True)
def rotated_sines(theta, out):
    """``out[p, k - 1] = sin(k theta[p])`` for k = 1 ... out.shape[1] by rotations (see :meth:`Track._sines`);
    a point at the angle of the point before it (the other wheel of a wheelset) copies its row."""
    distinct = np.empty(theta.size, np.int64)
    n = 0
    for p in range(theta.size):
        if p == 0 or theta[p] != theta[p - 1]:
            distinct[n] = p
            n += 1
    distinct = distinct[:n]
    c1, s1 = np.cos(theta[distinct]), np.sin(theta[distinct])
    c, s = c1.copy(), s1.copy()
    for k in range(out.shape[1]):
        for i in range(n):
            out[distinct[i], k] = s[i]
            s[i], c[i] = s[i] * c1[i] + c[i] * s1[i], c[i] * c1[i] - s[i] * s1[i]
    for p in range(1, theta.size):
        if theta[p] == theta[p - 1]:
            out[p] = out[p - 1]


@numba.njit(cache=True, fastmath={"reassoc", "contract"})  # vectorised sums; NaN and inf kept
def sample_rails(ru, rv, six_rows, rail_rows, amp, S, out):
    """``out[q, p] = sum_k amp[r, k] ru[r', k] S[p, k]`` and ``out[3 + q, p]`` the same of ``rv``,
    for the field ``q`` (w, v, phi) of each point's side: ``r = six_rows[q, p]``, ``r' =
    rail_rows[q, p]`` (:func:`sample_rail` of each state, the shape ``amp S`` formed once)."""
    for p in range(S.shape[0]):
        for q in range(3):
            r, rr = six_rows[q, p], rail_rows[q, p]
            displacement, velocity = 0.0, 0.0
            for k in range(S.shape[1]):
                shape = amp[r, k] * S[p, k]
                displacement += shape * ru[rr, k]
                velocity += shape * rv[rr, k]
            out[q, p], out[3 + q, p] = displacement, velocity


@numba.njit(cache=True, fastmath={"reassoc", "contract"})  # vectorised sums; NaN and inf kept
def sample_rail(ru, six_rows, rail_rows, amp, S, out):
    """``out[q, p] = sum_k amp[r, k] ru[r', k] S[p, k]``: one rail state at the points."""
    for p in range(S.shape[0]):
        for q in range(3):
            r, rr = six_rows[q, p], rail_rows[q, p]
            value = 0.0
            for k in range(S.shape[1]):
                value += amp[r, k] * S[p, k] * ru[rr, k]
            out[q, p] = value


@numba.njit(cache=True)
def load_rails(loads, six_rows, rail_rows, amp, S, fr):
    """``fr[r', k] += loads[q, p] amp[r, k] S[p, k]``: the adjoint of :func:`sample_rails`."""
    for p in range(S.shape[0]):
        for q in range(3):
            r, rr, load = six_rows[q, p], rail_rows[q, p], loads[q, p]
            for k in range(S.shape[1]):
                fr[rr, k] += load * amp[r, k] * S[p, k]


@numba.njit(cache=True, fastmath={"reassoc", "contract"})  # vectorised sums; NaN and inf kept
def sample_gram(six_rows, rail_rows, amp, S, out):
    """``out[q, p, p'] = sum_k amp[r, k]^2 S[p, k] S[p', k]`` for the field ``q`` of two points on
    the same rail (``r = six_rows[q, p]``, ``rail_rows[q, p] == rail_rows[q, p']``), 0 across the
    rails: the Gram matrix of the sampled shapes (:func:`sample_rails` times its adjoint)."""
    n_points = S.shape[0]
    for q in range(3):
        for p in range(n_points):
            r, rr = six_rows[q, p], rail_rows[q, p]
            for pp in range(p, n_points):
                value = 0.0
                if rail_rows[q, pp] == rr:
                    for k in range(S.shape[1]):
                        a = amp[r, k]
                        value += (a * a) * S[p, k] * S[pp, k]
                out[q, p, pp] = value
                out[q, pp, p] = value


@numba.njit(cache=True)
def sleeper_forces(us, vs, gain, pad_reaction, pads, fs):
    """Forces of the springs at the sleepers ``j`` (block states ``us[:, j]``, ``vs[:, j]``).

    With ``G = gain (us; vs)`` (:func:`dynamics.track.assembly.sleeper_gains`, the same at every
    sleeper): the pad forces on the rails ``pads += G[:6]`` (their rail side is already in
    ``pads``), the sleeper-block forces ``fs = pad_reaction pads + G[6:11]``, and the ballast
    shear springs between neighbours, ``G[11:13, j] - G[11:13, j - 1]``, on the two ballast
    blocks of each.
    Loops over the sleepers innermost (vectorised).
    """
    n_sleepers = us.shape[1]
    G = np.zeros((gain.shape[0], n_sleepers))
    for i in range(gain.shape[0]):
        for m in range(us.shape[0]):
            a, b = gain[i, m], gain[i, us.shape[0] + m]
            if a != 0.0 or b != 0.0:
                for j in range(n_sleepers):
                    G[i, j] += a * us[m, j] + b * vs[m, j]
    for i in range(6):
        for j in range(n_sleepers):
            pads[i, j] += G[i, j]
    for i in range(5):
        for j in range(n_sleepers):
            fs[i, j] = G[6 + i, j]
        for m in range(6):
            a = pad_reaction[i, m]
            if a != 0.0:
                for j in range(n_sleepers):
                    fs[i, j] += a * pads[m, j]
    for side in range(2):
        for j in range(1, n_sleepers):
            shear = G[11 + side, j] - G[11 + side, j - 1]
            fs[3 + side, j - 1] -= shear
            fs[3 + side, j] += shear
