"""Complete elliptic integrals K(m), E(m) (wheelrail.normal.elliptic): special values, Legendre's relation,
agreement with scipy.special, and the same answers without the compiled-ahead kernel."""

import math

import numpy as np
import pytest
from scipy import special

from wheelrail import _aot
from wheelrail.normal.elliptic import complete_elliptic


def test_special_values():
    k, e = complete_elliptic([0.0, 1.0])
    assert k[0] == pytest.approx(math.pi / 2, rel=1e-15) and e[0] == pytest.approx(math.pi / 2, rel=1e-15)
    assert math.isinf(k[1]) and e[1] == 1.0
    # K(1/2) = Γ(1/4)² / (4 √π) (DLMF 19.6.2 with the lemniscate constant)
    assert complete_elliptic(0.5)[0] == pytest.approx(math.gamma(0.25) ** 2 / (4 * math.sqrt(math.pi)), rel=1e-15)
    assert np.isnan(complete_elliptic([-0.1, 1.1])).all()


def test_legendre_relation():
    """E K' + E' K − K K' = π/2 with K' = K(1 − m) (DLMF 19.7.1), over the whole range."""
    m = np.linspace(1e-6, 1 - 1e-6, 2001)
    k, e = complete_elliptic(m)
    kp, ep = complete_elliptic(1 - m)
    assert np.allclose(e * kp + ep * k - k * kp, math.pi / 2, rtol=2e-15, atol=0)


def test_agrees_with_scipy_to_the_last_places():
    m = np.concatenate([np.linspace(0, 1 - 1e-12, 20001), 1 - np.logspace(-18, -1, 200), np.logspace(-18, -1, 200)])
    k, e = complete_elliptic(m)
    assert np.allclose(k, special.ellipk(m), rtol=4e-16, atol=0)
    assert np.allclose(e, special.ellipe(m), rtol=4e-16, atol=0)


def test_without_the_compiled_kernel_the_same(monkeypatch):
    m = np.linspace(0, 0.999, 97).reshape(1, 97)
    k, e = complete_elliptic(m)
    monkeypatch.setitem(_aot._wrapped, "complete_elliptic", None)
    k2, e2 = complete_elliptic(m)
    assert k.shape == k2.shape == (1, 97)
    assert np.allclose(k, k2, rtol=4e-16, atol=0) and np.allclose(e, e2, rtol=4e-16, atol=0)
    assert np.isnan(complete_elliptic(-0.5)).all()
