"""Ballasted track model: free-rail closed forms, statics, receptance physics and the interface."""

import numba
import numpy as np
import pytest
import scipy.fft
import scipy.linalg
import scipy.sparse.linalg
from scipy.integrate import solve_ivp

from dynamics.track import (
    SIDES,
    Track,
    lumped_frequencies,
    n_sleepers_for_length,
    pinned_pinned_frequency,
    point_receptance,
    required_length,
)
from parameters import ParameterError, load_parameter_set


@pytest.fixture(scope="module")
def values():
    from tests.conftest import PARAMETERS

    return dict(load_parameter_set(PARAMETERS / "track_zhai2004.yaml").values)


def with_springs(values, factor, keys=None):
    """Copy of ``values`` with the named (default: all) springs and dampers scaled by ``factor``."""
    out = dict(values)
    for k in out:
        if ("stiffness" in k or "damping" in k) and not k.startswith("rail_"):
            if keys is None or k in keys:
                out[k] *= factor
    return out


def undamped(values):
    return with_springs(values, 0.0, [k for k in values if "damping" in k])


def rail_section(v):
    EI = v["rail_youngs_modulus"] * v["rail_second_moment_vertical"]
    kGA = v["rail_shear_coefficient_vertical"] * v["rail_shear_modulus"] * v["rail_area"]
    return EI, kGA, v["rail_mass_per_length"], v["rail_density"] * v["rail_second_moment_vertical"]


def timoshenko_frequencies(beta, EI, kGA, m, rhoI):
    """Both branches [Hz] of the classical simply supported Timoshenko frequency equation
    ``(m rhoI / kGA) w^4 - (m + rhoI beta^2 + m EI beta^2 / kGA) w^2 + EI beta^4 = 0``
    (Han, Benaroya & Wei 1999, J. Sound Vib. 225, eq. for hinged-hinged ends)."""
    a = m * rhoI / kGA
    b = -(m + rhoI * beta**2 + m * EI * beta**2 / kGA)
    c = EI * beta**4
    disc = np.sqrt(b**2 - 4 * a * c)
    return np.sqrt((-b - disc) / (2 * a)) / (2 * np.pi), np.sqrt((-b + disc) / (2 * a)) / (2 * np.pi)


def pinned_pinned(values):
    """Lower Timoshenko frequency [Hz] of the free rail at wavelength twice the sleeper spacing."""
    beta = np.pi / values["sleeper_spacing"]
    return timoshenko_frequencies(beta, *rail_section(values))[0]


def lumped_chain(values):
    """Natural frequencies [Hz] of rail (one bay), half sleeper and ballast block in series on
    pad, ballast and subgrade springs: the uniform (wavenumber-zero) motion of the track."""
    v = values
    M = np.diag([v["rail_mass_per_length"] * v["sleeper_spacing"], v["sleeper_half_mass"], v["ballast_mass"]])
    kp, kb, kf = v["pad_stiffness_vertical"], v["ballast_stiffness"], v["subgrade_stiffness"]
    K = np.array([[kp, -kp, 0.0], [-kp, kp + kb, -kb], [0.0, -kb, kb + kf]])
    return np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)) / (2 * np.pi)


def refined_extremum(H_of_f, f_lo, f_hi, kind="max", n=31):
    """Frequency [Hz] of the largest (or smallest) |H| in [f_lo, f_hi], parabola through the
    three grid points around it in (log f, log |H|)."""
    f = np.geomspace(f_lo, f_hi, n)
    a = np.log(np.abs(H_of_f(f)))
    i = int(np.argmax(a) if kind == "max" else np.argmin(a))
    assert 0 < i < n - 1, f"extremum at the window edge ({f[i]:.1f} Hz): not a local {kind}"
    h = np.log(f[1] / f[0])
    offset = 0.5 * h * (a[i - 1] - a[i + 1]) / (a[i - 1] - 2 * a[i] + a[i + 1])
    return f[i] * np.exp(offset)


BRANCHES = ("both", "lower")


