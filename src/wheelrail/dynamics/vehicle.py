"""The braked vehicle: its axles, their inertia and positions, and the running resistance (docs/closed-loop.md).

Defaults describe one high-speed trailer car; every number that is not from the reference paper is an assumption,
named as such (docs/closed-loop.md §1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wheelrail import _validate as check
from wheelrail.constants import GRAVITY
from wheelrail.errors import InputError

__all__ = ["Vehicle"]


#: the rotational inertia a wheelset may have [kg m^2]
AXLE_INERTIA_RANGE = (10.0, 1e4)


@dataclass(frozen=True)
class Vehicle:
    """A vehicle (or a train of ``cars`` identical cars) of braked axles.

    Parameters
    ----------
    axles_per_car : int
        Axles of one car (default 4: two two-axle bogies). [-]
    cars : int
        Identical cars in the train. [-]
    axle_mass : float
        Mass per axle: the static axle load (the paper's 14 t). [kg]
    wheel_radius : float
        Rolling radius r of every wheel (0.46 m, the paper's nominal wheel). [m]
    axle_inertia : float
        Rotational inertia J of a wheelset with its brake discs (assumption: 120 kg m², a high-speed trailer axle
        with three or four discs). [kg m²]
    rotating_mass_allowance : float
        Mass of other rotating parts, as a fraction of the vehicle mass, added to the translational inertia only
        (gearboxes, motors; 0 for a trailer whose wheelsets are modelled by J). [-]
    bogie_wheelbase : float
        Axle distance within a bogie (assumption: 2.5 m). [m]
    bogie_distance : float
        Distance of the bogie centres (assumption: 17.5 m). [m]
    car_length : float
        Length over couplers (assumption: 25 m). [m]
    davis_a, davis_b, davis_c : float
        Running resistance R = A + B v + C v², each coefficient **per axle** so that the resistance scales with the
        vehicle the axles carry (assumptions of the order published for high-speed cars: A = 10 N per tonne of
        axle mass, B = 0, C = 0.045 N/(km/h)² ≈ 0.58 N s²/m² per axle, i.e. 0.18 N/(km/h)² for a car of four
        axles). [N], [N s/m], [N s²/m²]
    gradient : float
        Track gradient, rise over run (positive uphill). [-]
    """

    axles_per_car: int = 4
    cars: int = 1
    axle_mass: float = 14000.0
    wheel_radius: float = 0.46
    axle_inertia: float = 120.0
    rotating_mass_allowance: float = 0.0
    bogie_wheelbase: float = 2.5
    bogie_distance: float = 17.5
    car_length: float = 25.0
    davis_a: float | None = None
    davis_b: float = 0.0
    davis_c: float = 0.045 * 3.6**2
    gradient: float = 0.0

    def __post_init__(self):
        check.whole("axles_per_car", self.axles_per_car, 1, 16)
        check.whole("cars", self.cars, 1, 40)
        check.positive("axle_mass", self.axle_mass, "kg")
        check.positive("wheel_radius", self.wheel_radius, "m")
        # 10 kg m^2 (a light wheelset is ~100) to 10^4: outside, the creepage-step limit needs sub-microsecond steps
        # or the wheel hardly responds (AXLE_INERTIA_RANGE)
        check.in_range("axle_inertia", self.axle_inertia, *AXLE_INERTIA_RANGE, "kg m^2")
        check.in_range("rotating_mass_allowance", self.rotating_mass_allowance, 0.0, 1.0, "-")
        check.non_negative("bogie_wheelbase", self.bogie_wheelbase, "m")
        check.non_negative("bogie_distance", self.bogie_distance, "m")
        check.positive("car_length", self.car_length, "m")
        if self.davis_a is not None:
            check.non_negative("davis_a", self.davis_a, "N")
        check.non_negative("davis_b", self.davis_b, "N s/m")
        check.non_negative("davis_c", self.davis_c, "N s^2/m^2")
        check.in_range("gradient", self.gradient, -0.1, 0.1, "-")
        if self.axles_per_car % 2 and self.axles_per_car > 1:
            raise InputError("axles_per_car must be 1 or even (axles in bogies)")

    @property
    def n_axles(self) -> int:
        return self.axles_per_car * self.cars

    @property
    def mass(self) -> float:
        """Translational mass of the train. [kg]"""
        return self.n_axles * self.axle_mass

    @property
    def inertial_mass(self) -> float:
        """Mass for the translational equation, with the allowance for other rotating parts. [kg]"""
        return self.mass * (1.0 + self.rotating_mass_allowance)

    @property
    def equivalent_mass(self) -> float:
        """Mass a brake must decelerate: the translational mass with its allowance plus the wheelsets' rotation,
        M (1 + allowance) + n J/r² (the brake's demand is on this mass, docs/closed-loop.md §2). [kg]"""
        return self.inertial_mass + self.n_axles * self.axle_inertia / self.wheel_radius**2

    @property
    def axle_load(self) -> float:
        """Static normal load of one axle (both wheels). [N]"""
        return self.axle_mass * GRAVITY

    @property
    def axle_positions(self) -> np.ndarray:
        """Distance of every axle behind the leading one (axles of a car in two bogies). [m]"""
        if self.axles_per_car == 1:
            car = np.zeros(1)
        else:
            half = self.axles_per_car // 2
            bogie = np.arange(half) * self.bogie_wheelbase
            car = np.concatenate([bogie, bogie + self.bogie_distance])
        return np.concatenate([car + k * self.car_length for k in range(self.cars)])

    def resistance(self, speed) -> np.ndarray:
        """Running resistance plus gradient force, A + B v + C v² + M g sin θ (positive retards).

        Parameters
        ----------
        speed : float or array_like
            Vehicle speed v. [m/s]

        Returns
        -------
        ndarray
            The force. [N]
        """
        a, b, c, grad = self.resistance_coefficients()
        v = np.asarray(speed, float)
        return a + b * v + c * v * v + grad

    def resistance_coefficients(self) -> tuple[float, float, float, float]:
        """(A, B, C, gradient force) of the whole vehicle: the per-axle coefficients times the axles. [N], [N s/m],
        [N s²/m²], [N]"""
        n = self.n_axles
        a = 10.0 * self.axle_mass / 1000.0 if self.davis_a is None else self.davis_a
        return a * n, self.davis_b * n, self.davis_c * n, self.mass * GRAVITY * self.gradient

    def describe(self) -> dict:
        return {
            "n_axles": self.n_axles,
            "mass_kg": self.mass,
            "axle_load_N": self.axle_load,
            "wheel_radius_m": self.wheel_radius,
            "axle_inertia_kgm2": self.axle_inertia,
            "axle_positions_m": self.axle_positions.tolist(),
            "gradient": self.gradient,
        }
