"""Calibration to measured creep curves (issue 12): synthetic recovery for every model, honest uncertainty,
data it cannot use refused, and a written set that ``--params`` reproduces."""

import json
import math
import re

import numpy as np
import pytest

from wheelrail.calibration import Measurements, calibrate
from wheelrail.cli import main
from wheelrail.errors import InputError
from wheelrail.parameters import ParameterSet
from wheelrail.parameters.laws import ThirdBodyLaw
from wheelrail.simulation import ContactSetup, ModelSetup, creep_curve

#: the Hertz ellipse and load of Polach's locomotive example used by the acceptance command (a = 6.304 mm,
#: b = 12.607 mm, 106.7 kN); 36 km/h
CONTACT = ContactSetup(semi_axes=(6.304e-3, 12.607e-3), wheel_load=106.7e3)
SPEED = 10.0
XI = np.linspace(0.002, 0.12, 25)


def _synthetic(model, params, xi=XI, speed=SPEED, nx=100, ny=25, options=None):
    return creep_curve(ModelSetup(model, params=params, options=options, nx=nx, ny=ny), xi, speed, CONTACT).mu.values


@pytest.mark.parametrize(
    "model,true,nx,ny",
    [
        ("polach", {"mu0": 0.36, "A": 0.38, "B": 0.7, "kA": 0.8, "kS": 0.4}, 100, 25),
        ("fastsim", {"mu0": 0.3, "A": 0.4, "B": 0.5}, 40, 20),
    ],
)
def test_known_parameters_are_recovered_from_exact_synthetic_curves(model, true, nx, ny):
    mu = _synthetic(model, true, nx=nx, ny=ny)
    r = calibrate(model, Measurements.from_arrays(XI, mu, speed=SPEED), CONTACT, starts=2, nx=nx, ny=ny)
    assert r.converged and r.rms < 1e-8
    for k, v in true.items():
        assert r.parameters[k] == pytest.approx(v, rel=1e-5, abs=1e-7), k


def test_ecf_coefficients_are_recovered():
    ps = ParameterSet("wet")
    c = dict(ps.coefficients, a1_dry=0.15, theta_wet=25.0)
    xi = np.linspace(0.002, 0.10, 20)
    mu = _synthetic("ecf", ThirdBodyLaw("transition", c), xi=xi, speed=30.0, nx=40, ny=10, options=ps.options)
    r = calibrate("ecf", Measurements.from_arrays(xi, mu, speed=30.0), CONTACT, fit=("a1_dry", "theta_wet"),
                  starts=1, nx=40, ny=10)  # fmt: skip
    assert r.parameters["a1_dry"] == pytest.approx(0.15, rel=1e-5)
    assert r.parameters["theta_wet"] == pytest.approx(25.0, rel=1e-5)
    assert r.parameters["T_transition"] == ps.coefficients["T_transition"]  # not fitted: kept


def test_noisy_data_give_the_truth_inside_the_confidence_interval():
    true = {"mu0": 0.36, "kA": 0.8, "kS": 0.4}
    fixed = {"A": 0.38, "B": 0.7}
    mu = _synthetic("polach", {**true, **fixed})
    rng = np.random.default_rng(5)
    noisy = mu + rng.normal(0.0, 0.004, mu.size)
    r = calibrate("polach", Measurements.from_arrays(XI, noisy, speed=SPEED), CONTACT, fixed=fixed, starts=2)
    ci = r.summary()["ci95"]
    for k, v in true.items():
        assert abs(r.parameters[k] - v) < ci[k] * 1.5, (k, r.parameters[k], ci[k])
    assert r.rms == pytest.approx(0.004, rel=0.35)  # the residual is the noise
    assert abs(r.bias) < 0.002


