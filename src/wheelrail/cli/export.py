"""``wheelrail export``."""

from __future__ import annotations

import sys

from wheelrail._io import to_json
from wheelrail.cli._common import (
    _add_model_options,
    _add_profile_options,
    _add_stop_options,
    _fields,
    _friction,
    _map_progress,
    _num,
    _progress,
    _stop_fields,
    _writable,
)
from wheelrail.errors import InputError


def add_parser(sub, name: str, help: str) -> None:
    """The ``wheelrail export`` subcommand's options."""
    p = sub.add_parser(name, help=help)
    esub = p.add_subparsers(dest="what", metavar="WHAT", required=True)
    t = esub.add_parser("table", help="the adhesion map mu(creepage, speed, entry temperature) as netCDF and CSV")
    t.add_argument("--out", required=True, help="path of the table without extension: writes OUT.nc and OUT.csv")
    t.add_argument("--format", default="nc,csv", help="nc, csv or both (default nc,csv)")
    t.add_argument("--speed-max", type=_num("speed"), default=300.0, help="top speed of the table [km/h] (300)")
    t.add_argument("--ambient", type=_num("ambient temperature"), default=25.0,
                   help="lowest entry temperature, the water's on a wet rail [°C] (25)")  # fmt: skip
    t.add_argument("--tolerance", type=_num("map tolerance"), default=0.003,
                   help="nodes until linear interpolation is within this of the model, |dmu| (0.003)")  # fmt: skip
    t.add_argument(
        "--lateral",
        default="0",
        help="lateral creepage nodes [%%] (range or list): a combined table Fx/N, Fy/N, Mz/N instead",
    )
    t.add_argument("--spin", default="0", help="spin nodes [1/m] (range or list): a combined table")
    t.add_argument(
        "--creepage",
        default=None,
        help="creepage nodes of a combined table [%%] (default 0,0.1,0.2,0.5,1,2,3,5,10,20,30)",
    )
    t.add_argument("--speeds", default=None,
                   help="speed nodes of a combined table [km/h] (list; default --speed-max); entry temperature "
                   "--ambient")  # fmt: skip
    t.add_argument("--mu", type=_num("mu"), default=None, help="FASTSIM/exact friction coefficient mu0 [-]")
    t.add_argument("--falling", default=None, help="FASTSIM/exact falling friction A,B (B in s/m)")
    t.add_argument("--semi-axes", default=None, help="explicit Hertz ellipse a,b [mm] instead of profiles")
    _add_profile_options(t)
    _add_model_options(t)
    t.add_argument("--json", action="store_true", help="print the table's axes, error and files as JSON")
    t.set_defaults(func=_cmd_export_table)
    f = esub.add_parser("fmu", help="an FMI 2.0 co-simulation FMU: the contact element or the braked wheelset")
    fsub = f.add_subparsers(dest="kind", metavar="KIND", required=True)
    fc = fsub.add_parser("contact", help="one contact: (v, v_wheel, N, eta, phi, T_entry) -> (Fx, Fy, Mz, mu, T_max)")
    fc.add_argument("--out", required=True, help="the FMU to write (.fmu)")
    _add_profile_options(fc)
    _add_model_options(fc)
    fc.set_defaults(func=_cmd_export_fmu)
    fw = fsub.add_parser(
        "wheelset", help="the braked vehicle with its WSP: demand -> speeds, creepages, forces, valves"
    )
    fw.add_argument("--out", required=True, help="the FMU to write (.fmu)")
    g = fw.add_argument_group("the stop")
    g.add_argument("--speed", type=_num("speed"), default=None, help="initial speed [km/h] (default 300)")
    g.add_argument("--demand", type=_num("demand"), default=None,
                   help="the demand input's start value [m/s^2] (default 1.0)")  # fmt: skip
    g.add_argument("--track", default=None, help="TOML of rail conditions along the track")
    g.add_argument("--temperature", type=_num("temperature"), default=None, help="ambient temperature [°C] (25)")
    _add_stop_options(fw)
    fw.set_defaults(func=_cmd_export_fmu)


