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

import numpy as np
from numba import njit, prange

import wheelrail.lubrication as _lub
import wheelrail.parameters.layout as lay
import wheelrail.tangential._codes as _codes
from wheelrail.tangential._scalars import (  # noqa: F401 (re-exported: the kernels' records)
    ECF_SCALAR_TYPES,
    FASTSIM_SCALAR_TYPES,
    STAT_MAX_EVALS,
    STAT_SLIP_AREA,
    STAT_T_MAX,
    STAT_TAU_MAX,
    STATS,
    SUMS,
    EcfScalars,
    FastsimScalars,
)

MPA = 1e6
#: flags of the functions that decide and report convergence (the cell loop): NaN and infinity keep their meaning
_FM = {"reassoc", "contract", "arcp", "nsz", "afn"}
#: the pure arithmetic below them (the laws and the stress updates) may use every flag: a NaN they produce still
#: reaches the cell loop's residual r(T), whose test then fails, so the cell is counted as not converged
_FM_ARITH = True

QUADRATIC = int(lay.LawKind.QUADRATIC)
EXPONENTIAL = int(lay.LawKind.EXPONENTIAL)
FILM = int(lay.LawKind.FILM)
MIXED = int(lay.LawKind.MIXED)
MU_B, THETA_B, GAMMA_L, R1, FILM_C, FILM_N = lay.MU_B, lay.THETA_B, lay.GAMMA_L, lay.R1, lay.FILM_C, lay.FILM_N
SIGMA, VISC_FACTOR, SHARE, GT_KE, SHEAR_M, ASP_HEAT = (
    lay.SIGMA,
    lay.VISC_FACTOR,
    lay.SHARE,
    lay.GT_KE,
    lay.SHEAR_M,
    lay.ASP_HEAT,
)
SHARE_GAUSSIAN = lay.SHARE_GAUSSIAN
#: water's Vogel constants and the temperatures the form is used between (wheelrail.lubrication)
VOGEL_A, VOGEL_B, VOGEL_C = _lub.VOGEL_A, _lub.VOGEL_B, _lub.VOGEL_C
VISC_T_LOW, VISC_T_HIGH = _lub.VISCOSITY_T_RANGE
#: Greenwood & Tripp's ln F_{5/2} table (a constant of the compiled code)
GT_LOG_F52 = np.array(_lub.GT_LOG_F52)
GT_STEP = _lub.GT_STEP
GT_LAST = len(_lub.GT_LOG_F52) - 2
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
SERIES_ATOL, SERIES_MAXIT = _codes.SERIES_ATOL, _codes.SERIES_MAXIT
MEMORY_MAXIT = _codes.MEMORY_MAXIT


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _quad(c, o, p, T):
    return c[o] + c[o + 1] * p + c[o + 2] * T + c[o + 3] * p * p + c[o + 4] * p * T + c[o + 5] * T * T


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _expo(c, o, p, T):
    return (c[o] + c[o + 1] * p + c[o + 2] * p * p) * math.exp(
        -(c[o + 3] + c[o + 4] * p + c[o + 5] * p * p) * (T - c[o + 6])
    )


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _dquad(c, o, p, T):
    return c[o + 2] + c[o + 4] * p + 2.0 * c[o + 5] * T


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _expo_rate(c, o, p):
    return c[o + 3] + c[o + 4] * p + c[o + 5] * p * p


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _mixed(c, p, T, V):
    """τc1, τc2 [MPa] of the mixed-lubrication law at p [MPa], T [°C], V [m/s] and their temperature derivatives
    (wheelrail.parameters.laws, docs/model.md §5.5)."""
    Tf = T
    kf = 1.0
    if T > c[T_REF]:
        kf = c[ASP_HEAT]
        Tf = T + (kf - 1.0) * (T - c[T_REF])
    Tv = min(max(Tf, VISC_T_LOW), VISC_T_HIGH)
    tk = Tv + 273.15 - VOGEL_C
    eta = c[VISC_FACTOR] * VOGEL_A * 10.0 ** (VOGEL_B / tk)
    dln_eta = -2.302585092994046 * VOGEL_B / (tk * tk) * kf if VISC_T_LOW < Tf < VISC_T_HIGH else 0.0
    lam = c[FILM_C] * (eta * V) ** c[FILM_N] / c[SIGMA]
    dlam = c[FILM_N] * lam * dln_eta
    if c[SHARE] == SHARE_GAUSSIAN:
        f = math.erfc(lam * 0.7071067811865476)
        df = -0.7978845608028654 * math.exp(-0.5 * lam * lam)
    else:
        pp = max(p, 1e-6)
        lam = max(lam, 0.0)
        i = min(int(lam / GT_STEP), GT_LAST)
        slope = (GT_LOG_F52[i + 1] - GT_LOG_F52[i]) / GT_STEP
        F = math.exp(GT_LOG_F52[i] + slope * (lam - i * GT_STEP))
        raw = c[GT_KE] * F / pp
        f = min(raw, 1.0)
        df = c[GT_KE] * slope * F / pp if raw < 1.0 else 0.0
    df *= dlam
    dT = T - c[T_REF]
    sb = 1.0
    dsb = 0.0
    if dT > 0.0:
        sb = math.exp(-dT / c[THETA_B])
        dsb = -sb / c[THETA_B]
    sf = 1.0
    dsf = 0.0
    if c[SHEAR_M] > 0.0:
        Tr = min(max(c[T_REF], VISC_T_LOW), VISC_T_HIGH) + 273.15 - VOGEL_C
        raw = (10.0 ** (VOGEL_B / tk - VOGEL_B / Tr)) ** c[SHEAR_M]
        if raw < 1.0:
            sf = raw
            dsf = c[SHEAR_M] * sf * dln_eta
    gs = c[GAMMA_L] * sf
    mu = f * c[MU_B] * sb + (1.0 - f) * gs
    dmu = df * (c[MU_B] * sb - gs) + f * c[MU_B] * dsb + (1.0 - f) * c[GAMMA_L] * dsf
    return c[R1] * p * mu, p * mu, c[R1] * p * dmu, p * dmu


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def law_inverses(c):
    """Reciprocals of the transition and film laws' widths and softening temperatures (computed once per call of
    a kernel): 1/ΔT_tr, 1/θ_wet, 1/θ_dry, 1/ΔE_tr."""
    return 1.0 / c[DT_TRANSITION], 1.0 / c[THETA_WET], 1.0 / c[THETA_DRY], 1.0 / c[DE_TRANSITION]


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy")
def law_eval_d(law, c, p_pa, T, E, V):
    """:func:`law_eval` and the four values' derivatives with respect to the temperature [Pa/K, m/(Pa K)]
    (zero where T is clamped to the calibrated range or a floor holds)."""
    return _law_d(law, c, law_inverses(c), p_pa, T, E, V)


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _law_d(law, c, inv, p_pa, T, E, V):
    """:func:`law_eval_d` with the reciprocals of :func:`law_inverses` given."""
    i_dt, i_tw, i_td, i_de = inv
    p = min(max(p_pa / MPA, c[P_LOW]), c[P_HIGH])
    inside = c[T_LOW] < T < c[T_HIGH]
    T = min(max(T, c[T_LOW]), c[T_HIGH])
    if law == QUADRATIC:
        t1 = _quad(c, TAU_C1, p, T)
        t2 = _quad(c, TAU_C2, p, T)
        le = _quad(c, LE, p, T)
        lp = _quad(c, LP, p, T)
        d1 = _dquad(c, TAU_C1, p, T)
        d2 = _dquad(c, TAU_C2, p, T)
        dle = _dquad(c, LE, p, T)
        dlp = _dquad(c, LP, p, T)
    elif law == EXPONENTIAL:
        t1 = _expo(c, TAU_C1, p, T)
        t2 = _expo(c, TAU_C2, p, T)
        le = _expo(c, LE, p, T)
        lp = _expo(c, LP, p, T)
        d1 = -_expo_rate(c, TAU_C1, p) * t1
        d2 = -_expo_rate(c, TAU_C2, p) * t2
        dle = -_expo_rate(c, LE, p) * le
        dlp = -_expo_rate(c, LP, p) * lp
    elif law == MIXED:
        t1, t2, d1, d2 = _mixed(c, p, T, V)
        le = c[LE0] + c[LE_P] * p
        lp = c[LP0] + c[LP_P] * p
        dle = 0.0
        dlp = 0.0
    else:
        g = 1.0
        if law == FILM:
            z = (E * 1e-3 - c[E_TRANSITION]) * i_de
            if c[V_C] >= 0.0:
                g = (c[V_REF] + c[V_C]) / (3.6 * V + c[V_C])
        else:
            z = (T - c[T_TRANSITION]) * i_dt
        dT = max(T - c[T_REF], 0.0)
        # far from the switch one layer has all the weight (below 1e-17 for the other): its exponential only
        s = 1.0
        sw = 0.0
        sd = 1.0
        if z < SWITCH_FAR:
            s = 1.0 / (1.0 + math.exp(-z)) if z > -SWITCH_FAR else 0.0
            sw = g * math.exp(-dT * i_tw) if dT > 0.0 else g
        if z > -SWITCH_FAR:
            sd = math.exp(-dT * i_td) if dT > 0.0 else 1.0
        ds = s * (1.0 - s) * i_dt if law != FILM else 0.0
        dsw = -sw * i_tw if dT > 0.0 else 0.0
        dsd = -sd * i_td if dT > 0.0 else 0.0
        t1 = p * ((1.0 - s) * c[A1_WET] * sw + s * c[A1_DRY] * sd)
        t2 = p * ((1.0 - s) * c[A2_WET] * sw + s * c[A2_DRY] * sd)
        d1 = p * (ds * (c[A1_DRY] * sd - c[A1_WET] * sw) + (1.0 - s) * c[A1_WET] * dsw + s * c[A1_DRY] * dsd)
        d2 = p * (ds * (c[A2_DRY] * sd - c[A2_WET] * sw) + (1.0 - s) * c[A2_WET] * dsw + s * c[A2_DRY] * dsd)
        le = c[LE0] + c[LE_P] * p
        lp = c[LP0] + c[LP_P] * p
        dle = 0.0
        dlp = 0.0
    if not inside:
        d1 = 0.0
        d2 = 0.0
        dle = 0.0
        dlp = 0.0
    t1v = t1 * MPA
    t1 = max(t1v, TAU_FLOOR)
    d1 = d1 * MPA if t1v > TAU_FLOOR else 0.0
    t2v = t2 * MPA
    t2 = max(t2v, TAU_RATIO_FLOOR * t1)
    d2 = d2 * MPA if t2v > TAU_RATIO_FLOOR * t1 else TAU_RATIO_FLOOR * d1
    lev = le * 1e-12
    lpv = lp * 1e-12
    dle = dle * 1e-12 if lev > 0.0 else 0.0
    dlp = dlp * 1e-12 if lpv > LP_FLOOR else 0.0
    return t1, t2, max(lev, 0.0), max(lpv, LP_FLOOR), d1, d2, dle, dlp


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy")
def law_eval(law, c, p_pa, T, E, V):
    """τc1, τc2 [Pa], Le, Lp [m/Pa] of the built-in 3BL laws (see wheelrail.parameters.laws) at pressure p_pa
    [Pa], temperature T [°C], frictional energy per unit area E [J/m²] and rolling speed V [m/s] (the last two
    read by the film law only)."""
    t1, t2, le, lp, _, _, _, _ = law_eval_d(law, c, p_pa, T, E, V)
    return t1, t2, le, lp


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


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _inc_setup(u, up_old, L, t1, t2, le, lp):
    """The incremental law's constants (1/(L + Le), Δτ, 1/(Δτ Lp)), its trial stress and whether it is elastic."""
    icl = 1.0 / (L + le)
    dt = t2 - t1
    ia = 1.0 / (dt * lp)
    ttr = (u - up_old) * icl
    # τ_y(u_p,old) lies in [τc1, τc2): its exponential is needed only for a trial stress in between
    el = ttr <= t1 or (ttr <= t2 and ttr <= t2 - dt * math.exp(-up_old * ia))
    return icl, dt, ia, ttr, el


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _inc_newton(x, u, icl, t2, dt, ia):
    """One Newton step on f(x) = (u − x)/cl − τc2 + Δτ e^(−x/a) (convex, decreasing: Newton converges
    monotonically from the left, and from a start on the right its first step lands on the left). Returns the new
    x, Δτ e^(−x/a) at the old one and whether the iteration may stop: Newton's error after a step δ is
    κ δ²/2 with κ = f''/|f'| (quadratic convergence), and it stops once that is below NEWTON_RTOL |x|."""
    e = dt * math.exp(-x * ia)
    f = (u - x) * icl - t2 + e
    g = icl + e * ia
    step = f / g
    x += step
    return x, e, e * ia * ia * step * step <= 2.0 * NEWTON_RTOL * (abs(x) + 1e-9) * g


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _inc_finish(x, e, u, icl, dt, ia, lp, d1, d2, dle, dlp):
    """Stress at the solution x and the derivatives du_p/dT, dτ/dT by implicit differentiation of f(x, T) = 0."""
    tau = (u - x) * icl
    ddt = d2 - d1
    da = ddt * lp + dt * dlp
    dx = (-tau * dle * icl - d2 + e * ia * (ddt * lp + x * da * ia)) / (icl + e * ia)
    return tau, dx, -(dx + tau * dle) * icl


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy")
def stress_incremental(u, up_old, L, t1, t2, le, lp, d1, d2, dle, dlp, guess):
    """Incremental 3BL law: elastic predictor τ = (u − u_p)/(L + Le), Voce yield stress
    τ_y(u_p) = τc2 − Δτ exp(−u_p/(Δτ Lp)) with the current parameters, u_p never decreasing.
    ``guess`` is a starting value for u_p (e.g. the last solution of the same cell); d1, d2, dle, dlp the
    parameters' temperature derivatives. Returns (τ, elastic, u_p, du_p/dT, dτ/dT), the derivatives by implicit
    differentiation of the yield condition.
    """
    icl, dt, ia, ttr, el = _inc_setup(u, up_old, L, t1, t2, le, lp)
    if el:
        return ttr, True, up_old, 0.0, -ttr * dle * icl
    x = guess if guess > up_old else up_old
    e = 0.0
    for _ in range(NEWTON_MAXIT):
        x, e, small = _inc_newton(x, u, icl, t2, dt, ia)
        if small:
            break
    tau, dx, dtau = _inc_finish(x, e, u, icl, dt, ia, lp, d1, d2, dle, dlp)
    return tau, False, x, dx, dtau


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _trial_2d(ux, uy, upx, upy, L1, L2, le):
    """The two-dimensional elastic predictor: compliances c = (L1 + Le, L2 + Le), trial stress τ_tr, its
    magnitude m, direction n and the compliance along it c_n = |(c_x n_x, c_y n_y)| (n = (1, 0), c_n = c_x where
    m = 0)."""
    cx = L1 + le
    cy = L2 + le
    tx = (ux - upx) / cx
    ty = (uy - upy) / cy
    m = math.sqrt(tx * tx + ty * ty)
    nx_ = tx / m if m > 0.0 else 1.0
    ny_ = ty / m if m > 0.0 else 0.0
    return cx, cy, tx, ty, m, nx_, ny_, math.sqrt((cx * nx_) ** 2 + (cy * ny_) ** 2)


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _plastic_2d(tau, dtau, m, nx_, ny_, cx, cy, upx, upy, dle):
    """Stress and plastic displacements of a yielding two-dimensional cell from the magnitude τ along n, and
    d(τ·Δu_p)/dT: the work is τ (m − τ)(c_x n_x² + c_y n_y²), with n, m, c_n fixed while Le is (else NaN)."""
    d = m - tau
    dwork = dtau * (m - 2.0 * tau) * (cx * nx_ * nx_ + cy * ny_ * ny_) if dle == 0.0 else np.nan
    return tau * nx_, tau * ny_, upx + cx * nx_ * d, upy + cy * ny_ * d, dwork


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy")
def stress_incremental_2d(ux, uy, upx, upy, ub, L1, L2, t1, t2, le, lp, d1, d2, dle, dlp, guess):
    """Two-dimensional incremental 3BL law (isotropic Voce yield on |τ|, flow along the stress): elastic
    predictor τ_i = (u_i − u_p,i)/c_i, c = (L1 + Le, L2 + Le); where |τ_tr| exceeds τ_y(ū_p) the stress keeps the
    predictor's direction n (as FASTSIM's tractions do; exact for c_x = c_y), its magnitude τ solves the 1-D law
    along n with the compliance c_n = |(c_x n_x, c_y n_y)|, τ = τ_y(ū_p + c_n(|τ_tr| − τ)), and the plastic
    displacement grows by c_i n_i (|τ_tr| − τ). With u_y = 0 it is :func:`stress_incremental`. ``guess`` a start
    for ū_p; d1, d2, dle, dlp the parameters' temperature derivatives. Returns (τx, τy, elastic, u_p,x, u_p,y, ū_p,
    d(τ·Δu_p)/dT, dū_p/dT), the derivatives where Le does not depend on T (else NaN and 0)."""
    cx, cy, tx, ty, m, nx_, ny_, cn = _trial_2d(ux, uy, upx, upy, L1, L2, le)
    if m <= 0.0:
        return tx, ty, True, upx, upy, ub, 0.0, 0.0
    tau, el, ub_new, dx, dtau = stress_incremental(ub + cn * m, ub, cn, t1, t2, 0.0, lp, d1, d2, 0.0, dlp, guess)
    if el:
        return tx, ty, True, upx, upy, ub, 0.0, 0.0
    tx, ty, upx, upy, dwork = _plastic_2d(tau, dtau, m, nx_, ny_, cx, cy, upx, upy, dle)
    return tx, ty, False, upx, upy, ub_new, dwork, dx


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _stress_at(Tl, uk, uyk, pk, up_prev, upx_prev, upy_prev, guess, coef, inv, s, E):
    """Stress (x, y), elastic flag, plastic displacements (accumulated ū_p, then x, y) of one cell with the
    layer at temperature Tl, and the derivatives of the work τ·Δu_p and of ū_p with respect to Tl where they are
    known (the incremental law; NaN and 0 otherwise)."""
    t1, t2, le, lp, d1, d2, dle, dlp = _law_d(s.law, coef, inv, pk, Tl, E, s.V)
    if s.two_d:
        tk, tyk, el, upx, upy, upk, dwork, dx = stress_incremental_2d(
            uk, uyk, upx_prev, upy_prev, up_prev, s.L, s.L2, t1, t2, le, lp, d1, d2, dle, dlp, guess
        )
        return tk, tyk, el, upk, upx, upy, dwork, dx
    if s.branch == INCREMENTAL:
        tk, el, upk, dx, dtau = stress_incremental(uk, up_prev, s.L, t1, t2, le, lp, d1, d2, dle, dlp, guess)
        return tk, 0.0, el, upk, upk, 0.0, dtau * (upk - up_prev) + tk * dx, dx
    tk, el = stress(uk, s.L, t1, t2, le, lp, s.branch)
    upk = up_prev if el else max(up_prev, uk - (s.L + le) * tk)
    return tk, 0.0, el, upk, upk, 0.0, np.nan, 0.0


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _cell(Tv, T3, al, uk, uyk, pk, up_prev, upx_prev, upy_prev, guess, qf, coef, inv, s, E, th):
    """Stresses, elastic flag, plastic displacements, heat flux and layer temperature of one cell at the surface
    temperature Tv, and the derivatives of the heat flux and of ū_p with respect to Tv (NaN and 0 where unknown).
    The layer sees T3 relaxed by the thermal lag (weight ``al``); with a slip memory (``s.dc`` > 0) it sees
    instead θ = b θ_prev + (1 − b) T_lagged, b = e^(−Δū_p/d_c): its state follows the surface only as it slips
    (Δū_p the cell's own plastic slip, solved by substitution from ``guess``). The heat flux is qf τ·Δu_p,
    qf = kq V/Δx of the strip (= qf |τ| Δū_p for flow along the stress); ``inv`` the law's :func:`law_inverses`."""
    if not s.temp_dep:
        Tl = s.T_entry
        tk, tyk, el, upk, upx, upy, dwork, dx = _stress_at(
            Tl, uk, uyk, pk, up_prev, upx_prev, upy_prev, guess, coef, inv, s, E
        )
    else:
        Tl = al * T3 + (1.0 - al) * Tv
        if s.dc > 0.0:
            x = guess
            Tm = Tl
            for _ in range(MEMORY_MAXIT):
                b = math.exp(-max(x - up_prev, 0.0) / s.dc)
                Tm = b * th + (1.0 - b) * Tl
                tk, tyk, el, upk, upx, upy, dwork, dx = _stress_at(
                    Tm, uk, uyk, pk, up_prev, upx_prev, upy_prev, x, coef, inv, s, E
                )
                done = abs(upk - x) <= NEWTON_RTOL * (abs(upk) + 1e-9)
                x = upk
                if done:
                    break
            Tl = Tm
            dwork = np.nan
            dx = 0.0
        else:
            tk, tyk, el, upk, upx, upy, dwork, dx = _stress_at(
                Tl, uk, uyk, pk, up_prev, upx_prev, upy_prev, guess, coef, inv, s, E
            )
    work = tk * (upx - upx_prev) + tyk * (upy - upy_prev) if s.two_d else tk * (upk - up_prev)
    w = 1.0 - al
    return tk, tyk, el, upk, upx, upy, qf * work, Tl, w * qf * dwork, w * dx


