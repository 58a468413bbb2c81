"""Calibration: fit a tangential model's parameters to measured creep curves (:func:`calibrate`), fit ECF sets
to the features of a creep curve (:mod:`.features`: the paper's Fig. 8, typical dry curves) and study a wet set
(:mod:`.studies`). ``python -m wheelrail.calibration`` runs the feature fits and the studies.
"""

from __future__ import annotations

from wheelrail.calibration.features import (
    BOILING,
    WET_TARGET,
    calibrate_boiling,
    calibrate_dry,
    calibrate_film,
    calibrate_wet,
    wet_features,
)
from wheelrail.calibration.measured import (
    FIT_SPACES,
    SYNTHETIC_TRUTH,
    CalibrationResult,
    Measurements,
    calibrate,
    data_precision,
    synthetic_measurements,
    write_measurements,
)
from wheelrail.calibration.studies import (
    contact_features,
    contact_markdown,
    planning_adhesion,
    regularisation_markdown,
    regularisation_study,
    robustness_markdown,
    wet_robustness,
)

__all__ = [
    "BOILING",
    "FIT_SPACES",
    "SYNTHETIC_TRUTH",
    "WET_TARGET",
    "CalibrationResult",
    "Measurements",
    "calibrate",
    "calibrate_boiling",
    "calibrate_dry",
    "calibrate_film",
    "calibrate_wet",
    "contact_features",
    "contact_markdown",
    "data_precision",
    "planning_adhesion",
    "regularisation_markdown",
    "regularisation_study",
    "robustness_markdown",
    "synthetic_measurements",
    "wet_features",
    "wet_robustness",
    "write_measurements",
]
