"""Hertz theory of elliptic contact (exact, with complete elliptic integrals).

References
----------
.. [1] K. L. Johnson, *Contact Mechanics*, Cambridge University Press, 1985, §4.2, Eqs. (4.39)–(4.42).
.. [2] E. A. H. Vollebregt, CONTACT (open source), ``src/m_hertz.f90``, routine ``hzcalc3d``;
   GitHub eve70a/CONTACT commit d431cdb.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wheelrail import _validate as check
from wheelrail.citations import cite
from wheelrail.errors import InputError
from wheelrail.normal.elliptic import complete_elliptic

__all__ = [
    "HertzSolution",
    "hertz",
    "hertz_for_approach",
    "curvature_ratio",
    "eccentricity_from_ratio",
    "curvatures_from_radii",
]


@dataclass(frozen=True)
class HertzSolution:
    """Hertz contact ellipse.

    Attributes
    ----------
    a, b : float
        Semi-axes in the rolling (x) and lateral (y) direction. [m]
    p0 : float
        Maximum pressure. [Pa]
    approach : float
        Rigid-body approach δ. [m]
    load : float
        Normal force. [N]
    A, B : float
        Relative curvatures of the gap h = A x² + B y². [1/m]
    """

    a: float
    b: float
    p0: float
    approach: float
    load: float
    A: float
    B: float

    @property
    def area(self) -> float:
        """Contact area π a b. [m²]"""
        return math.pi * self.a * self.b


def curvature_ratio(m):
    """Curvature ratio A2/A1 ≥ 1 of a Hertz contact with eccentricity parameter m = e² = 1 − (b/a)².

    Parameters
    ----------
    m : float or array_like
        Elliptic parameter m = e² in [0, 1). [-]

    Returns
    -------
    float or ndarray
        A2/A1 = [E(m)/(1−m) − K(m)] / [K(m) − E(m)] (Johnson Eq. 4.39). [-]
    """
    m = np.asarray(m, float)
    k, e = complete_elliptic(m)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = (e / (1 - m) - k) / (k - e)
    r = np.where(m < 1e-8, 1.0 + 1.5 * m, r)  # series: A2/A1 = 1 + 3m/2 + ...
    return r[()] if r.ndim == 0 else r


_M_TABLE = None


def _m_table():
    global _M_TABLE
    if _M_TABLE is None:
        u = np.linspace(0.0, 1.0, 4001)
        m = 1.0 - np.exp(-40.0 * u**1.5)  # dense near m = 1 (large ratios)
        m[0] = 0.0
        _M_TABLE = (np.log(curvature_ratio(np.maximum(m, 1e-12))), m)
    return _M_TABLE


def eccentricity_from_ratio(ratio: float) -> float:
    """Invert :func:`curvature_ratio`: m = e² for a curvature ratio A2/A1 ≥ 1.

    A table lookup in ln(ratio) followed by Newton steps (to ~1e-13).

    Parameters
    ----------
    ratio : float
        A2/A1 ≥ 1. [-]

    Returns
    -------
    float
        m = e², the squared eccentricity of the contact ellipse. [-]
    """
    if not (ratio >= 1 and math.isfinite(ratio)):
        raise InputError(f"curvature ratio {ratio!r} must be finite and ≥ 1")
    if ratio - 1 < 1e-12:
        return 0.0
    lr, mt = _m_table()
    x = math.log(ratio)
    if x >= lr[-1]:
        from scipy.optimize import brentq  # rare (very elongated ellipses); scipy.optimize is slow to import

        return brentq(lambda m: float(curvature_ratio(m)) - ratio, mt[-1], 1 - 1e-15, xtol=1e-16)
    m = float(np.interp(x, lr, mt))
    for _ in range(3):  # Newton on ln(ratio) with a numerical derivative
        hstep = 1e-7 * max(m, 1e-6)
        f0 = math.log(float(curvature_ratio(m))) - x
        f1 = math.log(float(curvature_ratio(m + hstep))) - x
        if f1 == f0:
            break
        m_new = m - f0 * hstep / (f1 - f0)
        m_new = min(max(m_new, 0.0), 1 - 1e-15)
        if abs(m_new - m) < 1e-14:
            m = m_new
            break
        m = m_new
    return m


def curvatures_from_radii(
    wheel_radius: float,
    wheel_profile_radius: float = math.inf,
    rail_crown_radius: float = 0.30,
    rail_longitudinal_radius: float = math.inf,
):
    """Relative curvatures A (rolling) and B (lateral) of wheel on rail.

    Parameters
    ----------
    wheel_radius : float
        Wheel rolling radius R_wx. [m]
    wheel_profile_radius : float
        Transverse radius of the wheel profile R_wy (``inf`` for a cone; negative if concave). [m]
    rail_crown_radius : float
        Transverse radius of the rail head R_ry. [m]
    rail_longitudinal_radius : float
        Longitudinal rail radius (``inf`` on straight track). [m]

    Returns
    -------
    A, B : float
        A = 1/(2R_wx) + 1/(2R_rx), B = 1/(2R_wy) + 1/(2R_ry). [1/m]
    """
    for name, v in (("wheel_radius", wheel_radius), ("rail_crown_radius", rail_crown_radius)):
        if not (check.is_real(v) and v > 0 and not math.isnan(v)):
            raise InputError(f"{name}={v!r} is not allowed: must be a positive radius in m")
    A = 0.5 / wheel_radius + 0.5 / rail_longitudinal_radius
    B = 0.5 / wheel_profile_radius + 0.5 / rail_crown_radius
    if not (A > 0 and B > 0):
        raise InputError(f"relative curvatures A={A:.4g} 1/m, B={B:.4g} 1/m must be positive (convex contact)")
    return A, B


def _unit_solution(A, B, contact_modulus):
    """Semi-axes, p0 and approach for a unit load (a ∝ N^(1/3), δ ∝ N^(2/3))."""
    A1, A2 = min(A, B), max(A, B)
    m = eccentricity_from_ratio(A2 / A1)
    if m == 0.0:
        k = math.pi / 2
        amaj = (3.0 / (8.0 * contact_modulus * A1)) ** (1 / 3)
    else:
        k, e = (float(v) for v in complete_elliptic(m))
        amaj = (3.0 * (k - e) / (2 * math.pi * contact_modulus * m * A1)) ** (1 / 3)
    bmin = amaj * math.sqrt(1 - m)
    p0 = 3.0 / (2 * math.pi * amaj * bmin)
    delta = p0 * bmin * k / contact_modulus
    a, b = (amaj, bmin) if A <= B else (bmin, amaj)
    return a, b, p0, delta


def hertz(A: float, B: float, load: float, contact_modulus: float) -> HertzSolution:
    """Hertz solution for a given normal load.

    Parameters
    ----------
    A, B : float
        Relative curvatures in the rolling and lateral direction (gap h = A x² + B y²). [1/m]
    load : float
        Normal force N > 0. [N]
    contact_modulus : float
        E* (for equal bodies E/(2(1−ν²))). [Pa]

    Returns
    -------
    HertzSolution

    Notes
    -----
    With A1 = min(A, B), A2 = max(A, B) and m = e² from

    .. math:: \\frac{A_2}{A_1} = \\frac{E(m)/(1-m) - K(m)}{K(m) - E(m)},

    the major semi-axis is a³ = 3N[K − E]/(2π E* m A1), b = a√(1−m), p0 = 3N/(2πab), δ = p0 b K(m)/E*
    (Johnson [1]_ §4.2; CONTACT ``hzcalc3d`` [2]_).

    Examples
    --------
    >>> h = hertz(1 / (2 * 0.43), 1 / (2 * 0.30), 68670.0, 210e9 / (2 * (1 - 0.28**2)))
    >>> round(h.a * 1e3, 4), round(h.b * 1e3, 4), round(h.p0 / 1e6, 1)
    (6.1395, 4.8302, 1105.6)
    """
    if not (check.is_real(load) and math.isfinite(load) and load > 0):
        raise InputError(f"normal load {load!r} N is not allowed: must be a finite positive force")
    if not (A > 0 and B > 0 and math.isfinite(A) and math.isfinite(B)):
        raise InputError(f"relative curvatures A={A!r}, B={B!r} must be finite and positive [1/m]")
    cite("Johnson1985")
    a1, b1, p1, d1 = _unit_solution(A, B, contact_modulus)
    s = load ** (1 / 3)
    return HertzSolution(a=a1 * s, b=b1 * s, p0=p1 * s, approach=d1 * s * s, load=float(load), A=A, B=B)


def hertz_for_approach(A: float, B: float, approach: float, contact_modulus: float) -> HertzSolution:
    """Hertz solution for a given approach (see :func:`hertz`).

    Parameters
    ----------
    A, B : float
        The gap's curvature coefficients h = A x² + B y². [1/m]
    approach : float
        δ > 0. [m]
    contact_modulus : float
        E* of the pair. [Pa]

    Returns
    -------
    HertzSolution
    """
    if not (approach > 0 and math.isfinite(approach)):
        raise InputError(f"approach {approach!r} m must be positive")
    a1, b1, p1, d1 = _unit_solution(A, B, contact_modulus)
    load = (approach / d1) ** 1.5
    return hertz(A, B, load, contact_modulus)