@njit(cache=True, fastmath=_FM_ARITH, error_model="numpy", inline="always")
def _dot(a, b, n):
    acc = 0.0
    for i in range(n):
        acc += a[i] * b[i]
    return acc


@njit(cache=True, error_model="numpy")
def ecf_outputs(ny, nx, T_entry):
    """The ECF kernel's maps before the march: τ, τ_y, T (the entry temperature), ū_p, q, elastic, evaluations, E."""
    return (np.zeros((ny, nx)), np.zeros((ny, nx)), np.full((ny, nx), T_entry), np.zeros((ny, nx)),
            np.zeros((ny, nx)), np.ones((ny, nx), dtype=np.bool_), np.zeros((ny, nx), dtype=np.int64),
            np.zeros((ny, nx)))  # fmt: skip


@njit(cache=True, fastmath=_FM, error_model="numpy")
def ecf_kernel(u, uy, p, dx, coef, s):
    """Steady/transient ECF with flash temperature, marching from the leading edge.

    In each cell the temperature solves T = base + K w_own q(T) (base: heat of the cells ahead). The lowest root
    of r(T) = base + K w_own q(T) − T above T = base (where r ≥ 0) is approached from the cold side, then refined
    once bracketed. Where the law gives dq/dT (the incremental plastic branch without slip memory: the built-in
    laws' temperature derivatives and implicit differentiation of the yield condition), the steps are Newton's:
    from base shortened by the curvature the strip's previous cell showed, in the bracket wherever they stay
    inside it (else Illinois false position). Without dq/dT they are secant-accelerated fixed-point steps, then
    Illinois. The strips are independent: they march together, cell k of every strip at a time, and where the
    law is evaluated in stages (the incremental branch without slip memory) the strips' evaluations overlap in
    the processor. The layer sees T3 with dT3/ds = (T − T3)/ℓ (ℓ = ``s.lag``; 0: T3 = T). E, the frictional
    energy per unit area the surface has received ahead of a cell (Σ q Δx / V), feeds the film law; with
    ``s.dc`` > 0 the layer's temperature θ carries a slip memory from cell to cell (see :func:`_cell`).

    Parameters: u, p bristle displacement [m] (≥ 0 unless ``s.two_d``) and pressure [Pa], shape (ny, nx); uy the
    lateral displacement [m] (read only if ``s.two_d``; any array otherwise); dx cell length per strip [m]; coef
    the law's coefficient vector; s an :data:`EcfScalars`. Returns (τ, τ_y, T, ū_p (u_p in 1-D), q, elastic,
    evaluations, number of cells whose fixed point did not reach ``s.tol`` [K] within ``s.maxit`` evaluations, the
    forces Σ τ ΔA and Σ τ_y ΔA [N], the dissipated power Σ q ΔA [W], E at each cell [J/m²], the summary
    ``stats`` (slots ``STAT_*``)).
    """
    ny, nx = u.shape
    tau, tauy, T, up, q, elastic, iters, energy = ecf_outputs(ny, nx, s.T_entry)
    stats = np.zeros(STATS)
    sums = np.zeros((ny, SUMS))
    nonconv = _ecf_strips(u, uy, p, dx, coef, s, tau, tauy, T, up, q, elastic, iters, energy, stats, sums)
    force, force_y, power = _strip_totals(sums, stats)
    return tau, tauy, T, up, q, elastic, iters, nonconv, force, force_y, power, energy, stats


