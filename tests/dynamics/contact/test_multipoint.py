"""Tests of dynamics.contact.multipoint: the online multi-point contact of S1002 on UIC60 1:40.

References: the spline-exact search of every gap minimum (:func:`wheel_rail_contacts`) with
Hertz from the general modules on its patches, the tabulated single-point model
(:class:`WheelRailContact`) at its nodes, and the continuity of the loads where the contact
passes from one part of the wheel to another.
"""

import numpy as np
import pytest
import scipy.optimize
import yaml

from dynamics.contact import creep, normal
from dynamics.contact.geometry import _gap_minima, rail_placement, wheel_rail_contact, wheel_rail_contacts
from dynamics.contact.model import WheelRailContact
from dynamics.contact.multipoint import CURVATURE_RATIO_LIMIT, MultiPointContact
from dynamics.contact.profiles import Profile, load_profile
from parameters import load_parameter_set
from tests.conftest import PARAMETERS, PROFILES, REPOSITORY


@pytest.fixture(scope="module")
def setup():
    """Profiles, contact values, the rail placement, the centred eta0 and the ranges of the pipeline's table."""
    c = load_parameter_set(PARAMETERS / "contact_s1002_uic60.yaml").values
    table = yaml.safe_load((REPOSITORY / "workflow/config/config.yaml").read_text())["dynamics"]["contact_table"]
    wheel, rail = load_profile(PROFILES / "MBench_S1002_v3.prw"), load_profile(PROFILES / "MBench_UIC60_v3.prr")
    rail_y, rail_z = rail_placement(rail, gauge=c["gauge"], gauge_height=c["gauge_height"], rail_cant=c["rail_cant"])
    eta0 = 0.5 * c["back_to_back"] - wheel.back_face_y - rail_y
    ranges = dict(
        lateral_range=(eta0 - table["lateral_half_range"], eta0 + table["lateral_half_range"]),
        roll_range=(-table["roll_half_range"], table["roll_half_range"]),
    )
    material = {k: c[k] for k in ("youngs_modulus", "poisson_ratio", "friction_coefficient")}
    return dict(
        wheel=wheel, rail=rail, r0=c["nominal_rolling_radius"], rail_pose=(rail_y, rail_z), eta0=eta0,
        ranges=ranges, material=material,
    )  # fmt: skip


@pytest.fixture(scope="module")
def contact(setup):
    s = setup
    return MultiPointContact.build(s["wheel"], s["rail"], nominal_radius=s["r0"], **s["ranges"], **s["material"])


def _shared(gap, barrier, level=0.0):
    """Patch interpenetrations of minima ``gap`` with ``barrier`` between neighbours, cut at ``level``.

    Top-down: the barriers at or above the level separate independent runs; in a run the highest
    barrier b splits it into two sets, each solved up to b, and the run is then raised from b to
    the level, the rise shared in proportion to the squares of the shares held (module docstring).
    """
    gap, barrier = np.asarray(gap, float), np.asarray(barrier, float)
    separate = [j for j in range(gap.size - 1) if not barrier[j] < level]
    if separate:
        edges = [-1, *separate, gap.size - 1]
        return np.concatenate(
            [_shared(gap[a + 1 : b + 1], barrier[a + 1 : b], level) for a, b in zip(edges, edges[1:])]
        )
    if gap.size == 1:
        return np.array([max(level - gap[0], 0.0)])
    j = int(np.argmax(barrier))
    held = np.concatenate(
        [_shared(gap[: j + 1], barrier[:j], barrier[j]), _shared(gap[j + 1 :], barrier[j + 1 :], barrier[j])]
    )
    weight = held**2 / np.sum(held**2) if np.any(held > 0) else np.full(held.size, 1.0 / held.size)
    return held + (level - barrier[j]) * weight


def _hertz(A, B, gamma_r, p, material):
    """Normal force [N] K p^1.5 with K = C_H(A, B) cos(gamma_r)^1.5 from the general module."""
    return (
        normal.hertz_constant(A, B, material["youngs_modulus"], material["poisson_ratio"])
        * np.cos(gamma_r) ** 1.5
        * p**1.5
    )


def _hertz_factor(N, p):
    """K = N / p^1.5 of loaded patches, 0 for the others."""
    return np.divide(N, p**1.5, out=np.zeros_like(N), where=p > 0)


