"""``wheelrail calibrate``."""

from __future__ import annotations

import sys

from wheelrail._io import to_json
from wheelrail.cli._common import (
    _add_profile_options,
    _entry_temperature_needs_ecf,
    _fields,
    _int,
    _num,
    _old_temperature_option,
    _writable,
)
from wheelrail.errors import WheelRailError


def add_parser(sub, name: str, help: str) -> None:
    """The ``wheelrail calibrate`` subcommand's options."""
    p = sub.add_parser(name, help=help)
    p.add_argument("--model", choices=["polach", "fastsim", "ecf"], required=True, help="the model to fit")
    p.add_argument("--params", default=None, help="ecf: the set the fit starts from (name or .toml; default wet)")
    p.add_argument("--nx", type=_int("nx"), default=None, help="cells per strip (default 100)")
    p.add_argument("--ny", type=_int("ny"), default=None, help="strips (default 25)")
    p.add_argument(
        "--data",
        required=True,
        help="CSV: creepage [%%], mu [-]; optional speed [km/h], load [kN], temperature [°C], weight [-]",
    )
    p.add_argument("--speed", type=_num("speed"), default=None, help="speed of points without one [km/h]")
    p.add_argument("--entry-temperature", type=_num("entry-temperature"), default=None,
                   help="entry temperature [°C] of rows that give none (25)")  # fmt: skip
    _old_temperature_option(p)
    p.add_argument("--semi-axes", default=None, help="explicit Hertz ellipse a,b [mm] instead of profiles")
    _add_profile_options(p)
    p.add_argument("--fit", default=None, help="parameters to fit, e.g. mu0,A,B (default all not fixed)")
    p.add_argument("--fixed", default=None, help="parameters held fixed, e.g. kA=0.3,kS=0.1")
    p.add_argument("--bounds", default=None, help="bounds replacing the defaults, e.g. mu0=0.1:0.6,B=0:2")
    p.add_argument("--starts", type=_int("starts"), default=None, help="number of starts of the fit (default 4)")
    p.add_argument("--config", default=None, help="TOML with fit, fixed, bounds, start, starts")
    p.add_argument("--name", default=None, help="name of the parameter set written (default DATA-MODEL)")
    p.add_argument("--out", default=None, help="directory for NAME.toml, NAME.png and NAME_fit.csv")
    p.add_argument("--plot", default=None, help="figure of data, fit and residuals")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(func=_cmd_calibrate)


def _pairs(text, what, parse):
    """``k=v,k=v`` → dict (one readable line when malformed)."""
    out = {}
    for item in (t.strip() for t in str(text).split(",") if t.strip()):
        if "=" not in item:
            raise WheelRailError(f"--{what} {text!r}: give name=value pairs separated by commas")
        k, v = (x.strip() for x in item.split("=", 1))
        try:
            out[k] = parse(v)
        except ValueError:
            raise WheelRailError(f"--{what} {text!r}: {v!r} is not understood") from None
    return out


def _calibration_config(args) -> dict:
    """fit, fixed, bounds, start from a TOML (``--config``) overridden by the command line."""
    cfg = {}
    if args.config:
        import tomllib

        from wheelrail._io import read_text

        try:
            cfg = tomllib.loads(read_text(args.config, "calibration config"))
        except tomllib.TOMLDecodeError as exc:
            raise WheelRailError(f"{args.config}: not valid TOML ({exc})") from None
        unknown = set(cfg) - {"fit", "fixed", "bounds", "start", "starts"}
        if unknown:
            raise WheelRailError(
                f"{args.config}: unknown key(s) {', '.join(sorted(unknown))}; valid: fit, fixed, bounds, start, starts"
            )
        _check_config(cfg, args.config)
    if args.fit:
        cfg["fit"] = [t.strip() for t in args.fit.split(",") if t.strip()]
    if args.fixed:
        cfg["fixed"] = _pairs(args.fixed, "fixed", float)
    if args.bounds:
        cfg["bounds"] = _pairs(args.bounds, "bounds", lambda v: tuple(float(x) for x in v.split(":")))
    if args.starts is not None:
        cfg["starts"] = args.starts
    if "starts" in cfg and not 1 <= cfg["starts"] <= 1000:
        raise WheelRailError(f"starts = {cfg['starts']} must be a whole number in [1, 1000] (starts of the fit)")
    return cfg