def test_a_parameter_the_data_cannot_fix_is_named():
    # points only in the linear part: the falling friction (A, B) is not determined
    xi = np.linspace(0.0005, 0.004, 10)
    mu = _synthetic("polach", {"mu0": 0.36, "A": 0.38, "B": 0.7, "kA": 0.8, "kS": 0.4}, xi=xi)
    r = calibrate("polach", Measurements.from_arrays(xi, mu, speed=SPEED), CONTACT, starts=1)
    text = " ".join(r.warnings)
    assert "B" in text and ("not determined" in text or "correlated" in text or "bound" in text)


def test_several_curves_are_fitted_together_and_reported_apart():
    true = {"mu0": 0.36, "A": 0.38, "B": 0.7, "kA": 0.8, "kS": 0.4}
    speeds = (10.0, 30.0)
    xi = np.concatenate([XI, XI])
    mu = np.concatenate([_synthetic("polach", true, speed=s) for s in speeds])
    v = np.repeat(speeds, XI.size)
    r = calibrate("polach", Measurements.from_arrays(xi, mu, speed=v), CONTACT, starts=1)
    assert [c["speed_kmh"] for c in r.per_curve] == pytest.approx([36.0, 108.0])
    assert r.parameters["B"] == pytest.approx(0.7, rel=1e-4)


@pytest.mark.parametrize(
    "text,needle",
    [
        ("creepage [%],mu [-]\n150,0.1\n2,0.2\n3,0.2\n", "= 150 % is outside (-100, 100) %"),
        ("creepage [%],mu [-]\n1,0.1\n", "at least two points"),
        ("creepage [%],mu [-]\n1,nan\n2,0.2\n3,0.2\n", "not finite"),
        ("creepage [%],speed [km/h]\n1,30\n2,30\n", "no column named 'mu'"),
        ("creepage,mu\n1,0.1\n2,0.2\n", "column 'creepage' states no unit"),
        ("creepage [%],mu [-]\n1,abc\n2,0.2\n", "m.csv:2"),
    ],
)
def test_data_it_cannot_use_are_refused_in_one_line(tmp_path, text, needle):
    f = tmp_path / "m.csv"
    f.write_text(text)
    with pytest.raises(InputError, match=re.escape(needle)):
        calibrate("polach", f, CONTACT, speed=SPEED)


def test_fit_fixed_and_bounds_are_checked():
    data = Measurements.from_arrays(XI, _synthetic("fastsim", {"mu0": 0.3}, nx=20, ny=10), speed=SPEED)
    with pytest.raises(InputError, match="no parameter 'kA'"):
        calibrate("fastsim", data, CONTACT, fit=("kA",))
    with pytest.raises(InputError, match="both fitted and fixed"):
        calibrate("fastsim", data, CONTACT, fit=("mu0",), fixed={"mu0": 0.3})
    with pytest.raises(InputError, match="low < high"):
        calibrate("fastsim", data, CONTACT, bounds={"mu0": (0.5, 0.1)})
    with pytest.raises(InputError, match="which ECF coefficients"):
        calibrate("ecf", data, CONTACT)


def test_the_acceptance_command_writes_a_set_that_curve_reproduces(tmp_path, capsys):
    true = {"mu0": 0.36, "A": 0.38, "B": 0.7, "kA": 0.8, "kS": 0.4}
    speed_kmh = 36.0
    mu = _synthetic("polach", true, speed=speed_kmh / 3.6)
    noisy = np.round(mu + np.random.default_rng(2).normal(0.0, 0.003, mu.size), 6)  # as written below
    data = tmp_path / "measured.csv"
    data.write_text("creepage [%],mu [-]\n" + "\n".join(f"{x * 100:.6f},{m:.6f}" for x, m in zip(XI, noisy)))
    out = tmp_path / "cal"
    argv = ["calibrate", "--model", "polach", "--data", str(data), "--speed", "36", "--semi-axes", "6.304,12.607",
            "--load", "106.7kN", "--json", "--out", str(out), "--starts", "2"]  # fmt: skip
    assert main(argv) == 0
    res = json.loads(capsys.readouterr().out)
    assert set(res) >= {"model", "parameters", "rms", "bias", "n_points", "per_curve", "converged"}
    assert res["converged"] and res["n_points"] == XI.size
    toml = out / "measured-polach.toml"
    assert (out / "measured-polach.png").exists() and (out / "measured-polach_fit.csv").exists()
    argv = ["curve", "--model", "polach", "--params", str(toml), "--speed", "36", "--semi-axes", "6.304,12.607",
            "--load", "106.7kN", "--creepage", ",".join(f"{x * 100:.6f}" for x in XI), "--json"]  # fmt: skip
    assert main(argv) == 0
    mu_set = np.array(json.loads(capsys.readouterr().out)["mu"])
    rms = math.sqrt(np.mean((mu_set - noisy) ** 2))
    assert rms == pytest.approx(res["rms"], rel=1e-6)


