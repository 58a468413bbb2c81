import json

import pytest

from wheelrail.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_hertz_from_radii_json(capsys):
    code, out, err = run(
        capsys,
        "contact",
        "--method",
        "hertz",
        "--wheel-radius",
        "0.43",
        "--rail-crown-radius",
        "0.30",
        "--load",
        "68.67kN",
        "--json",
    )
    assert code == 0
    s = json.loads(out)
    # spec normal-contact §2.4
    assert s["a_e_m"] == pytest.approx(6.1395e-3, abs=1e-7)
    assert s["b_e_m"] == pytest.approx(4.8302e-3, abs=1e-7)
    assert s["p_max_Pa"] == pytest.approx(1105.6e6, abs=0.1e6)
    assert s["approach_m"] == pytest.approx(82.713e-6, abs=1e-9)


def test_kp_ten_kilonewton_json(capsys, tmp_path):
    png = tmp_path / "c.png"
    code, out, err = run(
        capsys, "contact", "--method", "kp", "--load", "10kN", "--dy", "0", "--json", "--plot", str(png)
    )
    assert code == 0
    s = json.loads(out)
    assert s["n_patches"] == 1
    assert s["load_N"] == pytest.approx(1e4, rel=1e-8)
    assert png.stat().st_size > 10_000


def test_human_summary(capsys):
    code, out, _ = run(capsys, "contact", "--load", "14t-axle")
    assert code == 0
    assert "p_max" in out and "MPa" in out


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["contact", "--load=-3kN"], "load"),
        (["contact", "--load", "0"], "load"),
        (["contact", "--load", "nan"], "load"),
        (["contact", "--wheel", "S1003"], "S1002"),
        (["contact", "--dy", "nan"], "dy"),
        (["contact", "--method", "analyn"], "method"),
        (["contact", "--gauge", "-5"], "gauge"),
        (["contact", "--plot", "/nonexistent/dir/x.png"], "does not exist"),
    ],
)
def test_bad_input_gives_one_line(capsys, argv, needle):
    with pytest.raises(SystemExit) if argv[1] == "--method" or argv[1:2] == ["--dy"] else _nullcontext():
        code = main(argv)
        assert code != 0
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert needle in lines[0]
    assert "Traceback" not in err


class _nullcontext:
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def test_malformed_profile_file(capsys, tmp_path):
    f = tmp_path / "w.txt"
    f.write_text("0 0\nfoo bar\n")
    code = main(["contact", "--rail", str(f)])
    err = capsys.readouterr().err
    assert code == 2
    assert "w.txt:2" in err and len(err.strip().splitlines()) == 1


def test_curve_json_has_the_documented_arrays(capsys, tmp_path):
    csvf, png = tmp_path / "c.csv", tmp_path / "c.png"
    code, out, err = run(
        capsys,
        "curve",
        "--model",
        "ecf",
        "--params",
        "wet",
        "--speed",
        "300",
        "--creepage",
        "0:8:0.5",
        "--json",
        "--out",
        str(csvf),
        "--plot",
        str(png),
    )
    assert code == 0
    d = json.loads(out)
    for key in ("creepage", "mu", "Fx_N", "T_max_C", "tau_max_MPa", "converged"):
        assert len(d[key]) == 17
    assert d["creepage"][-1] == pytest.approx(8.0)
    assert max(d["mu"]) == pytest.approx(0.07, abs=0.005)  # the second peak of the wet set
    assert csvf.read_text().splitlines()[0].startswith("creepage_pct,mu,Fx_N,T_max_C")
    assert png.stat().st_size > 10_000


def test_curve_fastsim_on_explicit_ellipse(capsys):
    code, out, _ = run(
        capsys,
        "curve",
        "--model",
        "fastsim",
        "--semi-axes",
        "6.304,12.607",
        "--mu",
        "0.33",
        "--creepage",
        "5",
        "--json",
    )
    assert code == 0
    assert json.loads(out)["mu"][0] == pytest.approx(0.33, rel=1e-9)  # full sliding at 5 %


def test_curve_nonconvergence_is_reported(capsys):
    code, out, err = run(capsys, "curve", "--creepage", "10", "--max-iterations", "1", "--json")
    assert code == 0
    assert json.loads(out)["converged"] == [False]
    assert "did not converge" in err


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["curve", "--creepage", "0:100:10"], "creepage"),
        (["curve", "--creepage=-1"], "creepage"),
        (["curve", "--params", "damp"], "parameter set"),
        (["curve", "--speed=-300"], "speed"),
        (["curve", "--semi-axes", "6"], "semi-axes"),
    ],
)
def test_curve_bad_input(capsys, argv, needle):
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and needle in err and "Traceback" not in err


def test_braking_cli_writes_everything(capsys, tmp_path):
    out = tmp_path / "run"
    code, o, err = run(
        capsys,
        "braking",
        "--speed",
        "300",
        "--max-creepage",
        "6",
        "--duration",
        "2",
        "--dt",
        "0.05",
        "--nx",
        "40",
        "--ny",
        "10",
        "--out",
        str(out),
        "--json",
    )
    assert code == 0
    s = json.loads(o)
    assert set(s["points"]) >= {"A", "D"}
    for k in ("t_s", "creepage", "mu", "T_max_C", "tau_max_MPa", "stable"):
        assert k in s["points"]["A"]
    assert "runtime_s" in s and s["converged_fraction"] == 1.0
    for f in (
        "braking.nc",
        "braking_timeseries.csv",
        "summary.json",
        "fig08_adhesion.png",
        "fig08_adhesion.pdf",
        "fig09_stress_maps.png",
        "fig10_temperature_maps.png",
        "fig07_speed.png",
    ):
        assert (out / f).stat().st_size > 0


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["braking", "--deceleration", "9"], "stops the train"),
        (["braking", "--max-creepage", "120"], "max-creepage"),
        (["braking", "--programme", "zigzag"], "programme"),
        (["braking", "--params", "damp"], "parameter set"),
        (["braking", "--load", "0"], "load"),
        (["braking", "--out", "/proc/forbidden/x"], "output directory"),
    ],
)
def test_braking_bad_input(capsys, argv, needle):
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and needle in err and "Traceback" not in err


def test_paper_cli_subset(capsys, tmp_path):
    code, o, err = run(capsys, "paper", "--out", str(tmp_path), "--cases", "fig8,fig11")
    assert code == 0
    rep = (tmp_path / "report.md").read_text()
    assert "Table 1" in rep and "| B | T_max_C | 104.3 |" in rep and "typo" in rep
    assert (tmp_path / "report.html").read_text().startswith("<!DOCTYPE html>")
    for f in ("fig07_speed", "fig08_adhesion", "fig09_stress_maps", "fig10_temperature_maps", "fig11_isothermal"):
        assert (tmp_path / "figures" / f"{f}.png").exists() and (tmp_path / "figures" / f"{f}.pdf").exists()
    assert (tmp_path / "table1.csv").read_text().startswith("point,t_s,creepage_pct")