def _check_config(cfg: dict, where) -> None:
    """Each key of a calibration config with the type it must have (a string where a list is meant was read
    letter by letter)."""

    def numbers(v, n=None):
        ok = isinstance(v, list) and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)
        return ok and (n is None or len(v) == n)

    if isinstance(cfg.get("fit"), str):
        cfg["fit"] = [t.strip() for t in cfg["fit"].split(",") if t.strip()]
    checks = {
        "fit": (lambda v: isinstance(v, list) and v and all(isinstance(x, str) for x in v), 'a list of names'),
        "fixed": (lambda v: isinstance(v, dict) and numbers(list(v.values())), "a table of numbers, e.g. {kS = 0.4}"),
        "bounds": (lambda v: isinstance(v, dict) and all(numbers(b, 2) for b in v.values()), "a table of [lo, hi]"),
        "start": (lambda v: isinstance(v, dict) and numbers(list(v.values())), "a table of numbers"),
        "starts": (lambda v: isinstance(v, int) and not isinstance(v, bool), "a whole number"),
    }  # fmt: skip
    for key, (ok, what) in checks.items():
        if key in cfg and not ok(cfg[key]):
            raise WheelRailError(f"{where}: {key} = {cfg[key]!r} must be {what}")


def _set_name(name: str) -> str:
    """The name of the set written into --out: a plain file stem (no folder, no '..'), so that every file lands
    in --out."""
    import os

    seps = [c for c in (os.sep, os.altsep, "\x00") if c]
    if not name or name in (".", "..") or any(c in name for c in seps) or name.startswith("."):
        raise WheelRailError(
            f"--name {name!r}: give a plain name (no folders, not starting with '.'); the files go into --out"
        )
    return name


def _grid(args) -> dict:
    from wheelrail.inputs import check_fields

    return check_fields({k: v for k, v in (("nx", args.nx), ("ny", args.ny)) if v is not None}, ("model",))


def _cmd_calibrate(args):
    from pathlib import Path

    from wheelrail.calibration import Measurements, calibrate
    from wheelrail.inputs import calibration_from_fields, contact_from_fields

    if args.out:
        from wheelrail._io import ensure_directory

        ensure_directory(args.out)
    if args.plot:
        _writable(args.plot, figure=True)
    name = _set_name(args.name or f"{Path(args.data).stem}-{args.model}")  # checked before the fit
    cfg = _calibration_config(args)
    _entry_temperature_needs_ecf(args, args.model)
    if args.params is not None and args.model != "ecf":
        raise WheelRailError("--params names the ECF set a fit starts from; polach and fastsim start from --config")
    data = Measurements.from_csv(args.data)
    contact = contact_from_fields(_fields(args, "contact"))
    conditions = calibration_from_fields(
        {k: v for k, v in (("speed_kmh", args.speed), ("entry_temperature_C", args.entry_temperature)) if v is not None}
    )
    result = calibrate(
        args.model,
        data,
        contact,
        **conditions,
        fit=tuple(cfg["fit"]) if cfg.get("fit") else None,
        fixed=cfg.get("fixed"),
        bounds={k: tuple(v) for k, v in cfg.get("bounds", {}).items()},
        start=cfg.get("start"),
        starts=int(cfg.get("starts", 4 if args.model != "ecf" else 1)),
        base_set=args.params,
        **_grid(args),
    )
    for note in result.warnings:
        print(f"wheelrail: warning: {note}", file=sys.stderr)
    if args.out:
        from wheelrail._io import write_atomic, write_csv
        from wheelrail.provenance import comment_lines, record

        out = Path(args.out)
        write_atomic(out / f"{name}.toml", result.to_toml(name))
        write_csv(
            out / f"{name}_fit.csv",
            [
                ("creepage", "%", result.data.creepage * 100),
                ("mu_measured", "1", result.data.mu),
                ("mu_fit", "1", result.fit_mu),
                ("residual", "1", result.fit_mu - result.data.mu),
                ("weight", "1", result.data.weight),
            ],
            comment=comment_lines(record(title=f"wheelrail calibration of {args.model}: data and fit")),
        )
        from wheelrail.plotting.calibration import plot_calibration

        plot_calibration(result, out / f"{name}.png")
    if args.plot:
        from wheelrail.plotting.calibration import plot_calibration

        plot_calibration(result, args.plot)
    if args.json:
        print(to_json(result.summary(), indent=2))
    else:
        print(
            f"{args.model} fitted to {result.n_points} points ({len(result.per_curve)} curve(s)): "
            f"RMS {result.rms:.4g}, bias {result.bias:+.3g}, {'converged' if result.converged else 'NOT converged'}"
        )
        ci = result.summary()["ci95"]
        for k, v in result.parameters.items():
            how = f"± {ci[k]:.3g} (95 %)" if k in ci else "(fixed)" if k in result.fixed else "(not fitted)"
            print(f"  {k:14s} {v:10.5g}  {how}")
        if args.out:
            print(
                f"  written to {args.out}/: {name}.toml (use --params {args.out}/{name}.toml), {name}.png, "
                f"{name}_fit.csv"
            )
    return 0 if result.converged else 1
