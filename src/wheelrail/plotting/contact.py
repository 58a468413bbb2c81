"""Figure of a normal-contact solution: profiles around the contact and the pressure on the patch(es)."""

from __future__ import annotations

import numpy as np

from wheelrail.plotting._figure import new_figure, save_figure

__all__ = ["plot_contact", "plot_strip_map"]


def plot_strip_map(ax, grid, values, y_offset=0.0, cmap="viridis", vmin=None, vmax=None, scale=1e3):
    """Draw a strip-adapted grid quantity as quadrilaterals.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    grid : ContactGrid
    values : ndarray
        One per cell, shape (ny, nx).
    y_offset : float
        Added to the strips' lateral positions. [m]
    cmap : str
    vmin, vmax : float, optional
        The colour scale's ends (default the values').
    scale : float
        Metres to the axes' unit (1e3: mm).

    Returns
    -------
    matplotlib.collections.PolyCollection
        The mappable (for a colour bar).
    """
    from matplotlib.collections import PolyCollection

    polys, cols = [], []
    for j in range(len(grid.y)):
        y0 = (grid.y[j] - 0.5 * grid.dy + y_offset) * scale
        y1 = (grid.y[j] + 0.5 * grid.dy + y_offset) * scale
        for i in range(grid.x.shape[1]):
            x0 = (grid.x[j, i] - 0.5 * grid.dx[j]) * scale
            x1 = (grid.x[j, i] + 0.5 * grid.dx[j]) * scale
            polys.append([(y0, x0), (y1, x0), (y1, x1), (y0, x1)])
            cols.append(values[j, i])
    pc = PolyCollection(polys, array=np.asarray(cols), cmap=cmap, edgecolors="none", rasterized=True)
    if vmin is not None or vmax is not None:
        pc.set_clim(vmin, vmax)
    ax.add_collection(pc)
    return pc


def plot_contact(result, path=None, nx: int = 60, ny: int = 25):
    """Plot a :class:`wheelrail.normal.NormalContact`.

    Parameters
    ----------
    result : NormalContact
    path : str or Path, optional
        Write the figure there (PNG, PDF, … by extension).
    nx, ny : int
        Grid for the pressure map.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.patches import Ellipse

    geo = result.geometry
    fig, axes = new_figure(1, 2, figsize=(11, 4.5))
    ax = axes[0]
    if geo is not None:
        sel = np.abs(geo.y_track - geo.y_contact) < 0.045
        ax.plot(geo.y_track[sel] * 1e3, -geo.z_rail[sel] * 1e3, "k-", lw=1.2, label=f"rail {geo.rail.name}")
        ax.plot(geo.y_track[sel] * 1e3, -geo.z_wheel[sel] * 1e3, "b-", lw=1.2, label=f"wheel {geo.wheel.name}")
        for p in result.patches:
            lo, hi = p.y_limits
            c, s = np.cos(geo.contact_angle), np.sin(geo.contact_angle)
            ys = geo.y_contact + np.array([lo, hi]) * c
            zs = geo.z_contact - np.array([lo, hi]) * s
            ax.plot(ys * 1e3, -zs * 1e3, "r-", lw=4, solid_capstyle="butt")
        ax.plot([geo.y_contact * 1e3], [-geo.z_contact * 1e3], "ro", ms=4, label="contact point")
        ax.set_aspect("equal")
        ax.set_xlabel("lateral position y in track [mm]")
        ax.set_ylabel("height above top of rail [mm]")
        ax.set_title(f"Δy = {geo.dy * 1e3:g} mm, contact angle {np.degrees(result.contact_angle):.2f}°")
        ax.legend(loc="best", fontsize=8)
    else:
        ax.axis("off")
        ax.text(0.5, 0.5, "Hertz from radii\n(no profiles)", ha="center", va="center")
    ax = axes[1]
    vmax = result.p_max / 1e6
    pc = None
    for p in result.patches:
        g = p.grid(nx, ny)
        pc = plot_strip_map(ax, g, g.pressure / 1e6, y_offset=p.origin - p.origin, vmin=0, vmax=vmax)
    m = result.main
    a_e, b_e = m.equivalent_ellipse
    yc = 0.5 * sum(m.y_limits)
    ax.add_patch(
        Ellipse((yc * 1e3, 0), 2 * b_e * 1e3, 2 * a_e * 1e3, fill=False, ls="--", color="r", label="equivalent ellipse")
    )
    ys = [v for p in result.patches for v in p.y_limits]
    xs = max(p.length for p in result.patches) * 0.5
    ax.set_xlim(min(ys) * 1e3 - 1, max(ys) * 1e3 + 1)
    ax.set_ylim(-xs * 1e3 * 1.15, xs * 1e3 * 1.15)
    ax.set_aspect("equal")
    ax.set_xlabel("lateral s in contact plane [mm]")
    ax.set_ylabel("rolling direction x [mm]")
    ax.set_title(f"{result.method.upper()}: N = {result.load / 1e3:.2f} kN, p_max = {vmax:.0f} MPa")
    ax.legend(loc="upper right", fontsize=8)
    if pc is not None:
        fig.colorbar(pc, ax=ax, label="pressure p [MPa]")
    if path is not None:
        save_figure(fig, path, 120)
    return fig
