import numpy as np
import pytest

from wheelrail import _validate as check
from wheelrail.errors import InputError


@pytest.mark.parametrize("v", [3, 3.0, np.int64(3), np.int32(3), np.float32(3.0), np.float64(3.0), np.array(3.0)])
def test_any_real_scalar_is_accepted(v):
    assert check.positive("x", v, "m") == 3.0
    assert isinstance(check.positive("x", v, "m"), float)


@pytest.mark.parametrize("v", [True, None, "3", 3 + 0j, np.array([3.0]), [3.0]])
def test_non_real_values_are_refused_with_the_name_and_unit(v):
    with pytest.raises(InputError, match=r"x=.* must be a real number \[m\]"):
        check.positive("x", v, "m")


def test_ranges_and_choices():
    with pytest.raises(InputError, match=r"\(0, 1\]"):
        check.in_range("eps", 0.0, 0.0, 1.0, low_open=True)
    with pytest.raises(InputError, match="valid: a, b"):
        check.choice("mode", "c", ("a", "b"))
    assert check.whole("n", np.int64(4), 1) == 4
    with pytest.raises(InputError, match="whole number"):
        check.whole("n", 4.0, 1)
    with pytest.raises(InputError, match="absolute zero"):
        check.temperature("T", -300.0)
