"""The transient braking run: a thin loop over the normal contact, a tangential model and the thermal rules.

``BrakingSimulation(scenario, contact, model).run()`` returns a :class:`BrakingResult`: time series (numpy, and
an xarray Dataset built on first use with units in attributes; τ, T and elastic maps at the points A–E only, so
memory does not grow with the number of steps), the points and the stable/unstable segments.
"""

from __future__ import annotations

import json
import math
import time as _time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from wheelrail._io import ensure_directory, to_json, write_atomic, write_csv
from wheelrail.analysis.points import POINT_NAMES, classify_segments, find_points
from wheelrail.constants import warn_if_molten
from wheelrail.errors import InputError
from wheelrail.simulation.scenario import BrakingScenario
from wheelrail.simulation.setup import ContactSetup, ModelSetup
from wheelrail.tangential.ecf import prefer_threads
from wheelrail.tangential.kinematics import SlidingHistory
from wheelrail.tangential.result import combine
from wheelrail.tangential.state import RollingState
from wheelrail.thermal.flash import entry_temperature, heat_partition
from wheelrail.thermal.wheel_memory import WheelThermalMemory

__all__ = ["BrakingSimulation", "BrakingResult", "SERIES", "table_markdown"]

#: time series of a run: name -> (unit, description); names and units as in docs/glossary.md
SERIES = {
    "vehicle_speed": ("m/s", "vehicle speed v"),
    "wheel_speed": ("m/s", "wheel circumferential speed v_w = v (1 - creepage)"),
    "creepage": ("1", "longitudinal creepage (v - v_w)/v"),
    "mu": ("1", "adhesion coefficient Fx/N"),
    "Fx": ("N", "longitudinal creep force"),
    "T_max": ("degC", "maximum surface temperature in the patch"),
    "tau_max": ("Pa", "maximum tangential stress"),
    "slip_fraction": ("1", "area fraction of the patch outside the adhesion (elastic) range"),
    "iterations": ("1", "largest number of evaluations of a cell"),
    "n_unconverged": ("1", "cells whose temperature fixed point did not converge"),
    "converged": ("1", "1 if every cell converged"),
    "T_entry": ("degC", "temperature of the surfaces entering the contact"),
    "T_tread": ("degC", "slow tread temperature of the wheel (ambient without thermal memory)"),
    "dissipated_power": ("W", "frictional power turned into heat"),
}
_UNIT_TEXT = {"1": "1", "degC": "degC"}


