"""Figures of braking runs, numbered as the reference paper's (labelled axes with units; maps rasterised in
vector formats)."""

from __future__ import annotations

from typing import Any

import numpy as np

from wheelrail.plotting._branches import branch_legend, label_points, plot_branches
from wheelrail.plotting._figure import new_figure, save
from wheelrail.plotting.contact import plot_strip_map

__all__ = ["fig_speed", "fig_adhesion", "fig_maps", "fig_curves", "save"]

_COLORS = {True: "tab:green", False: "tab:red"}


def fig_speed(result: Any, title="Fig. 7"):
    """(a) deceleration and (b) speed over time.

    Parameters
    ----------
    result : BrakingResult
    title : str
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    ds = result.dataset
    t = ds.time.values
    fig, (a, b) = new_figure(1, 2, figsize=(10, 3.8))
    a.plot(t, np.full_like(t, result.scenario.deceleration), "k-")
    a.set_xlabel("time t [s]")
    a.set_ylabel("deceleration [m/s²]")
    a.set_ylim(0, 1.2 * max(result.scenario.deceleration, 0.1))
    a.set_title("(a) train deceleration")
    b.plot(t, ds.vehicle_speed.values * 3.6, "k-", label="vehicle v")
    b.plot(t, ds.wheel_speed.values * 3.6, "b--", lw=1, label="wheel v_w")
    b.set_xlabel("time t [s]")
    b.set_ylabel("speed [km/h]")
    b.legend(fontsize=8)
    b.set_title("(b) speed")
    fig.suptitle(f"{title}: emergency braking, {result.scenario.initial_speed * 3.6:.0f} km/h")
    return fig


def _segments(ax, result, xi, mu):
    """The curve coloured by phase (stable green, unstable red), loading solid and unloading dashed."""
    parts = [(s["i0"], s["i1"], _COLORS[s["stable"]]) for s in result.segments]
    plot_branches(ax, xi * 100, mu, "0.3", segments=parts or None, lw=1.8)
    ax.plot([], [], "-", color=_COLORS[True], label="stable phase")
    ax.plot([], [], "-", color=_COLORS[False], label="unstable phase")
    branch_legend(ax)


def _points(result, xi, mu):
    return [(k, xi[i] * 100, mu[i]) for k in ("A", "B", "C", "D", "E") if (i := result.points.get(k)) is not None]


def _suptitle(title, name):
    """``title: name`` without the case id and the figure number the name repeats."""
    import re

    name = re.sub(r"^\w+: ", "", name or "").replace(f"({title})", "").strip()
    return f"{title}: {name}" if name else title


def fig_adhesion(result: Any, title="Fig. 8"):
    """(a) creepage and adhesion over time; (b) adhesion over creepage with A–E and the phases.

    Parameters
    ----------
    result : BrakingResult
    title : str
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    ds = result.dataset
    t, xi, mu = ds.time.values, ds.creepage.values, ds.mu.values
    fig, (a, b) = new_figure(1, 2, figsize=(11, 4.2))
    a.plot(t, xi * 100, "k-", label="creepage ξ")
    a.set_xlabel("time t [s]")
    a.set_ylabel("longitudinal creepage ξ [%]")
    a2 = a.twinx()
    a2.plot(t, mu, "b-", label="adhesion μ")
    a2.set_ylabel("adhesion coefficient μ [-]", color="b")
    a.set_title("(a) creepage and adhesion over time")
    _segments(b, result, xi, mu)
    pts = _points(result, xi, mu)
    for _, x, y in pts:
        b.plot(x, y, "ko", ms=5)
    b.set_xlabel("longitudinal creepage ξ [%]")
    b.set_ylabel("adhesion coefficient μ [-]")
    b.set_xlim(0, 1.08 * float(np.max(xi)) * 100)  # room for the labels of the points at the largest creepage
    b.set_ylim(0, 1.12 * float(np.max(mu)))
    b.grid(alpha=0.3)
    b.legend(fontsize=8, loc="lower right")
    b.set_title("(b) adhesion characteristic curve")
    fig.suptitle(_suptitle(title, result.scenario.name))
    label_points(b, pts)
    return fig


