"""Adding a controller takes one file and its registration (tests/dynamics/toy_controller.py): it is then chosen by
name in stop_from_fields, a sweep case and ``wheelrail stop --controller`` (issue 26)."""

import json

import pytest

from wheelrail.dynamics.controllers import CONTROLLERS

FIELDS = {
    "speed_kmh": 72.0,
    "model": "polach",
    "params": "wet",
    "nx": 20,
    "ny": 6,
    "axles": 2,
    "demand_mps2": 3.0,
    "radar": True,
}


@pytest.fixture
def toy():
    import toy_controller

    toy_controller.register()
    yield toy_controller
    CONTROLLERS.unregister("threshold")


def test_the_toy_controller_runs_by_name_in_the_api_and_the_cli(toy, capsys):
    from wheelrail.cli import main
    from wheelrail.dynamics import StopSimulation
    from wheelrail.inputs import stop_from_fields

    kw = stop_from_fields({**FIELDS, "controller": "threshold"})
    assert isinstance(kw["controller"], toy.ThresholdController)
    mine = StopSimulation(**kw).run().summary()
    none = StopSimulation(**stop_from_fields({**FIELDS, "controller": "none"})).run().summary()
    assert mine["locked_axles"] == [] and none["locked_axles"]  # it protects the wheels the bare brake locks
    assert main(["stop", "--speed", "72", "--model", "polach", "--params", "wet", "--nx", "20", "--ny", "6",
                 "--axles", "2", "--demand", "3.0", "--radar", "--controller", "threshold", "--json"]) == 0  # fmt: skip
    assert json.loads(capsys.readouterr().out)["stopping_distance_m"] == pytest.approx(mine["stopping_distance_m"])
    from wheelrail.errors import InputError

    with pytest.raises(InputError, match="applies to the wsp controller only"):
        stop_from_fields({**FIELDS, "controller": "threshold", "wsp": "slip_dump=0.1"})
