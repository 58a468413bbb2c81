import json

import pytest

from wheelrail.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture(scope="module")
def stops():
    """The acceptance commands of the closed loop at 300 km/h on the wet rail (a shorter map axis for speed)."""
    out = {}
    import io
    from contextlib import redirect_stdout

    for c in ("wsp", "none", "ideal"):
        buf = io.StringIO()
        with redirect_stdout(buf):
            code = main(["stop", "--speed", "300", "--params", "wet", "--axles", "4", "--demand", "1.0",
                         "--controller", c, "--nx", "60", "--ny", "15", "--json"])  # fmt: skip
        assert code == 0
        out[c] = json.loads(buf.getvalue())
    return out


def test_acceptance(stops):
    keys = {"stopping_distance_m", "stopping_time_s", "mean_deceleration_mps2", "adhesion_utilisation",
            "locked_axles", "slide_time_s", "energy_balance_error", "runtime_s"}  # fmt: skip
    for s in stops.values():
        assert keys <= set(s)
        assert len(s["slide_time_s"]) == 4
    assert stops["wsp"]["locked_axles"] == []
    assert len(stops["none"]["locked_axles"]) >= 1
    assert stops["ideal"]["stopping_distance_m"] <= stops["wsp"]["stopping_distance_m"]
    v0 = 300 / 3.6
    for name, s in stops.items():
        # each distance agrees with its mean deceleration v0/t: closely where the deceleration is nearly constant
        # (the controlled stops), loosely for the sliding train, whose deceleration falls with the air drag
        tol = 0.3 if name == "none" else 0.1
        assert s["stopping_distance_m"] == pytest.approx(v0**2 / (2 * s["mean_deceleration_mps2"]), rel=tol)
        assert s["stopping_distance_m"] == pytest.approx(v0**2 / (2 * s["equivalent_deceleration_mps2"]), rel=1e-9)


def test_stop_writes_data_and_figure(capsys, tmp_path):
    argv = ("stop", "--speed", "60", "--demand", "0.5", "--controller", "wsp", "--model", "polach", "--params", "wet")
    code, out, err = run(capsys, *argv, "--out", str(tmp_path), "--plot", str(tmp_path / "stop.png"))
    assert code == 0, err
    assert (tmp_path / "stop.nc").stat().st_size > 0 and (tmp_path / "stop.png").stat().st_size > 20_000
    summary = json.loads((tmp_path / "stop_summary.json").read_text())
    assert summary["controller"] == "WSPController"
    assert "stop from 60 km/h" in out


def test_a_demand_profile_from_a_file(capsys, tmp_path):
    f = tmp_path / "demand.csv"
    f.write_text("time [s],deceleration [m/s^2]\n0,0\n2,0.4\n100,0.4\n")
    code, out, err = run(capsys, "stop", "--speed", "40", "--demand-file", str(f), "--controller", "none",
                         "--model", "polach", "--params", "dry", "--json")  # fmt: skip
    assert code == 0, err
    s = json.loads(out)
    assert s["locked_axles"] == []  # 0.4 m/s^2 on a dry rail is far below the adhesion
    v0 = 40 / 3.6
    assert v0 / s["stopping_time_s"] < 0.4  # the demand ramps up over 2 s (and after the dead time)


def test_wsp_test_json_prints_the_table(capsys, tmp_path):
    """``wheelrail wsp-test --json`` (one speed, the low and sudden-change conditions, coarse grids for speed):
    a row per run with the reference distance at the available adhesion, and an extension that is the ratio of
    the two distances (never negative beyond the reference's tolerance: the reference is the bound)."""
    code, out, err = run(capsys, "wsp-test", "--speeds", "120", "--conditions", "low,sudden-change", "--nx", "40",
                         "--ny", "10", "--json", "--out", str(tmp_path))  # fmt: skip
    assert code == 0, err
    table = json.loads(out)
    assert table["controller"] == "WSPController" and table["spec"]["speeds_kmh"] == [120]
    rows = table["runs"]
    assert [r["condition"] for r in rows] == ["low", "sudden-change"]
    for r in rows:
        assert set(r) == set(table["columns"])
        assert r["speed_kmh"] == 120
        ext = 100 * (r["distance_m"] / r["reference_m"] - 1)
        assert r["extension_pct"] == pytest.approx(ext, abs=0.01)
        assert ext > -1.0
        assert 0 < r["utilisation"] <= 1.0 + 1e-6
    rows = [ln for ln in (tmp_path / "wsp_test.csv").read_text().splitlines() if not ln.startswith("#")]
    assert len(rows) == 3  # the header and two runs, after the provenance comments
    written = json.loads((tmp_path / "wsp_test.json").read_text())
    assert written.pop("provenance")["argv"][0] == "wsp-test" and written == table


