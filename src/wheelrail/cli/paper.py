"""``wheelrail paper``."""

from __future__ import annotations

from wheelrail._io import to_json
from wheelrail.cli._common import (
    _bars,
)


def add_parser(sub, name: str, help: str) -> None:
    """The ``wheelrail paper`` subcommand's options."""
    p = sub.add_parser(name, help=help)
    p.add_argument("--out", default="results", help="output directory (default results)")
    p.add_argument("--cases", default=None, help="comma list of cases (default all): fig8, fig11, fig12_200, ...")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_cmd_paper)


def _cmd_paper(args):
    from wheelrail._io import ensure_directory
    from wheelrail.paper import run_paper

    ensure_directory(args.out)
    from wheelrail._progress import Progress

    stages = {}

    def prog(case, i, n):  # one stage per case: a bar on a terminal, a line for a long case otherwise
        if case not in stages:
            for p in stages.values():
                p.close()
            stages[case] = Progress(f"paper case {case}", total=n, unit="steps", bar=_bars())
        stages[case](i, n)

    cases = args.cases.split(",") if args.cases else None
    summary = run_paper(args.out, progress=prog, cases=cases)
    for p in stages.values():
        p.close()
    if args.json:
        print(to_json(summary, indent=2))
    else:
        print(
            f"reproduced {len(summary['cases'])} cases of the paper in {summary['runtime_s']:.1f} s: "
            f"{args.out}/report.md, report.html, table1.md, figures/"
        )
    return 0
