"""Polach's creep-force method for wheel–rail contact (no temperature).

References
----------
.. [1] O. Polach, "Creep forces in simulations of traction vehicles running on adhesion limit", Wear 258 (2005)
   992–1000, doi:10.1016/j.wear.2004.03.046.
"""

from __future__ import annotations

import math

import numpy as np

from wheelrail.citations import cite
from wheelrail.errors import InputError

__all__ = ["falling_friction", "polach_force_coefficient"]


def falling_friction(slip_speed, mu0: float, A: float, B: float):
    """Friction coefficient falling with the slip speed: μ = μ0 [(1 − A) e^(−B w) + A].

    Parameters
    ----------
    slip_speed : float or array_like
        Magnitude of the slip (sliding) speed w. [m/s]
    mu0 : float
        Friction coefficient at zero slip. [-]
    A : float
        Ratio of the friction at infinite slip to μ0. [-]
    B : float
        Exponential decrease rate. [s/m]

    Returns
    -------
    float or ndarray
        μ(w). [-]
    """
    w = np.abs(np.asarray(slip_speed, float))
    out = mu0 * ((1.0 - A) * np.exp(-B * w) + A)
    return out[()] if out.ndim == 0 else out


def polach_force_coefficient(
    creepage,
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
    if not (load > 0 and speed > 0):
        raise InputError("Polach: load and speed must be positive")
    cite("Polach2005")
    s = np.asarray(creepage, float)
    mu = falling_friction(np.abs(s) * speed, mu0, A, B)
    eps = shear_modulus * math.pi * a * b * c11 * np.abs(s) / (4.0 * load * mu)
    f = 2.0 * mu / math.pi * (kA * eps / (1.0 + (kA * eps) ** 2) + np.arctan(kS * eps))
    out = np.sign(s) * f
    return out[()] if out.ndim == 0 else out
