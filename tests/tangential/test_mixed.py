"""The mixed-lubrication wet contact (model ``mixed``, set ``wet-mixed``): the trends measured wet adhesion shows
(Chen et al. 1998, 2005, 2008), the bound by the dry rail, the two engines, and the paper's Fig. 8 features."""

import numpy as np
import pytest

from wheelrail.errors import InputError
from wheelrail.parameters import ParameterSet
from wheelrail.parameters.laws import ThirdBodyLaw
from wheelrail.simulation.curves import creep_curve, creep_table
from wheelrail.simulation.setup import ModelSetup

XI = np.array([0.2, 0.4, 0.6, 0.8, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 10.0, 20.0, 30.0]) / 100
GRID = {"nx": 50, "ny": 13}


def _law(**changes):
    c = ParameterSet("wet-mixed").coefficients
    c.update(changes)
    return ThirdBodyLaw("mixed", c)


def _peak(contact, speed_kmh=300.0, T=25.0, law=None, xi=XI):
    ds = creep_table(ModelSetup("mixed", params=law, **GRID), xi, speed_kmh / 3.6, contact, entry_temperature=T)
    return float(np.max(ds.mu)), ds


def test_wet_peak_falls_with_speed_like_the_planning_curve(kp_contact):
    peaks = [_peak(kp_contact, v)[0] for v in (50.0, 100.0, 200.0, 300.0)]
    assert np.all(np.diff(peaks) < 0)
    # the wet planning curve 13.6/(v + 85) falls by 65 % from 50 to 300 km/h; the film's physics by at least half
    assert peaks[-1] / peaks[0] < 0.5


def test_wet_peak_rises_with_water_temperature(kp_contact):
    """Warmer water is less viscous, the film thinner, the asperities carry more (Chen, Ban, Ishida & Nakahara,
    Wear 265, 2008: adhesion rises with the water temperature)."""
    peaks = [_peak(kp_contact, 300.0, T)[0] for T in (5.0, 15.0, 25.0, 40.0)]
    assert np.all(np.diff(peaks) > 0)


def test_wet_peak_rises_with_roughness(kp_contact):
    s = ParameterSet("wet-mixed").coefficients["Rq_rail"]
    peaks = [_peak(kp_contact, 300.0, law=_law(Rq_rail=f * s, Rq_wheel=f * s))[0] for f in (0.7, 1.0, 1.5)]
    assert np.all(np.diff(peaks) > 0)


def test_wet_peak_rises_with_load():
    from wheelrail.normal import solve_contact

    peaks = [_peak(solve_contact(N), 300.0)[0] for N in (40e3, 68.67e3, 100e3)]
    assert np.all(np.diff(peaks) > 0)


@pytest.mark.parametrize("speed_kmh", [50.0, 300.0])
def test_wet_never_exceeds_the_dry_rail(kp_contact, speed_kmh):
    _, wet = _peak(kp_contact, speed_kmh)
    dry = creep_table(ModelSetup("ecf", params="dry", **GRID), XI, speed_kmh / 3.6, kp_contact)
    assert np.all(wet.mu <= dry.mu)


def test_the_engines_agree(kp_contact):
    law = _law(load_share="greenwood-tripp", gt_constant=2e-3)
    for engine in ("numba", "numpy"):
        ds = creep_table(ModelSetup("mixed", params=law, options={"engine": engine}, **GRID), [0.004, 0.04, 0.2],
                         300 / 3.6, kp_contact)  # fmt: skip
        if engine == "numba":
            ref = ds.mu
    np.testing.assert_allclose(ds.mu, ref, rtol=2e-3)


def test_the_mixed_model_refuses_another_law():
    with pytest.raises(InputError, match='law = "mixed"'):
        ModelSetup("mixed", params="wet").resolve()


def test_an_unbound_mixed_law_says_so():
    with pytest.raises(InputError, match="bound to a contact"):
        _law()(6e8, 25.0, 0.0, 83.3)


def test_bad_mixed_coefficients_are_refused():
    with pytest.raises(InputError, match="gamma_limit"):
        _law(gamma_limit=0.5, mu_boundary=0.3)
    with pytest.raises(InputError, match="gt_constant"):
        _law(load_share="greenwood-tripp")
    with pytest.raises(InputError, match="valid: gaussian, greenwood-tripp"):
        _law(load_share="tallian")


@pytest.fixture(scope="module")
def mixed_curve(kp_contact):
    from wheelrail.calibration.features import WET_XI

    return creep_curve("mixed", WET_XI, 300 / 3.6, kp_contact, params="wet-mixed")


def test_mixed_set_reproduces_fig8_features(mixed_curve, assert_fig8_features):
    # the paper's Fig. 8 with the tolerances of the wet set's test (the check: tests/tangential/conftest.py)
    assert_fig8_features(mixed_curve)


def test_a_users_rail_in_a_set_that_extends_wet_mixed(kp_contact, tmp_path):
    """The inputs a user knows, in a file: a starved (damp) film is thinner and grips more; a water-oxide paste is
    more viscous, its film thicker, and grips less (Beagley & Pritchard 1975: the oxide paste's low adhesion)."""
    base = _peak(kp_contact, 300.0)[0]
    peaks = {}
    for name, line in (("damp", "supply = 0.5"), ("paste", "viscosity_factor = 5.0")):
        f = tmp_path / f"{name}.toml"
        f.write_text(f'extends = "wet-mixed"\ndescription = "{name}"\n[coefficients]\n{line}\n')
        peaks[name] = _peak(kp_contact, 300.0, law=ParameterSet(str(f)).law())[0]
    assert peaks["damp"] > base > peaks["paste"]
