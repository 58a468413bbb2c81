import re
from pathlib import Path

from wheelrail import citations
from wheelrail.citations import _entries, bibtex, reset, used
from wheelrail.normal import ellipse_contact
from wheelrail.parameters import ParameterSet
from wheelrail.simulation import creep_curve

SRC = Path(citations.__file__).parent


def test_every_cited_key_is_in_the_bibliography():
    keys = set()
    for p in SRC.rglob("*.py"):
        for m in re.finditer(r"\bcite\(([^)]*)\)", p.read_text()):
            keys.update(re.findall(r'"(\w+)"', m.group(1)))
    assert keys
    assert keys <= set(_entries()), keys - set(_entries())


def test_a_run_registers_what_it_uses():
    reset()
    creep_curve("polach", [0.01], 30.0, ellipse_contact(6e-3, 5e-3, 6e4), params="wet")
    assert "Polach2005" in used() and "Kalker1990" in used()
    assert "@article{Polach2005" in bibtex()
    reset()
    creep_curve("fastsim", [0.01], 30.0, ellipse_contact(6e-3, 5e-3, 6e4))
    assert "Kalker1982" in used() and "Polach2005" not in used()


def test_loading_a_set_registers_its_citations():
    reset()
    ps = ParameterSet("wet")
    assert set(ps.data["citations"]) <= set(used())
