import numpy as np
import pytest

from wheelrail.parameters import ParameterSet
from wheelrail.tangential.polach import falling_friction, polach_force_coefficient


def _case(xi, speed, kA=1.0, kS=0.4, mu0=0.55, A=0.4, B=0.6):
    return polach_force_coefficient(xi, speed, 68670.0, 6.1e-3, 4.8e-3, 4.49, 82e9, mu0, A, B, kA, kS)


def test_closed_form():
    # Polach (2005): F/N = 2 mu/pi [kA e/(1 + (kA e)^2) + arctan(kS e)], e = G pi a b c11 s/(4 N mu)
    xi, v = 0.004, 30.0
    mu = 0.55 * (0.6 * np.exp(-0.6 * xi * v) + 0.4)
    e = 82e9 * np.pi * 6.1e-3 * 4.8e-3 * 4.49 * xi / (4 * 68670.0 * mu)
    ref = 2 * mu / np.pi * (e / (1 + e * e) + np.arctan(0.4 * e))
    assert _case(xi, v) == pytest.approx(ref, rel=1e-12)


def test_small_creepage_slope_is_reduced_kalker():
    # for e -> 0: F/N -> 2 mu/pi (kA + kS) e = (kA + kS)/2 * G a b c11 s / N  (Kalker times (kA+kS)/2)
    xi = 1e-7
    kal = 82e9 * 6.1e-3 * 4.8e-3 * 4.49 * xi / 68670.0
    assert _case(xi, 10.0, kA=1.0, kS=0.4) == pytest.approx(kal * 0.7, rel=1e-5)


def test_curve_shape_dry():
    # the published dry curve shape: a maximum at small creepage, then a falling branch towards mu0*A
    xi = np.linspace(1e-4, 0.3, 3000)
    f = _case(xi, 40.0)
    i = int(np.argmax(f))
    assert 0.002 < xi[i] < 0.05
    assert np.all(np.diff(f[i + 5 :]) < 0)
    assert f[-1] > 0.55 * 0.4 * 0.9


def test_odd_and_sets():
    assert _case(-0.01, 20.0) == pytest.approx(-_case(0.01, 20.0))
    wet, dry = ParameterSet("wet", "polach"), ParameterSet("dry", "polach")
    assert wet.coefficients["mu0"] < dry.coefficients["mu0"]
    assert "Polach" in wet.provenance["source"]
    assert falling_friction(0.0, 0.3, 0.4, 0.09) == pytest.approx(0.3)


@pytest.mark.parametrize("name", ["wet", "dry"])
@pytest.mark.parametrize("speed", [10.0, 40.0, 83.3])
def test_published_sets_never_exceed_the_friction(name, speed):
    # Polach (2005): with kS <= kA the force stays below mu(w) N, hence below mu0 N (the old wet set with
    # kS = 0.75 > kA peaked at 0.338 > mu0 = 0.30)
    c = ParameterSet(name, "polach").coefficients
    assert c["kS"] <= c["kA"]
    xi = np.linspace(1e-5, 0.6, 4000)
    f = _case(xi, speed, kA=c["kA"], kS=c["kS"], mu0=c["mu0"], A=c["A"], B=c["B"])
    mu_w = falling_friction(xi * speed, c["mu0"], c["A"], c["B"])
    assert np.all(f <= mu_w * (1 + 1e-12)) and f.max() < c["mu0"]


def test_polach_wet_set_is_the_published_one():
    c = ParameterSet("wet", "polach").coefficients
    assert (c["mu0"], c["A"], c["B"], c["kA"], c["kS"]) == (0.30, 0.40, 0.20, 0.30, 0.10)


def test_ks_above_ka_is_refused(tmp_path):
    from wheelrail.errors import InputError
    from wheelrail.tangential.polach import PolachParameters

    with pytest.raises(InputError, match="kS <= kA"):
        PolachParameters(0.3, 0.4, 0.2, 0.3, 0.75)
    f = tmp_path / "bad.toml"
    f.write_text(
        'description = "x"\nstatus = "literature"\nsource = "test"\n[coefficients]\n'
        "mu0 = 0.3\nA = 0.4\nB = 0.2\nkA = 0.3\nkS = 0.75\n"
    )
    with pytest.raises(InputError, match="kS <= kA"):
        ParameterSet(str(f), "polach")
