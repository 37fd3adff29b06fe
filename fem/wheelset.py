"""Free-free modes of a wheelset as a body of revolution with circumferential Fourier harmonics.

Model choice. The wheelset (stepped hollow axle, two wheels with hub, straight web and rim) is
axisymmetric, so its three-dimensional free-free modes separate exactly into circumferential
harmonics n (``fem.forms``): n = 1 holds the rigid translations and rotations across the axle and
all bending modes, n = 0 the axial translation, spin, torsion, axial and "umbrella" (web bending)
modes, n >= 2 the disc modes of the wheels. Each harmonic is a two-dimensional problem on the
meridian section (``fem.mesh``), meshed with 9-node quadratic quadrilaterals (``ElementQuad2``,
three displacement amplitudes per node). Measured on this geometry, the default mesh (one
refinement, about 1.1 x 10^4 unknowns per harmonic) gives every mode below 600 Hz in about 13 s
on one core and 0.35 GiB, its first bending frequency within 0.3 % of the next refinement (see the
tests). A 3-D quadratic-tetrahedron model that resolves the 28 mm web with two elements through
its thickness would need of the order of 10^6 unknowns (an estimate; such a model was not built),
so the harmonic model is the primary one. Its only approximation is the axisymmetric idealisation
(no flange asymmetry, the hub bonded to the wheel seat); axle-mounted brake discs and axle boxes
enter, when selected, as rigid attachments (:func:`attachment_mass`).

Web. The web runs radially from the hub (r = a, the hub's outer radius) to the rim (r = b, the
rim's inner radius). Its thickness is linear in r, from ``web_thickness_hub`` at a to
``web_thickness_rim`` at b; its centre line is the polyline through ``web_centre_y`` plus the
offsets ``web_offset_hub`` (at a), ``web_offset_mid`` (at (a + b) / 2) and ``web_offset_rim`` (at b),
linear between (offsets positive away from the wheelset centre; the left wheel mirrors the
right). Equal thicknesses and zero offsets give the straight uniform web. The mesh is the
structured grid of the reference section (the web as the straight band of the thinner junction
thickness about ``web_centre_y``, :meth:`WheelsetGeometry.reference_web_y`), whose nodes of the
web's radial span are then moved along y only (:func:`map_web_nodes`): every constant-r grid line
stays at constant r, so every cell keeps two edges parallel to the y axis and, the map being
increasing in y, cannot invert (checked, :func:`fem.mesh.quad_corner_jacobians`).

Axes of the vehicle: x longitudinal (rolling direction), y lateral along the axle (origin at the
wheelset centre, the wheelset is symmetric about y = 0), z vertical. Each n >= 1 mode is a
degenerate pair; both members are returned: the vertical-plane member deflects the axle in z
(bending in the y-z plane), the lateral-plane member in x (bending in the horizontal x-y plane,
the study's "lateral" bending).

Centreline quantities of a mode, over the axle cross-section A(y) = pi (R^2 - r_b^2) between the
bore radius r_b and the local axle radius R(y):

    deflection  w(y)   = (1/A) int u_a dA           = int (U_r - U_theta) r dr / (R^2 - r_b^2)   (n = 1)
    slope       s(y)   = -(1/I) int u_y x_a dA      = -4 int U_y r^2 dr / (R^4 - r_b^4)           (n = 1)
    axial       u(y)   = (1/A) int u_y dA           = 2 int U_y r dr / (R^2 - r_b^2)              (n = 0)
    twist       phi(y) = (1/J) int u_theta r dA     = 4 int U_theta r^2 dr / (R^4 - r_b^4)        (n = 0)

(a = z or x, the plane of the mode; I = pi (R^4 - r_b^4) / 4, J = 2 I). w is the section-mean
deflection, the generalised displacement conjugate to a transverse force spread over the section;
s is the best-fit rotation of the plane section, equal to dw/dy for a shear-free beam. The modes
are mass-normalised in the 3-D body with unit modal mass [kg] and dimensionless shapes, so that
q_k'' + 2 zeta_k omega_k q_k' + omega_k^2 q_k = sum_j phi_k(y_j) . F_j with q_k [m].

The rigid-body modes are replaced by their exact fields (linear in r and y, reproduced exactly
by the elements) before mass normalisation, so that they carry exact modal properties.
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve
from skfem import Basis, ElementQuad2, ElementVector, MeshQuad, asm

from fem.forms import mass, stiffness
from fem.mesh import meridian_mesh, quad_corner_jacobians
from fem.modes import solve_modes
from fem.polar_inertia import wheel_tilt_operators
from parameters import ParameterError

LENGTH_KEYS = (
    "axle_body_diameter",
    "axle_body_half_length",
    "wheel_seat_diameter",
    "wheel_seat_outer_y",
    "dust_guard_diameter",
    "dust_guard_outer_y",
    "journal_diameter",
    "axle_half_length",
    "journal_centre_y",
    "rolling_circle_y",
    "nominal_rolling_radius",
    "rim_inner_face_y",
    "rim_width",
    "rim_thickness",
    "web_thickness_hub",
    "web_thickness_rim",
    "web_centre_y",
    "hub_inner_y",
    "hub_outer_y",
    "hub_outer_diameter",
)
WEB_OFFSET_KEYS = ("web_offset_hub", "web_offset_mid", "web_offset_rim")  # signed [m]
MATERIAL_KEYS = ("youngs_modulus", "poisson_ratio", "density")
PARAMETER_KEYS = MATERIAL_KEYS + ("bore_diameter",) + LENGTH_KEYS + WEB_OFFSET_KEYS
RIGID_MODE_FREQUENCY = 1.0  # [Hz] eigenvalues below this are the rigid-body modes of the harmonic
POINTS = ("left_wheel", "right_wheel", "left_journal", "right_journal")
TREAD_STEP = 0.005  # [m] half-width of the central difference of the tread rotations along y


@dataclass(frozen=True)
class WheelsetGeometry:
    """Meridian-section geometry [m] and steel of an axisymmetric wheelset, symmetric about y = 0.

    ``axle_segments`` lists ``(outer_y, radius)`` of the axle's cylindrical segments from the
    centre outwards (body, wheel seat, dust guard, journal); wheel positions are for y > 0.
    """

    E: float  # [Pa]
    nu: float  # [1]
    rho: float  # [kg m-3]
    bore_radius: float
    axle_segments: tuple
    journal_centre_y: float
    rolling_circle_y: float
    rolling_radius: float
    rim_inner_face_y: float
    rim_width: float
    rim_thickness: float
    web_centre_y: float  # reference plane of the web (the straight web's centre)
    web_thickness_hub: float  # at the hub junction, r = hub_outer_radius
    web_thickness_rim: float  # at the rim junction, r = rim_inner_radius
    hub_inner_y: float
    hub_outer_y: float
    hub_outer_radius: float
    web_offset_hub: float = 0.0  # axial offset of the web centre line from web_centre_y at the hub
    web_offset_mid: float = 0.0  # ... at mid-web, r = (hub_outer_radius + rim_inner_radius) / 2
    web_offset_rim: float = 0.0  # ... at the rim
    attachments: tuple = ()  # rigid attachments (:class:`Attachment`), both sides listed

    @property
    def axle_half_length(self):
        return self.axle_segments[-1][0]

    @property
    def wheel_seat_radius(self):
        return self.axle_segments[1][1]

    @property
    def rim_inner_radius(self):
        return self.rolling_radius - self.rim_thickness

    @property
    def rim_y(self):
        """Axial extent ``(inner face, outer face)`` of the rim [m]."""
        return self.rim_inner_face_y, self.rim_inner_face_y + self.rim_width

    @property
    def web_radii(self):
        """Radial span ``(a, mid, b)`` [m] of the web: hub junction, mid-web, rim junction."""
        a, b = self.hub_outer_radius, self.rim_inner_radius
        return a, (a + b) / 2, b

    @property
    def web_is_straight_uniform(self):
        """True for today's web: one thickness, centre line on ``web_centre_y`` (no mesh mapping)."""
        offsets = (self.web_offset_hub, self.web_offset_mid, self.web_offset_rim)
        return self.web_thickness_hub == self.web_thickness_rim and not any(offsets)

    @property
    def web_has_kink(self):
        """True if the centre line bends at mid-web (mid offset off the hub-rim chord)."""
        return not np.isclose(self.web_offset_mid, (self.web_offset_hub + self.web_offset_rim) / 2, rtol=0, atol=1e-12)

    def web_centre(self, r):
        """Axial position [m] of the web centre line at radius ``r`` (right wheel, y > 0)."""
        a, m, b = self.web_radii
        offsets = (self.web_offset_hub, self.web_offset_mid, self.web_offset_rim)
        return self.web_centre_y + np.interp(r, (a, m, b), offsets)

    def web_thickness_at(self, r):
        """Axial web thickness [m] at radius ``r``, linear from the hub to the rim junction."""
        a, _, b = self.web_radii
        return np.interp(r, (a, b), (self.web_thickness_hub, self.web_thickness_rim))

    def web_faces(self, r):
        """Axial positions ``(inner, outer)`` [m] of the two web faces at radius ``r`` (y > 0)."""
        c, t = self.web_centre(r), self.web_thickness_at(r)
        return c - t / 2, c + t / 2

    @property
    def reference_web_y(self):
        """Axial extent of the web in the reference section that is meshed before the mapping.

        The straight band of the thinner junction thickness about ``web_centre_y``; for the
        straight uniform web this is the web itself.
        """
        t = min(self.web_thickness_hub, self.web_thickness_rim)
        return self.web_centre_y - t / 2, self.web_centre_y + t / 2

    def axle_radius(self, y):
        """Outer radius [m] of the axle at axial positions ``y`` [m] (the thinner side at a step)."""
        y = np.abs(np.asarray(y, dtype=float))
        R = np.full(y.shape, np.nan)
        for outer_y, radius in reversed(self.axle_segments):
            R[y <= outer_y * (1 + 1e-12)] = radius
        steps = [s[0] for s in self.axle_segments[:-1]]
        for step, (a, b) in zip(steps, zip(self.axle_segments[:-1], self.axle_segments[1:])):
            R[np.isclose(y, step, rtol=0, atol=1e-12)] = min(a[1], b[1])
        return R

    def inside(self, r, y):
        """True for points ``(r, y)`` of the reference meridian section (axle, hub, web, rim).

        The web is the straight band :attr:`reference_web_y`, as meshed before
        :func:`map_web_nodes` moves it onto the real web; for the straight uniform web the
        reference section is the section itself.
        """
        y = np.abs(y)
        axle = (r > self.bore_radius) & (r < self.axle_radius(np.minimum(y, self.axle_half_length)))
        axle &= y < self.axle_half_length
        hub = (r < self.hub_outer_radius) & (y > self.hub_inner_y) & (y < self.hub_outer_y)
        web_lo, web_hi = self.reference_web_y
        web = (r < self.rim_inner_radius) & (y > web_lo) & (y < web_hi)
        rim_lo, rim_hi = self.rim_y
        rim = (r > self.rim_inner_radius) & (r < self.rolling_radius) & (y > rim_lo) & (y < rim_hi)
        return axle | ((hub | web | rim) & (r > self.wheel_seat_radius))

    def breakpoints(self):
        """Radii and axial positions [m] where the section boundary changes (both wheels)."""
        r = [self.bore_radius, *(s[1] for s in self.axle_segments)]
        r += [self.hub_outer_radius, self.rim_inner_radius, self.rolling_radius]
        if self.web_has_kink:
            r.append(self.web_radii[1])
        y = [0.0, *(s[0] for s in self.axle_segments), self.hub_inner_y, self.hub_outer_y]
        y += [*self.rim_y, *self.reference_web_y]
        y = np.array(y)
        return np.array(r), np.concatenate([-y, y])

    def wheel_rings(self):
        """``(r_in, r_out, y_lo, y_hi)`` [m] of the hub and rim of the right wheel (the web is not a
        ring in general: :func:`web_properties`)."""
        return (
            (self.wheel_seat_radius, self.hub_outer_radius, self.hub_inner_y, self.hub_outer_y),
            (self.rim_inner_radius, self.rolling_radius, *self.rim_y),
        )


