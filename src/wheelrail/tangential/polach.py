"""Polach's creep-force method for wheel–rail contact (no temperature).

References
----------
.. [1] O. Polach, "Creep forces in simulations of traction vehicles running on adhesion limit", Wear 258 (2005)
   992–1000, doi:10.1016/j.wear.2004.03.046.
.. [2] O. Polach, "A fast wheel-rail forces calculation computer code", Vehicle System Dynamics 33 (suppl.)
   (1999) 728–739 (combined creepage and the spin correction).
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

__all__ = ["PolachParameters", "polach", "polach_force_coefficient", "polach_forces", "falling_friction"]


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


def polach_forces(
    creepage: float,
    lateral_creepage: float,
    spin: float,
    speed: float,
    load: float,
    a: float,
    b: float,
    kalker: Any,
    shear_modulus: float,
    mu0: float,
    A: float,
    B: float,
    kA: float,
    kS: float,
) -> tuple[float, float]:
    """Longitudinal and lateral creep-force coefficients (F_x/N, F_y/N) of Polach's method with combined
    creepage and spin.

    Parameters
    ----------
    creepage, lateral_creepage : float
        s_x = ξ and s_y = η. [-]
    spin : float
        φ. [1/m]
    speed : float
        Speed to which the creepages refer; the slip speed is w = s_C · speed. [m/s]
    load, a, b, shear_modulus, mu0, A, B, kA, kS :
        As :func:`polach_force_coefficient`.
    kalker : KalkerCoefficients
        c11, c22 and c23 of the ellipse. [-]

    Returns
    -------
    (float, float)
        F_x/N and F_y/N, with the signs of the creepages (docs/glossary.md). [-]

    Notes
    -----
    Polach [2]_: the lateral creepage is corrected for spin, s_yC = s_y + φ a where that is larger in magnitude than
    s_y (else s_y); s_C = √(s_x² + s_yC²). The force F of :func:`polach_force_coefficient` is evaluated with s_C,
    c_jj = √((c11 s_x/s)² + (c22 s_y/s)²) (s = √(s_x² + s_y²)) and μ(s_C · speed), and directed along (s_x, s_y)/s_C.
    The spin adds

    .. math:: F_{yS} = -\\frac{9}{16} a N \\mu K_M \\left[1 + 6.3(1 - e^{-a/b})\\right] \\frac{\\varphi}{s_C},\\quad
              K_M = |\\varepsilon_M|\\left(\\frac{\\delta^3}{3} - \\frac{\\delta^2}{2} + \\frac{1}{6}\\right)
              - \\frac{1}{3}\\sqrt{(1 - \\delta^2)^3}

    with δ = (ε_M² − 1)/(ε_M² + 1) and ε_M = (8/3) G b √(ab) c23 |s_yC| / (N μ [1 + 6.3(1 − e^{−a/b})]); for small
    creepage it tends to Kalker's G a b √(ab) c23 φ. The reduction factors kA, kS act on F only (as published).
    """
    cite("Polach2005", "Polach1999")
    sx, sy, phi = float(creepage), float(lateral_creepage), float(spin)
    syc = sy + phi * a if abs(sy + phi * a) > abs(sy) else sy
    sc = math.hypot(sx, syc)
    if sc == 0.0:
        return 0.0, 0.0
    mu = float(falling_friction(sc * speed, mu0, A, B))
    s = math.hypot(sx, sy)
    fx = fy = 0.0
    if s > 0.0:  # Eq. 4.3 with c_jj and s_C in place of c11 and ξ
        cjj = math.hypot(kalker.c11 * sx / s, kalker.c22 * sy / s)
        f = float(polach_force_coefficient(sc, speed, load, a, b, cjj, shear_modulus, mu0, A, B, kA, kS))
        fx, fy = f * sx / sc, f * sy / sc
    if phi != 0.0:
        ks = 1.0 + 6.3 * (1.0 - math.exp(-a / b))
        em = 8.0 / 3.0 * shear_modulus * b * math.sqrt(a * b) * kalker.c23 * abs(syc) / (load * mu * ks)
        d = (em * em - 1.0) / (em * em + 1.0)
        km = abs(em) * (d**3 / 3.0 - d * d / 2.0 + 1.0 / 6.0) - math.sqrt(max(1.0 - d * d, 0.0) ** 3) / 3.0
        fy += -9.0 / 16.0 * a * mu * km * ks * phi / sc
    return fx, fy


def polach(
    grid: ContactGrid,
    flexibilities: Flexibilities,
    state: RollingState,
    parameters: PolachParameters,
    options: Any = None,
    *,
    entry_temperature: float | None = None,
    displacement: np.ndarray | None = None,
    water_temperature: float | None = None,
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
        Polach's creepage is ξ = w/v with the slip speed w = s_C v (Polach refers the creepage to the vehicle
        speed, as the glossary does); the lateral creepage and spin (referred to the rolling speed V in wheelrail)
        are referred to v too, η V/v and φ V/v, and enter as in :func:`polach_forces`.
    parameters : PolachParameters
    options : None
        Polach's method has no options.
    entry_temperature, water_temperature : float, optional
        Not used (no temperature). [°C]
    displacement : None
        Polach's method is steady; a transient displacement is refused.

    Returns
    -------
    TangentialResult
        Forces only (no maps; Polach's method gives no spin moment: ``moment_z`` is NaN unless the state is pure
        longitudinal, where it is 0); the dissipated power is F · (sliding velocity) = (|F_x ξ| + |F_y η|) v.
    """
    if not isinstance(state, RollingState):
        raise InputError("polach needs a RollingState (vehicle and wheel speed)")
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
    v = state.vehicle_speed
    ref = state.rolling_speed / v  # η and φ are referred to V: Polach refers every creepage to v
    fx, fy = polach_forces(state.creepage, state.lateral_creepage * ref, state.spin * ref, v, load, a, b,
                           patch.kalker, patch.shear_modulus, c.mu0, c.A, c.B, c.kA, c.kS)  # fmt: skip
    mz = 0.0 if state.is_pure_longitudinal else math.nan  # Polach's method gives no spin moment
    fx, fy = fx * load, fy * load
    power = abs(fx * state.creepage) * v + abs(fy * state.lateral_creepage) * state.rolling_speed
    return TangentialResult(
        model="polach", force_x=fx, force_y=fy, moment_z=mz, normal_load=load, dissipated_power=power, grid=grid
    )


def polach_parameters(params, default: str = "wet") -> tuple:
    """Polach's parameter choice as (parameters, {}, set name, provenance): a set name or ``.toml`` file (None:
    ``default``), a :class:`~wheelrail.parameters.ParameterSet`, :class:`PolachParameters` or a dict."""
    from wheelrail.parameters import ParameterSet

    if params is None or isinstance(params, (str, ParameterSet)):
        ps = params if isinstance(params, ParameterSet) else ParameterSet(params or default, "polach")
        return PolachParameters.from_values(ps.coefficients), {}, ps.name, ps.provenance
    if isinstance(params, PolachParameters):
        return params, {}, None, {}
    if isinstance(params, dict):
        return PolachParameters.from_values(params), {}, None, {}
    raise InputError("Polach parameters: a set name, a ParameterSet, PolachParameters or a dict")
