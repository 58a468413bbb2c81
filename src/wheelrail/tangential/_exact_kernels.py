"""Compiled marches of the exact tangential solver (numba; built ahead of time with the other kernels).

Both march along x from the leading edge (the largest index) with the steady-state operator reduced to its diagonal
and its upstream neighbour (B τ ≈ b (τ_I − τ_{I+1})): ``exact_start`` solves that reduced problem with the traction
bound (the simplified theory with the flexibility of one element, the Newton iteration's start), ``exact_march``
applies the inverse of the reduced generalised Jacobian (the preconditioner of its linear systems). Arrays are
(nx, ny), x along axis 0.
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, error_model="numpy")
def exact_march(rx, ry, ex, ey, k, outside, vx, vy):
    """v = M⁻¹ r: v_I = r_I + T_I v_{I+1}, T = I in adhesion, k (I − e eᵀ) where the projection is active (slip;
    k = g/|z|, e = z/|z|, 0 outside the contact). Returns 0."""
    nx, ny = rx.shape
    for j in range(ny):
        ux = 0.0
        uy = 0.0
        for i in range(nx - 1, -1, -1):
            if outside[i, j] > 0.5:
                d = ex[i, j] * ux + ey[i, j] * uy
                ux = rx[i, j] + k[i, j] * (ux - ex[i, j] * d)
                uy = ry[i, j] + k[i, j] * (uy - ey[i, j] * d)
            else:
                ux = rx[i, j] + ux
                uy = ry[i, j] + uy
            vx[i, j] = ux
            vy[i, j] = uy
    return 0.0


@njit(cache=True, error_model="numpy")
def exact_start(wx, wy, g, c, tx, ty):
    """τ_I = P_g(τ_{I+1} + c∘w_I): adhesion where it fits under the bound g, else on the bound (c = 1/diag B per
    component). Returns 0."""
    nx, ny = wx.shape
    for j in range(ny):
        ux = 0.0
        uy = 0.0
        for i in range(nx - 1, -1, -1):
            zx = ux + c[0] * wx[i, j]
            zy = uy + c[1] * wy[i, j]
            m = math.sqrt(zx * zx + zy * zy)
            if m > g[i, j]:
                s = g[i, j] / m if m > 0.0 else 0.0
                zx *= s
                zy *= s
            ux = zx
            uy = zy
            tx[i, j] = ux
            ty[i, j] = uy
    return 0.0