@dataclass(frozen=True)
class Attachment:
    """A rigid body on the axle at axial position ``y`` [m]: brake disc or axle box.

    ``mass`` [kg]; ``diametral`` [kg m2] about its own centre, about an axis across the axle;
    ``polar`` [kg m2] about the axle (0 for a body that does not spin with the axle).
    """

    name: str
    y: float
    mass: float
    diametral: float
    polar: float


def ring_properties(rho, r_in, r_out, y_lo, y_hi):
    """Mass [kg], axial centre [m], polar and diametral (about its own centre) inertia [kg m2]."""
    m = rho * np.pi * (r_out**2 - r_in**2) * (y_hi - y_lo)
    polar = m * (r_in**2 + r_out**2) / 2
    diametral = m * ((r_in**2 + r_out**2) / 4 + (y_hi - y_lo) ** 2 / 12)
    return m, (y_lo + y_hi) / 2, polar, diametral


def web_properties(geometry, n_gauss=4):
    """Mass [kg], axial centre [m], polar and diametral (about its own centre) inertia [kg m2] of
    the web of the right wheel, integrated exactly.

    At radius r the web is the band ``y_c(r) -/+ t(r)/2`` (:meth:`WheelsetGeometry.web_faces`), so

        m = 2 pi rho int t r dr,   m y_m = 2 pi rho int t y_c r dr,   J_p = 2 pi rho int t r^3 dr,
        J_d = 2 pi rho int t (r^2 / 2 + y_c^2 + t^2 / 12) r dr - m y_m^2,

    over a < r < b. Each integrand is a polynomial of degree <= 4 on each linear piece of the
    centre line, integrated by ``n_gauss``-point Gauss-Legendre quadrature (exact for n_gauss >= 3).
    """
    g = geometry
    a, m, b = g.web_radii
    xi, wi = np.polynomial.legendre.leggauss(n_gauss)
    r = np.concatenate([(lo + hi) / 2 + (hi - lo) / 2 * xi for lo, hi in ((a, m), (m, b))])
    w = np.concatenate([(hi - lo) / 2 * wi for lo, hi in ((a, m), (m, b))])
    t, yc = g.web_thickness_at(r), g.web_centre(r)
    dm = 2 * np.pi * g.rho * w * t * r  # mass per quadrature point
    mass = dm.sum()
    y_mean = (dm * yc).sum() / mass
    polar = (dm * r**2).sum()
    diametral = (dm * (r**2 / 2 + yc**2 + t**2 / 12)).sum() - mass * y_mean**2
    return mass, y_mean, polar, diametral


def wheel_properties(geometry):
    """Mass [kg], centre y [m], polar and diametral inertia about its centre [kg m2] of one wheel.

    The wheel is the part outside the wheel seat: hub and rim rings and the web
    (:func:`web_properties`), combined by the parallel-axis theorem.
    """
    rings = [ring_properties(geometry.rho, *ring) for ring in geometry.wheel_rings()]
    rings.insert(1, web_properties(geometry))
    m = sum(p[0] for p in rings)
    yc = sum(p[0] * p[1] for p in rings) / m
    polar = sum(p[2] for p in rings)
    diametral = sum(p[3] + p[0] * (p[1] - yc) ** 2 for p in rings)
    return m, yc, polar, diametral


def _check(path, key, value, ok, expected):
    if not ok:
        raise ParameterError(f"{path}: '{key}' = {value:g}: expected {expected}")


