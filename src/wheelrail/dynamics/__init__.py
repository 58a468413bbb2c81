"""Closed-loop braking: vehicle and wheelsets, brake demand and actuator, wheel-slide protection, adhesion maps,
rail conditions along the track, and the stop to standstill (docs/closed-loop.md)."""

from wheelrail.dynamics.adhesion_map import AdhesionMap, MapAxes, build_map
from wheelrail.dynamics.brake import BrakeActuator, BrakeDemand, Valve
from wheelrail.dynamics.controllers import Command, IdealCreepageController, Measurement, NoController, WSPController
from wheelrail.dynamics.stopping import StopResult, StopScenario, StopSimulation
from wheelrail.dynamics.track import Section, TrackConditions
from wheelrail.dynamics.vehicle import Vehicle

__all__ = [
    "Vehicle",
    "BrakeDemand",
    "BrakeActuator",
    "Valve",
    "Measurement",
    "Command",
    "NoController",
    "WSPController",
    "IdealCreepageController",
    "AdhesionMap",
    "MapAxes",
    "build_map",
    "TrackConditions",
    "Section",
    "StopScenario",
    "StopSimulation",
    "StopResult",
]
