"""Local friction laws shared by FASTSIM and Polach's method: constant or falling with the slip speed."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from wheelrail import _validate as check
from wheelrail.errors import InputError

__all__ = ["FrictionLaw", "falling_friction"]


def falling_friction(slip_speed: ArrayLike, mu0: float, A: float, B: float):
    """Friction coefficient falling with the slip speed: μ = μ0 [(1 − A) e^(−B w) + A] (Polach [1]_, Eq. 15).

    Parameters
    ----------
    slip_speed : float or array_like
        Magnitude of the slip (sliding) speed w. [m/s]
    mu0 : float
        Friction coefficient at zero slip. [-]
    A : float
        Ratio of the friction at infinite slip to μ0. [-]
    B : float
        Exponential decrease rate. [s/m]

    Returns
    -------
    float or ndarray
        μ(w). [-]

    References
    ----------
    .. [1] O. Polach, Wear 258 (2005) 992–1000, doi:10.1016/j.wear.2004.03.046.

    Examples
    --------
    >>> round(float(falling_friction(10.0, 0.3, 0.4, 0.2)), 4)
    0.1444
    """
    w = np.abs(np.asarray(slip_speed, float))
    out = mu0 * ((1.0 - A) * np.exp(-B * w) + A)
    return out[()] if out.ndim == 0 else out


@dataclass(frozen=True)
class FrictionLaw:
    """Coulomb friction μ0, constant (A = 1 or B = 0) or falling with the slip speed.

    Parameters
    ----------
    mu0 : float
        Friction coefficient at zero slip. [-]
    A : float
        μ(∞)/μ0. [-]
    B : float
        Decrease rate. [s/m]
    """

    mu0: float = 0.3
    A: float = 1.0
    B: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "mu0", check.positive("mu0", self.mu0, "-"))
        object.__setattr__(self, "A", check.in_range("A", self.A, 0.0, 1.0, "-"))
        object.__setattr__(self, "B", check.non_negative("B", self.B, "s/m"))

    @property
    def falling(self) -> bool:
        """μ changes with the slip speed."""
        return self.A < 1.0 and self.B > 0.0

    def __call__(self, slip_speed):
        """μ(w). [-]"""
        return falling_friction(slip_speed, self.mu0, self.A, self.B)

    @classmethod
    def from_values(cls, values: dict) -> FrictionLaw:
        unknown = set(values) - {"mu0", "A", "B"}
        if unknown:
            raise InputError(f"unknown friction coefficient(s) {', '.join(sorted(unknown))}; valid: mu0, A, B")
        return cls(**values)


def friction_parameters(params) -> tuple:
    """A friction-law model's parameter choice (FASTSIM; the exact theory with friction) as (law, options stored
    with it, set name, provenance): None (μ0 = 0.3, no falling), a :class:`FrictionLaw`, a dict ``{mu0, A, B}`` or a
    ``.toml`` file with a ``[coefficients]`` table (as ``wheelrail calibrate`` writes). It has no named sets."""
    if params is None:
        return FrictionLaw(), {}, None, {}
    if isinstance(params, str) and params.lower().endswith(".toml"):
        import tomllib

        from wheelrail._io import read_text

        try:
            data = tomllib.loads(read_text(params, "parameter file"))
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"parameter set {params}: not valid TOML ({exc})") from None
        coeffs = data.get("coefficients")
        if not isinstance(coeffs, dict):
            raise InputError(f"parameter set {params}: no [coefficients] table (mu0, A, B)")
        prov = {k: data[k] for k in ("description", "status", "source") if k in data}
        return FrictionLaw.from_values(coeffs), {}, params, prov
    if isinstance(params, FrictionLaw):
        return params, {}, None, {}
    if isinstance(params, dict):
        return FrictionLaw.from_values(params), {}, None, {}
    raise InputError("FASTSIM parameters: a FrictionLaw, a dict {mu0, A, B} or a .toml file (it has no named sets)")
