"""Readers for SIMPACK ``.prw``/``.prr``, MiniProf ``.ban`` and plain (y, z) text/CSV profile files."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from wheelrail._io import read_text
from wheelrail.citations import cite
from wheelrail.errors import InputError, ProfileFormatError

__all__ = ["Profile", "read_profile", "load_profile", "builtin_profiles", "BUILTIN_PROFILES"]

_MM = 1e-3
#: arc-length spacing of the profile curve the placement samples (a tenth of the surfaces' lateral grid would do;
#: 10 µm leaves the linear pieces between samples 1e-3 of the finest element's curvature error) [m]
CURVE_STEP = 1e-5

#: a backward step of the points is accepted only on parts steeper than this (|dz|/|dy|): undercut rail sides
_STEEP = 0.5


@dataclass(frozen=True)
class Profile:
    """A wheel or rail cross-section profile.

    Attributes
    ----------
    y : ndarray
        Lateral coordinates of the points, ascending, positive towards the field side. [m]
    z : ndarray
        Vertical coordinates, positive downwards. [m]
    kind : str
        ``"wheel"`` or ``"rail"``.
    name : str
        Built-in name or file name.
    source : str
        Where the data come from (file path, upstream origin and license for built-ins).
    canted : bool
        For rails: the data are stored already inclined (canted) in track position.
    flange_back : float or None
        For wheels: lateral position of the flange back in the profile's coordinates. [m]
    """

    y: np.ndarray
    z: np.ndarray
    kind: str
    name: str = "profile"
    source: str = ""
    canted: bool = False
    flange_back: float | None = None
    meta: dict = field(default_factory=dict, compare=False)

    def surface(self, spacing: float = 1e-5, smooth: float | None = None):
        """The contact surface as a function z(y) on a uniform grid.

        Vertical and undercut parts of the polyline are resolved by taking the envelope that faces the other
        body: the smallest z for a rail (its top), the largest z for a wheel (its running surface).

        Parameters
        ----------
        spacing : float
            Grid spacing. [m]
        smooth : float, optional
            Smoothing parameter λ of :func:`scipy.interpolate.make_smoothing_spline` applied to the surface
            (in m³, i.e. the units of the penalised second derivative); ``None`` keeps the piecewise-linear
            surface through the points.

        Returns
        -------
        y, z : ndarray
            Uniform grid and surface height. [m]
        """
        return _surface_cached(self, spacing, smooth)

    def curve(self, step: float = CURVE_STEP, smooth: float | None = None):
        """The profile as a smooth curve along its arc length, sampled every ``step``.

        A cubic spline through the points, parametrised by the cumulative chord length (CONTACT's approach:
        interpolating by default, a smoothing spline with ``smooth``): y(s) and z(s) are twice continuously
        differentiable, so the surface has no kinks between the measured points (whose curvature jumps would make
        pressure singularities in an exact solution) and steep parts (a flange face) keep their shape.

        Parameters
        ----------
        step : float
            Arc-length spacing of the samples. [m]
        smooth : float, optional
            λ of :func:`scipy.interpolate.make_smoothing_spline` on y(s) and z(s) (it penalises ∫(y''² + z''²) ds;
            [m³] as ``surface``'s); ``None`` or 0: the interpolating spline through every point.

        Returns
        -------
        y, z : ndarray
            Points along the curve, in the order of the profile's points. [m]
        """
        return _curve_cached(self, step, smooth)


_SURFACE_CACHE: dict = {}
_CURVE_CACHE: dict = {}


def natural_cubic_spline(t, values, ts):
    """The natural cubic spline through (t_i, values_i) (zero curvature at both ends), at ``ts``; ``values`` of
    shape (n, m) for m curves at once. Plain numpy (a tridiagonal solve): a short command need not load scipy.

    Examples
    --------
    >>> t = np.array([0.0, 1.0, 2.0, 3.0])
    >>> [round(float(v), 6) for v in natural_cubic_spline(t, (t**3)[:, None], np.array([1.5]))[:, 0]]
    [3.15]
    """
    t = np.asarray(t, float)
    v = np.asarray(values, float)
    n = len(t)
    h = np.diff(t)
    slope = np.diff(v, axis=0) / h[:, None]
    m = np.zeros_like(v)  # second derivatives, zero at both ends
    if n > 2:
        diag = 2.0 * (h[:-1] + h[1:])
        rhs = 6.0 * (slope[1:] - slope[:-1])
        sub = h[1:-1]  # below and above the diagonal
        for i in range(1, n - 2):  # Thomas: eliminate the sub-diagonal
            w = sub[i - 1] / diag[i - 1]
            diag[i] -= w * sub[i - 1]
            rhs[i] -= w * rhs[i - 1]
        inner = np.empty_like(rhs)
        inner[-1] = rhs[-1] / diag[-1]
        for i in range(n - 4, -1, -1):
            inner[i] = (rhs[i] - sub[i] * inner[i + 1]) / diag[i]
        m[1:-1] = inner
    ts = np.asarray(ts, float)
    i = np.clip(np.searchsorted(t, ts, side="right") - 1, 0, n - 2)
    hi = h[i][:, None]
    a = ((t[i + 1] - ts)[:, None]) / hi
    b = 1.0 - a
    return a * v[i] + b * v[i + 1] + ((a**3 - a) * m[i] + (b**3 - b) * m[i + 1]) * hi * hi / 6.0


def _curve_cached(profile: Profile, step: float, smooth):
    key = (id(profile), step, smooth)
    hit = _CURVE_CACHE.get(key)
    if hit is not None and hit[0] is profile:
        return hit[1], hit[2]
    y, z = np.asarray(profile.y, float), np.asarray(profile.z, float)
    seg = np.hypot(np.diff(y), np.diff(z))
    keep = np.concatenate([[True], seg > 1e-9])  # repeated points have no arc length of their own
    y, z = y[keep], z[keep]
    t = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))])
    n = max(int(math.ceil(t[-1] / step)), 1) + 1
    ts = np.linspace(0.0, t[-1], n)
    if len(t) < 3:
        ys, zs = np.interp(ts, t, y), np.interp(ts, t, z)
    elif smooth:
        from scipy.interpolate import make_smoothing_spline

        ys, zs = make_smoothing_spline(t, y, lam=smooth)(ts), make_smoothing_spline(t, z, lam=smooth)(ts)
    else:
        ys, zs = natural_cubic_spline(t, np.column_stack([y, z]), ts).T
    if len(_CURVE_CACHE) > 64:
        _CURVE_CACHE.clear()
    _CURVE_CACHE[key] = (profile, ys, zs)
    return ys, zs


def _surface_cached(profile: Profile, spacing: float, smooth):
    key = (id(profile), spacing, smooth)
    hit = _SURFACE_CACHE.get(key)
    if hit is not None and hit[0] is profile:
        return hit[1], hit[2]
    yg, zg = envelope(profile.y, profile.z, spacing, upper=(profile.kind == "rail"))
    if smooth:
        from scipy.interpolate import make_smoothing_spline

        zg = make_smoothing_spline(yg, zg, lam=smooth)(yg)
    if len(_SURFACE_CACHE) > 64:
        _SURFACE_CACHE.clear()
    _SURFACE_CACHE[key] = (profile, yg, zg)
    return yg, zg


def envelope(y, z, spacing: float, upper: bool, y_range=None):
    """Envelope z(y) of a polyline on a uniform grid.

    Parameters
    ----------
    y, z : array_like
        Polyline points (any order along the line). [m]
    spacing : float
        Grid spacing. [m]
    upper : bool
        ``True``: the smallest z at each y (the upper side with z pointing down); ``False``: the largest z.
    y_range : (float, float), optional
        Grid limits; default the polyline's extent. [m]

    Returns
    -------
    yg, zg : ndarray
        Grid and envelope. [m]
    """
    y = np.asarray(y, float)
    z = np.asarray(z, float)
    lo, hi = (y.min(), y.max()) if y_range is None else y_range
    n = int(math.floor((hi - lo) / spacing + 1e-9)) + 1
    yg = lo + spacing * np.arange(n)
    fill = np.inf if upper else -np.inf
    zg = np.full(n, fill)
    # each segment contributes the grid points inside its lateral span
    y0, y1, z0, z1 = y[:-1], y[1:], z[:-1], z[1:]
    ylo, yhi = np.minimum(y0, y1), np.maximum(y0, y1)
    i0 = np.clip(np.ceil((ylo - lo) / spacing - 1e-9).astype(np.int64), 0, n)
    i1 = np.clip(np.floor((yhi - lo) / spacing + 1e-9).astype(np.int64), -1, n - 1)
    counts = np.maximum(i1 - i0 + 1, 0)
    seg = np.repeat(np.arange(len(y0)), counts)
    start = np.repeat(i0, counts)
    offs = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    idx = start + offs
    dy = y1[seg] - y0[seg]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(dy != 0, (yg[idx] - y0[seg]) / dy, 0.0)
    zi = z0[seg] + t * (z1[seg] - z0[seg])
    if upper:
        np.minimum.at(zg, idx, zi)
    else:
        np.maximum.at(zg, idx, zi)
    ok = np.isfinite(zg)
    if not ok.all():
        zg = np.interp(yg, yg[ok], zg[ok])
    return yg, zg


# --------------------------------------------------------------------------------------------------- readers
_FLOAT = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][-+]?\d+)?"
#: a wheel or rail profile spans this lateral range [m]; outside it the length unit is wrong (20 mm: a rail head is
#: about 70 mm wide, a wheel's tread and flange about 130 mm; either in inches spans 3-5 units)
SPAN_RANGE = (0.020, 0.400)
#: length units a plain table may be written in, by name: metres per file unit
LENGTH_UNITS = {"mm": 1e-3, "m": 1.0, "um": 1e-6, "µm": 1e-6}
_DECIMAL_COMMA = re.compile(r"^[-+]?\d*,\d+(?:[eE][-+]?\d+)?$")


def _notice(message: str) -> None:
    """A one-line notice that an input was read in a way the user did not spell out."""
    import warnings

    from wheelrail.errors import WheelRailWarning

    warnings.warn(message, WheelRailWarning, stacklevel=3)


def _tokens(text: str, decimal_comma: bool) -> list[str]:
    if decimal_comma:
        return [p.replace(",", ".") for p in re.split(r"[\s;]+", text.strip()) if p]
    return [p for p in re.split(r"[\s,;]+", text.strip()) if p]


def _parse_pair(text: str, path, lineno: int, columns=None, decimal_comma: bool = False):
    parts = _tokens(text, decimal_comma)
    if columns is None:
        if len(parts) > 2:
            raise ProfileFormatError(
                f"{path}:{lineno}: {len(parts)} numbers on a line where a profile has two (y z): choose the "
                f"columns (--wheel-columns/--rail-columns i,j; read_profile(..., columns=(i, j)))"
            )
        columns = (0, 1)
    if len(parts) <= max(columns):
        raise ProfileFormatError(f"{path}:{lineno}: expected two numbers (y z), got {text.strip()!r}")
    try:
        yv, zv = (float(parts[c].replace("D", "e").replace("d", "e")) for c in columns)
    except ValueError:
        raise ProfileFormatError(f"{path}:{lineno}: not a number pair (y z): {text.strip()!r}") from None
    if not (math.isfinite(yv) and math.isfinite(zv)):
        raise ProfileFormatError(f"{path}:{lineno}: non-finite coordinate in {text.strip()!r}")
    return yv, zv


def _flag_number(flags, key, path, default=None, choices=None):
    """A numeric header field, checked: finite, positive, or one of ``choices``; one readable line otherwise."""
    raw = flags.get(key)
    if raw is None:
        return default
    try:
        v = float(str(raw).replace("D", "e").replace("d", "e"))
    except ValueError:
        v = math.nan
    ok = math.isfinite(v) and (v in choices if choices is not None else v > 0)
    if not ok:
        want = " or ".join(f"{c:g}" for c in choices) if choices is not None else "a finite positive number"
        raise ProfileFormatError(f"{path}: header field {key} = {raw!r} must be {want}")
    return v


def _read_simpack(lines, path, columns):
    flags, header = {}, {}
    pts, lines_no = [], []
    inside = False
    section = ""
    for no, raw in enumerate(lines, 1):
        s = raw.split("!", 1)[0].strip()
        if not s:
            continue
        low = s.lower()
        if low.startswith("point.begin"):
            inside = True
            continue
        if low.startswith("point.end"):
            inside = False
            continue
        if low.endswith(".begin"):
            section = low[: -len(".begin")]
            continue
        if low.endswith(".end"):
            section = ""
            continue
        if inside:
            pts.append(_parse_pair(s, path, no, columns))
            lines_no.append(no)
        elif "=" in s:
            key, val = (t.strip() for t in s.split("=", 1))
            val = val.strip("'\"")
            # the file type lives in the header section; the spline section's ``type`` is the original data's
            (header if section == "header" else flags)[key.lower()] = val
    if "point.begin" not in "".join(lines).lower():
        raise ProfileFormatError(f"{path}: no 'point.begin' section found in SIMPACK profile file")
    factor = _flag_number(flags, "units.len.f", path, default=1000.0)  # file length units per metre
    for key in ("mirror.y", "mirror.z"):
        _flag_number(flags, key, path, choices=(0.0, 1.0))
    code = _flag_number(header, "type", path, choices=(0.0, 1.0))
    kind = None if code is None else ("wheel" if code == 1.0 else "rail")
    meta = {**flags, **{f"header.{k}": v for k, v in header.items()}}
    return pts, lines_no, 1.0 / factor, meta, kind


def _read_ban(lines, path, columns):
    pts, lines_no, flags = [], [], {}
    for no, raw in enumerate(lines, 1):
        s = raw.strip().lstrip('"').strip()
        if not s:
            continue
        if re.match(r"^[A-Za-z_][\w .]*=", s):
            key, val = s.split("=", 1)
            flags[key.strip().lower()] = val.strip()
            continue
        pts.append(_parse_pair(s, path, no, columns))
        lines_no.append(no)
    return pts, lines_no, None, flags, None


def _read_table(lines, path, columns):
    rows = []
    flags = {}
    for no, raw in enumerate(lines, 1):
        cut = re.search(r"[#%!]", raw)
        body, comment = (raw[: cut.start()], raw[cut.end() :]) if cut else (raw, "")
        s = body.strip()
        m = re.match(r"^\s*([A-Za-z][\w.]*)\s*=\s*(\S.*)$", comment.strip())
        if m:  # "# key = value" comments carry header fields (mirror.y, canted, flange.back, units.len)
            flags[m.group(1).lower()] = m.group(2).strip().strip("'\"")
        if not s:
            continue
        if not rows and not re.match(rf"^\s*{_FLOAT}", s):
            continue  # a header line
        rows.append((no, s))
    # decimal commas: every data line is two numbers with a comma each and no point, split by ; or blanks
    decimal_comma = bool(rows) and all(
        len(t := [p for p in re.split(r"[\s;]+", s) if p]) >= 2 and all(_DECIMAL_COMMA.match(p) for p in t)
        for _, s in rows
    )
    if decimal_comma:
        _notice(f"{path}: read with decimal commas (e.g. {rows[0][1]!r})")
    pts = [_parse_pair(s, path, no, columns, decimal_comma) for no, s in rows]
    return pts, [no for no, _ in rows], None, flags, None


_CANTED = re.compile(r"\b(un|not\s+|non-?)?canted\b", re.IGNORECASE)


def _canted_from_file(text: str, flags: dict):
    """Whether a rail file says it is stored canted: a ``canted`` header field, or "canted" in its comments.

    Returns True, False or None (the file does not say).
    """
    if "canted" in flags:
        return str(flags["canted"]).strip().lower() in ("1", "yes", "true")
    said = None
    for m in _CANTED.finditer(text):
        if m.group(1):
            return False
        said = True
    return said


def _length_scale(pts, scale, path, length_unit, explicit: str | None):
    """Metres per file unit, checked against the span of a wheel or rail profile (:data:`SPAN_RANGE`).

    ``scale`` is what the format says (SIMPACK ``units.len.f``) or None (plain tables: mm unless the span says
    metres or micrometres, converted with a notice).
    """
    ys = [p[0] for p in pts]
    raw = max(ys) - min(ys)
    lo, hi = SPAN_RANGE
    if length_unit is not None:
        key = str(length_unit).strip().lower().replace("micrometre", "um").replace("μm", "um")
        if key not in LENGTH_UNITS:
            raise InputError(f"length unit {length_unit!r} is not known: use {', '.join(LENGTH_UNITS)}")
        scale, explicit = LENGTH_UNITS[key], f"length_unit={length_unit!r}"
    if scale is not None:
        if not lo <= raw * scale <= hi:
            raise ProfileFormatError(
                f"{path}: with {explicit} the profile spans {raw * scale * 1e3:.4g} mm laterally; a wheel or rail "
                f"profile spans {lo * 1e3:g}-{hi * 1e3:g} mm: check the length unit"
            )
        return scale
    for unit, factor in (("mm", 1e-3), ("m", 1.0), ("µm", 1e-6)):
        if lo <= raw * factor <= hi:
            if unit != "mm":
                _notice(f"{path}: the points span {raw:.4g} file units, so they are read as {unit}, not mm")
            return factor
    raise ProfileFormatError(
        f"{path}: the points span {raw:.4g} file units laterally, which is no wheel or rail profile in mm, m or µm "
        f"({lo * 1e3:g}-{hi * 1e3:g} mm); give length_unit= or check the columns"
        + (" (inches? convert them to mm)" if lo <= raw * 0.0254 <= hi else "")
    )


#: the kind each SIMPACK extension stands for
_EXT_KIND = {".prw": "wheel", ".prr": "rail"}


def read_profile(
    path,
    kind: str | None = None,
    mirror_y: bool | None = None,
    name: str | None = None,
    canted: bool | None = None,
    flange_back: float | None = None,
    columns: tuple[int, int] | None = None,
    length_unit: str | None = None,
) -> Profile:
    """Read a profile file, checking that it is a plausible wheel or rail profile before it is used.

    Parameters
    ----------
    path : str or Path
        File: SIMPACK ``.prw`` (wheel) / ``.prr`` (rail), MiniProf ``.ban``, or a plain two-column (y, z)
        table (whitespace, comma or semicolon separated, decimal commas with ``;`` or blank separators;
        ``#``/``%``/``!`` comments; a byte-order mark is skipped).
    kind : {"wheel", "rail"}, optional
        Default: from the SIMPACK header ``type`` or else the extension (``.prw`` wheel, ``.prr`` rail);
        required for other files. A kind that contradicts the file's header or extension is refused.
    mirror_y : bool, optional
        Mirror y → −y. Default: the file's ``mirror.y`` field (SIMPACK's flag; a ``mirror.y=1`` header line
        in ``.ban`` files or ``# mirror.y = 1`` in tables); else no mirroring.
    name : str, optional
        Name to report; default the file name.
    canted : bool, optional
        Rail data are stored already canted. Default: from the file: a ``canted`` header field, or the word
        "canted" in its header or comments ("already canted"; "not canted"/"uncanted" mean not); else False.
    flange_back : float, optional
        Wheel flange-back position in profile coordinates [m]. Default: the file's ``flange.back`` field (in
        the file's length unit), else None.
    columns : (int, int), optional
        Which columns (0-based) hold y and z in a table with more than two numbers per line; without it such
        a file is refused.
    length_unit : {"mm", "m", "um"}, optional
        Length unit of a table. Default: mm, unless the lateral span says metres or micrometres (then read so,
        with a notice). SIMPACK files use ``units.len.f``.

    Returns
    -------
    Profile
        ``meta`` holds the header fields and ``meta["canted_source"]`` says where ``canted`` came from.

    Raises
    ------
    ProfileFormatError
        Empty or malformed file, non-finite values, header fields that are no valid numbers, a lateral span
        that is no wheel or rail profile in any length unit, more than two columns, or points that go back and
        forth along y on parts that are not steep (the message names file and line).
    InputError
        ``kind`` contradicts the file.
    """
    path = Path(path)
    text = read_text(path, "profile file")
    lines = text.splitlines()
    ext = path.suffix.lower()
    if columns is not None:
        if len(columns) != 2 or not all(isinstance(c, int) and c >= 0 for c in columns):
            raise InputError(f"columns={columns!r} must be two column numbers (0-based), e.g. (1, 2)")
    if ext in (".prw", ".prr"):
        pts, nos, scale, flags, file_kind = _read_simpack(lines, path, columns)
        said = "its SIMPACK header (type)" if file_kind else f"its extension {ext}"
        file_kind = file_kind or _EXT_KIND[ext]
        explicit = f"units.len.f = {flags.get('units.len.f', '1000 (default)')}"
    elif ext == ".ban":
        pts, nos, scale, flags, file_kind = _read_ban(lines, path, columns)
        said, explicit = "", None
    else:
        pts, nos, scale, flags, file_kind = _read_table(lines, path, columns)
        said, explicit = "", None
    if kind is not None and file_kind is not None and kind != file_kind:
        raise InputError(f"{path} is a {file_kind} profile (by {said}), but it is given as the {kind}")
    kind = kind or file_kind
    if kind not in ("wheel", "rail"):
        raise InputError(f"{path}: say whether the profile is a 'wheel' or a 'rail' (kind=...)")
    if len(pts) < 3:
        raise ProfileFormatError(f"{path}: a profile needs at least 3 points, found {len(pts)}")
    scale = _length_scale(pts, scale, path, length_unit, explicit)
    if mirror_y is None:
        mirror_y = _flag_number(flags, "mirror.y", path, default=0.0, choices=(0.0, 1.0)) == 1.0
    mirror_z = _flag_number(flags, "mirror.z", path, default=0.0, choices=(0.0, 1.0)) == 1.0
    if kind == "wheel":
        canted = False
    elif canted is None:
        canted = _canted_from_file(text, flags)
        flags["canted_source"] = "the file" if canted is not None else "not stated in the file"
        canted = bool(canted)
    else:
        flags["canted_source"] = "the caller"
    if flange_back is None and "flange.back" in flags:
        flange_back = float(str(flags["flange.back"]).split()[0]) * scale
    arr = np.asarray(pts, float) * scale
    y, z = arr[:, 0], arr[:, 1]
    if mirror_y:
        y = -y
    if mirror_z:
        z = -z
    y, z, nos = _check_order(y, z, np.asarray(nos), path)
    _check_shape(y, z, kind, path)
    if kind == "rail" and canted:
        _check_canted_side(y, z, path)
    return Profile(
        y=y,
        z=z,
        kind=kind,
        name=name or path.name,
        source=str(path),
        canted=canted,
        flange_back=flange_back,
        meta=flags,
    )


def _crown_offset(y, z, depth: float = 0.010):
    """Lateral offset of a rail's top from the middle of its head ``depth`` below the top [m] (None if the
    profile does not reach that depth on both sides)."""
    i = int(np.argmin(z))
    left, right = np.flatnonzero(z[:i] - z[i] >= depth), np.flatnonzero(z[i:] - z[i] >= depth)
    if not left.size or not right.size:
        return None
    return float(y[i] - 0.5 * (y[left[-1]] + y[i + right[0]]))


def _check_canted_side(y, z, path):
    """A rail stored canted towards the track centre has its top about R·cant (7.5 mm for UIC60 at 1:40) on the
    field side of the head's middle; on the gauge side it is likely a left-side or mirrored table. Wear can move
    the top too, so this is a notice, not a refusal."""
    off = _crown_offset(y, z)
    if off is not None and off < -3e-3:
        _notice(
            f"{path}: the rail is stored canted but its top lies {-off * 1e3:.1f} mm on the gauge side of the head's "
            "middle (a canted right rail has it on the field side): a left-side or mirrored table? (mirror_y=True)"
        )


#: a profile "looks like" the other kind when its extreme point lies inside by more than this [m]
_SHAPE_MARGIN = 3e-3


def _check_shape(y, z, kind, path):
    """Refuse a rail given as a wheel (or the reverse) and a wheel table stored for the left side.

    z points down. A rail head has its top (smallest z) inside and falls off to both ends; a wheel with a flange
    has its flange tip (largest z) inside, and the flange lies at negative y on a right-side profile.
    """
    top_inside = min(z[0], z[-1]) - z.min() > _SHAPE_MARGIN and max(z[0], z[-1]) - z.min() > 4 * _SHAPE_MARGIN
    tip_inside = z.max() - max(z[0], z[-1]) > _SHAPE_MARGIN
    if kind == "wheel" and top_inside and not tip_inside:
        raise InputError(f"{path} looks like a rail profile (its top lies inside, both ends fall away), not a wheel")
    if kind == "rail" and tip_inside and not top_inside:
        raise InputError(f"{path} looks like a wheel profile (a flange tip inside), not a rail")
    if kind == "wheel" and z.max() - z.min() > 0.015:
        # the flange is the part that reaches far below the tread; on a right-side profile it lies at negative y
        tip = float(y[int(np.argmax(z))])
        if tip > 0.5 * (y[0] + y[-1]):
            raise InputError(
                f"{path}: the flange lies on the field side (positive y): a left-side or mirrored table; "
                "read it with mirror_y=True (or add '# mirror.y = 1')"
            )


def _check_order(y, z, nos, path):
    """Drop repeated points, check that the polyline runs one way along y, return it in ascending y."""
    keep = np.ones(len(y), bool)
    keep[1:] = (np.diff(y) != 0) | (np.diff(z) != 0)
    y, z, nos = y[keep], z[keep], nos[keep]
    if len(y) < 3:
        raise ProfileFormatError(f"{path}: a profile needs at least 3 distinct points")
    direction = np.sign(y[-1] - y[0])
    if direction == 0:
        raise ProfileFormatError(f"{path}: the profile's first and last points have the same y")
    dy, dz = np.diff(y) * direction, np.diff(z)
    bad = np.flatnonzero((dy < 0) & (np.abs(dz) < _STEEP * np.abs(dy)))
    if bad.size:
        k = bad[0]
        raise ProfileFormatError(
            f"{path}:{nos[k + 1]}: profile is not monotone in y: the point goes back by "
            f"{abs(dy[k]) * 1e3:.4g} mm on a part flatter than 1:{1 / _STEEP:g} (only undercut sides may)"
        )
    if direction < 0:
        y, z, nos = y[::-1], z[::-1], nos[::-1]
    return y, z, nos


# -------------------------------------------------------------------------------------------------- built-ins
_ORIGIN = (
    "eve70a/CONTACT (GitHub) commit d431cdbd125084c79bd59df83b4ac4c63c570ac9, Apache-2.0 "
    "(license: wheelrail/profiles/data/LICENSE-CONTACT-Apache-2.0.md)"
)

#: name -> (file, kind, options, description); cant, mirroring and flange back come from the files (data/NOTICE.md)
BUILTIN_PROFILES = {
    "S1002": (
        "MBench_S1002_v3.prw",
        "wheel",
        {},
        "S1002 wheel, Manchester Contact Benchmark v3 (examples/MBench_S1002_v3.prw)",
    ),
    "UIC60": (
        "MBench_UIC60_v3.prr",
        "rail",
        {},
        "UIC60 rail, Manchester Contact Benchmark v3, stored canted 1:40 (examples/MBench_UIC60_v3.prr)",
    ),
    "UIC60-ban": (
        "MBench_UIC60_v3.ban",
        "rail",
        {},
        "the same UIC60 rail as MiniProf .ban, read mirrored (examples/MBench_UIC60_v3.ban)",
    ),
    "UIC60-true": (
        "uic60_true.prr",
        "rail",
        {},
        "UIC60 with vertical sides, not canted (testbank/profiles/uic60_true.prr)",
    ),
    "worn-wheel": (
        "worn_high_mileage.prw",
        "wheel",
        {},
        "worn wheel, North American heavy haul, courtesy K. Oldknow (testbank/profiles/"
        "worn_high_mileage.prw); flange back taken at y = 0 (tread datum at y = 70 mm, z = 0)",
    ),
    "site-b-rail": (
        "site_b_hr.prr",
        "rail",
        {},
        "measured heavy-haul rail, courtesy K. Oldknow (testbank/profiles/site_b_hr.prr); taken as not canted",
    ),
}


def builtin_profiles(kind: str | None = None) -> dict:
    """Names and descriptions of the built-in profiles.

    Parameters
    ----------
    kind : {"wheel", "rail"}, optional
        Only wheels or only rails (default both).

    Returns
    -------
    dict
        Name -> description.
    """
    return {k: v[3] for k, v in BUILTIN_PROFILES.items() if kind is None or v[1] == kind}


_BUILTIN_CACHE: dict = {}


#: profiles read from files, keyed by the file's content (SHA-256), its path, the kind and the reader's options
_FILE_CACHE: dict = {}
FILE_CACHE_SIZE = 32


def _read_cached(path: Path, kind, kwargs) -> Profile:
    """:func:`read_profile` once per file content: a file read again with the same bytes gives the same profile
    object (hashing costs microseconds, parsing milliseconds); a changed file is read anew."""
    import hashlib

    from wheelrail._io import read_bytes

    digest = hashlib.sha256(read_bytes(path, "profile file")).hexdigest()
    key = (digest, str(path), kind, tuple(sorted((k, repr(v)) for k, v in kwargs.items())))
    prof = _FILE_CACHE.get(key)
    if prof is None:
        prof = read_profile(path, kind=kind, **kwargs)
        if len(_FILE_CACHE) >= FILE_CACHE_SIZE:
            _FILE_CACHE.pop(next(iter(_FILE_CACHE)))
        _FILE_CACHE[key] = prof
    return prof


def load_profile(spec, kind: str | None = None, **kwargs) -> Profile:
    """A built-in profile by name (case-insensitive) or a profile file by path.

    Parameters
    ----------
    spec : str, Path or Profile
        Built-in name (see :func:`builtin_profiles`), a file path, or a :class:`Profile` (returned as is).
    kind : {"wheel", "rail"}, optional
        Expected kind; a mismatch raises :class:`InputError`.
    **kwargs
        Passed to :func:`read_profile` for files.
    """
    if isinstance(spec, Profile):
        prof = spec
    else:
        key = {k.lower(): k for k in BUILTIN_PROFILES}.get(str(spec).lower())
        if key is not None:
            cite("CONTACT")
            prof = _BUILTIN_CACHE.get(key)
            if prof is None:
                fname, bkind, opts, desc = BUILTIN_PROFILES[key]
                ref = resources.files("wheelrail.profiles") / "data" / fname
                with resources.as_file(ref) as p:
                    prof = read_profile(p, kind=bkind, name=key, **opts)
                prof = Profile(
                    y=prof.y,
                    z=prof.z,
                    kind=prof.kind,
                    name=key,
                    source=f"{desc}; {_ORIGIN}",
                    canted=prof.canted,
                    flange_back=prof.flange_back,
                    meta=prof.meta,
                )
                _BUILTIN_CACHE[key] = prof
        else:
            path = Path(str(spec))
            if not path.exists():
                names = ", ".join(builtin_profiles(kind))
                raise InputError(f"profile {spec!r} is neither a built-in name ({names}) nor an existing file")
            prof = _read_cached(path, kind, kwargs)
    if kind is not None and prof.kind != kind:
        raise InputError(f"profile {prof.name!r} is a {prof.kind} profile, but a {kind} profile is needed here")
    return prof
