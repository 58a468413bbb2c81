"""Creepages from the wheelset's motion (wheelrail.tangential.wheelset, model Eq. 4.4)."""

import json
import math

import pytest

from wheelrail.cli import main
from wheelrail.errors import InputError
from wheelrail.tangential.wheelset import WheelsetMotion, contact_creepages, contact_state

R0, L_C = 0.46, 0.75


def test_a_free_rolling_centred_wheelset_has_only_the_cone_spin():
    m = WheelsetMotion(50.0)
    for side in ("right", "left"):
        xi, eta, phi = contact_creepages(m, R0, 0.025, L_C, side)
        assert xi == pytest.approx(0.0, abs=1e-15) and eta == 0.0
        assert phi == pytest.approx(-math.sin(0.025) / R0, rel=1e-12)  # the same on both wheels, each in its frame


def test_rolling_radius_difference_gives_longitudinal_creepage():
    m = WheelsetMotion(50.0)
    xi, _, _ = contact_creepages(m, R0 * 1.002, 0.025, L_C)
    assert xi == pytest.approx(-0.002, rel=1e-9)  # the larger wheel is driven: traction-like creepage


def test_yaw_and_lateral_velocity_give_lateral_creepage_mirrored_between_the_wheels():
    m = WheelsetMotion(40.0, yaw=0.004, lateral_velocity=0.1)
    d = 0.05
    _, eta_r, _ = contact_creepages(m, R0, d, L_C, "right")
    _, eta_l, _ = contact_creepages(m, R0, d, L_C, "left")
    assert eta_r == pytest.approx(-(0.1 / 40.0 - 0.004) / math.cos(d), rel=1e-12)
    assert eta_l == pytest.approx(-eta_r, rel=1e-12)  # each towards its own field side


def test_yaw_rate_drives_the_wheels_apart_and_adds_spin():
    m = WheelsetMotion(40.0, yaw_rate=0.2)
    xr, _, pr = contact_creepages(m, R0, 0.0, L_C, "right")
    xl, _, pl = contact_creepages(m, R0, 0.0, L_C, "left")
    assert xr == pytest.approx(L_C * 0.2 / 40.0) and xl == pytest.approx(-L_C * 0.2 / 40.0)
    assert pr == pytest.approx(-0.2 / 40.0) and pl == pytest.approx(0.2 / 40.0)


def test_contact_state_carries_the_creepages_and_refuses_bad_input():
    st = contact_state(WheelsetMotion(30.0, yaw=0.003), R0, 0.04, L_C, extra_creepage=0.01)
    assert st.creepage == pytest.approx(0.01, abs=1e-12)
    assert st.lateral_creepage == pytest.approx(0.003 / math.cos(0.04), rel=1e-12)
    with pytest.raises(InputError):
        WheelsetMotion(-3.0)
    with pytest.raises(InputError):
        contact_creepages(WheelsetMotion(30.0), R0, 0.04, L_C, side="middle")
    with pytest.raises(InputError, match="outside"):
        contact_state(WheelsetMotion(30.0, angular_speed=200.0), R0, 0.04, L_C)


def test_cli_yaw_sets_lateral_creepage_and_spin_from_the_profiles(capsys):
    assert main(["contact", "--json"]) == 0
    c = json.loads(capsys.readouterr().out)
    delta = c["contact_angle_rad"]
    assert main(["curve", "--model", "fastsim", "--yaw", "4", "--creepage", "0", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["lateral_creepage_pct"][0] == pytest.approx(0.4 / math.cos(delta), rel=1e-9)
    assert d["spin_per_m"][0] == pytest.approx(-math.sin(delta) / 0.46, rel=1e-9)
    assert d["Fy_N"][0] > 0  # along η
    assert main(["curve", "--yaw", "4", "--lateral", "0.1"]) == 2
    assert "--yaw sets the lateral creepage" in capsys.readouterr().err
