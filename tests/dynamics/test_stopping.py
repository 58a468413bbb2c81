"""Closed-loop stops: the integrator against outside references, energy, convergence, controllers as bounds
(docs/closed-loop.md §8)."""

import math

import numpy as np
import pytest

from wheelrail.constants import GRAVITY
from wheelrail.dynamics import (
    BrakeDemand,
    IdealCreepageController,
    MapAxes,
    NoController,
    RailState,
    StopScenario,
    StopSimulation,
    TrackConditions,
    Vehicle,
    WSPController,
)
from wheelrail.dynamics.reference import available_adhesion, closed_form_distance, reference_stop
from wheelrail.errors import InputError
from wheelrail.parameters import parameter_sets
from wheelrail.simulation import ModelSetup

WET = ModelSetup("ecf", "wet", nx=40, ny=10)
DRY = ModelSetup("ecf", "dry", nx=40, ny=10)
NO_DRAG = Vehicle(davis_a=0.0, davis_c=0.0)


def _stop(controller=None, speed=200 / 3.6, model=WET, demand=1.0, vehicle=None, **kw):
    sc = StopScenario(initial_speed=speed, demand=BrakeDemand(demand), **kw.pop("scenario", {}))
    return StopSimulation(vehicle=vehicle, scenario=sc, controller=controller or NoController(), model=model, **kw)


def _run(*a, **kw):
    return _stop(*a, **kw).run().summary()


def _with_period(controller, period):
    if isinstance(controller, NoController):
        c = NoController()
        c.period = period
        return c
    return type(controller)(**{**controller.__dict__, "period": period})


# ---- the integrator against outside references -----------------------------------------------------------
def test_the_reference_stop_reproduces_the_closed_form():
    # the independent RK4 reference (quasi-static wheels) against s = v0²/(2a) + v0 (t_d + τ) − a τ²/2
    sim = _stop(speed=200 / 3.6, model=DRY, vehicle=NO_DRAG)
    act = sim.scenario.actuator
    ref = reference_stop(sim)["distance_m"]
    assert ref == pytest.approx(closed_form_distance(200 / 3.6, 1.0, act.dead_time, act.fill_time), rel=1e-6)


@pytest.mark.parametrize("speed_kmh", [100.0, 200.0])
def test_a_dry_stop_below_adhesion_matches_the_analytic_one(speed_kmh):
    # below adhesion the closed loop must give the closed form with rotating mass, dead time and fill: the audit
    # found +10-18 % (the wheel and the vehicle exchanged different impulses); the issue asks for 0.5 %
    v0 = speed_kmh / 3.6
    sim = _stop(speed=v0, model=DRY, vehicle=NO_DRAG)
    s = sim.run().summary()
    act = sim.scenario.actuator
    exact = closed_form_distance(v0, 1.0, act.dead_time, act.fill_time)
    assert s["stopping_distance_m"] == pytest.approx(exact, rel=1e-3)
    assert s["locked_axles"] == []
    # with running resistance, against the RK4 reference of the same vehicle
    sim = _stop(speed=v0, model=DRY)
    assert sim.run().summary()["stopping_distance_m"] == pytest.approx(reference_stop(sim)["distance_m"], rel=1e-3)


def test_the_demand_is_on_the_equivalent_mass_or_said_otherwise():
    # equivalent (default): the train decelerates at the demand; translational: at M/M_eq of it (the rotating mass
    # takes its share), as the audit measured (a_d/1.04)
    veh = NO_DRAG
    long = {"stop_speed": 30.0}  # a steady phase long after the fill
    eq = _stop(speed=60.0, model=DRY, vehicle=veh, scenario=long).run()
    tr = _stop(speed=60.0, model=DRY, vehicle=veh, scenario={**long, "demand_mass": "translational"}).run()
    late = eq.times > 5.0
    a_eq = -np.polyfit(eq.times[late], eq.vehicle_speed[late], 1)[0]
    late = tr.times > 5.0
    a_tr = -np.polyfit(tr.times[late], tr.vehicle_speed[late], 1)[0]
    assert a_eq == pytest.approx(1.0, rel=2e-3)
    assert a_tr == pytest.approx(veh.mass / veh.equivalent_mass, rel=2e-3)


