"""Citation registry (like PyBaMM's): models register what they use; ``wheelrail --cite`` prints it."""

from __future__ import annotations

import re
from importlib import resources

__all__ = ["cite", "used", "bibtex", "reset"]

_USED: set[str] = set()


def cite(*keys: str) -> None:
    """Record that the running computation uses these references.

    Parameters
    ----------
    *keys : str
        Keys of ``CITATIONS.bib``.
    """
    _USED.update(keys)


def used() -> list[str]:
    """Keys recorded so far, sorted."""
    return sorted(_USED)


def reset() -> None:
    _USED.clear()


def _entries() -> dict[str, str]:
    text = (resources.files("wheelrail") / "CITATIONS.bib").read_text()
    out = {}
    for m in re.finditer(r"@\w+\{([^,]+),.*?\n\}", text, re.S):
        out[m.group(1).strip()] = m.group(0)
    return out


def bibtex(keys=None) -> str:
    """BibTeX entries.

    Parameters
    ----------
    keys : list of str, optional
        Keys of ``CITATIONS.bib`` (default: those used so far, :func:`used`).

    Returns
    -------
    str
        The entries, one after the other (unknown keys left out).
    """
    entries = _entries()
    keys = used() if keys is None else keys
    return "\n".join(entries[k] for k in keys if k in entries)
