"""``wheelrail rerun``."""

from __future__ import annotations

import sys


def add_parser(sub, name: str, help: str) -> None:
    """The ``wheelrail rerun`` subcommand's options."""
    p = sub.add_parser(name, help=help)
    p.add_argument("summary", help="a JSON file a run wrote (*_summary.json, summary.json, a sweep's provenance.json)")
    p.add_argument("--out", default=None, help="write the repeated run here instead of where the first run wrote")
    p.set_defaults(func=_cmd_rerun, needs_main=True)


def _cmd_rerun(args, main) -> int:
    """Repeat the command a summary records, in the folder it ran in (its relative paths point from there), through
    ``main`` (the CLI's entry point, handed over by it: this module does not import the package that imports it)."""
    import os
    import shlex

    from wheelrail.provenance import rerun_command

    argv, cwd, notes = rerun_command(args.summary, args.out)
    for note in notes:
        print(f"wheelrail: warning: {note}", file=sys.stderr)
    print(f"rerun: wheelrail {shlex.join(argv)}  (in {cwd})", file=sys.stderr)
    here = os.getcwd()
    os.chdir(cwd)
    try:
        return main(argv)
    finally:
        os.chdir(here)
