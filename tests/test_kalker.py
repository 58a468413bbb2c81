import numpy as np
import pytest

from wheelrail.errors import InputError
from wheelrail.kalker import (
    _ROWS,
    TABLE_G,
    flexibilities,
    kalker_coefficients,
    linear_stiffness,
    weighted_flexibility,
)


@pytest.mark.parametrize("row", range(19))
@pytest.mark.parametrize("col,nu", [(0, 0.0), (1, 0.25), (2, 0.5)])
def test_table_nodes_are_exact(row, col, nu):
    t = TABLE_G[row]
    a, b = (t, 1.0) if t <= 1 else (1.0, 2.0 - t)
    c = kalker_coefficients(a, b, nu)
    got = (c.c11, c.c22, c.c23, c.c33)
    for k in range(4):
        assert got[k] == pytest.approx(_ROWS[row, 3 * k + col], rel=1e-12)


# docs/model.md §3.2 applied to Kalker's table (CONTACT's rule), interpolated values at nu = 0.28 (3-4 digits)
SPEC_028 = {
    ("ab", 0.1): (3.441, 2.521, 0.496, 8.580),
    ("ab", 0.5): (3.734, 3.026, 0.943, 1.958),
    ("ab", 1.0): (4.226, 3.705, 1.488, 1.187),
    ("ba", 0.8): (4.465, 4.035, 1.772, 1.031),
    ("ba", 0.5): (5.204, 4.971, 2.657, 0.799),
    ("ba", 0.1): (11.83, 13.11, 14.95, 0.476),
}


@pytest.mark.parametrize("key", list(SPEC_028))
def test_interpolated_values_nu_028(key):
    side, g = key
    a, b = (g, 1.0) if side == "ab" else (1.0, g)
    c = kalker_coefficients(a, b, 0.28)
    ref = SPEC_028[key]
    for got, want in zip((c.c11, c.c22, c.c23, c.c33), ref):
        assert got == pytest.approx(want, abs=0.6 * 10 ** (np.floor(np.log10(want)) - 2) + 1e-3)


def test_hertz_case_coefficients_and_flexibilities():
    # the Hertz case of docs/model.md §2.3: c11 4.488, c22 4.065, c23 1.799, c33 1.020;
    # L1 4.447e-14, L2 4.910e-14, L3 3.684e-14 m/Pa
    c = kalker_coefficients(6.1395e-3, 4.8302e-3, 0.28)
    assert (c.c11, c.c22, c.c23, c.c33) == pytest.approx((4.488, 4.065, 1.799, 1.020), abs=6e-4)
    fl = flexibilities(6.1395e-3, 4.8302e-3, 82.03e9, 0.28)
    assert (fl.L1, fl.L2, fl.L3) == pytest.approx((4.447e-14, 4.910e-14, 3.684e-14), abs=0.6e-17)
    k = linear_stiffness(6.1395e-3, 4.8302e-3, 82.03e9, 0.28)
    assert k["f11"] == pytest.approx(10.92e6, rel=1e-3)
    assert k["f23"] == pytest.approx(23.83e3, rel=1e-3)
    assert k["f33"] == pytest.approx(73.6, rel=2e-3)


@pytest.mark.parametrize(
    "a,b,ref", [(2.166, 7.535, (1.980e-5, 2.551e-5, 1.559e-5)), (2.295, 6.792, (2.072e-5, 2.641e-5, 1.660e-5))]
)
def test_flexibility_check_values(a, b, ref):
    # the flexibilities CONTACT prints for these equivalent ellipses (docs/model.md §9), mm^3/N. They agree to
    # 0.1-0.7 %, more than the rounding of the printed semi-axes explains (an unexplained residual; reported,
    # not hidden).
    fl = flexibilities(a * 1e-3, b * 1e-3, 82e9, 0.28)
    assert fl.L1 * 1e9 == pytest.approx(ref[0], rel=3e-3)
    assert fl.L2 * 1e9 == pytest.approx(ref[1], rel=8e-3)
    assert fl.L3 * 1e9 == pytest.approx(ref[2], rel=8e-3)


@pytest.mark.parametrize("small_a", [True, False])
def test_asymptotes_continuous_at_g_01(small_a):
    g = np.array([0.1 - 1e-9, 0.1, 0.1 + 1e-9])
    a, b = (g, np.ones(3)) if small_a else (np.ones(3), g)
    c = kalker_coefficients(a, b, 0.28)
    for arr in (c.c11, c.c22, c.c23, c.c33):
        assert np.ptp(arr) < 1e-6 * np.max(arr)


def test_asymptotes_reached_for_small_g():
    # Kalker's a << b asymptote: c11 = pi^2/(4(1-nu)), c22 = pi^2/4 (docs/model.md §3.2)
    c = kalker_coefficients(0.02, 1.0, 0.28)
    assert c.c11 == pytest.approx(np.pi**2 / (4 * 0.72), rel=1e-12)
    assert c.c22 == pytest.approx(np.pi**2 / 4, rel=1e-12)
    c = kalker_coefficients(1.0, 0.02, 0.28)
    lam = np.log(16 / 0.02**2)
    assert c.c11 == pytest.approx(2 * np.pi / ((lam - 0.56) * 0.02) * (1 + (3 - np.log(4)) / (lam - 0.56)), rel=1e-12)


def test_coefficients_grow_with_elongation_in_rolling_direction():
    g = np.linspace(0.1, 1.0, 10)
    c = kalker_coefficients(np.ones(10), g, 0.28)  # a > b, b/a = g
    assert np.all(np.diff(c.c11) < 0)


def test_weighted_flexibility_pure_longitudinal():
    fl = flexibilities(6e-3, 5e-3, 82e9)
    assert weighted_flexibility(fl, 6e-3, 5e-3, xi=0.01) == pytest.approx(fl.L1)


def test_bad_semi_axes():
    with pytest.raises(InputError):
        kalker_coefficients(-1.0, 1.0)
    with pytest.raises(InputError):
        kalker_coefficients(1.0, 1.0, poisson_ratio=0.7)
