"""Tangential contact: FASTSIM, Polach and the ECF third-body model, chosen by name from one registry.

Every model takes ``(grid, flexibilities, state, parameters, options)`` and returns a
:class:`TangentialResult`; :func:`resolve` builds a ready model from a name, a parameter choice and options,
:func:`tangential_models` lists the names. Creep curves over many creepages are in
:func:`wheelrail.simulation.creep_curve`.
"""

from wheelrail.tangential.models import TANGENTIAL_MODELS, Model, resolve, tangential_models
from wheelrail.tangential.result import TangentialResult
from wheelrail.tangential.state import RollingState

__all__ = ["RollingState", "TangentialResult", "TANGENTIAL_MODELS", "Model", "resolve", "tangential_models"]
