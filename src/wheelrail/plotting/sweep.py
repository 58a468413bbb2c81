"""Figure of a sweep: a metric over two swept fields."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from wheelrail.errors import InputError
from wheelrail.plotting._figure import new_figure

__all__ = ["plot_sweep"]


def plot_sweep(
    ds: Any, metric: str = "mu_max", x: str = "speed_kmh", y: str = "max_creepage_pct", path: str | Path = None
):
    """A metric over two swept fields of :func:`wheelrail.studies.open_sweep`'s Dataset (a coloured grid where
    complete, else a scatter). Returns the Figure."""
    if metric not in ds or x not in ds.coords or y not in ds.coords:
        raise InputError(f"plot_sweep: unknown metric or field ({metric}, {x}, {y})")
    fig, ax = new_figure(figsize=(6.5, 4.5))
    xs, ys, vs = ds[x].values.astype(float), ds[y].values.astype(float), ds[metric].values
    ux, uy = np.unique(xs), np.unique(ys)
    grid = np.full((len(uy), len(ux)), np.nan)
    for xv, yv, v in zip(xs, ys, vs):
        grid[np.searchsorted(uy, yv), np.searchsorted(ux, xv)] = v
    if np.all(np.isfinite(grid)) and len(ux) > 1 and len(uy) > 1:
        pc = ax.pcolormesh(np.arange(len(ux)), np.arange(len(uy)), grid, shading="nearest", cmap="viridis")
        for i in range(len(uy)):
            for j in range(len(ux)):
                ax.text(j, i, f"{grid[i, j]:.3f}", ha="center", va="center", fontsize=8, color="w")
        ax.set_xticks(np.arange(len(ux)), [f"{v:g}" for v in ux])
        ax.set_yticks(np.arange(len(uy)), [f"{v:g}" for v in uy])
    else:
        pc = ax.scatter(xs, ys, c=vs, cmap="viridis")
    fig.colorbar(pc, ax=ax, label=metric)
    ax.set_xlabel(f"{x} [{ds[x].attrs.get('units', '')}]")
    ax.set_ylabel(f"{y} [{ds[y].attrs.get('units', '')}]")
    ax.set_title(f"{metric} over {x} × {y} ({ds.sizes['case']} cases)")
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig
