"""The adhesion map as a lookup table for multibody tools (``wheelrail export table``).

A vehicle-dynamics code (Simpack, GENSYS, VI-Rail, a Modelica model) that takes the creep force from a table needs
μ(ξ, v, T_entry) on stated axes with stated units. The table is the closed loop's own adhesion map
(:func:`wheelrail.dynamics.build_map`): nodes placed by refinement until linear interpolation between them is
within the tolerance of the model, and its error then measured against the model at random points of every
stratum. It is written as netCDF (dimensions ``creepage``, ``speed``, ``entry_temperature``; CF attributes) and as
CSV (one row per node, the creepage running fastest), both with the same axes, units, interpolation rule and
measured error.

How to read it: μ = F_x/N, the force opposing the sliding (braking at positive creepage ξ = (v − ωr)/v); odd in ξ
(μ(−ξ) = −μ(ξ): traction); linear interpolation in each axis is the rule the nodes were placed for; beyond the last
creepage node μ is held; speeds and temperatures outside the axes are clamped (the closed loop's own lookup,
:meth:`AdhesionMap.evaluate`, does the same). ``T_max`` is the largest contact temperature at the node.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wheelrail._io import ensure_directory, to_json, write_atomic, write_csv

__all__ = ["map_dataset", "write_table", "TABLE_RULES", "CombinedTable", "combined_table", "write_combined_table"]

#: how the table is to be read (written into both files)
TABLE_RULES = (
    "mu = Fx/N opposing the sliding, odd in the creepage (mu(-xi) = -mu(xi)); interpolate linearly in each axis; "
    "beyond the last creepage node hold mu; clamp speed and entry temperature to the axes"
)


#: the formats a table is written in
TABLE_FORMATS = ("nc", "csv")


def check_formats(formats) -> tuple:
    """The formats, refused in one line unless each is one of :data:`TABLE_FORMATS` (and there is one)."""
    from wheelrail.errors import InputError

    formats = tuple(formats)
    bad = [f for f in formats if f not in TABLE_FORMATS]
    if bad or not formats:
        raise InputError(f"table formats {', '.join(map(repr, bad)) or '(none)'}: give nc, csv or both")
    return formats


def _stem(stem) -> Path:
    """The tables' path without extension, its folder made."""
    stem = Path(stem)
    ensure_directory(stem.parent if str(stem.parent) else Path("."))
    return stem


def map_dataset(amap, record: dict | None = None):
    """The map as an xarray Dataset: ``mu`` [1] and ``T_max`` [°C] over ``creepage`` [1], ``speed`` [m/s] and
    ``entry_temperature`` [°C], with the map's model, contact, tolerance and measured error in the attributes.

    Parameters
    ----------
    amap : AdhesionMap
    record : dict, optional
        A provenance record, written as CF global attributes.

    Returns
    -------
    xarray.Dataset
    """
    import xarray as xr

    from wheelrail.provenance import netcdf_attributes

    xi, v, T = amap.arrays
    meta = amap.meta
    ds = xr.Dataset(
        {
            "mu": (
                ("creepage", "speed", "entry_temperature"),
                amap.mu,
                {"units": "1", "long_name": "adhesion coefficient Fx/N (opposing the sliding)"},
            ),
            "T_max": (
                ("creepage", "speed", "entry_temperature"),
                amap.T_max,
                {"units": "degC", "long_name": "largest contact temperature"},
            ),
        },  # fmt: skip
        coords={
            "creepage": ("creepage", xi, {"units": "1", "long_name": "longitudinal creepage (v - omega r)/v"}),
            "speed": ("speed", v, {"units": "m s-1", "long_name": "vehicle speed"}),
            "entry_temperature": (
                "entry_temperature",
                T,
                {"units": "degC", "long_name": "temperature of the surfaces entering the contact"},
            ),
        },  # fmt: skip
    )
    attrs = {
        "title": "wheelrail adhesion table mu(creepage, speed, entry temperature)",
        "rules": TABLE_RULES,
        "model": to_json(meta.get("model", {})),
        "contact": to_json(meta.get("contact", {})),
        "tolerance": float(amap.axes.tolerance),
        "max_error": float(meta["max_error"]) if meta.get("max_error") is not None else float("nan"),
        "max_error_note": "largest |mu_table - mu_model| at random points of every creepage x speed x temperature "
        "stratum (AdhesionMap.check)",
    }
    if record is not None:
        attrs.update(netcdf_attributes(record, attrs["title"]))
    ds.attrs.update(attrs)
    return ds


