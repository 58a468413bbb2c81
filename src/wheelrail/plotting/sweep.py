"""Figure of a sweep: a metric over two swept fields."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Any

import numpy as np

from wheelrail.errors import InputError, WheelRailWarning
from wheelrail.plotting._figure import new_figure, save_figure

__all__ = ["plot_sweep"]


def _axis(values) -> tuple[np.ndarray, list[str]]:
    """Each case's position on an axis and the axis' tick labels: numbers in ascending order, or the categories of
    a text field (a controller, a parameter set) in the order they first appear."""
    values = np.asarray(values)
    try:
        nums = values.astype(float)
    except (TypeError, ValueError):
        cats = list(dict.fromkeys(str(v) for v in values))
        return np.array([cats.index(str(v)) for v in values]), cats
    levels = np.unique(nums)
    return np.searchsorted(levels, nums), [f"{v:g}" for v in levels]


def _cell(v: float) -> str:
    return f"{v:.0f}" if abs(v) >= 1000 else f"{v:.4g}"


def _label(ds, name: str) -> str:
    unit = ds[name].attrs.get("units", "")
    return f"{name} [{unit}]" if unit else name


def plot_sweep(
    ds: Any, metric: str = "mu_max", x: str = "speed_kmh", y: str = "max_creepage_pct", path: str | Path = None
):
    """A metric over two swept fields of :func:`wheelrail.studies.open_sweep`'s Dataset: a coloured grid with each
    cell's value where every combination is present (dark text on light cells, light on dark), else a scatter.
    Either field may be numeric or categorical (text).

    Parameters
    ----------
    ds : xarray.Dataset
        Of :func:`wheelrail.studies.open_sweep`.
    metric : str
        A metric variable of the sweep (e.g. ``mu_max``, ``stopping_distance_m``).
    x, y : str
        Two swept fields.
    path : str or Path, optional
        Also write the figure there.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if metric not in ds or x not in ds.coords or y not in ds.coords:
        raise InputError(f"plot_sweep: unknown metric or field ({metric}, {x}, {y})")
    import matplotlib as mpl

    fig, ax = new_figure(figsize=(6.5, 4.5))
    (ix, xlabels), (iy, ylabels), vs = _axis(ds[x].values), _axis(ds[y].values), ds[metric].values.astype(float)
    if len(xlabels) < 2 or len(ylabels) < 2:
        flat = x if len(xlabels) < 2 else y
        warnings.warn(f"plot_sweep: {flat} takes one value in this sweep, so the plot is a line of cases",
                      WheelRailWarning, stacklevel=2)  # fmt: skip
    grid = np.full((len(ylabels), len(xlabels)), np.nan)
    grid[iy, ix] = vs
    cmap = mpl.colormaps["viridis"]
    if np.all(np.isfinite(grid)):
        pc = ax.pcolormesh(np.arange(len(xlabels)), np.arange(len(ylabels)), grid, shading="nearest", cmap=cmap)
        for i in range(len(ylabels)):
            for j in range(len(xlabels)):
                r, g, b, _ = cmap(pc.norm(grid[i, j]))
                ink = "k" if 0.299 * r + 0.587 * g + 0.114 * b > 0.5 else "w"
                ax.text(j, i, _cell(grid[i, j]), ha="center", va="center", fontsize=8, color=ink)
    else:
        pc = ax.scatter(ix, iy, c=vs, cmap=cmap)
    ax.set_xticks(np.arange(len(xlabels)), xlabels)
    ax.set_yticks(np.arange(len(ylabels)), ylabels)
    fig.colorbar(pc, ax=ax, label=metric)
    ax.set_xlabel(_label(ds, x))
    ax.set_ylabel(_label(ds, y))
    ax.set_title(f"{metric} over {x} × {y} ({ds.sizes['case']} cases)")
    if path is not None:
        save_figure(fig, path, 120)
    return fig
