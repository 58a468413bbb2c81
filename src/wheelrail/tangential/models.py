"""The registry of tangential models and the resolution of a model's parameters and options.

Every model has the one signature ``model(grid, flexibilities, state, parameters, options, *,
entry_temperature, displacement, water_temperature) -> TangentialResult``. :func:`resolve` turns a name, a
parameter choice (a set name, a mapping of values or a ready parameter object) and option overrides into a
:class:`Model` that evaluates it; creep curves, the braking loop and the CLI all go through it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from wheelrail.kalker import Flexibilities
    from wheelrail.normal.patch import ContactGrid

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from wheelrail.errors import InputError
from wheelrail.parameters.laws import ThirdBodyLaw
from wheelrail.registry import Registry
from wheelrail.tangential.ecf import ECFOptions, ecf, ecf_parameters
from wheelrail.tangential.exact import ExactTangentialOptions, exact_parameters, exact_tangential
from wheelrail.tangential.fastsim import FastsimOptions, fastsim
from wheelrail.tangential.friction import friction_parameters
from wheelrail.tangential.mixed import mixed_lubrication
from wheelrail.tangential.polach import polach, polach_parameters
from wheelrail.tangential.result import TangentialResult
from wheelrail.tangential.state import RollingState

__all__ = ["TANGENTIAL_MODELS", "tangential_models", "Model", "resolve"]

TANGENTIAL_MODELS = Registry("tangential model")
TANGENTIAL_MODELS.register(
    "ecf",
    ecf,
    "Extended Creep Force model: elastic wheel/rail + elasto-plastic third-body layer, flash temperature",
    ("Meierhofer2015", "ReferencePaper", "ErtzKnothe2002"),
    options=ECFOptions,
    default_params="wet",
    parameters=lambda params: ecf_parameters(params, "wet"),
    temperature=True,
    transient=True,
)
TANGENTIAL_MODELS.register(
    "mixed",
    mixed_lubrication,
    "mixed-lubrication wet contact: EHL water film and asperities sharing the load by film ratio, on the ECF layer",
    ("HamrockDowson1978", "GreenwoodTripp1970", "Chen2005", "Meierhofer2015"),
    options=ECFOptions,
    default_params="wet-mixed",
    parameters=lambda params: ecf_parameters(params, "wet-mixed", kind="mixed", name="mixed"),
    temperature=True,
    transient=True,
)
TANGENTIAL_MODELS.register(
    "fastsim",
    fastsim,
    "Kalker's FASTSIM (simplified theory), constant or falling friction",
    ("Kalker1982",),
    options=FastsimOptions,
    default_params=None,
    parameters=friction_parameters,
    temperature=False,
    transient=False,
    friction_law=True,
)
TANGENTIAL_MODELS.register(
    "exact",
    exact_tangential,
    "Kalker's exact theory of steady rolling on an element grid: Coulomb or falling friction, or the ECF layer",
    ("Kalker1990",),
    options=ExactTangentialOptions,
    default_params=None,
    parameters=exact_parameters,
    # temperature with an ECF third-body law (a set such as wet), none with a friction law
    temperature=lambda params: isinstance(params, ThirdBodyLaw),
    transient=False,
    friction_law=True,
)
TANGENTIAL_MODELS.register(
    "polach",
    polach,
    "Polach's closed-form creep-force method (2005) with falling friction",
    ("Polach2005",),
    options=None,
    default_params="wet",
    parameters=polach_parameters,
    temperature=False,
    transient=False,
)


def tangential_models() -> dict[str, str]:
    """Names and one-line descriptions of the tangential models."""
    return TANGENTIAL_MODELS.describe()


@dataclass(frozen=True)
class Model:
    """A tangential model with its parameters and options resolved, ready to evaluate.

    Attributes
    ----------
    name : str
    parameters : object
        ThirdBodyLaw (ECF), FrictionLaw (FASTSIM) or PolachParameters.
    options : object or None
        ECFOptions, FastsimOptions or None.
    parameter_set : str or None
        Name of the set the parameters came from.
    provenance : dict
        The set's provenance (empty for values given directly).
    """

    name: str
    parameters: Any
    options: Any
    parameter_set: str | None = None
    provenance: dict = field(default_factory=dict, compare=False)

    @property
    def has_temperature(self) -> bool:
        info = TANGENTIAL_MODELS[self.name].info["temperature"]
        return bool(info(self.parameters) if callable(info) else info)

    @property
    def is_transient(self) -> bool:
        return bool(TANGENTIAL_MODELS[self.name].info["transient"])

    def evaluate(
        self,
        grid: ContactGrid,
        flexibilities: Flexibilities,
        state: RollingState,
        *,
        entry_temperature: float = 25.0,
        displacement: np.ndarray | None = None,
        water_temperature: float | None = None,
    ) -> TangentialResult:
        """One evaluation on one patch.

        Parameters
        ----------
        grid : ContactGrid
            The patch's grid and pressure.
        flexibilities : Flexibilities
            Kalker's L1, L2, L3 of the patch. [m/Pa]
        state : RollingState
            Speeds and creepages.
        entry_temperature : float
            Of the surfaces entering the contact (models with a temperature). [°C]
        displacement : ndarray, optional
            The transient models' plastic displacement carried from the last step. [m]
        water_temperature : float, optional
            Where a temperature model's softening starts (default the entry temperature; models without
            temperature ignore it). [°C]

        Returns
        -------
        TangentialResult
        """
        fn = TANGENTIAL_MODELS[self.name].function
        return fn(
            grid,
            flexibilities,
            state,
            self.parameters,
            self.options,
            entry_temperature=entry_temperature,
            displacement=displacement,
            water_temperature=water_temperature,
        )

    def validity_notes(self, speed_kmh=None, entry_temperature_C=None, warn: bool = False) -> list[str]:
        """Sentences for a run outside the parameter set's stated range of validity
        (:func:`wheelrail.parameters.validity_notes`).

        Parameters
        ----------
        speed_kmh : float or (float, float), optional
            The speed, or the lowest and highest the run reaches. [km/h]
        entry_temperature_C : float or (float, float), optional
            Likewise the entry temperature. [°C]
        warn : bool
            Also issue each as a :class:`~wheelrail.errors.WheelRailWarning`.

        Returns
        -------
        list of str
        """
        import warnings

        from wheelrail.errors import WheelRailWarning
        from wheelrail.parameters import validity_notes

        name = self.parameter_set or "(given values)"
        notes = validity_notes(self.provenance.get("validity", {}), name, speed_kmh, entry_temperature_C)
        if warn:
            for note in notes:
                warnings.warn(note, WheelRailWarning, stacklevel=3)
        return notes

    def options_dict(self) -> dict:
        """The options as JSON-ready values."""
        if self.options is None:
            return {}
        if hasattr(self.options, "as_dict"):
            return self.options.as_dict()
        return dict(self.options.__dict__)


def _parameters(name: str, params):
    """(parameters, options stored with the set, set name, provenance): what the model's entry loads from the
    choice (its ``parameters`` loader, registered beside the model; no name is asked here)."""
    entry = TANGENTIAL_MODELS[name]
    load = entry.info.get("parameters")
    if load is None:
        raise InputError(f"the {entry.name} model registers no parameter loader (Registry.register(..., "
                         "parameters=callable))")  # fmt: skip
    return load(params)


def resolve(name: str, params: Any = None, options: Any = None) -> Model:
    """A ready :class:`Model` from a registry name, a parameter choice and option overrides.

    Parameters
    ----------
    name : str
        A name of :data:`TANGENTIAL_MODELS`.
    params : str, ParameterSet, dict or parameter object, optional
        Default: the model's default set (ECF and Polach ``wet``; FASTSIM μ0 = 0.3).
    options : dict or options object, optional
        A dict overrides single options on top of those stored with the parameter set (the one merge rule); an
        options object is used as it is.

    Examples
    --------
    >>> m = resolve("ecf", "wet", {"max_iterations": 50})
    >>> m.options.max_iterations, m.options.plastic_branch, m.parameter_set
    (50, 'incremental', 'wet')
    """
    entry = TANGENTIAL_MODELS[name]
    parameters, set_options, set_name, prov = _parameters(entry.name, params)
    otype = entry.info["options"]
    if otype is None:
        if options:
            raise InputError(f"the {entry.name} model has no options")
        opts = None
    elif isinstance(options, otype):
        opts = options
    elif options is None or isinstance(options, dict):
        merged = {**set_options, **(options or {})}
        opts = otype.from_dict(merged) if hasattr(otype, "from_dict") else otype(**merged)
    else:
        raise InputError(f"options of the {entry.name} model: a dict or {otype.__name__}")
    return Model(entry.name, parameters, opts, set_name, prov)
