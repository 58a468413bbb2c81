"""The adhesion table for multibody tools (``wheelrail export table``): the netCDF and the CSV carry the map's
nodes on stated axes and units, in a stated order, with the provenance; read back and interpolated linearly as the
files say, they reproduce the model within the map's measured error."""

import json

import numpy as np
import pytest

from wheelrail.cli import main
from wheelrail.dynamics import AdhesionMap, DirectModel, MapAxes
from wheelrail.dynamics.table_export import TABLE_RULES, write_table
from wheelrail.errors import InputError
from wheelrail.simulation import ContactSetup, ModelSetup


def _synthetic():
    """A 3-axis map with values that name their node: mu = ξ + v/1000 + T/1e6 (every node distinct)."""
    xi, v, T = (0.0, 0.01, 0.05, 0.3), (1.0, 20.0, 80.0), (25.0, 60.0)
    X, V, TT = np.meshgrid(xi, v, T, indexing="ij")
    return AdhesionMap(MapAxes.fixed(xi, v, T), X + V / 1000 + TT / 1e6, TT + 100 * X, "synthetic",
                       {"max_error": 0.001, "model": {"model": "toy"}})  # fmt: skip


def _read_csv(path):
    lines = path.read_text(encoding="utf-8").splitlines()
    comments = [s for s in lines if s.startswith("#")]
    rows = [s for s in lines if not s.startswith("#")]
    head = rows[0].split(",")
    data = np.array([[float(x) if x else np.nan for x in r.split(",")] for r in rows[1:]])
    return comments, head, data


def test_netcdf_round_trip_with_units_and_cf_attributes(tmp_path):
    import xarray as xr

    amap = _synthetic()
    paths = write_table(amap, tmp_path / "tab", formats=("nc",))
    assert set(paths) == {"nc"}
    with xr.open_dataset(paths["nc"], engine="scipy") as ds:
        assert ds["mu"].dims == ("creepage", "speed", "entry_temperature")
        np.testing.assert_array_equal(ds["mu"].values, amap.mu)
        np.testing.assert_array_equal(ds["T_max"].values, amap.T_max)
        np.testing.assert_array_equal(ds["speed"].values, amap.arrays[1])
        assert ds["speed"].attrs["units"] == "m s-1"
        assert ds["entry_temperature"].attrs["units"] == "degC"
        assert ds["mu"].attrs["units"] == "1"
        assert ds.attrs["Conventions"].startswith("CF-")
        assert ds.attrs["rules"] == TABLE_RULES
        assert "wheelrail" in ds.attrs["source"]
        assert ds.attrs["max_error"] == pytest.approx(0.001)


def test_csv_rows_run_creepage_fastest_in_the_stated_units(tmp_path):
    amap = _synthetic()
    paths = write_table(amap, tmp_path / "tab", formats=("csv",))
    comments, head, data = _read_csv(paths["csv"])
    assert head[:5] == ["creepage [%]", "speed [km/h]", "entry_temperature [degC]", "mu [1]", "T_max [degC]"]
    assert any(c.startswith("# wheelrail") for c in comments)
    assert any("4 creepages x 3 speeds x 2 entry temperatures" in c for c in comments)
    xi, v, T = amap.arrays
    assert data.shape == (xi.size * v.size * T.size, 5)
    np.testing.assert_allclose(data[: xi.size, 0], xi * 100)  # the first curve: every creepage ...
    assert np.all(data[: xi.size, 1] == v[0] * 3.6) and np.all(data[: xi.size, 2] == T[0])  # ... at one state
    # each row's mu is its own node's (the values name the node)
    np.testing.assert_allclose(data[:, 3], data[:, 0] / 100 + data[:, 1] / 3.6 / 1000 + data[:, 2] / 1e6, rtol=1e-7)
    assert data[xi.size, 1] == pytest.approx(v[1] * 3.6)  # then the speed steps, the temperature last
    assert data[xi.size * v.size, 2] == T[1]


def test_formats_are_checked():
    with pytest.raises(InputError, match="nc, csv"):
        write_table(_synthetic(), "x", formats=("xlsx",))


