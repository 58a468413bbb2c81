"""A new user's install, measured: a fresh venv, ``pip install`` of this checkout, then ``wheelrail curve --model
ecf --params wet --json`` twice. The first builds the fast kernels into the cache (it says so on stderr); the
second must start them without loading numba. Prints one line per step with its time; exits 1 when the second
command does not run on the compiled-ahead kernels.

Run: python benchmarks/fresh_install.py [--python python3.12]   (minutes: numpy, scipy, numba are installed)
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PROBE = (
    "import sys; from wheelrail.cli import main; main(['curve', '--model', 'ecf', '--params', 'wet', '--json']); "
    "from wheelrail import _aot; print('FAST', _aot.load() is not None, 'numba' in sys.modules, file=sys.stderr)"
)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--python", default=sys.executable, help="the interpreter of the new venv")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="wheelrail-install-") as tmp:
        tmp = Path(tmp)
        env = {k: v for k, v in os.environ.items() if not k.startswith(("WHEELRAIL_", "VIRTUAL_ENV"))}
        env["WHEELRAIL_CACHE"] = str(tmp / "cache")  # a user's empty cache
        t0 = time.perf_counter()
        subprocess.run([args.python, "-m", "venv", str(tmp / "venv")], check=True)
        py = tmp / "venv" / "bin" / "python"
        version = subprocess.run([py, "-c", "import sys; print(sys.version.split()[0])"], capture_output=True,
                                 text=True, check=True).stdout.strip()  # fmt: skip
        subprocess.run([py, "-m", "pip", "install", "-q", str(ROOT)], check=True, env=env, capture_output=True)
        print(f"python {version}: venv and pip install . {time.perf_counter() - t0:.0f} s", flush=True)
        for n in (1, 2):
            t0 = time.perf_counter()
            run = subprocess.run([py, "-c", PROBE], capture_output=True, text=True, env=env, cwd=tmp)
            said = [ln for ln in run.stderr.splitlines() if ln.startswith("wheelrail:")]
            fast = [ln for ln in run.stderr.splitlines() if ln.startswith("FAST")]
            probe = fast[0] if fast else "no probe line"
            print(f"  curve #{n}: exit {run.returncode}, {time.perf_counter() - t0:.1f} s; {probe}; stderr: "
                  f"{' | '.join(said) or '(nothing)'}", flush=True)  # fmt: skip
        ok = run.returncode == 0 and fast and fast[0] == "FAST True False"
    print("fast kernels on the second command, numba not loaded:", "yes" if ok else "NO")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
