"""Steady creep curves μ(ξ) of any tangential model on a given normal contact."""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field

import numpy as np

from wheelrail.errors import InputError

__all__ = ["creep_curve", "CreepCurve", "tangential_models", "ellipse_contact"]

_MODELS = {
    "fastsim": "Kalker's FASTSIM (simplified theory), constant or falling friction",
    "polach": "Polach's closed-form creep-force method (2005) with falling friction",
    "ecf": "Extended Creep Force model: elastic wheel/rail + elasto-plastic third-body layer, flash temperature",
}


def tangential_models() -> dict:
    """Names and one-line descriptions of the tangential models."""
    return dict(_MODELS)


@dataclass(frozen=True)
class CreepCurve:
    """A steady creep curve. Creepages are ξ = (v0 − vw)/v0 (the vehicle speed is the reference).

    Attributes
    ----------
    creepage : ndarray
        ξ. [-]
    mu : ndarray
        Adhesion (creep-force) coefficient F_x/N. [-]
    force : ndarray
        F_x. [N]
    temperature_max : ndarray
        Largest surface temperature in the patch (ECF; NaN otherwise). [°C]
    tau_max : ndarray
        Largest tangential stress. [Pa]
    converged : ndarray of bool
        The ECF fixed point converged in every cell (always True for the other models).
    """

    model: str
    params: str | None
    speed: float
    load: float
    start_temperature: float
    creepage: np.ndarray
    mu: np.ndarray
    force: np.ndarray
    temperature_max: np.ndarray
    tau_max: np.ndarray
    converged: np.ndarray
    plastic_fraction: np.ndarray
    iterations: np.ndarray
    meta: dict = field(default_factory=dict, compare=False)

    def to_dict(self) -> dict:
        """JSON-ready arrays: creepage [%], mu, Fx_N, T_max_C, tau_max_MPa, converged."""
        return {
            "model": self.model,
            "params": self.params,
            "speed_kmh": self.speed * 3.6,
            "load_N": self.load,
            "creepage": (self.creepage * 100).tolist(),
            "creepage_unit": "%",
            "mu": self.mu.tolist(),
            "Fx_N": self.force.tolist(),
            "T_max_C": [None if not math.isfinite(t) else t for t in self.temperature_max.tolist()],
            "tau_max_MPa": (self.tau_max / 1e6).tolist(),
            "converged": self.converged.tolist(),
            "all_converged": bool(np.all(self.converged)),
        }

    def to_csv(self, path) -> None:
        """Write creepage_pct, mu, Fx_N, T_max_C, tau_max_MPa, plastic_fraction, converged."""
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["creepage_pct", "mu", "Fx_N", "T_max_C", "tau_max_MPa", "plastic_fraction", "converged"])
            for i in range(len(self.creepage)):
                w.writerow(
                    [
                        f"{self.creepage[i] * 100:.6g}",
                        f"{self.mu[i]:.6g}",
                        f"{self.force[i]:.6g}",
                        f"{self.temperature_max[i]:.6g}",
                        f"{self.tau_max[i] / 1e6:.6g}",
                        f"{self.plastic_fraction[i]:.4g}",
                        int(self.converged[i]),
                    ]
                )

    def to_json(self) -> str:
        return json.dumps(self.to_dict())


def ellipse_contact(a: float, b: float, load: float, wheel=None, rail=None):
    """A Hertz contact from given semi-axes a (rolling), b (lateral) [m] and load [N] (p0 = 3N/(2πab))."""
    from wheelrail.materials import STEEL, combined_elastic
    from wheelrail.normal import NormalContact, hertz_patch
    from wheelrail.normal.hertz import HertzSolution

    if not (a > 0 and b > 0 and math.isfinite(a) and math.isfinite(b)):
        raise InputError(f"semi-axes a={a!r}, b={b!r} must be positive [m]")
    el = combined_elastic(wheel or STEEL, rail or STEEL)
    p0 = 3 * load / (2 * math.pi * a * b)
    h = HertzSolution(a=a, b=b, p0=p0, approach=math.nan, load=float(load), A=math.nan, B=math.nan)
    return NormalContact(
        method="hertz",
        load=float(load),
        approach=math.nan,
        patches=[hertz_patch(h, el)],
        contact_angle=0.0,
        rolling_radius=math.inf,
        elastic=el,
        hertz=h,
    )


def _check_creepages(creepages):
    xi = np.atleast_1d(np.asarray(creepages, float))
    if xi.size == 0 or not np.all(np.isfinite(xi)):
        raise InputError("creepages must be a non-empty list of finite numbers")
    if np.any(xi <= -1) or np.any(xi >= 1):
        raise InputError("creepage ξ = (v0 − vw)/v0 must lie in (−100 %, 100 %)")
    return xi


