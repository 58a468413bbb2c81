"""Compiled (numba) kernels of FASTSIM and the ECF model. Imported lazily: numba loads only when they are used.

Arrays are laid out strip by strip, cells numbered from the **leading edge** (k = 0 at the front).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

MPA = 1e6


@njit(cache=True, fastmath=True, error_model="numpy", inline="always")
def _quad(c, o, p, T):
    return c[o] + c[o + 1] * p + c[o + 2] * T + c[o + 3] * p * p + c[o + 4] * p * T + c[o + 5] * T * T


@njit(cache=True, fastmath=True, error_model="numpy", inline="always")
def _expo(c, o, p, T):
    return (c[o] + c[o + 1] * p + c[o + 2] * p * p) * math.exp(
        -(c[o + 3] + c[o + 4] * p + c[o + 5] * p * p) * (T - c[o + 6])
    )


@njit(cache=True, fastmath=True, error_model="numpy")
def law_eval(law, c, p_pa, T):
    """τc1, τc2 [Pa], Le, Lp [m/Pa] of the built-in 3BL laws (see wheelrail.parameters.laws)."""
    p = min(max(p_pa / MPA, c[0]), c[1])
    T = min(max(T, c[2]), c[3])
    if law == 0:
        t1 = _quad(c, 4, p, T)
        t2 = _quad(c, 12, p, T)
        le = _quad(c, 20, p, T)
        lp = _quad(c, 28, p, T)
    elif law == 1:
        t1 = _expo(c, 4, p, T)
        t2 = _expo(c, 12, p, T)
        le = _expo(c, 20, p, T)
        lp = _expo(c, 28, p, T)
    else:
        s = 1.0 / (1.0 + math.exp(-(T - c[10]) / c[11]))
        dT = max(T - c[12], 0.0)
        sw = math.exp(-dT / c[8])
        sd = math.exp(-dT / c[9])
        t1 = p * ((1.0 - s) * c[4] * sw + s * c[6] * sd)
        t2 = p * ((1.0 - s) * c[5] * sw + s * c[7] * sd)
        le = c[13] + c[15] * p
        lp = c[14] + c[16] * p
    t1 = max(t1 * MPA, 1e3)
    t2 = max(t2 * MPA, 1.001 * t1)
    return t1, t2, max(le * 1e-12, 0.0), max(lp * 1e-12, 1e-16)


@njit(cache=True, fastmath=True, error_model="numpy")
def stress(u, L, t1, t2, le, lp, branch):
    """3BL stress of the deformation forms for a bristle displacement u ≥ 0 (elastic up to τc1, then Voce).

    branch 0 ("series"): u = Lτ + Δu − Lp Δτ ln((τc2 − τ)/Δτ), continuous at τc1;
    branch 1 ("paper"): wheel/rail neglected in the plastic range, u3 ≈ u.
    Returns (τ, elastic flag).
    """
    u1 = (L + le) * t1
    if u <= u1:
        return u / (L + le), True
    dt = t2 - t1
    du = t1 * le
    if branch == 1:
        return t2 - dt * math.exp(-(u - du) / (dt * lp)), False
    # L e^z + Lp z = c with z = ln((τc2 − τ)/Δτ) ≤ 0; start below the root (convex, increasing)
    cc = (L * t2 + du - u) / dt
    z = min(0.0, (cc - L) / lp)
    for _ in range(60):
        ez = math.exp(z)
        f = L * ez + lp * z - cc
        dz = f / (L * ez + lp)
        z -= dz
        if abs(dz) < 1e-13:
            break
    if z > 0.0:
        z = 0.0
    return t2 - dt * math.exp(z), False


@njit(cache=True, fastmath=True, error_model="numpy")
def stress_incremental(u, up_old, L, t1, t2, le, lp, guess):
    """Incremental 3BL law (spec ecf §7.4): elastic predictor τ = (u − u_p)/(L + Le), Voce yield stress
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
    for _ in range(80):
        e = dt * math.exp(-x / a)
        f = (u - x) / cl - t2 + e
        dfx = -1.0 / cl - e / a
        dx_ = -f / dfx
        x += dx_
        if abs(dx_) <= 1e-10 * (abs(x) + 1e-9):
            break
    return (u - x) / cl, False, x


