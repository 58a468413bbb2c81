"""Physical constants and the reference paper's standard values, in SI."""

from __future__ import annotations

__all__ = ["GRAVITY", "axle_load_to_wheel_load", "PAPER_WHEEL_LOAD", "STEEL_SOLIDUS_C", "warn_if_molten"]

#: gravitational acceleration used to turn tonnes into newtons (the reference paper: 14 t → 68.67 kN per wheel)
GRAVITY = 9.81


def axle_load_to_wheel_load(axle_tonnes: float) -> float:
    """Static wheel load of an axle load in tonnes: m·g/2 with g = 9.81 m/s².

    Parameters
    ----------
    axle_tonnes : float
        Axle load. [t]

    Returns
    -------
    float
        Wheel load. [N]

    Examples
    --------
    >>> axle_load_to_wheel_load(14.0)
    68670.0
    """
    return axle_tonnes * 1000.0 * GRAVITY / 2.0


#: the reference paper's wheel load: 14 t axle load [N]
PAPER_WHEEL_LOAD = axle_load_to_wheel_load(14.0)


#: solidus of a 0.5 % carbon wheel or rail steel (iron-carbon phase diagram, about 1450-1470 °C; taken low):
#: a computed surface temperature above it lies outside every model here (they assume solid steel) [°C]
STEEL_SOLIDUS_C = 1400.0


def warn_if_molten(T_max_C, where: str) -> bool:
    """Warn (:class:`~wheelrail.errors.WheelRailWarning`) when a surface temperature exceeds the steel solidus.

    Parameters
    ----------
    T_max_C : float or array_like
        A surface temperature or an array of them (NaN where a model has none). [°C]
    where : str
        What the temperature is of, for the message.

    Returns
    -------
    bool
        Whether it warned.
    """
    import warnings

    import numpy as np

    from wheelrail.errors import WheelRailWarning

    T = np.asarray(T_max_C, float)
    T = T[np.isfinite(T)]
    T_max_C = float(T.max()) if T.size else float("nan")
    if T.size and T_max_C > STEEL_SOLIDUS_C:
        warnings.warn(
            f"{where}: the surface temperature reaches {T_max_C:.0f} °C, above the solidus of steel "
            f"(~{STEEL_SOLIDUS_C:.0f} °C): the result lies outside the models' validity (solid steel)",
            WheelRailWarning,
            stacklevel=3,
        )
        return True
    return False
