"""Adding a normal-contact method takes one file and its registration (tests/normal/toy_method.py): the method is
then chosen by name in ContactSetup, feeds the tangential models and is offered by the CLI (issue 26)."""

import json

import pytest

from wheelrail.normal.contact import NORMAL_METHODS


@pytest.fixture
def toy():
    import toy_method

    toy_method.register()
    yield toy_method
    NORMAL_METHODS.unregister("wide-hertz")


def test_the_toy_method_runs_through_the_setup_a_curve_and_the_cli(toy, capsys):
    from wheelrail.cli import main
    from wheelrail.simulation import ContactSetup, ModelSetup, creep_table

    hertz = ContactSetup(method="hertz").solve()
    wide = ContactSetup(method="wide-hertz").solve()
    assert wide.method == "wide-hertz"
    assert wide.main.p_max == pytest.approx(hertz.main.p_max / toy.SCALE**2, rel=1e-9)
    assert wide.main.load == pytest.approx(hertz.main.load, rel=1e-9)
    # a larger patch is stiffer in creep: the same model gives more force at a small creepage
    model = ModelSetup("fastsim", nx=30, ny=10)
    small = [0.0005]
    assert creep_table(model, small, 30.0, wide)["mu"][0] > creep_table(model, small, 30.0, hertz)["mu"][0]
    assert main(["contact", "--method", "wide-hertz", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["method"] == "wide-hertz"
