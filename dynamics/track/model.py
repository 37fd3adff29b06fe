r"""Modal rails on discrete supports: the ballasted track model of the coupled system.

Model
-----
Sleepers sit at ``x_j = j d``, ``j = 1 ... N``; the rails are simply supported at ``x = 0`` and
``x = L = (N + 1) d`` (Zhai's modal rail). Per rail, with ``beta_k = k pi / L``, ``k = 1 ... n``:

* vertical bending, Timoshenko beam: ``w = sum_k Z_k(x) q_k``, ``psi = sum_k Theta_k(x) p_k``,
  ``Z_k = sqrt(2 / (m L)) sin(beta_k x)``, ``Theta_k = sqrt(2 / (rho I_y L)) cos(beta_k x)``
  (mass-normalised: unit modal masses). The strain energy
  ``1/2 int [E I_y psi'^2 + kappa G A (w' - psi)^2] dx`` gives per mode the 2x2 block

  .. math::

     K_{qq} = \kappa G A \beta^2 / m, \quad
     K_{qp} = -\kappa G A \beta / \sqrt{m \rho I_y}, \quad
     K_{pp} = (\kappa G A + E I_y \beta^2) / (\rho I_y),

  whose eigenvalues are the simply supported Timoshenko frequencies (two branches per ``k``);
* lateral bending, Euler-Bernoulli beam: ``v = sum_k Z_k(x) s_k``, ``K = E I_z beta^4 / m``.
  Euler, not Timoshenko: the lateral shear correction is about 5 % at the pinned-pinned
  wavelength 2 d, while the lateral shear-rotation branch (``sqrt(kappa_z G A / rho I_z)``,
  13 kHz) would halve the stable explicit time step;
* St Venant torsion (roll ``phi``): ``phi = sum_k Phi_k(x) r_k``,
  ``Phi_k = sqrt(2 / (rho I_0 L)) sin(beta_k x)``, ``K = G K_t beta^2 / (rho I_0)``.

Lower Timoshenko branch only (``timoshenko_branches="lower"``)
------------------------------------------------------------
The upper (shear-rotation) branch starts at ``sqrt(kappa G A / rho I_y) / 2 pi`` (5.7 kHz for
the CHN60 rail) and its last retained mode sets the explicit time step (7.3 kHz with one mode per
bay), far above the ~3 kHz of interest. With this option each mode number keeps only the lower
unit eigenvector ``(c_k, s_k)`` of its 2x2 block (:func:`timoshenko_lower_branch`): one
coordinate ``a_k`` per mode with ``q_k = c_k a_k``, ``p_k = s_k a_k``, free-rail stiffness the
exact lower Timoshenko eigenvalue (shear deformation and rotary inertia included) and rail
deflection ``w = sum_k c_k Z_k(x) a_k`` (``c_k = 0.976`` at the wavelength ``2 d``). It is the
Ritz projection of the two-branch model on these vectors, so it is slightly stiffer: it drops
the upper-branch share ``s_k^2 / lambda_+`` of the free rail's static modal flexibility
``m / (E I beta^4) + m / (kappa G A beta^2)``, 1.2e-3 of it at the wavelength ``2 d`` and
6.5e-5 at ``4 d``.

Measured (``tests/dynamics/test_track.py``): the static point deflection under a wheel load
falls by 2.3e-5 (one mode per bay) and 0.5e-4 / 1.0e-4 (two per bay, above a sleeper /
mid-span); the point receptance stays within 0.27 % of the two-branch one below 2 kHz (two modes
per bay; largest at the sleeper antiresonance near 1.2 kHz, 0.21 % at 2 kHz); the mid-span
pinned-pinned peak (1129.4 Hz, 40 sleepers) moves by 5e-8 relative. At the production size (377
sleepers, one mode per bay) ``max_frequency`` falls from 7302 Hz to 1143 Hz (a rail-on-pad
vertical mode just above the pinned-pinned frequency), so the track's own bound
``2 / omega_max`` on Zhai's step rises from 44 us to 278 us; the contact springs and the vehicle
then set the step.

The rails rest on pads at the sleepers, the sleepers on ballast blocks and the blocks on the
subgrade: the springs and dampers are listed in :mod:`dynamics.track.assembly`. Sleepers are
rigid: mass ``2 m_s`` (``m_s`` per half sleeper) in ``z`` and ``y``, roll inertia
``sleeper_roll_inertia`` (the parameter file's uniform-bar value ``2 m_s l_s^2 / 12``, shared with
the FE track). Ballast blocks move vertically only.

Interface (used by the coupled system)
--------------------------------------
:class:`Track` ``(values, n_sleepers, n_modes, timoshenko_branches="both")``:

* ``n_dof``, ``slices`` (name -> ``slice`` of the state vector; names in :data:`STATE_FIELDS`),
  ``mass`` (diagonal mass matrix as a vector [kg, kg m2 or 1 for modal coordinates]). State
  layout, ``n`` modes and ``N`` sleepers: with ``"both"`` the rail fields ``rail_vertical_left,
  rail_rotation_left, rail_vertical_right, rail_rotation_right, rail_lateral_left/right,
  rail_roll_left/right`` hold ``n`` coordinates each (``8 n``); with ``"lower"`` the
  ``rail_rotation_*`` slices are empty and the rail block is ``vertical_left, vertical_right,
  lateral_left, lateral_right, roll_left, roll_right`` (``6 n``, vertical coordinate ``a_k``);
  then ``sleeper_vertical, sleeper_lateral, sleeper_roll, ballast_left, ballast_right``
  (``N`` each) in both cases;
* ``internal_force(u, v)`` -> ``K u + C v`` (O(n + N log N): the sine modes sampled at the
  sleepers form a DST-I matrix, see :meth:`Track.at_sleepers`; the per-mode and per-sleeper
  loops are compiled (numba); about 60 us at the production size, four lower-branch modes per
  bay, 11131 DOFs, see ``benchmarks/bench_track.py``);
* ``max_frequency`` [Hz]: highest natural frequency of the undamped retained model (from the
  blocks of ``K`` in the sleeper sine basis, O(n + N) memory);
* ``static_deflection(x, side, Fz, Fy=0, Mx=0)`` -> ``u`` with ``K u = f``, by
  ``static_solver()`` (matrix-free conjugate gradients);
* ``origin`` [m]: the position of the section's left end in the positions ``x`` that
  ``rail_state_at``, ``point_sampling`` and ``contact_load`` take (0; a moving section,
  :class:`~dynamics.track.window.TrackWindow`, moves it);
* ``rail_state_at(x, side, u, v)`` -> ``(z, y, phi, z_dot, y_dot, phi_dot)`` of the rail axis;
* ``point_inverse_mass(x, side, weight=None)`` -> ``(3, points, points)``: the Gram matrix
  ``A A^T`` of the sampling ``A`` of ``rail_state_at`` (the rail modes' inverse mass at the
  points; ``A D A^T`` with a stiffness filter ``D``), and ``point_sampling(x, side, weight=None)``
  the arrays of that sampling for compiled callers;
* ``contact_load(x, side, Fz, Fy, Mx, out=None)`` -> generalised force (adjoint of
  ``rail_state_at``: ``Fz z + Fy y + Mx phi = f . u``); both keep the sine shapes of the last
  ``(x, side)`` (compared by value), so a time step that calls them at the same points
  evaluates the shapes once;
* ``stiffness_matrix()``, ``damping_matrix()`` (sparse, assembled independently of
  ``internal_force``).
"""