def geometry_from_parameters(parameters, *, attachments=False):
    """Validated :class:`WheelsetGeometry` from a wheelset ``ParameterSet``.

    Raises :class:`ParameterError` naming the file, the key and the expected range for a missing
    key, a non-positive dimension or modulus, a Poisson ratio outside (0, 0.5), axle segments out
    of order, a bore wider than a segment, wheels overlapping each other or off their seat, a web
    thinner than zero or outside the hub's or the rim's axial extent at its junction.
    ``attachments=True`` adds the brake discs and axle boxes (:func:`attachments_from_parameters`);
    ``False`` gives the bare wheelset.
    """
    p, path = parameters, parameters.path
    p.require(*PARAMETER_KEYS)
    p.require_positive("youngs_modulus", "density", *LENGTH_KEYS)
    v = p.values
    _check(path, "poisson_ratio", v["poisson_ratio"], 0 < v["poisson_ratio"] < 0.5, "a value in (0, 0.5)")
    _check(path, "bore_diameter", v["bore_diameter"], v["bore_diameter"] >= 0, "a value >= 0 (0 for a solid axle)")
    ends = ["axle_body_half_length", "wheel_seat_outer_y", "dust_guard_outer_y", "axle_half_length"]
    for inner, outer in zip(ends[:-1], ends[1:]):
        _check(path, outer, v[outer], v[outer] > v[inner], f"more than '{inner}' = {v[inner]:g} m (segments in order)")
    diameters = ["axle_body_diameter", "wheel_seat_diameter", "dust_guard_diameter", "journal_diameter"]
    thinnest = min(diameters, key=lambda k: v[k])
    _check(
        path,
        "bore_diameter",
        v["bore_diameter"],
        v["bore_diameter"] < v[thinnest],
        f"less than '{thinnest}' = {v[thinnest]:g} m (the bore must stay inside every axle segment)",
    )
    _check(
        path,
        "journal_centre_y",
        v["journal_centre_y"],
        v["dust_guard_outer_y"] < v["journal_centre_y"] < v["axle_half_length"],
        f"a position on the journal, between 'dust_guard_outer_y' = {v['dust_guard_outer_y']:g} m "
        f"and 'axle_half_length' = {v['axle_half_length']:g} m",
    )
    _check(
        path,
        "hub_inner_y",
        v["hub_inner_y"],
        v["hub_inner_y"] >= v["axle_body_half_length"],
        f">= 'axle_body_half_length' = {v['axle_body_half_length']:g} m (hub on the wheel seat)",
    )
    _check(
        path,
        "hub_outer_y",
        v["hub_outer_y"],
        v["hub_inner_y"] < v["hub_outer_y"] <= v["wheel_seat_outer_y"],
        f"between 'hub_inner_y' = {v['hub_inner_y']:g} m and 'wheel_seat_outer_y' = "
        f"{v['wheel_seat_outer_y']:g} m (hub on the wheel seat)",
    )
    _check(
        path,
        "hub_outer_diameter",
        v["hub_outer_diameter"],
        v["hub_outer_diameter"] > v["wheel_seat_diameter"],
        f"more than 'wheel_seat_diameter' = {v['wheel_seat_diameter']:g} m",
    )
    rim_inner_radius = v["nominal_rolling_radius"] - v["rim_thickness"]
    _check(
        path,
        "rim_thickness",
        v["rim_thickness"],
        rim_inner_radius > v["hub_outer_diameter"] / 2,
        f"less than 'nominal_rolling_radius' - 'hub_outer_diameter'/2 = "
        f"{v['nominal_rolling_radius'] - v['hub_outer_diameter'] / 2:g} m (rim outside the hub)",
    )
    rim_lo, rim_hi = v["rim_inner_face_y"], v["rim_inner_face_y"] + v["rim_width"]
    t_ref = min(v["web_thickness_hub"], v["web_thickness_rim"])
    web_lo, web_hi = v["web_centre_y"] - t_ref / 2, v["web_centre_y"] + t_ref / 2
    _check(
        path,
        "web_centre_y",
        v["web_centre_y"],
        max(rim_lo, v["hub_inner_y"]) <= web_lo and web_hi <= min(rim_hi, v["hub_outer_y"]),
        "a web reference plane whose band (of the thinner of 'web_thickness_hub' and "
        "'web_thickness_rim') lies inside the axial extent of both hub and rim",
    )
    mapped = v["web_thickness_hub"] != v["web_thickness_rim"] or any(v[k] for k in WEB_OFFSET_KEYS)
    if mapped:  # the web mesh is mapped (map_web_nodes): faces must not meet at a hub or rim corner
        _check(
            path,
            "web_centre_y",
            v["web_centre_y"],
            max(rim_lo, v["hub_inner_y"]) < web_lo and web_hi < min(rim_hi, v["hub_outer_y"]),
            "for a tapered or offset web, a reference band strictly inside the axial extent of both "
            "hub and rim (not flush with a face)",
        )
    for end, lo, hi, part in (
        ("hub", v["hub_inner_y"], v["hub_outer_y"], "hub ('hub_inner_y', 'hub_outer_y')"),
        ("rim", rim_lo, rim_hi, "rim ('rim_inner_face_y', 'rim_width')"),
    ):
        t, c = v[f"web_thickness_{end}"], v["web_centre_y"] + v[f"web_offset_{end}"]
        inside = lo < c - t / 2 and c + t / 2 < hi if mapped else lo <= c - t / 2 and c + t / 2 <= hi
        _check(
            path,
            f"web_offset_{end}",
            v[f"web_offset_{end}"],
            inside,
            f"a web at the {end} junction (centre 'web_centre_y' + 'web_offset_{end}' = {c:g} m, "
            f"thickness 'web_thickness_{end}' = {t:g} m) inside the axial extent {lo:g} to {hi:g} m "
            f"of the {part}" + (" (strictly, for a tapered or offset web)" if mapped else ""),
        )
    _check(
        path,
        "rolling_circle_y",
        v["rolling_circle_y"],
        rim_lo <= v["rolling_circle_y"] <= rim_hi,
        f"a position on the rim, between {rim_lo:g} and {rim_hi:g} m",
    )
    return WheelsetGeometry(
        E=v["youngs_modulus"],
        nu=v["poisson_ratio"],
        rho=v["density"],
        bore_radius=v["bore_diameter"] / 2,
        axle_segments=tuple((v[e], v[d] / 2) for e, d in zip(ends, diameters)),
        journal_centre_y=v["journal_centre_y"],
        rolling_circle_y=v["rolling_circle_y"],
        rolling_radius=v["nominal_rolling_radius"],
        rim_inner_face_y=v["rim_inner_face_y"],
        rim_width=v["rim_width"],
        rim_thickness=v["rim_thickness"],
        web_centre_y=v["web_centre_y"],
        web_thickness_hub=v["web_thickness_hub"],
        web_thickness_rim=v["web_thickness_rim"],
        hub_inner_y=v["hub_inner_y"],
        hub_outer_y=v["hub_outer_y"],
        hub_outer_radius=v["hub_outer_diameter"] / 2,
        web_offset_hub=v["web_offset_hub"],
        web_offset_mid=v["web_offset_mid"],
        web_offset_rim=v["web_offset_rim"],
        attachments=attachments_from_parameters(parameters) if attachments else (),
    )


ATTACHMENT_KEYS = (
    "brake_disc_count",
    "brake_disc_y",
    "brake_disc_width",
    "brake_disc_mass",
    "brake_disc_diametral_inertia",
    "brake_disc_polar_inertia",
    "axle_box_mass",
    "axle_box_diametral_inertia",
)


