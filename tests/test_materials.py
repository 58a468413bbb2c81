import math

import pytest

from wheelrail.errors import InputError
from wheelrail.materials import STEEL, Material, combined_elastic


def test_default_steel_constants_match_spec():
    # docs/model.md §1.1: E* = 113.93 GPa, G = 82.03 GPa for E = 210 GPa, nu = 0.28
    el = combined_elastic()
    assert el.contact_modulus == pytest.approx(113.93e9, rel=5e-5)
    assert el.shear_modulus == pytest.approx(82.03e9, rel=5e-5)
    assert el.poisson_ratio == pytest.approx(0.28)
    # CONTACT's identity e_star = G/(1 - nu) for equal bodies
    assert el.contact_modulus == pytest.approx(el.shear_modulus / (1 - el.poisson_ratio), rel=1e-12)


def test_thermal_derived_quantities():
    # docs/model.md §1.2: kappa = 1.415e-5 m^2/s, beta = 1.329e4
    assert STEEL.diffusivity == pytest.approx(1.415e-5, rel=1e-3)
    assert STEEL.effusivity == pytest.approx(1.329e4, rel=1e-3)


def test_combined_of_different_bodies_is_harmonic():
    soft = Material(youngs_modulus=105e9)
    el = combined_elastic(STEEL, soft)
    g1, g2 = STEEL.shear_modulus, soft.shear_modulus
    assert el.shear_modulus == pytest.approx(2 / (1 / g1 + 1 / g2))
    assert el.contact_modulus < combined_elastic().contact_modulus


@pytest.mark.parametrize("kw", [{"youngs_modulus": -1.0}, {"poisson_ratio": 0.5}, {"density": math.nan}])
def test_bad_material_is_rejected(kw):
    with pytest.raises(InputError):
        Material(**kw)
