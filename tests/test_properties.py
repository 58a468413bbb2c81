"""Property-based tests over the valid input ranges (hypothesis)."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from wheelrail.normal import solve_contact
from wheelrail.parameters import ParameterSet
from wheelrail.tangential import RollingState
from wheelrail.tangential.ecf import ecf
from wheelrail.tangential.fastsim import fastsim
from wheelrail.tangential.friction import FrictionLaw

WET = ParameterSet("wet")
WET_LAW = WET.law()
MU_BOUND = max(WET.coefficients["a2_wet"], WET.coefficients["a2_dry"])  # tau <= tau_c2 <= p max(a2)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    load_kn=st.floats(1.0, 200.0),
    creepage=st.floats(0.0, 0.99),
    speed_kmh=st.floats(1.0, 500.0),
    traction=st.booleans(),
)
def test_ecf_is_finite_signed_and_bounded(load_kn, creepage, speed_kmh, traction):
    nc = solve_contact(load_kn * 1e3)
    p = nc.main
    g = p.grid(30, 8)
    v = speed_kmh / 3.6
    v0, vw = (v, v * (1 - creepage)) if not traction else (v * (1 - creepage), v)
    state = RollingState(v0, vw)
    r = ecf(g, p.flexibilities, state, WET_LAW)
    assert math.isfinite(r.mu) and np.all(np.isfinite(r.tau_x)) and np.all(np.isfinite(r.temperature))
    if state.sliding_speed == 0:  # creepage 0, or one too small to change the wheel speed in floating point
        assert r.force_x == 0.0
    else:
        assert np.sign(r.force_x) == (-1 if traction else 1)
    assert abs(r.mu) <= MU_BOUND * (1 + 1e-9)
    assert np.all(r.temperature >= 25.0 - 1e-9)


@settings(max_examples=30, deadline=None)
@given(load_kn=st.floats(1.0, 200.0), creepage=st.floats(-0.99, 0.99), mu=st.floats(0.05, 0.6))
def test_fastsim_is_bounded_by_coulomb(load_kn, creepage, mu):
    nc = solve_contact(load_kn * 1e3)
    p = nc.main
    g = p.grid(30, 8)
    state = RollingState.from_kalker_creepage(1.0, creepage)
    r = fastsim(g, p.flexibilities, state, FrictionLaw(mu))
    assert math.isfinite(r.force_x)
    assert abs(r.force_x) <= mu * g.load * (1 + 1e-12)
    # the sign of the creepage the speeds carry (a creepage below 1e-16 leaves the speeds equal)
    assert np.sign(r.force_x) == np.sign(state.kalker_creepage)


@pytest.mark.parametrize("load_kn", [1.0, 200.0])
def test_contact_solves_over_the_load_range(load_kn):
    nc = solve_contact(load_kn * 1e3)
    assert nc.summary()["vertical_load_N"] == pytest.approx(load_kn * 1e3, rel=1e-8)
    assert np.isfinite(nc.p_max) and nc.p_max > 0


# ------------------------------------------------------------------ readers never raise an uncaught exception
# (issue 11): random bytes and random profile-like tables give a result or a WheelRailError, nothing else
_READER_SUFFIXES = (".txt", ".csv", ".prw", ".prr", ".ban", ".toml")


def _read_any(path):
    """Every reader a user's file reaches, by its extension."""
    from wheelrail.dynamics.brake import BrakeDemand
    from wheelrail.errors import WheelRailError
    from wheelrail.profiles import read_profile
    from wheelrail.simulation import TabulatedProgramme
    from wheelrail.studies import SweepSpec

    readers = [lambda: read_profile(path, kind="wheel"), lambda: read_profile(path, kind="rail")]
    if path.suffix in (".csv", ".txt"):
        readers += [lambda: TabulatedProgramme.from_csv(path), lambda: BrakeDemand.from_csv(path)]
    if path.suffix == ".toml":
        from wheelrail.dynamics.track import TrackConditions
        from wheelrail.parameters import ParameterSet

        readers += [
            lambda: SweepSpec.load(path),
            lambda: TrackConditions.from_toml(path),
            lambda: ParameterSet(str(path)),
            lambda: ParameterSet(str(path), model="polach"),
        ]
    import warnings

    for read in readers:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                read()
            except WheelRailError:
                pass


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.binary(max_size=600), suffix=st.sampled_from(_READER_SUFFIXES))
def test_random_bytes_give_a_result_or_a_readable_error(tmp_path, data, suffix):
    f = tmp_path / f"random{suffix}"
    f.write_bytes(data)
    _read_any(f)


