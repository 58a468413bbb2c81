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

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from wheelrail.kalker import Flexibilities
    from wheelrail.normal.patch import ContactGrid

import math
from dataclasses import dataclass

import numpy as np

from wheelrail import _aot
from wheelrail import _validate as check
from wheelrail.citations import cite
from wheelrail.errors import InputError
from wheelrail.registry import Registry
from wheelrail.tangential.friction import FrictionLaw
from wheelrail.tangential.result import TangentialResult
from wheelrail.tangential.state import RollingState

__all__ = ["fastsim", "FastsimOptions", "FASTSIM_BOUNDS", "parabolic_bound"]


def _parabolic_cached(grid, ellipse):
    """The parabolic bound of a grid, computed once per grid and ellipse."""
    cache = grid.__dict__.setdefault("_parabolic", {})
    key = None if ellipse is None else tuple(ellipse)
    if key not in cache:
        cache[key] = parabolic_bound(grid, ellipse)
    return cache[key]


def parabolic_bound(grid: ContactGrid, ellipse: tuple[float, float] | None = None):
    """Kalker's parabolic traction bound p = 2N/(πab)(1 − x²/a² − y²/b²) for an ellipse, else per strip
    a parabola in x carrying the strip's load; exact cell averages along x.

    Parameters
    ----------
    grid : ContactGrid
    ellipse : (float, float), optional
        Semi-axes (a, b) of a Hertz ellipse. [m]

    Returns
    -------
    ndarray
        The bound per cell. [Pa]
    """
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


def _bound_parabolic(grid, opts):
    ellipse = opts.ellipse or getattr(getattr(grid, "patch", None), "ellipse", None)
    return _parabolic_cached(grid, ellipse)


def _bound_pressure(grid, opts):
    return grid.pressure


#: FASTSIM's traction bounds: name -> the bound's pressure on the grid ``bound(grid, options)``, description
FASTSIM_BOUNDS = Registry("FASTSIM traction bound")
FASTSIM_BOUNDS.register(
    "parabolic", _bound_parabolic, "Kalker's parabolic traction bound (standard FASTSIM, as CONTACT's; default)"
)
FASTSIM_BOUNDS.register(
    "pressure", _bound_pressure, "traction bound mu p with the grid's own pressure (semi-elliptic, KP or exact)"
)


@dataclass(frozen=True)
class FastsimOptions:
    """Options of FASTSIM.

    Parameters
    ----------
    bound : {"parabolic", "pressure"}
        Kalker's parabolic traction bound (default: standard FASTSIM, as CONTACT's) or μ p with the grid's own
        pressure.
    ellipse : (a, b), optional
        Ellipse of the parabolic bound (a 2-D parabola). Default: the patch's own ellipse for a Hertz patch; on other
        patches each strip carries a parabola in x with the strip's load. [m]
    engine : {"numba", "numpy"}
    """

    bound: str = "parabolic"
    ellipse: tuple | None = None
    engine: str = "numba"

    def __post_init__(self):
        check.choice("traction bound", self.bound, FASTSIM_BOUNDS)
        check.choice("engine", self.engine, ("numba", "numpy"))

    @classmethod
    def from_dict(cls, values: dict) -> FastsimOptions:
        unknown = sorted(set(values) - {"bound", "ellipse", "engine"})
        if unknown:
            raise InputError(f"unknown FASTSIM option(s) {', '.join(unknown)}; valid: bound, ellipse, engine")
        return cls(**values)


_DEFAULT_LAW = FrictionLaw()
_DEFAULT_OPTIONS = FastsimOptions()


