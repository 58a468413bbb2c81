"""Complete elliptic integrals K(m) and E(m) by the arithmetic–geometric mean, vectorised in numpy.

K(m) = π / (2 AGM(1, √(1 − m))) and E(m) = K(m) (1 − Σ_n 2^(n−1) c_n²) with c_0² = m (Abramowitz & Stegun
17.6); quadratic convergence reaches machine precision in at most about a dozen steps for m ≤ 1 − 1e-16. The
parameter m is that of scipy.special.ellipk/ellipe (m = k²). Written here so that a contact run needs no
scipy.special (0.2 s to import).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["ellipk", "ellipe", "ellipke"]


def ellipke(m):
    """(K(m), E(m)) for 0 ≤ m < 1 (array or scalar; K = inf at m = 1, E(1) = 1)."""
    m = np.asarray(m, float)
    a = np.ones_like(m)
    b = np.sqrt(np.clip(1.0 - m, 0.0, None))
    s = 0.5 * m  # Σ 2^(n−1) c_n², n = 0
    c = np.sqrt(np.clip(m, 0.0, None))
    power = 0.5
    for _ in range(40):
        if np.all(np.abs(c) <= 1e-17 * np.abs(a)):
            break
        c = 0.5 * (a - b)
        a, b = 0.5 * (a + b), np.sqrt(a * b)
        power *= 2.0
        s = s + power * c * c
    with np.errstate(divide="ignore"):
        k = math.pi / (2.0 * a)
    k = np.where(m >= 1.0, np.inf, k)
    e = np.where(m >= 1.0, 1.0, k * (1.0 - s))
    return (k[()], e[()]) if k.ndim == 0 else (k, e)


def ellipk(m):
    """K(m), the complete elliptic integral of the first kind."""
    return ellipke(m)[0]


def ellipe(m):
    """E(m), the complete elliptic integral of the second kind."""
    return ellipke(m)[1]
