"""Where a result came from, written into every file wheelrail writes: the wheelrail version, the date, the command
line (or the Python call), the input files with their SHA-256 and the parameter set's own provenance.

One record (:func:`record`) is made per output and written in the form of each file type: a ``provenance`` object
in JSON, global attributes in netCDF (CF conventions: ``Conventions``, ``title``, ``source``, ``history``;
:func:`netcdf_attributes`), ``#`` comment lines at the head of CSV (:func:`comment_lines`; every CSV reader of
wheelrail skips them) and a closing paragraph in Markdown and HTML reports (:func:`markdown_note`). The command
line is the one the CLI was started with (:func:`set_command`, called by ``wheelrail.cli.main``); from the Python
API it is the script's name, or the caller's own description (``call=``). ``wheelrail rerun SUMMARY.json`` repeats
a run from its record.
"""

from __future__ import annotations

import contextlib
import os
import shlex
import sys
from pathlib import Path

__all__ = [
    "CF_CONVENTIONS",
    "record",
    "set_command",
    "command",
    "current_command",
    "input_files",
    "netcdf_attributes",
    "comment_lines",
    "markdown_note",
    "rerun_command",
]

#: the CF conventions version the netCDF files follow (global attributes, ``units`` and ``long_name`` per variable)
CF_CONVENTIONS = "CF-1.8"

_COMMAND: dict | None = None


def _version() -> str:
    from wheelrail import __version__

    return __version__


def set_command(argv: list[str], cwd: str | None = None) -> None:
    """Remember the command line of this process (the CLI calls it).

    Parameters
    ----------
    argv : list of str
        The arguments, without ``wheelrail``.
    cwd : str, optional
        The working directory (default the current one).
    """
    global _COMMAND
    argv = [str(a) for a in argv]
    _COMMAND = {"argv": argv, "cwd": cwd or os.getcwd(), "text": shlex.join(["wheelrail", *argv])}


@contextlib.contextmanager
def command(argv: list[str]):
    """The command line of what runs inside the ``with`` block (the CLI's, restored afterwards: a test or a
    notebook that calls ``wheelrail.cli.main`` and then the API records each as itself).

    Parameters
    ----------
    argv : list of str
        The arguments, without ``wheelrail``.
    """
    global _COMMAND
    before = _COMMAND
    set_command(argv)
    try:
        yield
    finally:
        _COMMAND = before


def current_command() -> dict:
    """``{"argv", "cwd", "text"}`` of the CLI command that runs, or for the Python API ``argv`` None and ``text``
    naming the script."""
    if _COMMAND is not None:
        return dict(_COMMAND)
    script = sys.argv[0] if sys.argv and sys.argv[0] else "an interactive session"
    return {"argv": None, "cwd": os.getcwd(), "text": f"Python API ({script})"}


def input_files(argv: list[str] | None) -> list[str]:
    """The arguments of a command line that name existing files (``--opt VALUE`` and ``--opt=VALUE``), each
    followed by the files it names in turn (:func:`file_dependencies`): the inputs whose hashes a record keeps.

    Parameters
    ----------
    argv : list of str, optional
        The command's arguments.

    Returns
    -------
    list of str
        The files, each once, in order.
    """
    out = []
    for a in argv or []:
        value = a.split("=", 1)[1] if a.startswith("--") and "=" in a else a
        if value.startswith("-"):
            continue
        try:
            if Path(value).is_file():
                out += [f for f in file_dependencies(value) if f not in out]
        except (OSError, ValueError):
            continue
    return out


