"""Figures of closed-loop stops: speeds, creepages and valve states over time, and the (ξ, μ) trajectory of each
axle over the adhesion curve with its stable and unstable phases."""

from __future__ import annotations

from typing import Any

import numpy as np

from wheelrail.plotting._figure import new_figure

__all__ = ["fig_stop", "fig_controllers", "fig_wsp_test", "fig_contaminated"]


def _curve(ax, amap, speed, temperature):
    xs = amap.arrays[0]
    mu, dmu, _ = amap.evaluate(xs, np.full(xs.shape, speed), np.full(xs.shape, temperature))
    stable = dmu >= 0
    for flag, colour, label in ((True, "tab:green", "stable (dμ/dξ > 0)"), (False, "tab:red", "unstable")):
        m = np.where(stable == flag, mu, np.nan)
        ax.plot(
            xs * 100, m, "-", color=colour, lw=3, alpha=0.35, label=f"adhesion curve at {speed * 3.6:.0f} km/h, {label}"
        )


def fig_stop(result: Any, title: str = ""):
    """Four panels: vehicle, wheel and reference speeds, creepages, valve states over time; (ξ, μ) over the
    adhesion curve.

    Parameters
    ----------
    result : StopResult
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = new_figure(2, 2, figsize=(12, 7.5))
    (a, b), (c, d) = axes
    t = result.times
    a.plot(t, result.vehicle_speed * 3.6, "k-", lw=2, label="vehicle")
    vref = result.series.get("reference_speed") if hasattr(result, "series") else None
    if vref is not None and np.any(np.isfinite(vref)):
        a.plot(t, vref * 3.6, "k--", lw=1, label="WSP reference speed")
    for k in range(result.axles["wheel_speed"].shape[1]):
        a.plot(t, result.axles["wheel_speed"][:, k] * 3.6, lw=0.8, label=f"wheel {k + 1}")
        b.plot(t, result.axles["creepage"][:, k] * 100, lw=0.8, label=f"axle {k + 1}")
        c.step(t, result.axles["valve"][:, k] + 0.06 * k, where="post", lw=0.8, label=f"axle {k + 1}")
    a.set_xlabel("time t [s]")
    a.set_ylabel("speed [km/h]")
    a.legend(fontsize=7)
    a.set_title("(a) vehicle and wheel speeds")
    b.set_xlabel("time t [s]")
    b.set_ylabel("creepage ξ [%]")
    b.set_ylim(0, min(100, max(5, float(np.nanmax(result.axles["creepage"])) * 110)))
    b.set_title("(b) creepage")
    c.set_yticks([0, 1, 2], ["fill", "hold", "dump"])
    c.set_xlabel("time t [s]")
    c.set_title("(c) WSP valve states")
    if result.maps:  # the adhesion curve at the initial speed and entry temperature
        _curve(d, result.maps[0], float(result.vehicle_speed[0]), float(result.axles["T_entry"][0, 0]))
    for k in range(result.axles["mu"].shape[1]):
        d.plot(result.axles["creepage"][:, k] * 100, result.axles["mu"][:, k], ".", ms=1.5, label=f"axle {k + 1}")
    d.set_xlabel("creepage ξ [%]")
    d.set_ylabel("adhesion coefficient μ [-]")
    d.set_xlim(0, min(100, max(5, float(np.nanmax(result.axles["creepage"])) * 110)))
    d.set_ylim(bottom=0)
    d.legend(fontsize=6)
    d.set_title("(d) operating points over the adhesion curve")
    s = result.summary()
    fig.suptitle(
        title or f"{s['controller']}: stop from {s['initial_speed_kmh']:.0f} km/h in {s['stopping_distance_m']:.0f} m"
    )
    return fig


def fig_controllers(results: dict, title: str = "controllers compared"):
    """Speed over distance and (ξ, μ) of the first axle for several stops.

    Parameters
    ----------
    results : dict
        Label -> StopResult.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (a, b) = new_figure(1, 2, figsize=(12, 4.5))
    amap = None
    for label, r in results.items():
        s = r.summary()
        a.plot(r.position, r.vehicle_speed * 3.6, lw=1.6, label=f"{label}: {s['stopping_distance_m']:.0f} m")
        b.plot(r.axles["creepage"][:, 0] * 100, r.axles["mu"][:, 0], ".", ms=1.5, label=label)
        amap = amap or (r.maps[0] if r.maps else None)
    if amap is not None:  # the adhesion curve at the initial speed, surfaces entering at ambient temperature
        first = next(iter(results.values()))
        _curve(b, amap, float(first.vehicle_speed[0]), float(first.axles["T_entry"][0, 0]))
    a.set_xlabel("distance [m]")
    a.set_ylabel("vehicle speed [km/h]")
    a.legend(fontsize=8)
    a.set_title("(a) speed over distance")
    b.set_xscale("symlog", linthresh=1.0)
    b.set_xlabel("creepage of axle 1 ξ [%] (log above 1 %)")
    b.set_ylabel("adhesion coefficient μ [-]")
    b.set_ylim(bottom=0)
    b.legend(fontsize=6)
    b.set_title("(b) where each controller works on the adhesion curve")
    fig.suptitle(title)
    return fig