def test_a_fastsim_set_written_by_calibrate_is_read_by_params(tmp_path):
    true = {"mu0": 0.3, "A": 0.4, "B": 0.5}
    mu = _synthetic("fastsim", true, nx=30, ny=10)
    r = calibrate("fastsim", Measurements.from_arrays(XI, mu, speed=SPEED), CONTACT, starts=1, nx=30, ny=10)
    f = tmp_path / "fs.toml"
    f.write_text(r.to_toml("fs"))
    again = _synthetic("fastsim", str(f), nx=30, ny=10)
    assert np.allclose(again, r.fit_mu, atol=1e-12)


def test_the_shipped_synthetic_curves_are_fitted_with_the_truth_inside_the_intervals():
    from wheelrail.calibration import SYNTHETIC_TRUTH, synthetic_measurements

    data = synthetic_measurements()
    assert [len(idx) for _, idx in data.curves(math.nan, math.nan, math.nan)] == [24, 24]  # two curves, by speed
    r = calibrate("polach", data, CONTACT, starts=2)
    ci = r.summary()["ci95"]
    inside = [abs(r.parameters[k] - v) <= ci[k] for k, v in SYNTHETIC_TRUTH.items()]
    assert sum(inside) >= 4  # 95 % intervals: one of five may miss
    assert r.rms == pytest.approx(0.003, rel=0.3)


def test_the_docs_wet_robustness_table_is_the_run():
    from pathlib import Path

    from wheelrail.calibration import robustness_markdown, wet_robustness

    rows = wet_robustness()
    doc = (Path(__file__).resolve().parents[1] / "docs" / "calibration.md").read_text()
    block = doc.split("<!-- wet-robustness -->")[1].split("<!-- /wet-robustness -->")[0].strip()
    assert block == robustness_markdown(rows)
    # the claims made beside the table
    by = {(r["speed_kmh"], r["temperature_C"]): r for r in rows}
    # softening from the water's temperature: every rail temperature gives the 25 °C curve
    assert all(_same_features(by[(300.0, T)], by[(300.0, 25.0)]) for T in (20.0, 30.0, 35.0))
    peaks = [by[(v, 25.0)]["C"][1] for v in (200.0, 300.0, 400.0)]
    assert max(peaks) / min(peaks) - 1 < 0.05
    from wheelrail.calibration import planning_adhesion

    assert 1 - planning_adhesion(400.0) / planning_adhesion(200.0) == pytest.approx(0.41, abs=0.005)


def _same_features(a, b):
    """The Fig. 8 features of two rows alike (the same points, μ within 1e-9: the temperature shift rounds)."""
    return all(
        (a[k] is None and b[k] is None) or (a[k][0] == b[k][0] and abs(a[k][1] - b[k][1]) < 1e-9) for k in "ABCD"
    )


