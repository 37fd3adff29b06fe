"""fem.wheelset tread motion: the nominal contact point's displacement and the tread's roll and yaw
per mode, against the rigid-body closed forms and the FE static solution."""

from pathlib import Path

import numpy as np
import pytest
from skfem import Basis, ElementQuad2, ElementVector

from fem.dataset import wheelset_modes_dataset, with_static_correction
from fem.static_correction import static_correction_modes
from fem.wheelset import (
    centreline_operators,
    four_point_load,
    free_free_static,
    geometry_from_parameters,
    tread_motion,
    tread_operators,
    wheelset_mesh,
    wheelset_modes,
)
from parameters import load_parameter_set

PARAMETERS = Path(__file__).resolve().parents[2] / "workflow/config/parameters"
KEPT = ["first_bending_vertical", "first_bending_lateral"]
WHEEL_LOAD = 6.0e4  # N


@pytest.fixture(scope="module")
def geometry():
    # the tapered-web set the study's wheelset is calibrated from
    return geometry_from_parameters(load_parameter_set(PARAMETERS / "wheelset_crh3_tapered_assumed.yaml"))


@pytest.fixture(scope="module")
def modes(geometry):
    fe = wheelset_modes(geometry, max_frequency=600.0, refinement=0, n_axle_samples=221)
    corrections = static_correction_modes(geometry, KEPT, refinement=0, n_axle_samples=221, max_frequency=600.0)
    return with_static_correction(wheelset_modes_dataset(fe, geometry, refinement=0), corrections)


def mode(modes, label):
    return modes.sel(mode=list(modes.label.values).index(label))


def test_rigid_fields_move_the_tread_rigidly(modes, geometry):
    # rigid roll phi: the lowest tread point at (0, y, -R0) moves by phi x r = (0, phi R0, phi y) and
    # the tread rolls by phi; rigid yaw psi: by (-psi y, 0, 0), yawing by psi
    R0, y = geometry.rolling_radius, modes["wheel_y"].values
    roll = mode(modes, "rigid_roll")
    phi = float(roll.point_slope.sel(point="right_wheel", direction="z"))
    np.testing.assert_allclose(roll.tread_displacement, np.stack([0 * y, phi * R0 + 0 * y, phi * y], -1), atol=1e-9)
    np.testing.assert_allclose(roll.tread_rotation, [[phi, 0.0]] * 2, atol=1e-9)
    yaw = mode(modes, "rigid_yaw")
    psi = -float(yaw.point_slope.sel(point="right_wheel", direction="x"))
    np.testing.assert_allclose(yaw.tread_displacement, np.stack([-psi * y, 0 * y, 0 * y], -1), atol=1e-9)
    np.testing.assert_allclose(yaw.tread_rotation, [[0.0, psi]] * 2, atol=1e-9)


def test_web_flexibility_tilts_the_tread_beyond_the_axle_slope(modes):
    # first bending: the tread rolls 1.36 times the axle slope at the wheel centre (measured on
    # this tapered web; the flexible web rocks the rim): bound > 1.2; in the lateral-plane mode it
    # yaws 1.25 times (the web's tangential flexibility at the contact): bound > 1.1
    vertical, lateral = mode(modes, "first_bending_vertical"), mode(modes, "first_bending_lateral")
    slope = float(vertical.point_slope.sel(point="right_wheel", direction="z"))
    ratio = float(vertical.tread_rotation.sel(wheel="right_wheel", rotation="roll")) / slope
    assert 1.2 < ratio < 2.5
    yaw = float(lateral.tread_rotation.sel(wheel="right_wheel", rotation="yaw"))
    assert 1.1 < yaw / -float(lateral.point_slope.sel(point="right_wheel", direction="x")) < 2.5


def test_static_correction_basis_moves_the_tread_as_the_fe_static_solution(modes, geometry):
    # four-point load: wheel loads on the tread, journal loads on the journals. FE static solution
    # against the modal one of the first bending mode plus its static corrections, the wheel loads
    # entering through the tread motion (fe_tread): tread deflection relative to the journals,
    # lateral motion of the contact point and tread roll within 2 % (measured -0.2, -0.8, -1.0 %;
    # the one-mode basis: -26, +8, +17 %)
    g = geometry
    basis = Basis(wheelset_mesh(g, 0), ElementVector(ElementQuad2(), 3))
    u = free_free_static(
        basis, four_point_load(basis, g, wheel_force=WHEEL_LOAD, journal_force=WHEEL_LOAD), 1, g.E, g.nu, g.rho
    )
    wheel_y = modes["wheel_y"].values
    displacement, rotation = tread_motion([op @ u[:, None] for op in tread_operators(basis, g, wheel_y)], "vertical")
    journal = centreline_operators(basis, g, np.array([-g.journal_centre_y, g.journal_centre_y]))[0] @ u
    fe = np.concatenate([displacement[0, :, 2] - journal, displacement[0, :, 1], rotation[0, :, 0]])

    labels = [str(x) for x in modes.label.values]
    chosen = ["first_bending_vertical", *(x for x in labels if x.startswith("static_correction") and "vertical" in x)]
    m = modes.sel(mode=[labels.index(x) for x in chosen])
    td, tr = m.tread_displacement.values, m.tread_rotation.values
    pj = m.point_deflection.sel(point=["left_journal", "right_journal"], direction="z").values
    q = WHEEL_LOAD * (td[:, :, 2].sum(1) - pj.sum(1)) / (2 * np.pi * m.frequency.values) ** 2
    modal = np.concatenate([q @ td[:, :, 2] - q @ pj, q @ td[:, :, 1], q @ tr[:, :, 0]])
    np.testing.assert_allclose(modal, fe, rtol=0.02)


def test_tread_points_outside_the_rim_are_refused(geometry):
    basis = Basis(wheelset_mesh(geometry, 0), ElementVector(ElementQuad2(), 3))
    with pytest.raises(ValueError, match="leaves the rim"):
        tread_operators(basis, geometry, [geometry.rim_y[1]])
