"""The API reference builds (docs/api/build.py: Sphinx with numpydoc, every warning an error), with a page for every
public module."""

import importlib.util
from pathlib import Path

import pytest

pytest.importorskip("sphinx")
pytest.importorskip("numpydoc")

BUILD = Path(__file__).resolve().parents[1] / "docs" / "api" / "build.py"


def test_the_api_reference_builds_without_warnings(tmp_path):
    spec = importlib.util.spec_from_file_location("wheelrail_api_build", BUILD)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    run = mod.build(tmp_path)
    assert run.returncode == 0, run.stderr[-3000:]
    pages = {p.stem for p in (tmp_path / "api").glob("*.html")}
    assert set(mod.public_modules()) <= pages
    polach = (tmp_path / "api" / "wheelrail.tangential.polach.html").read_text(encoding="utf-8")
    assert "polach_parameters" in polach and "Parameters" in polach