def _same_table(doc, fresh):
    """Two Markdown tables alike cell by cell, numbers within one unit of their last printed digit or 1 %, and
    temperature changes [K] within 1 K: the literal model's rows are ill-posed and wet-film's T_max at 4 % does
    not converge with the grid (docs/calibration.md), so their last digits follow the compiler's rounding."""
    import re

    num = re.compile(r"[-+]?\d+\.?\d*")
    a, b = doc.splitlines(), fresh.splitlines()
    assert len(a) == len(b)
    for la, lb in zip(a, b):
        ca, cb = la.split("|"), lb.split("|")
        assert len(ca) == len(cb)
        for x, y in zip(ca, cb):
            nx, ny = num.findall(x), num.findall(y)
            assert num.sub("#", x) == num.sub("#", y)
            for u, v in zip(nx, ny):
                step = 10.0 ** -(len(u.split(".")[1]) if "." in u else 0)
                tol = max(1.01 * step, 0.01 * abs(float(u)), 1.0 if x.strip().endswith("K") else 0.0)
                assert abs(float(u) - float(v)) <= tol, (la, lb)


def _doc_block(name):
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[1] / "docs" / "calibration.md").read_text()
    return doc.split(f"<!-- {name} -->")[1].split(f"<!-- /{name} -->")[0].strip()


def test_the_docs_film_robustness_table_is_the_run():
    from wheelrail.calibration import planning_adhesion, robustness_markdown, wet_robustness

    rows = wet_robustness("wet-film")
    assert _doc_block("film-robustness") == robustness_markdown(rows)
    by = {(r["speed_kmh"], r["temperature_C"]): r for r in rows}
    # the claims made beside the table: every rail temperature gives the 25 °C curve (softening from the water's
    # temperature) ...
    assert all(_same_features(by[(300.0, T)], by[(300.0, 25.0)]) for T in (20.0, 30.0, 35.0))
    a = {v: by[(v, 25.0)]["A"][1] for v in (200.0, 300.0, 400.0)}
    d = {v: by[(v, 25.0)]["D"][1] for v in (200.0, 400.0)}
    assert 1 - a[400.0] / a[200.0] == pytest.approx(1 / 3, abs=0.03)  # "falls by a third"
    assert 1 - d[400.0] / d[200.0] == pytest.approx(0.2, abs=0.03)  # "by a fifth"
    assert abs(a[400.0] - planning_adhesion(400.0)) < 0.005
    assert abs(a[200.0] - 0.05) < 0.002 and abs(planning_adhesion(200.0) - 0.05) < 0.003
    # ... and counted from a fixed 25 °C the first peak fell by half to 35 °C, the whole curve below 0.014 at 60 °C
    from wheelrail.calibration.features import WET_XI, wet_features
    from wheelrail.simulation import creep_curve
    from wheelrail.simulation.setup import ModelSetup

    def fixed_reference(T):
        ds = creep_curve(ModelSetup("ecf", "wet-film", options={"softening_reference": "law"}), WET_XI, 300 / 3.6,
                         entry_temperature=T)  # fmt: skip
        return ds.creepage.values, ds.mu.values

    first = wet_features(*fixed_reference(35.0))["A"][1]
    assert 1 - first / by[(300.0, 25.0)]["A"][1] == pytest.approx(0.5, abs=0.05)  # "by half"
    assert fixed_reference(60.0)[1].max() < 0.014


