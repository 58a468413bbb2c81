"""The arithmetic–geometric-mean elliptic integrals against scipy.special and their known values."""

import math

import numpy as np
import pytest
import scipy.special as sp

from wheelrail.normal._elliptic import ellipe, ellipk, ellipke


def test_agrees_with_scipy_to_rounding():
    m = np.concatenate([np.linspace(0.0, 0.999, 500), 1 - np.logspace(-3, -16, 40)])
    k, e = ellipke(m)
    assert np.max(np.abs(k / sp.ellipk(m) - 1)) < 1e-14
    assert np.max(np.abs(e / sp.ellipe(m) - 1)) < 1e-14


def test_known_values_and_limits():
    assert ellipk(0.0) == pytest.approx(math.pi / 2, rel=1e-15) and ellipe(0.0) == pytest.approx(math.pi / 2)
    assert ellipe(1.0) == 1.0 and math.isinf(ellipk(1.0))
    # Legendre's relation at m = 1/2: 2 E K − K² = π/2
    k, e = ellipke(0.5)
    assert 2 * e * k - k * k == pytest.approx(math.pi / 2, rel=1e-14)
