"""The one table of the third-body laws' codes and of the slots of their flat coefficient vector.

The compiled kernels (``wheelrail.tangential._kernels``) and :meth:`ThirdBodyLaw.kernel_spec` both read these
names, so the offsets are written once. Changing this file changes compiled code: numba's on-disk cache keys on
the kernel file only, so touch ``_kernels.py`` (or clear ``__pycache__``) after editing it.
"""

from __future__ import annotations

from enum import IntEnum

__all__ = ["LawKind", "QUANTITIES", "TRANSITION_KEYS", "N_COEF"]


class LawKind(IntEnum):
    """Codes of the built-in third-body laws."""

    QUADRATIC = 0
    EXPONENTIAL = 1
    TRANSITION = 2
    FILM = 3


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

N_COEF = max(FIRST + STRIDE * 4, FIRST + len(TRANSITION_KEYS))

# the floors every law enforces (Pa and m/Pa)
TAU_FLOOR = 1e3
TAU_RATIO_FLOOR = 1.001
LP_FLOOR = 1e-16
