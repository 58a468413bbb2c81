"""Figure of a calibration: measured points and the fitted curves (top), residuals (bottom)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wheelrail.plotting._figure import new_figure, save_figure

__all__ = ["plot_calibration", "plot_wet_sets"]


def plot_calibration(result, path: str | Path = None):
    """Plot a :class:`wheelrail.calibration.CalibrationResult`: data and fit per curve, and the residuals.

    Parameters
    ----------
    result : CalibrationResult
    path : str or Path, optional
        Also write the figure there (its format from the extension).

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
        save_figure(fig, path, 120)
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
        save_figure(fig, path, 130)
    return fig


def plot_wet_peaks(peaks, path: str | Path = None):
    """The wet peak over the speed (left: each set, the first at each water temperature, beside the wet-rail
    planning curve 13.6/(v + 85)) and over the water temperature (right: the first set at each speed).

    Parameters
    ----------
    peaks : list of dict
        ``{"set", "speed_kmh", "temperature_C", "peak"}`` (:func:`wheelrail.calibration.studies.wet_peaks`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from wheelrail.lubrication import planning_curve

    fig, (a, b) = new_figure(1, 2, figsize=(11.0, 4.2))
    first = peaks[0]["set"]
    series: dict = {}
    for p in peaks:
        series.setdefault((p["set"], p["temperature_C"]), []).append((p["speed_kmh"], p["peak"]))
    for (name, T), pts in series.items():
        v, mu = np.array(pts).T
        main = name == first
        a.plot(v, mu, "o-" if main else "s--", ms=3.5, lw=1.4 if main else 1.0,
               label=f"{name}, water {T:.0f} °C" if main else f"{name} (25 °C)")  # fmt: skip
    vv = np.linspace(min(p["speed_kmh"] for p in peaks), max(p["speed_kmh"] for p in peaks), 100)
    a.plot(vv, planning_curve(vv), "k:", lw=1.6, label="planning curve 13.6/(v + 85)")
    a.set_xlabel("speed v [km/h]")
    a.set_title("wet peak over speed")
    by_speed: dict = {}
    for p in peaks:
        if p["set"] == first:
            by_speed.setdefault(p["speed_kmh"], []).append((p["temperature_C"], p["peak"]))
    for v in sorted(by_speed)[:: max(1, len(by_speed) // 4)]:
        T, mu = np.array(sorted(by_speed[v])).T
        b.plot(T, mu, "o-", ms=3.5, lw=1.4, label=f"{first}, {v:.0f} km/h")
    b.set_xlabel("water (rail entry) temperature [°C]")
    b.set_title("wet peak over water temperature")
    for ax in (a, b):
        ax.set_ylabel("peak adhesion coefficient μ [-]")
        ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    if path is not None:
        save_figure(fig, path, 130)
    return fig
