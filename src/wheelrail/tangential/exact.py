"""Kalker's exact theory of steady rolling contact on an element grid (docs/model.md §4.6).

The contact plane is covered by rectangular elements of uniform traction τ = (τ_x, τ_y). The tangential surface
displacement difference of the two half-spaces is u = C * τ with the influence coefficients of a uniform traction on
a rectangle (Kalker 1990 §1.5; Cerruti's point force, Johnson 1985 Eq. 3.86, u_x = Q [(1 − ν)/ρ + ν x²/ρ³]/(2πG) on
each body, integrated over the element),

  C_xx = 1/(πG) D[(1 − ν) X ln(Y + ρ) + Y ln(X + ρ)],   C_yy = 1/(πG) D[X ln(Y + ρ) + (1 − ν) Y ln(X + ρ)],
  C_xy = C_yx = ν/(πG) D[−ρ],   ρ = √(X² + Y²),

D[·] the sum over the element's corners (+ − − +) and G, ν the combined constants 1/G = (1/G₁ + 1/G₂)/2,
ν/G = (ν₁/G₁ + ν₂/G₂)/2. The normal and tangential problems are decoupled: exact for two bodies of the same
elastic constants (Kalker's quasi-identity; wheel and rail steel), the usual approximation otherwise.

Steady rolling at speed V in the direction of −x (the material enters at the leading edge, the largest x, as in
FASTSIM) with the step of one element per time step: the slip distance of element I per step dx is

  S_I = w_I dx + u(x_I + dx) − u(x_I),   w = (ξ − φ y, η + φ x)                    (Kalker's discretisation)

(ξ, η, φ the Kalker creepages), and the traction obeys Coulomb's law element by element: |τ| ≤ g = μ p_n; S = 0
where |τ| < g (adhesion); τ = g S/|S| where S ≠ 0 (slip; the traction on the wheel points along its slip in this
sign convention, as in FASTSIM). With B τ = u(x) − u(x + dx) a convolution, S = w dx − B τ, and the problem is
solved as τ = P_g(τ + c S(τ)) (P_g the projection onto the disc of radius g, c = 1/diag B) by a semi-smooth Newton
method whose linear systems are solved by GMRES with FFT products (the choice of wheelrail; Kalker's SteadyGS solves
the same equations element by element).

References
----------
.. [1] J. J. Kalker, *Three-Dimensional Elastic Bodies in Rolling Contact*, Kluwer, 1990.
.. [2] E. A. H. Vollebregt, CONTACT user guide and source (eve70a/CONTACT): the discretisation and its reference
   results, used in the tests.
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
from wheelrail.errors import ConvergenceError, InputError
from wheelrail.tangential.friction import FrictionLaw
from wheelrail.tangential.result import TangentialResult
from wheelrail.tangential.state import RollingState

__all__ = ["exact_tangential", "ExactTangentialOptions", "tangential_kernels", "solve_tangential"]


def _corner(fn, x, y, a, b):
    """D[fn]: fn at the four corners of an element of half sides a, b seen from (x, y), + − − +."""
    return fn(x + a, y + b) - fn(x - a, y + b) - fn(x + a, y - b) + fn(x - a, y - b)


def _xlogy(X, Y):
    """X ln(Y + ρ), 0 where X = 0."""
    r = np.sqrt(X * X + Y * Y)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(X == 0, 0.0, X * np.log(Y + r))


def tangential_kernels(ix, iy, dx: float, dy: float, shear_modulus: float, poisson_ratio: float):
    """C_xx, C_xy, C_yy at element offsets (ix dx, iy dy) for a unit traction on an element (both bodies). [m/Pa]

    Parameters
    ----------
    ix, iy : ndarray of int
        Offsets of the receiving element in elements (broadcast).
    dx, dy : float
        Element sides. [m]
    shear_modulus, poisson_ratio : float
        The pair's combined G and ν. [Pa], [-]

    Returns
    -------
    (ndarray, ndarray, ndarray)
    """
    x = np.asarray(ix, float) * dx
    y = np.asarray(iy, float) * dy
    a, b = 0.5 * dx, 0.5 * dy
    nu = poisson_ratio
    f_yx = _corner(lambda X, Y: _xlogy(Y, X), x, y, a, b)  # Y ln(X + ρ)
    f_xy = _corner(_xlogy, x, y, a, b)  # X ln(Y + ρ)
    f_r = _corner(lambda X, Y: -np.sqrt(X * X + Y * Y), x, y, a, b)
    k = 1.0 / (math.pi * shear_modulus)
    return k * ((1 - nu) * f_xy + f_yx), k * nu * f_r, k * (f_xy + (1 - nu) * f_yx)


class _SteadyOperator:
    """B τ = u(x) − u(x + dx) on an (nx, ny) grid (x along axis 0, the leading edge at the largest x), by FFT;
    with an interfacial layer of compliance L_e (an array or a number, [m/Pa]) in series, u = C τ + L_e τ."""

    def __init__(self, nx, ny, dx, dy, shear_modulus, poisson_ratio, rolling=True, layer=0.0):
        from scipy import fft

        self._fft = fft
        self.shape = (nx, ny)
        # single precision for rolling (the steady kernel is a difference of neighbours: a small range of values,
        # as in the normal solver); double for a shift, whose products are differences of large displacements
        self.dtype = np.float32 if rolling else np.float64
        self.rolling = rolling
        self.pad = (fft.next_fast_len(2 * nx - 1, real=True), fft.next_fast_len(2 * ny - 1, real=True))
        lx = np.arange(-nx, nx + 1)
        ly = np.arange(-(ny - 1), ny)
        cxx, cxy, cyy = tangential_kernels(lx[:, None], ly[None, :], dx, dy, shear_modulus, poisson_ratio)
        if rolling:  # B(i) = C(i) − C(i + 1): the displacement here less the one a step upstream
            kern = [k[1:-1] - k[2:] for k in (cxx, cxy, cyy)]
        else:  # a shift from rest (Cattaneo): S = shift − C τ
            kern = [k[1:-1] for k in (cxx, cxy, cyy)]
        ii = np.arange(-(nx - 1), nx) % self.pad[0]
        jj = ly % self.pad[1]
        self.kf = []
        for k in kern:
            full = np.zeros(self.pad)
            full[np.ix_(ii, jj)] = k
            self.kf.append(fft.rfft2(full.astype(self.dtype)))
        self.layer = np.broadcast_to(np.asarray(layer, float), (nx, ny)).copy() if np.any(layer) else None
        base = (float(kern[0][nx - 1, ny - 1]), float(kern[2][nx - 1, ny - 1]))
        # the diagonal each element sees: the half-spaces' own coefficient plus its layer
        self.diag = base if self.layer is None else (base[0] + self.layer, base[1] + self.layer)

    def __call__(self, tx, ty):
        f = self._fft
        nx, ny = self.shape
        both = np.empty((2, nx, ny), self.dtype)
        both[0], both[1] = tx, ty
        t = f.rfft2(both, self.pad, axes=(1, 2))
        kxx, kxy, kyy = self.kf
        u = np.empty_like(t)
        u[0] = kxx * t[0] + kxy * t[1]
        u[1] = kxy * t[0] + kyy * t[1]
        out = f.irfft2(u, self.pad, axes=(1, 2))
        ux, uy = out[0, :nx, :ny], out[1, :nx, :ny]
        if self.layer is not None:  # the layer's own displacement here less the one a step upstream
            lx, ly = self.layer * tx, self.layer * ty
            ux = ux + lx
            uy = uy + ly
            if self.rolling:
                ux[:-1] -= lx[1:]
                uy[:-1] -= ly[1:]
        return ux, uy


@dataclass(frozen=True)
class ExactTangentialSolution:
    """Tractions, slip and convergence of one steady rolling (or shift) problem on an element grid (SI; arrays of
    shape (nx, ny), x along axis 0)."""

    tau_x: np.ndarray
    tau_y: np.ndarray
    slip_x: np.ndarray
    slip_y: np.ndarray
    stick: np.ndarray
    iterations: int
    residual: float


def solve_tangential(x, y, bound, rigid_x, rigid_y, shear_modulus, poisson_ratio, rolling: bool = True,
                     tolerance: float = 1e-6, max_iterations: int = 60, operator=None,
                     start=None, initial=None, layer=0.0, bound_of_slip=None) -> ExactTangentialSolution:  # fmt: skip
    """Solve Kalker's discrete tangential problem for a traction bound g and a rigid slip per step.

    Parameters
    ----------
    x, y : ndarray
        Element centres (uniform). [m]
    bound : ndarray, shape (nx, ny)
        Traction bound g ≥ 0 (μ p_n; 0 outside the contact). [Pa]
    rigid_x, rigid_y : ndarray, shape (nx, ny)
        Rigid slip per step, w dx (rolling) or the rigid shift (``rolling=False``). [m]
    shear_modulus, poisson_ratio : float
        Combined G and ν. [Pa], [-]
    rolling : bool
        Steady rolling (``True``) or a shift from an unloaded state (Cattaneo's problem).
    tolerance : float
        Newton stops when the largest residual of the projection equation is below this times max g. [-]
    max_iterations : int
    operator : optional
        A steady operator of this grid to reuse.
    start : (ndarray, ndarray), optional
        The traction increments per element step of a march from the leading edge, τ_I = P_g(τ_{I+1} + Δτ_I), whose
        result starts the Newton iteration (FASTSIM's with Kalker's flexibilities, from :func:`exact_tangential`);
        default c∘(w dx), the march with one element's compliance. [Pa]
    initial : (ndarray, ndarray), optional
        Tractions to start from instead (a previous solution), projected onto the bound. [Pa]
    layer : float or ndarray
        Compliance L_e of an elastic interfacial layer in series with the half-spaces (CONTACT's M = 4 layer: its
        thickness over its shear modulus; the ECF layer's Le). [m/Pa]
    bound_of_slip : callable, optional
        ``f(|S|) -> (g, dg/d|S|)``: a bound that follows each element's slip per step (falling friction), taken
        into the Newton iteration with its derivative; ``bound`` is then its value at rest. [Pa], [Pa/m]

    Returns
    -------
    ExactTangentialSolution

    Raises
    ------
    ConvergenceError
        The Newton iteration does not settle (reported with its residuals).
    """
    from scipy.sparse.linalg import LinearOperator, gmres

    nx, ny = bound.shape
    dx, dy = float(x[1] - x[0]), float(y[1] - y[0]) if len(y) > 1 else float(x[1] - x[0])
    B = operator or _SteadyOperator(nx, ny, dx, dy, shear_modulus, poisson_ratio, rolling, layer)
    cx, cy = 1.0 / B.diag[0], 1.0 / B.diag[1]
    g = np.asarray(bound, float)
    gmax = float(g.max()) if g.size else 0.0
    if gmax <= 0:
        z = np.zeros((nx, ny))
        return ExactTangentialSolution(z, z, z, z, np.zeros((nx, ny), bool), 0, 0.0)
    wx, wy = np.asarray(rigid_x, float), np.asarray(rigid_y, float)
    n = nx * ny

    def slip(tx, ty):
        bx, by = B(tx, ty)
        return wx - bx, wy - by

    def project(zx, zy, g=g):
        m = np.hypot(zx, zy)
        scale = np.where(m > g, g / np.where(m > 0, m, 1.0), 1.0)
        return zx * scale, zy * scale, m

    def bound_at(sx, sy):
        """The bound and its slope with the slip where it follows the slip, else the fixed one."""
        if bound_of_slip is None:
            return g, None
        gs, dgs = bound_of_slip(np.hypot(sx, sy))
        return np.asarray(gs, float), np.asarray(dgs, float)

    # start: the problem with B reduced to its diagonal and upstream neighbour, marched from the leading edge (the
    # simplified theory with the flexibility of one element: FASTSIM's structure)
    g = np.ascontiguousarray(g)
    wx, wy = np.ascontiguousarray(wx), np.ascontiguousarray(wy)
    tx, ty = np.empty((nx, ny)), np.empty((nx, ny))
    if initial is not None:
        tx, ty, _ = project(*(np.array(a, float) for a in initial))
    elif start is None:
        _aot.run("exact_start", (wx, wy, g, np.array([np.mean(cx), np.mean(cy)]), tx, ty), _jit_start)
    else:
        sx0, sy0 = (np.ascontiguousarray(a, float) for a in start)
        _aot.run("exact_start", (sx0, sy0, g, np.array([1.0, 1.0]), tx, ty), _jit_start)
    history = []
    for _ in range(max_iterations):
        sx, sy = slip(tx, ty)
        gk, dgk = bound_at(sx, sy)
        zx, zy = tx + cx * sx, ty + cy * sy
        px, py, m = project(zx, zy, gk)
        fx, fy = tx - px, ty - py
        res = float(np.max(np.hypot(fx, fy))) / gmax
        history.append(res)
        if res < tolerance:
            break
        # the generalised Jacobian of F = τ − P(τ + c S(τ)): J v = v − P'(z) (v − c B v)
        outside = m > gk
        with np.errstate(divide="ignore", invalid="ignore"):
            ex = np.where(outside, zx / np.where(m > 0, m, 1.0), 0.0)
            ey = np.where(outside, zy / np.where(m > 0, m, 1.0), 0.0)
            k = np.where(outside, gk / np.where(m > 0, m, 1.0), 1.0)
            smag = np.hypot(sx, sy)
            # a bound following the slip: dP also has e dg = e g'(|S|) ê_S·dS with dS = −B dv (slip elements)
            fol = None if dgk is None else np.where(outside & (smag > 0), dgk, 0.0)
            esx, esy = (np.where(smag > 0, sx / np.where(smag > 0, smag, 1.0), 0.0),
                        np.where(smag > 0, sy / np.where(smag > 0, smag, 1.0), 0.0))  # fmt: skip

        def jv(v, ex=ex, ey=ey, k=k, outside=outside, fol=fol, esx=esx, esy=esy):
            vx, vy = v[:n].reshape(nx, ny), v[n:].reshape(nx, ny)
            bx, by = B(vx, vy)
            qx, qy = vx - cx * bx, vy - cy * by  # (I − cB) v
            dot = ex * qx + ey * qy
            ox = np.where(outside, k * (qx - ex * dot), qx)
            oy = np.where(outside, k * (qy - ey * dot), qy)
            if fol is not None:
                dg = -fol * (esx * bx + esy * by)
                ox, oy = ox + ex * dg, oy + ey * dg
            return np.concatenate(((vx - ox).ravel(), (vy - oy).ravel()))

        outside_f = np.ascontiguousarray(outside, dtype=float)
        ex, ey, k = (np.ascontiguousarray(a) for a in (ex, ey, k))

        def march(r, ex=ex, ey=ey, k=k, outside_f=outside_f):
            """The preconditioner: J with B reduced to its diagonal and upstream neighbour (−b: a difference along
            x, the simplified theory's structure), solved by marching from the leading edge."""
            rx, ry = np.ascontiguousarray(r[:n].reshape(nx, ny)), np.ascontiguousarray(r[n:].reshape(nx, ny))
            vx, vy = np.empty((nx, ny)), np.empty((nx, ny))
            _aot.run("exact_march", (rx, ry, ex, ey, k, outside_f, vx, vy), _jit_march)
            return np.concatenate((vx.ravel(), vy.ravel()))

        J = LinearOperator((2 * n, 2 * n), matvec=jv, dtype=float)
        M = LinearOperator((2 * n, 2 * n), matvec=march, dtype=float)
        rhs = -np.concatenate((fx.ravel(), fy.ravel()))
        # inexact Newton: the linear solve only as accurate as the residual asks (Eisenstat & Walker's idea)
        step, _ = gmres(J, rhs, rtol=min(0.1, max(res, 1e-4)), atol=0.0, restart=60, maxiter=4, M=M)
        dtx, dty = step[:n].reshape(nx, ny), step[n:].reshape(nx, ny)
        # damped step on the residual's norm
        base = float(np.sum(fx * fx + fy * fy))
        lam = 1.0
        for _ in range(6):
            ntx, nty = tx + lam * dtx, ty + lam * dty
            s2x, s2y = slip(ntx, nty)
            q2x, q2y, _ = project(ntx + cx * s2x, nty + cy * s2y, bound_at(s2x, s2y)[0])
            if float(np.sum((ntx - q2x) ** 2 + (nty - q2y) ** 2)) < base or lam < 0.1:
                break
            lam *= 0.5
        tx, ty = ntx, nty
    else:
        raise ConvergenceError(
            f"the exact tangential problem did not converge in {max_iterations} Newton iterations "
            f"(residual {history[-1]:.2e} of the traction bound)",
            history,
        )
    # the tractions on the bound exactly, the slip where they are
    gk = bound_at(*slip(tx, ty))[0]
    tx, ty, _ = project(tx, ty, gk)
    sx, sy = slip(tx, ty)
    stick = np.hypot(tx, ty) < gk * (1 - 1e-9)
    sx, sy = np.where(stick | (g <= 0), 0.0, sx), np.where(stick | (g <= 0), 0.0, sy)
    return ExactTangentialSolution(tx, ty, sx, sy, stick & (g > 0), len(history), history[-1])


@dataclass(frozen=True)
class ExactTangentialOptions:
    """Options of the exact tangential model.

    Parameters
    ----------
    nx, ny : int
        Elements of the grid over the patch's extent in the rolling and the lateral direction (an exact normal
        patch keeps its own element grid). [-]
    tolerance : float
        Of the Newton iteration, relative to the largest traction bound (the products run in single precision, as
        the normal solver's: about 1e-8 is the floor). [-]
    max_iterations : int
    layer_compliance : float
        L_e of an elastic interfacial layer in series with the wheel and the rail (CONTACT's M = 4 layer, its
        thickness over its shear modulus: 1.25 mm / 8.2 GPa = 0.15 µm/MPa in CONTACT's tractcurv example; 0: none).
        [m/Pa]
    """

    nx: int = 48
    ny: int = 44
    tolerance: float = 1e-6
    max_iterations: int = 60
    layer_compliance: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "nx", check.whole("nx", self.nx, 4, 2000))
        object.__setattr__(self, "ny", check.whole("ny", self.ny, 1, 2000))
        check.in_range("tolerance", self.tolerance, 0.0, 0.1, "-", low_open=True)
        object.__setattr__(self, "max_iterations", check.whole("max_iterations", self.max_iterations, 1, 10000))
        object.__setattr__(self, "layer_compliance", check.non_negative("layer_compliance", self.layer_compliance,
                                                                        "m/Pa"))  # fmt: skip

    @classmethod
    def from_dict(cls, d: dict) -> ExactTangentialOptions:
        unknown = set(d) - {"nx", "ny", "tolerance", "max_iterations", "layer_compliance"}
        if unknown:
            raise InputError(f"unknown option(s) of the exact tangential model: {', '.join(sorted(unknown))}")
        return cls(**d)

    def as_dict(self) -> dict:
        return {"nx": self.nx, "ny": self.ny, "tolerance": self.tolerance, "max_iterations": self.max_iterations,
                "layer_compliance": self.layer_compliance}  # fmt: skip


def _element_grid(grid: ContactGrid, nx: int, ny: int):
    """Element centres x (nx), y (ny) and the normal pressure (nx, ny) of the patch behind ``grid``: an exact patch's
    own elements, else ``nx`` × ``ny`` elements over the patch's extent with its pressure at their centres (a Hertz
    ellipse: p0 √(1 − x²/a² − y²/b²)), scaled to the grid's load."""
    patch = getattr(grid, "patch", None)
    pm = getattr(patch, "pressure_map", None)
    if pm is not None:  # an exact normal patch: its rows are y, its columns the x nodes
        x = np.asarray(patch.x_nodes, float)
        y = np.asarray(patch.y, float) - float(patch.origin)
        return x, y, np.asarray(pm, float).T
    ellipse = getattr(patch, "ellipse", None)
    if ellipse is not None:
        a, b = ellipse
        x = -a + (2 * a / nx) * (np.arange(nx) + 0.5)
        y = -b + (2 * b / ny) * (np.arange(ny) + 0.5)
        p = np.sqrt(np.clip(1.0 - (x[:, None] / a) ** 2 - (y[None, :] / b) ** 2, 0.0, None))
    else:
        x_hi = float(np.max(grid.x_lead))
        x_lo = float(np.min(grid.x_lead - 2 * grid.half_length))
        y_lo, y_hi = float(grid.y[0] - 0.5 * grid.dy), float(grid.y[-1] + 0.5 * grid.dy)
        x = x_lo + (x_hi - x_lo) / nx * (np.arange(nx) + 0.5)
        y = y_lo + (y_hi - y_lo) / ny * (np.arange(ny) + 0.5)
        xl = np.interp(y, grid.y, grid.half_length)
        xc = np.interp(y, grid.y, grid.x_lead - grid.half_length)
        amp = np.interp(y, grid.y, np.max(grid.pressure, axis=1))
        with np.errstate(invalid="ignore", divide="ignore"):
            t = np.where(xl[None, :] > 0, (x[:, None] - xc[None, :]) / np.where(xl > 0, xl, 1.0)[None, :], 2.0)
        p = amp[None, :] * np.sqrt(np.clip(1.0 - t * t, 0.0, None))
    dxe, dye = float(x[1] - x[0]), float(y[1] - y[0]) if len(y) > 1 else float(x[1] - x[0])
    total = float(p.sum()) * dxe * dye
    if total > 0:
        p = p * (grid.load / total)  # the grid's N, by which every model normalises μ
    return x, y, p


@dataclass(frozen=True, eq=False)
class _Problem:
    """One patch's element grid and rolling state, shared by the friction and the layer forms of the model."""

    x: np.ndarray
    y: np.ndarray
    p: np.ndarray
    patch: object
    state: RollingState

    @classmethod
    def of(cls, grid, opts, state):
        x, y, p = _element_grid(grid, opts.nx, opts.ny)
        return cls(x, y, p, getattr(grid, "patch", None), state)

    @property
    def G(self):
        return float(getattr(self.patch, "shear_modulus", 82.03e9))

    @property
    def nu(self):
        return float(getattr(self.patch, "poisson_ratio", 0.28))

    @property
    def dx(self):
        return float(self.x[1] - self.x[0])

    @property
    def dy(self):
        return float(self.y[1] - self.y[0]) if len(self.y) > 1 else self.dx

    @property
    def creepages(self):
        st = self.state
        return float(st.kalker_creepage), float(st.lateral_creepage), float(st.spin)

    @property
    def mesh(self):
        return np.meshgrid(self.x, self.y, indexing="ij")

    def rigid_slip(self):
        """w dx per element (Eq. 4.6). [m]"""
        xi, eta, phi = self.creepages
        X, Y = self.mesh
        return (xi - phi * Y) * self.dx, (eta + phi * X) * self.dx

    def start(self, fl, le=0.0):
        """FASTSIM's increments per element with Kalker's flexibilities and a layer in series: the Newton
        iteration's start. [Pa]"""
        xi, eta, phi = self.creepages
        X, Y = self.mesh
        d = self.dx
        return d * (xi / (fl.L1 + le) - phi * Y / (fl.L3 + le)), d * (eta / (fl.L2 + le) + phi * X / (fl.L3 + le))

    def result(self, sol, temperature=None, unsettled=0, extra=None) -> TangentialResult:
        """Forces, maps (grid order (ny, nx)), heat flux τ·s and the element grid of a solution."""
        from wheelrail.normal.patch import ContactGrid

        x, y, p, dx = self.x, self.y, self.p, self.dx
        V = float(self.state.rolling_speed)
        X, Y = self.mesh
        area = dx * self.dy
        sx, sy = sol.slip_x * V / dx, sol.slip_y * V / dx  # slip velocities [m/s]
        q = sol.tau_x * sx + sol.tau_y * sy
        ny, nx = len(y), len(x)
        egrid = ContactGrid(y=y, dy=self.dy, x=np.tile(x, (ny, 1)), dx=np.full(ny, dx),
                            x_lead=np.full(ny, float(x[-1]) + 0.5 * dx), half_length=np.full(ny, 0.5 * nx * dx),
                            pressure=p.T, patch=self.patch)  # fmt: skip
        return TangentialResult(
            model="exact",
            force_x=float(sol.tau_x.sum()) * area,
            force_y=float(sol.tau_y.sum()) * area,
            moment_z=float(np.sum(X * sol.tau_y - Y * sol.tau_x)) * area,
            normal_load=float(p.sum()) * area,
            tau_x=sol.tau_x.T,
            tau_y=sol.tau_y.T,
            temperature=None if temperature is None else temperature.T,
            elastic=sol.stick.T,
            heat_flux=q.T,
            dissipated_power=float(q.sum()) * area,
            n_unconverged=unsettled,
            extra={"slip_x": sx.T, "slip_y": sy.T, "newton_iterations": sol.iterations, **(extra or {})},
            grid=egrid,
        )


def exact_tangential(
    grid: ContactGrid,
    flexibilities: Flexibilities,
    state: RollingState,
    parameters: FrictionLaw | None = None,
    options: ExactTangentialOptions | None = None,
    *,
    entry_temperature: float = 25.0,
    displacement: np.ndarray | None = None,
    water_temperature: float | None = None,
) -> TangentialResult:
    """Kalker's exact theory of steady rolling on the patch of ``grid`` (module docstring).

    Parameters
    ----------
    grid : ContactGrid
        The patch (an exact normal patch is solved on its own elements; others on ``options.nx`` × ``ny``).
    flexibilities : Flexibilities
        Kalker's flexibilities of the patch: only for the start of the iteration (FASTSIM's march); the solution
        does not depend on them.
    state : RollingState
        Speeds, lateral creepage and spin (Kalker's creepage ξ_K = w/V is the longitudinal one). [m/s], [-], [1/m]
    parameters : FrictionLaw or ThirdBodyLaw, optional
        Coulomb friction μ0 (default 0.3), or falling with the local slip speed, μ(V|S|/dx) (Eq. 4.2, inside the
        Newton iteration); or an ECF third-body law (a set such as ``wet``): the layer's Le in series with the
        half-spaces and its Voce hardening from τc1 to τc2 as the traction bound, with the flash temperature of
        the plastic work (docs/model.md §4.5).
    options : ExactTangentialOptions, optional
    entry_temperature, water_temperature : float
        Not used (no temperature in this model). [°C]
    displacement : None
        The exact model is steady; a transient displacement is refused.

    Returns
    -------
    TangentialResult
        Forces and spin moment, the traction maps, the stick cells (``elastic``), the slip velocities
        (``extra["slip_x"]``, ``extra["slip_y"]``), heat flux τ·s, and the grid of elements it solved on.

    Examples
    --------
    >>> from wheelrail.normal.contact import ellipse_contact
    >>> from wheelrail.tangential.state import RollingState
    >>> patch = ellipse_contact(6.304e-3, 12.607e-3, 106.7e3).main
    >>> r = exact_tangential(patch.grid(), patch.flexibilities, RollingState.from_kalker_creepage(10.0, 0.0032),
    ...                      FrictionLaw(0.33))
    >>> round(r.force_x / (0.33 * 106.7e3), 2)
    1.0
    """
    if not isinstance(state, RollingState):
        raise InputError("the exact tangential model needs a RollingState (vehicle and wheel speed)")
    if displacement is not None:
        raise InputError("the exact tangential model is steady: it takes no transient displacement")
    law = parameters or FrictionLaw()
    from wheelrail.parameters.laws import ThirdBodyLaw

    if isinstance(law, ThirdBodyLaw):
        return _exact_layer(grid, flexibilities, state, law, options or ExactTangentialOptions(), entry_temperature,
                            entry_temperature if water_temperature is None else water_temperature)  # fmt: skip
    if not isinstance(law, FrictionLaw):
        raise InputError("the exact tangential model takes a FrictionLaw or an ECF third-body law")
    opts = options or ExactTangentialOptions()
    cite("Kalker1990")
    pb = _Problem.of(grid, opts, state)
    x, y, p = pb.x, pb.y, pb.p
    wx, wy = pb.rigid_slip()
    g = law.mu0 * p
    le = opts.layer_compliance
    V, dxe = float(state.rolling_speed), pb.dx
    operator = _SteadyOperator(len(x), len(y), dxe, pb.dy, pb.G, pb.nu, layer=le)
    kw = dict(tolerance=opts.tolerance, max_iterations=opts.max_iterations, operator=operator)
    sol = solve_tangential(x, y, g, wx, wy, pb.G, pb.nu, start=pb.start(flexibilities, le), **kw)
    if law.falling:  # the bound follows the local slip speed, g = μ(V|S|/dx) p, inside the Newton iteration
        cite("Polach2005")
        fall = law.mu0 * (1.0 - law.A)

        def bound_of_slip(smag):
            w = V * smag / dxe
            return law(w) * p, -fall * law.B * np.exp(-law.B * w) * (V / dxe) * p

        sol = solve_tangential(x, y, g, wx, wy, pb.G, pb.nu, initial=(sol.tau_x, sol.tau_y),
                               bound_of_slip=bound_of_slip, **kw)  # fmt: skip
    return pb.result(sol)


#: the layer's fixed point (plastic displacement and temperature) stops when the bound moves by less than this
#: (relative to its largest value) and the temperature by less than LAYER_TTOL; it gives up after LAYER_MAXIT rounds.
#: The bound's floor is the single-precision slip: where an element just starts to yield the Voce curve is steep
#: (1/Lp), and the rounds stall at about 1e-3 of the largest bound there
LAYER_RTOL = 2e-3
LAYER_TTOL = 0.05
LAYER_MAXIT = 80
#: the layer's thermal lag time (ECF's default, docs/tangential.md: it keeps a strongly softening layer well posed) [s]
LAYER_LAG_TIME = 6e-6


def _exact_layer(grid, flexibilities, state, law, opts, entry_temperature, water_temperature) -> TangentialResult:
    """The ECF third-body layer on the exact theory: L_e(p, T) in series with the half-spaces, the layer yielding at
    τ_y = τc2 − Δτ exp(−u_p/(Δτ Lp)), Δτ = τc2 − τc1 (the incremental law of ECFOptions' default, with u_p the
    plastic displacement accumulated from the leading edge), the plastic work q = τ·s heating the surfaces (the
    1-D flash temperature of each strip, heat partition by equal surface temperatures), T feeding back into the
    law. The rounds on (u_p, T) are accelerated by Anderson's method."""
    from wheelrail.thermal.flash import flash_temperature

    if law.needs_history:
        raise InputError(f"the exact model takes a third-body law of pressure and temperature; a {law.kind} law "
                         "(frictional energy or speed) is not built on it yet: use --model ecf")  # fmt: skip
    cite("Kalker1990")
    cite("Meierhofer2015")
    law = law.for_contact(water_temperature, "water")
    pb = _Problem.of(grid, opts, state)
    x, y, p = pb.x, pb.y, pb.p
    G, nu = pb.G, pb.nu
    nx, ny = len(x), len(y)
    dxe = pb.dx
    wx, wy = pb.rigid_slip()
    V = float(state.rolling_speed)
    loaded = p > 0

    def layer_of(up, T):
        tc1, tc2, le, lp = (np.broadcast_to(np.asarray(v, float), p.shape) for v in law(p, T))
        d = np.maximum(tc2 - tc1, 1.0)
        ty_ = np.where(loaded, tc2 - d * np.exp(-up / (d * lp)), 0.0)
        return ty_, np.where(loaded, le, 0.0)

    def solve(state_vec, initial):
        up, T = state_vec[: nx * ny].reshape(nx, ny), state_vec[nx * ny :].reshape(nx, ny)
        bound, le = layer_of(up, T)
        lm = float(np.mean(le[loaded])) if loaded.any() else 0.0
        start = pb.start(flexibilities, lm)
        sol = solve_tangential(x, y, bound, wx, wy, G, nu, tolerance=opts.tolerance,
                               max_iterations=opts.max_iterations, layer=le, start=start,
                               initial=initial)  # fmt: skip
        smag = np.hypot(sol.slip_x, sol.slip_y)
        up_new = np.cumsum(smag[::-1], axis=0)[::-1]  # from the leading edge (the largest index) to here
        q = (sol.tau_x * sol.slip_x + sol.tau_y * sol.slip_y) * V / dxe
        T_surf = flash_temperature(q.T[:, ::-1], dxe, float(state.wheel_speed), float(state.vehicle_speed),
                                   entry_temperature)[:, ::-1].T  # fmt: skip
        # the layer follows the surface over the thermal lag time (ECFOptions' default, 6 µs: ℓ = V τ_th), marched
        # from the leading edge with the exponential integrator
        keep = math.exp(-dxe / (V * LAYER_LAG_TIME)) if LAYER_LAG_TIME > 0 else 0.0
        T_new = np.empty_like(T_surf)
        prev = np.full(ny, float(entry_temperature))
        for i in range(nx - 1, -1, -1):
            prev = T_surf[i] + (prev - T_surf[i]) * keep
            T_new[i] = prev
        surface[0] = T_surf
        return sol, np.concatenate((up_new.ravel(), T_new.ravel())), bound

    surface = [None]

    x0 = np.concatenate((np.zeros(nx * ny), np.full(nx * ny, float(entry_temperature))))
    sol, x1, bound = solve(x0, None)
    hist_x, hist_r = [], []
    best = (np.inf, None)
    unsettled = 0
    for rounds in range(LAYER_MAXIT):
        r = x1 - x0
        new_bound, _ = layer_of(x1[: nx * ny].reshape(nx, ny), x1[nx * ny :].reshape(nx, ny))
        gmax = max(float(bound.max()) if bound.size else 1.0, 1.0)
        moved = np.abs(new_bound - bound) / gmax
        dTs = np.abs(r[nx * ny :]).reshape(nx, ny)
        db, dT = float(moved.max()), float(dTs.max())
        if db < LAYER_RTOL and dT < LAYER_TTOL:
            break
        size = db / LAYER_RTOL + dT / LAYER_TTOL
        if size < best[0]:
            best = (size, (sol, x1, bound, surface[0]))
        hist_x.append(x0.copy())
        hist_r.append(r)
        if len(hist_x) > 6:
            hist_x.pop(0)
            hist_r.pop(0)
        nxt = x1
        if len(hist_x) > 1 and rounds % 20 != 19:  # Anderson, restarted as plain rounds every twentieth
            dR = np.array([hist_r[k + 1] - hist_r[k] for k in range(len(hist_r) - 1)]).T
            dX = np.array([hist_x[k + 1] - hist_x[k] for k in range(len(hist_x) - 1)]).T
            gam = np.linalg.lstsq(dR, r, rcond=None)[0]
            nxt = x1 - (dX + dR) @ gam
        else:
            hist_x, hist_r = [], []
            nxt = x0 + 0.5 * r
        nxt[: nx * ny] = np.maximum(nxt[: nx * ny], 0.0)
        x0 = nxt
        sol, x1, bound = solve(x0, (sol.tau_x, sol.tau_y))
    else:
        # not settled: the best round is reported with its unsettled elements counted (as the ECF counts its
        # cells; the curve and the braking run flag the point), never hidden
        sol, x1, bound, surface[0] = best[1]
        unsettled = int(np.count_nonzero(loaded & ((moved > LAYER_RTOL) | (dTs > LAYER_TTOL))))
        unsettled = max(unsettled, 1)
    extra = {
        "plastic_displacement": x1[: nx * ny].reshape(nx, ny).T,
        "yield_stress": bound.T,
        "layer_temperature": x1[nx * ny :].reshape(nx, ny).T,
    }
    # the surface's flash temperature (the layer's lags it)
    return pb.result(sol, temperature=surface[0], unsettled=unsettled, extra=extra)


def exact_parameters(params) -> tuple:
    """The exact theory's parameter choice: an ECF set name, :class:`~wheelrail.parameters.ParameterSet` or
    third-body law (the ECF layer on the exact theory), else a friction law as FASTSIM takes it
    (:func:`~wheelrail.tangential.friction.friction_parameters`)."""
    from wheelrail.parameters import ParameterSet
    from wheelrail.parameters.laws import ThirdBodyLaw
    from wheelrail.tangential.friction import friction_parameters

    if isinstance(params, ThirdBodyLaw):
        return params, {}, None, {}
    if isinstance(params, ParameterSet) or (isinstance(params, str) and not params.lower().endswith(".toml")):
        ps = params if isinstance(params, ParameterSet) else ParameterSet(params, "ecf")
        return ps.law(), {}, ps.name, ps.provenance
    return friction_parameters(params)


def _jit_start():
    from wheelrail.tangential._exact_kernels import exact_start

    return exact_start


def _jit_march():
    from wheelrail.tangential._exact_kernels import exact_march

    return exact_march
