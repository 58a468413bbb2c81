"""Calibration of ECF parameter sets to creep-curve *features* (the reference paper's Fig. 8 points A–D, or
typical dry-rail curves), by Nelder–Mead on the logarithms of the law's constants.

The wet target is the reference paper's Fig. 8 at 300 km/h, 14 t axle load, 25 °C, KP patch on S1002/UIC60
(Δy = 0), 100 × 25 grid: first peak A μ ≈ 0.04 at ξ ≈ 0.6 %, dip B ≈ 0.035 near 2 %, second peak C ≈ 0.07 near
4 %, μ ≈ 0.03 at 30 % (D). The paper's constants were not published with it, so every set fitted here is a
calibration. ``python -m wheelrail.calibration wet|dry|boiling|film`` runs the fits.
"""

from __future__ import annotations

import math
import sys

import numpy as np

from wheelrail.analysis.extrema import loading_points
from wheelrail.parameters.laws import ThirdBodyLaw
from wheelrail.simulation.curves import creep_curve
from wheelrail.simulation.setup import ContactSetup, ModelSetup

WET_TARGET = {"A": (0.006, 0.040), "B": (0.02, 0.035), "C": (0.04, 0.070), "D": (0.30, 0.030)}
#: dry target at 100 km/h (typical dry-rail creep curves, docs/model.md §8: peak μ 0.3–0.45 at ξ 0.5–3 %,
#: falling with creepage, faster at higher speed): peak 0.36 at 2 %, 0.30 at 10 %
DRY_TARGET = {"peak": (0.02, 0.36), "at10": (0.10, 0.30)}
DRY_XI = np.array([0.1, 0.2, 0.3, 0.5, 0.7, 1, 1.25, 1.5, 1.75, 2, 2.5, 3, 4, 5, 7, 10]) / 100
DRY_KEYS = ("a1", "r2", "theta", "Le", "Lp")
WET_XI = np.concatenate([np.arange(0.1, 1.01, 0.1), np.arange(1.2, 6.01, 0.2), [7, 8, 10, 12, 15, 20, 25, 30]]) / 100

#: fitted variables (log-transformed); a2 = a1 (1 + r2) keeps τc2 > τc1
WET_KEYS = (
    "a1_wet",
    "r2_wet",
    "a1_dry",
    "r2_dry",
    "theta_wet",
    "theta_dry",
    "T_transition",
    "dT_transition",
    "Le",
    "Lp",
)


def wet_features(curve_xi, curve_mu):
    """A, B, C as (ξ, μ) and D = μ at the largest creepage; missing points are None."""
    pts = loading_points(curve_xi, curve_mu)
    out = {k: (None if i is None else (float(curve_xi[i]), float(curve_mu[i]))) for k, i in pts.items()}
    out["D"] = (float(curve_xi[-1]), float(curve_mu[-1]))
    return out


def coefficients_from_fit(fit: dict) -> dict:
    """Law coefficients from the fitted variables (a2 = a1 (1 + r2))."""
    c = {k: v for k, v in fit.items() if not k.startswith("r2_")}
    c["a2_wet"] = fit["a1_wet"] * (1 + fit["r2_wet"])
    c["a2_dry"] = fit["a1_dry"] * (1 + fit["r2_dry"])
    c.setdefault("T_ref", 25.0)
    return c


def _law(coeffs):
    return ThirdBodyLaw("transition", coefficients_from_fit(coeffs) if "r2_wet" in coeffs else dict(coeffs))


def _curve(law, creepages, speed, contact):
    ds = creep_curve(ModelSetup("ecf", params=law, options=_WET_OPTIONS), creepages, speed, contact)
    return ds.creepage.values, ds.mu.values


#: the wet set's options (the calibration runs with them)
_WET_OPTIONS = {"temperature_dependence": True, "plastic_branch": "incremental", "heat_partition": "speed"}


def feature_error(features) -> float:
    """Distance of a curve's features from :data:`WET_TARGET`: μ in units of 0.002, ξ (not of D) as a log ratio
    in units of 0.15; a missing feature costs 10."""
    err = 0.0
    for key, (xt, mt) in WET_TARGET.items():
        pt = features.get(key)
        if pt is None:
            err += 10.0
            continue
        err += ((pt[1] - mt) / 0.002) ** 2 + (math.log(pt[0] / xt) / 0.15) ** 2 * (key != "D")
    return err


def wet_objective(x, contact, speed, verbose=False):
    coeffs = dict(zip(WET_KEYS, np.exp(x)))
    f = wet_features(*_curve(_law(coeffs), WET_XI, speed, contact))
    err = feature_error(f)
    if verbose:
        print(err, {k: v for k, v in f.items()}, file=sys.stderr)
    return err


#: start of the wet fit (the previous calibration's variables)
WET_START = dict(zip(WET_KEYS, (0.0457, 0.045, 0.1017, 0.697, 17.2, 58.6, 38.5, 1.55, 0.81, 2.71)))
#: start of the dry fit
DRY_START = dict(zip(DRY_KEYS, (0.30, 0.33, 600.0, 0.1, 0.5)))


