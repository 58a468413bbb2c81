"""Figures of braking runs, numbered as the reference paper's (labelled axes with units; maps rasterised in
vector formats)."""

from __future__ import annotations

from typing import Any

import numpy as np

from wheelrail.plotting._figure import new_figure, save
from wheelrail.plotting.contact import plot_strip_map

__all__ = ["fig_speed", "fig_adhesion", "fig_maps", "fig_curves", "save"]

_COLORS = {True: "tab:green", False: "tab:red"}


def fig_speed(result: Any, title="Fig. 7"):
    """(a) deceleration and (b) speed over time."""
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
    for s in result.segments:
        sl = slice(s["i0"], s["i1"] + 1)
        ax.plot(xi[sl] * 100, mu[sl], "-", color=_COLORS[s["stable"]], lw=1.8)
    ax.plot([], [], "-", color=_COLORS[True], label="stable phase")
    ax.plot([], [], "-", color=_COLORS[False], label="unstable phase")


def fig_adhesion(result: Any, title="Fig. 8"):
    """(a) creepage and adhesion over time; (b) adhesion over creepage with A–E and the phases."""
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
    for k in ("A", "B", "C", "D", "E"):
        i = result.points.get(k)
        if i is not None:
            b.plot(xi[i] * 100, mu[i], "ko", ms=5)
            off = (4, -13) if k in ("B", "E") else (4, 5)
            b.annotate(k, (xi[i] * 100, mu[i]), textcoords="offset points", xytext=off, fontsize=10)
    b.set_xlabel("longitudinal creepage ξ [%]")
    b.set_ylabel("adhesion coefficient μ [-]")
    b.set_xlim(left=0)
    b.set_ylim(bottom=0)
    b.grid(alpha=0.3)
    b.legend(fontsize=8, loc="lower right")
    b.set_title("(b) adhesion characteristic curve")
    fig.suptitle(f"{title}: {result.scenario.name or ''}")
    return fig


def fig_maps(result: Any, variable="tau_map", title="Fig. 9"):
    """Maps of τ (``tau_map``, elastic cells marked) or T (``T_map``) at the points A–E."""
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
    """Adhesion characteristic curves of several runs on one axis (Figs. 11, 12)."""
    fig, ax = new_figure(figsize=(7, 4.5))
    for r, lab in zip(results, labels):
        ds = r.dataset
        (line,) = ax.plot(ds.creepage.values * 100, ds.mu.values, "-", lw=1.6, label=lab)
        for k in ("A", "B", "C", "D", "E"):
            i = r.points.get(k)
            if i is not None:
                ax.plot(float(ds.creepage[i]) * 100, float(ds.mu[i]), "o", color=line.get_color(), ms=4)
    ax.set_xlabel("longitudinal creepage ξ [%]")
    ax.set_ylabel("adhesion coefficient μ [-]")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title)
    return fig
