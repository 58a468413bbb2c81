import json

import numpy as np
import pytest
import xarray as xr

import wheelrail as wr
from wheelrail.inputs import setup_from_fields
from wheelrail.simulation import BrakingScenario, BrakingSimulation, ModelSetup, SineProgramme


@pytest.fixture(scope="module")
def paper_run():
    # the front door runs the paper's case with the defaults of scenario, contact and model
    return wr.BrakingSimulation().run()


def paper(**fields):
    """A run of the paper's case with some fields changed (user units)."""
    return BrakingSimulation(*setup_from_fields({"speed_kmh": 300.0, **fields}))


def test_paper_case_points(paper_run):
    # the 300 km/h wet case (paper §3.1, Fig. 8 text): A 0.04 +- 0.005 at 0.6 +- 0.2 %; B 0.035 +- 0.005 near 2 %;
    # C 0.07 +- 0.007 near 4 %; D 0.03 +- 0.005 at 30 %; E ~ 0.068 (+- 0.01)
    pts = paper_run.summary()["points"]
    assert pts["A"]["mu"] == pytest.approx(0.04, abs=0.005)
    assert pts["A"]["creepage_pct"] == pytest.approx(0.6, abs=0.2)
    assert pts["B"]["mu"] == pytest.approx(0.035, abs=0.005)
    assert pts["B"]["creepage_pct"] == pytest.approx(2.0, abs=1.0)
    assert pts["C"]["mu"] == pytest.approx(0.07, abs=0.007)
    assert pts["C"]["creepage_pct"] == pytest.approx(4.0, abs=1.0)
    assert pts["D"]["mu"] == pytest.approx(0.03, abs=0.005)
    assert pts["D"]["creepage_pct"] == pytest.approx(30.0)
    assert pts["E"]["mu"] == pytest.approx(0.068, abs=0.01)
    assert [pts[k]["stable"] for k in "ABCDE"] == [True, False, True, False, True]
    assert paper_run.summary()["converged_fraction"] == 1.0


def test_dataset_units_and_bounded_memory(paper_run, tmp_path):
    ds = paper_run.dataset
    assert ds.sizes["time"] == 1001
    assert ds.mu.attrs["units"] == "1" and ds.T_max.attrs["units"] == "degC" and ds.tau_map.attrs["units"] == "Pa"
    assert ds.vehicle_speed.attrs["units"] == "m/s" and ds.T_entry.attrs["units"] == "degC"
    assert ds.tau_map.dims == ("point", "strip", "cell") and ds.sizes["point"] == 5  # maps only at A-E
    paths = paper_run.save(tmp_path)
    back = xr.open_dataset(paths["netcdf"], engine="scipy")
    assert np.allclose(back.mu.values, ds.mu.values)
    assert back.T_map.attrs["units"] == "degC"
    back.close()
    header = [ln for ln in paths["csv"].read_text().splitlines() if not ln.startswith("#")][0]
    assert header.startswith("time [s],vehicle_speed [m/s],wheel_speed [m/s],creepage [1],mu [1],Fx [N]")
    summary = json.loads(paths["summary"].read_text())
    assert set(summary["points"]) == set("ABCDE")
    assert "| A |" in paths["table1_md"].read_text()


def test_maps_match_the_time_series(paper_run):
    ds = paper_run.dataset
    for k in "ABCDE":
        i = paper_run.points[k]
        tau = ds.tau_map.sel(point=k).values
        assert np.max(np.abs(tau)) == pytest.approx(float(ds.tau_max[i]), rel=1e-12)
        assert np.max(ds.T_map.sel(point=k).values) == pytest.approx(float(ds.T_max[i]), rel=1e-12)
    # partly elastic at A and B, fully plastic in the interior at C, D, E (paper: elastic cells at A, B only)
    el = ds.elastic_map.values * (ds.pressure.values > 0)
    frac = el.sum(axis=(1, 2)) / (ds.pressure.values > 0).sum()
    assert frac[0] > 0.1 and frac[1] > 0.01 and np.all(frac[2:] < 0.02)


