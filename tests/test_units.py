import math

import pytest

from wheelrail.errors import InputError
from wheelrail.units import parse_length, parse_load, parse_range, parse_slope


@pytest.mark.parametrize(
    "text,value",
    [
        ("68670", 68670.0),
        ("68.67kN", 68670.0),
        ("14t-axle", 68670.0),
        ("7t", 68670.0),
        ("0.06867MN", 68670.0),
        (1000, 1000.0),
    ],
)
def test_parse_load(text, value):
    assert parse_load(text) == pytest.approx(value)


@pytest.mark.parametrize("text", ["0", "-5kN", "nan", "inf", "12 parsecs", "kN", ""])
def test_bad_load_text(text):
    with pytest.raises(InputError):
        parse_load(text)


def test_lengths_and_slopes():
    assert parse_length("460") == pytest.approx(0.46)
    assert parse_length("0.46m") == pytest.approx(0.46)
    assert parse_length("inf", "m") == math.inf
    assert parse_slope("1:40") == pytest.approx(0.025)
    assert parse_slope("0") == 0.0
    with pytest.raises(InputError):
        parse_slope("steep")


def test_range():
    assert parse_range("0:1:0.25") == pytest.approx([0, 0.25, 0.5, 0.75, 1.0])
    assert parse_range("1,2,5") == [1.0, 2.0, 5.0]
    with pytest.raises(InputError):
        parse_range("3:1:1")
