"""File helpers shared by the writers: writable output directories and atomic writes."""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

from wheelrail.errors import InputError

__all__ = [
    "cache_folder",
    "directory_lock",
    "ensure_directory",
    "write_atomic",
    "read_bytes",
    "read_text",
    "read_columns",
    "Column",
    "write_csv",
    "resolve_from",
    "is_number",
    "to_json",
    "file_sha256",
]


def cache_folder(sub: str) -> Path:
    """wheelrail's cache folder ``sub`` (``maps``, ``kernels``): under ``$WHEELRAIL_CACHE``, else under the user's
    cache folder of the platform (platformdirs: ``~/.cache/wheelrail`` on Linux, ``~/Library/Caches/wheelrail`` on
    macOS, ``%LOCALAPPDATA%\\wheelrail\\Cache`` on Windows). Not created here."""
    base = os.environ.get("WHEELRAIL_CACHE")
    if not base:
        from platformdirs import user_cache_dir

        base = user_cache_dir("wheelrail", appauthor=False)
    return Path(base) / sub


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
    if path.exists() and not path.is_file() and not path.is_dir():
        return _write_special(path, content)  # a device or FIFO is written into, never replaced by a file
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


def _write_special(path: Path, content) -> Path:
    """Write into an existing device or FIFO (``--out /dev/null``, a pipe another program reads): opened without
    blocking, so that a FIFO nobody reads is an error, not a hang; renaming a file over it (what
    :func:`write_atomic` does with files) would replace the device itself."""
    import errno
    import fcntl
    import tempfile

    try:
        fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK)
    except OSError as exc:
        why = "nobody reads the FIFO" if exc.errno == errno.ENXIO else exc.strerror or str(exc)
        raise InputError(f"cannot write {path}: {why}") from None
    try:
        fcntl.fcntl(fd, fcntl.F_SETFL, fcntl.fcntl(fd, fcntl.F_GETFL) & ~os.O_NONBLOCK)
        if callable(content):  # the writer wants a path: let it write a scratch file, then copy its bytes
            with tempfile.TemporaryDirectory() as d:
                scratch = Path(d) / path.name
                content(scratch)
                data = scratch.read_bytes()
        else:
            data = content.encode() if isinstance(content, str) else content
        with os.fdopen(fd, "wb", closefd=True) as fh:
            fd = None
            fh.write(data)
    except OSError as exc:
        raise InputError(f"cannot write {path}: {exc.strerror or exc}") from None
    finally:
        if fd is not None:
            os.close(fd)
    return path


#: the largest input file wheelrail reads (profiles, CSVs, TOML, summaries) [MiB]; ``WHEELRAIL_MAX_INPUT_MB``
#: in the environment changes it
MAX_INPUT_MB = 64.0


def input_limit() -> int:
    """The input-file size limit in bytes (:data:`MAX_INPUT_MB`, or ``$WHEELRAIL_MAX_INPUT_MB``)."""
    text = os.environ.get("WHEELRAIL_MAX_INPUT_MB")
    try:
        mb = float(text) if text else MAX_INPUT_MB
    except ValueError:
        raise InputError(f"WHEELRAIL_MAX_INPUT_MB={text!r} must be a number of MiB") from None
    return int(max(mb, 0.0) * 1024 * 1024)


def read_bytes(path, what: str = "file") -> bytes:
    """The bytes of an input file, read bounded: only a regular file (a FIFO, a device or a socket could block or
    never end), at most :func:`input_limit` bytes (a file that grows while it is read cannot run away); one
    readable error naming ``what`` and the path otherwise."""
    import stat

    path = Path(path)
    limit = input_limit()
    try:
        st = path.stat()
        if stat.S_ISDIR(st.st_mode):
            raise InputError(f"{what} {path} is a directory: give a file")
        if not stat.S_ISREG(st.st_mode):
            raise InputError(f"{what} {path} is not a regular file (a device, FIFO or socket): give a file")
        if st.st_size > limit:
            raise InputError(f"{what} {path} is {st.st_size / 1048576:.1f} MiB, over the {limit / 1048576:g} MiB "
                             "wheelrail reads from an input file (WHEELRAIL_MAX_INPUT_MB raises it)")  # fmt: skip
        with open(path, "rb") as fh:
            raw = fh.read(limit + 1)
    except FileNotFoundError:
        raise InputError(f"{what} {path} not found") from None
    except OSError as exc:
        raise InputError(f"cannot read {what} {path}: {exc.strerror or exc}") from None
    if len(raw) > limit:
        raise InputError(f"{what} {path} grew past the {limit / 1048576:g} MiB wheelrail reads from an input file "
                         "while it was read")  # fmt: skip
    return raw