@dataclass
class BrakingResult:
    """Result of a braking run.

    Attributes
    ----------
    scenario, contact, model : the set-ups of the run
    times : ndarray
        Step ends. [s]
    series : dict of ndarray
        The time series of :data:`SERIES` (SI).
    points : dict
        Indices of A–E (``None`` where absent) and ``"missing"``: reasons.
    segments : list of dict
        Stable/unstable segments between the points.
    runtime : float
        Wall time of :meth:`BrakingSimulation.run`. [s]
    maps : dict
        ``grid`` (x, y, pressure of the main patch) and τ, T, elastic maps at the points.
    meta : dict
        Set-ups, parameter provenance, options, contact summary.
    """

    scenario: BrakingScenario
    contact: ContactSetup
    model: ModelSetup
    times: np.ndarray
    series: dict
    points: dict
    segments: list
    runtime: float
    maps: dict = field(default_factory=dict, repr=False)
    meta: dict = field(default_factory=dict, repr=False)
    _dataset: Any = field(default=None, repr=False)

    @property
    def dataset(self):
        """The run as an xarray Dataset (built on first use; units in attributes)."""
        if self._dataset is None:
            self._dataset = self._build_dataset()
        return self._dataset

    def _build_dataset(self):
        import xarray as xr

        variables, attrs = self._variables()
        # one constructor call (adding the variables one by one aligns the growing dataset each time: ~10x slower)
        coords = {k: variables.pop(k) for k in ("time", "strip", "cell", "point") if k in variables}
        return xr.Dataset(variables, coords=coords, attrs=attrs)

    def _variables(self) -> tuple[dict, dict]:
        """The run's variables (name -> (dims, values, attributes); coordinates named as their dimension) and
        global attributes: what :attr:`dataset` holds and ``<stem>.nc`` is written from (:mod:`wheelrail._netcdf`,
        without importing xarray)."""
        data = {k: ("time", self.series[k], {"units": unit, "long_name": desc}) for k, (unit, desc) in SERIES.items()}
        g = self.maps["grid"]
        data["x"] = (("strip", "cell"), g["x"], {"units": "m", "long_name": "rolling-direction coordinate"})
        data["y"] = (("strip",), g["y"], {"units": "m", "long_name": "lateral coordinate in the contact plane"})
        data["pressure"] = (("strip", "cell"), g["pressure"], {"units": "Pa", "long_name": "normal pressure"})
        data["time"] = (("time",), self.times, {"units": "s", "long_name": "time"})
        data["strip"] = (("strip",), np.arange(g["x"].shape[0]), {})
        data["cell"] = (("cell",), np.arange(g["x"].shape[1]), {})
        names = self.maps.get("points", [])
        if names:
            data["point"] = (("point",), np.asarray(names, dtype=str), {})
            for key, unit, desc in (
                ("tau_map", "Pa", "tangential stress at the points"),
                ("T_map", "degC", "temperature at the points"),
                ("elastic_map", "1", "1 where the contact is in adhesion (third-body layer elastic)"),
            ):
                data[key] = (("point", "strip", "cell"), self.maps[key], {"units": unit, "long_name": desc})
        attrs = {
            "title": "wheelrail transient braking run",
            "setup": json.dumps(self.meta["setup"]),
            "parameter_set": self.meta["parameter_set"] or "",
            "parameter_status": self.meta["provenance"].get("status", ""),
            "model_options": json.dumps(self.meta["options"]),
            "points_missing": json.dumps(self.points.get("missing", {})),
        }
        return data, attrs

    def point_table(self) -> list[dict]:
        """Table 1: time, creepage, μ, T_max, τ_max at A–E (present points only)."""
        s = self.series
        rows = []
        for k in POINT_NAMES:
            i = self.points.get(k)
            if i is None:
                continue
            rows.append(
                {
                    "point": k,
                    "time_s": float(self.times[i]),
                    "creepage_pct": float(s["creepage"][i]) * 100,
                    "mu": float(s["mu"][i]),
                    "T_max_C": _finite_or_none(s["T_max"][i]),
                    "tau_max_MPa": _finite_or_none(s["tau_max"][i] / 1e6),
                    "stable": self._stable_into(k),
                }
            )
        return rows

    def _stable_into(self, name):
        for seg in self.segments:
            if seg["to"] == name:
                return seg["stable"]
        return None

    def summary(self) -> dict:
        """JSON-ready summary: points {A..E: {time_s, creepage_pct, mu, T_max_C, tau_max_MPa, stable}}, missing
        points with reasons, segments, runtime_s, steps, converged_fraction, mu_max, T_max_C."""
        pts = {}
        for row in self.point_table():
            r = dict(row)
            pts[r.pop("point")] = r
        s = self.series
        return {
            "setup": self.meta["setup"],
            "points": pts,
            "missing_points": self.points.get("missing", {}),
            "segments": [{k: seg[k] for k in ("from", "to", "stable", "dmu")} for seg in self.segments],
            "runtime_s": self.runtime,
            "steps": int(len(self.times)),
            "converged_fraction": float(np.mean(s["converged"])),
            "mu_max": float(np.max(s["mu"])),
            "T_max_C": _finite_or_none(np.max(s["T_max"])),
            "validity_notes": list(self.meta.get("validity_notes", [])),
        }

    def save(self, directory: str | Path, stem: str = "braking", figures: tuple[str, ...] = ()) -> dict:
        """Write the run: ``<stem>.nc`` (netCDF), ``<stem>_timeseries.csv``, ``<stem>_table1`` (.csv, .md), the
        figures and, last, ``<stem>_summary.json``: the summary marks the output complete, so a run whose figures
        fail (a full disk) leaves its data but no summary. Each file is written atomically (temporary name, then
        rename).

        Parameters
        ----------
        directory : str or Path
            Created if missing.
        stem : str
            The files' common name.
        figures : tuple of str
            Figure formats (png, pdf, …; none by default).

        Returns
        -------
        dict
            What was written -> its path.
        """
        from wheelrail import provenance as prov

        d = ensure_directory(directory)
        rec = self.provenance()
        paths = {"netcdf": d / f"{stem}.nc", "csv": d / f"{stem}_timeseries.csv"}
        from wheelrail._netcdf import write_netcdf

        variables, attrs = self._variables()  # written without xarray (a short command does not import it)
        attrs.update(prov.netcdf_attributes(rec, attrs["title"]))
        write_atomic(paths["netcdf"], lambda p: write_netcdf(p, variables, attrs))
        cols = [("time", "s", self.times)] + [(k, SERIES[k][0], self.series[k]) for k in SERIES]
        write_atomic(paths["csv"], lambda p: write_csv(p, cols, comment=prov.comment_lines(rec)))
        tab = self.point_table()
        paths["table1_csv"] = d / f"{stem}_table1.csv"
        write_atomic(paths["table1_csv"], lambda p: _write_table_csv(p, tab, prov.comment_lines(rec)))
        paths["table1_md"] = d / f"{stem}_table1.md"
        write_atomic(paths["table1_md"], table_markdown(tab) + _provenance_comment(rec))
        if figures:
            paths["figures"] = self.save_figures(d, tuple(figures))
        paths["summary"] = d / f"{stem}_summary.json"
        write_atomic(paths["summary"], to_json({**self.summary(), "provenance": rec}, indent=2))
        return paths

    def provenance(self) -> dict:
        """The record of where this run came from (:func:`wheelrail.provenance.record`): version, date, command,
        input files and the parameter set's provenance."""
        from wheelrail.provenance import record

        ps = {"name": self.meta.get("parameter_set"), **self.meta.get("provenance", {})}
        return record(parameter_set=ps, title="wheelrail transient braking run")

    def save_figures(self, directory: str | Path, formats: tuple[str, ...] = ("png",)) -> dict:
        """The standard figures of a run (the paper's Figs. 7–10).

        Parameters
        ----------
        directory : str or Path
        formats : tuple of str
            png, pdf, svg, …

        Returns
        -------
        dict
            Figure name -> list of paths.
        """
        from wheelrail.plotting import braking as fig

        d = ensure_directory(directory)
        return {
            "fig07_speed": fig.save(fig.fig_speed(self), d, "fig07_speed", formats),
            "fig08_adhesion": fig.save(fig.fig_adhesion(self), d, "fig08_adhesion", formats),
            "fig09_stress_maps": fig.save(fig.fig_maps(self, "tau_map"), d, "fig09_stress_maps", formats),
            "fig10_temperature_maps": fig.save(
                fig.fig_maps(self, "T_map", "Fig. 10"), d, "fig10_temperature_maps", formats
            ),
        }

    def plot(self, kind: str = "adhesion"):
        """A figure of the run.

        Parameters
        ----------
        kind : {"speed", "adhesion", "stress", "temperature"}
            The paper's Figs. 7, 8, 9 and 10.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from wheelrail.plotting import braking as fig

        makers = {
            "speed": lambda: fig.fig_speed(self),
            "adhesion": lambda: fig.fig_adhesion(self),
            "stress": lambda: fig.fig_maps(self, "tau_map"),
            "temperature": lambda: fig.fig_maps(self, "T_map", "Fig. 10"),
        }
        if kind not in makers:
            raise InputError(f"unknown figure {kind!r}; valid: {', '.join(makers)}")
        return makers[kind]()


def _finite_or_none(v):
    v = float(v)
    return v if math.isfinite(v) else None


def _provenance_comment(rec: dict) -> str:
    """The record as an HTML comment after a small Markdown table (invisible when rendered)."""
    return f"\n<!-- wheelrail {rec['version']}, {rec['created_utc']}: {rec['command']} -->\n"


def _write_table_csv(path, rows, comment=()):
    def num(v, fmt):
        return "" if v is None else format(v, fmt)

    with open(path, "w") as fh:
        for line in comment:
            fh.write(line + "\n")
        fh.write("point,time [s],creepage [%],mu [1],T_max [degC],tau_max [MPa],stable phase into point\n")
        for r in rows:
            fh.write(
                f"{r['point']},{r['time_s']:.4f},{r['creepage_pct']:.4f},{r['mu']:.5f},{num(r['T_max_C'], '.2f')},"
                f"{num(r['tau_max_MPa'], '.2f')},{r['stable']}\n"
            )


def table_markdown(rows: list[dict]) -> str:
    """Table 1 (the points A–E) as Markdown.

    Parameters
    ----------
    rows : list of dict
        :meth:`BrakingResult.point_table` rows.

    Returns
    -------
    str
    """
    out = [
        "| point | t [s] | ξ [%] | μ [-] | T_max [°C] | τ_max [MPa] | phase into it |",
        "|---|---|---|---|---|---|---|",
    ]

    def num(v, fmt):
        return "—" if v is None else format(v, fmt)

    for r in rows:
        phase = "stable" if r["stable"] else "unstable"
        out.append(
            f"| {r['point']} | {r['time_s']:.2f} | {r['creepage_pct']:.2f} | {r['mu']:.4f} | "
            f"{num(r['T_max_C'], '.1f')} | {num(r['tau_max_MPa'], '.1f')} | {phase} |"
        )
    return "\n".join(out) + "\n"


class BrakingSimulation:
    """Run a braking scenario on a contact set-up with a model set-up (each defaults to the paper's case).

    Parameters
    ----------
    scenario : BrakingScenario, optional
    contact : ContactSetup, optional
    model : ModelSetup, optional

    Examples
    --------
    >>> from wheelrail.simulation import BrakingScenario, BrakingSimulation, ModelSetup, SineProgramme
    >>> sc = BrakingScenario(programme=SineProgramme(0.02, 1.0), time_step=0.1)
    >>> res = BrakingSimulation(sc, model=ModelSetup(nx=30, ny=8)).run()
    >>> len(res.times), res.points["D"]
    (11, 5)
    """

    def __init__(
        self,
        scenario: BrakingScenario | None = None,
        contact: ContactSetup | None = None,
        model: ModelSetup | None = None,
    ):
        self.scenario = BrakingScenario() if scenario is None else scenario
        self.contact = ContactSetup() if contact is None else contact
        self.model = ModelSetup() if model is None else model
        for obj, typ in ((self.scenario, BrakingScenario), (self.contact, ContactSetup), (self.model, ModelSetup)):
            if not isinstance(obj, typ):
                raise InputError(f"BrakingSimulation needs a {typ.__name__}, got {type(obj).__name__}")

    def run(self, progress: Callable | None = None) -> BrakingResult:
        """Run the time loop.

        Parameters
        ----------
        progress : callable, optional
            Called as ``progress(step, n_steps)``.
        """
        t_wall = _time.perf_counter()
        sc, ms = self.scenario, self.model
        nc = self.contact.solve()
        model = ms.resolve()
        patches = nc.patches
        grids = [p.grid(ms.nx, ms.ny) for p in patches]
        flex = [p.flexibilities for p in patches]
        times = sc.times
        v = sc.vehicle_speed(times)
        xi = np.asarray(sc.programme(times), float)
        partition_mode = getattr(model.options, "heat_partition", "speed")
        memory = (
            WheelThermalMemory(sc.ambient_temperature, nc.rolling_radius, nc.main.width) if ms.thermal_memory else None
        )
        history = SlidingHistory()
        rec = _Recorder(len(times))
        if model.name == "ecf":  # a long run shares its strips among threads (loading numba pays off)
            prefer_threads(len(times) * sum(g.loaded.sum() for g in grids))
        # a warning when the run leaves the parameter set's stated range (the entry temperature: the ambient, or up
        # to the tread memory's, checked after the run)
        notes = model.validity_notes((float(v.min()) * 3.6, float(v.max()) * 3.6), sc.ambient_temperature)
        states, entries = [], []
        for i, t in enumerate(times):
            state = RollingState.from_creepage(v[i], xi[i])
            history.append(t, state.sliding_speed)
            T_tread = memory.temperature(t) if memory else sc.ambient_temperature
            alpha = float(heat_partition(state.wheel_speed, state.vehicle_speed, mode=partition_mode))
            T_entry = entry_temperature(T_tread, sc.ambient_temperature, alpha)
            res = [
                model.evaluate(
                    g,
                    fl,
                    state,
                    entry_temperature=T_entry,
                    displacement=history.displacement(g, state.rolling_speed) if model.is_transient else None,
                    water_temperature=sc.ambient_temperature,
                )
                for g, fl in zip(grids, flex)
            ]
            rec.record(i, state, res, T_entry, T_tread)
            states.append(state)
            entries.append(T_entry)
            if memory is not None and i + 1 < len(times):
                memory.add(times[i + 1], alpha * rec.series["dissipated_power"][i])
            if progress is not None:
                progress(i + 1, len(times))
        points = find_points(rec.series["creepage"], rec.series["mu"])
        warn_if_molten(rec.series["T_max"], "braking run")
        segments = classify_segments(points, times, rec.series["mu"])
        maps = self._maps(model, grids[0], flex[0], points, states, entries, history, sc.ambient_temperature)
        runtime = _time.perf_counter() - t_wall
        meta = {
            "setup": {"scenario": sc.describe(), "contact": self.contact.describe(), "model": ms.describe()},
            "parameter_set": model.parameter_set,
            "provenance": model.provenance,
            "validity_notes": notes,
            "options": model.options_dict(),
            "contact": nc.summary(),
        }
        return BrakingResult(sc, self.contact, ms, times, rec.series, points, segments, runtime, maps, meta)

    @staticmethod
    def _maps(model, g, fl, points, states, entries, history, water_temperature) -> dict:
        """Maps of the main patch at the points (re-evaluated: the run is deterministic given the inputs)."""
        names = [k for k in POINT_NAMES if points.get(k) is not None]
        out = {"grid": {"x": g.x, "y": g.y, "pressure": g.pressure}, "points": names}
        taus, temps, els = [], [], []
        for k in names:
            i = points[k]
            st = states[i]
            u = history.displacement(g, st.rolling_speed, upto=i) if model.is_transient else None
            r = model.evaluate(g, fl, st, entry_temperature=entries[i], displacement=u,
                               water_temperature=water_temperature)  # fmt: skip
            # a model that solves on its own grid (the exact theory's elements) has no map on the run's strip grid
            taus.append(_on_grid(r.tau_x, g.shape, np.nan))
            temps.append(_on_grid(r.temperature, g.shape, np.nan))
            els.append(_on_grid(r.elastic, g.shape, False).astype(np.int8))
        if names:
            out.update(tau_map=np.array(taus), T_map=np.array(temps), elastic_map=np.array(els))
        return out


def _on_grid(values, shape, fill):
    """``values`` where they lie on the run's grid (``shape``), else ``fill`` everywhere."""
    if values is None or np.shape(values) != tuple(shape):
        return np.full(shape, fill)
    return values


class _Recorder:
    """Collects one row of :data:`SERIES` per step from the results of every patch."""

    def __init__(self, n):
        self.series = {k: np.zeros(n) for k in SERIES}

    def record(self, i, state, results: Any, T_entry, T_tread):
        s, tot = self.series, combine(results)
        s["vehicle_speed"][i] = state.vehicle_speed
        s["wheel_speed"][i] = state.wheel_speed
        s["creepage"][i] = state.creepage
        s["Fx"][i] = tot.force_x
        s["mu"][i] = tot.mu
        s["T_max"][i] = tot.temperature_max
        s["tau_max"][i] = tot.tau_max
        s["slip_fraction"][i] = tot.slip_fraction
        s["iterations"][i] = tot.max_iterations
        s["n_unconverged"][i] = tot.n_unconverged
        s["converged"][i] = float(tot.converged)
        s["T_entry"][i] = T_entry
        s["T_tread"][i] = T_tread
        s["dissipated_power"][i] = tot.dissipated_power
