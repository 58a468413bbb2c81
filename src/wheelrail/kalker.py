"""Kalker's creepage coefficients (Table E.3), linear theory and the FASTSIM flexibilities.

References
----------
.. [1] J. J. Kalker, *Three-dimensional elastic bodies in rolling contact*, Kluwer, 1990, Table E.3.
.. [2] J. J. Kalker, "A fast algorithm for the simplified theory of rolling contact", Vehicle System
   Dynamics 11 (1982) 1–13, doi:10.1080/00423118208968684.
.. [3] E. A. H. Vollebregt, CONTACT (open source), ``src/m_hertz.f90`` routines ``linrol`` and ``simpflex``,
   GitHub eve70a/CONTACT commit d431cdb (table values, interpolation rule and flexibility formulas).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wheelrail.citations import cite
from wheelrail.errors import InputError

__all__ = [
    "kalker_coefficients",
    "KalkerCoefficients",
    "flexibilities",
    "Flexibilities",
    "linear_stiffness",
    "weighted_flexibility",
    "TABLE_NU",
    "TABLE_G",
]

#: Poisson ratios of the table columns
TABLE_NU = (0.0, 0.25, 0.5)

# Kalker (1990) Table E.3 as tabulated in CONTACT m_hertz.f90 (c11, c22, c23) and SimRail (c33).
# Row order: a/b = 0.1 … 1.0, then b/a = 0.9 … 0.1. Each row: c11(ν=0, .25, .5), c22(…), c23(…), c33(…).
_ROWS = np.array(
    [
        [2.51, 3.31, 4.85, 2.51, 2.52, 2.53, 0.334, 0.473, 0.731, 6.42, 8.28, 11.7],
        [2.59, 3.37, 4.81, 2.59, 2.63, 2.66, 0.483, 0.603, 0.809, 3.46, 4.27, 5.66],
        [2.68, 3.44, 4.80, 2.68, 2.75, 2.81, 0.607, 0.715, 0.889, 2.49, 2.96, 3.72],
        [2.78, 3.53, 4.82, 2.78, 2.88, 2.98, 0.720, 0.823, 0.977, 2.02, 2.32, 2.77],
        [2.88, 3.62, 4.83, 2.88, 3.01, 3.14, 0.827, 0.929, 1.07, 1.74, 1.93, 2.22],
        [2.98, 3.72, 4.91, 2.98, 3.14, 3.31, 0.930, 1.03, 1.18, 1.56, 1.68, 1.86],
        [3.09, 3.81, 4.97, 3.09, 3.28, 3.48, 1.03, 1.14, 1.29, 1.43, 1.50, 1.60],
        [3.19, 3.91, 5.05, 3.19, 3.41, 3.65, 1.13, 1.25, 1.40, 1.34, 1.37, 1.42],
        [3.29, 4.01, 5.12, 3.29, 3.54, 3.82, 1.23, 1.36, 1.51, 1.27, 1.27, 1.27],
        [3.40, 4.12, 5.20, 3.40, 3.67, 3.98, 1.33, 1.47, 1.63, 1.21, 1.19, 1.16],
        [3.51, 4.22, 5.30, 3.51, 3.81, 4.16, 1.44, 1.59, 1.77, 1.16, 1.11, 1.06],
        [3.65, 4.36, 5.42, 3.65, 3.99, 4.39, 1.58, 1.75, 1.94, 1.10, 1.04, 0.954],
        [3.82, 4.54, 5.58, 3.82, 4.21, 4.67, 1.76, 1.95, 2.18, 1.05, 0.965, 0.852],
        [4.06, 4.78, 5.80, 4.06, 4.50, 5.04, 2.01, 2.23, 2.50, 1.01, 0.892, 0.751],
        [4.37, 5.10, 6.11, 4.37, 4.90, 5.56, 2.35, 2.62, 2.96, 0.958, 0.819, 0.650],
        [4.84, 5.57, 6.57, 4.84, 5.48, 6.31, 2.88, 3.24, 3.70, 0.912, 0.747, 0.549],
        [5.57, 6.34, 7.34, 5.57, 6.40, 7.51, 3.79, 4.32, 5.01, 0.868, 0.674, 0.446],
        [6.96, 7.78, 8.82, 6.96, 8.14, 9.79, 5.72, 6.63, 7.89, 0.828, 0.601, 0.341],
        [10.7, 11.7, 12.9, 10.7, 12.8, 16.0, 12.2, 14.6, 18.0, 0.795, 0.526, 0.228],
    ]
)
#: table rows on one axis t: t = a/b (a ≤ b) or t = 2 − b/a (a > b)
TABLE_G = np.round(np.arange(1, 20) * 0.1, 10)


def _nu_interp(c0, c25, c50, nu):
    """Lagrange parabola in ν through ν = 0, ¼, ½ applied to 1/c (CONTACT ``linrol``)."""
    inv = 8 * (nu - 0.25) * (nu - 0.5) / c0 - 16 * nu * (nu - 0.5) / c25 + 8 * nu * (nu - 0.25) / c50
    return 1.0 / inv


def _table(t, nu):
    """c11, c22, c23, c33 interpolated linearly in t, then in ν (arrays of shape t.shape)."""
    t = np.clip(t, 0.1, 1.9)
    vals = [np.interp(t, TABLE_G, _ROWS[:, j]) for j in range(12)]
    return [_nu_interp(vals[3 * k], vals[3 * k + 1], vals[3 * k + 2], nu) for k in range(4)]


def _asymptotes(g, nu, a_small):
    """Kalker's asymptotic coefficients for g → 0 (docs/model.md §3.2); c33 held by its g-trend."""
    if a_small:  # a ≪ b
        c11 = np.full_like(g, math.pi**2 / (4 * (1 - nu)))
        c22 = np.full_like(g, math.pi**2 / 4)
        c23 = math.pi * np.sqrt(g) / (3 * (1 - nu)) * (1 + nu * (np.log(16 / g) - 5))
    else:  # a ≫ b
        lam = np.log(16 / g**2)
        c11 = 2 * math.pi / ((lam - 2 * nu) * g) * (1 + (3 - math.log(4)) / (lam - 2 * nu))
        d = (1 - nu) * lam + 2 * nu
        c22 = 2 * math.pi / g * (1 + (1 - nu) * (3 - math.log(4)) / d) / d
        c23 = 2 * math.pi / (3 * g**1.5 * ((1 - nu) * lam - 2 + 4 * nu))
    return c11, c22, c23


