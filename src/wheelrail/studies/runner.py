"""Running a sweep: one braking run per case, serially or on Dask (a local cluster or any scheduler)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from wheelrail.errors import InputError, WheelRailError
from wheelrail.inputs import setup_from_fields, stop_from_fields
from wheelrail.studies.spec import SweepSpec, case_id
from wheelrail.studies.store import (
    case_state,
    metrics,
    open_sweep,
    prepare,
    write_dataset,
    write_failed,
    write_index,
    write_record,
)

__all__ = ["sweep", "run_case"]


def _to_netcdf_local(ds, path):
    """Write netCDF without xarray's distributed lock (each case file has a single writer; on a worker xarray
    would otherwise take a lock through the scheduler for every file)."""
    import dask

    with dask.config.set(scheduler="synchronous"):
        ds.to_netcdf(path, engine="scipy")


def run_case(fields: dict, out: str, kind: str = "braking") -> dict:
    """Run one case and store it (executed on a worker). Never raises for a failing case: the error is recorded."""
    cid = case_id(fields, kind)
    out = Path(out)
    t0 = time.perf_counter()
    try:
        if kind == "stop":
            from wheelrail.dynamics import StopSimulation

            f = {k: v for k, v in fields.items() if v is not None}
            res = StopSimulation(**stop_from_fields(f)).run()
        else:
            from wheelrail.simulation.braking import BrakingSimulation

            sc, ct, md = setup_from_fields({**fields, "name": cid})
            res = BrakingSimulation(sc, ct, md).run()
        t_store = time.perf_counter()
        summ = res.summary()
        for k in ("runtime_s", "simulation_runtime_s", "maps"):
            summ.pop(k, None)
        record = {
            "case": cid,
            "status": "done",
            "kind": kind,
            "fields": fields,
            "metrics": metrics(summ, kind),
            "summary": summ,
            "meta": {"runtime_s": time.perf_counter() - t0},
        }
        write_dataset(out, cid, lambda tmp: _to_netcdf_local(res.dataset, tmp))
        record["meta"]["store_s"] = time.perf_counter() - t_store  # the result store's share (netCDF + JSON)
        write_record(out, cid, record)
    except Exception as exc:  # a failing case is recorded and does not stop the others
        msg = str(exc).replace("\n", " ") if isinstance(exc, WheelRailError) else f"{type(exc).__name__}: {exc}"
        record = {
            "case": cid,
            "status": "failed",
            "fields": fields,
            "error": msg,
            "meta": {"runtime_s": time.perf_counter() - t0},
        }
        write_failed(out, cid, record)
    return record


def sweep(
    spec: Any,
    out: str | Path,
    workers: int = 2,
    scheduler: str | None = None,
    progress: Callable | None = None,
    retry_failed: bool = False,
):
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
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 0:
        raise InputError(f"workers={workers!r}: must be a whole number ≥ 0 (0 runs without Dask)")
    out = Path(out)
    prepare(out, spec)
    cases = spec.cases()
    kind = spec.kind
    done, failed, pending = case_state(out, cases, kind)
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
        rate = (n_done + n_failed - started) / el if el > 0 else 0.0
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

    if pending and workers == 0 and scheduler is None:
        report()
        for f in pending:
            rec = run_case(f, str(out), kind)
            n_done += rec["status"] == "done"
            n_failed += rec["status"] == "failed"
            report()
    elif pending:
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
                client.submit(run_case, f, str(out.resolve()), kind, key=f"wheelrail-{case_id(f, kind)}", pure=False)
                for f in pending
            ]
            for fut in as_completed(futs):
                try:
                    rec = fut.result()
                except Exception as exc:  # worker died, etc.: record and go on
                    f = pending[futs.index(fut)]
                    rec = {
                        "case": case_id(f, kind),
                        "status": "failed",
                        "fields": f,
                        "error": f"{type(exc).__name__}: {exc}",
                        "meta": {"runtime_s": None},
                    }
                    write_failed(out, case_id(f, kind), rec)
                n_done += rec["status"] == "done"
                n_failed += rec["status"] == "failed"
                report(dash)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    write_index(out)
    return open_sweep(out)
