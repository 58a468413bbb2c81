"""Each set's stated range of validity is where its calibrated shape holds, and runs outside it say so
(``[validity]`` of the parameter files; docs/tangential.md)."""

import json

import numpy as np
import pytest

from wheelrail.errors import InputError
from wheelrail.parameters import ParameterSet, parameter_sets, validity_notes
from wheelrail.simulation import creep_table

XI = np.concatenate([np.arange(0.001, 0.1, 0.001), np.arange(0.105, 0.301, 0.005)])


def _fig8_shape(name, speed_kmh, entry_C):
    """The Fig. 8 shape: a first peak A (ξ ≤ 1.5 %), a dip B after it and a second peak C (2.5-10 %) with
    A − B ≥ 0.002 and C − B ≥ 0.01."""
    mu = np.asarray(creep_table("ecf", XI, speed_kmh / 3.6, params=name, entry_temperature=entry_C).mu)
    ia = int(np.argmax(np.where(XI <= 0.015, mu, -1.0)))
    ic = int(np.argmax(np.where((XI >= 0.025) & (XI <= 0.10), mu, -1.0)))
    b = mu[ia : ic + 1].min()
    return mu[ia] - b >= 0.002 and mu[ic] - b >= 0.01


@pytest.mark.parametrize("name", ["wet", "wet-film"])
def test_the_shape_holds_at_the_corners_of_the_stated_range(name):
    band = ParameterSet(name).validity
    for v in band["speed_kmh"]:
        for T in band["entry_temperature_C"]:
            assert _fig8_shape(name, v, T), (name, v, T)


def test_and_not_beyond_it():
    # wet-film: the dip vanishes at lower speed
    assert not _fig8_shape("wet-film", 200.0, 25.0)


def _features(name, speed_kmh, entry_C, **options):
    from wheelrail.calibration.features import WET_XI, wet_features
    from wheelrail.simulation.setup import ModelSetup

    ds = creep_table(ModelSetup("ecf", name, options=options or None), WET_XI, speed_kmh / 3.6,
                     entry_temperature=entry_C)  # fmt: skip
    return wet_features(np.asarray(ds.creepage), np.asarray(ds.mu))


@pytest.mark.parametrize("name", ["wet", "wet-film"])
def test_no_wet_set_loses_its_adhesion_on_a_warm_rail(name):
    """Softening counted from the water's temperature (the default): on a 60 °C rail the curve is the 25 °C one;
    counted from the law's fixed 25 °C (the old behaviour) wet loses its first peak and dip, wet-film its
    adhesion."""
    warm, cold = _features(name, 300.0, 60.0), _features(name, 300.0, 25.0)
    for k in ("A", "B", "C", "D"):
        assert warm[k][1] == pytest.approx(cold[k][1], abs=1e-9)
    old = _features(name, 300.0, 60.0, softening_reference="law")
    if name == "wet":
        assert old["B"] is None and old["C"] is None
    else:
        assert max(p[1] for p in old.values() if p is not None) < 0.5 * cold["C"][1]


@pytest.mark.parametrize("name", ["wet", "wet-film"])
def test_the_temperature_band_is_where_the_water_physics_stays_within_the_calibration(name):
    """wet and wet-film know nothing of the water's temperature; their band is where the mixed-lubrication set's
    Fig. 8 features (the same target, with water's viscosity) move by less than the calibration's ±0.005 from
    their 25 °C values, and beyond it by more."""
    lo, hi = ParameterSet(name).validity["entry_temperature_C"]
    ref = _features("wet-mixed", 300.0, 25.0)

    def worst(T):
        f = _features("wet-mixed", 300.0, T)
        return max(abs(f[k][1] - ref[k][1]) if f[k] is not None else 1.0 for k in ("A", "B", "C", "D"))

    assert worst(lo) < 0.005 and worst(hi) < 0.005
    assert worst(lo - 5.0) > 0.005 and worst(hi + 5.0) > 0.005


def test_every_wet_set_states_a_temperature_band_or_why_not():
    for name in parameter_sets("ecf"):
        if name.startswith("wet"):
            v = ParameterSet(name).validity
            assert "entry_temperature_C" in v or "no temperature band" in v["basis"], name


def test_a_run_outside_says_so():
    inside = creep_table("ecf", [0.02], 300 / 3.6, params="wet-film", entry_temperature=25.0)
    assert json.loads(inside.attrs["validity_notes"]) == []
    outside = creep_table("ecf", [0.02], 100 / 3.6, params="wet-film", entry_temperature=25.0)
    (note,) = json.loads(outside.attrs["validity_notes"])
    assert "250-350 km/h" in note and "100 km/h" in note
    assert validity_notes({}, "dry", speed_kmh=1.0) == []  # no stated range: nothing to say


def test_a_malformed_range_is_refused(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text('extends = "wet"\ndescription = "x"\n[validity]\nspeed_kmh = [300.0, 100.0]\n')
    with pytest.raises(InputError, match="low < high"):
        ParameterSet(str(f))