def attachments_from_parameters(parameters):
    """Brake discs and axle boxes of a wheelset ``ParameterSet`` as :class:`Attachment` tuples.

    ``brake_disc_count`` discs (0 to 3) of ``brake_disc_mass``, inertias and axial width
    ``brake_disc_width`` sit symmetrically on the axle body: 1 at y = 0, 2 at +/- ``brake_disc_y``,
    3 at 0 and +/- ``brake_disc_y``. One axle box of ``axle_box_mass`` and diametral inertia sits
    on each journal at +/- ``journal_centre_y``; its housing does not spin with the axle, so it
    has no polar inertia here (the bearing's inner rings are left out). Raises
    :class:`ParameterError` naming the file and key for a negative mass or inertia, a disc count
    other than 0-3, discs overlapping each other or a wheel, or off the axle.
    """
    p, path = parameters, parameters.path
    p.require(*ATTACHMENT_KEYS)
    v = p.values
    for key in ATTACHMENT_KEYS[3:]:
        _check(path, key, v[key], v[key] >= 0, "a value >= 0 (masses and inertias are not negative)")
    count = v["brake_disc_count"]
    _check(path, "brake_disc_count", count, count in (0, 1, 2, 3), "0, 1, 2 or 3 discs per axle")
    y, w = v["brake_disc_y"], v["brake_disc_width"]
    _check(path, "brake_disc_width", w, w > 0, "a positive axial width [m]")
    positions = {0: [], 1: [0.0], 2: [-y, y], 3: [-y, 0.0, y]}[int(count)]
    if count >= 2:
        _check(path, "brake_disc_y", y, y > 0, "a positive lateral position of the outer discs")
        _check(
            path,
            "brake_disc_y",
            y,
            y + w / 2 <= v["axle_half_length"],
            f"a disc on the axle: 'brake_disc_y' + 'brake_disc_width'/2 <= 'axle_half_length' = "
            f"{v['axle_half_length']:g} m",
        )
        if count == 3:
            _check(
                path,
                "brake_disc_y",
                y,
                y >= w,
                f"discs that do not overlap: 'brake_disc_y' >= 'brake_disc_width' = {w:g} m (a disc sits at y = 0)",
            )
        if count == 2:
            _check(
                path,
                "brake_disc_y",
                y,
                y >= w / 2,
                f"discs that do not overlap: 'brake_disc_y' >= 'brake_disc_width'/2 = {w / 2:g} m",
            )
    wheel_inner = min(
        v["hub_inner_y"],
        v["rim_inner_face_y"],
        v["web_centre_y"]
        + min(v["web_offset_hub"], v["web_offset_mid"], v["web_offset_rim"])
        - max(v["web_thickness_hub"], v["web_thickness_rim"]) / 2,
    )
    if positions:
        outer = max(positions) + w / 2
        _check(
            path,
            "brake_disc_y",
            y,
            outer <= wheel_inner,
            f"discs between the wheels: outer disc face at {outer:g} m must not pass the wheel's "
            f"inner face at {wheel_inner:g} m ('hub_inner_y', 'rim_inner_face_y', web)",
        )
    discs = [
        Attachment(
            "brake_disc", yd, v["brake_disc_mass"], v["brake_disc_diametral_inertia"], v["brake_disc_polar_inertia"]
        )
        for yd in positions
    ]
    boxes = [
        Attachment("axle_box", side * v["journal_centre_y"], v["axle_box_mass"], v["axle_box_diametral_inertia"], 0.0)
        for side in (-1, 1)
    ]
    return tuple(a for a in discs + boxes if a.mass > 0 or a.diametral > 0 or a.polar > 0)


def map_web_nodes(geometry, points):
    """Mesh points ``(r, y)`` with the reference web band moved onto the real web, along y only.

    For a node at radius a <= r <= b (the web's span) and |y| between the outer anchors
    ``E_lo(r)``, ``E_hi(r)`` (the hub's faces at a, the rim's at b, linear between), the map is
    piecewise linear in |y| through ``E_lo -> E_lo``, ``Y_lo -> y_in(r)``, ``Y_hi -> y_out(r)``,
    ``E_hi -> E_hi``: the reference band ``[Y_lo, Y_hi]`` (:attr:`~WheelsetGeometry.reference_web_y`)
    goes onto the web faces ``[y_in(r), y_out(r)]`` (:meth:`~WheelsetGeometry.web_faces`), the
    hub's and the rim's faces stay where they are. r never changes. The left wheel is mirrored.
    """
    g = geometry
    r, y = np.array(points, dtype=float)
    a, _, b = g.web_radii
    tol = 1e-12 * max(1.0, b)
    side, ay = np.sign(y), np.abs(y)
    s = np.clip((r - a) / (b - a), 0.0, 1.0)
    e_lo = g.hub_inner_y + (g.rim_y[0] - g.hub_inner_y) * s
    e_hi = g.hub_outer_y + (g.rim_y[1] - g.hub_outer_y) * s
    y_lo, y_hi = g.reference_web_y
    f_lo, f_hi = g.web_faces(r)
    moved = (r >= a - tol) & (r <= b + tol) & (ay >= e_lo) & (ay <= e_hi)
    new = ay.copy()
    below, band, above = ay < y_lo, (ay >= y_lo) & (ay <= y_hi), ay > y_hi
    with np.errstate(divide="ignore", invalid="ignore"):
        new = np.where(below, e_lo + (ay - e_lo) * (f_lo - e_lo) / (y_lo - e_lo), new)
        new = np.where(band, f_lo + (ay - y_lo) * (f_hi - f_lo) / (y_hi - y_lo), new)
        new = np.where(above, e_hi - (e_hi - ay) * (e_hi - f_hi) / (e_hi - y_hi), new)
    y_new = np.where(moved, side * new, y)
    return np.vstack([r, y_new])


def wheelset_mesh(geometry, refinement):
    """Meridian mesh of the wheelset (both wheels), refined ``refinement`` times.

    The structured grid of the reference section (:meth:`WheelsetGeometry.inside`); unless the
    web is straight and uniform, its web nodes are moved onto the real web
    (:func:`map_web_nodes`) before refinement, and a cell with a non-positive corner Jacobian
    raises ``ValueError``.
    """
    r, y = geometry.breakpoints()
    if geometry.web_is_straight_uniform:
        return meridian_mesh(r, y, geometry.inside, refinement=refinement)
    base = meridian_mesh(r, y, geometry.inside)
    mesh = MeshQuad(map_web_nodes(geometry, base.p), base.t)
    jacobian = quad_corner_jacobians(mesh)
    if not np.all(jacobian > 0):
        bad = np.unique(np.nonzero(jacobian <= 0)[1])
        raise ValueError(
            f"wheelset_mesh: {bad.size} cell(s) of the mapped web mesh invert or collapse "
            f"(corner Jacobian <= 0), e.g. near (r, y) = {mesh.p[:, mesh.t[0, bad[0]]]} m; "
            "a web face may meet a hub or rim face at its corner"
        )
    return mesh.refined(refinement) if refinement else mesh


@dataclass
class HarmonicModes:
    """Modes of one circumferential harmonic on the meridian mesh.

    ``phi`` columns are the (U_r, U_theta, U_y) amplitudes in the dof order of ``basis``,
    mass-normalised with the 3-D mass ``M``; the first ``n_rigid`` columns are rigid-body modes.
    """

    harmonic: int
    basis: Basis
    K: sp.spmatrix
    M: sp.spmatrix
    frequency: np.ndarray  # [Hz]
    phi: np.ndarray
    n_rigid: int


def axis_constraints(basis, harmonic, atol=1e-12):
    """Sparse map ``T`` (full dofs x free dofs) imposing regularity on the axis r = 0.

    A single-valued displacement on the axis requires U_r = U_theta = 0 for n = 0, U_y = 0 and
    U_theta = -U_r for n = 1, and U_r = U_theta = U_y = 0 for n >= 2. Identity without axis nodes.
    """
    Ur, Ut, Uy = basis.split_indices()
    on_axis = np.abs(basis.doflocs[0, Ur]) < atol
    N = basis.N
    tied = {}  # dependent dof -> (master dof, factor); master None = fixed to zero
    if np.any(on_axis):
        fixed = {0: (Ur, Ut), 1: (Uy,)}.get(harmonic, (Ur, Ut, Uy))
        for comp in fixed:
            tied.update({d: (None, 0.0) for d in comp[on_axis]})
        if harmonic == 1:
            tied.update({t: (r, -1.0) for r, t in zip(Ur[on_axis], Ut[on_axis])})
    free = np.setdiff1d(np.arange(N), np.fromiter(tied, dtype=int, count=len(tied)))
    column = np.full(N, -1)
    column[free] = np.arange(len(free))
    rows, cols, vals = list(free), list(column[free]), [1.0] * len(free)
    for dof, (master, factor) in tied.items():
        if master is not None:
            rows.append(dof), cols.append(column[master]), vals.append(factor)
    return sp.csc_matrix((vals, (rows, cols)), shape=(N, len(free)))


