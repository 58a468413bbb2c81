import csv
import math

import numpy as np
import pytest

from wheelrail.errors import InputError
from wheelrail.materials import STEEL, combined_elastic
from wheelrail.normal import hertz_patch
from wheelrail.normal.hertz import HertzSolution
from wheelrail.thermal import constant_flux_temperature, flash_temperature, heat_partition, kernel_constant


def test_constant_flux_matches_analytic():
    # 2 q sqrt(t)/sqrt(pi lambda rho c) for each body: with t = s/v and equal speeds, the kernel form
    q, v = 2e8, 50.0
    s = (np.arange(200) + 0.5) * 5e-5
    T = flash_temperature(np.full(200, q), 5e-5, v, v)
    beta = STEEL.effusivity
    t = s / v
    one_body = 2 * (q / 2) * np.sqrt(t) / math.sqrt(math.pi) / beta  # each body takes half of q
    assert np.allclose(T, one_body, rtol=1e-12)
    assert np.allclose(T, constant_flux_temperature(q, s, v, v), rtol=1e-12)


def test_partition_speed_dependence():
    assert heat_partition(80.0, 80.0) == pytest.approx(0.5)
    # docs/model.md §6.2: at 30 % braking creepage vw = 0.7 v0 -> alpha = 0.456
    assert heat_partition(0.7 * 83.33, 83.33) == pytest.approx(0.456, abs=5e-4)
    assert heat_partition(10.0, 20.0, mode="effusivity") == pytest.approx(0.5)
    with pytest.raises(InputError):
        heat_partition(-1.0, 10.0)


def test_equal_surface_temperatures():
    # the partition makes the wheel and rail temperature rises equal: alpha q/(beta sqrt(vw)) = (1-alpha) q/(...)
    vw, v0 = 60.0, 83.3
    a = heat_partition(vw, v0)
    assert a / math.sqrt(vw) == pytest.approx((1 - a) / math.sqrt(v0), rel=1e-12)
    assert kernel_constant(vw, v0) == pytest.approx(2 * a / (math.sqrt(math.pi) * STEEL.effusivity * math.sqrt(vw)))


def _ertz_case(nx, ny, own_weight):
    a, b, n = 5.88e-3, 10.54e-3, 1e5
    h = HertzSolution(a=a, b=b, p0=1.5 * n / (math.pi * a * b), approach=0, load=n, A=0, B=0)
    g = hertz_patch(h, combined_elastic()).grid(nx, ny)
    q = 0.3 * g.pressure[:, ::-1] * 1.0  # full sliding at 1 m/s, mu = 0.3
    return flash_temperature(q, g.dx, 29.5, 30.5, own_weight=own_weight).max()


def test_ertz_knothe_full_sliding(reference_dir):
    # Validation: CONTACT ertz_temperature case 1 (Ertz & Knothe 2002 geometry) prints 166.8 C on its dx =
    # 0.2 mm grid, with its cell self-weight 2 sqrt(dx/2). The exact piecewise-constant kernel gives the
    # continuum value 150.3 C on any grid (docs/model.md §6.4); with CONTACT's weighting the maximum falls from
    # ~164 C at dx = 0.2 mm towards 150 C as dx -> 0.
    with open(reference_dir / "ertz_temperature_ref.csv") as fh:
        case1 = next(csv.DictReader(fh))
    assert float(case1["tmax"]) == 166.8
    for nx in (59, 200, 600):
        assert _ertz_case(nx, 45, 1.0) == pytest.approx(150.3, abs=0.5)
    contact_like = [_ertz_case(nx, 45, 2.0) for nx in (59, 200, 1000)]
    assert contact_like[0] == pytest.approx(164.4, abs=1.0)
    assert contact_like[0] > contact_like[1] > contact_like[2] > 150.3
    assert float(case1["tmax"]) > contact_like[0]


def test_effusivity_partition_uses_the_rolling_speed_as_contact():
    # docs/model.md §6.3: CONTACT's kernel for a fixed partition has the rolling speed V = (v_w + v_0)/2
    import math

    from wheelrail.materials import STEEL

    vw, v0 = 0.775 * 80.0, 80.0
    alpha = float(heat_partition(vw, v0, mode="effusivity"))
    K = kernel_constant(vw, v0, mode="effusivity")
    assert alpha == pytest.approx(0.5)
    assert K == pytest.approx(2 * alpha / (math.sqrt(math.pi) * STEEL.effusivity * math.sqrt(0.5 * (vw + v0))))
    # within a few per cent of the equal-temperature partition (the default) at 22.5 % creepage
    assert K / kernel_constant(vw, v0) == pytest.approx(1.0, abs=0.02)


def test_the_heat_partition_registry_and_the_loop_kernel_share_the_codes():
    # the closed loop's compiled kernel numbers the rules; the registry entry carries the number it means
    import wheelrail.dynamics._records as rec
    from wheelrail.thermal.flash import HEAT_PARTITIONS, heat_partition

    codes = {name: HEAT_PARTITIONS[name].info["code"] for name in HEAT_PARTITIONS}
    assert codes == {"speed": rec.HP_SPEED, "effusivity": rec.HP_EFFUSIVITY, "half": rec.HP_HALF}
    assert float(heat_partition(10.0, 10.0, mode="half")) == 0.5
    from wheelrail.errors import InputError

    with pytest.raises(InputError, match="valid: speed, effusivity, half"):
        heat_partition(10.0, 10.0, mode="quarter")
