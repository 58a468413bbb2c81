"""Wheel-slide protection: no controller, a reference WSP in the style used in service, the ideal peak follower,
and the interface for a user's own (docs/closed-loop.md §5).

A controller is any object with a ``period`` [s] and a ``__call__(measurement) -> Command``, optionally a
``start(context)`` that receives what it may know before the stop (:class:`StopContext`). It is sampled at its
own period, which is the loop's period; between samples its command is held. The built-in controllers also run
inside the compiled loop (``compiled``): the same functions, without a Python call per period.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np

import wheelrail.dynamics._records as rec
from wheelrail import _validate as check
from wheelrail.dynamics.brake import Valve
from wheelrail.errors import InputError
from wheelrail.registry import Registry

__all__ = [
    "Controller",
    "StopContext",
    "Measurement",
    "Command",
    "NoController",
    "WSPController",
    "IdealCreepageController",
    "CONTROL_DEFAULTS",
]

_FILL = int(Valve.FILL)


@dataclass(frozen=True)
class StopContext:
    """What a controller may know before the stop starts.

    Attributes
    ----------
    n_axles : int
    period : float
        The loop's (and the controller's) period. [s]
    wheel_radius : float
        [m]
    torque_per_decel : float
        Brake torque per axle for 1 m/s² of demand (the demand is on the equivalent mass). [N m s²/m]
    radar : bool
        A ground-speed sensor is fitted (else :attr:`Measurement.vehicle_speed` is None).
    initial_speed : float
        [m/s] (what the driver's display shows when the brake is applied).
    """

    n_axles: int
    period: float
    wheel_radius: float
    torque_per_decel: float
    radar: bool
    initial_speed: float


@dataclass(frozen=True)
class Measurement:
    """What a controller sees at a sample (arrays: one entry per axle).

    Attributes
    ----------
    time : float
        [s]
    wheel_speed : ndarray
        The speed sensors: each wheel's mean circumferential speed over the last period, with the sensors'
        resolution and noise (:class:`wheelrail.dynamics.SpeedSensors`). [m/s]
    wheel_deceleration : ndarray
        −d(wheel_speed)/dt from the last two samples (unfiltered). [m/s²]
    vehicle_speed : float or None
        The ground-speed sensor's reading; None without one (a WSP in service estimates it from the axles). [m/s]
    demand_deceleration : float
        The driver's or the safety system's demand. [m/s²]
    applied_torque : ndarray
        Brake torques applied now (the brake-cylinder pressure transducers). [N m]
    """

    time: float
    wheel_speed: np.ndarray
    wheel_deceleration: np.ndarray
    vehicle_speed: float | None
    demand_deceleration: float
    applied_torque: np.ndarray


@dataclass(frozen=True)
class Command:
    """A controller's output.

    Attributes
    ----------
    valves : ndarray of int
        One :class:`~wheelrail.dynamics.Valve` state per axle (0 fill, 1 hold, 2 dump).
    """

    valves: np.ndarray


@runtime_checkable
class Controller(Protocol):
    """The interface of a controller: ``__call__(m: Measurement) -> Command`` each period, and optionally
    ``start(context: StopContext)`` before the stop.

    Attributes
    ----------
    period : float
        The control period (also the loop's clock: docs/closed-loop.md §5), 0.1 ms to 1 s. [s]
    """

    period: float

    def __call__(self, m: Measurement) -> Command: ...


#: the kernel's control scalars that a controller does not set (no WSP thresholds, no probe)
CONTROL_DEFAULTS = {
    "perfect": False,
    "target": 0.0,
    "slip_dump": 0.0,
    "slip_hold": 0.0,
    "slip_fill": 0.0,
    "decel_dump": 0.0,
    "min_dump": 0.0,
    "min_hold": 0.0,
    "lockout": 0.0,
    "ref_factor": 0.0,
    "ref_margin": 0.0,
    "decel_filter": 0.0,
    "probe_interval": 0.0,
    "probe_ratio": 0.0,
    "probe_min": 0.0,
    "probe_max": 0.0,
    "probe_accel": 0.0,
    "probe_speed": 0.0,
    "ground_speed": False,
}


@dataclass
class NoController:
    """The brake applies the demand; nothing protects the wheels.

    Parameters
    ----------
    period : float
        The control period, as the other controllers' (it sets when the brake follows the demand). [s]
    """

    period: float = 0.01

    def compiled(self, context: StopContext) -> dict:
        """The kernel's code and scalars of this controller.

        Parameters
        ----------
        context : StopContext
            What the stop is (axles, period, wheel radius, the demand's torque).

        Returns
        -------
        dict
            ``code`` (the kernel's controller code) and the controller's scalars.
        """
        return {"code": rec.CTL_NONE}

    def __call__(self, m: Measurement) -> Command:
        return Command(np.full(m.wheel_speed.size, _FILL))


@dataclass
class WSPController:
    """A reference wheel-slide protection in the style of EN 15595 (all thresholds configurable; the defaults are
    assumptions of the usual order, docs/closed-loop.md §5).

    Per axle: the slip s = (v_ref − v_w)/v_ref against a reference speed and the wheel's deceleration decide the
    valve. FILL → DUMP when s > ``slip_dump`` or the wheel decelerates more than ``decel_dump``; DUMP (at least
    ``min_dump``) → HOLD when the wheel accelerates again or s < ``slip_hold``; HOLD (at least ``min_hold``) → FILL
    when s < ``slip_fill``, → DUMP when s > ``slip_dump``. A valve that has vented for ``lockout`` continuously is
    forced to FILL (the safety timer that keeps the brake from being lost, 7 s in practice).

    **The reference speed** is the fastest measured wheel, allowed to fall by at most ``ref_factor`` × demand +
    ``ref_margin`` (the vehicle cannot decelerate much faster than its brake asks, plus its running resistance),
    or the ground-speed sensor's reading with ``ground_speed=True``. When all axles slide together the fastest
    wheel slides too: so when over ``probe_interval`` seconds the reference fell slower than ``probe_ratio`` of the
    deceleration the applied brake torques ask for (the adhesion is not carrying the brake), the fastest axle is
    released (its valve dumped) until its wheel has stopped accelerating — it then rolls at the vehicle's speed and
    the reference takes it — at least ``probe_min`` and at most ``probe_max`` seconds: the release of a reference
    axle that WSPs in service use when every axle decelerates together.

    Parameters
    ----------
    period : float
        Sampling period. [s]
    slip_dump, slip_hold, slip_fill : float
        Slip thresholds. [-]
    decel_dump : float
        Wheel deceleration that dumps. [m/s²]
    min_dump, min_hold : float
        Least times in the dump and hold states. [s]
    lockout : float
        Longest continuous venting. [s]
    ref_factor, ref_margin : float
        The reference's largest fall rate, ``ref_factor`` × demand + ``ref_margin``. [-], [m/s²]
    decel_filter : float
        Time constant of a first-order filter on the wheel decelerations (0: none; use one with noisy sensors). [s]
    probe_interval : float
        Window over which the reference's fall is compared with the applied brake (0: no probe). [s]
    probe_ratio : float
        The reference is doubted when it fell slower than this share of the applied brake's deceleration. [-]
    probe_min, probe_max : float
        Least and longest release of the probed axle. [s]
    probe_accel : float
        The released wheel has recovered when it accelerates less than this. [m/s²]
    probe_speed : float
        No probe below this reference speed. [m/s]
    ground_speed : bool
        Use the ground-speed sensor as the reference (the stop must have one: ``SpeedSensors(radar=True)``).
    """

    period: float = 0.01
    slip_dump: float = 0.10
    slip_hold: float = 0.06
    slip_fill: float = 0.04
    decel_dump: float = 3.0
    min_dump: float = 0.05
    min_hold: float = 0.2
    lockout: float = 7.0
    ref_factor: float = 1.0
    ref_margin: float = 0.5
    decel_filter: float = 0.0
    probe_interval: float = 2.0
    probe_ratio: float = 0.8
    probe_min: float = 0.2
    probe_max: float = 3.0
    probe_accel: float = 0.3
    probe_speed: float = 10 / 3.6
    ground_speed: bool = False
    _axle: Any = field(default=None, repr=False, compare=False)
    _ref: Any = field(default=None, repr=False, compare=False)
    _tpd: float = field(default=0.0, repr=False, compare=False)
    _C: Any = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        check.positive("period", self.period, "s")
        for name in ("slip_dump", "slip_hold", "slip_fill", "probe_ratio"):
            check.in_range(name, getattr(self, name), 0.0, 1.0, "-", low_open=True, high_open=True)
        if not self.slip_fill <= self.slip_hold <= self.slip_dump:
            raise InputError("WSP thresholds need slip_fill <= slip_hold <= slip_dump")
        for name in ("decel_dump", "lockout", "probe_max"):
            check.positive(name, getattr(self, name), "")
        for name in ("min_dump", "min_hold", "ref_factor", "ref_margin", "decel_filter", "probe_interval",
                     "probe_min", "probe_accel", "probe_speed"):  # fmt: skip
            check.non_negative(name, getattr(self, name), "")
        if self.ref_factor == 0.0 and self.ref_margin == 0.0:
            raise InputError("the WSP reference needs a fall rate: ref_factor or ref_margin must be positive")
        if not isinstance(self.ground_speed, bool):
            raise InputError(f"ground_speed={self.ground_speed!r} must be true or false")

    def _scalars(self) -> dict:
        names = set(CONTROL_DEFAULTS) - {"perfect", "target"}
        return {k: getattr(self, k) for k in names}

    def compiled(self, context: StopContext) -> dict:
        """The kernel's code and scalars of this controller.

        Parameters
        ----------
        context : StopContext
            What the stop is (axles, period, wheel radius, the demand's torque).

        Returns
        -------
        dict
            ``code`` (the kernel's controller code) and the controller's scalars.
        """
        self._check(context)
        return {"code": rec.CTL_WSP, **self._scalars()}

    def _check(self, context: StopContext) -> None:
        if self.ground_speed and not context.radar:
            raise InputError("the WSP's ground_speed reference needs a ground-speed sensor (SpeedSensors(radar=True))")

    def start(self, context: StopContext) -> None:
        """Fresh state for a stop (called by the simulation; a stop's own copy, so one controller object can run
        several stops).

        Parameters
        ----------
        context : StopContext
        """
        self._check(context)
        self._axle = np.zeros((context.n_axles, rec.AXLE_COLUMNS))
        self._ref = np.zeros(rec.REF_SLOTS)
        self._ref[rec.R_PROBE] = -1.0
        self._tpd = float(context.torque_per_decel)
        self._C = rec.typed(rec.ControlScalars, code=rec.CTL_WSP, sensor_res=0.0, sensor_noise=0.0,
                            radar=context.radar, radar_noise=0.0, perfect=False, target=0.0,
                            **self._scalars())  # fmt: skip

    def __call__(self, m: Measurement) -> Command:
        """One sample (the compiled functions of the loop, called from Python)."""
        import wheelrail.dynamics._kernels as k

        if self._axle is None or self._axle.shape[0] != m.wheel_speed.size:
            raise InputError("WSPController.start(context) must be called before the first sample")
        C = self._C
        ax = self._axle
        for i in range(ax.shape[0]):
            ax[i, rec.A_MEAS] = m.wheel_speed[i]
            ax[i, rec.A_TORQUE] = m.applied_torque[i]
            ax[i, rec.A_DECEL] = k.filtered(ax[i, rec.A_DECEL], float(m.wheel_deceleration[i]), self.period,
                                            self.decel_filter)  # fmt: skip
        radar = np.nan if m.vehicle_speed is None else float(m.vehicle_speed)
        vref = k.wsp_reference(C, self._ref, ax, radar, float(m.demand_deceleration), self._tpd, self.period)
        valves = np.empty(ax.shape[0], np.int64)
        k.wsp_valves(C, self._ref, ax, vref, self.period, valves)
        return Command(valves)


@dataclass(frozen=True)
class IdealCreepageController:
    """The ideal controller: it sets each axle's brake torque directly (no valves) so that the wheel runs at the
    creepage of the largest adhesion at the current speed and entry temperature of its axle (or at a fixed
    ``target``), never with more torque than the brake would apply without protection and never negative.

    What it bounds (docs/closed-loop.md §5): with ``actuator="same"`` (default) its torque is at most the brake's
    own response to the demand (dead time and fill), so it bounds every valve controller on the same brake; with
    ``"perfect"`` it may apply the demand's torque at once (no dead time, no fill). It maximises the adhesion at
    every instant; that is the shortest stop when the adhesion depends only on the instant's state. With thermal
    memory the adhesion also depends on the heat of the past, and a greedy peak follower is not strictly a bound.

    Parameters
    ----------
    target : float, optional
        A creepage to hold instead of following the peak (e.g. a point in the stable phase). [-]
    actuator : {"same", "perfect"}
    period : float
        [s]
    """

    target: float | None = None
    actuator: str = "same"
    period: float = 0.01

    def __post_init__(self):
        if self.target is not None:
            check.fraction("target creepage", self.target)
        check.choice("ideal controller's actuator", self.actuator, ("same", "perfect"))
        check.positive("period", self.period, "s")

    def compiled(self, context: StopContext) -> dict:
        """The kernel's code and scalars of this controller.

        Parameters
        ----------
        context : StopContext
            What the stop is (axles, period, wheel radius, the demand's torque).

        Returns
        -------
        dict
            ``code`` (the kernel's controller code) and the controller's scalars.
        """
        return {"code": rec.CTL_IDEAL, "perfect": self.actuator == "perfect", "target": self.target or 0.0}

    def __call__(self, m: Measurement) -> Command:
        raise InputError("the ideal controller sets torques, not valves: it runs inside the stop's compiled loop only")


#: the controllers chosen by name (``--controller``, a sweep's ``controller``, ``stop_from_fields``): each entry's
#: function builds the controller from keyword arguments in SI units; ``fields`` says which input fields (user
#: units, wheelrail.inputs) set which argument — ``(keyword, factor to SI)``, or ``("**", None)`` for a field of
#: ``key=value`` settings of the class — and no other controller may be given them
CONTROLLERS = Registry("controller")
CONTROLLERS.register("none", NoController, "no wheel-slide protection", (), fields={})
CONTROLLERS.register("wsp", WSPController, "reference WSP (EN 15595 style)", (),
                     fields={"wsp": ("**", None), "ground_speed": ("ground_speed", None)})  # fmt: skip
CONTROLLERS.register(
    "ideal",
    IdealCreepageController,
    "ideal creepage",
    (),
    fields={"target_creepage_pct": ("target", 0.01), "ideal_actuator": ("actuator", None)},
)
