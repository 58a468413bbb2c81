"""Third-body-layer (3BL) parameter laws: τc1, τc2, Le, Lp as functions of pressure and temperature.

The reference paper's Eqs. 6–7 give each of τc1, τc2 (Eq. 6) and Le, Lp (Eq. 7) as a function of the local
pressure p and the layer temperature T with six constants; the functional forms and constants were not
published with it (docs/model.md §5.4). wheelrail therefore offers several families, chosen by name. Each law
evaluates vectorised in numpy (:meth:`ThirdBodyLaw.evaluate`) and gives a code and a flat coefficient vector
for the compiled kernels (:meth:`ThirdBodyLaw.kernel_spec`, slots in :mod:`wheelrail.parameters.layout`).

Units of the constants: p in MPa, T in °C, stresses in MPa, compliances Le, Lp in µm/MPa (= 1e-12 m/Pa).

Laws
----
``quadratic`` (6 constants per quantity)
    X = c0 + c1 p + c2 T + c3 p² + c4 p T + c5 T², inputs clamped to the calibrated (p, T) box.
``exponential``
    X = (c0 + c1 p + c2 p²) · exp(−(c3 + c4 p + c5 p²)(T − T_ref)) (optional 7th constant T_ref, default 25 °C).
``transition`` (wet → dry)
    τc_i/p = (1 − s) a_i,w e^{−(T−T_r)⁺/θ_w} + s a_i,d e^{−(T−T_r)⁺/θ_d}, s = 1/(1 + e^{−(T − T_tr)/ΔT_tr});
    Le = Le0 + Le_p p, Lp = Lp0 + Lp_p p. A water film that is weak and softens quickly gives way to a drier,
    stronger layer when the flash temperature drives the water off.
``film`` (wet → dry by frictional work)
    As ``transition``, but the switch is driven by the frictional energy per unit area E dissipated on the
    surface since it entered the contact, s = 1/(1 + e^{−(E − E_tr)/ΔE_tr}) (E, E_tr, ΔE_tr in kJ/m²), a measure
    of how much work has gone into squeezing out and shearing the film (E_tr is a fit constant; water at the
    contact pressures is above its critical pressure and does not boil); optionally the wet
    strengths scale with the rolling speed v as (v_ref + v_c)/(v + v_c) (km/h), the shape of wet-rail planning
    curves (the film thickens with speed). The evaluation then needs ``energy`` and ``speed``.

``mixed`` (mixed lubrication by water, docs/model.md §5.5)
    τc2 = p [f_a μ_b e^{−(T−T_ref)⁺/θ_b} + (1 − f_a) γ_L min(1, (η(T)/η(T_ref))^m)], τc1 = r1 τc2, where the
    asperities carry the share f_a(Λ) of the load and the water film the rest at its limiting shear, which falls
    with the water's viscosity (exponent m); Λ = h/σ with the
    elastohydrodynamic film thickness h = C (φ η_w(T_f) V)^n at the film temperature T_f = T + (k − 1)(T − T_ref)⁺
    (the layer's flash heating, raised by the asperity heating factor k ≥ 1: thermal thinning) and
    the rolling speed V, σ from the wheel's and the rail's roughness (:mod:`wheelrail.lubrication`). The film
    constant C depends on the contact (load, ellipticity, R_x, E'): :meth:`ThirdBodyLaw.for_contact` binds it.

Every law enforces τc1 ≥ 1 kPa, τc2 ≥ 1.001 τc1, Le ≥ 0 and Lp ≥ 1e-16 m/Pa.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import wheelrail.parameters.layout as lay
from wheelrail import _validate as check
from wheelrail.errors import InputError

__all__ = ["ThirdBodyLaw", "LAW_SCHEMAS", "law_kinds"]

MPA = 1e6
UM_PER_MPA = 1e-12
QUANTITIES = lay.QUANTITIES
DEFAULT_P_RANGE = (0.0, 3000.0)
DEFAULT_T_RANGE = (-50.0, 1200.0)

#: per law kind: coefficient name -> (unit, low, high); the polynomial kinds take a list per quantity
LAW_SCHEMAS = {
    "transition": {
        "a1_wet": ("-", 0.0, 1.0),
        "a2_wet": ("-", 0.0, 1.0),
        "a1_dry": ("-", 0.0, 1.5),
        "a2_dry": ("-", 0.0, 1.5),
        "theta_wet": ("degC", 0.1, 5000.0),
        "theta_dry": ("degC", 0.1, 5000.0),
        "T_transition": ("degC", -50.0, 1000.0),
        "dT_transition": ("degC", 0.01, 500.0),
        "T_ref": ("degC", -50.0, 500.0),
        "Le": ("um/MPa", 0.0, 1000.0),
        "Lp": ("um/MPa", 1e-6, 1e5),
        "Le_p": ("um/MPa/MPa", -10.0, 10.0),
        "Lp_p": ("um/MPa/MPa", -100.0, 100.0),
    },
    "quadratic": {q: ("list of 6", -1e6, 1e6) for q in QUANTITIES},
    "exponential": {q: ("list of 6 or 7", -1e6, 1e6) for q in QUANTITIES},
}
#: the film law: the transition law's constants with the switch in frictional energy instead of temperature, and
#: the optional speed factor
LAW_SCHEMAS["film"] = {
    **{{"T_transition": "E_transition", "dT_transition": "dE_transition"}.get(k, k): v
       for k, v in LAW_SCHEMAS["transition"].items()},
    "E_transition": ("kJ/m2", 1e-3, 1e4),
    "dE_transition": ("kJ/m2", 1e-3, 1e4),
    "v_c": ("km/h", 0.0, 2000.0),
    "v_ref": ("km/h", 1.0, 1000.0),
}  # fmt: skip
#: the mixed-lubrication law (its choice entries hold a tuple of the allowed names)
LAW_SCHEMAS["mixed"] = {
    "mu_boundary": ("-", 0.01, 1.5),
    "theta_boundary": ("degC", 0.1, 5000.0),
    "gamma_limit": ("-", 0.0, 0.5),
    "shear_exponent": ("-", 0.0, 20.0),
    "asperity_heating": ("-", 1.0, 100.0),
    "r1": ("-", 0.05, 0.99),
    "Rq_wheel": ("um", 0.005, 20.0),
    "Rq_rail": ("um", 0.005, 20.0),
    "viscosity_factor": ("-", 1e-3, 1e6),
    "supply": ("-", 1e-3, 1.0),
    "R_x": ("m", 0.05, 20.0),
    "alpha": ("1/GPa", 0.0, 100.0),
    "film_formula": ("choice", ("isoviscous-elastic", "piezoviscous-elastic")),
    "load_share": ("choice", ("gaussian", "greenwood-tripp")),
    "gt_constant": ("-", 1e-9, 1.0),
    **{k: LAW_SCHEMAS["transition"][k] for k in ("T_ref", "Le", "Lp", "Le_p", "Lp_p")},
}
#: the mixed law's defaults of its optional entries: the braking case's wheel radius on a straight rail [m], water's
#: pressure-viscosity coefficient (unused by the isoviscous formula) [1/GPa], the formula, the load-share model
MIXED_DEFAULTS = {"R_x": 0.46, "alpha": 0.0, "film_formula": "isoviscous-elastic", "load_share": "gaussian",
                  "supply": 1.0, "viscosity_factor": 1.0, "T_ref": 25.0, "shear_exponent": 0.0,
                  "asperity_heating": 1.0}  # fmt: skip
_OPTIONAL = {
    "mixed": {"Le_p", "Lp_p", "gt_constant", *MIXED_DEFAULTS},
    "transition": {"Le_p", "Lp_p"},
    "film": {"Le_p", "Lp_p", "v_c", "v_ref"},
    "quadratic": set(),
    "exponential": set(),
}
#: the film law's reference speed of its speed factor when a set gives v_c but not v_ref [km/h]
DEFAULT_V_REF = 300.0
_LENGTHS = {"quadratic": (6,), "exponential": (6, 7)}


def law_kinds() -> dict[str, str]:
    """Names and one-line descriptions of the third-body law families."""
    return {
        "quadratic": "X = c0 + c1 p + c2 T + c3 p^2 + c4 p T + c5 T^2 per quantity",
        "exponential": "X = (c0 + c1 p + c2 p^2) exp(-(c3 + c4 p + c5 p^2)(T - T_ref)) per quantity",
        "transition": "water film giving way to a dry layer above T_transition; tau_c proportional to p",
        "film": "water film giving way to a dry layer once the frictional work exceeds E_transition",
        "mixed": "mixed lubrication: asperities (boundary friction) and an EHL water film share the load by film ratio",
    }


def bad_coefficient(where: str, key: str, value, unit: str, lo: float, hi: float) -> InputError:
    """The error of a coefficient that is text or outside its range (one message for every schema)."""
    what = f"is text, not a number [{unit}]" if isinstance(value, str) else f"{unit} outside its range [{lo}, {hi}]"
    return InputError(f"{where}: {key} = {value!r} {what}")


def check_coefficients(kind: str, coefficients: dict, where: str = "third-body law") -> None:
    """Refuse unknown, missing or out-of-range coefficients of a law kind (one schema per kind)."""
    if kind not in LAW_SCHEMAS:
        raise InputError(f"{where}: unknown third-body law {kind!r}; valid: {', '.join(LAW_SCHEMAS)}")
    schema = LAW_SCHEMAS[kind]
    for key in coefficients:
        if key not in schema:
            raise InputError(f"{where}: unknown coefficient {key!r} of a {kind} law; valid: {', '.join(schema)}")
    missing = [k for k in schema if k not in coefficients and k not in _OPTIONAL[kind]]
    if missing:
        raise InputError(f"{where}: the {kind} law is missing {', '.join(missing)}")
    for key, value in coefficients.items():
        if schema[key][0] == "choice":
            if value not in schema[key][1]:
                raise InputError(f"{where}: {key} = {value!r}; valid: {', '.join(schema[key][1])}")
            continue
        unit, lo, hi = schema[key]
        if kind in _LENGTHS:
            ok = (
                isinstance(value, (list, tuple))
                and len(value) in _LENGTHS[kind]
                and all(check.is_real(v) and lo <= v <= hi for v in value)
            )
            if not ok:
                raise InputError(f"{where}: {key} must be a {unit} finite numbers, got {value!r}")
        elif isinstance(value, bool) or not (check.is_real(value) and lo <= value <= hi):
            raise bad_coefficient(where, key, value, unit, lo, hi)
    if kind == "mixed":
        if coefficients.get("gamma_limit", 0.0) > coefficients.get("mu_boundary", 1.0):
            raise InputError(f"{where}: gamma_limit (the film's shear) must not exceed mu_boundary (the asperities')")
        if coefficients.get("load_share") == "greenwood-tripp" and "gt_constant" not in coefficients:
            raise InputError(f"{where}: the greenwood-tripp load share needs gt_constant (K of Greenwood & Tripp)")
        if coefficients.get("film_formula") == "piezoviscous-elastic" and not coefficients.get("alpha", 0.0) > 0:
            raise InputError(f"{where}: the piezoviscous-elastic film formula needs alpha > 0 [1/GPa]")


def _floor(tc1, tc2, le, lp):
    tc1 = np.maximum(tc1, lay.TAU_FLOOR)
    tc2 = np.maximum(tc2, lay.TAU_RATIO_FLOOR * tc1)
    return tc1, tc2, np.maximum(le, 0.0), np.maximum(lp, lay.LP_FLOOR)


@dataclass(frozen=True)
class ThirdBodyLaw:
    """A parameter law of the third-body layer.

    Parameters
    ----------
    kind : {"quadratic", "exponential", "transition", "film", "mixed"}
    coefficients : dict
        ``quadratic``/``exponential``: one list of six constants per quantity ``tau_c1``, ``tau_c2``, ``Le``,
        ``Lp`` (``exponential`` may add a seventh, T_ref [°C], default 25). ``transition``: a1_wet, a2_wet,
        a1_dry, a2_dry [-], theta_wet, theta_dry, T_transition, dT_transition, T_ref [°C], Le, Lp [µm/MPa] and
        optional Le_p, Lp_p [µm/MPa per MPa]. ``film``: as ``transition`` with E_transition, dE_transition
        [kJ/m²] in place of T_transition, dT_transition, and optional v_c, v_ref [km/h] (speed factor).
        ``mixed``: mu_boundary, gamma_limit, r1 [-], theta_boundary [°C], Rq_wheel, Rq_rail [µm], Le, Lp
        [µm/MPa] and optional viscosity_factor, supply [-], R_x [m], alpha [1/GPa], film_formula, load_share,
        gt_constant, T_ref (:data:`LAW_SCHEMAS`, :data:`MIXED_DEFAULTS`).
    p_range : (float, float)
        Pressure range of the calibration; inputs are clamped to it. [MPa]
    T_range : (float, float)
        Temperature range of the calibration; inputs are clamped to it. [°C]
    contact : tuple or None
        The per-contact constants of a ``mixed`` law, (film constant C, exponent n, E' [Pa]), set by
        :meth:`for_contact`; a mixed law is evaluated only once bound.

    Examples
    --------
    >>> law = ThirdBodyLaw("transition", {"a1_wet": 0.04, "a2_wet": 0.05, "a1_dry": 0.1, "a2_dry": 0.2,
    ...     "theta_wet": 20, "theta_dry": 60, "T_transition": 40, "dT_transition": 2, "T_ref": 25,
    ...     "Le": 0.8, "Lp": 3.0})
    >>> tc1, tc2, le, lp = law(500e6, 25.0)
    >>> round(float(tc1) / 1e6, 3), round(float(le) * 1e12, 3)
    (20.017, 0.8)
    """

    kind: str
    coefficients: dict
    p_range: tuple = DEFAULT_P_RANGE
    T_range: tuple = DEFAULT_T_RANGE
    contact: tuple | None = None

    def __post_init__(self):
        check_coefficients(self.kind, self.coefficients)

    @property
    def needs_history(self) -> bool:
        """True when the law also reads the frictional energy and the rolling speed (``film``, ``mixed``)."""
        return self.kind in ("film", "mixed")

    def value(self, key: str):
        """A coefficient with the law's default where it is optional (the mixed law's :data:`MIXED_DEFAULTS`).

        Parameters
        ----------
        key : str
            The coefficient's name.

        Returns
        -------
        float
            In the coefficient's unit (:data:`LAW_SCHEMAS`).
        """
        if key in self.coefficients:
            return self.coefficients[key]
        if self.kind == "mixed" and key in MIXED_DEFAULTS:
            return MIXED_DEFAULTS[key]
        raise KeyError(key)

    def for_contact(
        self, water_temperature: float, reference: str = "water", *, load=None, semi_axes=None, modulus=None
    ) -> ThirdBodyLaw:
        """The law as it applies to one contact on a rail whose water (or contaminant) is at ``water_temperature``.

        ``reference="water"`` counts the thermal softening from the water's temperature: T_ref becomes it and a
        transition temperature moves with it (docs/model.md §5.4), so the layer on a warm rail has the calibrated
        strength and loses it to heating only (the contact's flash heating, a wheel's stored heat, the axles
        ahead). ``"law"`` keeps the law's own T_ref (the strength falls with the rail temperature). The quadratic
        and exponential laws carry their temperatures in their polynomials and are returned unchanged.

        A ``mixed`` law is also bound to the contact's load, semi-axes and reduced modulus (the film constant of
        :func:`wheelrail.lubrication.film_constant`).

        Parameters
        ----------
        water_temperature : float
            Of the water (or contaminant) on the rail. [°C]
        reference : {"water", "law"}
            Where the softening counts from.
        load : float, optional
            The contact's normal load (mixed law). [N]
        semi_axes : (float, float), optional
            a along and b across the rolling direction (mixed law). [m]
        modulus : float, optional
            Reduced modulus E' (mixed law). [Pa]

        Returns
        -------
        ThirdBodyLaw
        """
        if reference not in ("water", "law"):
            raise InputError(f"softening reference {reference!r}; valid: water, law")
        c = self.coefficients
        new = dict(c)
        if self.kind in ("transition", "film", "mixed") and reference == "water":
            shift = float(water_temperature) - self.value("T_ref")
            if shift != 0.0:
                new["T_ref"] = float(water_temperature)
                if self.kind == "transition":
                    new["T_transition"] = c["T_transition"] + shift
        contact = self.contact
        if self.kind == "mixed":
            from wheelrail import lubrication as lub

            if load is None or semi_axes is None or modulus is None:
                raise InputError("a mixed-lubrication law needs the contact's load, semi-axes and modulus")
            a, b = semi_axes
            C, n = lub.film_constant(load, self.value("R_x"), b / a, modulus, self.value("film_formula"),
                                     self.value("alpha") * 1e-9)  # fmt: skip
            contact = (C * self.value("supply"), n, float(modulus))
        if new == c and contact == self.contact:
            return self
        return ThirdBodyLaw(self.kind, new, self.p_range, self.T_range, contact)

    def evaluate(self, pressure, temperature, energy=0.0, speed=None):
        """The layer's critical stresses and flexibilities (vectorised).

        Parameters
        ----------
        pressure : float or array_like
            Normal pressure. [Pa]
        temperature : float or array_like
            Layer temperature. [°C]
        energy : float or array_like
            Frictional energy per unit area dissipated since the surface entered the contact (the ``film`` law
            only). [J/m²]
        speed : float, optional
            Rolling speed (a ``film`` law with a speed factor). [m/s]

        Returns
        -------
        tuple of ndarray
            τc1, τc2 [Pa], Le, Lp [m/Pa].
        """
        return self.evaluate_with_derivative(pressure, temperature, energy, speed)[:4]

    def evaluate_with_derivative(self, pressure, temperature, energy=0.0, speed=None):
        """τc1, τc2, Le, Lp and their derivatives with respect to the temperature (vectorised; zero where the
        temperature is clamped to the calibrated range or a floor holds). The ECF temperature iteration takes Newton
        steps with them (docs/model.md §6.3).

        Parameters
        ----------
        pressure, temperature, energy, speed :
            As in :meth:`evaluate`. [Pa], [°C], [J/m²], [m/s]

        Returns
        -------
        tuple of ndarray
            τc1, τc2 [Pa], Le, Lp [m/Pa], then their temperature derivatives [Pa/K], [m/(Pa K)].
        """
        p = np.clip(np.asarray(pressure, float) / MPA, *self.p_range)
        T_in = np.asarray(temperature, float)
        inside = (T_in > self.T_range[0]) & (T_in < self.T_range[1])
        T = np.clip(T_in, *self.T_range)
        c = self.coefficients
        if self.kind == "quadratic":
            vals, ders = [], []
            for k in QUANTITIES:
                a = c[k]
                vals.append(a[0] + a[1] * p + a[2] * T + a[3] * p * p + a[4] * p * T + a[5] * T * T)
                ders.append(a[2] + a[4] * p + 2.0 * a[5] * T)
        elif self.kind == "exponential":
            vals, ders = [], []
            for k in QUANTITIES:
                a = c[k]
                tref = a[6] if len(a) > 6 else 25.0
                rate = a[3] + a[4] * p + a[5] * p * p
                v = (a[0] + a[1] * p + a[2] * p * p) * np.exp(-rate * (T - tref))
                vals.append(v)
                ders.append(-rate * v)
        elif self.kind == "mixed":
            vals, ders = self._mixed(p, T, speed)
        else:
            if self.kind == "film":
                e = np.asarray(energy, float) * 1e-3
                s = 1.0 / (1.0 + np.exp(-(e - c["E_transition"]) * (1.0 / c["dE_transition"])))
                ds = 0.0
                g = 1.0
                if "v_c" in c:
                    if speed is None:
                        raise InputError("a film law with a speed factor (v_c) needs the rolling speed")
                    v = np.asarray(speed, float) * 3.6
                    g = (c.get("v_ref", DEFAULT_V_REF) + c["v_c"]) / (v + c["v_c"])
            else:
                i_dt = 1.0 / c["dT_transition"]
                s = 1.0 / (1.0 + np.exp(-(T - c["T_transition"]) * i_dt))
                ds = s * (1.0 - s) * i_dt
                g = 1.0
            dT = np.maximum(T - c["T_ref"], 0.0)
            hot = dT > 0.0
            # the reciprocals as the compiled kernel takes them (the same rounding)
            i_tw, i_td = 1.0 / c["theta_wet"], 1.0 / c["theta_dry"]
            sw, sd = g * np.exp(-dT * i_tw), np.exp(-dT * i_td)
            dsw, dsd = np.where(hot, -sw * i_tw, 0.0), np.where(hot, -sd * i_td, 0.0)
            vals, ders = [], []
            for wet, dry in (("a1_wet", "a1_dry"), ("a2_wet", "a2_dry")):
                aw, ad = c[wet], c[dry]
                vals.append(p * ((1 - s) * aw * sw + s * ad * sd))
                ders.append(p * (ds * (ad * sd - aw * sw) + (1 - s) * aw * dsw + s * ad * dsd))
            vals += [c["Le"] + c.get("Le_p", 0.0) * p, c["Lp"] + c.get("Lp_p", 0.0) * p]
            ders += [0.0, 0.0]
        ders = [np.where(inside, d, 0.0) for d in ders]
        t1v, t2v = vals[0] * MPA, vals[1] * MPA
        lev, lpv = vals[2] * UM_PER_MPA, vals[3] * UM_PER_MPA
        tc1, tc2, le, lp = _floor(t1v, t2v, lev, lpv)
        d1 = np.where(t1v > lay.TAU_FLOOR, ders[0] * MPA, 0.0)
        d2 = np.where(t2v > lay.TAU_RATIO_FLOOR * tc1, ders[1] * MPA, lay.TAU_RATIO_FLOOR * d1)
        dle = np.where(lev > 0.0, ders[2] * UM_PER_MPA, 0.0)
        dlp = np.where(lpv > lay.LP_FLOOR, ders[3] * UM_PER_MPA, 0.0)
        return tc1, tc2, le, lp, d1, d2, dle, dlp

    def _mixed(self, p, T, speed):
        """Values and temperature derivatives of the mixed law at p [MPa], T [°C] (docs/model.md §5.5)."""
        from scipy.special import erfc

        from wheelrail import lubrication as lub

        if self.contact is None:
            raise InputError("a mixed-lubrication law must be bound to a contact first (ThirdBodyLaw.for_contact)")
        if speed is None:
            raise InputError("a mixed-lubrication law needs the rolling speed")
        C, n, modulus = self.contact
        v = self.value
        k = v("asperity_heating")
        hot = T > v("T_ref")
        Tf = np.where(hot, T + (k - 1.0) * (T - v("T_ref")), T)
        Tv = np.clip(Tf, *lub.VISCOSITY_T_RANGE)
        in_v = (Tf > lub.VISCOSITY_T_RANGE[0]) & (Tf < lub.VISCOSITY_T_RANGE[1])
        eta = v("viscosity_factor") * lub.water_viscosity(Tv)
        dln_eta = np.where(in_v, -math.log(10.0) * lub.VOGEL_B / (Tv + 273.15 - lub.VOGEL_C) ** 2, 0.0)
        dln_eta = dln_eta * np.where(hot, k, 1.0)  # d ln η / dT through T_f
        sigma = lub.composite_roughness(v("Rq_wheel"), v("Rq_rail")) * 1e-6
        lam = C * (eta * np.asarray(speed, float)) ** n / sigma
        dlam = n * lam * dln_eta
        if v("load_share") == "gaussian":
            f = erfc(lam / math.sqrt(2.0))
            df = -math.sqrt(2.0 / math.pi) * np.exp(-0.5 * lam * lam)
        else:
            ke = v("gt_constant") * modulus / MPA
            F, dF = lub.greenwood_tripp_f52(lam)
            raw = ke * F / np.maximum(p, 1e-6)
            f = np.minimum(raw, 1.0)
            df = np.where(raw < 1.0, ke * dF / np.maximum(p, 1e-6), 0.0)
        df = df * dlam
        mu_b, gam, r1 = v("mu_boundary"), v("gamma_limit"), v("r1")
        i_tb = 1.0 / v("theta_boundary")
        dT = np.maximum(T - v("T_ref"), 0.0)
        sb = np.exp(-dT * i_tb)
        dsb = np.where(dT > 0.0, -sb * i_tb, 0.0)
        m = v("shear_exponent")
        eta_ref = v("viscosity_factor") * lub.water_viscosity(v("T_ref"))
        raw_sf = (eta / eta_ref) ** m
        sf = np.minimum(raw_sf, 1.0)
        dsf = np.where(raw_sf < 1.0, m * sf * dln_eta, 0.0)
        mu = f * mu_b * sb + (1.0 - f) * gam * sf
        dmu = df * (mu_b * sb - gam * sf) + f * mu_b * dsb + (1.0 - f) * gam * dsf
        le = v("Le") + self.coefficients.get("Le_p", 0.0) * p
        lp = v("Lp") + self.coefficients.get("Lp_p", 0.0) * p
        return [r1 * p * mu, p * mu, le, lp], [r1 * p * dmu, p * dmu, 0.0, 0.0]

    def __call__(self, pressure, temperature, energy=0.0, speed=None):
        return self.evaluate(pressure, temperature, energy, speed)

    def kernel_spec(self) -> tuple[int, np.ndarray]:
        """(law code, flat float64 coefficient vector) for the compiled kernels (computed once per law)."""
        spec = self.__dict__.get("_kernel_spec")
        if spec is None:
            spec = self._build_kernel_spec()
            object.__setattr__(self, "_kernel_spec", spec)
        return spec

    def _build_kernel_spec(self):
        v = np.zeros(lay.N_COEF)
        v[lay.P_LOW], v[lay.P_HIGH] = self.p_range
        v[lay.T_LOW], v[lay.T_HIGH] = self.T_range
        c = self.coefficients
        if self.kind in ("quadratic", "exponential"):
            for slot, q in zip((lay.TAU_C1, lay.TAU_C2, lay.LE, lay.LP), QUANTITIES):
                a = list(c[q]) + ([] if self.kind == "quadratic" or len(c[q]) == 7 else [25.0])
                v[slot : slot + len(a)] = a
            code = lay.LawKind.QUADRATIC if self.kind == "quadratic" else lay.LawKind.EXPONENTIAL
        elif self.kind == "mixed":
            from wheelrail import lubrication as lub

            if self.contact is None:
                raise InputError("a mixed-lubrication law must be bound to a contact first (ThirdBodyLaw.for_contact)")
            C, n, modulus = self.contact
            val = self.value
            v[lay.DT_TRANSITION] = v[lay.THETA_WET] = v[lay.THETA_DRY] = v[lay.DE_TRANSITION] = 1.0
            v[lay.T_REF], v[lay.LE0], v[lay.LP0] = val("T_ref"), val("Le"), val("Lp")
            v[lay.LE_P], v[lay.LP_P] = c.get("Le_p", 0.0), c.get("Lp_p", 0.0)
            v[lay.MU_B], v[lay.THETA_B], v[lay.GAMMA_L], v[lay.R1] = (
                val("mu_boundary"), val("theta_boundary"), val("gamma_limit"), val("r1"))  # fmt: skip
            v[lay.FILM_C], v[lay.FILM_N] = C, n
            v[lay.SIGMA] = lub.composite_roughness(val("Rq_wheel"), val("Rq_rail")) * 1e-6
            v[lay.VISC_FACTOR] = val("viscosity_factor")
            v[lay.SHEAR_M] = val("shear_exponent")
            v[lay.ASP_HEAT] = val("asperity_heating")
            gt = val("load_share") == "greenwood-tripp"
            v[lay.SHARE] = lay.SHARE_GREENWOOD_TRIPP if gt else lay.SHARE_GAUSSIAN
            v[lay.GT_KE] = c["gt_constant"] * modulus / MPA if gt else 0.0
            code = lay.LawKind.MIXED
        else:
            for i, k in enumerate(lay.TRANSITION_KEYS):
                v[lay.FIRST + i] = c.get(k, 0.0)
            code = lay.LawKind.TRANSITION
            if self.kind == "film":
                v[lay.T_TRANSITION], v[lay.DT_TRANSITION] = 0.0, 1.0
                v[lay.V_C] = c.get("v_c", lay.NO_SPEED_FACTOR)
                v[lay.V_REF] = c.get("v_ref", DEFAULT_V_REF)
                code = lay.LawKind.FILM
        return int(code), v
