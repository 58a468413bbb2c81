import csv
import math

import numpy as np
import pytest

from wheelrail.errors import InputError
from wheelrail.materials import combined_elastic
from wheelrail.normal import hertz_from_radii
from wheelrail.normal.hertz import (
    curvature_ratio,
    eccentricity_from_ratio,
    hertz,
    hertz_for_approach,
)

ES = combined_elastic().contact_modulus


def test_worked_example_spec_2_4():
    # docs/model.md §2.3 (R_w 0.43 m, rail crown 0.30 m, 68.67 kN, E 210 GPa, nu 0.28)
    nc = hertz_from_radii(68670.0, 0.43, 0.30)
    h = nc.hertz
    assert h.a == pytest.approx(6.1395e-3, abs=0.5e-7)
    assert h.b == pytest.approx(4.8302e-3, abs=0.5e-7)
    assert h.p0 == pytest.approx(1105.6e6, abs=0.05e6)
    assert h.approach == pytest.approx(82.713e-6, abs=0.5e-9)
    assert h.area == pytest.approx(93.16e-6, abs=0.005e-6)


def test_classical_m_n_coefficients():
    # docs/model.md Eq. 2.4: exact Hertz coefficients m, n at theta = 20 and 60 degrees
    for theta, m_ref, n_ref in [(20, 3.8160, 0.4121), (60, 1.4858, 0.7171)]:
        c = math.cos(math.radians(theta))
        ratio = (1 + c) / (1 - c)  # (A+B+|B-A|)/(A+B-|B-A|)
        e2 = eccentricity_from_ratio(ratio)
        m = (2 * float(__import__("scipy").special.ellipe(e2)) / (math.pi * (1 - e2))) ** (1 / 3)
        assert m == pytest.approx(m_ref, abs=1e-4)
        assert m * math.sqrt(1 - e2) == pytest.approx(n_ref, abs=1e-4)


def test_circular_limit():
    # A = B: a = (3N/(8E*A))^(1/3), delta = 2 A a^2
    h = hertz(2.0, 2.0, 1e4, ES)
    a = (3e4 / (8 * ES * 2.0)) ** (1 / 3)
    assert h.a == pytest.approx(a, rel=1e-9)
    assert h.b == pytest.approx(a, rel=1e-9)
    assert h.approach == pytest.approx(2 * 2.0 * a * a, rel=1e-9)


def test_scaling_with_load_and_approach_roundtrip():
    h1 = hertz(1.2, 1.7, 1e4, ES)
    h8 = hertz(1.2, 1.7, 8e4, ES)
    assert h8.a / h1.a == pytest.approx(2.0, rel=1e-12)
    assert h8.approach / h1.approach == pytest.approx(4.0, rel=1e-12)
    assert hertz_for_approach(1.2, 1.7, h8.approach, ES).load == pytest.approx(8e4, rel=1e-10)


def test_swap_of_curvatures_swaps_axes():
    h = hertz(1.0, 3.0, 5e4, ES)
    g = hertz(3.0, 1.0, 5e4, ES)
    assert (h.a, h.b) == pytest.approx((g.b, g.a), rel=1e-12)


def test_eccentricity_inverse_is_exact():
    for r in [1.0 + 1e-6, 1.433, 7.549, 130.6, 5e3]:
        assert float(curvature_ratio(eccentricity_from_ratio(r))) == pytest.approx(r, rel=1e-9)


def test_contact_hertz_table(reference_dir):
    # Validation: CONTACT's 3220-case Hertz table (hertz_table_3220_mx31.csv): a, b from a/b, rho; Fn = 82 kN,
    # G = 82 GPa, nu = 0.28. rho is printed to 4 digits, so a, b agree to about 1e-4 relative (a ~ rho^(1/3)).
    rows = {}
    with open(reference_dir / "hertz_table_3220_mx31.csv") as fh:
        for r in csv.DictReader(fh):
            rows[r["a_over_b"]] = r
    es = 82e9 / (1 - 0.28)
    for r in rows.values():
        g = float(r["a_over_b"])
        rho = float(r["rho_mm"]) * 1e-3
        minor_over_major = min(g, 1 / g)
        ratio = float(curvature_ratio(1 - minor_over_major**2))
        s = 2.0 / rho  # A + B
        big, small = s * ratio / (1 + ratio), s / (1 + ratio)
        A, B = (big, small) if g < 1 else (small, big)
        h = hertz(A, B, 82e3, es)
        assert h.a == pytest.approx(float(r["a_mm"]) * 1e-3, rel=2e-4)
        assert h.b == pytest.approx(float(r["b_mm"]) * 1e-3, rel=2e-4)
        assert math.sqrt(h.a * h.b) == pytest.approx(float(r["cp_mm"]) * 1e-3, rel=2e-4)


@pytest.mark.parametrize("load", [0.0, -5.0, math.nan, math.inf])
def test_bad_load(load):
    with pytest.raises(InputError):
        hertz(1.0, 1.0, load, ES)


def test_bad_radius():
    with pytest.raises(InputError):
        hertz_from_radii(1e4, -0.43, 0.3)


def test_array_input_of_ratio():
    r = curvature_ratio(np.array([0.0, 0.3, 0.9]))
    assert r.shape == (3,)
    assert np.all(np.diff(r) > 0)
