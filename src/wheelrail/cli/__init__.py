"""Command-line interface: a thin skin over the Python API.

The CLI parses, turns the options into fields in user units (mm, km/h, %, °C, kN; labelled in every option's
help), lets :mod:`wheelrail.inputs` convert them once, calls the API and prints. It checks nothing the API checks;
every :class:`~wheelrail.errors.WheelRailError` becomes one line on stderr and exit status 2.

One module per subcommand (``add_parser(sub)`` and its ``_cmd_*``); what they share is in ``_common``.
"""

from __future__ import annotations

import argparse
import sys

from wheelrail.cli._common import _BARS, _OPEN, _close_stages, _Parser
from wheelrail.errors import WheelRailError

__all__ = ["main", "build_parser"]

#: the subcommands in the order the help lists them: (name, module of wheelrail.cli, one-line help)
SUBCOMMANDS = (
    ("contact", "contact", "normal contact (Hertz, KP, KPEC) on profiles or radii"),
    ("calibrate", "calibrate", "fit a tangential model to measured creep curves (CSV)"),
    ("curve", "curve", "steady creep curve of any tangential model"),
    ("braking", "braking", "transient braking run (the paper's main job)"),
    ("stop", "stop", "closed-loop stop to standstill: wheelsets, brake, wheel-slide protection"),
    ("wsp-test", "wsp_test", "an EN 15595-style WSP test: stops on low-adhesion rails against the reference"),
    ("paper", "paper", "run every case of the paper: figures, Table 1, report.md/html"),
    ("sweep", "sweep", "parameter study of braking runs on Dask, resumable"),
    ("profiles", "profiles", "list the built-in profiles"),
    ("export", "export", "write a lookup table or an FMU for multibody tools"),
    ("rerun", "rerun", "repeat a run from the provenance of a summary it wrote"),
)


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The ``wheelrail`` argument parser: each subcommand's module adds its options (``only``: that subcommand's
    module alone is imported and built, the others are listed with their help; what :func:`main` does for the
    command it runs, so a command does not pay for the other ten)."""
    import importlib

    from wheelrail import __version__

    parser = _Parser(prog="wheelrail", description="Wheel–rail rolling contact and adhesion, transient and hot.")
    parser.add_argument("--version", action="version", version=f"wheelrail {__version__}")
    parser.add_argument(
        "--cite", action="store_true", help="after the command, print the references it used (BibTeX) on stderr"
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, module, text in SUBCOMMANDS:
        if only is None or name == only:
            importlib.import_module(f"{__name__}.{module}").add_parser(sub, name, text)
        else:
            sub.add_parser(name, help=text, add_help=False)
    return parser


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """Warnings as one line each on stderr (package warnings without their source line)."""
    text = str(message).replace("\n", " ")
    print(f"wheelrail: warning: {text}", file=sys.stderr)


def main(argv=None) -> int:
    """Entry point of the ``wheelrail`` command."""
    words = sys.argv[1:] if argv is None else list(argv)
    first = next((w for w in words if not w.startswith("-")), None)
    known = {name for name, _, _ in SUBCOMMANDS}
    parser = build_parser(only=first if first in known else None)
    args = parser.parse_args(argv)
    import warnings

    from wheelrail.errors import WheelRailWarning
    from wheelrail.provenance import command

    with warnings.catch_warnings(), command(sys.argv[1:] if argv is None else list(argv)):
        # the package's warnings: each shown once per place, as one line
        warnings.simplefilter("default", WheelRailWarning)
        warnings.showwarning = _show_warning
        return _run(args)


def _run(args) -> int:
    _BARS["on"] = sys.stderr.isatty() and not getattr(args, "json", False)  # --json: quiet but for long stages
    _OPEN.clear()  # (stages an earlier call in this process left open: theirs, not this run's)
    try:
        if args.command != "profiles":  # the fast kernels found (or, once after pip install, built) before the
            from wheelrail import _aot  # command's own progress starts

            _aot.load()
        code = args.func(args, main) if getattr(args, "needs_main", False) else args.func(args)
        _close_stages()
        if args.cite:
            from wheelrail.citations import bibtex, used

            print(f"% wheelrail used: {', '.join(used())}", file=sys.stderr)
            print(bibtex(), file=sys.stderr)
        return code
    except WheelRailError as exc:
        msg = str(exc).replace("\n", " ")
        print(f"wheelrail: error: {msg}", file=sys.stderr)
        return 2
    except OSError as exc:  # a full disk, a closed stdout, a file that vanished: one line, never a traceback
        if isinstance(exc, BrokenPipeError):
            import os

            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return 0
        where = f" {exc.filename}" if getattr(exc, "filename", None) else ""
        print(f"wheelrail: error: cannot read or write{where}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("wheelrail: interrupted", file=sys.stderr)
        return 130
