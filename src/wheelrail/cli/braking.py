"""``wheelrail braking``."""

from __future__ import annotations

import sys

from wheelrail._io import to_json
from wheelrail.cli._common import (
    FIGURE_FORMATS,
    _add_model_options,
    _add_profile_options,
    _fields,
    _num,
    _progress,
)
from wheelrail.errors import WheelRailError


def add_parser(sub, name: str, help: str) -> None:
    """The ``wheelrail braking`` subcommand's options."""
    from wheelrail.simulation import PROGRAMMES
    from wheelrail.simulation.scenario import LIMIT_MODES

    p = sub.add_parser(name, help=help)
    g = p.add_argument_group("scenario")
    g.add_argument("--speed", type=_num("speed"), default=None, help="initial speed [km/h] (default 300)")
    g.add_argument("--max-creepage", type=_num("max-creepage"), default=None, help="maximum creepage [%%] (default 30)")
    g.add_argument(
        "--programme",
        default=None,
        help=f"creepage programme: {', '.join(PROGRAMMES)} or a CSV file (time [s], creepage [%%]); default sine",
    )
    g.add_argument("--limit", type=_num("limit"), default=None, help="cap of the eq23 programme [%%] (Figs. 14-15)")
    g.add_argument("--limit-mode", choices=list(LIMIT_MODES), default=None, help="cap (dwell, default) or rescale")
    g.add_argument("--duration", type=_num("duration"), default=None, help="programme duration [s] (default 10)")
    g.add_argument("--deceleration", type=_num("deceleration"), default=None, help="[m/s^2] (default 0.75)")
    g.add_argument("--dt", type=_num("dt"), default=None, help="time step [s] (default 0.01)")
    g.add_argument(
        "--temperature", type=_num("temperature"), default=None, help="ambient temperature [°C] (default 25)"
    )
    _add_profile_options(p)
    _add_model_options(p)
    p.add_argument(
        "--thermal-memory", action="store_true", default=None, help="slow tread temperature of the wheel (option)"
    )
    p.add_argument("--out", default=None, help="directory for the dataset, CSV, Table 1 and summary JSON")
    p.add_argument(
        "--figures",
        default=None,
        metavar="FORMATS",
        help="also write Figs. 7-10 into --out, e.g. png or png,pdf (default: no figures)",
    )
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_cmd_braking)


def _cmd_braking(args):
    from dataclasses import replace

    from wheelrail.inputs import setup_from_fields
    from wheelrail.simulation import BrakingSimulation

    formats = ()
    if args.figures:
        formats = tuple(f.strip().lower() for f in args.figures.split(",") if f.strip())
        bad = [f for f in formats if f not in FIGURE_FORMATS]
        if bad or not formats:
            raise WheelRailError(f"--figures {args.figures!r}: formats are {', '.join(FIGURE_FORMATS)}")
        if not args.out:
            raise WheelRailError("--figures needs --out DIR")
    sc, ct, md = setup_from_fields(_fields(args, "scenario", "contact", "model"))
    label = md.params if isinstance(md.params, str) else md.resolve().parameter_set or md.model
    sc = replace(sc, name=f"{sc.initial_speed * 3.6:g} km/h, {sc.programme.describe()}, {label}")
    if args.out:
        from wheelrail._io import ensure_directory

        ensure_directory(args.out)
    res = BrakingSimulation(sc, ct, md).run(progress=_progress("braking", every=20, unit="steps"))
    summary = res.summary()
    if args.out:
        res.save(args.out, stem="braking", figures=formats)
    for note in summary["validity_notes"]:
        print(f"wheelrail: warning: {note}", file=sys.stderr)
    bad = 1 - summary["converged_fraction"]
    if bad > 0:
        print(
            f"wheelrail: warning: the ECF temperature iteration did not converge in {bad * 100:.1f} % of the "
            "time steps (see 'converged' in the data)",
            file=sys.stderr,
        )
    if args.json:
        print(to_json(summary, indent=2))
    else:
        print(f"braking run {sc.name}: {summary['steps']} steps in {summary['runtime_s']:.2f} s")
        for k, p in summary["points"].items():
            tm = "—" if p["T_max_C"] is None else f"{p['T_max_C']:6.1f}"
            ta = "—" if p["tau_max_MPa"] is None else f"{p['tau_max_MPa']:6.1f}"
            print(
                f"  {k}: t {p['time_s']:6.2f} s  xi {p['creepage_pct']:6.2f} %  mu {p['mu']:.4f}  "
                f"T_max {tm} °C  tau_max {ta} MPa  {'stable' if p['stable'] else 'unstable'}"
            )
        for k, why in summary["missing_points"].items():
            print(f"  {k}: not found ({why})")
        if args.out:
            print(f"  written to {args.out}/")
    return 0