_cell = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=32).map(lambda v: f"{v:g}"),
    st.integers(-(10**6), 10**6).map(str),
    st.sampled_from(["", "abc", "1,5", "-0", "1e400", "nan", "#", "point.begin", "point.end", "units.len.f = 0"]),
)
_row = st.lists(_cell, min_size=0, max_size=4).flatmap(
    lambda cells: st.sampled_from([" ", ",", ";", "\t"]).map(lambda sep: sep.join(cells))
)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(rows=st.lists(_row, max_size=40), suffix=st.sampled_from(_READER_SUFFIXES[:5]), bom=st.booleans())
def test_random_profile_like_tables_give_a_result_or_a_readable_error(tmp_path, rows, suffix, bom):
    f = tmp_path / f"table{suffix}"
    f.write_text(("\ufeff" if bom else "") + "\n".join(rows))
    _read_any(f)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    n=st.integers(3, 80),
    span=st.floats(1e-4, 1e7),
    wiggle=st.floats(0.0, 2.0),
    seed=st.integers(0, 2**16),
    kind=st.sampled_from(["wheel", "rail"]),
)
def test_random_plausible_profiles_read_and_solve_or_say_why(tmp_path, n, span, wiggle, seed, kind):
    import warnings

    from wheelrail.errors import WheelRailError
    from wheelrail.normal import solve_contact
    from wheelrail.profiles import read_profile

    rng = np.random.default_rng(seed)
    y = np.sort(rng.uniform(-0.5, 0.5, n)) * span
    z = (0.01 * (y / span) ** 2 + wiggle * 1e-3 * rng.standard_normal(n)) * span
    f = tmp_path / "p.txt"
    f.write_text("\n".join(f"{a:.9g} {b:.9g}" for a, b in zip(y, z)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            prof = read_profile(f, kind=kind)
            nc = solve_contact(68670.0, **{kind: prof})
            assert math.isfinite(nc.p_max) and nc.p_max > 0
        except WheelRailError:
            pass


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**16), xi=st.floats(0.002, 0.3), speed_kmh=st.floats(50.0, 400.0))
def test_no_distribution_of_the_power_beats_the_temperature_lower_bound(seed, xi, speed_kmh):
    from wheelrail.paper.compare import temperature_lower_bound
    from wheelrail.thermal.flash import flash_temperature

    g = _GRID
    v = speed_kmh / 3.6
    state = RollingState.from_creepage(v, xi)
    rng = np.random.default_rng(seed)
    q = rng.exponential(1.0, g.pressure.shape) * (rng.random(g.pressure.shape) < rng.uniform(0.05, 1.0))
    q[0, 0] += 1e-9  # never all zero
    power = float(np.sum(q * g.dx[:, None]) * g.dy)
    T = flash_temperature(q, g.dx, state.wheel_speed, state.vehicle_speed, 25.0)
    assert float(np.max(T)) >= temperature_lower_bound(g, power, state, 25.0) - 1e-9


_GRID = solve_contact(68670.0).main.grid(40, 10)


# ---- bad-input class 1: caches that follow what they depend on ---------------------------------------------------
@pytest.fixture(scope="module")
def small_map(tmp_path_factory):
    """A small Polach map (fixed nodes) in a cache folder of its own."""
    import os

    from wheelrail.dynamics.adhesion_map import MapAxes, build_map
    from wheelrail.simulation import ModelSetup

    folder = tmp_path_factory.mktemp("cache")
    old = os.environ.get("WHEELRAIL_CACHE")
    os.environ["WHEELRAIL_CACHE"] = str(folder)
    axes = MapAxes.fixed(creepage=(0.0, 0.01, 0.05, 0.3), speed=(1.0, 10.0, 30.0), temperature=(25.0,))
    model = ModelSetup("polach", "dry", nx=20, ny=5)
    m = build_map(model, axes=axes, top_speed=30.0, bottom_speed=1.0, per_stratum=0)
    yield m, model, axes, folder
    if old is None:
        del os.environ["WHEELRAIL_CACHE"]
    else:
        os.environ["WHEELRAIL_CACHE"] = old


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(where=st.floats(0.0, 1.0), byte=st.integers(0, 255), cut=st.booleans())
def test_a_cache_file_damaged_anywhere_is_read_whole_or_rebuilt(small_map, where, byte, cut):
    """Any one byte changed, or the file cut at any point: the map read back is the map built (or the cache
    entry is rebuilt, and says why); never an exception, never other numbers."""
    import os

    from wheelrail.dynamics.adhesion_map import build_map, cache_directory

    m, model, axes, folder = small_map
    os.environ["WHEELRAIL_CACHE"] = str(folder)
    (path,) = cache_directory().glob("*.npz")
    good = path.read_bytes()
    i = min(int(where * len(good)), len(good) - 1)
    bad = good[:i] if cut else good[:i] + bytes([byte]) + good[i + 1 :]
    path.write_bytes(bad)
    try:
        again = build_map(model, axes=axes, top_speed=30.0, bottom_speed=1.0, per_stratum=0)
        np.testing.assert_array_equal(again.mu, m.mu)
        assert again.key == m.key
        if not again.meta["cached"]:
            assert again.meta["rebuilt_because"]
    finally:
        path.write_bytes(good)


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(which=st.sampled_from(["top", "base", "track"]), text=st.text('abc =\n"', min_size=1, max_size=8))
def test_editing_any_file_of_a_chain_changes_the_case_identity(tmp_path, which, text):
    """A sweep case names a track file, which names a parameter file, which extends another: an edit of any of the
    three (here: a comment appended) makes another case; the same bytes give the same case."""
    from wheelrail.studies.spec import case_id

    (tmp_path / "base.toml").write_text('extends = "wet"\n')
    (tmp_path / "top.toml").write_text('extends = "base.toml"\n')
    (tmp_path / "track.toml").write_text('[[section]]\nstart_m = 0\nparams = "top.toml"\n')
    fields = {"track": str(tmp_path / "track.toml"), "speed_kmh": 100.0}
    before = case_id(fields, "stop")
    assert case_id(fields, "stop") == before
    f = tmp_path / f"{which}.toml"
    f.write_text(f.read_text() + "# " + text.replace("\n", " ") + "\n")
    assert case_id(fields, "stop") != before
