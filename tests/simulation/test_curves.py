import json
import math

import numpy as np
import pytest

from wheelrail.errors import InputError
from wheelrail.simulation import ContactSetup, ModelSetup, creep_curve, curve_to_csv, curve_to_json

ELLIPSE = ContactSetup(semi_axes=(6.304e-3, 12.607e-3), wheel_load=106.7e3)


def test_curve_is_a_dataset_with_units():
    ds = creep_curve("fastsim", [0.0005, 0.001, 0.05], 10.0, ELLIPSE, params={"mu0": 0.33}, nx=40, ny=40)
    assert list(ds.creepage.values) == [0.0005, 0.001, 0.05]
    assert ds.creepage.attrs["units"] == "1" and ds.Fx.attrs["units"] == "N" and ds.T_max.attrs["units"] == "degC"
    assert ds.attrs["model"] == "fastsim" and ds.attrs["normal_load"] == pytest.approx(106.7e3)
    assert np.all(np.diff(ds.mu.values) > 0) and float(ds.mu[-1]) == pytest.approx(0.33, rel=2e-3)
    assert np.all(np.isnan(ds.T_max.values))  # FASTSIM has no temperature


def test_json_and_csv_follow_the_conventions(tmp_path):
    ds = creep_curve("polach", [0.01, 0.02], 30.0, ELLIPSE, params="dry")
    d = curve_to_json(ds)
    json.dumps(d, allow_nan=False)  # valid JSON: no NaN
    assert d["T_max_C"] == [None, None] and d["tau_max_MPa"] == [None, None]
    assert d["creepage_pct"] == pytest.approx([1.0, 2.0])
    f = tmp_path / "c.csv"
    curve_to_csv(ds, f)
    lines = [ln for ln in f.read_text().splitlines() if not ln.startswith("#")]  # after the provenance
    assert lines[0].split(",")[:3] == ["creepage [%]", "mu [1]", "Fx [N]"]
    assert float(lines[1].split(",")[1]) == pytest.approx(float(ds.mu[0]), rel=1e-5)


def test_polach_never_exceeds_its_friction_law_at_the_slip_speed_on_falling_branch():
    # on the falling branch the closed form lies below mu(w) (Polach's Eq. 13 with k_S < 1)
    ds = creep_curve("polach", np.linspace(0.05, 0.3, 6), 30.0, ELLIPSE, params="dry")
    m = ModelSetup("polach", "dry").resolve().parameters
    for xi, mu in zip(ds.creepage.values, ds.mu.values):
        w = xi * 30.0
        assert mu < m.mu0 * ((1 - m.A) * math.exp(-m.B * w) + m.A)


def test_a_model_setup_is_used_whole():
    setup = ModelSetup("ecf", "wet", {"max_iterations": 1}, nx=30, ny=8)
    ds = creep_curve(setup, [0.1], 83.3)
    assert not bool(ds.converged[0]) and int(ds.n_unconverged[0]) > 0
    with pytest.raises(InputError, match="inside the ModelSetup"):
        creep_curve(setup, [0.1], 83.3, params="dry")


@pytest.mark.parametrize(
    "kw,needle",
    [
        (dict(creepages=[1.0]), "(−100 %, 100 %)"),
        (dict(creepages=[]), "non-empty"),
        (dict(creepages=[np.nan]), "finite"),
        (dict(vehicle_speed=-3.0), "vehicle_speed"),
        (dict(entry_temperature=-400.0), "absolute zero"),
        (dict(contact="S1002"), "ContactSetup"),
    ],
)
def test_bad_curves(kw, needle):
    args = dict(model="fastsim", creepages=[0.01], vehicle_speed=30.0, contact=ELLIPSE)
    args.update(kw)
    with pytest.raises(InputError, match=needle):
        creep_curve(**args)


@pytest.mark.parametrize(
    "creepages,needle",
    [([[0.01, 0.02], [0.03, 0.04]], "must be 1-D"), (["a"], "must be numbers"), ([], "non-empty"), ([None], "numbers")],
)
def test_creepages_of_the_wrong_shape_or_type_are_named(creepages, needle):
    from wheelrail.errors import InputError
    from wheelrail.simulation import creep_curve

    with pytest.raises(InputError, match=needle):
        creep_curve("fastsim", creepages, 83.3)


def test_creep_table_is_the_dataset_without_xarray():
    # the command line's fast path: the same numbers as creep_curve, as numpy arrays
    from wheelrail.simulation import creep_table

    t = creep_table("fastsim", [0.001, 0.01], 30.0, ELLIPSE, params={"mu0": 0.3}, spin=0.2)
    ds = creep_curve("fastsim", [0.001, 0.01], 30.0, ELLIPSE, params={"mu0": 0.3}, spin=0.2)
    for k in ("creepage", "lateral_creepage", "spin", "mu", "Fx", "Fy", "Mz", "converged"):
        assert np.array_equal(np.asarray(t[k]), ds[k].values)
    assert t.attrs == dict(ds.attrs) and t.size == 2
    assert curve_to_json(t) == curve_to_json(ds)
    assert np.array_equal(t.to_dataset().mu.values, ds.mu.values)