def file_dependencies(path) -> list[str]:
    """``path`` and every file it names, transitively, as wheelrail reads them (relative paths from the naming
    file's folder): a parameter file's ``extends``, a track file's sections' ``params`` and ``clean_params``, a
    sweep spec's file fields. Built-in names are no files and are left out. What a cached result of ``path``
    depends on (the adhesion maps, a sweep's case identities, the provenance's input hashes)."""
    import tomllib

    from wheelrail._io import read_text, resolve_from

    out, todo = [], [str(path)]
    while todo:
        f = todo.pop(0)
        if f in out or not Path(f).is_file():
            continue
        out.append(f)
        if not f.endswith(".toml"):
            continue
        try:
            data = tomllib.loads(read_text(f, "file"))
        except Exception:  # unreadable or not TOML: its reader says so, with its own message
            continue
        named = [data.get("extends")]
        named += [s.get(k) for s in data.get("section", []) if isinstance(s, dict) for k in ("params", "clean_params")]
        for table in ("base", "vary", "zip"):
            t = data.get(table)
            if isinstance(t, dict):
                for v in t.values():
                    named += v if isinstance(v, list) else [v]
        for n in named:
            if isinstance(n, str) and n.endswith((".toml", ".csv", ".txt", ".prw", ".prr", ".whe", ".rai", ".ban")):
                todo.append(resolve_from(n, f))
    return out


def record(inputs=(), parameter_set=None, call: str | None = None, title: str | None = None) -> dict:
    """The provenance of one output.

    Parameters
    ----------
    inputs : iterable of path
        Files the result was computed from, besides those the command line names (those are added).
    parameter_set : dict, optional
        The parameter set's provenance (name, source, calibrated_to, …) as the set states it.
    call : str, optional
        How the Python API was called, in place of the script's name.
    title : str, optional
        What the file holds.

    Returns
    -------
    dict
        ``software``, ``version``, ``created_utc`` (ISO 8601), ``command``, ``argv`` (None from the API), ``cwd``,
        ``python``, ``platform``, ``inputs`` (list of ``{path, sha256}``) and, where given, ``title`` and
        ``parameter_set``.
    """
    import datetime
    import platform

    from wheelrail._io import file_sha256

    cmd = current_command()
    paths = list(dict.fromkeys([*input_files(cmd["argv"]), *(str(p) for p in inputs if p is not None)]))
    files = []
    for p in paths:
        try:
            files.append({"path": p, "sha256": file_sha256(p)})
        except OSError:
            continue
    rec = {
        "software": "wheelrail",
        "version": _version(),
        "created_utc": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "command": call if (call and cmd["argv"] is None) else cmd["text"],
        "argv": cmd["argv"],
        "cwd": cmd["cwd"],
        "python": platform.python_version(),
        "platform": f"{platform.system()}-{platform.release()}-{platform.machine()}",  # (without a subprocess)
        "inputs": files,
    }
    if title:
        rec["title"] = title
    if parameter_set:
        rec["parameter_set"] = parameter_set
    return rec


def netcdf_attributes(rec: dict, title: str) -> dict:
    """Global attributes of a netCDF file after the CF conventions, and the record in full.

    Parameters
    ----------
    rec : dict
        A provenance record (:func:`record`).
    title : str
        The file's title.

    Returns
    -------
    dict
        ``Conventions``, ``title``, ``source``, ``history``, … and ``provenance`` (the record as JSON).
    """
    from wheelrail._io import to_json

    attrs = {
        "Conventions": CF_CONVENTIONS,
        "title": title,
        "source": f"wheelrail {rec['version']}",
        "history": f"{rec['created_utc']}: {rec['command']}",
        "references": "docs/model.md of the wheelrail repository (the model's equations and their sources)",
        "wheelrail_version": rec["version"],
        "command": rec["command"],
        "provenance": to_json(rec),
    }
    return attrs


def comment_lines(rec: dict) -> list[str]:
    """The record as ``#`` comment lines for the head of a CSV file.

    Parameters
    ----------
    rec : dict
        A provenance record (:func:`record`).

    Returns
    -------
    list of str
    """
    lines = [f"# {rec.get('title', 'written by wheelrail')}",
             f"# wheelrail {rec['version']}, {rec['created_utc']}", f"# command: {rec['command']}"]  # fmt: skip
    lines += [f"# input: {f['path']} sha256 {f['sha256']}" for f in rec["inputs"]]
    ps = rec.get("parameter_set")
    if ps:
        lines.append(f"# parameter set: {ps.get('name', '')} ({ps.get('status', ps.get('source', ''))})")
    return lines


