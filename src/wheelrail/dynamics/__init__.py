"""Closed-loop braking: vehicle and wheelsets, brake demand and actuator, sensors, wheel-slide protection,
adhesion maps, the rail as the axles meet it, the stop to standstill and a WSP test procedure
(docs/closed-loop.md)."""

from wheelrail.dynamics.adhesion_map import AdhesionMap, DirectModel, MapAxes, build_map
from wheelrail.dynamics.brake import BrakeActuator, BrakeDemand, Valve
from wheelrail.dynamics.controllers import (
    Command,
    Controller,
    IdealCreepageController,
    Measurement,
    NoController,
    StopContext,
    WSPController,
)
from wheelrail.dynamics.rail import RailState
from wheelrail.dynamics.sensors import SpeedSensors, phonic_wheel_resolution
from wheelrail.dynamics.stopping import StopResult, StopScenario, StopSimulation, StopStepper
from wheelrail.dynamics.track import Section, TrackConditions
from wheelrail.dynamics.vehicle import Vehicle

__all__ = [
    "Vehicle",
    "BrakeDemand",
    "BrakeActuator",
    "Valve",
    "SpeedSensors",
    "phonic_wheel_resolution",
    "Measurement",
    "Command",
    "Controller",
    "StopContext",
    "NoController",
    "WSPController",
    "IdealCreepageController",
    "AdhesionMap",
    "MapAxes",
    "DirectModel",
    "build_map",
    "RailState",
    "TrackConditions",
    "Section",
    "StopScenario",
    "StopSimulation",
    "StopStepper",
    "StopResult",
]
