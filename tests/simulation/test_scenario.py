import math

import numpy as np
import pytest

from wheelrail.errors import InputError
from wheelrail.simulation import (
    BrakingScenario,
    CallableProgramme,
    ContactSetup,
    ModelSetup,
    RiseHoldFallProgramme,
    SineProgramme,
    TabulatedProgramme,
    programme_from_name,
)


def test_speed_profile_fig7():
    sc = BrakingScenario()
    # the paper's Fig. 7: 300 km/h, 0.75 m/s^2 for 10 s ends at 273 km/h
    assert sc.vehicle_speed(10.0) * 3.6 == pytest.approx(273.0, abs=1e-9)
    assert len(sc.times) == 1001
    assert ContactSetup().wheel_load == pytest.approx(68670.0)  # 14 t axle, g = 9.81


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
        (dict(initial_speed=np.float32(80.0), time_step=20.0), "time step"),
        (dict(time_step=20.0), "time step"),
        (dict(ambient_temperature=-300.0), "absolute zero"),
    ],
)
def test_bad_scenarios(kw, needle):
    with pytest.raises(InputError, match=needle):
        BrakingScenario(**kw)


@pytest.mark.parametrize(
    "cls,kw,needle",
    [
        (ContactSetup, dict(wheel_load=0.0), "wheel load"),
        (ContactSetup, dict(wheel_load=True), "real number"),
        (ContactSetup, dict(method="analyn"), "valid: hertz, kp, kpec"),
        (ModelSetup, dict(model="contact"), "valid: ecf, mixed, fastsim, exact, polach"),
        (ModelSetup, dict(nx=1), "nx"),
        (ModelSetup, dict(thermal_memory="yes"), "true or false"),
    ],
)
def test_bad_setups(cls, kw, needle):
    with pytest.raises(InputError, match=needle):
        cls(**kw)


def test_numpy_scalars_are_accepted_everywhere():
    # one validation rule: any real numpy scalar passes (the review found np.int64/np.float32 refused or silently
    # degraded at different doors)
    sc = BrakingScenario(initial_speed=np.float32(80.0), deceleration=np.int64(1), time_step=np.float64(0.1))
    ct = ContactSetup(wheel_load=np.int64(68670))
    assert sc.initial_speed == pytest.approx(80.0) and ct.wheel_load == 68670.0
    nc = ct.solve()
    assert nc.hertz is not None  # the Hertz reference is kept for any real scalar
    md = ModelSetup(nx=np.int64(30), ny=np.int32(8))
    assert (md.nx, md.ny) == (30, 8)


def test_bad_programmes(tmp_path):
    with pytest.raises(InputError):
        SineProgramme(1.2)
    with pytest.raises(InputError):
        programme_from_name("zigzag")
    f = tmp_path / "bad.csv"
    f.write_text("time [s],creepage [%]\n0,0\n1,abc\n")
    with pytest.raises(InputError, match="bad.csv:3"):
        TabulatedProgramme.from_csv(f)


# ------------------------------------------------------------------ programme CSVs say what they read (issue 11)
def _prog(tmp_path, text, name="p.csv", encoding="utf-8"):
    f = tmp_path / name
    f.write_text(text, encoding=encoding)
    return f


@pytest.mark.parametrize(
    "header,factor",
    [("time [s],creepage [%]", 0.01), ("t_s,creepage_pct", 0.01), ("time [s],creepage [-]", 1.0),
     ("time (ms),xi (%)", 0.01)],
)  # fmt: skip
def test_programme_columns_are_read_in_the_unit_their_header_states(tmp_path, header, factor):
    t_scale = 1e-3 if "ms" in header else 1.0
    p = TabulatedProgramme.from_csv(_prog(tmp_path, f"{header}\n0,0\n{5 / t_scale:g},0.2\n{10 / t_scale:g},0\n"))
    assert p.duration == pytest.approx(10.0)
    assert float(p.creepage(5.0)) == pytest.approx(0.2 * factor)
    assert "as" in p.describe()  # which column and unit was read


@pytest.mark.parametrize("header", ["time,creepage", "time [s],creepage", "time [s],creepage [mm]"])
def test_an_ambiguous_programme_header_is_refused(tmp_path, header):
    with pytest.raises(InputError, match="p.csv:1: column .* states"):
        TabulatedProgramme.from_csv(_prog(tmp_path, f"{header}\n0,0\n10,0.1\n"))


def test_a_programme_with_a_byte_order_mark_reads_its_header(tmp_path):
    p = TabulatedProgramme.from_csv(_prog(tmp_path, "time [s],creepage [%]\n0,0\n10,5\n", encoding="utf-8-sig"))
    assert float(p.creepage(10.0)) == pytest.approx(0.05)


def test_programme_errors_name_the_files_own_line(tmp_path):
    f = _prog(tmp_path, "# comment\n\nt_s,creepage_pct\n0,0\n1,abc\n")
    with pytest.raises(InputError, match="p.csv:5:"):
        TabulatedProgramme.from_csv(f)


def test_a_missing_programme_file_is_named_as_missing(tmp_path):
    with pytest.raises(InputError, match="not found"):
        programme_from_name(str(tmp_path / "missing.csv"))
    f = _prog(tmp_path, "0,0\n10,5\n", name="prog.dat")  # any existing file is read, whatever its extension
    assert programme_from_name(str(f)).duration == 10.0


@pytest.mark.parametrize("dt", [0.6, 0.013, 3.0])
def test_a_time_step_that_does_not_divide_the_duration_is_refused(dt):
    with pytest.raises(InputError, match="does not divide the duration"):
        BrakingScenario(time_step=dt)


@pytest.mark.parametrize("dt", [0.5, 0.01, 0.025, 1 / 3])
def test_time_steps_that_divide_the_duration_end_with_the_programme(dt):
    sc = BrakingScenario(time_step=dt)
    assert sc.times[-1] == pytest.approx(sc.duration, abs=1e-9)


def test_contact_on_builtin_profiles_is_solved_once_and_files_each_time(tmp_path):
    # a sweep's cases often share their contact: an equal set-up on built-in profiles gets the same (immutable)
    # solution, equal to a fresh solve; a profile from a file is read again, so an edit of the file is seen
    import shutil
    from importlib import resources

    from wheelrail.simulation import ContactSetup

    a, b = ContactSetup(dy=1e-3), ContactSetup(dy=1e-3)
    assert a.solve() is b.solve()
    fresh = a._solve()
    assert fresh is not a.solve() and fresh.load == a.solve().load and fresh.approach == a.solve().approach
    assert ContactSetup(dy=2e-3).solve().main.width != a.solve().main.width
    src = resources.files("wheelrail.profiles") / "data" / "MBench_S1002_v3.prw"
    wheel = tmp_path / "wheel.prw"
    shutil.copyfile(str(src), wheel)
    f1 = ContactSetup(wheel=str(wheel)).solve()
    assert ContactSetup(wheel=str(wheel)).solve() is not f1
    assert f1.approach == ContactSetup().solve().approach  # the same profile as the built-in S1002
    # the exact method's solutions are large: not kept
    assert (
        ContactSetup(method="exact", element_size=1e-3).solve()
        is not ContactSetup(method="exact", element_size=1e-3).solve()
    )