# ---------------------------------------------------------------- free rail
@pytest.mark.parametrize("branches", BRANCHES)
def test_free_rail_frequencies_against_closed_forms(values, branches):
    v = with_springs(values, 0.0)  # no pads: the rails are free, simply supported beams
    N, n = 20, 30
    track = Track(v, N, n, timoshenko_branches=branches)
    K = track.stiffness_matrix().toarray()
    s = track.slices
    beta = np.pi * np.arange(1, n + 1) / track.length
    EI, kGA, m, rhoI = rail_section(v)
    lower, upper = timoshenko_frequencies(beta, EI, kGA, m, rhoI)
    vert = np.r_[
        np.arange(s["rail_vertical_left"].start, s["rail_vertical_left"].stop),
        np.arange(s["rail_rotation_left"].start, s["rail_rotation_left"].stop),
    ]
    f_vert = np.sort(np.sqrt(np.linalg.eigvalsh(K[np.ix_(vert, vert)]))) / (2 * np.pi)
    expected = np.r_[lower, upper] if branches == "both" else lower
    np.testing.assert_allclose(f_vert, np.sort(expected), rtol=1e-10)  # rounding
    lat = np.arange(s["rail_lateral_right"].start, s["rail_lateral_right"].stop)
    EIz = v["rail_youngs_modulus"] * v["rail_second_moment_lateral"]
    f_lat = np.sqrt(np.diag(K)[lat]) / (2 * np.pi)
    np.testing.assert_allclose(f_lat, beta**2 * np.sqrt(EIz / m) / (2 * np.pi), rtol=1e-12)
    roll = np.arange(s["rail_roll_left"].start, s["rail_roll_left"].stop)
    c_t = np.sqrt(v["rail_torsional_stiffness"] / (v["rail_density"] * v["rail_polar_moment"]))
    np.testing.assert_allclose(np.sqrt(np.diag(K)[roll]) / (2 * np.pi), beta * c_t / (2 * np.pi), rtol=1e-12)
    # the rails carry no stiffness coupling to anything else once the pads are removed
    rail = np.arange(s["rail_roll_right"].stop)
    assert np.abs(K[np.ix_(rail, np.arange(rail.size, track.n_dof))]).max() == 0.0


def test_lower_branch_keeps_the_two_branch_lower_frequencies(values):
    # free rails: each 2x2 block of the two-branch model has the lower eigenvalue that the
    # one-coordinate "lower" model carries; the deflection components of the kept eigenvectors
    # are the lower modes' rail deflections (the rest is cross-section rotation)
    v = with_springs(values, 0.0)
    N, n = 20, 60  # up to wavelength 0.41 m (shear share of the flexibility ~80 %)
    both = Track(v, N, n)
    lower = Track(v, N, n, timoshenko_branches="lower")
    assert lower.n_dof == both.n_dof - 2 * n
    assert all(
        lower.slices[f"rail_rotation_{side}"].stop == lower.slices[f"rail_rotation_{side}"].start for side in SIDES
    )
    Kb, Kl = both.stiffness_matrix().toarray(), lower.stiffness_matrix().toarray()
    sb, sl = both.slices, lower.slices
    for k in range(n):
        i = [sb["rail_vertical_right"].start + k, sb["rail_rotation_right"].start + k]
        lam, vec = np.linalg.eigh(Kb[np.ix_(i, i)])
        j = sl["rail_vertical_right"].start + k
        np.testing.assert_allclose(Kl[j, j], lam[0], rtol=1e-12)  # rounding
        np.testing.assert_allclose(lower._amp_vertical[k], lower._a_w * abs(vec[0, 0]), rtol=1e-12)
    assert lower.max_frequency < both.max_frequency