@njit(cache=True, fastmath=True, error_model="numpy")
def cell_state(T, uk, pk, up_prev, L, kq, V, h, law, coef, temp_dep, T_law, branch, guess):
    """Stress, elastic flag, plastic displacement and heat flux of one cell at the temperature T."""
    Tl = T if temp_dep else T_law
    t1, t2, le, lp = law_eval(law, coef, pk, Tl)
    if branch == 2:
        tk, el, upk = stress_incremental(uk, up_prev, L, t1, t2, le, lp, guess)
    else:
        tk, el = stress(uk, L, t1, t2, le, lp, branch)
        upk = up_prev if el else max(up_prev, uk - (L + le) * tk)
    qk = kq * tk * (upk - up_prev) * V / h
    return tk, el, upk, qk


@njit(cache=True, fastmath=True, error_model="numpy")
def ecf_kernel(
    u,
    p,
    dx,
    L,
    kq,
    K,
    T_start,
    V,
    law,
    coef,
    temp_dep,
    T_law,
    branch,
    own_weight,
    tol,
    maxit,
    lag,
    tau,
    T,
    up,
    q,
    elastic,
    iters,
):
    """Steady/transient ECF with flash temperature, marching from the leading edge.

    In each cell the temperature solves T = base + K w_own q(T) (base: heat of the cells ahead). The lowest root
    of r(T) = base + K w_own q(T) − T above T = base (where r ≥ 0) is approached from below by secant-accelerated
    fixed-point steps, then refined by the Illinois false-position method once bracketed. ``lag`` is the
    relaxation length ℓ of the layer temperature: the law sees T3 with dT3/ds = (T − T3)/ℓ (0: T3 = T).
    u, p: bristle displacement [m]
    (≥ 0) and pressure [Pa], shape (ny, nx). Outputs are written in place. Returns the number of cells whose
    fixed point did not reach ``tol`` [K] within ``maxit`` evaluations.
    """
    ny, nx = u.shape
    nonconv = 0
    w = np.empty(nx)
    for j in range(ny):
        h = dx[j]
        if h <= 0.0:
            for k in range(nx):
                tau[j, k] = 0.0
                T[j, k] = T_start
                up[j, k] = 0.0
                q[j, k] = 0.0
                elastic[j, k] = True
                iters[j, k] = 0
            continue
        sq = math.sqrt(h)
        for d in range(1, nx):
            w[d] = sq * (math.sqrt(d + 0.5) - math.sqrt(d - 0.5))
        c_own = K * own_weight * math.sqrt(0.5 * h)
        up_prev = 0.0
        dup_prev = 0.0
        al = math.exp(-h / lag) if lag > 0.0 else 0.0
        T3 = T_start
        for k in range(nx):
            s = 0.0
            for i in range(k):
                s += q[j, i] * w[k - i]
            base = T_start + K * s
            uk = u[j, k]
            pk = p[j, k]
            if pk <= 0.0:
                tau[j, k] = 0.0
                T[j, k] = base
                T3 = al * T3 + (1.0 - al) * base
                up[j, k] = up_prev
                q[j, k] = 0.0
                elastic[j, k] = True
                iters[j, k] = 0
                continue
            ug = up_prev + dup_prev  # Newton's starting guess for u_p, updated with each evaluation
            # r(base) >= 0 because q >= 0
            tk, el, upk, qk = cell_state(
                al * T3 + (1.0 - al) * base, uk, pk, up_prev, L, kq, V, h, law, coef, temp_dep, T_law, branch, ug
            )
            ug = upk
            a = base
            ra = c_own * qk
            nev = 1
            Tb = base
            rb = ra
            converged = ra < tol or not temp_dep
            if not converged:
                # climb from the cold side: fixed-point steps, accelerated by the secant of r while r stays
                # positive (at most 10 fixed-point steps), so that the lowest root above base is found
                Tb = base + ra
                tk, el, upk, qk = cell_state(
                    al * T3 + (1.0 - al) * Tb, uk, pk, up_prev, L, kq, V, h, law, coef, temp_dep, T_law, branch, ug
                )
                ug = upk
                rb = base + c_own * qk - Tb
                nev += 1
                while rb >= tol and nev < maxit:
                    slope = (rb - ra) / (Tb - a)
                    step = rb
                    if slope < 0.0:
                        step = min(max(-rb / slope, rb), 10.0 * rb)
                    a = Tb
                    ra = rb
                    Tb = Tb + step
                    tk, el, upk, qk = cell_state(
                        al * T3 + (1.0 - al) * Tb, uk, pk, up_prev, L, kq, V, h, law, coef, temp_dep, T_law, branch, ug
                    )
                    ug = upk
                    rb = base + c_own * qk - Tb
                    nev += 1
                converged = abs(rb) < tol
                side = 0
                while not converged and nev < maxit:
                    Tc = Tb - rb * (Tb - a) / (rb - ra)
                    tk, el, upk, qk = cell_state(
                        al * T3 + (1.0 - al) * Tc, uk, pk, up_prev, L, kq, V, h, law, coef, temp_dep, T_law, branch, ug
                    )
                    ug = upk
                    rc = base + c_own * qk - Tc
                    nev += 1
                    if rc * rb < 0.0:
                        a = Tb
                        ra = rb
                        side = 0
                    else:
                        side += 1
                        if side > 1:
                            ra *= 0.5
                    Tb = Tc
                    rb = rc
                    converged = abs(rb) < tol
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
    return nonconv


