"""Figure of a calibration: measured points and the fitted curves (top), residuals (bottom)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wheelrail.plotting._figure import new_figure

__all__ = ["plot_calibration", "plot_wet_sets"]


def plot_calibration(result, path: str | Path = None):
    """Plot a :class:`wheelrail.calibration.CalibrationResult`: data and fit per curve, and the residuals.

    Returns
    -------
    matplotlib.figure.Figure
    """
    data = result.data
    fig, (ax, axr) = new_figure(2, 1, figsize=(7.5, 6.0))
    curves = data.curves(np.nan, np.nan, np.nan)
    for cond, idx in curves:
        order = idx[np.argsort(data.creepage[idx])]
        label = []
        if np.isfinite(cond["speed"]):
            label.append(f"{cond['speed'] * 3.6:.0f} km/h")
        if np.isfinite(cond["load"]):
            label.append(f"{cond['load'] / 1e3:.1f} kN")
        if np.isfinite(cond["temperature"]):
            label.append(f"{cond['temperature']:.0f} °C")
        text = ", ".join(label) or "data"
        (pts,) = ax.plot(data.creepage[order] * 100, data.mu[order], "o", ms=4, label=f"measured ({text})")
        ax.plot(data.creepage[order] * 100, result.fit_mu[order], "-", color=pts.get_color(), lw=1.5)
        axr.plot(data.creepage[order] * 100, result.fit_mu[order] - data.mu[order], "o-", ms=3, color=pts.get_color())
    ax.set_ylabel("adhesion coefficient μ [-]")
    ax.set_title(f"{result.model} fitted to {result.n_points} points (points: data, lines: fit): RMS {result.rms:.3g}")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    axr.axhline(0.0, color="k", lw=0.8)
    axr.set_xlabel("longitudinal creepage ξ [%]")
    axr.set_ylabel("residual μ_fit − μ [-]")
    axr.grid(alpha=0.3)
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


def plot_wet_sets(curves, path: str | Path = None):
    """Steady creep curves of wet sets over the rail entry temperature (left) and the speed (right).

    Parameters
    ----------
    curves : list of dict
        ``{"set", "speed_kmh", "temperature_C", "creepage", "mu"}`` (as from
        :func:`wheelrail.calibration.studies.wet_set_curves`); the left panel takes the 300 km/h curves, the right
        the 25 °C ones.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (a, b) = new_figure(1, 2, figsize=(11.0, 4.2))
    styles, colours = {}, {}
    for c in curves:
        ls = styles.setdefault(c["set"], ("-", "--", ":", "-.")[len(styles) % 4])
        for ax, on, key, label in (
            (a, c["speed_kmh"] == 300.0, ("T", c["temperature_C"]), f"{c['temperature_C']:.0f} °C"),
            (b, c["temperature_C"] == 25.0, ("v", c["speed_kmh"]), f"{c['speed_kmh']:.0f} km/h"),
        ):
            if on:
                col = colours.setdefault(key, f"C{len(colours) % 10}")
                ax.plot(c["creepage"] * 100, c["mu"], ls, color=col, lw=1.4, label=f"{c['set']}, {label}")
    a.set_title("300 km/h, rail entry temperature varied")
    b.set_title("25 °C, speed varied")
    for ax in (a, b):
        ax.set_xscale("log")
        ax.set_xlabel("creepage ξ [%]")
        ax.set_ylabel("adhesion coefficient μ [-]")
        ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    if path is not None:
        fig.savefig(path, dpi=130)
    return fig
