"""KPEC: the Kik–Piotrowski method with ellipse correction (Vollebregt, CONTACT).

The constant ε of KP is replaced by a lateral profile ε(y) chosen so that an elliptic gap gives exactly the
Hertz ellipse (and so Hertz pressure, approach and area).

References
----------
.. [1] E. A. H. Vollebregt, CONTACT (open source), ``src/m_snorm.f90`` routines ``snorm_kpec_method`` and
   ``kpec_equiv_ellipse``; user guide §"Fast or detailed solution". GitHub eve70a/CONTACT commit d431cdb.
"""

from __future__ import annotations

import numpy as np

from wheelrail.citations import cite
from wheelrail.normal.hertz import hertz_for_approach

__all__ = ["kpec_epsilon"]

_B_FLOOR = 0.1  # 1e-4 1/mm, CONTACT's floor on the equivalent lateral curvature [1/m]


def kpec_epsilon(s, separation, rolling_radius, contact_modulus):
    """Return a function δ ↦ ε(s) for KPEC.

    Parameters
    ----------
    s, separation : ndarray
        Lateral grid and separation f(s) with its minimum at s = 0. [m]
    rolling_radius : float
        Wheel radius at the contact point. [m]
    contact_modulus : float
        E*. [Pa]

    Notes
    -----
    1. The KP region for ε = 0.5 around the point of first contact gives y_sta, y_end, their middle y_m and an
       equivalent lateral curvature B = 0.5 δ / ((y_end − y_sta)/2)² (floored at 1e-4 mm⁻¹); A = 1/(2R).
    2. The Hertz semi-axes a, b for (A, B) at the approach δ.
    3. ε(y) = [A a² − (A a² − B b²)((y − y_m)/b)²]/δ, clipped to [0, 1]. For h = Ax² + By² this gives
       x² ≤ a²(1 − y²/b²): the Hertz ellipse.
    """
    cite("CONTACT")
    A = 0.5 / rolling_radius
    j0 = int(np.argmin(separation))

    def eps_of(delta):
        inside = 0.5 * delta - separation > 0
        if not inside[j0]:
            return np.full_like(s, 0.5)
        # the run containing the point of first contact
        outside = np.flatnonzero(~inside)
        k = np.searchsorted(outside, j0)
        k0 = outside[k - 1] + 1 if k > 0 else 0
        k1 = outside[k] - 1 if k < len(outside) else len(s) - 1
        if k1 - k0 < 2:
            return np.full_like(s, 0.5)
        y_sta, y_end = s[k0], s[k1]
        ym = 0.5 * (y_sta + y_end)
        B = max(0.5 * delta / (0.5 * (y_end - y_sta)) ** 2, _B_FLOOR)
        hz = hertz_for_approach(A, B, delta, contact_modulus)
        a, b = hz.a, hz.b
        eps = (A * a * a - (A * a * a - B * b * b) * ((s - ym) / b) ** 2) / delta
        return np.clip(eps, 0.0, 1.0)

    return eps_of
