"""Build wheelrail's API reference (``make api``): one page per public module, every warning an error.

Run: python docs/api/build.py [OUTDIR]   (default docs/api/_build; needs sphinx and numpydoc, the test extras)
"""

import pkgutil
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent


def public_modules() -> list[str]:
    """Every module of the package but the private ones (a leading underscore), the CLI (documented by its
    --help) and the FMU slaves (they need pythonfmu)."""
    import wheelrail

    names = []
    for m in pkgutil.walk_packages(wheelrail.__path__, "wheelrail."):
        parts = m.name.split(".")[1:]
        if any(p.startswith("_") for p in parts) or parts[0] == "cli":
            continue
        names.append(m.name)
    return sorted(names)


def build(out: Path) -> subprocess.CompletedProcess:
    with tempfile.TemporaryDirectory(prefix="wheelrail-api-") as tmp:
        src = Path(tmp)
        shutil.copyfile(HERE / "conf.py", src / "conf.py")
        (src / "api").mkdir()
        mods = public_modules()
        for m in mods:
            (src / "api" / f"{m}.rst").write_text(f"{m}\n{'=' * len(m)}\n\n.. automodule:: {m}\n")
        lines = ["wheelrail API reference", "=======================", "", ".. toctree::", "   :maxdepth: 1", ""]
        (src / "index.rst").write_text("\n".join(lines + [f"   api/{m}" for m in mods]) + "\n")
        return subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html", str(src),
                               str(out)], capture_output=True, text=True)  # fmt: skip


if __name__ == "__main__":
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "_build"
    run = build(out)
    sys.stderr.write(run.stderr)
    print(f"API reference: {out / 'index.html'}" if run.returncode == 0 else "API reference: warnings (above)")
    raise SystemExit(run.returncode)
