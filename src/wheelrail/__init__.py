"""wheelrail: wheel–rail rolling contact and adhesion, transient and hot.

The package is organised by stage (imports flow one way): ``profiles`` → ``geometry`` → ``normal`` →
``kalker`` → ``tangential`` / ``thermal`` → ``braking``; ``plotting`` and ``cli`` sit on top. Heavy modules are
imported lazily: ``import wheelrail`` is cheap, and the names below load their module on first use.
"""

from __future__ import annotations

import importlib

try:
    from wheelrail._version import __version__
except ImportError:  # pragma: no cover - running from a source tree without a build
    __version__ = "0+unknown"

_LAZY = {
    "Material": "wheelrail.materials",
    "STEEL": "wheelrail.materials",
    "combined_elastic": "wheelrail.materials",
    "load_profile": "wheelrail.profiles",
    "read_profile": "wheelrail.profiles",
    "builtin_profiles": "wheelrail.profiles",
    "TrackGeometry": "wheelrail.geometry",
    "place_wheel_on_rail": "wheelrail.geometry",
    "solve_normal": "wheelrail.normal",
    "solve_contact": "wheelrail.normal",
    "hertz_from_radii": "wheelrail.normal",
    "normal_methods": "wheelrail.normal",
    "kalker_coefficients": "wheelrail.kalker",
    "flexibilities": "wheelrail.kalker",
    "WheelRailError": "wheelrail.errors",
    "InputError": "wheelrail.errors",
    "NoContactError": "wheelrail.errors",
    "ConvergenceError": "wheelrail.errors",
}

__all__ = ["__version__", *_LAZY]


def __getattr__(name):
    mod = _LAZY.get(name)
    if mod is None:
        raise AttributeError(f"module 'wheelrail' has no attribute {name!r}")
    value = getattr(importlib.import_module(mod), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(__all__)
