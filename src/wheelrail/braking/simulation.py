"""The transient braking run: a thin orchestrator over normal contact, ECF and the thermal models.

``BrakingSimulation(scenario).run()`` returns a :class:`BrakingResult` holding an xarray Dataset (time series with
units in attributes; τ, T and elastic maps at the points A–E only, so memory does not grow with the number of
steps), the points and the stable/unstable segments.
"""

from __future__ import annotations

import json
import math
import time as _time
from dataclasses import dataclass, field

import numpy as np

from wheelrail._io import ensure_directory, write_atomic
from wheelrail.braking.kinematics import WheelThermalMemory, transient_displacement
from wheelrail.braking.phases import POINT_NAMES, classify_segments, find_points
from wheelrail.braking.scenario import BrakingScenario
from wheelrail.errors import InputError

__all__ = ["BrakingSimulation", "BrakingResult"]

_SERIES = {  # name: (unit, description)
    "speed": ("m/s", "vehicle speed v0"),
    "wheel_speed": ("m/s", "wheel circumferential speed vw = v0 (1 - creepage)"),
    "creepage": ("1", "longitudinal creepage (v0 - vw)/v0"),
    "mu": ("1", "adhesion coefficient Fx/N"),
    "force": ("N", "longitudinal creep force Fx"),
    "T_max": ("degC", "maximum surface temperature in the patch"),
    "tau_max": ("Pa", "maximum tangential stress"),
    "plastic_fraction": ("1", "area fraction of the patch in the plastic range"),
    "iterations": ("1", "largest number of fixed-point evaluations of a cell"),
    "n_unconverged": ("1", "cells whose temperature fixed point did not converge"),
    "converged": ("1", "1 if every cell converged"),
    "T_start": ("degC", "temperature of the surfaces entering the contact"),
    "T_wheel": ("degC", "slow tread temperature of the wheel (ambient without thermal memory)"),
    "dissipated_power": ("W", "frictional power turned into heat"),
}


@dataclass
class BrakingResult:
    """Result of a braking run: ``dataset`` (xarray), ``points``, ``segments``, ``runtime`` [s]."""

    scenario: BrakingScenario
    dataset: object
    points: dict
    segments: list
    runtime: float
    meta: dict = field(default_factory=dict)

    def point_table(self) -> list[dict]:
        """Table 1: τ_max, T_max, ξ, μ at A–E (present points only)."""
        ds = self.dataset
        rows = []
        for k in POINT_NAMES:
            i = self.points.get(k)
            if i is None:
                continue
            rows.append(
                {
                    "point": k,
                    "t_s": float(ds.time[i]),
                    "creepage": float(ds.creepage[i]),
                    "mu": float(ds.mu[i]),
                    "T_max_C": float(ds.T_max[i]),
                    "tau_max_MPa": float(ds.tau_max[i]) / 1e6,
                    "stable": self._stable_into(k),
                }
            )
        return rows

    def _stable_into(self, name):
        for s in self.segments:
            if s["to"] == name:
                return s["stable"]
        return None

    def summary(self) -> dict:
        """JSON-ready summary: points {A..E: {t_s, creepage, creepage_pct, mu, T_max_C, tau_max_MPa, stable}},
        missing points with reasons, segments, runtime_s, converged_fraction."""
        ds = self.dataset
        pts = {}
        for row in self.point_table():
            r = dict(row)
            name = r.pop("point")
            r["creepage_pct"] = r["creepage"] * 100
            pts[name] = r
        return {
            "scenario": self.meta.get("scenario", {}),
            "points": pts,
            "missing_points": self.points.get("missing", {}),
            "segments": [{k: s[k] for k in ("from", "to", "stable", "dmu")} for s in self.segments],
            "runtime_s": self.runtime,
            "steps": int(ds.sizes["time"]),
            "converged_fraction": float(np.mean(ds.converged.values)),
            "mu_max": float(ds.mu.max()),
            "T_max_C": float(ds.T_max.max()),
        }

    def save(self, directory, stem: str = "braking") -> dict:
        """Write ``<stem>.nc`` (netCDF), ``<stem>_timeseries.csv``, ``<stem>_summary.json`` and ``<stem>_table1``
        (.csv, .md) atomically (temporary name, then rename). Returns the paths."""
        d = ensure_directory(directory)
        paths = {}
        nc = d / f"{stem}.nc"
        write_atomic(nc, lambda p: self.dataset.to_netcdf(p, engine="scipy"))
        paths["netcdf"] = nc
        ts = d / f"{stem}_timeseries.csv"
        write_atomic(ts, self._write_csv)
        paths["csv"] = ts
        tab = self.point_table()
        t1c = d / f"{stem}_table1.csv"
        write_atomic(t1c, lambda p: _write_table_csv(p, tab))
        t1m = d / f"{stem}_table1.md"
        write_atomic(t1m, table_markdown(tab))
        sj = d / f"{stem}_summary.json"
        write_atomic(sj, json.dumps(self.summary(), indent=2))
        paths.update(table1_csv=t1c, table1_md=t1m, summary=sj)
        return paths

    def _write_csv(self, path):
        ds = self.dataset
        cols = ["time"] + list(_SERIES)
        units = ["s"] + [_SERIES[c][0] for c in _SERIES]
        with open(path, "w") as fh:
            fh.write(",".join(f"{c} [{u}]" for c, u in zip(cols, units)) + "\n")
            arrs = [ds[c].values for c in cols]
            for i in range(ds.sizes["time"]):
                fh.write(",".join(f"{a[i]:.8g}" for a in arrs) + "\n")


