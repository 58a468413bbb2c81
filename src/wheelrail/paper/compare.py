"""The paper's numbers beside wheelrail's (numbers only) and the quantities that explain the differences, all
computed from the results."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from wheelrail.normal.patch import ContactGrid

import math

import numpy as np

from wheelrail.paper.cases import PAPER_VALUES
from wheelrail.tangential.state import RollingState
from wheelrail.thermal.flash import flash_temperature

__all__ = [
    "compare_rows",
    "full_sliding_temperature",
    "temperature_lower_bound",
    "dwell_values",
    "loading_falls",
]


def compare_rows(result: Any) -> list[dict]:
    """One row per number the paper reports: point, quantity, paper, wheelrail, difference.

    Parameters
    ----------
    result : BrakingResult

    Returns
    -------
    list of dict
    """
    table = {r["point"]: r for r in result.point_table()}
    rows = []
    for name, vals in PAPER_VALUES.items():
        ours = table.get(name)
        for q, ref in vals.items():
            got = None if ours is None else ours[q]
            rows.append(
                {
                    "point": name,
                    "quantity": q,
                    "paper": ref,
                    "wheelrail": got,
                    "difference": None if got is None else got - ref,
                }
            )
    return rows


def full_sliding_temperature(grid: ContactGrid, mu: float, state: RollingState, entry_temperature: float) -> float:
    """Largest flash temperature of full sliding with the traction μ p: q = μ p |w| in every cell, the heat model
    of docs/model.md §6. All of the frictional power μ N |w| becomes heat, distributed as the pressure (a scale of
    what the power can heat, docs/model.md §6.3).

    Parameters
    ----------
    grid : ContactGrid
        The patch.
    mu : float
        The traction coefficient. [-]
    state : RollingState
    entry_temperature : float
        [°C]

    Returns
    -------
    float
        [°C]
    """
    q = np.abs(mu * state.sliding_speed) * grid.pressure_from_leading_edge
    T = flash_temperature(q, grid.dx, state.wheel_speed, state.vehicle_speed, entry_temperature)
    return float(np.max(T))


def point_bound(result: Any, grid: ContactGrid, name: str) -> float | None:
    """The full-sliding temperature at a point's creepage, speed and μ on the run's patch. [°C]"""
    i = result.points.get(name)
    if i is None:
        return None
    s = result.series
    state = RollingState(float(s["vehicle_speed"][i]), float(s["wheel_speed"][i]))
    return full_sliding_temperature(grid, float(s["mu"][i]), state, float(s["T_entry"][i]))


def temperature_lower_bound(grid: ContactGrid, power: float, state: RollingState, entry_temperature: float) -> float:
    """The lowest largest temperature that ``power`` can make on the patch, over every way of distributing it.

    The heat model of docs/model.md §6 is linear in the flux: a unit of heat per unit width put into cell k of
    strip j raises the strip's last cell by G_jk. Whatever the distribution, strip j with heat Q_j per unit width
    reaches at least c_j Q_j at its last cell, c_j = min_k G_jk; the largest temperature is smallest when all
    strips reach the same c_j Q_j, so T_max ≥ T_entry + P / (Δy Σ_j 1/c_j) with P = Σ_j Q_j Δy.

    Parameters
    ----------
    grid : ContactGrid
        The patch.
    power : float
        The frictional power into the patch. [W]
    state : RollingState
    entry_temperature : float
        [°C]

    Returns
    -------
    float
        The bound. [°C]
    """
    ny, nx = grid.pressure.shape
    unit = np.broadcast_to(np.eye(nx)[:, None, :], (nx, ny, nx))  # a unit flux in cell k of every strip
    dx = np.broadcast_to(grid.dx, (nx, ny))
    rise = flash_temperature(unit, dx, state.wheel_speed, state.vehicle_speed, 0.0)[..., -1]  # (k, j)
    c = np.min(rise, axis=0) / grid.dx  # per unit heat per unit width [K m / W]
    return float(entry_temperature + power / (grid.dy * np.sum(1.0 / c)))


def paper_point_lower_bound(result: Any, grid: ContactGrid, name: str, sliding: bool = False) -> float | None:
    """:func:`temperature_lower_bound` of the paper's own frictional power at a point: its μ and creepage, at the
    run's speed at that point, on the run's patch; with ``sliding`` instead the :func:`full_sliding_temperature`
    of the paper's μ and creepage (the power spread as μ p). [°C]"""
    i = result.points.get(name)
    ref = PAPER_VALUES.get(name, {})
    if i is None or "creepage_pct" not in ref:
        return None
    s = result.series
    v = float(s["vehicle_speed"][i])
    state = RollingState.from_creepage(v, ref["creepage_pct"] / 100)
    if sliding:
        return full_sliding_temperature(grid, ref["mu"], state, float(s["T_entry"][i]))
    power = abs(ref["mu"] * state.sliding_speed) * grid.load
    return temperature_lower_bound(grid, power, state, float(s["T_entry"][i]))


def dwell_values(result: Any) -> tuple[float, float, float]:
    """Values at the dwell and at D.

    Parameters
    ----------
    result : BrakingResult

    Returns
    -------
    tuple of float
        μ at the start of the dwell at the maximum creepage [-], μ at D [-], tread temperature at D [°C].
    """
    xi, mu = result.series["creepage"], result.series["mu"]
    first = int(np.flatnonzero(xi >= xi.max() - 1e-12)[0])
    d = result.points["D"]
    return float(mu[first]), float(mu[d]), float(result.series["T_tread"][d])


def loading_falls(result: Any) -> bool:
    """μ falls somewhere on the loading branch (up to D).

    Parameters
    ----------
    result : BrakingResult

    Returns
    -------
    bool
    """
    mu = result.series["mu"]
    d = result.points["D"]
    return bool((mu[1 : d + 1] - mu[:d] < -1e-9).any())


def transit_time(result: Any) -> float:
    """Time a surface point needs to cross the main patch at the initial speed. [s]"""
    length = result.meta["contact"]["length_m"]
    v = float(result.series["vehicle_speed"][0])
    return length / v if v > 0 else math.inf
