"""Third-body-layer (3BL) parameter laws: τc1, τc2, Le, Lp as functions of pressure and temperature.

The reference paper's Eqs. 6–7 give each of τc1, τc2 (Eq. 6) and Le, Lp (Eq. 7) as a function of the local
pressure p and the 3BL temperature T with six constants; the functional forms and constants were lost (spec ecf
§8.1–8.2). wheelrail therefore offers several families, chosen by name. Each law evaluates vectorised in numpy
(:meth:`ThirdBodyLaw.evaluate`) and exposes a numeric code for the compiled kernels (:meth:`kernel_spec`).

Units of the constants: p in MPa, T in °C, stresses in MPa, compliances Le, Lp in µm/MPa (= 1e-12 m/Pa).

Laws
----
``quadratic`` (F1, 6 constants per quantity, spec §8.1)
    X = c0 + c1 p + c2 T + c3 p² + c4 p T + c5 T², inputs clamped to the calibrated (p, T) box.
``exponential`` (F2)
    X = (c0 + c1 p + c2 p²) · exp(−(c3 + c4 p + c5 p²)(T − T_ref)).
``transition`` (wet → dry, spec §8.5 structure)
    τc_i/p = (1 − s) a_i,w e^{−(T−T_r)⁺/θ_w} + s a_i,d e^{−(T−T_r)⁺/θ_d}, s = 1/(1 + e^{−(T − T_tr)/ΔT_tr});
    Le, Lp constant. It expresses a water film that is weak and softens quickly, and a drier, stronger layer
    that takes over when the flash temperature drives the water off.

Every law enforces τc1 ≥ 1 kPa, τc2 ≥ 1.001 τc1, Le ≥ 0 and Lp ≥ 1e-16 m/Pa.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wheelrail.errors import InputError

__all__ = ["ThirdBodyLaw", "LAWS", "make_law"]

MPA = 1e6
UM_PER_MPA = 1e-12
QUANTITIES = ("tau_c1", "tau_c2", "Le", "Lp")
LAW_IDS = {"quadratic": 0, "exponential": 1, "transition": 2}
#: coefficient slots per law in the flat kernel vector
N_COEF = 40

_TRANSITION_KEYS = (
    "a1_wet",
    "a2_wet",
    "a1_dry",
    "a2_dry",
    "theta_wet",
    "theta_dry",
    "T_transition",
    "dT_transition",
    "T_ref",
    "Le",
    "Lp",
    "Le_p",
    "Lp_p",
)


def _floor(tc1, tc2, le, lp):
    tc1 = np.maximum(tc1, 1e3)
    tc2 = np.maximum(tc2, 1.001 * tc1)
    return tc1, tc2, np.maximum(le, 0.0), np.maximum(lp, 1e-16)


@dataclass(frozen=True)
class ThirdBodyLaw:
    """A named parameter law of the third-body layer.

    Parameters
    ----------
    kind : {"quadratic", "exponential", "transition"}
    coefficients : dict
        ``quadratic``/``exponential``: one list of six constants per quantity ``tau_c1``, ``tau_c2``, ``Le``,
        ``Lp`` (``exponential`` may add a seventh, T_ref [°C], default 25). ``transition``: the keys
        a1_wet, a2_wet, a1_dry, a2_dry [-], theta_wet, theta_dry, T_transition, dT_transition, T_ref [°C],
        Le, Lp [µm/MPa] and optional Le_p, Lp_p [µm/MPa per MPa].
    p_range : (float, float)
        Pressure range of the calibration; inputs are clamped to it. [MPa]
    T_range : (float, float)
        Temperature range of the calibration; inputs are clamped to it. [°C]
    """

    kind: str
    coefficients: dict
    p_range: tuple = (0.0, 3000.0)
    T_range: tuple = (-50.0, 1200.0)
    extra: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        if self.kind not in LAW_IDS:
            raise InputError(f"unknown third-body law {self.kind!r}; valid: {', '.join(LAW_IDS)}")
        if self.kind in ("quadratic", "exponential"):
            for q in QUANTITIES:
                c = self.coefficients.get(q)
                n_ok = (6,) if self.kind == "quadratic" else (6, 7)
                if c is None or len(c) not in n_ok:
                    raise InputError(f"{self.kind} law needs {n_ok[0]} constants for {q}")
        else:
            missing = [k for k in _TRANSITION_KEYS[:11] if k not in self.coefficients]
            if missing:
                raise InputError(f"transition law is missing {', '.join(missing)}")

    def evaluate(self, pressure, temperature):
        """τc1, τc2 [Pa], Le, Lp [m/Pa] at pressure [Pa] and temperature [°C] (vectorised)."""
        p = np.clip(np.asarray(pressure, float) / MPA, *self.p_range)
        T = np.clip(np.asarray(temperature, float), *self.T_range)
        c = self.coefficients
        if self.kind == "quadratic":

            def f(k):
                a = c[k]
                return a[0] + a[1] * p + a[2] * T + a[3] * p * p + a[4] * p * T + a[5] * T * T

            vals = [f(k) for k in QUANTITIES]
        elif self.kind == "exponential":

            def f(k):
                a = c[k]
                tref = a[6] if len(a) > 6 else 25.0
                return (a[0] + a[1] * p + a[2] * p * p) * np.exp(-(a[3] + a[4] * p + a[5] * p * p) * (T - tref))

            vals = [f(k) for k in QUANTITIES]
        else:
            s = 1.0 / (1.0 + np.exp(-(T - c["T_transition"]) / c["dT_transition"]))
            dT = np.maximum(T - c["T_ref"], 0.0)
            sw, sd = np.exp(-dT / c["theta_wet"]), np.exp(-dT / c["theta_dry"])
            t1 = p * ((1 - s) * c["a1_wet"] * sw + s * c["a1_dry"] * sd)
            t2 = p * ((1 - s) * c["a2_wet"] * sw + s * c["a2_dry"] * sd)
            le = c["Le"] + c.get("Le_p", 0.0) * p
            lp = c["Lp"] + c.get("Lp_p", 0.0) * p
            vals = [t1, t2, le, lp]
        return _floor(vals[0] * MPA, vals[1] * MPA, vals[2] * UM_PER_MPA, vals[3] * UM_PER_MPA)

    def __call__(self, pressure, temperature):
        return self.evaluate(pressure, temperature)

    def kernel_spec(self):
        """(law id, flat float64 coefficient vector) for the compiled kernels (computed once per law)."""
        spec = self.__dict__.get("_kernel_spec")
        if spec is None:
            spec = self._build_kernel_spec()
            object.__setattr__(self, "_kernel_spec", spec)
        return spec

    def _build_kernel_spec(self):
        v = np.zeros(N_COEF)
        v[0:2] = self.p_range
        v[2:4] = self.T_range
        c = self.coefficients
        if self.kind in ("quadratic", "exponential"):
            for i, q in enumerate(QUANTITIES):
                a = list(c[q]) + ([] if self.kind == "quadratic" or len(c[q]) == 7 else [25.0])
                v[4 + 8 * i : 4 + 8 * i + len(a)] = a
        else:
            for i, k in enumerate(_TRANSITION_KEYS):
                v[4 + i] = c.get(k, 0.0)
        return LAW_IDS[self.kind], v


LAWS = tuple(LAW_IDS)


def make_law(spec: dict) -> ThirdBodyLaw:
    """Build a law from a parameter-set table ``{"kind": ..., "coefficients": {...}, "p_range": ..., ...}``."""
    try:
        kind = spec["kind"]
        coeffs = spec["coefficients"]
    except (KeyError, TypeError):
        raise InputError("a third-body law needs 'kind' and 'coefficients'") from None
    return ThirdBodyLaw(
        kind=kind,
        coefficients=dict(coeffs),
        p_range=tuple(spec.get("p_range_MPa", (0.0, 3000.0))),
        T_range=tuple(spec.get("T_range_C", (-50.0, 1200.0))),
    )