@njit(cache=True, fastmath=_FM, error_model="numpy", parallel=True)
def ecf_kernel_threads(u, uy, p, dx, coef, s, chunks):
    """:func:`ecf_kernel` with its strips (independent of one another) shared among ``chunks`` threads; the same
    results to the last bit (each strip's sums are kept apart and added in strip order, as on one thread)."""
    ny, nx = u.shape
    tau, tauy, T, up, q, elastic, iters, energy = ecf_outputs(ny, nx, s.T_entry)
    sums = np.zeros((ny, SUMS))
    nc = np.zeros(chunks, dtype=np.int64)
    pstats = np.zeros((chunks, STATS))
    for c in prange(chunks):
        a = c * ny // chunks
        b = (c + 1) * ny // chunks
        nc[c] = _ecf_strips(u[a:b], uy[a:b], p[a:b], dx[a:b], coef, s, tau[a:b], tauy[a:b], T[a:b], up[a:b],
                            q[a:b], elastic[a:b], iters[a:b], energy[a:b], pstats[c], sums[a:b])  # fmt: skip
    nonconv = 0
    stats = np.zeros(STATS)
    for c in range(chunks):
        nonconv += nc[c]
        for i in range(STATS):
            stats[i] = max(stats[i], pstats[c, i])
    force, force_y, power = _strip_totals(sums, stats)
    return tau, tauy, T, up, q, elastic, iters, nonconv, force, force_y, power, energy, stats


