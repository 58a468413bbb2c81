"""Water's viscosity, the EHL film thickness, Greenwood & Tripp's F_5/2 and the load share (wheelrail.lubrication)."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from wheelrail import lubrication as lub
from wheelrail.errors import InputError


@pytest.mark.parametrize(
    "T, eta_mPas",
    # IAPWS 2008 formulation of the viscosity of water at 0.1 MPa (Huber et al., J. Phys. Chem. Ref. Data 38, 2009)
    [(20.0, 1.0016), (40.0, 0.6527), (80.0, 0.3544)],
)
def test_water_viscosity_matches_iapws(T, eta_mPas):
    assert lub.water_viscosity(T) * 1e3 == pytest.approx(eta_mPas, rel=0.03)


def test_water_viscosity_falls_with_temperature():
    T = np.linspace(0.0, 370.0, 200)
    assert np.all(np.diff(lub.water_viscosity(T)) < 0)


def test_film_thickness_is_hamrock_dowsons_power_law():
    """h_c = R_x H(U, W, k): the speed exponent 0.64 and the load exponent −0.22 of the isoviscous-elastic formula,
    0.67 and −0.067 of the piezoviscous-elastic one, and the dimensionless form written out."""
    E, R, N, k = 227.9e9, 0.46, 68.67e3, 0.8
    eta, u = 0.89e-3, 83.3
    h = lub.film_thickness(u, eta, N, R, k, E)
    U, W = eta * u / (E * R), N / (E * R * R)
    assert h == pytest.approx(R * 7.32 * (1 - 0.72 * math.exp(-0.28 * k)) * U**0.64 * W**-0.22, rel=1e-12)
    assert lub.film_thickness(2 * u, eta, N, R, k, E) / h == pytest.approx(2**0.64, rel=1e-12)
    assert lub.film_thickness(u, eta, 2 * N, R, k, E) / h == pytest.approx(2**-0.22, rel=1e-12)
    hp = lub.film_thickness(u, eta, N, R, k, E, "piezoviscous-elastic", alpha=1e-9)
    assert lub.film_thickness(2 * u, eta, N, R, k, E, "piezoviscous-elastic", alpha=1e-9) / hp == pytest.approx(2**0.67)
    G = 1e-9 * E
    assert hp == pytest.approx(R * 2.69 * U**0.67 * G**0.53 * W**-0.067 * (1 - 0.61 * math.exp(-0.73 * k)))


def test_film_thickness_refuses_bad_input():
    with pytest.raises(InputError, match="positive"):
        lub.film_constant(-1.0, 0.46, 0.8, 2e11)
    with pytest.raises(InputError, match="alpha"):
        lub.film_constant(1e4, 0.46, 0.8, 2e11, "piezoviscous-elastic")
    with pytest.raises(InputError, match="unknown film formula"):
        lub.film_constant(1e4, 0.46, 0.8, 2e11, "grubin")


@pytest.mark.parametrize("L", [0.0, 0.3, 1.0, 2.0, 3.3, 5.0, 5.9])
def test_greenwood_tripp_table_is_the_integral(L):
    phi = lambda s: math.exp(-0.5 * s * s) / math.sqrt(2 * math.pi)  # noqa: E731
    exact = quad(lambda s: (s - L) ** 2.5 * phi(s), L, np.inf, epsrel=1e-11)[0]
    F, dF = lub.greenwood_tripp_f52(L)
    assert F == pytest.approx(exact, rel=2e-3)
    # dF/dΛ = −(5/2) F_{3/2}
    f32 = quad(lambda s: (s - L) ** 1.5 * phi(s), L, np.inf, epsrel=1e-11)[0]
    assert dF == pytest.approx(-2.5 * f32, rel=0.03)


def test_gaussian_load_share_limits():
    L = np.linspace(0.0, 4.0, 81)
    f = lub.asperity_share(L)
    assert f[0] == pytest.approx(1.0)  # no film: the asperities carry everything
    assert np.all(np.diff(f) < 0)
    assert lub.asperity_share(3.0) < 0.003  # the classic full-film limit Λ > 3


def test_greenwood_tripp_share_is_bounded_and_falls_with_pressure():
    f_low = lub.asperity_share(1.0, "greenwood-tripp", pressure=100e6, gt_ke=1e9)
    f_high = lub.asperity_share(1.0, "greenwood-tripp", pressure=800e6, gt_ke=1e9)
    assert 0 < f_high < f_low <= 1.0
    assert lub.asperity_share(0.0, "greenwood-tripp", pressure=1e6, gt_ke=1e9) == 1.0


def test_planning_curve():
    assert lub.planning_curve(0.0) == pytest.approx(13.6 / 85)
    assert lub.planning_curve(50.0) / lub.planning_curve(350.0) == pytest.approx(435 / 135)
