"""Codes and tolerances shared by the compiled ECF kernel and its numpy twin (one place for both)."""

from __future__ import annotations

from enum import IntEnum

__all__ = [
    "PlasticBranch",
    "NEWTON_RTOL",
    "NEWTON_STEP_RTOL",
    "NEWTON_MAXIT",
    "SERIES_ATOL",
    "SERIES_MAXIT",
    "MEMORY_MAXIT",
]


class PlasticBranch(IntEnum):
    """The three forms of the third-body layer's plastic branch (see ``ECFOptions.plastic_branch``)."""

    SERIES = 0
    PAPER = 1
    INCREMENTAL = 2


#: Newton on the plastic displacement of the incremental law: relative step tolerance and iteration cap. The
#: iteration stops after a step below NEWTON_RTOL (relative) or, as Newton converges quadratically from the left on
#: this convex function, after one below NEWTON_STEP_RTOL, whose remaining error is about step²/(2a) ≲ 1e-11
#: relative (a = Δτ Lp, of the order of u_p): one exponential fewer per plastic evaluation
NEWTON_RTOL = 1e-10
NEWTON_STEP_RTOL = 1e-6
NEWTON_MAXIT = 80
#: Newton on z = ln((τc2 − τ)/Δτ) of the series (deformation) law: absolute tolerance and cap
SERIES_ATOL = 1e-13
SERIES_MAXIT = 60
#: substitution on a cell's plastic slip when the layer has a slip memory (same relative tolerance as Newton)
MEMORY_MAXIT = 60