def creep_curve(
    model: str,
    creepages,
    speed: float,
    contact=None,
    load: float = 68670.0,
    params: str | None = None,
    start_temperature: float = 25.0,
    nx: int = 100,
    ny: int = 25,
    mu: float = 0.3,
    falling: tuple | None = None,
    options=None,
    law=None,
    progress=None,
) -> CreepCurve:
    """Steady creep curve of a tangential model.

    Parameters
    ----------
    model : {"fastsim", "polach", "ecf"}
    creepages : array_like
        Longitudinal creepages ξ = (v0 − vw)/v0; positive in braking. [-]
    speed : float
        Vehicle speed v0. [m/s]
    contact : NormalContact, optional
        Default: KP on the built-in S1002/UIC60 at ``load``.
    load : float
        Wheel load for the default contact. [N]
    params : str, optional
        Parameter set (ECF: ``wet``, ``wet-isothermal``, ``dry``; Polach: ``dry``, ``wet``).
    start_temperature : float
        Temperature of the surfaces entering the contact (ECF). [°C]
    nx, ny : int
        Grid (cells per strip, strips). [-]
    mu : float
        FASTSIM friction coefficient (μ0 with ``falling``). [-]
    falling : (A, B), optional
        FASTSIM falling friction (Polach's form). [-], [s/m]
    options : ECFOptions, optional
        Overrides the set's options.
    law : ThirdBodyLaw or callable, optional
        ECF law instead of a named set.
    progress : callable, optional
        Called with (i, n) after each creepage.

    Returns
    -------
    CreepCurve
    """
    key = str(model).lower()
    if key not in _MODELS:
        raise InputError(f"unknown tangential model {model!r}; valid: {', '.join(_MODELS)}")
    if not (isinstance(speed, (int, float)) and math.isfinite(speed) and speed > 0):
        raise InputError(f"speed {speed!r} must be a finite positive speed [m/s]")
    if not math.isfinite(start_temperature) or start_temperature < -273.15:
        raise InputError(f"start temperature {start_temperature!r} °C is not physical")
    xi = _check_creepages(creepages)
    if contact is None:
        from wheelrail.normal import solve_contact

        contact = solve_contact(load)
    n = len(xi)
    mu_out, f_out, t_out, tau_out, conv, plast, iters = (np.zeros(n) for _ in range(7))
    conv = np.ones(n, bool)
    t_out[:] = np.nan
    meta = {"contact_method": contact.method, "n_patches": len(contact.patches)}
    grids = [p.grid(nx, ny) for p in contact.patches]
    total_load = sum(g.load for g in grids)
    v0 = float(speed)
    if key == "ecf":
        from wheelrail.parameters import ParameterSet
        from wheelrail.tangential.ecf import ECFOptions, ecf

        if law is None:
            ps = ParameterSet(params or "wet", "ecf")
            law = ps.law()
            opts = options or ECFOptions(**ps.options)
            meta["provenance"] = ps.provenance
        else:
            opts = options or ECFOptions()
        meta["options"] = opts.__dict__.copy()
        for i, x in enumerate(xi):
            vw = v0 * (1 - x)
            res = [
                ecf(g, p.flexibilities.L1, law, v0, vw, start_temperature, options=opts)
                for g, p in zip(grids, contact.patches)
            ]
            f_out[i] = sum(r.force for r in res)
            t_out[i] = max(r.temperature_max for r in res)
            tau_out[i] = max(r.tau_max for r in res)
            conv[i] = all(r.converged for r in res)
            iters[i] = max(int(r.iterations.max()) for r in res)
            plast[i] = sum(r.plastic_fraction * r.grid.load for r in res) / total_load
            if progress:
                progress(i + 1, n)
    elif key == "fastsim":
        from wheelrail.tangential.fastsim import fastsim

        for i, x in enumerate(xi):
            V = v0 * (1 - 0.5 * x)
            xk = x * v0 / V  # Kalker's creepage, referred to the rolling speed
            res = [
                fastsim(g, p.flexibilities, creepage=xk, mu=mu, falling=falling, speed=V)
                for g, p in zip(grids, contact.patches)
            ]
            f_out[i] = sum(r.fx for r in res)
            tau_out[i] = max(float(np.max(np.abs(r.tau_x))) for r in res)
            plast[i] = sum(float(np.sum(r.slip_mask * r.grid.area * (r.grid.pressure > 0))) for r in res) / sum(
                float(np.sum(r.grid.area * (r.grid.pressure > 0))) for r in res
            )
            if progress:
                progress(i + 1, n)
        meta.update(mu=mu, falling=falling)
    else:
        from wheelrail.parameters import ParameterSet
        from wheelrail.tangential.polach import polach_force_coefficient

        ps = ParameterSet(params or "wet", "polach")
        c = ps.coefficients
        meta["provenance"] = ps.provenance
        for g, p in zip(grids, contact.patches):
            a, b = p.equivalent_ellipse
            share = g.load / total_load
            coeff = polach_force_coefficient(
                xi,
                v0,
                contact.load * share,
                a,
                b,
                p.kalker.c11,
                p.shear_modulus,
                c["mu0"],
                c["A"],
                c["B"],
                c["kA"],
                c["kS"],
            )
            f_out += np.asarray(coeff) * contact.load * share
        tau_out[:] = np.nan
        if progress:
            progress(n, n)
    mu_out = f_out / (total_load if key != "polach" else contact.load)
    return CreepCurve(
        model=key,
        params=params if key != "fastsim" else None,
        speed=v0,
        load=contact.load,
        start_temperature=start_temperature,
        creepage=xi,
        mu=mu_out,
        force=f_out,
        temperature_max=t_out,
        tau_max=tau_out,
        converged=conv,
        plastic_fraction=plast,
        iterations=iters,
        meta=meta,
    )
