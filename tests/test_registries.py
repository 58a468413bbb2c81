"""Issue 26: every entry of every registry runs through the API, the CLI and a sweep (where a sweep field chooses
it; a heat-partition rule and a FASTSIM bound are chosen by a parameter file's options or a CLI option)."""

import json

import numpy as np
import pytest

from wheelrail.cli import main
from wheelrail.dynamics.controllers import CONTROLLERS
from wheelrail.normal import NORMAL_METHODS
from wheelrail.simulation import BrakingScenario, BrakingSimulation, ContactSetup, ModelSetup, creep_curve
from wheelrail.simulation.scenario import PROGRAMMES, programme_from_name
from wheelrail.studies import sweep
from wheelrail.tangential.fastsim import FASTSIM_BOUNDS
from wheelrail.tangential.models import TANGENTIAL_MODELS
from wheelrail.thermal import HEAT_PARTITIONS

ELLIPSE = ContactSetup(semi_axes=(6.304e-3, 12.607e-3), wheel_load=106.7e3)
SHORT = {"duration_s": 0.2, "time_step_s": 0.1, "nx": 10, "ny": 4}


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def _swept(tmp_path, base, kind="braking"):
    spec = {"base": base, "vary": {"speed_kmh": [100.0]}, **({"kind": kind} if kind != "braking" else {})}
    ds = sweep(spec, tmp_path / "s", workers=0)
    assert ds.sizes["case"] == 1
    return ds


@pytest.mark.parametrize("name", TANGENTIAL_MODELS.names())
def test_every_tangential_model(name, tmp_path, capsys):
    mu = creep_curve(ModelSetup(name, nx=20, ny=5), [0.01], 10.0, ELLIPSE).mu.values
    assert 0 < mu[0] < 1
    out = _json(capsys, ["curve", "--model", name, "--creepage", "1", "--speed", "36", "--nx", "20", "--ny", "5",
                         "--json"])  # fmt: skip
    assert out["model"] == name and 0 < out["mu"][0] < 1
    ds = _swept(tmp_path, {**SHORT, "model": name})
    assert np.all(np.isfinite(ds["mu_max"].values)) and float(ds["mu_max"][0]) > 0


@pytest.mark.parametrize("name", NORMAL_METHODS.names())
def test_every_normal_method(name, tmp_path, capsys):
    nc = ContactSetup(method=name).solve()
    assert nc.load > 0 and nc.p_max > 0
    out = _json(capsys, ["contact", "--method", name, "--json"])
    assert out["method"] == name and out["p_max_Pa"] == pytest.approx(nc.p_max, rel=1e-9)
    ds = _swept(tmp_path, {**SHORT, "model": "polach", "params": "dry", "method": name})
    assert float(ds["mu_max"][0]) > 0


@pytest.mark.parametrize("name", CONTROLLERS.names())
def test_every_controller(name, tmp_path, capsys):
    from wheelrail.dynamics import StopScenario, StopSimulation

    sim = StopSimulation(scenario=StopScenario(initial_speed=8.0), controller=CONTROLLERS[name].function(),
                         model=ModelSetup("polach", "dry", nx=20, ny=5))  # fmt: skip
    assert sim.run().summary()["stopping_distance_m"] > 0
    out = _json(capsys, ["stop", "--model", "polach", "--params", "dry", "--speed", "30", "--nx", "20", "--ny", "5",
                         "--controller", name, "--json"])  # fmt: skip
    assert out["stopping_distance_m"] > 0
    ds = _swept(tmp_path, {"model": "polach", "params": "dry", "nx": 20, "ny": 5, "controller": name}, "stop")
    assert float(ds["stopping_distance_m"][0]) > 0


@pytest.mark.parametrize("name", PROGRAMMES.names())
def test_every_programme(name, tmp_path, capsys):
    sc = BrakingScenario(programme=programme_from_name(name, 0.05, 10.0), time_step=2.5)
    res = BrakingSimulation(sc, model=ModelSetup("polach", "dry", nx=10, ny=4)).run()
    assert res.times.size == 5
    out = _json(capsys, ["braking", "--model", "polach", "--params", "dry", "--programme", name, "--duration", "10",
                         "--dt", "2.5", "--nx", "10", "--ny", "4", "--json"])  # fmt: skip
    assert out["mu_max"] > 0
    ten = {**SHORT, "duration_s": 10.0, "time_step_s": 2.5}
    ds = _swept(tmp_path, {**ten, "model": "polach", "params": "dry", "programme": name})
    assert float(ds["mu_max"][0]) > 0


@pytest.mark.parametrize("name", HEAT_PARTITIONS.names())
def test_every_heat_partition(name, tmp_path, capsys):
    """Chosen by the ECF options: in the API, and through a parameter file for the CLI and a sweep."""
    hot = creep_curve(ModelSetup("ecf", "wet", {"heat_partition": name}, nx=20, ny=5), [0.05], 30.0, ELLIPSE)
    assert np.isfinite(hot.T_max.values[0]) and hot.T_max.values[0] > 25.0
    f = tmp_path / "part.toml"
    f.write_text(f'extends = "wet"\n[options]\nheat_partition = "{name}"\n')
    out = _json(capsys, ["curve", "--params", str(f), "--creepage", "5", "--speed", "108", "--nx", "20", "--ny", "5",
                         "--json"])  # fmt: skip
    assert out["T_max_C"][0] > 25.0
    ds = _swept(tmp_path, {**SHORT, "params": str(f)})
    assert float(ds["T_max_C"][0]) > 25.0


@pytest.mark.parametrize("name", FASTSIM_BOUNDS.names())
def test_every_fastsim_bound(name, capsys):
    """Chosen by FASTSIM's options (API) and ``--bound`` (CLI); no sweep field chooses it."""
    mu = creep_curve(ModelSetup("fastsim", options={"bound": name}, nx=20, ny=5), [0.2], 10.0, ELLIPSE).mu.values
    assert mu[0] == pytest.approx(0.3, rel=0.02)  # full sliding reaches the friction coefficient either way
    out = _json(capsys, ["curve", "--model", "fastsim", "--bound", name, "--creepage", "20", "--speed", "36", "--nx",
                         "20", "--ny", "5", "--json"])  # fmt: skip
    assert out["mu"][0] == pytest.approx(0.3, rel=0.02)
