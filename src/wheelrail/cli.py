"""Command-line interface: a thin skin over the Python API.

The CLI parses, turns the options into fields in user units (mm, km/h, %, °C, kN; labelled in every option's
help), lets :mod:`wheelrail.inputs` convert them once, calls the API and prints. It checks nothing the API checks;
every :class:`~wheelrail.errors.WheelRailError` becomes one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import math
import sys

from wheelrail._io import to_json
from wheelrail.errors import InputError, WheelRailError

__all__ = ["main", "build_parser"]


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


def _nums(name):
    """argparse type of a comma list of finite numbers."""

    one = _num(name)

    def conv(text):
        parts = [t for t in str(text).split(",") if t.strip()]
        try:
            return [one(t) for t in parts] if parts else one("")
        except argparse.ArgumentTypeError:
            raise argparse.ArgumentTypeError(
                f"{name} {text!r} is not a number or a comma list of finite numbers"
            ) from None

    return conv


def _int(name):
    def conv(text):
        try:
            return int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} {text!r} is not a whole number") from None

    return conv


def _default(field):
    from wheelrail.inputs import field_defaults

    v = field_defaults(stop=False)[field]  # (the options' help names contact defaults only)
    return "none" if v is None else f"{v:g}" if isinstance(v, float) else str(v)


# ---- options -> fields -------------------------------------------------------------------------------------
#: CLI option dest -> field of wheelrail.inputs
_FIELD_OF = {
    "speed": "speed_kmh",
    "deceleration": "deceleration_mps2",
    "temperature": "ambient_C",
    "dt": "time_step_s",
    "programme": "programme",
    "max_creepage": "max_creepage_pct",
    "duration": "duration_s",
    "limit": "limit_pct",
    "limit_mode": "limit_mode",
    "load": "load",
    "wheel": "wheel",
    "rail": "rail",
    "dy": "dy_mm",
    "roll": "roll_mrad",
    "roll_axis": "roll_axis",
    "yaw": "yaw_mrad",
    "load_direction": "load_direction",
    "element": "element_mm",
    "patch_separation": "patch_separation_mm",
    "patch_combination": "patch_combination_mm",
    "method": "method",
    "epsilon": "epsilon",
    "smooth": "smooth_m3",
    "interpolation": "interpolation",
    "wheel_columns": "wheel_columns",
    "rail_columns": "rail_columns",
    "semi_axes": "semi_axes_mm",
    "gauge": "gauge_mm",
    "gauge_height": "gauge_height_mm",
    "cant": "cant",
    "flange_back": "flange_back_mm",
    "flange_back_pos": "flange_back_pos_mm",
    "nominal_radius": "nominal_radius_mm",
    "model": "model",
    "params": "params",
    "nx": "nx",
    "ny": "ny",
    "thermal_memory": "thermal_memory",
    "max_iterations": "max_iterations",
    "demand": "demand_mps2",
    "demand_file": "demand_file",
    "controller": "controller",
    "target_creepage": "target_creepage_pct",
    "track": "track",
    "axles": "axles",
    "cars": "cars",
    "inertia": "inertia_kgm2",
    "gradient": "gradient_permille",
    "ground_speed": "ground_speed",
    "rail_heating": "rail_heating",
    "creepage_step": "creepage_step",
    "period": "period_ms",
    "wsp": "wsp",
    "ideal_actuator": "ideal_actuator",
    "actuator": "actuator",
    "demand_mass": "demand_mass",
    "sensor_resolution": "sensor_resolution_mps",
    "sensor_noise": "sensor_noise_mps",
    "radar": "radar",
    "radar_noise": "radar_noise_mps",
    "map_tolerance": "map_tolerance",
    "sand_axles": "sand_axles",
    "sand_effect": "sand_effect",
    "direct": "direct",
}


def _fields(args, *groups) -> dict:
    from wheelrail.inputs import FIELDS

    out = {}
    for dest, name in _FIELD_OF.items():
        v = getattr(args, dest, None)
        if v is not None and FIELDS[name].group in groups:
            out[name] = v
    return out


def _add_profile_options(p):
    from wheelrail.normal import NORMAL_METHODS

    g = p.add_argument_group("contact: profiles and wheelset/track geometry")
    g.add_argument(
        "--load", default=None, help=f"wheel load: 68670 [N], 68.67kN, 7t or 14t-axle (default {_default('load')} N)"
    )
    g.add_argument("--method", choices=NORMAL_METHODS.names(), default=None, help="normal-contact method (default kp)")
    g.add_argument(
        "--epsilon", type=_num("epsilon"), default=None, help="KP virtual-penetration factor [-] (default 0.55)"
    )
    g.add_argument("--wheel", default=None, help="wheel profile: built-in name or file (default S1002)")
    g.add_argument("--rail", default=None, help="rail profile: built-in name or file (default UIC60, stored canted)")
    g.add_argument("--wheel-columns", default=None, help="columns (from 0) of y and z in a --wheel table, e.g. 1,2")
    g.add_argument("--rail-columns", default=None, help="columns (from 0) of y and z in a --rail table, e.g. 1,2")
    g.add_argument("--dy", type=_num("dy"), default=None, help="lateral wheelset shift [mm] (default 0)")
    g.add_argument(
        "--roll", type=_num("roll"), default=None, help="wheelset roll relative to the rail [mrad] (default 0)"
    )
    g.add_argument(
        "--roll-axis", choices=["wheelset", "datum"], default=None, help="roll about the wheelset centre (default)"
    )
    g.add_argument(
        "--yaw",
        type=_num("yaw"),
        default=None,
        help="wheelset yaw [mrad] (in the exact method's gap; hertz, kp and kpec neglect it and say so)",
    )
    g.add_argument(
        "--load-direction",
        choices=["vertical", "normal"],
        default=None,
        help="the load is the vertical wheel load (default) or normal to the contact plane",
    )
    g.add_argument("--element", type=_num("element"), default=None, help="element size of --method exact [mm] (0.2)")
    g.add_argument("--patch-separation", type=_num("patch separation"), default=None,
                   help="regions closer form one patch, one plane, --method exact [mm] (8: D_SEP)")  # fmt: skip
    g.add_argument("--patch-combination", type=_num("patch combination"), default=None,
                   help="regions closer are combined fully; up to D_SEP they are sub-patches with reduced "
                        "mutual influence, --method exact [mm] (4: D_COMB)")  # fmt: skip
    g.add_argument("--gauge", default=None, help=f"track gauge [mm] (default {_default('gauge_mm')})")
    g.add_argument("--gauge-height", default=None, help="gauge measuring depth below top of rail [mm] (default 14)")
    g.add_argument(
        "--cant", default=None, help="rail cant, e.g. 1:40 or 0 (default: 1:40, or 0 if the rail file is stored canted)"
    )
    g.add_argument("--flange-back", default=None, help="flange-back distance of the wheelset [mm] (default 1360)")
    g.add_argument(
        "--flange-back-pos",
        default=None,
        help="flange-back position in the wheel profile's coordinates [mm] (default: built-in value, "
        "-70 for S1002 and for files)",
    )
    g.add_argument("--nominal-radius", default=None, help="nominal wheel rolling radius [mm] (default 460)")
    g.add_argument(
        "--smooth", type=_num("smooth"), default=None,
        help="lambda of a smoothing spline along the profiles' arc length [m^3] (default: the interpolating spline)",
    )  # fmt: skip
    g.add_argument(
        "--interpolation", choices=["spline", "linear"], default=None,
        help="profiles joined by a cubic spline along their arc length (default, CONTACT's) or by straight lines",
    )  # fmt: skip


def _add_model_options(p, models=True):
    from wheelrail.tangential import TANGENTIAL_MODELS

    g = p.add_argument_group("model")
    if models:
        g.add_argument(
            "--model", choices=TANGENTIAL_MODELS.names(), default=None, help="tangential model (default ecf)"
        )
    g.add_argument(
        "--params",
        default=None,
        help="parameter set: name or .toml file (ecf: wet, wet-isothermal, dry; polach: wet, dry; default wet)",
    )
    g.add_argument("--nx", type=_int("nx"), default=None, help="cells per strip (default 100)")
    g.add_argument("--ny", type=_int("ny"), default=None, help="strips (default 25)")
    g.add_argument("--max-iterations", type=_int("max-iterations"), default=None, help="ECF iteration cap per cell")


def _add_stop_options(p, user_controllers=False):
    """The options a closed-loop stop and a WSP test share: controller, brake, sensors, vehicle, contact, model,
    numerics."""
    from wheelrail.normal import NORMAL_METHODS

    g = p.add_argument_group("controller and brake")
    extra = " or FILE.py:CLASS (your controller)" if user_controllers else ""
    g.add_argument(  # (the name is checked against the registry when the stop is built: the parser need not load it)
        "--controller",
        default=None,
        help=f"wheel-slide protection: a name of wheelrail.dynamics.controllers.CONTROLLERS (none, wsp, ideal, "
        f"and any registered){extra} (default wsp)",
    )
    g.add_argument("--period", type=_num("period"), default=None, help="controller period [ms] (default 10)")
    g.add_argument(
        "--wsp", default=None, help="reference WSP settings in SI units, e.g. slip_dump=0.12,probe_interval=3"
    )
    g.add_argument(
        "--target-creepage", type=_num("target-creepage"), default=None, help="ideal: hold this creepage [%%]"
    )
    g.add_argument(
        "--ideal-actuator", choices=["same", "perfect"], default=None, help="ideal: the brake's own (default) or none"
    )
    g.add_argument("--actuator", default=None, help="brake actuator in SI units, e.g. dead_time=0.3,fill_time=1.5")
    g.add_argument(
        "--demand-mass",
        choices=["equivalent", "translational"],
        default=None,
        help="the demand is on the equivalent mass with the wheelsets' rotation (default) or on the translational",
    )
    g = p.add_argument_group("sensors (what the controller measures)")
    g.add_argument(
        "--sensor-resolution", type=_num("sensor-resolution"), default=None, help="wheel-speed quantisation [m/s]"
    )
    g.add_argument("--sensor-noise", type=_num("sensor-noise"), default=None, help="wheel-speed noise, 1 sigma [m/s]")
    g.add_argument("--radar", action="store_true", default=None, help="a ground-speed sensor is fitted")
    g.add_argument("--radar-noise", type=_num("radar-noise"), default=None, help="its noise, 1 sigma [m/s]")
    g.add_argument(
        "--ground-speed", action="store_true", default=None, help="a radar, and the WSP takes it as its reference"
    )
    v = p.add_argument_group("the vehicle")
    v.add_argument("--axles", type=_int("axles"), default=None, help="axles per car (default 4)")
    v.add_argument("--cars", type=_int("cars"), default=None, help="cars in the train (default 1)")
    v.add_argument("--load", default=None, help="wheel load: N, kN, t or t-axle (default 14t-axle)")
    v.add_argument("--inertia", type=_num("inertia"), default=None, help="wheelset inertia [kg m^2] (default 120)")
    v.add_argument("--gradient", type=_num("gradient"), default=None, help="gradient [permille], uphill positive")
    c = p.add_argument_group("contact and model")
    c.add_argument("--method", choices=NORMAL_METHODS.names(), default=None, help="normal-contact method (default kp)")
    c.add_argument("--wheel", default=None, help="wheel profile (default S1002)")
    c.add_argument("--rail", default=None, help="rail profile (default UIC60)")
    c.add_argument("--dy", type=_num("dy"), default=None, help="lateral shift [mm]")
    _add_model_options(p)
    c.add_argument(
        "--thermal-memory",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="the wheels' slow tread temperature (default off, as everywhere)",
    )
    c.add_argument(
        "--rail-heating",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="the rail keeps the heat of the axles ahead (default on)",
    )
    c.add_argument(
        "--sand-axles", default=None, help="axles that sand a contaminated rail, e.g. 1 or 1,5 (from the front)"
    )
    c.add_argument(
        "--sand-effect", type=_num("sand-effect"), default=None, help="share of the contamination sand takes away [-]"
    )
    n = p.add_argument_group("numerics")
    n.add_argument(
        "--creepage-step", type=_num("creepage-step"), default=None, help="integrator accuracy [-] (default 0.002)"
    )
    n.add_argument(
        "--map-tolerance", type=_num("map-tolerance"), default=None, help="adhesion map tolerance |dmu| (default 0.003)"
    )
    n.add_argument(
        "--direct", action="store_true", default=None, help="the model at every substep, no map (slow: a check)"
    )


#: figure formats the CLI writes (by the file's extension)
FIGURE_FORMATS = ("png", "pdf", "svg", "eps", "ps", "jpg", "jpeg")


def _writable(path, figure: bool = False):
    """Refuse, before any work, an output path that cannot be written (one readable line)."""
    import os
    from pathlib import Path

    p = Path(path)
    if p.is_dir():
        raise WheelRailError(f"cannot write {path}: it is a directory; give a file name")
    parent = p.resolve().parent
    if not parent.is_dir():
        raise WheelRailError(f"cannot write {path}: directory {parent} does not exist")
    if not os.access(parent, os.W_OK) or (p.exists() and not os.access(p, os.W_OK)):
        raise WheelRailError(f"cannot write {path}: permission denied")
    if figure:
        ext = p.suffix.lower().lstrip(".")
        if ext not in FIGURE_FORMATS:
            raise WheelRailError(
                f"cannot write the figure {path}: unknown format {ext or '(none)'!r}; use {', '.join(FIGURE_FORMATS)}"
            )


#: what this run's progress may draw: bars on a terminal, unless --json asks for quiet (set by _run)
_BARS = {"on": None}
#: stages still open (closed before a result is printed)
_OPEN: list = []


def _bars() -> bool:
    return sys.stderr.isatty() if _BARS["on"] is None else _BARS["on"]


def _progress(label, every=1, unit="points"):
    """A stage's ``progress(i, n)`` callback (wheelrail._progress: a tqdm bar with ETA on a terminal, a line per
    long stage otherwise); ``every`` is kept for the callers' rhythm."""
    from wheelrail._progress import Progress

    p = Progress(label, unit=unit, bar=_bars())
    _OPEN.append(p)
    return p


