"""Figure of a steady creep curve (adhesion coefficient and maximum temperature over creepage)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wheelrail.plotting._figure import new_figure

__all__ = ["plot_creep_curve"]


def plot_creep_curve(curves, path: str | Path = None, title=None):
    """Plot one or several creep-curve Datasets (:func:`wheelrail.creep_curve`): μ on the left axis, T_max on
    the right axis where the model has a temperature.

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
        fig.savefig(path, dpi=120)
    return fig