def write_table(amap, stem, formats=("nc", "csv"), record: dict | None = None) -> dict:
    """Write the map as ``<stem>.nc`` and/or ``<stem>.csv`` (atomically). Returns the paths by format.

    Parameters
    ----------
    amap : AdhesionMap
    stem : str or Path
        The files' path without the extension.
    formats : tuple of {"nc", "csv"}
    record : dict, optional
        The provenance (:func:`wheelrail.provenance.record`); default a new record.
    """
    from wheelrail.provenance import comment_lines
    from wheelrail.provenance import record as new_record

    check_formats(formats)
    rec = record or new_record(title="wheelrail adhesion table")
    stem = _stem(stem)
    paths = {}
    if "nc" in formats:
        ds = map_dataset(amap, rec)
        paths["nc"] = write_atomic(stem.with_name(stem.name + ".nc"), lambda p: ds.to_netcdf(p, engine="scipy"))
    if "csv" in formats:
        xi, v, T = amap.arrays
        X, V, TT = np.meshgrid(xi, v, T, indexing="ij")
        order = (2, 1, 0)  # rows: temperature slowest, then speed, creepage fastest (one curve after another)
        cols = [
            ("creepage", "%", X.transpose(order).ravel() * 100),
            ("speed", "km/h", V.transpose(order).ravel() * 3.6),
            ("entry_temperature", "degC", TT.transpose(order).ravel()),
            ("mu", "1", amap.mu.transpose(order).ravel()),
            ("T_max", "degC", amap.T_max.transpose(order).ravel()),
        ]
        err = amap.meta.get("max_error")
        head = comment_lines(rec) + [
            f"# axes: {xi.size} creepages x {v.size} speeds x {T.size} entry temperatures",
            f"# rules: {TABLE_RULES}",
            f"# tolerance {amap.axes.tolerance:g}; measured max error {err if err is None else format(err, '.2g')}",
        ]
        paths["csv"] = stem.with_name(stem.name + ".csv")
        write_csv(paths["csv"], cols, fmt=".8g", comment=head)
    return paths


#: the combined table's variables: (name, unit, long name)
_COMBINED = (
    ("mu_x", "1", "longitudinal creep force over the normal load Fx/N"),
    ("mu_y", "1", "lateral creep force over the normal load Fy/N"),
    ("mz", "m", "spin moment over the normal load Mz/N"),
    ("T_max", "degC", "largest contact temperature"),
)
_DIMS = ("creepage", "lateral_creepage", "spin", "speed")