def _close_stages():
    while _OPEN:
        _OPEN.pop().close()


# ---- commands ----------------------------------------------------------------------------------------------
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


def _warn_unconverged(n_bad, n, where):
    if n_bad:
        print(
            f"wheelrail: warning: the ECF temperature iteration did not converge at {n_bad} of {n} {where} "
            "(see 'converged')",
            file=sys.stderr,
        )


def _entry_temperature_needs_ecf(args, model: str) -> None:
    """Only the ECF has an entry temperature: ``--temperature`` for another model would be ignored."""
    from wheelrail.tangential.models import TANGENTIAL_MODELS

    if args.temperature is not None and not TANGENTIAL_MODELS[model].info["temperature"]:
        raise WheelRailError(
            f"--temperature sets the entry temperature of a model with one; the {model} model has none"
        )


def _cmd_curve(args):
    import numpy as np

    from wheelrail.inputs import check_fields, contact_from_fields, model_from_fields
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
    temperatures = [25.0] if args.temperature is None else args.temperature
    speeds = args.speed
    for v in speeds:
        for t in temperatures:
            check_fields({"speed_kmh": v, "ambient_C": t}, ("scenario",))
    lateral = [x / 100 for x in parse_range(args.lateral, "--lateral")]
    spin = parse_range(args.spin, "--spin")
    if getattr(contact, "yaw", 0.0):
        if len(speeds) > 1:
            raise WheelRailError("--yaw sets the creepages from one wheelset speed: give one --speed")
        setup, contact = contact, contact.solve()  # solved once: its geometry gives the creepages, the curve too
        lateral, spin = _yaw_creepages(args, setup, contact)
    elif len(speeds) * len(temperatures) > 1:
        contact = contact.solve()  # one normal contact for every curve
    default = "0" if max(len(lateral), len(spin)) > 1 else "0:30:0.1"
    creepages = [x / 100 for x in parse_range(args.creepage or default, "creepage")]
    tables = [
        creep_table(
            model,
            creepages,
            v / 3.6,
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


def _yaw_creepages(args, setup, nc):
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
    motion = WheelsetMotion(args.speed[0] / 3.6, yaw=setup.yaw, nominal_radius=setup.track.nominal_radius)
    _, eta, phi = contact_creepages(motion, geo.rolling_radius, geo.contact_angle, abs(geo.y_contact), "right")
    return [eta], [phi]


def _friction(args):
    from wheelrail.tangential.models import TANGENTIAL_MODELS

    if args.model is None or not TANGENTIAL_MODELS[args.model].info.get("friction_law"):
        raise WheelRailError("--mu and --falling set a friction law: use them with --model fastsim or exact")
    values = {"mu0": args.mu if args.mu is not None else 0.3}
    if args.falling:
        try:
            A, B = (float(v) for v in args.falling.split(","))
        except ValueError:
            raise WheelRailError(f"--falling {args.falling!r}: give A,B (e.g. 0.4,0.6 with B in s/m)") from None
        values.update(A=A, B=B)
    return values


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


def _map_progress():
    """The adhesion maps' progress on stderr: a line when a build starts (off a terminal too), then the evaluations
    (wheelrail._progress), the build's time and measured error when it ends (:func:`_report_maps`)."""
    from wheelrail._progress import Progress

    state = {}

    def cb(evaluations, _total):
        if evaluations == 0:
            print("wheelrail: building an adhesion map (once: it is cached for later stops) ...", file=sys.stderr)
            state["p"] = Progress("adhesion map", unit="evaluations", bar=_bars())
            _OPEN.append(state["p"])
        elif "p" in state:
            state["p"].update(evaluations)

    return cb


def _report_maps(maps):
    _close_stages()
    for m in maps:
        if not m.meta.get("cached"):
            nodes = " x ".join(str(k) for k in m.meta["nodes"])
            print(
                f"wheelrail: adhesion map built in {m.meta['build_time_s']:.1f} s ({nodes} nodes placed to "
                f"|Δμ| {m.meta['tolerance']:g}); measured error |Δμ| <= {m.meta['max_error']:.4f} at "
                f"{m.meta['check_points']} points in every stratum off the nodes",
                file=sys.stderr,
            )


def _stop_fields(args) -> dict:
    return _fields(args, "scenario", "contact", "model", "stop")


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
        from wheelrail.plotting.stopping import fig_stop

        fig_stop(res).savefig(args.plot, dpi=120)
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
        from wheelrail.plotting.stopping import fig_wsp_test

        fig_wsp_test(result).savefig(args.plot, dpi=120)
    if args.json:
        print(to_json(table, indent=2))
    else:
        print(f"WSP test of {result.controller} (docs/closed-loop.md §9)")
        print(result.markdown())
    return 0


def _cmd_paper(args):
    from wheelrail._io import ensure_directory
    from wheelrail.paper import run_paper

    ensure_directory(args.out)
    from wheelrail._progress import Progress

    stages = {}

    def prog(case, i, n):  # one stage per case: a bar on a terminal, a line for a long case otherwise
        if case not in stages:
            for p in stages.values():
                p.close()
            stages[case] = Progress(f"paper case {case}", total=n, unit="steps", bar=_bars())
        stages[case](i, n)

    cases = args.cases.split(",") if args.cases else None
    summary = run_paper(args.out, progress=prog, cases=cases)
    for p in stages.values():
        p.close()
    if args.json:
        print(to_json(summary, indent=2))
    else:
        print(
            f"reproduced {len(summary['cases'])} cases of the paper in {summary['runtime_s']:.1f} s: "
            f"{args.out}/report.md, report.html, table1.md, figures/"
        )
    return 0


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
    if args.fit:
        cfg["fit"] = [t.strip() for t in args.fit.split(",") if t.strip()]
    if args.fixed:
        cfg["fixed"] = _pairs(args.fixed, "fixed", float)
    if args.bounds:
        cfg["bounds"] = _pairs(args.bounds, "bounds", lambda v: tuple(float(x) for x in v.split(":")))
    if args.starts is not None:
        cfg["starts"] = args.starts
    return cfg


def _grid(args) -> dict:
    from wheelrail.inputs import check_fields

    return check_fields({k: v for k, v in (("nx", args.nx), ("ny", args.ny)) if v is not None}, ("model",))


def _cmd_calibrate(args):
    from pathlib import Path

    from wheelrail.calibration import Measurements, calibrate
    from wheelrail.inputs import contact_from_fields

    if args.out:
        from wheelrail._io import ensure_directory

        ensure_directory(args.out)
    if args.plot:
        _writable(args.plot, figure=True)
    cfg = _calibration_config(args)
    _entry_temperature_needs_ecf(args, args.model)
    if args.params is not None and args.model != "ecf":
        raise WheelRailError("--params names the ECF set a fit starts from; polach and fastsim start from --config")
    data = Measurements.from_csv(args.data)
    contact = contact_from_fields(_fields(args, "contact"))
    speed = None if args.speed is None else args.speed / 3.6
    result = calibrate(
        args.model,
        data,
        contact,
        speed=speed,
        temperature=25.0 if args.temperature is None else args.temperature,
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
    name = args.name or f"{Path(args.data).stem}-{args.model}"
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


def _cmd_profiles(args):
    from wheelrail.profiles import builtin_profiles

    for name, desc in builtin_profiles().items():
        print(f"{name:12s} {desc}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The ``wheelrail`` argument parser."""
    from wheelrail import __version__
    from wheelrail.simulation import PROGRAMMES
    from wheelrail.simulation.scenario import LIMIT_MODES

    parser = _Parser(prog="wheelrail", description="Wheel–rail rolling contact and adhesion, transient and hot.")
    parser.add_argument("--version", action="version", version=f"wheelrail {__version__}")
    parser.add_argument(
        "--cite", action="store_true", help="after the command, print the references it used (BibTeX) on stderr"
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("contact", help="normal contact (Hertz, KP, KPEC) on profiles or radii")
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

    p = sub.add_parser("calibrate", help="fit a tangential model to measured creep curves (CSV)")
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
    p.add_argument("--temperature", type=_num("temperature"), default=None, help="entry temperature [°C] (25)")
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

    p = sub.add_parser("curve", help="steady creep curve of any tangential model")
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
        "--temperature",
        type=_nums("temperature"),
        default=None,
        help="temperature of the surfaces (and of the water) entering the contact [°C], one or a comma list "
        "(default 25; models with a temperature only)",
    )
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

    p = sub.add_parser("braking", help="transient braking run (the paper's main job)")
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

    p = sub.add_parser("stop", help="closed-loop stop to standstill: wheelsets, brake, wheel-slide protection")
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

    p = sub.add_parser("wsp-test", help="an EN 15595-style WSP test: stops on low-adhesion rails against the reference")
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

    p = sub.add_parser("paper", help="run every case of the paper: figures, Table 1, report.md/html")
    p.add_argument("--out", default="results", help="output directory (default results)")
    p.add_argument("--cases", default=None, help="comma list of cases (default all): fig8, fig11, fig12_200, ...")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_cmd_paper)

    p = sub.add_parser("sweep", help="parameter study of braking runs on Dask, resumable")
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

    p = sub.add_parser("profiles", help="list the built-in profiles")
    p.set_defaults(func=_cmd_profiles)

    p = sub.add_parser("export", help="write a lookup table (or, later, an FMU) for multibody tools")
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

    p = sub.add_parser("rerun", help="repeat a run from the provenance of a summary it wrote")
    p.add_argument("summary", help="a JSON file a run wrote (*_summary.json, summary.json, a sweep's provenance.json)")
    p.add_argument("--out", default=None, help="write the repeated run here instead of where the first run wrote")
    p.set_defaults(func=_cmd_rerun)
    return parser


def _cmd_export_table(args) -> int:
    """The adhesion map of a model on a contact, written as a lookup table (wheelrail.dynamics.table_export)."""
    from pathlib import Path

    from wheelrail.dynamics import MapAxes, build_map
    from wheelrail.dynamics.table_export import write_table
    from wheelrail.inputs import check_fields, contact_from_fields, model_from_fields

    formats = tuple(f.strip() for f in args.format.split(",") if f.strip())
    bad = [f for f in formats if f not in ("nc", "csv")]
    if bad or not formats:
        raise InputError(f"--format {args.format!r}: give nc, csv or both (comma-separated)")
    params = _friction(args) if (args.mu is not None or args.falling is not None) else None
    model = model_from_fields(_fields(args, "model"), params=params)
    contact = contact_from_fields(_fields(args, "contact"))
    check_fields({"speed_kmh": args.speed_max, "ambient_C": args.ambient}, ("scenario",))
    out = Path(args.out)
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
    table = combined_table(model, contact, xi, eta, phi, [v / 3.6 for v in speeds], entry_temperature=args.ambient,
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


def _cmd_rerun(args) -> int:
    """Repeat the command a summary records, in the folder it ran in (its relative paths point from there)."""
    import os
    import shlex

    from wheelrail.provenance import rerun_command

    argv, cwd, notes = rerun_command(args.summary, args.out)
    for note in notes:
        print(f"wheelrail: warning: {note}", file=sys.stderr)
    print(f"rerun: wheelrail {shlex.join(argv)}  (in {cwd})", file=sys.stderr)
    here = os.getcwd()
    os.chdir(cwd)
    try:
        return main(argv)
    finally:
        os.chdir(here)


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """Warnings as one line each on stderr (package warnings without their source line)."""
    text = str(message).replace("\n", " ")
    print(f"wheelrail: warning: {text}", file=sys.stderr)


def main(argv=None) -> int:
    """Entry point of the ``wheelrail`` command."""
    parser = build_parser()
    args = parser.parse_args(argv)
    import warnings

    from wheelrail.errors import WheelRailWarning
    from wheelrail.provenance import command

    with warnings.catch_warnings(), command(sys.argv[1:] if argv is None else list(argv)):
        # the package's warnings: each shown once per place, as one line
        warnings.simplefilter("default", WheelRailWarning)
        warnings.showwarning = _show_warning
        return _run(args)


def _run(args) -> int:
    _BARS["on"] = sys.stderr.isatty() and not getattr(args, "json", False)  # --json: quiet but for long stages
    _OPEN.clear()  # (stages an earlier call in this process left open: theirs, not this run's)
    try:
        if args.func is not _cmd_profiles:  # the fast kernels found (or, once after pip install, built) before the
            from wheelrail import _aot  # command's own progress starts

            _aot.load()
        code = args.func(args)
        _close_stages()
        if args.cite:
            from wheelrail.citations import bibtex, used

            print(f"% wheelrail used: {', '.join(used())}", file=sys.stderr)
            print(bibtex(), file=sys.stderr)
        return code
    except WheelRailError as exc:
        msg = str(exc).replace("\n", " ")
        print(f"wheelrail: error: {msg}", file=sys.stderr)
        return 2
    except OSError as exc:  # a full disk, a closed stdout, a file that vanished: one line, never a traceback
        if isinstance(exc, BrokenPipeError):
            import os

            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return 0
        where = f" {exc.filename}" if getattr(exc, "filename", None) else ""
        print(f"wheelrail: error: cannot read or write{where}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("wheelrail: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
