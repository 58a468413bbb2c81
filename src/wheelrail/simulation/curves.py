"""Steady creep curves of any registered tangential model on a given normal contact.

:func:`creep_curve` returns an xarray Dataset along its running variable — the longitudinal creepage ξ = (v −
v_w)/v by default, or the lateral creepage η or the spin φ (docs/glossary.md) — with the other two as variables,
and units in attributes, like the braking result; :func:`curve_to_csv` and :func:`curve_to_json` write it with
the package's file conventions.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from wheelrail import _validate as check
from wheelrail.constants import warn_if_molten
from wheelrail.errors import InputError
from wheelrail.normal import NormalContact
from wheelrail.simulation.setup import ContactSetup, ModelSetup
from wheelrail.tangential.result import combine
from wheelrail.tangential.state import RollingState

__all__ = ["creep_curve", "creep_table", "CurveTable", "curve_to_csv", "curve_to_json", "CURVE_VARIABLES"]

#: variables of a creep-curve Dataset: name -> (unit, description)
CURVE_VARIABLES = {
    "mu": ("1", "adhesion coefficient Fx/N"),
    "Fx": ("N", "longitudinal creep force"),
    "Fy": ("N", "lateral creep force"),
    "Mz": ("N m", "spin moment"),
    "T_max": ("degC", "maximum surface temperature in the patch (NaN for models without temperature)"),
    "tau_max": ("Pa", "maximum tangential stress (NaN for models without maps)"),
    "slip_fraction": ("1", "area fraction outside the adhesion (elastic) range"),
    "iterations": ("1", "largest number of evaluations of a cell"),
    "n_unconverged": ("1", "cells whose iteration did not converge"),
    "converged": ("1", "1 if every cell converged"),
}


#: the kinematic inputs of a curve: name -> (unit, description); one of them is the running variable
CURVE_INPUTS = {
    "creepage": ("1", "creepage (v - v_w)/v"),
    "lateral_creepage": ("1", "lateral creepage eta (lateral sliding speed over the rolling speed)"),
    "spin": ("1/m", "spin creepage phi"),
}


def _inputs(creepages, lateral_creepage, spin):
    """The three inputs broadcast to one length, and the name of the running variable (the one given as more
    than one value; the longitudinal creepage when all are single)."""
    vals = {
        "creepage": _values(creepages, "creepages", "creepage ξ = (v − v_w)/v"),
        "lateral_creepage": _values(lateral_creepage, "lateral_creepage", "lateral creepage η"),
        "spin": _values(spin, "spin", None),
    }
    running = [k for k, v in vals.items() if v.size > 1]
    if len(running) > 1:
        raise InputError(f"only one of {', '.join(running)} may vary along a curve; give the others one value each")
    run = running[0] if running else "creepage"
    n = vals[run].size
    return {k: np.broadcast_to(v, (n,)).astype(float) for k, v in vals.items()}, run


def _values(values, name, bounded):
    """A non-empty 1-D array of finite numbers; ``bounded`` (a description) also requires (−1, 1)."""
    try:
        arr = np.atleast_1d(np.asarray(values, float))
    except (TypeError, ValueError):
        raise InputError(f"{name} must be numbers, got {values!r}") from None
    if arr.ndim != 1:
        raise InputError(f"{name} must be 1-D (a list), got an array of shape {arr.shape}")
    if arr.size == 0 or not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be a non-empty list of finite numbers")
    if bounded and (np.any(arr <= -1) or np.any(arr >= 1)):
        raise InputError(f"{bounded} must lie in (−100 %, 100 %)")
    return arr


def creep_curve(
    model: Any,
    creepages: ArrayLike,
    vehicle_speed: float,
    contact: Any = None,
    *,
    params: Any = None,
    options: Any = None,
    nx: int = 100,
    ny: int = 25,
    entry_temperature: float | None = None,
    progress: Callable | None = None,
    lateral_creepage: ArrayLike = 0.0,
    spin: ArrayLike = 0.0,
):
    """Steady creep curve of a tangential model, with combined creepage.

    Parameters
    ----------
    model : str or ModelSetup
        A registry name (``"ecf"``, ``"fastsim"``, ``"polach"``) or a complete model set-up.
    creepages : array_like
        Longitudinal creepages ξ = (v − v_w)/v; positive in braking. [-]
    vehicle_speed : float
        v. [m/s]
    contact : ContactSetup or NormalContact, optional
        Default: the paper's contact (KP on S1002/UIC60, 14 t axle).
    params, options, nx, ny :
        With a model name: see :class:`ModelSetup` (ignored — refused — with a ModelSetup).
    entry_temperature : float, optional
        Temperature of the surfaces entering the contact (default 25 °C); only for models with a temperature (a
        value given to one without is refused: it would be ignored). [°C]
    progress : callable, optional
        Called with (i, n) after each creepage.
    lateral_creepage : float or array_like
        η, lateral sliding speed over the rolling speed (Kalker's), with the sign convention of docs/glossary.md.
        [-]
    spin : float or array_like
        φ, spin creepage. [1/m]

        At most one of ``creepages``, ``lateral_creepage`` and ``spin`` may have more than one value: it is the
        curve's running variable (``attrs["running"]``); the others are held.

    Returns
    -------
    xarray.Dataset
        Coordinate: the running variable (``creepage`` [1] by default, ``lateral_creepage`` [1] or ``spin``
        [1/m]), the other two as variables along it; variables of :data:`CURVE_VARIABLES`; attributes ``model``,
        ``parameter_set``, ``vehicle_speed`` [m/s], ``normal_load`` (of the contact) and ``grid_load`` (Σ p ΔA, by
        which μ is normalised) [N], ``entry_temperature`` [°C] and JSON
        strings ``provenance``, ``options``, ``contact``.

    Examples
    --------
    >>> ds = creep_curve("fastsim", [0.001, 0.01], 30.0, ContactSetup(semi_axes=(6e-3, 6e-3)), params={"mu0": 0.3})
    >>> [round(float(m), 3) for m in ds.mu]
    [0.146, 0.3]
    """
    table = creep_table(model, creepages, vehicle_speed, contact, params=params, options=options, nx=nx, ny=ny,
                        entry_temperature=entry_temperature, progress=progress, lateral_creepage=lateral_creepage,
                        spin=spin)  # fmt: skip
    return table.to_dataset()


@dataclass(frozen=True)
class CurveTable:
    """A creep curve as plain numpy arrays (what :func:`creep_table` returns; :meth:`to_dataset` gives the
    xarray Dataset of :func:`creep_curve`). ``table["mu"]`` or ``table.mu`` is an array along the running
    variable; ``attrs`` are the Dataset's attributes.

    Attributes
    ----------
    variables : dict
        Name -> array along the running variable (:data:`CURVE_VARIABLES`, SI).
    attrs : dict
        The curve's attributes (model, parameter set, speed, loads, entry temperature, provenance).
    """

    variables: dict
    attrs: dict

    def __getitem__(self, name):
        return self.variables[name]

    def __getattr__(self, name):
        try:
            return self.__dict__["variables"][name]
        except KeyError:
            raise AttributeError(name) from None

    @property
    def size(self) -> int:
        """Number of points."""
        return len(self.variables[self.attrs["running"]])

    def to_dataset(self):
        """The xarray Dataset (coordinate: the running variable; units and descriptions in attributes)."""
        import xarray as xr

        running = self.attrs["running"]
        unit, desc = CURVE_INPUTS[running]
        ds = xr.Dataset(coords={running: (running, self.variables[running], {"units": unit, "long_name": desc})})
        for k, (unit, desc) in {**CURVE_INPUTS, **CURVE_VARIABLES}.items():
            if k != running:
                ds[k] = (running, self.variables[k], {"units": unit, "long_name": desc})
        ds.attrs.update(self.attrs)
        return ds


def creep_table(
    model: Any,
    creepages: ArrayLike,
    vehicle_speed: float,
    contact: Any = None,
    *,
    params: Any = None,
    options: Any = None,
    nx: int = 100,
    ny: int = 25,
    entry_temperature: float | None = None,
    progress: Callable | None = None,
    lateral_creepage: ArrayLike = 0.0,
    spin: ArrayLike = 0.0,
) -> CurveTable:
    """:func:`creep_curve` without xarray: the same computation, returned as a :class:`CurveTable` of numpy
    arrays (fast to start: the command line uses it).

    Parameters
    ----------
    model : str or ModelSetup
        A registry name or a complete model set-up.
    creepages : array_like
        Longitudinal creepages ξ; positive in braking. [-]
    vehicle_speed : float
        v. [m/s]
    contact : ContactSetup or NormalContact, optional
        Default: the paper's contact.
    params, options, nx, ny :
        With a model name: see :class:`ModelSetup`.
    entry_temperature : float, optional
        Of the surfaces entering the contact, models with a temperature only (default 25 °C). [°C]
    progress : callable, optional
        Called with (i, n) after each point.
    lateral_creepage : float or array_like
        η. [-]
    spin : float or array_like
        φ. [1/m]

    Returns
    -------
    CurveTable
        The variables of :data:`CURVE_VARIABLES` along the running variable, and :func:`creep_curve`'s attributes.
    """
    if isinstance(model, ModelSetup):
        if params is not None or options is not None or (nx, ny) != (100, 25):
            raise InputError("give params, options and the grid inside the ModelSetup, not beside it")
        setup = model
    else:
        setup = ModelSetup(model, params, options, nx, ny)
    v = check.positive("vehicle_speed", vehicle_speed, "m/s")
    T_entry = 25.0 if entry_temperature is None else check.temperature("entry_temperature", entry_temperature)
    inputs, running = _inputs(creepages, lateral_creepage, spin)
    xi = inputs["creepage"]
    if contact is None:
        contact = ContactSetup()
    if isinstance(contact, ContactSetup):
        nc = contact.solve()
    elif isinstance(contact, NormalContact):
        nc = contact
    else:
        raise InputError("contact must be a ContactSetup or a NormalContact")
    m = setup.resolve()
    if entry_temperature is not None and not m.has_temperature:
        raise InputError(
            f"entry_temperature is for a model with a temperature: {m.name} has none (it would be ignored)"
        )
    notes = m.validity_notes(v * 3.6, T_entry)  # outside the set's stated range: said in the attributes
    grids = [p.grid(setup.nx, setup.ny) for p in nc.patches]
    flex = [p.flexibilities for p in nc.patches]
    n = len(xi)
    out = {k: np.zeros(n) for k in CURVE_VARIABLES}
    for i, x in enumerate(xi):
        state = RollingState.from_creepage(v, x, inputs["lateral_creepage"][i], inputs["spin"][i])
        tot = combine(m.evaluate(g, fl, state, entry_temperature=T_entry) for g, fl in zip(grids, flex))
        out["Fx"][i] = tot.force_x
        out["Fy"][i] = tot.force_y
        out["Mz"][i] = tot.moment_z
        out["mu"][i] = tot.mu
        out["T_max"][i] = tot.temperature_max
        out["tau_max"][i] = tot.tau_max
        out["slip_fraction"][i] = tot.slip_fraction
        out["iterations"][i] = tot.max_iterations
        out["n_unconverged"][i] = tot.n_unconverged
        out["converged"][i] = float(tot.converged)
        if progress:
            progress(i + 1, n)
    warn_if_molten(out["T_max"], "creep curve")
    attrs = dict(
        model=m.name,
        parameter_set=m.parameter_set or "",
        running=running,
        vehicle_speed=v,
        normal_load=float(nc.load),
        grid_load=float(sum(g.load for g in grids)),
        entry_temperature=T_entry,
        provenance=json.dumps(m.provenance),
        validity_notes=json.dumps(notes),
        options=json.dumps(m.options_dict()),
        contact=json.dumps({"method": nc.method, "n_patches": len(nc.patches)}),
    )
    return CurveTable({**inputs, **out}, attrs)


def _col(curve, name) -> np.ndarray:
    """A variable of a curve Dataset or :class:`CurveTable` as a numpy array."""
    v = curve[name]
    return np.asarray(getattr(v, "values", v))


def _none_if_nan(values):
    return [None if not math.isfinite(v) else v for v in np.asarray(values, float).tolist()]


def curve_to_json(ds: Any) -> dict:
    """A creep curve as JSON-ready data.

    Parameters
    ----------
    ds : xarray.Dataset or CurveTable
        From :func:`creep_curve` or :func:`creep_table`.

    Returns
    -------
    dict
        ``running``, ``model``, ``parameter_set``, the conditions, ``creepage_pct``, ``lateral_creepage_pct``,
        ``spin_per_m``, ``mu``, ``Fx_N``, ``Fy_N``, ``Mz_Nm``, ``T_max_C``, ``tau_max_MPa`` (``null`` where a model
        has no value), ``converged``, ``all_converged``.
    """
    conv = _col(ds, "converged").astype(bool)
    return {
        "running": ds.attrs.get("running", "creepage"),
        "model": ds.attrs["model"],
        "parameter_set": ds.attrs["parameter_set"] or None,
        "vehicle_speed_kmh": ds.attrs["vehicle_speed"] * 3.6,
        "normal_load_N": ds.attrs["normal_load"],
        "entry_temperature_C": ds.attrs["entry_temperature"],
        "creepage_pct": (_col(ds, "creepage") * 100).tolist(),
        "lateral_creepage_pct": (_col(ds, "lateral_creepage") * 100).tolist(),
        "spin_per_m": _col(ds, "spin").tolist(),
        "mu": _col(ds, "mu").tolist(),
        "Fx_N": _col(ds, "Fx").tolist(),
        "Fy_N": _col(ds, "Fy").tolist(),
        "Mz_Nm": _none_if_nan(_col(ds, "Mz")),
        "T_max_C": _none_if_nan(_col(ds, "T_max")),
        "tau_max_MPa": _none_if_nan(_col(ds, "tau_max") / 1e6),
        "converged": conv.tolist(),
        "all_converged": bool(conv.all()),
    }


def curve_to_csv(ds: Any, path: str | Path) -> None:
    """Write a creep curve as CSV (``name [unit]`` headers; creepage in %, τ in MPa; the provenance in ``#``
    lines), whole or not at all.

    Parameters
    ----------
    ds : xarray.Dataset or CurveTable
    path : str or Path
    """
    from wheelrail._io import write_csv
    from wheelrail.provenance import comment_lines

    write_csv(path, _csv_columns(ds), fmt=".6g", comment=comment_lines(_record(ds)))


def curves_to_csv(tables: list, path: str | Path) -> None:
    """Write several creep curves (e.g. one per speed) as one CSV, each row led by its curve's vehicle speed
    [km/h] and entry temperature [°C]."""
    from wheelrail._io import write_csv

    cols = [_csv_columns(ds) for ds in tables]
    n = [len(c[0][2]) for c in cols]

    def per_row(attr, scale=1.0):
        return np.concatenate([np.full(k, ds.attrs[attr] * scale) for k, ds in zip(n, tables)])

    lead = [
        ("vehicle_speed", "km/h", per_row("vehicle_speed", 3.6)),
        ("entry_temperature", "degC", per_row("entry_temperature")),
    ]
    body = [(name, unit, np.concatenate([c[i][2] for c in cols])) for i, (name, unit, _) in enumerate(cols[0])]
    from wheelrail.provenance import comment_lines

    write_csv(path, lead + body, fmt=".6g", comment=comment_lines(_record(tables[0])))


def _record(ds: Any) -> dict:
    """The provenance record of a creep curve (its parameter set's name and status from the Dataset)."""
    import json

    from wheelrail.provenance import record

    ps = {"name": ds.attrs.get("parameter_set") or None, **json.loads(ds.attrs.get("provenance", "{}") or "{}")}
    return record(title=f"wheelrail creep curve ({ds.attrs.get('model', '')})", parameter_set=ps)


def _csv_columns(ds: Any) -> list:
    return [
        ("creepage", "%", _col(ds, "creepage") * 100),
        ("mu", "1", _col(ds, "mu")),
        ("Fx", "N", _col(ds, "Fx")),
        ("Fy", "N", _col(ds, "Fy")),
        ("Mz", "N m", _col(ds, "Mz")),
        ("lateral_creepage", "%", _col(ds, "lateral_creepage") * 100),
        ("spin", "1/m", _col(ds, "spin")),
        ("T_max", "degC", _col(ds, "T_max")),
        ("tau_max", "MPa", _col(ds, "tau_max") / 1e6),
        ("slip_fraction", "1", _col(ds, "slip_fraction")),
        ("converged", "1", _col(ds, "converged").astype(bool)),
    ]
