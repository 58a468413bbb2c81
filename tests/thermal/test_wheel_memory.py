import math

import pytest

from wheelrail.materials import STEEL
from wheelrail.thermal import WheelThermalMemory, entry_temperature, heat_partition


def test_wheel_memory_constant_flux():
    # constant power into the wheel: T = T0 + 2 q sqrt(t)/(sqrt(pi) beta)
    m = WheelThermalMemory(25.0, 0.46, 0.02)
    P = 5e3
    for k in range(1, 101):
        m.add(0.01 * k, P)
    q = P / (2 * math.pi * 0.46 * 0.02)
    assert m.temperature(1.0) == pytest.approx(25 + 2 * q * 1.0 / (math.sqrt(math.pi) * STEEL.effusivity), rel=1e-12)


def test_entry_temperature_mixes_with_the_partition():
    # docs/model.md Eq. 6.3: equal speeds and steels give the mean; the wheel weighs less when it is slower
    assert entry_temperature(45.0, 25.0, heat_partition(80.0, 80.0)) == pytest.approx(35.0)
    a = float(heat_partition(0.7 * 80.0, 80.0))
    assert a < 0.5
    assert entry_temperature(45.0, 25.0, a) == pytest.approx(25.0 + 20.0 * a)


def test_entry_temperature_scalars_and_arrays_agree():
    # a time step's plain floats take a shortcut past numpy: the same numbers as the array path, element by element
    import numpy as np

    tw, tr, a = np.array([45.0, 130.5, 25.0]), np.array([25.0, 31.25, 80.0]), np.array([0.5, 0.4137, 0.9])
    arrays = entry_temperature(tw, tr, a)
    scalars = [entry_temperature(float(x), float(y), float(z)) for x, y, z in zip(tw, tr, a)]
    assert all(type(s) is float for s in scalars)
    assert np.array_equal(arrays, scalars)