@dataclass
class CombinedTable:
    """F_x/N, F_y/N, M_z/N and T_max on a grid.

    Attributes
    ----------
    axes : tuple of ndarray
        creepage [-], lateral_creepage [-], spin [1/m], speed [m/s].
    values : dict
        ``mu_x``, ``mu_y`` [-], ``mz`` [m], ``T_max`` [°C]: arrays of shape (n_creepage, n_lateral, n_spin,
        n_speed).
    meta : dict
        model, contact, entry temperature [°C], ``max_error`` (largest |Δ(F/N)| of multilinear interpolation
        against the model at random points), ``converged``.
    """

    axes: tuple
    values: dict
    meta: dict = field(default_factory=dict)

    def interpolate(self, name: str, point) -> float:
        """Multilinear interpolation of a variable, clamped to the axes (the files' rule).

        Parameters
        ----------
        name : str
            ``mu_x``, ``mu_y`` [-], ``mz`` [m] or ``T_max`` [°C].
        point : sequence of float
            (ξ [-], η [-], φ [1/m], v [m/s]).

        Returns
        -------
        float
            In the variable's unit.
        """
        idx, wts = [], []
        for ax, x in zip(self.axes, point):
            ax = np.asarray(ax, float)
            if ax.size == 1:
                idx.append((0, 0))
                wts.append(0.0)
                continue
            x = min(max(float(x), ax[0]), ax[-1])
            j = int(min(np.searchsorted(ax, x, side="right") - 1, ax.size - 2))
            idx.append((j, j + 1))
            wts.append((x - ax[j]) / (ax[j + 1] - ax[j]))
        arr = self.values[name]
        total = 0.0
        for corner in np.ndindex(2, 2, 2, 2):
            w = 1.0
            for c, wt in zip(corner, wts):
                w *= wt if c else 1.0 - wt
            if w:
                total += w * arr[tuple(ij[c] for ij, c in zip(idx, corner))]
        return float(total)


def combined_table(model, contact, creepage, lateral, spin, speeds, entry_temperature: float | None = None,
                   check_points: int = 12, seed: int = 20261224, progress=None) -> CombinedTable:  # fmt: skip
    """Tabulate F_x/N, F_y/N, M_z/N and T_max of a model over the full grid of creepage, lateral creepage [-],
    spin [1/m] and speed [m/s] nodes at one entry temperature [°C], and measure the multilinear interpolation's
    error against the model at ``check_points`` random points inside the grid.

    Parameters
    ----------
    model : ModelSetup
    contact : ContactSetup or NormalContact
    creepage, lateral, spin, speeds : sequence of float
        The nodes, each increasing (one value each allowed but the creepage's, which needs two).
    """
    from wheelrail.errors import InputError
    from wheelrail.simulation import ContactSetup
    from wheelrail.simulation.curves import creep_table

    axes = []
    for name, ax in zip(_DIMS, (creepage, lateral, spin, speeds)):
        a = np.asarray(ax, float)
        if a.ndim != 1 or a.size < 1 or not np.all(np.isfinite(a)) or np.any(np.diff(a) <= 0):
            raise InputError(f"table axis {name} must be finite and increasing")
        axes.append(a)
    if axes[0].size < 2:
        raise InputError("the table's creepage axis needs at least two nodes")
    nc = contact.solve() if isinstance(contact, ContactSetup) else contact
    shape = tuple(a.size for a in axes)
    vals = {k: np.empty(shape) for k, _, _ in _COMBINED}
    converged = True
    done, total = 0, shape[1] * shape[2] * shape[3]
    first = None
    for j, eta in enumerate(axes[1]):
        for k, phi in enumerate(axes[2]):
            for m, v in enumerate(axes[3]):
                t = creep_table(model, axes[0], v, nc, entry_temperature=entry_temperature, lateral_creepage=eta,
                                spin=phi)  # fmt: skip
                load = t.attrs["grid_load"]  # the load the patches carry (mu = Fx/load)
                vals["mu_x"][:, j, k, m] = t["Fx"] / load
                vals["mu_y"][:, j, k, m] = t["Fy"] / load
                vals["mz"][:, j, k, m] = t["Mz"] / load
                vals["T_max"][:, j, k, m] = t["T_max"]
                converged &= bool(np.all(t["converged"]))
                first = first or t.attrs
                done += 1
                if progress is not None:
                    progress(done, total)
    table = CombinedTable(tuple(axes), vals, {"model": {"model": first["model"], "parameter_set":
                          first["parameter_set"]}, "contact": first["contact"], "entry_temperature":
                          first["entry_temperature"], "converged": converged})  # fmt: skip
    rng = np.random.default_rng(seed)
    worst = 0.0
    for _ in range(check_points):
        p = [rng.uniform(a[0], a[-1]) if a.size > 1 else a[0] for a in axes]
        t = creep_table(model, [p[0]], p[3], nc, entry_temperature=entry_temperature, lateral_creepage=p[1],
                        spin=p[2])  # fmt: skip
        load = t.attrs["grid_load"]
        for name, col in (("mu_x", "Fx"), ("mu_y", "Fy")):
            worst = max(worst, abs(table.interpolate(name, p) - float(t[col][0]) / load))
    table.meta["max_error"] = worst if check_points else None
    table.meta["check_points"] = int(check_points)
    return table


