import math

import numpy as np
import pytest

from wheelrail.constants import axle_load_to_wheel_load
from wheelrail.errors import InputError
from wheelrail.geometry import place_wheel_on_rail
from wheelrail.normal import normal_methods, solve_contact, solve_normal

N14 = axle_load_to_wheel_load(14.0)


@pytest.fixture(scope="module")
def geo():
    return place_wheel_on_rail()


def test_kp_on_builtin_profiles_matches_reference_reconstruction(geo):
    # docs/model.md §9 (an independent implementation on the same profile files, printed to 3 digits):
    # S1002 / UIC60, 68.67 kN, KP eps 0.55: delta 0.0551 mm, A_c 181 mm^2, p0 553 MPa, L 10.6 mm, W 20.4 mm
    nc = solve_normal(geo, N14, "kp")
    assert nc.approach == pytest.approx(55.1e-6, abs=0.1e-6)
    assert nc.area == pytest.approx(181e-6, abs=1e-6)
    assert nc.p_max == pytest.approx(553e6, abs=1.5e6)
    assert nc.main.length == pytest.approx(10.6e-3, abs=0.06e-3)
    assert nc.main.width == pytest.approx(20.4e-3, abs=0.06e-3)


@pytest.mark.parametrize("method", list(normal_methods()))
def test_load_balance_and_pressure_grid(geo, method):
    nc = solve_normal(geo, 30e3, method)
    assert nc.load == pytest.approx(30e3, rel=1e-8)
    grid_load = sum(p.grid(100, 40).load for p in nc.patches)
    assert grid_load == pytest.approx(30e3, rel=2e-3)


def test_ten_kilonewton_tread_contact_is_one_patch(geo):
    # the acceptance case: one tread patch in the running band. The S1002/UIC60 separation has a second
    # near-contact 11 mm to the gauge side (f = 8.3 um); at 10 kN it interpenetrates and, lying 3.5 mm from the
    # main region in the same contact plane, is combined with it (2 regions, one pressure field)
    nc = solve_normal(geo, 10e3, "kp")
    assert len(nc.patches) == 1
    lo, hi = nc.main.y_limits
    assert -0.015 < lo < hi < 0.01
    assert nc.contact_angle == pytest.approx(math.atan(1 / 40), abs=math.radians(0.5))
    # hand check: Hertz on the local curvature gives the same order; KP (eps 0.55) gives a larger, flatter patch
    assert 0.8 < nc.approach / nc.hertz.approach < 1.0
    assert nc.area > nc.hertz.area
    assert nc.p_max < nc.hertz.p0
    # L = 2 sqrt(2 R eps delta) (Eq. 2 at the point of first contact)
    assert nc.main.length == pytest.approx(2 * math.sqrt(2 * nc.rolling_radius * 0.55 * nc.approach), rel=1e-3)
    separate = solve_normal(geo, 10e3, "kp", combine_distance=0.0)
    assert len(separate.patches) == 2
    assert separate.patches[1].load < 0.1 * separate.load


def test_grid_convergence_of_kp_on_profiles():
    a = solve_contact(N14, spacing=1e-5)
    b = solve_contact(N14, spacing=2e-5)
    assert b.area == pytest.approx(a.area, rel=1e-3)
    assert b.p_max == pytest.approx(a.p_max, rel=1e-3)
    assert b.approach == pytest.approx(a.approach, rel=1e-3)


def test_kpec_lies_closer_to_hertz_area_than_kp_on_profiles(geo):
    kp = solve_normal(geo, N14, "kp")
    kpec = solve_normal(geo, N14, "kpec")
    assert kpec.area < kp.area


