"""The rail as the axles meet it: its surface state per track position, written by every axle that passes and
read by the ones behind (docs/closed-loop.md §4).

The track is cut into cells of ``cell`` metres. Each axle that passes a cell leaves its pass there: when, the heat
flux it put into the rail and for how long (the patch length over the speed). An axle behind reads its cell and
meets the rail warmer by the conduction of every pass ahead of it (:func:`wheelrail.thermal.surface.source_rise`).
Only the cells under the train matter, so the cells are kept in a ring that spans the train: memory does not grow
with the length of the stop. Beside the passes each cell of a contaminated section keeps its contamination level,
which every passing wheel lowers by its frictional energy and sand lowers where it is laid
(:class:`wheelrail.dynamics.Section`), and which may recover between passes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wheelrail import _validate as check
from wheelrail.errors import InputError

__all__ = ["RailState"]

#: a stamp no cell has (a ring slot not yet passed)
_NO_CELL = -(2**62)


@dataclass(frozen=True)
class RailState:
    """How the rail keeps what the axles ahead did to it.

    Parameters
    ----------
    heating : bool
        The rail keeps the heat of the axles ahead (on by default; off: every axle meets the rail at ambient).
    cell : float
        Length of a track cell. [m]
    sand_axles : tuple of int
        Axles (0 the leading one) that lay sand in front of their wheels on contaminated sections.
    sand_effect : float
        The share of the contamination the sand takes away where it is laid: the sanding axle and every axle behind
        it meet level · (1 − ``sand_effect``) there (docs/closed-loop.md §4; an assumption to replace with the
        sander's measured effect). [-]

    The rail's thermal properties are the model's (``rail_material`` of its options; steel by default).

    Examples
    --------
    >>> RailState().slots(behind_last=20.0, travel=1.0)  # (20 + 2 + 10)/0.25 + 8
    136
    """

    heating: bool = True
    cell: float = 0.25
    sand_axles: tuple = ()
    sand_effect: float = 0.5

    def __post_init__(self):
        if not isinstance(self.heating, bool):
            raise InputError(f"rail heating={self.heating!r} must be true or false")
        check.in_range("rail cell", self.cell, 1e-3, 10.0, "m")
        axles = tuple(self.sand_axles)
        if not all(isinstance(a, int) and not isinstance(a, bool) and a >= 0 for a in axles):
            raise InputError(f"sand_axles={self.sand_axles!r} must be axle indices (0: the leading axle)")
        object.__setattr__(self, "sand_axles", axles)
        check.in_range("sand effect", self.sand_effect, 0.0, 1.0, "-")

    def sand(self, n_axles: int) -> np.ndarray:
        """The share of the contamination each axle's sand takes away (0: no sander).

        Parameters
        ----------
        n_axles : int
            Axles of the train.

        Returns
        -------
        ndarray
            One share per axle, from the leading one. [-]
        """
        out = np.zeros(n_axles)
        for a in self.sand_axles:
            if a >= n_axles:
                raise InputError(f"sand axle {a + 1} does not exist: the train has {n_axles} axles")
            out[a] = self.sand_effect
        return out

    def slots(self, behind_last: float, travel: float) -> int:
        """Ring slots that span the train and one period's travel, with a margin.

        Parameters
        ----------
        behind_last : float
            The last axle's distance behind the first. [m]
        travel : float
            The distance of one control period. [m]

        Returns
        -------
        int
            The ring's slots. [-]
        """
        return int(math.ceil((behind_last + 2.0 * travel + 10.0) / self.cell)) + 8

    def arrays(self, n_axles: int, behind_last: float, travel: float) -> tuple[np.ndarray, np.ndarray]:
        """The kernel's ring of passes.

        Parameters
        ----------
        n_axles : int
        behind_last, travel : float
            As in :meth:`slots`. [m]

        Returns
        -------
        tuple of ndarray
            The passes (slot × axle × (time [s], flux [W/m²], duration [s]); time −1: none) and the cell each slot
            holds.
        """
        k = self.slots(behind_last, travel)
        rail = np.zeros((k, n_axles, 3))
        rail[:, :, 0] = -1.0
        return rail, np.full(k, _NO_CELL, np.int64)

    def describe(self) -> dict:
        return {"heating": self.heating, "cell_m": self.cell, "sand_axles": list(self.sand_axles),
                "sand_effect": self.sand_effect}  # fmt: skip