def rigid_fields(basis, harmonic):
    """Exact rigid-body fields of the harmonic, one column each, at the dofs of ``basis``.

    n = 1: translation (U_r, U_theta, U_y) = (1, -1, 0) and rotation about the wheelset centre
    (y, -y, -r); n = 0: axial translation (0, 0, 1) and spin (0, r, 0); none for n >= 2.
    """
    Ur, Ut, Uy = basis.split_indices()
    r, y = basis.doflocs[:, Ur]
    fields = {1: [(1.0, -1.0, 0.0), (y, -y, -r)], 0: [(0.0, 0.0, 1.0), (0.0, r, 0.0)]}.get(harmonic, [])
    R = np.zeros((basis.N, len(fields)))
    for k, (ar, at, ay) in enumerate(fields):
        R[Ur, k], R[Ut, k], R[Uy, k] = ar, at, ay
    return R


def harmonic_matrices(basis, harmonic, E, nu, rho, *, geometry=None):
    """Stiffness and mass matrices ``(K, M)`` (CSC) of one harmonic of a body of revolution on
    ``basis`` (:func:`fem.forms.stiffness`, :func:`fem.forms.mass`); with a ``geometry`` that has
    attachments, their mass (:func:`attachment_mass`) is added to ``M``."""
    K = asm(stiffness, basis, harmonic=harmonic, E=E, nu=nu).tocsc()
    M = asm(mass, basis, harmonic=harmonic, rho=rho).tocsc()
    if geometry is not None and geometry.attachments:
        M = (M + attachment_mass(basis, geometry, harmonic)).tocsc()
    return K, M


def harmonic_modes(mesh, harmonic, E, nu, rho, max_frequency, *, geometry=None):
    """Free-free modes below ``max_frequency`` [Hz] of one harmonic of a body of revolution.

    The rigid-body eigenvectors returned by the solver (a mixture within their null space) are
    replaced by the exact rigid fields, M-orthogonalised and mass-normalised; the elastic modes
    are M-orthogonalised against them. With a ``geometry`` that has attachments, their mass
    (:func:`attachment_mass`) is added to ``M``.
    """
    basis = Basis(mesh, ElementVector(ElementQuad2(), 3))
    K, M = harmonic_matrices(basis, harmonic, E, nu, rho, geometry=geometry)
    T = axis_constraints(basis, harmonic)
    frequency, phi = solve_modes((T.T @ K @ T).tocsc(), (T.T @ M @ T).tocsc(), max_frequency)
    phi = T @ phi
    R = rigid_fields(basis, harmonic)
    n_rigid = int(np.sum(frequency < RIGID_MODE_FREQUENCY))
    if n_rigid != R.shape[1]:
        raise RuntimeError(
            f"harmonic {harmonic}: {n_rigid} modes below {RIGID_MODE_FREQUENCY} Hz, "
            f"expected {R.shape[1]} rigid-body modes"
        )
    R = _m_orthonormalise(R, M)
    elastic = phi[:, n_rigid:]
    elastic = elastic - R @ (R.T @ (M @ elastic))
    elastic = _m_orthonormalise(elastic, M)
    frequency[:n_rigid] = 0.0
    return HarmonicModes(harmonic, basis, K, M, frequency, np.hstack([R, elastic]), n_rigid)


def attachment_mass(basis, geometry, harmonic):
    """Mass matrix [kg] of the rigid attachments of ``geometry`` in the dofs of ``basis``.

    Each attachment (mass m, diametral inertia J_d, polar inertia J_p) is a rigid body carried by
    the axle section at its position y_a, moving with the section's centreline quantities
    (:func:`centreline_operators`, rows ``D``, ``S``, ``A``, ``T`` at y_a). Its kinetic energy in
    each harmonic is

        n = 1:  T = 1/2 m w'^2 + 1/2 J_d s'^2      ->  M_a = m D.T D + J_d S.T S
        n = 0:  T = 1/2 m u'^2 + 1/2 J_p phi'^2    ->  M_a = m A.T A + J_p T.T T

    (w section-mean deflection and s section rotation in the plane of the n = 1 mode; u axial
    displacement and phi twist for n = 0). On the exact rigid fields D u = 1 (translation) and
    D u = y_a, S u = 1 (rotation about the centre), so the rigid modes gain exactly m, and
    m y_a^2 + J_d (parallel axes) or J_p. A rigid attachment does not move with n >= 2 (the axle
    section does not deform in those harmonics as a beam): zero. The attachment adds no stiffness.
    """
    g = geometry
    if harmonic >= 2 or not g.attachments:
        return sp.csc_matrix((basis.N, basis.N))
    y = np.array([a.y for a in g.attachments])
    deflection, slope, axial, twist = centreline_operators(basis, g, y)
    translational = sp.diags([a.mass for a in g.attachments])
    rotary = sp.diags([a.diametral if harmonic == 1 else a.polar for a in g.attachments])
    T, R = (deflection, slope) if harmonic == 1 else (axial, twist)
    return (T.T @ translational @ T + R.T @ rotary @ R).tocsc()


def _m_orthonormalise(V, M):
    """Columns of ``V`` made M-orthonormal in order (modified Gram-Schmidt)."""
    V = np.array(V, dtype=float)
    for k in range(V.shape[1]):
        for j in range(k):
            V[:, k] -= V[:, j] * (V[:, j] @ (M @ V[:, k]))
        V[:, k] /= np.sqrt(V[:, k] @ (M @ V[:, k]))
    return V


def tread_operators(basis, geometry, y, step=TREAD_STEP):
    """Sparse maps from the dofs of ``basis`` to the tread field at ``r = rolling_radius``, axial
    positions ``y``: ``(U_r, U_t, U_y, dU_r/dy, dU_t/dy)``, each ``len(y) x basis.N``; the
    derivatives by central differences over ``+-step`` [m] (inside the rim, checked).
    """
    y = np.asarray(y, dtype=float)
    lo, hi = geometry.rim_y
    if not np.all((np.abs(y) - step > lo) & (np.abs(y) + step < hi)):
        raise ValueError(f"tread_operators: y = {y.tolist()} m +- {step:g} m leaves the rim [{lo:g}, {hi:g}] m")
    r = np.full(3 * y.size, geometry.rolling_radius)
    yq = np.concatenate([y, y - step, y + step])
    P = Basis(basis.mesh, ElementQuad2()).probes(np.vstack([r, yq])).tocsr()
    n = y.size
    at, below, above = P[:n], P[n : 2 * n], P[2 * n :]
    Ur, Ut, Uy = basis.split_indices()

    def field(rows, idx):
        out = sp.lil_matrix((n, basis.N))
        out[:, idx] = rows
        return out.tocsr()

    difference = (above - below) / (2 * step)
    return field(at, Ur), field(at, Ut), field(at, Uy), field(difference, Ur), field(difference, Ut)


def tread_motion(values, plane):
    """Motion of the nominal contact point (the lowest point of the rolling circle) of an n = 1
    field in ``plane``, from the tread values ``(U_r, U_t, U_y, dU_r/dy, dU_t/dy)`` at the wheels
    (:func:`tread_operators`, each ``(n_wheels, n)``).

    With ``u_r = U_r cos(theta)``, ``u_theta = U_t sin(theta)``, ``u_y = U_y cos(theta)``, theta
    from the mode's plane direction: a vertical-plane field moves the lowest point by ``(0, -U_y,
    U_r)`` and rolls the tread line by ``dU_r/dy``; a lateral-plane field (the same field turned
    90 degrees about y) moves it by ``(-U_t, 0, 0)`` and yaws it by ``dU_t/dy``. Returns
    ``(displacement (n, n_wheels, 3) [x, y, z], rotation (n, n_wheels, 2) [roll, yaw])``.
    """
    Ur, Ut, Uy, dUr, dUt = (np.asarray(v, dtype=float).T for v in values)  # (n, n_wheels)
    zero = np.zeros_like(Ur)
    if plane == "vertical":
        return np.stack([zero, -Uy, Ur], axis=-1), np.stack([dUr, zero], axis=-1)
    if plane == "lateral":
        return np.stack([-Ut, zero, zero], axis=-1), np.stack([zero, dUt], axis=-1)
    raise ValueError(f"tread_motion: plane must be 'vertical' or 'lateral', got {plane!r}")


