"""Bad-input class 7: a fuzz pass per command (tests/fuzz_driver.py mutates each command's valid seed lines from
tests/fuzz_seeds.py, seeded, and runs every mutant in a child process per command): no traceback, no hang, exit
status 0 or 2, and a refusal is one readable line."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).parent
COMMANDS = ["contact", "curve", "braking", "stop", "wsp-test", "calibrate", "sweep", "export", "profiles", "paper",
            "rerun"]  # fmt: skip
#: mutants per command (WHEELRAIL_FUZZ in the environment multiplies them, for a longer pass by hand)
MUTANTS = 60 * int(os.environ.get("WHEELRAIL_FUZZ", "1"))
#: the mutation seed (WHEELRAIL_FUZZ_SEED: another sequence of mutants)
SEED = os.environ.get("WHEELRAIL_FUZZ_SEED", "20261224")


@pytest.mark.parametrize("command", COMMANDS)
def test_fuzz_pass(command, tmp_path):
    env = {**os.environ, "WHEELRAIL_CACHE": str(tmp_path / "cache"), "MPLBACKEND": "Agg"}
    run = subprocess.run([sys.executable, str(HERE / "fuzz_driver.py"), command, str(MUTANTS), SEED,
                          str(tmp_path)], capture_output=True, text=True, env=env, timeout=900)  # fmt: skip
    records = [json.loads(ln) for ln in run.stdout.splitlines() if ln.startswith("{")]
    started = [r["start"] for r in records if "start" in r]
    done = [r for r in records if "argv" in r]
    assert run.returncode == 0, f"driver died after {started[-1] if started else None}: {run.stderr[-3000:]}"
    assert len(done) == len(started) == MUTANTS
    bad = []
    for r in done:
        if r.get("hang"):
            bad.append(f"hang (> 120 s): {r['argv']}")
        elif "traceback" in r:
            bad.append(f"traceback: {r['argv']}\n{r['traceback']}")
        elif r["code"] not in (0, 2, None):
            bad.append(f"exit {r['code']}: {r['argv']}: {r['last']}")
        elif r["code"] == 2 and not r["last"].startswith(("wheelrail: error:", "wheelrail ")):
            bad.append(f"refused without a wheelrail line: {r['argv']}: {r['stderr'][-500:]}")
        elif "Traceback" in r["stderr"]:
            bad.append(f"traceback on stderr: {r['argv']}: {r['stderr'][-800:]}")
    assert not bad, "\n".join(bad)
    # the pass reaches past the option parser: some mutants are refused by wheelrail's own checks, some run
    assert sum(r.get("code") == 0 for r in done) >= 1 or command == "paper"
    assert sum(r.get("code") == 2 and "see 'wheelrail" not in r["last"] for r in done) >= 1 or command == "profiles"
