"""fem.wheelset static bending: beam closed forms, the complete modal sum, and the modal model.

Load set: a self-equilibrated four-point vertical load, up at the wheels and down at the
journals. On the real wheelset the loads are the static wheel load W = (carbody + 2 frames +
4 wheelsets) g / 8 = 61.68 kN of ``vehicle_huo2019.yaml``, the journal load equal to it: the
wheelset's own weight (10.8 kN per side, mostly in the wheels, i.e. at the wheel load) is
neglected, so the journal load is 21 % above the axle-box share of the sprung mass alone.
"""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from skfem import Basis, ElementQuad2, ElementVector, asm

from dynamics.simulate import elastic_wheelset
from dynamics.vehicle import GRAVITY
from fem.dataset import wheelset_modes_dataset, with_static_correction
from fem.forms import mass
from fem.mesh import shaft_mesh
from fem.static_correction import correction_vectors, static_correction_modes
from fem.wheelset import (
    centreline_operators,
    four_point_load,
    free_free_static,
    geometry_from_parameters,
    harmonic_modes,
    ring_band_load,
    ring_line_load,
    static_bending,
    wheelset_mesh,
    wheelset_modes,
)
from parameters import load_parameter_set

PARAMETERS = Path(__file__).resolve().parents[2] / "workflow/config/parameters"
E, NU, RHO = 2.06e11, 0.3, 7850.0
PIPELINE_MODES = ["first_bending_vertical", "first_bending_lateral"]  # config.yaml dynamics.elastic_modes
SYMMETRIC_600HZ = ["first_bending_vertical", "third_bending_vertical"]  # every even n = 1 mode < 600 Hz
SYMMETRIC_1600HZ = SYMMETRIC_600HZ + ["fifth_bending_vertical", "seventh_bending_vertical"]


@pytest.fixture(scope="module")
def geometry():
    return geometry_from_parameters(load_parameter_set(PARAMETERS / "wheelset_crh3_assumed.yaml"))


@pytest.fixture(scope="module")
def vehicle():
    return load_parameter_set(PARAMETERS / "vehicle_huo2019.yaml").values


@pytest.fixture(scope="module")
def wheel_load(vehicle):
    v = vehicle
    return (v["carbody_mass"] + 2 * v["frame_mass"] + 4 * v["wheelset_mass"]) * GRAVITY / 8


@pytest.fixture(scope="module")
def fe(geometry, wheel_load):
    return static_bending(geometry, wheel_force=wheel_load, journal_force=wheel_load, refinement=1, n_axle_samples=221)


@pytest.fixture(scope="module")
def datasets(geometry):
    """The pipeline's modal dataset (all harmonics to 600 Hz, default mesh), and n <= 1 to 1600 Hz."""
    default = wheelset_modes(geometry, max_frequency=600.0, refinement=1, n_axle_samples=221)
    extended = wheelset_modes(geometry, max_frequency=1600.0, refinement=1, n_axle_samples=221, max_harmonic=1)
    return {
        600.0: wheelset_modes_dataset(default, geometry, refinement=1),
        1600.0: wheelset_modes_dataset(extended, geometry, refinement=1),
    }


@pytest.fixture(scope="module")
def corrected(datasets, geometry):
    """The pipeline's dataset with the static correction modes of the one-mode basis."""
    corrections = static_correction_modes(
        geometry, PIPELINE_MODES, refinement=1, n_axle_samples=221, max_frequency=600.0
    )
    return with_static_correction(datasets[600.0], corrections)


def relative_deflections(w_centre, w_wheel, w_journal):
    """(wheel centre - axle centre, journal - wheel centre) [m]."""
    return np.array([w_wheel - w_centre, w_journal - w_wheel])


def fe_relative(fe):
    centre = np.interp(0.0, fe.axle_position, fe.deflection)
    return relative_deflections(centre, fe.point_deflection[1], fe.point_deflection[3])


