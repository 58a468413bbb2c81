"""Named parameter sets with provenance (like PyBaMM's), stored as TOML data files.

``ParameterSet("wet")`` loads ``sets/ecf/wet.toml``; ``ParameterSet("wet", model="polach")`` the Polach set; a
path to a ``.toml`` file loads that file. Every set says where its numbers come from: ``status`` is
``calibration`` (fitted by wheelrail; the target is named in ``calibrated_to``), ``literature`` (values as
commonly quoted, with the citation and whether they were checked) or ``published``. A set may start from another
with ``extends = "wet"`` and override single values. Coefficients are checked against the schema of the set's law
kind (units and ranges); the set's citations are registered with :func:`wheelrail.citations.cite` when it is
loaded.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from wheelrail import _validate as check
from wheelrail._io import read_text, resolve_from
from wheelrail.citations import cite
from wheelrail.errors import InputError
from wheelrail.parameters.laws import (
    DEFAULT_P_RANGE,
    DEFAULT_T_RANGE,
    LAW_SCHEMAS,
    ThirdBodyLaw,
    bad_coefficient,
    check_coefficients,
)

__all__ = ["ParameterSet", "parameter_sets", "SCHEMAS", "ThirdBodyLaw", "validity_notes", "VALIDITY_KEYS"]

#: model -> schema of its coefficients (name -> (unit, low, high)); ECF sets take the schema of their law kind
SCHEMAS = {
    "ecf": LAW_SCHEMAS,
    "polach": {
        "mu0": ("-", 0.0, 1.5),
        "A": ("-", 0.0, 1.0),
        "B": ("s/m", 0.0, 100.0),
        "kA": ("-", 0.0, 1.0),
        "kS": ("-", 0.0, 1.0),
    },
}
_STATUS = {"calibration", "literature", "published"}
_TABLES = ("coefficients", "options", "provenance")
#: the top-level keys a parameter set may hold (tables and values); anything else is refused with the nearest one
SET_KEYS = (
    "description", "status", "source", "calibrated_to", "calibration_script", "checked", "citations", "law",
    "extends", "extends_description", "model", "fitted_on", "T_range_C", "p_range_MPa",
    "coefficients", "options", "provenance", "validity",
)  # fmt: skip


def _sets_dir(model):
    return resources.files("wheelrail.parameters") / "sets" / model


def _names(model) -> list[str]:
    try:
        return sorted(p.name[:-5] for p in _sets_dir(model).iterdir() if p.name.endswith(".toml"))
    except (FileNotFoundError, NotADirectoryError):
        return []


def parameter_sets(model: str = "ecf") -> dict[str, str]:
    """Names and descriptions of the built-in parameter sets of a model.

    Parameters
    ----------
    model : {"ecf", "polach"}

    Returns
    -------
    dict
        Name -> description.
    """
    return {n: _load(n, model, ()).get("description", "") for n in _names(model)}


def _read(name, model):
    p = Path(name) if str(name).endswith(".toml") else None
    if p is not None:
        if not p.is_file():
            raise InputError(f"parameter file {name} does not exist")
        text, where = read_text(p, "parameter file"), str(p)
    else:
        if name not in _names(model):
            raise InputError(f"unknown {model} parameter set {name!r}; valid: {', '.join(_names(model))}")
        text, where = (_sets_dir(model) / f"{name}.toml").read_text(encoding="utf-8"), f"{model}/{name}"
    try:
        return tomllib.loads(text), where
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"parameter set {where}: not valid TOML ({exc})") from None


def _load(name, model, chain) -> dict:
    data, where = _read(name, model)
    base = data.get("extends")
    if base is None:
        return data
    if str(name).endswith(".toml") and str(base).endswith(".toml"):
        base = resolve_from(base, name)  # a file extended by a file: found beside it, not in the working directory
    if base in chain or base == name:
        raise InputError(f"parameter set {where}: 'extends' runs in a circle ({' -> '.join((*chain, name, base))})")
    merged = dict(_load(base, model, (*chain, name)))
    for key, value in data.items():
        if key in _TABLES:
            merged[key] = {**merged.get(key, {}), **value}
        elif key != "extends":
            merged[key] = value
    merged["extends"] = base
    return merged


@dataclass(frozen=True)
class ParameterSet:
    """A named parameter set of a tangential model.

    Parameters
    ----------
    name : str
        Set name, e.g. ``"wet"``, ``"wet-isothermal"``, ``"dry"``, or a path to a ``.toml`` file.
    model : {"ecf", "polach"}

    Examples
    --------
    >>> ps = ParameterSet("wet-isothermal")
    >>> ps.data["extends"], ps.options["temperature_dependence"]
    ('wet', False)
    """

    name: str
    model: str = "ecf"
    data: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self):
        if self.model not in SCHEMAS:
            raise InputError(f"unknown model {self.model!r} for parameter sets; valid: {', '.join(SCHEMAS)}")
        data = _load(str(self.name), self.model, ())
        said = data.get("model")
        if isinstance(said, str) and said != self.model and said in SCHEMAS:
            raise InputError(f"{self.name} is a {said} parameter set (model = {said!r} in it), not an {self.model} "
                             f"one: use it with --model {said} (ModelSetup({said!r}, ...))")  # fmt: skip
        _validate(data, self.model, str(self.name))
        object.__setattr__(self, "data", data)
        keys = data.get("citations", ())
        cite(*keys)

    @property
    def description(self) -> str:
        return self.data.get("description", "")

    @property
    def provenance(self) -> dict:
        """status, source, calibrated_to, citations, extends and per-value sources."""
        keys = ("status", "source", "calibrated_to", "calibration_script", "citations", "checked", "extends")
        out = {k: self.data[k] for k in keys if k in self.data}
        out["values"] = self.data.get("provenance", {})
        if "validity" in self.data:
            out["validity"] = self.validity
        return out

    @property
    def validity(self) -> dict:
        """The set's stated range of validity (``[validity]`` of its file; not inherited through ``extends`` key
        by key): ``speed_kmh`` and ``entry_temperature_C`` as [low, high] where stated, and the ``basis`` of the
        statement. Empty: no range stated. See :func:`validity_notes`."""
        return {k: (list(v) if isinstance(v, list) else v) for k, v in self.data.get("validity", {}).items()}

    @property
    def coefficients(self) -> dict:
        return dict(self.data["coefficients"])

    @property
    def options(self) -> dict:
        """Model options stored with the set (ECF: temperature_dependence, plastic_branch, …)."""
        return dict(self.data.get("options", {}))

    def info(self, key: str) -> dict:
        """Unit, range, value and source of one coefficient.

        Parameters
        ----------
        key : str
            The coefficient's name.

        Returns
        -------
        dict
            ``value``, ``unit``, ``range`` (low, high; or the choices) and ``source``.
        """
        schema = self._schema()
        if key not in schema:
            raise InputError(f"parameter set {self.name!r} has no coefficient {key!r}; valid: {', '.join(schema)}")
        entry = schema[key]
        unit, rng = (entry[0], tuple(entry[1])) if entry[0] == "choice" else (entry[0], (entry[1], entry[2]))
        return {
            "value": self.data["coefficients"].get(key),
            "unit": unit,
            "range": rng,
            "source": self.data.get("provenance", {}).get(key, self.data.get("source", "")),
        }

    def _schema(self) -> dict:
        return SCHEMAS["ecf"][self.data["law"]] if self.model == "ecf" else SCHEMAS[self.model]

    def law(self) -> ThirdBodyLaw:
        """The third-body law of an ECF set."""
        if self.model != "ecf":
            raise InputError(f"parameter set {self.name!r} is a {self.model} set, not an ECF law")
        return ThirdBodyLaw(
            kind=self.data["law"],
            coefficients=self.coefficients,
            p_range=tuple(self.data.get("p_range_MPa", DEFAULT_P_RANGE)),
            T_range=tuple(self.data.get("T_range_C", DEFAULT_T_RANGE)),
        )


#: the keys of a set's ``[validity]`` table: name -> unit
VALIDITY_KEYS = {"speed_kmh": "km/h", "entry_temperature_C": "°C"}


def validity_notes(validity: dict, name: str, speed_kmh=None, entry_temperature_C=None) -> list[str]:
    """Sentences for a run that leaves a set's stated range of validity (none inside it).

    Parameters
    ----------
    validity : dict
        :attr:`ParameterSet.validity` (or a model's ``provenance["validity"]``).
    name : str
        The set's name, for the sentence.
    speed_kmh, entry_temperature_C : float or (float, float), optional
        The value or the (lowest, highest) values the run reaches. [km/h], [°C]

    Examples
    --------
    >>> (note,) = validity_notes({"speed_kmh": [250, 350], "basis": "Fig. 8's shape"}, "wet-film", speed_kmh=100.0)
    >>> for part in note.split("; "):
    ...     print(part)
    parameter set wet-film is stated valid for 250-350 km/h (Fig. 8's shape)
    this run reaches 100 km/h: an extrapolation
    """
    notes = []
    if not validity:
        return notes
    for key, value in (("speed_kmh", speed_kmh), ("entry_temperature_C", entry_temperature_C)):
        band = validity.get(key)
        if band is None or value is None:
            continue
        lo_run, hi_run = (min(value), max(value)) if isinstance(value, (tuple, list)) else (value, value)
        lo, hi = band
        if lo_run >= lo - 1e-9 and hi_run <= hi + 1e-9:
            continue
        unit = VALIDITY_KEYS[key]
        reach = f"{lo_run:.4g} {unit}" if lo_run == hi_run else f"{lo_run:.4g}-{hi_run:.4g} {unit}"
        basis = f" ({validity['basis']})" if validity.get("basis") else ""
        notes.append(f"parameter set {name} is stated valid for {lo:g}-{hi:g} {unit}{basis}; this run reaches "
                     f"{reach}: an extrapolation")  # fmt: skip
    return notes


def _validate(data, model, name):
    where = f"{model} parameter file {name}" if str(name).endswith(".toml") else f"parameter set {model}/{name}"
    stray = [k for k in data if k not in SET_KEYS]
    if stray:
        import difflib

        hints = []
        for k in stray:
            near = difflib.get_close_matches(k, SET_KEYS, n=1)
            hints.append(f"{k!r}" + (f" (did you mean {near[0]!r}?)" if near else ""))
        raise InputError(f"{where}: unknown key(s) {', '.join(hints)}; valid: {', '.join(SET_KEYS)}")
    for key, band in data.get("validity", {}).items():
        if key == "basis":
            if not isinstance(band, str):
                raise InputError(f"{where}: validity basis must be a sentence")
            continue
        if key not in VALIDITY_KEYS:
            raise InputError(f"{where}: unknown validity key {key!r}; valid: {', '.join(VALIDITY_KEYS)}, basis")
        ok = isinstance(band, list) and len(band) == 2 and all(check.is_real(b) for b in band) and band[0] < band[1]
        if not ok:
            raise InputError(f"{where}: validity {key} must be [low, high] with low < high")
    for key in ("description", "status", "source", "coefficients"):
        if key not in data:
            raise InputError(f"{where}: missing '{key}'")
    if data["status"] not in _STATUS:
        raise InputError(f"{where}: status must be one of {', '.join(sorted(_STATUS))}")
    if data["status"] == "calibration" and "calibrated_to" not in data:
        raise InputError(f"{where}: a calibration must say what it was calibrated to ('calibrated_to')")
    named = set(data.get("provenance", {})) - set(data["coefficients"]) - set(data.get("options", {})) - {"structure"}
    if named:
        import difflib

        valid = [*data["coefficients"], *data.get("options", {}), "structure"]
        hints = [f"{k!r}" + (f" (did you mean {n[0]!r}?)" if (n := difflib.get_close_matches(k, valid, n=1)) else "")
                 for k in sorted(named)]  # fmt: skip
        raise InputError(f"{where}: [provenance] names no coefficient or option (or 'structure', the law's): "
                         f"{', '.join(hints)}")  # fmt: skip
    if model == "ecf":
        if "law" not in data:
            raise InputError(f"{where}: missing 'law' (one of {', '.join(LAW_SCHEMAS)})")
        check_coefficients(data["law"], data["coefficients"], where)
        return
    schema = SCHEMAS[model]
    for key, value in data["coefficients"].items():
        if key not in schema:
            raise InputError(f"{where}: unknown coefficient {key!r}; valid: {', '.join(schema)}")
        unit, lo, hi = schema[key]
        if isinstance(value, bool) or not (check.is_real(value) and lo <= value <= hi):
            raise bad_coefficient(where, key, value, unit, lo, hi)
    missing = [k for k in schema if k not in data["coefficients"]]
    if missing:
        raise InputError(f"{where}: missing coefficient(s) {', '.join(missing)}")
    c = data["coefficients"]
    if model == "polach" and c["kS"] > c["kA"]:
        raise InputError(f"{where}: Polach's method needs kS <= kA (kS = {c['kS']}, kA = {c['kA']})")
