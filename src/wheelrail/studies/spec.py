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

from wheelrail._io import file_sha256, read_text, resolve_from
from wheelrail.errors import InputError
from wheelrail.inputs import FIELDS, check_fields, field_defaults
from wheelrail.provenance import file_dependencies

__all__ = ["SweepSpec", "SWEEP_FIELDS", "STOP_FIELDS", "KINDS", "case_id"]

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


#: the fields of a closed-loop stop a sweep may set (``kind = "stop"``)
STOP_FIELDS = (
    "speed_kmh",
    "demand_mps2",
    "controller",
    "target_creepage_pct",
    "ambient_C",
    "axle_load_t",
    "axles",
    "cars",
    "inertia_kgm2",
    "gradient_permille",
    "ground_speed",
    "track",
    "method",
    "model",
    "params",
    "nx",
    "ny",
    "thermal_memory",
    "rail_heating",
    "creepage_step",
    "period_ms",
    "demand_mass",
    "ideal_actuator",
    "wsp",
    "actuator",
    "radar",
    "radar_noise_mps",
    "sensor_resolution_mps",
    "sensor_noise_mps",
    "map_tolerance",
    "sand_axles",
    "sand_effect",
)
#: kind -> (its fields, its metrics)
KINDS = {
    "braking": (
        SWEEP_FIELDS,
        ("mu_max", "T_max_C", "converged_fraction")
        + tuple(f"{q}_{p}" for p in "ABCDE" for q in ("mu", "creepage_pct", "T_max_C")),
    ),
    "stop": (
        STOP_FIELDS,
        (
            "stopping_distance_m",
            "stopping_time_s",
            "mean_deceleration_mps2",
            "adhesion_utilisation",
            "n_locked_axles",
            "energy_balance_error",
            "map_error_along_stop",
        ),
    ),
}


def _defaults(kind="braking") -> dict:
    d = field_defaults()
    return {k: d[k] for k in KINDS[kind][0]}


def _typed(name, value, where, kind="braking"):
    valid = KINDS[kind][0]
    if name not in valid:
        raise InputError(f"{where}: unknown field {name!r}; valid: {', '.join(valid)}")
    if value is None and field_defaults()[name] is None:
        return None  # "not set": the set-up's own default (a spec read back from its directory)
    try:
        return check_fields({name: value}, ("scenario", "contact", "model", "stop"))[name]
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


def _no_repeats(values: list, where: str) -> None:
    """Refuse a list that names one case twice (300 and 300.0 are one speed): it would be one case, not two."""
    seen = []
    for v in values:
        if v in seen:
            raise InputError(f"{where} lists {v!r} more than once; each value makes one case")
        seen.append(v)