def modal_deflection(modes, labels, vehicle, geometry, wheel_load, direction=2):
    """Static modal deflection ``y -> w`` [m] of the dynamics stage's wheelset under the four-point load set.

    q_k = (T.T F)_k / omega_k^2; the loads along ``direction`` (2: z, vertical; 0: x, the
    lateral-plane bending) at the wheel contact points and the journals.
    """
    b, r0, c = geometry.rolling_circle_y, geometry.rolling_radius, vehicle["half_primary_spring_span"]
    ws = elastic_wheelset(modes, labels, vehicle, 0.02, wheel_y=b, journal_y=c)
    Q = np.zeros(ws.n_dof)
    up = np.eye(3)[direction] * wheel_load
    for side in (-1, 1):  # contact point r0 below the wheel centre; journal on the axle
        Q += ws.point_transform((0.0, side * b, -r0), spinning=True, wheel_y=side * b).T @ up
        Q += ws.point_transform((0.0, side * c, 0.0)).T @ -up
    elastic = slice(len(ws.rigid_dof_names), ws.n_dof)
    if direction == 2:  # balanced load set (along x the contact forces at r0 below the centre pitch the wheelset)
        np.testing.assert_allclose(Q[: elastic.start], 0.0, atol=1e-9 * wheel_load)
    q = Q[elastic] / np.diag(ws.stiffness)[elastic]

    def w(y):
        return ws.point_transform((0.0, y, 0.0))[direction, elastic] @ q

    return w


def modal_relative(modes, labels, vehicle, geometry, wheel_load, direction=2):
    """(wheel centre - axle centre, journal - wheel centre) [m] of :func:`modal_deflection`."""
    w = modal_deflection(modes, labels, vehicle, geometry, wheel_load, direction)
    return relative_deflections(w(0.0), w(geometry.rolling_circle_y), w(vehicle["half_primary_spring_span"]))


def timoshenko_four_point(F, a, c, band, ro, ri):
    """Centre rise over the wheels and journal drop below them [m] of a free hollow beam.

    Upward F at y = +/- a, downward F spread uniformly over ``band`` around y = +/- c. Between
    the wheels the moment is M = F (c - a), so the rise is M a^2 / (2 E I) with no shear
    (pure bending). The overhang is a cantilever from the wheel, whose section turns by M a / (E I):
    drop = F d^2 a / (E I) + F (d^3 / 3 + h^3 / 48) / (E I) + F (d - h / 4) / (kappa G A),
    d = c - a, h = band / 2 (double integration of the moment of the band load to its centre;
    Cowper's shear coefficient of a hollow circle, J. Appl. Mech. 33, 1966).
    """
    G = E / (2 * (1 + NU))
    A, I, m = np.pi * (ro**2 - ri**2), np.pi * (ro**4 - ri**4) / 4, ri / ro
    kappa = 6 * (1 + NU) * (1 + m**2) ** 2 / ((7 + 6 * NU) * (1 + m**2) ** 2 + (20 + 12 * NU) * m**2)
    d, h = c - a, band / 2
    rise = F * d * a**2 / (2 * E * I)
    shear = F * (d - h / 4) / (kappa * G * A)
    drop = F * d**2 * a / (E * I) + F * (d**3 / 3 + h**3 / 48) / (E * I) + shear
    return rise, drop, shear