import numpy as np
import scipy.fft
import scipy.sparse.linalg as spla
from scipy.special import polygamma

from dynamics.track import assembly, statics
from dynamics.track.kernels import (
    fold_add,
    fold_runs,
    load_rails,
    sample_gram,
    sample_rails,
    shifted_sines,
    track_forces,
    unfold_add,
)
from dynamics.track.layout import (
    N_RAIL_FIELDS,
    SIDES,
    STATE_FIELDS,
    TIMOSHENKO_BRANCHES,
    TRACK_KEYS,
    check_track_values,
)


def timoshenko_blocks(beta, EI, kGA, m, rhoI):
    """Modal stiffness of the simply supported Timoshenko beam, mode by mode.

    Parameters
    ----------
    beta : array [rad m-1]
        Wavenumbers ``k pi / L``.
    EI, kGA : float [N m2], [N]
        Bending stiffness and shear stiffness ``kappa G A``.
    m, rhoI : float [kg m-1], [kg m]
        Mass and rotatory inertia per unit length.

    Returns
    -------
    Kqq, Kqp, Kpp : arrays [s-2]
        Entries of the 2x2 block acting on the mass-normalised (deflection, rotation) coordinates.
    """
    Kqq = kGA * beta**2 / m
    Kqp = -kGA * beta / np.sqrt(m * rhoI)
    Kpp = (kGA + EI * beta**2) / rhoI
    return Kqq, Kqp, Kpp