def _reference_loads(patches, rail_roll, material):
    """Per-patch normal forces (poses, slots) of the reference patches: shared interpenetration, general Hertz."""
    separation = patches.separation.reshape(-1, patches.separation.shape[-1])
    N = np.zeros(separation.shape)
    gamma = (patches.contact_angle - np.asarray(rail_roll)[..., None]).reshape(separation.shape)
    A, B = patches.A.reshape(separation.shape), patches.B.reshape(separation.shape)
    for i, row in enumerate(separation):
        n = np.isfinite(row).sum()
        p = _shared(row[:n], patches.barrier.reshape(separation.shape[0], -1)[i, : n - 1])
        N[i, :n] = _hertz(A[i, :n], B[i, :n], gamma[i, :n], p, material)
    return N


def _placed(setup, eta, roll, interpenetration, rail=(0.0, 0.0, 0.0)):
    """Side-frame pose (wheel lateral, vertical, roll, rail lateral, vertical, roll) of wheels at relative
    ``eta`` [m] and ``roll`` [rad] pressed ``interpenetration`` [m] into a rail displaced by ``rail``."""
    s = setup
    deepest = wheel_rail_contact(s["wheel"], s["rail"], eta, s["r0"], roll, nominal_radius=s["r0"]).separation
    zeta = s["r0"] - deepest - interpenetration
    ry, rz, rr = (np.asarray(v, float) + o for v, o in zip(rail, (*s["rail_pose"], 0.0)))
    c, sn = np.cos(rr), np.sin(rr)
    return ry + c * eta - sn * zeta, rz + sn * eta + c * zeta, roll + rr, ry, rz, rr


def _largest_patch_change(position, load, reach=5e-4):
    """Largest change of one patch's load between neighbouring samples of a sweep, [N].

    Patches are followed by their position on the wheel (nearest within ``reach`` [m]); one
    without a partner at the neighbouring sample appears or vanishes with its whole load.
    """
    largest = 0.0
    for k in range(len(load) - 1):
        for this, other in ((k, k + 1), (k + 1, k)):
            for p, N in zip(position[this], load[this]):
                if not np.isfinite(p):
                    continue
                distance = np.abs(position[other] - p)
                partner = np.nanargmin(distance) if np.any(distance <= reach) else None
                largest = max(largest, abs(N - (load[other][partner] if partner is not None else 0.0)))
    return largest


def _random_poses(s, rng, n):
    """``n`` poses over eta0 +- 10 mm, +- 3 mrad relative roll, a displaced and rolled rail, the
    deepest point 20-100 um into the rail (:func:`_placed`)."""
    eta, roll = s["eta0"] + rng.uniform(-0.010, 0.010, n), rng.uniform(-0.003, 0.003, n)
    rail = rng.uniform(-2e-3, 2e-3, n), rng.uniform(-1e-3, 1e-3, n), rng.uniform(-3e-3, 3e-3, n)
    return _placed(s, eta, roll, rng.uniform(20e-6, 100e-6, n), rail)


