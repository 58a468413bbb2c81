"""What the subcommands share: option groups, the options' conversion to fields (user units), number parsers,
output checks, progress (wheelrail._progress) and the closed loop's map messages."""

from __future__ import annotations

import argparse
import math
import sys

from wheelrail.errors import WheelRailError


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
    """A field's default as its option's help shows it (read from the set-ups, never typed in)."""
    from wheelrail.inputs import FIELDS, field_defaults

    v = field_defaults(stop=FIELDS[field].group == "stop")[field]
    return "none" if v is None else f"{v:g}" if isinstance(v, float) else str(v)


def _help(field, text: str | None = None) -> str:
    """An option's help from its field: the text (default the field's description), the unit and the default."""
    from wheelrail.inputs import FIELDS

    f = FIELDS[field]
    unit = f" [{f.unit}]" if f.unit and f.unit != "1" and f.type is not str else ""
    return f"{text or f.description}{unit} (default {_default(field)})"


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
    g.add_argument("--method", choices=NORMAL_METHODS.names(), default=None, help=_help("method"))
    g.add_argument("--epsilon", type=_num("epsilon"), default=None, help=_help("epsilon"))
    g.add_argument("--wheel", default=None, help="wheel profile: built-in name or file (default S1002)")
    g.add_argument("--rail", default=None, help="rail profile: built-in name or file (default UIC60, stored canted)")
    g.add_argument("--wheel-columns", default=None, help="columns (from 0) of y and z in a --wheel table, e.g. 1,2")
    g.add_argument("--rail-columns", default=None, help="columns (from 0) of y and z in a --rail table, e.g. 1,2")
    g.add_argument("--dy", type=_num("dy"), default=None, help=_help("dy_mm"))
    g.add_argument("--roll", type=_num("roll"), default=None, help=_help("roll_mrad"))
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
    g.add_argument(
        "--element", type=_num("element"), default=None, help=_help("element_mm", "element size of --method exact")
    )
    g.add_argument("--patch-separation", type=_num("patch separation"), default=None,
                   help="regions closer form one patch, one plane, --method exact [mm] (8: D_SEP)")  # fmt: skip
    g.add_argument("--patch-combination", type=_num("patch combination"), default=None,
                   help="regions closer are combined fully; up to D_SEP they are sub-patches with reduced "
                        "mutual influence, --method exact [mm] (4: D_COMB)")  # fmt: skip
    g.add_argument("--gauge", default=None, help=f"track gauge [mm] (default {_default('gauge_mm')})")
    g.add_argument(
        "--gauge-height",
        default=None,
        help=f"gauge measuring depth below top of rail [mm] (default {_default('gauge_height_mm')})",
    )
    g.add_argument(
        "--cant", default=None, help="rail cant, e.g. 1:40 or 0 (default: 1:40, or 0 if the rail file is stored canted)"
    )
    g.add_argument(
        "--flange-back",
        default=None,
        help=f"flange-back distance of the wheelset [mm] (default {_default('flange_back_mm')})",
    )
    g.add_argument(
        "--flange-back-pos",
        default=None,
        help="flange-back position in the wheel profile's coordinates [mm] (default: built-in value, "
        "-70 for S1002 and for files)",
    )
    g.add_argument(
        "--nominal-radius",
        default=None,
        help=f"nominal wheel rolling radius [mm] (default {_default('nominal_radius_mm')})",
    )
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
        g.add_argument("--model", choices=TANGENTIAL_MODELS.names(), default=None, help=_help("model"))
    g.add_argument(
        "--params",
        default=None,
        help="parameter set: name or .toml file (ecf: wet, wet-isothermal, dry; polach: wet, dry; default wet)",
    )
    g.add_argument("--nx", type=_int("nx"), default=None, help=_help("nx"))
    g.add_argument("--ny", type=_int("ny"), default=None, help=_help("ny"))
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
    g.add_argument("--period", type=_num("period"), default=None, help=_help("period_ms", "controller period"))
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
    v.add_argument("--axles", type=_int("axles"), default=None, help=_help("axles"))
    v.add_argument("--cars", type=_int("cars"), default=None, help=_help("cars"))
    v.add_argument("--load", default=None, help="wheel load: N, kN, t or t-axle (default 14t-axle)")
    v.add_argument("--inertia", type=_num("inertia"), default=None, help=_help("inertia_kgm2", "wheelset inertia"))
    v.add_argument("--gradient", type=_num("gradient"), default=None, help="gradient [permille], uphill positive")
    c = p.add_argument_group("contact and model")
    c.add_argument("--method", choices=NORMAL_METHODS.names(), default=None, help=_help("method"))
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
        "--creepage-step",
        type=_num("creepage-step"),
        default=None,
        help=_help("creepage_step", "integrator accuracy: the largest creepage change per substep"),
    )
    n.add_argument("--map-tolerance", type=_num("map-tolerance"), default=None, help=_help("map_tolerance"))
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


def _warn_unconverged(n_bad, n, where):
    if n_bad:
        print(
            f"wheelrail: warning: the ECF temperature iteration did not converge at {n_bad} of {n} {where} "
            "(see 'converged')",
            file=sys.stderr,
        )


def _old_temperature_option(p):
    """``--temperature`` is the ambient in ``braking``, ``stop`` and ``wsp-test``; where the quantity is the entry
    temperature the option is ``--entry-temperature``, and the old spelling is refused with the new one."""
    import argparse

    p.add_argument("--temperature", dest="old_temperature", default=None, help=argparse.SUPPRESS)


def _entry_temperature_needs_ecf(args, model: str) -> None:
    """Only a model with temperature has an entry temperature: ``--entry-temperature`` for another would be
    ignored."""
    from wheelrail.tangential.models import TANGENTIAL_MODELS

    if getattr(args, "old_temperature", None) is not None:
        raise WheelRailError("--temperature is the ambient of braking and stop runs; the entry temperature of a "
                             "creep curve or a calibration is --entry-temperature")  # fmt: skip
    info = TANGENTIAL_MODELS[model].info["temperature"]
    if args.entry_temperature is not None and not info:
        raise WheelRailError(
            f"--entry-temperature sets the entry temperature of a model with one; the {model} model has none"
        )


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


#: a map whose measured error exceeds this share of its peak adhesion is warned of (it would decide the stop)
MAP_ERROR_WARNING = 0.10


def _report_maps(maps):
    _close_stages()
    for m in maps:
        if m.meta.get("rebuilt_because"):
            print(f"wheelrail: the cached adhesion map {m.key} could not be used ({m.meta['rebuilt_because']}); "
                  "built again", file=sys.stderr)  # fmt: skip
        err, peak = m.meta.get("max_error"), float(m.mu.max()) if m.mu.size else 0.0
        if err is not None and peak > 0 and err > MAP_ERROR_WARNING * peak:
            print(f"wheelrail: warning: the adhesion map's measured error |Δμ| {err:.4f} is {100 * err / peak:.0f} % "
                  f"of its peak μ {peak:.3f}: the stop would follow the map's error; lower --map-tolerance (now "
                  f"{m.meta.get('tolerance')}) or check with --direct", file=sys.stderr)  # fmt: skip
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
