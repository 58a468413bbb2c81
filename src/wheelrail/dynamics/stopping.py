"""Closed-loop braking to standstill: wheelsets, brake, wheel-slide protection and the rail left by the leading
axles (docs/closed-loop.md).

``StopSimulation(vehicle, scenario, controller, contact, model, track).run()`` integrates the vehicle speed and
every axle's wheel speed from the initial speed to standstill. The creepage is an outcome: the brake torque
decelerates each wheel until the adhesion force balances it; on the falling branch of the adhesion curve the wheel
runs away towards locking unless the controller vents the brake. The loop runs compiled
(:mod:`wheelrail.dynamics._kernels`), in chunks of about a second of simulated time.
"""

from __future__ import annotations

import json
import math
import time as _time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

import wheelrail.dynamics._records as rec
from wheelrail import _validate as check
from wheelrail._io import ensure_directory, to_json, write_atomic
from wheelrail.dynamics.adhesion_map import AdhesionMap, DirectModel, MapAxes, build_map, error_along, tables_of
from wheelrail.dynamics.brake import BrakeActuator, BrakeDemand
from wheelrail.dynamics.controllers import CONTROL_DEFAULTS, Command, Measurement, NoController, StopContext
from wheelrail.dynamics.rail import RailState
from wheelrail.dynamics.sensors import SpeedSensors
from wheelrail.dynamics.track import TrackConditions
from wheelrail.dynamics.vehicle import Vehicle
from wheelrail.errors import ControllerError, ConvergenceError, InputError
from wheelrail.materials import STEEL
from wheelrail.simulation.setup import ContactSetup, ModelSetup

__all__ = ["StopScenario", "StopSimulation", "StopStepper", "StopResult", "DEMAND_MASSES"]

#: per-axle series: name -> (unit, description), in the order of the kernel's record (``_records.S_*``)
AXLE_SERIES = {
    "wheel_speed": ("m/s", "circumferential wheel speed (period mean)"),
    "creepage": ("1", "creepage (v - v_w)/v"),
    "mu": ("1", "adhesion coefficient F_x/N"),
    "Fx": ("N", "creep force of the axle (both wheels)"),
    "brake_torque_demand": ("N m", "brake torque demanded at the axle (after the dead time)"),
    "brake_torque": ("N m", "brake torque applied"),
    "valve": ("1", "WSP valve state: 0 fill, 1 hold, 2 dump"),
    "T_max": ("degC", "maximum contact temperature (models with temperature)"),
    "T_entry": ("degC", "entry temperature of the surfaces"),
    "T_tread": ("degC", "slow tread temperature of the wheel"),
    "T_rail": ("degC", "rail surface temperature met by the axle (heated by the axles ahead)"),
    "measured_wheel_speed": ("m/s", "the speed sensor's reading the controller saw at the end of the period"),
    "target_creepage": ("1", "creepage the ideal controller held (NaN for the others)"),
    "rail_level": ("1", "contamination level of the rail the axle met (NaN outside contaminated sections)"),
}
#: global series: name -> (unit, description), in the order of ``_records.GS_*`` after time, speed and position
GLOBAL_SERIES = {
    "reference_speed": ("m/s", "the WSP's estimate of the vehicle speed (NaN for the others)"),
    "demand": ("m/s^2", "demanded deceleration"),
}
#: what the demanded deceleration is of (docs/closed-loop.md §2)
DEMAND_MASSES = {
    "equivalent": "the brake decelerates the equivalent mass M(1 + allowance) + n J/r^2 at the demand (default)",
    "translational": "the brake torque is r M a_d / n: the wheelsets' rotation takes part of it (a_d/1.04 here)",
}


@dataclass(frozen=True)
class StopScenario:
    """What is done: the initial speed, the demand, the actuator and the numerical settings of a stop.

    Parameters
    ----------
    initial_speed : float
        [m/s]
    demand : BrakeDemand
    actuator : BrakeActuator
    ambient_temperature : float
        [°C]
    demand_mass : {"equivalent", "translational"}
        What the demand is of (:data:`DEMAND_MASSES`).
    max_creepage_step : float
        Largest change of a rolling wheel's creepage in one substep of the integrator. [-]
    stop_speed : float
        The run ends when the vehicle is slower (the rest is < 1 cm). [m/s]
    max_time : float
        [s]
    thermal_period : float
        Update period of the tread memories. [s]
    slide_creepage : float
        A wheel slides while its creepage exceeds this (for ``slide_time_s``). [-]
    lock_ratio, lock_time, lock_speed : float
        A wheel is locked when it turns slower than ``lock_ratio`` of the vehicle speed for ``lock_time`` [s]
        above ``lock_speed`` [m/s].
    """

    initial_speed: float = 300 / 3.6
    demand: BrakeDemand = field(default_factory=BrakeDemand)
    actuator: BrakeActuator = field(default_factory=BrakeActuator)
    ambient_temperature: float = 25.0
    demand_mass: str = "equivalent"
    max_creepage_step: float = 0.002
    stop_speed: float = 0.1
    max_time: float = 900.0
    thermal_period: float = 0.1
    slide_creepage: float = 0.15
    lock_ratio: float = 0.05
    lock_time: float = 0.1
    lock_speed: float = 1.0

    def __post_init__(self):
        check.positive("initial_speed", self.initial_speed, "m/s")
        if not isinstance(self.demand, BrakeDemand) or not isinstance(self.actuator, BrakeActuator):
            raise InputError("demand and actuator must be a BrakeDemand and a BrakeActuator")
        check.temperature("ambient_temperature", self.ambient_temperature)
        check.choice("demand mass", self.demand_mass, DEMAND_MASSES)
        check.in_range("max_creepage_step", self.max_creepage_step, 1e-5, 0.05, "-")
        check.positive("stop_speed", self.stop_speed, "m/s")
        if not self.initial_speed > 1.01 * self.stop_speed:
            raise InputError(f"initial_speed = {self.initial_speed * 3.6:.3g} km/h must exceed the speed at which the "
                             f"stop ends ({self.stop_speed * 3.6:.3g} km/h)")  # fmt: skip
        check.positive("max_time", self.max_time, "s")
        check.positive("thermal_period", self.thermal_period, "s")
        check.fraction("slide_creepage", self.slide_creepage)
        check.fraction("lock_ratio", self.lock_ratio)
        check.non_negative("lock_time", self.lock_time, "s")
        check.non_negative("lock_speed", self.lock_speed, "m/s")


