"""Physical constants and the reference paper's standard values, in SI."""

from __future__ import annotations

__all__ = ["GRAVITY", "axle_load_to_wheel_load", "PAPER_WHEEL_LOAD"]

#: gravitational acceleration used to turn tonnes into newtons (the reference paper: 14 t → 68.67 kN per wheel)
GRAVITY = 9.81


def axle_load_to_wheel_load(axle_tonnes: float) -> float:
    """Static wheel load of an axle load in tonnes: m·g/2 with g = 9.81 m/s². [N]

    Examples
    --------
    >>> axle_load_to_wheel_load(14.0)
    68670.0
    """
    return axle_tonnes * 1000.0 * GRAVITY / 2.0


#: the reference paper's wheel load: 14 t axle load [N]
PAPER_WHEEL_LOAD = axle_load_to_wheel_load(14.0)
