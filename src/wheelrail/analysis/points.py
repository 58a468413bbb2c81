"""Characteristic points A–E of a braking adhesion curve and stable/unstable phases (reference paper §3.1)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from wheelrail.analysis.extrema import loading_points

__all__ = ["find_points", "classify_segments", "POINT_NAMES"]

POINT_NAMES = ("A", "B", "C", "D", "E")


def find_points(creepage: ArrayLike, mu: ArrayLike, min_prominence: float = 5e-4) -> dict:
    """Indices of A–E in a loading–unloading time series.

    Parameters
    ----------
    creepage, mu : array_like
        Time series ξ(t), μ(t). [-]
    min_prominence : float
        Smallest rise or fall of μ that counts as a feature. [-]

    Returns
    -------
    dict
        ``{name: index or None}`` plus ``"missing": {name: reason}`` for points the curve does not have (they
        are reported, never invented).

    Notes
    -----
    Loading is up to the maximum creepage; D is where unloading starts (the last sample at the maximum, so a
    programme that dwells at its limit has its dwell on the loading side). A is the first maximum of μ on loading,
    B the minimum after it, C the maximum after B. E is the largest μ on unloading after D.
    """
    xi = np.asarray(creepage, float)
    mu = np.asarray(mu, float)
    # unloading starts at the last sample at the maximum creepage (programmes may dwell there)
    d = int(np.flatnonzero(xi >= xi.max() - 1e-12 * max(xi.max(), 1e-30))[-1])
    pts = loading_points(xi[: d + 1], mu[: d + 1], min_prominence)
    out = {k: pts[k] for k in ("A", "B", "C")}
    missing = {}
    for k in ("A", "B", "C"):
        if out[k] is None:
            missing[k] = {
                "A": "μ has no maximum on loading",
                "B": "no dip after the first peak",
                "C": "no second peak after the dip",
            }[k]
    # a point at the very end of the loading branch is not a peak (the curve may still be rising)
    for k in ("A", "C"):
        if out[k] is not None and out[k] >= d - 1:
            missing[k] = "the maximum lies at the end of loading"
            out[k] = None
    out["D"] = d
    if d < len(mu) - 2:
        e = d + 1 + int(np.argmax(mu[d + 1 :]))
        if mu[e] > mu[d] + min_prominence:
            out["E"] = e
        else:
            out["E"] = None
            missing["E"] = "μ does not rise after unloading starts"
    else:
        out["E"] = None
        missing["E"] = "the run has no unloading branch"
    out["missing"] = missing
    return out


def classify_segments(points: dict, time: ArrayLike, mu: ArrayLike) -> list[dict]:
    """Stable/unstable segments between consecutive points (the paper's definition).

    The paper calls a phase *stable* when the adhesion rises along it and *unstable* when it falls: on loading
    stable means dμ/dξ > 0 (B→C), on unloading dμ/dξ < 0 (D→E), i.e. dμ/dt > 0 in both. The segment from the
    start to the first point and the one after the last point are included.

    Parameters
    ----------
    points : dict
        Point name (A–E) -> index into the series, or None (:func:`find_points`).
    time : array_like
        t. [s]
    mu : array_like
        μ along the run. [-]

    Returns
    -------
    list of dict
        ``{"from", "to", "i0", "i1", "stable", "dmu"}`` for each segment.
    """
    mu = np.asarray(mu, float)
    names = ["start"] + [k for k in POINT_NAMES if points.get(k) is not None] + ["end"]
    idx = [0] + [points[k] for k in POINT_NAMES if points.get(k) is not None] + [len(mu) - 1]
    segs = []
    for a, b, i0, i1 in zip(names[:-1], names[1:], idx[:-1], idx[1:]):
        if i1 <= i0:
            continue
        dmu = float(mu[i1] - mu[i0])
        segs.append({"from": a, "to": b, "i0": int(i0), "i1": int(i1), "stable": bool(dmu > 0), "dmu": dmu})
    return segs
