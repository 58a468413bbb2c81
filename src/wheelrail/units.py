"""Parsing of quantities written with units (the CLI, sweep specs): loads, lengths, slopes and ranges. The
package itself works in SI; :mod:`wheelrail.inputs` uses these parsers at its one boundary."""

from __future__ import annotations

import math
import re

from wheelrail import _validate as check
from wheelrail.constants import GRAVITY
from wheelrail.errors import InputError

__all__ = ["parse_load", "parse_range", "parse_length", "parse_slope"]

STANDARD_GRAVITY_RAIL = GRAVITY

_LOAD = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|nan|inf|-inf)\s*([a-zA-Z\-]*)\s*$")


def parse_load(text) -> float:
    """A wheel load from text: ``68670`` (N), ``68.67kN``, ``0.06867MN``, ``7t`` (wheel mass), ``14t-axle``.

    Parameters
    ----------
    text : str or float
        A number (N) or a number with a unit (SI prefixes are case-sensitive).

    Returns
    -------
    float
        Wheel load. [N]

    Raises
    ------
    InputError
        Unparseable, non-finite, zero or negative.
    """
    if check.is_real(text):
        value, unit = float(text), ""
    else:
        m = _LOAD.match(str(text))
        if not m:
            raise InputError(f"load {text!r} is not understood: give e.g. 68670, 68.67kN or 14t-axle")
        value, unit = float(m.group(1)), m.group(2)
    # SI prefixes are case-sensitive (mN is not MN); tonnes may be written in either case
    factors = {"": 1.0, "N": 1.0, "kN": 1e3, "MN": 1e6}
    tonnes = {"t": 1000.0 * STANDARD_GRAVITY_RAIL, "t-axle": 500.0 * STANDARD_GRAVITY_RAIL,
              "t-wheel": 1000.0 * STANDARD_GRAVITY_RAIL}  # fmt: skip
    if unit in factors:
        factor = factors[unit]
    elif unit.lower() in tonnes:
        factor = tonnes[unit.lower()]
    else:
        hint = " (SI prefixes are case-sensitive: kN, MN)" if unit.lower() in ("kn", "mn", "n") else ""
        raise InputError(f"load unit {unit!r} is not known{hint}: use N, kN, MN, t (per wheel) or t-axle")
    load = value * factor
    if not math.isfinite(load) or load <= 0:
        raise InputError(f"load {text!r} is not allowed: must be a finite positive force (e.g. 68.67kN)")
    return load


def parse_range(text: str, name: str = "range") -> list[float]:
    """Numbers from a range or a list.

    Parameters
    ----------
    text : str
        ``start:stop:step`` (inclusive of stop within half a step) or a comma list.
    name : str
        What the numbers are, for the message.

    Returns
    -------
    list of float
        In the unit the text is in.
    """
    s = str(text).strip()
    try:
        if ":" in s:
            parts = [float(p) for p in s.split(":")]
            if len(parts) != 3:
                raise ValueError
        else:
            vals = [float(p) for p in s.split(",") if p.strip()]
    except ValueError:
        raise InputError(f"{name} {text!r} is not understood: give start:stop:step or a comma list") from None
    if ":" in s:
        a, b, st = parts
        if not (st > 0 and b >= a and all(math.isfinite(v) for v in parts)):
            raise InputError(f"{name} {text!r}: need start:stop:step with stop ≥ start and step > 0")
        n = int(math.floor((b - a) / st + 0.5)) + 1
        if n > 100000:
            raise InputError(f"{name} {text!r} has {n} points; at most 100000 are allowed")
        vals = [a + i * st for i in range(n)]
    if not vals or not all(math.isfinite(v) for v in vals):
        raise InputError(f"{name} {text!r} must contain finite numbers")
    return vals


_LEN = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|nan|inf)\s*(mm|m|um|µm)?\s*$", re.I)


def parse_length(text, default_unit: str = "mm", name: str = "length") -> float:
    """A length from text with an optional unit.

    Parameters
    ----------
    text : str or float
        ``460``, ``460mm``, ``0.46m``, ``inf``.
    default_unit : {"mm", "m"}
        The unit of a bare number.
    name : str
        What the length is, for the message.

    Returns
    -------
    float
        The length. [m]
    """
    if check.is_real(text):
        value, unit = float(text), default_unit
    else:
        m = _LEN.match(str(text))
        if not m:
            raise InputError(f"{name} {text!r} is not understood: give a number with optional unit mm or m")
        value, unit = float(m.group(1)), (m.group(2) or default_unit).lower()
    if math.isnan(value):
        raise InputError(f"{name} {text!r} is not a number")
    return value * {"mm": 1e-3, "m": 1.0, "um": 1e-6, "µm": 1e-6}[unit]


def parse_slope(text, name: str = "cant") -> float:
    """A slope from text.

    Parameters
    ----------
    text : str or float
        ``1:40``, ``1/40``, ``0.025`` or ``0``.
    name : str
        What the slope is, for the message.

    Returns
    -------
    float
        The slope. [-]
    """
    s = str(text).strip()
    try:
        if ":" in s or "/" in s:
            num, den = re.split(r"[:/]", s)
            value = float(num) / float(den)
        else:
            value = float(s)
    except (ValueError, ZeroDivisionError):
        raise InputError(f"{name} {text!r} is not understood: give e.g. 1:40, 0.025 or 0") from None
    if not math.isfinite(value):
        raise InputError(f"{name} {text!r} must be finite")
    return value