@dataclass(frozen=True)
class KalkerCoefficients:
    """Kalker's creepage and spin coefficients (:func:`kalker_coefficients`).

    Attributes
    ----------
    c11, c22, c23, c33 : float or ndarray
        Longitudinal, lateral, lateral–spin and spin coefficients. [-]
    """

    c11: float | np.ndarray
    c22: float | np.ndarray
    c23: float | np.ndarray
    c33: float | np.ndarray


def kalker_coefficients(a, b, poisson_ratio: float = 0.28) -> KalkerCoefficients:
    """Kalker's coefficients for a contact ellipse with semi-axes a (rolling) and b (lateral).

    Parameters
    ----------
    a, b : float or array_like
        Semi-axes in the rolling and lateral directions. [m]
    poisson_ratio : float
        Combined Poisson ratio, 0 ≤ ν ≤ 0.5. [-]

    Returns
    -------
    KalkerCoefficients

    Notes
    -----
    Table E.3 of Kalker [1]_ (ν = 0, 0.25, 0.5; g = a/b or b/a from 0.1 to 1), interpolated as CONTACT [3]_
    does: linearly in g between rows, then with the Lagrange parabola through ν = 0, ¼, ½ applied to 1/c.
    For g < 0.1 Kalker's asymptotic formulas are used. CONTACT switches to them abruptly (a jump of up to 5 %);
    wheelrail instead scales the asymptotes to the table value at g = 0.1 and fades the scaling out linearly
    down to g = 0.05, so that the coefficients are continuous. c33 has no asymptote here: below g = 0.1 it
    follows c33 ∝ 1/g for a ≪ b and stays constant for a ≫ b (assumption).

    Examples
    --------
    >>> c = kalker_coefficients(6.1395e-3, 4.8302e-3, 0.28)
    >>> round(float(c.c11), 3), round(float(c.c22), 3), round(float(c.c23), 3)
    (4.488, 4.065, 1.799)
    """
    cite("Kalker1990", "CONTACT")
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    if not (np.all(a > 0) and np.all(b > 0) and np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise InputError("semi-axes a, b must be finite and positive [m]")
    nu = float(poisson_ratio)
    if not 0.0 <= nu <= 0.5:
        raise InputError(f"poisson_ratio={poisson_ratio!r} must lie in [0, 0.5]")
    a_small = a <= b
    g = np.where(a_small, a / b, b / a)
    t = np.where(a_small, g, 2.0 - g)
    c = _table(t, nu)
    if np.any(g < 0.1):
        g_lo = np.minimum(g, 0.1)
        out = [np.array(ci, float, copy=True) for ci in c]
        for small in (True, False):
            sel = (g < 0.1) & (a_small == small)
            if not np.any(sel):
                continue
            gs = g_lo[sel]
            ref = _table(np.full(1, 0.1 if small else 1.9), nu)
            asym = _asymptotes(gs, nu, small)
            asym_ref = _asymptotes(np.full(1, 0.1), nu, small)
            w = np.clip((gs - 0.05) / 0.05, 0.0, 1.0)
            for k in range(3):
                scale = w * (ref[k][0] / asym_ref[k][0]) + (1 - w)
                out[k][sel] = asym[k] * scale
            out[3][sel] = ref[3][0] * (0.1 / gs if small else 1.0)
        c = out
    c = [ci[()] if np.ndim(ci) == 0 else ci for ci in c]
    if a.ndim == 0 and b.ndim == 0:
        c = [float(ci) for ci in c]
    return KalkerCoefficients(*c)


@dataclass(frozen=True)
class Flexibilities:
    """FASTSIM flexibilities of Kalker's simplified theory (:func:`flexibilities`).

    Attributes
    ----------
    L1, L2, L3 : float
        Longitudinal, lateral and spin flexibility. [m/Pa]
    """

    L1: float
    L2: float
    L3: float


def flexibilities(a: float, b: float, shear_modulus: float, poisson_ratio: float = 0.28) -> Flexibilities:
    """FASTSIM flexibilities L1, L2, L3 of an (equivalent) ellipse.

    Parameters
    ----------
    a, b : float
        Semi-axes (rolling, lateral) of the (equivalent) ellipse. [m]
    shear_modulus : float
        Combined shear modulus G. [Pa]
    poisson_ratio : float
        Combined Poisson ratio. [-]

    Returns
    -------
    Flexibilities

    Notes
    -----
    .. math:: L_1 = \\frac{8a}{3 c_{11} G},\\quad L_2 = \\frac{8a}{3 c_{22} G},\\quad
              L_3 = \\frac{\\pi a \\sqrt{a/b}}{4 c_{23} G}

    (Kalker [2]_; CONTACT ``simpflex`` [3]_; the reference paper's Eq. 21 with the KP equivalent ellipse.)

    Examples
    --------
    >>> fl = flexibilities(6.1395e-3, 4.8302e-3, 82.03e9)
    >>> round(fl.L1 * 1e14, 3)
    4.447
    """
    if not shear_modulus > 0:
        raise InputError(f"shear_modulus={shear_modulus!r} must be positive [Pa]")
    c = kalker_coefficients(a, b, poisson_ratio)
    L1 = 8 * a / (3 * c.c11 * shear_modulus)
    L2 = 8 * a / (3 * c.c22 * shear_modulus)
    L3 = math.pi * a * math.sqrt(a / b) / (4 * c.c23 * shear_modulus)
    return Flexibilities(float(L1), float(L2), float(L3))


def linear_stiffness(a: float, b: float, shear_modulus: float, poisson_ratio: float = 0.28):
    """Kalker's linear-theory stiffnesses f11, f22 [N], f23 [N m], f33 [N m²].

    Parameters
    ----------
    a, b : float
        Semi-axes of the contact ellipse, along and across the rolling direction. [m]
    shear_modulus : float
        G of the pair. [Pa]
    poisson_ratio : float
        ν of the pair. [-]

    Returns
    -------
    tuple of float
        (f11, f22, f23, f33). [N], [N], [N m], [N m²]

    Notes
    -----
    With c² = a b: Fx = −f11 ξ, Fy = −f22 η − f23 φ, Mz = f23 η − f33 φ, where f11 = G c² c11,
    f22 = G c² c22, f23 = G c³ c23, f33 = G c⁴ c33 (Kalker [1]_).
    """
    c = kalker_coefficients(a, b, poisson_ratio)
    c2 = a * b
    cc = math.sqrt(c2)
    return {
        "f11": shear_modulus * c2 * c.c11,
        "f22": shear_modulus * c2 * c.c22,
        "f23": shear_modulus * c2 * cc * c.c23,
        "f33": shear_modulus * c2 * c2 * c.c33,
    }


def weighted_flexibility(fl: Flexibilities, a: float, b: float, xi=0.0, eta=0.0, phi=0.0) -> float:
    """Kalker's single weighted flexibility L = (|ξ|L1 + |η|L2 + c|φ|L3)/√(ξ² + η² + c²φ²). [m/Pa]

    Parameters
    ----------
    fl : Flexibilities
    a, b : float
        Semi-axes; c = √(ab). [m]
    xi, eta : float
        Longitudinal and lateral creepage. [-]
    phi : float
        Spin creepage. [1/m]
    """
    c = math.sqrt(a * b)
    den = math.sqrt(xi**2 + eta**2 + (c * phi) ** 2)
    if den == 0:
        return fl.L1
    return (abs(xi) * fl.L1 + abs(eta) * fl.L2 + c * abs(phi) * fl.L3) / den
