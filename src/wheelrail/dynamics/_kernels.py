"""Compiled kernels of the closed loop: map interpolation and the integration of the axles over one control period.

Imported lazily (numba). Every array is one entry per axle unless said otherwise.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_FM = {"contract", "arcp", "nsz", "afn"}


@njit(cache=True, fastmath=_FM)
def _bracket(ax, x):
    n = ax.size
    if n == 1:
        return 0, 0.0
    if x <= ax[0]:
        return 0, 0.0
    if x >= ax[n - 1]:
        return n - 2, 1.0
    i = np.searchsorted(ax, x) - 1
    return i, (x - ax[i]) / (ax[i + 1] - ax[i])


@njit(cache=True, fastmath=_FM)
def map_lookup(xs, vs, ts, mu, tmax, xi, v, T):
    """(μ, ∂μ/∂ξ, T_max) interpolated linearly (μ odd in ξ; held beyond the last creepage node)."""
    sign = 1.0
    if xi < 0.0:
        sign = -1.0
        xi = -xi
    i, fx = _bracket(xs, xi)
    j, fv = _bracket(vs, v)
    l, ft = _bracket(ts, T)
    nv = vs.size
    nt = ts.size
    j1 = j + 1 if nv > 1 else j
    l1 = l + 1 if nt > 1 else l
    m0 = 0.0
    m1 = 0.0
    t0 = 0.0
    t1 = 0.0
    for jj, wv in ((j, 1.0 - fv), (j1, fv)):
        for ll, wt in ((l, 1.0 - ft), (l1, ft)):
            w = wv * wt
            m0 += w * mu[i, jj, ll]
            m1 += w * mu[i + 1, jj, ll]
            t0 += w * tmax[i, jj, ll]
            t1 += w * tmax[i + 1, jj, ll]
    dmu = (m1 - m0) / (xs[i + 1] - xs[i])
    if xi >= xs[xs.size - 1]:
        dmu = 0.0
    return sign * (m0 + fx * (m1 - m0)), dmu, t0 + fx * (t1 - t0)


@njit(cache=True, fastmath=_FM)
def integrate(
    v,
    omega,
    torque,
    temp,
    map_index,
    hold_target,
    xs,
    vs,
    ts,
    mu_tables,
    tmax_tables,
    period,
    r,
    J,
    axle_load,
    mass,
    res_a,
    res_b,
    res_c,
    res_grad,
    dxi_max,
    v_stop,
    v_reg,
    out_xi,
    out_mu,
    out_force,
    out_torque,
    out_tmax,
    out_power,
    energy,
):
    """Integrate the vehicle speed and the wheel speeds over one control period with exponential (ETD1) substeps.

    Wheel k: J dω/dt = r F_k − T_k with F_k = μ(ξ_k, v, T_k) N (N the axle load), linearised in ω each substep,
    ω ← ω + f (e^{λh} − 1)/λ, λ = −(r² N/(J v)) ∂μ/∂ξ: exact for the linearisation, so the stable branch (λ < 0) is
    stiff-stable and the unstable branch (λ > 0) grows at its true rate; substeps keep |Δξ| ≤ ``dxi_max``. Vehicle:
    M dv/dt = −Σ F_k − R(v) (explicit; it changes slowly). ``hold_target`` > 0 holds that creepage exactly (the
    ideal controller) while the torque it needs lies in [0, torque]. Outputs (period means, per axle) go to
    ``out_*``; ``energy`` accumulates [brake, contact, resistance] works [J]. Returns (v, distance, time
    integrated, substeps).
    """
    n = omega.size
    t = 0.0
    dist = 0.0
    steps = 0
    for k in range(n):
        out_xi[k] = 0.0
        out_mu[k] = 0.0
        out_force[k] = 0.0
        out_torque[k] = 0.0
        out_tmax[k] = 0.0
        out_power[k] = 0.0
    F = np.zeros(n)
    lam = np.zeros(n)
    xi = np.zeros(n)
    mu = np.zeros(n)
    tm = np.zeros(n)
    while t < period and v > v_stop:
        vr = max(v, v_reg)
        ftot = 0.0
        h = period - t
        for k in range(n):
            xi[k] = (v - r * omega[k]) / vr
            m, dm, tt = map_lookup(xs, vs, ts, mu_tables[map_index[k]], tmax_tables[map_index[k]], xi[k], v, temp[k])
            mu[k] = m
            tm[k] = tt
            F[k] = m * axle_load
            ftot += F[k]
            lam[k] = -(r * r * axle_load / (J * vr)) * dm
            f = r * F[k] - torque[k]
            if omega[k] <= 0.0 and f <= 0.0:
                continue  # locked: the brake holds the wheel at rest, its creepage stays 1
            if hold_target[k] > 0.0 and xi[k] >= hold_target[k] - 1e-9:
                continue  # held exactly by the ideal controller
            rate = abs((r / vr) * f / J)
            if rate * h > dxi_max:
                h = dxi_max / rate
        h = max(h, 1e-7)
        acc = -(ftot + res_a + res_b * v + res_c * v * v + res_grad) / mass
        v_new = v + acc * h
        if v_new < 0.0:
            v_new = 0.0
        vm = 0.5 * (v + v_new)
        for k in range(n):
            tq = torque[k]
            w_old = omega[k]
            held = False
            if hold_target[k] > 0.0 and xi[k] >= hold_target[k] - 1e-9:
                target = v_new * (1.0 - hold_target[k]) / r
                mt, dmt, ttt = map_lookup(
                    xs, vs, ts, mu_tables[map_index[k]], tmax_tables[map_index[k]], hold_target[k], v, temp[k]
                )
                need = r * mt * axle_load - J * (target - w_old) / h
                if 0.0 <= need <= torque[k]:
                    omega[k] = target
                    tq = need
                    F[k] = mt * axle_load
                    mu[k] = mt
                    tm[k] = ttt
                    xi[k] = hold_target[k]
                    held = True
            if not held:
                f = (r * F[k] - tq) / J
                x = lam[k] * h
                phi = h if abs(x) < 1e-8 else math.expm1(x) / lam[k]
                w_new = w_old + f * phi
                if w_new < 0.0:
                    w_new = 0.0
                wmax = 1.5 * v_new / r + 1e-9
                if w_new > wmax:
                    w_new = wmax
                omega[k] = w_new
            wm = 0.5 * (w_old + omega[k])
            slip = vm - r * wm
            energy[0] += tq * wm * h
            energy[1] += F[k] * slip * h
            out_xi[k] += xi[k] * h
            out_mu[k] += mu[k] * h
            out_force[k] += F[k] * h
            out_torque[k] += tq * h
            out_tmax[k] += tm[k] * h
            out_power[k] += F[k] * slip * h
        energy[2] += (res_a + res_b * v + res_c * v * v + res_grad) * vm * h
        dist += vm * h
        v = v_new
        t += h
        steps += 1
    if t > 0.0:
        for k in range(n):
            out_xi[k] /= t
            out_mu[k] /= t
            out_force[k] /= t
            out_torque[k] /= t
            out_tmax[k] /= t
            out_power[k] /= t
    return v, dist, t, steps