def test_random_poses_agree_with_the_exact_search(setup, contact):
    # 1000 poses over eta0 +- 10 mm, +- 3 mrad relative roll, a displaced and rolled rail, the
    # deepest point 20-100 um into the rail; reference: the spline-exact search of every minimum
    # with Hertz from the general modules. Measured: relative error of the total normal force
    # median 7.4e-10, 99 % 1.2e-7, largest 4.4e-5, the 99 % mostly the reference's own position
    # error (test_patches_lie_at_the_stationary_points_of_the_spline_gap) at poses where the
    # curvature changes fast along the wheel (acceptance: 1 % at 99 % of the poses, none
    # above 5 %); the largest at a pose where a dip a fraction of a micrometre deep has just
    # formed at the flange, which the search sees a little differently. Loaded-patch counts
    # (patches carrying more than 1 % of the load) agree at every pose.
    s = setup
    pose = _random_poses(s, np.random.default_rng(2), 1000)
    reference = wheel_rail_contacts(s["wheel"], s["rail"], *pose, nominal_radius=s["r0"])
    want = _reference_loads(reference, pose[5], s["material"])
    state = contact.evaluate(*pose)
    got = state["normal_force"]
    error = np.abs(got.sum(-1) / want.sum(-1) - 1.0)
    stats = f"median {np.median(error):.2g}, 99 % {np.quantile(error, 0.99):.2g}, largest {error.max():.2g}"
    assert np.quantile(error, 0.99) < 1e-6 and error.max() < 1e-3, stats
    loaded_want = (want > 0.01 * want.sum(-1, keepdims=True)).sum(-1)
    loaded_got = (got > 0.01 * got.sum(-1, keepdims=True)).sum(-1)
    np.testing.assert_array_equal(loaded_got, loaded_want)
    assert np.count_nonzero(loaded_want == 2) > 30  # two-point contacts covered (48)
    # the loaded patches themselves: position, geometry and load
    loaded = want > 0.01 * want.sum(-1, keepdims=True)
    kernel_slot = np.argmin(
        np.abs(state["wheel_contact_y"][:, None, :] - np.nan_to_num(reference.wheel_contact_y)[:, :, None]), axis=-1
    )
    for name, tolerance in (("wheel_contact_y", 1e-6), ("rail_contact_y", 1e-6), ("contact_angle", 1e-5)):
        mine = np.take_along_axis(state[name], kernel_slot, axis=-1)
        np.testing.assert_allclose(mine[loaded], getattr(reference, name)[loaded], rtol=0, atol=tolerance, err_msg=name)
    mine = np.take_along_axis(got, kernel_slot, axis=-1)
    np.testing.assert_allclose(mine[loaded], want[loaded], rtol=1e-3)


def _gap_slope(wheel, rail, r0, rel_y, rel_roll):
    """The slope of the splines' gap of a wheel at ``rel_y``, ``rel_roll`` relative to its rail,
    ``g'(s) = sin + cos h' - z_r'(u) (cos - sin h')`` with ``u = rel_y + cos s - sin (h - r0)``."""
    c, sn = np.cos(rel_roll), np.sin(rel_roll)

    def slope(y):
        h = wheel.slope(y)
        return sn + c * h - rail.slope(rel_y + c * y - sn * (wheel.height(y) - r0)) * (c - sn * h)

    return slope


def test_patches_lie_at_the_stationary_points_of_the_spline_gap(setup, contact):
    # the loaded patches' wheel points against the roots of the slope of the splines' gap, by
    # Brent's method to 1e-16 m. Measured: largest distance 4.5e-11 m, 99 % 2.1e-12 m (the
    # sampled parabolic refinement of the reference search: 2.7e-10 m, 99 % 9.9e-11 m)
    s = setup
    n = 300
    pose = [np.broadcast_to(np.asarray(p, float), (n,)) for p in _random_poses(s, np.random.default_rng(7), n)]
    state = contact.evaluate(*pose)
    load = state["normal_force"]
    distance = []
    for i, m in zip(*np.nonzero(load > 0.01 * load.sum(-1, keepdims=True))):
        c, sn = np.cos(pose[5][i]), np.sin(pose[5][i])
        rel_y = (pose[0][i] - pose[3][i]) * c + (pose[1][i] - pose[4][i]) * sn
        slope = _gap_slope(s["wheel"], s["rail"], s["r0"], rel_y, pose[2][i] - pose[5][i])
        found = state["wheel_contact_y"][i, m]
        distance.append(abs(found - scipy.optimize.brentq(slope, found - 3e-6, found + 3e-6, xtol=1e-16)))
    distance = np.array(distance)
    assert distance.size > 250
    assert distance.max() < 1e-10 and np.quantile(distance, 0.99) < 1e-11, (distance.max(), np.quantile(distance, 0.99))


@pytest.fixture(scope="module")
def table(setup):
    """The single-point model on the pipeline's ranges, nodes every 0.5 mm and 5 mrad."""
    s = setup
    return WheelRailContact.build(
        s["wheel"], s["rail"], nominal_radius=s["r0"], **s["ranges"], n_lateral=49, n_roll=5, **s["material"]
    )


