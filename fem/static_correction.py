"""Static correction modes of the free-free wheelset (residual flexibility, modal truncation augmentation).

A truncated modal basis misses the static flexibility of the modes left out: the study's one
bending mode per plane gives 32-44 % too little static bending of the wheelset
(``tests/fem/test_static_bending.py``). The remedy is the classical one (Dickens, Nakagawa &
Wittbrodt 1997, modal truncation augmentation; Craig & Kurdila 2006, residual flexibility):

1. for each load point j (the two wheel centres and the two journal centres, on the axle
   centreline: :func:`unit_loads`), the FE static response of the free wheelset to a unit load
   in the plane, ``u_j = K^+ (f_j - M R R^T f_j)``
   (inertia relief: the rigid-body share of the load is balanced by rigid-body inertia; the
   response is the complete elastic-mode sum ``sum_k phi_k (phi_k . f_j) / omega_k^2``,
   :func:`fem.wheelset.free_free_static`);
2. minus its projection on the kept modes, ``r_j = u_j - Phi Phi^T M u_j``;
3. M-orthonormalised against each other (modified Gram-Schmidt, dropping vectors whose
   residual norm falls below 1e-8 of their initial one), and rotated within their span to the
   eigenvectors of the reduced stiffness ``V^T K V``, so that they are K-orthogonal too and the
   modal equations stay uncoupled; each one's "frequency" is its Rayleigh quotient
   ``sqrt(v^T K v) / 2 pi`` (v^T M v = 1).

The kept eigenmodes are M- and K-orthogonal to the corrections (``phi_k^T K r = omega_k^2
phi_k^T M r = 0``), so the augmented basis reproduces the FE static response to any combination
of the four loads exactly (a Ritz basis containing the solution); against the FE static bending
under the loads on the treads and journal surfaces it differs by the local deformation there
(below 1 %, ``tests/fem/test_static_bending.py``).

The wheelset being axisymmetric, one harmonic-1 solution serves both planes: the vertical-plane
corrections deflect in z, the lateral-plane ones in x; each plane is corrected against the kept
modes of that plane.
"""

from dataclasses import dataclass

import numpy as np

from fem.wheelset import (
    ModeShapes,
    _harmonic_rows,
    centreline_operators,
    free_free_static,
    harmonic_modes,
    spinning_tilt_operators,
    tread_motion,
    tread_operators,
    wheelset_mesh,
)

LOAD_POINTS = ("left_wheel", "right_wheel", "left_journal", "right_journal")
DROP_TOLERANCE = 1e-8
PLANES = ("vertical", "lateral")


@dataclass
class StaticCorrectionModes(ModeShapes):
    """Static correction modes (:class:`fem.wheelset.ModeShapes`, n = 1 only).

    ``kept`` lists, per plane, the labels of the eigenmodes they correct.
    """

    kept: dict


def unit_loads(basis, geometry):
    """Harmonic-1 load vectors (columns) of a unit load on the axle centreline at :data:`LOAD_POINTS`.

    Each load is work-conjugate to the section-mean deflection at the wheel centre (``y = +-
    rolling_circle_y``) or the journal centre (:func:`fem.wheelset.centreline_operators`): the
    load as the dynamics stage applies it to the modes (``ElasticWheelset``: a wheel moves with
    the axle section at its centre). Loads on the tread and journal surface instead
    (:func:`fem.wheelset.four_point_load`) give corrections whose centreline projection misses
    the FE static bending by +2.3 % (wheel centre - axle centre) and -1.1 % (journal - wheel),
    against -0.1 % and +0.8 % with these.
    """
    g = geometry
    py = np.array([-1, 1, -1, 1]) * np.repeat([g.rolling_circle_y, g.journal_centre_y], 2)
    return centreline_operators(basis, g, py)[0].toarray().T


def correction_vectors(h, geometry, kept):
    """Static correction vectors of harmonic-1 modes ``h`` against the elastic columns ``kept``.

    Parameters
    ----------
    h : fem.wheelset.HarmonicModes
        Harmonic n = 1 (mass-normalised, rigid fields first).
    geometry : fem.wheelset.WheelsetGeometry
    kept : sequence of int
        Column indices of ``h.phi`` of the kept elastic modes.

    Returns
    -------
    frequency : ndarray [Hz]
        Rayleigh-quotient frequencies, increasing.
    V : ndarray (dofs, n)
        M-orthonormal, K-orthogonal correction vectors, M-orthogonal to the rigid fields and the
        kept modes.
    """
    M, K = h.M, h.K
    R = h.phi[:, : h.n_rigid]
    Phi = h.phi[:, list(kept)]
    F = unit_loads(h.basis, geometry)
    U = []
    for f in F.T:
        relieved = f - M @ (R @ (R.T @ f))  # inertia relief: the rigid-body share balanced
        u = free_free_static(
            h.basis, relieved, 1, geometry.E, geometry.nu, geometry.rho, geometry=geometry, matrices=(h.K, h.M)
        )
        U.append(u - Phi @ (Phi.T @ (M @ u)))
    V = []
    for r in U:
        norm0 = np.sqrt(r @ (M @ r))
        for _ in range(2):  # Gram-Schmidt twice: orthogonality to rounding
            for v in V:
                r = r - v * (v @ (M @ r))
            r = r - Phi @ (Phi.T @ (M @ r)) - R @ (R.T @ (M @ r))
        norm = np.sqrt(r @ (M @ r))
        if norm > DROP_TOLERANCE * norm0:
            V.append(r / norm)
    V = np.stack(V, axis=1)
    omega2, rotation = np.linalg.eigh(V.T @ (K @ V))
    return np.sqrt(np.maximum(omega2, 0.0)) / (2 * np.pi), V @ rotation


