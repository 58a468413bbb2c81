"""Figure of a steady creep curve (adhesion coefficient and maximum temperature over creepage)."""

from __future__ import annotations

import numpy as np

from wheelrail.plotting.contact import _mpl

__all__ = ["plot_creep_curve"]


def plot_creep_curve(curves, path=None, title=None):
    """Plot one or several :class:`wheelrail.tangential.CreepCurve` (μ left axis, T_max right axis if known).

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = _mpl()
    if not isinstance(curves, (list, tuple)):
        curves = [curves]
    fig, ax = plt.subplots(figsize=(7.5, 4.5), constrained_layout=True)
    ax2 = None
    for c in curves:
        label = f"{c.model}" + (f" ({c.params})" if c.params else "") + f", {c.speed * 3.6:.0f} km/h"
        (line,) = ax.plot(c.creepage * 100, c.mu, "-", lw=1.8, label=label)
        bad = ~np.asarray(c.converged)
        if bad.any():
            ax.plot(c.creepage[bad] * 100, c.mu[bad], "x", color="r", label="not converged")
        if np.any(np.isfinite(c.temperature_max)):
            if ax2 is None:
                ax2 = ax.twinx()
                ax2.set_ylabel("maximum temperature T_max [°C]")
            ax2.plot(c.creepage * 100, c.temperature_max, ":", color=line.get_color(), lw=1.2)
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
