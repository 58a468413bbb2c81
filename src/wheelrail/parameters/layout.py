"""The one table of the third-body laws' codes and of the slots of their flat coefficient vector.

The compiled kernels (``wheelrail.tangential._kernels``) and :meth:`ThirdBodyLaw.kernel_spec` both read these
names, so the offsets are written once. Changing this file changes compiled code: numba's on-disk cache keys on
the kernel file only, so touch ``_kernels.py`` (or clear ``__pycache__``) after editing it.
"""

from __future__ import annotations

from enum import IntEnum

__all__ = ["LawKind", "QUANTITIES", "TRANSITION_KEYS", "MIXED_KEYS", "N_COEF"]


class LawKind(IntEnum):
    """Codes of the built-in third-body laws (the compiled kernels' ``kind``).

    Attributes
    ----------
    QUADRATIC, EXPONENTIAL, TRANSITION, FILM, MIXED : int
        0 to 4, the law kinds of :data:`wheelrail.parameters.laws.LAW_SCHEMAS`.
    """

    QUADRATIC = 0
    EXPONENTIAL = 1
    TRANSITION = 2
    FILM = 3
    MIXED = 4


QUANTITIES = ("tau_c1", "tau_c2", "Le", "Lp")

# slots 0..3: the calibrated box the inputs are clamped to (p in MPa, T in °C)
P_LOW, P_HIGH, T_LOW, T_HIGH = 0, 1, 2, 3
FIRST = 4
#: per-quantity block of the quadratic/exponential laws (6 or 7 constants in a block of 8)
STRIDE = 8
TAU_C1, TAU_C2, LE, LP = (FIRST + STRIDE * i for i in range(4))

#: the transition and film laws' constants, in slot order from FIRST (the film law leaves T_transition and
#: dT_transition unused and adds the last four: the removal energy and its width [kJ/m²], the speed-factor
#: constants [km/h]; v_c < 0 means no speed factor)
TRANSITION_KEYS = (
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
    "E_transition",
    "dE_transition",
    "v_c",
    "v_ref",
)
(
    A1_WET,
    A2_WET,
    A1_DRY,
    A2_DRY,
    THETA_WET,
    THETA_DRY,
    T_TRANSITION,
    DT_TRANSITION,
    T_REF,
    LE0,
    LP0,
    LE_P,
    LP_P,
    E_TRANSITION,
    DE_TRANSITION,
    V_C,
    V_REF,
) = range(FIRST, FIRST + len(TRANSITION_KEYS))
#: the film law's value of v_c when it has no speed factor
NO_SPEED_FACTOR = -1.0

#: the mixed-lubrication law's slots after the transition keys (it shares T_REF, LE0, LP0, LE_P, LP_P with them and
#: sets the transition's widths to 1): boundary friction μ_b [-], its softening temperature θ_b [°C], the film's
#: limiting-shear coefficient γ_L [-], τc1/τc2 [-], and the per-contact constants the law is bound to
#: (:meth:`ThirdBodyLaw.for_contact`): film constant C and exponent n of h = C (η V)^n [m, η in Pa s, V in m/s],
#: composite roughness σ [m], the fluid's viscosity factor over water [-], the load-share model (0 Gaussian bearing
#: area, 1 Greenwood–Tripp), Greenwood–Tripp's K E' [MPa] the exponent m of the film's shear (η(T)/η(T_ref))^m
#: and the asperity heating factor k of the film temperature T_f = T + (k − 1)(T − T_ref)⁺
MIXED_KEYS = ("mu_b", "theta_b", "gamma_l", "r1", "film_c", "film_n", "sigma", "visc_factor", "share", "gt_ke",
              "shear_m", "asp_heat")  # fmt: skip
MU_B, THETA_B, GAMMA_L, R1, FILM_C, FILM_N, SIGMA, VISC_FACTOR, SHARE, GT_KE, SHEAR_M, ASP_HEAT = range(
    FIRST + len(TRANSITION_KEYS), FIRST + len(TRANSITION_KEYS) + len(MIXED_KEYS)
)
#: codes of the mixed law's load-share models
SHARE_GAUSSIAN, SHARE_GREENWOOD_TRIPP = 0, 1

N_COEF = max(FIRST + STRIDE * 4, FIRST + len(TRANSITION_KEYS) + len(MIXED_KEYS))

# the floors every law enforces (Pa and m/Pa)
TAU_FLOOR = 1e3
TAU_RATIO_FLOOR = 1.001
LP_FLOOR = 1e-16