@njit(cache=True, fastmath=True, error_model="numpy")
def fastsim_kernel(x, xlead, y, dx, p, xi, eta, phi, L1, L2, L3, mu0, A, B, V, falling, px, py, sx, sy):
    """Kalker's FASTSIM on strips, cells from the leading edge. Tractions in the direction of the creepages.

    x: cell centres (ny, nx) from the front; p: traction bound pressure; friction μ0 (constant) or
    μ(w) = μ0[(1 − A) e^(−B w) + A] with the local slip speed w (falling). Outputs px, py [Pa] and the slip
    velocity components sx, sy [m/s].
    """
    ny, nx = x.shape
    for j in range(ny):
        h = dx[j]
        tx = 0.0
        ty = 0.0
        xprev = xlead[j]
        for k in range(nx):
            d = xlead[j] - x[j, 0] if k == 0 else h
            xm = 0.5 * (xprev + x[j, k])
            xprev = x[j, k]
            if h <= 0.0 or p[j, k] <= 0.0:
                px[j, k] = 0.0
                py[j, k] = 0.0
                sx[j, k] = 0.0
                sy[j, k] = 0.0
                tx = 0.0
                ty = 0.0
                continue
            tx += d * (xi / L1 - phi * y[j] / L3)
            ty += d * (eta / L2 + phi * xm / L3)
            mag = math.sqrt(tx * tx + ty * ty)
            g = mu0 * p[j, k]
            if mag > g:
                ex = tx / mag
                ey = ty / mag
                leff = math.sqrt((L1 * ex) ** 2 + (L2 * ey) ** 2)
                if falling:
                    lo = mu0 * A * p[j, k]
                    hi = g
                    for _ in range(50):
                        mid = 0.5 * (lo + hi)
                        wv = V * leff * (mag - mid) / d
                        hm = mid - mu0 * ((1.0 - A) * math.exp(-B * wv) + A) * p[j, k]
                        if hm > 0.0:
                            hi = mid
                        else:
                            lo = mid
                        if hi - lo < 1e-10 * g:
                            break
                    g = 0.5 * (lo + hi)
                nx_ = g * ex
                ny_ = g * ey
                sx[j, k] = V * L1 * (tx - nx_) / d
                sy[j, k] = V * L2 * (ty - ny_) / d
                tx = nx_
                ty = ny_
            else:
                sx[j, k] = 0.0
                sy[j, k] = 0.0
            px[j, k] = tx
            py[j, k] = ty
