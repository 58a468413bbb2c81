"""Figure of a steady creep curve (adhesion coefficient and maximum temperature over creepage)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wheelrail.plotting._figure import new_figure, save_figure

__all__ = ["plot_creep_curve", "plot_force_curve"]


def plot_creep_curve(curves, path: str | Path = None, title=None):
    """Plot one or several creep-curve Datasets (:func:`wheelrail.creep_curve`): μ on the left axis, T_max on
    the right axis where the model has a temperature.

    Parameters
    ----------
    curves : xarray.Dataset or list of them
    path : str or Path, optional
        Also write the figure there (its format from the extension).
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not isinstance(curves, (list, tuple)):
        curves = [curves]
    fig, ax = new_figure(figsize=(7.5, 4.5))
    ax2 = None
    for c in curves:
        xi, mu, tmax = c.creepage.values * 100, c.mu.values, c.T_max.values
        ps = c.attrs.get("parameter_set")
        label = f"{c.attrs['model']}" + (f" ({ps})" if ps else "") + f", {c.attrs['vehicle_speed'] * 3.6:.0f} km/h"
        (line,) = ax.plot(xi, mu, "-", lw=1.8, label=label)
        bad = ~c.converged.values.astype(bool)
        if bad.any():
            ax.plot(xi[bad], mu[bad], "x", color="r", label="not converged")
        if np.any(np.isfinite(tmax)):
            if ax2 is None:
                ax2 = ax.twinx()
                ax2.set_ylabel("maximum temperature T_max [°C]")
            ax2.plot(xi, tmax, ":", color=line.get_color(), lw=1.2)
    ax.set_xlabel("longitudinal creepage ξ [%]")
    ax.set_ylabel("adhesion coefficient μ = F_x/N [-]")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(title or "steady creep curve (dotted: T_max)")
    if path is not None:
        save_figure(fig, path, 120)
    return fig


def plot_force_curve(curves, path: str | Path = None, title=None):
    """Plot one or several combined-creepage curves (:func:`wheelrail.creep_curve` with lateral creepage or
    spin): F_x/N and F_y/N (left) and M_z (right) over the curve's running variable.

    Parameters
    ----------
    curves : xarray.Dataset or list of them
    path : str or Path, optional
        Also write the figure there (its format from the extension).
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not isinstance(curves, (list, tuple)):
        curves = [curves]
    fig, (a, b) = new_figure(1, 2, figsize=(11.0, 4.2))
    labels = {"creepage": ("longitudinal creepage ξ [%]", 100.0), "lateral_creepage": ("lateral creepage η [%]", 100.0),
              "spin": ("spin φ [1/m]", 1.0)}  # fmt: skip
    for c in curves:
        run = c.attrs.get("running", "creepage")
        name, scale = labels[run]
        x = c[run].values * scale
        load = c.attrs["grid_load"]
        ps = c.attrs.get("parameter_set")
        tag = f"{c.attrs['model']}" + (f" ({ps})" if ps else "")
        (lx,) = a.plot(x, c.Fx.values / load, "-", lw=1.6, label=f"{tag}: F_x/N")
        a.plot(x, c.Fy.values / load, "--", lw=1.6, color=lx.get_color(), label=f"{tag}: F_y/N")
        if np.any(np.isfinite(c.Mz.values)):
            b.plot(x, c.Mz.values, "-", lw=1.6, color=lx.get_color(), label=tag)
        bad = ~c.converged.values.astype(bool)
        if bad.any():
            a.plot(x[bad], c.Fy.values[bad] / load, "x", color="r", label="not converged")
        a.set_xlabel(name)
        b.set_xlabel(name)
    a.set_ylabel("force / normal load [-]")
    b.set_ylabel("spin moment M_z [N m]")
    for ax in (a, b):
        ax.grid(alpha=0.3)
        ax.axhline(0.0, color="k", lw=0.5)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    a.set_title(title or "creep forces, combined creepage")
    b.set_title("spin moment")
    if path is not None:
        save_figure(fig, path, 120)
    return fig
