"""FASTSIM, Kalker's fast algorithm for the simplified theory of rolling contact, on any patch.

The tangential surface displacement is proportional to the local traction, u = L·τ, with one flexibility per
direction (L1, L2, L3 of the equivalent ellipse). Marching from each strip's leading edge, the traction grows
with the rigid slip and is capped by the traction bound μ p; a falling friction μ(w) of Polach's form can be used
with the local slip speed.

References
----------
.. [1] J. J. Kalker, "A fast algorithm for the simplified theory of rolling contact", Vehicle System Dynamics 11
   (1982) 1–13, doi:10.1080/00423118208968684.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from wheelrail.citations import cite
from wheelrail.errors import InputError

__all__ = ["fastsim", "FastsimResult", "parabolic_bound"]


@dataclass(frozen=True)
class FastsimResult:
    """FASTSIM result (maps in grid order, shape (ny, nx)).

    Attributes
    ----------
    fx, fy : float
        Creep forces, with the sign of the creepages (the force the rail exerts against the wheel's slip). [N]
    mz : float
        Spin moment Σ (x τ_y − y τ_x) ΔA. [N m]
    tau_x, tau_y : ndarray
        Tractions. [Pa]
    slip_x, slip_y : ndarray
        Local slip velocity. [m/s]
    """

    fx: float
    fy: float
    mz: float
    tau_x: np.ndarray
    tau_y: np.ndarray
    slip_x: np.ndarray
    slip_y: np.ndarray
    normal_load: float
    grid: object = field(repr=False, default=None)

    @property
    def mu(self) -> float:
        """Fx / N. [-]"""
        return self.fx / self.normal_load

    @property
    def slip_mask(self) -> np.ndarray:
        """Cells in slip."""
        return (self.slip_x != 0) | (self.slip_y != 0)


def parabolic_bound(grid, ellipse=None):
    """Kalker's parabolic traction bound p = 2N/(πab)(1 − x²/a² − y²/b²) for an ellipse, else per strip
    a parabola in x carrying the strip's load; exact cell averages along x. [Pa]"""
    xl = grid.half_length
    xc = grid.x_lead - xl
    with np.errstate(invalid="ignore", divide="ignore"):
        ta = np.where(xl[:, None] > 0, (grid.x - 0.5 * grid.dx[:, None] - xc[:, None]) / xl[:, None], 0.0)
        tb = np.where(xl[:, None] > 0, (grid.x + 0.5 * grid.dx[:, None] - xc[:, None]) / xl[:, None], 0.0)
    shape = 1.0 - (ta * ta + ta * tb + tb * tb) / 3.0
    if ellipse is not None:
        a, b = ellipse
        n = grid.load
        eta = (grid.y - grid.y.mean()) / b
        amp = 2 * n / (math.pi * a * b) * np.clip(1 - eta**2, 0, None)
    else:
        strip = np.sum(grid.pressure, axis=1) * grid.dx
        with np.errstate(invalid="ignore", divide="ignore"):
            amp = np.where(xl > 0, 0.75 * strip / np.where(xl > 0, xl, 1.0), 0.0)
    return amp[:, None] * np.where(xl[:, None] > 0, shape, 0.0)


def fastsim(
    grid,
    flexibilities,
    creepage: float = 0.0,
    lateral_creepage: float = 0.0,
    spin: float = 0.0,
    mu: float = 0.3,
    falling: tuple | None = None,
    speed: float = 1.0,
    bound: str = "elliptic",
    ellipse=None,
    engine: str = "numba",
) -> FastsimResult:
    """Run FASTSIM on a strip grid.

    Parameters
    ----------
    grid : wheelrail.normal.ContactGrid
    flexibilities : wheelrail.kalker.Flexibilities
        L1, L2, L3. [m/Pa]
    creepage, lateral_creepage : float
        Kalker's creepages ξ, η (slip velocity over rolling speed). [-]
    spin : float
        Spin creepage φ. [1/m]
    mu : float
        Friction coefficient (or μ0 of the falling law). [-]
    falling : (A, B), optional
        Polach's falling friction μ(w) = μ [(1 − A) e^(−B w) + A] with the local slip speed w. [-], [s/m]
    speed : float
        Rolling speed V (for slip speeds and the falling law). [m/s]
    bound : {"elliptic", "parabolic"}
        Traction bound μ p with the grid's pressure, or Kalker's parabolic pressure (as CONTACT's FASTSIM).
    ellipse : (a, b), optional
        Ellipse for the parabolic bound (2-D parabola); without it each strip carries a parabola in x. [m]
    engine : {"numba", "numpy"}

    Returns
    -------
    FastsimResult
    """
    for name, v in (("creepage", creepage), ("lateral_creepage", lateral_creepage), ("spin", spin)):
        if not math.isfinite(v):
            raise InputError(f"{name}={v!r} must be finite")
    if not (mu > 0 and math.isfinite(mu)):
        raise InputError(f"friction coefficient mu={mu!r} must be positive")
    if not speed > 0:
        raise InputError("speed must be positive [m/s]")
    if bound not in ("elliptic", "parabolic"):
        raise InputError(f"unknown traction bound {bound!r}; valid: elliptic, parabolic")
    cite("Kalker1982")
    if falling is not None:
        cite("Polach2005")
    A, B = (1.0, 0.0) if falling is None else (float(falling[0]), float(falling[1]))
    p = grid.pressure if bound == "elliptic" else parabolic_bound(grid, ellipse)
    rev = (slice(None), slice(None, None, -1))
    xf = np.ascontiguousarray(grid.x[rev])
    pf = np.ascontiguousarray(p[rev])
    L1, L2, L3 = flexibilities.L1, flexibilities.L2, flexibilities.L3
    shape = xf.shape
    px, py, sx, sy = (np.zeros(shape) for _ in range(4))
    args = (
        xf,
        np.asarray(grid.x_lead, float),
        np.asarray(grid.y, float),
        np.asarray(grid.dx, float),
        pf,
        float(creepage),
        float(lateral_creepage),
        float(spin),
        L1,
        L2,
        L3,
        float(mu),
        A,
        B,
        float(speed),
        falling is not None,
    )
    if engine == "numba":
        from wheelrail.tangential._kernels import fastsim_kernel

        fastsim_kernel(*args, px, py, sx, sy)
    elif engine == "numpy":
        _fastsim_numpy(*args, px, py, sx, sy)
    else:
        raise InputError(f"unknown engine {engine!r}; valid: numba, numpy")
    px, py, sx, sy = (a[rev] for a in (px, py, sx, sy))
    area = grid.area
    yy = grid.y[:, None]
    fx = float(np.sum(px * area))
    fy = float(np.sum(py * area))
    mz = float(np.sum((grid.x * py - yy * px) * area))
    return FastsimResult(
        fx=fx, fy=fy, mz=mz, tau_x=px, tau_y=py, slip_x=sx, slip_y=sy, normal_load=grid.load, grid=grid
    )


def _fastsim_numpy(x, xlead, y, dx, p, xi, eta, phi, L1, L2, L3, mu0, A, B, V, falling, px, py, sx, sy):
    """Pure-numpy reference of the FASTSIM kernel (vectorised over strips)."""
    ny, nx = x.shape
    tx = np.zeros(ny)
    ty = np.zeros(ny)
    xprev = xlead.copy()
    for k in range(nx):
        d = xlead - x[:, 0] if k == 0 else dx
        xm = 0.5 * (xprev + x[:, k])
        xprev = x[:, k]
        live = (dx > 0) & (p[:, k] > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            tx = np.where(live, tx + d * (xi / L1 - phi * y / L3), 0.0)
            ty = np.where(live, ty + d * (eta / L2 + phi * xm / L3), 0.0)
            mag = np.hypot(tx, ty)
            g = mu0 * p[:, k]
            slip = live & (mag > g)
            ex = np.where(slip, tx / np.where(mag > 0, mag, 1), 0.0)
            ey = np.where(slip, ty / np.where(mag > 0, mag, 1), 0.0)
            if falling:
                leff = np.hypot(L1 * ex, L2 * ey)
                lo, hi = mu0 * A * p[:, k], g.copy()
                for _ in range(50):
                    mid = 0.5 * (lo + hi)
                    wv = V * leff * (mag - mid) / np.where(d > 0, d, 1)
                    hm = mid - mu0 * ((1 - A) * np.exp(-B * wv) + A) * p[:, k]
                    hi = np.where(hm > 0, mid, hi)
                    lo = np.where(hm > 0, lo, mid)
                g = np.where(slip, 0.5 * (lo + hi), g)
            nx_, ny_ = g * ex, g * ey
            dd = np.where(d > 0, d, 1)
            sx[:, k] = np.where(slip, V * L1 * (tx - nx_) / dd, 0.0)
            sy[:, k] = np.where(slip, V * L2 * (ty - ny_) / dd, 0.0)
            tx = np.where(slip, nx_, tx)
            ty = np.where(slip, ny_, ty)
        px[:, k] = tx
        py[:, k] = ty
