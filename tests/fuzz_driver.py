"""The mutation fuzzer of bad-input class 7, run by tests/test_fuzz.py in a child process per command.

``python tests/fuzz_driver.py COMMAND N SEED FOLDER`` mutates the command's valid seed lines ``N`` times (a value
replaced by one from :data:`POOL`, an option name one character off, a token dropped or doubled, another option of
the command added with a pool value, ``--opt=value`` joined, a file argument replaced by an awkward file) and runs
each mutant through ``wheelrail.cli.main`` in ``FOLDER``. It prints one JSON line per mutant before running it
(so that a hang names its input) and one after: the exit status and the last line of stderr, or the traceback.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import random
import re
import signal
import sys
import traceback
from pathlib import Path

#: values a mutant may put where a value stood (numbers at and beyond every range, text, lists, ranges, units)
POOL = ["-1", "0", "nan", "inf", "-inf", "1e308", "1e-308", "abc", "", " ", "1,", ",", "1,2", "2:1:1", "0:1:0",
        "0:1e-9:1e-14", "ü", "5", "0.5", "3", "100", "-100", "1e6", "5kN", "1mN", "14t-axle", "true", "none", "wet",
        "dry", "polach", "S1002", "--json", "-", "1;2", "0x10", "1e", "..", "out/"]  # fmt: skip
#: options a mutant never adds (valid but slow by design: the model in the loop, many workers, a scheduler)
SLOW = {"--direct", "--workers", "--scheduler", "--help", "--version", "--cite", "--status", "--retry-failed"}


def awkward_files(folder: Path) -> list[str]:
    """Files a file argument may be swapped for: missing, a folder, empty, binary, a FIFO, a name with spaces,
    quotes and non-ASCII characters (a copy of a real input), a CSV with a BOM, a file that is not what is asked."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "empty.txt").write_text("")
    (folder / "binary.bin").write_bytes(bytes(range(256)) * 16)
    (folder / "bom.csv").write_bytes(b"\xef\xbb\xbfcreepage [%],mu [-]\n1,0.2\n2,0.25\n3,0.26\n4,0.27\n5,0.27\n")
    (folder / "a b 'c' \u00fc.toml").write_text('extends = "wet"\n')
    (folder / "set.toml").write_text('extends = "dry"\n[coefficients]\nLe = 2.0\n')
    (folder / "tabs.csv").write_text("creepage [%]\tmu [-]\tspeed [km/h]\n1\t0.2\t36\n2\t0.25\t36\n3\t0.27\t36\n")
    fifo = folder / "pipe.fifo"
    if not fifo.exists():
        os.mkfifo(fifo)
    return [
        str(folder / "missing.csv"),
        str(folder),
        str(folder / "empty.txt"),
        str(folder / "binary.bin"),
        str(fifo),
        str(folder / "a b 'c' \u00fc.toml"),
        str(folder / "bom.csv"),
        str(folder / "set.toml"),
        str(folder / "tabs.csv"),
    ]  # fmt: skip  (no device: the pass runs as whoever runs the tests)


def options_of(command: list[str]) -> dict:
    """The long options a (sub)command's --help lists: option -> whether it takes a value."""
    from wheelrail.cli import main

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.suppress(SystemExit):
        main([*command, "--help"])
    found = re.findall(r"(?m)^\s+(--[a-z][a-z0-9-]*)( [A-Z_]+)?", buf.getvalue())
    return {name: bool(meta) for name, meta in sorted(found) if name not in SLOW}


def near_miss(rng: random.Random, option: str) -> str:
    """An option name one character off (or with one dash, or in capitals)."""
    body = option[2:]
    how = rng.randrange(5)
    if how == 0 and len(body) > 1:
        i = rng.randrange(len(body))
        return "--" + body[:i] + body[i + 1 :]
    if how == 1:
        i = rng.randrange(len(body) + 1)
        return "--" + body[:i] + rng.choice("aeiosx-") + body[i:]
    if how == 2 and len(body) > 2:
        i = rng.randrange(len(body) - 1)
        return "--" + body[:i] + body[i + 1] + body[i] + body[i + 2 :]
    if how == 3:
        return "-" + body
    return "--" + body.upper()