@dataclass
class StopResult:
    """Result of a stop: time series (numpy; ``dataset`` builds an xarray Dataset) and the summary.

    Attributes
    ----------
    times : ndarray
        One per control period. [s]
    vehicle_speed, position : ndarray
        Of the vehicle and its leading axle. [m/s], [m]
    axles : dict
        Name -> array (period × axle) of :data:`AXLE_SERIES` (units there).
    series : dict
        Name -> array of :data:`GLOBAL_SERIES`.
    summary_data : dict
        :meth:`summary`'s (docs/closed-loop.md §7).
    maps : list of AdhesionMap
        The maps the stop ran on.
    controller_name : str
    setup : dict
        The simulation's description (SI).
    """

    times: np.ndarray
    vehicle_speed: np.ndarray
    position: np.ndarray
    axles: dict
    series: dict
    summary_data: dict
    maps: list = field(repr=False, default_factory=list)
    controller_name: str = ""
    setup: dict = field(default_factory=dict, repr=False)
    _dataset: Any = field(default=None, repr=False)

    def summary(self) -> dict:
        """JSON-ready summary (keys in docs/closed-loop.md §7)."""
        return dict(self.summary_data)

    @property
    def dataset(self):
        """The stop as an xarray Dataset (built on first use; units in attributes)."""
        if self._dataset is None:
            import xarray as xr

            variables, attrs = self._variables()
            coords = {k: variables.pop(k) for k in ("time", "axle")}
            self._dataset = xr.Dataset(variables, coords=coords, attrs=attrs)
        return self._dataset

    def _variables(self) -> tuple[dict, dict]:
        """The stop's variables (name -> (dims, values, attributes)) and global attributes: what :attr:`dataset`
        holds and ``stop.nc`` is written from (:mod:`wheelrail._netcdf`, without importing xarray)."""
        data = {
            "time": (("time",), self.times, {"units": "s"}),
            "axle": (("axle",), np.arange(self.axles["mu"].shape[1]), {}),
            "vehicle_speed": (("time",), self.vehicle_speed, {"units": "m/s", "long_name": "vehicle speed"}),
            "position": (("time",), self.position, {"units": "m", "long_name": "position of the leading axle"}),
        }
        for k, (u, d) in GLOBAL_SERIES.items():
            data[k] = (("time",), self.series[k], {"units": u, "long_name": d})
        for k, (u, d) in AXLE_SERIES.items():
            data[k] = (("time", "axle"), self.axles[k], {"units": u, "long_name": d})
        attrs = {
            "title": "wheelrail closed-loop stop",
            "summary": json.dumps(_without_timings(self.summary_data), default=float),
            "controller": self.controller_name,
            "setup": to_json(self.setup),
        }
        return data, attrs

    def provenance(self) -> dict:
        """Where this stop came from (:func:`wheelrail.provenance.record`), with its parameter sets."""
        from wheelrail.provenance import record

        return record(title="wheelrail closed-loop stop",
                      parameter_set={"name": self.setup.get("model", {}).get("params")})  # fmt: skip

    def save(self, directory, stem: str = "stop") -> dict:
        """Write the stop, each file whole or not at all.

        Parameters
        ----------
        directory : str or Path
            Created if missing.
        stem : str
            Names ``<stem>.nc`` (the series, the summary, the set-up and the provenance as CF global attributes) and
            ``<stem>_summary.json`` (the summary, ``setup`` and ``provenance``).

        Returns
        -------
        dict
            ``netcdf`` and ``summary``: the paths written.
        """
        from wheelrail.provenance import netcdf_attributes

        d = ensure_directory(directory)
        rec_ = self.provenance()
        nc, js = d / f"{stem}.nc", d / f"{stem}_summary.json"
        from wheelrail._netcdf import write_netcdf

        variables, attrs = self._variables()  # written without xarray (a short command does not import it)
        attrs.update(netcdf_attributes(rec_, attrs["title"]))
        write_atomic(nc, lambda p: write_netcdf(p, variables, attrs))
        write_atomic(js, to_json({**self.summary_data, "setup": self.setup, "provenance": rec_}, indent=2))
        return {"netcdf": nc, "summary": js}


def plain(obj, _depth: int = 0):
    """A set-up object as plain data for JSON: dataclasses field by field (private fields left out), profiles by
    name, numbers, strings, lists; arrays of more than 64 values as their shape; anything else by its repr."""
    import dataclasses

    if _depth > 8:
        return repr(obj)
    if isinstance(obj, (str, bool, int, float)) or obj is None:
        return obj
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist() if obj.size <= 64 else f"array of shape {list(obj.shape)}"
    if hasattr(obj, "kind") and hasattr(obj, "name") and hasattr(obj, "y") and hasattr(obj, "z"):
        return f"{obj.kind} profile {obj.name}"
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out = {"type": type(obj).__name__} if _depth else {}
        out.update({f.name: plain(getattr(obj, f.name), _depth + 1) for f in dataclasses.fields(obj)
                    if not f.name.startswith("_")})  # fmt: skip
        return out
    if isinstance(obj, dict):
        return {str(k): plain(v, _depth + 1) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v, _depth + 1) for v in obj]
    return repr(obj)


