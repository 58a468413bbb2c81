"""What a wheel-slide-protection controller can measure: the speed sensors of the axles and, where one is fitted,
a ground-speed sensor (docs/closed-loop.md §5.1)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wheelrail import _validate as check
from wheelrail.errors import InputError

__all__ = ["SpeedSensors", "phonic_wheel_resolution"]


def phonic_wheel_resolution(teeth: int, wheel_radius: float, gate_time: float) -> float:
    """Speed resolution of a phonic wheel read by counting its teeth over a gate time: one tooth per gate,
    2π r/(Z t_g).

    Parameters
    ----------
    teeth : int
        Z, teeth on the wheel. [-]
    wheel_radius : float
        r. [m]
    gate_time : float
        t_g. [s]

    Returns
    -------
    float
        The speed one tooth stands for. [m/s]

    Systems in service time the edges instead, which resolves far finer at speed; this is the coarse bound.

    Examples
    --------
    >>> round(phonic_wheel_resolution(100, 0.46, 0.1), 4)
    0.289
    """
    check.whole("teeth", teeth, 1, 100000)
    check.positive("wheel_radius", wheel_radius, "m")
    check.positive("gate_time", gate_time, "s")
    return 2.0 * math.pi * wheel_radius / (teeth * gate_time)


@dataclass(frozen=True)
class SpeedSensors:
    """The sensors of a stop.

    Each axle's sensor gives the wheel's mean circumferential speed over the last controller period, rounded to
    ``resolution`` and with Gaussian noise of standard deviation ``noise``; the controller derives the wheel's
    deceleration from two samples. A ground-speed sensor (``radar``, e.g. a Doppler radar) gives the vehicle's
    speed with its own noise; without one no controller sees the vehicle's speed. The defaults are ideal sensors
    and no radar. Noise is drawn from a generator seeded with ``seed``, so runs repeat exactly.

    Parameters
    ----------
    resolution : float
        Quantisation step of the wheel speeds (0: none; :func:`phonic_wheel_resolution` gives a tooth counter's).
        [m/s]
    noise : float
        Standard deviation of the wheel speeds' noise. [m/s]
    radar : bool
        A ground-speed sensor is fitted.
    radar_noise : float
        Standard deviation of its noise. [m/s]
    seed : int
        Seed of the noise. [-]
    """

    resolution: float = 0.0
    noise: float = 0.0
    radar: bool = False
    radar_noise: float = 0.0
    seed: int = 0

    def __post_init__(self):
        r = check.non_negative("sensor resolution", self.resolution, "m/s")
        if 0.0 < r < 1e-6:  # (a tooth counter resolves some mm/s; below a µm/s the quantisation overflows)
            raise InputError(f"sensor resolution={r:g} m/s: give 0 (none) or at least 1e-6 m/s")
        check.non_negative("sensor noise", self.noise, "m/s")
        check.non_negative("radar noise", self.radar_noise, "m/s")
        check.whole("seed", self.seed, 0, 2**63 - 1)

    @property
    def noisy(self) -> bool:
        return self.noise > 0.0 or (self.radar and self.radar_noise > 0.0)

    def generator(self) -> np.random.Generator:
        return np.random.default_rng(self.seed)

    def describe(self) -> dict:
        return {
            "resolution_mps": self.resolution,
            "noise_mps": self.noise,
            "radar": self.radar,
            "radar_noise_mps": self.radar_noise,
            "seed": self.seed,
        }