def test_single_patch_poses_agree_with_the_table_at_its_nodes(setup, contact, table):
    # at its nodes the table holds the exact search and the general modules' factors; over the
    # whole range (tread, flange root, flange), 10-100 um, with and without a series compliance.
    # Measured: contact positions within 2.5e-10 m, separation 5.5e-13 m; normal force, a, b,
    # f_ij within 3.4e-7 (relative) except at one flange node: normal force 4.4e-7, b 1.1e-6,
    # f33 2.5e-6. There the table's parabolic search lies 2.4e-10 m from the spline gap's
    # stationary point (the kernel 1.8e-11 m) and the curvature changes fast along the wheel.
    s = setup
    eta, roll = (g.ravel() for g in np.meshgrid(table.table.lateral, table.table.roll, indexing="ij"))
    rng = np.random.default_rng(4)
    pose = _placed(s, eta, roll, rng.uniform(10e-6, 100e-6, eta.size), (0.0, 0.0, rng.uniform(-2e-3, 2e-3, eta.size)))
    for compliance in (None, 3.0e-10):
        state, want = contact.evaluate(*pose, compliance=compliance), table.evaluate(*pose, compliance=compliance)
        single = np.isfinite(state["separation"]).sum(-1) == 1
        assert single.mean() > 0.9
        for name in ("wheel_contact_y", "rail_contact_y"):
            np.testing.assert_allclose(state[name][single, 0], want[name][single], rtol=0, atol=1e-9, err_msg=name)
        np.testing.assert_allclose(state["separation"][single, 0], want["separation"][single], rtol=0, atol=1e-11)
        for name in ("normal_force", "a", "b", "f11", "f22", "f23", "f33"):
            deviation = np.abs(state[name][single, 0] / want[name][single] - 1.0)
            assert np.sort(deviation)[-2] < 5e-7 and deviation.max() < 5e-6, (name, np.sort(deviation)[-2:])
        assert np.all(state["normal_force"][single, 1:] == 0.0)


def test_series_compliance_shares_the_total_vertical_load(setup, contact, table):
    # W = sum_j cos(gamma_r,j) N_j with each patch's interpenetration that of the gap raised by
    # c W (the rail lowered under the wheel's total vertical load); one patch at a table node:
    # the single-point law, to 1e-9
    s = setup
    c = 3.0e-10
    eta = np.r_[table.table.lateral[20], s["eta0"] + np.array([0.0, 0.0002, 0.0050, 0.0051])]  # node: one patch
    pose = _placed(s, eta, np.zeros(eta.size), np.full(eta.size, 60e-6))
    stiff, soft = contact.evaluate(*pose), contact.evaluate(*pose, compliance=c)
    np.testing.assert_allclose(
        soft["normal_force"][0, 0], table.evaluate(*pose, compliance=c)["normal_force"][0], rtol=1e-9
    )
    reference = wheel_rail_contacts(s["wheel"], s["rail"], *pose, nominal_radius=s["r0"])
    loaded = stiff["normal_force"] > 0
    assert np.count_nonzero(loaded.sum(-1) == 2) >= 2  # joined and separate two-point contacts
    gamma = stiff["contact_angle"] - np.broadcast_to(pose[5], eta.shape)[:, None]
    for i in range(eta.size):
        n = np.isfinite(soft["separation"][i]).sum()
        gap, barrier = stiff["separation"][i, :n], reference.barrier[i, : n - 1]
        K = _hertz_factor(stiff["normal_force"][i, :n], _shared(gap, barrier))
        W = np.sum(np.cos(gamma[i, :n]) * soft["normal_force"][i, :n])
        want = K * _shared(gap + c * W, barrier + c * W) ** 1.5
        np.testing.assert_allclose(soft["normal_force"][i, :n], want, rtol=1e-9, atol=1e-9 * W)
    assert np.all(soft["normal_force"].sum(-1) < stiff["normal_force"].sum(-1))


def _sweep(setup, contact, lateral, height):
    """Side-frame poses, kernel state, reference patches and their loads along a sweep of the
    relative lateral position ``lateral`` [m] at a fixed ``height`` of the wheel, zero roll."""
    s = setup
    pose = (s["rail_pose"][0] + lateral, height, 0.0, *s["rail_pose"], 0.0)
    reference = wheel_rail_contacts(s["wheel"], s["rail"], *pose, nominal_radius=s["r0"])
    return pose, contact.evaluate(*pose), reference, _reference_loads(reference, 0.0, s["material"])


