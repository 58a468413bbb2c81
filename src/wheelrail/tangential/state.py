"""The rolling state of one wheel on its rail: the one kinematic input of every tangential model.

The definitions are those of ``docs/glossary.md``:

* vehicle speed v: speed of the wheel centre over the rail (= speed of the rail surface relative to the
  contact); [m/s]
* wheel speed v_w = ω r: circumferential speed of the wheel surface relative to the contact; [m/s]
* sliding speed w = v − v_w, positive in braking; [m/s]
* rolling speed V = (v + v_w)/2, the speed at which material passes through the contact; [m/s]
* creepage ξ = w / v, positive in braking, referred to the vehicle speed (the reference paper's definition);
  [-]
* Kalker's creepage ξ_K = w / V (FASTSIM, Kalker's theory): ξ_K = ξ / (1 − ξ/2). [-]

Lateral creepage η and spin φ are carried for the models that use them (FASTSIM); they are referred to the
rolling speed, as in Kalker's theory.
"""

from __future__ import annotations

from dataclasses import dataclass

from wheelrail import _validate as check
from wheelrail.errors import InputError

__all__ = ["RollingState"]


#: the largest spin creepage a rolling state may have [1/m] (sin γ / r is at most about 2.5 1/m on a 0.4 m wheel)
SPIN_LIMIT = 100.0


@dataclass(frozen=True)
class RollingState:
    """Vehicle and wheel speeds of one wheel (and, optionally, lateral creepage and spin).

    Parameters
    ----------
    vehicle_speed : float
        v > 0. [m/s]
    wheel_speed : float
        v_w > 0; v_w < v in braking. [m/s]
    lateral_creepage : float
        η, lateral sliding speed over the rolling speed. [-]
    spin : float
        φ, spin creepage. [1/m]

    Examples
    --------
    >>> s = RollingState.from_creepage(83.3, 0.04)
    >>> round(s.creepage, 6), round(s.wheel_speed, 3), round(s.rolling_speed, 3)
    (0.04, 79.968, 81.634)
    """

    vehicle_speed: float
    wheel_speed: float
    lateral_creepage: float = 0.0
    spin: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "vehicle_speed", check.positive("vehicle_speed", self.vehicle_speed, "m/s"))
        object.__setattr__(self, "wheel_speed", check.positive("wheel_speed", self.wheel_speed, "m/s"))
        lat = check.in_range("lateral_creepage", self.lateral_creepage, -1.0, 1.0, "-", low_open=True, high_open=True)
        object.__setattr__(self, "lateral_creepage", lat)
        # |φ| = |sin γ| / r: a few 1/m even on a flange; SPIN_LIMIT leaves a wide margin
        object.__setattr__(self, "spin", check.in_range("spin", self.spin, -SPIN_LIMIT, SPIN_LIMIT, "1/m"))

    @classmethod
    def from_creepage(
        cls, vehicle_speed: float, creepage: float, lateral_creepage: float = 0.0, spin: float = 0.0
    ) -> RollingState:
        """The state with creepage ξ = (v − v_w)/v at vehicle speed v; ξ must lie in (−100, 100) %."""
        v = check.positive("vehicle_speed", vehicle_speed, "m/s")
        xi = check.real("creepage", creepage, "-")
        if not -1.0 < xi < 1.0:
            raise InputError(f"creepage={creepage!r} must lie in (-100, 100) % (as a fraction: (-1, 1))")
        return cls(v, v * (1.0 - xi), lateral_creepage, spin)

    @classmethod
    def from_kalker_creepage(
        cls, rolling_speed: float, kalker_creepage: float, lateral_creepage: float = 0.0, spin: float = 0.0
    ) -> RollingState:
        """The state with Kalker's creepage ξ_K = w/V at rolling speed V (|ξ_K| < 2)."""
        V = check.positive("rolling_speed", rolling_speed, "m/s")
        xk = check.real("kalker_creepage", kalker_creepage, "-")
        if not -2.0 < xk < 2.0:
            raise InputError(f"Kalker creepage {kalker_creepage!r} must lie in (-2, 2)")
        w = xk * V
        return cls(V + 0.5 * w, V - 0.5 * w, lateral_creepage, spin)

    @property
    def sliding_speed(self) -> float:
        """w = v − v_w (positive in braking). [m/s]"""
        return self.vehicle_speed - self.wheel_speed

    @property
    def rolling_speed(self) -> float:
        """V = (v + v_w)/2. [m/s]"""
        return 0.5 * (self.vehicle_speed + self.wheel_speed)

    @property
    def creepage(self) -> float:
        """ξ = w / v. [-]"""
        return self.sliding_speed / self.vehicle_speed

    @property
    def kalker_creepage(self) -> float:
        """ξ_K = w / V, the longitudinal creepage of Kalker's theory. [-]"""
        return self.sliding_speed / self.rolling_speed

    @property
    def is_pure_longitudinal(self) -> bool:
        """No lateral creepage and no spin."""
        return self.lateral_creepage == 0.0 and self.spin == 0.0
