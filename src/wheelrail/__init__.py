"""wheelrail: wheel–rail rolling contact and adhesion, transient and hot.

The package is organised by stage; imports flow one way (tested):

* ``profiles`` → ``geometry`` → ``normal`` (Hertz, KP, KPEC) → ``kalker``;
* ``thermal`` (flash temperature, the wheel's memory) and ``parameters`` (named sets, third-body laws) below
  ``tangential`` (FASTSIM, Polach, ECF; one registry, one signature, one :class:`RollingState`);
* ``analysis`` (points A–E), then ``simulation`` (scenario, set-ups, the braking loop, creep curves);
* ``inputs`` (the one boundary of user units), ``calibration``, ``studies`` (sweeps), ``paper``;
* ``plotting`` and ``cli`` on top.

The front door: ``wr.BrakingSimulation(wr.BrakingScenario(), wr.ContactSetup(), wr.ModelSetup()).run()`` runs
the paper's case; ``wr.creep_curve``, ``wr.solve_contact``. Everything loads lazily: ``import wheelrail`` is cheap.
"""

from __future__ import annotations

import importlib

try:
    from wheelrail._version import __version__
except ImportError:  # pragma: no cover - running from a source tree without a build
    __version__ = "0+unknown"

_LAZY = {
    # the main job
    "BrakingSimulation": "wheelrail.simulation",
    "BrakingResult": "wheelrail.simulation",
    "BrakingScenario": "wheelrail.simulation",
    "ContactSetup": "wheelrail.simulation",
    "ModelSetup": "wheelrail.simulation",
    "SineProgramme": "wheelrail.simulation",
    "RiseHoldFallProgramme": "wheelrail.simulation",
    "TabulatedProgramme": "wheelrail.simulation",
    "CallableProgramme": "wheelrail.simulation",
    "creep_curve": "wheelrail.simulation",
    "RollingState": "wheelrail.tangential",
    "tangential_models": "wheelrail.tangential",
    "ParameterSet": "wheelrail.parameters",
    # contact
    "solve_contact": "wheelrail.normal",
    "solve_normal": "wheelrail.normal",
    "hertz_from_radii": "wheelrail.normal",
    "ellipse_contact": "wheelrail.normal",
    "normal_methods": "wheelrail.normal",
    "TrackGeometry": "wheelrail.geometry",
    "place_wheel_on_rail": "wheelrail.geometry",
    "load_profile": "wheelrail.profiles",
    "read_profile": "wheelrail.profiles",
    "builtin_profiles": "wheelrail.profiles",
    "kalker_coefficients": "wheelrail.kalker",
    "flexibilities": "wheelrail.kalker",
    "Material": "wheelrail.materials",
    "STEEL": "wheelrail.materials",
    "combined_elastic": "wheelrail.materials",
    # errors
    "WheelRailError": "wheelrail.errors",
    "InputError": "wheelrail.errors",
    "NoContactError": "wheelrail.errors",
    "ConvergenceError": "wheelrail.errors",
}
_SUBPACKAGES = (
    "analysis",
    "calibration",
    "geometry",
    "inputs",
    "kalker",
    "materials",
    "normal",
    "paper",
    "parameters",
    "plotting",
    "profiles",
    "simulation",
    "studies",
    "tangential",
    "thermal",
)

__all__ = ["__version__", *_LAZY, *_SUBPACKAGES]


def __getattr__(name):
    if name in _SUBPACKAGES:
        value = importlib.import_module(f"wheelrail.{name}")
    elif name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
    else:
        raise AttributeError(f"module 'wheelrail' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(__all__)
