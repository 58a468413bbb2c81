import numpy as np
import pytest

from wheelrail.errors import InputError
from wheelrail.tangential import RollingState


def test_one_creepage_definition_and_its_relatives():
    # docs/glossary.md: xi = w/v, w = v - v_w, V = (v + v_w)/2, xi_K = w/V = xi/(1 - xi/2)
    s = RollingState.from_creepage(83.3, 0.30)
    assert s.wheel_speed == pytest.approx(0.7 * 83.3)
    assert s.sliding_speed == pytest.approx(0.3 * 83.3)
    assert s.rolling_speed == pytest.approx(0.85 * 83.3)
    assert s.creepage == pytest.approx(0.30)
    assert s.kalker_creepage == pytest.approx(0.30 / (1 - 0.15))
    traction = RollingState(80.0, 84.0)
    assert traction.creepage < 0 and traction.sliding_speed < 0


def test_kalker_constructor_round_trips():
    for xk in (-0.5, -1e-6, 0.0, 0.02, 1.2):
        s = RollingState.from_kalker_creepage(30.0, xk, lateral_creepage=0.01, spin=0.2)
        assert s.kalker_creepage == pytest.approx(xk, abs=1e-15)
        assert s.rolling_speed == pytest.approx(30.0)
        assert (s.lateral_creepage, s.spin) == (0.01, 0.2)


@pytest.mark.parametrize(
    "call,needle",
    [
        (lambda: RollingState(-1.0, 1.0), "vehicle_speed"),
        (lambda: RollingState(1.0, 0.0), "wheel_speed"),
        (lambda: RollingState(None, 1.0), "real number"),
        (lambda: RollingState(np.array([1.0, 2.0]), 1.0), "real number"),
        (lambda: RollingState.from_creepage(80.0, 1.0), "creepage"),
        (lambda: RollingState.from_creepage(80.0, np.nan), "finite"),
        (lambda: RollingState.from_kalker_creepage(80.0, 2.5), "Kalker"),
    ],
)
def test_bad_states(call, needle):
    with pytest.raises(InputError, match=needle):
        call()


def test_numpy_scalars_are_real_numbers():
    s = RollingState(np.float32(80.0), np.int64(79))
    assert isinstance(s.vehicle_speed, float) and s.sliding_speed == pytest.approx(1.0)