@pytest.mark.parametrize(
    "controller,model,track",
    [
        (NoController(), DRY, None),
        (IdealCreepageController(), WET, None),
        (NoController(), WET, None),  # wheels that lock
        (IdealCreepageController(), DRY, "mixed"),
    ],
)
def test_halving_the_period_changes_the_distance_little(controller, model, track, tmp_path):
    # the integrator converges in the period (the audit: 14.5 % -> 3.0 % from 10 ms to 2 ms); controllers whose rule
    # does not depend on their sampling, so the difference is the integration's
    tr = None
    if track:
        f = tmp_path / "t.toml"
        f.write_text('[[section]]\nstart_m = 0\nend_m = 400\nparams = "dry"\n[[section]]\nstart_m = 400\n'
                     'params = "wet"\n')  # fmt: skip
        tr = TrackConditions.from_toml(f)
    a = _run(_with_period(controller, 0.01), speed=150 / 3.6, model=model, track=tr)
    b = _run(_with_period(controller, 0.005), speed=150 / 3.6, model=model, track=tr)
    assert b["stopping_distance_m"] == pytest.approx(a["stopping_distance_m"], rel=5e-3)
    assert a["energy_balance_error"] < 5e-3 and b["energy_balance_error"] < 5e-3


def _every_set():
    out = [ModelSetup("ecf", name, nx=40, ny=10) for name in parameter_sets("ecf")]
    return out + [ModelSetup("polach", name) for name in parameter_sets("polach")]


@pytest.mark.parametrize("model", _every_set(), ids=lambda m: f"{m.model}-{m.params}")
def test_energy_balances_on_every_shipped_set(model):
    # kinetic energy (translation and wheelsets) = brake + contact + resistance work, the contact work computed from
    # the force law at each substep's mean state (not from the exchanged impulse, which balances by construction)
    for ctl in (NoController(), WSPController()):
        s = _run(ctl, speed=100 / 3.6, model=model)
        assert s["energy_balance_error"] < 5e-3
        assert s["energy_exchange_error"] < 1e-9  # the book-keeping: the impulses agree in every substep
        e = s["energy_J"]
        assert e["brake"] > 0 and e["contact"] > 0 and e["resistance"] > 0


def test_a_stop_outside_the_sets_stated_range_says_so():
    # wet-film is stated valid for 250-350 km/h (tests/parameters/test_validity.py): a stop from 100 km/h is an
    # extrapolation, and its summary says so; the dry set states no range
    s = _run(WSPController(), speed=100 / 3.6, model=ModelSetup("ecf", "wet-film", nx=40, ny=10))
    assert any("wet-film is stated valid for 250-350 km/h" in w for w in s["warnings"])
    assert not any("stated valid" in w for w in _run(NoController(), speed=100 / 3.6, model=DRY)["warnings"])


def test_a_locked_stop_slides_at_the_sliding_adhesion():
    # no protection on the wet rail: every axle locks, and the deceleration is that of the locked-wheel adhesion
    r = _stop(NoController(), speed=100 / 3.6, vehicle=NO_DRAG).run()
    s = r.summary()
    assert s["locked_axles"] == [0, 1, 2, 3]
    assert s["energy_balance_error"] < 5e-3
    mu_lock = r.maps[0].evaluate(1.0, 15.0, 25.0)[0]
    late = (r.times > 10) & (r.vehicle_speed > 10)
    a = -np.polyfit(r.times[late], r.vehicle_speed[late], 1)[0]
    m = r.axles["mu"][late].mean()
    assert a == pytest.approx(m * GRAVITY * NO_DRAG.axle_mass * 4 / NO_DRAG.inertial_mass, rel=0.02)
    assert m == pytest.approx(mu_lock, rel=0.3)  # the sliding adhesion (its speed dependence aside)


def test_coulomb_stop_matches_v0_squared_over_2_mu_g():
    # constant friction (FASTSIM, mu0 = 0.2, full sliding at 10 % creepage), no resistance, the ideal controller
    # holding 10 %, a perfect actuator: s = v0²/(2 μ g) up to the first milliseconds
    model = ModelSetup("fastsim", {"mu0": 0.2}, nx=40, ny=20)
    v0 = 30.0
    sim = StopSimulation(vehicle=NO_DRAG, scenario=StopScenario(initial_speed=v0, demand=BrakeDemand(3.0)),
                         controller=IdealCreepageController(0.10, actuator="perfect"), model=model)  # fmt: skip
    assert sim.run().summary()["stopping_distance_m"] == pytest.approx(v0**2 / (2 * 0.2 * GRAVITY), rel=2e-3)


