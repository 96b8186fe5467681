"""Wheel and rail profile objects: validation, smoothing spline, sampled tables.

A :class:`Profile` holds the validated points of one profile in metres and a
parametric smoothing spline ``(y(u), z(u))`` through them. From the spline it
gives height, slope and curvature as functions of the lateral coordinate and
of the arc length, and samples :class:`LateralTable` objects on a uniform
lateral grid, which is what the numba contact kernels interpolate.

Units: points are read in mm (or the file's own unit) and converted to metres
here, once.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numba import njit
from scipy.interpolate import splev, splprep

from railsim.errors import ProfileError
from railsim.profiles import readers, standard

MIN_POINTS = 10
#: smallest plausible lateral span of a profile [mm]; below it the values look like metres
MIN_SPAN_MM = 5.0


@dataclass(frozen=True)
class LateralTable:
    """A profile sampled on a uniform lateral grid (SI units).

    Attributes
    ----------
    y0 : float
        First lateral coordinate [m].
    dy : float
        Grid step [m].
    data : numpy.ndarray, shape (n, 4)
        Columns: height ``z`` [m], slope ``dz/dy`` [-], second derivative
        ``d2z/dy2`` [1/m], arc length ``s`` from the profile origin [m].
    rotation : float
        Rotation applied to the profile before sampling [rad] (rail inclination).
    """

    y0: float
    dy: float
    data: np.ndarray
    rotation: float = 0.0

    @property
    def n(self) -> int:
        return self.data.shape[0]

    @property
    def y(self) -> np.ndarray:
        return self.y0 + self.dy * np.arange(self.n)

    @property
    def y_end(self) -> float:
        return self.y0 + self.dy * (self.n - 1)

    def eval(self, y):
        """Height [m], slope [-], second derivative [1/m] and arc length [m] at ``y`` [m]."""
        y = np.atleast_1d(np.asarray(y, float))
        out = np.empty((y.size, 4))
        for i, yi in enumerate(y):
            out[i] = table_eval(self.data, self.y0, self.dy, yi)
        return out


@njit(cache=True, inline="always")
def table_cell(n, y0, dy, y):
    """Cell i and fraction u of y on a lateral table of n rows from y0 [m] in steps dy [m]: the
    first half of :func:`table_eval` (u lies outside [0, 1] off the grid).

    Inlined by numba (no call, so no reference counts on the table in the loops of the contact
    kernels), as is :func:`table_at`. The clamped cell is kept as a float, so that u does not
    wait for its conversion to an integer and back (``not f > 0.0`` also maps -0.0 and NaN to 0).
    """
    t = (y - y0) / dy
    f = np.floor(t)
    if not f > 0.0:
        f = 0.0
    elif f > n - 2:
        f = float(n - 2)
    return int(f), t - f


@njit(cache=True, inline="always")
def table_at(data, y0, dy, y, i, u):
    """:func:`table_eval` at y from its cell i and fraction u (:func:`table_cell`): (z, dz, d2z, s)."""
    if u < 0.0 or u > 1.0:  # extrapolation: linear in z with end slope
        j = 0 if u < 0.0 else data.shape[0] - 1
        yj = y0 + dy * j
        return (data[j, 0] + data[j, 1] * (y - yj), data[j, 1], 0.0,
                data[j, 3] + np.sqrt(1.0 + data[j, 1] ** 2) * (y - yj))
    u2 = u * u
    u3 = u2 * u
    h00 = 2 * u3 - 3 * u2 + 1
    h10 = u3 - 2 * u2 + u
    h01 = -2 * u3 + 3 * u2
    h11 = u3 - u2
    z = h00 * data[i, 0] + h10 * dy * data[i, 1] + h01 * data[i + 1, 0] + h11 * dy * data[i + 1, 1]
    dz = h00 * data[i, 1] + h10 * dy * data[i, 2] + h01 * data[i + 1, 1] + h11 * dy * data[i + 1, 2]
    d2z = (1 - u) * data[i, 2] + u * data[i + 1, 2]
    s = (1 - u) * data[i, 3] + u * data[i + 1, 3]
    return z, dz, d2z, s


@njit(cache=True)
def table_eval(data, y0, dy, y):
    """Interpolate a lateral table at ``y`` [m].

    Height by cubic Hermite from (z, dz/dy), slope by cubic Hermite from
    (dz/dy, d2z/dy2), second derivative and arc length linearly. Outside the
    grid the end values are extrapolated linearly in slope.

    Returns
    -------
    tuple of float
        ``(z, dz, d2z, s)`` in [m], [-], [1/m], [m].
    """
    i, u = table_cell(data.shape[0], y0, dy, y)
    return table_at(data, y0, dy, y, i, u)


def _rotate(y, z, angle):
    c, s = np.cos(angle), np.sin(angle)
    return c * y - s * z, s * y + c * z


def _segments_cross(p, q):
    """Indices (i, j) of the first pair of non-adjacent crossing segments of a polyline, or None."""
    a = np.c_[p, q]
    n = len(a) - 1
    if n < 3:
        return None
    p1, p2 = a[:-1], a[1:]
    d = p2 - p1
    chunk = 512
    for i0 in range(0, n, chunk):
        i1 = min(n, i0 + chunk)
        A1, D1 = p1[i0:i1, None, :], d[i0:i1, None, :]
        A2, D2 = p1[None, :, :], d[None, :, :]
        den = D1[..., 0] * D2[..., 1] - D1[..., 1] * D2[..., 0]
        r = A2 - A1
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (r[..., 0] * D2[..., 1] - r[..., 1] * D2[..., 0]) / den
            u = (r[..., 0] * D1[..., 1] - r[..., 1] * D1[..., 0]) / den
        ii = np.arange(i0, i1)[:, None]
        jj = np.arange(n)[None, :]
        hit = (den != 0) & (t > 1e-12) & (t < 1 - 1e-12) & (u > 1e-12) & (u < 1 - 1e-12) & (jj > ii + 1)
        if hit.any():
            k = np.argwhere(hit)[0]
            return int(ii[k[0], 0]), int(k[1])
    return None


#: profile segments steeper than this are not smoothed (weight 1e3 in the smoothing spline) [deg]
STEEP_FACE_DEG = 80.0
#: height of a vertical end face from which it is cropped [file units, mm]
MIN_FACE_HEIGHT = 1.0
#: end segments steeper than this (from the lateral direction) are a vertical face [deg]
VERTICAL_FACE_DEG = 89.0


def _crop_vertical_ends(y, z):
    """Drop a vertical (or overhanging) face at either end of a profile.

    A measured wheel profile often ends in the flange back, a vertical face
    (y constant, or a few hundredths of a mm of overhang from the measurement:
    within 90 - VERTICAL_FACE_DEG = 1 degree of vertical either way),
    and a rail profile may end in a vertical web or head side. Such a face
    cannot be written as z(y), carries no wheel-rail contact in running, and
    would otherwise be refused as a fold-back. End segments steeper than
    :data:`VERTICAL_FACE_DEG` are removed up to the first point of the face
    (its upper corner, which is kept) when the face is at least
    :data:`MIN_FACE_HEIGHT` high; folds or loops inside the profile are still
    refused by :meth:`Profile._validate`.

    Returns
    -------
    y, z : ndarray
        The remaining points.
    cropped : tuple of int
        Points removed at the start and at the end.
    """
    if y.size < 3 or not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        return y, z, (0, 0)
    tan_v = np.tan(np.radians(VERTICAL_FACE_DEG))

    def vertical(i, j):  # within 90 - VERTICAL_FACE_DEG of vertical, either way
        return abs(z[j] - z[i]) > tan_v * abs(y[j] - y[i])

    a, b = 0, y.size - 1
    while b - a > 2 and vertical(a, a + 1):
        a += 1
    while b - a > 2 and vertical(b - 1, b):
        b -= 1
    # only a face of some height is one: an arc that ends vertical (S1002's flange back, a
    # rail head's side) keeps its last points, so analytic profiles are not changed
    if abs(z[a] - z[0]) < MIN_FACE_HEIGHT:
        a = 0
    if abs(z[-1] - z[b]) < MIN_FACE_HEIGHT:
        b = y.size - 1
    return y[a:b + 1].copy(), z[a:b + 1].copy(), (a, y.size - 1 - b)


class Profile:
    """A validated wheel or rail profile in SI units with a smoothing spline.

    Parameters
    ----------
    y_mm, z_mm : array_like
        Points in the file's length unit (mm unless ``unit_per_m`` says
        otherwise), in railsim's profile convention (:mod:`railsim.frames`):
        ``y`` towards the field side; wheel ``z`` = radius increase, rail ``z`` up.
    kind : {"wheel", "rail"}
    name : str
        Standard name or file name, used in messages.
    smoothing : float
        RMS deviation of the smoothing spline from the points [file unit];
        0 interpolates.
    unit_per_m : float
        File units per metre (1000 for mm).
    source : str
        File the points came from (for messages).

    A vertical or overhanging face at either end (a measured flange back) is
    cropped before validation, see :func:`_crop_vertical_ends`;
    ``cropped_ends`` gives the number of points removed at each end.
    """

    def __init__(self, y_mm, z_mm, kind: str, name: str, smoothing: float = 0.0,
                 unit_per_m: float = 1000.0, source: str | None = None):
        if kind not in ("wheel", "rail"):
            raise ValueError("kind must be 'wheel' or 'rail'")
        self.kind = kind
        self.name = name
        self.source = source or name
        y = np.asarray(y_mm, dtype=float).ravel()
        z = np.asarray(z_mm, dtype=float).ravel()
        y, z, self.cropped_ends = _crop_vertical_ends(y, z)
        self._validate(y, z, unit_per_m)
        if y[-1] < y[0]:
            y, z = y[::-1].copy(), z[::-1].copy()
        self.y = y / unit_per_m
        self.z = z / unit_per_m
        self.smoothing = smoothing
        self._fit(smoothing / unit_per_m)

    # -- validation -------------------------------------------------------------
    def _err(self, msg):
        return ProfileError(f"{self.kind} profile '{self.name}': {msg}", file=self.source)

    def _validate(self, y, z, unit_per_m):
        if y.shape != z.shape:
            raise self._err("y and z have different lengths")
        if y.size < MIN_POINTS:
            raise self._err(f"has {y.size} points; at least {MIN_POINTS} are needed")
        bad = ~(np.isfinite(y) & np.isfinite(z))
        if bad.any():
            i = int(np.argmax(bad))
            raise self._err(f"point {i + 1} is not a finite number (NaN or inf): ({y[i]}, {z[i]})")
        span_mm = (y.max() - y.min()) * 1000.0 / unit_per_m
        if span_mm < MIN_SPAN_MM:
            raise self._err(
                f"lateral span is {y.max() - y.min():.4g} file units = {span_mm:.4g} mm; "
                "the values look like metres where mm are expected (profiles are read in mm)")
        seg = np.hypot(np.diff(y), np.diff(z))
        if np.any(seg == 0.0):
            i = int(np.argmax(seg == 0.0))
            raise self._err(f"points {i + 1} and {i + 2} are identical ({y[i]}, {z[i]})")
        direction = np.sign(y[-1] - y[0])
        dy = np.diff(y) * direction
        if np.any(dy < 0.0):
            hit = _segments_cross(y, z)
            if hit is not None:
                i, j = hit
                raise self._err(
                    f"the profile crosses itself (a loop) between points {i + 1} and {j + 2} "
                    f"near y = {y[i] * 1000.0 / unit_per_m:.3f} mm")
            i = int(np.argmax(dy < 0.0))
            raise self._err(
                f"the profile folds back at point {i + 2} (y = {y[i + 1] * 1000.0 / unit_per_m:.3f} mm): "
                "y must run monotonically from one end to the other; crop the profile to its "
                "contact region")

    # -- spline ---------------------------------------------------------------------
    def _fit(self, s_rms):
        y, z = self.y, self.z
        u = np.r_[0.0, np.cumsum(np.hypot(np.diff(y), np.diff(z)))]
        u /= u[-1]
        s = len(y) * s_rms**2
        w = None
        if s > 0.0:
            # steep faces (flange back, rail head sides: steeper than STEEP_FACE_DEG) are
            # kept as measured: smoothing them isotropically folds y back (their lateral
            # extent is a few hundredths of a mm), and no running contact lies there
            ang = np.degrees(np.arctan2(np.abs(np.diff(z)), np.abs(np.diff(y))))
            steep = np.r_[ang[0], np.maximum(ang[1:], ang[:-1]), ang[-1]] > STEEP_FACE_DEG
            w = np.where(steep, 1e3, 1.0)
        self._tck, _ = splprep([y, z], u=u, w=w, k=3, s=s)
        # dense sampling for arc length and inversion
        ud = np.linspace(0.0, 1.0, max(20 * len(y), 4000))
        yd, zd = splev(ud, self._tck)
        yu, zu = splev(ud, self._tck, der=1)
        speed = np.hypot(yu, zu)
        arc = np.r_[0.0, np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(ud))]
        # arc length origin at y = 0 (tape circle / head top) when inside the profile
        if yd[0] <= 0.0 <= yd[-1]:
            arc -= np.interp(0.0, yd, arc)
        else:
            arc -= arc[0]
        self._ud, self._yd, self._zd, self._arc = ud, yd, zd, arc
        if np.any(np.diff(yd) <= 0):
            i = int(np.argmax(np.diff(yd) <= 0))
            raise self._err(f"the smoothed profile folds back near y = {yd[i] * 1000:.3f} mm; "
                            "reduce the smoothing or crop the profile")

    @property
    def y_range(self) -> tuple[float, float]:
        """Lateral extent of the profile [m]."""
        return float(self.y[0]), float(self.y[-1])

    @property
    def arc_range(self) -> tuple[float, float]:
        """Arc-length extent [m] (origin at y = 0)."""
        return float(self._arc[0]), float(self._arc[-1])

    def _u_of_y(self, y):
        u = np.interp(y, self._yd, self._ud)
        for _ in range(3):  # Newton polish on y(u) = y
            yy, = [splev(u, self._tck)[0]]
            yu = splev(u, self._tck, der=1)[0]
            u = np.clip(u - (yy - y) / yu, 0.0, 1.0)
        return u

    def _geometry_at_u(self, u, rotation=0.0):
        y, z = splev(u, self._tck)
        yu, zu = splev(u, self._tck, der=1)
        yuu, zuu = splev(u, self._tck, der=2)
        if rotation:
            y, z = _rotate(y, z, rotation)
            yu, zu = _rotate(yu, zu, rotation)
            yuu, zuu = _rotate(yuu, zuu, rotation)
        return np.asarray(y), np.asarray(z), np.asarray(yu), np.asarray(zu), np.asarray(yuu), np.asarray(zuu)

    def at_y(self, y):
        """Height [m], slope [-] and curvature [1/m] at lateral positions ``y`` [m].

        Curvature is that of the curve z(y): ``z'' / (1 + z'^2)^1.5``, positive
        where the curve bends upwards (concave up).
        """
        u = self._u_of_y(np.asarray(y, float))
        _, z, yu, zu, yuu, zuu = self._geometry_at_u(u)
        slope = zu / yu
        kappa = (yu * zuu - zu * yuu) / np.hypot(yu, zu) ** 3
        return z, slope, kappa

    def at_arclength(self, s):
        """Lateral position [m], height [m], tangent angle [rad] and curvature [1/m] at arc length ``s`` [m].

        The tangent angle is measured from the +y axis towards +z; the
        curvature has the sign of :meth:`at_y`. Arc length runs with y, origin
        at y = 0.
        """
        u = np.interp(np.asarray(s, float), self._arc, self._ud)
        y, z, yu, zu, yuu, zuu = self._geometry_at_u(u)
        theta = np.arctan2(zu, yu)
        kappa = (yu * zuu - zu * yuu) / np.hypot(yu, zu) ** 3
        return y, z, theta, kappa

    def arclength_at_y(self, y):
        """Arc length [m] at lateral position ``y`` [m]."""
        return np.interp(np.asarray(y, float), self._yd, self._arc)

    def lateral_table(self, dy: float = 1e-4, rotation: float = 0.0, slope_max: float = 10.0,
                      about_y: float | None = None) -> LateralTable:
        """Sample the (optionally rotated) profile on a uniform lateral grid.

        Parameters
        ----------
        dy : float
            Grid step [m].
        rotation : float
            Rotation of the profile about its origin in the y-z plane [rad],
            positive from +y towards +z (a rail inclined towards the track
            centre uses +inclination, see :mod:`railsim.frames`).
        slope_max : float
            The table covers the largest contiguous lateral range around
            ``about_y`` (default: the wheel's y = 0 or the rail's highest point)
            where |dz/dy| <= slope_max.
        """
        yr, zr = _rotate(self._yd, self._zd, rotation)
        if np.any(np.diff(yr) <= 0):
            raise self._err(f"rotated by {rotation:.4f} rad the profile is no longer a function of y")
        uu = self._ud
        _, _, yu, zu, _, _ = self._geometry_at_u(uu, rotation)
        slope = zu / yu
        ok = np.abs(slope) <= slope_max
        if about_y is None:
            k0 = int(np.argmax(zr)) if self.kind == "rail" else int(np.argmin(np.abs(yr)))
        else:
            k0 = int(np.argmin(np.abs(yr - about_y)))
        if not ok[k0]:
            raise self._err("slope limit excludes the reference point")
        lo = k0
        while lo > 0 and ok[lo - 1]:
            lo -= 1
        hi = k0
        while hi < len(ok) - 1 and ok[hi + 1]:
            hi += 1
        y_lo = np.ceil(yr[lo] / dy) * dy
        y_hi = np.floor(yr[hi] / dy) * dy
        n = int(round((y_hi - y_lo) / dy)) + 1
        yg = y_lo + dy * np.arange(n)
        # invert y_rot(u) = yg on the dense samples, then Newton polish
        u = np.interp(yg, yr, uu)
        for _ in range(4):
            yy, _, yu_, _, _, _ = self._geometry_at_u(u, rotation)
            u = np.clip(u - (yy - yg) / yu_, 0.0, 1.0)
        y, z, yu, zu, yuu, zuu = self._geometry_at_u(u, rotation)
        dz = zu / yu
        d2z = (zuu * yu - zu * yuu) / yu**3
        s = np.interp(u, uu, self._arc)
        data = np.ascontiguousarray(np.c_[z, dz, d2z, s])
        return LateralTable(y0=float(y_lo), dy=float(dy), data=data, rotation=rotation)

    def points_mm(self):
        """The validated points in mm (for writing and plotting)."""
        return self.y * 1000.0, self.z * 1000.0

    def __repr__(self):
        lo, hi = self.y_range
        return f"Profile({self.kind} '{self.name}', y = {lo * 1e3:.1f}..{hi * 1e3:.1f} mm, {len(self.y)} points)"


# --- loading by name or file ---------------------------------------------------------
_DATA = Path(__file__).parent / "data"

STANDARD_WHEELS = {"S1002": "analytic EN 13715 S1002",
                   "MBench_S1002_v3": "Manchester contact benchmark S1002 points (SIMPACK .prw)"}
STANDARD_RAILS = {"60E1": "analytic EN 13674-1 60E1 head", "UIC60": "alias of 60E1",
                  "54E1": "analytic EN 13674-1 54E1 head",
                  "MBench_UIC60_v3": "Manchester contact benchmark UIC60 points, already inclined 1:40 (SIMPACK .prr)"}
#: profiles whose points already contain the rail inclination
PRE_INCLINED = {"MBench_UIC60_v3"}


def available_profiles() -> dict[str, dict[str, str]]:
    """Names accepted by :func:`load_profile`, per kind."""
    return {"wheel": dict(STANDARD_WHEELS), "rail": dict(STANDARD_RAILS)}


def load_profile(spec: str | Path, kind: str, smoothing: float | None = None,
                 file: str | None = None, field: str | None = None) -> Profile:
    """Build a profile from a standard name or a file path.

    Parameters
    ----------
    spec : str or Path
        A standard name (see :func:`available_profiles`) or a path to a
        ``.prw``/``.prr`` SIMPACK file or a two-column text/CSV file in mm.
    kind : {"wheel", "rail"}
    smoothing : float, optional
        RMS deviation of the spline from the points [mm]. Defaults: 0 for
        analytic and SIMPACK profiles (SIMPACK's ``approx.smooth`` if set),
        0.005 mm for plain text files.
    file, field : str, optional
        Where the spec came from, for error messages.
    """
    name = str(spec)
    if kind == "wheel" and name == "S1002":
        y, z = standard.s1002_points()
        return Profile(y, z, "wheel", "S1002", smoothing or 0.0, source="EN 13715 S1002 (analytic)")
    if kind == "rail" and name in ("60E1", "UIC60"):
        y, z = standard.rail_60e1_points()
        return Profile(y, z, "rail", name, smoothing or 0.0, source="EN 13674-1 60E1 (analytic)")
    if kind == "rail" and name == "54E1":
        y, z = standard.rail_54e1_points()
        return Profile(y, z, "rail", name, smoothing or 0.0, source="EN 13674-1 54E1 (analytic)")
    std = {"MBench_S1002_v3": _DATA / "MBench_S1002_v3.prw", "MBench_UIC60_v3": _DATA / "MBench_UIC60_v3.prr"}
    path = std.get(name, Path(name))
    if name in std and ((kind == "wheel") != (name in STANDARD_WHEELS)):
        raise ProfileError(f"'{name}' is a {'wheel' if name in STANDARD_WHEELS else 'rail'} profile, "
                           f"but a {kind} profile was expected", file=file, field=field)
    from railsim.config.base import is_file

    if not is_file(path):
        names = ", ".join(available_profiles()[kind])
        raise ProfileError(f"unknown {kind} profile '{name}': not a standard name ({names}) "
                           "and no such file", file=file, field=field)
    suffix = path.suffix.lower()
    if suffix in (".prw", ".prr"):
        raw = readers.read_simpack(path)
        if raw.kind is not None and raw.kind != kind:
            raise ProfileError(f"the file holds a {raw.kind} profile, but a {kind} profile was expected",
                               file=str(path), field=field)
        sm = raw.smoothing if smoothing is None else smoothing
    else:
        raw = readers.read_xy(path)
        sm = 0.005 if smoothing is None else smoothing
    return Profile(raw.y, raw.z, kind, path.stem if name not in std else name, sm,
                   unit_per_m=raw.unit_per_m, source=str(path))
