"""Regenerate every figure the README and the docs show (``make figures``), and record the numbers each one prints
in ``docs/img/figures.json``; tests/test_examples.py checks those numbers against what the code gives now, so a
figure that has gone stale (a legend that says 4677 m where the example gives 4706 m) fails the tests until this is
run again.

Run: python docs/make_figures.py   (from the repository's root, with wheelrail installed; a few minutes)
"""

import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
IMG = ROOT / "docs" / "img"


def run(*cmd):
    print("$", " ".join(str(c) for c in cmd), flush=True)
    return subprocess.run([str(c) for c in cmd], check=True, capture_output=True, text=True, cwd=ROOT).stdout


def main() -> int:
    py = sys.executable
    wr = [py, "-m", "wheelrail.cli"]
    manifest = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        run(*wr, "paper", "--out", tmp / "paper")
        for stem in ("fig08_adhesion", "fig09_stress_maps", "fig12_speeds"):
            shutil.copyfile(tmp / "paper" / "figures" / f"{stem}.png", IMG / f"{stem}.png")
            manifest[f"{stem}.png"] = {"command": "wheelrail paper", "numbers": {}}
        run(*wr, "curve", "--model", "ecf", "--params", "wet", "--speed", "300", "--plot", IMG / "curve-wet-300.png")
        manifest["curve-wet-300.png"] = {"command": "wheelrail curve --model ecf --params wet --speed 300 --plot",
                                         "numbers": {}}  # fmt: skip
        run(*wr, "sweep", "examples/sweep.toml", "--out", tmp / "sweep", "--workers", "2", "--plot",
            IMG / "sweep-example.png")  # fmt: skip
        cells = json.loads(run(*wr, "sweep", "--status", tmp / "sweep", "--json"))
        manifest["sweep-example.png"] = {"command": "wheelrail sweep examples/sweep.toml --plot",
                                         "numbers": {"cases": cells["done"]}}  # fmt: skip
        examples = (("controllers.py", "controllers.png"), ("contaminated_patch.py", "contaminated-patch.png"),
                    ("curving.py", "curving.png"))  # fmt: skip
        for script, image in examples:
            run(py, ROOT / "examples" / script, tmp)
            shutil.copyfile(tmp / image, IMG / image)
            shown = tmp / f"{Path(image).stem}.json"  # the numbers the figure prints, where it prints any
            numbers = json.loads(shown.read_text()) if shown.exists() else {}
            manifest[image] = {"command": f"python examples/{script}", "numbers": numbers}
        run(py, "-m", "wheelrail.calibration", "figure", "--out", IMG / "wet-sets.png")
        run(py, "-m", "wheelrail.calibration", "peaks", "--out", IMG / "wet-peaks.png")
        manifest["wet-sets.png"] = {"command": "python -m wheelrail.calibration figure", "numbers": {}}
        manifest["wet-peaks.png"] = {"command": "python -m wheelrail.calibration peaks", "numbers": {}}
    (IMG / "figures.json").write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    print(f"{len(manifest)} figures written to {IMG.relative_to(ROOT)}, their numbers in figures.json")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
