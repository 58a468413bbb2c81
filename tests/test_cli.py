import json
import math

import pytest

import wheelrail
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
    # the worked Hertz case of docs/model.md §2.3 (computed by Eqs. 2.1-2.3)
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
    assert s["vertical_load_N"] == pytest.approx(1e4, rel=1e-8)  # the load given is the vertical wheel load
    assert s["normal_load_N"] == pytest.approx(1e4 / math.cos(s["contact_angle_rad"]), rel=1e-8)
    assert png.stat().st_size > 10_000


def test_human_summary(capsys):
    code, out, _ = run(capsys, "contact", "--load", "14t-axle")
    assert code == 0
    assert "p_max" in out and "MPa" in out


def test_parser_errors_are_one_line(capsys):
    # argparse's own refusals (unknown choice, not a number) also give one line and status 2
    for argv in (["contact", "--method", "analyn"], ["contact", "--dy", "nan"], ["curve", "--model", "guess"]):
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 2
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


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
    for key in ("creepage_pct", "mu", "Fx_N", "Fy_N", "Mz_Nm", "T_max_C", "tau_max_MPa", "converged"):
        assert len(d[key]) == 17
    assert d["creepage_pct"][-1] == pytest.approx(8.0)
    assert max(d["mu"]) == pytest.approx(0.07, abs=0.005)  # the second peak of the wet set
    lines = csvf.read_text().splitlines()
    assert lines[1].startswith("# wheelrail ") and lines[2].startswith("# command: wheelrail curve")
    assert [ln for ln in lines if not ln.startswith("#")][0].startswith("creepage [%],mu [1],Fx [N],Fy [N],Mz [N m]")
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
    d = json.loads(out)
    # full sliding at 5 %: mu0 times the parabolic bound's load over the grid's (equal to the grid's accuracy)
    assert d["mu"][0] == pytest.approx(0.33, rel=2e-3)
    assert d["T_max_C"] == [None] and d["converged"] == [True]  # FASTSIM has no temperature: null, not NaN


def test_curve_nonconvergence_is_reported(capsys):
    code, out, err = run(capsys, "curve", "--creepage", "10", "--max-iterations", "1", "--json")
    assert code == 0
    assert json.loads(out)["converged"] == [False]
    assert "did not converge" in err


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
        "--dy",
        "0.5",
        "--gauge",
        "1435",
        "--out",
        str(out),
        "--figures",
        "png,pdf",
        "--json",
    )
    assert code == 0
    s = json.loads(o)
    assert set(s["points"]) >= {"A", "D"}
    assert set(s["points"]["A"]) == {"time_s", "creepage_pct", "mu", "T_max_C", "tau_max_MPa", "stable"}
    assert s["points"]["D"]["creepage_pct"] == pytest.approx(6.0)
    assert s["setup"]["contact"]["dy_m"] == pytest.approx(0.5e-3)  # the geometry options reach the contact
    assert "runtime_s" in s and s["converged_fraction"] == 1.0
    for f in (
        "braking.nc",
        "braking_timeseries.csv",
        "braking_summary.json",
        "fig08_adhesion.png",
        "fig08_adhesion.pdf",
        "fig09_stress_maps.png",
        "fig10_temperature_maps.png",
        "fig07_speed.png",
    ):
        assert (out / f).stat().st_size > 0


def test_braking_cli_writes_figures_only_on_request(capsys, tmp_path):
    out = tmp_path / "run"
    argv = ["braking", "--max-creepage", "4", "--duration", "1", "--dt", "0.1", "--nx", "30", "--ny", "8"]
    code, o, err = run(capsys, *argv, "--out", str(out))
    assert code == 0
    assert (out / "braking.nc").exists() and not list(out.glob("*.png"))


def test_paper_cli_subset(capsys, tmp_path):
    code, o, err = run(capsys, "paper", "--out", str(tmp_path), "--cases", "fig8,fig11,fig8_exact")
    assert code == 0
    rep = (tmp_path / "report.md").read_text()
    assert "Table 1" in rep and "| B | T_max_C | 104.3 |" in rep
    exact = json.loads((tmp_path / "data" / "fig8_exact_summary.json").read_text())
    p_exact = exact["setup"]["contact"]["method"]
    assert p_exact == "exact" and "## The paper's case on the exact normal pressure" in rep
    import xarray as xr

    ds = xr.open_dataset(tmp_path / "data" / "fig8.nc", engine="scipy")
    assert float(ds.mu.max()) == pytest.approx(
        json.loads((tmp_path / "summary.json").read_text())["cases"]["fig8"]["mu_max"]
    )
    ds.close()
    page = (tmp_path / "report.html").read_text()
    assert page.startswith("<!DOCTYPE html>")
    # the page (Python-Markdown in the jinja2 template) holds every figure and table of the Markdown report
    md_tables = sum(
        1 for a, b in zip(rep.splitlines(), rep.splitlines()[1:]) if a.startswith("|") and b.startswith("|-")
    )
    assert page.count("<img ") == rep.count("![") and page.count("<table>") == md_tables > 0
    assert f"wheelrail {wheelrail.__version__}" in page
    for f in ("fig07_speed", "fig08_adhesion", "fig09_stress_maps", "fig10_temperature_maps", "fig11_isothermal"):
        assert (tmp_path / "figures" / f"{f}.png").exists() and (tmp_path / "figures" / f"{f}.pdf").exists()
    table = [ln for ln in (tmp_path / "table1.csv").read_text().splitlines() if not ln.startswith("#")]
    assert table[0].startswith("point,time [s],creepage [%]")
    # every file names its version and command (the provenance): CSV comments, the report, JSON, netCDF
    head = (tmp_path / "table1.csv").read_text().splitlines()[:3]
    assert head[1].startswith(f"# wheelrail {wheelrail.__version__}") and head[2].startswith(
        "# command: wheelrail paper"
    )
    assert "## Provenance" in rep and "Command: `wheelrail paper" in rep
    prov = json.loads((tmp_path / "summary.json").read_text())["provenance"]
    assert prov["version"] == wheelrail.__version__ and prov["argv"][0] == "paper"
    ds = xr.open_dataset(tmp_path / "data" / "fig8.nc", engine="scipy")
    assert ds.attrs["Conventions"].startswith("CF-") and ds.attrs["source"] == f"wheelrail {wheelrail.__version__}"
    assert "wheelrail paper" in ds.attrs["history"]
    ds.close()


