"""Every file a run writes names the wheelrail version, the date and the command (with its input files' hashes), and
``wheelrail rerun`` repeats a run from its summary."""

import json
import shutil
from pathlib import Path

import pytest
import xarray as xr

import wheelrail
from wheelrail import provenance
from wheelrail.cli import main

ROOT = Path(__file__).resolve().parents[1]
BRAKING = ["braking", "--duration", "0.5", "--dt", "0.1", "--nx", "20", "--ny", "6"]


def test_a_record_names_version_date_command_and_hashes_of_the_inputs(tmp_path):
    f = tmp_path / "in.toml"
    f.write_text("x = 1\n")
    with provenance.command(["curve", "--params", str(f), "--speed", "36"]):
        rec = provenance.record(parameter_set={"name": "wet"})
    assert rec["version"] == wheelrail.__version__ and rec["created_utc"].endswith("+00:00")
    assert rec["command"] == f"wheelrail curve --params {f} --speed 36" and rec["argv"][0] == "curve"
    import hashlib

    assert rec["inputs"] == [{"path": str(f), "sha256": hashlib.sha256(b"x = 1\n").hexdigest()}]
    # from the API: no command line, the script's name (or the caller's words) in its place
    api = provenance.record(call="BrakingSimulation(...).run()")
    assert api["argv"] is None and api["command"] == "BrakingSimulation(...).run()"
    attrs = provenance.netcdf_attributes(rec, "t")
    assert attrs["Conventions"] == provenance.CF_CONVENTIONS and attrs["history"].endswith(rec["command"])
    assert json.loads(attrs["provenance"]) == rec


def _no_comments(path):
    return [ln for ln in Path(path).read_text().splitlines() if not ln.startswith("#")]


def test_every_file_of_a_braking_run_names_its_version_and_command(tmp_path, capsys):
    out = tmp_path / "run"
    assert main([*BRAKING, "--out", str(out)]) == 0
    command = f"wheelrail {' '.join(BRAKING)} --out {out}"
    summary = json.loads((out / "braking_summary.json").read_text())
    assert summary["provenance"]["command"] == command and summary["provenance"]["version"] == wheelrail.__version__
    assert summary["provenance"]["parameter_set"]["name"] == "wet"
    with xr.open_dataset(out / "braking.nc", engine="scipy") as ds:
        assert ds.attrs["source"] == f"wheelrail {wheelrail.__version__}" and command in ds.attrs["history"]
    for csv in ("braking_timeseries.csv", "braking_table1.csv"):
        head = (out / csv).read_text().splitlines()
        assert f"# command: {command}" in head and head[1].startswith(f"# wheelrail {wheelrail.__version__}")
        assert _no_comments(out / csv)[0].startswith(("time [s]", "point,"))
    assert command in (out / "braking_table1.md").read_text()


def test_a_stop_carries_its_set_up(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("WHEELRAIL_CACHE", str(tmp_path / "maps"))
    argv = ["stop", "--speed", "40", "--model", "polach", "--params", "dry", "--axles", "2", "--out", str(tmp_path)]
    assert main(argv) == 0
    with xr.open_dataset(tmp_path / "stop.nc", engine="scipy") as ds:
        setup = json.loads(ds.attrs["setup"])
        assert ds.attrs["Conventions"].startswith("CF-") and "wheelrail stop" in ds.attrs["history"]
    assert setup["vehicle"]["axles_per_car"] == 2 and setup["scenario"]["initial_speed"] == pytest.approx(40 / 3.6)
    assert setup["controller"]["type"] == "WSPController" and setup["model"]["model"] == "polach"
    summary = json.loads((tmp_path / "stop_summary.json").read_text())
    assert summary["setup"] == setup and summary["provenance"]["argv"] == argv


def test_rerun_repeats_a_run_from_its_summary(tmp_path, capsys):
    params = tmp_path / "my-set.toml"
    shutil.copy(ROOT / "examples" / "my-set.toml", params)
    first = tmp_path / "a"
    assert main([*BRAKING, "--params", str(params), "--out", str(first)]) == 0
    capsys.readouterr()
    second = tmp_path / "b"
    assert main(["rerun", str(first / "braking_summary.json"), "--out", str(second)]) == 0
    a = json.loads((first / "braking_summary.json").read_text())
    b = json.loads((second / "braking_summary.json").read_text())
    assert b["mu_max"] == a["mu_max"] and b["points"] == a["points"]
    assert b["provenance"]["argv"][:-1] == a["provenance"]["argv"][:-1] and b["provenance"]["argv"][-1] == str(second)
    # an input changed since: said, and the run repeated with the file as it is now
    params.write_text(params.read_text().replace("0.9805", "1.1"))
    capsys.readouterr()
    assert main(["rerun", str(first / "braking_summary.json"), "--out", str(tmp_path / "c")]) == 0
    assert f"input {params} has changed since the run" in capsys.readouterr().err


def test_rerun_refuses_what_it_cannot_repeat(tmp_path, capsys):
    plain = tmp_path / "plain.json"
    plain.write_text('{"mu_max": 0.1}')
    assert main(["rerun", str(plain)]) == 2
    assert "holds no provenance record" in capsys.readouterr().err
    api = tmp_path / "api.json"
    api.write_text(json.dumps({"provenance": provenance.record()}))
    assert main(["rerun", str(api)]) == 2
    assert "written from the Python API" in capsys.readouterr().err
