"""``wheelrail wsp-test``."""

from __future__ import annotations

import sys

from wheelrail._io import to_json
from wheelrail.cli._common import (
    _add_stop_options,
    _map_progress,
    _num,
    _stop_fields,
    _writable,
)
from wheelrail.errors import WheelRailError


def add_parser(sub, name: str, help: str) -> None:
    """The ``wheelrail wsp-test`` subcommand's options."""
    p = sub.add_parser(name, help=help)
    g = p.add_argument_group("the test (docs/closed-loop.md §9)")
    g.add_argument("--speeds", default=None, help="initial speeds [km/h], a comma list (default 300,200,120)")
    g.add_argument("--demand", type=_num("demand"), default=None, help="demanded deceleration [m/s^2] (default 1.0)")
    g.add_argument("--conditions", default=None, help="comma list of low, very-low, sudden-change (default all three)")
    g.add_argument("--low", default=None, help="parameter set of the low-adhesion rail (default low-adhesion)")
    g.add_argument(
        "--very-low", default=None, help="parameter set of the very-low-adhesion rail (default very-low-adhesion)"
    )
    g.add_argument("--high", default=None, help="parameter set of the high-adhesion rail (default dry)")
    g.add_argument("--patch-start", type=_num("patch-start"), default=None, help="sudden change: patch start [m]")
    g.add_argument("--patch-length", type=_num("patch-length"), default=None, help="sudden change: patch length [m]")
    g.add_argument(
        "--temperature", type=_num("temperature"), default=None, help="ambient temperature [°C] (default 25)"
    )
    _add_stop_options(p, user_controllers=True)
    p.add_argument("--out", default=None, help="directory for wsp_test.{csv,md,json} (and --plot's figure)")
    p.add_argument("--plot", default=None, help="write the figure of the test (PNG/PDF)")
    p.add_argument("--json", action="store_true", help="print the table as JSON")
    p.set_defaults(func=_cmd_wsp_test)


def _user_controller(spec: str):
    """``FILE.py:CLASS`` -> an instance of the class (the file is imported as a module)."""
    import importlib.util
    from pathlib import Path

    path, sep, name = spec.rpartition(":")
    if not sep or not path.endswith(".py") or not name.isidentifier():
        raise WheelRailError(f"controller {spec!r}: give none, wsp, ideal or FILE.py:CLASS")
    f = Path(path)
    if not f.is_file():
        raise WheelRailError(f"controller file {path} does not exist")
    mod_spec = importlib.util.spec_from_file_location(f"wheelrail_user_controller_{f.stem}", f)
    module = importlib.util.module_from_spec(mod_spec)
    try:
        mod_spec.loader.exec_module(module)
    except Exception as exc:  # the user's file: say what went wrong in one line
        raise WheelRailError(f"controller file {path} failed to import: {type(exc).__name__}: {exc}") from None
    cls = getattr(module, name, None)
    if cls is None:
        raise WheelRailError(f"controller file {path} has no {name}")
    try:
        return cls()
    except Exception as exc:
        raise WheelRailError(f"controller {name}() failed: {type(exc).__name__}: {exc}") from None


def _cmd_wsp_test(args):
    from wheelrail.dynamics import StopSimulation
    from wheelrail.dynamics.controllers import CONTROLLERS
    from wheelrail.dynamics.wsp_test import WSPTestSpec, run_wsp_test
    from wheelrail.inputs import stop_from_fields

    fields = _stop_fields(args)
    user = None
    if args.controller is not None and args.controller not in CONTROLLERS:
        user = _user_controller(args.controller)
        fields.pop("controller")
        for key, opt in (("period_ms", "--period"), ("wsp", "--wsp"), ("target_creepage_pct", "--target-creepage"),
                         ("ideal_actuator", "--ideal-actuator"), ("ground_speed", "--ground-speed")):  # fmt: skip
            if key in fields:
                raise WheelRailError(f"{opt} sets a built-in controller; yours has its own settings")
    for name in ("speed_kmh", "demand_mps2", "track", "demand_file"):
        fields.pop(name, None)
    kw = {}
    if args.speeds is not None:
        try:
            kw["speeds_kmh"] = tuple(float(x) for x in args.speeds.split(","))
        except ValueError:
            raise WheelRailError(f"--speeds {args.speeds!r}: give km/h as a comma list, e.g. 300,200,120") from None
    if args.conditions is not None:
        kw["conditions"] = tuple(c.strip() for c in args.conditions.split(","))
    for key in ("demand", "low", "very_low", "high", "patch_start", "patch_length"):
        if getattr(args, key) is not None:
            kw[key] = getattr(args, key)
    spec = WSPTestSpec(**kw)
    if args.plot:
        _writable(args.plot, figure=True)
    if args.out:
        from wheelrail._io import ensure_directory

        ensure_directory(args.out)
    setup = stop_from_fields(fields)
    if user is not None:
        setup["controller"] = user
    base = StopSimulation(**setup)

    def prog(i, n, label):
        print(f"wheelrail: wsp-test run {i + 1}/{n}: {label}", file=sys.stderr)

    def write(result):  # after every run: a long test never loses the finished runs
        if args.out:
            from pathlib import Path

            from wheelrail._io import write_atomic
            from wheelrail.provenance import comment_lines, markdown_note, record

            d = Path(args.out)
            rec = record(title="wheelrail WSP test")
            write_atomic(d / "wsp_test.json", to_json({**result.table(), "provenance": rec}, indent=2))
            write_atomic(d / "wsp_test.md", result.markdown() + "\n\n" + markdown_note(rec))
            write_atomic(d / "wsp_test.csv", "\n".join(comment_lines(rec)) + "\n" + result.csv())

    result = run_wsp_test(spec, simulation=base, progress=prog, map_progress=_map_progress(), on_run=write)
    table = result.table()
    if args.plot:
        from wheelrail.plotting._figure import save_figure
        from wheelrail.plotting.stopping import fig_wsp_test

        save_figure(fig_wsp_test(result), args.plot)
    if args.json:
        print(to_json(table, indent=2))
    else:
        print(f"WSP test of {result.controller} (docs/closed-loop.md §9)")
        print(result.markdown())
    return 0