def test_report_explanations_are_computed():
    # the report's explanations state numbers the code computes on the run's own patch (never typed-in text)
    import wheelrail as wr
    from wheelrail.paper.compare import point_bound
    from wheelrail.paper.report import explanations
    from wheelrail.simulation import BrakingScenario, SineProgramme

    r = wr.BrakingSimulation(BrakingScenario(programme=SineProgramme(0.06, 2.0), time_step=0.02)).run()
    why = explanations(r)
    grid = r.contact.solve().main.grid(r.model.nx, r.model.ny)
    bound = point_bound(r, grid, "B")
    assert f"{bound:.1f} °C" in why[("B", "T_max_C")]
    # full sliding turns all of the frictional power F w into heat; the layer turns at most that into heat
    i = r.points["B"]
    s = r.series
    assert s["dissipated_power"][i] <= s["Fx"][i] * (s["vehicle_speed"][i] - s["wheel_speed"][i]) * (1 + 1e-9)


# ------------------------------------------------------------------ warnings and faults are one line each (issue 11)
def test_a_flange_tip_contact_exits_0_with_one_warning_line_and_a_json_field(capsys):
    assert main(["contact", "--dy", "50", "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["contact_region"] == "flange tip"
    lines = [ln for ln in captured.err.splitlines() if ln.strip()]
    # one line for the flange tip (its tiny patch is also beyond the steel's elastic limit: a second line)
    assert all(ln.startswith("wheelrail: warning:") for ln in lines) and "flange tip" in lines[0]
    assert len(lines) == 1 + ("shakedown limit" in captured.err)


def test_the_contact_says_which_cant_it_applied(capsys):
    assert main(["contact", "--rail", "UIC60-true"]) == 0
    assert "rail cant applied   1:40 (the default" in capsys.readouterr().out
    assert main(["contact"]) == 0
    assert "rail cant applied   0 (the rail profile is stored canted, says the file)" in capsys.readouterr().out


def test_a_metre_profile_runs_with_a_one_line_notice(tmp_path, capsys):
    from wheelrail.profiles import load_profile

    w = load_profile("S1002")
    f = tmp_path / "w_m.txt"
    f.write_text("\n".join(f"{a:.9f} {b:.9f}" for a, b in zip(w.y, w.z)))
    assert main(["contact", "--wheel", str(f), "--flange-back-pos", "-70", "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["p_max_Pa"] == pytest.approx(main_p_max(), rel=1e-4)  # points rounded to 1 nm
    assert [ln for ln in captured.err.splitlines() if ln.strip()] == [
        f"wheelrail: warning: {f}: the points span 0.1296 file units, so they are read as m, not mm"
    ]


def main_p_max():
    from wheelrail.normal import solve_contact

    return solve_contact(68670.0).p_max


def test_a_full_disk_on_stdout_is_one_line_not_a_traceback():
    import subprocess
    import sys

    code = "import sys; from wheelrail.cli import main; sys.exit(main(['contact', '--json']))"
    with open("/dev/full", "w") as full:
        r = subprocess.run([sys.executable, "-c", code], stdout=full, stderr=subprocess.PIPE, text=True, timeout=120)
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == ["wheelrail: error: cannot read or write: No space left on device"]


def test_curve_over_several_speeds_shows_the_falling_wet_peak(capsys, tmp_path):
    # the mixed-lubrication wet contact: one line per speed, the wet peak falling (docs/model.md §5.5)
    out = tmp_path / "peaks.csv"
    code = main(["curve", "--model", "mixed", "--speed", "50,100,200,300", "--creepage", "0:10:0.5", "--nx", "50",
                 "--ny", "13", "--out", str(out)])  # fmt: skip
    assert code == 0
    lines = [ln for ln in capsys.readouterr().out.splitlines() if "creep curve" in ln]
    assert [ln.split(" km/h")[0].split(", ")[-1] for ln in lines] == ["50", "100", "200", "300"]
    peaks = [float(ln.split("max mu ")[1].split()[0]) for ln in lines]
    assert all(b < a for a, b in zip(peaks, peaks[1:]))
    rows = [ln for ln in out.read_text().splitlines() if not ln.startswith("#")]
    assert rows[0].startswith("vehicle_speed [km/h],entry_temperature [degC],creepage [%]")
    assert len(rows) == 1 + 4 * 21


def test_curve_speed_lists_are_checked(capsys):
    with pytest.raises(SystemExit) as e:
        main(["curve", "--speed", "50,fast"])
    assert e.value.code == 2 and "not a number or a comma list" in capsys.readouterr().err
    assert main(["curve", "--speed", "50,100", "--yaw", "4"]) == 2
    assert "give one --speed" in capsys.readouterr().err