def test_the_docs_regularisation_tables_are_the_run():
    from wheelrail.calibration import regularisation_markdown, regularisation_study

    def table(rows):
        return {
            (r["regularisation"], r["creepage"]): sorted(
                ((r2["grid"], r2["mu"], r2["T_max_C"]) for r2 in rows
                 if (r2["regularisation"], r2["creepage"]) == (r["regularisation"], r["creepage"])),
            ) for r in rows
        }  # fmt: skip

    wet = regularisation_study("wet")
    _same_table(_doc_block("regularisation"), regularisation_markdown(wet))
    film = regularisation_study("wet-film")
    _same_table(_doc_block("film-regularisation"), regularisation_markdown(film))
    # every cell converged except where the docs say so: wet-film with the slip memory at 4 % (100 x 25 and finer)
    bad = {(r["regularisation"], r["creepage"], r["grid"]) for r in wet + film if r["n_unconverged"]}
    assert not [r for r in wet if r["n_unconverged"]]
    assert bad <= {("slip memory 10 µm", 0.04, (100, 25)), ("slip memory 10 µm", 0.04, (200, 50))}
    w, f = table(wet), table(film)

    def last_change(t, key):
        (_, m1, T1), (_, m2, T2) = t[key][-2:]
        return abs(m2 / m1 - 1), abs(T2 - T1)

    # the claims made beside the tables
    assert last_change(w, ("none", 0.04))[1] > 5.0
    assert all(last_change(w, ("thermal lag 6 µs", x))[0] <= 0.005 for x in (0.006, 0.02, 0.04, 0.3))
    assert last_change(w, ("thermal lag 6 µs", 0.04))[1] <= 0.2
    assert last_change(w, ("slip memory 10 µm", 0.04))[1] <= 1.0
    assert last_change(w, ("slip memory 10 µm", 0.04))[0] == pytest.approx(0.03, abs=0.005)
    assert all(last_change(f, (r, 0.04))[1] > 7.0 for r in ("none", "thermal lag 6 µs", "slip memory 10 µm"))
    assert all(last_change(f, (r, x))[0] <= 0.02 for r in ("none",) for x in (0.006, 0.02, 0.04, 0.3))
    assert all(
        last_change(f, (r, x))[0] <= 0.01
        for r in ("thermal lag 6 µs", "slip memory 10 µm")
        for x in (0.006, 0.02, 0.04, 0.3)
    )
    lag, slip = (w[(r, 0.04)][1][1] for r in ("thermal lag 6 µs", "slip memory 10 µm"))
    assert slip < 0.75 * lag  # the slip memory changes wet's curve at 4 %
    assert all(
        abs(f[("slip memory 10 µm", x)][1][1] / f[("thermal lag 6 µs", x)][1][1] - 1) < 0.07
        for x in (0.006, 0.02, 0.04, 0.3)
    )


def test_the_docs_exact_contact_table_is_the_run():
    from wheelrail.calibration import contact_features, contact_markdown

    rows = contact_features()
    assert _doc_block("contact-features") == contact_markdown(rows)
    by = {(r["set"], r["method"]): r for r in rows}
    for name in ("wet", "wet-film"):
        kp, ex = by[(name, "kp")], by[(name, "exact")]
        assert None not in (ex["A"], ex["B"], ex["C"])  # both keep the two peaks
        assert all(abs(kp[k][1] - ex[k][1]) < 0.005 for k in "ABCD")
        assert 10.0 <= ex["T_max_C"] - kp["T_max_C"] <= 40.0


def test_the_docs_mixed_robustness_table_is_the_run():
    from wheelrail.calibration import planning_adhesion, robustness_markdown, wet_robustness

    rows = wet_robustness(
        "wet-mixed", temperatures=(5.0, 15.0, 25.0, 40.0), speeds_kmh=(50.0, 100.0, 200.0, 250.0, 350.0)
    )
    assert _doc_block("mixed-robustness") == robustness_markdown(rows)
    by = {(r["speed_kmh"], r["temperature_C"]): r for r in rows}

    def peak(r):
        return max(p[1] for p in (r["A"], r["B"], r["C"], r["D"]) if p is not None)

    # the claims made beside the table: the peak falls by about two thirds from 50 to 350 km/h, as the planning
    # curve does, at about twice its level; one peak at 200 km/h and below, two from 250 km/h; rises with water T
    fall = 1 - peak(by[(350.0, 25.0)]) / peak(by[(50.0, 25.0)])
    assert fall == pytest.approx(1 - planning_adhesion(350.0) / planning_adhesion(50.0), abs=0.05)
    for v in (50.0, 100.0, 200.0, 300.0, 350.0):
        assert 1.6 < peak(by[(v, 25.0)]) / planning_adhesion(v) < 2.4
    assert all(by[(v, 25.0)]["B"] is None for v in (50.0, 100.0, 200.0))
    assert all(by[(v, 25.0)]["B"] is not None for v in (250.0, 300.0, 350.0))
    peaks_T = [peak(by[(300.0, T)]) for T in (5.0, 15.0, 25.0, 40.0)]
    assert all(b > a for a, b in zip(peaks_T, peaks_T[1:]))