# ---- controllers --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def wet200():
    """The three controllers from 200 km/h on the wet rail, with and without the treads' memory."""
    out = {}
    for tm in (False, True):
        model = ModelSetup("ecf", "wet", nx=40, ny=10, thermal_memory=tm)
        for name, ctl in (("none", NoController()), ("wsp", WSPController()), ("ideal", IdealCreepageController())):
            out[name, tm] = _stop(ctl, model=model).run()
    return out


def test_locks_without_protection_none_with_the_wsp(wet200):
    for tm in (False, True):
        assert wet200["none", tm].summary()["locked_axles"]  # the demand exceeds the peak: the wheels run away
        assert wet200["wsp", tm].summary()["locked_axles"] == []
        assert wet200["ideal", tm].summary()["locked_axles"] == []


def test_the_ideal_controller_bounds_the_wsp_which_beats_locked_wheels(wet200):
    for tm in (False, True):
        s = {k: wet200[k, tm].summary()["stopping_distance_m"] for k in ("none", "wsp", "ideal")}
        assert s["ideal"] <= s["wsp"] < s["none"]


def test_the_ideal_controller_follows_the_peak_of_its_state(wet200):
    # at each period the creepage of the largest adhesion at the current speed and entry temperature
    r = wet200["ideal", True]
    amap = r.maps[0]
    xs = amap.arrays[0]
    for i in range(200, r.times.size - 200, 700):
        v, T = r.vehicle_speed[i], r.axles["T_entry"][i, 0]
        mu = amap.evaluate(xs, np.full(xs.shape, v), np.full(xs.shape, T))[0]
        assert r.axles["target_creepage"][i, 0] == pytest.approx(xs[1:][np.argmax(mu[1:])])
    held = (r.times > 3.0) & (r.vehicle_speed > 2.0)  # after the brake has applied, where the demand exceeds it
    err = np.abs(r.axles["creepage"][held] - r.axles["target_creepage"][held])
    assert np.median(err) < 1e-3


def test_utilisation_cannot_reward_a_locked_stop(wet200):
    # distance-weighted, against the smaller of the ambient curve's peak and what the demand asks
    u = {k: wet200[k, False].summary()["adhesion_utilisation"] for k in ("none", "wsp", "ideal")}
    assert u["none"] < 0.4
    assert u["none"] < u["wsp"] <= u["ideal"]
    assert u["ideal"] == pytest.approx(1.0, abs=0.03)
    dry = _run(NoController(), model=DRY)  # braking below adhesion uses what the demand asks
    assert dry["adhesion_utilisation"] == pytest.approx(1.0, abs=0.01)


def test_the_ideal_controller_releases_after_a_sudden_drop(tmp_path):
    # dry -> very low -> dry: the audit's ideal locked 3 of 4 axles (full demand when the torque it needed was
    # negative); now it releases, and neither it nor the WSP locks; the ideal is the shortest
    f = tmp_path / "drop.toml"
    f.write_text('[[section]]\nstart_m = 0\nend_m = 300\nparams = "dry"\n[[section]]\nstart_m = 300\nend_m = 700\n'
                 'params = "very-low-adhesion"\n[[section]]\nstart_m = 700\nparams = "dry"\n')  # fmt: skip
    track = TrackConditions.from_toml(f)
    controllers = (("ideal", IdealCreepageController()), ("wsp", WSPController()), ("none", NoController()))
    s = {name: _run(ctl, speed=160 / 3.6, model=DRY, track=track) for name, ctl in controllers}
    assert s["ideal"]["locked_axles"] == [] and s["wsp"]["locked_axles"] == []
    assert s["none"]["locked_axles"]
    assert s["ideal"]["stopping_distance_m"] <= s["wsp"]["stopping_distance_m"] < s["none"]["stopping_distance_m"]


@pytest.mark.parametrize("inertia", [160.0, 200.0, 300.0])
def test_the_wsp_survives_all_axles_sliding_together(inertia):
    # a heavy wheelset slides without a deceleration alarm, all axles together: the audit's WSP followed them down
    # (J = 200: all locked, 12.9 km); the reference axle's release re-acquires the speed
    s = _run(WSPController(), speed=300 / 3.6, vehicle=Vehicle(axle_inertia=inertia))
    ideal = _run(IdealCreepageController(), speed=300 / 3.6, vehicle=Vehicle(axle_inertia=inertia))
    assert s["locked_axles"] == []
    assert s["probes"] > 0
    assert s["stopping_distance_m"] < 1.3 * ideal["stopping_distance_m"]


