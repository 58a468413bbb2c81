"""The one boundary of user units: fields -> set-ups, defaults from the set-ups themselves."""

from pathlib import Path

import pytest

from wheelrail.errors import InputError
from wheelrail.inputs import FIELDS, field_defaults, setup_from_fields
from wheelrail.simulation import BrakingScenario, ContactSetup, ModelSetup
from wheelrail.studies import SWEEP_FIELDS, SweepSpec


def test_no_fields_is_the_paper_case():
    sc, ct, md = setup_from_fields({})
    assert sc == BrakingScenario() and md == ModelSetup()
    assert ct.wheel_load == ContactSetup().wheel_load and ct.method == "kp"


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
    assert ct.wheel_load == pytest.approx(1e4) and ct.dy == pytest.approx(5e-4) and ct.roll == pytest.approx(1e-3)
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
    assert ct.wheel_load == pytest.approx(16e3 * 9.81 / 2)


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


EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

#: fields that need a companion to mean anything (the combination is otherwise refused)
_COMPANION = {
    "element_mm": {"method": "exact"},
    "patch_separation_mm": {"method": "exact"},
    "target_creepage_pct": {"controller": "ideal"},
    "radar_noise_mps": {"radar": True},
    "epsilon": {"method": "kp"},
    "speed_kmh": {"deceleration_mps2": 0.0},  # (a slow train must not stop before the run ends)
    "sand_effect": {"sand_axles": "1", "track": str(EXAMPLES / "contaminated-patch.toml")},
}


def _build(name, value):
    from wheelrail.inputs import stop_from_fields

    f = {name: value, **_COMPANION.get(name, {})}
    if name == "time_step_s":
        f.update(duration_s=10 * value, deceleration_mps2=0.0)  # (ten whole steps)
    if name == "duration_s":
        f.update(time_step_s=value / 400, deceleration_mps2=0.0)  # (the step must divide the duration)
    if FIELDS[name].group == "curve":
        from wheelrail.inputs import curve_from_fields

        return curve_from_fields({name: [value]})
    if FIELDS[name].group == "scenario":
        return setup_from_fields({**f, "programme": "eq23"} if name == "limit_pct" else f)
    return stop_from_fields(f)


_RANGED = [k for k, f in FIELDS.items() if f.low is not None and f.type in (int, float)]


@pytest.mark.parametrize("name", _RANGED)
def test_a_fields_range_is_the_one_the_setups_accept(name):
    """Probe M1/M3 (bad-input round 3): the fields' ranges and the dataclasses' disagreed, so a user told "(0, 20)"
    was refused at 6 with an SI message. Every value inside a field's range is accepted by the set-up objects, and
    every value outside it is refused by the field check, in the field's own unit."""
    f = FIELDS[name]
    br = f.brackets()
    span = f.high - f.low
    if f.type is int:
        inside, outside = (f.low, f.high), (f.low - 1, f.high + 1)
    else:
        eps = 1e-9 * span
        inside = (f.low + (eps if br[0] == "(" else 0.0), f.high - (eps if br[1] == ")" else 0.0))
        outside = (f.low - (0.0 if br[0] == "(" else eps), f.high + (0.0 if br[1] == ")" else eps))
    for v in inside:
        _build(name, v)  # raises if a set-up object refuses a value the field allows
    for v in outside:
        with pytest.raises(InputError) as err:
            _build(name, v)
        assert str(err.value).startswith(f"{name} ("), str(err.value)  # the field check, in the field's unit