def spinning_bodies(geometry):
    """``(names, y [m], polar inertia [kg m2])`` of the bodies that spin with the axle besides its
    own sections (:mod:`fem.polar_inertia`): the two wheels, at their centres
    (:func:`wheel_properties`), then the attachments with polar inertia (brake discs)."""
    _, yc, polar, _ = wheel_properties(geometry)
    spinning = [a for a in geometry.attachments if a.polar > 0]
    names = ["left_wheel", "right_wheel"] + [f"{a.name}_{i + 1}" for i, a in enumerate(spinning)]
    return names, np.array([-yc, yc] + [a.y for a in spinning]), np.array([polar, polar] + [a.polar for a in spinning])


def spinning_tilt_operators(basis, geometry):
    """Sparse map (bodies x ``basis.N``) from an n = 1 field to the tilt of each body of
    :func:`spinning_bodies` [rad per unit field]: the wheels' polar-inertia-weighted mean tilt
    (:func:`fem.polar_inertia.wheel_tilt_operators`), an attachment's the centreline slope at its
    position (:func:`centreline_operators`)."""
    _, y, _ = spinning_bodies(geometry)
    rows = [wheel_tilt_operators(basis, geometry)]
    if y.size > 2:
        rows.append(centreline_operators(basis, geometry, y[2:])[1])
    return sp.vstack(rows).tocsr()


def centreline_operators(basis, geometry, y):
    """Sparse maps from the dofs of ``basis`` to the centreline quantities at axial positions ``y``.

    Returns ``(deflection, slope, axial, twist)``, each ``len(y) x basis.N``, the radial integrals
    of the module docstring over the axle section (bore to local axle radius), evaluated by
    3-point Gauss-Legendre quadrature between the radial grid lines of the mesh (exact for the
    quadratic elements).
    """
    y = np.asarray(y, dtype=float)
    grid_r = np.unique(basis.mesh.p[0])
    xi, wi = np.polynomial.legendre.leggauss(3)
    rb = geometry.bore_radius
    rows, r_pts, y_pts, w_pts = [], [], [], []
    for s, (ys, R) in enumerate(zip(y, geometry.axle_radius(y))):
        edges = grid_r[(grid_r >= rb) & (grid_r <= R)]
        lo, hi = edges[:-1, None], edges[1:, None]
        r_pts.append(((lo + hi) / 2 + (hi - lo) / 2 * xi).ravel())
        w_pts.append(((hi - lo) / 2 * wi).ravel())
        y_pts.append(np.full(r_pts[-1].size, ys))
        rows.append(np.full(r_pts[-1].size, s))
    rows, r, yq, w = (np.concatenate(a) for a in (rows, r_pts, y_pts, w_pts))
    P = Basis(basis.mesh, ElementQuad2()).probes(np.vstack([r, yq])).tocsr()
    Ur, Ut, Uy = basis.split_indices()
    component = {
        c: sp.csr_matrix((np.ones(len(idx)), (np.arange(len(idx)), idx)), shape=(len(idx), basis.N))
        for c, idx in (("r", Ur), ("t", Ut), ("y", Uy))
    }
    R = geometry.axle_radius(y)[rows]
    area, inertia = R**2 - rb**2, R**4 - rb**4

    def integral(weight, field):
        W = sp.csr_matrix((weight, (rows, np.arange(len(rows)))), shape=(len(y), len(rows)))
        return (W @ P @ field).tocsr()

    deflection = integral(w * r / area, component["r"] - component["t"])
    slope = integral(-4 * w * r**2 / inertia, component["y"])
    axial = integral(2 * w * r / area, component["y"])
    twist = integral(4 * w * r**2 / inertia, component["t"])
    return deflection, slope, axial, twist


ORDINALS = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth")
RIGID_LABELS = {
    (1, "vertical"): ("rigid_vertical_translation", "rigid_roll"),
    (1, "lateral"): ("rigid_longitudinal_translation", "rigid_yaw"),
    (0, "axisymmetric"): ("rigid_lateral_translation", "rigid_spin"),
}


@dataclass
class ModeShapes:
    """Modes with their centreline shapes, lowest first (module docstring).

    Shapes are per unit modal coordinate [m] of a mode with unit modal mass [kg]: deflection and
    axial displacement are dimensionless, slope and twist in rad m-1. ``deflection`` and ``slope``
    have a last axis (x, z); ``point_*`` are the same quantities at :data:`POINTS`.
    """

    frequency: np.ndarray
    label: list
    harmonic: np.ndarray
    plane: list
    axle_position: np.ndarray
    deflection: np.ndarray
    slope: np.ndarray
    axial: np.ndarray
    twist: np.ndarray
    point_y: np.ndarray
    point_deflection: np.ndarray
    point_slope: np.ndarray
    point_axial: np.ndarray
    point_twist: np.ndarray
    tread_displacement: np.ndarray  # (mode, wheel, [x, y, z]) of the nominal contact point, dimensionless
    tread_rotation: np.ndarray  # (mode, wheel, [roll, yaw]) of the tread there [rad m-1]
    spinning_body_tilt: np.ndarray  # (mode, body, [x, z]) tilt of the spinning bodies [rad m-1]


@dataclass
class WheelsetModes(ModeShapes):
    """Free-free wheelset modes (:class:`ModeShapes`) with the mass properties of the assembled wheelset."""

    total_mass: float  # [kg], with the attachments
    wheel: dict  # mass [kg], centre_y [m], polar_inertia, diametral_inertia [kg m2]
    n_dof: int  # unknowns per harmonic
    diametral_inertia: float = float("nan")  # [kg m2] about the centre of mass, across the axle (roll, yaw)
    polar_inertia: float = float("nan")  # [kg m2] about the axle (spin), with the attachments
    attached_mass: float = 0.0  # [kg] of the rigid attachments (brake discs, axle boxes)


def mode_sign(values, y):
    """+1 or -1: the sign that makes the largest-magnitude entry of ``values`` at ``y < 0`` positive.

    The sign convention of the modes (centreline deflection for n = 1, the FE vector for n = 0).
    Searching one side of the mirror plane y = 0 only, an antisymmetric shape cannot tie between
    its equal and opposite extremes at -y and +y; an exact tie within that side goes to the
    lowest index.
    """
    values, left = np.asarray(values), np.flatnonzero(np.asarray(y) < 0)
    return 1.0 if values[left[np.argmax(np.abs(values[left]))]] >= 0 else -1.0


def _mirror_sign(values, y):
    """+1 if ``values(y)`` is even about y = 0, -1 if odd (by the larger projection)."""
    flipped = np.interp(-y, y, values)
    return 1 if np.abs(values + flipped).sum() >= np.abs(values - flipped).sum() else -1