@njit(cache=True, error_model="numpy")
def _strip_totals(sums, stats):
    """The strips' sums (``sums[j]``: Σ τ ΔA, Σ τ_y ΔA, Σ q ΔA, slip area) added in strip order, so the totals
    do not depend on how the strips were shared among threads; the slip area goes into ``stats``."""
    force = 0.0
    force_y = 0.0
    power = 0.0
    slip = 0.0
    for j in range(sums.shape[0]):
        force += sums[j, 0]
        force_y += sums[j, 1]
        power += sums[j, 2]
        slip += sums[j, 3]
    stats[STAT_SLIP_AREA] = slip
    return force, force_y, power


#: columns of the strips' state array S in :func:`_ecf_strips`: carried from cell to cell (u_p (ū_p in 2-D), u_p,x,
#: u_p,y, the last increment of u_p, T3, E, θ); the iteration of the current cell (base, trial T, bracket ends ta/ra
#: and Tb/rb, the u_p start xg + sg (T − Tg), the first step's r0, d0, δ0 and the curvature κ); the staged
#: evaluation's results (R_) and law values (L_); _L_N + 0..4: n_x, n_y, |τ_tr|, c_x, c_y; _L_D + 0..4: dτc1/dT,
#: dτc2/dT, dLe/dT (0 in 2-D), dLp/dT, dLe/dT
(_UP_PREV, _UPX_PREV, _UPY_PREV, _DUP_PREV, _T3, _E, _TH, _BASE, _TT, _TA, _RA, _TB, _RB, _XG, _TG, _SG, _R0, _D0,
 _DEL0, _KAP, _R_TL, _R_X, _R_E, _R_TK, _R_DX, _R_TYK, _R_UPX, _R_UPY, _R_DW, _L_U, _L_ICL, _L_DT, _L_IA, _L_T2,
 _L_LP, _L_N) = range(36)  # fmt: skip
