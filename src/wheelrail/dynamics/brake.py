"""The brake: a deceleration demand and the actuator that turns it into a brake torque at each axle
(docs/closed-loop.md §2)."""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from wheelrail import _validate as check
from wheelrail._io import Column, read_columns
from wheelrail.errors import InputError

__all__ = ["BrakeDemand", "BrakeActuator", "Valve"]


class Valve(IntEnum):
    """States of a wheel-slide-protection valve.

    Attributes
    ----------
    FILL : int
        0: the cylinder fills towards the demand (apply).
    HOLD : int
        1: the pressure is held.
    DUMP : int
        2: the cylinder vents.
    """

    FILL = 0
    HOLD = 1
    DUMP = 2


@dataclass(frozen=True)
class BrakeDemand:
    """The demanded deceleration over time: constant, a step from ``start`` on, or a table.

    Parameters
    ----------
    deceleration : float
        Demanded deceleration (emergency on a high-speed train: about 1.0–1.2 m/s²). [m/s²]
    start : float
        Time at which the demand is applied. [s]
    times, decelerations : tuple of float, optional
        A time profile (linear in between; held after the last sample) instead of the constant. [s], [m/s²]
    """

    deceleration: float = 1.0
    start: float = 0.0
    times: tuple | None = None
    decelerations: tuple | None = None

    def __post_init__(self):
        check.in_range("demanded deceleration", self.deceleration, 0.0, 5.0, "m/s^2", low_open=True)
        check.non_negative("start", self.start, "s")
        if (self.times is None) != (self.decelerations is None):
            raise InputError("a demand profile needs both times and decelerations")
        if self.times is not None:
            t, a = np.asarray(self.times, float), np.asarray(self.decelerations, float)
            if t.size < 2 or t.shape != a.shape or not np.all(np.isfinite(t)) or not np.all(np.isfinite(a)):
                raise InputError("a demand profile needs at least two finite (time, deceleration) samples")
            if np.any(np.diff(t) <= 0) or np.any(a < 0) or np.any(a > 5):
                raise InputError("demand profile: times must increase and decelerations lie in [0, 5] m/s^2")
            if t[0] != 0.0:
                raise InputError(f"demand profile: its times start at {t[0]:g} s; give the demand from 0 s (the demand "
                                 "before the first sample would be a guess)")  # fmt: skip

    def __call__(self, t: float) -> float:
        """Demanded deceleration at time t. [m/s²]"""
        if self.times is not None:
            return float(np.interp(t, self.times, self.decelerations))
        return self.deceleration if t >= self.start else 0.0

    def table(self) -> tuple[np.ndarray, np.ndarray, bool]:
        """(times [s], decelerations [m/s²], step) as the closed-loop kernel reads them: linear between the samples
        and held after the last; before the first, zero for a step demand (a constant from ``start``) and the first
        value for a profile."""
        if self.times is not None:
            return np.asarray(self.times, float), np.asarray(self.decelerations, float), False
        return np.array([float(self.start)]), np.array([float(self.deceleration)]), True

    @property
    def largest(self) -> float:
        """The largest demanded deceleration. [m/s²]"""
        return float(max(self.decelerations)) if self.times is not None else float(self.deceleration)

    @classmethod
    def from_csv(cls, path) -> BrakeDemand:
        """Read ``time [s], deceleration [m/s^2]`` rows.

        With a header the columns are found by name (``time``/``t``, ``deceleration``/``demand``/``a``) and must
        state their units (``[s]``/``[ms]``; ``[m/s^2]``); without one, two columns in s and m/s². The file must
        start at 0 s (a series that begins later would leave the demand before it to a guess); after its last
        row the last demand is held, to the stop.
        """
        (t, a), _ = read_columns(path, "demand file", _DEMAND_COLUMNS)
        if t and t[0] != 0.0:
            raise InputError(f"demand file {path}: its times start at {t[0]:g} s; give the demand from 0 s (a row at "
                             "0 s, e.g. 0 m/s^2 before the brake is applied)")  # fmt: skip
        if a and max(a) <= 0.0:
            raise InputError(f"demand file {path}: every demand is 0 m/s^2 (the train would never brake)")
        try:
            return cls(deceleration=max(a) if a else 1.0, times=tuple(t), decelerations=tuple(a))
        except InputError as exc:
            raise InputError(f"demand file {path}: {exc}") from None


_DEMAND_COLUMNS = [
    Column(("time", "t"), {"s": 1.0, "ms": 1e-3}),
    Column(("deceleration", "demand", "a"), {"m/s^2": 1.0, "m/s2": 1.0, "m/s²": 1.0, "mps2": 1.0}),
]


@dataclass(frozen=True)
class BrakeActuator:
    """Brake cylinder dynamics between the demanded and the applied torque (assumptions, docs/closed-loop.md §2).

    Parameters
    ----------
    dead_time : float
        Delay of the demand reaching the cylinders (assumption 0.2 s). [s]
    fill_time : float
        First-order time constant of filling (assumption 1.0 s, an emergency application). [s]
    release_time : float
        Time constant of venting through a WSP dump valve (assumption 0.2 s). [s]
    max_rate : float
        Largest rise of the applied torque, as a fraction of the demanded torque per second (assumption 2 /s). [1/s]
    """

    dead_time: float = 0.2
    fill_time: float = 1.0
    release_time: float = 0.2
    max_rate: float = 2.0

    def __post_init__(self):
        check.non_negative("dead_time", self.dead_time, "s")
        check.positive("fill_time", self.fill_time, "s")
        check.positive("release_time", self.release_time, "s")
        check.positive("max_rate", self.max_rate, "1/s")

    def step(self, applied: float, target: float, valve: int, dt: float, full: float) -> tuple[float, float]:
        """One cylinder over ``dt`` with constant inputs: the exact solution, the one the closed loop uses.

        Parameters
        ----------
        applied : float
            The torque at the start. [N m]
        target : float
            The torque the demand asks for. [N m]
        valve : int
            :class:`Valve`: 0 fill, 1 hold, 2 dump.
        dt : float
            The step. [s]
        full : float
            The full demanded torque, for the rate limit. [N m]

        Returns
        -------
        tuple of float
            (torque after ``dt``, mean torque over ``dt``). [N m]
        """
        from wheelrail.dynamics._kernels import actuate

        check.positive("dt", dt, "s")
        return actuate(float(applied), float(target), int(valve), float(dt), max(float(full), 1e-9),
                       self.fill_time, self.release_time, self.max_rate)  # fmt: skip
