import numpy as np
import pytest

from wheelrail.materials import combined_elastic
from wheelrail.normal import hertz_patch
from wheelrail.normal.hertz import curvature_ratio, hertz


@pytest.fixture(scope="session")
def eurosprinter():
    """CONTACT's Eurosprinter Hertz case: A1 = 0.8/m, a/b = 0.5, Fn = 106.7 kN, G = 82 GPa, nu = 0.28."""
    el = combined_elastic()
    el = type(el)(shear_modulus=82e9, poisson_ratio=0.28, contact_modulus=82e9 / 0.72)
    A = 0.8
    B = A / float(curvature_ratio(0.75))
    h = hertz(A, B, 106.7e3, el.contact_modulus)
    return h, hertz_patch(h, el)


@pytest.fixture(scope="session")
def kp_contact():
    from wheelrail.normal import solve_contact

    return solve_contact(68670.0)


@pytest.fixture(scope="session")
def assert_fig8_features():
    """The check of a wet set's steady curve against its calibration target, the reference paper's Fig. 8 (300 km/h,
    14 t, 25 °C, KP patch): A 0.04 at 0.6 %, B 0.035 near 2 %, C 0.07 near 4 %, 0.03 at 30 %; within ±0.005 in μ,
    ±0.2 % (A) and ±1 % (B, C) in creepage, every point converged. Returns the A-B-C indices."""
    from wheelrail.analysis.extrema import loading_points

    def check(curve):
        xi, mu = curve.creepage.values, curve.mu.values
        pts = loading_points(xi, mu)
        assert None not in pts.values()
        assert mu[pts["A"]] == pytest.approx(0.040, abs=0.005) and xi[pts["A"]] == pytest.approx(0.006, abs=0.002)
        assert mu[pts["B"]] == pytest.approx(0.035, abs=0.005) and xi[pts["B"]] == pytest.approx(0.02, abs=0.01)
        assert mu[pts["C"]] == pytest.approx(0.070, abs=0.005) and xi[pts["C"]] == pytest.approx(0.04, abs=0.01)
        assert mu[-1] == pytest.approx(0.030, abs=0.005)
        assert np.all(curve.converged == 1)
        return pts

    return check


def leading_order(a):
    return np.asarray(a)[:, ::-1]
