"""Closed-loop braking: vehicle and wheelsets, brake demand and actuator, sensors, wheel-slide protection,
adhesion maps, the rail as the axles meet it, the stop to standstill and a WSP test procedure
(docs/closed-loop.md).

The names below are loaded on first use (PEP 562): ``import wheelrail.dynamics.controllers`` (the controller
registry the CLI offers) does not load the stop, its maps and their kernels.
"""

from __future__ import annotations

import importlib

#: exported name -> submodule
_EXPORTS = {
    "AdhesionMap": "adhesion_map", "DirectModel": "adhesion_map", "MapAxes": "adhesion_map",
    "build_map": "adhesion_map",
    "BrakeActuator": "brake", "BrakeDemand": "brake", "Valve": "brake",
    "Command": "controllers", "Controller": "controllers", "IdealCreepageController": "controllers",
    "Measurement": "controllers", "NoController": "controllers", "StopContext": "controllers",
    "WSPController": "controllers", "CONTROLLERS": "controllers",
    "RailState": "rail",
    "SpeedSensors": "sensors", "phonic_wheel_resolution": "sensors",
    "StopResult": "stopping", "StopScenario": "stopping", "StopSimulation": "stopping", "StopStepper": "stopping",
    "Section": "track", "TrackConditions": "track",
    "Vehicle": "vehicle",
}  # fmt: skip

__all__ = list(_EXPORTS)


def __getattr__(name: str):
    sub = _EXPORTS.get(name)
    if sub is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{sub}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
