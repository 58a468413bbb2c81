"""Run every ``wheelrail`` command of the README's code blocks, as written, in a fresh folder that holds a copy of
``examples/`` (the commands name its files), one after the other (later ones read what earlier ones wrote). Prints
each command's exit status and time; exits 1 if any fails. tests/test_readme.py checks that they parse and name
shipped files; this runs them (minutes: the paper, the stops and a sweep).

Run: python benchmarks/readme_commands.py
"""

import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from test_readme import _commands  # noqa: E402


def main() -> int:
    failed = 0
    with tempfile.TemporaryDirectory(prefix="wheelrail-readme-") as tmp:
        shutil.copytree(ROOT / "examples", Path(tmp) / "examples")
        for words in _commands():
            t0 = time.perf_counter()
            run = subprocess.run([sys.executable, "-m", "wheelrail.cli", *words], cwd=tmp, capture_output=True,
                                 text=True, timeout=1800)  # fmt: skip
            ok = run.returncode == 0
            failed += not ok
            tail = "" if ok else " | " + (run.stderr.strip().splitlines() or ["(no stderr)"])[-1]
            print(f"{'ok ' if ok else 'FAIL'} {time.perf_counter() - t0:6.1f} s  wheelrail {' '.join(words)}{tail}",
                  flush=True)  # fmt: skip
    print(f"{failed} of {len(_commands())} README commands failed")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
