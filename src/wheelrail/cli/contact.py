"""``wheelrail contact``."""

from __future__ import annotations

import math
import sys

from wheelrail._io import to_json
from wheelrail.cli._common import (
    _add_profile_options,
    _default,
    _fields,
    _int,
    _writable,
)
from wheelrail.errors import WheelRailError


def add_parser(sub, name: str, help: str) -> None:
    """The ``wheelrail contact`` subcommand's options."""
    p = sub.add_parser(name, help=help)
    _add_profile_options(p)
    h = p.add_argument_group("pure Hertz case from radii (no profiles)")
    h.add_argument("--wheel-radius", default=None, help="wheel rolling radius [m]")
    h.add_argument("--wheel-profile-radius", default="inf", help="transverse wheel radius [m] (default inf: cone)")
    h.add_argument("--rail-crown-radius", default=None, help="transverse rail-head radius [m]")
    p.add_argument("--nx", dest="plot_nx", type=_int("nx"), default=60, help="grid cells per strip for the plot")
    p.add_argument("--ny", dest="plot_ny", type=_int("ny"), default=25, help="strips for the plot")
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    p.add_argument("--plot", default=None, help="write a figure of profiles, patch and pressure (PNG/PDF)")
    p.set_defaults(func=_cmd_contact)


def _cmd_contact(args):
    from wheelrail.inputs import contact_from_fields

    if args.plot:
        _writable(args.plot, figure=True)
    if args.wheel_radius is not None or args.rail_crown_radius is not None:
        nc = _hertz_from_radii(args)
    else:
        nc = contact_from_fields(_fields(args, "contact")).solve()
    summary = nc.summary()
    for note in summary["warnings"]:
        print(f"wheelrail: warning: {note}", file=sys.stderr)
    if args.plot:
        from wheelrail.plotting.contact import plot_contact

        plot_contact(nc, args.plot, nx=args.plot_nx, ny=args.plot_ny)
    if args.json:
        print(to_json(summary, indent=2))
    else:
        _print_contact(summary)
    return 0


def _hertz_from_radii(args):
    from wheelrail.normal import hertz_from_radii
    from wheelrail.units import parse_length, parse_load

    if args.method not in (None, "hertz"):
        raise WheelRailError("--wheel-radius/--rail-crown-radius give a pure Hertz case: use --method hertz")
    if args.wheel_radius is None or args.rail_crown_radius is None:
        raise WheelRailError("a pure Hertz case needs both --wheel-radius and --rail-crown-radius [m]")
    ignored = [f"--{d.replace('_', '-')}" for d in _HERTZ_IGNORES if getattr(args, d, None) is not None]
    if ignored:
        raise WheelRailError(
            f"{', '.join(ignored)} would be ignored: a pure Hertz case from radii has no profiles or track "
            "(drop them, or drop --wheel-radius/--rail-crown-radius)"
        )
    radii = {}
    for opt, lo, hi in (
        ("wheel_radius", 0.1, 1.5),
        ("rail_crown_radius", 0.01, 10.0),
        ("wheel_profile_radius", 0.01, 1e3),
    ):
        v = parse_length(getattr(args, opt), "m", opt.replace("_", "-"))
        if v is not None and math.isfinite(v) and not lo <= abs(v) <= hi:
            hint = " (the radii are in m: did you give mm?)" if abs(v) > hi else ""
            raise WheelRailError(
                f"--{opt.replace('_', '-')} {v:g} m is outside a wheel-rail contact's {lo:g}-{hi:g} m{hint}"
            )
        radii[opt] = v
    return hertz_from_radii(
        parse_load(args.load if args.load is not None else _default("load")),
        radii["wheel_radius"],
        radii["rail_crown_radius"],
        radii["wheel_profile_radius"],
    )


#: contact options that a pure Hertz case from radii cannot use
_HERTZ_IGNORES = (
    "wheel", "rail", "wheel_columns", "rail_columns", "dy", "roll", "roll_axis", "yaw", "load_direction", "element",
    "patch_separation", "patch_combination", "epsilon", "gauge",
    "gauge_height", "cant", "flange_back", "flange_back_pos", "nominal_radius", "smooth", "interpolation",
)  # fmt: skip


def _print_contact(s):
    print(
        f"normal contact ({s['method']}), normal load {s['normal_load_N'] / 1e3:.3f} kN "
        f"(vertical {s['vertical_load_N'] / 1e3:.3f} kN)"
    )
    print(f"  approach            {s['approach_m'] * 1e6:10.3f} µm")
    print(f"  contact area        {s['area_m2'] * 1e6:10.2f} mm²   ({s['n_patches']} patch(es))")
    print(f"  length L x width W  {s['length_m'] * 1e3:6.3f} x {s['width_m'] * 1e3:.3f} mm (main patch)")
    print(f"  p_max               {s['p_max_Pa'] / 1e6:10.1f} MPa")
    print(f"  equivalent ellipse  a_e {s['a_e_m'] * 1e3:.3f} mm, b_e {s['b_e_m'] * 1e3:.3f} mm")
    print(f"  Kalker c11 c22 c23 c33  {s['c11']:.3f} {s['c22']:.3f} {s['c23']:.3f} {s['c33']:.3f}")
    print(f"  flexibilities L1 L2 L3  {s['L1_m_per_Pa']:.4g} {s['L2_m_per_Pa']:.4g} {s['L3_m_per_Pa']:.4g} m/Pa")
    print(f"  contact angle       {math.degrees(s['contact_angle_rad']):10.3f}°")
    print(f"  rolling radius      {s['rolling_radius_m'] * 1e3:10.2f} mm")
    if "contact_region" in s:
        print(f"  wheel region        {s['contact_region']}")
        print(f"  rail cant applied   {_slope_text(s['cant_applied'])} ({s['cant_source']})")
    if s["n_patches"] > 1:
        for k, p in enumerate(s["patches"]):
            print(
                f"  patch {k + 1}: s = {p['y_min_m'] * 1e3:.2f}..{p['y_max_m'] * 1e3:.2f} mm, "
                f"load {p['normal_load_N'] / 1e3:.3f} kN, p_max {p['p_max_Pa'] / 1e6:.0f} MPa"
            )


def _slope_text(v):
    return "0" if not v else f"1:{1 / v:.4g}"
