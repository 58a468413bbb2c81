"""The mixed-lubrication wet contact: the ECF model whose third-body layer is a water film and asperity contacts
sharing the load (docs/model.md §5.5).

The film's thickness comes from elastohydrodynamic theory with water's viscosity at the layer temperature, the
film ratio Λ from the wheel's and the rail's roughness, the asperities' share of the load from Λ; the asperities
carry boundary friction, the film its limiting shear. The elastic and plastic structure, the flash temperature
and the temperature iteration are those of :func:`wheelrail.tangential.ecf.ecf`. Its parameter sets have
``law = "mixed"`` (:mod:`wheelrail.parameters.laws`), e.g. ``wet-mixed``.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from wheelrail.kalker import Flexibilities
    from wheelrail.normal.patch import ContactGrid

import numpy as np

from wheelrail.citations import cite
from wheelrail.errors import InputError
from wheelrail.tangential.ecf import ECFOptions, ecf
from wheelrail.tangential.result import TangentialResult
from wheelrail.tangential.state import RollingState

__all__ = ["mixed_lubrication"]


def mixed_lubrication(
    grid: ContactGrid,
    flexibilities: Flexibilities,
    state: RollingState,
    parameters: Any,
    options: ECFOptions | None = None,
    *,
    entry_temperature: float = 25.0,
    displacement: np.ndarray | None = None,
    water_temperature: float | None = None,
) -> TangentialResult:
    """Evaluate the mixed-lubrication wet contact on one patch (the arguments of :func:`~wheelrail.tangential.ecf.ecf`;
    ``parameters`` a :class:`~wheelrail.parameters.laws.ThirdBodyLaw` of kind ``mixed``).

    The film thins where the contact heats it.

    Parameters
    ----------
    grid : ContactGrid
    flexibilities : Flexibilities
        [m/Pa]
    state : RollingState
    parameters : ThirdBodyLaw
        Of kind ``mixed``.
    options : ECFOptions, optional
    entry_temperature : float
        Of both surfaces entering the contact. [°C]
    displacement : ndarray, optional
        The transient plastic displacement carried from the last step. [m]
    water_temperature : float, optional
        Of the water on the rail (default: the entry temperature). [°C]

    Returns
    -------
    TangentialResult
    """
    if getattr(parameters, "kind", None) != "mixed":
        raise InputError("the mixed model takes a mixed-lubrication law (a parameter set with law = \"mixed\", "
                         "e.g. wet-mixed)")  # fmt: skip
    cite("HamrockDowson1978", "GreenwoodTripp1970", "Chen2005")
    res = ecf(grid, flexibilities, state, parameters, options, entry_temperature=entry_temperature,
              displacement=displacement, water_temperature=water_temperature)  # fmt: skip
    return replace(res, model="mixed")
