"""Adding a tangential model takes one file and its registration (tests/tangential/toy_linear.py): the model then
runs through the API, the braking loop, the CLI and a sweep, with its own parameters (issue 26)."""

import json

import pytest

from wheelrail.tangential.models import TANGENTIAL_MODELS, resolve


@pytest.fixture
def toy():
    import toy_linear

    toy_linear.register()
    yield toy_linear
    TANGENTIAL_MODELS.unregister("linear")


def test_the_registry_entry_loads_the_toy_s_own_parameters(toy):
    assert resolve("linear").parameters == {"mu0": 0.3}
    assert resolve("linear", 0.2).parameters == {"mu0": 0.2}
    from wheelrail.errors import InputError

    with pytest.raises(InputError, match="linear parameters"):
        resolve("linear", "wet")  # another model's set is not silently handed over


def test_the_toy_runs_through_the_api_the_braking_loop_the_cli_and_a_sweep(toy, tmp_path, capsys):
    from wheelrail.cli import main
    from wheelrail.simulation import BrakingScenario, BrakingSimulation, ModelSetup, creep_table
    from wheelrail.studies.runner import run_cases

    t = creep_table(ModelSetup("linear", 0.2, nx=20, ny=6), [0.0005, 0.2], 30.0)
    assert 0 < t["mu"][0] < 0.2 and t["mu"][1] == pytest.approx(0.2)  # linear at first, saturated at mu0
    from wheelrail.simulation.scenario import SineProgramme

    sc = BrakingScenario(programme=SineProgramme(duration=0.5), time_step=0.1)
    run = BrakingSimulation(sc, model=ModelSetup("linear", nx=20, ny=6))
    assert max(run.run().series["mu"]) == pytest.approx(0.3)
    assert main(["curve", "--model", "linear", "--creepage", "1,2", "--nx", "20", "--ny", "6", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["mu"] == pytest.approx([0.3, 0.3])
    (tmp_path / "cases").mkdir()
    fields = {"model": "linear", "duration_s": 0.2, "time_step_s": 0.1, "nx": 20, "ny": 5}
    assert run_cases([(fields, "toy")], str(tmp_path))[0]["status"] == "done"
