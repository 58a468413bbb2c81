"""Sweep specifications: a base case and the fields to vary, in the user units of :mod:`wheelrail.inputs`.

A SPEC (TOML)::

    name = "speeds-and-limits"
    [base]
    duration_s = 2.0
    time_step_s = 0.05
    [vary]                       # Cartesian product
    speed_kmh = [200, 300, 400]
    max_creepage_pct = [2, 15, 30]
    [zip]                        # lists of equal length, taken together, then crossed with [vary]
    params = ["wet", "wet-isothermal"]
    thermal_memory = [false, true]
"""

from __future__ import annotations

import hashlib
import itertools
import json
import tomllib
from pathlib import Path

from wheelrail._io import read_text
from wheelrail.errors import InputError
from wheelrail.inputs import FIELDS, check_fields, field_defaults

__all__ = ["SweepSpec", "SWEEP_FIELDS", "case_id"]

#: the fields a sweep may set (a subset of wheelrail.inputs.FIELDS); every case records all of them
SWEEP_FIELDS = (
    "speed_kmh",
    "max_creepage_pct",
    "programme",
    "limit_pct",
    "limit_mode",
    "duration_s",
    "time_step_s",
    "deceleration_mps2",
    "ambient_C",
    "axle_load_t",
    "wheel",
    "rail",
    "dy_mm",
    "method",
    "model",
    "params",
    "nx",
    "ny",
    "thermal_memory",
)


def _defaults() -> dict:
    d = field_defaults()
    return {k: d[k] for k in SWEEP_FIELDS}


def _typed(name, value, where):
    if name not in SWEEP_FIELDS:
        raise InputError(f"{where}: unknown field {name!r}; valid: {', '.join(SWEEP_FIELDS)}")
    try:
        return check_fields({name: value})[name]
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


class SweepSpec:
    """A parsed sweep specification (see the module docstring)."""

    def __init__(self, data: dict, source: str = "spec"):
        self.source = source
        known = {"name", "base", "vary", "zip"}
        extra = set(data) - known
        if extra:
            raise InputError(
                f"{source}: unknown section(s) {', '.join(sorted(extra))}; valid: {', '.join(sorted(known))}"
            )
        self.name = str(data.get("name", "sweep"))
        self.base = _defaults()
        for section in ("base", "vary", "zip"):
            if not isinstance(data.get(section, {}), dict):
                raise InputError(f"{source}: [{section}] must be a table")
        for k, v in data.get("base", {}).items():
            self.base[k] = _typed(k, v, f"{source} [base]")
        self.vary = {}
        for k, v in data.get("vary", {}).items():
            if not isinstance(v, list) or not v:
                raise InputError(f"{source}: [vary] {k} must be a non-empty list")
            self.vary[k] = [_typed(k, x, f"{source} [vary]") for x in v]
        self.zipped = {}
        lengths = set()
        for k, v in data.get("zip", {}).items():
            if not isinstance(v, list) or not v:
                raise InputError(f"{source}: [zip] {k} must be a non-empty list")
            self.zipped[k] = [_typed(k, x, f"{source} [zip]") for x in v]
            lengths.add(len(v))
        if len(lengths) > 1:
            raise InputError(f"{source}: the [zip] lists must have equal lengths, got {sorted(lengths)}")
        both = set(self.vary) & set(self.zipped)
        if both:
            raise InputError(f"{source}: field(s) {', '.join(sorted(both))} appear in both [vary] and [zip]")

    @classmethod
    def load(cls, path: str | Path) -> SweepSpec:
        path = Path(path)
        text = read_text(path, "sweep spec")
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"{path}: not valid TOML ({exc})") from None
        return cls(data, str(path))

    def cases(self) -> list[dict]:
        """Every case as a complete field dict, in a deterministic order."""
        keys = list(self.vary)
        zkeys = list(self.zipped)
        zrows = list(zip(*[self.zipped[k] for k in zkeys])) if zkeys else [()]
        out = []
        for combo in itertools.product(*[self.vary[k] for k in keys]) if keys else [()]:
            for zr in zrows:
                f = dict(self.base)
                f.update(zip(keys, combo))
                f.update(zip(zkeys, zr))
                out.append(f)
        return out

    def to_dict(self) -> dict:
        return {"name": self.name, "base": self.base, "vary": self.vary, "zip": self.zipped}


def case_id(fields: dict) -> str:
    """Stable identifier of a case: a hash of its canonical field values."""
    canon = json.dumps({k: fields[k] for k in sorted(fields)}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha1(canon.encode()).hexdigest()[:12]


def field_units() -> dict:
    """Unit and description of every sweep field."""
    return {k: (FIELDS[k].unit, FIELDS[k].description) for k in SWEEP_FIELDS}
