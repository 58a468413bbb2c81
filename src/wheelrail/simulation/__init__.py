"""Running the models: braking scenarios, the contact and model set-ups, the braking loop and creep curves."""

from wheelrail.simulation.braking import BrakingResult, BrakingSimulation
from wheelrail.simulation.curves import CurveTable, creep_curve, creep_table, curve_to_csv, curve_to_json
from wheelrail.simulation.scenario import (
    PROGRAMMES,
    BrakingScenario,
    CallableProgramme,
    Programme,
    RiseHoldFallProgramme,
    SineProgramme,
    TabulatedProgramme,
    programme_from_name,
)
from wheelrail.simulation.setup import ContactSetup, ModelSetup

__all__ = [
    "BrakingScenario",
    "ContactSetup",
    "ModelSetup",
    "BrakingSimulation",
    "BrakingResult",
    "creep_curve",
    "creep_table",
    "CurveTable",
    "curve_to_csv",
    "curve_to_json",
    "Programme",
    "SineProgramme",
    "RiseHoldFallProgramme",
    "TabulatedProgramme",
    "CallableProgramme",
    "programme_from_name",
    "PROGRAMMES",
]
