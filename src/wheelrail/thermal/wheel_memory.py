"""The wheel's slow (bulk) tread temperature: the thermal memory of a braked wheel (docs/model.md §6.5)."""

from __future__ import annotations

import math

import numpy as np

from wheelrail.materials import STEEL, Material

__all__ = ["WheelThermalMemory"]


class WheelThermalMemory:
    """Slow tread temperature of a wheel that passes the contact every 2πR/v_w.

    The wheel's share α of the frictional power, spread over the running band (circumference 2πR × patch width),
    heats the tread like a constant-area source on a semi-infinite body:
    T_w(t) = T0 + 2/(√π β_w) Σ_j q̄_j [√(t − t_{j−1}) − √(t − t_j)]. No cooling other than conduction into the
    wheel is modelled (an upper bound). Evaluating it costs O(steps so far).

    Parameters
    ----------
    ambient : float
        Initial tread temperature. [°C]
    radius : float
        Wheel rolling radius. [m]
    band_width : float
        Width of the running band (the patch width). [m]
    wheel : Material

    Examples
    --------
    >>> m = WheelThermalMemory(25.0, 0.46, 0.02)
    >>> m.add(1.0, 1e5)
    >>> m.temperature(1.0) > 25.0
    True
    """

    def __init__(self, ambient: float, radius: float, band_width: float, wheel: Material = STEEL):
        self.ambient = float(ambient)
        self.area = 2 * math.pi * radius * band_width
        self.beta = wheel.effusivity
        self._edges = [0.0]
        self._fluxes: list[float] = []

    def temperature(self, t: float) -> float:
        """Tread temperature (heat of the completed steps).

        Parameters
        ----------
        t : float
            Time. [s]

        Returns
        -------
        float
            [°C]
        """
        if not self._fluxes:
            return self.ambient
        te = np.asarray(self._edges)
        q = np.asarray(self._fluxes)
        a = np.sqrt(np.maximum(t - te[:-1], 0.0)) - np.sqrt(np.maximum(t - te[1:], 0.0))
        return self.ambient + 2.0 / (math.sqrt(math.pi) * self.beta) * float(np.dot(q, a))

    def add(self, t_end: float, wheel_power: float) -> None:
        """Record the mean power into the wheel over a step.

        Parameters
        ----------
        t_end : float
            When the step ends. [s]
        wheel_power : float
            The mean power into the wheel. [W]
        """
        self._edges.append(float(t_end))
        self._fluxes.append(float(wheel_power) / self.area)