class SweepSpec:
    """A parsed sweep specification (see the module docstring), every case's set-up checked when it is built.

    Parameters
    ----------
    data : dict
        ``name``, ``kind`` (braking or stop), ``[base]``, ``[vary]``, ``[zip]`` (field values in their units).
    source : str
        Where it came from, for messages (:meth:`load` gives the file).
    """

    def __init__(self, data: dict, source: str = "spec"):
        self.source = source
        known = {"name", "kind", "base", "vary", "zip"}
        extra = set(data) - known
        if extra:
            raise InputError(
                f"{source}: unknown section(s) {', '.join(sorted(extra))}; valid: {', '.join(sorted(known))}"
            )
        self.name = str(data.get("name", "sweep"))
        self.kind = data.get("kind", "braking")
        if self.kind not in KINDS:
            raise InputError(f"{source}: unknown kind {self.kind!r}; valid: {', '.join(KINDS)}")
        kind = self.kind
        self.base = _defaults(kind)
        for section in ("base", "vary", "zip"):
            if not isinstance(data.get(section, {}), dict):
                raise InputError(f"{source}: [{section}] must be a table")
        for k, v in data.get("base", {}).items():
            self.base[k] = _typed(k, v, f"{source} [base]", kind)
        self.vary = {}
        for k, v in data.get("vary", {}).items():
            if not isinstance(v, list) or not v:
                raise InputError(f"{source}: [vary] {k} must be a non-empty list")
            self.vary[k] = [_typed(k, x, f"{source} [vary]", kind) for x in v]
            _no_repeats(self.vary[k], f"{source}: [vary] {k}")
        self.zipped = {}
        lengths = set()
        for k, v in data.get("zip", {}).items():
            if not isinstance(v, list) or not v:
                raise InputError(f"{source}: [zip] {k} must be a non-empty list")
            self.zipped[k] = [_typed(k, x, f"{source} [zip]", kind) for x in v]
            lengths.add(len(v))
        if len(lengths) > 1:
            raise InputError(f"{source}: the [zip] lists must have equal lengths, got {sorted(lengths)}")
        if self.zipped:
            _no_repeats(list(zip(*self.zipped.values())), f"{source}: [zip] rows")
        both = set(self.vary) & set(self.zipped)
        if both:
            raise InputError(f"{source}: field(s) {', '.join(sorted(both))} appear in both [vary] and [zip]")
        self._check_cases()

    def _check_cases(self) -> None:
        """Build every case's set-up objects now (no model is run), so that a combination the CLI refuses, or a
        file that is missing, is refused when the spec is loaded, not case by case at run time."""
        from wheelrail.inputs import setup_from_fields, stop_from_fields

        if self.kind == "stop":
            from wheelrail.dynamics import StopSimulation
        for n, f in enumerate(self.cases(), 1):
            try:
                if self.kind == "stop":
                    StopSimulation(**stop_from_fields(f))  # (its own checks: the grid, the period; no map)
                else:
                    setup_from_fields({**f, "name": "check"})
            except InputError as exc:
                changed = {k: v for k, v in f.items() if k in self.vary or k in self.zipped}
                which = ", ".join(f"{k}={v!r}" for k, v in changed.items())
                raise InputError(f"{self.source}: case {n}{f' ({which})' if which else ''}: {exc}") from None

    @classmethod
    def load(cls, path: str | Path) -> SweepSpec:
        path = Path(path)
        text = read_text(path, "sweep spec")
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"{path}: not valid TOML ({exc})") from None
        for section in ("base", "vary", "zip"):
            table = data.get(section)
            if isinstance(table, dict):
                for k, v in table.items():
                    table[k] = [_beside(k, x, path) for x in v] if isinstance(v, list) else _beside(k, v, path)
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
        out = {"name": self.name, "base": self.base, "vary": self.vary, "zip": self.zipped}
        if self.kind != "braking":
            out["kind"] = self.kind
        return out

    @property
    def fields(self) -> tuple:
        return KINDS[self.kind][0]

    @property
    def metrics(self) -> tuple:
        return KINDS[self.kind][1]


#: fields whose value may name a file the case reads: its content is part of the case's identity
FILE_FIELDS = ("programme", "wheel", "rail", "params", "track", "demand_file")


def _content_hash(value) -> str | None:
    """SHA-256 of the file a field names (None if it names no file: a built-in name, a number)."""
    if not isinstance(value, str) or not value:
        return None
    try:
        return file_sha256(value) if Path(value).is_file() else None
    except OSError:
        return None


def _beside(field: str, value, spec_path: Path):
    """A file field's relative path resolved from the spec's folder (built-in names stay names)."""
    if field not in FILE_FIELDS or not isinstance(value, str) or not value:
        return value
    from wheelrail.profiles.io import BUILTIN_PROFILES
    from wheelrail.simulation.scenario import PROGRAMMES

    names = {
        "params": lambda v: not v.endswith(".toml"),
        "programme": lambda v: v.lower() in PROGRAMMES,
        "wheel": lambda v: v.lower() in {k.lower() for k in BUILTIN_PROFILES},
    }
    names["rail"] = names["wheel"]
    if names.get(field, lambda v: False)(value):
        return value
    return resolve_from(value, spec_path)


def case_id(fields: dict, kind: str = "braking") -> str:
    """Stable identifier of a case: a hash of its canonical field values, the content of the files they name and of
    the files those name (programme CSVs, profiles, parameter files with their ``extends`` chains, track files with
    their sets: an edited file makes a new case) and its kind (but for braking runs).

    Parameters
    ----------
    fields : dict
        The case's fields, in their units.
    kind : {"braking", "stop"}

    Returns
    -------
    str
        12 hex digits.
    """
    f = dict(fields) if kind == "braking" else {**fields, "__kind__": kind}
    for k in FILE_FIELDS:
        v = f.get(k)
        deps = file_dependencies(v) if isinstance(v, str) and v else []
        if deps:  # the content of every file the field reads, transitively (extends chains, a track's sets)
            digests = [_content_hash(d) for d in deps]
            f[f"__content_{k}__"] = digests[0] if len(digests) == 1 else digests
    canon = json.dumps({k: f[k] for k in sorted(f)}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha1(canon.encode()).hexdigest()[:12]


def field_units(kind: str = "braking") -> dict:
    """Unit and description of every sweep field of a kind."""
    return {k: (FIELDS[k].unit, FIELDS[k].description) for k in KINDS[kind][0]}
