"""Polach's creep-force method for wheel–rail contact (no temperature).

References
----------
.. [1] O. Polach, "Creep forces in simulations of traction vehicles running on adhesion limit", Wear 258 (2005)
   992–1000, doi:10.1016/j.wear.2004.03.046.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from wheelrail.kalker import Flexibilities
    from wheelrail.normal.patch import ContactGrid

import math
from dataclasses import dataclass

import numpy as np

from wheelrail import _validate as check
from wheelrail.citations import cite
from wheelrail.errors import InputError
from wheelrail.tangential.friction import falling_friction
from wheelrail.tangential.result import TangentialResult
from wheelrail.tangential.state import RollingState

__all__ = ["PolachParameters", "polach", "polach_force_coefficient", "falling_friction"]


@dataclass(frozen=True)
class PolachParameters:
    """Coefficients of Polach's method.

    Parameters
    ----------
    mu0, A, B : float
        Falling friction μ = μ0 [(1 − A) e^(−B w) + A]. [-], [-], [s/m]
    kA, kS : float
        Reduction factors of the initial slope in the adhesion and slip areas. [-]
    """

    mu0: float
    A: float
    B: float
    kA: float
    kS: float

    def __post_init__(self):
        check.positive("mu0", self.mu0, "-")
        check.in_range("A", self.A, 0.0, 1.0, "-")
        check.non_negative("B", self.B, "s/m")
        check.in_range("kA", self.kA, 0.0, 1.0, "-", low_open=True)
        check.in_range("kS", self.kS, 0.0, 1.0, "-", low_open=True)
        if self.kS > self.kA:
            raise InputError(f"Polach's method needs kS <= kA (kS = {self.kS}, kA = {self.kA})")

    @classmethod
    def from_values(cls, values: dict) -> PolachParameters:
        keys = ("mu0", "A", "B", "kA", "kS")
        unknown = sorted(set(values) - set(keys))
        missing = [k for k in keys if k not in values]
        if unknown or missing:
            raise InputError(f"Polach needs exactly {', '.join(keys)} (unknown: {unknown}, missing: {missing})")
        return cls(**{k: values[k] for k in keys})


def polach_force_coefficient(
    creepage: ArrayLike,
    speed: float,
    load: float,
    a: float,
    b: float,
    c11: float,
    shear_modulus: float,
    mu0: float,
    A: float,
    B: float,
    kA: float,
    kS: float,
):
    """Longitudinal creep-force coefficient F/N of Polach's method (pure longitudinal creepage).

    Parameters
    ----------
    creepage : float or array_like
        Longitudinal creepage s = w/V. [-]
    speed : float
        Speed V to which the creepage refers (slip speed w = |s| V). [m/s]
    load : float
        Normal force N. [N]
    a, b : float
        Semi-axes of the (equivalent) contact ellipse. [m]
    c11 : float
        Kalker's coefficient. [-]
    shear_modulus : float
        G. [Pa]
    mu0, A, B : float
        Falling friction, see :func:`falling_friction`. [-], [-], [s/m]
    kA, kS : float
        Reduction factors of the initial slope in the adhesion and slip area (kS ≤ kA ≤ 1). [-]

    Returns
    -------
    float or ndarray
        F/N with the sign of the creepage. [-]

    Notes
    -----
    ε = G π a b c11 |s| / (4 N μ) (the gradient of the tangential stress in the adhesion area, with Polach's
    C = 3 G c11/(8a)), and

    .. math:: \\frac{F}{N} = \\frac{2\\mu}{\\pi}\\left[\\frac{k_A \\varepsilon}{1 + (k_A\\varepsilon)^2}
              + \\arctan(k_S \\varepsilon)\\right]

    (Polach [1]_, Eqs. 7, 13–14).
    """
    check.positive("Polach load", load, "N")
    check.positive("Polach speed", speed, "m/s")
    cite("Polach2005")
    s = np.asarray(creepage, float)
    mu = falling_friction(np.abs(s) * speed, mu0, A, B)
    eps = shear_modulus * math.pi * a * b * c11 * np.abs(s) / (4.0 * load * mu)
    f = 2.0 * mu / math.pi * (kA * eps / (1.0 + (kA * eps) ** 2) + np.arctan(kS * eps))
    out = np.sign(s) * f
    return out[()] if out.ndim == 0 else out


def polach(
    grid: ContactGrid,
    flexibilities: Flexibilities,
    state: RollingState,
    parameters: PolachParameters,
    options: Any = None,
    *,
    entry_temperature: float | None = None,
    displacement: np.ndarray | None = None,
) -> TangentialResult:
    """Polach's method on one patch, in the common signature of the tangential models.

    Parameters
    ----------
    grid : wheelrail.normal.ContactGrid
        Gives the normal load N = Σ p ΔA and (through ``grid.patch``) the equivalent ellipse a, b, Kalker's c11
        and the shear modulus.
    flexibilities : wheelrail.kalker.Flexibilities
        Not used (Polach's method takes Kalker's c11); accepted for the common signature.
    state : RollingState
        Polach's creepage is ξ = w/v with the slip speed w = |ξ| v (Polach refers the creepage to the vehicle
        speed, as the glossary does).
    parameters : PolachParameters
    options : None
        Polach's method has no options.
    entry_temperature : float, optional
        Not used (no temperature). [°C]
    displacement : None
        Polach's method is steady; a transient displacement is refused.

    Returns
    -------
    TangentialResult
        Forces only (no maps); the dissipated power is |F_x w|.
    """
    if not isinstance(state, RollingState):
        raise InputError("polach needs a RollingState (vehicle and wheel speed)")
    if not state.is_pure_longitudinal:
        raise InputError("wheelrail's Polach method handles longitudinal creepage only")
    if displacement is not None:
        raise InputError("Polach's method is steady: it takes no transient bristle displacement")
    if not isinstance(parameters, PolachParameters):
        raise InputError("polach needs PolachParameters (mu0, A, B, kA, kS)")
    patch = getattr(grid, "patch", None)
    if patch is None:
        raise InputError("Polach's method needs a grid made by Patch.grid (it reads the patch's ellipse)")
    a, b = patch.equivalent_ellipse
    load = grid.load
    c = parameters
    f = (
        float(
            polach_force_coefficient(
                state.creepage,
                state.vehicle_speed,
                load,
                a,
                b,
                patch.kalker.c11,
                patch.shear_modulus,
                c.mu0,
                c.A,
                c.B,
                c.kA,
                c.kS,
            )
        )
        * load
    )
    return TangentialResult(
        model="polach", force_x=f, normal_load=load, dissipated_power=abs(f * state.sliding_speed), grid=grid
    )
