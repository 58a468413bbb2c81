"""The adhesion map against the model it tabulates: at its nodes, off them in every stratum, through its cache, and
in the loop (direct mode) (docs/closed-loop.md §3)."""

import numpy as np
import pytest

from wheelrail.dynamics import (
    AdhesionMap,
    BrakeDemand,
    DirectModel,
    MapAxes,
    StopScenario,
    StopSimulation,
    WSPController,
    build_map,
)
from wheelrail.dynamics.adhesion_map import cache_directory
from wheelrail.simulation import ContactSetup, ModelSetup

WET = ModelSetup("ecf", "wet", nx=40, ny=10)
TOP = 50.0  # [m/s]: a short speed axis keeps the builds short; the wet set's transition is within it


@pytest.fixture(scope="module")
def refined():
    return build_map(WET, axes=MapAxes(), top_speed=TOP, bottom_speed=1.0)


@pytest.fixture(scope="module")
def direct():
    return DirectModel(WET, ContactSetup())


def _band_points(n=40, seed=3):
    """Random states in the band of the wet set's water-film transition (25-50 °C entry temperature), on the
    rising branch and around the peak, where a stop's treads run."""
    rng = np.random.default_rng(seed)
    return rng.uniform((0.005, 5.0, 25.0), (0.12, TOP, 50.0), size=(n, 3))


def test_exact_at_the_nodes(refined, direct):
    xs, vs, ts = refined.arrays
    rng = np.random.default_rng(1)
    for _ in range(6):
        i, j, k = rng.integers(1, xs.size), rng.integers(0, vs.size), rng.integers(0, ts.size)
        mu = refined.evaluate(xs[i], vs[j], ts[k])[0]
        assert mu == pytest.approx(direct(xs[i], vs[j], ts[k])[0], abs=1e-12)


def test_the_refined_map_meets_its_tolerance_where_fixed_nodes_do_not(refined, direct):
    # the audit: nodes at 25/50/90/150 °C miss the transition near 39 °C (|Δμ| 0.042 against 0.0021 printed); the
    # refined axes place nodes there, and the stratified check measures what the map does off its nodes
    fixed = build_map(WET, axes=MapAxes.fixed(speed=tuple(refined.arrays[1]), temperature=(25.0, 50.0, 90.0, 150.0)),
                      top_speed=TOP, bottom_speed=1.0, per_stratum=0)  # fmt: skip
    pts = _band_points()
    err_fixed = max(abs(fixed.evaluate(*p)[0] - direct(*p)[0]) for p in pts)
    err_refined = max(abs(refined.evaluate(*p)[0] - direct(*p)[0]) for p in pts)
    tol = refined.meta["tolerance"]
    assert err_fixed > 3 * tol  # the fixed axes are wrong off their nodes ...
    assert err_refined <= 1.5 * tol  # ... the refined ones within (about) their tolerance
    assert refined.arrays[2].size > 4 and np.any((refined.arrays[2] > 30.0) & (refined.arrays[2] < 48.0))
    # the stored check is stratified over creepage x speed x temperature and reports its true maximum
    chk = refined.meta["check"]
    assert len(chk["strata"]) >= 30 and chk["points"] == 4 * len(chk["strata"])
    assert refined.meta["max_error"] == max(s["max_error"] for s in chk["strata"]) <= 1.5 * tol
    assert chk["slope_sign_errors"] <= 0.05 * chk["slope_points"]
    again = refined.check(direct, per_stratum=4)
    assert again["max_error"] == pytest.approx(chk["max_error"], abs=1e-12)  # seeded: the same points


def test_the_cache_reads_back_and_a_damaged_file_is_rebuilt(refined):
    again = build_map(WET, axes=MapAxes(), top_speed=TOP, bottom_speed=1.0)
    assert again.meta["cached"] is True
    np.testing.assert_array_equal(again.mu, refined.mu)
    path = cache_directory() / f"{refined.key}.npz"
    path.write_bytes(b"not a map")
    rebuilt = build_map(WET, axes=MapAxes(), top_speed=TOP, bottom_speed=1.0)
    assert rebuilt.meta["cached"] is False and rebuilt.meta["rebuilt_because"]
    np.testing.assert_allclose(rebuilt.mu, refined.mu, atol=1e-12)
    assert isinstance(AdhesionMap.load(path), AdhesionMap)  # and the good map is back in the cache


def test_direct_mode_agrees_with_the_map_on_a_short_stop():
    # the model itself in the loop instead of the map: the difference of the distances is the map's effect
    model = ModelSetup("polach", "wet")
    sc = StopScenario(initial_speed=40 / 3.6, demand=BrakeDemand(1.0))
    a = StopSimulation(scenario=sc, controller=WSPController(), model=model).run().summary()
    b = StopSimulation(scenario=sc, controller=WSPController(), model=model, direct=True).run().summary()
    assert b["direct"] is True and a["direct"] is False
    assert b["stopping_distance_m"] == pytest.approx(a["stopping_distance_m"], rel=5e-3)
    assert a["map_error_along_stop"] <= a["maps"][0]["tolerance"] * 1.5


def test_two_processes_build_one_map(tmp_path):
    # the second waits on the entry's lock and then reads the first one's map: one build, one file
    import subprocess
    import sys

    code = ("import json; from wheelrail.dynamics import build_map; from wheelrail.simulation import ModelSetup; "
            "m = build_map(ModelSetup('polach', 'dry', nx=20, ny=6), top_speed=30.0, per_stratum=1); "
            "print(json.dumps(m.meta['cached']))")  # fmt: skip
    env = {**__import__("os").environ, "WHEELRAIL_CACHE": str(tmp_path)}
    procs = [subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE, text=True)
             for _ in range(2)]  # fmt: skip
    cached = sorted(p.communicate(timeout=300)[0].strip() for p in procs)
    assert [p.returncode for p in procs] == [0, 0]
    assert cached == ["false", "true"]
    assert len(list((tmp_path / "maps").glob("*.npz"))) == 1
