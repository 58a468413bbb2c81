"""The sweep figure over numeric and categorical fields, with readable cell text."""

import matplotlib.colors as mcolors
import numpy as np
import pytest
import xarray as xr

from wheelrail.errors import WheelRailWarning
from wheelrail.plotting.sweep import plot_sweep


def _sweep(values):
    speeds = np.repeat([160.0, 230.0, 300.0], 3)
    ctl = np.tile(["wsp", "ideal", "none"], 3)
    return xr.Dataset(
        {"stopping_distance_m": ("case", np.asarray(values, float))},
        coords={"speed_kmh": ("case", speeds, {"units": "km/h"}), "controller": ("case", ctl)},
    )


def test_a_categorical_field_is_an_axis_of_its_categories():
    ds = _sweep(np.arange(1, 10) * 1000.0)
    fig = plot_sweep(ds, "stopping_distance_m", "speed_kmh", "controller")
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_yticklabels()] == ["wsp", "ideal", "none"]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["160", "230", "300"]
    assert ax.get_ylabel() == "controller" and ax.get_xlabel() == "speed_kmh [km/h]"
    # each cell says its value; the text is dark on the light (high) end of the colour map and light on the dark end
    texts = {t.get_text(): t for t in ax.texts}
    assert set(texts) == {f"{v:.0f}" for v in np.arange(1, 10) * 1000.0}
    assert mcolors.to_rgb(texts["9000"].get_color()) == (0.0, 0.0, 0.0)
    assert mcolors.to_rgb(texts["1000"].get_color()) == (1.0, 1.0, 1.0)


def test_an_incomplete_grid_is_a_scatter_on_the_same_axes():
    values = np.arange(1, 10) * 1.0
    values[4] = np.nan  # a failed case
    fig = plot_sweep(_sweep(values), "stopping_distance_m", "controller", "speed_kmh")
    ax = fig.axes[0]
    assert not ax.texts and [t.get_text() for t in ax.get_xticklabels()] == ["wsp", "ideal", "none"]


def test_a_field_with_one_value_is_said():
    ds = _sweep(np.arange(1, 10) * 1.0).assign_coords(demand_mps2=("case", np.ones(9)))
    with pytest.warns(WheelRailWarning, match="demand_mps2 takes one value"):
        plot_sweep(ds, "stopping_distance_m", "speed_kmh", "demand_mps2")
