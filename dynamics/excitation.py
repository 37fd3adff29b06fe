"""Track irregularities: harmonic, band-limited white-noise roughness, spectra, measured files.

Every excitation answers, for an array of distances ``s`` along the track [m] and a rail side
(``"left"`` or ``"right"``, looking in the direction of travel), the irregularity and its
derivative along the track:

    z, dz_ds = excitation.vertical(s, side)    # [m], [1]
    y, dy_ds = excitation.lateral(s, side)     # [m], [1]

and, for points on either rail at once (the wheels of a vehicle, one call per time step),

    z, dz_ds, y, dy_ds = excitation.at_rails(s, right)   # right: bool array, True on the right rail

Signs (track frame: x in the direction of travel, y to the left, z upward): a positive
vertical irregularity raises the rail head; a positive lateral irregularity moves the rail head
to the left. Irregularities are fixed in space, so a wheel at ``s_w(t) = s_w0 + V t`` meets
``z(s_w)`` and the rate ``dz/dt = V dz/ds``. Each wheelset meets the excitation at its own
position: the caller passes each wheel's distance, and nothing else (no time lag or wheelset
index) is needed.

Random irregularities are generated once, on a periodic grid over the given length, by a
trigonometric series on the harmonics ``k_j = j / L`` of the generation length (spectral
representation with deterministic amplitudes and phases uniform on [0, 2 pi) from a seeded
``np.random.default_rng``), and evaluated by periodic cubic-spline interpolation. On a full
period the sample variance then equals the sum of the squared amplitudes over two exactly.

References
----------
German high-speed spectra: reference notes section 8 (key ``german_spectrum``). Spectral
representation: x(s) = sum_k sqrt(2 S(Omega_k) dOmega) cos(Omega_k s + theta_k), as in
Zhai's vehicle-track coupled dynamics (key ``zhai2007``). Harmonic and white-noise excitations of
the study: Zhong et al. (2013) (key ``zhong2013``).
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np
from scipy.interpolate import CubicSpline, PPoly

SIDES = ("left", "right")
COMPONENTS = ("vertical_profile", "cross_level", "alignment", "gauge")
FILE_COLUMNS = ("distance", "vertical left", "vertical right", "lateral left", "lateral right")
_COLUMN = {("vertical", "left"): 0, ("vertical", "right"): 1, ("lateral", "left"): 2, ("lateral", "right"): 3}


def _check_side(side):
    if side not in SIDES:
        raise ValueError(f"rail side must be one of {SIDES}, got {side!r}")


def _positive(name, value):
    if not (isinstance(value, (int, float)) and not isinstance(value, bool) and np.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a positive number, got {value!r}")
    return float(value)


def _non_negative(name, value):
    if not (isinstance(value, (int, float)) and not isinstance(value, bool) and np.isfinite(value) and value >= 0):
        raise ValueError(f"{name} must be a non-negative number, got {value!r}")
    return float(value)


# --------------------------------------------------------------------------------------------
# Harmonic irregularity (closed form)
# --------------------------------------------------------------------------------------------


@numba.njit(cache=True)
def _harmonic_profile(s, amplitude, wavenumber, lead_in, ramp_length, cosine, out):
    """``w f`` and its slope ``w' f + w f'`` at the distances ``s`` into ``out`` (2, points), for
    ``f = a sin(k x)`` (or ``a (1 - cos(k x)) / 2`` when ``cosine``), ``x = s - s0``, and the ramp
    ``w`` of :class:`HarmonicIrregularity` (a step at ``x = 0`` when ``ramp_length`` is 0)."""
    for p in range(s.size):
        x = s[p] - lead_in
        if cosine:
            f = amplitude * (1.0 - math.cos(wavenumber * x)) / 2.0
            df = amplitude * wavenumber * math.sin(wavenumber * x) / 2.0
        else:
            f, df = amplitude * math.sin(wavenumber * x), amplitude * wavenumber * math.cos(wavenumber * x)
        if ramp_length > 0.0:
            xi = min(max(x / ramp_length, 0.0), 1.0)
            w = (1.0 - math.cos(math.pi * xi)) / 2.0
            dw = math.pi / (2.0 * ramp_length) * math.sin(math.pi * xi) if 0.0 < xi < 1.0 else 0.0
        else:
            w, dw = (1.0 if x >= 0.0 else 0.0), 0.0
        out[0, p], out[1, p] = w * f, dw * f + w * df


class HarmonicIrregularity:
    """Single-wavelength irregularity, the same on both rails.

    ``shape="sine"`` (default): ``z = a w(s) sin(2 pi (s - s0) / lambda)``, peak-to-peak
    ``2 a``. ``shape="cosine"``: ``z = a w(s) (1 - cos(2 pi (s - s0) / lambda)) / 2``, peak-to-peak
    ``a``, mean ``a / 2``. ``s0`` is the lead-in distance (zero irregularity before it) and
    ``w`` a smooth ramp, ``w = (1 - cos(pi (s - s0) / L_r)) / 2`` over ``s0 <= s <= s0 + L_r``,
    1 beyond; it makes the onset continuous in value and slope so that the transient is clean.

    Zhong et al. (2013) state "harmonic irregularity, wavelength 1.18 m, amplitude 0.05 mm" on
    both rails without the formula (not readable in the available text); the sine form with
    ``a = 0.05 mm`` is used by default here. At 500 km/h the 1.18 m wavelength passes at
    117.7 Hz, the wheelset's first bending frequency.

    Parameters
    ----------
    wavelength : float [m]
    amplitude : float [m]
        ``a`` above.
    shape : {"sine", "cosine"}
    direction : {"vertical", "lateral"}
        Which irregularity the harmonic is; the other one is zero.
    lead_in : float [m]
        ``s0``.
    ramp_length : float [m]
        ``L_r``; 0 for no ramp.
    """

    def __init__(self, wavelength, amplitude, *, shape="sine", direction="vertical", lead_in=0.0, ramp_length=0.0):
        self.wavelength = _positive("wavelength", wavelength)
        self.amplitude = _non_negative("amplitude", amplitude)
        if shape not in ("sine", "cosine"):
            raise ValueError(f"shape must be 'sine' or 'cosine', got {shape!r}")
        if direction not in ("vertical", "lateral"):
            raise ValueError(f"direction must be 'vertical' or 'lateral', got {direction!r}")
        self.shape = shape
        self.direction = direction
        self.lead_in = _non_negative("lead_in", lead_in)
        self.ramp_length = _non_negative("ramp_length", ramp_length)

    def _profile(self, s):
        """The irregularity and its slope at ``s`` (:func:`_harmonic_profile`)."""
        s = np.asarray(s, dtype=float)
        out = np.empty((2,) + s.shape)
        self._profile_into(s, out)
        return out[0], out[1]

    def _profile_into(self, s, out):
        """:meth:`_profile` into ``out`` (2, ...) of the shape of ``s``, contiguous."""
        _harmonic_profile(
            s.ravel(),
            self.amplitude,
            2 * np.pi / self.wavelength,
            self.lead_in,
            self.ramp_length,
            self.shape == "cosine",
            out.reshape(2, -1),
        )

    def _zero(self, s):
        s = np.asarray(s, dtype=float)
        return np.zeros_like(s), np.zeros_like(s)

    def vertical(self, s, side):
        """Vertical irregularity [m] and its slope d/ds [1] at distances ``s`` [m]."""
        _check_side(side)
        return self._profile(s) if self.direction == "vertical" else self._zero(s)

    def lateral(self, s, side):
        """Lateral irregularity [m] and its slope d/ds [1] at distances ``s`` [m]."""
        _check_side(side)
        return self._profile(s) if self.direction == "lateral" else self._zero(s)

    def at_rails(self, s, right):
        """``(z, dz_ds, y, dy_ds)`` at distances ``s`` [m]; the rails are alike, ``right`` is unused."""
        s = np.asarray(s, dtype=float)
        out = np.zeros((4,) + s.shape)
        self._profile_into(s, out[:2] if self.direction == "vertical" else out[2:])
        return tuple(out)

    def kernel_operands(self):
        """The arguments of :func:`at_rails_kernel` for this irregularity (a compiled caller's
        :meth:`at_rails`)."""
        parameters = np.array(
            [self.amplitude, 2 * np.pi / self.wavelength, self.lead_in, self.ramp_length, self.shape == "cosine",
             self.direction == "lateral"], dtype=float,
        )  # fmt: skip
        return _HARMONIC, parameters, _NO_BREAKS, _NO_COEFFICIENTS


# --------------------------------------------------------------------------------------------
# Sampled irregularities (random realisations and files), cubic-spline interpolation
# --------------------------------------------------------------------------------------------


@numba.njit(cache=True)
def _piecewise_at_rails(breaks, coefficients, s, right, out):
    """``(z, dz_ds, y, dy_ds)`` of each point ``s[p]`` on its rail (``right[p]``) into ``out`` (4,
    points): the piecewise polynomials of :class:`SampledIrregularity` (``coefficients`` (order,
    intervals, 8), columns ``z_L, z_R, y_L, y_R`` and their slopes), each point in the interval
    ``breaks[i] <= s < breaks[i + 1]`` (the last one closed), summed by ascending powers of ``s -
    breaks[i]`` as ``scipy.interpolate.PPoly`` does, to the same bits. Returns False, with
    ``out`` incomplete, if a point lies outside ``[breaks[0], breaks[-1]]`` (or is NaN)."""
    last = breaks.size - 2
    order = coefficients.shape[0]
    for p in range(s.size):
        if not breaks[0] <= s[p] <= breaks[-1]:
            return False
        i = min(max(np.searchsorted(breaks, s[p], side="right") - 1, 0), last)
        d = s[p] - breaks[i]
        side = 1 if right[p] else 0
        for q in range(4):
            column = (4 if q % 2 else 0) + (2 if q >= 2 else 0) + side
            value, power = 0.0, 1.0
            for k in range(order):
                value = value + coefficients[order - k - 1, i, column] * power
                power *= d
            out[q, p] = value
    return True


_HARMONIC, _PIECEWISE = 0, 1  # kinds of at_rails_kernel
_NO_PARAMETERS, _NO_BREAKS, _NO_COEFFICIENTS = np.empty(0), np.empty(0), np.empty((0, 0, 8))


@numba.njit(cache=True)
def at_rails_kernel(operands, s, right, out):
    """``at_rails`` in compiled code: ``(z, dz_ds, y, dy_ds)`` of each point ``s[p]`` on its rail
    (``right[p]``) into ``out`` (4, points) for the ``kernel_operands()`` of an irregularity,
    ``(kind, parameters, breaks, coefficients)``: the closed form of :class:`HarmonicIrregularity`
    (:func:`_harmonic_profile` with ``parameters`` = amplitude, wavenumber, lead-in, ramp length,
    cosine, lateral) or the piecewise polynomials of :class:`SampledIrregularity`
    (:func:`_piecewise_at_rails`). Returns False, ``out`` incomplete, where a point lies outside
    the sampled range."""
    kind, parameters, breaks, coefficients = operands
    if kind == _PIECEWISE:
        return _piecewise_at_rails(breaks, coefficients, s, right, out)
    out[:] = 0.0
    first = 2 if parameters[5] != 0.0 else 0
    _harmonic_profile(
        s, parameters[0], parameters[1], parameters[2], parameters[3], parameters[4] != 0.0, out[first : first + 2]
    )
    return True


class SampledIrregularity:
    """Irregularities given at points along the track, interpolated by cubic splines.

    Parameters
    ----------
    distance : array_like, shape (n,) [m]
        Strictly increasing distances.
    vertical_left, vertical_right, lateral_left, lateral_right : array_like, shape (n,) [m]
        Irregularities of each rail at ``distance``.
    periodic : bool
        Periodic spline (first and last values equal: random realisations over one period);
        otherwise not-a-knot end conditions.
    source : str
        Description used in error messages (file name or generator).

    Queries outside ``[distance[0], distance[-1]]`` raise ``ValueError``.
    """

    def __init__(
        self,
        distance,
        vertical_left,
        vertical_right,
        lateral_left,
        lateral_right,
        *,
        periodic=False,
        source="sampled irregularity",
    ):
        self.distance = np.asarray(distance, dtype=float)
        self.source = source
        bc = "periodic" if periodic else "not-a-knot"
        # one spline of the four columns, in the order of _COLUMN: values and slopes together
        columns = np.column_stack([vertical_left, vertical_right, lateral_left, lateral_right]).astype(float)
        spline = CubicSpline(self.distance, columns, bc_type=bc)
        d = spline.derivative()
        self._spline = PPoly(
            np.concatenate([spline.c, np.pad(d.c, ((1, 0), (0, 0), (0, 0)))], axis=2), spline.x, extrapolate=False
        )
        self._breaks, self._coefficients = self._spline.x, np.ascontiguousarray(self._spline.c)

    def _evaluate(self, s):
        """Values of the four columns and their slopes at ``s``, shape (8,) + s.shape."""
        s = np.asarray(s, dtype=float)
        lo, hi = self.distance[0], self.distance[-1]
        if s.size and not (s.min() >= lo and s.max() <= hi):  # also refuses NaN
            raise ValueError(
                f"{self.source}: distance {s.min():.6g}..{s.max():.6g} m outside the range "
                f"{lo:.6g}..{hi:.6g} m where the irregularity is defined"
            )
        return np.moveaxis(self._spline(s), -1, 0)

    def _column(self, direction, s, side):
        _check_side(side)
        j = _COLUMN[direction, side]
        values = self._evaluate(s)
        return values[j], values[4 + j]

    def vertical(self, s, side):
        """Vertical irregularity [m] and its slope d/ds [1] at distances ``s`` [m]."""
        return self._column("vertical", s, side)

    def lateral(self, s, side):
        """Lateral irregularity [m] and its slope d/ds [1] at distances ``s`` [m]."""
        return self._column("lateral", s, side)

    def at_rails(self, s, right):
        """``(z, dz_ds, y, dy_ds)`` at distances ``s`` [m] on the rails ``right`` (bool, True: right),
        in one compiled pass (:func:`_piecewise_at_rails`)."""
        s = np.asarray(s, dtype=float)
        if not (type(right) is np.ndarray and right.dtype == np.bool_ and right.shape == s.shape):
            right = np.broadcast_to(np.asarray(right, dtype=bool), s.shape)
        out = np.empty((4,) + s.shape)
        if not _piecewise_at_rails(self._breaks, self._coefficients, s.ravel(), right.ravel(), out.reshape(4, -1)):
            self._evaluate(s)  # raises, naming the range
        return out[0], out[1], out[2], out[3]

    def kernel_operands(self):
        """The arguments of :func:`at_rails_kernel` for this irregularity (a compiled caller's
        :meth:`at_rails`)."""
        return _PIECEWISE, _NO_PARAMETERS, self._breaks, self._coefficients


def _periodic_series(amplitude, harmonic, phase, n_grid):
    """``sum_j A_j cos(2 pi j s / L + theta_j)`` on ``n_grid`` points of one period (irfft)."""
    X = np.zeros(n_grid // 2 + 1, dtype=complex)
    X[harmonic] = 0.5 * n_grid * amplitude * np.exp(1j * phase)
    return np.fft.irfft(X, n=n_grid)


def _grid_size(highest_harmonic, points_per_wavelength):
    """Even number of grid points with at least ``points_per_wavelength`` per shortest wave."""
    if (
        isinstance(points_per_wavelength, bool)
        or not isinstance(points_per_wavelength, int)
        or points_per_wavelength < 4
    ):
        raise ValueError(f"points_per_wavelength must be an integer >= 4, got {points_per_wavelength!r}")
    n = int(np.ceil(points_per_wavelength * highest_harmonic))
    return max(n + n % 2, 2 * highest_harmonic + 2)


def _sampled(start, length, n_grid, columns, source):
    s = start + length * np.arange(n_grid + 1) / n_grid
    closed = [np.append(c, c[0]) for c in columns]  # periodic: repeat the first point
    return SampledIrregularity(s, *closed, periodic=True, source=source)


def white_noise_roughness(
    level, max_frequency, speed, length, *, seed, start=0.0, rails="identical", points_per_wavelength=20
):
    """Vertical roughness with a flat spectrum up to ``max_frequency`` at the running speed.

    The one-sided spatial PSD is ``G = level`` [m^2/(cycle/m)] for ``0 < k <= k_max``, with
    ``k_max = max_frequency / speed`` [cycle/m], and zero beyond; in time at speed ``V`` this is
    a flat PSD ``G / V`` [m^2/Hz] up to ``max_frequency`` [Hz]. Realisation: harmonics
    ``k_j = j / L``, ``j = 1..floor(k_max L)``, amplitudes ``sqrt(2 G / L)``, so the RMS is
    ``sqrt(G floor(k_max L) / L) ~ sqrt(G k_max)``. The study (Zhong et al. 2013) uses a
    0-500 Hz white-noise roughness without a level in the available text.

    Reproducibility: the same ``seed``, ``length``, ``speed`` and ``max_frequency`` give the
    same realisation (rigid and elastic runs see the same track). At a different speed the band
    changes; the phases are drawn in order of increasing ``j``, so all harmonics below the lower
    of the two band edges are identical and only the extra short waves differ.

    Parameters
    ----------
    level : float [m^2/(cycle/m)]
        One-sided spatial PSD ``G``.
    max_frequency : float [Hz]
    speed : float [m s-1]
    length : float [m]
        Length of track to generate (one period of the realisation).
    seed : int
        Seed of ``np.random.default_rng``.
    start : float [m]
        Distance of the first point; the realisation covers ``[start, start + length]``.
    rails : {"identical", "independent"}
        Same roughness on both rails (default), or independent realisations (left drawn first).
    points_per_wavelength : int
        Grid points per shortest wavelength ``1 / k_max`` before cubic interpolation.

    Returns
    -------
    SampledIrregularity
        Vertical roughness on each rail; lateral irregularity zero.
    """
    level = _positive("level", level)
    max_frequency = _positive("max_frequency", max_frequency)
    speed = _positive("speed", speed)
    length = _positive("length", length)
    if rails not in ("identical", "independent"):
        raise ValueError(f"rails must be 'identical' or 'independent', got {rails!r}")
    k_max = max_frequency / speed
    J = int(np.floor(k_max * length + 1e-9))
    if J < 1:
        raise ValueError(f"length {length} m is shorter than the longest wave 1/k_max = {1 / k_max:.3g} m")
    rng = np.random.default_rng(seed)
    n_grid = _grid_size(J, points_per_wavelength)
    harmonic = np.arange(1, J + 1)
    amplitude = np.full(J, np.sqrt(2 * level / length))
    left = _periodic_series(amplitude, harmonic, rng.uniform(0, 2 * np.pi, J), n_grid)
    if rails == "identical":
        right = left
    else:
        right = _periodic_series(amplitude, harmonic, rng.uniform(0, 2 * np.pi, J), n_grid)
    zero = np.zeros(n_grid)
    return _sampled(
        start,
        length,
        n_grid,
        (left, right, zero, zero),
        f"white-noise roughness (seed {seed}, 0-{max_frequency:g} Hz at {speed:g} m/s)",
    )


@dataclass(frozen=True)
class GermanSpectrum:
    """German high-speed track irregularity spectrum (one-sided, in Omega [rad/m]).

    ``S_v = A_v Oc^2 / ((O^2 + Or^2)(O^2 + Oc^2))`` (vertical profile, m^2/(rad/m)),
    ``S_a`` the same with ``A_a`` (alignment), ``S_c = (A_v / b^2) Oc^2 O^2 / ((O^2 + Or^2)
    (O^2 + Oc^2)(O^2 + Os^2))`` (cross level as an angle, rad^2/(rad/m)), ``S_g`` as ``S_c`` with
    ``A_g`` instead of ``A_v / b^2`` (gauge, m^2/(rad/m)).

    References
    ----------
    Reference notes section 8, coefficients verified from public code (key ``german_spectrum``).
    """

    name: str
    Av: float  # m^2 rad/m
    Aa: float  # m^2 rad/m
    Ag: float  # m^2 rad/m
    Oc: float = 0.8246  # rad/m
    Or: float = 0.0206  # rad/m
    Os: float = 0.4380  # rad/m
    b: float = 0.75  # m, half the distance between the rails' rolling circles

    def psd(self, component, Omega):
        """One-sided PSD of ``component`` (one of :data:`COMPONENTS`) at ``Omega`` [rad/m]."""
        O2 = np.asarray(Omega, dtype=float) ** 2
        base = self.Oc**2 / ((O2 + self.Or**2) * (O2 + self.Oc**2))
        if component == "vertical_profile":
            return self.Av * base
        if component == "alignment":
            return self.Aa * base
        if component == "cross_level":
            return self.Av / self.b**2 * base * O2 / (O2 + self.Os**2)
        if component == "gauge":
            return self.Ag * base * O2 / (O2 + self.Os**2)
        raise ValueError(f"component must be one of {COMPONENTS}, got {component!r}")


SPECTRA = {
    "german_low": GermanSpectrum("German high-speed, low disturbance", Av=4.032e-7, Aa=2.119e-7, Ag=5.32e-8),
    "german_high": GermanSpectrum("German high-speed, high disturbance", Av=1.080e-6, Aa=6.125e-7, Ag=1.032e-7),
}


def _band_amplitudes(psd, length, Omega_min, Omega_max):
    """Harmonics ``j`` and amplitudes ``A_j = sqrt(2 int_bin S dOmega)`` over the band.

    Bin ``j`` is ``[(j - 1/2) dO, (j + 1/2) dO]`` with ``dO = 2 pi / L``, clipped to the band, so
    that ``sum A_j^2 / 2`` equals the band integral of ``S`` (8-point Gauss-Legendre per bin).
    """
    dO = 2 * np.pi / length
    j = np.arange(int(np.floor(Omega_min / dO + 0.5)), int(np.floor(Omega_max / dO + 0.5)) + 1)
    j = j[j >= 1]
    lo = np.clip((j - 0.5) * dO, Omega_min, Omega_max)
    hi = np.clip((j + 0.5) * dO, Omega_min, Omega_max)
    x, w = np.polynomial.legendre.leggauss(8)
    nodes = 0.5 * (lo + hi)[:, None] + 0.5 * (hi - lo)[:, None] * x
    integral = 0.5 * (hi - lo) * (psd(nodes) * w).sum(axis=1)
    keep = integral > 0
    return j[keep], np.sqrt(2 * integral[keep])


def spectrum_irregularity(
    spectrum,
    length,
    *,
    seed,
    min_wavelength=1.0,
    max_wavelength=80.0,
    start=0.0,
    components=COMPONENTS,
    points_per_wavelength=20,
):
    """Random irregularity of both rails from a track spectrum, over a wavelength band.

    The four components (vertical profile ``z_v``, cross level ``theta``, alignment ``y_a``,
    gauge ``g``) are independent realisations (phases drawn in the order of
    :data:`COMPONENTS`), each with variance equal to the band integral of its PSD. The rails:

        z_left = z_v + b theta,   z_right = z_v - b theta   (theta > 0: left rail higher)
        y_left = y_a + g / 2,     y_right = y_a - g / 2     (g > 0: gauge wider)

    with ``b`` the half distance between rails of the spectrum definition. The cross level is
    taken as an angle because ``S_c = S_v (Omega^2 / (Omega^2 + Os^2)) / b^2``: for independent
    rails the height difference has 4 times the spectrum of the mean, as ``(2 b)^2 S_c`` gives
    at short waves; this reading is an assumption (reference notes section 8).

    Parameters
    ----------
    spectrum : str or GermanSpectrum
        ``"german_low"``, ``"german_high"`` (see :data:`SPECTRA`) or a spectrum object.
    length : float [m]
        Generated length (one period); at least ``max_wavelength``.
    seed : int
        Seed of ``np.random.default_rng``.
    min_wavelength, max_wavelength : float [m]
        Wavelength band (default 1-80 m).
    start : float [m]
        The realisation covers ``[start, start + length]``.
    components : sequence of str
        Components to include (others are zero; phases are drawn for all four regardless, so a
        component's realisation does not depend on which others are included).
    points_per_wavelength : int
        Grid points per ``min_wavelength`` before cubic interpolation.

    Returns
    -------
    SampledIrregularity
    """
    if isinstance(spectrum, str):
        if spectrum not in SPECTRA:
            raise ValueError(f"spectrum must be one of {sorted(SPECTRA)}, got {spectrum!r}")
        spectrum = SPECTRA[spectrum]
    length = _positive("length", length)
    min_wavelength = _positive("min_wavelength", min_wavelength)
    max_wavelength = _positive("max_wavelength", max_wavelength)
    if not min_wavelength < max_wavelength:
        raise ValueError(f"min_wavelength ({min_wavelength} m) must be below max_wavelength ({max_wavelength} m)")
    if length < max_wavelength:
        raise ValueError(f"length ({length} m) must be at least max_wavelength ({max_wavelength} m)")
    unknown = set(components) - set(COMPONENTS)
    if unknown:
        raise ValueError(f"components: unknown {sorted(unknown)}; expected a subset of {COMPONENTS}")
    Omega_min, Omega_max = 2 * np.pi / max_wavelength, 2 * np.pi / min_wavelength
    rng = np.random.default_rng(seed)
    n_grid = _grid_size(int(np.ceil(length / min_wavelength)) + 1, points_per_wavelength)
    series = {}
    for name in COMPONENTS:
        j, A = _band_amplitudes(lambda O, c=name: spectrum.psd(c, O), length, Omega_min, Omega_max)
        phase = rng.uniform(0, 2 * np.pi, j.size)
        series[name] = _periodic_series(A, j, phase, n_grid) if name in components else np.zeros(n_grid)
    z_v, theta, y_a, g = (series[c] for c in COMPONENTS)
    return _sampled(
        start,
        length,
        n_grid,
        (z_v + spectrum.b * theta, z_v - spectrum.b * theta, y_a + g / 2, y_a - g / 2),
        f"{spectrum.name} irregularity (seed {seed}, {min_wavelength:g}-{max_wavelength:g} m)",
    )


def read_irregularity_file(path):
    """Irregularities from a text file: distance, vertical left/right, lateral left/right [m].

    One row per point, five columns separated by commas or whitespace, in the order of
    :data:`FILE_COLUMNS`, all in metres; ``#`` starts a comment (whole line or trailing);
    blank lines are skipped. Distances must increase strictly.

    Raises
    ------
    ValueError
        Naming the file and the line: wrong number of columns, a value that is not a number or
        is NaN/inf, a distance not above the previous one, fewer than 4 rows.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as error:
        raise ValueError(f"{path}: cannot read the irregularity file ({error.strerror})") from None
    rows = []
    previous = None
    for number, line in enumerate(text.splitlines(), start=1):
        content = line.split("#", 1)[0].strip()
        if not content:
            continue
        fields = content.split(",") if "," in content else content.split()
        if len(fields) != len(FILE_COLUMNS):
            raise ValueError(
                f"{path}, line {number}: expected {len(FILE_COLUMNS)} columns "
                f"({', '.join(FILE_COLUMNS)}), got {len(fields)}"
            )
        values = []
        for column, field in zip(FILE_COLUMNS, fields):
            try:
                value = float(field)
            except ValueError:
                raise ValueError(f"{path}, line {number}: {column} {field.strip()!r} is not a number") from None
            if not np.isfinite(value):
                raise ValueError(f"{path}, line {number}: {column} is {value}")
            values.append(value)
        if previous is not None and not values[0] > previous:
            raise ValueError(
                f"{path}, line {number}: distance {values[0]:g} m does not increase (previous {previous:g} m)"
            )
        previous = values[0]
        rows.append(values)
    if len(rows) < 4:
        raise ValueError(f"{path}: need at least 4 data rows for cubic interpolation, got {len(rows)}")
    data = np.array(rows)
    return SampledIrregularity(*data.T, periodic=False, source=str(path))


# --------------------------------------------------------------------------------------------
# From a case block of the configuration
# --------------------------------------------------------------------------------------------

_KEYS = {
    "harmonic": ({"wavelength", "amplitude"}, {"shape", "direction", "lead_in", "ramp_length"}),
    "white_noise": ({"level", "max_frequency", "seed"}, {"rails", "points_per_wavelength"}),
    "spectrum": ({"spectrum", "seed"}, {"min_wavelength", "max_wavelength", "components", "points_per_wavelength"}),
    "file": ({"path"}, set()),
}
_EXPECTED = {
    "wavelength": "a positive number [m]",
    "amplitude": "a non-negative number [m]",
    "level": "a positive one-sided PSD [m2/(cycle/m)]",
    "max_frequency": "a positive number [Hz]",
    "seed": "a non-negative integer",
    "spectrum": f"one of {sorted(SPECTRA)}",
    "path": "the path of an irregularity file",
}


def excitation_from_config(settings, speed, length, *, start=0.0):
    """Build an excitation from a case block such as ``{type: harmonic, wavelength: 1.18, ...}``.

    Types and keys (required; optional):

    * ``harmonic``: ``wavelength``, ``amplitude``; ``shape``, ``direction``, ``lead_in``,
      ``ramp_length`` (see :class:`HarmonicIrregularity`);
    * ``white_noise``: ``level``, ``max_frequency``, ``seed``; ``rails``,
      ``points_per_wavelength`` (see :func:`white_noise_roughness`);
    * ``spectrum``: ``spectrum``, ``seed``; ``min_wavelength``, ``max_wavelength``,
      ``components``, ``points_per_wavelength`` (see :func:`spectrum_irregularity`);
    * ``file``: ``path`` (see :func:`read_irregularity_file`).

    Parameters
    ----------
    settings : dict
        The excitation block.
    speed : float [m s-1]
        Running speed (sets the band of the white noise); must be positive.
    length : float [m]
        Length of track over which random samples are generated, from ``start``.
    start : float [m]
        First distance of the generated random samples.

    Raises
    ------
    ValueError
        Unknown type, missing or unknown key, invalid value (naming the key and what is
        expected), non-positive speed or length.
    """
    if not isinstance(settings, dict):
        raise ValueError(f"excitation settings must be a mapping with a 'type' key, got {settings!r}")
    _positive("speed", speed)
    kind = settings.get("type")
    if kind not in _KEYS:
        raise ValueError(f"excitation 'type' must be one of {sorted(_KEYS)}, got {kind!r}")
    required, optional = _KEYS[kind]
    given = set(settings) - {"type"}
    missing = sorted(required - given)
    if missing:
        raise ValueError(f"{kind} excitation: missing key(s) " + ", ".join(f"'{k}' ({_EXPECTED[k]})" for k in missing))
    unknown = sorted(given - required - optional)
    if unknown:
        raise ValueError(f"{kind} excitation: unknown key(s) {unknown}; expected {sorted(required | optional)}")
    options = {k: settings[k] for k in given}
    if "seed" in options:
        seed = options.pop("seed")
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise ValueError(f"{kind} excitation: 'seed' must be {_EXPECTED['seed']}, got {seed!r}")
    try:
        if kind == "harmonic":
            return HarmonicIrregularity(options.pop("wavelength"), options.pop("amplitude"), **options)
        if kind == "white_noise":
            return white_noise_roughness(
                options.pop("level"), options.pop("max_frequency"), speed, length, seed=seed, start=start, **options
            )
        if kind == "spectrum":
            return spectrum_irregularity(options.pop("spectrum"), length, seed=seed, start=start, **options)
        return read_irregularity_file(options["path"])
    except ValueError as error:
        raise ValueError(f"{kind} excitation: {error}") from None
