"""The one boundary between user units and the SI set-up objects.

The CLI, sweep specifications and the paper's cases describe a run as *fields* in labelled user units (km/h, %,
mm, t, °C). :data:`FIELDS` lists them; :func:`scenario_from_fields`, :func:`contact_from_fields`,
:func:`model_from_fields` and :func:`setup_from_fields` convert them, once, into :class:`BrakingScenario`,
:class:`ContactSetup` and :class:`ModelSetup`. A field that is not given takes the set-up's own default, so the
defaults live in one place (the dataclasses); :func:`field_defaults` shows them in user units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from dataclasses import fields as dc_fields
from typing import Any

from wheelrail.constants import GRAVITY, axle_load_to_wheel_load
from wheelrail.errors import InputError
from wheelrail.geometry import TrackGeometry
from wheelrail.simulation.scenario import LIMIT_MODES, BrakingScenario, SineProgramme, programme_from_name
from wheelrail.simulation.setup import SEMI_AXIS_RANGE, ContactSetup, ModelSetup
from wheelrail.units import parse_length, parse_load, parse_slope

__all__ = [
    "FIELDS",
    "Field",
    "field_defaults",
    "scenario_from_fields",
    "contact_from_fields",
    "model_from_fields",
    "setup_from_fields",
    "stop_from_fields",
    "curve_from_fields",
    "calibration_from_fields",
]


@dataclass(frozen=True)
class Field:
    """A user-facing input: one row of the one table of fields (:data:`FIELDS`).

    Attributes
    ----------
    group : {"scenario", "contact", "model", "stop", "curve"}
    type : type
        float, int, bool or str.
    unit : str
        The unit the field is given in ("1": dimensionless).
    description : str
    low, high : float, optional
        The range in the field's unit (the set-ups' range in SI, tested).
    open : bool or {"low", "high"}
        Which ends the range excludes.
    to : dict, optional
        Set-up class name -> (attribute, factor from the field's unit to SI; None keeps the value).
    """

    group: str
    type: type
    unit: str
    description: str
    #: allowed range in the field's unit (``None``: unbounded), the same the set-up dataclasses apply in SI (a test
    #: holds them to it), so that a value out of range is refused in the unit it was given in; ``open`` excludes
    #: both ends (True) or one ("low", "high")
    low: float | None = None
    high: float | None = None
    open: bool | str = False
    #: where the value goes, converted once: set-up class name -> (its attribute, factor from the field's unit to
    #: SI; None keeps the value). The defaults are read back through it (:func:`field_defaults`)
    to: dict | None = None

    def brackets(self) -> str:
        """The range's brackets, e.g. ``"(]"``."""
        lo = self.open is True or self.open == "low"
        hi = self.open is True or self.open == "high"
        return ("(" if lo else "[") + (")" if hi else "]")


#: the set-up classes a field's value goes to (Field.to), and km/h in m/s
_RUN, _STOP, _CONTACT, _VEHICLE, _MODEL = "BrakingScenario", "StopScenario", "ContactSetup", "Vehicle", "ModelSetup"
_KMH = 1 / 3.6

FIELDS = {
    # what is done to the wheelset
    "speed_kmh": Field(
        "scenario",
        float,
        "km/h",
        "initial vehicle speed",
        0,
        1000,
        True,
        to={_RUN: ("initial_speed", _KMH), _STOP: ("initial_speed", _KMH)},
    ),
    "deceleration_mps2": Field("scenario", float, "m/s^2", "train deceleration", to={_RUN: ("deceleration", None)}),
    "ambient_C": Field(
        "scenario",
        float,
        "degC",
        "ambient temperature of wheel and rail",
        -273.15,
        1000,
        to={_RUN: ("ambient_temperature", None), _STOP: ("ambient_temperature", None)},
    ),
    "time_step_s": Field("scenario", float, "s", "time step", 0, 10, True, to={_RUN: ("time_step", None)}),
    "programme": Field("scenario", str, "", "creepage programme: sine, cosine, eq23 or a CSV file"),
    "max_creepage_pct": Field("scenario", float, "%", "maximum creepage of the programme", 0, 100, True),
    "duration_s": Field("scenario", float, "s", "programme duration", 0, 3600, True),
    "limit_pct": Field("scenario", float, "%", "cap of the eq23 programme (0: none)", 0, 100, "high"),
    "limit_mode": Field("scenario", str, "", "cap (dwell at the limit) or scale"),
    "name": Field("scenario", str, "", "label of the run", to={_RUN: ("name", None)}),
    # the contact
    "load": Field("contact", str, "N, kN, t or t-axle", "wheel load (e.g. 68.67kN or 14t-axle)"),
    "axle_load_t": Field("contact", float, "t", "axle load (wheel load = m g / 2)", 0, 100, True),
    "wheel": Field("contact", str, "", "wheel profile: built-in name or file", to={_CONTACT: ("wheel", None)}),
    "rail": Field("contact", str, "", "rail profile: built-in name or file", to={_CONTACT: ("rail", None)}),
    "wheel_columns": Field("contact", str, "", "columns (from 0) of y and z in a wheel profile table, e.g. 1,2"),
    "rail_columns": Field("contact", str, "", "columns (from 0) of y and z in a rail profile table, e.g. 1,2"),
    "dy_mm": Field("contact", float, "mm", "lateral wheelset shift", -100, 100, to={_CONTACT: ("dy", 0.001)}),
    "roll_mrad": Field("contact", float, "mrad", "wheelset roll relative to the rail", to={_CONTACT: ("roll", 0.001)}),
    "roll_axis": Field(
        "contact",
        str,
        "",
        "roll about the wheelset centre (wheelset) or the tread datum (datum)",
        to={_CONTACT: ("roll_axis", None)},
    ),
    "yaw_mrad": Field(
        "contact",
        float,
        "mrad",
        "wheelset yaw angle (in the exact method's gap; the other methods neglect it)",
        -100,
        100,
        to={_CONTACT: ("yaw", 0.001)},
    ),
    "load_direction": Field(
        "contact",
        str,
        "",
        "the load is vertical (default) or normal to the contact plane",
        to={_CONTACT: ("load_direction", None)},
    ),
    "element_mm": Field(
        "contact",
        float,
        "mm",
        "element size of the exact normal contact",
        0.01,
        2,
        to={_CONTACT: ("element_size", 0.001)},
    ),
    "patch_separation_mm": Field(
        "contact",
        float,
        "mm",
        "regions closer than this form one patch in one plane (exact method; CONTACT's D_SEP)",
        0,
        100,
        "low",
        to={_CONTACT: ("patch_separation", 0.001)},
    ),
    "patch_combination_mm": Field(
        "contact",
        float,
        "mm",
        "regions closer than this are combined fully, farther up to D_SEP they are sub-patches (exact; D_COMB)",
        to={_CONTACT: ("patch_combination", 0.001)},
    ),
    "method": Field("contact", str, "", "normal-contact method", to={_CONTACT: ("method", None)}),
    "epsilon": Field(
        "contact", float, "1", "KP virtual-penetration factor", 0, 1, "low", to={_CONTACT: ("epsilon", None)}
    ),
    "smooth_m3": Field(
        "contact",
        float,
        "m^3",
        "lambda of the smoothing spline along the profiles' arc length",
        0,
        1e-5,
        to={_CONTACT: ("smooth", None)},
    ),
    "interpolation": Field(
        "contact",
        str,
        "",
        "profiles joined by an arc-length spline (spline, default) or lines",
        to={_CONTACT: ("interpolation", None)},
    ),
    "semi_axes_mm": Field("contact", str, "mm", "explicit Hertz ellipse a,b instead of profiles"),
    "gauge_mm": Field("contact", str, "mm", "track gauge"),
    "gauge_height_mm": Field("contact", str, "mm", "gauge measuring depth below the top of rail"),
    "cant": Field("contact", str, "1", "rail cant, e.g. 1:40 or 0 (default: 1:40, or 0 for a rail stored canted)"),
    "flange_back_mm": Field("contact", str, "mm", "flange-back distance of the wheelset"),
    "flange_back_pos_mm": Field("contact", str, "mm", "flange-back position in the wheel profile's coordinates"),
    "nominal_radius_mm": Field("contact", str, "mm", "nominal wheel rolling radius"),
    # the model
    "model": Field("model", str, "", "tangential model", to={_MODEL: ("model", None)}),
    "params": Field("model", str, "", "parameter set (name or .toml file)"),
    "nx": Field("model", int, "1", "cells per strip", 2, 5000, to={_MODEL: ("nx", None)}),
    "ny": Field("model", int, "1", "strips", 1, 2000, to={_MODEL: ("ny", None)}),
    "thermal_memory": Field(
        "model", bool, "", "the wheel's slow tread temperature", to={_MODEL: ("thermal_memory", None)}
    ),
    "max_iterations": Field("model", int, "1", "ECF temperature iteration cap per cell", 1, 100000),
    # a closed-loop stop (with speed_kmh, ambient_C, the contact and the model fields)
    "demand_mps2": Field("stop", float, "m/s^2", "demanded deceleration", 0, 5, "low"),
    "demand_file": Field("stop", str, "", "CSV of the demand over time: time [s], deceleration [m/s^2]"),
    "controller": Field("stop", str, "", "wheel-slide protection: none, wsp or ideal"),
    "target_creepage_pct": Field(
        "stop", float, "%", "creepage the ideal controller holds (default: the peak)", 0, 100, True
    ),
    "track": Field("stop", str, "", "TOML file of rail conditions along the track"),
    "axles": Field("stop", int, "1", "axles per car", 1, 16, to={_VEHICLE: ("axles_per_car", None)}),
    "cars": Field("stop", int, "1", "cars in the train", 1, 40, to={_VEHICLE: ("cars", None)}),
    "inertia_kgm2": Field(
        "stop", float, "kg m^2", "rotational inertia of a wheelset", 10, 1e4, to={_VEHICLE: ("axle_inertia", None)}
    ),
    "gradient_permille": Field(
        "stop", float, "permille", "track gradient (positive uphill)", -100, 100, to={_VEHICLE: ("gradient", 0.001)}
    ),
    "ground_speed": Field("stop", bool, "", "a ground-speed sensor (radar), and the WSP takes it as its reference"),
    "radar": Field("stop", bool, "", "a ground-speed sensor is fitted (user controllers see the vehicle speed)"),
    "radar_noise_mps": Field("stop", float, "m/s", "standard deviation of the radar's noise", 0, 10),
    "sensor_resolution_mps": Field("stop", float, "m/s", "quantisation of the wheel-speed sensors", 0, 10),
    "sensor_noise_mps": Field("stop", float, "m/s", "standard deviation of the wheel-speed sensors' noise", 0, 10),
    "rail_heating": Field("stop", bool, "", "the rail keeps the heat of the axles ahead"),
    "creepage_step": Field(
        "stop",
        float,
        "1",
        "largest creepage change per integration substep",
        1e-5,
        0.05,
        to={_STOP: ("max_creepage_step", None)},
    ),
    "period_ms": Field("stop", float, "ms", "controller (and loop) period", 0.1, 1000),
    "demand_mass": Field(
        "stop",
        str,
        "",
        "the demand is on the equivalent mass (equivalent) or translational",
        to={_STOP: ("demand_mass", None)},
    ),
    "ideal_actuator": Field("stop", str, "", "the ideal controller's brake: same (the actuator's) or perfect"),
    "wsp": Field("stop", str, "", "WSP settings, e.g. slip_dump=0.12,probe_interval=3 (SI units)"),
    "actuator": Field("stop", str, "", "brake actuator, e.g. dead_time=0.3,fill_time=1.5 (SI units)"),
    "direct": Field("stop", bool, "", "evaluate the model at every substep instead of the map (a slow check)"),
    "map_tolerance": Field("stop", float, "1", "the adhesion map's refinement tolerance |dmu|", 1e-5, 0.1),
    "sand_axles": Field("stop", str, "", "axles that sand a contaminated rail, a comma list from 1 (the leading)"),
    "sand_effect": Field("stop", float, "1", "share of the contamination the sand takes away", 0, 1),
    # a steady creep curve (wheelrail curve) and a calibration: lists of values in these units
    "creepage_pct": Field("curve", float, "%", "longitudinal creepage (negative: traction)", -100, 100, True),
    "lateral_pct": Field("curve", float, "%", "lateral creepage eta", -100, 100, True),
    "spin_per_m": Field("curve", float, "1/m", "spin creepage phi", -100, 100),
    "entry_temperature_C": Field(
        "curve", float, "degC", "temperature of the surfaces (and the water) entering the contact", -273.15, 2000
    ),
}


def _typed(name, value):
    v = _typed_only(name, value)
    f = FIELDS[name]
    if f.low is not None and v is not None:
        brackets = f.brackets()
        lo_ok = v > f.low if brackets[0] == "(" else v >= f.low
        hi_ok = v < f.high if brackets[1] == ")" else v <= f.high
        if not (lo_ok and hi_ok):
            unit = "" if f.unit == "1" else f" {f.unit}"
            shown = v if isinstance(v, int) else f"{v:g}"
            raise InputError(
                f"{name} ({f.description}) = {shown}{unit} is outside "
                f"{brackets[0]}{f.low:g}, {f.high:g}{brackets[1]}{unit}"
            )
    return v


def _typed_only(name, value):
    f = FIELDS[name]
    if f.type is bool:
        if not isinstance(value, bool):
            raise InputError(f"{name} must be true or false, got {value!r}")
        return value
    if f.type is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise InputError(f"{name} must be a whole number, got {value!r}")
        return value
    if f.type is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise InputError(f"{name} must be a finite number [{f.unit}], got {value!r}")
        return float(value)
    if f.group == "contact" and f.unit and isinstance(value, (int, float)) and not isinstance(value, bool):
        return str(value)  # lengths and loads may be numbers or text with a unit
    if not isinstance(value, str):
        raise InputError(f"{name} must be text, got {value!r}")
    return value


def check_fields(fields: dict, groups: tuple = ("scenario", "contact", "model")) -> dict:
    """Refuse unknown fields (listing the valid ones), values of the wrong type and values outside their range.

    Parameters
    ----------
    fields : dict
        Field name -> value in the field's unit.
    groups : tuple of str
        The groups of :data:`FIELDS` the fields may come from.

    Returns
    -------
    dict
        The fields with typed values (floats for numbers).
    """
    valid = [k for k, f in FIELDS.items() if f.group in groups]
    out = {}
    for k, v in fields.items():
        if k not in valid:
            raise InputError(f"unknown field {k!r}; valid: {', '.join(valid)}")
        if v is None:
            continue  # not set: the set-up's own default (what a sweep's filled-in defaults carry for these)
        out[k] = _typed(k, v)
    return out


def _mapped(f: dict, owner: str) -> dict:
    """Keyword arguments of the set-up class ``owner`` from the fields given, converted to SI by each field's
    ``to`` (the one table of names, units and factors)."""
    out = {}
    for name, value in f.items():
        to = FIELDS[name].to
        if to and owner in to:
            arg, factor = to[owner]
            out[arg] = value if factor is None else value * factor
    return out


def _take(fields, group):
    every = ("scenario", "contact", "model", "stop")
    return {k: v for k, v in check_fields(fields, every).items() if FIELDS[k].group == group}


def scenario_from_fields(fields: dict) -> BrakingScenario:
    """The :class:`BrakingScenario` of the scenario fields (others are ignored).

    Parameters
    ----------
    fields : dict
        Field name -> value in the field's unit (:data:`FIELDS`, group ``scenario``: ``speed_kmh``,
        ``deceleration_mps2``, ``ambient_C``, ``time_step_s``, ``programme``, ``max_creepage_pct``, ``duration_s``,
        ``limit_pct``, ``limit_mode``, ``name``); a field not given takes the dataclass's default.

    Returns
    -------
    BrakingScenario
        In SI units.
    """
    f = _take(fields, "scenario")
    kw = _mapped(f, "BrakingScenario")
    prog_keys = {"programme", "max_creepage_pct", "duration_s", "limit_pct", "limit_mode"}
    if prog_keys & set(f):
        d = SineProgramme()
        limit = f.get("limit_pct") or None
        mode = f.get("limit_mode", "cap")
        if mode not in LIMIT_MODES:
            raise InputError(f"unknown limit mode {mode!r}; valid: {', '.join(LIMIT_MODES)}")
        if mode != "cap" and limit is None:
            raise InputError(f"limit_mode {mode!r} says how the eq23 programme meets its cap: give limit_pct with it")
        kw["programme"] = programme_from_name(
            f.get("programme", "sine"),
            f.get("max_creepage_pct", d.max_creepage * 100) / 100,
            f.get("duration_s", d.duration),
            limit=None if limit is None else limit / 100,
            limit_mode=mode,
        )
    return BrakingScenario(**kw)


def _track(f) -> TrackGeometry:
    kw = {}
    for key, attr in (
        ("gauge_mm", "gauge"),
        ("gauge_height_mm", "gauge_height"),
        ("flange_back_mm", "flange_back_distance"),
        ("flange_back_pos_mm", "flange_back"),
        ("nominal_radius_mm", "nominal_radius"),
    ):
        if key in f:
            kw[attr] = parse_length(f[key], "mm", key.removesuffix("_mm").replace("_", "-"))
    if "cant" in f:
        kw["cant"] = parse_slope(f["cant"])
    return TrackGeometry(**kw)


def contact_from_fields(fields: dict) -> ContactSetup:
    """The :class:`ContactSetup` of the contact fields (others are ignored).

    Parameters
    ----------
    fields : dict
        Field name -> value in the field's unit (:data:`FIELDS`, group ``contact``: ``load`` as text with a unit
        or ``axle_load_t``, the profiles, ``dy_mm``, ``roll_mrad``, ``yaw_mrad``, the method and its options,
        ``semi_axes_mm``, the track geometry in mm); fields the chosen method would ignore are refused.

    Returns
    -------
    ContactSetup
        In SI units.
    """
    f = _take(fields, "contact")
    kw = {}
    if "load" in f and "axle_load_t" in f:
        raise InputError("give the load either as load or as axle_load_t, not both")
    if "load" in f:
        kw["wheel_load"] = parse_load(f["load"])
    if "axle_load_t" in f:
        if not f["axle_load_t"] > 0:
            raise InputError(f"axle_load_t={f['axle_load_t']!r} t must be positive")
        kw["wheel_load"] = axle_load_to_wheel_load(f["axle_load_t"])
    kw.update(_mapped(f, "ContactSetup"))
    _refuse_ignored(f)
    if "patch_combination_mm" in f:
        sep = f.get("patch_separation_mm", ContactSetup().patch_separation * 1e3)
        if not 0 <= f["patch_combination_mm"] <= sep:
            raise InputError(
                f"patch_combination_mm (CONTACT's D_COMB) = {f['patch_combination_mm']:g} mm must lie in [0, {sep:g}] "
                "mm (at most patch_separation_mm, D_SEP)"
            )
    for side in ("wheel", "rail"):
        if f"{side}_columns" in f:
            kw[side] = _profile_with_columns(f.get(side), side, f[f"{side}_columns"])
    if "semi_axes_mm" in f:
        try:
            a, b = (float(v) * 1e-3 for v in str(f["semi_axes_mm"]).split(","))
        except ValueError:
            raise InputError(f"semi-axes {f['semi_axes_mm']!r}: give a,b in mm, e.g. 6.304,12.607") from None
        lo, hi = (1e3 * v for v in SEMI_AXIS_RANGE)
        for v in (a * 1e3, b * 1e3):
            if not lo <= v <= hi:
                raise InputError(
                    f"semi-axes {f['semi_axes_mm']!r}: {v:g} mm is outside [{lo:g}, {hi:g}] mm, the size of a "
                    "wheel-rail contact ellipse (the option is in mm: did you give metres?)"
                )
        kw["semi_axes"] = (a, b)
    kw["track"] = _track(f)
    return ContactSetup(**kw)


def _profile_with_columns(spec, side, text):
    """A profile table read with chosen columns (``wheel_columns = "1,2"``)."""
    from wheelrail.profiles import read_profile

    if spec is None:
        raise InputError(f"{side}_columns chooses columns of a {side} profile file: give the file too")
    try:
        cols = tuple(int(c) for c in str(text).split(","))
    except ValueError:
        raise InputError(f"{side}_columns {text!r}: give two column numbers from 0, e.g. 1,2") from None
    return read_profile(spec, kind=side, columns=cols)


#: contact fields a given Hertz ellipse (``semi_axes_mm``) makes meaningless
_PROFILE_FIELDS = (
    "wheel", "rail", "wheel_columns", "rail_columns", "method", "epsilon", "dy_mm", "roll_mrad", "yaw_mrad",
    "element_mm", "patch_separation_mm", "patch_combination_mm",
    "roll_axis", "smooth_m3", "interpolation", "gauge_mm", "gauge_height_mm", "cant", "flange_back_mm",
    "flange_back_pos_mm", "nominal_radius_mm",
)  # fmt: skip


def _refuse_ignored(f: dict) -> None:
    """Refuse contact fields that the chosen way of solving would silently ignore."""
    if "semi_axes_mm" in f:
        ignored = [k for k in _PROFILE_FIELDS if k in f]
        if ignored:
            raise InputError(
                f"semi_axes_mm gives the contact ellipse directly: {', '.join(ignored)} would be ignored "
                "(drop them, or drop the semi-axes)"
            )
    method = f.get("method", "kp")
    if "epsilon" in f and method != "kp":
        raise InputError(f"epsilon is the KP virtual-penetration factor: method {method!r} does not use it")
    if "element_mm" in f and method != "exact":
        raise InputError(f"element_mm is the element size of the exact contact: method {method!r} does not use it")
    if "patch_separation_mm" in f and method != "exact":
        raise InputError(
            f"patch_separation_mm is the exact contact's D_SEP: method {method!r} does not use it (its regions "
            "follow combine_distance)"
        )
    if "patch_combination_mm" in f and method != "exact":
        raise InputError(f"patch_combination_mm is the exact contact's D_COMB: method {method!r} does not use it")


def model_from_fields(fields: dict, params: Any = None, options: Any = None) -> ModelSetup:
    """The :class:`ModelSetup` of the model fields (others are ignored).

    Parameters
    ----------
    fields : dict
        Field name -> value (group ``model``: ``model``, ``params``, ``nx``, ``ny``, ``thermal_memory``,
        ``max_iterations``, an option override).
    params : optional
        Parameter values that have no field (FASTSIM's friction law as a dict); refused beside ``params`` in
        ``fields``.
    options : dict or options object, optional
        Model options that have no field.

    Returns
    -------
    ModelSetup
    """
    f = _take(fields, "model")
    kw = _mapped(f, "ModelSetup")
    if "params" in f:
        if params is not None:
            raise InputError("give the parameters either as a set name or as values, not both")
        params = f["params"]
    opts = dict(options or {})
    if "max_iterations" in f:
        opts["max_iterations"] = f["max_iterations"]
    return ModelSetup(params=params, options=opts or None, **kw)


def controllers() -> dict[str, str]:
    """The controllers' names and descriptions (:data:`wheelrail.dynamics.controllers.CONTROLLERS`)."""
    from wheelrail.dynamics.controllers import CONTROLLERS

    return CONTROLLERS.describe()


def settings(text: str, cls, what: str) -> dict:
    """``key=value,key=value`` (numbers in SI units, true/false) as keyword arguments of the dataclass ``cls``;
    an unknown key is refused with the nearest valid one."""
    import difflib

    valid = [f.name for f in dc_fields(cls) if not f.name.startswith("_") and f.name != "period"]
    out = {}
    for item in (p.strip() for p in str(text).split(",")):
        if not item:
            continue
        key, eq, value = (x.strip() for x in item.partition("="))
        if not eq or not value:
            raise InputError(f"{what} setting {item!r}: write key=value, e.g. {valid[0]}=...")
        if key not in valid:
            near = difflib.get_close_matches(key, valid, n=1)
            hint = f" (did you mean {near[0]}?)" if near else ""
            raise InputError(f"unknown {what} setting {key!r}{hint}; valid: {', '.join(valid)}")
        if value.lower() in ("true", "false"):
            out[key] = value.lower() == "true"
            continue
        try:
            out[key] = float(value)
        except ValueError:
            raise InputError(f"{what} setting {key}={value!r} must be a number (SI units) or true/false") from None
    return out


def _sand_axles(text) -> tuple:
    """``"1,5"`` (axles counted from 1, the leading) -> (0, 4)."""
    if text is None or str(text).strip() == "":
        return ()
    try:
        axles = tuple(int(a) - 1 for a in str(text).split(","))
    except ValueError:
        raise InputError(f"sand_axles {text!r}: give axle numbers from 1 (the leading) as a comma list") from None
    if any(a < 0 for a in axles):
        raise InputError(f"sand_axles {text!r}: axles count from 1 (the leading)")
    return axles


#: values of controller-specific fields that mean "not set" (what a sweep's filled-in defaults carry)
_NEUTRAL = {"ideal_actuator": "same"}


def stop_from_fields(fields: dict) -> dict:
    """The keyword arguments of :class:`wheelrail.dynamics.StopSimulation` from fields in user units.

    Parameters
    ----------
    fields : dict
        Field name -> value (groups ``contact``, ``model`` and ``stop``, and of ``scenario`` only ``speed_kmh``,
        ``ambient_C`` and ``name``); combinations that make a field meaningless are refused, as the CLI refuses them.

    Returns
    -------
    dict
        ``vehicle``, ``scenario``, ``controller``, ``contact``, ``model``, ``track``, ``map_axes``, ``rail``,
        ``sensors`` and ``direct``: ``StopSimulation(**stop_from_fields(fields))``.
    """
    from wheelrail.dynamics import (
        BrakeActuator,
        BrakeDemand,
        MapAxes,
        RailState,
        SpeedSensors,
        StopScenario,
        TrackConditions,
        Vehicle,
    )

    f = check_fields(fields, ("scenario", "contact", "model", "stop"))
    allowed_scenario = {"speed_kmh", "ambient_C", "name"}
    stray = [k for k in f if FIELDS[k].group == "scenario" and k not in allowed_scenario]
    if stray:
        raise InputError(f"field(s) {', '.join(stray)} do not apply to a closed-loop stop")
    contact = contact_from_fields(f)
    model = model_from_fields(f)
    if f.get("ambient_C", 25.0) != 25.0 and not model.resolve().has_temperature:  # (25 °C: the default)
        raise InputError(f"ambient_C (the ambient temperature) = {f['ambient_C']:g} °C: the {model.model} model has no "
                         "temperature, so it would be ignored")  # fmt: skip
    vkw = _mapped(f, "Vehicle")
    vehicle = Vehicle(axle_mass=2 * contact.wheel_load / GRAVITY, **vkw)
    skw = _mapped(f, "StopScenario")
    if "demand_mps2" in f and "demand_file" in f:
        raise InputError("give the demand either as a deceleration or as a file, not both")
    if "demand_mps2" in f:
        skw["demand"] = BrakeDemand(f["demand_mps2"])
    if "demand_file" in f:
        skw["demand"] = BrakeDemand.from_csv(f["demand_file"])
    if "actuator" in f:
        skw["actuator"] = BrakeActuator(**settings(f["actuator"], BrakeActuator, "actuator"))
    scenario = StopScenario(**skw)
    controller = _controller(f)
    track = TrackConditions.from_toml(f["track"]) if "track" in f else None
    if track is not None:
        _check_track_sets(track, f["track"], model)
    radar = f.get("radar", False) or f.get("ground_speed", False)
    if f.get("radar_noise_mps") and not radar:
        raise InputError("radar_noise_mps needs a ground-speed sensor (radar or ground_speed)")
    sensors = SpeedSensors(
        resolution=f.get("sensor_resolution_mps", 0.0),
        noise=f.get("sensor_noise_mps", 0.0),
        radar=radar,
        radar_noise=f.get("radar_noise_mps", 0.0),
    )
    axes = MapAxes(tolerance=f["map_tolerance"]) if "map_tolerance" in f else None
    sand = _sand_axles(f.get("sand_axles"))
    if f.get("sand_effect", 0.5) != 0.5 and not sand:
        raise InputError("sand_effect is the share of contamination the sand takes away: give sand_axles with it")
    if sand and not (track is not None and any(sec.clean is not None for sec in track.sections)):
        raise InputError("sand_axles sand a contaminated rail: give a track file with a contaminated section "
                         "(clean_params), or leave them out")  # fmt: skip
    return {
        "vehicle": vehicle,
        "scenario": scenario,
        "controller": controller,
        "contact": contact,
        "model": model,
        "track": track,
        "map_axes": axes,
        "rail": RailState(
            heating=f.get("rail_heating", True),
            sand_axles=sand,
            sand_effect=f.get("sand_effect", 0.5),
        ),  # fmt: skip
        "sensors": sensors,
        "direct": f.get("direct", False),
    }


def _check_track_sets(track, path, model: ModelSetup) -> None:
    """Each parameter set a track file names, read now for the run's model: a misspelt set is refused naming the
    file and the section, not when its map is built."""
    from dataclasses import replace

    for i, sec in enumerate(track.sections, 1):
        for key, name in (("params", sec.params), ("clean_params", sec.clean)):
            if name is None:
                continue
            try:
                replace(model, params=name).resolve()
            except InputError as exc:
                raise InputError(f"{path}: section {i}: {key} = {name!r}: {exc}") from None


def _controller(f: dict):
    """The controller the fields name, built by its registry entry from the fields it declares (no name is asked
    here): the period for every controller, the entry's own fields, and a refusal of another entry's fields."""
    from wheelrail.dynamics.controllers import CONTROLLERS

    entry = CONTROLLERS[f.get("controller", "wsp")]
    for other in CONTROLLERS:
        if other == entry.name:
            continue
        for key in CONTROLLERS[other].info.get("fields", {}):
            if key in f and key not in entry.info.get("fields", {}) and f[key] not in (None, False, _NEUTRAL.get(key)):
                raise InputError(f"{key} applies to the {other} controller only (controller {entry.name!r})")
    kw = {"period": f["period_ms"] / 1000} if "period_ms" in f else {}
    for key, (arg, factor) in entry.info.get("fields", {}).items():
        if key not in f or f[key] is None:
            continue
        if arg == "**":
            kw.update(settings(f[key], entry.function, entry.name))
        else:
            kw[arg] = f[key] * factor if factor is not None else f[key]
    return entry.function(**kw)


def curve_from_fields(fields: dict, model: ModelSetup | None = None) -> dict:
    """The arguments of :func:`wheelrail.simulation.creep_table` from lists in user units.

    Parameters
    ----------
    fields : dict
        ``creepage_pct``, ``lateral_pct`` [%], ``spin_per_m`` [1/m], ``speed_kmh`` [km/h], ``entry_temperature_C``
        [°C]: each a list (or one value), all optional; every value is checked against its field's range.
    model : ModelSetup, optional
        The model the curve is of: an entry temperature for a model without one is refused.

    Returns
    -------
    dict
        ``creepages`` and ``lateral_creepage`` [-], ``spin`` [1/m], ``speeds`` [m/s], ``entry_temperatures`` [°C]
        (``[None]``: the model's default, 25 °C).
    """
    known = ("creepage_pct", "lateral_pct", "spin_per_m", "speed_kmh", "entry_temperature_C")
    for k in fields:
        if k not in known:
            raise InputError(f"unknown curve field {k!r}; valid: {', '.join(known)}")

    def values(name, default):
        v = fields.get(name, default)
        v = list(v) if isinstance(v, (list, tuple)) else [v]
        if not v:
            raise InputError(f"{name}: give at least one value")
        return [_typed(name, x) for x in v]

    temps = fields.get("entry_temperature_C")
    if temps is not None and model is not None and not model.resolve().has_temperature:
        raise InputError(f"entry_temperature_C is for a model with a temperature: {model.model} has none")
    return {
        "creepages": [x / 100 for x in values("creepage_pct", [0.0])],
        "lateral_creepage": [x / 100 for x in values("lateral_pct", [0.0])],
        "spin": values("spin_per_m", [0.0]),
        "speeds": [v * _KMH for v in values("speed_kmh", [BrakingScenario().initial_speed / _KMH])],
        "entry_temperatures": [None] if temps is None else values("entry_temperature_C", None),
    }


def calibration_from_fields(fields: dict) -> dict:
    """The conditions :func:`wheelrail.calibration.calibrate` takes, from user units.

    Parameters
    ----------
    fields : dict
        ``speed_kmh`` [km/h] (for data without a speed column) and ``entry_temperature_C`` [°C] (ECF; default
        25 °C), both optional.

    Returns
    -------
    dict
        ``speed`` [m/s] or None, and ``temperature`` [°C].
    """
    known = ("speed_kmh", "entry_temperature_C")
    for k in fields:
        if k not in known:
            raise InputError(f"unknown calibration field {k!r}; valid: {', '.join(known)}")
    speed = fields.get("speed_kmh")
    temp = fields.get("entry_temperature_C")
    return {
        "speed": None if speed is None else _typed("speed_kmh", speed) * _KMH,
        "temperature": 25.0 if temp is None else _typed("entry_temperature_C", temp),
    }


def setup_from_fields(fields: dict) -> tuple[BrakingScenario, ContactSetup, ModelSetup]:
    """(scenario, contact, model) of a braking run's fields.

    Parameters
    ----------
    fields : dict
        Field name -> value in the field's unit (groups ``scenario``, ``contact`` and ``model``).

    Returns
    -------
    tuple of BrakingScenario, ContactSetup, ModelSetup
    """
    check_fields(fields)
    return scenario_from_fields(fields), contact_from_fields(fields), model_from_fields(fields)


def field_defaults(stop: bool = True) -> dict:
    """The default of every field in user units, read from the set-up dataclasses (the one place) through each
    field's ``to`` (its attribute and factor).

    Parameters
    ----------
    stop : bool
        Include the closed loop's fields (group ``stop``); without them :mod:`wheelrail.dynamics` is not imported.

    Returns
    -------
    dict
        Field name -> default in the field's unit (None: not set, the set-up decides).
    """
    owners = {_RUN: BrakingScenario(), _CONTACT: ContactSetup(), _MODEL: ModelSetup()}
    if stop:
        from wheelrail.dynamics import StopScenario, Vehicle

        owners.update({_STOP: StopScenario(), _VEHICLE: Vehicle()})
    out = {}
    for name, f in FIELDS.items():
        if f.group == "stop" and not stop:
            continue
        to = f.to or {}
        owner = next((o for o in to if o in owners), None)
        if owner is None:
            out[name] = None  # no set-up attribute of its own: set below, or "not set" (the set-up decides)
            continue
        attr, factor = to[owner]
        value = getattr(owners[owner], attr)
        # (12 digits: 83.33 m/s back in km/h is 300, not 299.99999999999994)
        out[name] = value if factor is None or value is None else float(f"{value / factor:.12g}")
    pr, tr, ct = SineProgramme(), TrackGeometry(), owners[_CONTACT]
    out.update(
        programme=pr.form,
        max_creepage_pct=pr.max_creepage * 100,
        duration_s=pr.duration,
        limit_pct=0.0,
        limit_mode="cap",
        name="",
        load=f"{ct.wheel_load:g}",
        axle_load_t=2 * ct.wheel_load / (1000.0 * GRAVITY),
        gauge_mm=f"{tr.gauge * 1e3:g}",
        gauge_height_mm=f"{tr.gauge_height * 1e3:g}",
        flange_back_mm=f"{tr.flange_back_distance * 1e3:g}",
        nominal_radius_mm=f"{tr.nominal_radius * 1e3:g}",
        params=None,  # the model's own default set (ECF's wet, the mixed model's wet-mixed, ...), chosen by its entry
        interpolation="spline",
    )
    if stop:
        out.update(_stop_defaults(owners[_STOP]))
    return out


def _stop_defaults(scenario) -> dict:
    """The closed loop's defaults that no field's set-up attribute holds (the controller's, the sensors', the
    rail's, the map's)."""
    from wheelrail.dynamics import MapAxes, RailState, SpeedSensors, WSPController

    wsp, sensors, rail = WSPController(), SpeedSensors(), RailState()
    return {
        "demand_mps2": scenario.demand.deceleration,
        "controller": "wsp",
        "ground_speed": wsp.ground_speed,
        "radar": sensors.radar,
        "radar_noise_mps": sensors.radar_noise,
        "sensor_resolution_mps": sensors.resolution,
        "sensor_noise_mps": sensors.noise,
        "rail_heating": rail.heating,
        "period_ms": wsp.period * 1000,
        "ideal_actuator": "same",
        "direct": False,
        "map_tolerance": MapAxes().tolerance,
        "sand_effect": rail.sand_effect,
    }
