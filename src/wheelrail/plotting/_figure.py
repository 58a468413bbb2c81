"""Figures are built object-oriented (``matplotlib.figure.Figure``), without pyplot and without forcing a
backend, so they work in scripts, on servers and in notebooks alike."""

from __future__ import annotations

from pathlib import Path

__all__ = ["new_figure", "save", "save_figure"]


def new_figure(nrows: int = 1, ncols: int = 1, figsize=(7, 4.5), squeeze: bool = True):
    """A constrained-layout Figure and its axes."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=squeeze)
    return fig, axes


def save(fig, directory: str | Path, stem: str, formats: tuple[str, ...] = ("png",), dpi: int = 130) -> list[Path]:
    """Write ``stem.<format>`` for each format (e.g. png, pdf); returns the paths."""
    d = Path(directory)
    paths = []
    for ext in formats:
        p = d / f"{stem}.{ext}"
        save_figure(fig, p, dpi)
        paths.append(p)
    return paths


def save_figure(fig, path: str | Path, dpi: int = 120) -> Path:
    """Write ``fig`` to ``path`` whole or not at all (under a temporary name, then renamed: a full disk leaves no
    half figure), the format from the extension; a failure names the file."""
    from wheelrail._io import write_atomic

    path = Path(path)
    fmt = path.suffix.lstrip(".").lower() or None
    return write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=dpi, format=fmt))
