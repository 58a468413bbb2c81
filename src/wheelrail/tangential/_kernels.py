"""Compiled (numba) kernels of FASTSIM and the ECF model. Imported lazily: numba loads only when they are used.

Arrays are laid out strip by strip, cells numbered from the **leading edge** (k = 0 at the front). Scalars travel
in one named record per kernel (:data:`EcfScalars`, :data:`FastsimScalars`); the law codes and coefficient slots
come from :mod:`wheelrail.parameters.layout`, the plastic-branch codes and Newton tolerances from
:mod:`wheelrail.tangential._codes`, the same names the numpy twins use. ``fastmath`` is restricted to flags that
keep NaN and infinity semantics (no ``nnan``/``ninf``) in the cell loop, because its convergence test decides on
them; the arithmetic it calls may use all flags (a NaN it produces still fails the loop's test).
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

import wheelrail.parameters.layout as lay
import wheelrail.tangential._codes as _codes

MPA = 1e6
#: flags of the functions that decide and report convergence (the cell loop): NaN and infinity keep their meaning
_FM = {"reassoc", "contract", "arcp", "nsz", "afn"}
#: the pure arithmetic below them (the laws and the stress updates) may use every flag: a NaN they produce still
#: reaches the cell loop's residual r(T), whose test then fails, so the cell is counted as not converged
_FM_ARITH = True

QUADRATIC = int(lay.LawKind.QUADRATIC)
EXPONENTIAL = int(lay.LawKind.EXPONENTIAL)
FILM = int(lay.LawKind.FILM)
SERIES = int(_codes.PlasticBranch.SERIES)
PAPER = int(_codes.PlasticBranch.PAPER)
INCREMENTAL = int(_codes.PlasticBranch.INCREMENTAL)
P_LOW, P_HIGH, T_LOW, T_HIGH = lay.P_LOW, lay.P_HIGH, lay.T_LOW, lay.T_HIGH
TAU_C1, TAU_C2, LE, LP = lay.TAU_C1, lay.TAU_C2, lay.LE, lay.LP
A1_WET, A2_WET, A1_DRY, A2_DRY = lay.A1_WET, lay.A2_WET, lay.A1_DRY, lay.A2_DRY
THETA_WET, THETA_DRY, T_TRANSITION, DT_TRANSITION, T_REF = (
    lay.THETA_WET,
    lay.THETA_DRY,
    lay.T_TRANSITION,
    lay.DT_TRANSITION,
    lay.T_REF,
)
LE0, LP0, LE_P, LP_P = lay.LE0, lay.LP0, lay.LE_P, lay.LP_P
E_TRANSITION, DE_TRANSITION, V_C, V_REF = lay.E_TRANSITION, lay.DE_TRANSITION, lay.V_C, lay.V_REF
TAU_FLOOR, TAU_RATIO_FLOOR, LP_FLOOR = lay.TAU_FLOOR, lay.TAU_RATIO_FLOOR, lay.LP_FLOOR
#: |z| of the transition/film switch beyond which the far layer's weight e^(−|z|) < 1e-17 is dropped
SWITCH_FAR = 40.0
NEWTON_RTOL, NEWTON_MAXIT = _codes.NEWTON_RTOL, _codes.NEWTON_MAXIT
NEWTON_STEP_RTOL = _codes.NEWTON_STEP_RTOL
SERIES_ATOL, SERIES_MAXIT = _codes.SERIES_ATOL, _codes.SERIES_MAXIT
MEMORY_MAXIT = _codes.MEMORY_MAXIT

#: scalars of the ECF kernel: flexibility L [m/Pa], dissipation kq [-], flash-temperature constant K, entry
#: temperature [°C], rolling speed V [m/s], law code, temperature dependence, plastic-branch code, own-cell
#: weight, temperature tolerance [K], evaluation cap, thermal-lag length ℓ [m], strip width [m], slip-memory
#: length d_c [m] (0: none), lateral flexibility L2 [m/Pa] and whether the bristles move in two dimensions
#: (combined creepage: ``uy`` is then the lateral displacement, the plastic branch incremental)
EcfScalars = namedtuple(
    "EcfScalars", "L kq K T_entry V law temp_dep branch own_weight tol maxit lag dy dc L2 two_d", module=__name__
)
#: scalars of the FASTSIM kernel: creepages ξ, η [-], spin φ [1/m], flexibilities L1–L3 [m/Pa], friction μ0 and
#: falling-law A [-], B [s/m], rolling speed V [m/s], falling friction on/off, strip width [m]
FastsimScalars = namedtuple("FastsimScalars", "xi eta phi L1 L2 L3 mu0 A B V falling dy", module=__name__)


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _quad(c, o, p, T):
    return c[o] + c[o + 1] * p + c[o + 2] * T + c[o + 3] * p * p + c[o + 4] * p * T + c[o + 5] * T * T


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _expo(c, o, p, T):
    return (c[o] + c[o + 1] * p + c[o + 2] * p * p) * math.exp(
        -(c[o + 3] + c[o + 4] * p + c[o + 5] * p * p) * (T - c[o + 6])
    )


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy")
def law_eval(law, c, p_pa, T, E, V):
    """τc1, τc2 [Pa], Le, Lp [m/Pa] of the built-in 3BL laws (see wheelrail.parameters.laws) at pressure p_pa
    [Pa], temperature T [°C], frictional energy per unit area E [J/m²] and rolling speed V [m/s] (the last two
    read by the film law only)."""
    p = min(max(p_pa / MPA, c[P_LOW]), c[P_HIGH])
    T = min(max(T, c[T_LOW]), c[T_HIGH])
    if law == QUADRATIC:
        t1 = _quad(c, TAU_C1, p, T)
        t2 = _quad(c, TAU_C2, p, T)
        le = _quad(c, LE, p, T)
        lp = _quad(c, LP, p, T)
    elif law == EXPONENTIAL:
        t1 = _expo(c, TAU_C1, p, T)
        t2 = _expo(c, TAU_C2, p, T)
        le = _expo(c, LE, p, T)
        lp = _expo(c, LP, p, T)
    else:
        g = 1.0
        if law == FILM:
            z = (E * 1e-3 - c[E_TRANSITION]) / c[DE_TRANSITION]
            if c[V_C] >= 0.0:
                g = (c[V_REF] + c[V_C]) / (3.6 * V + c[V_C])
        else:
            z = (T - c[T_TRANSITION]) / c[DT_TRANSITION]
        dT = max(T - c[T_REF], 0.0)
        # far from the switch one layer has all the weight (below 1e-17 for the other): its exponential only
        s = 1.0
        sw = 0.0
        sd = 1.0
        if z < SWITCH_FAR:
            s = 1.0 / (1.0 + math.exp(-z)) if z > -SWITCH_FAR else 0.0
            sw = g * math.exp(-dT / c[THETA_WET]) if dT > 0.0 else g
        if z > -SWITCH_FAR:
            sd = math.exp(-dT / c[THETA_DRY]) if dT > 0.0 else 1.0
        t1 = p * ((1.0 - s) * c[A1_WET] * sw + s * c[A1_DRY] * sd)
        t2 = p * ((1.0 - s) * c[A2_WET] * sw + s * c[A2_DRY] * sd)
        le = c[LE0] + c[LE_P] * p
        lp = c[LP0] + c[LP_P] * p
    t1 = max(t1 * MPA, TAU_FLOOR)
    t2 = max(t2 * MPA, TAU_RATIO_FLOOR * t1)
    return t1, t2, max(le * 1e-12, 0.0), max(lp * 1e-12, LP_FLOOR)


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy")
def stress(u, L, t1, t2, le, lp, branch):
    """3BL stress of the deformation forms for a bristle displacement u ≥ 0 (elastic up to τc1, then Voce).

    ``SERIES``: u = Lτ + Δu − Lp Δτ ln((τc2 − τ)/Δτ), continuous at τc1; ``PAPER``: wheel/rail neglected in the
    plastic range, u3 ≈ u. Returns (τ, elastic flag).
    """
    u1 = (L + le) * t1
    if u <= u1:
        return u / (L + le), True
    dt = t2 - t1
    du = t1 * le
    if branch == PAPER:
        return t2 - dt * math.exp(-(u - du) / (dt * lp)), False
    # L e^z + Lp z = c with z = ln((τc2 − τ)/Δτ) ≤ 0; start below the root (convex, increasing)
    cc = (L * t2 + du - u) / dt
    z = min(0.0, (cc - L) / lp)
    for _ in range(SERIES_MAXIT):
        ez = math.exp(z)
        dz = (L * ez + lp * z - cc) / (L * ez + lp)
        z -= dz
        if abs(dz) < SERIES_ATOL:
            break
    if z > 0.0:
        z = 0.0
    return t2 - dt * math.exp(z), False


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy")
def stress_incremental(u, up_old, L, t1, t2, le, lp, guess):
    """Incremental 3BL law: elastic predictor τ = (u − u_p)/(L + Le), Voce yield stress
    τ_y(u_p) = τc2 − Δτ exp(−u_p/(Δτ Lp)) with the current parameters, u_p never decreasing.
    ``guess`` is a starting value for u_p (e.g. the last solution of the same cell). Returns (τ, elastic, u_p).
    """
    cl = L + le
    dt = t2 - t1
    a = dt * lp
    ty = t2 - dt * math.exp(-up_old / a)
    ttr = (u - up_old) / cl
    if ttr <= ty:
        return ttr, True, up_old
    # f(x) = (u − x)/cl − τc2 + Δτ e^(−x/a): convex, decreasing; Newton converges monotonically from the left,
    # and from a guess on the right its first step lands on the left
    x = guess if guess > up_old else up_old
    for _ in range(NEWTON_MAXIT):
        e = dt * math.exp(-x / a)
        f = (u - x) / cl - t2 + e
        step = f / (1.0 / cl + e / a)
        x += step
        if abs(step) <= NEWTON_STEP_RTOL * (abs(x) + 1e-9):  # quadratic: the error left is ~step²/(2a)
            break
    return (u - x) / cl, False, x


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy")
def stress_incremental_2d(ux, uy, upx, upy, ub, L1, L2, t1, t2, le, lp, guess):
    """Two-dimensional incremental 3BL law (isotropic Voce yield on |τ|, flow along the stress): elastic
    predictor τ_i = (u_i − u_p,i)/c_i, c = (L1 + Le, L2 + Le); where |τ_tr| exceeds τ_y(ū_p) the stress keeps the
    predictor's direction n (as FASTSIM's tractions do; exact for c_x = c_y), its magnitude τ solves the 1-D law
    along n with the compliance c_n = |(c_x n_x, c_y n_y)|, τ = τ_y(ū_p + c_n(|τ_tr| − τ)), and the plastic
    displacement grows by c_i n_i (|τ_tr| − τ). With u_y = 0 it is :func:`stress_incremental`. ``guess`` a start
    for ū_p. Returns (τx, τy, elastic, u_p,x, u_p,y, ū_p)."""
    cx = L1 + le
    cy = L2 + le
    tx = (ux - upx) / cx
    ty = (uy - upy) / cy
    m = math.sqrt(tx * tx + ty * ty)
    if m <= 0.0:
        return tx, ty, True, upx, upy, ub
    nx_ = tx / m
    ny_ = ty / m
    cn = math.sqrt((cx * nx_) ** 2 + (cy * ny_) ** 2)
    tau, el, ub_new = stress_incremental(ub + cn * m, ub, cn, t1, t2, 0.0, lp, guess)
    if el:
        return tx, ty, True, upx, upy, ub
    d = m - tau
    return tau * nx_, tau * ny_, False, upx + cx * nx_ * d, upy + cy * ny_ * d, ub_new


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _stress_at(Tl, uk, uyk, pk, up_prev, upx_prev, upy_prev, guess, coef, s, E):
    """Stress (x, y), elastic flag and plastic displacements (accumulated ū_p, then x, y) of one cell with the
    layer at temperature Tl."""
    t1, t2, le, lp = law_eval(s.law, coef, pk, Tl, E, s.V)
    if s.two_d:
        tk, tyk, el, upx, upy, upk = stress_incremental_2d(
            uk, uyk, upx_prev, upy_prev, up_prev, s.L, s.L2, t1, t2, le, lp, guess
        )
        return tk, tyk, el, upk, upx, upy
    if s.branch == INCREMENTAL:
        tk, el, upk = stress_incremental(uk, up_prev, s.L, t1, t2, le, lp, guess)
    else:
        tk, el = stress(uk, s.L, t1, t2, le, lp, s.branch)
        upk = up_prev if el else max(up_prev, uk - (s.L + le) * tk)
    return tk, 0.0, el, upk, upk, 0.0


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _cell(Tv, T3, al, uk, uyk, pk, up_prev, upx_prev, upy_prev, guess, h, coef, s, E, th):
    """Stresses, elastic flag, plastic displacements, heat flux and layer temperature of one cell at the surface
    temperature Tv. The layer sees T3 relaxed by the thermal lag (weight ``al``); with a slip memory
    (``s.dc`` > 0) it sees instead θ = b θ_prev + (1 − b) T_lagged, b = e^(−Δū_p/d_c): its state follows the
    surface only as it slips (Δū_p the cell's own plastic slip, solved by substitution from ``guess``). The heat
    flux is kq τ·Δu_p V/Δx (= kq |τ| Δū_p V/Δx for flow along the stress)."""
    if not s.temp_dep:
        Tl = s.T_entry
        tk, tyk, el, upk, upx, upy = _stress_at(Tl, uk, uyk, pk, up_prev, upx_prev, upy_prev, guess, coef, s, E)
    else:
        Tl = al * T3 + (1.0 - al) * Tv
        if s.dc > 0.0:
            x = guess
            Tm = Tl
            for _ in range(MEMORY_MAXIT):
                b = math.exp(-max(x - up_prev, 0.0) / s.dc)
                Tm = b * th + (1.0 - b) * Tl
                tk, tyk, el, upk, upx, upy = _stress_at(Tm, uk, uyk, pk, up_prev, upx_prev, upy_prev, x, coef, s, E)
                done = abs(upk - x) <= NEWTON_RTOL * (abs(upk) + 1e-9)
                x = upk
                if done:
                    break
            Tl = Tm
        else:
            tk, tyk, el, upk, upx, upy = _stress_at(Tl, uk, uyk, pk, up_prev, upx_prev, upy_prev, guess, coef, s, E)
    work = tk * (upx - upx_prev) + tyk * (upy - upy_prev) if s.two_d else tk * (upk - up_prev)
    return tk, tyk, el, upk, upx, upy, s.kq * work * s.V / h, Tl


@njit(cache=True, fastmath=_FM, error_model="numpy")
def ecf_kernel(u, uy, p, dx, coef, s):
    """Steady/transient ECF with flash temperature, marching from the leading edge.

    In each cell the temperature solves T = base + K w_own q(T) (base: heat of the cells ahead). The lowest root
    of r(T) = base + K w_own q(T) − T above T = base (where r ≥ 0) is approached from below by secant-accelerated
    fixed-point steps (``climb``), then refined by the Illinois false-position method once bracketed. The layer
    sees T3 with dT3/ds = (T − T3)/ℓ (ℓ = ``s.lag``; 0: T3 = T). E, the frictional energy per unit area the
    surface has received ahead of a cell (Σ q Δx / V), feeds the film law; with ``s.dc`` > 0 the layer's
    temperature θ carries a slip memory from cell to cell (see :func:`_cell`).

    Parameters: u, p bristle displacement [m] (≥ 0 unless ``s.two_d``) and pressure [Pa], shape (ny, nx); uy the
    lateral displacement [m] (read only if ``s.two_d``; any array otherwise); dx cell length per strip [m]; coef
    the law's coefficient vector; s an :data:`EcfScalars`. Returns (τ, τ_y, T, ū_p (u_p in 1-D), q, elastic,
    evaluations, number of cells whose fixed point did not reach ``s.tol`` [K] within ``s.maxit`` evaluations, the
    forces Σ τ ΔA and Σ τ_y ΔA [N], the dissipated power Σ q ΔA [W], E at each cell [J/m²]).
    """
    ny, nx = u.shape
    tau = np.zeros((ny, nx))
    tauy = np.zeros((ny, nx))
    T = np.full((ny, nx), s.T_entry)
    up = np.zeros((ny, nx))
    q = np.zeros((ny, nx))
    elastic = np.ones((ny, nx), dtype=np.bool_)
    iters = np.zeros((ny, nx), dtype=np.int64)
    energy = np.zeros((ny, nx))
    nonconv = 0
    force = 0.0
    force_y = 0.0
    power = 0.0
    w = np.empty(nx)
    for j in range(ny):
        h = dx[j]
        if h <= 0.0:
            continue
        area = h * s.dy
        sq = math.sqrt(h)
        for d in range(1, nx):
            w[d] = sq * (math.sqrt(d + 0.5) - math.sqrt(d - 0.5))
        c_own = s.K * s.own_weight * math.sqrt(0.5 * h)
        up_prev = 0.0
        upx_prev = 0.0
        upy_prev = 0.0
        dup_prev = 0.0
        al = math.exp(-h / s.lag) if s.lag > 0.0 else 0.0
        T3 = s.T_entry
        E = 0.0
        th = s.T_entry
        for k in range(nx):
            acc = 0.0
            for i in range(k):
                acc += q[j, i] * w[k - i]
            base = s.T_entry + s.K * acc
            pk = p[j, k]
            energy[j, k] = E
            if pk <= 0.0:
                T[j, k] = base
                T3 = al * T3 + (1.0 - al) * base
                up[j, k] = up_prev
                continue
            uk = u[j, k]
            uyk = uy[j, k] if s.two_d else 0.0
            guess = up_prev + dup_prev  # Newton's start for u_p, then the last solution of this cell
            # one evaluation per pass; ``phase`` 0: at base, 1: climbing from the cold side, 2: Illinois
            Tt = base
            phase = 0
            nev = 0
            side = 0
            a = base
            ra = 0.0
            Tb = base
            rb = 0.0
            converged = False
            while True:
                tk, tyk, el, upk, upx, upy, qk, Tl = _cell(
                    Tt, T3, al, uk, uyk, pk, up_prev, upx_prev, upy_prev, guess, h, coef, s, E, th
                )
                guess = upk
                nev += 1
                r = base + c_own * qk - Tt
                if phase == 0:
                    ra = r
                    rb = r
                    if r < s.tol or not s.temp_dep:
                        converged = True
                        break
                    phase = 1
                    Tt = base + r
                    continue
                if phase == 1:
                    if r >= s.tol:  # still below the root: secant-accelerated fixed-point step
                        slope = (r - ra) / (Tt - a) if Tt != a else 0.0
                        step = r
                        if slope < 0.0:
                            step = min(max(-r / slope, r), 10.0 * r)
                        a = Tt
                        ra = r
                        Tb = Tt
                        rb = r
                        if nev >= s.maxit:
                            break
                        Tt = Tt + step
                        continue
                    Tb = Tt
                    rb = r
                    phase = 2
                else:
                    if r * rb < 0.0:
                        a = Tb
                        ra = rb
                        side = 0
                    else:
                        side += 1
                        if side > 1:
                            ra *= 0.5
                    Tb = Tt
                    rb = r
                if abs(rb) < s.tol:
                    converged = True
                    break
                if nev >= s.maxit:
                    break
                Tt = Tb - rb * (Tb - a) / (rb - ra)
            if not converged:
                nonconv += 1
            tau[j, k] = tk
            tauy[j, k] = tyk
            T[j, k] = Tb + rb
            T3 = al * T3 + (1.0 - al) * (Tb + rb)
            up[j, k] = upk
            q[j, k] = qk
            elastic[j, k] = el
            iters[j, k] = nev
            dup_prev = upk - up_prev
            up_prev = upk
            upx_prev = upx
            upy_prev = upy
            th = Tl
            E += qk * h / s.V
            force += tk * area
            force_y += tyk * area
            power += qk * area
    return tau, tauy, T, up, q, elastic, iters, nonconv, force, force_y, power, energy


@njit(cache=True, fastmath=_FM, error_model="numpy")
def fastsim_kernel(x, xlead, y, dx, p, s):
    """Kalker's FASTSIM on strips, cells from the leading edge. Tractions in the direction of the creepages.

    x: cell centres (ny, nx) from the front; p: traction bound pressure; s a :data:`FastsimScalars`: friction μ0
    (constant) or μ(w) = μ0[(1 − A) e^(−B w) + A] with the local slip speed w (falling). Returns tractions px, py
    [Pa], the slip velocity components sx, sy [m/s] and the integrals F_x, F_y [N], M_z [N m] and the frictional
    power Σ (px sx + py sy) ΔA [W].
    """
    ny, nx = x.shape
    px = np.zeros((ny, nx))
    py = np.zeros((ny, nx))
    sx = np.zeros((ny, nx))
    sy = np.zeros((ny, nx))
    fx = 0.0
    fy = 0.0
    mz = 0.0
    power = 0.0
    L1, L2, L3 = s.L1, s.L2, s.L3
    for j in range(ny):
        h = dx[j]
        area = h * s.dy
        tx = 0.0
        ty = 0.0
        xprev = xlead[j]
        for k in range(nx):
            d = xlead[j] - x[j, 0] if k == 0 else h
            xm = 0.5 * (xprev + x[j, k])
            xprev = x[j, k]
            if h <= 0.0 or p[j, k] <= 0.0:
                tx = 0.0
                ty = 0.0
                continue
            tx += d * (s.xi / L1 - s.phi * y[j] / L3)
            ty += d * (s.eta / L2 + s.phi * xm / L3)
            mag = math.sqrt(tx * tx + ty * ty)
            g = s.mu0 * p[j, k]
            if mag > g:
                ex = tx / mag
                ey = ty / mag
                leff = math.sqrt((L1 * ex) ** 2 + (L2 * ey) ** 2)
                if s.falling:
                    lo = s.mu0 * s.A * p[j, k]
                    hi = g
                    for _ in range(50):
                        mid = 0.5 * (lo + hi)
                        wv = s.V * leff * (mag - mid) / d
                        hm = mid - s.mu0 * ((1.0 - s.A) * math.exp(-s.B * wv) + s.A) * p[j, k]
                        if hm > 0.0:
                            hi = mid
                        else:
                            lo = mid
                        if hi - lo < 1e-10 * g:
                            break
                    g = 0.5 * (lo + hi)
                nx_ = g * ex
                ny_ = g * ey
                sx[j, k] = s.V * L1 * (tx - nx_) / d
                sy[j, k] = s.V * L2 * (ty - ny_) / d
                tx = nx_
                ty = ny_
            px[j, k] = tx
            py[j, k] = ty
            fx += tx * area
            fy += ty * area
            mz += (x[j, k] * ty - y[j] * tx) * area
            power += (tx * sx[j, k] + ty * sy[j, k]) * area
    return px, py, sx, sy, fx, fy, mz, power
