"""``wheelrail curve``."""

from __future__ import annotations

import sys

from wheelrail._io import to_json
from wheelrail.cli._common import (
    _add_model_options,
    _add_profile_options,
    _entry_temperature_needs_ecf,
    _fields,
    _friction,
    _num,
    _nums,
    _old_temperature_option,
    _progress,
    _warn_unconverged,
    _writable,
)
from wheelrail.errors import WheelRailError


def add_parser(sub, name: str, help: str) -> None:
    """The ``wheelrail curve`` subcommand's options."""
    p = sub.add_parser(name, help=help)
    p.add_argument(
        "--speed", type=_nums("speed"), default=[300.0], help="vehicle speed [km/h], one or a comma list (default 300)"
    )
    p.add_argument(
        "--creepage",
        default=None,
        help="longitudinal creepages [%%]: start:stop:step or a comma list (default 0:30:0.1, or 0 when --lateral "
        "or --spin is the running variable)",
    )
    p.add_argument("--lateral", default="0", help="lateral creepage eta [%%]: one value or a range (default 0)")
    p.add_argument("--spin", default="0", help="spin creepage phi [1/m]: one value or a range (default 0)")
    p.add_argument(
        "--entry-temperature",
        type=_nums("entry-temperature"),
        default=None,
        help="temperature of the surfaces (and of the water) entering the contact [°C], one or a comma list "
        "(default 25; models with a temperature only)",
    )
    _old_temperature_option(p)
    p.add_argument("--mu", type=_num("mu"), default=None, help="FASTSIM friction coefficient mu0 [-] (default 0.3)")
    p.add_argument("--falling", default=None, help="FASTSIM falling friction A,B (B in s/m), Polach's form")
    from wheelrail.tangential.fastsim import FASTSIM_BOUNDS

    p.add_argument(
        "--bound",
        choices=list(FASTSIM_BOUNDS),
        default=None,
        help="FASTSIM traction bound: parabolic (Kalker's, default) or pressure (the grid's own)",
    )
    p.add_argument("--semi-axes", default=None, help="explicit Hertz ellipse a,b [mm] instead of profiles")
    _add_profile_options(p)
    _add_model_options(p)
    p.add_argument("--out", default=None, help="write the curve as CSV")
    p.add_argument("--plot", default=None, help="write a figure (PNG/PDF)")
    p.add_argument(
        "--json",
        action="store_true",
        help="print JSON arrays: creepage_pct, mu, Fx_N, Fy_N, Mz_Nm, T_max_C, tau_max_MPa, converged",
    )
    p.set_defaults(func=_cmd_curve)


def _cmd_curve(args):
    import numpy as np

    from wheelrail.inputs import contact_from_fields, curve_from_fields, model_from_fields
    from wheelrail.simulation.curves import creep_table, curve_to_csv, curve_to_json, curves_to_csv
    from wheelrail.units import parse_range

    if args.out:
        _writable(args.out)
    if args.plot:
        _writable(args.plot, figure=True)
    params = None
    if args.mu is not None or args.falling is not None:
        params = _friction(args)
    options = None
    if args.bound is not None:
        if args.model != "fastsim":  # (FASTSIM's own option)
            raise WheelRailError("--bound sets FASTSIM's traction bound: use it with --model fastsim")
        options = {"bound": args.bound}
    model = model_from_fields(_fields(args, "model"), params=params, options=options)
    _entry_temperature_needs_ecf(args, model.model)
    contact = contact_from_fields(_fields(args, "contact"))
    given = {"speed_kmh": args.speed, "lateral_pct": parse_range(args.lateral, "--lateral"),
             "spin_per_m": parse_range(args.spin, "--spin")}  # fmt: skip
    if args.entry_temperature is not None:
        given["entry_temperature_C"] = args.entry_temperature
    run = curve_from_fields(given, model)
    speeds, temperatures = run["speeds"], run["entry_temperatures"]
    lateral, spin = run["lateral_creepage"], run["spin"]
    if getattr(contact, "yaw", 0.0):
        if len(speeds) > 1:
            raise WheelRailError("--yaw sets the creepages from one wheelset speed: give one --speed")
        setup, contact = contact, contact.solve()  # solved once: its geometry gives the creepages, the curve too
        lateral, spin = _yaw_creepages(args, setup, contact, speeds[0])
    elif len(speeds) * len(temperatures) > 1:
        contact = contact.solve()  # one normal contact for every curve
    default = "0" if max(len(lateral), len(spin)) > 1 else "0:30:0.1"
    creepages = curve_from_fields({"creepage_pct": parse_range(args.creepage or default, "creepage")})["creepages"]
    tables = [
        creep_table(
            model,
            creepages,
            v,
            contact,
            entry_temperature=t,
            progress=_progress("curve"),
            lateral_creepage=lateral,
            spin=spin,
        )
        for v in speeds
        for t in temperatures
    ]
    many = len(tables) > 1
    if args.out:
        (curves_to_csv if many else curve_to_csv)(tables if many else tables[0], args.out)
    combined = bool(np.any(tables[0].lateral_creepage != 0) or np.any(tables[0].spin != 0))
    if args.plot:
        from wheelrail.plotting.curves import plot_creep_curve, plot_force_curve

        (plot_force_curve if combined else plot_creep_curve)([ds.to_dataset() for ds in tables], args.plot)
    conv = np.concatenate([ds.converged.astype(bool) for ds in tables])
    _warn_unconverged(int((~conv).sum()), conv.size, "points")
    import json

    notes = dict.fromkeys(n for ds in tables for n in json.loads(ds.attrs.get("validity_notes", "[]")))
    for note in notes:
        print(f"wheelrail: warning: {note}", file=sys.stderr)
    if args.json:
        print(to_json({"curves": [curve_to_json(ds) for ds in tables]} if many else curve_to_json(tables[0])))
        return 0
    for ds in tables:
        print(_curve_line(ds, combined))
    return 0


