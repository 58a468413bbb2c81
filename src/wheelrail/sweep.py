"""Parameter studies: many braking runs on Dask, with a resumable, crash-safe result store.

A SPEC (TOML) names a base scenario and the fields to vary::

    name = "speeds-and-limits"
    [base]
    duration_s = 2.0
    time_step_s = 0.05
    [vary]                       # Cartesian product
    speed_kmh = [200, 300, 400]
    max_creepage_pct = [2, 15, 30]
    [zip]                        # lists of equal length, taken together, then crossed with [vary]
    params = ["wet", "wet-isothermal"]
    thermal_memory = [false, true]

Each case is one task. Its results go to ``cases/<id>.nc`` (netCDF, written under a temporary name and renamed)
and then ``cases/<id>.json`` (scenario fields, summary metrics; written the same way). A case counts as finished
only when its JSON exists, and the JSON is written after the netCDF is in place, so a run killed at any moment
(even by SIGKILL) never leaves a partial file that looks finished; re-running the same command skips the
finished cases. A case that raises is recorded as failed (``cases/<id>.failed.json`` with the error) and the
others go on. ``index.csv`` lists every finished case with its fields and metrics. Results are bit-for-bit
deterministic for the same spec (runtimes are kept apart, in the JSON's ``meta``).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import sys
import time
import tomllib
from pathlib import Path

from wheelrail._io import ensure_directory, read_text, write_atomic
from wheelrail.errors import InputError, WheelRailError

__all__ = ["SweepSpec", "sweep", "open_sweep", "sweep_status", "run_case", "FIELDS", "plot_sweep"]

#: sweepable fields: name -> (type, unit, description)
FIELDS = {
    "speed_kmh": (float, "km/h", "initial speed"),
    "max_creepage_pct": (float, "%", "maximum creepage of the programme"),
    "programme": (str, "", "sine, cosine or eq23"),
    "limit_pct": (float, "%", "cap of the eq23 programme (0: none)"),
    "params": (str, "", "ECF parameter set"),
    "duration_s": (float, "s", "programme duration"),
    "time_step_s": (float, "s", "time step"),
    "deceleration_m_s2": (float, "m/s^2", "train deceleration"),
    "axle_load_t": (float, "t", "axle load (wheel load = m g / 2)"),
    "ambient_C": (float, "degC", "ambient temperature"),
    "dy_mm": (float, "mm", "lateral shift"),
    "normal_method": (str, "", "kp, kpec or hertz"),
    "nx": (int, "", "cells per strip"),
    "ny": (int, "", "strips"),
    "thermal_memory": (bool, "", "wheel thermal memory"),
}
DEFAULTS = {
    "speed_kmh": 300.0,
    "max_creepage_pct": 30.0,
    "programme": "sine",
    "limit_pct": 0.0,
    "params": "wet",
    "duration_s": 10.0,
    "time_step_s": 0.01,
    "deceleration_m_s2": 0.75,
    "axle_load_t": 14.0,
    "ambient_C": 25.0,
    "dy_mm": 0.0,
    "normal_method": "kp",
    "nx": 100,
    "ny": 25,
    "thermal_memory": False,
}
METRICS = ("mu_max", "T_max_C", "converged_fraction") + tuple(
    f"{q}_{p}" for p in "ABCDE" for q in ("mu", "creepage_pct", "T_max_C")
)


def _coerce(name, value, where):
    typ = FIELDS[name][0]
    if typ is bool:
        if not isinstance(value, bool):
            raise InputError(f"{where}: {name} must be true or false, got {value!r}")
        return value
    if typ is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise InputError(f"{where}: {name} must be a whole number, got {value!r}")
        return value
    if typ is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise InputError(f"{where}: {name} must be a finite number [{FIELDS[name][1]}], got {value!r}")
        return float(value)
    if not isinstance(value, str):
        raise InputError(f"{where}: {name} must be a string, got {value!r}")
    return value


class SweepSpec:
    """A parsed sweep specification (see the module docstring)."""

    def __init__(self, data: dict, source: str = "spec"):
        self.source = source
        known = {"name", "base", "vary", "zip"}
        extra = set(data) - known
        if extra:
            raise InputError(
                f"{source}: unknown section(s) {', '.join(sorted(extra))}; valid: {', '.join(sorted(known))}"
            )
        self.name = str(data.get("name", "sweep"))
        self.base = dict(DEFAULTS)
        for section in ("base", "vary", "zip"):
            sec = data.get(section, {})
            if not isinstance(sec, dict):
                raise InputError(f"{source}: [{section}] must be a table")
            for k in sec:
                if k not in FIELDS:
                    raise InputError(f"{source}: unknown field {k!r} in [{section}]; valid: {', '.join(FIELDS)}")
        for k, v in data.get("base", {}).items():
            self.base[k] = _coerce(k, v, f"{source} [base]")
        self.vary = {}
        for k, v in data.get("vary", {}).items():
            if not isinstance(v, list) or not v:
                raise InputError(f"{source}: [vary] {k} must be a non-empty list")
            self.vary[k] = [_coerce(k, x, f"{source} [vary]") for x in v]
        self.zipped = {}
        lengths = set()
        for k, v in data.get("zip", {}).items():
            if not isinstance(v, list) or not v:
                raise InputError(f"{source}: [zip] {k} must be a non-empty list")
            self.zipped[k] = [_coerce(k, x, f"{source} [zip]") for x in v]
            lengths.add(len(v))
        if len(lengths) > 1:
            raise InputError(f"{source}: the [zip] lists must have equal lengths, got {sorted(lengths)}")
        both = set(self.vary) & set(self.zipped)
        if both:
            raise InputError(f"{source}: field(s) {', '.join(both)} appear in both [vary] and [zip]")

    @classmethod
    def load(cls, path) -> SweepSpec:
        path = Path(path)
        text = read_text(path, "sweep spec")
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"{path}: not valid TOML ({exc})") from None
        return cls(data, str(path))

    def cases(self) -> list[dict]:
        """Every case as a complete field dict, in a deterministic order."""
        keys = list(self.vary)
        zkeys = list(self.zipped)
        zrows = list(zip(*[self.zipped[k] for k in zkeys])) if zkeys else [()]
        out = []
        for combo in itertools.product(*[self.vary[k] for k in keys]) if keys else [()]:
            for zr in zrows:
                f = dict(self.base)
                f.update(zip(keys, combo))
                f.update(zip(zkeys, zr))
                out.append(f)
        return out

    def to_dict(self) -> dict:
        return {"name": self.name, "base": self.base, "vary": self.vary, "zip": self.zipped}


def case_id(fields: dict) -> str:
    """Stable identifier of a case: a hash of its canonical field values."""
    canon = json.dumps({k: fields[k] for k in sorted(fields)}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha1(canon.encode()).hexdigest()[:12]


def scenario_from_fields(f: dict):
    """BrakingScenario of a case (CLI units converted to SI)."""
    from wheelrail.braking import BrakingScenario, programme_from_name
    from wheelrail.units import axle_load_to_wheel_load

    limit = f["limit_pct"] / 100 if f["limit_pct"] else None
    prog = programme_from_name(f["programme"], f["max_creepage_pct"] / 100, f["duration_s"], limit=limit)
    return BrakingScenario(
        initial_speed=f["speed_kmh"] / 3.6,
        deceleration=f["deceleration_m_s2"],
        wheel_load=axle_load_to_wheel_load(f["axle_load_t"]),
        ambient_temperature=f["ambient_C"],
        programme=prog,
        time_step=f["time_step_s"],
        params=f["params"],
        dy=f["dy_mm"] * 1e-3,
        normal_method=f["normal_method"],
        nx=f["nx"],
        ny=f["ny"],
        thermal_memory=f["thermal_memory"],
        name=case_id(f),
    )


def _metrics(summary: dict) -> dict:
    m = {
        "mu_max": summary["mu_max"],
        "T_max_C": summary["T_max_C"],
        "converged_fraction": summary["converged_fraction"],
    }
    for p in "ABCDE":
        pt = summary["points"].get(p)
        for q in ("mu", "creepage_pct", "T_max_C"):
            m[f"{q}_{p}"] = None if pt is None else pt[q]
    return m


def _to_netcdf_local(ds, path):
    """Write netCDF without xarray's distributed lock (each case file has a single writer; on a worker xarray
    would otherwise take a lock through the scheduler for every file)."""
    try:
        import dask
    except ImportError:  # pragma: no cover - distributed is a dependency
        ds.to_netcdf(path, engine="scipy")
        return
    with dask.config.set(scheduler="synchronous"):
        ds.to_netcdf(path, engine="scipy")


def run_case(fields: dict, out: str) -> dict:
    """Run one case and store it (executed on a worker). Never raises for a failing case: the error is recorded."""
    from wheelrail.braking import BrakingSimulation

    cid = case_id(fields)
    cases = Path(out) / "cases"
    t0 = time.perf_counter()
    try:
        res = BrakingSimulation(scenario_from_fields(fields)).run()
        t_store = time.perf_counter()
        write_atomic(cases / f"{cid}.nc", lambda tmp: _to_netcdf_local(res.dataset, tmp))
        summ = res.summary()
        summ.pop("runtime_s", None)
        record = {
            "case": cid,
            "status": "done",
            "fields": fields,
            "metrics": _metrics(summ),
            "summary": summ,
            "meta": {"runtime_s": time.perf_counter() - t0},
        }
        (cases / f"{cid}.failed.json").unlink(missing_ok=True)
        record["meta"]["store_s"] = time.perf_counter() - t_store  # the result store's share (netCDF + JSON)
        write_atomic(cases / f"{cid}.json", json.dumps(record, indent=1, sort_keys=True))
    except Exception as exc:  # a failing case is recorded and does not stop the others
        msg = str(exc).replace("\n", " ") if isinstance(exc, WheelRailError) else f"{type(exc).__name__}: {exc}"
        record = {
            "case": cid,
            "status": "failed",
            "fields": fields,
            "error": msg,
            "meta": {"runtime_s": time.perf_counter() - t0},
        }
        write_atomic(cases / f"{cid}.failed.json", json.dumps(record, indent=1, sort_keys=True))
    return record


def _prepare(out: Path, spec: SweepSpec):
    ensure_directory(out / "cases")
    spec_file = out / "spec.json"
    text = json.dumps(spec.to_dict(), indent=1, sort_keys=True)
    if spec_file.exists() and spec_file.read_text() != text:
        raise InputError(f"{out} holds the results of a different sweep spec; use another --out directory")
    write_atomic(spec_file, text)


def _state(out: Path, cases: list[dict]):
    done, failed, pending = [], [], []
    d = out / "cases"
    for f in cases:
        cid = case_id(f)
        if (d / f"{cid}.json").exists():
            done.append(f)
        elif (d / f"{cid}.failed.json").exists():
            failed.append(f)
        else:
            pending.append(f)
    return done, failed, pending


def sweep_status(out) -> dict:
    """Counts and lists of done, failed and pending cases of a sweep directory."""
    out = Path(out)
    spec_file = out / "spec.json"
    if not spec_file.exists():
        raise InputError(f"{out} is not a sweep directory (no spec.json)")
    spec = SweepSpec(json.loads(spec_file.read_text()), str(spec_file))
    done, failed, pending = _state(out, spec.cases())
    errors = {}
    for f in failed:
        rec = json.loads((out / "cases" / f"{case_id(f)}.failed.json").read_text())
        errors[case_id(f)] = rec.get("error", "")
    return {
        "name": spec.name,
        "total": len(done) + len(failed) + len(pending),
        "done": len(done),
        "failed": len(failed),
        "pending": len(pending),
        "errors": errors,
    }


def _write_index(out: Path):
    rows = []
    for p in sorted((out / "cases").glob("*.json")):
        if p.name.endswith(".failed.json") or p.name.startswith("."):
            continue
        rec = json.loads(p.read_text())
        rows.append(rec)
    cols = ["case"] + list(FIELDS) + list(METRICS) + ["runtime_s"]
    lines = [",".join(cols)]
    for r in sorted(rows, key=lambda r: r["case"]):
        vals = [r["case"]] + [r["fields"][k] for k in FIELDS] + [r["metrics"][m] for m in METRICS]
        vals.append(r["meta"]["runtime_s"])
        lines.append(",".join("" if v is None else str(v) for v in vals))
    write_atomic(out / "index.csv", "\n".join(lines) + "\n")


def sweep(spec, out, workers: int = 2, scheduler: str | None = None, progress=None, retry_failed: bool = False):
    """Run (or resume) a sweep and return its results as an xarray Dataset with a ``case`` dimension.

    Parameters
    ----------
    spec : SweepSpec, dict or path
    out : str or Path
        Result directory; finished cases found there are skipped.
    workers : int
        Local Dask worker processes (a ``LocalCluster``); 0 runs the cases in this process without Dask. [-]
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:port``), instead of a local cluster.
    progress : callable, optional
        ``progress(info)`` with keys done, failed, total, rate [1/s], eta [s], dashboard.
    retry_failed : bool
        Run cases recorded as failed again.
    """
    if not isinstance(spec, SweepSpec):
        spec = SweepSpec.load(spec) if isinstance(spec, (str, Path)) else SweepSpec(spec)
    out = Path(out)
    _prepare(out, spec)
    cases = spec.cases()
    done, failed, pending = _state(out, cases)
    if retry_failed:
        pending += failed
        failed = []
    n_total, n_done, n_failed = len(cases), len(done), len(failed)
    t0 = time.perf_counter()
    started = n_done + n_failed

    def report(dashboard=None):
        if progress is None:
            return
        el = time.perf_counter() - t0
        finished_now = n_done + n_failed - started
        rate = finished_now / el if el > 0 else 0.0
        left = n_total - n_done - n_failed
        progress(
            {
                "done": n_done,
                "failed": n_failed,
                "total": n_total,
                "rate": rate,
                "eta": left / rate if rate > 0 else math.inf,
                "dashboard": dashboard,
            }
        )

    if pending:
        if workers == 0 and scheduler is None:
            report()
            for f in pending:
                rec = run_case(f, str(out))
                n_done += rec["status"] == "done"
                n_failed += rec["status"] == "failed"
                report()
        else:
            from distributed import Client, LocalCluster, as_completed

            cluster = None
            try:
                if scheduler:
                    client = Client(scheduler, timeout=20)
                else:
                    cluster = LocalCluster(
                        n_workers=workers,
                        threads_per_worker=1,
                        processes=True,
                        dashboard_address="127.0.0.1:0",
                        host="127.0.0.1",
                    )
                    client = Client(cluster)
            except OSError as exc:
                raise InputError(f"cannot reach the Dask scheduler {scheduler or ''}: {exc}") from None
            try:
                dash = client.dashboard_link
                report(dash)
                futs = [
                    client.submit(run_case, f, str(out.resolve()), key=f"wheelrail-{case_id(f)}", pure=False)
                    for f in pending
                ]
                for fut in as_completed(futs):
                    try:
                        rec = fut.result()
                    except Exception as exc:  # worker died, etc.: record and go on
                        f = pending[futs.index(fut)]
                        rec = {
                            "case": case_id(f),
                            "status": "failed",
                            "fields": f,
                            "error": f"{type(exc).__name__}: {exc}",
                            "meta": {"runtime_s": None},
                        }
                        write_atomic(out / "cases" / f"{case_id(f)}.failed.json", json.dumps(rec, indent=1))
                    n_done += rec["status"] == "done"
                    n_failed += rec["status"] == "failed"
                    report(dash)
            finally:
                client.close()
                if cluster is not None:
                    cluster.close()
    _write_index(out)
    return open_sweep(out)


def open_sweep(out):
    """The finished cases of a sweep directory as an xarray Dataset (dimension ``case``)."""
    import numpy as np
    import xarray as xr

    out = Path(out)
    if not (out / "cases").is_dir():
        raise InputError(f"{out} is not a sweep directory")
    recs = []
    for p in sorted((out / "cases").glob("*.json")):
        if p.name.endswith(".failed.json") or p.name.startswith("."):
            continue
        recs.append(json.loads(p.read_text()))
    recs.sort(key=lambda r: r["case"])
    ds = xr.Dataset(coords={"case": [r["case"] for r in recs]})
    for k, (typ, unit, desc) in FIELDS.items():
        vals = [r["fields"][k] for r in recs]
        ds = ds.assign_coords({k: ("case", np.array(vals, dtype=object if typ is str else None))})
        ds[k].attrs.update(units=unit, long_name=desc)
    for m in METRICS:
        vals = [np.nan if r["metrics"][m] is None else r["metrics"][m] for r in recs]
        ds[m] = ("case", np.array(vals, float))
    ds.attrs["status"] = json.dumps(sweep_status(out)) if (out / "spec.json").exists() else ""
    return ds


def plot_sweep(ds, metric: str = "mu_max", x: str = "speed_kmh", y: str = "max_creepage_pct", path=None):
    """A metric over two swept fields (a coloured grid where complete, else a scatter)."""
    import numpy as np

    from wheelrail.plotting.contact import _mpl

    if metric not in ds or x not in ds.coords or y not in ds.coords:
        raise InputError(f"plot_sweep: unknown metric or field ({metric}, {x}, {y})")
    plt = _mpl()
    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    xs, ys, vs = ds[x].values.astype(float), ds[y].values.astype(float), ds[metric].values
    ux, uy = np.unique(xs), np.unique(ys)
    grid = np.full((len(uy), len(ux)), np.nan)
    for xv, yv, v in zip(xs, ys, vs):
        grid[np.searchsorted(uy, yv), np.searchsorted(ux, xv)] = v
    if np.all(np.isfinite(grid)) and len(ux) > 1 and len(uy) > 1:
        pc = ax.pcolormesh(np.arange(len(ux)), np.arange(len(uy)), grid, shading="nearest", cmap="viridis")
        for i in range(len(uy)):
            for j in range(len(ux)):
                ax.text(j, i, f"{grid[i, j]:.3f}", ha="center", va="center", fontsize=8, color="w")
        ax.set_xticks(np.arange(len(ux)), [f"{v:g}" for v in ux])
        ax.set_yticks(np.arange(len(uy)), [f"{v:g}" for v in uy])
    else:
        pc = ax.scatter(xs, ys, c=vs, cmap="viridis")
    fig.colorbar(pc, ax=ax, label=metric)
    ax.set_xlabel(f"{x} [{ds[x].attrs.get('units', '')}]")
    ax.set_ylabel(f"{y} [{ds[y].attrs.get('units', '')}]")
    ax.set_title(f"{metric} over {x} × {y} ({ds.sizes['case']} cases)")
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


def print_progress(info, stream=None):
    """Progress line: cases done/failed, rate, ETA and the dashboard address (on a terminal it is redrawn in
    place; otherwise a line is written at every tenth of the cases)."""
    stream = stream or sys.stderr
    eta = "?" if not math.isfinite(info["eta"]) else f"{info['eta']:.0f} s"
    dash = f"  dashboard {info['dashboard']}" if info.get("dashboard") else ""
    line = f"cases done {info['done']}/{info['total']}, failed {info['failed']}, {info['rate']:.2f}/s, ETA {eta}{dash}"
    finished = info["done"] + info["failed"]
    if stream.isatty():
        stream.write("\r" + line + "   ")
        if finished == info["total"]:
            stream.write("\n")
    else:
        step = max(1, info["total"] // 10)
        if finished % step == 0 or finished == info["total"]:
            stream.write(line + "\n")
    stream.flush()
