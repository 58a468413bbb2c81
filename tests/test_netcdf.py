"""wheelrail._netcdf against the readers outside wheelrail: what it writes, xarray (and scipy) read back to the
very Dataset xarray itself would have written, for the files the commands write (braking.nc, stop.nc)."""

import numpy as np
import pytest
import xarray as xr

from wheelrail._netcdf import Variable, write_netcdf


def _roundtrip(tmp_path, variables, attrs):
    ours, theirs = tmp_path / "ours.nc", tmp_path / "theirs.nc"
    write_netcdf(ours, variables, attrs)
    coords = {k: v for k, v in variables.items() if v[0] == (k,)}
    data = {k: v for k, v in variables.items() if k not in coords}
    xr.Dataset(data, coords=coords, attrs=attrs).to_netcdf(theirs, engine="scipy")
    with xr.open_dataset(ours, engine="scipy") as a, xr.open_dataset(theirs, engine="scipy") as b:
        a, b = a.load(), b.load()
    return a, b


def test_every_kind_of_variable_reads_back_as_xarray_writes_it(tmp_path):
    variables = {
        "time": Variable("time", np.linspace(0.0, 1.0, 7), {"units": "s"}),
        "mu": Variable("time", np.array([0, 0.1, np.nan, 0.3, 0.4, 0.5, 0.6]), {"long_name": "adhesion µ"}),
        "point": Variable("point", np.array(["A", "B", "Cé"])),
        "strip": Variable("strip", np.arange(3)),
        "map": Variable(("point", "strip"), np.arange(9.0).reshape(3, 3)),
        "ok": Variable("time", np.array([1, 0, 1, 1, 0, 1, 1], bool)),
        "n": Variable("strip", np.array([1, -2, 3], np.int64)),
        "f32": Variable("strip", np.array([0.5, 1.5, np.nan], np.float32)),
    }
    attrs = {"title": "wheelrail — ü", "count": 3, "ratio": 2.5, "list": [1.0, 2.0]}
    ours, theirs = _roundtrip(tmp_path, variables, attrs)
    xr.testing.assert_identical(ours, theirs)
    assert ours["point"].values.tolist() == ["A", "B", "Cé"]


def test_scipy_reads_the_header_and_data(tmp_path):
    from scipy.io import netcdf_file

    write_netcdf(tmp_path / "a.nc", {"x": Variable("x", np.arange(5.0)), "y": Variable(("x",), np.ones(5))},
                 {"Conventions": "CF-1.8"})  # fmt: skip
    with netcdf_file(tmp_path / "a.nc", mmap=False) as f:
        assert f.version_byte == 2  # 64-bit offset, as xarray's scipy engine writes
        np.testing.assert_array_equal(f.variables["x"][:], np.arange(5.0))
        assert f.Conventions == b"CF-1.8"


def test_bad_shapes_are_refused(tmp_path):
    with pytest.raises(ValueError, match="dimension x"):
        write_netcdf(tmp_path / "b.nc", {"a": Variable("x", np.ones(3)), "b": Variable("x", np.ones(4))})
    with pytest.raises(ValueError, match="int range"):
        write_netcdf(tmp_path / "b.nc", {"a": Variable("x", np.array([2**40]))})


def test_the_files_the_commands_write_are_their_datasets(tmp_path):
    from wheelrail.dynamics import StopScenario, StopSimulation
    from wheelrail.simulation import BrakingScenario, BrakingSimulation, ModelSetup

    run = BrakingSimulation(BrakingScenario(time_step=0.05), model=ModelSetup("ecf", "wet", nx=20, ny=6)).run()
    paths = run.save(tmp_path / "b")
    with xr.open_dataset(paths["netcdf"], engine="scipy") as ds:
        written = ds.load()
    stop = StopSimulation(scenario=StopScenario(initial_speed=10.0), model=ModelSetup("polach", "dry")).run()
    spaths = stop.save(tmp_path / "s")
    with xr.open_dataset(spaths["netcdf"], engine="scipy") as ds:
        swritten = ds.load()
    for file, mem in ((written, run.dataset), (swritten, stop.dataset)):
        provenance = set(file.attrs) - set(mem.attrs)
        assert {"Conventions", "history", "provenance"} <= provenance  # the file's own record ...
        file.attrs = {k: v for k, v in file.attrs.items() if k in mem.attrs}
        assert set(file.data_vars) == set(mem.data_vars) and set(file.coords) == set(mem.coords)
        for k in mem.variables:  # ... and the run's data, as the API's Dataset holds them
            np.testing.assert_array_equal(file[k].values, mem[k].values)
            assert file[k].attrs.get("units") == mem[k].attrs.get("units")
        assert file.attrs["title"] == mem.attrs["title"]