def wheelset_modes(geometry, *, max_frequency, refinement, n_axle_samples, max_harmonic=8):
    """All free-free modes below ``max_frequency`` [Hz] of the wheelset, both planes.

    Harmonics n = 0, 1, 2, ... are solved until one n >= 2 has no mode below the limit. Every
    n >= 1 mode enters twice: for n = 1 as the vertical-plane (deflection z) and lateral-plane
    (deflection x) members; for n >= 2 as orientations ``a`` (cos n theta from z) and ``b``.
    """
    mesh = wheelset_mesh(geometry, refinement)
    y = np.linspace(-geometry.axle_half_length, geometry.axle_half_length, n_axle_samples)
    py = np.array([-1, 1, -1, 1]) * np.repeat([geometry.rolling_circle_y, geometry.journal_centre_y], 2)
    rows = []
    for n in range(max_harmonic + 1):
        h = harmonic_modes(mesh, n, geometry.E, geometry.nu, geometry.rho, max_frequency, geometry=geometry)
        if n >= 2 and len(h.frequency) == 0:
            break
        if n == 1:  # 3-D mass = modal mass of the unit translation field; diametral: of the rotation
            translation, rotation = rigid_fields(h.basis, 1).T
            total = float(translation @ h.M @ translation)
            diametral_total = float(rotation @ h.M @ rotation)  # about y = 0, the centre of mass
        if n == 0:  # polar inertia: modal mass of the unit spin field
            spin = rigid_fields(h.basis, 0)[:, 1]
            polar_total = float(spin @ h.M @ spin)
        ops = centreline_operators(h.basis, geometry, np.concatenate([y, py]))
        shapes = [op @ h.phi for op in ops]  # deflection, slope, axial, twist; (samples + points) x modes
        tread = [op @ h.phi for op in tread_operators(h.basis, geometry, py[:2])] if n == 1 else None
        tilt = spinning_tilt_operators(h.basis, geometry) @ h.phi if n == 1 else None
        rows += _harmonic_rows(h, shapes, y, geometry, tread=tread, tilt=tilt)
    rows.sort(key=lambda row: (row["frequency"], row["harmonic"]))
    n_y = len(y)
    deflection, slope, axial, twist = (
        np.array([row[key] for row in rows]) for key in ("deflection", "slope", "axial", "twist")
    )
    mw, yc, polar, diametral = wheel_properties(geometry)
    return WheelsetModes(
        frequency=np.array([r["frequency"] for r in rows]),
        label=[r["label"] for r in rows],
        harmonic=np.array([r["harmonic"] for r in rows]),
        plane=[r["plane"] for r in rows],
        axle_position=y,
        deflection=deflection[:, :n_y],
        slope=slope[:, :n_y],
        axial=axial[:, :n_y],
        twist=twist[:, :n_y],
        point_y=py,
        point_deflection=deflection[:, n_y:],
        point_slope=slope[:, n_y:],
        point_axial=axial[:, n_y:],
        point_twist=twist[:, n_y:],
        tread_displacement=np.array([r["tread_displacement"] for r in rows]),
        tread_rotation=np.array([r["tread_rotation"] for r in rows]),
        spinning_body_tilt=np.array([r["spinning_body_tilt"] for r in rows]),
        total_mass=total,
        wheel=dict(mass=mw, centre_y=yc, polar_inertia=polar, diametral_inertia=diametral),
        n_dof=h.basis.N,
        diametral_inertia=diametral_total,
        polar_inertia=polar_total,
        attached_mass=float(sum(a.mass for a in geometry.attachments)),
    )


def _harmonic_rows(h, shapes, y, geometry, tread=None, tilt=None):
    """One record per 3-D mode of harmonic ``h``: frequency, label, plane, centreline shapes and,
    for n = 1 with ``tread`` (:func:`tread_operators` applied to ``h.phi``), the tread motion at
    the wheels (:func:`tread_motion`), with ``tilt`` (:func:`spinning_tilt_operators` applied to
    ``h.phi``) the tilt of the spinning bodies in the mode's plane (zero otherwise)."""
    n, n_y = h.harmonic, len(y)
    deflection, slope, axial, twist = shapes
    Ur, Ut, Uy = h.basis.split_indices()
    r_dof, y_dof = h.basis.doflocs[:, Ur]
    rim = r_dof > geometry.rim_inner_radius
    n_bodies = len(spinning_bodies(geometry)[0])
    rows, counts = [], {}
    for k in range(len(h.frequency)):
        if n == 1:
            sign = mode_sign(deflection[:n_y, k], y)
        elif n == 0:
            sign = mode_sign(h.phi[:, k], h.basis.doflocs[1])
        else:
            sign = 1.0
        d, s, a, t = (sign * x[:, k] for x in (deflection, slope, axial, twist))
        if k < h.n_rigid:
            base = None
        elif n == 1:
            even = _mirror_sign(d[:n_y], y) > 0
            base = "bending_even" if even else "bending_odd"
        elif n == 0:
            phi = h.phi[:, k]
            torsional = phi[Ut] @ (h.M[Ut][:, Ut] @ phi[Ut])  # kinetic share of u_theta (phi.T M phi = 1)
            if torsional > 0.5:
                base = "torsion"
            else:
                left, right = (np.mean(phi[Uy][rim & (s_ * y_dof > 0)]) for s_ in (-1, 1))
                base = "umbrella_in_phase" if left * right > 0 else "umbrella_anti_phase"
        else:
            base = f"disc_n{n}"
        planes = {1: ("vertical", "lateral"), 0: ("axisymmetric",)}.get(n, ("a", "b"))
        for plane in planes:
            zero = np.zeros_like(d)
            if n == 1:
                pair = (zero, d) if plane == "vertical" else (d, zero)
                spair = (zero, s) if plane == "vertical" else (s, zero)
            else:
                pair, spair = (zero, zero), (zero, zero)
            if n == 1 and tread is not None:
                displacement, rotation = tread_motion([sign * t[:, k : k + 1] for t in tread], plane)
                displacement, rotation = displacement[0], rotation[0]
            else:
                displacement, rotation = np.zeros((2, 3)), np.zeros((2, 2))
            body_tilt = np.zeros((n_bodies, 2))  # (body, [x, z])
            if n == 1 and tilt is not None:
                body_tilt[:, 1 if plane == "vertical" else 0] = sign * tilt[:, k]
            rows.append(
                dict(
                    frequency=h.frequency[k],
                    harmonic=n,
                    plane=plane,
                    base=base,
                    rigid_index=k,
                    deflection=np.stack(pair, axis=-1),
                    slope=np.stack(spair, axis=-1),
                    axial=a if n == 0 else zero,
                    twist=t if n == 0 else zero,
                    tread_displacement=displacement,
                    tread_rotation=rotation,
                    spinning_body_tilt=body_tilt,
                )
            )
    for row in rows:
        row["label"] = _label(row, counts)
    return rows


def _label(row, counts):
    """Unique mode label, e.g. ``first_bending_vertical``, ``torsion``, ``disc_n2_1_a``."""
    n, plane, base = row["harmonic"], row["plane"], row["base"]
    if base is None:
        return RIGID_LABELS[(n, plane)][row["rigid_index"]]
    key = (base, plane)
    counts[key] = counts.get(key, 0) + 1
    i = counts[key]
    if base.startswith("bending"):
        order = 2 * i - 1 if base == "bending_even" else 2 * i  # even shapes: 1st, 3rd...; odd: 2nd...
        return f"{ORDINALS[order - 1]}_bending_{plane}"
    if base.startswith("disc"):
        return f"{base}_{i}_{plane}"
    return base if i == 1 else f"{base}_{i}"


def ring_line_load(basis, *, r, y, force):
    """Harmonic-1 load vector of a radial ring line load ``q(theta) = q0 cos(theta)`` at ``(r, y)``.

    The line load [N m-1] acts on the circle of radius ``r`` [m] in the plane ``y`` [m]; its
    resultant along the plane of the mode (theta = 0) is ``int q0 cos^2(theta) r dtheta =
    pi q0 r = force`` [N]. Its virtual work on ``v_r = V_r cos(theta)`` is ``pi q0 r V_r(r, y)``,
    so the load vector is ``force`` times the value of U_r at the point. A bearing or contact
    load confined to part of the circumference has this as its n = 1 component when its
    resultant is the same.
    """
    P = Basis(basis.mesh, ElementQuad2()).probes(np.array([[r], [y]], dtype=float)).tocsr()
    f = np.zeros(basis.N)
    Ur = basis.split_indices()[0]
    f[Ur] = force * P.toarray()[0]
    return f


