"""Closed-loop stops: the physics checks of docs/closed-loop.md §8."""

import math

import numpy as np
import pytest

from wheelrail.constants import GRAVITY
from wheelrail.dynamics import (
    BrakeDemand,
    IdealCreepageController,
    MapAxes,
    NoController,
    StopScenario,
    StopSimulation,
    TrackConditions,
    Vehicle,
    WSPController,
    build_map,
)
from wheelrail.errors import InputError
from wheelrail.simulation import ContactSetup, ModelSetup

WET = ModelSetup("ecf", "wet", nx=60, ny=15)
#: a coarser map for the tests (the defaults are finer)
AXES = MapAxes(speed=(1.0, 5.0, 12.0, 22.0, 35.0, 50.0, 65.0, 85.0), temperature=(25.0, 50.0, 90.0, 150.0))


def _stop(controller, speed=200 / 3.6, model=WET, demand=1.0, **kw):
    sc = StopScenario(initial_speed=speed, demand=BrakeDemand(demand), **kw.pop("scenario", {}))
    return StopSimulation(scenario=sc, controller=controller, model=model, map_axes=AXES, **kw).run()


IDEAL = IdealCreepageController()  # its target is set to the map's peak creepage when the stop starts


@pytest.fixture(scope="module")
def three():
    return {
        "none": _stop(NoController()),
        "wsp": _stop(WSPController()),
        "ideal": _stop(IDEAL),
    }


def test_energy_balance_closes(three):
    # kinetic energy (translation + wheelsets) = brake + contact (slip) + resistance work, within 0.5 %
    for r in three.values():
        s = r.summary()
        assert s["energy_balance_error"] < 5e-3
        e = s["energy_J"]
        assert e["brake"] > 0 and e["contact"] > 0 and e["resistance"] > 0


def test_lock_without_controller_and_none_with_the_wsp(three):
    assert three["none"].summary()["locked_axles"]  # the demand exceeds the peak adhesion: the wheels run away
    assert three["wsp"].summary()["locked_axles"] == []
    assert three["ideal"].summary()["locked_axles"] == []


def test_wsp_stops_shorter_than_locked_wheels_and_ideal_bounds_the_wsp(three):
    s = {k: r.summary()["stopping_distance_m"] for k, r in three.items()}
    assert s["ideal"] <= s["wsp"] < s["none"]
    for r in three.values():  # the stopping distance agrees with the mean deceleration (nearly constant)
        x = r.summary()
        v0 = x["initial_speed_kmh"] / 3.6
        assert x["stopping_distance_m"] == pytest.approx(v0**2 / (2 * x["mean_deceleration_mps2"]), rel=0.1)


def test_ideal_controller_holds_its_target(three):
    r = three["ideal"]
    assert 0.01 < IDEAL.target < 0.1  # the second peak of the wet curve
    held = (r.times > 3.0) & (r.vehicle_speed > 2.0)  # after the brake has applied, until walking pace
    err = np.abs(r.axles["creepage"][held] - IDEAL.target)
    assert np.max(err) < 1e-3  # within ±0.1 % creepage


def test_coulomb_stop_matches_v0_squared_over_2_mu_g():
    # constant friction (FASTSIM with mu0 = 0.2, fully sliding at 10 % creepage), no running resistance, the
    # ideal controller: s = v0^2 / (2 mu g) exactly, up to the brake's first milliseconds
    veh = Vehicle(davis_a=0.0, davis_c=0.0)
    model = ModelSetup("fastsim", {"mu0": 0.2}, nx=40, ny=20)
    v0 = 30.0
    r = StopSimulation(
        vehicle=veh,
        scenario=StopScenario(initial_speed=v0, demand=BrakeDemand(3.0)),
        controller=IdealCreepageController(0.10),
        model=model,
        map_axes=MapAxes(speed=(1.0, 10.0, 20.0, 35.0)),
    ).run()
    s = r.summary()
    assert s["stopping_distance_m"] == pytest.approx(v0**2 / (2 * 0.2 * GRAVITY), rel=2e-3)


def test_below_the_peak_the_creepage_settles_on_the_stable_branch():
    # a demand below the first peak: no lock, the creepage settles where the adhesion curve rises
    r = _stop(NoController(), speed=150 / 3.6, demand=0.25, scenario={"stop_speed": 20.0})
    assert r.summary()["locked_axles"] == []
    late = r.times > 5.0
    xi = r.axles["creepage"][late, 0]
    assert np.ptp(xi[-50:]) < 2e-3  # settled
    amap = r.maps[0]
    _, dmu, _ = amap.evaluate(float(xi[-1]), float(r.vehicle_speed[-1]), 25.0)
    assert dmu > 0


