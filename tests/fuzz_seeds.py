"""Valid, quick command lines of every wheelrail command: the seeds tests/fuzz_driver.py mutates.

Each seed comes with the positions (counted from the subcommand's first option) a mutant keeps, where a change
would only make a valid run slow (a model with a map that takes minutes, every paper case) and teach nothing.
"""

from __future__ import annotations

from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def seeds(command: str, work: Path) -> list[tuple[list[str], set]]:
    measured = str(EXAMPLES / "measured.csv")
    spec = work / "spec.toml"
    spec.write_text('name = "fz"\n[base]\nduration_s = 0.2\ntime_step_s = 0.1\nnx = 10\nny = 4\nmodel = "polach"\n'
                    "params = \"dry\"\n[vary]\nspeed_kmh = [100, 200]\n")  # fmt: skip
    track = work / "track.toml"
    track.write_text(
        '[[section]]\nstart_m = 0\nend_m = 30\nparams = "dry"\n[[section]]\nstart_m = 30\nparams = "wet"\n'
    )
    demand = work / "demand.csv"
    demand.write_text("time [s],deceleration [m/s^2]\n0,0\n1,0.8\n")
    summary = work / "run" / "braking_summary.json"
    if not summary.exists():  # a summary the command line wrote, for rerun
        import contextlib
        import io

        from wheelrail.cli import main

        with contextlib.redirect_stderr(io.StringIO()), contextlib.redirect_stdout(io.StringIO()):
            main(["braking", "--model", "polach", "--params", "dry", "--duration", "0.2", "--dt", "0.1", "--nx", "10",
                  "--ny", "4", "--out", str(work / "run")])  # fmt: skip
    polach = ["--model", "polach", "--params", "dry"]
    small = ["--nx", "20", "--ny", "5"]
    table = {
        "contact": [
            (["contact", "--method", "hertz"], set()),
            (["contact", "--dy", "2", "--json"], set()),
            (["contact", "--wheel-radius", "460", "--rail-crown-radius", "300", "--load", "70kN"], set()),
        ],
        "curve": [
            (["curve", *polach, "--creepage", "1,2", "--speed", "36"], set()),
            (["curve", "--model", "fastsim", "--creepage", "0:2:1", "--speed", "36", *small, "--json"], set()),
            (["curve", "--model", "ecf", "--creepage", "1", "--speed", "100", "--nx", "20", "--ny", "4"], {0, 1}),
        ],
        "braking": [
            (["braking", *polach, "--duration", "0.2", "--dt", "0.1", "--nx", "10", "--ny", "4"], {0, 1, 6, 7, 8, 9})
        ],
        "stop": [
            (["stop", *polach, "--speed", "20", *small, "--demand", "0.8"], {0, 1, 2, 3}),
            (
                ["stop", *polach, "--speed", "20", *small, "--track", str(track), "--demand-file", str(demand)],
                {0, 1, 2, 3},
            ),
        ],
        "wsp-test": [
            (["wsp-test", *polach, "--speeds", "30", *small, "--conditions", "low", "--low", "wet"], {0, 1, 2, 3})
        ],
        "calibrate": [
            (
                [
                    "calibrate",
                    "--model",
                    "fastsim",
                    "--data",
                    measured,
                    "--fit",
                    "mu0",
                    "--starts",
                    "1",
                    "--nx",
                    "10",
                    "--ny",
                    "4",
                ],
                {0, 1},
            )
        ],
        "sweep": [
            (["sweep", str(spec), "--out", str(work / "store"), "--workers", "0"], {3}),
            (["sweep", "--status", str(work / "store")], set()),
        ],
        "export": [
            (["export", "table", "--out", str(work / "t" / "map"), *polach, "--speed-max", "40", *small], {2, 3, 4, 5})
        ],
        "profiles": [(["profiles"], set())],
        "paper": [(["paper", "--cases", "fig99", "--out", str(work / "paper")], {0, 1})],
        "rerun": [(["rerun", str(summary)], set())],
    }
    return table[command]
