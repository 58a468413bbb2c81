"""Closed-loop braking to standstill: wheelsets, brake, wheel-slide protection and the rail left by the leading
axles (docs/closed-loop.md).

``StopSimulation(vehicle, scenario, controller, contact, model, track).run()`` integrates the vehicle speed and
every axle's wheel speed from the initial speed to standstill. The creepage is an outcome: the brake torque
decelerates each wheel until the adhesion force balances it; on the falling branch of the adhesion curve the wheel
runs away towards locking unless the controller vents the brake.
"""

from __future__ import annotations

import json
import math
import time as _time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from wheelrail import _validate as check
from wheelrail._io import ensure_directory, to_json, write_atomic
from wheelrail.dynamics.adhesion_map import AdhesionMap, MapAxes, build_map
from wheelrail.dynamics.brake import BrakeActuator, BrakeDemand
from wheelrail.dynamics.controllers import Command, Measurement, NoController
from wheelrail.dynamics.track import TrackConditions
from wheelrail.dynamics.vehicle import Vehicle
from wheelrail.errors import InputError
from wheelrail.materials import STEEL
from wheelrail.simulation.setup import ContactSetup, ModelSetup
from wheelrail.thermal.flash import heat_partition
from wheelrail.thermal.wheel_memory import WheelThermalMemory

__all__ = ["StopScenario", "StopSimulation", "StopResult"]

