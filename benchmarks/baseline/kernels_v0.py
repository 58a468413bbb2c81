"""BASELINE for the benchmarks: the compiled kernels as they were when issue 14 was filed (wheelrail commit c905e49,
src/wheelrail/tangential/_kernels.py), kept unchanged so that `make bench` can time the current kernel against the
previous one in the same run. Not used by the package. Its FASTSIM kernel and scalars, which the benchmarks do not
need, are left out; the ECF kernel below is the old one line for line.

Compiled (numba) kernels of FASTSIM and the ECF model. Imported lazily: numba loads only when they are used.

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
TAU_FLOOR, TAU_RATIO_FLOOR, LP_FLOOR = lay.TAU_FLOOR, lay.TAU_RATIO_FLOOR, lay.LP_FLOOR
NEWTON_RTOL, NEWTON_MAXIT = _codes.NEWTON_RTOL, _codes.NEWTON_MAXIT
SERIES_ATOL, SERIES_MAXIT = _codes.SERIES_ATOL, _codes.SERIES_MAXIT

#: scalars of the ECF kernel: flexibility L [m/Pa], dissipation kq [-], flash-temperature constant K, entry
#: temperature [°C], rolling speed V [m/s], law code, temperature dependence, plastic-branch code, own-cell
#: weight, temperature tolerance [K], evaluation cap, thermal-lag length ℓ [m], strip width [m]
EcfScalars = namedtuple(
    "EcfScalars", "L kq K T_entry V law temp_dep branch own_weight tol maxit lag dy", module=__name__
)


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _quad(c, o, p, T):
    return c[o] + c[o + 1] * p + c[o + 2] * T + c[o + 3] * p * p + c[o + 4] * p * T + c[o + 5] * T * T


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _expo(c, o, p, T):
    return (c[o] + c[o + 1] * p + c[o + 2] * p * p) * math.exp(
        -(c[o + 3] + c[o + 4] * p + c[o + 5] * p * p) * (T - c[o + 6])
    )


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy")
def law_eval(law, c, p_pa, T):
    """τc1, τc2 [Pa], Le, Lp [m/Pa] of the built-in 3BL laws (see wheelrail.parameters.laws)."""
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
        s = 1.0 / (1.0 + math.exp(-(T - c[T_TRANSITION]) / c[DT_TRANSITION]))
        dT = max(T - c[T_REF], 0.0)
        sw = math.exp(-dT / c[THETA_WET])
        sd = math.exp(-dT / c[THETA_DRY])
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
        if abs(step) <= NEWTON_RTOL * (abs(x) + 1e-9):
            break
    return (u - x) / cl, False, x


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy")
def _cell(Tv, T3, al, uk, pk, up_prev, guess, h, coef, s):
    """Stress, elastic flag, plastic displacement and heat flux of one cell at the surface temperature Tv."""
    Tl = al * T3 + (1.0 - al) * Tv if s.temp_dep else s.T_entry
    t1, t2, le, lp = law_eval(s.law, coef, pk, Tl)
    if s.branch == INCREMENTAL:
        tk, el, upk = stress_incremental(uk, up_prev, s.L, t1, t2, le, lp, guess)
    else:
        tk, el = stress(uk, s.L, t1, t2, le, lp, s.branch)
        upk = up_prev if el else max(up_prev, uk - (s.L + le) * tk)
    return tk, el, upk, s.kq * tk * (upk - up_prev) * s.V / h


@njit(cache=True, fastmath=_FM, error_model="numpy")
def ecf_kernel(u, p, dx, coef, s):
    """Steady/transient ECF with flash temperature, marching from the leading edge.

    In each cell the temperature solves T = base + K w_own q(T) (base: heat of the cells ahead). The lowest root
    of r(T) = base + K w_own q(T) − T above T = base (where r ≥ 0) is approached from below by secant-accelerated
    fixed-point steps (``climb``), then refined by the Illinois false-position method once bracketed. The layer
    sees T3 with dT3/ds = (T − T3)/ℓ (ℓ = ``s.lag``; 0: T3 = T).

    Parameters: u, p bristle displacement [m] (≥ 0) and pressure [Pa], shape (ny, nx); dx cell length per strip
    [m]; coef the law's coefficient vector; s an :data:`EcfScalars`. Returns (τ, T, u_p, q, elastic, evaluations,
    number of cells whose fixed point did not reach ``s.tol`` [K] within ``s.maxit`` evaluations, the force Σ τ ΔA
    [N], the dissipated power Σ q ΔA [W]).
    """
    ny, nx = u.shape
    tau = np.zeros((ny, nx))
    T = np.full((ny, nx), s.T_entry)
    up = np.zeros((ny, nx))
    q = np.zeros((ny, nx))
    elastic = np.ones((ny, nx), dtype=np.bool_)
    iters = np.zeros((ny, nx), dtype=np.int64)
    nonconv = 0
    force = 0.0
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
        dup_prev = 0.0
        al = math.exp(-h / s.lag) if s.lag > 0.0 else 0.0
        T3 = s.T_entry
        for k in range(nx):
            acc = 0.0
            for i in range(k):
                acc += q[j, i] * w[k - i]
            base = s.T_entry + s.K * acc
            pk = p[j, k]
            if pk <= 0.0:
                T[j, k] = base
                T3 = al * T3 + (1.0 - al) * base
                up[j, k] = up_prev
                continue
            uk = u[j, k]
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
                tk, el, upk, qk = _cell(Tt, T3, al, uk, pk, up_prev, guess, h, coef, s)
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
            T[j, k] = Tb + rb
            T3 = al * T3 + (1.0 - al) * (Tb + rb)
            up[j, k] = upk
            q[j, k] = qk
            elastic[j, k] = el
            iters[j, k] = nev
            dup_prev = upk - up_prev
            up_prev = upk
            force += tk * area
            power += qk * area
    return tau, T, up, q, elastic, iters, nonconv, force, power
