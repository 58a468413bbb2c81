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
    from wheelrail.normal import hertz_from_radii, solve_contact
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
        nc = solve_contact(
            load,
            args.wheel,
            args.rail,
            dy=args.dy * 1e-3,
            method=args.method,
            roll=args.roll * 1e-3,
            track=_track(args),
            epsilon=args.epsilon,
            smooth=args.smooth,
        )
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


def _cmd_profiles(args):
    from wheelrail.profiles import builtin_profiles

    for name, desc in builtin_profiles().items():
        print(f"{name:12s} {desc}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from wheelrail import __version__

    parser = _Parser(prog="wheelrail", description="Wheel–rail rolling contact and adhesion, transient and hot.")
    parser.add_argument("--version", action="version", version=f"wheelrail {__version__}")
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

    p = sub.add_parser("profiles", help="list the built-in profiles")
    p.set_defaults(func=_cmd_profiles)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``wheelrail`` command."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except WheelRailError as exc:
        msg = str(exc).replace("\n", " ")
        print(f"wheelrail: error: {msg}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("wheelrail: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