def _curve_line(ds, combined: bool) -> str:
    """One line saying what a creep or force curve reached."""
    import numpy as np

    from wheelrail.analysis.extrema import loading_points

    speed = ds.attrs["vehicle_speed"] * 3.6
    from wheelrail.tangential.models import TANGENTIAL_MODELS

    hot = TANGENTIAL_MODELS[ds.attrs["model"]].info["temperature"]
    temp = f", entry {ds.attrs['entry_temperature']:g} °C" if hot else ""
    if combined:
        run = ds.attrs["running"]
        unit = {"creepage": "%", "lateral_creepage": "%", "spin": "1/m"}[run]
        scale = 1.0 if run == "spin" else 100.0
        x = ds[run] * scale
        load = ds.attrs["grid_load"]
        mz = float(ds.Mz[-1])
        mz_text = f"Mz {mz:.4g} N m" if np.isfinite(mz) else f"no Mz ({ds.attrs['model']} gives none)"
        span = f"{x[0]:g}…{x[-1]:g}" if x.size > 1 else f"{x[0]:g}"
        return (
            f"{ds.attrs['model']} force curve, {x.size} point{'s' * (x.size > 1)} along {run} {span} {unit}, "
            f"{speed:g} km/h, load {ds.attrs['normal_load'] / 1e3:.2f} kN: at the last point "
            f"Fx/N {float(ds.Fx[-1]) / load:.4f}, Fy/N {float(ds.Fy[-1]) / load:.4f}, {mz_text}"
        )
    i = int(np.argmax(ds.mu))
    line = (
        f"{ds.attrs['model']} creep curve, {ds.size} points, {speed:g} km/h{temp}, "
        f"load {ds.attrs['normal_load'] / 1e3:.2f} kN: max mu {float(ds.mu[i]):.4f} at "
        f"{float(ds.creepage[i]) * 100:.2f} %"
    )
    a = loading_points(ds.creepage, ds.mu)["A"]
    if a is not None and a != i:
        line += f"; first peak {float(ds.mu[a]):.4f} at {float(ds.creepage[a]) * 100:.2f} %"
    return line


def _yaw_creepages(args, setup, nc, speed):
    """Lateral creepage and spin of the right wheel of a free-rolling wheelset yawed by ``--yaw`` at the solved
    contact ``nc`` of the set-up's profiles (the wheelset kinematics of wheelrail.tangential.wheelset)."""
    from wheelrail.tangential.wheelset import WheelsetMotion, contact_creepages

    if args.lateral != "0" or args.spin != "0":
        raise WheelRailError(
            "--yaw sets the lateral creepage and the spin from the wheelset: leave out --lateral/--spin"
        )
    geo = getattr(nc, "geometry", None)
    if geo is None:
        raise WheelRailError("--yaw needs a contact from profiles (the contact angle and radius come from them)")
    motion = WheelsetMotion(speed, yaw=setup.yaw, nominal_radius=setup.track.nominal_radius)
    _, eta, phi = contact_creepages(motion, geo.rolling_radius, geo.contact_angle, abs(geo.y_contact), "right")
    return [eta], [phi]
