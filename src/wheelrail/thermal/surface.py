"""Slow surface temperatures between contacts: the rail left by the axles ahead and the wheel's running band
(docs/model.md §6.5, docs/closed-loop.md §4).

Both are a semi-infinite steel body heated at its surface by a uniform flux for a while and then cooling by
conduction into the body: the classical solution (Carslaw & Jaeger, *Conduction of Heat in Solids*, 2nd ed.
1959, §2.9) of a constant flux q switched on at t = 0, superposed with −q switched on at t = t_c,

.. math:: \\Delta T(t) = \\frac{2 q}{\\beta\\sqrt{\\pi}}\\left[\\sqrt{t} - \\sqrt{t - t_c}\\right],
   \\qquad \\beta = \\sqrt{\\lambda\\rho c}

(the second root only once t > t_c). The functions take and return plain floats and use only :mod:`math`, so the
closed-loop kernel compiles the very same functions (numba) and the Python side calls them as they are.
"""

from __future__ import annotations

import math

__all__ = ["source_rise", "partition"]

_SQRT_PI = math.sqrt(math.pi)


def source_rise(flux: float, duration: float, elapsed: float, effusivity: float) -> float:
    """Surface temperature rise of a semi-infinite body ``elapsed`` after a uniform flux began that lasted
    ``duration``.

    Parameters
    ----------
    flux : float
        q. [W/m²]
    duration : float
        t_c, how long the flux acted. [s]
    elapsed : float
        Time since the flux began. [s]
    effusivity : float
        β = √(λ ρ c) of the body. [W s^½/(m² K)]

    Returns
    -------
    float
        ΔT (0 before the flux began). [K]

    Examples
    --------
    >>> round(source_rise(1e6, 1.0, 1.0, 13000.0), 3)  # 2 q √t/(β √π) while the flux lasts
    86.798
    """
    if elapsed <= 0.0:
        return 0.0
    late = elapsed - duration
    tail = math.sqrt(late) if late > 0.0 else 0.0
    return 2.0 * flux / (effusivity * _SQRT_PI) * (math.sqrt(elapsed) - tail)


def partition(mode: int, beta_w: float, beta_r: float, wheel_speed: float, rail_speed: float) -> float:
    """The wheel's share α of the frictional power (:func:`wheelrail.thermal.heat_partition` for one pair of
    speeds; ``mode`` 0 ``"speed"``, 1 ``"effusivity"``, 2 ``"half"``). A wheel at rest (locked) takes none of it in
    the ``"speed"`` mode: the rail moves through the contact, the wheel's spot does not.

    Parameters
    ----------
    mode : int
        0 ``"speed"``, 1 ``"effusivity"``, 2 ``"half"``.
    beta_w, beta_r : float
        The wheel's and the rail's thermal effusivity. [W s^0.5/(m² K)]
    wheel_speed, rail_speed : float
        The surfaces' speeds through the contact. [m/s]

    Returns
    -------
    float
        α. [-]

    Examples
    --------
    >>> partition(0, 1.0, 1.0, 80.0, 80.0)
    0.5
    """
    if mode == 1:
        return beta_w / (beta_w + beta_r)
    if mode == 2:
        return 0.5
    if wheel_speed <= 0.0:
        return 0.0
    sw = beta_w * math.sqrt(wheel_speed)
    return sw / (sw + beta_r * math.sqrt(max(rail_speed, 1e-12)))