@pytest.mark.parametrize("ro, ri", [(0.0925, 0.03), (0.05, 0.0)])  # wheelset axle body; solid (axis conditions)
def test_uniform_shaft_against_timoshenko_beam(ro, ri):
    F, L, a, c, band = 6.0e4, 2.19, 0.75, 1.0, 0.19  # the wheelset's load positions and journal length
    basis = Basis(shaft_mesh(ri, ro, L, max_cell_size=0.025), ElementVector(ElementQuad2(), 3))
    f = np.zeros(basis.N)
    for side in (-1, 1):
        f += ring_line_load(basis, r=ro, y=side * a, force=F)
        lo, hi = sorted((side * (c - band / 2), side * (c + band / 2)))
        f += ring_band_load(basis, r=ro, y_lo=lo, y_hi=hi, force=-F)
    u = free_free_static(basis, f, 1, E, NU, RHO)
    shaft = SimpleNamespace(bore_radius=ri, axle_radius=lambda y: np.full(np.shape(y), ro))
    w0, wa, wc = centreline_operators(basis, shaft, np.array([0.0, a, c]))[0] @ u
    rise, drop, shear = timoshenko_four_point(F, a, c, band, ro, ri)
    # pure bending between the wheels is exact in elasticity (Saint-Venant); 1e-3 covers the
    # local field of the ring line loads and the mesh (measured 1e-4 and 4e-6)
    np.testing.assert_allclose(w0 - wa, rise, rtol=1e-3)
    # overhang: the solid sags 0.7 % (hollow) and 0.2 % (solid) less than the Timoshenko beam,
    # about a fifth of the shear term (3.6 % and 0.8 % of the drop): the shear coefficient holds
    # away from loads and free ends, and the band reaches the free end. Bound 1 %, below the
    # hollow shaft's shear term, so that Euler-Bernoulli alone would fail.
    np.testing.assert_allclose(wa - wc, drop, rtol=1e-2)
    assert shear / drop > 0.03 or ri == 0.0
    # rigid part removed: the solution is M-orthogonal to the rigid translation (mean deflection 0)
    translation = np.zeros(basis.N)
    Ur, Ut, _ = basis.split_indices()
    translation[Ur], translation[Ut] = 1.0, -1.0
    M = asm(mass, basis, harmonic=1, rho=RHO)
    assert abs(translation @ (M @ u)) < 1e-10 * np.abs(translation @ (M @ np.abs(u)))


def test_unbalanced_or_bad_loads_are_refused(geometry):
    with pytest.raises(ValueError, match="journal_force"):
        static_bending(geometry, wheel_force=6e4, journal_force=5e4, refinement=0, n_axle_samples=11)
    with pytest.raises(ValueError, match="wheel_force"):
        static_bending(geometry, wheel_force=-6e4, journal_force=-6e4, refinement=0, n_axle_samples=11)
    basis = Basis(wheelset_mesh(geometry, 0), ElementVector(ElementQuad2(), 3))
    one_wheel = ring_line_load(basis, r=geometry.rolling_radius, y=geometry.rolling_circle_y, force=6e4)
    with pytest.raises(ValueError, match="not self-equilibrated"):
        free_free_static(basis, one_wheel, 1, geometry.E, geometry.nu, geometry.rho)
    with pytest.raises(ValueError, match="y_hi"):
        ring_band_load(basis, r=0.065, y_lo=1.0, y_hi=0.9, force=1.0)