def fig_wsp_test(result: Any, title: str = ""):
    """Two panels of a WSP test: (a) the stopping-distance extension of every run over its stop at the available
    adhesion; (b) speed over distance of every run (solid) and of its reference (dotted).

    Parameters
    ----------
    result : WSPTestResult
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (a, b) = new_figure(1, 2, figsize=(12, 4.8))
    rows = result.rows
    conds = list(dict.fromkeys(r["condition"] for r in rows))
    speeds = list(dict.fromkeys(r["speed_kmh"] for r in rows))
    width = 0.8 / max(1, len(speeds))
    for j, v in enumerate(speeds):
        xs = [i + (j - (len(speeds) - 1) / 2) * width for i, c in enumerate(conds)]
        ext = [next((r["extension_pct"] for r in rows if r["condition"] == c and r["speed_kmh"] == v), np.nan)
               for c in conds]  # fmt: skip
        a.bar(xs, ext, width * 0.9, label=f"from {v:.0f} km/h")
    a.set_xticks(range(len(conds)), conds)
    a.axhline(0.0, color="k", lw=0.8)
    a.set_ylabel("stopping-distance extension [%]")
    a.set_title("(a) extension over the stop at the available adhesion")
    a.legend(fontsize=8)
    colours = {c: f"C{i}" for i, c in enumerate(conds)}
    for r, stop, ref in zip(rows, result.stops, result.references):
        col = colours[r["condition"]]
        b.plot(stop.position, stop.vehicle_speed * 3.6, "-", color=col, lw=1.2)
        b.plot(ref["path"][0], np.asarray(ref["path"][1]) * 3.6, ":", color=col, lw=1.2)
    for c in conds:
        b.plot([], [], "-", color=colours[c], label=f"{c}: WSP")
    b.plot([], [], "k:", label="at the available adhesion")
    b.set_xlabel("distance [m]")
    b.set_ylabel("vehicle speed [km/h]")
    b.set_title("(b) speed over distance")
    b.legend(fontsize=8)
    fig.suptitle(title or f"WSP test of {result.controller}")
    return fig


def fig_contaminated(result: Any, axle_positions, title: str = ""):
    """Two panels of a stop over a contaminated patch the wheels clean: (a) the adhesion each axle meets along the
    track, (b) the contamination level it meets (1: the contaminated rail, 0: the clean one).

    Parameters
    ----------
    result : StopResult
    axle_positions : sequence of float
        Each axle's distance behind the leading one (``Vehicle.axle_positions``). [m]
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (a, b) = new_figure(1, 2, figsize=(12, 4.6))
    level = result.axles["rail_level"]
    mu = result.axles["mu"]
    n = level.shape[1]
    cmap = _cmap("viridis")
    for k, d in enumerate(axle_positions):
        on = np.isfinite(level[:, k])
        x = np.where(on, result.position - d, np.nan)
        col = cmap(k / max(n - 1, 1))
        a.plot(x, np.where(on, mu[:, k], np.nan), "-", color=col, lw=1.0, label=f"axle {k + 1}")
        b.plot(x, level[:, k], "-", color=col, lw=1.2)
    a.set_xlabel("track position [m]")
    a.set_ylabel("adhesion coefficient μ [-]")
    a.set_title("(a) the adhesion each axle meets on the patch")
    a.legend(fontsize=7, ncol=2)
    b.set_xlabel("track position [m]")
    b.set_ylabel("contamination level met [-]")
    b.set_ylim(-0.02, 1.02)
    b.set_title("(b) the rail the axles ahead have cleaned")
    mean = result.summary().get("contaminated_adhesion")
    if mean:
        text = ", ".join("-" if m is None else f"{m:.3f}" for m in mean)
        fig.suptitle(title or f"a contaminated patch, mean μ axle by axle from the front: {text}", fontsize=10)
    return fig


def _cmap(name):
    from matplotlib import colormaps

    return colormaps[name]