_L_D = _L_N + 5
LANES = _L_D + 5


#: the march's variants, told apart by the type of their last argument (its length is a constant to the compiler,
#: which then leaves out the code of the other variants): the staged evaluation in one or two dimensions, the general
#: cell
_GENERAL = ()
_STAGED_1D = (1,)
_STAGED_2D = (2, 2)


@njit(cache=True, fastmath=_FM, error_model="numpy")
def _ecf_strips(u, uy, p, dx, coef, s, tau, tauy, T, up, q, elastic, iters, energy, stats, sums):
    """The march of :func:`ecf_kernel` over the strips of the given arrays (outputs, ``stats`` and the strips'
    ``sums`` (Σ τ ΔA, Σ τ_y ΔA, Σ q ΔA, slip area per strip) filled in place), compiled for its case: the staged
    evaluation (the incremental law, temperature-dependent, without slip memory) in one or two dimensions, or the
    general cell (≈ 5 % faster than one march for all). Returns the unconverged cells."""
    if s.temp_dep and s.dc <= 0.0 and s.branch == INCREMENTAL:
        if s.two_d:
            return _march(u, uy, p, dx, coef, s, tau, tauy, T, up, q, elastic, iters, energy, stats, sums, _STAGED_2D)
        return _march(u, uy, p, dx, coef, s, tau, tauy, T, up, q, elastic, iters, energy, stats, sums, _STAGED_1D)
    return _march(u, uy, p, dx, coef, s, tau, tauy, T, up, q, elastic, iters, energy, stats, sums, _GENERAL)


