"""Elastic and thermal material constants of wheel and rail steel.

Defaults follow the reference paper's case and the CONTACT examples (E = 210 GPa, ν = 0.28; λ = 50 W/(m K),
ρ = 7850 kg/m³, c = 450 J/(kg K): CONTACT ``examples/ertz_temperature.inp``, see
``docs/model.md``). All values in SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from wheelrail import _validate as check
from wheelrail.errors import InputError

__all__ = ["Material", "STEEL", "combined_elastic", "CombinedElastic"]


@dataclass(frozen=True)
class Material:
    """Isotropic linear-elastic, heat-conducting material.

    Parameters
    ----------
    youngs_modulus : float
        Young's modulus E. [Pa]
    poisson_ratio : float
        Poisson's ratio ν. [-]
    conductivity : float
        Thermal conductivity λ. [W/(m K)]
    density : float
        Density ρ. [kg/m³]
    heat_capacity : float
        Specific heat capacity c. [J/(kg K)]
    shear_yield : float
        Yield stress in shear k, for the elastic-limit check of a normal contact (a wheel or rail steel of
        σ_y ≈ 600 MPa, k = σ_y/√3 ≈ 350 MPa; a typical value, not a measured grade). [Pa]
    """

    youngs_modulus: float = 210e9
    poisson_ratio: float = 0.28
    conductivity: float = 50.0
    density: float = 7850.0
    heat_capacity: float = 450.0
    shear_yield: float = 350e6

    def __post_init__(self):
        checks = {
            "youngs_modulus": self.youngs_modulus > 0,
            "poisson_ratio": 0.0 <= self.poisson_ratio < 0.5,
            "conductivity": self.conductivity > 0,
            "density": self.density > 0,
            "heat_capacity": self.heat_capacity > 0,
            "shear_yield": self.shear_yield > 0,
        }
        for name, ok in checks.items():
            value = getattr(self, name)
            if not (check.is_real(value) and math.isfinite(value) and ok):
                allowed = "0 <= nu < 0.5" if name == "poisson_ratio" else "a finite positive number"
                raise InputError(f"material {name}={value!r} is not allowed: must be {allowed}")

    @property
    def shakedown_pressure(self) -> float:
        """4 k, the shakedown limit of the peak pressure of a free-rolling contact (Johnson 1985, §9.3: line contact,
        kinematic hardening); above it repeated passes deform the surface plastically. [Pa]"""
        return 4.0 * self.shear_yield

    @property
    def shear_modulus(self) -> float:
        """Shear modulus G = E / (2 (1 + ν)). [Pa]"""
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def diffusivity(self) -> float:
        """Thermal diffusivity κ = λ / (ρ c). [m²/s]"""
        return self.conductivity / (self.density * self.heat_capacity)

    @property
    def effusivity(self) -> float:
        """Thermal effusivity β = √(λ ρ c). [W s^½ / (m² K)]"""
        return math.sqrt(self.conductivity * self.density * self.heat_capacity)


STEEL = Material()


@dataclass(frozen=True)
class CombinedElastic:
    """Combined elastic constants of a pair of bodies (Kalker's conventions).

    Attributes
    ----------
    shear_modulus : float
        Combined shear modulus G, 1/G = (1/G1 + 1/G2)/2. [Pa]
    poisson_ratio : float
        Combined Poisson ratio ν = G (ν1/G1 + ν2/G2)/2. [-]
    contact_modulus : float
        Contact modulus E* with 1/E* = (1-ν1²)/E1 + (1-ν2²)/E2; for equal bodies E/(2(1-ν²)). [Pa]
    """

    shear_modulus: float
    poisson_ratio: float
    contact_modulus: float


def combined_elastic(wheel: Material = STEEL, rail: Material = STEEL) -> CombinedElastic:
    """Combined elastic constants of wheel and rail.

    Parameters
    ----------
    wheel, rail : Material
        The two bodies. [-]

    Returns
    -------
    CombinedElastic

    Notes
    -----
    Kalker's combination (CONTACT user guide, "material parameters"):
    1/G = (1/G1 + 1/G2)/2, ν = G (ν1/G1 + ν2/G2)/2, and the contact modulus
    1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2 (Johnson, Contact Mechanics, Eq. 4.22).

    Examples
    --------
    >>> round(combined_elastic().contact_modulus / 1e9, 2)
    113.93
    """
    g1, g2 = wheel.shear_modulus, rail.shear_modulus
    g = 2.0 / (1.0 / g1 + 1.0 / g2)
    nu = 0.5 * g * (wheel.poisson_ratio / g1 + rail.poisson_ratio / g2)
    inv_e = (1 - wheel.poisson_ratio**2) / wheel.youngs_modulus + (1 - rail.poisson_ratio**2) / rail.youngs_modulus
    return CombinedElastic(shear_modulus=g, poisson_ratio=nu, contact_modulus=1.0 / inv_e)
