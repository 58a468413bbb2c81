import math

import numpy as np
import pytest

from wheelrail.errors import InputError, NoContactError
from wheelrail.geometry import TrackGeometry, place_wheel_on_rail
from wheelrail.profiles import Profile


def test_centred_tread_contact_near_cant():
    g = place_wheel_on_rail()
    # tread contact: contact angle within 0.5 degrees of the 1:40 cant, radius within 1 mm of nominal,
    # lateral position within a few mm of the tread datum (750 mm from the track centre)
    assert abs(g.contact_angle - math.atan(1 / 40)) < math.radians(0.5)
    assert g.rolling_radius == pytest.approx(0.46, abs=1e-3)
    assert abs(g.y_contact - 0.750) < 0.006
    assert g.separation.min() == 0.0
    assert g.separation[np.argmin(np.abs(g.s))] == 0.0


def test_contact_moves_to_flange_with_positive_shift():
    angles = [place_wheel_on_rail(dy=d).contact_angle for d in (0.0, 3e-3, 6e-3)]
    radii = [place_wheel_on_rail(dy=d).rolling_radius for d in (0.0, 3e-3, 6e-3)]
    assert angles[0] < angles[1] < angles[2]
    assert radii[0] < radii[2]


def test_cant_of_an_uncanted_copy_reproduces_the_canted_rail():
    # un-cant the built-in (stored canted) UIC60 by rotating it back 1:40, then let the geometry cant it again:
    # the contact must come out as with the stored canted rail
    from wheelrail.geometry import _rotate
    from wheelrail.profiles import load_profile

    r = load_profile("UIC60")
    itop = int(np.argmin(r.z))
    y, z = _rotate(r.y - r.y[itop], r.z - r.z[itop], -math.atan(1 / 40))
    uncanted = Profile(y=y, z=z, kind="rail", name="uncanted", canted=False)
    g_ref = place_wheel_on_rail()
    g = place_wheel_on_rail(rail=uncanted)
    assert g.contact_angle == pytest.approx(g_ref.contact_angle, abs=math.radians(0.05))
    assert g.y_contact == pytest.approx(g_ref.y_contact, abs=0.3e-3)
    flat = place_wheel_on_rail(rail=uncanted, track=TrackGeometry(cant=0.0))
    assert abs(flat.contact_angle - g_ref.contact_angle) > math.radians(0.5)


def test_profiles_that_do_not_overlap():
    far = Profile(y=np.linspace(0.3, 0.33, 50), z=np.zeros(50), kind="rail", name="far")
    with pytest.raises(NoContactError, match="do not overlap"):
        place_wheel_on_rail(rail=far, track=TrackGeometry(gauge=2.4))


def test_profiles_that_touch_only_at_an_edge():
    # a rail tilted steeply: the closest approach is at the end of the overlap -> the wheel is off the rail
    y = np.linspace(-0.02, 0.02, 200)
    rail = Profile(y=y, z=-0.5 * y + 0.001 * (y / 0.02) ** 2, kind="rail", name="ramp", canted=True)
    with pytest.raises(NoContactError, match="do not touch"):
        place_wheel_on_rail(rail=rail)


@pytest.mark.parametrize("dy", [math.nan, 0.5])
def test_bad_shift(dy):
    with pytest.raises(InputError):
        place_wheel_on_rail(dy=dy)


def test_bad_track_parameter():
    with pytest.raises(InputError, match="gauge"):
        TrackGeometry(gauge=-1.0)


# ------------------------------------------------------------------ which part of the wheel touches (issue 11)
@pytest.mark.parametrize(
    "dy_mm,region", [(0.0, "tread"), (-20.0, "tread"), (7.5, "flange"), (15.0, "flange tip"), (50.0, "flange tip")]
)
def test_the_wheel_region_follows_the_flange(dy_mm, region):
    g = place_wheel_on_rail(dy=dy_mm * 1e-3)
    assert g.region == region


def test_the_flange_tip_starts_where_the_contact_angle_falls_again():
    # flange climbing: the contact angle rises to the flange's steepest angle, then falls as the wheel lifts;
    # every dy past the steepest angle is flagged, none before it
    dys = np.arange(0.0, 30.0, 0.5) * 1e-3
    geos = [place_wheel_on_rail(dy=d) for d in dys]
    angles = np.array([g.contact_angle for g in geos])
    k = int(np.argmax(angles))
    assert all(g.region != "flange tip" for g in geos[: k + 1])
    falling = [g for g, a in zip(geos[k + 1 :], angles[k + 1 :]) if a < angles[k] - np.radians(3.0)]
    assert falling and all(g.region == "flange tip" for g in falling)


def test_a_contact_on_the_flange_tip_warns_and_says_so_in_the_summary():
    from wheelrail.errors import WheelRailWarning
    from wheelrail.normal import solve_contact

    with pytest.warns(WheelRailWarning, match="flange tip"):
        nc = solve_contact(68670.0, dy=0.050)
    assert nc.summary()["contact_region"] == "flange tip"
    assert solve_contact(68670.0).summary()["contact_region"] == "tread"
