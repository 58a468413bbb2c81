"""Exact normal contact on a grid: Kalker's half-space theory solved with an FFT-accelerated conjugate-gradient
active-set method (docs/model.md §2.9).

The contact plane is covered by rectangular elements of uniform pressure. The normal displacement of the two
half-spaces at element centres is the discrete convolution u = C * p with the influence coefficients of a uniform
pressure on a rectangle (Love 1929; Johnson §3.9),

  C(x, y) = 1/(π E*) [F(x + a, y + b) − F(x − a, y + b) − F(x + a, y − b) + F(x − a, y − b)],
  F(X, Y) = X ln(Y + √(X² + Y²)) + Y ln(X + √(X² + Y²)),

evaluated with FFTs on a zero-padded grid. With the undeformed gap h(x, y) = f(y) + x²/(2R) the contact problem is
the complementarity h + u − δ ≥ 0, p ≥ 0, p (h + u − δ) = 0, solved for a given load (δ follows) or a given
approach by the conjugate-gradient method of Polonsky & Keer (Wear 231 (1999) 206–219,
doi:10.1016/S0043-1648(99)00113-1), which keeps the active set and the load constraint inside the iteration.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wheelrail.errors import ConvergenceError, InputError, NoContactError
from wheelrail.normal.patch import ContactGrid, Patch

__all__ = ["ExactPatch", "influence_kernel", "solve_exact", "ExactSolution"]


def _F(X, Y):
    r = np.sqrt(X * X + Y * Y)
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = np.where(X == 0, 0.0, X * np.log(Y + r))
        t2 = np.where(Y == 0, 0.0, Y * np.log(X + r))
    return t1 + t2


def influence_kernel(nx: int, ny: int, dx: float, dy: float, contact_modulus: float) -> np.ndarray:
    """Displacement at element centres (i dx, j dy), |i| < nx, |j| < ny, of a unit pressure on the element at the
    origin, both bodies together.

    Parameters
    ----------
    nx, ny : int
        Elements along and across. [-]
    dx, dy : float
        Element size. [m]
    contact_modulus : float
        E* of the pair. [Pa]

    Returns
    -------
    ndarray
        Shape (2 nx − 1, 2 ny − 1) with the origin at [nx − 1, ny − 1]. [m/Pa]
    """
    x = (np.arange(-(nx - 1), nx) * dx)[:, None]
    y = (np.arange(-(ny - 1), ny) * dy)[None, :]
    a, b = 0.5 * dx, 0.5 * dy
    val = _F(x + a, y + b) - _F(x - a, y + b) - _F(x + a, y - b) + _F(x - a, y - b)
    return val / (math.pi * contact_modulus)


class _Convolver:
    """u = C * p on an (nx, ny) grid by FFT (linear convolution by zero padding to fast FFT lengths)."""

    def __init__(self, nx, ny, dx, dy, contact_modulus):
        from scipy import fft

        self._fft = fft
        self.shape = (nx, ny)
        self.pad = (fft.next_fast_len(2 * nx - 1, real=True), fft.next_fast_len(2 * ny - 1, real=True))
        k = influence_kernel(nx, ny, dx, dy, contact_modulus)
        full = np.zeros(self.pad)
        # circulant embedding: the kernel at lag (i, j) goes to index (i mod P, j mod Q)
        ii = np.arange(-(nx - 1), nx) % self.pad[0]
        jj = np.arange(-(ny - 1), ny) % self.pad[1]
        full[np.ix_(ii, jj)] = k
        # single precision in the transforms: the coefficients' own accuracy is far coarser than 1e-7
        self.kf = fft.rfft2(full.astype(np.float32))
        self.self_coefficient = float(k[nx - 1, ny - 1])

    def __call__(self, p):
        nx, ny = self.shape
        f = self._fft
        return f.irfft2(f.rfft2(p.astype(np.float32), self.pad) * self.kf, self.pad)[:nx, :ny].astype(float)


_CONVOLVERS: dict = {}


def _convolver(nx, ny, dx, dy, contact_modulus) -> _Convolver:
    """The convolution of a grid, kept for the next solve on the same grid (a vertical approach's rounds, the
    patches of one contact): the last eight grids."""
    key = (nx, ny, round(dx, 15), round(dy, 15), float(contact_modulus))
    conv = _CONVOLVERS.pop(key, None) or _Convolver(nx, ny, dx, dy, contact_modulus)
    _CONVOLVERS[key] = conv
    while len(_CONVOLVERS) > 8:
        _CONVOLVERS.pop(next(iter(_CONVOLVERS)))
    return conv


class _Blended:
    """u = Σ_i f_ij C * (p on sub-patch i) on sub-patch j: the convolution of a patch made of sub-patches whose
    mutual influence is reduced by the factors f (CONTACT's ``normcg_matvec`` with its planform of sub-patches);
    elements outside every sub-patch (label 0) get no displacement."""

    def __init__(self, conv: _Convolver, labels: np.ndarray, factors: np.ndarray):
        self.conv = conv
        self.masks = [labels == k + 1 for k in range(len(factors))]
        self.factors = np.asarray(factors, float)
        self.self_coefficient = conv.self_coefficient

    def __call__(self, p):
        u = np.zeros(p.shape)
        for i, mi in enumerate(self.masks):
            part = np.where(mi, p, 0.0)
            if not part.any():
                continue
            ci = self.conv(part)
            for j, mj in enumerate(self.masks):
                u[mj] += self.factors[i, j] * ci[mj]
        return u


@dataclass(frozen=True)
class ExactSolution:
    """Pressure on the element grid, the approach and the iteration record (:func:`solve_exact`).

    Attributes
    ----------
    x, y : ndarray
        Element centres along and across. [m]
    pressure : ndarray
        Shape (nx, ny), x along axis 0. [Pa]
    approach : float
        δ. [m]
    load : float
        Σ p ΔA. [N]
    iterations : int
    residual : float
        The last relative pressure change. [-]
    """

    x: np.ndarray
    y: np.ndarray
    pressure: np.ndarray
    approach: float
    load: float
    iterations: int
    residual: float


#: the most elements an exact normal solve takes (its FFT grids hold 4x as many; 0.02 mm elements on the default
#: tread contact need about 1.5 million and some seconds)
MAX_ELEMENTS = 3_000_000


def solve_exact(
    gap,
    x,
    y,
    contact_modulus: float,
    load: float | None = None,
    approach: float | None = None,
    tolerance: float = 1e-6,
    max_iterations: int = 2000,
    initial=None,
    blend=None,
) -> ExactSolution:
    """Solve the normal contact on a regular grid for a given load or a given approach.

    Parameters
    ----------
    gap : ndarray, shape (nx, ny)
        Undeformed gap h at the element centres. [m]
    x, y : ndarray
        Element centres along the two axes (uniform). [m]
    contact_modulus : float
        E* of the pair, 1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂. [Pa]
    load : float, optional
        Prescribed normal force. [N]
    approach : float, optional
        Prescribed approach δ (instead of the load). [m]
    tolerance : float
        Relative change of the pressure (Σ|Δp|/Σp) at which the iteration stops. [-]
    max_iterations : int
        [-]
    initial : ndarray, optional
        A starting pressure (e.g. the Kik–Piotrowski one), shape (nx, ny). [Pa]
    blend : (ndarray, ndarray), optional
        Sub-patches of one patch: integer labels of shape (nx, ny) (1 … n; 0 outside every sub-patch, where no
        contact is allowed) and the n × n factors on their mutual influence (:func:`combine_regions`'s ``blend``).

    Returns
    -------
    ExactSolution
    """
    if (load is None) == (approach is None):
        raise InputError("give either the load or the approach of the exact normal contact")
    h = np.asarray(gap, float)
    nx, ny = h.shape
    dx, dy = float(x[1] - x[0]), float(y[1] - y[0])
    if h.size > MAX_ELEMENTS:
        coarser = dx * math.sqrt(h.size / MAX_ELEMENTS)
        raise InputError(
            f"the exact contact's window holds {nx} x {ny} = {h.size / 1e6:.1f} million elements of {dx * 1e3:.3g} mm, "
            f"more than the {MAX_ELEMENTS / 1e6:g} million a solve is bounded to (minutes and gigabytes beyond): use "
            f"elements of at least {coarser * 1e3 * 1.01:.3g} mm"
        )
    area = dx * dy
    conv = _convolver(nx, ny, dx, dy, contact_modulus)
    if blend is not None:
        labels = np.asarray(blend[0])
        if labels.shape != h.shape or not (labels > 0).any():
            raise InputError("the sub-patch labels must have the gap's shape and label some element")
        conv = _Blended(conv, labels, blend[1])
        inside = labels > 0
        far = float(h[inside].max() - h[inside].min()) + 1.0  # outside the sub-patches: never in contact
        h = np.where(inside, h, h[inside].max() + far)
    hmin = float(h.min())
    if initial is not None and load is not None and np.any(initial > 0):
        p = np.maximum(np.asarray(initial, float), 0.0)
        p *= load / (area * p.sum())
    elif load is not None:
        p = np.where(h <= hmin + 0.25 * (np.median(h if blend is None else h[inside]) - hmin), 1.0, 0.0)
        p *= load / (area * p.sum())
    else:
        if approach <= hmin:
            raise NoContactError(f"no contact: approach {approach * 1e6:.3g} µm below the smallest gap")
        if initial is not None and np.any(initial > 0):
            p = np.maximum(np.asarray(initial, float), 0.0)
        else:
            p = np.where(h < approach, (approach - h) / conv.self_coefficient, 0.0) * 0.5
    t = np.zeros_like(p)
    g_old = 1.0
    conj = False
    res = math.inf
    it = 0
    while it < max_iterations:
        it += 1
        u = conv(p)
        g = u + h
        active = p > 0
        if not active.any():
            raise ConvergenceError("exact contact: the active set emptied", [res])
        if load is not None:
            g = g - g[active].mean()
        else:
            g = g - approach
        G = float(np.sum(g[active] ** 2))
        t = np.where(active, g + (G / g_old if conj else 0.0) * t, 0.0)
        g_old = G
        r = conv(t)
        if load is not None:
            r = r - r[active].mean()
        denom = float(np.sum(r[active] * t[active]))
        tau = float(np.sum(g[active] * t[active])) / denom if denom != 0 else 0.0
        p_old = p
        p = np.where(active, p - tau * t, 0.0)
        p = np.maximum(p, 0.0)
        overlap = (p == 0) & (g < 0)
        if overlap.any():
            conj = False
            p = np.where(overlap, p - tau * g, p)
        else:
            conj = True
        if load is not None:
            total = area * p.sum()
            if total <= 0:
                raise ConvergenceError("exact contact: the pressure vanished", [res])
            p *= load / total
        res = float(np.sum(np.abs(p - p_old)) / max(np.sum(p), 1e-300))
        if res < tolerance:
            break
    if res >= tolerance:
        raise ConvergenceError(
            f"exact normal contact did not converge in {max_iterations} iterations (residual {res:.2e})", [res]
        )
    u = conv(p)
    act = p > 0
    delta = float(np.mean(u[act] + h[act])) if load is not None else float(approach)
    return ExactSolution(np.asarray(x, float), np.asarray(y, float), p, delta, float(area * p.sum()), it, res)


@dataclass(frozen=True, eq=False)
class ExactPatch(Patch):
    """A patch of the exact solution: the rows (strips) of the element grid with contact, and their pressure.

    ``pressure_map`` has shape (n_rows, n_x) on the element centres ``x_nodes`` (rolling direction) and ``y``
    (lateral, the rows). The strip description of :class:`Patch` (half-lengths, centres) is the rows' contact
    extent; the pressure is the grid's own, not semi-elliptic.

    Attributes
    ----------
    pressure_map : ndarray
        Shape (n_rows, n_x). [Pa]
    x_nodes : ndarray
        The element centres along the rolling direction. [m]

    The other attributes are :class:`Patch`'s.
    """

    pressure_map: np.ndarray | None = None
    x_nodes: np.ndarray | None = None

    @property
    def _cell(self) -> float:
        return float((self.x_nodes[1] - self.x_nodes[0]) * self._dyf)

    @property
    def load(self) -> float:
        """Σ p ΔA. [N]"""
        return float(self.pressure_map.sum() * self._cell)

    @property
    def area(self) -> float:
        """Elements in contact × element area. [m²]"""
        return float(np.count_nonzero(self.pressure_map > 0) * self._cell)

    @property
    def p_max(self) -> float:
        """[Pa]"""
        return float(self.pressure_map.max())

    def grid(self, nx: int = 100, ny: int = 25) -> ContactGrid:
        """Strip-adapted grid (as :meth:`Patch.grid`) with the exact pressure interpolated bilinearly from the
        element grid and scaled so that Σ p ΔA equals the patch load.

        Parameters
        ----------
        nx, ny : int
            Cells per strip and strips. [-]

        Returns
        -------
        ContactGrid
        """
        if not (isinstance(nx, (int, np.integer)) and nx >= 2 and isinstance(ny, (int, np.integer)) and ny >= 1):
            raise InputError(f"grid size nx={nx!r}, ny={ny!r}: need integers nx ≥ 2 and ny ≥ 1")
        lo, hi = self.y_limits
        dy = (hi - lo) / ny
        yc = lo + dy * (np.arange(ny) + 0.5)
        rows = np.flatnonzero(self.half_length > 0)
        lead = np.interp(yc, self.y[rows], (self.x_centre + self.half_length)[rows])
        trail = np.interp(yc, self.y[rows], (self.x_centre - self.half_length)[rows])
        xl = 0.5 * (lead - trail)
        xc = 0.5 * (lead + trail)
        dxs = 2 * xl / nx
        x = (xc - xl)[:, None] + dxs[:, None] * (np.arange(nx) + 0.5)[None, :]
        # bilinear interpolation of the element pressures
        j = np.clip(np.searchsorted(self.y, yc) - 1, 0, len(self.y) - 2)
        w = np.clip((yc - self.y[j]) / (self.y[j + 1] - self.y[j]), 0.0, 1.0)
        p = np.empty((ny, nx))
        for s in range(ny):
            a = np.interp(x[s], self.x_nodes, self.pressure_map[j[s]], left=0.0, right=0.0)
            b = np.interp(x[s], self.x_nodes, self.pressure_map[j[s] + 1], left=0.0, right=0.0)
            p[s] = (1 - w[s]) * a + w[s] * b
        p = np.maximum(p, 0.0)
        total = float(np.sum(p * (dxs * dy)[:, None]))
        if total > 0:
            p *= self.load / total
        return ContactGrid(y=yc, dy=dy, x=x, dx=dxs, x_lead=xc + xl, half_length=xl, pressure=p, patch=self)


#: regions of the exact solution closer than this laterally form one patch: CONTACT merges contact patches less than
#: D_SEP apart (``combine_cpatches`` in its m_wr_locatecp.f90; 8 mm in its Manchester benchmark input) [m]
EXACT_COMBINE_DISTANCE = 8e-3

#: regions closer than this are combined fully; between it and D_SEP they stay sub-patches of one patch whose mutual
#: elastic influence is reduced (CONTACT's D_COMB: 4 mm in its Manchester benchmark input and its default) [m]
EXACT_BLEND_DISTANCE = 4e-3

#: interpenetration regions whose surface angles differ by more than this stay apart (CONTACT's A_SEP, 90° in its
#: Manchester benchmark input) [rad]
EXACT_SEPARATE_ANGLE = 0.5 * math.pi


def _box_distance(q: dict, r: dict) -> float:
    """Distance in the track's y–z plane from the end of region q's bounding box to the start of r's (laterally
    ordered, CONTACT's ``cpatch_distance`` with their x ranges overlapping). [m]"""
    return math.hypot(r["y"][0] - q["y"][1], r["z"][0] - q["z"][1])


def blend_distance(separation: float, combination: float | None = None) -> float:
    """D_COMB for a D_SEP: ``combination`` if given (at most D_SEP), else the smaller of 4 mm (CONTACT's default)
    and D_SEP. [m]"""
    return min(EXACT_BLEND_DISTANCE if combination is None else combination, separation)


def blend_factor(distance: float, separation: float, combination: float) -> float:
    """The factor on the elastic influence between two sub-patches of one patch ``distance`` apart:
    ((D_SEP − d)/(D_SEP − D_COMB))^0.8, 1 up to D_COMB and 0 from D_SEP on (CONTACT's ``f_sep2`` in its
    ``combine_cpatches``). [-]"""
    if distance <= combination:
        return 1.0
    if distance >= separation:
        return 0.0
    return ((separation - distance) / (separation - combination)) ** 0.8


def _join(q: dict, r: dict) -> dict:
    w = q["weight"] + r["weight"]
    return {
        "y": (q["y"][0], r["y"][1]), "z": (q["z"][0], r["z"][1]), "weight": w,
        "y_ref": (q["y_ref"] * q["weight"] + r["y_ref"] * r["weight"]) / w,
        "angle": (q["angle"] * q["weight"] + r["angle"] * r["weight"]) / w,
        "regions": q["regions"] + r["regions"],
    }  # fmt: skip


def combine_regions(regions: list[dict], separation: float = EXACT_COMBINE_DISTANCE,
                    angle: float = EXACT_SEPARATE_ANGLE, combination: float | None = None) -> list[dict]:  # fmt: skip
    """Join interpenetration regions into contact patches by CONTACT's rule (``combine_cpatches`` in its
    m_wr_locatecp.f90), in two passes over the laterally ordered regions whose weighted surface angles differ by
    less than ``angle`` (A_SEP): regions whose bounding boxes in the track's y–z plane lie within ``combination``
    (D_COMB) are combined fully; what then lies within ``separation`` (D_SEP) forms one patch of several
    sub-patches, solved on one grid in one plane with their mutual elastic influence reduced by
    :func:`blend_factor`. A patch's weight is the sum, its reference point and angle the weighted means (its
    contact plane).

    Parameters
    ----------
    regions : list of dict
        From :meth:`wheelrail.geometry.ContactGeometry.interpenetration`, laterally ordered.
    separation : float
        D_SEP. [m]
    angle : float
        A_SEP. [rad]
    combination : float, optional
        D_COMB (default :func:`blend_distance`). [m]

    Returns
    -------
    list of dict
        Patches with ``y``, ``z`` (extent), ``weight``, ``y_ref``, ``angle``, ``regions`` (how many joined),
        ``subs`` (the sub-patches' ``y`` and ``z`` extents, laterally ordered) and ``blend`` (their influence
        factors, a square matrix with ones on its diagonal).
    """
    combination = blend_distance(separation, combination)
    full: list[dict] = []
    for r in regions:  # the first pass: combined fully within D_COMB
        r = {**r, "regions": 1}
        if full and _box_distance(full[-1], r) <= combination and abs(r["angle"] - full[-1]["angle"]) <= angle:
            full[-1] = _join(full[-1], r)
        else:
            full.append(r)
    out: list[dict] = []
    for r in full:  # the second pass: sub-patches of one patch within D_SEP
        box = {"y": r["y"], "z": r["z"]}
        if out and _box_distance(out[-1], r) <= separation and abs(r["angle"] - out[-1]["angle"]) <= angle:
            out[-1] = {**_join(out[-1], r), "subs": out[-1]["subs"] + [box]}
        else:
            out.append({**r, "subs": [box]})
    for q in out:
        subs = q["subs"]
        q["blend"] = np.array([[1.0 if i == j else blend_factor(_box_distance(*sorted((a, b), key=lambda v: v["y"][0])),
                                                                separation, combination)
                                for j, b in enumerate(subs)] for i, a in enumerate(subs)])  # fmt: skip
    return out


def _group_of(groups, s_mid) -> int:
    """Index of the interval of ``groups`` nearest to s_mid (0 inside it)."""
    return int(np.argmin([max(lo - s_mid, s_mid - hi, 0.0) for lo, hi in groups]))


def _same_group(groups, y, run_a, run_b) -> bool:
    """Whether two runs of rows (start, stop, ...) fall in the same of ``groups`` by their middles."""
    a = _group_of(groups, 0.5 * (y[run_a[0]] + y[run_a[1] - 1]))
    return a == _group_of(groups, 0.5 * (y[run_b[0]] + y[run_b[1] - 1]))


def turn_angles(patches: list[dict], separation: float = EXACT_COMBINE_DISTANCE, turn: float | None = None,
                angle: float = EXACT_SEPARATE_ANGLE, combination: float | None = None) -> list[dict]:  # fmt: skip
    """Turn the reference angles of neighbouring patches that lie between ``separation`` (D_SEP) and ``turn``
    (D_TURN, default CONTACT's 2 D_SEP − D_COMB, D_COMB from :func:`blend_distance`) apart towards their combined
    angle, fully at D_SEP and not at D_TURN (CONTACT's ``turn_cpatch_refangle``): the planes change smoothly where
    two patches part. [m], [rad]"""
    turn = 2.0 * separation - blend_distance(separation, combination) if turn is None else turn
    out = [dict(q) for q in patches]
    original = [q["angle"] for q in patches]
    for i in range(len(out) - 1):
        q, r = patches[i], patches[i + 1]
        dist = _box_distance(q, r)
        if separation <= dist <= turn and abs(original[i] - original[i + 1]) <= angle and turn > separation:
            comb = (original[i] * q["weight"] + original[i + 1] * r["weight"]) / (q["weight"] + r["weight"])
            fac = (turn - dist) / (turn - separation)
            out[i]["angle"] += fac * (comb - original[i])
            out[i + 1]["angle"] += fac * (comb - original[i + 1])
    return out


def exact_patches(sol: ExactSolution, origin_index: int, combine_distance: float = EXACT_COMBINE_DISTANCE,
                  groups=None, **kw) -> list[ExactPatch]:  # fmt: skip
    """Split the solution into patches: runs of rows with contact (regions, separated by rows without), joined into
    one patch where they fall in the same of ``groups`` (the patches' lateral intervals in the plane's s, from
    :func:`combine_regions`) or, without groups, where they lie less than ``combine_distance`` apart laterally
    (``extra["regions"]`` counts them). Largest load first."""
    p = sol.pressure.T  # rows (y) first
    dxe = float(sol.x[1] - sol.x[0])
    dye = float(sol.y[1] - sol.y[0]) if len(sol.y) > 1 else dxe
    inside = p > 0
    has = inside.any(axis=1)
    n = len(sol.y)
    runs = []
    j = 0
    while j < n:
        if not has[j]:
            j += 1
            continue
        k = j
        while k < n and has[k]:
            k += 1
        if runs and (
            _same_group(groups, sol.y, runs[-1], (j, k)) if groups else (j - runs[-1][1]) * dye < combine_distance
        ):
            runs[-1] = (runs[-1][0], k, runs[-1][2] + 1)
        else:
            runs.append((j, k, 1))
        j = k
    patches = []
    for j, k, regions in runs:
        rows = slice(max(j - 1, 0), min(k + 1, n))  # one empty row on each side bounds the lateral extent
        pm = p[rows]
        ins = pm > 0
        hl = np.zeros(pm.shape[0])
        xc = np.zeros(pm.shape[0])
        for r in range(pm.shape[0]):
            idx = np.flatnonzero(ins[r])
            if idx.size:
                lead = sol.x[idx[-1]] + 0.5 * dxe
                trail = sol.x[idx[0]] - 0.5 * dxe
                hl[r] = 0.5 * (lead - trail)
                xc[r] = 0.5 * (lead + trail)
        yrows = sol.y[rows]
        jmax = int(np.argmax(pm.max(axis=1)))
        patches.append(
            ExactPatch(
                y=yrows,
                half_length=hl,
                x_centre=xc,
                p_strip=pm.max(axis=1),
                origin=float(yrows[jmax]),
                approach=sol.approach,
                method="exact",
                pressure_map=pm,
                x_nodes=sol.x,
                extra={"regions": regions, "iterations": sol.iterations},
                **kw,
            )
        )
    if not patches:
        raise NoContactError("no contact: the exact solution carries no pressure")
    return sorted(patches, key=lambda q: -q.load)
