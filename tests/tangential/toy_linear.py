"""A toy tangential model, as a user adds one: Kalker's linear theory saturated at μ0 N, in one file with its
parameter loader and its registration (tests/tangential/test_toy_model.py runs it through the API, the braking
loop, the CLI and a sweep; docs/tangential.md "Adding a model")."""

import math

from wheelrail.tangential.models import TANGENTIAL_MODELS
from wheelrail.tangential.result import TangentialResult


def linear(grid, flexibilities, state, parameters, options, *, entry_temperature=25.0, displacement=None,
           water_temperature=None):  # fmt: skip
    """F_x = 8 a² b ξ_K / (3 L1) (Kalker's linear theory written with FASTSIM's flexibility), at most μ0 N."""
    load = float(grid.load)
    a = float(grid.half_length.max())
    b = 0.5 * grid.dy * len(grid.y)
    fx = 8 * a * a * b * state.kalker_creepage / (3 * flexibilities.L1)
    cap = parameters["mu0"] * load
    return TangentialResult("linear", math.copysign(min(abs(fx), cap), fx), load)


def linear_parameters(params):
    """None (μ0 = 0.3), a dict {mu0} or a number; the loader the registry entry carries."""
    if params is None:
        return {"mu0": 0.3}, {}, None, {}
    if isinstance(params, dict) and set(params) == {"mu0"}:
        return dict(params), {}, None, {}
    if isinstance(params, (int, float)):
        return {"mu0": float(params)}, {}, None, {}
    from wheelrail.errors import InputError

    raise InputError(f"linear parameters: a number or {{'mu0': ...}}, got {params!r}")


def register():
    TANGENTIAL_MODELS.register("linear", linear, "Kalker's linear theory saturated at mu0 N (a test's toy)", (),
                               options=None, default_params=None, parameters=linear_parameters, temperature=False,
                               transient=False)  # fmt: skip
