import math

import numpy as np
import pytest

from wheelrail.braking import (
    BrakingScenario,
    CallableProgramme,
    RiseHoldFallProgramme,
    SineProgramme,
    TabulatedProgramme,
    programme_from_name,
)
from wheelrail.errors import InputError


def test_speed_profile_fig7():
    sc = BrakingScenario.paper(300)
    # 300 km/h, 0.75 m/s^2 for 10 s ends at 273 km/h (spec README)
    assert sc.speed(10.0) * 3.6 == pytest.approx(273.0, abs=1e-9)
    assert len(sc.times) == 1001
    assert sc.wheel_load == pytest.approx(68670.0)


@pytest.mark.parametrize("form", ["sine", "cosine"])
def test_trigonometric_programme_shape(form):
    p = SineProgramme(0.30, 10.0, form)
    t = np.linspace(0, 10, 2001)
    x = p(t)
    assert x[0] == pytest.approx(0.0, abs=1e-15) and x[-1] == pytest.approx(0.0, abs=1e-15)
    assert x.max() == pytest.approx(0.30) and t[np.argmax(x)] == pytest.approx(5.0)
    assert np.allclose(x, x[::-1])
    if form == "sine":  # rises linearly from t = 0
        assert p(0.01) == pytest.approx(0.30 * math.pi * 0.001, rel=1e-4)
    else:
        assert p(0.01) < 1e-5


def test_eq23_standin_cap_and_scale():
    full = RiseHoldFallProgramme(0.30)
    cap = RiseHoldFallProgramme(0.30, limit=0.15)
    scale = RiseHoldFallProgramme(0.30, limit=0.15, limit_mode="scale")
    t = np.linspace(0, 10, 1001)
    assert full(t).max() == pytest.approx(0.30)
    assert np.all(full(t)[(t >= 3) & (t <= 7)] == pytest.approx(0.30))
    c = cap(t)
    assert c.max() == pytest.approx(0.15) and np.all(c <= 0.15)
    dwell = t[c >= 0.15 - 1e-12]
    assert dwell[0] < 3.0 and dwell[-1] > 7.0  # the capped programme dwells at the limit longer than the hold
    assert np.allclose(scale(t), full(t) / 2)


def test_csv_programme_roundtrip(tmp_path):
    t = np.linspace(0, 4, 41)
    prog = TabulatedProgramme(tuple(t), tuple(0.1 * np.sin(np.pi * t / 4)))
    f = tmp_path / "prog.csv"
    prog.to_csv(f)
    back = TabulatedProgramme.from_csv(f)
    assert back.duration == 4.0
    assert np.allclose(back(t), prog(t), atol=1e-15)
    assert programme_from_name(str(f)).duration == 4.0


def test_callable_programme():
    p = CallableProgramme(lambda s: 0.01 * s, duration=2.0)
    assert p(1.5) == pytest.approx(0.015)
    bad = CallableProgramme(lambda s: 2.0, duration=1.0)
    with pytest.raises(InputError):
        bad(np.array([0.5]))


@pytest.mark.parametrize(
    "kw,needle",
    [
        (dict(deceleration=9.0), "stops the train"),
        (dict(initial_speed=-1.0), "initial_speed"),
        (dict(wheel_load=0.0), "wheel_load"),
        (dict(time_step=20.0), "time step"),
    ],
)
def test_bad_scenarios(kw, needle):
    with pytest.raises(InputError, match=needle):
        BrakingScenario(**kw)


def test_bad_programmes(tmp_path):
    with pytest.raises(InputError):
        SineProgramme(1.2)
    with pytest.raises(InputError):
        programme_from_name("zigzag")
    f = tmp_path / "bad.csv"
    f.write_text("t_s,creepage_pct\n0,0\n1,abc\n")
    with pytest.raises(InputError, match="bad.csv:3"):
        TabulatedProgramme.from_csv(f)