def fig_maps(result: Any, variable="tau_map", title="Fig. 9"):
    """Maps of τ or T over the patch at the points A–E.

    Parameters
    ----------
    result : BrakingResult
    variable : {"tau_map", "T_map"}
        The stress (elastic cells marked) or the temperature.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    ds = result.dataset
    if "point" not in ds.coords:
        fig, ax = new_figure()
        ax.text(0.5, 0.5, "no points A–E in this run", ha="center")
        return fig
    names = list(ds.point.values)
    fig, axes = new_figure(1, len(names), figsize=(3.1 * len(names), 4.2), squeeze=False)
    from types import SimpleNamespace

    grid = SimpleNamespace(
        y=ds.y.values,
        dy=float(np.diff(ds.y.values).mean()) if ds.sizes["strip"] > 1 else 1e-3,
        x=ds.x.values,
        dx=np.diff(ds.x.values, axis=1).mean(axis=1) if ds.sizes["cell"] > 1 else np.ones(ds.sizes["strip"]),
    )
    scale = 1e-6 if variable == "tau_map" else 1.0
    vals = ds[variable].values * scale
    loaded = ds.pressure.values > 0
    vmin = float(np.nanmin(vals[:, loaded])) if variable == "T_map" else 0.0
    vmax = float(np.nanmax(vals[:, loaded]))
    pc = None
    for ax, k in zip(axes[0], names):
        i = names.index(k)
        v = np.where(loaded, vals[i], np.nan)
        pc = plot_strip_map(ax, grid, v, vmin=vmin, vmax=vmax, cmap="viridis" if variable == "tau_map" else "inferno")
        if variable == "tau_map":
            el = (ds.elastic_map.values[i] == 1) & loaded
            ax.plot(ds.y.values[np.nonzero(el)[0]] * 1e3, ds.x.values[el] * 1e3, "r.", ms=2)
        ax.set_xlim(ds.y.values.min() * 1e3 - 0.5, ds.y.values.max() * 1e3 + 0.5)
        ax.set_ylim(ds.x.values.min() * 1e3 - 0.3, ds.x.values.max() * 1e3 + 0.3)
        j = result.points[k]
        ax.set_title(f"{k}: ξ = {float(ds.creepage[j]) * 100:.2f} %", fontsize=10)
        ax.set_xlabel("lateral y [mm]")
    axes[0][0].set_ylabel("rolling direction x [mm] (leading edge at the top)")
    label = "tangential stress τ [MPa] (red: elastic cells)" if variable == "tau_map" else "temperature T [°C]"
    if pc is not None:
        fig.colorbar(pc, ax=axes[0].tolist(), label=label, shrink=0.9)
    fig.suptitle(f"{title}: {'tangential stress' if variable == 'tau_map' else 'temperature'} at A–E")
    return fig


def fig_curves(results: Any, labels, title):
    """Adhesion characteristic curves of several runs on one axis (Figs. 11, 12).

    Parameters
    ----------
    results : list of BrakingResult
    labels : list of str
        One per run.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7, 4.5))
    labelled = []
    xmax = ymax = 0.0
    for j, (r, lab) in enumerate(zip(results, labels)):
        ds = r.dataset
        xi, mu = ds.creepage.values, ds.mu.values
        color = f"C{j}"
        plot_branches(ax, xi * 100, mu, color, label=lab)
        pts = _points(r, xi, mu)
        for _, x, y in pts:
            ax.plot(x, y, "o", color=color, ms=4)
        labelled.append((pts, color))
        xmax, ymax = max(xmax, float(np.max(xi))), max(ymax, float(np.max(mu)))
    branch_legend(ax)
    ax.set_xlabel("longitudinal creepage ξ [%]")
    ax.set_ylabel("adhesion coefficient μ [-]")
    ax.set_xlim(0, 1.08 * xmax * 100)
    ax.set_ylim(0, 1.12 * ymax)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title)
    for pts, color in labelled:
        label_points(ax, pts, color=color, fontsize=8)
    return fig