def write_combined_table(table: CombinedTable, stem, formats=("nc", "csv"), record: dict | None = None) -> dict:
    """Write a :class:`CombinedTable`.

    Parameters
    ----------
    table : CombinedTable
    stem : str or Path
        The path without extension.
    formats : tuple of str
        ``nc`` (dimensions creepage, lateral_creepage, spin, speed) and/or ``csv`` (one row per node, the creepage
        fastest, then lateral creepage, spin, speed).
    record : dict, optional
        The provenance record (default: a new one).

    Returns
    -------
    dict
        Format -> path written.
    """
    from wheelrail.provenance import comment_lines, netcdf_attributes
    from wheelrail.provenance import record as new_record

    check_formats(formats)
    rec = record or new_record(title="wheelrail combined creep-force table")
    stem = _stem(stem)
    rules = ("F/N at the nodes; interpolate multilinearly in each axis; clamp to the axes; signs as wheelrail "
             "curve gives them (Fx opposes the sliding at positive creepage)")  # fmt: skip
    err = table.meta.get("max_error")
    paths = {}
    if "nc" in formats:
        import xarray as xr

        units = {"creepage": ("1", "longitudinal creepage"), "lateral_creepage": ("1", "lateral creepage"),
                 "spin": ("m-1", "spin creepage"), "speed": ("m s-1", "vehicle speed")}  # fmt: skip
        ds = xr.Dataset(
            {k: (_DIMS, table.values[k], {"units": u, "long_name": ln}) for k, u, ln in _COMBINED},
            coords={d: (d, a, {"units": units[d][0], "long_name": units[d][1]}) for d, a in zip(_DIMS, table.axes)},
        )
        title = "wheelrail combined creep-force table F/N(creepage, lateral creepage, spin, speed)"
        ds.attrs.update({"title": title, "rules": rules, "model": to_json(table.meta["model"]),
                         "contact": str(table.meta["contact"]), "entry_temperature_degC":
                         table.meta["entry_temperature"], "max_error": float("nan") if err is None else float(err),
                         "converged": int(table.meta["converged"])})  # fmt: skip
        ds.attrs.update(netcdf_attributes(rec, title))
        paths["nc"] = write_atomic(stem.with_name(stem.name + ".nc"), lambda p: ds.to_netcdf(p, engine="scipy"))
    if "csv" in formats:
        grids = np.meshgrid(*table.axes, indexing="ij")
        order = (3, 2, 1, 0)  # rows: speed slowest, creepage fastest

        def flat(a):
            return a.transpose(order).ravel()

        cols = [
            ("creepage", "%", flat(grids[0]) * 100),
            ("lateral_creepage", "%", flat(grids[1]) * 100),
            ("spin", "1/m", flat(grids[2])),
            ("speed", "km/h", flat(grids[3]) * 3.6),
        ] + [(k, u, flat(table.values[k])) for k, u, _ in _COMBINED]
        head = comment_lines(rec) + [
            f"# axes: {' x '.join(f'{a.size} {d}' for d, a in zip(_DIMS, table.axes))}; entry temperature "
            f"{table.meta['entry_temperature']:g} degC",
            f"# rules: {rules}",
            f"# measured max error |d(F/N)| {'not measured' if err is None else format(err, '.2g')}",
        ]
        paths["csv"] = stem.with_name(stem.name + ".csv")
        write_csv(paths["csv"], cols, fmt=".8g", comment=head)
    return paths
