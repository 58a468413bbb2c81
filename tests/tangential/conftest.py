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


def leading_order(a):
    return np.asarray(a)[:, ::-1]