def timoshenko_lower_branch(beta, EI, kGA, m, rhoI):
    """Lower eigenpair of the 2x2 Timoshenko blocks of :func:`timoshenko_blocks`, mode by mode.

    With ``lambda_+ = (K_qq + K_pp) / 2 + sqrt((K_qq - K_pp)^2 / 4 + K_qp^2)`` (upper branch) the
    lower eigenvalue is ``lambda_- = det / lambda_+``, ``det = K_qq K_pp - K_qp^2 =
    E I kappa G A beta^4 / (m rho I)`` (free of the cancellation of the difference form at long
    wavelengths), and the unit eigenvector is ``(K_pp - lambda_-, -K_qp)`` normalised.

    Parameters
    ----------
    beta, EI, kGA, m, rhoI
        As for :func:`timoshenko_blocks`.

    Returns
    -------
    lam : array [s-2]
        ``omega^2`` of the lower (deflection-dominated) branch.
    c : array [1]
        Deflection component of the unit eigenvector (``0 < c <= 1``; its rotation component is
        ``sqrt(1 - c^2)``): the lower mode's rail deflection is ``c Z_k``.
    """
    Kqq, Kqp, Kpp = timoshenko_blocks(beta, EI, kGA, m, rhoI)
    upper = 0.5 * (Kqq + Kpp) + np.sqrt(0.25 * (Kqq - Kpp) ** 2 + Kqp**2)
    lam = (EI * kGA * beta**4 / (m * rhoI)) / upper
    e_q, e_p = Kpp - lam, -Kqp
    return lam, e_q / np.hypot(e_q, e_p)


#: Relative agreement of the two bounds on the top eigenvalue that :attr:`Track.max_frequency` accepts.
MAX_FREQUENCY_RTOL = 1e-10