#: per-axle series: name -> (unit, description)
AXLE_SERIES = {
    "wheel_speed": ("m/s", "circumferential wheel speed"),
    "creepage": ("1", "creepage (v - v_w)/v"),
    "mu": ("1", "adhesion coefficient F_x/N"),
    "Fx": ("N", "creep force of the axle (both wheels)"),
    "brake_torque_demand": ("N m", "brake torque demanded at the axle"),
    "brake_torque": ("N m", "brake torque applied"),
    "valve": ("1", "WSP valve state: 0 fill, 1 hold, 2 dump"),
    "T_max": ("degC", "maximum contact temperature (models with temperature)"),
    "T_entry": ("degC", "entry temperature of the surfaces"),
    "T_tread": ("degC", "slow tread temperature of the wheel"),
    "T_rail": ("degC", "rail surface temperature met by the axle (heated by the axles ahead)"),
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
    max_creepage_step : float
        Largest change of any axle's creepage in one substep (the integrator's accuracy). [-]
    stop_speed : float
        The run ends when the vehicle is slower (the rest is < 1 cm). [m/s]
    max_time : float
        [s]
    thermal_period : float
        Update period of the tread memories. [s]
    slide_creepage : float
        A wheel slides while its creepage exceeds this (for ``slide_time_s``). [-]
    """

    initial_speed: float = 300 / 3.6
    demand: BrakeDemand = field(default_factory=BrakeDemand)
    actuator: BrakeActuator = field(default_factory=BrakeActuator)
    ambient_temperature: float = 25.0
    max_creepage_step: float = 0.002
    stop_speed: float = 0.1
    max_time: float = 900.0
    thermal_period: float = 0.1
    slide_creepage: float = 0.15

    def __post_init__(self):
        check.positive("initial_speed", self.initial_speed, "m/s")
        if not isinstance(self.demand, BrakeDemand) or not isinstance(self.actuator, BrakeActuator):
            raise InputError("demand and actuator must be a BrakeDemand and a BrakeActuator")
        check.temperature("ambient_temperature", self.ambient_temperature)
        check.in_range("max_creepage_step", self.max_creepage_step, 1e-5, 0.05, "-")
        check.positive("stop_speed", self.stop_speed, "m/s")
        check.positive("max_time", self.max_time, "s")
        check.positive("thermal_period", self.thermal_period, "s")
        check.fraction("slide_creepage", self.slide_creepage)


@dataclass
class StopResult:
    """Result of a stop: per-axle time series (numpy; ``dataset`` builds an xarray Dataset), the summary."""

    times: np.ndarray
    vehicle_speed: np.ndarray
    position: np.ndarray
    axles: dict
    summary_data: dict
    maps: list = field(repr=False, default_factory=list)
    controller_name: str = ""
    _dataset: Any = field(default=None, repr=False)

    def summary(self) -> dict:
        """JSON-ready summary (keys in docs/closed-loop.md §7)."""
        return dict(self.summary_data)

    @property
    def dataset(self):
        if self._dataset is None:
            import xarray as xr

            ds = xr.Dataset(
                coords={"time": ("time", self.times, {"units": "s"}), "axle": np.arange(self.axles["mu"].shape[1])}
            )
            ds["vehicle_speed"] = ("time", self.vehicle_speed, {"units": "m/s", "long_name": "vehicle speed"})
            ds["position"] = ("time", self.position, {"units": "m", "long_name": "position of the leading axle"})
            for k, (u, d) in AXLE_SERIES.items():
                ds[k] = (("time", "axle"), self.axles[k], {"units": u, "long_name": d})
            ds.attrs["summary"] = json.dumps(self.summary_data)
            ds.attrs["controller"] = self.controller_name
            self._dataset = ds
        return self._dataset

    def save(self, directory, stem: str = "stop") -> dict:
        """``<stem>.nc`` and ``<stem>_summary.json``, atomically."""
        d = ensure_directory(directory)
        nc, js = d / f"{stem}.nc", d / f"{stem}_summary.json"
        write_atomic(nc, lambda p: self.dataset.to_netcdf(p, engine="scipy"))
        write_atomic(js, to_json(self.summary_data, indent=2))
        return {"netcdf": nc, "summary": js}


class StopSimulation:
    """A closed-loop stop (defaults: one 4-axle car of 14 t axles, 300 km/h, 1.0 m/s² demand, the wet ECF set on
    the paper's contact, no controller).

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
        thermal_memory: bool = True,
        rail_heating: bool = True,
        cache: bool = True,
    ):
        self.vehicle = vehicle or Vehicle()
        self.scenario = scenario or StopScenario()
        self.controller = controller if controller is not None else NoController()
        self.contact = contact or ContactSetup(normal_load=self.vehicle.axle_load / 2)
        self.model = model or ModelSetup()
        self.track = track  # None: the model's own parameters everywhere
        self.map_axes = map_axes or MapAxes()
        self.thermal_memory = bool(thermal_memory)
        self.rail_heating = bool(rail_heating)
        self.cache = cache
        if track is not None and not isinstance(track, TrackConditions):
            raise InputError(f"StopSimulation needs a TrackConditions, got {type(track).__name__}")
        for obj, typ in (
            (self.vehicle, Vehicle),
            (self.scenario, StopScenario),
            (self.contact, ContactSetup),
            (self.model, ModelSetup),
        ):
            if not isinstance(obj, typ):
                raise InputError(f"StopSimulation needs a {typ.__name__}, got {type(obj).__name__}")
        period = getattr(self.controller, "period", None)
        if not callable(self.controller) or period is None:
            raise InputError("a controller needs a period [s] and __call__(measurement) -> Command")
        check.positive("controller period", period, "s")
        if abs(self.contact.normal_load - self.vehicle.axle_load / 2) > 1e-6 * self.contact.normal_load:
            raise InputError("the contact's normal load must be half the vehicle's axle load (one wheel)")

    @property
    def parameter_sets(self) -> list:
        """The parameter choices along the track (the model's own without a track)."""
        return [self.model.params] if self.track is None else self.track.parameter_sets

    def _index_at(self, position: float) -> int:
        return 0 if self.track is None else self.track.index_at(position)

    def maps(self, progress=None) -> list[AdhesionMap]:
        """One adhesion map per parameter set of the track (built or loaded from the cache)."""
        out = []
        for params in self.parameter_sets:
            setup = ModelSetup(self.model.model, params, self.model.options, self.model.nx, self.model.ny)
            out.append(build_map(setup, self.contact, self.map_axes, cache=self.cache, progress=progress))
        return out

    def run(self, progress=None) -> StopResult:
        """Integrate to standstill. ``progress(t, v)`` is called about every second of simulated time."""
        from wheelrail.dynamics._kernels import integrate

        t_wall = _time.perf_counter()
        veh, sc, ctl = self.vehicle, self.scenario, self.controller
        maps = self.maps()
        t_run = _time.perf_counter()
        xs, vs, ts = maps[0].arrays
        mu_tab = np.ascontiguousarray(np.stack([m.mu for m in maps]))
        tm_tab = np.ascontiguousarray(np.stack([m.T_max for m in maps]))
        peaks = np.stack([m.mu.max(axis=0) for m in maps])  # peak adhesion per map, speed and temperature node
        n = veh.n_axles
        r, J, N = veh.wheel_radius, veh.axle_inertia, veh.axle_load
        M = veh.inertial_mass
        pos = veh.axle_positions
        nc = self.contact.solve()
        width, length = nc.main.width, nc.main.length
        beta = STEEL.effusivity
        period = float(ctl.period)
        if hasattr(ctl, "reset"):
            ctl.reset(n)
        if getattr(ctl, "target", 0.0) is None:  # the ideal controller without a target: the map's peak
            col = maps[self._index_at(0.0)].evaluate(
                xs, np.full(xs.shape, sc.initial_speed), np.full(xs.shape, sc.ambient_temperature)
            )[0]
            ctl.target = float(xs[int(np.argmax(col))])
        # resistance R(v) = a + b v + c v^2 (+ gradient), from the vehicle
        res_c = veh.davis_c * veh.cars
        res_b = veh.davis_b * veh.cars
        res_a = float(veh.resistance(0.0)) - veh.mass * 9.81 * veh.gradient
        res_grad = veh.mass * 9.81 * veh.gradient
        v = sc.initial_speed
        omega = np.full(n, v / r)
        applied = np.zeros(n)
        x = 0.0
        t = 0.0
        full_torque = lambda tt: r * veh.mass * sc.demand(tt) / n  # noqa: E731 - the demand's torque per axle
        memories = [WheelThermalMemory(sc.ambient_temperature, r, width) for _ in range(n)]
        rec = {k: [] for k in AXLE_SERIES}
        times, speeds, positions = [], [], []
        energy = np.zeros(3)
        out = {k: np.zeros(n) for k in ("xi", "mu", "F", "tq", "tmax", "P")}
        tread = np.full(n, sc.ambient_temperature)
        heat_acc = np.zeros(n)
        next_thermal = sc.thermal_period
        power_hist = []  # (t, P per axle, v) at every period, for the rail heated by the axles ahead
        w_prev = omega * r
        substeps = 0
        alpha0 = float(heat_partition(1.0, 1.0))
        next_report = 1.0
        locked_time = np.zeros(n)
        lock_dist = np.zeros(n)
        locked_any = np.zeros(n, bool)
        slide_time = np.zeros(n)
        util_num = util_den = 0.0
        while v > sc.stop_speed:
            if t > sc.max_time:
                raise InputError(f"the vehicle had not stopped after {sc.max_time:g} s (v = {v * 3.6:.1f} km/h)")
            wheel = omega * r
            decel = (w_prev - wheel) / period if times else np.zeros(n)
            m = Measurement(t, wheel.copy(), decel, v, sc.demand(t), applied.copy())
            cmd = ctl(m)
            if not isinstance(cmd, Command):
                raise InputError("a controller must return a Command")
            valves = np.asarray(cmd.valves, int)
            if valves.shape != (n,) or np.any((valves < 0) | (valves > 2)):
                raise InputError(f"a controller's valves must be {n} values of Valve (0 fill, 1 hold, 2 dump)")
            target = np.full(n, full_torque(t - sc.actuator.dead_time))
            scale = max(full_torque(t), 1e-9)
            if cmd.hold_creepage is not None:  # the ideal controller: a perfect actuator up to the demand
                hold = np.asarray(cmd.hold_creepage, float)
                applied = np.full(n, full_torque(t))
            else:
                hold = np.zeros(n)
                applied = sc.actuator.step(applied, target, valves, period, scale)
            # entry temperatures: the wheel's tread and the rail heated by the axles ahead
            rail = np.full(n, sc.ambient_temperature)
            if self.rail_heating and power_hist and v > 1.0:
                rail += self._rail_rise(power_hist, pos, v, t, period, width, length, beta)
            alpha = alpha0  # equal steels at nearly equal surface speeds (docs/model.md Eq. 6.2)
            T_entry = alpha * tread + (1 - alpha) * rail
            idx = np.array([self._index_at(x - d) for d in pos], np.int64)
            w_prev = wheel
            v_new, dist, dt, steps = integrate(
                v, omega, applied, T_entry, idx, hold, xs, vs, ts, mu_tab, tm_tab, period, r, J, N, M,
                res_a, res_b, res_c, res_grad, sc.max_creepage_step, sc.stop_speed, 0.5,
                out["xi"], out["mu"], out["F"], out["tq"], out["tmax"], out["P"], energy,
            )  # fmt: skip
            substeps += steps
            locked = (omega * r < 0.05 * v) & (v > 1.0)
            locked_time = np.where(locked, locked_time + dt, 0.0)
            locked_any |= locked_time >= 0.1
            lock_dist += np.where(locked, dist, 0.0)
            slide_time += np.where(out["xi"] > sc.slide_creepage, dt, 0.0)
            jv = min(max(int(np.searchsorted(vs, v)) - 1, 0), max(vs.size - 2, 0))
            fv = 0.0 if vs.size == 1 else min(max((v - vs[jv]) / (vs[jv + 1] - vs[jv]), 0.0), 1.0)
            pv = peaks[:, jv, :] * (1 - fv) + (peaks[:, min(jv + 1, vs.size - 1), :] * fv)
            pk = np.array([np.interp(T, ts, pv[i]) for i, T in zip(idx, T_entry)])
            util_num += float(np.sum(out["F"])) * dt
            util_den += float(np.sum(pk)) * N * dt
            times.append(t)
            speeds.append(v)
            positions.append(x)
            for key, val in (
                ("wheel_speed", wheel), ("creepage", out["xi"]), ("mu", out["mu"]), ("Fx", out["F"]),
                ("brake_torque_demand", target), ("brake_torque", out["tq"]), ("valve", valves),
                ("T_max", out["tmax"]), ("T_entry", T_entry), ("T_tread", tread), ("T_rail", rail),
            ):  # fmt: skip
                rec[key].append(np.array(val, float))
            power_hist.append((t, out["P"].copy(), v))
            # a locked wheel heats one spot, not its running band: the tread memory (a rotating wheel) takes no heat
            heat_acc += np.where(locked, 0.0, out["P"]) * dt
            t += dt
            x += dist
            v = v_new
            if self.thermal_memory and t >= next_thermal:
                for k in range(n):  # each of the axle's two wheels takes α of its contact's heat
                    memories[k].add(t, alpha * heat_acc[k] / 2 / sc.thermal_period)
                    tread[k] = memories[k].temperature(t)
                heat_acc[:] = 0.0
                next_thermal += sc.thermal_period
            if progress is not None and t >= next_report:
                progress(t, v)
                next_report += 1.0
            if dt < period * (1 - 1e-9) and v > sc.stop_speed:
                raise InputError("the integrator stopped early without reaching the stop speed")
        runtime = _time.perf_counter() - t_wall
        ke0 = 0.5 * M * sc.initial_speed**2 + n * 0.5 * J * (sc.initial_speed / r) ** 2
        ke1 = 0.5 * M * v**2 + 0.5 * J * float(np.sum(omega**2))
        work = float(np.sum(energy))
        # the last metre: from stop_speed to rest at the last deceleration (a few millimetres)
        last_dec = max((speeds[-1] - v) / max(t - times[-1], 1e-9), 1e-3) if times else 1.0
        tail = v * v / (2 * last_dec)
        s_stop = x + tail
        t_stop = t + v / last_dec
        summary = {
            "stopping_distance_m": s_stop,
            "stopping_time_s": t_stop,
            "mean_deceleration_mps2": sc.initial_speed / t_stop,
            "equivalent_deceleration_mps2": sc.initial_speed**2 / (2 * s_stop),
            "adhesion_utilisation": util_num / util_den if util_den > 0 else None,
            "locked_axles": [int(k) for k in np.flatnonzero(locked_any)],
            "lock_distance_m": lock_dist.tolist(),
            "slide_time_s": slide_time.tolist(),
            "energy_J": {"kinetic": ke0 - ke1, "brake": energy[0], "contact": energy[1], "resistance": energy[2]},
            "energy_balance_error": abs(ke0 - ke1 - work) / (ke0 - ke1),
            "runtime_s": runtime,
            "simulation_runtime_s": _time.perf_counter() - t_run,
            "substeps": int(substeps),
            "controller": type(ctl).__name__,
            "initial_speed_kmh": sc.initial_speed * 3.6,
            "demand_mps2": sc.demand.deceleration,
            "axles": n,
            "maps": [
                {k: mp.meta.get(k) for k in ("build_time_s", "cached", "max_error")} | {"parameters": str(name)}
                for mp, name in zip(maps, self.parameter_sets)
            ],
        }
        axles = {k: np.array(vv) for k, vv in rec.items()}
        return StopResult(np.array(times), np.array(speeds), np.array(positions), axles, summary, maps,
                          type(ctl).__name__)  # fmt: skip

    @staticmethod
    def _rail_rise(hist, pos, v, t, period, width, length, beta):
        """Rail surface temperature rise met by each axle from the heat of the axles ahead (docs/closed-loop.md
        §4): axle j laid (1 − α) of its wheel's power on the band ``width`` when it passed the point τ = (d_k −
        d_j)/v ago, a source of duration t_c = L/v on a semi-infinite body. [K]"""
        n = len(pos)
        rise = np.zeros(n)
        last = len(hist) - 1
        for k in range(1, n):
            for j in range(k):
                tau = (pos[k] - pos[j]) / v
                i = min(last, max(0, int(round((t - tau) / period))))
                tj, P, vj = hist[i]
                if vj <= 0.0:
                    continue
                tc = length / vj
                q = 0.5 * P[j] * 0.5 / (width * length)  # one wheel's power, the rail's half, on the patch
                rise[k] += 2.0 * q / (beta * math.sqrt(math.pi)) * (math.sqrt(tc + tau) - math.sqrt(tau))
        return rise
