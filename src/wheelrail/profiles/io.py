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


_SURFACE_CACHE: dict = {}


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


def _parse_pair(text: str, path, lineno: int):
    parts = [p for p in re.split(r"[\s,;]+", text.strip()) if p]
    if len(parts) < 2:
        raise ProfileFormatError(f"{path}:{lineno}: expected two numbers (y z), got {text.strip()!r}")
    try:
        yv, zv = (
            float(parts[0].replace("D", "e").replace("d", "e")),
            float(parts[1].replace("D", "e").replace("d", "e")),
        )
    except ValueError:
        raise ProfileFormatError(f"{path}:{lineno}: not a number pair (y z): {text.strip()!r}") from None
    if not (math.isfinite(yv) and math.isfinite(zv)):
        raise ProfileFormatError(f"{path}:{lineno}: non-finite coordinate in {text.strip()!r}")
    return yv, zv


def _read_simpack(lines, path):
    flags = {}
    pts, lines_no = [], []
    inside = False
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
        if inside:
            pts.append(_parse_pair(s, path, no))
            lines_no.append(no)
        elif "=" in s:
            key, val = (t.strip() for t in s.split("=", 1))
            flags[key.lower()] = val.strip("'\"")
    if "point.begin" not in "".join(lines).lower():
        raise ProfileFormatError(f"{path}: no 'point.begin' section found in SIMPACK profile file")
    scale = 1.0 / float(flags.get("units.len.f", 1000.0))  # user length per metre
    kind = {"0": "rail", "1": "wheel"}.get(flags.get("type", "").strip())
    return pts, lines_no, scale, flags, kind


def _read_ban(lines, path):
    pts, lines_no, flags = [], [], {}
    for no, raw in enumerate(lines, 1):
        s = raw.strip().lstrip('"').strip()
        if not s:
            continue
        if re.match(r"^[A-Za-z_][\w .]*=", s):
            key, val = s.split("=", 1)
            flags[key.strip().lower()] = val.strip()
            continue
        pts.append(_parse_pair(s, path, no))
        lines_no.append(no)
    return pts, lines_no, _MM, flags, None


def _read_table(lines, path):
    pts, lines_no = [], []
    for no, raw in enumerate(lines, 1):
        s = re.split(r"[#%!]", raw, maxsplit=1)[0].strip()
        if not s:
            continue
        if not pts and not re.match(rf"^\s*{_FLOAT}", s):
            continue  # a header line
        pts.append(_parse_pair(s, path, no))
        lines_no.append(no)
    return pts, lines_no, _MM, {}, None


def read_profile(
    path,
    kind: str | None = None,
    mirror_y: bool | None = None,
    name: str | None = None,
    canted: bool = False,
    flange_back: float | None = None,
) -> Profile:
    """Read a profile file.

    Parameters
    ----------
    path : str or Path
        File: SIMPACK ``.prw`` (wheel) / ``.prr`` (rail), MiniProf ``.ban``, or a plain two-column (y, z)
        table in mm (whitespace, comma or semicolon separated; ``#``/``%``/``!`` comments).
    kind : {"wheel", "rail"}, optional
        Default: from the SIMPACK header ``type`` or the extension; required for other files.
    mirror_y : bool, optional
        Mirror y → −y. Default: SIMPACK's ``mirror.y`` flag; no mirroring for other formats.
    name : str, optional
        Name to report; default the file name.
    canted : bool
        Rail data are stored already canted. [-]
    flange_back : float, optional
        Wheel flange-back position in profile coordinates. [m]

    Returns
    -------
    Profile

    Raises
    ------
    ProfileFormatError
        Empty or malformed file, non-finite values, or points that go back and forth along y on parts that
        are not steep (the message names file and line).
    """
    path = Path(path)
    text = read_text(path, "profile file")
    lines = text.splitlines()
    ext = path.suffix.lower()
    if ext in (".prw", ".prr"):
        pts, nos, scale, flags, hkind = _read_simpack(lines, path)
        kind = kind or hkind or ("wheel" if ext == ".prw" else "rail")
        if mirror_y is None:
            mirror_y = flags.get("mirror.y", "0").strip() == "1"
        mirror_z = flags.get("mirror.z", "0").strip() == "1"
    elif ext == ".ban":
        pts, nos, scale, flags, _ = _read_ban(lines, path)
        mirror_z = False
    else:
        pts, nos, scale, flags, _ = _read_table(lines, path)
        mirror_z = False
    if kind not in ("wheel", "rail"):
        raise InputError(f"{path}: say whether the profile is a 'wheel' or a 'rail' (kind=...)")
    if len(pts) < 3:
        raise ProfileFormatError(f"{path}: a profile needs at least 3 points, found {len(pts)}")
    arr = np.asarray(pts, float) * scale
    y, z = arr[:, 0], arr[:, 1]
    if mirror_y:
        y = -y
    if mirror_z:
        z = -z
    y, z, nos = _check_order(y, z, np.asarray(nos), path)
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

#: name -> (file, kind, options, description)
BUILTIN_PROFILES = {
    "S1002": (
        "MBench_S1002_v3.prw",
        "wheel",
        {"flange_back": -0.070},
        "S1002 wheel, Manchester Contact Benchmark v3 (examples/MBench_S1002_v3.prw)",
    ),
    "UIC60": (
        "MBench_UIC60_v3.prr",
        "rail",
        {"canted": True},
        "UIC60 rail, Manchester Contact Benchmark v3, stored canted 1:40 (examples/MBench_UIC60_v3.prr)",
    ),
    "UIC60-ban": (
        "MBench_UIC60_v3.ban",
        "rail",
        {"canted": True, "mirror_y": True},
        "the same UIC60 rail as MiniProf .ban, read mirrored (examples/MBench_UIC60_v3.ban)",
    ),
    "UIC60-true": (
        "uic60_true.prr",
        "rail",
        {"canted": False},
        "UIC60 with vertical sides, not canted (testbank/profiles/uic60_true.prr)",
    ),
    "worn-wheel": (
        "worn_high_mileage.prw",
        "wheel",
        {"flange_back": 0.0},
        "worn wheel, North American heavy haul, courtesy K. Oldknow (testbank/profiles/"
        "worn_high_mileage.prw); flange back taken at y = 0 (tread datum at y = 70 mm, z = 0)",
    ),
    "site-b-rail": (
        "site_b_hr.prr",
        "rail",
        {"canted": False},
        "measured heavy-haul rail, courtesy K. Oldknow (testbank/profiles/site_b_hr.prr); taken as not canted",
    ),
}


def builtin_profiles(kind: str | None = None) -> dict:
    """Names and descriptions of the built-in profiles (optionally only wheels or only rails)."""
    return {k: v[3] for k, v in BUILTIN_PROFILES.items() if kind is None or v[1] == kind}


_BUILTIN_CACHE: dict = {}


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
            prof = read_profile(path, kind=kind, **kwargs)
    if kind is not None and prof.kind != kind:
        raise InputError(f"profile {prof.name!r} is a {prof.kind} profile, but a {kind} profile is needed here")
    return prof