class Track:
    """Linear ballasted track with modal rails; see the module docstring for the equations.

    Parameters
    ----------
    values : mapping
        Track parameter values (SI), keys :data:`TRACK_KEYS`.
    n_sleepers : int
        Number of sleepers ``N``; the section length is ``L = (N + 1) d``.
    n_modes : int
        Sine modes per rail field (vertical, lateral, roll). ``n_modes = p (N + 1)`` retains
        wavelengths down to ``2 d / p``; ``p >= 2`` resolves the pinned-pinned mode's neighbours.
    timoshenko_branches : {"both", "lower"}
        ``"both"``: the vertical Timoshenko field has a deflection and a rotation coordinate per
        mode (both branches). ``"lower"``: one coordinate per mode, the lower (deflection)
        eigenvector of each 2x2 block; the ``rail_rotation_*`` slices are empty (see the module
        docstring, "Lower Timoshenko branch only").
    """

    def __init__(self, values, n_sleepers, n_modes, timoshenko_branches="both"):
        check_track_values(values)
        if int(n_sleepers) != n_sleepers or n_sleepers < 3:
            raise ValueError(f"Track: expected an integer n_sleepers >= 3, got {n_sleepers}")
        if int(n_modes) != n_modes or n_modes < 1:
            raise ValueError(f"Track: expected an integer n_modes >= 1, got {n_modes}")
        if timoshenko_branches not in TIMOSHENKO_BRANCHES:
            raise ValueError(
                f"Track: timoshenko_branches must be one of {TIMOSHENKO_BRANCHES}, got {timoshenko_branches!r}"
            )
        self.values = {k: float(values[k]) for k in TRACK_KEYS}
        self.timoshenko_branches = timoshenko_branches
        p = self.values
        N, n = int(n_sleepers), int(n_modes)
        self.n_sleepers, self.n_modes = N, n
        self.d = p["sleeper_spacing"]
        self.length = (N + 1) * self.d
        self.x_sleepers = self.d * np.arange(1, N + 1)
        self.b = 0.5 * p["rail_centre_distance"]
        self.seat_y = np.array([-self.b, self.b])
        self.beta = np.pi * np.arange(1, n + 1) / self.length

        m = p["rail_mass_per_length"]
        self._rhoIy = p["rail_density"] * p["rail_second_moment_vertical"]
        self._rhoI0 = p["rail_density"] * p["rail_polar_moment"]
        EIy = p["rail_youngs_modulus"] * p["rail_second_moment_vertical"]
        EIz = p["rail_youngs_modulus"] * p["rail_second_moment_lateral"]
        kGA = p["rail_shear_coefficient_vertical"] * p["rail_shear_modulus"] * p["rail_area"]
        self._Kqq, self._Kqp, self._Kpp = timoshenko_blocks(self.beta, EIy, kGA, m, self._rhoIy)
        self._EIy, self._kGA = EIy, kGA
        self._K_lateral = EIz * self.beta**4 / m
        self._K_roll = p["rail_torsional_stiffness"] * self.beta**2 / self._rhoI0
        # amplitudes of the mass-normalised shapes Z_k (w and v) and Phi_k (roll)
        self._a_w = np.sqrt(2.0 / (m * self.length))
        self._a_phi = np.sqrt(2.0 / (self._rhoI0 * self.length))
        self._k_roll_pad = p["pad_stiffness_vertical"] * p["rail_foot_width"] ** 2 / 12.0
        self._c_roll_pad = p["pad_damping_vertical"] * p["rail_foot_width"] ** 2 / 12.0
        both = timoshenko_branches == "both"
        if both:
            self._K_vertical = self._Kqq
            self._amp_vertical = np.full(n, self._a_w)
        else:
            lam, c = timoshenko_lower_branch(self.beta, EIy, kGA, m, self._rhoIy)
            self._K_vertical = lam
            self._amp_vertical = self._a_w * c  # w of the lower eigenvector per unit coordinate

        n_rot = n if both else 0
        sizes = [n, n_rot, n, n_rot, n, n, n, n] + [N] * (len(STATE_FIELDS) - N_RAIL_FIELDS)
        ends = np.cumsum(sizes)
        self.slices = {f: slice(e - s, e) for f, s, e in zip(STATE_FIELDS, sizes, ends)}
        self.n_dof = int(ends[-1])
        self._n_rail_rows = 8 if both else 6
        # rows of the rail block (n_rail_rows, n) that are sampled at sleepers and contacts, in
        # the order w_L, w_R, v_L, v_R, phi_L, phi_R
        self._sampled_rows = np.array([0, 2, 4, 5, 6, 7]) if both else np.arange(6)

        m_sleeper = 2.0 * p["sleeper_half_mass"]
        mass = np.ones(self.n_dof)
        mass[self.slices["sleeper_vertical"]] = m_sleeper
        mass[self.slices["sleeper_lateral"]] = m_sleeper
        mass[self.slices["sleeper_roll"]] = p["sleeper_roll_inertia"]
        mass[self.slices["ballast_left"]] = p["ballast_mass"]
        mass[self.slices["ballast_right"]] = p["ballast_mass"]
        self.mass = mass

        # amplitudes of the six sampled rows, and the pad gains on them for internal_force (the
        # factor 1/2 of the DST-I sum, see at_sleepers, included)
        amp = np.empty((6, n))
        amp[0:2] = self._amp_vertical
        amp[2:4] = self._a_w
        amp[4:6] = self._a_phi
        self._amp6 = amp
        k_pad, c_pad = assembly.pad_constants(self)
        self._pad_k_scale, self._pad_c_scale = 0.5 * k_pad, 0.5 * c_pad  # times amp: the pad gains
        self._sleeper_gain, self._pad_reaction = assembly.sleeper_gains(self)
        self._back_scale = np.full(6, 0.5)
        # diagonal of the free-rail modal stiffness, per row of the rail block
        K_rows = [self._K_vertical, self._Kpp] * 2 if both else [self._K_vertical] * 2
        self._K_rail_rows = np.vstack(K_rows + [self._K_lateral] * 2 + [self._K_roll] * 2)

        # Folding of mode k onto the DST-I bin of the sleeper grid: sin(k pi j / (N+1)) equals
        # sign_k sin(r_k pi j / (N+1)) with r_k = k mod 2(N+1) reflected into 1..N (sign 0 at the
        # sleeper nodes r = 0, N+1): a signed permutation for n <= N + 1, done by indexing.
        residue = np.arange(1, n + 1) % (2 * (N + 1))
        self._bins = np.where(residue <= N, residue - 1, 2 * (N + 1) - residue - 1).clip(0, N - 1)
        self._bin_signs = np.select([(residue >= 1) & (residue <= N), residue >= N + 2], [1.0, -1.0], 0.0)
        self._fold_runs = fold_runs(self._bins, self._bin_signs)
        self._sleeper_block = slice(self.slices["sleeper_vertical"].start, self.n_dof)
        self.force_operands = (  # the constant arguments of track_forces (internal_force)
            self._sampled_rows, self._pad_k_scale, self._pad_c_scale, self._back_scale, self._amp6, *self._fold_runs,
            self._sleeper_gain, self._pad_reaction, self._K_rail_rows, self._Kqp,
        )  # fmt: skip
        self._max_frequency = None
        self._sampling_key = None
        self._sampling = None
        self._weighted = None  # the last stiffness filter and its amplitudes (_weighted_amplitudes)
        self.origin = 0.0

    # ------------------------------------------------------------------ rail <-> sleepers
    def at_sleepers(self, Q):
        """Sum ``sum_k Q[..., k] sin(beta_k x_j)`` at the sleepers, O(n + N log N).

        Parameters
        ----------
        Q : array (rows, n_modes)

        Returns
        -------
        array (rows, n_sleepers)
        """
        Q = np.asarray(Q, dtype=float)
        folded = np.zeros((Q.shape[0], self.n_sleepers))
        rows = np.arange(Q.shape[0])
        fold_add(Q, rows, np.ones(rows.size), np.ones_like(Q), *self._fold_runs, folded)
        return 0.5 * scipy.fft.dst(folded, type=1, axis=-1)

    def from_sleepers(self, P):
        """Transpose of :meth:`at_sleepers`: ``sum_j P[..., j] sin(beta_k x_j)``, (rows, n_modes)."""
        B = 0.5 * scipy.fft.dst(np.asarray(P, dtype=float), type=1, axis=-1)
        out = np.zeros((B.shape[0], self.n_modes))
        rows = np.arange(B.shape[0])
        unfold_add(B, rows, np.ones(rows.size), np.ones_like(out), *self._fold_runs, out)
        return out

    # ------------------------------------------------------------------ forces
    def internal_force(self, u, v):
        """Linear track forces ``K u + C v`` [N, N m, or modal units] for states ``u``, ``v``.

        Rails: the pads see the rails only through ``k w + c w_dot`` at the sleepers (rows
        ``w_L, w_R, v_L, v_R, phi_L, phi_R``), one forward DST-I of six rows; their forces go back
        with one inverse DST-I. Sleepers and ballast: the same springs at every sleeper, so their
        forces are one product of a constant (13, 10) gain matrix with the sleeper-block states
        (see :func:`dynamics.track.assembly.sleeper_gains`), plus the differences of the ballast
        shear springs.
        """
        n, N, nr = self.n_modes, self.n_sleepers, self._n_rail_rows
        f = np.empty(self.n_dof)
        block = self._sleeper_block
        track_forces(
            u[: nr * n].reshape(nr, n), v[: nr * n].reshape(nr, n), u[block].reshape(5, N), v[block].reshape(5, N),
            *self.force_operands, f[: nr * n].reshape(nr, n), f[block].reshape(5, N),
        )  # fmt: skip
        return f

    # ------------------------------------------------------------------ assembled matrices, statics
    def stiffness_matrix(self):
        """Sparse stiffness matrix ``K`` (:func:`dynamics.track.assembly.stiffness_matrix`)."""
        return assembly.stiffness_matrix(self)

    def damping_matrix(self):
        """Sparse damping matrix ``C`` (:func:`dynamics.track.assembly.damping_matrix`)."""
        return assembly.damping_matrix(self)

    def stiffness_diagonal(self):
        """Diagonal of :meth:`stiffness_matrix` in O(n + N) (:func:`dynamics.track.assembly.stiffness_diagonal`)."""
        return assembly.stiffness_diagonal(self)

    def static_solver(self, rtol=1e-12):
        """Function ``f -> u`` solving ``K u = f`` to the relative residual ``rtol``, by matrix-free
        conjugate gradients (:func:`dynamics.track.statics.static_solver`)."""
        return statics.static_solver(self, rtol)

    def static_deflection(self, x, side, Fz, Fy=0.0, Mx=0.0):
        """State ``u`` [m, rad, modal] solving ``K u = f`` under loads on the rails.

        Parameters as for :meth:`contact_load`; the track state is measured from its
        equilibrium under its own weight, so only the wheel loads enter.
        """
        return self.static_solver()(self.contact_load(x, side, Fz, Fy, Mx))

    # ------------------------------------------------------------------ frequencies, compliance
    @property
    def max_frequency(self):
        """Highest natural frequency [Hz] of the undamped retained model, ``sqrt(lambda_max) / 2 pi``.

        ``K = K_b - P`` with ``K_b`` block-diagonal in the sleeper sine basis and ``P >= 0`` the
        end terms of the ballast shear springs (:func:`~dynamics.track.assembly.sine_basis_blocks`),
        so the top eigenvalue ``lambda_b`` of the blocks (in batches, O(n + N) memory) bounds
        ``lambda_max`` from above and the Rayleigh quotient ``x^T K x / x^T M x`` of its
        eigenvector ``x`` (by :meth:`internal_force`) from below. With the two within
        :data:`MAX_FREQUENCY_RTOL` of each other (the end terms barely move a rail mode; exact
        without shear springs) ``lambda_b`` is returned, the bound on the safe side of the time
        step; else Lanczos from ``x`` (rel. 1e-8).

        An explicit central-difference-type scheme needs ``dt < 2 / (2 pi f_max)``.
        """
        if self._max_frequency is None:
            _, _, size, count = assembly.sine_basis_groups(self)
            dim = self._n_rail_rows * size + 5
            batch = max(1, 2**20 // dim**2)
            tops = np.concatenate(
                [
                    np.linalg.eigvalsh(assembly.sine_basis_blocks(self, np.arange(g, min(g + batch, count))))[:, -1]
                    for g in range(0, count, batch)
                ]
            )
            top = int(np.argmax(tops))
            lam, x = self._block_mode(top)
            zero = np.zeros(self.n_dof)
            rayleigh = x @ self.internal_force(x, zero) / (x @ (self.mass * x))
            if not lam - rayleigh <= MAX_FREQUENCY_RTOL * lam:
                scale = 1.0 / np.sqrt(self.mass)
                lam = self._top_eigenvalue(scale, x / scale)
            self._max_frequency = float(np.sqrt(lam) / (2.0 * np.pi))
        return self._max_frequency

    def filtered_max_frequency(self, weight):
        """Highest frequency [Hz] of the track as the integrator steps it with the stiffness filter
        ``D = weight`` (n_dof,) (:func:`dynamics.integrate.implicit_stiffness_filter`): ``sqrt(lambda) /
        2 pi`` for the top eigenvalue of ``D M^-1 K``, by Lanczos on the symmetric
        ``D^1/2 M^-1/2 K M^-1/2 D^1/2`` (rel. 1e-8); with ``D = 1`` it is :attr:`max_frequency`.
        The explicit scheme's bound ``omega dt <= 2`` applies to it."""
        scale = np.sqrt(np.asarray(weight, dtype=float) / self.mass)
        lam = self._top_eigenvalue(scale, np.random.default_rng(0).standard_normal(self.n_dof))
        return float(np.sqrt(lam) / (2.0 * np.pi))

    def _top_eigenvalue(self, scale, start):
        """Top eigenvalue [s-2] of the symmetric ``S K S``, ``S = diag(scale)`` (n_dof,), by Lanczos
        from ``start`` (rel. 1e-8), ``K`` applied by :meth:`internal_force`."""
        zero = np.zeros(self.n_dof)
        op = spla.LinearOperator(
            (self.n_dof, self.n_dof),
            matvec=lambda y: scale * self.internal_force(scale * np.ravel(y), zero),
            dtype=float,
        )
        return spla.eigsh(op, k=1, which="LA", tol=1e-8, v0=start, return_eigenvectors=False)[0]

    def rail_weight(self, weight):
        """The six sampled rows (w_L, w_R, v_L, v_R, phi_L, phi_R; ``n_modes`` each) of a per-DOF
        ``weight`` (n_dof,) of the track state: the rail modes' share of a stiffness filter."""
        rows = self._n_rail_rows * self.n_modes
        return np.asarray(weight, dtype=float)[:rows].reshape(self._n_rail_rows, self.n_modes)[self._sampled_rows]

    def _weighted_amplitudes(self, weight):
        """The shape amplitudes times ``sqrt(weight)`` and times ``weight`` (6, n_modes) for a
        per-DOF weight (:meth:`rail_weight`), kept for the last weight array."""
        if self._weighted is None or self._weighted[0] is not weight:
            rows = self.rail_weight(weight)
            self._weighted = (weight, self._amp6 * np.sqrt(rows), self._amp6 * rows)
        return self._weighted[1:]

    def _block_mode(self, group):
        """Top eigenvalue [s-2] of block ``group`` of :func:`~dynamics.track.assembly.sine_basis_blocks`
        and its eigenvector as a state ``x`` [modal, m, rad] (``x^T M x = 1``)."""
        lam, vectors = np.linalg.eigh(assembly.sine_basis_blocks(self, [group])[0])
        y = vectors[:, -1]
        mode, slot, size, _ = assembly.sine_basis_groups(self)
        N, n, nr = self.n_sleepers, self.n_modes, self._n_rail_rows
        x = np.zeros(self.n_dof)
        rail = x[: nr * n].reshape(nr, n)
        mine = np.flatnonzero(mode == group)
        rail[:, mine] = y[: nr * size].reshape(nr, size)[:, slot[mine]]
        if group < N:
            sine = np.sqrt(2.0 / (N + 1)) * np.sin((group + 1) * np.pi * np.arange(1, N + 1) / (N + 1))
            block = x[self._sleeper_block].reshape(5, N)
            block[:] = (y[nr * size :] / np.sqrt(self.mass[self._sleeper_block].reshape(5, N)[:, 0]))[:, None] * sine
        return lam[-1], x

    def lateral_point_mass(self, head_height, weight=None):
        """Effective mass [kg] of the rail head, laterally, at a point: ``1 / sum_k`` of the
        squared lateral and roll mode amplitudes there, ``sin^2`` averaged to 1/2.

        ``1/m = n a_w^2 / 2 + h^2 n a_phi^2 / 2`` (roll moves the head, ``h`` [m] above the axis,
        by ``-h phi``); with a stiffness filter ``weight`` (n_dof,) each mode's term times its
        ``D_k``, the head as the integrator steps it (``D M^-1``). The creep forces act on this
        mass as a damper ``f22 / V`` of rate ``f22 / (V m)``: stepped explicitly it bounds the
        time step to ``dt < V m / f22``, beyond a fraction of which the coupled model steps it
        implicitly (:mod:`dynamics.simulate`, ``EXPLICIT_CREEP_FRACTION``; :mod:`dynamics.system`,
        "Implicit creep damping").
        """
        if weight is None:
            n_lateral = n_roll = self.n_modes
        else:
            rows = self.rail_weight(weight)
            n_lateral, n_roll = rows[2].sum(), rows[4].sum()
        return 1.0 / (0.5 * n_lateral * self._a_w**2 + 0.5 * n_roll * (head_height * self._a_phi) ** 2)

    def vertical_point_inverse_mass(self, weight=None):
        """Largest inverse mass [kg-1] of the rail axis, vertically, at a point: ``2 n / (m L)``,
        every mode's ``sin^2`` at 1 (the bound of the contact's stability check), each mode's term
        times its ``D_k`` with a stiffness filter ``weight`` (n_dof,)."""
        n = self.n_modes if weight is None else self.rail_weight(weight)[0].sum()
        return n * self._a_w**2

    def residual_vertical_compliance(self):
        """Static vertical point compliance [m N-1] of the rail modes the model leaves out.

        A point load on a modal rail converges slowly in the number of modes: the free
        Timoshenko rail's static point compliance of mode ``k`` is
        ``(2 / L) sin^2(beta_k x) [1 / (E I beta_k^4) + 1 / (kappa G A beta_k^2)]``, whose shear
        part decays only as ``1/k^2``. The compliance of the modes above ``n_modes`` (and, with
        ``timoshenko_branches="lower"``, of the dropped upper branch of the retained ones) is
        returned with ``sin^2`` averaged to 1/2, the supports neglected (their stiffness is
        small against the rail's at these wavelengths), and the tail summed exactly:
        ``sum_{k>n} k^-2 = psi_1(n + 1)``, ``sum_{k>n} k^-4 = psi_3(n + 1) / 6`` (polygamma). The
        coupled model puts it in series with the Hertz contact (a static correction).
        """
        L, n = self.length, self.n_modes
        EI, kGA = self._EIy, self._kGA
        tail = (L / np.pi) ** 4 * float(polygamma(3, n + 1)) / 6.0 / EI + (L / np.pi) ** 2 * float(
            polygamma(1, n + 1)
        ) / kGA
        compliance = tail / L
        if self.timoshenko_branches == "lower":
            m = self.values["rail_mass_per_length"]
            full = m * (1.0 / (EI * self.beta**4) + 1.0 / (kGA * self.beta**2))
            lower = (self._amp_vertical / self._a_w) ** 2 / self._K_vertical
            compliance += np.sum(full - lower) / (m * L)
        return compliance

    # ------------------------------------------------------------------ moving contact points
    def _sampled_shapes(self, x, side):
        """Sine shapes and row indices at the points ``x`` on rails ``side``, cached.

        Returns ``(S, six_rows, rail_rows)``: ``S = sin(beta_k x_p)`` (points, n_modes); per
        point the rows (w, v, phi of its side) among the six sampled rows, shape (3, points), and
        the same rows of the rail block of the state. The last ``(x, side)`` is kept and compared
        by value (their bytes, shapes and the origin), so the calls of a time step at the same
        points (:meth:`point_sampling`, :meth:`rail_state_at`, :meth:`contact_load`, an output
        sample) evaluate the sines once; the row indices are kept while ``side`` stays the same.
        """
        x = np.asarray(x, dtype=float)
        side_array = np.asarray(side)
        key = (x.shape, x.tobytes(), self.origin, side_array.shape, side_array.dtype.str, side_array.tobytes())
        last = self._sampling_key
        if key == last:
            return self._sampling
        sines = self._sines(x.ravel())
        if sines is None:
            lo, hi = self.origin, self.origin + self.length
            raise ValueError(f"Track: contact positions must lie in [{lo}, {hi}] m, got {x}")
        if last is not None and last[0] == key[0] and last[3:] == key[3:]:
            rows = self._sampling[1:]
        else:
            six_rows = 2 * np.arange(3)[:, None] + self._side_index(side, x.size)[None, :]
            rows = (six_rows, self._sampled_rows[six_rows])
        self._sampling_key = key
        self._sampling = (sines, *rows)
        return self._sampling

    def _sines(self, x):
        """``sin(k theta_p)``, ``theta_p = pi (x_p - origin) / L``, k = 1 ... n_modes, (points,
        n_modes); None if a point lies off the section (or is NaN), checked in the same pass.

        By rotation, ``sin((k + 1) theta) = sin(k theta) cos(theta) + cos(k theta) sin(theta)``
        (and the same for the cosine; :func:`rotated_sines`): two sine evaluations per point
        instead of ``n``. Rounding grows like ``k eps``: 8e-14 at 1536 modes, below the
        rounding of the argument ``k theta`` of a direct evaluation (tested against ``np.sin``).
        """
        out = np.empty((x.size, self.n_modes))
        return out if shifted_sines(x, float(self.origin), np.pi / self.length, self.length, out) else None

    def _side_index(self, side, count):
        side = np.broadcast_to(np.asarray(side), (count,))
        if side.dtype.kind in "US":
            bad = set(side.tolist()) - set(SIDES)
            if bad:
                raise ValueError(f"Track: side must be one of {SIDES} or 0/1, got {sorted(bad)}")
            return np.where(side == "right", 1, 0)
        if not np.all((side == 0) | (side == 1)):
            raise ValueError(f"Track: side must be 0 (left) or 1 (right), got {side}")
        return side.astype(int)

    def rail_state_at(self, x, side, u, v):
        """Rail displacement and velocity at points ``x`` [m] on rails ``side``.

        Per point, the sums over the modes of its side's rows of ``u`` and ``v`` times the sampled
        shapes (:func:`sample_rails`).

        Returns
        -------
        z, y, phi, z_dot, y_dot, phi_dot : arrays (points,) [m, m, rad, m s-1, m s-1, rad s-1]
            Vertical (downward), lateral (to the right) and roll of the rail axis.
        """
        S, six_rows, rail_rows = self._sampled_shapes(x, side)
        rows = self._n_rail_rows * self.n_modes
        out = np.empty((6, S.shape[0]))
        sample_rails(
            u[:rows].reshape(-1, self.n_modes),
            v[:rows].reshape(-1, self.n_modes),
            six_rows,
            rail_rows,
            self._amp6,
            S,
            out,
        )
        return tuple(out)

    def point_sampling(self, x, side, weight=None):
        """The arrays of the sampling at points ``x`` on rails ``side`` for a compiled caller:
        ``(S, six_rows, rail_rows, amp, amp_gram, amp_load)``, the sines (points, n_modes), the
        rows of each point's fields (:meth:`_sampled_shapes`) and the shape amplitudes (6, n_modes)
        plain, times ``sqrt(D)`` and times ``D`` for a stiffness filter ``weight`` (the plain ones
        without): :func:`~dynamics.track.kernels.sample_rails` with ``amp``,
        :func:`~dynamics.track.kernels.sample_gram` with ``amp_gram`` give :meth:`rail_state_at`
        and :meth:`point_inverse_mass`, :func:`~dynamics.track.kernels.load_rails` with
        ``amp_load`` the loads' ``D M^-1 f``."""
        S, six_rows, rail_rows = self._sampled_shapes(x, side)
        if weight is None:
            return S, six_rows, rail_rows, self._amp6, self._amp6, self._amp6
        return (S, six_rows, rail_rows, self._amp6, *self._weighted_amplitudes(weight))

    def point_inverse_mass(self, x, side, weight=None):
        """Inverse mass matrix of the rail axis at points ``x`` [m] on rails ``side``.

        ``G[q, p, p']``: the acceleration of field ``q`` (z, y, phi, as :meth:`rail_state_at`) at
        point ``p`` under a unit load of the same field (:meth:`contact_load`) at ``p'``, of the
        rail modes (unit modal masses): ``A A^T`` for the sampling ``A`` of :meth:`rail_state_at`.
        The fields do not couple (one field per row of the rail block) nor do the two rails.
        ``1 / G[1, p, p]`` is the lateral mass at a point that :meth:`lateral_point_mass`
        averages (``h = 0``). The implicit creep damping of the coupled model needs it at the
        wheels (:mod:`dynamics.system`, "Implicit creep damping"); with a stiffness filter
        ``weight`` (n_dof,) it is ``A D A^T``, the inverse mass as the integrator steps the rail
        (``D M^-1``, :func:`dynamics.integrate.implicit_stiffness_filter`).

        Returns
        -------
        G : array (3, points, points) [kg-1, kg-1, kg-1 m-2]
        """
        S, six_rows, rail_rows = self._sampled_shapes(x, side)
        out = np.empty((3, S.shape[0], S.shape[0]))
        amp = self._amp6 if weight is None else self._weighted_amplitudes(weight)[0]
        sample_gram(six_rows, rail_rows, amp, S, out)
        return out

    def contact_load(self, x, side, Fz, Fy, Mx, out=None):
        """Generalised force of point loads on the rails (adjoint of :meth:`rail_state_at`).

        Parameters
        ----------
        x : array [m]
            Load positions along the section.
        side : array of 0/1 or "left"/"right"
        Fz, Fy, Mx : arrays [N, N, N m]
            Vertical (downward), lateral (to the right) force and roll moment on the rail axis.
        out : array (n_dof,), optional
            Added to in place and returned.
        """
        S, six_rows, rail_rows = self._sampled_shapes(x, side)
        loads = np.empty((3, S.shape[0]))
        loads[0], loads[1], loads[2] = Fz, Fy, Mx
        f = np.zeros(self.n_dof) if out is None else out
        load_rails(
            loads, six_rows, rail_rows, self._amp6, S, f[: self._n_rail_rows * self.n_modes].reshape(-1, self.n_modes)
        )
        return f
