"""Water between wheel and rail: viscosity, elastohydrodynamic film thickness, film ratio and asperity load share.

Pure, vectorised SI functions; the mixed-lubrication third-body law (``mixed`` in
:mod:`wheelrail.parameters.laws`, docs/model.md §5.5) is built from them. The chain:

1. the water's viscosity η(T) (Vogel form), times a factor for a fluid that is not clean water (a water–oxide
   paste is more viscous, Beagley & Pritchard 1975);
2. the central film thickness h_c of an elliptical elastohydrodynamic contact (Hamrock & Dowson): isoviscous-
   elastic (1978, the regime of water on steel, whose viscosity hardly rises with pressure) or piezoviscous-
   elastic (1977, with a pressure–viscosity coefficient α);
3. the film ratio Λ = h / σ with the composite roughness σ = √(Rq_w² + Rq_r²);
4. the share of the load the asperities carry: erfc(Λ/√2), the probability that the composite Gaussian roughness
   reaches across the film (1 without film, the classic regimes Λ < 1 boundary, 1–3 mixed, > 3 full film), or
   Greenwood & Tripp's asperity pressure K E' F_{5/2}(Λ) over the pressure.

References
----------
.. [1] B. J. Hamrock, D. Dowson, Isothermal elastohydrodynamic lubrication of point contacts, part III — fully
   flooded results, J. Lubr. Technol. 99 (1977) 264–276.
.. [2] B. J. Hamrock, D. Dowson, Elastohydrodynamic lubrication of elliptical contacts for materials of low elastic
   modulus I — fully flooded conjunction, J. Lubr. Technol. 100 (1978) 236–245.
.. [3] J. A. Greenwood, J. H. Tripp, The contact of two nominally flat rough surfaces, Proc. IMechE 185 (1970)
   625–633.
.. [4] H. Chen, M. Ishida, T. Nakahara, Analysis of adhesion under wet conditions for three-dimensional contact
   considering surface roughness, Wear 258 (2005) 1209–1216 (the same chain, solved numerically).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from wheelrail.errors import InputError

__all__ = [
    "water_viscosity",
    "film_constant",
    "film_thickness",
    "composite_roughness",
    "film_ratio",
    "greenwood_tripp_f52",
    "asperity_share",
    "planning_curve",
    "FILM_FORMULAS",
    "LOAD_SHARES",
]

#: Vogel constants of water's viscosity, η = A 10^(B/(T − C)) with T in K: A [Pa s], B [K], C [K]
VOGEL_A, VOGEL_B, VOGEL_C = 2.414e-5, 247.8, 140.0
#: the temperatures the Vogel form is used between (liquid water up to the critical point) [°C]
VISCOSITY_T_RANGE = (0.0, 370.0)

FILM_FORMULAS = {
    "isoviscous-elastic": "Hamrock & Dowson 1978: H = 7.32 (1 - 0.72 e^(-0.28 k)) U^0.64 W^-0.22 (default, water)",
    "piezoviscous-elastic": "Hamrock & Dowson 1977: H = 2.69 U^0.67 G^0.53 W^-0.067 (1 - 0.61 e^(-0.73 k))",
}
LOAD_SHARES = {
    "gaussian": "erfc(L/sqrt2): the chance that the Gaussian composite roughness |z| reaches across the film",
    "greenwood-tripp": "Greenwood & Tripp's asperity pressure K E' F_5/2(L) over the local pressure (at most 1)",
}
#: ln F_{5/2}(Λ) of Greenwood & Tripp at Λ = 0, 0.125, …, 6, from the closed form
#: F_n(Λ) = Γ(n + 1) e^{−Λ²/4} D_{−n−1}(Λ)/√(2π) (D a parabolic-cylinder function; tests/test_lubrication.py
#: recomputes it); interpolated linearly in ln F (within 0.2 %), extrapolated with the last slope beyond Λ = 6
GT_LOG_F52 = (
    -0.4834792688,
    -0.7056657702,
    -0.9365483932,
    -1.176389133,
    -1.425444543,
    -1.683965169,
    -1.95219506,
    -2.23037137,
    -2.518724039,
    -2.817475547,
    -3.126840748,
    -3.447026765,
    -3.778232945,
    -4.120650876,
    -4.474464437,
    -4.839849904,
    -5.216976081,
    -5.606004465,
    -6.007089432,
    -6.420378445,
    -6.846012271,
    -7.284125219,
    -7.734845374,
    -8.198294841,
    -8.67458999,
    -9.163841699,
    -9.666155598,
    -10.1816323,
    -10.71036766,
    -11.25245294,
    -11.80797511,
    -12.377017,
    -12.95965752,
    -13.55597187,
    -14.16603171,
    -14.78990536,
    -15.42765794,
    -16.07935159,
    -16.74504554,
    -17.42479635,
    -18.11865799,
    -18.82668199,
    -19.54891757,
    -20.28541177,
    -21.03620953,
    -21.80135383,
    -22.58088578,
    -23.37484471,
    -24.18326828,
)
GT_STEP = 0.125


def water_viscosity(temperature: ArrayLike) -> np.ndarray | float:
    """Dynamic viscosity of liquid water at atmospheric pressure, Vogel form η = A 10^(B/(T − C)).

    Parameters
    ----------
    temperature : float or array_like
        Water temperature, clamped to 0–370 °C. [°C]

    Returns
    -------
    float or ndarray
        η. [Pa s]

    Notes
    -----
    A = 2.414e-5 Pa s, B = 247.8 K, C = 140 K; within 3 % of the IAPWS 2008 formulation between 0 and 100 °C
    (tests/test_lubrication.py checks 20, 40 and 80 °C).

    Examples
    --------
    >>> round(float(water_viscosity(20.0)) * 1e3, 3)
    1.002
    """
    T = np.clip(np.asarray(temperature, float), *VISCOSITY_T_RANGE) + 273.15
    out = VOGEL_A * 10.0 ** (VOGEL_B / (T - VOGEL_C))
    return out[()] if out.ndim == 0 else out


def film_constant(
    load: float,
    radius_x: float,
    ellipticity: float,
    modulus: float,
    formula: str = "isoviscous-elastic",
    alpha: float = 0.0,
) -> tuple[float, float]:
    """(C, n) of the central film thickness h_c = C (η u)^n of one contact (η u in Pa s · m/s = N/m).

    Hamrock & Dowson write H = h/R_x as a power of U = η u/(E' R_x), W = N/(E' R_x²) and G = α E'; with the
    contact fixed, only η u changes along a stop, so the rest is one constant.

    Parameters
    ----------
    load : float
        Normal load N. [N]
    radius_x : float
        Radius of relative curvature in the rolling direction R_x (the wheel's rolling radius on a straight
        rail). [m]
    ellipticity : float
        k = b/a, the contact's semi-axis across over the one along the rolling direction. [-]
    modulus : float
        Hamrock & Dowson's reduced modulus E' = 2/((1 − ν_w²)/E_w + (1 − ν_r²)/E_r), twice the contact modulus E*
        of :func:`wheelrail.materials.combined_elastic`. [Pa]
    formula : {"isoviscous-elastic", "piezoviscous-elastic"}
    alpha : float
        Pressure–viscosity coefficient (piezoviscous-elastic only). [1/Pa]

    Examples
    --------
    >>> C, n = film_constant(68.67e3, 0.46, 0.8, 227.9e9)
    >>> n, round(C * (0.89e-3 * 83.3) ** n * 1e6, 3)  # water at 25 °C, 300 km/h: h_c in µm
    (0.64, 0.462)
    """
    if not (load > 0 and radius_x > 0 and ellipticity > 0 and modulus > 0):
        raise InputError("film thickness: load, radius, ellipticity and modulus must be positive")
    W = load / (modulus * radius_x * radius_x)
    if formula == "isoviscous-elastic":
        n = 0.64
        H0 = 7.32 * (1.0 - 0.72 * math.exp(-0.28 * ellipticity)) * W**-0.22
    elif formula == "piezoviscous-elastic":
        if not alpha > 0:
            raise InputError("the piezoviscous-elastic film formula needs a pressure-viscosity coefficient alpha > 0")
        n = 0.67
        H0 = 2.69 * (alpha * modulus) ** 0.53 * W**-0.067 * (1.0 - 0.61 * math.exp(-0.73 * ellipticity))
    else:
        raise InputError(f"unknown film formula {formula!r}; valid: {', '.join(FILM_FORMULAS)}")
    return radius_x * H0 * (modulus * radius_x) ** -n, n


def film_thickness(
    speed: ArrayLike,
    viscosity: ArrayLike,
    load: float,
    radius_x: float,
    ellipticity: float,
    modulus: float,
    formula: str = "isoviscous-elastic",
    alpha: float = 0.0,
):
    """Central film thickness h_c = C (η u)^n of a fully flooded elliptical EHL contact (:func:`film_constant`).

    Parameters
    ----------
    speed : float or array_like
        The entrainment (rolling) speed u. [m/s]
    viscosity : float or array_like
        The water's viscosity η at the film's temperature. [Pa s]
    load : float
        Normal load N. [N]
    radius_x : float
        Radius of relative curvature in the rolling direction R_x. [m]
    ellipticity : float
        k = b/a. [-]
    modulus : float
        Hamrock & Dowson's reduced modulus E'. [Pa]
    formula : {"isoviscous-elastic", "piezoviscous-elastic"}
    alpha : float
        Pressure–viscosity coefficient (piezoviscous-elastic only). [1/Pa]

    Returns
    -------
    float or ndarray
        h_c. [m]
    """
    C, n = film_constant(load, radius_x, ellipticity, modulus, formula, alpha)
    out = C * (np.asarray(viscosity, float) * np.asarray(speed, float)) ** n
    return out[()] if out.ndim == 0 else out


def composite_roughness(rq_wheel: float, rq_rail: float) -> float:
    """σ = √(Rq_w² + Rq_r²), the composite RMS roughness of two Gaussian surfaces.

    Parameters
    ----------
    rq_wheel, rq_rail : float
        The surfaces' RMS roughness Rq. [m]

    Returns
    -------
    float
        σ. [m]
    """
    return math.hypot(rq_wheel, rq_rail)


def film_ratio(thickness: ArrayLike, sigma: float):
    """The film ratio Λ = h/σ.

    Parameters
    ----------
    thickness : float or array_like
        Film thickness h. [m]
    sigma : float
        Composite roughness σ (:func:`composite_roughness`). [m]

    Returns
    -------
    ndarray
        Λ. [-]
    """
    return np.asarray(thickness, float) / sigma


def greenwood_tripp_f52(film_ratio: ArrayLike):
    """Greenwood & Tripp's F_{5/2}(Λ) = ∫_Λ^∞ (s − Λ)^{5/2} φ(s) ds of a unit Gaussian height density φ, from
    the table :data:`GT_LOG_F52` (within 0.2 %), and its derivative dF/dΛ.

    Parameters
    ----------
    film_ratio : float or array_like
        Λ. [-]

    Returns
    -------
    tuple of ndarray
        F_{5/2}(Λ) and dF/dΛ. [-]

    Examples
    --------
    >>> F, dF = greenwood_tripp_f52(1.0)
    >>> round(float(F), 4)
    0.0806
    """
    L = np.maximum(np.asarray(film_ratio, float), 0.0)
    table = np.asarray(GT_LOG_F52)
    i = np.minimum((L / GT_STEP).astype(int), len(table) - 2)
    slope = (table[i + 1] - table[i]) / GT_STEP
    F = np.exp(table[i] + slope * (L - i * GT_STEP))
    dF = slope * F
    return (F[()], dF[()]) if F.ndim == 0 else (F, dF)


def asperity_share(film_ratio: ArrayLike, model: str = "gaussian", pressure=None, gt_ke: float | None = None):
    """Share of the load the asperities carry, in [0, 1] (the film carries the rest).

    Parameters
    ----------
    film_ratio : float or array_like
        Λ. [-]
    model : {"gaussian", "greenwood-tripp"}
        ``gaussian``: erfc(Λ/√2) = P(|z| > h), the chance that the composite Gaussian roughness z reaches across
        the film in either direction: 1 without film, 0.32 at Λ = 1, 0.05 at Λ = 2, 0.003 at Λ = 3 (the classic
        boundary, mixed and full-film regimes); wheelrail's simple choice, with no asperity constants.
        ``greenwood-tripp``: K E' F_{5/2}(Λ)/p, the asperity pressure of [3]_ over the
        local pressure, at most 1.
    pressure : float or array_like
        Local pressure p (greenwood-tripp). [Pa]
    gt_ke : float
        Greenwood–Tripp's K E' (K = 8√2/15 π (n β σ)² √(σ/β)). [Pa]

    Examples
    --------
    >>> round(float(asperity_share(1.0)), 4)
    0.3173
    """
    from scipy.special import erfc

    L = np.asarray(film_ratio, float)
    if model == "gaussian":
        out = erfc(L / math.sqrt(2.0))
    elif model == "greenwood-tripp":
        if pressure is None or gt_ke is None:
            raise InputError("the Greenwood-Tripp load share needs the pressure and K E'")
        p = np.maximum(np.asarray(pressure, float), 1.0)
        out = np.minimum(gt_ke * greenwood_tripp_f52(L)[0] / p, 1.0)
    else:
        raise InputError(f"unknown load-share model {model!r}; valid: {', '.join(LOAD_SHARES)}")
    return out[()] if np.ndim(out) == 0 else out


def planning_curve(speed_kmh: ArrayLike):
    """The wet-rail planning curve μ = 13.6/(v + 85), v in km/h, quoted for Shinkansen brake design (a design
    envelope of measured wet adhesion, not a model).

    Parameters
    ----------
    speed_kmh : float or array_like
        Vehicle speed. [km/h]

    Returns
    -------
    float or ndarray
        μ. [-]

    Examples
    --------
    >>> round(float(planning_curve(300.0)), 4)
    0.0353
    """
    out = 13.6 / (np.asarray(speed_kmh, float) + 85.0)
    return out[()] if out.ndim == 0 else out