def test_the_compiled_wsp_is_the_python_one():
    # the built-in WSP runs inside the compiled loop; called from Python as a user's controller it gives the same stop
    class AsUser:
        def __init__(self):
            self.inner = WSPController()
            self.period = self.inner.period

        def start(self, context):
            self.inner.start(context)

        def __call__(self, m):
            return self.inner(m)

    a = _run(WSPController(), speed=120 / 3.6)
    b = _run(AsUser(), speed=120 / 3.6)
    assert b["stopping_distance_m"] == pytest.approx(a["stopping_distance_m"], rel=1e-12)
    assert b["dumps"] == a["dumps"]


# ---- the rail, the vehicle ----------------------------------------------------------------------------------
def test_rail_heated_by_the_axles_ahead():
    r = _stop(WSPController()).run()
    rail = r.axles["T_rail"]
    assert np.all(rail[:, 0] == 25.0)  # the leading axle meets a fresh rail
    assert np.max(rail[:, 3]) > np.max(rail[:, 1]) > 25.0  # each axle meets the heat of all axles ahead
    off = _stop(WSPController(), rail=RailState(heating=False)).run()
    assert np.all(off.axles["T_rail"] == 25.0)


def test_the_rail_rise_is_the_semi_infinite_body_of_the_pass_ahead():
    # two axles (one per bogie, 17.5 m apart) at constant conditions: the trailing one meets the leading one's heat
    # after τ = d/v
    from wheelrail.materials import STEEL
    from wheelrail.thermal.surface import partition, source_rise

    sim = _stop(IdealCreepageController(0.02), model=DRY, vehicle=Vehicle(axles_per_car=2), speed=30.0,
                scenario={"stop_speed": 20.0})  # fmt: skip
    r = sim.run()
    i = np.searchsorted(r.times, 6.0)
    v, xi = r.vehicle_speed[i], r.axles["creepage"][i, 0]
    P = r.axles["Fx"][i, 0] * xi * v  # the leading axle's slip power
    nc = sim.contact.solve()
    b = STEEL.effusivity
    rail_share = 1 - partition(0, b, b, v * (1 - xi), v)
    q = rail_share * 0.5 * P / (nc.main.width * nc.main.length)  # a wheel's power, the rail's share, on the patch
    d = sim.vehicle.axle_positions[1]
    expected = source_rise(q, nc.main.length / v, d / v, b)
    assert r.axles["T_rail"][i, 1] - 25.0 == pytest.approx(expected, rel=0.03)


def test_running_resistance_scales_with_the_axles():
    # one axle and four axles of the same axle mass stop alike (the audit: the drag was per car whatever its axles)
    one = _run(NoController(), model=DRY, vehicle=Vehicle(axles_per_car=1), rail=RailState(heating=False))
    four = _run(NoController(), model=DRY, vehicle=Vehicle(axles_per_car=4), rail=RailState(heating=False))
    assert one["stopping_distance_m"] == pytest.approx(four["stopping_distance_m"], rel=1e-6)


def test_a_dry_patch_in_a_wet_track_raises_the_adhesion(tmp_path):
    f = tmp_path / "track.toml"
    f.write_text('[[section]]\nstart_m = 0\nend_m = 300\nparams = "wet"\n[[section]]\nstart_m = 300\nend_m = 600\n'
                 'params = "dry"\n[[section]]\nstart_m = 600\nparams = "wet"\n')  # fmt: skip
    r = _stop(IdealCreepageController(0.02), speed=120 / 3.6, track=TrackConditions.from_toml(f)).run()
    mu = r.axles["mu"][:, 0]
    on_dry = (r.position > 320) & (r.position < 580)
    assert mu[on_dry].mean() > 2 * mu[r.position < 280].mean()


def test_the_thermal_memory_has_one_default():
    # the model's switch, off by default in the closed loop as everywhere (the audit: on in stop, off in sweeps)
    from wheelrail.inputs import field_defaults, stop_from_fields

    assert StopSimulation().model.thermal_memory is False
    assert stop_from_fields({})["model"].thermal_memory is field_defaults()["thermal_memory"] is False