# ---- bad-input class 6: fits that say when they fail -------------------------------------------------------------
#: each calibratable model, the values its own synthetic curves are made with, the grid, the parameters fitted
RECOVERY = [
    ("polach", {"mu0": 0.36, "A": 0.38, "B": 0.7, "kA": 0.8, "kS": 0.4}, 60, 15, None),
    ("fastsim", {"mu0": 0.3, "A": 0.4, "B": 0.5}, 30, 10, None),
    ("ecf", {"a1_dry": 0.15, "theta_wet": 25.0}, 30, 8, ("a1_dry", "theta_wet")),
]


@pytest.mark.parametrize("model,true,nx,ny,fit", RECOVERY, ids=[r[0] for r in RECOVERY])
def test_every_calibratable_model_recovers_its_own_curves_at_two_speeds(tmp_path, model, true, nx, ny, fit):
    """Noise-free curves of the model itself at 36 and 120 km/h (the speeds separate the falling friction from
    the rest), written to a CSV as a user would (8 significant digits) and fitted with the defaults: the fit
    reaches the data's precision and the values, within what that precision allows."""
    from wheelrail.calibration import data_precision, write_measurements

    xi = np.linspace(0.002, 0.12, 14)
    ps = ParameterSet("wet")
    if model == "ecf":
        params, options = ThirdBodyLaw("transition", dict(ps.coefficients, **true)), ps.options
    else:
        params, options = true, None
    speeds = (10.0, 120 / 3.6)
    mu = np.concatenate([_synthetic(model, params, xi=xi, speed=v, nx=nx, ny=ny, options=options) for v in speeds])
    data = Measurements.from_arrays(np.tile(xi, 2), mu, speed=np.repeat(speeds, xi.size))
    path = tmp_path / "own.csv"
    write_measurements(data, path)
    read = Measurements.from_csv(path)
    prec = data_precision(read.mu)
    assert 1e-10 < prec < 1e-6  # the 8 digits the file holds
    kw = {"fit": fit, "starts": 1} if model == "ecf" else {}
    r = calibrate(model, read, CONTACT, nx=nx, ny=ny, **kw)
    assert r.converged and r.rms < 4 * prec, (r.rms, prec, r.warnings)
    assert not [w for w in r.warnings if "local minimum" in w]
    for k, v in true.items():
        assert r.parameters[k] == pytest.approx(v, rel=1e-3), k
    assert len(r.per_curve) == 2


def test_a_fit_that_ends_in_a_local_minimum_is_fitted_again_and_says_so():
    """One start far from the truth (mu0, A and B near their upper bounds): the least squares stop in a local
    minimum (RMS about 0.005) well above the data's precision; the retry's further starts find the truth, and the result
    says that the first start did not."""
    true = {"mu0": 0.36, "A": 0.38, "B": 0.7, "kA": 0.8, "kS": 0.4}
    speeds = (10.0, 120 / 3.6)
    xi = np.linspace(0.002, 0.12, 14)
    mu = np.concatenate([_synthetic("polach", true, xi=xi, speed=v, nx=60, ny=15) for v in speeds])
    data = Measurements.from_arrays(np.tile(xi, 2), mu, speed=np.repeat(speeds, xi.size))
    bad = {"mu0": 0.9, "A": 0.95, "B": 9.9, "kA": 0.5, "kS": 0.5}
    first = calibrate("polach", data, CONTACT, start=bad, starts=1, nx=60, ny=15, retry=False)
    again = calibrate("polach", data, CONTACT, start=bad, starts=1, nx=60, ny=15)
    assert first.rms > 1e-3 and not any("local minimum" in w for w in first.warnings)  # without the retry: silent
    assert again.rms < 1e-3 * first.rms
    assert any("local minimum" in w for w in again.warnings), again.warnings
    assert again.parameters["mu0"] == pytest.approx(0.36, rel=1e-3)