def _continuity(setup, contact, lateral, height, state):
    """Largest change of the total load and of one patch's load between neighbouring samples of a
    sweep [N], and the largest change of the total over the half steps of the step where it
    changes most (below 0.7 of the latter where the total is continuous, about as large at a jump)."""
    load = state["normal_force"]
    step = np.abs(np.diff(load.sum(-1)))
    k = int(np.argmax(step))
    halves = _sweep(setup, contact, np.linspace(lateral[k], lateral[k + 1], 3), height)[1]["normal_force"]
    position = np.where(np.isfinite(state["separation"]), state["wheel_contact_y"], np.nan)
    return step[k], _largest_patch_change(position, load), np.abs(np.diff(halves.sum(-1))).max()


@pytest.mark.parametrize(
    "first, last, step, depth",
    [(0.0046, 0.0054, 2e-6, 30e-6), (0.00660, 0.00662, 5e-7, 30e-6)],
    ids=["tread-flange root", "flange root-flange"],
)
def test_tread_to_flange_the_load_passes_without_a_jump(setup, contact, first, last, step, depth):
    # The wheel moved towards the field side of its rail (+eta: the flange approaches the gauge
    # face) at fixed height: the contact passes from the tread (s = -16 ... -20 mm) to the
    # flange root (-28 mm) between 4.6 and 5.6 mm, and from the flange root (-34 mm, conformal:
    # B down to 0.3 m-1) to the flange (-38.3 mm, 69 deg) between 6.606 and 6.614 mm. Two
    # loaded patches where the reference has them, and loads that move continuously: the
    # largest change between neighbouring samples halves with the step (measured 0.50, 0.52).
    # Measured largest changes, of the total / of one patch, as fractions of the largest total:
    # 0.47 % / 0.52 % per 2 um from the tread; 16 % / 23 % per 0.5 um at the flange root, where
    # the conformal patch (C_H large as B -> 0) hands its share of the interpenetration to the
    # deepening flange minimum within 5 um.
    s = setup
    lateral = s["eta0"] + np.arange(first, last, step)
    height = _placed(s, lateral[0], 0.0, depth)[1]
    pose, state, reference, want = _sweep(setup, contact, lateral, height)
    load = state["normal_force"]
    # totals as the reference's (measured: 2e-9 and 8e-5, the latter where a dip a fraction of a
    # micrometre deep forms at the flange)
    np.testing.assert_allclose(load.sum(-1), want.sum(-1), rtol=1e-3)
    both = lambda N: (N > 0.01 * N.sum(-1, keepdims=True)).sum(-1) == 2  # noqa: E731
    assert both(load).sum() >= 5 and np.mean(both(load) == both(want)) > 0.95
    total_change, patch_change, half_change = _continuity(setup, contact, lateral, height, state)
    assert half_change < 0.7 * total_change
    bound = {0.0046: 0.01, 0.00660: 0.3}[first]
    assert total_change < bound * load.sum(-1).max() and patch_change < bound * load.sum(-1).max()


def test_centred_jump_two_patches_where_the_table_blends(setup, contact):
    # Near the centred wheel the global minimum jumps from the tread at s = +2 mm to s = -8 mm
    # (at eta0 + 0.2 mm, zero roll, 50 um). The pipeline's table (nodes every 0.05 mm) blends
    # the two contact points inside the cell of the jump, through points of the wheel that
    # touch nothing; the kernel has both patches there, with loads that move continuously.
    s = setup
    lateral = s["eta0"] + np.arange(-0.0003, 0.0007, 2e-6)
    local = WheelRailContact.build(
        s["wheel"], s["rail"], nominal_radius=s["r0"], lateral_range=(s["eta0"] - 0.0005, s["eta0"] + 0.001),
        roll_range=(-0.01, 0.01), n_lateral=31, n_roll=3, **s["material"],
    )  # fmt: skip
    height = _placed(s, lateral[0], 0.0, 50e-6)[1]
    pose, state, reference, want = _sweep(setup, contact, lateral, height)
    blended = local.evaluate(*pose)["wheel_contact_y"]
    load = state["normal_force"]
    loaded = load > 0.01 * load.sum(-1, keepdims=True)
    two = loaded.sum(-1) == 2
    assert two.sum() > 100
    # the table's contact point lies more than 1 mm from every patch of the exact search there
    distance = np.nanmin(np.abs(blended[:, None] - reference.wheel_contact_y), axis=-1)
    assert distance.max() > 3e-3 and np.count_nonzero(distance > 1e-3) >= 3
    position = np.where(loaded, state["wheel_contact_y"], np.nan)
    assert np.nanmax(position[two]) > 1e-3 and np.nanmin(position[two]) < -7e-3
    np.testing.assert_allclose(load.sum(-1), want.sum(-1), rtol=1e-6)
    # measured: the total changes by at most 0.36 % of its largest value between samples 2 um
    # apart, one patch's load by 0.86 %; halving the step halves it (0.50)
    total_change, patch_change, half_change = _continuity(setup, contact, lateral, height, state)
    assert half_change < 0.7 * total_change
    assert total_change < 0.005 * load.sum(-1).max() and patch_change < 0.01 * load.sum(-1).max()