def _short(nx=60, ny=15, thermal_memory=False, **kw):
    base = dict(programme=SineProgramme(0.06, 2.0), time_step=0.02)
    base.update(kw)
    return BrakingSimulation(BrakingScenario(**base), model=ModelSetup(nx=nx, ny=ny, thermal_memory=thermal_memory))


def test_retraces_without_memory_at_constant_speed():
    r = (_short(deceleration=0.0)).run()
    mu = r.dataset.mu.values
    assert np.allclose(mu, mu[::-1], rtol=1e-10, atol=1e-12)


def test_memory_changes_unloading_in_the_physical_direction():
    # with the wheel's slow tread temperature the surfaces enter hotter on unloading; the wet layer turns dry
    # earlier, so at small creepage the unloading branch lies above the loading branch
    off = (_short(deceleration=0.0)).run()
    on = (_short(deceleration=0.0, thermal_memory=True)).run()
    ts = on.dataset.T_entry.values
    i_load, i_unload = 10, 90  # xi(0.2 s) = xi(1.8 s)
    assert ts[i_unload] > ts[i_load] + 1.0  # the tread has stored heat by the time the creepage falls again
    assert off.dataset.creepage[i_load] == pytest.approx(float(off.dataset.creepage[i_unload]))
    assert float(on.dataset.mu[i_unload]) > float(on.dataset.mu[i_load])
    assert float(on.dataset.mu[i_load]) == pytest.approx(float(off.dataset.mu[i_load]), rel=0.02)


def test_time_step_and_grid_convergence():
    a = (_short(thermal_memory=True)).run().dataset
    b = (_short(thermal_memory=True, time_step=0.01)).run().dataset
    common = b.sel(time=a.time, method="nearest")
    assert np.max(np.abs(common.mu.values - a.mu.values)) < 0.005 * np.max(a.mu.values)
    c = (_short(nx=200, ny=50)).run().dataset
    d = (_short(nx=100, ny=25)).run().dataset
    assert np.max(np.abs(c.mu.values - d.mu.values)) < 0.005 * np.max(d.mu.values)


def test_isothermal_has_no_negative_slope_on_loading():
    r = paper(params="wet-isothermal", time_step_s=0.05).run()
    mu = r.dataset.mu.values
    d = r.points["D"]
    assert np.all(np.diff(mu[: d + 1]) >= -1e-12)


def test_peaks_fall_with_initial_speed():
    peaks = []
    for v in (200, 300, 400):
        r = paper(speed_kmh=float(v), time_step_s=0.05).run()
        s = r.summary()["points"]
        peaks.append((s["A"]["mu"], s["C"]["mu"], s["E"]["mu"]))
    for k in range(3):
        assert peaks[0][k] > peaks[1][k] > peaks[2][k]


def test_dwell_at_two_percent_rises_only_with_memory():
    # the paper's Fig. 15: μ rises from C to D while the creepage dwells at its 2 % cap; only a slow state (the
    # wheel's thermal memory) can do that, the quasi-static default stays flat (report.md says so)
    def dwell(memory):
        r = paper(programme="eq23", limit_pct=2.0, thermal_memory=memory, time_step_s=0.05).run()
        xi, mu = r.dataset.creepage.values, r.dataset.mu.values
        first = int(np.flatnonzero(xi >= xi.max() - 1e-12)[0])
        return mu[first], mu[r.points["D"]]

    a0, a1 = dwell(False)
    assert abs(a1 - a0) < 0.003
    b0, b1 = dwell(True)
    assert b1 > b0 + 0.01


def test_readme_table1_is_the_run(paper_run):
    # the README's Table 1 is produced by the code: it must equal a fresh run of the paper's case
    from pathlib import Path

    from wheelrail.simulation.braking import table_markdown

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    for line in table_markdown(paper_run.point_table()).splitlines():
        assert line in readme, line
