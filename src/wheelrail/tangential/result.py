"""The one result type of every tangential model."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["TangentialResult", "ContactTotals", "combine"]


@dataclass(frozen=True)
class TangentialResult:
    """Forces, maps and convergence of one tangential evaluation on one patch (SI; maps in grid order, shape
    (ny, nx); a map a model does not have is ``None``).

    Attributes
    ----------
    model : str
        Registry name of the model.
    force_x, force_y : float
        Creep forces F_x, F_y, with the sign of the creepages (positive F_x brakes the wheelset when ξ > 0). [N]
    moment_z : float
        Spin moment M_z = Σ (x τ_y − y τ_x) ΔA. [N m]
    normal_load : float
        N = Σ p ΔA of the grid (every model normalises μ by it). [N]
    tau_x, tau_y : ndarray or None
        Tangential stresses. [Pa]
    temperature : ndarray or None
        Surface (flash) temperature. [°C]
    elastic : ndarray of bool or None
        Cells in the adhesion range (stick; ECF: third-body layer elastic).
    heat_flux : ndarray or None
        Frictional heat flux density q. [W/m²]
    dissipated_power : float
        Frictional power turned into heat, Σ q ΔA (or F·w where the model has no map). [W]
    iterations : ndarray of int or None
        Evaluations per cell of an iterative model.
    n_unconverged : int
        Cells whose iteration did not converge (0 for direct models).
    extra : dict
        Model-specific maps (ECF ``plastic_displacement`` [m]; FASTSIM ``slip_x``, ``slip_y`` [m/s]).
    summary : dict or None
        The maps' summary where the compiled kernel computed it on the way (``temperature_max``, ``tau_max``,
        ``slip_area``, ``max_iterations``); the properties below read it instead of reducing the maps again.
    """

    model: str
    force_x: float
    normal_load: float
    force_y: float = 0.0
    moment_z: float = 0.0
    tau_x: np.ndarray | None = None
    tau_y: np.ndarray | None = None
    temperature: np.ndarray | None = None
    elastic: np.ndarray | None = None
    heat_flux: np.ndarray | None = None
    dissipated_power: float = math.nan
    iterations: np.ndarray | None = None
    n_unconverged: int = 0
    extra: dict = field(default_factory=dict, repr=False)
    grid: object = field(default=None, repr=False)
    summary: dict | None = field(default=None, repr=False)

    @property
    def mu(self) -> float:
        """Adhesion coefficient μ = F_x / N. [-]"""
        return self.force_x / self.normal_load if self.normal_load > 0 else 0.0

    @property
    def converged(self) -> bool:
        """Every cell converged."""
        return self.n_unconverged == 0

    @property
    def tau_max(self) -> float:
        """Largest tangential stress magnitude (NaN for a model without maps). [Pa]"""
        if self.tau_x is None or self.tau_x.size == 0:
            return math.nan
        if self.summary is not None:
            return self.summary["tau_max"]
        if self.tau_y is None:
            return float(max(self.tau_x.max(), -self.tau_x.min()))
        return float(np.max(np.hypot(self.tau_x, self.tau_y)))

    @property
    def temperature_max(self) -> float:
        """Largest surface temperature (NaN for a model without temperature). [°C]"""
        if self.temperature is None or self.temperature.size == 0:
            return math.nan
        if self.summary is not None:
            return self.summary["temperature_max"]
        return float(self.temperature.max())

    @property
    def max_iterations(self) -> int:
        """Largest number of evaluations of a cell (0 for direct models). [-]"""
        if self.iterations is None or self.iterations.size == 0:
            return 0
        return self.summary["max_iterations"] if self.summary is not None else int(self.iterations.max())

    @property
    def slip_fraction(self) -> float:
        """Area fraction of the loaded cells outside the adhesion range (NaN without a map). [-]"""
        if self.elastic is None or self.grid is None:
            return math.nan
        g = self.grid
        tot = g.loaded_area
        if tot <= 0:
            return 0.0
        if self.summary is not None:
            return min(self.summary["slip_area"] / tot, 1.0)  # (the kernel's sum in another order)
        return float(np.sum(g.area * (g.loaded & ~self.elastic)) / tot)


@dataclass(frozen=True)
class ContactTotals:
    """One wheel's contact summed over its patches (:func:`combine`): the one place the patches are added up.

    ``normal_load``, ``force_x``, ``force_y`` [N], ``moment_z`` [N m] and ``dissipated_power`` [W] are sums;
    ``mu`` = ΣF_x/ΣN; ``temperature_max`` [°C] and ``tau_max`` [Pa] the largest of the patches (NaN where no
    patch has a map); ``slip_fraction`` the load-weighted mean (NaN if any patch has none); ``max_iterations`` the
    largest, ``n_unconverged`` the sum, ``converged`` all.

    Attributes
    ----------
    normal_load, force_x, force_y : float
        [N]
    moment_z : float
        [N m]
    mu : float
        ΣF_x/ΣN. [-]
    temperature_max : float
        [°C]
    tau_max : float
        [Pa]
    slip_fraction : float
        [-]
    max_iterations, n_unconverged : int
    converged : bool
    dissipated_power : float
        [W]
    """

    normal_load: float
    force_x: float
    force_y: float
    moment_z: float
    mu: float
    temperature_max: float
    tau_max: float
    slip_fraction: float
    max_iterations: int
    n_unconverged: int
    converged: bool
    dissipated_power: float


def _largest(values) -> float:
    finite = [v for v in values if not math.isnan(v)]
    return max(finite) if finite else math.nan


def combine(results) -> ContactTotals:
    """The patches' results of one wheel as :class:`ContactTotals` (μ = ΣF_x/ΣN, the one aggregation).

    Parameters
    ----------
    results : iterable of TangentialResult
        One per patch.

    Returns
    -------
    ContactTotals

    Examples
    --------
    >>> a = TangentialResult("x", force_x=30.0, normal_load=100.0)
    >>> b = TangentialResult("x", force_x=10.0, normal_load=100.0)
    >>> combine([a, b]).mu
    0.2
    """
    results = list(results)
    load = sum(r.normal_load for r in results)
    fx = sum(r.force_x for r in results)
    sf = [r.slip_fraction for r in results]
    return ContactTotals(
        normal_load=load,
        force_x=fx,
        force_y=sum(r.force_y for r in results),
        moment_z=sum(r.moment_z for r in results),
        mu=fx / load if load > 0 else 0.0,
        temperature_max=_largest(r.temperature_max for r in results),
        tau_max=_largest(r.tau_max for r in results),
        slip_fraction=(
            math.nan
            if any(math.isnan(f) for f in sf) or load <= 0
            else sum(f * r.normal_load for f, r in zip(sf, results)) / load
        ),  # fmt: skip
        max_iterations=max((r.max_iterations for r in results), default=0),
        n_unconverged=sum(r.n_unconverged for r in results),
        converged=all(r.converged for r in results),
        dissipated_power=sum(r.dissipated_power for r in results),
    )
