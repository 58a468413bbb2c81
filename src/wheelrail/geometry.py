"""Wheelset–track geometry: place a wheel over its rail and find the undeformed separation.

The right wheel of a wheelset is placed over the right rail in track coordinates (y lateral, positive towards
the field side, origin at the track centre line; z vertical, positive downwards, z = 0 at the top of the rail).

* The rail's gauge point — the point on its gauge side at ``gauge_height`` below its top — is put at
  y = gauge/2. A rail not stored canted is first rotated by the cant (1:40 inclines its top towards the track
  centre).
* The wheel's flange back is put at y = flange_back_distance/2 + Δy. The wheel's nominal rolling radius holds
  at the tread datum, ``datum_offset`` (70 mm, EN 13715) from the flange back towards the field side.
* The wheel is lowered until it touches the rail (the rigid-body approach is then zero). The first point of
  contact gives the contact angle (rail slope there), the rolling radius and the contact plane; the
  separation f(s) of the two surfaces is measured normal to that plane, s along it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from wheelrail import _validate as check
from wheelrail.errors import InputError, NoContactError
from wheelrail.profiles import Profile, load_profile
from wheelrail.profiles.io import envelope

__all__ = [
    "TrackGeometry",
    "ContactGeometry",
    "WheelBody",
    "place_wheel_on_rail",
    "wheel_region",
    "DEFAULT_WHEEL",
    "DEFAULT_RAIL",
]

DEFAULT_WHEEL = "S1002"
DEFAULT_RAIL = "UIC60"


def _finite(name, value, lo=-math.inf, hi=math.inf, unit=""):
    if not check.is_real(value) or not math.isfinite(float(value)) or not (lo <= value <= hi):
        raise InputError(
            f"{name}={value!r} is not allowed: must be a finite number in [{lo:g}, {hi:g}] {unit}".rstrip()
        )


@dataclass(frozen=True)
class TrackGeometry:
    """Standard wheelset and track parameters.

    Parameters
    ----------
    gauge : float
        Track gauge, measured between the rails' gauge faces at ``gauge_height``. [m]
    gauge_height : float
        Depth below the top of the rail at which the gauge is measured. [m]
    cant : float or None
        Rail inclination as a slope (1/40 = 1:40); ``None``: 1:40 unless the rail profile is stored canted,
        then 0. [-]
    flange_back_distance : float
        Distance between the two wheels' flange backs. [m]
    flange_back : float or None
        Flange-back position in the wheel profile's coordinates; ``None``: the built-in profile's value, or
        −70 mm (S1002 convention) for files. [m]
    nominal_radius : float
        Wheel rolling radius at the tread datum. [m]
    datum_offset : float
        Distance of the tread datum from the flange back. [m]
    """

    gauge: float = 1.435
    gauge_height: float = 0.014
    cant: float | None = None
    flange_back_distance: float = 1.360
    flange_back: float | None = None
    nominal_radius: float = 0.46
    datum_offset: float = 0.070

    def __post_init__(self):
        _finite("gauge", self.gauge, 0.5, 2.5, "m")
        _finite("gauge_height", self.gauge_height, 0.0, 0.03, "m")
        if self.cant is not None:
            _finite("cant", self.cant, -0.2, 0.2)
        _finite("flange_back_distance", self.flange_back_distance, 0.5, 2.5, "m")
        if self.flange_back is not None:
            _finite("flange_back", self.flange_back, -0.3, 0.3, "m")
        _finite("nominal_radius", self.nominal_radius, 0.1, 1.5, "m")
        _finite("datum_offset", self.datum_offset, 0.0, 0.2, "m")


@dataclass(frozen=True, eq=False)
class WheelBody:
    """The wheel as a body of revolution in track coordinates: its profile as radius r over the axial coordinate u,
    the axle through ``centre`` (y, z) turned by the roll in the y–z plane, the wheelset yawed by ψ about the
    vertical through (x = 0, y = ``pivot_y``). The exact normal method takes its gap from it (CONTACT's 3-D
    surfaces): the rolling-direction curvature of every strip (Meusnier's cos γ/r with the strip's own angle and
    radius), the yawed wheel's contact locus and its lead come out of the shape itself.

    Attributes
    ----------
    u, r : ndarray
        The profile: radius over the axial coordinate. [m]
    centre : (float, float)
        The axle's point (y, z) in track coordinates. [m]
    roll : float
        The axle's roll in the y–z plane. [rad]
    yaw : float
        ψ of the wheelset. [rad]
    pivot_y : float
        Track y of the vertical the wheelset yaws about. [m]
    """

    u: np.ndarray
    r: np.ndarray
    centre: tuple[float, float]
    roll: float
    yaw: float
    pivot_y: float

    def inside(self, x, y, z):
        """r(u) − ρ at track points: positive inside the wheel, the distance to its surface along the radius.

        Parameters
        ----------
        x, y, z : float or array_like
            Track coordinates (x along the track, y lateral, z up). [m]

        Returns
        -------
        ndarray
            r(u) − ρ. [m]
        """
        c, sn = math.cos(self.yaw), math.sin(self.yaw)
        # into the unyawed wheelset's frame: turn back by ψ about the vertical through (0, pivot_y)
        yr = y - self.pivot_y
        xb = x * c + yr * sn
        yb = self.pivot_y - x * sn + yr * c
        ca, sa = math.cos(self.roll), math.sin(self.roll)
        dy, dz = yb - self.centre[0], z - self.centre[1]
        u = dy * ca + dz * sa  # along the axle
        w = -dy * sa + dz * ca  # radial, in the y–z plane (down positive)
        rho = np.sqrt(xb * xb + w * w)
        return np.interp(u, self.u, self.r) - rho


@dataclass(frozen=True, eq=False)
class ContactGeometry:
    """Wheel over rail in track and contact-plane coordinates (all SI).

    Attributes
    ----------
    y_track : ndarray
        Common lateral grid in track coordinates. [m]
    z_rail, z_wheel : ndarray
        Placed rail and wheel surfaces on ``y_track`` (z down, wheel touching the rail). [m]
    y_contact, z_contact : float
        Point of first contact in track coordinates. [m]
    contact_angle : float
        Angle of the contact plane against the track plane (positive: normal tilted towards the track
        centre, as on a flange). [rad]
    rolling_radius : float
        Wheel radius at the contact point. [m]
    s : ndarray
        Lateral coordinate in the contact plane, uniform, s = 0 at the contact point. [m]
    separation : ndarray
        Undeformed distance f(s) of the surfaces, normal to the contact plane, f(0) = 0. [m]
    rail_height : ndarray
        Rail surface along s, normal coordinate in the contact plane (positive into the rail). [m]
    vertical_closure : ndarray
        How fast the separation f(s) closes as the wheel is lowered vertically, −∂f/∂z_wheel: cos γ at the contact
        point, more where the surfaces are inclined the other way (the lateral part of the vertical motion in the
        contact plane; CONTACT lowers the wheelset vertically). [-]
    dy : float
        Lateral shift of the wheelset. [m]
    wheel, rail : Profile
    cant : float
        Rail cant applied to the rail profile (0 for a rail stored canted). [-]
    region : str
        Where the wheel touches (:func:`wheel_region`): ``"tread"``, ``"flange"`` (root and face, up to the
        steepest flange angle), ``"flange tip"`` (past the steepest angle: flange climbing, or the wheel up on
        its flange) or ``"flange back"``.
    """

    y_track: np.ndarray
    z_rail: np.ndarray
    z_wheel: np.ndarray
    y_contact: float
    z_contact: float
    contact_angle: float
    rolling_radius: float
    s: np.ndarray
    separation: np.ndarray
    rail_height: np.ndarray
    dy: float
    roll: float
    wheel: Profile
    rail: Profile
    track: TrackGeometry
    cant: float = 0.0
    region: str = "tread"
    vertical_closure: np.ndarray | None = None
    wheel_body: WheelBody | None = None
    plane_offset: float = 0.0
    window: float = 0.04

    def in_plane(self, angle: float, y_ref: float) -> ContactGeometry:
        """The same wheel and rail seen in another contact plane (CONTACT's plane of a combined patch: the weighted
        reference angle through the weighted reference point).

        Parameters
        ----------
        angle : float
            The plane's inclination. [rad]
        y_ref : float
            Track y of the rail's surface point the plane passes through. [m]

        Returns
        -------
        ContactGeometry
        """
        z_ref = float(np.interp(y_ref, self.y_track, self.z_rail))
        s, f, fr, closure, s_offset = _plane_section(self.y_track, self.z_rail, self.z_wheel, y_ref, z_ref, angle,
                                                     self.window, self.spacing)  # fmt: skip
        return replace(self, y_contact=float(y_ref), z_contact=z_ref, contact_angle=float(angle), s=s, separation=f,
                       rail_height=fr, vertical_closure=closure, plane_offset=s_offset)  # fmt: skip

    def interpenetration(self, vertical_approach: float) -> list[dict]:
        """The regions where the wheel overlaps the rail in the vertical view, as CONTACT locates its patches.

        Parameters
        ----------
        vertical_approach : float
            How far the wheel is lowered from its first touch. [m]

        Returns
        -------
        list of dict
            Laterally ordered; each with its lateral extent ``y`` and the rail's ``z`` at its ends [m], its weight
            ∝ ∫ p^{5/2} dy, the weighted centre ``y_ref`` [m] and surface angle ``angle`` [rad] (CONTACT's
            ``compute_wgt_center_1d``).
        """
        pen = vertical_approach - (self.z_rail - self.z_wheel)
        idx = np.flatnonzero(pen > 0.0)
        if idx.size == 0:
            return []
        slope_angle = -np.arctan(np.gradient(self.z_rail, self.y_track))
        out = []
        for run in np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1):
            w = pen[run] ** 2.5
            total = float(np.sum(w))
            out.append({
                "y": (float(self.y_track[run[0]]), float(self.y_track[run[-1]])),
                "z": (float(self.z_rail[run[0]]), float(self.z_rail[run[-1]])),
                "weight": total,
                "y_ref": float(np.sum(w * self.y_track[run])) / total,
                "angle": float(np.sum(w * slope_angle[run])) / total,
            })  # fmt: skip
        return out

    @property
    def locus_x(self) -> float:
        """Track x of the wheel's lowest point at the first contact (−(y_c − y_ws) tan ψ for a yawed wheelset; the
        exact method's x counts from it). [m]"""
        if self.wheel_body is None:
            return 0.0
        b = self.wheel_body
        return -(self.y_contact - b.pivot_y) * math.tan(b.yaw)

    def plane_s(self, y) -> np.ndarray:
        """The contact plane's s of the rail's surface points.

        Parameters
        ----------
        y : float or array_like
            Track y of the points. [m]

        Returns
        -------
        ndarray
            s in the contact plane. [m]
        """
        y = np.asarray(y, dtype=float)
        z = np.interp(y, self.y_track, self.z_rail)
        g0 = self.contact_angle
        return (y - self.y_contact) * math.cos(g0) - (z - self.z_contact) * math.sin(g0) - self.plane_offset

    def reference_s(self, vertical_approach: float) -> float:
        """The contact plane's s of CONTACT's reference point: the centre of the vertical interpenetration p(y)
        weighted by ∫ (p − y²-free x-parabola)² dx ∝ p^{5/2} (CONTACT's ``compute_wgt_center_1d``), on the rail's
        surface. CONTACT centres an element on it.

        Parameters
        ----------
        vertical_approach : float
            How far the wheel is lowered from its first touch. [m]

        Returns
        -------
        float
            s of the reference point. [m]
        """
        pen = vertical_approach - (self.z_rail - self.z_wheel)
        w = np.where(pen > 0.0, pen, 0.0) ** 2.5
        total = float(np.sum(w))
        if total <= 0.0:
            return 0.0
        return float(self.plane_s(float(np.sum(w * self.y_track)) / total))

    def gap(self, x, s_points, lower: float = 0.0) -> np.ndarray:
        """The undeformed distance of the surfaces along the contact plane's normal at points (x, s) of the plane,
        the wheel a body of revolution (:class:`WheelBody`).

        Parameters
        ----------
        x : array_like
            Along the rolling direction, from :attr:`locus_x`. [m]
        s_points : array_like
            Across, in the contact plane. [m]
        lower : float
            How far the wheel is lowered vertically from its first touch. [m]

        Returns
        -------
        ndarray
            The gap, shape (len(x), len(s_points)). [m]
        """
        b = self.wheel_body
        x = np.asarray(x, dtype=float)[:, None]
        sp = np.asarray(s_points, dtype=float)[None, :]
        g0 = self.contact_angle
        cg, sg = math.cos(g0), math.sin(g0)
        nr = np.interp(sp, self.s, self.rail_height)
        nw0 = nr - np.interp(sp, self.s, self.separation)
        # the line through (x, s) along the plane's normal n: track Δy = s cos γ + n sin γ, Δz = −s sin γ + n cos γ
        xt = self.locus_x + x + 0.0 * sp
        yc, zc = self.y_contact, self.z_contact - lower
        sp = sp + self.plane_offset

        def phi(n):
            return b.inside(xt, yc + sp * cg + n * sg, zc - sp * sg + n * cg)

        # the wheel's surface on that line, by the secant method from its section's value and the Meusnier estimate
        n1 = nw0 - x * x * cg / (2.0 * self.rolling_radius)
        n0 = n1 + 1e-6
        f0, f1 = phi(n0), phi(n1)
        for _ in range(8):
            d = f1 - f0
            safe = np.abs(d) > 1e-18
            n2 = np.where(safe, n1 - f1 * (n1 - n0) / np.where(safe, d, 1.0), n1)
            n0, f0 = n1, f1
            n1, f1 = n2, phi(n2)
            if float(np.max(np.abs(f1))) < 1e-10:
                break
        return nr - n1

    @cached_property
    def rail_slope(self) -> np.ndarray:
        """Slope dn/ds of the rail surface in the contact plane (0 at the contact point). [-]"""
        return np.gradient(self.rail_height, self.s)

    def local_angle(self, s_points) -> np.ndarray:
        """The rail surface's own contact angle γ − atan(dn/ds): each element's inclination in track coordinates.

        Parameters
        ----------
        s_points : array_like
            Positions s in the contact plane. [m]

        Returns
        -------
        ndarray
            The angle. [rad]
        """
        return self.contact_angle - np.arctan(np.interp(s_points, self.s, self.rail_slope))

    @property
    def spacing(self) -> float:
        """Grid spacing of ``s``. [m]"""
        return float(self.s[1] - self.s[0])