def read_text(path, what: str = "file") -> str:
    """Read a text file (:func:`read_bytes`: bounded, regular files only); one readable error (naming ``what`` and
    the path) when it cannot be read.

    A byte-order mark is honoured and removed (UTF-8, UTF-16); undecodable bytes become U+FFFD, so that a
    binary file fails on its content with the reader's own message.
    """
    raw = read_bytes(path, what)
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        return raw.decode("utf-16", errors="replace")
    return raw.decode("utf-8-sig", errors="replace")


@dataclass(frozen=True)
class Column:
    """A column a numeric CSV must hold: header names that identify it, and its units with factors to SI.

    ``units`` maps a unit as written in the header (``time [s]``, ``t_s``, ``creepage (%)``) to the factor
    into the value the caller wants; the first unit is the one assumed for a file without a header; a unit ``""``
    lets a dimensionless column's header state none (``mu``). An ``optional`` column may be missing from the
    header (its values are then ``default``); ``low``/``high`` bound the values (in SI, after conversion; ``open``
    excludes the ends), refused with the file, line and column.
    """

    names: tuple
    units: dict
    optional: bool = False
    default: float = math.nan
    low: float | None = None
    high: float | None = None
    open: bool = False

    def bad(self, v: float) -> bool:
        """``v`` (SI) lies outside the column's bounds."""
        if self.low is not None and (v <= self.low if self.open else v < self.low):
            return True
        return self.high is not None and (v >= self.high if self.open else v > self.high)

    def bounds(self, factor: float) -> str:
        """The bounds in the unit of ``factor``, e.g. ``"(0, 1000]"``."""
        lo = "-inf" if self.low is None else f"{self.low / factor:g}"
        hi = "inf" if self.high is None else f"{self.high / factor:g}"
        return f"{'(' if self.open else '['}{lo}, {hi}{')' if self.open else ']'}"


def _header_unit(header: str, units: dict):
    """The unit a header cell states: ``name [u]``, ``name (u)``, ``name_u`` or ``name u``; None if none."""
    h = header.strip().lower()
    lowered = {u.lower(): u for u in units}  # matched without case, returned as the caller spells it
    m = re.search(r"[\[(]\s*([^\])]*?)\s*[\])]\s*$", h)
    if m:
        return lowered.get(m.group(1), "?" + m.group(1))
    for u in sorted(lowered, key=len, reverse=True):
        if u and h.endswith(("_" + u, " " + u)):
            return lowered[u]
    return None