def ring_band_load(basis, *, r, y_lo, y_hi, force):
    """Harmonic-1 load vector of a radial traction ``p(theta) = p0 cos(theta)`` on a cylinder band.

    The traction [Pa] acts on the surface of radius ``r`` [m] over ``y_lo < y < y_hi`` [m]; its
    resultant along the plane of the mode is ``pi p0 r (y_hi - y_lo) = force`` [N], and its load
    vector is ``force / (y_hi - y_lo) int U_r(r, y) dy``, integrated by 3-point Gauss-Legendre
    quadrature between the axial grid lines of the mesh (exact for the quadratic elements).
    """
    if not y_hi > y_lo:
        raise ValueError(f"ring_band_load: y_hi = {y_hi:g} m must exceed y_lo = {y_lo:g} m")
    grid_y = np.unique(basis.mesh.p[1])
    edges = np.unique(np.concatenate([[y_lo, y_hi], grid_y[(grid_y > y_lo) & (grid_y < y_hi)]]))
    xi, wi = np.polynomial.legendre.leggauss(3)
    lo, hi = edges[:-1, None], edges[1:, None]
    yq = ((lo + hi) / 2 + (hi - lo) / 2 * xi).ravel()
    w = ((hi - lo) / 2 * wi).ravel()
    P = Basis(basis.mesh, ElementQuad2()).probes(np.vstack([np.full(yq.size, r), yq])).tocsr()
    f = np.zeros(basis.N)
    Ur = basis.split_indices()[0]
    f[Ur] = force / (y_hi - y_lo) * (P.T @ w)
    return f


def free_free_static(basis, load, harmonic, E, nu, rho, *, geometry=None, matrices=None):
    """Static displacement of a free body of revolution under a self-equilibrated harmonic load.

    Solves ``K u = f`` with the rigid-body part removed by the constraints ``R.T M u = 0``
    (Lagrange multipliers), ``R`` the exact rigid fields of the harmonic (:func:`rigid_fields`),
    after the axis conditions (:func:`axis_constraints`). The constrained solution is the
    elastic-mode expansion ``u = sum_k phi_k (phi_k . f) / omega_k^2`` over *all* elastic modes,
    so a truncated modal sum converges to it. ``rho`` [kg m-3] and, with a ``geometry`` that has
    attachments, their mass (:func:`attachment_mass`, as in :func:`harmonic_modes`) only weight
    the constraint.

    ``matrices``: ``(K, M)`` of the harmonic on ``basis`` (:func:`harmonic_matrices`, e.g. the
    ``K``, ``M`` of its :class:`HarmonicModes`), for several loads on one body without assembling
    them anew.

    Raises ``ValueError`` if ``f`` is not balanced, i.e. if its resultant force or moment
    (``R.T f``) exceeds 1e-9 of the total applied load ``sum |f|`` [N].
    """
    K, M = harmonic_matrices(basis, harmonic, E, nu, rho, geometry=geometry) if matrices is None else matrices
    T = axis_constraints(basis, harmonic)
    R = rigid_fields(basis, harmonic)
    f = np.asarray(load, dtype=float)
    unbalance = R.T @ f  # resultant force [N] and moment about the centre [N m] of the load
    scale = np.abs(f).sum() * np.maximum(1.0, np.abs(R).max(axis=0))
    if np.any(np.abs(unbalance) > 1e-9 * scale):
        raise ValueError(
            f"free_free_static: the load is not self-equilibrated (rigid-field work "
            f"R.T f = {unbalance}); a free body has no static solution"
        )
    C = sp.csc_matrix(T.T @ (M @ R))
    saddle = sp.bmat([[T.T @ K @ T, C], [C.T, None]], format="csc")
    solution = spsolve(saddle, np.concatenate([T.T @ f, np.zeros(R.shape[1])]))
    return T @ solution[: T.shape[1]]


@dataclass
class StaticBending:
    """Free-free static bending of the wheelset under the four-point vertical load set.

    Deflections [m] are in z (positive up), slopes in rad; ``point_*`` at :data:`POINTS`, where
    ``point_deflection`` is the axle-centreline value and ``load_point_deflection`` the
    displacement work-conjugate to the applied load (the tread under the wheel load, the mean over
    the journal surface under the bearing load). Rigid motion is removed by M-orthogonality.
    """

    axle_position: np.ndarray
    deflection: np.ndarray
    slope: np.ndarray
    point_y: np.ndarray
    point_deflection: np.ndarray
    point_slope: np.ndarray
    load_point_deflection: np.ndarray
    wheel_force: float  # [N]
    journal_force: float  # [N]


def four_point_load(basis, geometry, *, wheel_force, journal_force):
    """Harmonic-1 load vector [N] of the vertical wheel and journal loads on the wheelset.

    Each wheel: ``+wheel_force`` [N] (upward, the rail reaction) as a radial cos(theta) ring line
    load on the tread at the rolling circle, ``r = rolling_radius``, ``y = +/- rolling_circle_y``
    (:func:`ring_line_load`). Each journal: ``-journal_force`` [N] (downward, the axle-box load)
    as a radial cos(theta) traction over the journal surface, ``r`` = journal radius,
    ``dust_guard_outer_y < |y| < axle_half_length`` (:func:`ring_band_load`). The cos(theta)
    distributions are the n = 1 components of the contact and bearing loads; each ring's resultant
    equals its force, along z (the plane of the vertical-plane modes).
    """
    g = geometry
    journal_radius, journal_lo = g.axle_segments[-1][1], g.axle_segments[-2][0]
    f = np.zeros(basis.N)
    for side in (-1, 1):
        f += ring_line_load(basis, r=g.rolling_radius, y=side * g.rolling_circle_y, force=wheel_force)
        y_lo, y_hi = sorted((side * journal_lo, side * g.axle_half_length))
        f += ring_band_load(basis, r=journal_radius, y_lo=y_lo, y_hi=y_hi, force=-journal_force)
    return f


def static_bending(geometry, *, wheel_force, journal_force, refinement, n_axle_samples):
    """FE static bending of the free wheelset (harmonic n = 1): wheels pushed up, journals down.

    The load set is :func:`four_point_load`. It is balanced only for ``wheel_force ==
    journal_force`` (the wheelset's own weight is not included); the rigid-body part of the
    solution is removed by M-orthogonality to the rigid fields (:func:`free_free_static`), so the
    result is the complete elastic-mode sum ``sum_k phi_k (phi_k . f) / omega_k^2``.

    Parameters
    ----------
    geometry : WheelsetGeometry
    wheel_force, journal_force : float [N], magnitudes of the load at each wheel and journal
    refinement : int, mesh refinement (:func:`wheelset_mesh`)
    n_axle_samples : int, points along the axle for the centreline deflection

    Returns
    -------
    StaticBending
        Centreline deflection and slope (:func:`centreline_operators`, the same operators as the
        mode shapes) along the axle and at the wheels and journals.
    """
    for name, value in (("wheel_force", wheel_force), ("journal_force", journal_force)):
        if not (np.isfinite(value) and value > 0):
            raise ValueError(f"static_bending: '{name}' = {value!r}: expected a positive force [N]")
    if not np.isclose(wheel_force, journal_force, rtol=1e-12, atol=0):
        raise ValueError(
            f"static_bending: 'wheel_force' = {wheel_force:g} N and 'journal_force' = "
            f"{journal_force:g} N must be equal for the free wheelset to be in equilibrium"
        )
    g = geometry
    basis = Basis(wheelset_mesh(g, refinement), ElementVector(ElementQuad2(), 3))
    f = four_point_load(basis, g, wheel_force=wheel_force, journal_force=journal_force)
    u = free_free_static(basis, f, 1, g.E, g.nu, g.rho, geometry=g)
    y = np.linspace(-g.axle_half_length, g.axle_half_length, n_axle_samples)
    py = np.array([-1, 1, -1, 1]) * np.repeat([g.rolling_circle_y, g.journal_centre_y], 2)
    deflection, slope, _, _ = centreline_operators(basis, g, np.concatenate([y, py]))
    w, s = deflection @ u, slope @ u
    journal_radius, journal_lo = g.axle_segments[-1][1], g.axle_segments[-2][0]
    tread = [ring_line_load(basis, r=g.rolling_radius, y=yw, force=1.0) @ u for yw in py[:2]]
    bands = [sorted((side * journal_lo, side * g.axle_half_length)) for side in (-1, 1)]
    journal = [ring_band_load(basis, r=journal_radius, y_lo=a, y_hi=b, force=1.0) @ u for a, b in bands]
    n = len(y)
    return StaticBending(
        axle_position=y,
        deflection=w[:n],
        slope=s[:n],
        point_y=py,
        point_deflection=w[n:],
        point_slope=s[n:],
        load_point_deflection=np.array(tread + journal),
        wheel_force=float(wheel_force),
        journal_force=float(journal_force),
    )