def markdown_note(rec: dict) -> str:
    """The record as the closing paragraph of a Markdown report.

    Parameters
    ----------
    rec : dict
        A provenance record (:func:`record`).

    Returns
    -------
    str
    """
    lines = [
        "## Provenance",
        "",
        f"Written by wheelrail {rec['version']} on {rec['created_utc']} (Python {rec['python']}, {rec['platform']}).",
        "",
        f"Command: `{rec['command']}`",
    ]
    if rec["inputs"]:
        lines += ["", "Inputs:", ""] + [f"* `{f['path']}` (SHA-256 `{f['sha256']}`)" for f in rec["inputs"]]
    ps = rec.get("parameter_set")
    if ps:
        lines += ["", f"Parameter set: {ps.get('name', '')}: {ps.get('source', ps.get('status', ''))}"]
    return "\n".join(lines) + "\n"


def _find_record(data) -> dict | None:
    """The provenance record in a file wheelrail wrote: a summary's ``provenance``, a sweep store's last run."""
    if not isinstance(data, dict):
        return None
    if isinstance(data.get("provenance"), dict):
        return data["provenance"]
    runs = data.get("runs")
    if isinstance(runs, list) and runs and isinstance(runs[-1], dict):
        return runs[-1]
    return None


def rerun_command(path, out: str | None = None) -> tuple[list[str], str, list[str]]:
    """The command line that repeats the run a summary file records.

    Parameters
    ----------
    path : str or Path
        A JSON file wheelrail wrote (``*_summary.json``, ``summary.json``, ``wsp_test.json``, a sweep's
        ``provenance.json``).
    out : str, optional
        Write the repeated run's files here instead of where the first run wrote them (``--out``).

    Returns
    -------
    (argv, cwd, notes)
        The arguments (without ``wheelrail``), the folder to run them in (the first run's, where relative paths
        in the arguments point; the current one if it no longer exists) and notes on what differs: input files
        missing or changed since (by their SHA-256).
    """
    import json

    from wheelrail._io import file_sha256, read_text
    from wheelrail.errors import InputError

    p = Path(path)
    try:
        data = json.loads(read_text(p, "summary file"))
    except json.JSONDecodeError as exc:
        raise InputError(f"{p}: not a JSON file wheelrail wrote ({exc.msg} at line {exc.lineno})") from None
    rec = _find_record(data)
    if rec is None:
        raise InputError(f"{p} holds no provenance record (written by an older wheelrail, or not by wheelrail)")
    argv = rec.get("argv")
    if not argv:
        raise InputError(f"{p} was written from the Python API ({rec.get('command')}): there is no command to repeat")
    if argv[0] == "rerun":
        raise InputError(f"{p} records a rerun; rerun the summary that one repeated")
    cwd = rec.get("cwd") or os.getcwd()
    if not Path(cwd).is_dir():
        cwd = os.getcwd()
    notes = []
    if rec.get("version") != _version():
        notes.append(f"the run was made by wheelrail {rec.get('version')}, this is {_version()}")
    for f in rec.get("inputs", []):
        fp = Path(f["path"]) if Path(f["path"]).is_absolute() else Path(cwd) / f["path"]
        try:
            same = file_sha256(fp) == f["sha256"]
        except OSError:
            notes.append(f"input {f['path']} is missing")
            continue
        if not same:
            notes.append(f"input {f['path']} has changed since the run (its SHA-256 differs)")
    argv = list(argv)
    if out is not None:
        target = str(Path(out).resolve())
        for i, a in enumerate(argv):
            if a == "--out" and i + 1 < len(argv):
                argv[i + 1] = target
                break
            if a.startswith("--out="):
                argv[i] = f"--out={target}"
                break
        else:
            argv += ["--out", target]
    return argv, cwd, notes