def _write_table_csv(path, rows):
    with open(path, "w") as fh:
        fh.write("point,t_s,creepage_pct,mu,T_max_C,tau_max_MPa,stable_phase_into_point\n")
        for r in rows:
            fh.write(
                f"{r['point']},{r['t_s']:.4f},{r['creepage'] * 100:.4f},{r['mu']:.5f},{r['T_max_C']:.2f},"
                f"{r['tau_max_MPa']:.2f},{r['stable']}\n"
            )


def table_markdown(rows) -> str:
    """Table 1 as Markdown."""
    out = [
        "| point | t [s] | ξ [%] | μ [-] | T_max [°C] | τ_max [MPa] | phase into it |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        phase = "stable" if r["stable"] else "unstable"
        out.append(
            f"| {r['point']} | {r['t_s']:.2f} | {r['creepage'] * 100:.2f} | {r['mu']:.4f} | "
            f"{r['T_max_C']:.1f} | {r['tau_max_MPa']:.1f} | {phase} |"
        )
    return "\n".join(out) + "\n"


class BrakingSimulation:
    """Run a :class:`BrakingScenario`.

    Examples
    --------
    >>> from wheelrail.braking import BrakingScenario, BrakingSimulation, SineProgramme
    >>> sc = BrakingScenario(programme=SineProgramme(0.02, 1.0), time_step=0.1, nx=30, ny=8)
    >>> res = BrakingSimulation(sc).run()
    >>> res.dataset.sizes["time"]
    11
    """

    def __init__(self, scenario: BrakingScenario):
        if not isinstance(scenario, BrakingScenario):
            raise InputError("BrakingSimulation needs a BrakingScenario")
        self.scenario = scenario

    def _setup(self):
        from wheelrail.normal import solve_contact
        from wheelrail.parameters import ParameterSet
        from wheelrail.tangential.ecf import ECFOptions

        sc = self.scenario
        contact = solve_contact(sc.wheel_load, sc.wheel, sc.rail, dy=sc.dy, method=sc.normal_method)
        ps = ParameterSet(sc.params, "ecf")
        opts = dict(ps.options)
        opts.update(sc.ecf_options)
        try:
            options = ECFOptions(**opts)
        except TypeError as exc:
            raise InputError(f"unknown ECF option: {exc}") from None
        grids = [p.grid(sc.nx, sc.ny) for p in contact.patches]
        return contact, ps, ps.law(), options, grids

    def run(self, progress=None) -> BrakingResult:
        """Run the time loop.

        Parameters
        ----------
        progress : callable, optional
            Called as ``progress(step, n_steps)``.
        """
        import xarray as xr

        from wheelrail.tangential.ecf import ecf
        from wheelrail.thermal.flash import heat_partition

        t_wall = _time.perf_counter()
        sc = self.scenario
        contact, ps, law, options, grids = self._setup()
        patches = contact.patches
        flex = [p.flexibilities.L1 for p in patches]
        times = sc.times
        n = len(times)
        v = sc.speed(times)
        xi = np.asarray(sc.programme(times), float)
        if np.any(xi < 0) or np.any(xi >= 1):
            raise InputError("the creepage programme leaves [0, 100) %")
        vw = v * (1 - xi)
        w = v - vw
        out = {k: np.zeros(n) for k in _SERIES}
        memory = None
        if sc.thermal_memory:
            memory = WheelThermalMemory(sc.ambient_temperature, contact.rolling_radius, contact.main.width)
        dists = [g.distance_from_leading_edge for g in grids]
        inputs = []
        for i in range(n):
            V = 0.5 * (v[i] + vw[i])
            T_w = memory.temperature(times[i]) if memory else sc.ambient_temperature
            alpha = float(heat_partition(vw[i], v[i]))
            T_start = alpha * T_w + (1 - alpha) * sc.ambient_temperature
            res = [
                self._evaluate(ecf, law, options, g, L, dist, times, w, i, V, v[i], vw[i], T_start)
                for g, L, dist in zip(grids, flex, dists)
            ]
            force = sum(r.force for r in res)
            load = sum(r.normal_load for r in res)
            power = sum(r.dissipated_power for r in res)
            out["speed"][i] = v[i]
            out["wheel_speed"][i] = vw[i]
            out["creepage"][i] = xi[i]
            out["force"][i] = force
            out["mu"][i] = force / load
            out["T_max"][i] = max(r.temperature_max for r in res)
            out["tau_max"][i] = max(r.tau_max for r in res)
            out["plastic_fraction"][i] = sum(r.plastic_fraction * r.normal_load for r in res) / load
            out["iterations"][i] = max(int(r.iterations.max()) for r in res)
            out["n_unconverged"][i] = sum(r.n_unconverged for r in res)
            out["converged"][i] = float(all(r.converged for r in res))
            out["T_start"][i] = T_start
            out["T_wheel"][i] = T_w
            out["dissipated_power"][i] = power
            inputs.append((V, T_start))
            if memory is not None and i + 1 < n:
                memory.add(times[i + 1], alpha * power)
            if progress is not None:
                progress(i + 1, n)
        points = find_points(out["creepage"], out["mu"])
        segments = classify_segments(points, times, out["mu"])
        ds = xr.Dataset(coords={"time": ("time", times, {"units": "s", "long_name": "time"})})
        for k, (unit, desc) in _SERIES.items():
            ds[k] = ("time", out[k], {"units": unit, "long_name": desc})
        # maps at the points, main patch only (re-evaluated: the run is deterministic given the inputs)
        g, L, dist = grids[0], flex[0], dists[0]
        names = [k for k in POINT_NAMES if points.get(k) is not None]
        ds = ds.assign_coords(strip=np.arange(g.shape[0]), cell=np.arange(g.shape[1]))
        ds["x"] = (("strip", "cell"), g.x, {"units": "m", "long_name": "rolling-direction coordinate"})
        ds["y"] = ("strip", g.y, {"units": "m", "long_name": "lateral coordinate in the contact plane"})
        ds["pressure"] = (("strip", "cell"), g.pressure, {"units": "Pa", "long_name": "normal pressure"})
        if names:
            maps = {"tau_map": [], "T_map": [], "elastic_map": []}
            for k in names:
                i = points[k]
                V, T_start = inputs[i]
                r = self._evaluate(ecf, law, options, g, L, dist, times, w, i, V, v[i], vw[i], T_start)
                maps["tau_map"].append(r.tau)
                maps["T_map"].append(r.temperature)
                maps["elastic_map"].append(r.elastic.astype(np.int8))
            ds = ds.assign_coords(point=names)
            ds["tau_map"] = (
                ("point", "strip", "cell"),
                np.array(maps["tau_map"]),
                {"units": "Pa", "long_name": "tangential stress at the points"},
            )
            ds["T_map"] = (
                ("point", "strip", "cell"),
                np.array(maps["T_map"]),
                {"units": "degC", "long_name": "temperature at the points"},
            )
            ds["elastic_map"] = (
                ("point", "strip", "cell"),
                np.array(maps["elastic_map"]),
                {"units": "1", "long_name": "1 where the third-body layer is elastic"},
            )
        runtime = _time.perf_counter() - t_wall
        meta = {
            "scenario": _describe(sc),
            "parameter_set": ps.name,
            "provenance": ps.provenance,
            "ecf_options": options.__dict__.copy(),
            "contact": contact.summary(),
        }
        ds.attrs.update(
            {
                "title": "wheelrail transient braking run",
                "scenario": json.dumps(meta["scenario"]),
                "parameter_set": ps.name,
                "parameter_status": ps.provenance.get("status", ""),
                "ecf_options": json.dumps(meta["ecf_options"]),
                "points_missing": json.dumps(points.get("missing", {})),
            }
        )
        return BrakingResult(scenario=sc, dataset=ds, points=points, segments=segments, runtime=runtime, meta=meta)

    @staticmethod
    def _evaluate(ecf, law, options, g, L, dist, times, w, i, V, v0, vw, T_start):
        transit = float(np.max(dist)) / V if V > 0 else math.inf
        dt = times[i] - times[i - 1] if i > 0 else math.inf
        if dt >= transit:
            u = None  # the steady passage, u = w s/V
        else:
            u = transient_displacement(dist, V, times[: i + 1], w[: i + 1])
        return ecf(g, L, law, v0, vw, T_start, displacement=u, options=options)


def _describe(sc: BrakingScenario) -> dict:
    return {
        "name": sc.name,
        "initial_speed_kmh": sc.initial_speed * 3.6,
        "deceleration_m_s2": sc.deceleration,
        "duration_s": sc.duration,
        "time_step_s": sc.time_step,
        "wheel_load_N": sc.wheel_load,
        "ambient_temperature_C": sc.ambient_temperature,
        "programme": sc.programme.describe(),
        "params": sc.params,
        "wheel": str(sc.wheel),
        "rail": str(sc.rail),
        "dy_mm": sc.dy * 1e3,
        "normal_method": sc.normal_method,
        "grid": [sc.nx, sc.ny],
        "thermal_memory": sc.thermal_memory,
    }