def read_columns(path, what: str, columns: list, *, header: bool | None = None) -> tuple[list, str]:
    """Read a numeric CSV (``,``, ``;`` or tab separated; ``#`` comments; a byte-order mark is skipped): the one
    reader of every CSV wheelrail reads (programmes, demands, measured creep curves).

    Parameters
    ----------
    path : str or Path
    what : str
        What the file is, for messages ("programme file").
    columns : list of Column
        The columns to read. With a header they are found by name and their units must be stated (an
        ambiguous unit is refused, never guessed); without a header the file must have exactly these columns,
        in these units (the first of each).
    header : bool, optional
        True: the file must have a header (columns found by name only); default: either.

    Returns
    -------
    values : list of list of float
        One list per column, in SI (the factors of ``Column.units``).
    description : str
        Which column and unit was read, e.g. ``"'time [s]' as s, 'creepage [%]' as %"``.
    """
    import csv

    path = Path(path)
    text = read_text(path, what)
    lines = [
        (no, line) for no, line in enumerate(text.splitlines(), 1) if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise InputError(f"{path}: the {what} holds no data rows")
    sample = lines[0][1]
    delimiter = ";" if sample.count(";") > sample.count(",") else "\t" if "\t" in sample and "," not in sample else ","
    rows = [(no, [c.strip() for c in next(csv.reader([line], delimiter=delimiter))]) for no, line in lines]
    first_no, first = rows[0]
    picks, factors, said, units = [], [], [], []
    names = None  # the header's cells, if the file has one
    if not all(is_number(c) for c in first if c):
        names = first
        rows = rows[1:]
        low = [h.strip().lower() for h in names]
        for col in columns:
            hits = [
                i
                for i, h in enumerate(low)
                if any(h == n or h.startswith((n + " ", n + "_", n + "[", n + "(")) for n in col.names)
            ]
            if not hits and col.optional:
                picks.append(None)
                factors.append(1.0)
                units.append("")
                continue
            if len(hits) != 1:
                found = "no" if not hits else f"{len(hits)}"
                raise InputError(
                    f"{path}:{first_no}: {found} column named {col.names[0]!r} in the header {', '.join(names)!r}"
                    + _needed(columns)
                )
            i = hits[0]
            unit = _header_unit(names[i], col.units)
            if unit is None and "" in col.units:
                unit = ""
            if unit is None or unit.startswith("?"):
                shown = "no unit" if unit is None else f"unit {unit[1:]!r}"
                raise InputError(
                    f"{path}:{first_no}: column {names[i]!r} states {shown}; write it as "
                    f"{' or '.join(repr(f'{col.names[0]} [{u}]') for u in col.units if u)}"
                )
            picks.append(i)
            factors.append(col.units[unit])
            units.append(unit)
            said.append(f"{names[i]!r} as {unit or 'a number'}")
    elif header:
        raise InputError(f"{path}:{first_no}: the {what} needs a header naming its columns{_needed(columns)}")
    else:
        if len(first) != len(columns):
            raise InputError(
                f"{path}:{first_no}: {len(first)} columns without a header; give a header naming "
                f"{', '.join(c.names[0] for c in columns)} with their units"
            )
        for i, col in enumerate(columns):
            unit = next(iter(col.units))
            picks.append(i)
            factors.append(col.units[unit])
            units.append(unit)
            said.append(f"column {i + 1} as {col.names[0]} [{unit}]")
    out = [[] for _ in columns]
    shown = [None if i is None else (names[i] if names is not None else f"column {i + 1}") for i in picks]
    for no, r in rows:
        try:
            vals = [col.default if i is None else float(r[i]) for i, col in zip(picks, columns)]
        except (ValueError, IndexError):
            expected = ", ".join(s.split(" as ")[0] for s in said)
            raise InputError(f"{path}:{no}: expected numbers ({expected}), got {','.join(r)!r}") from None
        for k, (v, f, col) in enumerate(zip(vals, factors, columns)):
            if picks[k] is None:
                out[k].append(v)
                continue
            if not math.isfinite(v):
                raise InputError(f"{path}:{no}: {shown[k]!r} is not finite in {','.join(r)!r}")
            if col.bad(v * f):
                u = f" {units[k]}" if units[k] not in ("", "-", "1") else ""
                raise InputError(f"{path}:{no}: {shown[k]!r} = {v:g}{u} is outside {col.bounds(f)}{u}")
            out[k].append(v * f)
    return out, ", ".join(said)


def _needed(columns) -> str:
    """`` (needed: …; optional: …)`` for a message about a header."""

    def name(c):
        u = next((u for u in c.units if u), "")
        return f"{c.names[0]} [{u}]" if u else c.names[0]

    need = ", ".join(name(c) for c in columns if not c.optional)
    opt = ", ".join(name(c) for c in columns if c.optional)
    return f" (needed: {need}" + (f"; optional: {opt})" if opt else ")")


def write_csv(path, columns, fmt: str = ".8g", comment=None) -> None:
    """Write columns as CSV with the one header convention ``name [unit]`` (docs/glossary.md).

    Parameters
    ----------
    path : str or Path
    columns : list of (name, unit, values)
        ``unit`` "1" for dimensionless quantities; booleans are written as 0/1, NaN as an empty field.
    comment : list of str, optional
        Lines written first, each starting with ``#`` (the provenance; every CSV reader of wheelrail skips them).
    """
    import numpy as np

    header = ",".join(f"{name} [{unit}]" for name, unit, _ in columns)

    def texts(values) -> list[str]:  # one column's cells, formatted column by column
        a = np.asarray(values)
        if a.dtype == bool:
            return ["1" if v else "0" for v in a.tolist()]
        if a.dtype == object:
            return [str(int(v)) if isinstance(v, (bool, np.bool_)) else "" if math.isnan(float(v))
                    else format(float(v), fmt) for v in a.tolist()]  # fmt: skip
        return ["" if v != v else format(v, fmt) for v in a.astype(float).tolist()]

    cols = [texts(values) for _, _, values in columns]
    lines = [(line if line.startswith("#") else "# " + line) + "\n" for line in comment or ()]
    lines.append(header + "\n")
    if cols:
        lines.append("".join(",".join(row) + "\n" for row in zip(*cols)))
    write_atomic(path, "".join(lines))  # whole or not at all (a full disk leaves no empty CSV); names the file


def resolve_from(value, naming_file) -> str:
    """A relative path written inside a file, resolved from that file's folder (not from the working directory):
    ``extends`` of a parameter file, a track section's ``params``, a sweep spec's file fields. An absolute path, or
    a value named by no file (``naming_file`` None), is returned as it is."""
    p = Path(str(value))
    if naming_file is None or p.is_absolute():
        return str(value)
    return str(Path(naming_file).parent / p)


def is_number(text: str) -> bool:
    """``text`` parses as a float (a header line of a numeric table does not)."""
    try:
        float(text)
        return True
    except ValueError:
        return False


@contextlib.contextmanager
def directory_lock(out, what: str = "run"):
    """Hold ``out/.lock`` while writing results into ``out``; another writer gets one clear line.

    The lock is filelock's (an advisory ``flock`` on POSIX, a locked file on Windows), released by the operating
    system if the process dies, so a killed sweep never leaves a store locked; ``out/.lock.pid`` names the holder.
    """
    from filelock import FileLock, Timeout

    path = Path(out) / ".lock"
    owner = Path(out) / ".lock.pid"
    lock = FileLock(str(path), timeout=0)
    try:
        lock.acquire()
    except Timeout:
        try:
            who = owner.read_text(encoding="utf-8").strip()
        except OSError:
            who = ""
        raise InputError(
            f"{out} is being written by another {what} ({who or 'another process'}); wait for it to finish or use "
            "another --out"
        ) from None
    try:
        try:
            owner.write_text(f"pid {os.getpid()}", encoding="utf-8")
        except OSError:
            pass
        yield
    finally:
        lock.release()


def _strict(obj):
    """``obj`` with every non-finite float (NaN, ±inf, numpy's too) replaced by None (JSON null)."""
    import numpy as np

    if isinstance(obj, dict):
        return {k: _strict(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_strict(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _strict(obj.tolist())
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return float(obj) if math.isfinite(obj) else None
    return obj


def to_json(obj, **kwargs) -> str:
    """Strict JSON text (RFC 8259): NaN and infinities become ``null`` (the summaries say why a value is missing)."""
    return json.dumps(_strict(obj), allow_nan=False, **kwargs)


_SHA256: dict = {}


def file_sha256(path) -> str:
    """SHA-256 of a file's content, remembered per (path, modification time, size) so that a file read again in
    the same process (a sweep's status, index and dataset, every case naming one profile) is hashed once."""
    import hashlib
    import stat

    p = Path(path)
    st = p.stat()
    if not stat.S_ISREG(st.st_mode):  # a FIFO or a device named on a command line: not read (it could block)
        raise OSError(f"{p} is not a regular file")
    key = (str(p.resolve()), st.st_mtime_ns, st.st_size)
    digest = _SHA256.get(key)
    if digest is None:
        h = hashlib.sha256()
        with open(p, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                h.update(block)
        digest = _SHA256[key] = h.hexdigest()
        if len(_SHA256) > 100_000:
            _SHA256.clear()
    return digest