# ---------------------------------------------------------------- statics
@pytest.mark.parametrize("branches", BRANCHES)
def test_static_deflection_against_beam_on_elastic_foundation(values, branches):
    # Winkler estimate: Euler beam on k = k_series / d, k_series = (1/k_p + 1/k_b + 1/k_f)^-1,
    # w0 = P beta / (2 k), beta = (k / 4 EI)^(1/4). Ballast shear coupling is switched off (the
    # estimate has no shear layer), both rails are loaded (no sleeper roll).
    v = with_springs(values, 0.0, ["ballast_shear_stiffness"])
    N = 60
    track = Track(v, N, 2 * (N + 1), timoshenko_branches=branches)
    kp, kb, kf = v["pad_stiffness_vertical"], v["ballast_stiffness"], v["subgrade_stiffness"]
    k = 1.0 / (1 / kp + 1 / kb + 1 / kf) / v["sleeper_spacing"]
    EI = rail_section(v)[0]
    beta = (k / (4 * EI)) ** 0.25
    P = 1e5
    w_winkler = P * beta / (2 * k)
    x_sleeper = track.x_sleepers[N // 2]
    w = []
    for x in (x_sleeper, x_sleeper + 0.5 * v["sleeper_spacing"]):
        u = track.static_deflection([x, x], ["left", "right"], [P, P])
        w.append(track.rail_state_at([x], ["left"], u, u)[0][0])
    above_sleeper, mid_span = w
    assert mid_span > above_sleeper  # the discrete support is softest between sleepers
    # beta d = 0.7: discrete supports and the rail's shear deflection (absent from the Winkler
    # Euler estimate) add a few per cent; both positions within 6 %
    np.testing.assert_allclose([above_sleeper, mid_span], w_winkler, rtol=0.06)
    assert np.mean(w) > w_winkler  # both corrections soften the track


@pytest.mark.parametrize("branches", BRANCHES)
def test_static_solver_against_the_sparse_direct_solution(values, branches):
    """The matrix-free conjugate gradients against a sparse LU solve of the assembled K."""
    track = Track(values, 47, 4 * 48, timoshenko_branches=branches)  # aliased modes, as in production
    x = np.array([10.0, 10.0, 12.5, 12.5, 19.97, 19.97])
    side = np.tile([0, 1], 3)
    f = track.contact_load(x, side, np.full(6, 7e4), np.array([3e3, -2e3, 1e3, 0.0, 5e2, -5e2]), np.full(6, 80.0))
    direct = scipy.sparse.linalg.spsolve(track.stiffness_matrix(), f)
    np.testing.assert_allclose(track.static_solver()(f), direct, rtol=0, atol=1e-10 * np.abs(direct).max())
    diagonal = track.stiffness_matrix().diagonal()
    np.testing.assert_allclose(track.stiffness_diagonal(), diagonal, rtol=1e-14, atol=1e-14 * np.abs(diagonal).max())


@pytest.mark.parametrize("branches", BRANCHES)
@pytest.mark.parametrize(("n_sleepers", "n_modes"), [(10, 5), (10, 11), (10, 12), (10, 37), (10, 44), (47, 192)])
def test_stiffness_diagonal_closed_form_matches_assembled(values, branches, n_sleepers, n_modes):
    """The O(n + N) diagonal (sum_j sin^2 = (N + 1) / 2 or 0 at nodes) against the sparse K's:
    fewer modes than sleepers, N, N + 1 (nodes at all sleepers), aliased, four per bay."""
    track = Track(values, n_sleepers, n_modes, timoshenko_branches=branches)
    diagonal = track.stiffness_matrix().diagonal()
    np.testing.assert_allclose(track.stiffness_diagonal(), diagonal, rtol=1e-12, atol=0)


def test_build_calls_allocate_no_mode_by_sleeper_table(values, monkeypatch):
    """What the coupled model's build asks of the track stays O(n + N): no call assembles ``B``
    (its ``n N`` sine samples per padded row), and at the 8 s section at 500 km/h (1999
    sleepers, 8000 modes) the traced peak stays below 0.4 of one dense ``n N`` table (49 MiB)."""
    import tracemalloc

    from dynamics.track import assembly

    def refused(track):
        raise AssertionError("the assembled springs B are O(n N)")

    calls = [
        lambda t: t.residual_vertical_compliance(),
        lambda t: t.stiffness_diagonal(),
        lambda t: t.static_deflection([2.0, 2.0, 4.5, 4.5], np.tile([0, 1], 2), np.full(4, 7e4)),
        lambda t: t.max_frequency,
        lambda t: t.lateral_point_mass(0.08),
        lambda t: t.point_inverse_mass([2.0, 2.0, 4.5, 4.5], np.tile([0, 1], 2)),
    ]
    for call in calls:  # first calls, untraced: compilation and caches
        call(Track(values, 10, 44, timoshenko_branches="lower"))
    monkeypatch.setattr(assembly, "_springs", refused)
    track = Track(values, 1999, 8000, timoshenko_branches="lower")
    tracemalloc.start()
    try:
        for call in calls:
            call(track)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 0.4 * track.n_modes * track.n_sleepers * 8


def test_static_solver_reports_lost_convergence(values):
    track = Track(values, 15, 32)
    f = track.contact_load([4.0], [0], [7e4], [1e3], [0.0])
    with pytest.raises(RuntimeError, match=r"did not reach the relative residual 1e-30 in \d+ iterations \(reached"):
        track.static_solver(rtol=1e-30)(f)  # below rounding: cannot converge


# ---------------------------------------------------------------- force evaluation and energy
@pytest.mark.parametrize("branches", BRANCHES)
@pytest.mark.parametrize("n_modes", [5, 10, 11, 12, 37])  # < N, N, N + 1, aliased (2 kinds)
def test_internal_force_matches_assembled_matrices(values, n_modes, branches):
    track = Track(values, 10, n_modes, timoshenko_branches=branches)
    rng = np.random.default_rng(1)
    u, v = rng.standard_normal(track.n_dof), rng.standard_normal(track.n_dof)
    K, C = track.stiffness_matrix(), track.damping_matrix()
    ref = K @ u + C @ v
    # the DST path and the dense sine sums differ by rounding only
    np.testing.assert_allclose(track.internal_force(u, v), ref, atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("branches", BRANCHES)
def test_stiffness_positive_definite_and_damping_symmetric(values, branches):
    track = Track(values, 12, 26, timoshenko_branches=branches)
    K = track.stiffness_matrix().toarray()
    C = track.damping_matrix().toarray()
    scale = np.abs(K).max()
    np.testing.assert_allclose(K, K.T, atol=1e-12 * scale)
    np.testing.assert_allclose(C, C.T, atol=1e-12 * np.abs(C).max())
    assert np.linalg.eigvalsh(K).min() > 0  # the subgrade holds every mode
    assert np.linalg.eigvalsh(C).min() > -1e-9 * np.abs(C).max()  # dissipative


@pytest.mark.parametrize("branches", BRANCHES)
def test_undamped_free_vibration_conserves_energy(values, branches):
    track = Track(undamped(values), 5, 6, timoshenko_branches=branches)
    n, M = track.n_dof, track.mass
    rng = np.random.default_rng(2)
    u0 = 1e-4 * rng.standard_normal(n)
    zero = np.zeros(n)

    def rhs(t, y):
        return np.r_[y[n:], -track.internal_force(y[:n], zero) / M]

    def energy(y):
        return 0.5 * y[n:] @ (M * y[n:]) + 0.5 * y[:n] @ track.internal_force(y[:n], zero)

    y0 = np.r_[u0, np.zeros(n)]
    sol = solve_ivp(rhs, (0.0, 0.005), y0, method="DOP853", rtol=1e-11, atol=1e-16)
    drift = np.abs([energy(y) for y in sol.y.T] / energy(y0) - 1).max()
    assert drift < 1e-8  # integrator error at rtol 1e-11 over ~20 periods of the top mode


@pytest.mark.parametrize("branches", BRANCHES)
def test_max_frequency_against_dense_eigenvalues(values, branches):
    track = Track(values, 12, 26, timoshenko_branches=branches)
    lam = scipy.linalg.eigh(track.stiffness_matrix().toarray(), np.diag(track.mass), eigvals_only=True)
    np.testing.assert_allclose(track.max_frequency, np.sqrt(lam.max()) / (2 * np.pi), rtol=1e-7)
    beta = np.pi * np.arange(1, 27) / track.length
    f_lower, f_upper = timoshenko_frequencies(beta, *rail_section(values))
    if branches == "both":
        # the top of the spectrum is the Timoshenko shear-rotation branch of the last mode
        np.testing.assert_allclose(track.max_frequency, f_upper[-1], rtol=1e-3)  # pads barely move it
    else:
        # no shear-rotation branch left; the pads cannot lower the free rail's top frequency
        # (here equal to it: mode 26 = 2 (N + 1) has nodes at every sleeper; 1e-10 for rounding)
        assert f_lower[-1] * (1 - 1e-10) <= track.max_frequency < f_upper[0]


@pytest.mark.parametrize("branches", BRANCHES)
def test_filtered_max_frequency_is_the_dense_top_eigenvalue_of_the_stepped_track(values, branches):
    # the track as the integrator steps it with the implicit diagonal stiffness: the top eigenvalue
    # of D M^-1 K (D of dynamics.integrate.implicit_stiffness_filter at a step that filters the
    # upper half of the spectrum) against the dense generalised eigenproblem (K, M / D); D = 1 gives
    # max_frequency; the filter lowers it. Lanczos to 1e-8, compared to 1e-7
    from dynamics.integrate import implicit_stiffness_filter

    track = Track(values, 12, 26, timoshenko_branches=branches)
    K = track.stiffness_matrix().toarray()
    dt = 1.0 / (2 * np.pi * track.max_frequency) * 3.0  # omega dt = 3 at the top
    D = implicit_stiffness_filter(track.stiffness_diagonal() / track.mass, dt)
    assert 0 < np.sum(D < 1) < track.n_dof
    lam = scipy.linalg.eigh(K, np.diag(track.mass / D), eigvals_only=True)
    f = track.filtered_max_frequency(D)
    np.testing.assert_allclose(f, np.sqrt(lam.max()) / (2 * np.pi), rtol=1e-7)
    np.testing.assert_allclose(track.filtered_max_frequency(np.ones(track.n_dof)), track.max_frequency, rtol=1e-7)
    assert f < 0.8 * track.max_frequency


@pytest.mark.parametrize("branches", BRANCHES)
@pytest.mark.parametrize(
    ("n_sleepers", "n_modes", "lanczos_for"),
    [(10, 5, "lower"), (10, 11, None), (10, 12, None), (10, 44, None), (12, 26, None), (15, 64, None)],
)
def test_max_frequency_block_bound_against_dense_eigenvalues(
    values, monkeypatch, branches, n_sleepers, n_modes, lanczos_for
):
    """The sleeper-sine-basis blocks' top eigenvalue against the dense generalised eigenvalues, to
    1e-10; Lanczos only where the ballast shear's end terms move the top mode (five lower-branch
    modes: the top is a 355 Hz track mode with 0.2 % of its modal mass in the ballast, 3e-5
    between the bounds)."""
    import dynamics.track.model as model

    calls, eigsh = [], scipy.sparse.linalg.eigsh

    def counted(*args, **kwargs):
        calls.append(1)
        return eigsh(*args, **kwargs)

    monkeypatch.setattr(model.spla, "eigsh", counted)
    track = Track(values, n_sleepers, n_modes, timoshenko_branches=branches)
    lam = scipy.linalg.eigh(track.stiffness_matrix().toarray(), np.diag(track.mass), eigvals_only=True)
    np.testing.assert_allclose(track.max_frequency, np.sqrt(lam.max()) / (2 * np.pi), rtol=1e-10)
    assert len(calls) == (lanczos_for == branches)


def test_sine_basis_blocks_hold_the_spectrum(values):
    """Without the ballast shear springs the blocks are ``M^-1/2 K M^-1/2`` exactly: together
    their eigenvalues are the generalised ones of the assembled ``K`` (beyond the zeros of the
    empty slots)."""
    from dynamics.track import assembly

    for branches in BRANCHES:
        track = Track(with_springs(values, 0.0, ["ballast_shear_stiffness"]), 10, 37, timoshenko_branches=branches)
        *_, count = assembly.sine_basis_groups(track)
        blocks = np.linalg.eigvalsh(assembly.sine_basis_blocks(track, np.arange(count))).ravel()
        lam = scipy.linalg.eigh(track.stiffness_matrix().toarray(), np.diag(track.mass), eigvals_only=True)
        np.testing.assert_allclose(np.sort(blocks)[-track.n_dof :], lam, rtol=0, atol=1e-13 * lam.max())


# ---------------------------------------------------------------- moving loads
@pytest.mark.parametrize("branches", BRANCHES)
def test_contact_load_is_adjoint_of_rail_state(values, branches):
    track = Track(values, 15, 40, timoshenko_branches=branches)
    rng = np.random.default_rng(3)
    u, v = rng.standard_normal(track.n_dof), rng.standard_normal(track.n_dof)
    x = rng.uniform(0, track.length, 6)
    side = rng.integers(0, 2, 6)
    Fz, Fy, Mx = rng.standard_normal((3, 6))
    f = track.contact_load(x, side, Fz, Fy, Mx)
    z, y, phi, zd, yd, phid = track.rail_state_at(x, side, u, v)
    np.testing.assert_allclose(Fz @ z + Fy @ y + Mx @ phi, f @ u, rtol=1e-12)  # virtual work
    np.testing.assert_allclose(Fz @ zd + Fy @ yd + Mx @ phid, f @ v, rtol=1e-12)  # power
    out = np.ones(track.n_dof)
    track.contact_load(x, [SIDES[i] for i in side], Fz, Fy, Mx, out=out)
    np.testing.assert_allclose(out, 1.0 + f, rtol=1e-14, atol=1e-15 * np.abs(f).max())  # added point by point


@pytest.mark.parametrize("branches", BRANCHES)
def test_rail_state_at_sleeper_matches_dst_sampling(values, branches):
    track = Track(values, 15, 40, timoshenko_branches=branches)
    rng = np.random.default_rng(4)
    u = rng.standard_normal(track.n_dof)
    z = track.rail_state_at(track.x_sleepers, np.zeros(15, int), u, u)[0]
    q = u[track.slices["rail_vertical_left"]]
    np.testing.assert_allclose(z, track.at_sleepers((track._amp_vertical * q)[None])[0], rtol=1e-10)


@pytest.mark.parametrize("n_modes", [7, 15, 16, 17, 40, 70])  # < N, N, N + 1, aliased
def test_sleeper_maps_against_dense_sines(values, n_modes):
    # at_sleepers is the sine matrix S_jk = sin(beta_k x_j), from_sleepers its transpose
    track = Track(values, 15, n_modes)
    S = np.sin(np.outer(track.x_sleepers, track.beta))
    rng = np.random.default_rng(6)
    Q, P = rng.standard_normal((3, n_modes)), rng.standard_normal((2, 15))
    scale = np.sqrt(n_modes)  # size of the sums of n unit terms; rounding relative to it
    np.testing.assert_allclose(track.at_sleepers(Q), Q @ S.T, rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(track.from_sleepers(P), P @ S, rtol=0, atol=1e-13 * scale)


def test_sampling_cache_compares_positions_by_value(values):
    # rail_state_at and contact_load reuse the shapes of the last positions; a changed position
    # array (even the same object changed in place) or changed sides must not reuse them
    track = Track(values, 15, 40)
    rng = np.random.default_rng(5)
    u, v = rng.standard_normal((2, track.n_dof))
    x, side = rng.uniform(0, track.length, 4), np.array([0, 1, 0, 1])
    F = rng.standard_normal((3, 4))
    for sides in (side, 1 - side, ["left", "right", "left", "right"]):
        for _ in range(2):
            fresh = Track(values, 15, 40)
            np.testing.assert_array_equal(track.rail_state_at(x, sides, u, v), fresh.rail_state_at(x, sides, u, v))
            np.testing.assert_array_equal(
                track.contact_load(x, sides, *F), Track(values, 15, 40).contact_load(x, sides, *F)
            )
            x += 0.1  # in place
    # the quick test of repeated calls (same arrays): sides changed in place, or the origin moved
    sides = side.copy()
    track.rail_state_at(x, sides, u, v)
    sides[:] = 1 - sides
    np.testing.assert_array_equal(
        track.rail_state_at(x, sides, u, v), Track(values, 15, 40).rail_state_at(x, sides, u, v)
    )
    shifted, moved = Track(values, 15, 40), Track(values, 15, 40)
    shifted.rail_state_at(x, sides, u, v)
    moved.origin = shifted.origin = 0.5
    np.testing.assert_array_equal(shifted.rail_state_at(x, sides, u, v), moved.rail_state_at(x, sides, u, v))
    with pytest.raises(ValueError, match="must lie in"):
        shifted.rail_state_at(x + shifted.length, sides, u, v)
    # the shapes by rotation against direct sines (rounding of arguments up to ~40 pi), and at
    # the production size (1440 modes: arguments up to 1440 pi, rounded to ~1e-12 in either)
    np.testing.assert_allclose(track._sines(x), np.sin(np.outer(x, track.beta)), rtol=0, atol=1e-13)
    long = Track(values, 359, 1440)
    x = rng.uniform(0, long.length, 8)
    np.testing.assert_allclose(long._sines(x), np.sin(np.outer(x, long.beta)), rtol=0, atol=3e-12)


def test_compiled_dst_is_scipy_dst_bit_for_bit():
    # the transform of the compiled track forces (rocket-fft's scipy.fft.dst in numba) is
    # scipy.fft.dst itself: the same numbers
    compiled = numba.njit(lambda x: scipy.fft.dst(x, type=1, axis=-1))
    x = np.random.default_rng(3).standard_normal((6, 119))
    np.testing.assert_array_equal(compiled(x), scipy.fft.dst(x, type=1, axis=-1))


# ---------------------------------------------------------------- receptance
N_RECEPTANCE = 40  # 24.6 m section: the ends are 12 m from the middle


@pytest.fixture(scope="module")
def positions():
    x_sleeper = 0.6 * (N_RECEPTANCE // 2 + 1)  # sleeper 21 of 40 (sleeper spacing 0.6 m)
    return x_sleeper, x_sleeper + 0.3


def test_closed_form_estimates(values):
    np.testing.assert_allclose(lumped_frequencies(values), lumped_chain(values), rtol=1e-12)
    np.testing.assert_allclose(pinned_pinned_frequency(values), pinned_pinned(values), rtol=1e-12)


def test_track_resonance_against_lumped_chain(values, positions):
    x_sleeper, _ = positions
    chain = lumped_chain(values)
    # lowest natural frequency: the longest wave (k = 1) barely adds bending stiffness
    track = Track(values, N_RECEPTANCE, 20)
    lam = scipy.linalg.eigh(
        track.stiffness_matrix().toarray(), np.diag(track.mass), eigvals_only=True, subset_by_index=[0, 0]
    )
    np.testing.assert_allclose(np.sqrt(lam[0]) / (2 * np.pi), chain[0], rtol=0.01)

    def H(f, v=values):
        return point_receptance(v, [x_sleeper], f, n_sleepers=N_RECEPTANCE)[:, 0]

    f_track = refined_extremum(H, 35.0, 70.0)
    # the damped peak lies a little below the undamped cut-on (ballast/subgrade damping)
    assert 0.95 * chain[0] < f_track < chain[0]
    # with 5 % of the damping the rail-on-pad cut-on (the second chain mode) appears as the first
    # peak above the stop band (no propagating waves between the first two branches)
    light = with_springs(values, 0.05, [k for k in values if "damping" in k])
    f_pad = refined_extremum(lambda f: H(f, light), 150.0, 215.0)
    np.testing.assert_allclose(f_pad, chain[1], rtol=0.01)  # finite-length shift ~0.2 %


def test_pinned_pinned_resonance(values, positions):
    x_sleeper, x_mid = positions
    f_pp = pinned_pinned(values)
    assert 1000.0 < f_pp < 1150.0  # Timoshenko CHN60 on 0.6 m sleepers; Euler gives 1.44 kHz
    f = np.geomspace(900, 1500, 61)
    H = point_receptance(values, [x_sleeper, x_mid], f, n_sleepers=N_RECEPTANCE)
    a_sleeper, a_mid = np.abs(H).T
    # mid-span: the peak sits at the free-rail pinned-pinned frequency (nodes at the sleepers,
    # so the pads do not move); grid step 0.8 %
    assert abs(f[np.argmax(a_mid)] / f_pp - 1) < 0.01
    # above the sleeper: no peak there, an antiresonance a little above f_pp
    i = np.argmin(a_sleeper)
    assert 0 < i < len(f) - 1 and 1.0 < f[i] / f_pp < 1.15
    assert a_mid.max() > 10 * a_sleeper[np.argmin(np.abs(f - f_pp))]

    # an Euler rail (no shear deformation, no rotatory inertia) moves it to about 1.44 kHz
    euler = dict(
        values, rail_shear_modulus=values["rail_shear_modulus"] * 1e6, rail_density=values["rail_density"] * 1e-6
    )
    beta = np.pi / values["sleeper_spacing"]
    f_euler = beta**2 * np.sqrt(rail_section(values)[0] / values["rail_mass_per_length"]) / (2 * np.pi)
    f_e = np.geomspace(1300, 1600, 31)
    a_e = np.abs(point_receptance(euler, [x_mid], f_e, n_sleepers=N_RECEPTANCE)[:, 0])
    assert abs(f_e[np.argmax(a_e)] / f_euler - 1) < 0.01  # grid step 0.7 %
    assert 1400.0 < f_euler < 1480.0


def test_resonances_converge_in_the_number_of_modes(values, positions):
    x_sleeper, x_mid = positions
    N = N_RECEPTANCE
    found = []
    for p in (2, 4):

        def H(f, x, p=p):
            return point_receptance(values, [x], f, n_sleepers=N, n_modes=p * (N + 1))[:, 0]

        found.append(
            [
                refined_extremum(lambda f: H(f, x_sleeper), 35.0, 70.0, n=15),
                refined_extremum(lambda f: H(f, x_sleeper), 130.0, 210.0, n=15),
                refined_extremum(lambda f: H(f, x_mid), 1100.0, 1160.0, n=15),
            ]
        )
    np.testing.assert_allclose(found[1], found[0], rtol=0.01)


# ---------------------------------------------------------------- lower branch against both
def test_lower_branch_static_deflection_and_receptance(values, positions):
    # The lower model is the Ritz projection of the two-branch model on the free-rail lower
    # eigenvectors, so it can only be stiffer; what it drops is the upper-branch share of the
    # rail's static flexibility (m / (E I beta^4) + m / (kappa G A beta^2) per mode), 1.2e-3 at
    # the wavelength 2 d and 6.5e-5 at 4 d: measured effect on the point deflection under a wheel
    # load 2.3e-5 (1 mode per bay) and 0.5e-4 / 1.0e-4 (2 per bay, above a sleeper / mid-span).
    N = 60
    for p, bound in ((1, 5e-5), (2, 2e-4)):  # bounds: twice the measured reduction
        both = Track(values, N, p * (N + 1))
        lower = Track(values, N, p * (N + 1), timoshenko_branches="lower")
        for x in (both.x_sleepers[N // 2], both.x_sleepers[N // 2] + 0.5 * both.d):
            w = [
                t.rail_state_at([x], [0], u, u)[0][0]
                for t in (both, lower)
                for u in [t.static_deflection([x], [0], [1e5])]
            ]
            assert 1.0 - bound < w[1] / w[0] < 1.0

    # receptance below 2 kHz, 2 modes per bay; grid refined at the sleeper antiresonance
    # (~1.2 kHz) where the relative difference is largest (measured 0.27 %, 0.21 % at 2 kHz)
    x_sleeper, x_mid = positions
    f = np.r_[np.geomspace(5.0, 2000.0, 30), np.linspace(1150.0, 1250.0, 11)]
    Hb = point_receptance(values, [x_sleeper, x_mid], f, n_sleepers=N_RECEPTANCE)
    Hl = point_receptance(values, [x_sleeper, x_mid], f, n_sleepers=N_RECEPTANCE, timoshenko_branches="lower")
    np.testing.assert_array_less(np.abs(Hl / Hb - 1), 0.005)
    assert np.all(Hl[0].real < Hb[0].real)  # quasi-static (5 Hz): the lower model is stiffer

    # the mid-span pinned-pinned peak is a lower-branch mode with nodes at the sleepers
    def peak(branches):
        def H(f):
            return point_receptance(values, [x_mid], f, n_sleepers=N_RECEPTANCE, timoshenko_branches=branches)[:, 0]

        return refined_extremum(H, 1100.0, 1160.0, n=15)

    np.testing.assert_allclose(peak("lower"), peak("both"), rtol=0.005)  # measured 5e-8


@pytest.mark.slow
def test_sleeper_antiresonance_converges_in_the_number_of_modes(values, positions):
    x_sleeper, _ = positions
    N = N_RECEPTANCE
    f = [
        refined_extremum(
            lambda f, p=p: point_receptance(values, [x_sleeper], f, n_sleepers=N, n_modes=p * (N + 1))[:, 0],
            1130.0,
            1300.0,
            kind="min",
            n=41,
        )
        for p in (4, 8)
    ]
    np.testing.assert_allclose(f[1], f[0], rtol=0.01)


def test_end_margin_leaves_the_receptance_unchanged(values):
    # a point 20.4 m from both ends against a point 30.6 m from both ends; the undamped
    # pinned-pinned mode (its modal amplitude falls as 1/L) is excluded within +-2 %
    margin_short, margin_long = 0.6 * 34, 0.6 * 51
    assert margin_short >= 20.0  # the default end_margin of required_length
    f_pp = pinned_pinned(values)
    f = np.r_[np.geomspace(10, 3000, 25), np.linspace(1000, 1300, 13)]
    f = f[np.abs(f / f_pp - 1) > 0.02]
    Ha = point_receptance(values, [margin_short, margin_short + 0.3], f, n_sleepers=66)
    Hb = point_receptance(values, [margin_long, margin_long + 0.3], f, n_sleepers=101)
    np.testing.assert_array_less(np.abs(Ha / Hb - 1), 0.01)


def test_required_length():
    L = required_length(500 / 3.6, 1.2, 20.0)
    np.testing.assert_allclose(L, 500 / 3.6 * 1.2 + 20.0 + 40.0)

    def five_smooth(m):
        for p in (2, 3, 5):
            while m % p == 0:
                m //= p
        return m == 1

    for length in (L, 201.0, 202.2, 36.0):  # 202.2 m: 337 bays, prime
        N = n_sleepers_for_length(length, 0.6)
        assert (N + 1) * 0.6 >= length and five_smooth(N + 1)  # a fast DST-I of the sleeper sums
        shorter = [m for m in range(1, N + 1) if m * 0.6 >= length and five_smooth(m)]
        assert not shorter, f"{length} m: {shorter[0]} bays would do"
        assert (N + 1) * 0.6 < 1.1 * length + 0.6
    with pytest.raises(ValueError, match="speed"):
        required_length(0.0, 1.2, 20.0)


# ---------------------------------------------------------------- bad input
def test_bad_input_is_named(values):
    with pytest.raises(ParameterError, match="ballast_mass"):
        Track({k: v for k, v in values.items() if k != "ballast_mass"}, 10, 11)
    with pytest.raises(ParameterError, match="rail_area"):
        Track(dict(values, rail_area=-1.0), 10, 11)
    with pytest.raises(ValueError, match="n_modes"):
        Track(values, 10, 0)
    with pytest.raises(ValueError, match="timoshenko_branches"):
        Track(values, 10, 11, timoshenko_branches="upper")
    track = Track(values, 10, 11)
    with pytest.raises(ValueError, match="side"):
        track.rail_state_at([1.0], ["middle"], np.zeros(track.n_dof), np.zeros(track.n_dof))
    with pytest.raises(ValueError, match="contact positions"):
        track.contact_load([track.length + 1.0], [0], [1.0], [0.0], [0.0])
    with pytest.raises(ValueError, match="contact positions"):
        track.contact_load([np.nan], [0], [1.0], [0.0], [0.0])


# ---------------------------------------------------------------- pipeline scripts
def test_receptance_scripts_write_described_outputs(tmp_path):
    import xarray as xr

    from tests.scripts import load_script

    compute = load_script("compute_track_receptance").main
    plot = load_script("plot_track_receptance").main

    from tests.conftest import PARAMETERS

    settings = {"n_sleepers": 20, "modes_per_bay": 2, "f_min": 10.0, "f_max": 3000.0, "n_frequency": 60}
    nc = tmp_path / "receptance.nc"
    compute({"track": PARAMETERS / "track_zhai2004.yaml"}, nc, settings, tmp_path / "c.log")
    png = tmp_path / "track_receptance.png"
    plot(nc, png, tmp_path / "p.log")
    assert png.is_file() and png.with_suffix(".pdf").is_file() and png.with_suffix(".nc").is_file()
    with xr.open_dataset(nc) as ds:
        for name, var in ds.variables.items():
            if name != "position":
                assert "units" in var.attrs and (name in ds.coords or "long_name" in var.attrs), name
        assert ds.attrs["config_sha256"] and "zhai2004" in ds.attrs["references"]
        assert list(ds.position.values) == ["above_sleeper", "mid_span"]
        # the grid resonances lie near their closed-form estimates (grid step 10 %)
        assert abs(float(ds.pinned_pinned_frequency) / float(ds.free_rail_pinned_pinned_frequency) - 1) < 0.1
        assert abs(float(ds.track_resonance_frequency) / float(ds.lumped_frequency[0]) - 1) < 0.15


def test_lateral_point_mass_is_the_rail_head_inertia_under_a_point_force(values):
    # A unit lateral force on the rail head (h above the axis, so with the moment h about the
    # axis) accelerates the head by sum_k phi_k(x)^2 over the lateral and roll modes; averaged
    # along the rail its inverse is Track.lateral_point_mass (sin^2 averaged to 1/2), to 1 %.
    from dynamics.track import Track

    h = values.get("rail_centroid_below_head", 0.095)
    track = Track(values, 40, 4 * 41, timoshenko_branches="lower")
    x = np.linspace(5.0, track.length - 5.0, 2001)
    response = []
    for xi in x:
        f = track.contact_load([xi], [0], [0.0], [1.0], [h])
        a = f / track.mass
        _, y, phi, _, _, _ = track.rail_state_at([xi], [0], a, np.zeros_like(a))
        response.append(y[0] + h * phi[0])
    assert 1.0 / np.mean(response) == pytest.approx(track.lateral_point_mass(h), rel=0.01)


@pytest.mark.parametrize("branches", ["lower", "both"])
def test_point_inverse_mass_is_the_response_to_unit_point_loads(values, branches):
    # G[q, p, p'] is the acceleration of field q (z, y, phi) at point p under a unit load of that
    # field at p' (contact_load, then rail_state_at of M^-1 f): two points per rail, none across
    from dynamics.track import Track

    track = Track(values, 40, 4 * 41, timoshenko_branches=branches)
    x, side = np.array([3.1, 5.65, 3.1, 11.0]), np.array([0, 0, 1, 1])
    G = track.point_inverse_mass(x, side)
    for q in range(3):
        for p in range(x.size):
            loads = np.zeros((3, x.size))
            loads[q, p] = 1.0
            a = track.contact_load(x, side, *loads) / track.mass
            response = track.rail_state_at(x, side, a, np.zeros_like(a))[q]
            np.testing.assert_allclose(G[q, :, p], response, rtol=1e-12, atol=1e-14 * np.abs(response).max())
    assert np.all(G[:, :2, 2:] == 0.0) and np.all(G[:, 2:, :2] == 0.0)
    np.testing.assert_array_equal(G, np.swapaxes(G, 1, 2))