def mutate(rng: random.Random, seed: list[str], protected: set, options: dict, files: list[str]) -> list[str]:
    """One to three mutations of ``seed``; tokens at ``protected`` positions (counted from the subcommand's
    first option) are kept."""
    argv = list(seed)
    head = 2 if len(argv) > 1 and argv[0] == "export" else 1
    for _ in range(rng.choice((1, 1, 2, 3))):
        free = [i for i in range(head, len(argv)) if i - head not in protected]
        op = rng.randrange(8)
        if op == 0 and free:  # a value replaced
            i = rng.choice(free)
            argv[i] = rng.choice(POOL)
        elif op == 1:  # an option name one character off
            names = [i for i in free if argv[i].startswith("--")]
            if names:
                i = rng.choice(names)
                name, eq, value = argv[i].partition("=")
                argv[i] = near_miss(rng, name) + eq + value
        elif op == 2 and free:  # a token dropped
            del argv[rng.choice(free)]
            protected = {p - 1 if p > 0 else p for p in protected}
        elif op == 3 and free:  # a token doubled
            i = rng.choice(free)
            argv.insert(i, argv[i])
        elif op in (4, 5) and options:  # another option of the command, with a pool value if it takes one
            name = rng.choice(sorted(options))
            argv += [name] + ([rng.choice(POOL + files if rng.random() < 0.3 else POOL)] if options[name] else [])
        elif op == 6:  # --opt=value
            pairs = [i for i in free if argv[i].startswith("--") and i + 1 < len(argv)]
            if pairs:
                i = rng.choice(pairs)
                argv[i : i + 2] = [f"{argv[i]}={rng.choice(POOL) if rng.random() < 0.5 else argv[i + 1]}"]
        elif files:  # a file argument swapped for an awkward one
            spots = [i for i in free if os.path.exists(argv[i]) or argv[i].endswith((".csv", ".toml", ".json"))]
            if spots:
                argv[rng.choice(spots)] = rng.choice(files)
            else:
                argv += [rng.choice(sorted(options) or ["--x"]), rng.choice(files)]
    return argv


class _Timeout(Exception):
    pass


def _alarm(signum, frame):
    raise _Timeout()


def run_one(argv: list[str], limit: int) -> dict:
    """``main(argv)``: its exit status and stderr's last line, or the exception that escaped it."""
    from wheelrail.cli import main

    err, out = io.StringIO(), io.StringIO()
    signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(limit)
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
            try:
                code = main(argv)
            except SystemExit as exc:
                code = exc.code
    except _Timeout:
        return {"argv": argv, "hang": True}
    except BaseException:  # noqa: BLE001 - what escaped main is the finding
        return {"argv": argv, "traceback": traceback.format_exc(limit=-3)}
    finally:
        signal.alarm(0)
    lines = [ln for ln in err.getvalue().splitlines() if ln.strip()]
    return {"argv": argv, "code": code, "last": lines[-1] if lines else "", "stderr": err.getvalue()[-2000:]}


def main(command: str, n: int, seed: int, folder: str) -> None:
    from fuzz_seeds import seeds

    work = Path(folder)
    os.chdir(work)
    files = awkward_files(work / "files")
    lines = seeds(command, work)
    rng = random.Random(f"{command}-{seed}")
    opts = {}
    for k in range(n):
        base, protected = lines[k % len(lines)]
        sub = base[:2] if base[0] == "export" else base[:1]
        if tuple(sub) not in opts:
            opts[tuple(sub)] = options_of(sub)
        argv = mutate(rng, base, protected, opts[tuple(sub)], files)
        print(json.dumps({"start": argv}), flush=True)
        print(json.dumps(run_one(argv, 120)), flush=True)


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).parent))
    main(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4])
