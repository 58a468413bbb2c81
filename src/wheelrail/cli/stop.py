"""``wheelrail stop``."""

from __future__ import annotations

import sys

from wheelrail._io import to_json
from wheelrail.cli._common import (
    _add_stop_options,
    _bars,
    _map_progress,
    _num,
    _report_maps,
    _stop_fields,
    _writable,
)


def add_parser(sub, name: str, help: str) -> None:
    """The ``wheelrail stop`` subcommand's options."""
    p = sub.add_parser(name, help=help)
    g = p.add_argument_group("the stop")
    g.add_argument("--speed", type=_num("speed"), default=None, help="initial speed [km/h] (default 300)")
    g.add_argument("--demand", type=_num("demand"), default=None, help="demanded deceleration [m/s^2] (default 1.0)")
    g.add_argument("--demand-file", default=None, help="the demand over time, CSV: time [s], deceleration [m/s^2]")
    g.add_argument(
        "--track", default=None, help="TOML of rail conditions along the track ([[section]] start_m, end_m, params)"
    )
    g.add_argument(
        "--temperature", type=_num("temperature"), default=None, help="ambient temperature [°C] (default 25)"
    )
    _add_stop_options(p)
    p.add_argument("--out", default=None, help="directory for stop.nc and stop_summary.json")
    p.add_argument("--plot", default=None, help="write the figure of the stop (PNG/PDF)")
    p.add_argument(
        "--json",
        action="store_true",
        help="print the summary: stopping_distance_m, stopping_time_s, mean_deceleration_mps2, adhesion_utilisation, "
        "locked_axles, slide_time_s, energy_balance_error, map_error_along_stop, runtime_s, ...",
    )
    p.set_defaults(func=_cmd_stop)


def _cmd_stop(args):
    from wheelrail.dynamics import StopSimulation
    from wheelrail.inputs import stop_from_fields

    fields = _stop_fields(args)
    if args.plot:
        _writable(args.plot, figure=True)
    if args.out:
        from wheelrail._io import ensure_directory

        ensure_directory(args.out)
    sim = StopSimulation(**stop_from_fields(fields))
    _report_maps(sim.maps(progress=_map_progress()))  # built once (or read from the cache), its error measured
    from wheelrail._progress import Progress

    v0 = sim.scenario.initial_speed * 3.6
    stage = Progress("stop", total=int(round(v0)), unit="km/h", bar=_bars())

    def prog(t, v):
        stage.update(int(round(v0 - v * 3.6)), note=f"t {t:.0f} s")

    res = sim.run(progress=prog)
    stage.update(stage.total)
    stage.close()
    s = res.summary()
    for w in s["warnings"]:
        print(f"wheelrail: warning: {w}", file=sys.stderr)
    if args.out:
        res.save(args.out)
    if args.plot:
        from wheelrail.plotting._figure import save_figure
        from wheelrail.plotting.stopping import fig_stop

        save_figure(fig_stop(res), args.plot)
    if args.json:
        print(to_json(s, indent=2))
    else:
        locked = ", ".join(str(k + 1) for k in s["locked_axles"]) or "none"
        err = s["map_error_along_stop"]
        print(
            f"stop from {s['initial_speed_kmh']:.0f} km/h with {s['controller']}: {s['stopping_distance_m']:.0f} m in "
            f"{s['stopping_time_s']:.1f} s, mean deceleration {s['mean_deceleration_mps2']:.3f} m/s², adhesion "
            f"utilisation {s['adhesion_utilisation']:.2f}, locked axles: {locked}; map error along the stop "
            f"{'not checked' if err is None else f'|Δμ| <= {err:.4f}'} ({s['runtime_s']:.1f} s)"
        )
        if s["contaminated_adhesion"] is not None:
            per = ", ".join("-" if m is None else f"{m:.3f}" for m in s["contaminated_adhesion"])
            print(f"mean adhesion on the contaminated rail, axle by axle from the front: {per}")
    return 0