def test_the_exported_table_read_back_gives_the_model(tmp_path, capsys, monkeypatch):
    # a model without temperature keeps the build short: one entry-temperature node
    monkeypatch.setenv("WHEELRAIL_CACHE", str(tmp_path / "cache"))
    code = main(["export", "table", "--model", "polach", "--params", "dry", "--speed-max", "100", "--nx", "30",
                 "--ny", "8", "--out", str(tmp_path / "polach"), "--json"])  # fmt: skip
    out = capsys.readouterr().out
    assert code == 0
    info = json.loads(out)
    assert info["nodes"]["entry_temperature"] == 1
    _, head, data = _read_csv(tmp_path / "polach.csv")
    xi = np.unique(data[:, 0]) / 100
    v = np.unique(data[:, 1]) / 3.6
    mu = data[:, 3].reshape(v.size, xi.size)  # rows: the speed slowest, the creepage fastest
    direct = DirectModel(ModelSetup("polach", "dry", nx=30, ny=8), ContactSetup())
    rng = np.random.default_rng(7)
    worst = 0.0
    for x, s in rng.uniform((0.001, v[0]), (0.3, v[-1]), size=(12, 2)):
        j = np.searchsorted(v, s) - 1
        w = (s - v[j]) / (v[j + 1] - v[j])
        m = (1 - w) * np.interp(x, xi, mu[j]) + w * np.interp(x, xi, mu[j + 1])  # the files' rule
        worst = max(worst, abs(m - direct(x, s, 25.0)[0]))
    assert worst <= max(2 * info["max_error"], 2 * info["tolerance"])


def test_bad_format_is_one_line_and_exit_2(tmp_path, capsys):
    code = main(["export", "table", "--model", "polach", "--params", "dry", "--format", "xlsx",
                 "--out", str(tmp_path / "t")])  # fmt: skip
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "nc, csv" in err


@pytest.fixture(scope="module")
def combined():
    from wheelrail.dynamics.table_export import combined_table

    model = ModelSetup("polach", "dry", nx=30, ny=8)
    table = combined_table(model, ContactSetup(), [0.0, 0.002, 0.01, 0.05], [-0.01, 0.0, 0.01], [0.0, 0.5],
                           [30.0, 60.0], check_points=6)  # fmt: skip
    return model, table


def test_combined_table_at_its_nodes_is_the_model_and_odd_in_the_lateral_creepage(combined):
    from wheelrail.simulation import creep_table

    model, table = combined
    xi, eta, phi, v = table.axes
    t = creep_table(model, [xi[2]], v[1], ContactSetup(), lateral_creepage=eta[2], spin=phi[0])
    load = t.attrs["grid_load"]
    assert table.interpolate("mu_x", (xi[2], eta[2], phi[0], v[1])) == pytest.approx(t["Fx"][0] / load, rel=1e-12)
    assert table.interpolate("mu_y", (xi[2], eta[2], phi[0], v[1])) == pytest.approx(t["Fy"][0] / load, rel=1e-12)
    # without spin the lateral force is odd in η and the longitudinal even (the contact is symmetric in y)
    mu_y, mu_x = table.values["mu_y"][:, :, 0, :], table.values["mu_x"][:, :, 0, :]
    np.testing.assert_allclose(mu_y[:, 0], -mu_y[:, 2], atol=1e-9)
    np.testing.assert_allclose(mu_x[:, 0], mu_x[:, 2], atol=1e-9)
    assert np.all(mu_y[1:, 2] < 0) or np.all(mu_y[1:, 2] > 0)  # one sign at positive η
    assert table.meta["max_error"] > 0


def test_combined_table_files_agree(combined, tmp_path):
    import xarray as xr

    from wheelrail.dynamics.table_export import write_combined_table

    _, table = combined
    paths = write_combined_table(table, tmp_path / "comb")
    _, head, data = _read_csv(paths["csv"])
    assert head[:4] == ["creepage [%]", "lateral_creepage [%]", "spin [1/m]", "speed [km/h]"]
    with xr.open_dataset(paths["nc"], engine="scipy") as ds:
        assert ds["mu_y"].dims == ("creepage", "lateral_creepage", "spin", "speed")
        assert ds["spin"].attrs["units"] == "m-1"
        # the CSV's row order: creepage fastest, then lateral creepage, spin, speed
        np.testing.assert_allclose(data[:, head.index("mu_y [1]")], ds["mu_y"].values.transpose(3, 2, 1, 0).ravel(),
                                   rtol=1e-7, atol=1e-12)  # fmt: skip