def _without_timings(summary: dict) -> dict:
    """The summary without what the clock decides (runtimes, map build times, whether a map came from the cache):
    what the dataset keeps, so that equal inputs give equal files (the JSON summary keeps them)."""
    out = {k: v for k, v in summary.items() if k not in ("runtime_s", "simulation_runtime_s")}
    if "maps" in out:
        out["maps"] = [{k: v for k, v in m.items() if k not in ("build_time_s", "cached", "rebuilt_because")}
                       for m in out["maps"]]  # fmt: skip
    return out


def _top_speed(v0: float) -> float:
    """The map's top speed: the initial speed rounded up to a multiple of 100 km/h (stops from nearby speeds
    share a map). [m/s]"""
    step = 100 / 3.6
    return max(step, math.ceil(v0 / step - 1e-9) * step)


#: the largest contact grid (nx x ny cells) a stop takes: 16 times the default, a map of some minutes
STOP_MAX_CELLS = 40_000


class StopSimulation:
    """A closed-loop stop (defaults: one 4-axle car of 14 t axles, 300 km/h, 1.0 m/s² demand on the equivalent
    mass, the wet ECF set on the paper's contact, no controller, ideal sensors, no radar).

    Parameters
    ----------
    vehicle, scenario, controller, contact, model, track
        The vehicle, what is done, the controller (:class:`~wheelrail.dynamics.controllers.Controller`), the
        contact (its load is half the axle load), the model (its ``thermal_memory`` switches the wheels' tread
        memory), the rail conditions along the track (default: the model's parameters everywhere).
    map_axes : MapAxes
        The adhesion maps' nodes and tolerance.
    rail : RailState
        How the rail keeps the heat of the axles ahead.
    sensors : SpeedSensors
        What the controller measures.
    direct : bool
        Evaluate the model at every substep instead of the map (slow; a check of the map end to end). The ideal
        controller's target and the utilisation's available adhesion still come from the map.
    cache : bool
        Read and write the map cache.
    check_points : int
        Points per visited stratum of the check of the maps along the stop (0: none).

    Examples
    --------
    >>> from wheelrail.dynamics import StopScenario, StopSimulation
    >>> from wheelrail.simulation import ModelSetup
    >>> sim = StopSimulation(scenario=StopScenario(initial_speed=10.0), model=ModelSetup("polach", "dry"))
    >>> r = sim.run()
    >>> r.summary()["stopping_distance_m"] > 0
    True
    """

    def __init__(
        self,
        vehicle: Vehicle | None = None,
        scenario: StopScenario | None = None,
        controller=None,
        contact: ContactSetup | None = None,
        model: ModelSetup | None = None,
        track: TrackConditions | None = None,
        map_axes: MapAxes | None = None,
        rail: RailState | None = None,
        sensors: SpeedSensors | None = None,
        direct: bool = False,
        cache: bool = True,
        check_points: int = 6,
    ):
        self.vehicle = vehicle or Vehicle()
        self.scenario = scenario or StopScenario()
        self.controller = controller if controller is not None else NoController()
        self.contact = contact or ContactSetup(wheel_load=self.vehicle.axle_load / 2)
        self.model = model or ModelSetup()
        self.track = track  # None: the model's own parameters everywhere
        self.map_axes = map_axes or MapAxes()
        self.rail = rail or RailState()
        self.sensors = sensors or SpeedSensors()
        self.direct = bool(direct)
        self.cache = cache
        self.check_points = check.whole("check_points", check_points, 0, 1000)
        if track is not None and not isinstance(track, TrackConditions):
            raise InputError(f"StopSimulation needs a TrackConditions, got {type(track).__name__}")
        for obj, typ in (
            (self.vehicle, Vehicle),
            (self.scenario, StopScenario),
            (self.contact, ContactSetup),
            (self.model, ModelSetup),
            (self.map_axes, MapAxes),
            (self.rail, RailState),
            (self.sensors, SpeedSensors),
        ):
            if not isinstance(obj, typ):
                raise InputError(f"StopSimulation needs a {typ.__name__}, got {type(obj).__name__}")
        period = getattr(self.controller, "period", None)
        if not callable(self.controller) or period is None:
            raise InputError("a controller needs a period [s] and __call__(measurement) -> Command")
        check.in_range("controller period", period, 1e-4, 1.0, "s")
        if abs(self.contact.wheel_load - self.vehicle.axle_load / 2) > 1e-6 * self.contact.wheel_load:
            raise InputError("the contact's wheel load must be half the vehicle's axle load (one wheel)")
        cells = self.model.nx * self.model.ny
        if cells > STOP_MAX_CELLS:
            raise InputError(
                f"nx x ny = {self.model.nx} x {self.model.ny} = {cells} cells: a stop evaluates the model thousands of "
                f"times (its adhesion map, or every substep with direct=True), hours to days at this grid; use at most "
                f"{STOP_MAX_CELLS} cells (the default {ModelSetup().nx} x {ModelSetup().ny}), a finer grid in `curve`"
            )

    @property
    def parameter_sets(self) -> list:
        """The parameter choices along the track (the model's own without a track)."""
        return [self.model.params] if self.track is None else self.track.parameter_sets

    @property
    def period(self) -> float:
        """The loop's period: the controller's. [s]"""
        return float(self.controller.period)

    @property
    def torque_per_decel(self) -> float:
        """Brake torque per axle for 1 m/s² of demand. [N m s²/m]"""
        veh = self.vehicle
        mass = veh.equivalent_mass if self.scenario.demand_mass == "equivalent" else veh.mass
        return veh.wheel_radius * mass / veh.n_axles

    def _map_key(self):
        """What the maps depend on, by content (:func:`~wheelrail.dynamics.adhesion_map.map_key` per set): a
        parameter or profile file edited between two runs of one simulation gives new maps."""
        from wheelrail.dynamics.adhesion_map import map_key

        sc = self.scenario
        top = _top_speed(sc.initial_speed)
        return tuple(map_key(replace(self.model, params=p), self.contact, self.map_axes, sc.ambient_temperature, top,
                             sc.stop_speed)[0] for p in self.parameter_sets) + (self.cache,)  # fmt: skip

    def maps(self, progress=None) -> list[AdhesionMap]:
        """One adhesion map per parameter set of the track (built or loaded from the cache; kept by the simulation
        while what they depend on is unchanged, by content).

        Parameters
        ----------
        progress : callable, optional
            ``progress(evaluations, None)`` while a map is built (``progress(0, None)`` when a build starts).

        Returns
        -------
        list of AdhesionMap
            In the order of :attr:`parameter_sets`.
        """
        memo = getattr(self, "_maps", None)
        if memo is not None and memo[0] == self._map_key():
            return memo[1]
        out = []
        top = _top_speed(self.scenario.initial_speed)
        for params in self.parameter_sets:
            setup = replace(self.model, params=params)
            out.append(build_map(setup, self.contact, self.map_axes, cache=self.cache, progress=progress,
                                 ambient=self.scenario.ambient_temperature, top_speed=top,
                                 bottom_speed=self.scenario.stop_speed))  # fmt: skip
        self._maps = (self._map_key(), out)
        return out

    def context(self) -> StopContext:
        """What the controller may know before the stop."""
        return StopContext(
            n_axles=self.vehicle.n_axles,
            period=self.period,
            wheel_radius=self.vehicle.wheel_radius,
            torque_per_decel=self.torque_per_decel,
            radar=self.sensors.radar,
            initial_speed=self.scenario.initial_speed,
        )

    def _scalars(self, nc, m):
        veh, sc, act = self.vehicle, self.scenario, self.scenario.actuator
        a, b, c, grad = veh.resistance_coefficients()
        P = rec.typed(
            rec.PlantScalars,
            period=self.period, r=veh.wheel_radius, J=veh.axle_inertia, N=veh.axle_load, M=veh.inertial_mass,
            torque_per_decel=self.torque_per_decel, res_a=a, res_b=b, res_c=c, res_grad=grad,
            dxi_max=sc.max_creepage_step, v_stop=sc.stop_speed, v_reg=sc.stop_speed, max_time=sc.max_time,
            dead_time=act.dead_time, fill_time=act.fill_time, release_time=act.release_time, max_rate=act.max_rate,
            lock_ratio=sc.lock_ratio, lock_time=sc.lock_time, lock_speed=sc.lock_speed,
            slide_creepage=sc.slide_creepage,
        )  # fmt: skip
        opts = m.options
        from wheelrail.thermal.flash import HEAT_PARTITIONS

        partition = HEAT_PARTITIONS[getattr(opts, "heat_partition", "speed")].info["code"]

        wheel = getattr(opts, "wheel_material", STEEL)
        rail = getattr(opts, "rail_material", STEEL)
        TH = rec.typed(
            rec.ThermalScalars,
            ambient=sc.ambient_temperature, tread_memory=bool(self.model.thermal_memory),
            thermal_period=sc.thermal_period, partition=partition,
            beta_w=wheel.effusivity, beta_r=rail.effusivity,
            band_area=2 * math.pi * veh.wheel_radius * nc.main.width, rail_heating=self.rail.heating,
            cell=self.rail.cell, width=nc.main.width, length=nc.main.length,
        )  # fmt: skip
        return P, TH

    def _control(self, ctx):
        ctl, sen = self.controller, self.sensors
        compiled = getattr(ctl, "compiled", None)
        fields = dict(CONTROL_DEFAULTS)
        if compiled is not None:
            fields.update(compiled(ctx))
        else:
            fields["code"] = rec.CTL_EXTERNAL
            start = getattr(ctl, "start", None)
            try:
                if start is not None:
                    start(ctx)
                elif hasattr(ctl, "reset"):
                    ctl.reset(ctx.n_axles)
            except Exception as exc:  # the user's code: say whose and what, in one line
                raise ControllerError(f"controller {type(ctl).__name__}.start failed: {type(exc).__name__}: "
                                      f"{exc}") from exc  # fmt: skip
        fields.update(sensor_res=sen.resolution, sensor_noise=sen.noise, radar=sen.radar, radar_noise=sen.radar_noise)
        return rec.typed(rec.ControlScalars, **fields)

    def describe(self) -> dict:
        """The set-up as plain data (SI; :func:`plain`): vehicle, scenario, controller, contact, model, track, map
        axes, rail, sensors. ``stop.nc`` and the stop's summary carry it."""
        parts = {"vehicle": self.vehicle, "scenario": self.scenario, "controller": self.controller,
                 "contact": self.contact, "model": self.model, "track": self.track, "map_axes": self.map_axes,
                 "rail": self.rail, "sensors": self.sensors, "direct": self.direct}  # fmt: skip
        out = {k: plain(v, 1) for k, v in parts.items()}
        ctl, kind = out["controller"], type(self.controller).__name__
        out["controller"] = {**ctl, "type": kind} if isinstance(ctl, dict) else {"type": kind, "repr": ctl}
        return out

    def run(self, progress=None) -> StopResult:
        """Integrate to standstill.

        Parameters
        ----------
        progress : callable, optional
            ``progress(t, v)`` after every second or so of simulated time: time [s] and vehicle speed [m/s].

        Returns
        -------
        StopResult
        """
        stepper = StopStepper(self)
        next_report = 1.0
        while stepper.running:
            stepper.advance(stepper.periods_per_second)
            if progress is not None and stepper.time >= next_report:
                progress(stepper.time, stepper.speed)
                next_report = stepper.time + 1.0
        return stepper.result()

    def stepper(self) -> StopStepper:
        """The stop set up to be advanced period by period (:class:`StopStepper`: what :meth:`run` does in one go,
        with the demand settable between steps, as the braked-wheelset FMU does)."""
        return StopStepper(self)

    def _external_valves(self, st, trk, C, radar_noise):
        """Sample a controller outside the kernel: its measurement now, its valves for the next period."""
        from wheelrail.dynamics._kernels import demand_at

        axle, glob = st.axle, st.glob
        t, v = float(glob[rec.G_T]), float(glob[rec.G_V])
        m = Measurement(
            time=t,
            wheel_speed=axle[:, rec.A_MEAS].copy(),
            wheel_deceleration=axle[:, rec.A_DECEL].copy(),
            vehicle_speed=(v + C.radar_noise * float(radar_noise)) if C.radar else None,
            demand_deceleration=float(demand_at(trk, t)),
            applied_torque=axle[:, rec.A_TORQUE].copy(),
        )
        try:
            cmd = self.controller(m)
        except Exception as exc:  # the user's code: say whose, when and what, in one line
            raise ControllerError(f"controller {type(self.controller).__name__} failed at t = {t:.2f} s: "
                                  f"{type(exc).__name__}: {exc}") from exc  # fmt: skip
        if not isinstance(cmd, Command):
            raise ControllerError(f"controller {type(self.controller).__name__} returned {type(cmd).__name__}, "
                                  "not a Command")  # fmt: skip
        valves = np.asarray(cmd.valves)
        n = axle.shape[0]
        if valves.shape != (n,) or not np.all(np.isin(valves, (0, 1, 2))):
            raise InputError(f"a controller's valves must be {n} values of Valve (0 fill, 1 hold, 2 dump)")
        return valves.astype(np.int64)

    def _contaminated_adhesion(self, gseries, mu, level):
        """Each axle's distance-weighted mean adhesion over the contaminated sections of the track, where it met a
        contamination level (None without such a section): the trailing axles meet the rail the leading ones
        have cleaned. [-]"""
        if self.track is None or not self.track.contaminated or gseries.shape[0] < 2:
            return None
        dx = np.diff(gseries[:, rec.GS_X], prepend=0.0)
        out = []
        for k in range(level.shape[1]):
            on = np.isfinite(level[:, k])
            w = dx[on]
            out.append(float(np.sum(mu[on, k] * w) / np.sum(w)) if w.sum() > 0 else None)
        return out

    def _validity_notes(self, gseries, t_entry) -> list[str]:
        """The parameter sets' validity against the middle 95 % of the stop's distance: its speeds from the
        initial one to where 95 % of the distance is run, its entry temperatures (all axles, distance-weighted)
        between the 2.5 % and 97.5 % quantiles."""
        if gseries.shape[0] < 2:
            return []
        x, v = gseries[:, rec.GS_X], gseries[:, rec.GS_V]
        w = np.diff(x, prepend=0.0)
        v_lo = float(np.interp(0.95 * x[-1], x, v)) if x[-1] > 0 else float(v[-1])
        speeds = (v_lo * 3.6, float(self.scenario.initial_speed) * 3.6)
        temps = None
        if t_entry is not None and self.model.resolve().has_temperature:
            T = np.asarray(t_entry, float)
            ww = np.repeat(w[:, None], T.shape[1], axis=1).ravel()
            order = np.argsort(T.ravel())
            cum = np.cumsum(ww[order]) / max(ww.sum(), 1e-300)
            Ts = T.ravel()[order]
            temps = (float(np.interp(0.025, cum, Ts)), float(np.interp(0.975, cum, Ts)))
        notes = []
        for params in self.parameter_sets:
            m = replace(self.model, params=params).resolve()
            for note in m.validity_notes(speeds, temps):
                notes.append(note.replace("this run reaches", "95 % of this stop's distance runs at"))
        return notes

    def _result(self, series, gseries, st, maps, runtime, sim_runtime, model) -> StopResult:
        """The stop's result: its end (:meth:`_end`), energy balance (:meth:`_energies`), warnings and summary."""
        axle, glob, ref = st.axle, st.glob, st.ref
        times = gseries[:, rec.GS_TIME]
        s_stop, t_stop = self._end(glob, gseries)
        works, err, err_exchange = self._energies(axle, glob)
        axles = {k: series[:, :, i] for i, k in enumerate(AXLE_SERIES)}
        gs = {k: gseries[:, 3 + i] for i, k in enumerate(GLOBAL_SERIES)}
        along = self._check_along(series, gseries, maps) if self.check_points and times.size else None
        warnings = self._warnings(gseries, axles, glob, maps, model, along, err)
        v0 = self.scenario.initial_speed
        summary = {
            "stopping_distance_m": float(s_stop),
            "stopping_time_s": float(t_stop),
            "mean_deceleration_mps2": float(v0 / t_stop),
            "equivalent_deceleration_mps2": float(v0**2 / (2 * s_stop)),
            "adhesion_utilisation": float(glob[rec.G_UTIL_NUM] / glob[rec.G_UTIL_DEN])
            if glob[rec.G_UTIL_DEN]
            else None,
            "locked_axles": [int(k) for k in np.flatnonzero(axle[:, rec.A_LOCKED])],
            "lock_distance_m": axle[:, rec.A_LOCK_DIST].tolist(),
            "slide_time_s": axle[:, rec.A_SLIDE_T].tolist(),
            "dumps": [int(d) for d in axle[:, rec.A_DUMPS]],
            "probes": int(ref[rec.R_PROBES]),
            "probe_time_s": axle[:, rec.A_PROBED].tolist(),
            "energy_J": works,
            "energy_balance_error": err,
            "energy_exchange_error": err_exchange,
            "T_entry_max_C": float(glob[rec.G_T_ENTRY_MAX]) if model.has_temperature else None,
            "map_error_along_stop": None if along is None else along["max_error"],
            "map_check_along_stop": along,
            "contaminated_adhesion": self._contaminated_adhesion(gseries, axles["mu"], axles["rail_level"]),
            "warnings": warnings,
            "runtime_s": runtime,
            "simulation_runtime_s": sim_runtime,
            "substeps": int(glob[rec.G_SUBSTEPS]),
            **self._setup_summary(maps),
        }
        return StopResult(times, gseries[:, rec.GS_V], gseries[:, rec.GS_X], axles, gs, summary, maps,
                          type(self.controller).__name__, self.describe())  # fmt: skip

    def _end(self, glob, gseries) -> tuple[float, float]:
        """(distance, time) to rest: the last millimetres from the stop speed at the last deceleration."""
        v, x, t = float(glob[rec.G_V]), float(glob[rec.G_X]), float(glob[rec.G_T])
        times, speeds = gseries[:, rec.GS_TIME], gseries[:, rec.GS_V]
        last_dec = max((speeds[-1] - v) / max(t - times[-1], 1e-9), 1e-3) if times.size else 1.0
        return x + v * v / (2 * last_dec), t + v / last_dec

    def _energies(self, axle, glob) -> tuple[dict, float, float]:
        """The works of the stop, the energy balance's error against the law's work and against the work the
        wheels and the vehicle exchanged. [J], [-], [-]"""
        veh = self.vehicle
        n, r, J, M = veh.n_axles, veh.wheel_radius, veh.axle_inertia, veh.inertial_mass
        v0, v = self.scenario.initial_speed, float(glob[rec.G_V])
        ke0 = 0.5 * M * v0**2 + n * 0.5 * J * (v0 / r) ** 2
        ke1 = 0.5 * M * v**2 + 0.5 * J * float(np.sum(axle[:, rec.A_OMEGA] ** 2))
        d_ke = ke0 - ke1
        works = {
            "kinetic": d_ke,
            "brake": float(glob[rec.G_E_BRAKE]),
            "contact": float(glob[rec.G_E_LAW]),
            "resistance": float(glob[rec.G_E_RES]),
        }
        exchanged = glob[rec.G_E_BRAKE] + glob[rec.G_E_CONTACT] + glob[rec.G_E_RES]
        law = glob[rec.G_E_BRAKE] + glob[rec.G_E_LAW] + glob[rec.G_E_RES]
        return works, float(abs(d_ke - law) / d_ke), float(abs(d_ke - exchanged) / d_ke)

    def _warnings(self, gseries, axles, glob, maps, model, along, err) -> list[str]:
        """What the reader of the stop must know: outside the sets' validity, a map off the model along the
        stop, entry temperatures above the map, an energy balance that does not close."""
        warnings = self._validity_notes(gseries, axles.get("T_entry"))
        tol = self.map_axes.tolerance
        if along is not None and along["max_error"] > tol:
            warnings.append(
                f"the adhesion map is off the model by up to |Δμ| = {along['max_error']:.4f} along this stop "
                f"(tolerance {tol:g}): refine the map (a smaller tolerance) or check with the direct mode"
            )
        tmax_axis = max(float(mp.arrays[2][-1]) for mp in maps)
        if model.has_temperature and glob[rec.G_T_ENTRY_MAX] > tmax_axis + 1e-9:
            warnings.append(
                f"the entry temperature reached {glob[rec.G_T_ENTRY_MAX]:.0f} °C, above the map's last node "
                f"({tmax_axis:.0f} °C): the adhesion there was held at that node's"
            )
        if err > 5e-3:
            warnings.append(f"the energy balance is off by {err:.2%}: shorten the period or the creepage step")
        return warnings

    def _setup_summary(self, maps) -> dict:
        """The summary's description of the set-up and of the maps the stop ran on."""
        sc = self.scenario
        return {
            "period_s": self.period,
            "controller": type(self.controller).__name__,
            "direct": self.direct,
            "thermal_memory": bool(self.model.thermal_memory),
            "rail_heating": self.rail.heating,
            "sensors": self.sensors.describe(),
            "demand_mass": sc.demand_mass,
            "initial_speed_kmh": sc.initial_speed * 3.6,
            "demand_mps2": sc.demand.largest,
            "axles": self.vehicle.n_axles,
            "maps": [
                {k: mp.meta.get(k) for k in ("build_time_s", "cached", "max_error", "evaluations", "tolerance")}
                | {
                    "parameters": str(name if name is not None else self.model.resolve().parameter_set or "values"),
                    "nodes": list(mp.mu.shape),
                    "rebuilt_because": mp.meta.get("rebuilt_because"),
                }
                for mp, name in zip(maps, self.parameter_sets)
            ],
        }

    def _check_along(self, series, gseries, maps) -> dict:
        """The maps against the model at the states the stop visited (creepage, speed, entry temperature per
        axle and period, by the map of the section the axle was on)."""
        trk_index = self._map_index(gseries[:, rec.GS_X])
        pts = {}
        v = gseries[:, rec.GS_V]
        for k in range(series.shape[1]):
            xi = np.abs(series[:, k, rec.S_XI])
            T = series[:, k, rec.S_TENTRY]
            mi = trk_index(k)
            for m_ in np.unique(mi):
                sel = mi == m_
                a, b, c = pts.get(int(m_), (np.zeros(0), np.zeros(0), np.zeros(0)))
                pts[int(m_)] = (np.concatenate([a, xi[sel]]), np.concatenate([b, v[sel]]), np.concatenate([c, T[sel]]))
        directs = [DirectModel(replace(self.model, params=p), self.contact, self.scenario.ambient_temperature)
                       for p in self.parameter_sets]  # fmt: skip
        return error_along(pts, maps, directs, per_stratum=self.check_points)

    def _map_index(self, lead_positions):
        behind = self.vehicle.axle_positions

        if self.track is not None:
            names = self.track.parameter_sets
            ends = np.array([sec.end for sec in self.track.sections])
            maps = np.array([names.index(sec.params) for sec in self.track.sections], np.int64)

        def of_axle(k):
            pos = lead_positions - behind[k]
            if self.track is None:
                return np.zeros(pos.size, np.int64)
            return maps[np.minimum(np.searchsorted(ends, pos, side="right"), maps.size - 1)]

        return of_axle