def _cmd_export_table(args) -> int:
    """The adhesion map of a model on a contact, written as a lookup table (wheelrail.dynamics.table_export)."""
    from pathlib import Path

    from wheelrail.dynamics import MapAxes, build_map
    from wheelrail.dynamics.table_export import check_formats, write_table
    from wheelrail.inputs import check_fields, contact_from_fields, model_from_fields

    formats = check_formats(f.strip() for f in args.format.split(",") if f.strip())  # before the map is built
    params = _friction(args) if (args.mu is not None or args.falling is not None) else None
    model = model_from_fields(_fields(args, "model"), params=params)
    contact = contact_from_fields(_fields(args, "contact"))
    check_fields({"speed_kmh": args.speed_max, "ambient_C": args.ambient}, ("scenario",))
    out = Path(args.out)
    if not out.name or out.name in (".", "..") or args.out.endswith(("/", "\\")):
        raise InputError(f"--out {args.out!r} names a folder: give the table's path without extension, e.g. "
                         f"{Path(args.out) / 'map'}")  # fmt: skip
    from wheelrail._io import ensure_directory

    ensure_directory(out.resolve().parent)  # the table's folder is made, as --out DIR makes a run's
    for ext in formats:
        _writable(out.with_name(out.name + f".{ext}"))
    if args.lateral != "0" or args.spin != "0":
        return _export_combined(args, model, contact, formats, out)
    for name in ("creepage", "speeds"):
        if getattr(args, name) is not None:
            raise InputError(f"--{name} sets the nodes of a combined table: give --lateral or --spin with it (the "
                             "adhesion map places its own nodes)")  # fmt: skip
    amap = build_map(model, contact, MapAxes(tolerance=args.tolerance), ambient=args.ambient,
                     top_speed=args.speed_max / 3.6, progress=_map_progress())  # fmt: skip
    paths = write_table(amap, out, formats)
    info = {
        "files": {k: str(v) for k, v in paths.items()},
        "nodes": {
            "creepage": len(amap.axes.creepage),
            "speed": len(amap.axes.speed),
            "entry_temperature": len(amap.axes.temperature),
        },  # fmt: skip
        "tolerance": amap.axes.tolerance,
        "max_error": amap.meta.get("max_error"),
    }
    if args.json:
        print(to_json(info, indent=2))
    else:
        n = info["nodes"]
        print(f"adhesion table of {model.model} ({model.params or 'default'}): {n['creepage']} creepages x "
              f"{n['speed']} speeds x {n['entry_temperature']} entry temperatures, measured error |dmu| <= "
              f"{info['max_error']:.2g}; written {', '.join(info['files'].values())}")  # fmt: skip
    return 0


def _cmd_export_fmu(args) -> int:
    """``export fmu contact|wheelset``: the element built from the command's fields (wheelrail.fmu.export_fmu)."""
    from wheelrail.fmu import export_fmu
    from wheelrail.inputs import check_fields

    if args.kind == "contact":
        fields = check_fields(_fields(args, "contact", "model"), ("contact", "model"))
    else:
        fields = _stop_fields(args)  # (checked where the stop is built from them)
    path = export_fmu(args.kind, fields, args.out, progress=_map_progress() if args.kind == "wheelset" else None)
    print(f"wheelrail {args.kind} FMU (FMI 2.0 co-simulation) written to {path}; it runs in a Python with wheelrail "
          "installed (docs/fmu.md)")  # fmt: skip
    return 0


def _export_combined(args, model, contact, formats, out) -> int:
    """``export table --lateral/--spin``: F/N on the full grid of the given nodes (table_export.combined_table)."""
    from wheelrail.dynamics.table_export import combined_table, write_combined_table
    from wheelrail.inputs import check_fields
    from wheelrail.units import parse_range

    xi = [x / 100 for x in parse_range(args.creepage or "0,0.1,0.2,0.5,1,2,3,5,10,20,30", "--creepage")]
    eta = [x / 100 for x in parse_range(args.lateral, "--lateral")]
    phi = parse_range(args.spin, "--spin")
    speeds = parse_range(args.speeds, "--speeds") if args.speeds is not None else [args.speed_max]
    for v in speeds:
        check_fields({"speed_kmh": v}, ("scenario",))
    t_entry = args.ambient if model.resolve().has_temperature else None
    table = combined_table(model, contact, xi, eta, phi, [v / 3.6 for v in speeds], entry_temperature=t_entry,
                           progress=_progress("table"))  # fmt: skip
    paths = write_combined_table(table, out, formats)
    if not table.meta["converged"]:
        print("wheelrail: warning: the model's iteration did not converge at some nodes of the table", file=sys.stderr)
    info = {
        "files": {k: str(v) for k, v in paths.items()},
        "nodes": {d: len(a) for d, a in zip(("creepage", "lateral_creepage", "spin", "speed"), table.axes)},
        "entry_temperature_C": table.meta["entry_temperature"],
        "max_error": table.meta["max_error"],
    }
    if args.json:
        print(to_json(info, indent=2))
    else:
        n = " x ".join(f"{k} {v}" for k, v in info["nodes"].items())
        print(
            f"combined creep-force table of {model.model} ({model.params or 'default'}): {n} nodes, measured "
            f"error |d(F/N)| <= {info['max_error']:.2g}; written {', '.join(info['files'].values())}"
        )
    return 0
