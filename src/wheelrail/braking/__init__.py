"""Transient braking: scenarios, the time loop, points A–E and stable/unstable phases."""

from wheelrail.braking.phases import classify_segments, find_points
from wheelrail.braking.scenario import (
    BrakingScenario,
    CallableProgramme,
    RiseHoldFallProgramme,
    SineProgramme,
    TabulatedProgramme,
    programme_from_name,
)
from wheelrail.braking.simulation import BrakingResult, BrakingSimulation

__all__ = [
    "BrakingScenario",
    "BrakingSimulation",
    "BrakingResult",
    "SineProgramme",
    "RiseHoldFallProgramme",
    "TabulatedProgramme",
    "CallableProgramme",
    "programme_from_name",
    "find_points",
    "classify_segments",
]