def test_fe_static_solution_symmetric_and_converged(geometry, fe, wheel_load):
    # mirror-symmetric mesh and load: even deflection, odd slope (measured to 6e-9: round-off of
    # the mesh coordinates amplified by the conditioning of the saddle-point system)
    np.testing.assert_allclose(fe.deflection, fe.deflection[::-1], rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(fe.slope, -fe.slope[::-1], rtol=1e-6, atol=1e-12)
    rel = fe_relative(fe)
    assert rel[0] < 0 and rel[1] < 0  # centre rises above the wheels, journals sag below them
    coarse = static_bending(
        geometry, wheel_force=wheel_load, journal_force=wheel_load, refinement=0, n_axle_samples=221
    )
    # one refinement changes them by 0.02 % and 0.3 % (0.13 % for the next): 1 %
    np.testing.assert_allclose(fe_relative(coarse), rel, rtol=1e-2)


@pytest.mark.parametrize("attachments", [False, True], ids=["bare", "attached"])
def test_static_solution_is_the_complete_modal_sum(geometry, wheel_load, attachments):
    # free_free_static = sum over all elastic modes of phi_k (phi_k . f) / omega_k^2; coarse mesh.
    # With brake discs and axle boxes the modes are M-orthogonal to the rigid fields in the mass
    # with the attachments, and so must the static solution be
    g = geometry_from_parameters(load_parameter_set(PARAMETERS / "wheelset_crh3_assumed.yaml"), attachments=attachments)
    h = harmonic_modes(wheelset_mesh(g, 0), 1, g.E, g.nu, g.rho, 8000.0, geometry=g)
    f = four_point_load(h.basis, g, wheel_force=wheel_load, journal_force=wheel_load)
    u = free_free_static(h.basis, f, 1, g.E, g.nu, g.rho, geometry=g)
    D = centreline_operators(
        h.basis, g, np.array([0.0, g.rolling_circle_y, g.journal_centre_y, -g.rolling_circle_y, -g.journal_centre_y])
    )[0]
    phi, omega2 = h.phi[:, h.n_rigid :], (2 * np.pi * h.frequency[h.n_rigid :]) ** 2
    exact = relative_deflections(*(D @ u)[:3])
    shapes = D @ phi
    consistent = (phi.T @ f) / omega2  # modal force of the FE load itself
    # as the dynamics stage does: centreline deflection at the wheel and journal centres
    centreline = wheel_load * (shapes[1] + shapes[3] - shapes[2] - shapes[4]) / omega2
    errors = []
    for fmax in (600.0, 2000.0, 8000.0):
        k = h.frequency[h.n_rigid :] < fmax
        errors.append([relative_deflections(*(shapes[:3, k] @ q[k])) / exact - 1 for q in (consistent, centreline)])
    errors = np.abs(errors)  # (cut-off, projection, quantity)
    # the sum converges to the static solution (measured 2e-5 at 8 kHz; 6 % and 21 % at 600 Hz)
    assert np.all(errors[-1, 0] < 1e-3)
    # absolute centreline deflections too (the rigid-body part is the one the modes exclude):
    # within 1e-3 of the largest
    absolute = shapes @ consistent
    np.testing.assert_allclose(absolute, D @ u, atol=1e-3 * np.abs(D @ u).max())
    assert np.all(np.diff(errors[:, 0], axis=0) < 0)
    # loading the centreline instead of the tread and journal surface (local web, rim and journal
    # deformation) changes the converged sum by 0.2 % (bare; 0.7 % for journal - wheel with the
    # axle boxes' mass at the journals): bound 0.5 % and 1 %
    assert np.all(errors[-1, 1] < (1e-2 if attachments else 5e-3))


@pytest.mark.parametrize(
    "labels, max_frequency",
    [
        pytest.param(
            PIPELINE_MODES,
            600.0,
            marks=pytest.mark.xfail(
                strict=True,
                reason=(
                    "issue 5 requirement not met by the pipeline's one-mode model: the modal static "
                    "deflection is 32 % below the FE one (wheel centre - axle centre) and 44 % below "
                    "(journal - wheel); truncation: the third (252 Hz) and fifth (917 Hz) symmetric "
                    "bending modes carry 38 % and -7 % (23 % and 16 %) of it"
                ),
            ),
        ),
        pytest.param(
            SYMMETRIC_600HZ,
            600.0,
            marks=pytest.mark.xfail(
                strict=True,
                reason=(
                    "issue 5 requirement not met with every symmetric vertical mode below 600 Hz: +6.0 % "
                    "(wheel centre - axle centre), -21 % (journal - wheel); the fifth bending mode (917 Hz, "
                    "journal overhang) is missing"
                ),
            ),
        ),
        (SYMMETRIC_1600HZ, 1600.0),
    ],
    ids=["pipeline_one_mode", "symmetric_below_600Hz", "symmetric_below_1600Hz"],  # corrected basis: below
)
def test_modal_model_reproduces_fe_static_bending(datasets, fe, vehicle, geometry, wheel_load, labels, max_frequency):
    # issue 5: the static axle deflection from the modal model within 5 % of the FE static solution
    modal = modal_relative(datasets[max_frequency], labels, vehicle, geometry, wheel_load)
    np.testing.assert_allclose(modal, fe_relative(fe), rtol=0.05)


def correction_labels(ds, planes=("vertical", "lateral")):
    return [
        str(x)
        for x, k in zip(ds.label.values, ds.mode_kind.values, strict=True)
        if k == "static_correction" and str(x).rsplit("_", 1)[-1] in planes
    ]


@pytest.mark.parametrize("direction, plane", [(2, "vertical"), (0, "lateral")])
def test_static_corrected_one_mode_basis_reproduces_fe_static_bending(
    corrected, fe, vehicle, geometry, wheel_load, direction, plane
):
    # issue 11, item 5: the study's one-mode basis plus the static correction modes of the wheel and
    # journal loads reproduces the FE static bending within 2 % (measured -0.1 % and +0.8 % for
    # the relative deflections; the axisymmetric wheelset bends alike in both planes)
    labels = PIPELINE_MODES + correction_labels(corrected, (plane,))
    np.testing.assert_allclose(
        modal_relative(corrected, labels, vehicle, geometry, wheel_load, direction), fe_relative(fe), rtol=0.02
    )
    # and the deflections at the wheels and journals themselves (rigid motion removed by
    # M-orthogonality in both: the modal sum has no rigid modes), to 2 % of the largest: the
    # wheels' own is small (-58 um against -324 um at the journals) and measured 3 % (1.7 um)
    # off, the journals' 0.1 %
    w = modal_deflection(corrected, labels, vehicle, geometry, wheel_load, direction)
    points = [
        w(y)
        for y in (
            -geometry.rolling_circle_y,
            geometry.rolling_circle_y,
            -geometry.journal_centre_y,
            geometry.journal_centre_y,
        )
    ]
    np.testing.assert_allclose(points, fe.point_deflection, rtol=0, atol=0.02 * np.abs(fe.point_deflection).max())
    np.testing.assert_allclose(points[2:], fe.point_deflection[2:], rtol=0.02)
    # the one-mode basis alone misses 32-44 % (the xfail above)
    assert np.all(
        np.abs(
            modal_relative(corrected, PIPELINE_MODES, vehicle, geometry, wheel_load, direction) / fe_relative(fe) - 1
        )
        > 0.3
    )


def test_static_correction_modes_are_orthogonal_and_exported(corrected, geometry):
    ds = corrected
    kinds = ds.mode_kind.values.astype(str)
    assert (kinds == "static_correction").sum() == 8 and kinds[0] == "normal"
    assert ds.attrs["static_correction_kept_modes"] == ", ".join(PIPELINE_MODES)
    np.testing.assert_array_equal(ds.modal_mass.values, 1.0)
    correction = ds.where(ds.mode_kind == "static_correction", drop=True)
    assert np.all(np.diff(correction.frequency.values[:4]) > 0)  # per plane, by Rayleigh quotient
    # existing consumers select eigenmodes by label: unchanged
    assert str(ds.label.values[int(np.argmax(ds.label.values == "first_bending_vertical"))]) == "first_bending_vertical"
    # the FE vectors: M-orthonormal, K-diagonal, M- and K-orthogonal to the kept mode (coarse mesh)
    h = harmonic_modes(wheelset_mesh(geometry, 0), 1, geometry.E, geometry.nu, geometry.rho, 600.0)
    kept = [h.n_rigid]  # first bending
    frequency, V = correction_vectors(h, geometry, kept)
    B = np.hstack([h.phi[:, : h.n_rigid + 1], V])
    np.testing.assert_allclose(B.T @ (h.M @ B), np.eye(B.shape[1]), atol=1e-9)
    KB = B.T @ (h.K @ B)
    omega2 = np.concatenate([(2 * np.pi * h.frequency[: h.n_rigid + 1]) ** 2, (2 * np.pi * frequency) ** 2])
    np.testing.assert_allclose(KB, np.diag(omega2), atol=1e-8 * omega2.max())


def test_unknown_kept_mode_is_refused(geometry):
    with pytest.raises(ValueError, match="not bending modes below"):
        static_correction_modes(geometry, ["torsion"], refinement=0, n_axle_samples=11, max_frequency=600.0)
