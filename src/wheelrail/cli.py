"""Command-line interface: a thin skin over the Python API.

Units at this boundary are labelled in every option's help (mm, km/h, %, °C, kN); everything is converted to
SI before it reaches the package.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from wheelrail.errors import WheelRailError

__all__ = ["main"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one readable line, non-zero exit
        self.exit(2, f"wheelrail: error: {message} (see '{self.prog} --help')\n")


def _num(name):
    def conv(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} {text!r} is not a number") from None
        if not math.isfinite(v):
            raise argparse.ArgumentTypeError(f"{name} {text!r} must be finite")
        return v

    return conv


def _int(name, lo=1, hi=100000):
    def conv(text):
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} {text!r} is not a whole number") from None
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{name} {v} must lie in [{lo}, {hi}]")
        return v

    return conv


def _add_profile_options(p):
    g = p.add_argument_group("profiles and wheelset/track geometry")
    g.add_argument("--wheel", default="S1002", help="wheel profile: built-in name or file (default S1002)")
    g.add_argument("--rail", default="UIC60", help="rail profile: built-in name or file (default UIC60, stored canted)")
    g.add_argument("--dy", type=_num("dy"), default=0.0, help="lateral wheelset shift [mm] (default 0)")
    g.add_argument("--roll", type=_num("roll"), default=0.0, help="wheel roll relative to the rail [mrad]")
    g.add_argument("--gauge", default="1435", help="track gauge [mm] (default 1435)")
    g.add_argument("--gauge-height", default="14", help="gauge measuring depth below top of rail [mm] (default 14)")
    g.add_argument(
        "--cant", default=None, help="rail cant, e.g. 1:40 or 0 (default: 1:40, or 0 if the rail file is stored canted)"
    )
    g.add_argument("--flange-back", default="1360", help="flange-back distance of the wheelset [mm] (default 1360)")
    g.add_argument(
        "--flange-back-pos",
        default=None,
        help="flange-back position in the wheel profile's coordinates [mm] (default: built-in value, "
        "-70 for S1002 and for files)",
    )
    g.add_argument("--nominal-radius", default="460", help="nominal wheel rolling radius [mm] (default 460)")
    g.add_argument(
        "--smooth",
        type=_num("smooth"),
        default=None,
        help="profile smoothing-spline parameter lambda [m^3] (default: none)",
    )


def _add_grid_options(p):
    p.add_argument("--nx", type=_int("nx", 2, 2000), default=100, help="cells per strip (default 100)")
    p.add_argument("--ny", type=_int("ny", 1, 500), default=25, help="strips (default 25)")
    p.add_argument(
        "--max-iterations",
        type=_int("max-iterations", 1, 10000),
        default=None,
        help="ECF temperature iteration cap per cell",
    )


def _track(args):
    from wheelrail.geometry import TrackGeometry
    from wheelrail.units import parse_length, parse_slope

    return TrackGeometry(
        gauge=parse_length(args.gauge, "mm", "gauge"),
        gauge_height=parse_length(args.gauge_height, "mm", "gauge-height"),
        cant=None if args.cant is None else parse_slope(args.cant),
        flange_back_distance=parse_length(args.flange_back, "mm", "flange-back"),
        flange_back=None
        if args.flange_back_pos is None
        else parse_length(args.flange_back_pos, "mm", "flange-back-pos"),
        nominal_radius=parse_length(args.nominal_radius, "mm", "nominal-radius"),
    )


def _cmd_contact(args):
    from wheelrail.normal import hertz_from_radii
    from wheelrail.units import parse_length, parse_load

    load = parse_load(args.load)
    if args.wheel_radius is not None or args.rail_crown_radius is not None:
        if args.method != "hertz":
            raise WheelRailError("--wheel-radius/--rail-crown-radius give a pure Hertz case: use --method hertz")
        if args.wheel_radius is None or args.rail_crown_radius is None:
            raise WheelRailError("a pure Hertz case needs both --wheel-radius and --rail-crown-radius [m]")
        nc = hertz_from_radii(
            load,
            parse_length(args.wheel_radius, "m", "wheel-radius"),
            parse_length(args.rail_crown_radius, "m", "rail-crown-radius"),
            parse_length(args.wheel_profile_radius, "m", "wheel-profile-radius"),
        )
    else:
        nc = _contact_for(args, load)
    summary = nc.summary()
    if args.plot:
        from wheelrail.plotting.contact import plot_contact

        _writable(args.plot)
        plot_contact(nc, args.plot, nx=args.nx, ny=args.ny)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        _print_contact(summary, nc)
    return 0


def _writable(path):
    from pathlib import Path

    parent = Path(path).resolve().parent
    if not parent.is_dir():
        raise WheelRailError(f"cannot write {path}: directory {parent} does not exist")


def _print_contact(s, nc):
    print(f"normal contact ({s['method']}), wheel load {s['load_N'] / 1e3:.3f} kN")
    print(f"  approach            {s['approach_m'] * 1e6:10.3f} µm")
    print(f"  contact area        {s['area_m2'] * 1e6:10.2f} mm²   ({s['n_patches']} patch(es))")
    print(f"  length L x width W  {s['length_m'] * 1e3:6.3f} x {s['width_m'] * 1e3:.3f} mm (main patch)")
    print(f"  p_max               {s['p_max_Pa'] / 1e6:10.1f} MPa")
    print(f"  equivalent ellipse  a_e {s['a_e_m'] * 1e3:.3f} mm, b_e {s['b_e_m'] * 1e3:.3f} mm")
    print(f"  Kalker c11 c22 c23 c33  {s['c11']:.3f} {s['c22']:.3f} {s['c23']:.3f} {s['c33']:.3f}")
    print(f"  flexibilities L1 L2 L3  {s['L1_m_per_Pa']:.4g} {s['L2_m_per_Pa']:.4g} {s['L3_m_per_Pa']:.4g} m/Pa")
    print(f"  contact angle       {math.degrees(s['contact_angle_rad']):10.3f}°")
    print(f"  rolling radius      {s['rolling_radius_m'] * 1e3:10.2f} mm")
    if s["n_patches"] > 1:
        for k, p in enumerate(s["patches"]):
            print(
                f"  patch {k + 1}: s = {p['y_min_m'] * 1e3:.2f}..{p['y_max_m'] * 1e3:.2f} mm, "
                f"load {p['load_N'] / 1e3:.3f} kN, p_max {p['p_max_Pa'] / 1e6:.0f} MPa"
            )


def _contact_for(args, load):
    """Normal contact from the profile options or from explicit semi-axes."""
    from wheelrail.normal import solve_contact
    from wheelrail.tangential.curves import ellipse_contact

    if getattr(args, "semi_axes", None):
        try:
            a, b = (float(v) * 1e-3 for v in args.semi_axes.split(","))
        except ValueError:
            raise WheelRailError(f"--semi-axes {args.semi_axes!r}: give a,b in mm, e.g. 6.304,12.607") from None
        return ellipse_contact(a, b, load)
    return solve_contact(
        load,
        args.wheel,
        args.rail,
        dy=args.dy * 1e-3,
        method=args.method,
        roll=args.roll * 1e-3,
        track=_track(args),
        smooth=args.smooth,
        epsilon=getattr(args, "epsilon", 0.55),
    )


def _progress(label):
    if not sys.stderr.isatty():
        return None

    def cb(i, n):
        w = 30
        k = int(w * i / n)
        sys.stderr.write(f"\r{label} [{'#' * k}{'.' * (w - k)}] {i}/{n}")
        if i == n:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return cb


def _cmd_curve(args):
    from wheelrail.tangential.curves import creep_curve
    from wheelrail.units import parse_load, parse_range

    load = parse_load(args.load)
    xi_pct = parse_range(args.creepage, "creepage")
    if min(xi_pct) < 0 or max(xi_pct) >= 100:
        raise WheelRailError(f"creepage {args.creepage!r} %: values must lie in [0, 100) %")
    if not args.speed > 0:
        raise WheelRailError(f"speed {args.speed!r} km/h must be positive")
    for path in (args.out, args.plot):
        if path:
            _writable(path)
    falling = None
    if args.falling:
        try:
            falling = tuple(float(v) for v in args.falling.split(","))
            if len(falling) != 2:
                raise ValueError
        except ValueError:
            raise WheelRailError(f"--falling {args.falling!r}: give A,B (e.g. 0.4,0.6 with B in s/m)") from None
    contact = _contact_for(args, load)
    options = None
    if args.max_iterations is not None:
        from dataclasses import replace

        from wheelrail.parameters import ParameterSet
        from wheelrail.tangential.ecf import ECFOptions

        base = ECFOptions(**ParameterSet(args.params or "wet", "ecf").options) if args.model == "ecf" else None
        options = replace(base, max_iterations=args.max_iterations) if base else None
    curve = creep_curve(
        args.model,
        [x / 100 for x in xi_pct],
        args.speed / 3.6,
        contact=contact,
        params=args.params,
        start_temperature=args.temperature,
        nx=args.nx,
        ny=args.ny,
        mu=args.mu,
        falling=falling,
        options=options,
        progress=_progress("curve"),
    )
    if args.out:
        curve.to_csv(args.out)
    if args.plot:
        from wheelrail.plotting.curves import plot_creep_curve

        plot_creep_curve(curve, args.plot)
    n_bad = int((~curve.converged).sum())
    if n_bad:
        print(
            f"wheelrail: warning: the ECF temperature iteration did not converge at {n_bad} of "
            f"{len(curve.creepage)} creepages (see 'converged')",
            file=sys.stderr,
        )
    if args.json:
        print(json.dumps(curve.to_dict()))
    else:
        i = int(curve.mu.argmax())
        print(
            f"{curve.model} creep curve, {len(curve.creepage)} points, {args.speed:g} km/h, "
            f"load {load / 1e3:.2f} kN: max mu {curve.mu[i]:.4f} at {curve.creepage[i] * 100:.2f} %"
        )
    return 0


def _step_progress(label):
    cb = _progress(label)
    if cb is None:
        return None
    return lambda i, n: cb(i, n) if (i % 20 == 0 or i == n) else None


def _cmd_braking(args):
    from wheelrail.braking import BrakingScenario, BrakingSimulation, programme_from_name
    from wheelrail.units import parse_load

    if not (0 < args.max_creepage < 100):
        raise WheelRailError(f"--max-creepage {args.max_creepage!r} %: must lie in (0, 100) %")
    if not args.speed > 0:
        raise WheelRailError(f"--speed {args.speed!r} km/h must be positive")
    limit = None if args.limit is None else args.limit / 100
    if limit is not None and not 0 < limit < 1:
        raise WheelRailError(f"--limit {args.limit!r} %: must lie in (0, 100) %")
    prog = programme_from_name(
        args.programme, args.max_creepage / 100, args.duration, limit=limit, limit_mode=args.limit_mode
    )
    from wheelrail.parameters import ParameterSet

    ParameterSet(args.params, "ecf")  # fail early on an unknown set
    opts = {}
    if args.max_iterations is not None:
        opts["max_iterations"] = args.max_iterations
    sc = BrakingScenario(
        initial_speed=args.speed / 3.6,
        deceleration=args.deceleration,
        wheel_load=parse_load(args.load),
        ambient_temperature=args.temperature,
        programme=prog,
        time_step=args.dt,
        params=args.params,
        wheel=args.wheel,
        rail=args.rail,
        dy=args.dy * 1e-3,
        normal_method=args.method,
        nx=args.nx,
        ny=args.ny,
        thermal_memory=args.thermal_memory,
        ecf_options=opts,
        name=f"{args.speed:g} km/h, {args.programme}, {args.params}",
    )
    if args.out:
        _prepare_dir(args.out)
    res = BrakingSimulation(sc).run(progress=_step_progress("braking"))
    summary = res.summary()
    if args.out:
        from pathlib import Path

        from wheelrail.plotting import braking as fig

        res.save(args.out, stem="braking")
        figs = Path(args.out)
        fig.save(fig.fig_speed(res), figs, "fig07_speed")
        fig.save(fig.fig_adhesion(res), figs, "fig08_adhesion")
        fig.save(fig.fig_maps(res, "tau_map", "Fig. 9"), figs, "fig09_stress_maps")
        fig.save(fig.fig_maps(res, "T_map", "Fig. 10"), figs, "fig10_temperature_maps")
        (figs / "summary.json").write_text(json.dumps(summary, indent=2))
    bad = 1 - summary["converged_fraction"]
    if bad > 0:
        print(
            f"wheelrail: warning: the ECF temperature iteration did not converge in {bad * 100:.1f} % of the "
            "time steps (see 'converged' in the data)",
            file=sys.stderr,
        )
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(f"braking run {sc.name}: {summary['steps']} steps in {summary['runtime_s']:.2f} s")
        for k, p in summary["points"].items():
            print(
                f"  {k}: t {p['t_s']:6.2f} s  xi {p['creepage_pct']:6.2f} %  mu {p['mu']:.4f}  "
                f"T_max {p['T_max_C']:6.1f} °C  tau_max {p['tau_max_MPa']:6.1f} MPa  "
                f"{'stable' if p['stable'] else 'unstable'}"
            )
        for k, why in summary["missing_points"].items():
            print(f"  {k}: not found ({why})")
        if args.out:
            print(f"  written to {args.out}/")
    return 0


def _prepare_dir(path):
    from wheelrail._io import ensure_directory

    ensure_directory(path)


def _cmd_paper(args):
    from wheelrail.paper import run_paper

    _prepare_dir(args.out)
    cb = _progress("paper")
    prog = None
    if cb is not None:

        def prog(case, i, n):
            if i % 50 == 0 or i == n:
                sys.stderr.write(f"\r{case:12s} {i:5d}/{n}")
                if i == n:
                    sys.stderr.write("\n")
                sys.stderr.flush()

    cases = args.cases.split(",") if args.cases else None
    summary = run_paper(args.out, progress=prog, cases=cases)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(
            f"reproduced {len(summary['cases'])} cases of the paper in {summary['runtime_s']:.1f} s: "
            f"{args.out}/report.md, report.html, table1.md, figures/"
        )
    return 0


def _status_line(st):
    return f"sweep {st['name']}: {st['done']} done, {st['failed']} failed, {st['pending']} pending of {st['total']}"


def _cmd_sweep(args):
    from wheelrail import sweep as sw

    if args.status:
        st = sw.sweep_status(args.status)
        if args.json:
            print(json.dumps(st, indent=2))
        else:
            print(_status_line(st))
            for cid, err in st["errors"].items():
                print(f"  failed {cid}: {err}")
        return 0
    if not args.spec:
        raise WheelRailError("give a SPEC.toml to run, or --status DIR")
    if not args.out:
        raise WheelRailError("--out DIR is required for a sweep")
    if args.workers < 0:
        raise WheelRailError(f"--workers {args.workers}: must be ≥ 0 (0 runs without Dask)")
    spec = sw.SweepSpec.load(args.spec)
    ds = sw.sweep(
        spec,
        args.out,
        workers=args.workers,
        scheduler=args.scheduler,
        progress=sw.print_progress,
        retry_failed=args.retry_failed,
    )
    st = sw.sweep_status(args.out)
    if args.plot:
        sw.plot_sweep(ds, args.metric, args.x, args.y, args.plot)
    if args.json:
        print(json.dumps(st, indent=2))
    else:
        print(f"{_status_line(st)}; index: {args.out}/index.csv")
    return 1 if st["failed"] else 0


def _cmd_profiles(args):
    from wheelrail.profiles import builtin_profiles

    for name, desc in builtin_profiles().items():
        print(f"{name:12s} {desc}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from wheelrail import __version__

    parser = _Parser(prog="wheelrail", description="Wheel–rail rolling contact and adhesion, transient and hot.")
    parser.add_argument("--version", action="version", version=f"wheelrail {__version__}")
    parser.add_argument(
        "--cite", action="store_true", help="after the command, print the references it used (BibTeX) on stderr"
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("contact", help="normal contact (Hertz, KP, KPEC) on profiles or radii")
    p.add_argument("--load", default="14t-axle", help="wheel load: 68670 [N], 68.67kN, 7t or 14t-axle (default)")
    p.add_argument("--method", choices=["hertz", "kp", "kpec"], default="kp", help="normal-contact method")
    p.add_argument("--epsilon", type=_num("epsilon"), default=0.55, help="KP virtual-penetration factor [-]")
    _add_profile_options(p)
    h = p.add_argument_group("pure Hertz case from radii (no profiles)")
    h.add_argument("--wheel-radius", default=None, help="wheel rolling radius [m]")
    h.add_argument("--wheel-profile-radius", default="inf", help="transverse wheel radius [m] (default inf: cone)")
    h.add_argument("--rail-crown-radius", default=None, help="transverse rail-head radius [m]")
    p.add_argument("--nx", type=_int("nx", 2), default=60, help="grid cells per strip for the plot")
    p.add_argument("--ny", type=_int("ny", 1), default=25, help="strips for the plot")
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    p.add_argument("--plot", default=None, help="write a figure of profiles, patch and pressure (PNG/PDF)")
    p.set_defaults(func=_cmd_contact)

    p = sub.add_parser("curve", help="steady creep curve of FASTSIM, Polach or ECF")
    p.add_argument("--model", choices=["ecf", "fastsim", "polach"], default="ecf", help="tangential model")
    p.add_argument(
        "--params", default=None, help="parameter set (ecf: wet, wet-isothermal, dry; polach: wet, dry); default wet"
    )
    p.add_argument("--speed", type=_num("speed"), default=300.0, help="vehicle speed [km/h] (default 300)")
    p.add_argument("--load", default="14t-axle", help="wheel load: N, kN, t or t-axle (default 14t-axle)")
    p.add_argument("--creepage", default="0:30:0.1", help="creepages [%%]: start:stop:step or a comma list")
    p.add_argument(
        "--temperature",
        type=_num("temperature"),
        default=25.0,
        help="temperature of the surfaces entering the contact [°C] (default 25)",
    )
    p.add_argument("--mu", type=_num("mu"), default=0.3, help="FASTSIM friction coefficient (mu0 with --falling)")
    p.add_argument("--falling", default=None, help="FASTSIM falling friction A,B (B in s/m), Polach's form")
    p.add_argument("--method", choices=["hertz", "kp", "kpec"], default="kp", help="normal-contact method")
    p.add_argument("--semi-axes", default=None, help="explicit Hertz ellipse a,b [mm] instead of profiles")
    _add_profile_options(p)
    _add_grid_options(p)
    p.add_argument("--out", default=None, help="write the curve as CSV")
    p.add_argument("--plot", default=None, help="write a figure (PNG/PDF)")
    p.add_argument(
        "--json",
        action="store_true",
        help="print JSON arrays: creepage [%%], mu, Fx_N, T_max_C, tau_max_MPa, converged",
    )
    p.set_defaults(func=_cmd_curve)

    p = sub.add_parser("braking", help="transient braking run (the paper's main job)")
    p.add_argument("--speed", type=_num("speed"), default=300.0, help="initial speed [km/h] (default 300)")
    p.add_argument("--max-creepage", type=_num("max-creepage"), default=30.0, help="maximum creepage [%%]")
    p.add_argument(
        "--programme",
        default="sine",
        help="creepage programme: sine (default), cosine, eq23, or a CSV file (t_s, creepage_pct)",
    )
    p.add_argument("--limit", type=_num("limit"), default=None, help="cap of the eq23 programme [%%] (Figs. 14-15)")
    p.add_argument("--limit-mode", choices=["cap", "scale"], default="cap", help="cap (dwell) or rescale")
    p.add_argument("--duration", type=_num("duration"), default=10.0, help="programme duration [s] (default 10)")
    p.add_argument("--deceleration", type=_num("deceleration"), default=0.75, help="[m/s^2] (default 0.75)")
    p.add_argument("--dt", type=_num("dt"), default=0.01, help="time step [s] (default 0.01)")
    p.add_argument("--load", default="14t-axle", help="wheel load: N, kN, t or t-axle (default 14t-axle)")
    p.add_argument("--temperature", type=_num("temperature"), default=25.0, help="ambient temperature [°C]")
    p.add_argument("--params", default="wet", help="ECF parameter set: wet, wet-isothermal, dry (default wet)")
    p.add_argument("--method", choices=["kp", "kpec", "hertz"], default="kp", help="normal-contact method")
    p.add_argument("--thermal-memory", action="store_true", help="slow tread temperature of the wheel (option)")
    p.add_argument("--wheel", default="S1002", help="wheel profile (built-in name or file)")
    p.add_argument("--rail", default="UIC60", help="rail profile (built-in name or file)")
    p.add_argument("--dy", type=_num("dy"), default=0.0, help="lateral shift [mm]")
    _add_grid_options(p)
    p.add_argument("--out", default=None, help="directory for the dataset, CSV, figures and summary.json")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_cmd_braking)

    p = sub.add_parser("paper", help="run every case of the paper: figures, Table 1, report.md/html")
    p.add_argument("--out", default="results", help="output directory (default results)")
    p.add_argument("--cases", default=None, help="comma list of cases (default all): fig8, fig11, fig12_200, ...")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_cmd_paper)

    p = sub.add_parser("sweep", help="parameter study of braking runs on Dask, resumable")
    p.add_argument("spec", nargs="?", default=None, help="sweep specification (TOML)")
    p.add_argument("--out", default=None, help="result directory (finished cases in it are skipped)")
    p.add_argument("--workers", type=int, default=2, help="local Dask worker processes (0: no Dask; default 2)")
    p.add_argument("--scheduler", default=None, help="address of a running Dask scheduler, tcp://HOST:PORT")
    p.add_argument("--status", default=None, metavar="DIR", help="show done/failed/pending cases of DIR")
    p.add_argument("--retry-failed", action="store_true", help="run the cases recorded as failed again")
    p.add_argument("--plot", default=None, help="plot a metric over two swept fields (PNG/PDF)")
    p.add_argument("--metric", default="mu_max", help="metric for --plot (default mu_max)")
    p.add_argument("--x", default="speed_kmh", help="field on the x axis of --plot")
    p.add_argument("--y", default="max_creepage_pct", help="field on the y axis of --plot")
    p.add_argument("--json", action="store_true", help="print the status as JSON")
    p.set_defaults(func=_cmd_sweep)

    p = sub.add_parser("profiles", help="list the built-in profiles")
    p.set_defaults(func=_cmd_profiles)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``wheelrail`` command."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        code = args.func(args)
        if args.cite:
            from wheelrail.citations import bibtex, used

            print(f"% wheelrail used: {', '.join(used())}", file=sys.stderr)
            print(bibtex(), file=sys.stderr)
        return code
    except WheelRailError as exc:
        msg = str(exc).replace("\n", " ")
        print(f"wheelrail: error: {msg}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("wheelrail: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into a command that stopped reading (e.g. head)
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