_GEOMETRY = ("wheel_contact_y", "rail_contact_y", "rolling_radius", "contact_angle", "A", "B")


def test_vertical_shift_and_rigid_rotation(setup, contact):
    # a shift of the wheel along the rail's vertical changes the separations by the shift and
    # nothing else of the geometry; turning wheel and rail together (positions rotated about the
    # side-frame origin, both rolls increased by the angle) changes only the side-frame contact
    # angle, by the angle. Agreement to the rounding of the refined minima, whose gap is flat:
    # 1e-9 m on the wheel, and the curvature there (B to 1e-5 at the flange, where the wheel's
    # curvature changes by 3e5 m-1 per m)
    s = setup
    rng = np.random.default_rng(8)
    n = 60
    eta = s["eta0"] + np.r_[rng.uniform(-0.008, 0.008, n - 3), 0.0002, 0.0050, 0.00661]  # two-point contacts too
    rail = (0.0, 0.0, rng.uniform(-3e-3, 3e-3, n))
    pose = _placed(s, eta, rng.uniform(-3e-3, 3e-3, n), rng.uniform(20e-6, 80e-6, n), rail)
    state = contact.evaluate(*pose)
    shift = rng.uniform(-3e-5, 3e-5, n)
    lifted = contact.evaluate(pose[0] - shift * np.sin(pose[5]), pose[1] + shift * np.cos(pose[5]), *pose[2:])
    _same_patches(lifted, state)
    np.testing.assert_allclose(lifted["separation"], state["separation"] + shift[:, None], rtol=0, atol=1e-15)
    reference = wheel_rail_contacts(s["wheel"], s["rail"], *pose, nominal_radius=s["r0"])
    for i in range(n):  # the loads follow: the same Hertz factor, the interpenetrations shared anew
        k = np.isfinite(state["separation"][i]).sum()
        gap, barrier = state["separation"][i, :k], reference.barrier[i, : k - 1]
        K = _hertz_factor(state["normal_force"][i, :k], _shared(gap, barrier))
        want = K * _shared(gap + shift[i], barrier + shift[i]) ** 1.5
        np.testing.assert_allclose(lifted["normal_force"][i, :k], want, rtol=1e-4, atol=1e-6)
    angle = rng.uniform(-0.05, 0.05, n)
    c, sn = np.cos(angle), np.sin(angle)
    turned = contact.evaluate(
        c * pose[0] - sn * pose[1], sn * pose[0] + c * pose[1], pose[2] + angle,
        c * pose[3] - sn * pose[4], sn * pose[3] + c * pose[4], pose[5] + angle,
    )  # fmt: skip
    turned["contact_angle"] = turned["contact_angle"] - angle[:, None]
    _same_patches(turned, state)
    np.testing.assert_allclose(turned["separation"], state["separation"], rtol=0, atol=1e-15)
    for name in ("normal_force", "a", "b", "f11", "f22", "f23", "f33"):
        np.testing.assert_allclose(turned[name], state[name], rtol=1e-4, atol=1e-12, err_msg=name)


def _same_patches(state, other):
    """Assert the same patch geometry in two states, to the rounding of the refined minima."""
    for name, atol, rtol in (
        ("wheel_contact_y", 1e-9, 0.0),
        ("rail_contact_y", 1e-9, 0.0),
        ("rolling_radius", 1e-10, 0.0),
        ("contact_angle", 1e-8, 0.0),
        ("A", 0.0, 1e-8),
        ("B", 0.0, 1e-4),
    ):
        np.testing.assert_allclose(state[name], other[name], rtol=rtol, atol=atol, err_msg=name)


