"""Transient bristle kinematics: the displacement a bristle has collected on its way through the patch
(docs/model.md §5.2)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from wheelrail.normal.patch import ContactGrid

import math

import numpy as np

__all__ = ["transient_displacement", "SlidingHistory"]


def transient_displacement(distance: ArrayLike, rolling_speed: float, step_ends: ArrayLike, sliding_speeds: ArrayLike):
    """Bristle displacement u(s, t_n) = ∫ w dt over the bristle's stay in the patch (reference paper Eqs. 9–11).

    Parameters
    ----------
    distance : array_like
        Distance s of the bristle from the leading edge. [m]
    rolling_speed : float
        V, taken constant over one transit (s/V ≈ 0.15 ms). [m/s]
    step_ends : array_like
        Ends t_k of the time steps so far, increasing; the last one is t_n. [s]
    sliding_speeds : array_like
        w_k, constant on (t_{k−1}, t_k]. [m/s]

    Returns
    -------
    ndarray
        u. [m]

    Notes
    -----
    The bristle entered at t0 = t_n − s/V; u = Σ_k w_k max(0, min(t_k, t_n) − max(t_{k−1}, t0)). When the last
    step is longer than the transit time, u = w_n s/V: the steady passage.

    Examples
    --------
    >>> round(float(transient_displacement(0.01, 10.0, [1.0, 2.0], [0.0, 1.0])), 12)  # steady: w s/V
    0.001
    """
    s = np.asarray(distance, float)
    te = np.asarray(step_ends, float)
    w = np.asarray(sliding_speeds, float)
    tn = te[-1]
    t0 = tn - s / rolling_speed
    ts = np.concatenate(([-np.inf], te[:-1]))
    u = np.zeros_like(s)
    # only the steps that overlap the oldest entry time matter
    k0 = max(0, int(np.searchsorted(te, np.min(t0))) - 1)
    for k in range(k0, len(te)):
        lo = np.maximum(ts[k], t0)
        u += w[k] * np.maximum(0.0, te[k] - lo)
    return u


class SlidingHistory:
    """The sliding speeds of the time steps so far, to give each step its bristle displacements.

    Examples
    --------
    >>> h = SlidingHistory()
    >>> h.append(0.0, 1.0); h.append(0.01, 1.0)
    >>> h.is_steady(transit_time=1.5e-4)
    True
    """

    def __init__(self):
        self._t: list[float] = []
        self._w: list[float] = []

    def append(self, step_end: float, sliding_speed: float) -> None:
        """Record a step.

        Parameters
        ----------
        step_end : float
            When the step ends. [s]
        sliding_speed : float
            w over the step. [m/s]
        """
        self._t.append(float(step_end))
        self._w.append(float(sliding_speed))

    def is_steady(self, transit_time: float, upto: int | None = None) -> bool:
        """Step ``upto`` (default the last) is at least as long as the transit: every bristle in the patch
        entered during it.

        Parameters
        ----------
        transit_time : float
            The time a surface point takes to cross the patch. [s]
        upto : int, optional
            The step (default the last).

        Returns
        -------
        bool
        """
        n = len(self._t) if upto is None else upto + 1
        if n < 2:
            return True
        return self._t[n - 1] - self._t[n - 2] >= transit_time

    def displacement(self, grid: ContactGrid, rolling_speed: float, upto: int | None = None):
        """Bristle displacements at a step, or ``None`` for a steady passage (the models compute u = w s/V
        themselves).

        Parameters
        ----------
        grid : ContactGrid
        rolling_speed : float
            V. [m/s]
        upto : int, optional
            The step (default the last).

        Returns
        -------
        ndarray or None
            u, grid order. [m]
        """
        transit = grid.max_distance / rolling_speed if rolling_speed > 0 else math.inf
        if self.is_steady(transit, upto):
            return None
        n = len(self._t) if upto is None else upto + 1
        return transient_displacement(grid.distance_from_leading_edge, rolling_speed, self._t[:n], self._w[:n])