def test_halving_the_integration_step_changes_the_distance_little():
    a = _stop(WSPController(), speed=150 / 3.6).summary()["stopping_distance_m"]
    b = _stop(WSPController(), speed=150 / 3.6, scenario={"max_creepage_step": 0.001}).summary()["stopping_distance_m"]
    assert b == pytest.approx(a, rel=5e-3)


def test_deterministic():
    a = _stop(WSPController(), speed=100 / 3.6).summary()
    b = _stop(WSPController(), speed=100 / 3.6).summary()
    for k in ("stopping_distance_m", "stopping_time_s", "slide_time_s", "energy_J"):
        assert a[k] == b[k]


def test_map_matches_direct_evaluation_and_its_nodes():
    amap = build_map(WET, ContactSetup(), AXES, cache=False, check_points=12)
    assert amap.meta["max_error"] < 5e-3  # |Δμ| off the nodes, measured against direct ECF evaluations
    xs, vs, ts = amap.arrays
    mu, _, _ = amap.evaluate(xs[5], vs[2], ts[1])
    assert mu == pytest.approx(amap.mu[5, 2, 1], rel=1e-12)
    again = build_map(WET, ContactSetup(), AXES)  # cached under its key: read back, identical
    third = build_map(WET, ContactSetup(), AXES)
    assert third.meta["cached"] and np.array_equal(third.mu, again.mu)


def test_rail_heated_by_the_axles_ahead():
    r = _stop(WSPController(), speed=200 / 3.6)
    rail = r.axles["T_rail"]
    assert np.all(rail[:, 0] == 25.0)  # the leading axle meets a fresh rail
    assert np.max(rail[:, 3]) > np.max(rail[:, 1]) > 25.0  # each axle meets the heat of all axles ahead


def test_track_with_a_dry_patch_changes_the_adhesion(tmp_path):
    f = tmp_path / "track.toml"
    f.write_text(
        '[[section]]\nstart_m = 0\nend_m = 300\nparams = "wet"\n[[section]]\nstart_m = 300\nend_m = 600\n'
        'params = "dry"\n[[section]]\nstart_m = 600\nparams = "wet"\n'
    )
    track = TrackConditions.from_toml(f)
    r = _stop(IdealCreepageController(0.02), speed=120 / 3.6, track=track)
    mu = r.axles["mu"][:, 0]
    on_dry = (r.position > 320) & (r.position < 580)
    assert mu[on_dry].mean() > 2 * mu[r.position < 280].mean()


@pytest.mark.parametrize(
    "make,needle",
    [
        (lambda: Vehicle(axle_inertia=-1.0), "axle_inertia"),
        (lambda: Vehicle(axles_per_car=0), "axles_per_car"),
        (lambda: BrakeDemand(-1.0), "demanded deceleration"),
        (lambda: IdealCreepageController(1.5), "target creepage"),
        (lambda: WSPController(slip_fill=0.2, slip_hold=0.1), "thresholds"),
        (lambda: StopSimulation(controller=object()), "controller"),
    ],
)
def test_bad_inputs(make, needle):
    with pytest.raises(InputError, match=needle):
        make()


def test_a_track_file_with_gaps_is_refused(tmp_path):
    f = tmp_path / "gap.toml"
    f.write_text('[[section]]\nstart_m = 0\nend_m = 300\nparams = "wet"\n[[section]]\nstart_m = 400\nparams = "dry"\n')
    with pytest.raises(InputError, match="gap between 300 m and 400 m"):
        TrackConditions.from_toml(f)


def test_a_user_controller_plugs_in():
    from wheelrail.dynamics import Command, Valve

    class HalfBrake:
        """Vents every other period: a user's controller with the documented signature."""

        period = 0.02

        def __init__(self):
            self.calls = 0

        def __call__(self, m):
            self.calls += 1
            state = Valve.DUMP if self.calls % 2 else Valve.FILL
            return Command(np.full(m.wheel_speed.size, int(state)))

    ctl = HalfBrake()
    r = _stop(ctl, speed=60 / 3.6, demand=0.3)
    assert ctl.calls == len(r.times)
    assert math.isfinite(r.summary()["stopping_distance_m"])