@njit(cache=True, fastmath=_FM, error_model="numpy")
def _march(u, uy, p, dx, coef, s, tau, tauy, T, up, q, elastic, iters, energy, stats, sums, mode):
    """:func:`_ecf_strips` for one variant (``mode``: ``_STAGED_1D``, ``_STAGED_2D`` or ``_GENERAL``)."""
    ny, nx = u.shape
    # the scalars as locals: the compiler keeps them out of the loops (a record field it would reload after every
    # store to an array, which might alias it)
    s_two_d, s_law, s_V, s_L, s_L2, s_tol, s_temp_dep, s_maxit = (s.two_d, s.law, s.V, s.L, s.L2, s.tol, s.temp_dep,
                                                                   s.maxit)  # fmt: skip
    if len(mode) > 0:  # a constant in the staged variants
        s_two_d = len(mode) == 2
    s_dy, s_T_entry, s_K, s_lag, s_kq, s_own_weight = s.dy, s.T_entry, s.K, s.lag, s.kq, s.own_weight
    nonconv = 0
    T_max = s_T_entry
    tau_max = 0.0
    max_evals = 0
    # the flash-temperature weights of a strip of cell length h are √h w[d − 1] at d cells behind a heat source;
    # each strip's heat fluxes are also kept in reverse (qr[j, nx − 1 − i] = q[j, i]) so that the sum over the
    # cells ahead is one contiguous dot product
    w = np.zeros(max(nx - 1, 1))
    for d in range(1, nx):
        w[d - 1] = math.sqrt(d + 0.5) - math.sqrt(d - 0.5)
    qr = np.zeros((ny, nx))
    # per strip, one row of S (columns _UP_PREV ... _L_D + 4, see LANES): what the march carries from cell to cell
    # (plastic displacements, T3, E, θ), the iteration of its current cell and the staged evaluation's values. One
    # array rather than forty: the compiler keeps one base address in a register instead of spilling forty (≈ 5 %)
    S = np.zeros((ny, LANES))
    for j in range(ny):
        S[j, _T3] = s_T_entry
        S[j, _TH] = s_T_entry
    sq = np.sqrt(np.maximum(dx, 0.0))
    c_own = s_K * s_own_weight * np.sqrt(0.5 * np.maximum(dx, 0.0))
    al = np.zeros(ny)
    if s_lag > 0.0:
        for j in range(ny):
            al[j] = math.exp(-dx[j] / s_lag)
    # per strip: the iteration of its current cell (``phase`` 0: at base, 1: climbing from the cold side,
    # 2: bracketed); the strips still iterating are listed in ``live``. The strips' cells are independent, so the
    # processor overlaps one strip's evaluation with the next one's
    phase = np.zeros(ny, dtype=np.int64)
    nev = np.zeros(ny, dtype=np.int64)
    side = np.zeros(ny, dtype=np.int64)
    # (unsigned: an index read from an array needs no test for negative values)
    live = np.zeros(ny, dtype=np.uint64)
    # the staged evaluation (the incremental law, in one or two dimensions, temperature-dependent, without slip
    # memory): per strip the results (R_) and the law's values (L_) of the current evaluation
    staged = len(mode) > 0  # the incremental law, temperature-dependent, without slip memory
    inv = law_inverses(coef)
    qf = np.zeros(ny)
    for j in range(ny):
        if dx[j] > 0.0:
            qf[j] = s_kq * s_V / dx[j]
    nl = np.zeros(ny, dtype=np.uint64)
    nl2 = np.zeros(ny, dtype=np.uint64)
    R_el = np.zeros(ny, dtype=np.bool_)
    for k in range(nx):
        nlive = 0
        for j in range(ny):
            h = dx[j]
            if h <= 0.0:
                continue
            bj = s_T_entry + s_K * sq[j] * _dot(qr[j, nx - k :], w, k)
            energy[j, k] = S[j, _E]
            if p[j, k] <= 0.0:
                T[j, k] = bj
                T_max = max(T_max, bj)
                S[j, _T3] = al[j] * S[j, _T3] + (1.0 - al[j]) * bj
                up[j, k] = S[j, _UP_PREV]
                continue
            S[j, _BASE] = bj
            S[j, _TT] = bj
            phase[j] = 0
            nev[j] = 0
            side[j] = 0
            S[j, _TA] = bj
            S[j, _RA] = 0.0
            S[j, _TB] = bj
            S[j, _RB] = 0.0
            # Newton's start for u_p: the previous cell's increment, then this cell's last solution moved along
            # its temperature derivative
            S[j, _XG] = S[j, _UP_PREV] + S[j, _DUP_PREV]
            S[j, _TG] = bj
            S[j, _SG] = 0.0
            live[nlive] = j
            nlive += 1
        while nlive > 0:
            if staged:
                # every live strip's cell at once, stage by stage, so that their chains overlap: the law, the
                # incremental law's set-up and elastic test (along the trial stress in two dimensions), then Newton
                # on u_p over the strips still iterating, then the stresses and the derivatives
                nn = 0
                for n in range(nlive):
                    j = live[n]
                    Tl = al[j] * S[j, _T3] + (1.0 - al[j]) * S[j, _TT]
                    t1, t2, le, lp, d1, d2, dle, dlp = _law_d(s_law, coef, inv, p[j, k], Tl, S[j, _E], s_V)
                    S[j, _R_TL] = Tl
                    S[j, _R_UPX] = S[j, _UPX_PREV]
                    S[j, _R_UPY] = S[j, _UPY_PREV]
                    S[j, _R_DX] = 0.0
                    S[j, _R_DW] = 0.0
                    if s_two_d:
                        cx, cy, tx, ty, mm, nx_, ny_, cn = _trial_2d(u[j, k], uy[j, k], S[j, _UPX_PREV],
                                                                     S[j, _UPY_PREV], s_L, s_L2, le)  # fmt: skip
                        S[j, _R_TK] = tx
                        S[j, _R_TYK] = ty
                        el = True
                        if mm > 0.0:
                            uu = S[j, _UP_PREV] + cn * mm
                            icl, dt, ia, _, el = _inc_setup(uu, S[j, _UP_PREV], cn, t1, t2, 0.0, lp)
                            S[j, _L_U] = uu
                            S[j, _L_N + 0] = nx_
                            S[j, _L_N + 1] = ny_
                            S[j, _L_N + 2] = mm
                            S[j, _L_N + 3] = cx
                            S[j, _L_N + 4] = cy
                            dle_ = 0.0
                    else:
                        uu = u[j, k]
                        icl, dt, ia, ttr, el = _inc_setup(uu, S[j, _UP_PREV], s_L, t1, t2, le, lp)
                        S[j, _L_U] = uu
                        S[j, _R_TK] = ttr
                        S[j, _R_TYK] = 0.0
                        dle_ = dle
                    g = S[j, _XG] + S[j, _SG] * (S[j, _TT] - S[j, _TG])
                    R_el[j] = el
                    S[j, _R_X] = S[j, _UP_PREV] if el or g <= S[j, _UP_PREV] else g
                    if not el:
                        S[j, _L_ICL] = icl
                        S[j, _L_DT] = dt
                        S[j, _L_IA] = ia
                        S[j, _L_T2] = t2
                        S[j, _L_LP] = lp
                        S[j, _L_D + 0] = d1
                        S[j, _L_D + 1] = d2
                        S[j, _L_D + 2] = dle_
                        S[j, _L_D + 3] = dlp
                        S[j, _L_D + 4] = dle
                        nl[nn] = j
                        nn += 1
                nplastic = nn
                for n in range(nn):
                    nl2[n] = nl[n]
                it = 0
                while nn > 0 and it < NEWTON_MAXIT:
                    m2 = 0
                    for n in range(nn):
                        j = nl2[n]
                        x, e, small = _inc_newton(
                            S[j, _R_X], S[j, _L_U], S[j, _L_ICL], S[j, _L_T2], S[j, _L_DT], S[j, _L_IA]
                        )
                        S[j, _R_X] = x
                        S[j, _R_E] = e
                        if not small:
                            nl2[m2] = j
                            m2 += 1
                    nn = m2
                    it += 1
                for n in range(nplastic):
                    j = nl[n]
                    x = S[j, _R_X]
                    tk, dx_, dtau = _inc_finish(x, S[j, _R_E], S[j, _L_U], S[j, _L_ICL], S[j, _L_DT], S[j, _L_IA],
                                                S[j, _L_LP], S[j, _L_D + 0], S[j, _L_D + 1], S[j, _L_D + 2],
                                                S[j, _L_D + 3])  # fmt: skip
                    S[j, _R_DX] = dx_
                    if s_two_d:
                        S[j, _R_TK], S[j, _R_TYK], S[j, _R_UPX], S[j, _R_UPY], S[j, _R_DW] = _plastic_2d(
                            tk, dtau, S[j, _L_N + 2], S[j, _L_N + 0], S[j, _L_N + 1], S[j, _L_N + 3], S[j, _L_N + 4],
                            S[j, _UPX_PREV], S[j, _UPY_PREV], S[j, _L_D + 4]
                        )  # fmt: skip
                    else:
                        S[j, _R_TK] = tk
                        S[j, _R_UPX] = x
                        S[j, _R_DW] = dtau * (x - S[j, _UP_PREV]) + tk * dx_
            m = 0
            for n in range(nlive):
                j = live[n]
                h = dx[j]
                Tv = S[j, _TT]
                if staged:
                    tk = S[j, _R_TK]
                    tyk = S[j, _R_TYK]
                    el = R_el[j]
                    upk = S[j, _R_X]
                    upx = S[j, _R_UPX] if s_two_d else upk
                    upy = S[j, _R_UPY]
                    Tl = S[j, _R_TL]
                    if s_two_d:
                        work = tk * (upx - S[j, _UPX_PREV]) + tyk * (upy - S[j, _UPY_PREV])
                    else:
                        work = tk * (upk - S[j, _UP_PREV])
                    qk = qf[j] * work
                    dq = (1.0 - al[j]) * qf[j] * S[j, _R_DW]
                    dxv = (1.0 - al[j]) * S[j, _R_DX]
                else:
                    tk, tyk, el, upk, upx, upy, qk, Tl, dq, dxv = _cell(
                        Tv, S[j, _T3], al[j], u[j, k], uy[j, k] if s_two_d else 0.0, p[j, k], S[j, _UP_PREV],
                        S[j, _UPX_PREV], S[j, _UPY_PREV], S[j, _XG] + S[j, _SG] * (Tv - S[j, _TG]), qf[j], coef, inv,
                        s, S[j, _E], S[j, _TH]
                    )  # fmt: skip
                S[j, _XG] = upk
                S[j, _TG] = Tv
                S[j, _SG] = dxv
                nev[j] += 1
                r = S[j, _BASE] + c_own[j] * qk - Tv
                dr = c_own[j] * dq - 1.0  # dr/dT where known (NaN otherwise)
                newton = dr < 0.0
                done = False
                converged = False
                if nev[j] == 2 and S[j, _D0] != 0.0:
                    # the curvature of r between the first two evaluations, for the next cell's first step
                    S[j, _KAP] = 2.0 * (r - S[j, _R0] - S[j, _D0] * S[j, _DEL0]) / (S[j, _DEL0] * S[j, _DEL0])
                if phase[j] == 0:
                    S[j, _RA] = r
                    S[j, _RB] = r
                    if r < s_tol or not s_temp_dep:
                        done = True
                        converged = True
                    else:
                        phase[j] = 1
                        step = r
                        S[j, _D0] = 0.0
                        if newton:
                            # Newton, shortened by the curvature the strip's previous cell showed where r bends
                            # down (then the root lies short of the tangent's): r + r' δ + κ δ²/2 = 0, at least
                            # half the Newton step
                            step = -r / dr
                            if S[j, _KAP] < 0.0:
                                step = max(2.0 * r / (-dr + math.sqrt(dr * dr - 2.0 * S[j, _KAP] * r)), 0.5 * step)
                            step = min(step, 10.0 * r)
                            S[j, _R0] = r
                            S[j, _D0] = dr
                            S[j, _DEL0] = step
                        S[j, _TT] = S[j, _BASE] + step
                elif phase[j] == 1 and r >= s_tol:
                    # still below the root: Newton, or a secant-accelerated fixed-point step
                    if newton:
                        step = min(-r / dr, 10.0 * r)
                    else:
                        slope = (r - S[j, _RA]) / (Tv - S[j, _TA]) if Tv != S[j, _TA] else 0.0
                        step = r
                        if slope < 0.0:
                            step = min(max(-r / slope, r), 10.0 * r)
                    S[j, _TA] = Tv
                    S[j, _RA] = r
                    S[j, _TB] = Tv
                    S[j, _RB] = r
                    done = nev[j] >= s_maxit
                    S[j, _TT] = Tv + step
                else:
                    if phase[j] == 1:
                        phase[j] = 2
                    elif r * S[j, _RB] < 0.0:
                        S[j, _TA] = S[j, _TB]
                        S[j, _RA] = S[j, _RB]
                        side[j] = 0
                    else:
                        side[j] += 1
                        if side[j] > 1:
                            S[j, _RA] *= 0.5
                    S[j, _TB] = Tv
                    S[j, _RB] = r
                    if abs(r) < s_tol:
                        done = True
                        converged = True
                    elif nev[j] >= s_maxit:
                        done = True
                    else:
                        # bracketed between ta and Tb: Newton where it stays inside, else Illinois false position
                        a = S[j, _TA]
                        Tn = Tv - r / dr if newton else a
                        if (a < Tn < Tv) or (Tv < Tn < a):
                            S[j, _TT] = Tn
                        else:
                            S[j, _TT] = Tv - r * (Tv - a) / (r - S[j, _RA])
                if not done:
                    live[m] = j
                    m += 1
                    continue
                if not converged:
                    nonconv += 1
                Tk = S[j, _TB] + S[j, _RB]
                tau[j, k] = tk
                tauy[j, k] = tyk
                T[j, k] = Tk
                S[j, _T3] = al[j] * S[j, _T3] + (1.0 - al[j]) * Tk
                up[j, k] = upk
                q[j, k] = qk
                qr[j, nx - 1 - k] = qk
                elastic[j, k] = el
                iters[j, k] = nev[j]
                S[j, _DUP_PREV] = upk - S[j, _UP_PREV]
                S[j, _UP_PREV] = upk
                S[j, _UPX_PREV] = upx
                S[j, _UPY_PREV] = upy
                S[j, _TH] = Tl
                S[j, _E] += qk * h / s_V
                area = h * s_dy
                sums[j, 0] += tk * area
                sums[j, 1] += tyk * area
                sums[j, 2] += qk * area
                T_max = max(T_max, Tk)
                tau_max = max(tau_max, math.sqrt(tk * tk + tyk * tyk) if s_two_d else abs(tk))
                if not el:
                    sums[j, 3] += area
                max_evals = max(max_evals, nev[j])
            nlive = m
    stats[STAT_T_MAX] = T_max
    stats[STAT_TAU_MAX] = tau_max
    stats[STAT_MAX_EVALS] = max_evals
    return nonconv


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