def _fit(objective, start: dict, keys, speed, maxiter):
    """Nelder–Mead on the logarithms of the variables, on the paper's contact (KP, S1002/UIC60, 14 t axle)."""
    from scipy.optimize import minimize

    contact = ContactSetup().solve()
    return minimize(
        objective,
        np.log([start[k] for k in keys]),
        args=(contact, speed),
        method="Nelder-Mead",
        options={"maxiter": maxiter, "xatol": 1e-4, "fatol": 1e-3},
    )


def calibrate_wet(start=None, maxiter=600):
    """Nelder–Mead fit of the ``transition`` law to :data:`WET_TARGET`; returns (coefficients, result)."""
    res = _fit(wet_objective, start or WET_START, WET_KEYS, 300 / 3.6, maxiter)
    return coefficients_from_fit(dict(zip(WET_KEYS, np.exp(res.x)))), res


def dry_coefficients(fit: dict) -> dict:
    """One layer (wet and dry branches equal) with exponential thermal softening."""
    a1, a2 = fit["a1"], fit["a1"] * (1 + fit["r2"])
    return {
        "a1_wet": a1,
        "a2_wet": a2,
        "a1_dry": a1,
        "a2_dry": a2,
        "theta_wet": fit["theta"],
        "theta_dry": fit["theta"],
        "T_transition": 100.0,
        "dT_transition": 10.0,
        "T_ref": 25.0,
        "Le": fit["Le"],
        "Lp": fit["Lp"],
    }


def dry_objective(x, contact, speed):
    law = ThirdBodyLaw("transition", dry_coefficients(dict(zip(DRY_KEYS, np.exp(x)))))
    xi, mu = _curve(law, DRY_XI, speed, contact)
    i = int(np.argmax(mu))
    (xp, mp), (_, m10) = DRY_TARGET["peak"], DRY_TARGET["at10"]
    return ((mu[i] - mp) / 0.005) ** 2 + (math.log(xi[i] / xp) / 0.2) ** 2 + ((mu[-1] - m10) / 0.005) ** 2


def calibrate_dry(start=None, maxiter=300):
    """Nelder–Mead fit of a one-layer law to :data:`DRY_TARGET`; returns (coefficients, result)."""
    res = _fit(dry_objective, start or DRY_START, DRY_KEYS, 100 / 3.6, maxiter)
    return dry_coefficients(dict(zip(DRY_KEYS, np.exp(res.x)))), res


#: the transition fixed at the boiling point of water for :func:`calibrate_boiling` [°C]
BOILING = {"T_transition": 100.0, "dT_transition": 10.0}


def calibrate_boiling(starts: int = 3, maxiter: int = 500):
    """Fit the ``transition`` law to :data:`WET_TARGET` with the transition held at the boiling point
    (:data:`BOILING`): the other eight variables by Nelder–Mead from the wet start and ``starts − 1`` perturbed
    starts (seeded). Returns (coefficients, features of the best fit, objective)."""
    from scipy.optimize import minimize

    keys = [k for k in WET_KEYS if k not in BOILING]
    contact = ContactSetup().solve()

    def objective(x):
        c = {**dict(zip(keys, np.exp(x))), **BOILING}
        return wet_objective(np.log([c[k] for k in WET_KEYS]), contact, 300 / 3.6)

    best = None
    for trial in range(starts):
        x0 = np.log([WET_START[k] for k in keys])
        if trial:
            x0 = x0 + np.random.default_rng(trial).normal(0.0, 0.5, len(keys))
        r = minimize(objective, x0, method="Nelder-Mead", options={"maxiter": maxiter, "xatol": 1e-4, "fatol": 1e-3})
        if best is None or r.fun < best.fun:
            best = r
    c = coefficients_from_fit({**dict(zip(keys, np.exp(best.x))), **BOILING})
    xi, mu = _curve(ThirdBodyLaw("transition", c), WET_XI, 300 / 3.6, contact)
    return c, wet_features(xi, mu), float(best.fun)


# ------------------------------------------------------------------ the film set: removal by frictional work
#: the film law's fitted variables (log-transformed; a2 = a1 (1 + r2))
FILM_KEYS = tuple({"T_transition": "E_transition", "dT_transition": "dE_transition"}.get(k, k) for k in WET_KEYS)
#: constants the film fit holds: the speed factor's shape (v + 85 km/h) is the wet-rail planning curve's
#: 13.6/(v + 85), its reference the target's 300 km/h; thermal softening from the paper's ambient 25 °C
FILM_FIXED = {"v_c": 85.0, "v_ref": 300.0, "T_ref": 25.0}
#: start of the film fit (the wet set's variables, the removal energy of ≈ 1 µm of water)
FILM_START = dict(zip(FILM_KEYS, (0.0457, 0.045, 0.1017, 0.697, 17.2, 58.6, 3.0, 0.5, 0.81, 2.71)))