class StopStepper:
    """A closed-loop stop advanced in steps of whole control periods, its demand settable between them.

    :meth:`StopSimulation.run` is ``while stepper.running: stepper.advance(...)`` and ``stepper.result()``; the
    braked-wheelset FMU (:mod:`wheelrail.fmu`) advances it by its communication step and sets the demand from its
    input. The state lives in the kernel's records, so any split into steps gives the same stop.

    Parameters
    ----------
    sim : StopSimulation
    """

    def __init__(self, sim: StopSimulation):
        import wheelrail.dynamics._kernels as K

        self.sim = sim
        self._t_wall = _time.perf_counter()
        veh, sc = sim.vehicle, sim.scenario
        self.maps = sim.maps()
        self._t_run = _time.perf_counter()
        self.nc = sim.contact.solve()
        self.model = replace(sim.model, params=sim.parameter_sets[0]).resolve()
        self.P, self.TH = sim._scalars(self.nc, self.model)
        self.C = sim._control(sim.context())
        self.tab = tables_of(self.maps)
        n = veh.n_axles
        behind = np.ascontiguousarray(veh.axle_positions, float)
        if sim.track is None:
            ends, idx = np.array([np.inf]), np.array([0], np.int64)
            clean, level, energy, recovery = np.array([-1], np.int64), np.ones(1), np.zeros(1), np.zeros(1)
        else:
            names = sim.track.parameter_sets
            secs = sim.track.sections
            ends = np.array([s.end for s in secs], float)
            idx = np.array([names.index(s.params) for s in secs], np.int64)
            clean = np.array([-1 if s.clean is None else names.index(s.clean) for s in secs], np.int64)
            level = np.array([s.level for s in secs], float)
            energy = np.array([s.cleaning for s in secs], float)
            recovery = np.array([s.recovery for s in secs], float)
        dem_t, dem_a, step = sc.demand.table()
        sand = np.ascontiguousarray(sim.rail.sand(n), float)
        self.trk = rec.TrackTables(ends, idx, clean, level, energy, recovery, behind, sand, dem_t, dem_a, bool(step))
        # the state: wheels rolling at the initial speed, brakes off, the treads and the rail at ambient
        v0, r = sc.initial_speed, veh.wheel_radius
        axle = np.zeros((n, rec.AXLE_COLUMNS))
        axle[:, rec.A_OMEGA] = v0 / r
        axle[:, rec.A_WMEAN] = v0
        axle[:, rec.A_TREAD] = sc.ambient_temperature
        sensors = sim.sensors
        self.rng = sensors.generator() if sensors.noisy else None
        first_noise = self.rng.standard_normal(n) if self.rng is not None else np.zeros(n)
        meas = v0 if not sensors.resolution else round(v0 / sensors.resolution) * sensors.resolution
        axle[:, rec.A_MEAS] = meas + sensors.noise * first_noise
        glob = np.zeros(rec.GLOB_SLOTS)
        glob[rec.G_V] = v0
        glob[rec.G_NEXT_THERMAL] = sc.thermal_period
        glob[rec.G_T_ENTRY_MAX] = -np.inf
        ref = np.zeros(rec.REF_SLOTS)
        ref[rec.R_PROBE] = -1.0
        rail, stamp = sim.rail.arrays(n, float(behind[-1]), v0 * sim.period)
        n_th = int(sc.max_time / sc.thermal_period) + 3
        self.st = rec.StopState(
            axle, glob, ref, rail, stamp, np.zeros((stamp.size, 2)), np.zeros(n_th + 1), np.zeros((n, n_th))
        )
        self.external = self.C.code == rec.CTL_EXTERNAL
        big = max(1, int(round(1.0 / sim.period)))
        #: periods in about one second of simulated time (the size of the recording buffer)
        self.periods_per_second = big
        self._chunk = 1 if self.external else big
        self._rec = np.zeros((big, n, rec.SERIES))
        self._glob = np.zeros((big, rec.GLOBAL_SERIES))
        self._valves = np.zeros((1, n), np.int64)
        self._noise = np.zeros((big, n))
        self._radar_noise = np.zeros(big)
        self._advance = K.advance
        if sim.direct:
            directs = [DirectModel(replace(sim.model, params=p), sim.contact, sc.ambient_temperature)
                       for p in sim.parameter_sets]  # fmt: skip

            def lookup(tab_, mi, xi, v, T):
                return directs[mi].lookup(xi, v, T)

            self._advance = K.python_twin(map_lookup=lookup)
        self._rows, self._grows = [], []
        self._filled = 0
        self.status = rec.RUNNING

    @property
    def running(self) -> bool:
        """The vehicle is still moving (above the stop speed, within the time limit)."""
        return self.status == rec.RUNNING

    @property
    def time(self) -> float:
        """Simulated time. [s]"""
        return float(self.st.glob[rec.G_T])

    @property
    def speed(self) -> float:
        """Vehicle speed. [m/s]"""
        return float(self.st.glob[rec.G_V])

    @property
    def position(self) -> float:
        """Distance run since the start. [m]"""
        return float(self.st.glob[rec.G_X])

    def set_demand(self, deceleration: float) -> None:
        """Demand a deceleration from now on (a step at the current time; the actuator's dead time still applies,
        so the demand's recent past is kept).

        Parameters
        ----------
        deceleration : float
            The demanded deceleration, ≥ 0. [m/s²]
        """
        a = float(deceleration)
        if not math.isfinite(a) or a < 0:
            raise InputError(f"demand {deceleration!r} must be a finite deceleration >= 0 [m/s²]")
        trk, t = self.trk, self.time
        from wheelrail.dynamics._kernels import demand_at

        now = getattr(demand_at, "py_func", demand_at)(trk, t)  # (the Python function: no compilation here)
        if a == now and trk.dem_t[-1] <= t:
            return
        tt, aa = trk.dem_t, trk.dem_a
        if trk.dem_step:  # zero before its start: the same as a profile that steps there
            tt, aa = np.array([tt[0], tt[0]]), np.array([0.0, aa[0]])
        # keep the samples the dead time can still reach, from the last one before them (it holds the value there)
        i = int(np.searchsorted(tt, t - self.sim.scenario.actuator.dead_time - 1.0, side="right")) - 1
        if i > 0:
            tt, aa = tt[i:], aa[i:]
        past = tt <= t  # what was to come is replaced by the new demand
        tt = np.concatenate((tt[past], [t, t]))
        aa = np.concatenate((aa[past], [now, a]))
        self.trk = self.trk._replace(dem_t=np.ascontiguousarray(tt), dem_a=np.ascontiguousarray(aa), dem_step=False)

    def advance(self, periods: int) -> int:
        """Run control periods.

        Parameters
        ----------
        periods : int
            At most this many (fewer when the stop ends). [-]

        Returns
        -------
        int
            The periods run.
        """
        sim, st = self.sim, self.st
        P, glob, big = self.P, st.glob, self.periods_per_second
        todo = int(periods)
        ran = 0
        while todo > 0 and self.status == rec.RUNNING:
            f = self._filled
            if f == 0 and self.rng is not None:
                self._noise[:] = self.rng.standard_normal(self._noise.shape)
                self._radar_noise[:] = self.rng.standard_normal(self._radar_noise.shape)
            if self.external and glob[rec.G_V] > P.v_stop and glob[rec.G_T] <= P.max_time:  # (else the kernel ends)
                self._valves[0] = sim._external_valves(st, self.trk, self.C, self._radar_noise[f])
            io = rec.ChunkIO(self._valves, self._noise[f:], self._radar_noise[f:], self._rec[f:], self._glob[f:])
            done, self.status = self._advance(min(self._chunk, big - f, todo), P, self.TH, self.C, self.tab,
                                              self.trk, st, io)  # fmt: skip
            self._filled += done
            todo -= done
            ran += done
            if self._filled >= big or self.status != rec.RUNNING:
                self._rows.append(self._rec[: self._filled].copy())
                self._grows.append(self._glob[: self._filled].copy())
                self._filled = 0
            if done == 0:
                break
        return ran

    def last(self) -> tuple[np.ndarray, np.ndarray]:
        """The last recorded period: (per-axle row, axle × ``AXLE_SERIES``; global row, ``GS_*``), or the start
        values before the first period."""
        if self._filled:
            return self._rec[self._filled - 1], self._glob[self._filled - 1]
        if self._rows and len(self._rows[-1]):
            return self._rows[-1][-1], self._grows[-1][-1]
        n = self.sim.vehicle.n_axles
        row = np.zeros((n, rec.SERIES))
        row[:, rec.S_WHEEL] = self.sim.scenario.initial_speed
        row[:, rec.S_VALVE] = 0
        return row, np.array([0.0, self.speed, 0.0, np.nan, 0.0])

    def result(self) -> StopResult:
        """The stop's result (after the stop has ended: :attr:`running` false)."""
        sc = self.sim.scenario
        if self.status == rec.TIMED_OUT:
            raise ConvergenceError(
                f"the vehicle had not stopped after {sc.max_time:g} s (v = {self.speed * 3.6:.1f} km/h): raise "
                "StopScenario.max_time, or brake harder"
            )
        if self.status == rec.RUNNING:
            raise InputError("the stop has not ended yet: advance the stepper until it stops")
        n = self.sim.vehicle.n_axles
        series = np.concatenate(self._rows) if self._rows else np.zeros((0, n, rec.SERIES))
        gseries = np.concatenate(self._grows) if self._grows else np.zeros((0, rec.GLOBAL_SERIES))
        runtime = _time.perf_counter() - self._t_wall
        return self.sim._result(series, gseries, self.st, self.maps, runtime, _time.perf_counter() - self._t_run,
                                self.model)  # fmt: skip
