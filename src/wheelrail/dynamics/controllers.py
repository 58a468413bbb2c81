"""Wheel-slide protection: no controller, a reference WSP in the style used in service, an ideal creepage
controller, and the interface for a user's own (docs/closed-loop.md §5).

A controller is any object with a ``period`` [s] and a ``__call__(measurement) -> Command``, optionally a
``reset(n_axles)``. It is sampled at its own period; between samples its command is held.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wheelrail import _validate as check
from wheelrail.dynamics.brake import Valve

__all__ = ["Measurement", "Command", "NoController", "WSPController", "IdealCreepageController"]

_FILL, _HOLD, _DUMP = int(Valve.FILL), int(Valve.HOLD), int(Valve.DUMP)


@dataclass(frozen=True)
class Measurement:
    """What a controller sees at a sample (arrays: one entry per axle).

    Attributes
    ----------
    time : float
        [s]
    wheel_speed : ndarray
        Circumferential wheel speeds ω r. [m/s]
    wheel_deceleration : ndarray
        −d(ω r)/dt over the last period. [m/s²]
    vehicle_speed : float
        The true vehicle speed (a ground-speed sensor; a WSP in service estimates it from the axles). [m/s]
    demand_deceleration : float
        The driver's or the safety system's demand. [m/s²]
    applied_torque : ndarray
        Brake torques applied now. [N m]
    """

    time: float
    wheel_speed: np.ndarray
    wheel_deceleration: np.ndarray
    vehicle_speed: float
    demand_deceleration: float
    applied_torque: np.ndarray


@dataclass(frozen=True)
class Command:
    """A controller's output: valve states per axle, or (the ideal controller) a creepage to hold per axle."""

    valves: np.ndarray
    hold_creepage: np.ndarray | None = None


class NoController:
    """The brake applies the demand; nothing protects the wheels."""

    period = 0.01

    def __call__(self, m: Measurement) -> Command:
        return Command(np.full(m.wheel_speed.size, _FILL))


@dataclass
class WSPController:
    """A reference wheel-slide protection in the style of EN 15595 (all thresholds configurable; the defaults are
    assumptions of the usual order, docs/closed-loop.md §5).

    Per axle: the slip s = (v_ref − v_w)/v_ref against a reference speed and the wheel deceleration decide the valve.
    FILL → DUMP when s > ``slip_dump`` or the wheel decelerates more than ``decel_dump``; DUMP (at least
    ``min_dump``) → HOLD when the wheel accelerates again or s < ``slip_hold``; HOLD (at least ``min_hold``) → FILL
    when s < ``slip_fill``, → DUMP when s > ``slip_dump``. A valve that has vented for ``lockout`` continuously is
    forced to FILL (the safety timer that keeps the brake from being lost, 7 s in practice). The reference speed is
    the fastest wheel, allowed to fall by at most ``reference_deceleration``, or the true speed with
    ``ground_speed=True``.

    Parameters
    ----------
    period : float
        Sampling period. [s]
    slip_dump, slip_hold, slip_fill : float
        Slip thresholds. [-]
    decel_dump : float
        Wheel deceleration that dumps. [m/s²]
    min_dump, min_hold : float
        Minimum times in the dump and hold states. [s]
    lockout : float
        Longest continuous venting. [s]
    reference_deceleration : float
        Largest fall rate of the estimated reference speed. [m/s²]
    ground_speed : bool
        Use the true vehicle speed as the reference.
    """

    period: float = 0.01
    slip_dump: float = 0.10
    slip_hold: float = 0.06
    slip_fill: float = 0.04
    decel_dump: float = 3.0
    min_dump: float = 0.05
    min_hold: float = 0.2
    lockout: float = 7.0
    reference_deceleration: float = 1.8
    ground_speed: bool = False
    _state: np.ndarray = field(default=None, repr=False)
    _since: np.ndarray = field(default=None, repr=False)
    _venting: np.ndarray = field(default=None, repr=False)
    _vref: float = field(default=None, repr=False)
    _t: float = field(default=None, repr=False)

    def __post_init__(self):
        check.positive("period", self.period, "s")
        for name in ("slip_dump", "slip_hold", "slip_fill"):
            check.in_range(name, getattr(self, name), 0.0, 1.0, "-", low_open=True, high_open=True)
        if not self.slip_fill <= self.slip_hold <= self.slip_dump:
            from wheelrail.errors import InputError

            raise InputError("WSP thresholds need slip_fill <= slip_hold <= slip_dump")
        for name in ("decel_dump", "reference_deceleration", "lockout"):
            check.positive(name, getattr(self, name), "")
        for name in ("min_dump", "min_hold"):
            check.non_negative(name, getattr(self, name), "s")

    def reset(self, n_axles: int) -> None:
        self._state = np.full(n_axles, _FILL)
        self._since = np.zeros(n_axles)
        self._venting = np.zeros(n_axles)
        self._vref = None
        self._t = None

    def __call__(self, m: Measurement) -> Command:
        if self._state is None:
            self.reset(m.wheel_speed.size)
        dt = self.period if self._t is None else m.time - self._t
        self._t = m.time
        if self.ground_speed:
            vref = m.vehicle_speed
        else:
            fastest = float(np.max(m.wheel_speed))
            vref = fastest if self._vref is None else max(fastest, self._vref - self.reference_deceleration * dt)
        self._vref = vref
        slip = (vref - m.wheel_speed) / max(vref, 0.1)
        st = self._state
        self._since += dt
        new = st.copy()
        since = self._since
        for k in range(st.size):
            s, dec, state = float(slip[k]), float(m.wheel_deceleration[k]), int(st[k])
            if state == _FILL:
                if s > self.slip_dump or dec > self.decel_dump:
                    new[k] = _DUMP
            elif state == _DUMP:
                if since[k] >= self.min_dump and (dec < 0.0 or s < self.slip_hold):
                    new[k] = _HOLD
            else:
                if s > self.slip_dump:
                    new[k] = _DUMP
                elif since[k] >= self.min_hold and s < self.slip_fill:
                    new[k] = _FILL
        self._venting = np.where(new == _DUMP, self._venting + dt, 0.0)
        new = np.where(self._venting > self.lockout, _FILL, new)
        self._since = np.where(new != st, 0.0, self._since)
        self._state = new
        return Command(new.copy())


@dataclass
class IdealCreepageController:
    """Holds every axle at a target creepage (the bound on what control can achieve): the brake applies the torque
    that keeps ξ = target exactly, as long as it lies between 0 and the demand.

    Parameters
    ----------
    target : float, optional
        The creepage to hold (e.g. the second peak C, or a point in the stable phase BC). Default: the creepage of
        the largest adhesion of the map at the initial speed and ambient temperature, set when the stop starts. [-]
    period : float
        [s]
    """

    target: float | None = None
    period: float = 0.01

    def __post_init__(self):
        if self.target is not None:
            check.fraction("target creepage", self.target)
        check.positive("period", self.period, "s")

    def __call__(self, m: Measurement) -> Command:
        if self.target is None:
            from wheelrail.errors import InputError

            raise InputError("the ideal controller has no target creepage (StopSimulation sets the map's peak)")
        n = m.wheel_speed.size
        return Command(np.full(n, _FILL), np.full(n, self.target))
