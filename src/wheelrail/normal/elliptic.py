"""Complete elliptic integrals of the first and second kind, K(m) and E(m), with the parameter m = k².

Hertz's ellipse and the Kik–Piotrowski strip integrals need them on scalars and short arrays. The compiled-ahead
kernel (:mod:`wheelrail.normal._elliptic_kernel`: Cephes' approximations, the algorithm behind
``scipy.special.ellipk``/``ellipe``) is used when it is built, so that a command need not import
``scipy.special`` (≈ 0.2 s); otherwise ``scipy.special`` computes them. The two agree to a few units in the last
place (tested).
"""

from __future__ import annotations

import numpy as np

from wheelrail import _aot


def complete_elliptic(m):
    """K(m) and E(m).

    Parameters
    ----------
    m : float or array_like
        Parameter m = k² in [0, 1]; NaN outside. [-]

    Returns
    -------
    (K, E) : tuple of float or ndarray
        K(m) = ∫₀^{π/2} (1 − m sin²θ)^(−1/2) dθ (∞ at m = 1) and E(m) = ∫₀^{π/2} (1 − m sin²θ)^(1/2) dθ
        (DLMF 19.2.8). [-]
    """
    a = np.asarray(m, float)
    flat = np.ascontiguousarray(a.reshape(-1))
    k, e = np.empty_like(flat), np.empty_like(flat)
    fn = _aot.kernel("complete_elliptic")
    if fn is None or fn(flat, k, e) is None:
        from scipy.special import ellipe, ellipk

        inside = (flat >= 0.0) & (flat <= 1.0)
        k, e = np.where(inside, ellipk(flat), np.nan), np.where(inside, ellipe(flat), np.nan)
    k, e = k.reshape(a.shape), e.reshape(a.shape)
    return (k[()], e[()]) if a.ndim == 0 else (k, e)