def test_slots_shapes_and_creep_forces(setup, contact, table):
    s = setup
    eta = s["eta0"] + np.array([[-0.004, 0.0002], [0.0050, 0.007], [0.0, 0.003], [-0.009, 0.0066]])
    pose = _placed(s, eta, 1e-3, 50e-6)
    pose = (pose[0], pose[1] + np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [2e-4, 0.0]]), *pose[2:])  # one lifted
    state = contact.evaluate(*pose)
    assert list(state) == list(table.evaluate(*(p[0, 0] if np.ndim(p) else p for p in pose)))
    assert all(v.shape == (4, 2, contact.max_patches) for v in state.values())
    used = np.isfinite(state["separation"])
    deepest = np.argmin(state["separation"], axis=-1)[..., None]
    for name in _GEOMETRY:  # unused slots: the deepest patch's geometry, no load
        copied = np.broadcast_to(np.take_along_axis(state[name], deepest, axis=-1), used.shape)
        np.testing.assert_array_equal(state[name][~used], copied[~used])
    for name in ("a", "b", "f11", "f22", "f23", "f33", "normal_force", "friction_limit"):
        assert np.all(state[name][~used] == 0.0) and np.all(state[name][used] >= 0.0)
    assert all(np.all(np.diff(y[u]) > 0) for y, u in zip(state["wheel_contact_y"].reshape(8, -1), used.reshape(8, -1)))
    assert np.all(used[..., :-1] | ~used[..., 1:])  # patches first, then the unused slots
    lifted = state["separation"][3, 0]
    assert np.all(lifted[np.isfinite(lifted)] > 0) and np.all(state["normal_force"][3, 0] == 0.0)
    one = contact.evaluate(*(p[1, 1] if np.ndim(p) else p for p in pose))
    for name, value in one.items():  # one wheel alone gives the numbers it gets among eight
        assert value.shape == (contact.max_patches,)
        np.testing.assert_array_equal(value, state[name][1, 1], err_msg=name)
    # creep forces per patch: the Shen-Hedrick-Elkins law of the creep module on the Hertz ellipse
    rng = np.random.default_rng(9)
    xi = rng.standard_normal((3, *used.shape)) * [[[[1e-3]]], [[[1e-3]]], [[[0.1]]]]
    forces = contact.creep_forces(state, *xi)
    G, nu, mu = contact.shear_modulus, contact.poisson_ratio, contact.friction_coefficient
    N, a, b = (np.where(used, state[k], 0.0) for k in ("normal_force", "a", "b"))
    want = creep.creep_forces(*xi, N, a, b, G=G, nu=nu, mu=mu, spin_moment=contact.spin_moment)
    for got, expected in zip(forces, want):
        assert got.shape == used.shape
        np.testing.assert_allclose(got, expected, rtol=1e-6, atol=1e-9)
    assert np.all(forces[0][N == 0] == 0.0)


def test_non_positive_curvature_sum_is_clamped_and_counted(setup):
    # A cone resting on the edges of a concave rail head (R 300 mm bowl): the gap's minima lie at
    # the ends of the rail, where B = 0.5 (0 - 1/R) < 0 is no Hertz contact; B/A is clamped to
    # 1/CURVATURE_RATIO_LIMIT and counted, and the patch carries the Hertz load of the clamped
    # sums. (On S1002/UIC60 every minimum has B > 0.06 m-1 in the ranges: at a minimum of a smooth
    # gap B >= 0, and the merge drops the vanishing ones, whose B tends to 0.)
    y = np.linspace(-0.069, 0.060, 400)
    cone = Profile.from_points(y, y / 40.0, kind="wheel", name="cone 1:40")
    y = np.linspace(-0.030, 0.030, 241)
    bowl = Profile.from_points(y, y**2 / 0.6, kind="rail", name="bowl R300")
    material, r0 = setup["material"], setup["r0"]
    contact = MultiPointContact.build(
        cone, bowl, nominal_radius=r0, lateral_range=(-0.004, 0.004), roll_range=(-0.002, 0.002), **material
    )
    deepest = wheel_rail_contact(cone, bowl, 0.0, r0, nominal_radius=r0).separation
    state = contact.evaluate(0.0, r0 - deepest - 50e-6, 0.0, 0.0, 0.0, 0.0)
    used = np.isfinite(state["separation"])
    assert used.sum() == 2 and contact.clamped_curvatures == 2
    # the same pose again: the kept patches, a new array, the clamped ones counted again
    again = contact.evaluate(0.0, r0 - deepest - 50e-6, 0.0, 0.0, 0.0, 0.0)
    assert contact.clamped_curvatures == 4
    assert all(np.array_equal(again[k], state[k]) and again[k] is not state[k] for k in state)
    assert all(np.all(np.isfinite(v)) for v in state.values() if v is not state["separation"])
    np.testing.assert_allclose(state["B"][used], state["A"][used] / CURVATURE_RATIO_LIMIT, rtol=1e-12)
    loaded = state["normal_force"] > 0
    assert loaded.sum() == 1
    p = -state["separation"][loaded]
    np.testing.assert_allclose(
        state["normal_force"][loaded],
        _hertz(state["A"][loaded], state["B"][loaded], state["contact_angle"][loaded], p, material),
        rtol=1e-9,
    )