def film_coefficients(fit: dict) -> dict:
    """Film-law coefficients from the fitted variables and :data:`FILM_FIXED`."""
    return {**coefficients_from_fit(fit), **FILM_FIXED}


def film_objective(x, contact, speed):
    law = ThirdBodyLaw("film", film_coefficients(dict(zip(FILM_KEYS, np.exp(x)))))
    return feature_error(wet_features(*_curve(law, WET_XI, speed, contact)))


def calibrate_film(start=None, maxiter=500):
    """Nelder–Mead fit of the ``film`` law to :data:`WET_TARGET` (constants :data:`FILM_FIXED` held); returns
    (coefficients, result)."""
    res = _fit(film_objective, start or FILM_START, FILM_KEYS, 300 / 3.6, maxiter)
    return film_coefficients(dict(zip(FILM_KEYS, np.exp(res.x)))), res


# ------------------------------------------------------------------ low-adhesion test sets (the WSP test)
#: creepages at which a low-adhesion set's peak is sought [-]
LOW_XI = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.25, 1.5, 2, 2.5, 3, 4, 5, 7, 10]) / 100
#: the strengths of a layer (scaled together by :func:`calibrate_low`)
LOW_SCALED = ("a1_wet", "a2_wet", "a1_dry", "a2_dry")


def low_peak(scale: float, contact=None, speed: float = 100 / 3.6) -> float:
    """The peak μ at ``speed`` of the dry set with its layer's strengths times ``scale`` (25 °C, the paper's
    contact, 100 × 25 grid)."""
    from wheelrail.parameters import ParameterSet

    c = ParameterSet("dry").coefficients
    for k in LOW_SCALED:
        c[k] *= scale
    _, mu = _curve(ThirdBodyLaw("transition", c), LOW_XI, speed, contact or ContactSetup())
    return float(np.max(mu))


def calibrate_low(peak: float, tol: float = 2e-4):
    """The strength scale of the dry set's layer whose peak at 100 km/h is ``peak`` (bisection on the scale, to
    ``tol`` in μ): the low-adhesion test sets of the WSP test. Returns (coefficients, peak reached)."""
    from wheelrail.parameters import ParameterSet

    lo, hi = 0.01, 1.0
    got = None
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        got = low_peak(mid)
        if abs(got - peak) < tol:
            break
        lo, hi = (mid, hi) if got < peak else (lo, mid)
    c = ParameterSet("dry").coefficients
    return {k: round(c[k] * mid, 5) for k in LOW_SCALED}, got


# ------------------------------------------------------------------ the mixed-lubrication set (docs/model.md §5.5)
#: the mixed law's fitted variables (log-transformed): boundary friction and its softening temperature, the
#: film's limiting-shear coefficient and its viscosity exponent, the composite roughness σ [µm] (shared equally
#: by wheel and rail, Rq = σ/√2), τc1/τc2 and the layer's compliances
MIXED_FIT_KEYS = ("mu_boundary", "theta_boundary", "gamma_limit", "shear_exponent", "sigma", "r1", "Le", "Lp",
                  "asperity_heating")  # fmt: skip
#: what the mixed fit holds: clean water (viscosity factor 1) fully supplied, the braking case's wheel radius,
#: softening from the entry temperature of the target (25 °C), the Gaussian load share, the isoviscous film
MIXED_FIXED = {"viscosity_factor": 1.0, "supply": 1.0, "R_x": 0.46, "T_ref": 25.0, "load_share": "gaussian",
               "film_formula": "isoviscous-elastic"}  # fmt: skip
MIXED_START = dict(zip(MIXED_FIT_KEYS, (0.4, 100.0, 0.03, 2.0, 0.2, 0.9, 0.8, 3.0, 4.0)))


def mixed_coefficients(fit: dict) -> dict:
    """Mixed-law coefficients from the fitted variables and :data:`MIXED_FIXED`."""
    c = {k: float(v) for k, v in fit.items() if k != "sigma"}
    c["Rq_wheel"] = c["Rq_rail"] = float(fit["sigma"]) / math.sqrt(2.0)
    c["r1"] = min(c["r1"], 0.99)
    c["gamma_limit"] = min(c["gamma_limit"], c["mu_boundary"])
    c["asperity_heating"] = max(c["asperity_heating"], 1.0)
    return {**c, **MIXED_FIXED}


def mixed_objective(x, contact, speed):
    law = ThirdBodyLaw("mixed", mixed_coefficients(dict(zip(MIXED_FIT_KEYS, np.exp(x)))))
    return feature_error(wet_features(*_curve(law, WET_XI, speed, contact)))


def calibrate_mixed(start=None, maxiter=800):
    """Nelder–Mead fit of the ``mixed`` law to :data:`WET_TARGET` (:data:`MIXED_FIXED` held); returns
    (coefficients, result)."""
    res = _fit(mixed_objective, start or MIXED_START, MIXED_FIT_KEYS, 300 / 3.6, maxiter)
    return mixed_coefficients(dict(zip(MIXED_FIT_KEYS, np.exp(res.x)))), res
