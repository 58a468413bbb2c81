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


def _runs(mask):
    """(start, stop) index pairs of the runs of True in a boolean array."""
    d = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    return list(zip(np.flatnonzero(d == 1).tolist(), np.flatnonzero(d == -1).tolist()))


_SADDLE = 1e-7  # a local maximum of f this much above both neighbouring minima splits a region into lobes [m]


def _lobes(f, a0, a1):
    """Split the run [a0, a1) of interpenetration at the saddles (local maxima) of f between its lobes."""
    seg = f[a0:a1]
    if seg.size < 5:
        return [(a0, a1)]
    d = np.diff(seg)
    peaks = [k for k in range(1, seg.size - 1) if d[k - 1] > 0 and d[k] <= 0]
    cuts, start = [], 0
    for k in peaks:
        left = seg[start:k].min()
        right = seg[k:].min()
        if seg[k] - max(left, right) > _SADDLE:
            cuts.append(k)
            start = k
    edges = [a0] + [a0 + k for k in cuts] + [a1]
    return list(zip(edges[:-1], edges[1:]))


def kpec_epsilon(s, separation, rolling_radius, contact_modulus):
    """Return a function δ ↦ ε(s) for KPEC, corrected region by region.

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
    Every run of rigid interpenetration f < δ, split at the saddles of f into lobes, is a region with its own
    minimum f_i and approach δ_i = δ − f_i (docs/model.md §2.6):

    1. the ε = 0.5 part of the region around its minimum (f − f_i < δ_i/2) gives y_sta, y_end, their middle y_m and
       an equivalent lateral curvature B = 0.5 δ_i / ((y_end − y_sta)/2)² (floored at 1e-4 mm⁻¹); A = 1/(2R);
    2. the Hertz semi-axes a, b for (A, B) at the approach δ_i;
    3. ε_i(y) = [A a² − (A a² − B b²)((y − y_m)/b)²]/δ_i, clipped to [0, 1], and on the region
       ε(y) δ = f_i + ε_i(y) δ_i. For h = Ax² + By² this gives x² ≤ a²(1 − y²/b²): the Hertz ellipse.

    Correcting each region on its own keeps a second region (a flange root) that one correction about the first
    contact point would suppress, and splitting at the saddles keeps N(δ) continuous when two regions meet.
    """
    cite("CONTACT")
    A = 0.5 / rolling_radius
    f = np.asarray(separation, float)

    def eps_of(delta):
        eps = np.full_like(s, 0.5)
        for a0, a1 in _runs(f < delta):
            for b0, b1 in _lobes(f, a0, a1):
                seg = slice(b0, b1)
                j = b0 + int(np.argmin(f[seg]))
                fi = float(f[j])
                di = delta - fi
                inner = [r for r in _runs(f[seg] - fi < 0.5 * di) if r[0] <= j - b0 < r[1]]
                if not inner or inner[0][1] - inner[0][0] < 3:
                    eps[seg] = (fi + 0.5 * di) / delta
                    continue
                k0, k1 = b0 + inner[0][0], b0 + inner[0][1] - 1
                y_sta, y_end = s[k0], s[k1]
                ym = 0.5 * (y_sta + y_end)
                B = max(0.5 * di / (0.5 * (y_end - y_sta)) ** 2, _B_FLOOR)
                hz = hertz_for_approach(A, B, di, contact_modulus)
                a, b = hz.a, hz.b
                ei = np.clip((A * a * a - (A * a * a - B * b * b) * ((s[seg] - ym) / b) ** 2) / di, 0.0, 1.0)
                eps[seg] = (fi + ei * di) / delta
        return eps

    return eps_of