def _rotate(y, z, theta):
    """Rotate points so that the line z = 0 becomes the line of slope dz/dy = −tan θ (z down)."""
    c, s = math.cos(theta), math.sin(theta)
    return y * c + z * s, -y * s + z * c


#: the steepest wheel slope |dz/dy| whose yawed lead the contact locus follows (the flange face reaches about 3) [-]
LOCUS_MAX_SLOPE = 6.0


def _yawed_locus(z_section, spacing, yaw, radius):
    """The lowest points of a yawed wheel over the track's lateral grid (CONTACT's contact locus): at rolled distance
    X from the axle's plane the wheel's section lies shifted laterally by ψX and raised by X²/(2R), so the lowest
    point at y is max_X [z(y + ψX) − X²/(2R)] (z down), taken over the grid's own shifts k·Δy = ψX. Where the
    wheel's slope is z', the locus leads by X = ψ R z' and lies lower by ψ² R z'²/2 (0.3 mm on a flange face at
    16 mrad). Returns the locus and, per point, the lateral offset ψX of the section point it comes from. [m]"""
    n = z_section.size
    k_max = int(math.ceil(abs(yaw) ** 2 * radius * LOCUS_MAX_SLOPE / spacing))
    out = z_section.copy()
    best = np.zeros(n, dtype=int)  # the grid shift k of each point's lowest point (section index − track index)
    for k in range(1, k_max + 1):
        drop = (k * spacing / yaw) ** 2 / (2.0 * radius)
        for lo, src, sign in ((slice(0, n - k), z_section[k:], 1), (slice(k, n), z_section[: n - k], -1)):
            better = src - drop > out[lo]
            out[lo] = np.where(better, src - drop, out[lo])
            best[lo] = np.where(better, sign * k, best[lo])
    # the maximum between the grid's shifts: a parabola through the best shift and its two neighbours
    idx = np.arange(n)

    def f(k):
        j = np.clip(idx + k, 0, n - 1)
        return z_section[j] - (k * spacing / yaw) ** 2 / (2.0 * radius)

    fm, f0, fp = f(best - 1), out, f(best + 1)
    curv = fm - 2.0 * f0 + fp
    inner = (idx + best - 1 >= 0) & (idx + best + 1 <= n - 1) & (curv < 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(inner, 0.5 * (fm - fp) / np.where(inner, curv, 1.0), 0.0)
    t = np.clip(t, -0.5, 0.5)
    out = np.where(inner, f0 - 0.25 * (fm - fp) * t, out)
    return out, (best + t) * spacing


def place_rail(rail: Profile, track: TrackGeometry, spacing: float, smooth: float | None = None, curve: bool = True):
    """Rail surface in track coordinates (canted, gauge point at gauge/2, top at z = 0), from the rail's curve
    along its arc length (:meth:`Profile.curve`; ``curve=False``: the polyline through its points)."""
    cant = track.cant if track.cant is not None else (0.0 if rail.canted else 1.0 / 40.0)
    y, z = rail.curve(smooth=smooth) if curve else (rail.y, rail.z)
    if cant:
        itop = int(np.argmin(z))
        y, z = _rotate(y - y[itop], z - z[itop], math.atan(cant))
    yg, zg = envelope(y, z, spacing, upper=True)
    itop = int(np.argmin(zg))
    ztop = zg[itop]
    # gauge point: first point from the top towards the gauge side (negative y) below gauge_height
    side = zg[: itop + 1][::-1] - ztop
    k = np.flatnonzero(side >= track.gauge_height)
    if k.size:
        j = itop - int(k[0])  # grid index at/below the gauge height
        # linear interpolation between j and j+1
        z0, z1 = zg[j] - ztop, zg[j + 1] - ztop
        t = (track.gauge_height - z0) / (z1 - z0) if z1 != z0 else 0.0
        y_gauge = yg[j] + t * (yg[j + 1] - yg[j])
    else:
        # the profile may stop above the gauge height (e.g. a vertical gauge face cut off): use its end
        y_gauge = float(rail.y.min() if not cant else y.min())
    shift = 0.5 * track.gauge - y_gauge
    return y + shift, z - ztop, cant


def _plane_section(yg, zrg, zwg, yc, zc, gamma, window, spacing):
    """Both surfaces in the contact plane through (yc, zc) inclined by γ: the uniform s, the separation f(s) normal to
    the plane (least value 0 at s = 0), the rail's height there, the separation's vertical closure, and the s of
    (yc, zc) on the re-zeroed axis."""
    sel = np.abs(yg - yc) <= window * 1.5 + 10 * spacing
    sr, nr = _rotate(yg[sel] - yc, zrg[sel] - zc, -gamma)
    sw, nw = _rotate(yg[sel] - yc, zwg[sel] - zc, -gamma)
    s_lo, s_hi = max(sr.min(), sw.min(), -window), min(sr.max(), sw.max(), window)
    n_lo, n_hi = int(math.ceil(s_lo / spacing)), int(math.floor(s_hi / spacing))
    s = spacing * np.arange(n_lo, n_hi + 1)
    _, fr = envelope(sr, nr, spacing, upper=True, y_range=(s[0], s[-1]))
    _, fw = envelope(sw, nw, spacing, upper=False, y_range=(s[0], s[-1]))
    f = fr - fw
    # the separation's closure when the wheel is lowered vertically by a small dz (its lateral part in the plane
    # slides the wheel over the rail): linear over the approaches of a contact (tens of µm)
    dz = 50e-6
    sw2, nw2 = _rotate(yg[sel] - yc, zwg[sel] + dz - zc, -gamma)
    _, fw2 = envelope(sw2, nw2, spacing, upper=False, y_range=(s[0], s[-1]))
    closure = (fw2 - fw) / dz
    j = int(np.argmin(f))
    s_offset = float(s[j])
    return s - s_offset, f - f[j], fr, closure, s_offset


def place_wheel_on_rail(
    wheel=DEFAULT_WHEEL,
    rail=DEFAULT_RAIL,
    dy: float = 0.0,
    roll: float = 0.0,
    track: TrackGeometry | None = None,
    spacing: float = 2e-5,
    window: float = 0.04,
    smooth: float | None = None,
    roll_axis: str = "wheelset",
    interpolation: str = "spline",
    yaw: float = 0.0,
) -> ContactGeometry:
    """Place a wheel over its rail and find the contact point and the undeformed separation.

    Parameters
    ----------
    wheel, rail : str, Path or Profile
        Built-in names, files or profiles.
    dy : float
        Lateral shift of the wheelset towards the field side of this (right) rail. [m]
    roll : float
        Roll of the wheelset relative to the rail, positive lifting the field side of the wheel. [rad]
    track : TrackGeometry, optional
        Gauge, cant, flange-back distance, nominal radius.
    spacing : float
        Lateral grid spacing. [m]
    window : float
        Half width of the contact-plane window around the contact point. [m]
    smooth : float, optional
        λ of a smoothing spline along both profiles' arc length (:meth:`Profile.curve`); default: the
        interpolating spline through every point. [m³]
    roll_axis : {"wheelset", "datum"}
        Roll about the wheelset centre, the nominal radius above the track centre (default, CONTACT's convention),
        or about the wheel's tread datum (which differs by a lateral shift of about R0·θ).
    interpolation : {"spline", "linear"}
        How the profiles join their points: a cubic spline along the arc length (default, CONTACT's approach,
        :meth:`Profile.curve`) or straight lines (the piecewise-linear surface, whose kinks are pressure
        singularities of the exact solution: its p_max does not converge with the element size).
    yaw : float
        Yaw ψ of the wheelset. The lowest points of a yawed wheel (its contact locus) lie at track y = y_ws + u cos ψ
        for the axial coordinate u from the wheelset centre: the wheel's section moves towards the track centre by
        u (1 − cos ψ), 0.05 mm at 12 mrad on a standard-gauge wheelset. The gap's own yaw term (the section turning
        along the rolling direction) is the exact method's (:func:`wheelrail.normal.contact.solve_normal`). [rad]

    Returns
    -------
    ContactGeometry

    Raises
    ------
    NoContactError
        The profiles do not overlap laterally, or the closest approach lies at the end of the overlap (the
        wheel is off the rail).
    """
    track = track or TrackGeometry()
    _finite("dy", dy, -0.1, 0.1, "m")
    _finite("roll", roll, -0.1, 0.1, "rad")
    _finite("yaw", yaw, -0.1, 0.1, "rad")
    wheel = load_profile(wheel, kind="wheel")
    rail = load_profile(rail, kind="rail")
    if interpolation not in ("spline", "linear"):
        raise InputError(f"unknown profile interpolation {interpolation!r}; valid: spline, linear")
    spline = interpolation == "spline"
    if smooth and not spline:
        raise InputError("smooth is the smoothing of the profile spline: it needs interpolation='spline'")
    yr, zr, cant = place_rail(rail, track, spacing, smooth, spline)
    fb = (
        track.flange_back
        if track.flange_back is not None
        else (wheel.flange_back if wheel.flange_back is not None else -0.070)
    )
    y_datum = fb + track.datum_offset
    wy, wz = wheel.curve(smooth=smooth) if spline else (wheel.y, wheel.z)
    z_datum = float(np.interp(y_datum, wheel.y, wheel.z))  # (the points are ascending in y; the curve may not be)
    yw = wy - y_datum
    zw = wz - z_datum
    if roll_axis not in ("wheelset", "datum"):
        raise InputError(f"unknown roll axis {roll_axis!r}; valid: wheelset, datum")
    y_d = 0.5 * track.flange_back_distance + track.datum_offset + dy  # the tread datum in track y
    R0 = track.nominal_radius
    ug, rg = envelope(yw, R0 + zw, spacing, upper=False)  # the radius over the axial coordinate (the outer side)
    yc_axle, zc_axle = _rotate(0.0, -R0, -roll)  # the axle's centre, turned with the profile (about the datum)
    shift = 0.0
    if roll:
        yw, zw = _rotate(yw, zw, -roll)
        if roll_axis == "wheelset":  # the datum turns with the wheelset about its centre (0, -R0), z down
            th = -roll
            shift = y_d * (math.cos(th) - 1.0) + track.nominal_radius * math.sin(th)
    yw = yw + y_d + shift
    if yaw:  # the yawed wheel's contact locus: axial coordinates from the wheelset centre (track y = dy) times cos ψ
        yw = dy + (yw - dy) * math.cos(yaw)
    lo, hi = max(yr.min(), yw.min()), min(yr.max(), yw.max())
    if hi - lo < 10 * spacing:
        raise NoContactError(
            f"wheel and rail do not overlap laterally at dy={dy * 1e3:g} mm (rail spans {yr.min() * 1e3:.1f}"
            f"..{yr.max() * 1e3:.1f} mm, wheel {yw.min() * 1e3:.1f}..{yw.max() * 1e3:.1f} mm in track y)"
        )
    yg, zrg = envelope(yr, zr, spacing, upper=True, y_range=(lo, hi))
    _, zwg = envelope(yw, zw, spacing, upper=False, y_range=(lo, hi))
    locus_shift = np.zeros_like(zwg)
    if yaw:
        zwg, locus_shift = _yawed_locus(zwg, spacing, yaw, R0)
    gap = zrg - zwg
    ic = int(np.argmin(gap))
    min_gap = float(gap[ic])
    edge = 0.5e-3
    if yg[ic] - lo < edge or hi - yg[ic] < edge:
        raise NoContactError(
            f"wheel and rail do not touch at dy={dy * 1e3:g} mm: the closest approach lies at the end of the "
            f"profiles' overlap (y={yg[ic] * 1e3:.2f} mm, vertical gap {min_gap * 1e3:.3f} mm relative to "
            f"the nominal wheel height); the wheel is off the rail"
        )
    zwg = zwg + min_gap  # lower the wheel onto the rail
    body = WheelBody(u=ug, r=rg, centre=(float(yc_axle + y_d + shift), float(zc_axle + min_gap)), roll=float(roll),
                     yaw=float(yaw), pivot_y=float(dy))  # fmt: skip
    # contact angle from the rail slope (central difference over ±0.1 mm)
    k = max(1, int(round(1e-4 / spacing)))
    i0, i1 = max(ic - k, 0), min(ic + k, len(yg) - 1)
    slope = (zrg[i1] - zrg[i0]) / (yg[i1] - yg[i0])
    gamma = -math.atan(slope)
    yc, zc = float(yg[ic]), float(zrg[ic])
    # rolling radius: nominal radius plus the wheel's z at the contact point (z down)
    y_w_local = (dy + (yc + locus_shift[ic] - dy) / math.cos(yaw)) - (y_d + shift) + y_datum
    r_contact = track.nominal_radius + float(np.interp(y_w_local, wheel.y, wheel.z)) - z_datum
    s, f, fr, closure, s_offset = _plane_section(yg, zrg, zwg, yc, zc, gamma, window, spacing)
    return ContactGeometry(
        y_track=yg,
        z_rail=zrg,
        z_wheel=zwg,
        y_contact=yc,
        z_contact=zc,
        contact_angle=gamma,
        rolling_radius=r_contact,
        s=s,
        separation=f,
        rail_height=fr,
        vertical_closure=closure,
        dy=float(dy),
        roll=float(roll),
        wheel=wheel,
        rail=rail,
        track=track,
        cant=float(cant),
        region=wheel_region(wheel, y_w_local, gamma),
        wheel_body=body,
        plane_offset=s_offset,
        window=float(window),
    )


#: contact angles above this on the flange side count as flange contact [rad]
FLANGE_ANGLE = math.radians(20.0)


def wheel_region(wheel: Profile, y_local: float, contact_angle: float) -> str:
    """Which part of a right-side wheel profile touches the rail.

    Parameters
    ----------
    wheel : Profile
        Flange at negative y (the convention of :mod:`wheelrail.profiles`).
    y_local : float
        Contact point in the wheel profile's coordinates. [m]
    contact_angle : float
        [rad]

    Returns
    -------
    str
        ``"flange back"`` (beyond the flange tip, towards the back), ``"flange tip"`` (between the tip and the
        steepest point of the flange face, with a contact angle more than 3° below the steepest flange angle:
        the angle falls again as the wheel climbs), ``"flange"``
        (the face or root with a contact angle above :data:`FLANGE_ANGLE`), else ``"tread"``.
    """
    y, z = wheel.y, wheel.z
    i_tip = int(np.argmax(z))
    if i_tip == 0 or i_tip == len(y) - 1 or z[i_tip] - z.min() < 0.010:
        return "flange" if abs(contact_angle) > FLANGE_ANGLE else "tread"  # no flange inside the profile
    y_tip = float(y[i_tip])
    face = slice(i_tip, len(y))
    slope = np.gradient(z[face], y[face])
    k = int(np.argmin(slope))  # steepest descent from the tip towards the tread
    y_steep, steepest = float(y[face][k]), math.atan(-float(slope[k]))
    if y_local < y_tip - 0.5e-3:
        return "flange back"
    if y_local < y_steep and contact_angle < steepest - math.radians(3.0):
        return "flange tip"
    return "flange" if contact_angle > FLANGE_ANGLE else "tread"
