"""``wheelrail sweep``."""

from __future__ import annotations

import math
import sys

from wheelrail._io import to_json
from wheelrail.cli._common import (
    _bars,
    _int,
    _writable,
)
from wheelrail.errors import WheelRailError


def add_parser(sub, name: str, help: str) -> None:
    """The ``wheelrail sweep`` subcommand's options."""
    p = sub.add_parser(name, help=help)
    p.add_argument("spec", nargs="?", default=None, help="sweep specification (TOML)")
    p.add_argument("--out", default=None, help="result directory (finished cases in it are skipped)")
    p.add_argument(
        "--workers", type=_int("workers"), default=2, help="local Dask worker processes (0: no Dask; default 2)"
    )
    p.add_argument("--scheduler", default=None, help="address of a running Dask scheduler, tcp://HOST:PORT")
    p.add_argument("--status", default=None, metavar="DIR", help="show done/failed/pending cases of DIR")
    p.add_argument("--retry-failed", action="store_true", help="run the cases recorded as failed again")
    p.add_argument("--plot", default=None, help="plot a metric over two swept fields (PNG/PDF)")
    p.add_argument("--metric", default="mu_max", help="metric for --plot (default mu_max)")
    p.add_argument("--x", default="speed_kmh", help="field on the x axis of --plot")
    p.add_argument("--y", default="max_creepage_pct", help="field on the y axis of --plot")
    p.add_argument("--json", action="store_true", help="print the status as JSON")
    p.set_defaults(func=_cmd_sweep)


def _status_line(st):
    if st["total"] is None:  # the spec is damaged: only the intact finished cases can be counted
        return f"sweep (spec damaged): {st['done']} intact finished case(s); {st['damaged']['spec.json']}"
    bad = f", {len(st['damaged'])} damaged (to run again)" if st.get("damaged") else ""
    return (
        f"sweep {st['name']}: {st['done']} done, {st['failed']} failed, {st['pending']} pending of {st['total']}{bad}"
    )


#: the sweep's bar, across the runner's calls
_SWEEP_BAR: dict = {}


def _sweep_progress(info, stream=None):
    """Progress of a sweep: on a terminal a tqdm bar (wheelrail._progress) with the failures, rate and ETA and
    the dashboard's address; otherwise a line at every tenth of the cases."""
    stream = stream or sys.stderr
    eta = "?" if not math.isfinite(info["eta"]) else f"{info['eta']:.0f} s"
    dash = f"  dashboard {info['dashboard']}" if info.get("dashboard") else ""
    finished = info["done"] + info["failed"]
    if _bars() and stream is sys.stderr:
        from wheelrail._progress import Progress

        p = _SWEEP_BAR.get("p")
        if p is None or p.total != info["total"] or p.closed:
            p = _SWEEP_BAR["p"] = Progress("sweep", total=info["total"], unit="cases", bar=True)
        p.update(finished, note=f"failed {info['failed']}{dash}")
        if finished == info["total"]:
            p.close()
        return
    line = f"cases done {info['done']}/{info['total']}, failed {info['failed']}, {info['rate']:.2f}/s, ETA {eta}{dash}"
    step = max(1, info["total"] // 10)
    if finished % step == 0 or finished == info["total"]:
        stream.write(line + "\n")
    stream.flush()


def _cmd_sweep(args):
    from wheelrail import studies

    if args.status:
        st = studies.sweep_status(args.status)
        if args.json:
            print(to_json(st, indent=2))
        else:
            print(_status_line(st))
            for cid, err in st["errors"].items():
                print(f"  failed {cid}: {err}")
            for cid, why in st.get("damaged", {}).items():
                if cid != "spec.json":
                    print(f"  damaged {cid}: {why}")
        return 0
    if not args.spec:
        raise WheelRailError("give a SPEC.toml to run, or --status DIR")
    if not args.out:
        raise WheelRailError("--out DIR is required for a sweep")
    if args.plot:
        _writable(args.plot, figure=True)
        spec = studies.SweepSpec.load(args.spec)  # the plot's names are checked before the sweep runs
        for what, name, valid in (
            ("metric", args.metric, spec.metrics),
            ("x", args.x, spec.fields),
            ("y", args.y, spec.fields),
        ):
            if name not in valid:
                raise WheelRailError(f"--{what} {name!r} is not a {spec.kind} sweep's; valid: {', '.join(valid)}")
    ds = studies.sweep(
        args.spec,
        args.out,
        workers=args.workers,
        scheduler=args.scheduler,
        progress=_sweep_progress,
        retry_failed=args.retry_failed,
    )
    st = studies.sweep_status(args.out)
    if args.plot:
        from wheelrail.plotting.sweep import plot_sweep

        plot_sweep(ds, args.metric, args.x, args.y, args.plot)
    if args.json:
        print(to_json(st, indent=2))
    else:
        print(f"{_status_line(st)}; index: {args.out}/index.csv")
    return 1 if st["failed"] else 0