def static_correction_modes(geometry, kept_labels, *, refinement, n_axle_samples, max_frequency):
    """Static correction modes of the wheelset for a basis of kept eigenmodes, both planes.

    Parameters
    ----------
    geometry : fem.wheelset.WheelsetGeometry
    kept_labels : sequence of str
        Labels of the kept modes (:func:`fem.wheelset.wheelset_modes`); only bending modes
        (harmonic 1, ``*_vertical`` or ``*_lateral``) are corrected against. A plane gets
        corrections when at least one of its modes is kept.
    refinement, n_axle_samples, max_frequency
        As for :func:`fem.wheelset.wheelset_modes` (the same mesh and modes).

    Returns
    -------
    StaticCorrectionModes
        Labels ``static_correction_{i}_{plane}``, i = 1.. by increasing frequency.

    Raises
    ------
    ValueError
        A kept label that is not a bending mode below ``max_frequency``, naming the available ones.
    """
    mesh = wheelset_mesh(geometry, refinement)
    h = harmonic_modes(mesh, 1, geometry.E, geometry.nu, geometry.rho, max_frequency, geometry=geometry)
    y = np.linspace(-geometry.axle_half_length, geometry.axle_half_length, n_axle_samples)
    py = np.array([-1, 1, -1, 1]) * np.repeat([geometry.rolling_circle_y, geometry.journal_centre_y], 2)
    operators = centreline_operators(h.basis, geometry, np.concatenate([y, py]))
    deflection_op, slope_op = operators[:2]
    tread_ops = tread_operators(h.basis, geometry, py[:2])
    # the labels of the harmonic's elastic columns, as wheelset_modes gives them
    rows = _harmonic_rows(h, [op @ h.phi for op in operators], y, geometry)
    column = {row["label"]: row["rigid_index"] for row in rows}
    bending = [label for label in column if column[label] >= h.n_rigid]
    unknown = [label for label in kept_labels if label not in bending]
    if unknown:
        raise ValueError(
            f"static correction: kept mode(s) {unknown} are not bending modes below "
            f"{max_frequency:g} Hz; available: {bending}"
        )
    tilt_op = spinning_tilt_operators(h.basis, geometry)
    keys = ("frequency", "label", "plane", "deflection", "slope", "tread_displacement", "tread_rotation", "tilt")
    out = {key: [] for key in keys}
    kept = {}
    for plane in PLANES:
        labels = [label for label in kept_labels if label.endswith(f"_{plane}")]
        if not labels:
            continue
        kept[plane] = labels
        frequency, V = correction_vectors(h, geometry, [column[label] for label in labels])
        d, s = deflection_op @ V, slope_op @ V  # (samples + points, n)
        tread_displacement, tread_rotation = tread_motion([op @ V for op in tread_ops], plane)
        tilt = tilt_op @ V  # (bodies, n)
        for i in range(V.shape[1]):
            sign = 1.0 if d[: len(y)][np.argmax(np.abs(d[: len(y), i])), i] >= 0 else -1.0
            zero = np.zeros(d.shape[0])
            pair = (zero, sign * d[:, i]) if plane == "vertical" else (sign * d[:, i], zero)
            spair = (zero, sign * s[:, i]) if plane == "vertical" else (sign * s[:, i], zero)
            out["frequency"].append(frequency[i])
            out["label"].append(f"static_correction_{i + 1}_{plane}")
            out["plane"].append(plane)
            out["deflection"].append(np.stack(pair, axis=-1))
            out["slope"].append(np.stack(spair, axis=-1))
            out["tread_displacement"].append(sign * tread_displacement[i])
            out["tread_rotation"].append(sign * tread_rotation[i])
            body_tilt = np.zeros((tilt.shape[0], 2))  # (body, [x, z])
            body_tilt[:, 1 if plane == "vertical" else 0] = sign * tilt[:, i]
            out["tilt"].append(body_tilt)
    n, n_y = len(out["label"]), len(y)
    deflection, slope = np.array(out["deflection"]), np.array(out["slope"])
    zeros = np.zeros((n, n_y + len(py)))
    return StaticCorrectionModes(
        frequency=np.array(out["frequency"]),
        label=out["label"],
        harmonic=np.ones(n, int),
        plane=out["plane"],
        axle_position=y,
        deflection=deflection[:, :n_y],
        slope=slope[:, :n_y],
        axial=zeros[:, :n_y],
        twist=zeros[:, :n_y],
        point_y=py,
        point_deflection=deflection[:, n_y:],
        point_slope=slope[:, n_y:],
        point_axial=zeros[:, n_y:],
        point_twist=zeros[:, n_y:],
        tread_displacement=np.array(out["tread_displacement"]).reshape(n, 2, 3),
        tread_rotation=np.array(out["tread_rotation"]).reshape(n, 2, 2),
        spinning_body_tilt=np.array(out["tilt"]).reshape(n, tilt_op.shape[0], 2),
        kept=kept,
    )