def fastsim(
    grid: ContactGrid,
    flexibilities: Flexibilities,
    state: RollingState,
    parameters: FrictionLaw | None = None,
    options: FastsimOptions | None = None,
    *,
    entry_temperature: float | None = None,
    displacement: np.ndarray | None = None,
    water_temperature: float | None = None,
) -> TangentialResult:
    """Run FASTSIM on a strip grid.

    Parameters
    ----------
    grid : wheelrail.normal.ContactGrid
    flexibilities : wheelrail.kalker.Flexibilities
        L1, L2, L3. [m/Pa]
    state : RollingState
        FASTSIM uses Kalker's creepage ξ_K = w/V, the lateral creepage η, the spin φ and the rolling speed V
        (slip speeds and the falling law).
    parameters : FrictionLaw, optional
        Friction coefficient μ0, constant (default 0.3) or falling with the local slip speed.
    options : FastsimOptions, optional
    entry_temperature, water_temperature : float, optional
        Not used (FASTSIM has no temperature); accepted for the common signature. [°C]
    displacement : None
        FASTSIM is steady; a transient displacement is refused.

    Returns
    -------
    TangentialResult
        ``elastic`` marks the cells in adhesion; ``extra["slip_x"]``, ``extra["slip_y"]`` the local slip
        velocity [m/s].

    Examples
    --------
    >>> from wheelrail.normal import ellipse_contact
    >>> p = ellipse_contact(6e-3, 6e-3, 50e3).main
    >>> r = fastsim(p.grid(40, 40), p.flexibilities, RollingState.from_kalker_creepage(30.0, 0.05))
    >>> round(r.mu, 3)  # full sliding: mu = mu0
    0.3
    """
    if not isinstance(state, RollingState):
        raise InputError("fastsim needs a RollingState (vehicle and wheel speed)")
    if displacement is not None:
        raise InputError("FASTSIM is a steady model: it takes no transient bristle displacement")
    law = parameters or _DEFAULT_LAW
    opts = options or _DEFAULT_OPTIONS
    cite("Kalker1982")
    if law.falling:
        cite("Polach2005")
    p = FASTSIM_BOUNDS[opts.bound].function(grid, opts)
    rev = (slice(None), slice(None, None, -1))
    xf = np.ascontiguousarray(grid.x[rev])
    pf = np.ascontiguousarray(p[rev])
    fl = flexibilities
    args = (xf, *(np.ascontiguousarray(a, float) for a in (grid.x_lead, grid.y, grid.dx)), pf)
    scal = (
        float(state.kalker_creepage),
        float(state.lateral_creepage),
        float(state.spin),
        float(fl.L1),
        float(fl.L2),
        float(fl.L3),
        float(law.mu0),
        float(law.A),
        float(law.B),
        float(state.rolling_speed),
        bool(law.falling),
        float(grid.dy),
    )
    if opts.engine == "numba":
        from wheelrail.tangential._scalars import FastsimScalars

        px, py, sx, sy, fx, fy, mz, power = _aot.run("fastsim_kernel", (*args, FastsimScalars(*scal)), _jit_fastsim)
    else:
        px, py, sx, sy, fx, fy, mz, power = _fastsim_numpy(*args, *scal)
    px, py, sx, sy = (a[rev] for a in (px, py, sx, sy))
    return TangentialResult(
        model="fastsim",
        force_x=fx,
        force_y=fy,
        moment_z=mz,
        normal_load=grid.load,
        tau_x=px,
        tau_y=py,
        elastic=(sx == 0) & (sy == 0),
        heat_flux=px * sx + py * sy,
        dissipated_power=power,
        extra={"slip_x": sx, "slip_y": sy},
        grid=grid,
    )


def _fastsim_numpy(x, xlead, y, dx, p, xi, eta, phi, L1, L2, L3, mu0, A, B, V, falling, dy):
    """Pure-numpy reference of the FASTSIM kernel (vectorised over strips)."""
    ny, nx = x.shape
    px, py, sx, sy = (np.zeros((ny, nx)) for _ in range(4))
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
    area = (dx * dy)[:, None]
    fx = float(np.sum(px * area))
    fy = float(np.sum(py * area))
    mz = float(np.sum((x * py - y[:, None] * px) * area))
    power = float(np.sum((px * sx + py * sy) * area))
    return px, py, sx, sy, fx, fy, mz, power


def _jit_fastsim():
    from wheelrail.tangential._kernels import fastsim_kernel

    return fastsim_kernel
