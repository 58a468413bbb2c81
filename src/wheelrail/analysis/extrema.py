"""Characteristic points of adhesion–creepage curves (pure numpy; used by calibration and braking analysis)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["local_extrema", "loading_points"]


def local_extrema(y: ArrayLike, min_prominence: float = 0.0):
    """Indices of strict local maxima and minima of a sampled curve (plateaus count once, at their middle).

    Parameters
    ----------
    y : array_like
        Samples. [any]
    min_prominence : float
        A maximum/minimum pair whose difference is smaller than this is dropped (noise). [same as y]

    Returns
    -------
    maxima, minima : list of int
    """
    y = np.asarray(y, float)
    n = len(y)
    if n < 3:
        return [], []
    # compress plateaus
    keep = np.concatenate(([True], np.diff(y) != 0))
    idx = np.flatnonzero(keep)
    yy = y[idx]
    d = np.sign(np.diff(yy))
    maxima, minima = [], []
    for k in range(1, len(yy) - 1):
        if d[k - 1] > 0 and d[k] < 0:
            maxima.append(k)
        elif d[k - 1] < 0 and d[k] > 0:
            minima.append(k)

    # map back to the middle of each plateau
    def middle(k):
        lo = idx[k]
        hi = idx[k + 1] - 1 if k + 1 < len(idx) else n - 1
        return (lo + hi) // 2

    maxima = [middle(k) for k in maxima]
    minima = [middle(k) for k in minima]
    if min_prominence > 0:
        ext = sorted([(i, "max") for i in maxima] + [(i, "min") for i in minima])
        changed = True
        while changed and len(ext) > 1:
            changed = False
            for a in range(len(ext) - 1):
                if abs(y[ext[a][0]] - y[ext[a + 1][0]]) < min_prominence:
                    del ext[a : a + 2]
                    changed = True
                    break
        maxima = [i for i, t in ext if t == "max"]
        minima = [i for i, t in ext if t == "min"]
    return maxima, minima


def loading_points(creepage: ArrayLike, mu: ArrayLike, min_prominence: float = 5e-4) -> dict:
    """First peak A, the dip B after it and the second peak C of a loading (rising-creepage) curve.

    Parameters
    ----------
    creepage, mu : array_like
        Increasing creepage and the adhesion coefficient. [-]
    min_prominence : float
        Smallest rise/fall that counts as a feature. [-]

    Returns
    -------
    dict
        ``{"A": i or None, "B": i or None, "C": i or None}`` indices into the arrays. A curve that only rises
        and saturates has A (if it has a maximum) but no B and C; a monotone curve has none.
    """
    mu = np.asarray(mu, float)
    maxima, minima = local_extrema(mu, min_prominence)
    out = {"A": None, "B": None, "C": None}
    if not maxima:
        return out
    out["A"] = maxima[0]
    after = [i for i in minima if i > maxima[0]]
    if after:
        out["B"] = after[0]
        later = [i for i in maxima if i > after[0]]
        if later:
            out["C"] = later[0]
    return out
