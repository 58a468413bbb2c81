"""1-D flash temperature under a moving heat source (Péclet number ≫ 10).

A surface point of a body that moves through the contact at speed v has been heated for the time s/v, s being
its distance from the leading edge. Heat conducts only normal to the surface (semi-infinite body), so

.. math::
    T(t) = T_\\text{start}
         + \\frac{1}{\\sqrt{\\pi\\lambda\\rho c}} \\int_{t_0}^{t} \\frac{q(t')}{\\sqrt{t-t'}}\\,dt'

(reference paper Eqs. 18–19). Requiring the same surface temperature of wheel and rail at every s splits the
frictional power q into q_w = α q and q_r = (1 − α) q with α = β_w√v_w / (β_w√v_w + β_r√v_r), β = √(λρc), and
gives one kernel in the distance s:

.. math:: \\Delta T(s) = \\frac{2}{\\sqrt{\\pi}(\\beta_w\\sqrt{v_w} + \\beta_r\\sqrt{v_r})}
          \\sum_j q_j\\left[\\sqrt{s - s_{j-1}} - \\sqrt{s - s_j}\\right]

for q piecewise constant on cells (s_{j−1}, s_j] (docs/model.md §6).

References
----------
.. [1] M. Ertz, K. Knothe, "A comparison of analytical and numerical methods for the calculation of temperatures
   in wheel/rail contact", Wear 253 (2002) 498–508, doi:10.1016/S0043-1648(02)00068-5.
.. [2] E. A. H. Vollebregt, CONTACT ``src/m_temperature.f90`` (same kernel; CONTACT weights a cell's own heat
   with 2√(Δx/2)), GitHub eve70a/CONTACT commit d431cdb.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from wheelrail.errors import InputError
from wheelrail.materials import STEEL, Material
from wheelrail.registry import Registry

__all__ = [
    "HEAT_PARTITIONS",
    "heat_partition",
    "entry_temperature",
    "kernel_constant",
    "kernel_weights",
    "flash_temperature",
    "constant_flux_temperature",
]


def _alpha_speed(vw, vr, bw, br):
    return bw * np.sqrt(vw) / (bw * np.sqrt(vw) + br * np.sqrt(vr))


def _alpha_effusivity(vw, vr, bw, br):
    return np.full(np.broadcast(vw, vr).shape, bw / (bw + br))


def _alpha_half(vw, vr, bw, br):
    return np.full(np.broadcast(vw, vr).shape, 0.5)


#: heat-partition rules: name -> alpha(v_w, v_r, b_w, b_r), description, ``code`` (the closed loop's compiled
#: kernel's number for the rule, wheelrail.dynamics._records.HP_*)
HEAT_PARTITIONS = Registry("heat-partition rule")
HEAT_PARTITIONS.register(
    "speed",
    _alpha_speed,
    "equal surface temperatures: alpha = b_w sqrt(v_w) / (b_w sqrt(v_w) + b_r sqrt(v)) (default)",
    code=0,
)
HEAT_PARTITIONS.register("effusivity", _alpha_effusivity, "alpha = b_w / (b_w + b_r) (CONTACT's choice)", code=1)
HEAT_PARTITIONS.register("half", _alpha_half, "alpha = 1/2", code=2)


def _speeds(wheel_speed, rail_speed):
    vw = np.asarray(wheel_speed, float)
    vr = np.asarray(rail_speed, float)
    if np.any(vw <= 0) or np.any(vr <= 0) or not (np.all(np.isfinite(vw)) and np.all(np.isfinite(vr))):
        raise InputError("wheel and rail surface speeds must be finite and positive [m/s]")
    return vw, vr


def heat_partition(
    wheel_speed: ArrayLike, rail_speed: ArrayLike, wheel: Material = STEEL, rail: Material = STEEL, mode: str = "speed"
):
    """Fraction α of the frictional power that flows into the wheel.

    Parameters
    ----------
    wheel_speed : float or array_like
        Circumferential speed of the wheel surface relative to the contact, v_w. [m/s]
    rail_speed : float or array_like
        Speed of the rail surface relative to the contact (vehicle speed), v_0. [m/s]
    wheel, rail : Material
    mode : {"speed", "effusivity", "half"}
        ``"speed"`` (default): α = β_w√v_w/(β_w√v_w + β_r√v_0), equal surface temperatures (docs/model.md §6.2;
        the reference paper lists λ, κ, v_w and v_0 as the variables of its α); ``"effusivity"``: α = β_w/(β_w +
        β_r), CONTACT's choice; ``"half"``: α = ½.

    Returns
    -------
    float or ndarray
        α. [-]

    Examples
    --------
    >>> round(float(heat_partition(0.7 * 83.3, 83.3)), 3)
    0.456
    """
    bw, br = wheel.effusivity, rail.effusivity
    if mode == "speed" and isinstance(wheel_speed, float) and isinstance(rail_speed, float):
        if wheel_speed > 0 and rail_speed > 0 and math.isfinite(wheel_speed) and math.isfinite(rail_speed):
            # one pair of speeds (a time step): the same formula without numpy's per-call cost
            sw = bw * math.sqrt(wheel_speed)
            return sw / (sw + br * math.sqrt(rail_speed))
    rule = HEAT_PARTITIONS[mode]  # (an unknown name: one line listing the rules)
    vw, vr = _speeds(wheel_speed, rail_speed)
    a = rule.function(vw, vr, bw, br)
    return a[()] if np.ndim(a) == 0 else a


def entry_temperature(wheel_temperature: ArrayLike, rail_temperature: ArrayLike, partition: ArrayLike):
    """Temperature at which both surfaces enter the contact when they arrive at different temperatures.

    The 1-D kernel assumes one surface temperature for wheel and rail (docs/model.md §6.2); when the wheel's tread
    is warmer than the rail (thermal memory), the two are mixed with the heat partition α, the weight each body
    has in the common surface temperature: T_entry = α T_w + (1 − α) T_r.

    Parameters
    ----------
    wheel_temperature, rail_temperature : float or array_like
        Temperatures of the wheel tread and of the rail ahead of the contact. [°C]
    partition : float or array_like
        α, the wheel's share of the heat (:func:`heat_partition`). [-]

    Returns
    -------
    float or ndarray
        T_entry. [°C]

    Examples
    --------
    >>> entry_temperature(45.0, 25.0, 0.5)
    35.0
    """
    if all(type(v) is float for v in (wheel_temperature, rail_temperature, partition)):  # a time step's scalars
        return partition * wheel_temperature + (1.0 - partition) * rail_temperature
    a = np.asarray(partition, float)
    out = a * np.asarray(wheel_temperature, float) + (1.0 - a) * np.asarray(rail_temperature, float)
    return float(out) if out.ndim == 0 else out


def kernel_constant(
    wheel_speed: ArrayLike, rail_speed: ArrayLike, wheel: Material = STEEL, rail: Material = STEEL, mode: str = "speed"
) -> float:
    """K such that ΔT = K Σ_j q_j [√(s − s_{j−1}) − √(s − s_j)]. [K m^(3/2)/W]

    Parameters
    ----------
    wheel_speed, rail_speed : float
        Surface speeds v_w, v_0. [m/s]
    wheel, rail : Material
    mode : str
        Heat partition, see :func:`heat_partition`.

    Notes
    -----
    K = 2/(√π(β_w√v_w + β_r√v_0)) for the speed-dependent partition. For another partition α (``effusivity``,
    CONTACT's, or ``half``) the kernel is CONTACT's: the wheel's share crosses the patch at the rolling speed
    V = (v_w + v_0)/2, K = 2α/(√π β_w √V) (docs/model.md §6.3).
    """
    if isinstance(wheel_speed, float) and isinstance(rail_speed, float) and wheel_speed > 0 and rail_speed > 0:
        vw, vr = wheel_speed, rail_speed
    else:
        vw, vr = (float(v) for v in _speeds(wheel_speed, rail_speed))
    if mode == "speed":
        return 2.0 / (math.sqrt(math.pi) * (wheel.effusivity * math.sqrt(vw) + rail.effusivity * math.sqrt(vr)))
    alpha = float(heat_partition(vw, vr, wheel, rail, mode))
    V = 0.5 * (vw + vr)  # CONTACT's kernel: both surfaces cross the patch at the rolling speed
    return 2.0 * alpha / (math.sqrt(math.pi) * wheel.effusivity * math.sqrt(V))


def kernel_weights(n: int, dx: float, own_weight: float = 1.0) -> np.ndarray:
    """Lower-triangular matrix W with ΔT_k = K Σ_i W[k, i] q_i at cell centres of a uniform strip.

    Parameters
    ----------
    n : int
        Cells along the strip, numbered from the leading edge. [-]
    dx : float
        Cell length. [m]
    own_weight : float
        Factor on a cell's own contribution √(Δx/2): 1 is the exact piecewise-constant kernel, 2 reproduces
        CONTACT's weighting (docs/model.md §6.3). [-]

    Returns
    -------
    ndarray, shape (n, n)
        W[k, i] = √Δx (√(k − i + ½) − √(k − i − ½)) for i < k, W[k, k] = own_weight·√(Δx/2). [√m]
    """
    k = np.arange(n)
    d = k[:, None] - k[None, :]
    with np.errstate(invalid="ignore"):
        w = np.sqrt(dx) * (np.sqrt(np.maximum(d + 0.5, 0)) - np.sqrt(np.maximum(d - 0.5, 0)))
    w = np.where(d > 0, w, 0.0)
    w[k, k] = own_weight * math.sqrt(0.5 * dx)
    return w


def flash_temperature(
    q: ArrayLike,
    dx: ArrayLike,
    wheel_speed: ArrayLike,
    rail_speed: ArrayLike,
    entry_temperature: float = 0.0,
    wheel: Material = STEEL,
    rail: Material = STEEL,
    own_weight: float = 1.0,
    mode: str = "speed",
):
    """Surface temperature at the cell centres of strips under a given frictional power density.

    Parameters
    ----------
    q : array_like, shape (..., n)
        Frictional power density per cell, cells ordered from the leading edge. [W/m²]
    dx : float or array_like, shape (...)
        Cell length of each strip. [m]
    wheel_speed, rail_speed : float
        v_w, v_0. [m/s]
    entry_temperature : float
        Temperature of the surfaces entering the contact. [°C]
    wheel, rail : Material
        Thermal properties of the two bodies.
    own_weight : float
        See :func:`kernel_weights`. [-]
    mode : {"speed", "effusivity", "half"}
        Heat partition, see :func:`heat_partition`.

    Returns
    -------
    ndarray, shape like q
        Temperature. [°C]

    Examples
    --------
    Constant flux reproduces ΔT = K q √s at the last cell centre:

    >>> import numpy as np
    >>> T = flash_temperature(np.full(100, 1e8), 1e-4, 80.0, 80.0)
    >>> K = kernel_constant(80.0, 80.0)
    >>> bool(abs(T[-1] / (K * 1e8 * np.sqrt(99.5e-4)) - 1) < 1e-12)
    True
    """
    q = np.asarray(q, float)
    n = q.shape[-1]
    K = kernel_constant(wheel_speed, rail_speed, wheel, rail, mode)
    dx = np.broadcast_to(np.asarray(dx, float), q.shape[:-1])
    unit = kernel_weights(n, 1.0, own_weight)
    flat_q = q.reshape(-1, n)
    flat_dx = dx.reshape(-1)
    res = (flat_q @ unit.T) * np.sqrt(flat_dx)[:, None]
    return entry_temperature + K * res.reshape(q.shape)


def constant_flux_temperature(
    q: float,
    distance: ArrayLike,
    wheel_speed: float,
    rail_speed: float,
    wheel: Material = STEEL,
    rail: Material = STEEL,
):
    """Analytic ΔT = 2 q √s / (√π (β_w√v_w + β_r√v_0)) for a constant flux over a distance.

    Parameters
    ----------
    q : float
        The flux into both surfaces together. [W/m²]
    distance : float or array_like
        s from the leading edge. [m]
    wheel_speed, rail_speed : float
        v_w and v_0. [m/s]
    wheel, rail : Material
        Their thermal properties (β = √(k ρ c)).

    Returns
    -------
    ndarray
        ΔT. [K]
    """
    return kernel_constant(wheel_speed, rail_speed, wheel, rail) * q * np.sqrt(np.asarray(distance, float))