def test_summary_has_the_documented_keys(geo):
    s = solve_normal(geo, N14, "kp").summary()
    for key in [
        "method",
        "normal_load_N",
        "approach_m",
        "area_m2",
        "length_m",
        "width_m",
        "p_max_Pa",
        "a_e_m",
        "b_e_m",
        "c11",
        "c22",
        "c23",
        "c33",
        "n_patches",
        "contact_angle_rad",
        "rolling_radius_m",
    ]:
        assert key in s
        assert s[key] is not None
    assert s["a_e_m"] * s["b_e_m"] * math.pi == pytest.approx(s["patches"][0]["area_m2"], rel=1e-12)
    assert s["a_e_m"] / s["b_e_m"] == pytest.approx(s["length_m"] / s["width_m"], rel=1e-12)


@pytest.mark.parametrize("load", [0.0, -1.0, math.nan, math.inf])
def test_bad_loads(geo, load):
    with pytest.raises(InputError):
        solve_normal(geo, load, "kp")


def test_unknown_method_lists_valid(geo):
    with pytest.raises(InputError, match="hertz, kp, kpec"):
        solve_normal(geo, 1e4, "analyn")


def test_pressure_is_symmetric_in_rolling_direction(geo):
    g = solve_normal(geo, N14, "kp").main.grid(40, 10)
    assert np.allclose(g.pressure, g.pressure[:, ::-1], rtol=0, atol=1e-7 * g.pressure.max())


def test_kpec_converges_where_regions_merge_and_keeps_the_flange_root():
    # N(delta) of KPEC steps where a second region merges (dy = 0.5 mm, 10 kN): the step is bracketed and met at
    # its closer side within 1 %, and the contact says which load it carries against the one asked
    from wheelrail.normal.kik_piotrowski import JUMP_TOLERANCE

    nc = solve_contact(1e4, dy=0.5e-3, method="kpec")
    s = nc.summary()
    assert s["vertical_load_N"] == pytest.approx(1e4, rel=JUMP_TOLERANCE)
    if abs(s["vertical_load_N"] / 1e4 - 1) > 1e-3:
        assert s["requested_normal_load_N"] * math.cos(nc.contact_angle) == pytest.approx(1e4)
    # at dy = 5 mm the flange-root region 10 mm from the first contact point is kept (regions of the patch)
    far = solve_contact(68670.0, dy=5e-3, method="kpec").summary()
    assert far["n_regions"] >= 2 and far["width_m"] > 10e-3


def test_load_iteration_messages_name_the_method(geo):
    from wheelrail.errors import ConvergenceError
    from wheelrail.materials import combined_elastic
    from wheelrail.normal.kik_piotrowski import kp_for_load
    from wheelrail.normal.kpec import kpec_epsilon

    el = combined_elastic()
    eps = kpec_epsilon(geo.s, geo.separation, geo.rolling_radius, el.contact_modulus)
    with pytest.raises(ConvergenceError, match="^KPEC"):
        kp_for_load(geo.s, geo.separation, geo.rolling_radius, 5e4, el.contact_modulus, method="kpec",
                    epsilon_of_approach=eps, max_iter=2)  # fmt: skip


def test_vertical_load_and_roll_about_the_wheelset_centre():
    import math

    from wheelrail.geometry import TrackGeometry

    v = solve_contact(N14, dy=5e-3, method="kp")
    n = solve_contact(N14, dy=5e-3, method="kp", load_direction="normal")
    gamma = v.contact_angle
    assert v.load == pytest.approx(N14 / math.cos(gamma), rel=1e-6) and n.load == pytest.approx(N14, rel=1e-6)
    # rolling the wheelset by theta about its centre = rolling the wheel about its tread datum and shifting it by
    # y_d (cos theta - 1) - R0 sin theta
    theta = 2e-3
    tr = TrackGeometry()
    y_d = 0.5 * tr.flange_back_distance + tr.datum_offset
    shift = y_d * (math.cos(-theta) - 1) + tr.nominal_radius * math.sin(-theta)
    a = place_wheel_on_rail(roll=theta, roll_axis="wheelset")
    b = place_wheel_on_rail(roll=theta, roll_axis="datum", dy=shift)
    assert a.y_contact == pytest.approx(b.y_contact, abs=2e-5) and a.contact_angle == pytest.approx(b.contact_angle)
