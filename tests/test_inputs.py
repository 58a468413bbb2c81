"""The one boundary of user units: fields -> set-ups, defaults from the set-ups themselves."""

import pytest

from wheelrail.errors import InputError
from wheelrail.inputs import FIELDS, field_defaults, setup_from_fields
from wheelrail.simulation import BrakingScenario, ContactSetup, ModelSetup
from wheelrail.studies import SWEEP_FIELDS, SweepSpec


def test_no_fields_is_the_paper_case():
    sc, ct, md = setup_from_fields({})
    assert sc == BrakingScenario() and md == ModelSetup()
    assert ct.normal_load == ContactSetup().normal_load and ct.method == "kp"


def test_units_are_converted_once():
    sc, ct, md = setup_from_fields(
        {
            "speed_kmh": 360.0,
            "max_creepage_pct": 15.0,
            "programme": "eq23",
            "limit_pct": 2.0,
            "load": "10kN",
            "dy_mm": 0.5,
            "roll_mrad": 1.0,
            "gauge_mm": "1437",
            "cant": "1:20",
            "nx": 50,
            "max_iterations": 9,
        }
    )
    assert sc.initial_speed == pytest.approx(100.0)
    assert sc.programme.max_creepage == pytest.approx(0.15) and sc.programme.limit == pytest.approx(0.02)
    assert ct.normal_load == pytest.approx(1e4) and ct.dy == pytest.approx(5e-4) and ct.roll == pytest.approx(1e-3)
    assert ct.track.gauge == pytest.approx(1.437) and ct.track.cant == pytest.approx(0.05)
    assert md.nx == 50 and md.options == {"max_iterations": 9}


def test_defaults_are_read_from_the_setups():
    d = field_defaults()
    assert set(d) == set(FIELDS)
    assert d["speed_kmh"] == pytest.approx(BrakingScenario().initial_speed * 3.6)
    assert d["axle_load_t"] == pytest.approx(14.0)
    assert d["nx"] == ModelSetup().nx


def test_a_sweep_case_and_the_api_build_the_same_setups():
    spec = SweepSpec({"base": {"speed_kmh": 200.0, "axle_load_t": 16.0, "method": "kpec"}})
    (case,) = spec.cases()
    assert set(case) == set(SWEEP_FIELDS)
    sc, ct, md = setup_from_fields(case)
    assert sc.initial_speed == pytest.approx(200 / 3.6) and ct.method == "kpec"
    assert ct.normal_load == pytest.approx(16e3 * 9.81 / 2)


@pytest.mark.parametrize(
    "fields,needle",
    [
        ({"speed": 300}, "unknown field 'speed'"),
        ({"nx": 2.5}, "whole number"),
        ({"thermal_memory": "yes"}, "true or false"),
        ({"load": "10kN", "axle_load_t": 14.0}, "not both"),
        ({"semi_axes_mm": "6"}, "semi-axes"),
        ({"limit_mode": "clip"}, "limit mode"),
    ],
)
def test_bad_fields(fields, needle):
    with pytest.raises(InputError, match=needle):
        setup_from_fields(fields)


# ------------------------------------------------------------------ ranges in the user's units (issue 11)
@pytest.mark.parametrize(
    "field,value,needle",
    [
        ("speed_kmh", -300.0, "speed_kmh (initial vehicle speed) = -300 km/h is outside (0, 1000) km/h"),
        ("speed_kmh", 1e6, "outside (0, 1000) km/h"),
        ("max_creepage_pct", 150.0, "= 150 % is outside (0, 100) %"),
        ("nx", 1000000, "nx (cells per strip) = 1000000 is outside [2, 5000]"),
        ("ny", 0, "is outside [1, 2000]"),
        ("dy_mm", 101.0, "outside [-100, 100] mm"),
    ],
)
def test_field_ranges_are_checked_in_the_fields_units(field, value, needle):
    with pytest.raises(InputError) as err:
        setup_from_fields({field: value})
    assert needle in str(err.value)
    with pytest.raises(InputError) as err:  # a sweep spec is checked when it is loaded, in the same words
        SweepSpec({"vary": {field: [value]}})
    assert needle in str(err.value)


def test_a_spec_that_names_one_case_twice_is_refused():
    with pytest.raises(InputError, match="lists 300.0 more than once"):
        SweepSpec({"vary": {"speed_kmh": [300, 300.0, 300]}})
    with pytest.raises(InputError, match="zip"):
        SweepSpec({"zip": {"speed_kmh": [300, 300], "params": ["wet", "wet"]}})
