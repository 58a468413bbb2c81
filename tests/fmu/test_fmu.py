"""The FMUs (FMI 2.0 co-simulation, pythonfmu) loaded and stepped with fmpy, as a multibody tool would, against the
Python API they wrap: the contact element within 1e-6, the braked wheelset within 0.5 % of the stopping distance
of StopSimulation (docs/fmu.md)."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
pytest.importorskip("pythonfmu")

from wheelrail.cli import main  # noqa: E402
from wheelrail.dynamics import BrakeDemand, StopSimulation  # noqa: E402
from wheelrail.fmu import CONTACT_OUTPUTS, ContactElement, export_fmu  # noqa: E402
from wheelrail.inputs import contact_from_fields, model_from_fields, stop_from_fields  # noqa: E402


def drive(path, plan, tmp_path):
    """What the FMU gives when driven by fmpy in a process of its own (tests/fmu/fmu_driver.py)."""
    plan_file = tmp_path / f"{path.stem}-plan.json"
    plan_file.write_text(json.dumps(plan), encoding="utf-8")
    run = subprocess.run([sys.executable, str(Path(__file__).with_name("fmu_driver.py")), str(path), str(plan_file)],
                         capture_output=True, text=True, timeout=600)  # fmt: skip
    assert run.returncode == 0, run.stderr[-2000:]
    return json.loads(run.stdout)


@pytest.mark.parametrize("fields", [
    {"model": "polach", "params": "dry", "nx": 20, "ny": 6},
    {"model": "ecf", "params": "wet", "nx": 30, "ny": 8},
])  # fmt: skip
def test_the_contact_fmu_gives_the_api_s_forces(fields, tmp_path):
    path = export_fmu("contact", fields, tmp_path / "contact.fmu")
    direct = ContactElement(model_from_fields(fields), contact_from_fields(fields))
    states = [  # vehicle speed, wheel speed, load, lateral creepage, spin, entry temperature
        (30.0, 29.7, 68670.0, 0.0, 0.0, 25.0),
        (83.3, 80.0, 60000.0, 0.002, 0.1, 40.0),  # another load: the normal problem is solved again
        (50.0, 51.0, 68670.0, -0.001, 0.0, 25.0),  # traction: the force changes sign
        (20.0, 0.0, 68670.0, 0.0, 0.0, 25.0),  # a locked wheel slides at the largest creepage
        (20.0, 19.0, 0.0, 0.0, 0.0, 25.0),  # the wheel lifted
    ]
    names = ("vehicle_speed", "wheel_speed", "wheel_load", "lateral_creepage", "spin", "entry_temperature")
    rows = drive(path, {"step": 0.001, "outputs": list(CONTACT_OUTPUTS),
                        "inputs": [dict(zip(names, s)) for s in states]}, tmp_path)  # fmt: skip
    for s, got in zip(states, rows):
        want = direct(*s)
        for k in CONTACT_OUTPUTS:
            assert got[k] == pytest.approx(want[k], rel=1e-6, abs=1e-9), (k, s)
    assert direct(50.0, 51.0, 68670.0)["Fx"] < 0 < direct(30.0, 29.7, 68670.0)["Fx"]
    assert direct(20.0, 0.0, 68670.0)["creepage"] == pytest.approx(0.99)


def _fmu_stop(path, tmp_path, switches, h=0.05):
    rows = drive(path, {"step": h, "outputs": ["distance", "speed", "stopped", "valve_1", "creepage_1"],
                        "demand": switches, "until": "stopped"}, tmp_path)  # fmt: skip
    last = rows[-1]
    assert last["stopped"], "the FMU's vehicle did not stop"
    return last["distance"], last["t"], {r["valve_1"] for r in rows}, last["speed"]


WHEELSET = {"model": "ecf", "params": "wet", "nx": 40, "ny": 10, "speed_kmh": 160, "axles": 1, "controller": "wsp",
            "demand_mps2": 1.2}  # fmt: skip


def test_the_wheelset_fmu_stops_where_the_simulation_stops(tmp_path):
    path = export_fmu("wheelset", WHEELSET, tmp_path / "wheelset.fmu")
    sim = StopSimulation(**stop_from_fields(WHEELSET))
    want = sim.run().summary()
    dist, t, valves, v = _fmu_stop(path, tmp_path, [[0.0, 1.2]])
    assert dist == pytest.approx(want["stopping_distance_m"], rel=5e-3)
    # the FMU sees the stop at the first communication point after it (its time stops at the stop speed)
    assert v == 0.0 and want["stopping_time_s"] - 0.2 <= t <= want["stopping_time_s"] + 0.05 + 1e-9
    assert valves & {1, 2}, "the wet rail at 1.2 m/s² makes the WSP hold or dump"


def test_the_wheelset_fmu_follows_its_demand_input(tmp_path):
    # a demand raised from 0.6 to 1.2 m/s² after 8 s: the input, stepped, against the same demand as a profile
    fields = {**WHEELSET, "model": "polach", "params": "dry", "speed_kmh": 120}
    path = export_fmu("wheelset", fields, tmp_path / "wheelset.fmu")
    kw = stop_from_fields(fields)
    sc = kw["scenario"]
    from dataclasses import replace

    # (zero before the start, as the FMU's step demand: the brake's dead time then delays both alike)
    kw["scenario"] = replace(sc, demand=BrakeDemand(deceleration=1.2, times=(0.0, 1e-9, 8.0, 8.0 + 1e-9),
                                                    decelerations=(0.0, 0.6, 0.6, 1.2)))  # fmt: skip
    want = StopSimulation(**kw).run().summary()
    constant = StopSimulation(**stop_from_fields(fields)).run().summary()
    dist, *_ = _fmu_stop(path, tmp_path, [[0.0, 0.6], [8.0, 1.2]])
    assert dist == pytest.approx(want["stopping_distance_m"], rel=5e-3)
    assert dist > 1.05 * constant["stopping_distance_m"]  # the weaker start is felt


def test_fmu_export_refuses_clearly(tmp_path, capsys):
    code = main(["export", "fmu", "wheelset", "--axles", "1", "--out", str(tmp_path / "w.zip")])
    err = capsys.readouterr().err
    assert code == 2 and ".fmu" in err and len(err.strip().splitlines()) == 1
    with pytest.raises(Exception, match="demand"):
        export_fmu("wheelset", {**WHEELSET, "demand_file": "x.csv"}, tmp_path / "w.fmu")
    with pytest.raises(Exception, match="FMU kind"):
        export_fmu("bogie", {}, tmp_path / "b.fmu")


def test_the_cli_writes_an_fmu_fmpy_can_read(tmp_path, capsys):
    out = tmp_path / "c.fmu"
    code = main(["export", "fmu", "contact", "--model", "polach", "--params", "dry", "--nx", "20", "--ny", "6",
                 "--out", str(out)])  # fmt: skip
    assert code == 0 and "contact FMU" in capsys.readouterr().out
    desc = fmpy.read_model_description(str(out))
    names = {v.name: v.causality for v in desc.modelVariables}
    assert {k for k, c in names.items() if c == "input"} == {
        "vehicle_speed",
        "wheel_speed",
        "wheel_load",
        "lateral_creepage",
        "spin",
        "entry_temperature",
    }
    assert set(CONTACT_OUTPUTS) <= {k for k, c in names.items() if c == "output"}
    assert np.isfinite(len(names))