def test_bad_input_is_refused(setup, contact):
    s = setup
    rail_y, rail_z = s["rail_pose"]
    y = np.full(8, s["eta0"] + rail_y)
    with pytest.raises(ValueError, match="^contact table: relative lateral position"):
        contact.evaluate(y + np.r_[np.zeros(7), 0.013], s["r0"], 0.0, rail_y, rail_z, 0.0)
    with pytest.raises(ValueError, match="^contact table: relative roll"):
        contact.evaluate(y, s["r0"], 0.0, rail_y, rail_z, np.r_[np.zeros(7), 0.011])
    for bad in range(6):  # every pose argument reaches the check, NaN included
        pose = [y, s["r0"], 0.0, rail_y, rail_z, 0.0]
        pose[bad] = np.r_[np.zeros(7), np.nan] + pose[bad]
        with pytest.raises(ValueError, match="^contact table: .*not finite"):
            contact.evaluate(*pose)
    build = dict(nominal_radius=s["r0"], **s["ranges"], **s["material"])
    for change, name in (
        (dict(youngs_modulus=-1.0), "youngs_modulus"),
        (dict(poisson_ratio=0.5), "poisson_ratio"),
        (dict(friction_coefficient=0.0), "friction_coefficient"),
        (dict(max_patches=0), "max_patches"),
        (dict(lateral_range=(0.01, -0.01)), "lateral_range"),
        (dict(merge_tolerance=-1e-7), "merge_tolerance"),
    ):
        with pytest.raises(ValueError, match=name):
            MultiPointContact.build(s["wheel"], s["rail"], **{**build, **change})


def test_reference_search_keeps_every_minimum(setup):
    # the deepest patch is the single-point search's contact; a second minimum where the gap has
    # one, with the barrier between them; a spurious minimum (barrier less than the tolerance
    # above it) merged; unused slots padded
    s = setup
    rng = np.random.default_rng(12)
    eta = s["eta0"] + np.r_[rng.uniform(-0.010, 0.010, 200), 0.0002, 0.0050]
    roll = np.r_[rng.uniform(-3e-3, 3e-3, eta.size - 2), 0.0, 0.0]
    patches = wheel_rail_contacts(s["wheel"], s["rail"], eta, s["r0"], roll, nominal_radius=s["r0"])
    single = wheel_rail_contact(s["wheel"], s["rail"], eta, s["r0"], roll, nominal_radius=s["r0"])
    deepest = np.argmin(patches.separation, axis=-1)[:, None]
    for name in ("wheel_contact_y", "separation", "contact_angle", "A", "B"):
        np.testing.assert_allclose(
            np.take_along_axis(getattr(patches, name), deepest, axis=-1)[:, 0], getattr(single, name), rtol=1e-12
        )
    used = np.isfinite(patches.separation)
    assert np.all(used[-2:, :2]) and not np.any(used[-2:, 2])  # centred jump, tread/flange root
    assert np.all(patches.barrier[-2:, 0] > patches.separation[-2:, :2].max(-1))
    assert np.all(~patches.valid[~used]) and np.all(np.isnan(patches.A[~used]))
    assert np.all(np.isinf(patches.barrier[~used[:, 1]]))
    g = np.array([5.0, 1.0, 1.0 + 4e-8, 1.0 - 1e-8, 3.0, 2.0, 6.0]) * 1e-3  # m; the minimum at 1 is spurious
    np.testing.assert_array_equal(_gap_minima(g, 1e-7), [3, 5])
    np.testing.assert_array_equal(_gap_minima(g, 0.0), [1, 3, 5])
