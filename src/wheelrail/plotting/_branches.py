"""Loading and unloading branches of an adhesion curve, and point labels that do not overlap.

A braking run's creepage rises to its largest value and falls again: the curve μ(ξ) is walked twice, and the two
branches differ (the surfaces are hotter on the way back). Every figure of μ over ξ draws the loading branch solid
and the unloading branch dashed, with an arrowhead along each in the direction it is walked; the points A–E are
labelled where their labels clear each other and the axes' edges.
"""

from __future__ import annotations

import numpy as np

__all__ = ["turning_index", "plot_branches", "branch_legend", "label_points", "LOADING", "UNLOADING"]

LOADING, UNLOADING = "-", "--"


def turning_index(xi) -> int:
    """Index of the largest creepage: the end of the loading branch and the start of the unloading one."""
    return int(np.argmax(np.asarray(xi)))


def _arrow(ax, x, y, color, at: float):
    """An arrowhead on the polyline (x, y) at the fraction ``at`` of its length, pointing along it."""
    if len(x) < 3:
        return
    seg = np.hypot(np.diff(x) / max(np.ptp(x), 1e-12), np.diff(y) / max(np.ptp(y), 1e-12))
    s = np.concatenate(([0.0], np.cumsum(seg)))
    if s[-1] <= 0:
        return
    i = int(np.clip(np.searchsorted(s, at * s[-1]), 1, len(x) - 1))
    ax.annotate("", xy=(x[i], y[i]), xytext=(x[i - 1], y[i - 1]),
                arrowprops={"arrowstyle": "-|>", "color": color, "lw": 0, "mutation_scale": 12})  # fmt: skip


def plot_branches(ax, xi_pct, mu, color, label=None, lw=1.6, segments=None):
    """μ over ξ [%], the loading branch solid and the unloading branch dashed, each with an arrowhead.

    ``segments`` (a braking run's ``[(i0, i1, colour)]``) colours parts of the curve (stable/unstable); the
    branch still sets the line style. Returns the loading line (for the legend)."""
    xi_pct, mu = np.asarray(xi_pct), np.asarray(mu)
    k = turning_index(xi_pct)
    parts = segments or [(0, len(xi_pct) - 1, color)]
    first = None
    for i0, i1, col in parts:
        for a, b, style in ((i0, min(i1, k), LOADING), (max(i0, k), i1, UNLOADING)):
            if b > a:
                (line,) = ax.plot(xi_pct[a : b + 1], mu[a : b + 1], style, color=col, lw=lw)
                first = first or line
    _arrow(ax, xi_pct[: k + 1], mu[: k + 1], color, 0.35)
    _arrow(ax, xi_pct[k:], mu[k:], color, 0.6)
    if label is not None and first is not None:
        first.set_label(label)
    return first


def branch_legend(ax):
    """Legend entries for the two line styles (grey)."""
    ax.plot([], [], LOADING, color="0.35", label="loading (ξ rising)")
    ax.plot([], [], UNLOADING, color="0.35", label="unloading (ξ falling)")


#: label offsets tried in turn [points]: above right, below right, above left, below left, right, left, higher
_OFFSETS = ((5, 5), (5, -13), (-13, 5), (-13, -13), (8, -4), (-16, -4), (5, 14), (5, -22), (-13, 14), (-13, -22))


def label_points(ax, points, color="k", fontsize=10):
    """Label (name, x, y) points in data coordinates with the first offset whose box overlaps no label placed
    before and stays inside the axes (the limits must be set first)."""
    fig = ax.figure
    if hasattr(fig.canvas, "draw_without_rendering"):  # the layout first: the axes' final place on the page
        fig.canvas.draw_without_rendering()
    box = ax.get_window_extent()
    scale = fig.dpi / 72.0
    placed = getattr(ax, "_wheelrail_labels", [])
    w, h = 0.62 * fontsize * scale, 0.95 * fontsize * scale
    for name, x, y in points:
        px, py = ax.transData.transform((x, y))
        choice = _OFFSETS[0]
        for dx, dy in _OFFSETS:
            x0, y0 = px + dx * scale, py + dy * scale
            rect = (x0, y0, x0 + w * len(name), y0 + h)
            inside = box.x0 <= rect[0] and rect[2] <= box.x1 and box.y0 <= rect[1] and rect[3] <= box.y1
            clear = all(rect[2] <= r[0] or r[2] <= rect[0] or rect[3] <= r[1] or r[3] <= rect[1] for r in placed)
            if inside and clear:
                choice = (dx, dy)
                placed.append(rect)
                break
        else:
            x0, y0 = px + choice[0] * scale, py + choice[1] * scale
            placed.append((x0, y0, x0 + w * len(name), y0 + h))
        ax.annotate(name, (x, y), textcoords="offset points", xytext=choice, fontsize=fontsize, color=color)
    ax._wheelrail_labels = placed
