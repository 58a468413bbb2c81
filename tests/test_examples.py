"""The example scripts run (runnable documentation) and print what they promise."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.mark.parametrize(
    "script,needle,image",
    [
        ("contact_kp.py", "kpec", "contact_kp.png"),
        ("creep_curves.py", "max mu", "creep_curves.png"),
        ("braking_fig8.py", "| E |", "fig08_adhesion.png"),
        ("controllers.py", "reference WSP", "controllers.png"),
        ("contact_exact.py", "| exact |", "contact_exact.png"),
        ("calibration.py", "| mu0 | 0.36 |", "calibration.png"),
        ("curving.py", "| ecf |", "curving.png"),
        ("contaminated_patch.py", "| 8 |", "contaminated-patch.png"),
    ],
)
def test_example_runs(tmp_path, _map_cache, script, needle, image):
    # the session's map cache (tests/conftest.py): the controllers example reads the map the closed-loop tests built
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(EXAMPLES.parent / "src"))
    r = subprocess.run(
        [sys.executable, str(EXAMPLES / script), str(tmp_path)], capture_output=True, text=True, env=env, timeout=300
    )
    assert r.returncode == 0, r.stderr
    assert needle in r.stdout
    assert (tmp_path / image).stat().st_size > 10_000
    # the figure in docs/img shows the numbers the code gives now (else: make figures)
    shown = json.loads((EXAMPLES.parent / "docs" / "img" / "figures.json").read_text(encoding="utf-8"))
    if image in shown and shown[image]["numbers"]:
        now = json.loads((tmp_path / f"{Path(image).stem}.json").read_text(encoding="utf-8"))
        assert now == shown[image]["numbers"], f"docs/img/{image} is stale: run make figures"
