import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import ellipk

from wheelrail.errors import NoContactError
from wheelrail.materials import combined_elastic
from wheelrail.normal.hertz import hertz
from wheelrail.normal.kik_piotrowski import kp_for_approach, kp_for_load, strip_kernel_integral
from wheelrail.normal.kpec import kpec_epsilon

ES = combined_elastic().contact_modulus
N14 = 68670.0


def _circle_gap(r_crown=0.30, half=8e-3, n=3201):
    y = np.linspace(-half, half, n)
    return y, r_crown - np.sqrt(r_crown**2 - y**2)


def test_kernel_closed_form_against_quadrature():
    for xl, y in [(3e-3, 1e-3), (1e-3, 4e-3), (5e-3, 1e-5)]:
        num, _ = quad(
            lambda x, xl=xl, y=y: math.sqrt(xl**2 - x**2) / math.hypot(x, y), -xl, xl, limit=200, points=[0.0]
        )
        assert float(strip_kernel_integral(xl, y)) == pytest.approx(num, rel=1e-9)


def test_closed_form_quadratic_gap():
    # docs/model.md Eq. 2.9: f = B y^2, constant R: N = (2 pi/3) E* sqrt(eps) delta^1.5 / (sqrt(A1) K(m_i))
    R, B = 0.43, 1.8
    A = 1 / (2 * R)
    y = np.linspace(-6e-3, 6e-3, 4801)
    f = B * y**2
    eps = 0.55
    for delta in [3e-5, 8e-5]:
        (p,) = kp_for_approach(y, f, R, delta, ES, eps)
        A1, A2 = min(A, B), max(A, B)
        mi = 1 - A1 / A2
        n_exact = 2 * math.pi / 3 * ES * math.sqrt(eps) * delta**1.5 / (math.sqrt(A1) * ellipk(mi))
        ai, bi = math.sqrt(eps * delta / A), math.sqrt(eps * delta / B)
        p0_exact = ES * delta / (min(ai, bi) * ellipk(mi))
        assert p.load == pytest.approx(n_exact, rel=1e-4)
        assert p.p_max == pytest.approx(p0_exact, rel=1e-4)
        assert p.area == pytest.approx(math.pi * ai * bi, rel=1e-3)


def test_kp_055_on_elliptic_gap_spec_values():
    # docs/model.md §2.5 (KP eps = 0.55 on the elliptic gap of §2.3; computed, reproduced independently)
    y, f = _circle_gap()
    delta, (p,) = kp_for_load(y, f, 0.43, N14, ES)
    assert delta == pytest.approx(80.16e-6, abs=0.005e-6)
    assert p.area == pytest.approx(99.50e-6, abs=0.02e-6)
    assert p.p_max == pytest.approx(1035.3e6, abs=0.1e6)
    assert p.length == pytest.approx(12.315e-3, abs=0.001e-3)
    assert p.width == pytest.approx(10.286e-3, abs=0.005e-3)
    ae, be = p.equivalent_ellipse
    assert ae == pytest.approx(6.158e-3, abs=0.001e-3)
    assert be == pytest.approx(5.143e-3, abs=0.001e-3)
    c = p.kalker
    assert (c.c11, c.c22, c.c23, c.c33) == pytest.approx((4.416, 3.969, 1.715, 1.057), abs=1.5e-3)


def test_eps_half_reproduces_hertz_for_circular_contact():
    # docs/model.md §2.5 check: A = B with eps = 0.5 reproduces Hertz exactly
    R = 0.4
    y = np.linspace(-5e-3, 5e-3, 4001)
    f = y**2 / (2 * R)
    h = hertz(1 / (2 * R), 1 / (2 * R), 5e4, ES)
    delta, (p,) = kp_for_load(y, f, R, 5e4, ES, epsilon=0.5)
    assert delta == pytest.approx(h.approach, rel=2e-4)
    assert p.p_max == pytest.approx(h.p0, rel=3e-4)


def test_kpec_reproduces_hertz_on_elliptic_gap():
    # docs/model.md §2.6: KPEC gives the Hertz ellipse for an elliptic gap
    y, f = _circle_gap()
    eps_fn = kpec_epsilon(y, f, 0.43, ES)
    delta, (p,) = kp_for_load(y, f, 0.43, N14, ES, epsilon_of_approach=eps_fn, method="kpec")
    h = hertz(1 / 0.86, 1 / 0.6, N14, ES)
    assert delta == pytest.approx(h.approach, rel=5e-4)
    assert p.p_max == pytest.approx(h.p0, rel=5e-4)
    assert p.area == pytest.approx(h.area, rel=1e-3)
    assert p.length == pytest.approx(2 * h.a, rel=1e-3)


def test_pressure_grid_integrates_to_load():
    y, f = _circle_gap()
    _, (p,) = kp_for_load(y, f, 0.43, N14, ES)
    for nx, ny in [(50, 25), (100, 50)]:
        grid = p.grid(nx, ny)
        assert grid.load == pytest.approx(N14, rel=1e-3)
        assert np.all(grid.pressure >= 0)


def test_load_is_monotone_in_approach():
    y, f = _circle_gap()
    loads = [kp_for_approach(y, f, 0.43, d, ES)[0].load for d in np.linspace(2e-5, 1.2e-4, 8)]
    assert np.all(np.diff(loads) > 0)


def test_two_separated_regions_become_two_coupled_patches():
    # a double-humped gap: two identical valleys 20 mm apart form two patches of equal load (symmetry);
    # coupling lowers each patch's load relative to the uncoupled solution
    y = np.linspace(-20e-3, 20e-3, 4001)
    f = 2.0 * np.minimum((y - 10e-3) ** 2, (y + 10e-3) ** 2)
    f -= f.min()
    ps = kp_for_approach(y, f, 0.45, 5e-5, ES)
    pu = kp_for_approach(y, f, 0.45, 5e-5, ES, coupled=False)
    assert len(ps) == 2
    assert ps[0].load == pytest.approx(ps[1].load, rel=1e-6)
    assert ps[0].load < pu[0].load
    # when combined into one field, the same two regions form one patch
    (pc,) = kp_for_approach(y, f, 0.45, 5e-5, ES, combine_distance=0.05)
    assert pc.extra["regions"] == 2


def test_no_contact_for_nonpositive_approach():
    y, f = _circle_gap()
    with pytest.raises(NoContactError, match="minimum gap"):
        kp_for_approach(y, f, 0.43, -1e-6, ES)
