"""Tangential contact: FASTSIM, Polach and the ECF third-body model, chosen by name.

``creep_curve(model, creepages, speed, ...)`` runs any of them over a list of creepages;
:func:`tangential_models` lists the names.
"""

from wheelrail.tangential.curves import CreepCurve, creep_curve, tangential_models

__all__ = ["creep_curve", "CreepCurve", "tangential_models"]
