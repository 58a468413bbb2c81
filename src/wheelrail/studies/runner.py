"""Running a sweep: one braking run per case, serially or on Dask (a local cluster or any scheduler)."""

from __future__ import annotations

import math
import os
import re
import signal
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from wheelrail._io import ensure_directory
from wheelrail.errors import InputError, WheelRailError
from wheelrail.inputs import setup_from_fields, stop_from_fields
from wheelrail.studies.spec import SweepSpec, case_id
from wheelrail.studies.store import (
    adopt_record,
    case_state,
    metrics,
    open_sweep,
    prepare,
    store_lock,
    stored_stats,
    verified_record,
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

    from wheelrail.provenance import CF_CONVENTIONS

    ds = ds.copy()  # the case's file: the same bytes for the same case (no date, no command: those are the store's)
    note = "one case of a wheelrail sweep; the store's provenance.json names each run's command"
    ds.attrs.update({"Conventions": CF_CONVENTIONS, "source": f"wheelrail {_version()}", "comment": note})
    with dask.config.set(scheduler="synchronous"):
        ds.to_netcdf(path, engine="scipy")


def _version() -> str:
    from wheelrail import __version__

    return __version__


#: the key of a returned record that carries its stored files' stats (not part of the stored record)
STORED_KEY = "_stored_stats"


def run_case(fields: dict, out: str, kind: str = "braking", cid: str | None = None) -> dict:
    """Run one case and store it (executed on a worker). Never raises for a failing case: the error is recorded.

    Parameters
    ----------
    fields : dict
        The case's fields, in their units.
    out : str
        The sweep's directory.
    kind : {"braking", "stop"}
    cid : str, optional
        The case's identity as the submitting process computed it (it hashes the input files' content); default:
        computed here.

    Returns
    -------
    dict
        The case's record (``status`` ``done`` or ``failed``, its metrics or error, its timings).
    """
    cid = cid or case_id(fields, kind)
    out = Path(out)
    t0 = time.perf_counter()
    try:
        if kind == "stop":
            from wheelrail.dynamics import StopSimulation

            res = StopSimulation(**stop_from_fields(fields)).run()  # (None fields: not set, check_fields)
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
            "meta": {"runtime_s": time.perf_counter() - t0, "wheelrail_version": _version()},
        }
        write_dataset(out, cid, lambda tmp: _to_netcdf_local(res.dataset, tmp))
        record["meta"]["store_s"] = time.perf_counter() - t_store  # the result store's share (netCDF + JSON)
        record = write_record(out, cid, record)
        # the files' stats as written, so that the client can take the case as verified without reading it back
        record = {**record, STORED_KEY: stored_stats(out, cid, record)}
    except Exception as exc:  # a failing case is recorded and does not stop the others
        msg = str(exc).replace("\n", " ") if isinstance(exc, WheelRailError) else f"{type(exc).__name__}: {exc}"
        record = {
            "case": cid,
            "status": "failed",
            "fields": fields,
            "error": msg,
            "meta": {"runtime_s": time.perf_counter() - t0, "wheelrail_version": _version()},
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
    check_workers(workers)
    if scheduler is not None:
        check_scheduler(scheduler)
    out = Path(out)
    ensure_directory(out)
    with store_lock(out):
        prepare(out, spec)
        return _run(spec, out, workers, scheduler, progress, retry_failed)


def _run(spec, out, workers, scheduler, progress, retry_failed):
    cases = spec.cases()
    kind = spec.kind
    ids = {id(f): case_id(f, kind) for f in cases}
    done, failed, pending, _ = case_state(out, cases, kind, [ids[id(f)] for f in cases])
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
            rec = run_case(f, str(out), kind, ids[id(f)])
            n_done += rec["status"] == "done"
            n_failed += rec["status"] == "failed"
            report()
    elif pending:
        from distributed import Client

        cluster = None
        if scheduler:
            client = _connect(scheduler)
        else:
            n = min(workers, len(pending))  # never more processes than cases to run
            cores = os.cpu_count() or 1
            if n > cores:
                import warnings

                from wheelrail.errors import WheelRailWarning

                warnings.warn(
                    f"{n} workers on {cores} cores: each runs one case at a time, so more than {cores} only adds "
                    "memory (a Python process each) and start-up time",
                    WheelRailWarning,
                    stacklevel=2,
                )
            cluster = _local_cluster(n)
            client = Client(cluster)
        try:
            dash = client.dashboard_link
            report(dash)
            n_slots = n if cluster is not None else max(1, len(client.scheduler_info().get("workers", {})) or 2)
            for rec in _run_batched(client, pending, ids, out, kind, n_slots):
                n_done += rec["status"] == "done"
                n_failed += rec["status"] == "failed"
                if rec["status"] == "done":
                    # take the case as verified now (its files are those the worker wrote and checked, if their
                    # stats agree; else read it back), so that the index and the dataset at the end find every
                    # case verified (else ~1 ms a case after the last one, on this process alone)
                    stored = {k: v for k, v in rec.items() if k != STORED_KEY}
                    if not adopt_record(out, rec["case"], stored, rec.get(STORED_KEY)):
                        verified_record(out, rec["case"])
                report(dash)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    write_index(out)
    return open_sweep(out, (spec, [ids[id(f)] for f in cases]))


def run_cases(batch: list, out: str, kind: str = "braking") -> list:
    """Run a batch of cases one after the other on a worker, each stored as it finishes (:func:`run_case`);
    ``batch`` is a list of (fields, case id). Returns their records.

    The workers share the machine's cores already, so the ECF kernel runs on one thread here
    (:func:`wheelrail.tangential.ecf.one_thread`, for the calling thread: the compiled-ahead kernel, and a worker
    never loads numba for threads; not through NUMBA_NUM_THREADS, which numba refuses to see change once its
    threads run).
    """
    from wheelrail.tangential.ecf import one_thread

    one_thread()
    return [run_case(f, out, kind, cid) for f, cid in batch]


#: a task runs for about this long: short cases are batched into it, so that Dask's per-task cost (a few tens of
#: ms on a small machine, where the scheduler and client share the cores) stays a few per cent [s]
TARGET_TASK_S = 0.5
#: tasks kept in flight per worker (one running, one waiting): the workers never idle between tasks
IN_FLIGHT_PER_WORKER = 2


def batch_size(case_times, remaining: int, workers: int, target: float = TARGET_TASK_S) -> int:
    """How many cases the next task gets: enough to run for ``target`` seconds at the median measured case time,
    but never so many that fewer than :data:`IN_FLIGHT_PER_WORKER` tasks per worker remain (load balance at the
    end). [-]"""
    times = [t for t in case_times if t is not None and t > 0]
    if not times or remaining <= 0:
        return 1
    per_case = sorted(times)[len(times) // 2]
    want = max(1, int(target / per_case))
    cap = max(1, math.ceil(remaining / (IN_FLIGHT_PER_WORKER * max(1, workers))))
    return min(want, cap, remaining)


def _run_batched(client, pending, ids, out, kind, workers):
    """Submit the pending cases in adaptive batches (one case per task until case times are measured, then
    :func:`batch_size`), keeping :data:`IN_FLIGHT_PER_WORKER` tasks per worker in flight; yield each record. A
    task whose worker dies records its unfinished cases as failed."""
    from distributed import as_completed

    queue = list(pending)
    inflight = {}
    times = []

    def submit(nb):
        batch = [queue.pop(0) for _ in range(min(nb, len(queue)))]
        items = [(f, ids[id(f)]) for f in batch]
        fut = client.submit(run_cases, items, str(out.resolve()), kind,
                            key=f"wheelrail-{items[0][1]}-{len(items)}", pure=False)  # fmt: skip
        inflight[fut] = items
        return fut

    first = [submit(1) for _ in range(min(IN_FLIGHT_PER_WORKER * workers, len(queue)))]
    ac = as_completed(first)
    for fut in ac:
        items = inflight.pop(fut)
        try:
            recs = fut.result()
        except Exception as exc:  # worker died, etc.: its unfinished cases are recorded as failed, the rest go on
            recs = []
            for f, cid in items:
                rec, _ = verified_record(out, cid)
                if rec is None:
                    rec = {"case": cid, "status": "failed", "fields": f, "error": f"{type(exc).__name__}: {exc}",
                           "meta": {"runtime_s": None}}  # fmt: skip
                    write_failed(out, cid, rec)
                recs.append(rec)
        for rec in recs:
            times.append(rec.get("meta", {}).get("runtime_s"))
            yield rec
        if queue:
            ac.add(submit(batch_size(times, len(queue), workers)))


#: local worker processes per core at most: a bound that keeps a typo (``--workers 1000``) from exhausting the
#: machine (each worker is a Python process with wheelrail loaded; the count is also capped at the cases to run)
MAX_WORKERS_PER_CORE = 4

_ADDRESS = re.compile(r"^(?:(tcp|tls)://)?(\[[0-9a-fA-F:]+\]|[A-Za-z0-9_.-]+):(\d{1,5})$")


def check_workers(workers) -> int:
    """A worker count: a whole number in [0, :data:`MAX_WORKERS_PER_CORE` × cores] (at least 8)."""
    top = max(8, MAX_WORKERS_PER_CORE * (os.cpu_count() or 1))
    if isinstance(workers, bool) or not isinstance(workers, int) or not 0 <= workers <= top:
        raise InputError(
            f"workers={workers!r}: must be a whole number in [0, {top}] on this machine "
            f"({os.cpu_count()} cores; 0 runs without Dask)"
        )
    return workers


def check_scheduler(address: str) -> str:
    """A Dask scheduler address ``tcp://host:port`` (or ``tls://``, or ``host:port``), checked before connecting."""
    m = _ADDRESS.match(str(address).strip())
    if not m or not 0 < int(m.group(3)) < 65536:
        raise InputError(
            f"scheduler address {address!r} is not understood: give tcp://HOST:PORT (e.g. tcp://127.0.0.1:8786)"
        )
    return str(address).strip() if m.group(1) else f"tcp://{address.strip()}"


#: how long connecting to a scheduler may take, the handshake included [s]
CONNECT_TIMEOUT = 20.0


def _connect(scheduler: str):
    """A client of a running scheduler, or one line: unreachable, not Dask, or too slow (bounded in time).

    The connection runs in a daemon thread, so a service that accepts the connection but never answers as Dask
    does cannot hold the process past the timeout.
    """
    import threading

    from distributed import Client

    address = check_scheduler(scheduler)
    box: dict = {}

    def connect():
        try:
            box["client"] = Client(address, timeout=CONNECT_TIMEOUT)
        except BaseException as exc:  # handed to the caller below
            box["error"] = exc

    t = threading.Thread(target=connect, name="wheelrail-connect", daemon=True)
    t.start()
    t.join(CONNECT_TIMEOUT + 5)
    if "client" in box:
        return box["client"]
    exc = box.get("error")
    if exc is None:
        raise InputError(
            f"no Dask scheduler answered at {address} within {CONNECT_TIMEOUT:g} s (is it a Dask scheduler?)"
        )
    raise InputError(f"cannot use the Dask scheduler {address}: {type(exc).__name__}: {exc}".rstrip(": "))


#: Dask settings of the local workers: no statistical profiler (a thread sampling every 10 ms) and a 128 MB
#: malloc-trim threshold instead of Dask's 64 kB, which makes a worker return and re-fetch memory around numpy's
#: allocations; together they cost the cases about 10-20 % of their speed on a worker (measured, 2 cores)
WORKER_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": 128 * 1024 * 1024,
    # the scheduler and every worker sample CPU and memory every 0.5 s by default, and the scheduler steals
    # tasks between workers: on a small machine that is a few per cent of a core the cases could use (the tasks
    # are batched and handed out as workers free up, so there is nothing to steal)
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.scheduler.work-stealing": False,
    # every event loop (scheduler, nannies, workers) times itself every 20 ms and every worker checks its memory
    # every 100 ms by default: most of an idle cluster's CPU (make bench measures it with and without these)
    "distributed.admin.tick.interval": "1s",
    "distributed.worker.memory.monitor-interval": "500ms",
}


def _local_cluster(n: int):
    """A local cluster of ``n`` single-threaded worker processes that ignore Ctrl-C (SIGINT).

    A terminal sends Ctrl-C to the whole process group; the workers inherit SIG_IGN from this process while it
    starts them, so only the main process stops (quietly, closing the cluster), not every worker with a traceback.
    """
    import threading

    from distributed import LocalCluster

    main = threading.current_thread() is threading.main_thread()
    previous = signal.getsignal(signal.SIGINT) if main else None
    # the workers' own log: errors only (a cancelled task on Ctrl-C is no news); the user's setting wins
    key = "DASK_LOGGING__DISTRIBUTED"
    had = os.environ.get(key)
    os.environ.setdefault(key, "error")
    try:
        if main:
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        import dask

        with dask.config.set(WORKER_CONFIG):
            return LocalCluster(
                n_workers=n,
                threads_per_worker=1,
                processes=True,
                dashboard_address="127.0.0.1:0",
                host="127.0.0.1",
            )
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
        if had is None:
            os.environ.pop(key, None)
