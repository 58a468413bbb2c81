"""Transient bristle kinematics and the wheel's slow tread temperature."""

from __future__ import annotations

import math

import numpy as np

from wheelrail.materials import STEEL, Material

__all__ = ["transient_displacement", "WheelThermalMemory"]


def transient_displacement(distance, rolling_speed: float, step_ends, sliding_speeds):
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


class WheelThermalMemory:
    """Slow (bulk) tread temperature of the wheel (spec ecf §10.6).

    The wheel passes the contact every 2πR/vw; its share α of the frictional power, spread over the running band
    (circumference 2πR × patch width), heats the tread like a constant-area source on a semi-infinite body:
    T_w(t) = T0 + 2/(√π β_w) Σ_j q̄_j [√(t − t_{j−1}) − √(t − t_j)]. The rail is always fresh. No cooling other
    than conduction into the wheel is modelled (an upper bound).
    """

    def __init__(self, ambient: float, radius: float, band_width: float, wheel: Material = STEEL):
        self.ambient = float(ambient)
        self.area = 2 * math.pi * radius * band_width
        self.beta = wheel.effusivity
        self.t_edges = [0.0]
        self.fluxes: list[float] = []

    def temperature(self, t: float) -> float:
        """Tread temperature at time t (heat of the completed steps). [°C]"""
        if not self.fluxes:
            return self.ambient
        te = np.asarray(self.t_edges)
        q = np.asarray(self.fluxes)
        a = np.sqrt(np.maximum(t - te[:-1], 0.0)) - np.sqrt(np.maximum(t - te[1:], 0.0))
        return self.ambient + 2.0 / (math.sqrt(math.pi) * self.beta) * float(np.dot(q, a))

    def add(self, t_end: float, wheel_power: float) -> None:
        """Record the mean power into the wheel over the step ending at t_end. [s], [W]"""
        self.t_edges.append(float(t_end))
        self.fluxes.append(float(wheel_power) / self.area)
