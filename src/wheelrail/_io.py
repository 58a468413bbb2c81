"""File helpers shared by the writers: writable output directories and atomic writes."""

from __future__ import annotations

import os
from pathlib import Path

from wheelrail.errors import InputError

__all__ = ["ensure_directory", "write_atomic", "read_text", "write_csv", "is_number"]


def ensure_directory(path) -> Path:
    """Create ``path`` (and parents) if needed and check that it is writable; one readable error otherwise."""
    d = Path(path)
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create output directory {d}: {exc.strerror or exc}") from None
    if not os.access(d, os.W_OK):
        raise InputError(f"output directory {d} is not writable")
    return d


def write_atomic(path, content) -> Path:
    """Write a file under a temporary name in the same directory, then rename it into place.

    Parameters
    ----------
    path : str or Path
    content : str, bytes or callable
        The data, or a function ``writer(temporary_path)`` that writes the file.

    A process killed at any moment leaves either the old file or the complete new one (plus, at worst, a
    temporary ``.name.tmp-PID`` file that nothing reads).
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        if callable(content):
            content(tmp)
        else:
            with open(tmp, "wb") as fh:
                fh.write(content.encode() if isinstance(content, str) else content)
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise InputError(f"cannot write {path}: {exc.strerror or exc}") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def read_text(path, what: str = "file") -> str:
    """Read a text file; one readable error (naming ``what`` and the path) when it cannot be read."""
    path = Path(path)
    try:
        return path.read_text(errors="replace")
    except OSError as exc:
        raise InputError(f"cannot read {what} {path}: {exc.strerror or exc}") from None


def write_csv(path, columns, fmt: str = ".8g") -> None:
    """Write columns as CSV with the one header convention ``name [unit]`` (docs/glossary.md).

    Parameters
    ----------
    path : str or Path
    columns : list of (name, unit, values)
        ``unit`` "1" for dimensionless quantities; booleans are written as 0/1, NaN as an empty field.
    """
    import math

    header = ",".join(f"{name} [{unit}]" for name, unit, _ in columns)
    arrays = [list(values) for _, _, values in columns]
    n = len(arrays[0]) if arrays else 0

    def cell(v):
        if isinstance(v, (bool,)) or type(v).__name__ == "bool_":
            return str(int(v))
        v = float(v)
        return "" if math.isnan(v) else format(v, fmt)

    with open(path, "w") as fh:
        fh.write(header + "\n")
        for i in range(n):
            fh.write(",".join(cell(a[i]) for a in arrays) + "\n")


def is_number(text: str) -> bool:
    """``text`` parses as a float (a header line of a numeric table does not)."""
    try:
        float(text)
        return True
    except ValueError:
        return False