def test_wsp_test_runs_a_users_controller(capsys, tmp_path):
    """A controller from a file (always fill: no protection) through the same test: on a low-adhesion rail at
    1 m/s^2 demand its axles lock, and the extension is far beyond the WSP's."""
    f = tmp_path / "mine.py"
    f.write_text(
        "from wheelrail.dynamics import Command\n\n\n"
        "class AlwaysFill:\n"
        "    period = 0.01\n\n"
        "    def __call__(self, m):\n"
        "        return Command(valves=[0] * len(m.wheel_speed))\n"
    )
    argv = ("wsp-test", "--speeds", "120", "--conditions", "low", "--nx", "40", "--ny", "10", "--json")
    code, out, err = run(capsys, *argv, "--controller", f"{f}:AlwaysFill")
    assert code == 0, err
    mine = json.loads(out)
    code, out, err = run(capsys, *argv)
    wsp = json.loads(out)
    assert mine["controller"] == "AlwaysFill" and wsp["controller"] == "WSPController"
    (m,), (w,) = mine["runs"], wsp["runs"]
    assert m["locked_axles"] and not w["locked_axles"]
    assert m["extension_pct"] > w["extension_pct"] + 5


def test_wsp_test_bad_controller_file(capsys, tmp_path):
    code, out, err = run(capsys, "wsp-test", "--controller", str(tmp_path / "missing.py") + ":X")
    assert code != 0 and err.count("\n") == 1 and "missing.py" in err


def test_wsp_test_keeps_the_finished_runs_when_a_controller_fails(capsys, tmp_path):
    # a user's controller that fails on the second run: one readable line, a non-zero exit, and the first run's
    # row already written to --out
    f = tmp_path / "fragile.py"
    f.write_text(
        "from wheelrail.dynamics import Command\n\n\n"
        "class Fragile:\n"
        "    period = 0.01\n\n"
        "    def start(self, context):\n"
        "        self.fast = context.initial_speed > 30.0\n\n"
        "    def __call__(self, m):\n"
        "        if self.fast and m.time > 1.0:\n"
        "            raise RuntimeError('sensor lost')\n"
        "        return Command(valves=[0] * len(m.wheel_speed))\n"
    )
    out = tmp_path / "run"
    code, _, err = run(capsys, "wsp-test", "--speeds", "60,120", "--conditions", "low", "--nx", "40", "--ny", "10",
                       "--controller", f"{f}:Fragile", "--out", str(out))  # fmt: skip
    assert code != 0
    lines = [ln for ln in err.splitlines() if ln.startswith("wheelrail: error")]
    assert len(lines) == 1 and lines[0].startswith("wheelrail: error: controller Fragile failed at t = 1.0"), err
    assert lines[0].endswith(" s: RuntimeError: sensor lost")
    assert "Traceback" not in err
    table = json.loads((out / "wsp_test.json").read_text())
    assert [r["speed_kmh"] for r in table["runs"]] == [60.0]


def test_a_stop_on_a_contaminated_patch_reports_each_axles_adhesion(capsys):
    # the example track: the trailing axles meet the rail the leading ones cleaned
    from pathlib import Path

    track = Path(__file__).resolve().parents[2] / "examples" / "contaminated-patch.toml"
    argv = ("stop", "--speed", "120", "--cars", "2", "--demand", "3.0", "--model", "polach", "--track", str(track))
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    line = next(ln for ln in out.splitlines() if ln.startswith("mean adhesion on the contaminated rail"))
    mu = [float(x) for x in line.split(": ")[1].split(", ")]
    assert len(mu) == 8 and mu[-1] > mu[0] + 0.05
    code, out, err = run(capsys, *argv, "--json")
    assert json.loads(out)["contaminated_adhesion"] == pytest.approx(mu, abs=5e-4)
