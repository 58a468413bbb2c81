"""Named parameter sets with provenance (like PyBaMM's), stored as TOML data files.

``ParameterSet("wet")`` loads ``sets/ecf/wet.toml``; ``ParameterSet("wet", model="polach")`` the Polach set.
Every file says where its numbers come from: ``status`` is ``calibration`` (fitted by wheelrail, the target is
named in ``calibrated_to``), ``literature`` (values as commonly quoted, with the citation and whether they were
checked) or ``published``. Keys are checked against a schema with units and ranges.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from importlib import resources

from wheelrail.errors import InputError

__all__ = ["ParameterSet", "parameter_sets", "SCHEMA"]

#: name -> (unit, low, high) of every coefficient a parameter file may carry
SCHEMA = {
    "ecf": {
        "a1_wet": ("-", 0.0, 1.0),
        "a2_wet": ("-", 0.0, 1.0),
        "a1_dry": ("-", 0.0, 1.5),
        "a2_dry": ("-", 0.0, 1.5),
        "theta_wet": ("degC", 0.1, 5000.0),
        "theta_dry": ("degC", 0.1, 5000.0),
        "T_transition": ("degC", -50.0, 1000.0),
        "dT_transition": ("degC", 0.01, 500.0),
        "T_ref": ("degC", -50.0, 500.0),
        "Le": ("um/MPa", 0.0, 1000.0),
        "Lp": ("um/MPa", 1e-6, 1e5),
        "Le_p": ("um/MPa/MPa", -10.0, 10.0),
        "Lp_p": ("um/MPa/MPa", -100.0, 100.0),
    },
    "polach": {
        "mu0": ("-", 0.0, 1.5),
        "A": ("-", 0.0, 1.0),
        "B": ("s/m", 0.0, 100.0),
        "kA": ("-", 0.0, 1.0),
        "kS": ("-", 0.0, 1.0),
    },
}
_OPTION_KEYS = {"temperature_dependence", "plastic_branch", "heat_partition", "dissipation"}
_STATUS = {"calibration", "literature", "published"}


def _sets_dir(model):
    return resources.files("wheelrail.parameters") / "sets" / model


def parameter_sets(model: str = "ecf") -> dict:
    """Names and descriptions of the parameter sets of a model."""
    try:
        entries = sorted((p for p in _sets_dir(model).iterdir() if p.name.endswith(".toml")), key=lambda p: p.name[:-5])
    except (FileNotFoundError, NotADirectoryError):
        return {}
    out = {}
    for p in entries:
        data = tomllib.loads(p.read_text())
        out[p.name[:-5]] = data.get("description", "")
    return out


@dataclass(frozen=True)
class ParameterSet:
    """A named parameter set of a tangential model.

    Parameters
    ----------
    name : str
        Set name, e.g. ``"wet"``, ``"wet-isothermal"``, ``"dry"``.
    model : {"ecf", "polach"}
    """

    name: str
    model: str = "ecf"
    data: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self):
        if self.model not in SCHEMA:
            raise InputError(f"unknown model {self.model!r} for parameter sets; valid: {', '.join(SCHEMA)}")
        available = parameter_sets(self.model)
        if self.name not in available:
            raise InputError(f"unknown {self.model} parameter set {self.name!r}; valid: {', '.join(available)}")
        text = (_sets_dir(self.model) / f"{self.name}.toml").read_text()
        data = tomllib.loads(text)
        _validate(data, self.model, self.name)
        object.__setattr__(self, "data", data)

    @property
    def description(self) -> str:
        return self.data.get("description", "")

    @property
    def provenance(self) -> dict:
        """status, source, calibrated_to, citations and per-value sources."""
        keys = ("status", "source", "calibrated_to", "calibration_script", "citations", "checked")
        out = {k: self.data[k] for k in keys if k in self.data}
        out["values"] = self.data.get("provenance", {})
        return out

    @property
    def coefficients(self) -> dict:
        return dict(self.data["coefficients"])

    @property
    def options(self) -> dict:
        """Model options stored with the set (ECF: temperature_dependence, plastic_branch, …)."""
        return dict(self.data.get("options", {}))

    def law(self):
        """The third-body law of an ECF set."""
        from wheelrail.parameters.laws import ThirdBodyLaw

        if self.model != "ecf":
            raise InputError(f"parameter set {self.name!r} is a {self.model} set, not an ECF law")
        return ThirdBodyLaw(
            kind=self.data["law"],
            coefficients=self.coefficients,
            p_range=tuple(self.data.get("p_range_MPa", (0.0, 3000.0))),
            T_range=tuple(self.data.get("T_range_C", (-50.0, 1200.0))),
        )


def _validate(data, model, name):
    where = f"parameter set {model}/{name}"
    for key in ("description", "status", "source", "coefficients"):
        if key not in data:
            raise InputError(f"{where}: missing '{key}'")
    if data["status"] not in _STATUS:
        raise InputError(f"{where}: status must be one of {', '.join(sorted(_STATUS))}")
    if data["status"] == "calibration" and "calibrated_to" not in data:
        raise InputError(f"{where}: a calibration must say what it was calibrated to ('calibrated_to')")
    schema = SCHEMA[model]
    for key, value in data["coefficients"].items():
        if key not in schema:
            raise InputError(f"{where}: unknown coefficient {key!r}; valid: {', '.join(schema)}")
        unit, lo, hi = schema[key]
        if not (isinstance(value, (int, float)) and lo <= value <= hi):
            raise InputError(f"{where}: {key} = {value!r} {unit} outside its range [{lo}, {hi}]")
    for key in data.get("options", {}):
        if key not in _OPTION_KEYS:
            raise InputError(f"{where}: unknown option {key!r}; valid: {', '.join(sorted(_OPTION_KEYS))}")
