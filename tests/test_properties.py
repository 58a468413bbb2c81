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