def test_every_controller_takes_the_sweeps_control_period():
    # a stop sweep fills every field's default, period_ms among them: each controller must take it (NoController
    # did not, so the shipped examples/stop-sweep.toml failed for controller "none")
    from wheelrail.inputs import field_defaults, stop_from_fields

    defaults = {k: v for k, v in field_defaults().items() if k == "period_ms"}
    for name in ("none", "wsp", "ideal"):
        ctl = stop_from_fields({**defaults, "controller": name, "period_ms": 20.0})["controller"]
        assert ctl.period == pytest.approx(0.02)


# ---- the reference at the available adhesion ----------------------------------------------------------------
def test_the_ideal_controller_meets_the_stop_at_the_available_adhesion():
    # two independent computations of the same bound: the closed loop holding every axle at the peak, and the
    # quasi-static RK4 stop at the map's peak adhesion
    sim = _stop(IdealCreepageController(), speed=160 / 3.6, model=ModelSetup("ecf", "low-adhesion", nx=40, ny=10))
    s = sim.run().summary()
    ref = reference_stop(sim, available_adhesion(sim))
    assert ref["adhesion_limited_fraction"] > 0.9
    assert s["stopping_distance_m"] == pytest.approx(ref["distance_m"], rel=3e-3)


def test_deterministic_and_the_simulation_does_not_write_into_the_controller():
    ctl = IdealCreepageController()
    a = _run(ctl, speed=80 / 3.6)
    b = _run(ctl, speed=80 / 3.6)
    assert ctl == IdealCreepageController()  # frozen: nothing written into it
    for k in ("stopping_distance_m", "stopping_time_s", "slide_time_s", "energy_J"):
        assert a[k] == b[k]


# ---- inputs ---------------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "make,needle",
    [
        (lambda: Vehicle(axle_inertia=-1.0), "axle_inertia"),
        (lambda: Vehicle(axles_per_car=0), "axles_per_car"),
        (lambda: BrakeDemand(-1.0), "demanded deceleration"),
        (lambda: IdealCreepageController(1.5), "target creepage"),
        (lambda: IdealCreepageController(actuator="magic"), "actuator"),
        (lambda: WSPController(slip_fill=0.2, slip_hold=0.1), "thresholds"),
        (lambda: WSPController(ref_factor=0.0, ref_margin=0.0), "fall rate"),
        (lambda: StopSimulation(controller=object()), "controller"),
        (lambda: StopScenario(demand_mass="both"), "demand mass"),
        (lambda: MapAxes(tolerance=0.5), "tolerance"),
        (lambda: RailState(cell=0.0), "rail cell"),
        (lambda: _stop(WSPController(ground_speed=True)).run(), "ground-speed sensor"),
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
            self.context = None

        def start(self, context):
            self.context = context

        def __call__(self, m):
            self.calls += 1
            assert m.vehicle_speed is None  # no radar: a controller does not see the vehicle speed
            state = Valve.DUMP if self.calls % 2 else Valve.FILL
            return Command(np.full(m.wheel_speed.size, int(state)))

    ctl = HalfBrake()
    r = _stop(ctl, speed=60 / 3.6, demand=0.3).run()
    assert ctl.calls == len(r.times)
    assert ctl.context.n_axles == 4 and ctl.context.period == 0.02
    assert math.isfinite(r.summary()["stopping_distance_m"])


def test_a_stop_advanced_in_any_steps_is_the_stop_run_at_once():
    # StopStepper keeps the whole state in the kernel's records: uneven steps, a demand set to its own value and
    # a WSP that acts give the very stop run() gives
    from wheelrail.dynamics import StopSimulation, WSPController

    kw = dict(scenario=StopScenario(initial_speed=20.0), model=ModelSetup("polach", "wet", nx=20, ny=6),
              controller=WSPController())  # fmt: skip
    want = StopSimulation(**kw).run().summary()
    st = StopSimulation(**kw).stepper()
    rng = np.random.default_rng(5)
    while st.running:
        st.advance(int(rng.integers(1, 40)))
    got = st.result().summary()
    assert got["stopping_distance_m"] == want["stopping_distance_m"]
    assert got["slide_time_s"] == want["slide_time_s"]
    with pytest.raises(InputError, match="demand"):
        st.set_demand(-1.0)
