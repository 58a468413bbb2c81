"""Codes and tolerances shared by the compiled ECF kernel and its numpy twin (one place for both)."""

from __future__ import annotations

from enum import IntEnum

__all__ = [
    "PlasticBranch",
    "NEWTON_RTOL",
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


#: Newton on the plastic displacement of the incremental law: relative tolerance and iteration cap. The iteration
#: stops after a step δ whose remaining error, κ δ²/2 with κ = f''/|f'| (Newton's quadratic convergence on this
#: convex function), is below NEWTON_RTOL |u_p|: most evaluations from a good start then take one step
NEWTON_RTOL = 1e-10
NEWTON_MAXIT = 80
#: Newton on z = ln((τc2 − τ)/Δτ) of the series (deformation) law: absolute tolerance and cap
SERIES_ATOL = 1e-13
SERIES_MAXIT = 60
#: substitution on a cell's plastic slip when the layer has a slip memory (same relative tolerance as Newton)
MEMORY_MAXIT = 60
