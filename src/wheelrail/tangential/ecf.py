"""The Extended Creep Force (ECF) model: elastic wheel and rail in series with an elasto-plastic third-body layer
whose strength depends on pressure and temperature, with flash temperature (reference paper §2.2).

Each strip of the contact patch is a row of bristles entering at the leading edge. A bristle's total
displacement u is kinematic (Eqs. 9–11); wheel and rail (flexibility L, Kalker) and the 3BL (Le) act as springs in
series: τ = u/(L + Le) up to τc1, then Voce hardening towards τc2 (Eqs. 12–15). The plastic 3BL work heats the
surfaces (Eq. 16, kq), split between wheel and rail (Eqs. 17, α), and the 1-D flash temperature (Eqs. 18–19)
feeds back into τc1, τc2, Le, Lp (Eqs. 6–7). Temperature and stress are iterated to a fixed point cell by cell,
marching from the leading edge (spec ecf §11). Non-convergence is counted and reported.

References
----------
.. [1] A. Meierhofer, *A new wheel–rail creep force model based on elasto-plastic third body layers*, PhD thesis,
   TU Graz, 2015.
.. [2] The reference paper, §2.2; equations reconstructed in ``shared/model/ecf-and-temperature.md`` §§5–12.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from wheelrail.citations import cite
from wheelrail.errors import InputError
from wheelrail.materials import STEEL, Material
from wheelrail.thermal.flash import kernel_constant, kernel_weights

__all__ = ["ECFOptions", "ECFResult", "ecf", "steady_displacement", "PLASTIC_BRANCHES"]

PLASTIC_BRANCHES = {"incremental": 2, "series": 0, "paper": 1}


@dataclass(frozen=True)
class ECFOptions:
    """Numerical and modelling options of the ECF solver.

    Parameters
    ----------
    plastic_branch : {"incremental", "series", "paper"}
        ``"incremental"`` (default): incremental plasticity with the plastic displacement u_p as state (spec ecf
        §7.4): elastic predictor τ = (u − u_p)/(L + Le), Voce yield stress τ_y = τc2 − Δτ exp(−u_p/(Δτ Lp)) at the
        current p and T, u_p never decreasing. It stays consistent when the temperature falls along a strip
        (the layer re-hardens and unloads elastically) and converges under grid refinement.
        ``"series"``: the deformation (total-displacement) Voce form b of spec §7.2, u3 = u − Lτ, continuous at
        τc1; path-independent, so a strength that recovers along the strip is not unloaded elastically.
        ``"paper"``: the deformation form with wheel and rail neglected in the plastic range (u3 ≈ u), as the
        reference paper's text says; the stress jumps at τc1.
    temperature_dependence : bool
        Evaluate τc1, τc2, Le, Lp at the local temperature (default) or at the start temperature (pressure only,
        the paper's Fig. 11). The temperature is computed either way.
    heat_partition : {"speed", "effusivity", "half"}
        See :func:`wheelrail.thermal.heat_partition`.
    dissipation : float
        kq, the fraction of plastic work turned into heat (paper: ≈ 1). [-]
    own_weight : float
        Weight of a cell's own heat in the kernel (1 exact; 2 is CONTACT's). [-]
    tolerance : float
        Temperature tolerance of the cell fixed point. [K]
    max_iterations : int
        Cap on the evaluations per cell. [-]
    thermal_lag_time : float
        Relaxation time τ_th of the layer temperature behind the surface flash temperature: the 3BL law sees
        T3 with dT3/dt = (T − T3)/τ_th along the bristle path, i.e. over the length ℓ = V τ_th (a thin layer of
        thickness h3 and diffusivity κ3 needs about h3²/κ3 to follow the surface). 0 gives T3 = T, the paper's
        literal model, which is ill-posed when the strength softens strongly with T (plastic bursts on the
        scale of the grid; see docs/tangential.md). [s]
    engine : {"numba", "numpy"}
        Compiled kernel (default) or the pure-numpy reference implementation.
    """

    plastic_branch: str = "incremental"
    temperature_dependence: bool = True
    heat_partition: str = "speed"
    dissipation: float = 1.0
    own_weight: float = 1.0
    tolerance: float = 1e-2
    max_iterations: int = 100
    thermal_lag_time: float = 6e-6
    engine: str = "numba"

    def __post_init__(self):
        if self.plastic_branch not in PLASTIC_BRANCHES:
            raise InputError(f"unknown plastic_branch {self.plastic_branch!r}; valid: {', '.join(PLASTIC_BRANCHES)}")
        if self.engine not in ("numba", "numpy"):
            raise InputError(f"unknown engine {self.engine!r}; valid: numba, numpy")
        if not 0.0 <= self.dissipation <= 1.0:
            raise InputError(f"dissipation kq={self.dissipation!r} must lie in [0, 1]")
        if not (isinstance(self.max_iterations, int) and self.max_iterations >= 1):
            raise InputError("max_iterations must be a whole number ≥ 1")
        if not self.tolerance > 0:
            raise InputError("tolerance must be positive [K]")
        if not (self.thermal_lag_time >= 0 and math.isfinite(self.thermal_lag_time)):
            raise InputError("thermal_lag_time must be finite and ≥ 0 [s]")


@dataclass(frozen=True)
class ECFResult:
    """Result of one ECF evaluation (SI; maps in grid order, shape (ny, nx)).

    Attributes
    ----------
    force : float
        Longitudinal creep force F_x, with the sign of the sliding velocity v0 − vw. [N]
    mu : float
        Adhesion coefficient F_x / N (N = Σ p ΔA of the grid). [-]
    tau, temperature, plastic_displacement, heat_flux : ndarray
        τ [Pa], T [°C], u_p [m], q [W/m²] per cell.
    elastic : ndarray of bool
        Cells in the elastic range of the 3BL (τ ≤ τc1).
    iterations : ndarray of int
        Fixed-point iterations per cell.
    n_unconverged : int
        Cells whose fixed point did not converge.
    """

    force: float
    mu: float
    normal_load: float
    tau: np.ndarray
    temperature: np.ndarray
    plastic_displacement: np.ndarray
    heat_flux: np.ndarray
    elastic: np.ndarray
    iterations: np.ndarray
    n_unconverged: int
    sliding_speed: float
    grid: object = field(repr=False, default=None)

    @property
    def converged(self) -> bool:
        """All cells converged."""
        return self.n_unconverged == 0

    @property
    def tau_max(self) -> float:
        """Largest |τ|. [Pa]"""
        return float(np.max(np.abs(self.tau))) if self.tau.size else 0.0

    @property
    def temperature_max(self) -> float:
        """Largest temperature. [°C]"""
        return float(np.max(self.temperature)) if self.temperature.size else math.nan

    @property
    def plastic_fraction(self) -> float:
        """Area fraction of loaded cells in the plastic range. [-]"""
        area = self.grid.area if self.grid is not None else np.ones_like(self.tau)
        loaded = self.grid.pressure > 0 if self.grid is not None else np.ones(self.tau.shape, bool)
        tot = float(np.sum(area * loaded))
        return float(np.sum(area * (loaded & ~self.elastic)) / tot) if tot > 0 else 0.0

    @property
    def dissipated_power(self) -> float:
        """Σ q ΔA, the frictional power turned into heat. [W]"""
        return float(np.sum(self.heat_flux * self.grid.area)) if self.grid is not None else math.nan


def steady_displacement(grid, creepage_rolling: float) -> np.ndarray:
    """Bristle displacement of a steady passage, u = ξ_V (x_lead − x), grid order. [m]

    Parameters
    ----------
    grid : ContactGrid
    creepage_rolling : float
        Sliding speed over rolling speed, ξ_V = (v0 − vw)/V with V = (v0 + vw)/2. [-]
    """
    return creepage_rolling * grid.distance_from_leading_edge


def _check_speed(name, v):
    if not (isinstance(v, (int, float, np.floating)) and math.isfinite(v) and v > 0):
        raise InputError(f"{name}={v!r} must be a finite positive speed [m/s]")


def ecf(
    grid,
    flexibility: float,
    law,
    vehicle_speed: float,
    wheel_speed: float,
    start_temperature: float = 25.0,
    displacement=None,
    options: ECFOptions | None = None,
    wheel: Material = STEEL,
    rail: Material = STEEL,
) -> ECFResult:
    """Evaluate the ECF model with flash temperature on one contact patch.

    Parameters
    ----------
    grid : wheelrail.normal.ContactGrid
        Strip-adapted grid with pressure (from ``patch.grid(nx, ny)``).
    flexibility : float
        Wheel + rail flexibility L (FASTSIM L1 of the equivalent ellipse, Eq. 21). [m/Pa]
    law : wheelrail.parameters.laws.ThirdBodyLaw or callable
        τc1, τc2, Le, Lp as functions of (p [Pa], T [°C]); a plain callable runs on the numpy engine.
    vehicle_speed : float
        v0, speed of the rail surface relative to the contact. [m/s]
    wheel_speed : float
        vw, circumferential speed of the wheel. Braking: vw < v0. [m/s]
    start_temperature : float
        Temperature of both surfaces entering the contact. [°C]
    displacement : ndarray, optional
        Bristle displacements (grid order) for transient use; default the steady passage. [m]
    options : ECFOptions, optional
    wheel, rail : Material

    Returns
    -------
    ECFResult

    Notes
    -----
    Elastic: τ = u/(L + Le) while τ ≤ τc1. Plastic (``series``): u = Lτ + Δu − Lp Δτ ln((τc2 − τ)/Δτ) with
    Δu = τc1 Le, Δτ = τc2 − τc1 (Voce, spec §7.2 form b). Heat: q = kq τ Δu_p V/Δx with u_p non-decreasing
    along the strip. Temperature: T = T_start + K Σ_j q_j [√(s − s_{j−1}) − √(s − s_j)],
    K = 2/(√π(β_w√v_w + β_r√v_0)) (spec §10.3).
    """
    cite("Meierhofer2015", "ReferencePaper", "ErtzKnothe2002")
    opts = options or ECFOptions()
    _check_speed("vehicle_speed", vehicle_speed)
    _check_speed("wheel_speed", wheel_speed)
    if not (flexibility > 0 and math.isfinite(flexibility)):
        raise InputError(f"flexibility L={flexibility!r} must be positive [m/Pa]")
    if not math.isfinite(start_temperature):
        raise InputError("start_temperature must be finite [°C]")
    v0, vw = float(vehicle_speed), float(wheel_speed)
    w = v0 - vw
    V = 0.5 * (v0 + vw)
    sign = 1.0 if w >= 0 else -1.0
    if displacement is None:
        u = steady_displacement(grid, abs(w) / V)
    else:
        u = np.abs(np.asarray(displacement, float))
        if u.shape != grid.shape:
            raise InputError(f"displacement has shape {u.shape}, the grid {grid.shape}")
    K = kernel_constant(vw, v0, wheel, rail, opts.heat_partition)
    # kernel order: leading edge first
    uf = np.ascontiguousarray(u[:, ::-1])
    pf = grid.pressure_from_leading_edge
    engine = opts.engine
    has_spec = hasattr(law, "kernel_spec")
    if not has_spec:
        engine = "numpy"
    if engine == "numba":
        from wheelrail.tangential._kernels import ecf_kernel

        law_id, coef = law.kernel_spec()
        shape = uf.shape
        tau, T, up, q = (np.empty(shape) for _ in range(4))
        el = np.empty(shape, dtype=np.bool_)
        its = np.empty(shape, dtype=np.int64)
        nonconv = ecf_kernel(
            uf,
            pf,
            np.ascontiguousarray(grid.dx, float),
            float(flexibility),
            float(opts.dissipation),
            K,
            float(start_temperature),
            V,
            law_id,
            coef,
            bool(opts.temperature_dependence),
            float(start_temperature),
            PLASTIC_BRANCHES[opts.plastic_branch],
            float(opts.own_weight),
            float(opts.tolerance),
            int(opts.max_iterations),
            V * float(opts.thermal_lag_time),
            tau,
            T,
            up,
            q,
            el,
            its,
        )
    else:
        tau, T, up, q, el, its, nonconv = _ecf_numpy(
            uf, pf, grid.dx, float(flexibility), opts, K, float(start_temperature), V, law
        )
    back = (slice(None), slice(None, None, -1))
    tau, T, up, q, el, its = (a[back] for a in (tau, T, up, q, el, its))
    load = grid.load
    force = sign * float(np.sum(tau * grid.area))
    return ECFResult(
        force=force,
        mu=force / load if load > 0 else 0.0,
        normal_load=load,
        tau=sign * tau,
        temperature=T,
        plastic_displacement=up,
        heat_flux=q,
        elastic=el,
        iterations=its,
        n_unconverged=int(nonconv),
        sliding_speed=w,
        grid=grid,
    )


# ------------------------------------------------------------------------------------------ numpy reference
def _stress_numpy(u, L, t1, t2, le, lp, branch):
    u1 = (L + le) * t1
    elastic = u <= u1
    tau = u / (L + le)
    dt = t2 - t1
    du = t1 * le
    if branch == "paper":
        tp = t2 - dt * np.exp(-(u - du) / (dt * lp))
    else:
        cc = (L * t2 + du - u) / dt
        z = np.minimum(0.0, (cc - L) / lp)
        for _ in range(60):
            ez = np.exp(z)
            dz = (L * ez + lp * z - cc) / (L * ez + lp)
            z = z - dz
            if np.all(np.abs(dz) < 1e-13):
                break
        tp = t2 - dt * np.exp(np.minimum(z, 0.0))
    return np.where(elastic, tau, tp), elastic


def _stress_incremental_numpy(u, up_old, L, t1, t2, le, lp):
    cl = L + le
    dt = t2 - t1
    a = dt * lp
    ty = t2 - dt * np.exp(-up_old / a)
    ttr = (u - up_old) / cl
    elastic = ttr <= ty
    x = up_old.copy()
    for _ in range(80):
        e = dt * np.exp(-x / a)
        f = (u - x) / cl - t2 + e
        step = f / (1.0 / cl + e / a)
        x = np.where(elastic, x, x + step)
        if np.all(np.abs(np.where(elastic, 0.0, step)) <= 1e-12 * (np.abs(x) + 1e-9)):
            break
    return np.where(elastic, ttr, (u - x) / cl), elastic, np.where(elastic, up_old, x)


def _ecf_numpy(u, p, dx, L, opts, K, T_start, V, law):
    """Pure-numpy reference: the kernel's algorithm vectorised over strips, marching along them."""
    ny, nx = u.shape
    dx = np.asarray(dx, float)
    h = np.where(dx > 0, dx, 1.0)
    W = kernel_weights(nx, 1.0, 1.0)
    sq = np.sqrt(h)
    tau, T, up, q = (np.zeros((ny, nx)) for _ in range(4))
    el = np.ones((ny, nx), bool)
    its = np.zeros((ny, nx), np.int64)
    nonconv = 0
    up_prev = np.zeros(ny)
    c_own = K * opts.own_weight * np.sqrt(0.5 * h)
    tol, maxit = opts.tolerance, opts.max_iterations
    branch = opts.plastic_branch
    lag = V * opts.thermal_lag_time
    al = np.exp(-h / lag) if lag > 0 else np.zeros(ny)
    T3 = np.full(ny, float(T_start))

    def state(Tv, uk, pk):
        Tl = al * T3 + (1 - al) * Tv if opts.temperature_dependence else np.full(ny, T_start)
        t1, t2, le, lp = (np.broadcast_to(np.asarray(a, float), (ny,)) for a in law(pk, Tl))
        if branch == "incremental":
            tk, ek, upk = _stress_incremental_numpy(uk, up_prev, L, t1, t2, le, lp)
        else:
            tk, ek = _stress_numpy(uk, L, t1, t2, le, lp, branch)
            upk = np.where(ek, up_prev, np.maximum(up_prev, uk - (L + le) * tk))
        qk = opts.dissipation * tk * (upk - up_prev) * V / h
        return tk, ek, upk, qk

    for k in range(nx):
        s = (q[:, :k] @ W[k, :k]) * sq if k else np.zeros(ny)
        base = T_start + K * s
        uk, pk = u[:, k], p[:, k]
        active = (pk > 0) & (dx > 0)
        tk, ek, upk, qk = state(base, uk, pk)
        a = base.copy()
        ra = c_own * qk
        b, rb = base.copy(), ra.copy()
        nev = np.ones(ny, np.int64)
        done = ~active | (ra < tol) | (not opts.temperature_dependence)
        b = np.where(done, b, base + ra)

        def evaluate(mask, Tv, uk=uk, pk=pk, base=base):
            nonlocal tk, ek, upk, qk
            t2_, e2_, u2_, q2_ = state(Tv, uk, pk)
            tk, ek = np.where(mask, t2_, tk), np.where(mask, e2_, ek)
            upk, qk = np.where(mask, u2_, upk), np.where(mask, q2_, qk)
            return base + c_own * q2_ - Tv

        live = ~done
        if np.any(live):
            rb = np.where(live, evaluate(live, b), rb)
            nev += live
            expand = live & (rb >= tol)
            while np.any(expand & (nev < maxit)):
                ex = expand & (nev < maxit)
                with np.errstate(divide="ignore", invalid="ignore"):
                    slope = (rb - ra) / (b - a)
                    step = np.where(slope < 0, np.minimum(np.maximum(-rb / slope, rb), 10.0 * rb), rb)
                a, ra = np.where(ex, b, a), np.where(ex, rb, ra)
                b = np.where(ex, b + step, b)
                rb = np.where(ex, evaluate(ex, b), rb)
                nev += ex
                expand = ex & (rb >= tol)
            conv = np.abs(rb) < tol
            side = np.zeros(ny, np.int64)
            todo = live & ~conv & (nev < maxit)
            while np.any(todo):
                with np.errstate(divide="ignore", invalid="ignore"):
                    c = b - rb * (b - a) / (rb - ra)
                rc = evaluate(todo, np.where(todo, c, b))
                flip = todo & (rc * rb < 0)
                keep = todo & ~flip
                side = np.where(flip, 0, np.where(keep, side + 1, side))
                a, ra = np.where(flip, b, a), np.where(flip, rb, np.where(keep & (side > 1), 0.5 * ra, ra))
                b, rb = np.where(todo, c, b), np.where(todo, rc, rb)
                nev += todo
                conv = np.abs(rb) < tol
                todo = todo & ~conv & (nev < maxit)
            done = done | conv
        nonconv += int(np.sum(active & ~done))
        tau[:, k] = np.where(active, tk, 0.0)
        T[:, k] = np.where(active, b + rb, base)
        up[:, k] = np.where(active, upk, up_prev)
        q[:, k] = np.where(active, qk, 0.0)
        el[:, k] = np.where(active, ek, True)
        its[:, k] = np.where(active, nev, 0)
        up_prev = up[:, k]
        T3 = al * T3 + (1 - al) * T[:, k]
    return tau, T, up, q, el, its, nonconv
