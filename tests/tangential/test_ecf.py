import math

import numpy as np
import pytest
from _helpers import run_ecf

from wheelrail.analysis import loading_points
from wheelrail.errors import InputError
from wheelrail.parameters import ParameterSet
from wheelrail.parameters.laws import ThirdBodyLaw
from wheelrail.simulation import creep_curve
from wheelrail.tangential import RollingState
from wheelrail.tangential.ecf import ECFOptions, ecf

V0 = 300 / 3.6


def _const_law(k1, k2, le, lp):
    """tau_c1 = k1 p, tau_c2 = k2 p (p in MPa -> MPa), Le, Lp in um/MPa, no temperature dependence."""
    z = [0.0] * 6
    return ThirdBodyLaw(
        "quadratic",
        {"tau_c1": [0, k1, 0, 0, 0, 0], "tau_c2": [0, k2, 0, 0, 0, 0], "Le": [le, 0, 0, 0, 0, 0], "Lp": [lp, *z[1:]]},
    )


def test_elastic_limit_slope(eurosprinter):
    # tau_c -> infinity: mu = (G a b c11 / N) * L/(L + Le) * xi_K  (docs/model.md Eq. 5.5)
    h, patch = eurosprinter
    g = patch.grid(200, 80)
    L = patch.flexibilities.L1
    law = _const_law(1e3, 2e3, 0.5, 1.0)
    xi = 0.002
    vw = V0 * (1 - xi)
    xi_v = (V0 - vw) / (0.5 * (V0 + vw))
    r = run_ecf(g, L, law, V0, vw)
    c11 = patch.kalker.c11
    expected = 82e9 * h.a * h.b * c11 / g.load * L / (L + 0.5e-12) * xi_v
    assert r.mu == pytest.approx(expected, rel=2e-3)
    assert r.slip_fraction == 0.0
    assert r.dissipated_power == 0.0
    assert np.all(r.temperature == 25.0)


def test_fully_plastic_limit(eurosprinter):
    # tau -> tau_c2 everywhere at large creepage: F = integral of tau_c2 dA; with tau_c2 = 0.1 p, mu = 0.1
    _, patch = eurosprinter
    g = patch.grid(100, 40)
    law = _const_law(0.0999, 0.1, 1e-4, 1e-4)
    r = run_ecf(g, patch.flexibilities.L1, law, V0, V0 * 0.7)
    assert r.force_x == pytest.approx(float(np.sum(0.1 * g.pressure * g.area)), rel=1e-3)
    assert r.mu == pytest.approx(0.1, rel=1e-3)


def test_voce_branch_is_continuous_and_saturates():
    from wheelrail.tangential._kernels import stress

    L, t1, t2, le, lp = 5e-14, 30e6, 40e6, 0.8e-12, 2.7e-12
    u1 = (L + le) * t1
    lo, _ = stress(u1 * (1 - 1e-12), L, t1, t2, le, lp, 0)
    hi, el = stress(u1 * (1 + 1e-12), L, t1, t2, le, lp, 0)
    assert not el
    assert hi == pytest.approx(lo, rel=1e-9)
    us = np.linspace(0.5 * u1, 200 * u1, 400)
    taus = np.array([stress(u, L, t1, t2, le, lp, 0)[0] for u in us])
    assert np.all(np.diff(taus) >= 0) and np.all(np.diff(taus[:50]) > 0)
    assert taus[-1] <= t2 and taus[-1] > t2 * (1 - 1e-6)
    # the implicit Voce equation holds: u = L tau + du - Lp dtau ln((t2 - tau)/dtau)
    u = 5 * u1
    tau, _ = stress(u, L, t1, t2, le, lp, 0)
    dt = t2 - t1
    assert L * tau + t1 * le - lp * dt * math.log((t2 - tau) / dt) == pytest.approx(u, rel=1e-10)
    # the paper's literal branch (u3 ~ u) jumps at tau_c1
    jump, _ = stress(u1 * (1 + 1e-12), L, t1, t2, le, lp, 1)
    assert jump > lo * (1 + 1e-3)


@pytest.mark.parametrize("xi", [0.01, 0.04, 0.3])
def test_energy_balance(kp_contact, xi):
    # all plastic work becomes heat (kq = 1): F w = sum q dA + the elastic energy the bristles carry out of the
    # trailing edge, 1/2 tau^2 (L + Le) V per unit width
    p = kp_contact.main
    law = ParameterSet("wet").law()
    g = p.grid(100, 25)
    L = p.flexibilities.L1
    vw = V0 * (1 - xi)
    r = run_ecf(g, L, law, V0, vw)
    V = 0.5 * (V0 + vw)
    tau_te = r.tau_x[:, 0]  # grid order: x ascending, the trailing edge first
    le = law.evaluate(g.pressure[:, 0], r.temperature[:, 0])[2]
    outflow = float(np.sum(0.5 * tau_te**2 * (L + le) * V * g.dy))
    work = r.force_x * (V0 - vw)
    assert r.dissipated_power < work
    assert (r.dissipated_power + outflow) / work == pytest.approx(1.0, abs=0.01)


def test_numpy_reference_agrees(kp_contact):
    p = kp_contact.main
    g = p.grid(60, 15)
    law = ParameterSet("wet").law()
    for xi in (0.006, 0.03, 0.3):
        a = run_ecf(g, p.flexibilities.L1, law, V0, V0 * (1 - xi))
        b = run_ecf(g, p.flexibilities.L1, law, V0, V0 * (1 - xi), options=ECFOptions(engine="numpy"))
        assert b.mu == pytest.approx(a.mu, rel=1e-9)
        assert b.temperature_max == pytest.approx(a.temperature_max, rel=1e-9)
        assert b.n_unconverged == a.n_unconverged
        assert np.array_equal(a.elastic, b.elastic)


def test_plain_callable_law_runs_on_numpy(kp_contact):
    """A plain callable gives no temperature derivative: its cells iterate without Newton steps and converge to
    the same fixed points within the temperature tolerance."""
    p = kp_contact.main
    law = ParameterSet("wet").law()
    g = p.grid(40, 10)
    for xi in (0.006, 0.02, 0.04, 0.3):
        a = run_ecf(g, p.flexibilities.L1, law, V0, V0 * (1 - xi))
        b = run_ecf(g, p.flexibilities.L1, lambda pr, T: law.evaluate(pr, T), V0, V0 * (1 - xi))
        tol = ECFOptions().tolerance
        assert a.n_unconverged == b.n_unconverged == 0
        assert np.max(np.abs(b.temperature - a.temperature)) < 3 * tol
        assert b.mu == pytest.approx(a.mu, rel=1e-3)
        loaded = g.pressure > 0
        # the Newton steps save a quarter to a third of the evaluations (docs/tangential.md)
        assert a.iterations[loaded].mean() < 0.9 * b.iterations[loaded].mean()


@pytest.mark.parametrize("xi", [0.006, 0.02, 0.04, 0.3])
def test_grid_convergence(kp_contact, xi):
    # halving dx and dy changes mu by < 0.5 % and T_max by < 2 %
    p = kp_contact.main
    law = ParameterSet("wet").law()
    L = p.flexibilities.L1
    a = run_ecf(p.grid(100, 25), L, law, V0, V0 * (1 - xi))
    b = run_ecf(p.grid(200, 50), L, law, V0, V0 * (1 - xi))
    assert b.mu == pytest.approx(a.mu, rel=5e-3)
    assert b.temperature_max == pytest.approx(a.temperature_max, rel=2e-2)


def test_sign_follows_creepage(kp_contact):
    p = kp_contact.main
    g = p.grid(50, 15)
    law = ParameterSet("wet").law()
    a = run_ecf(g, p.flexibilities.L1, law, V0, V0 * 0.97)
    b = run_ecf(g, p.flexibilities.L1, law, V0 * 0.97, V0)  # traction: the wheel is faster
    assert a.force_x > 0 > b.force_x


def test_provoked_non_convergence_is_flagged(kp_contact):
    p = kp_contact.main
    law = ParameterSet("wet").law()
    r = run_ecf(p.grid(50, 15), p.flexibilities.L1, law, V0, V0 * 0.9, options=ECFOptions(max_iterations=1))
    assert not r.converged
    assert r.n_unconverged > 0
    ok = run_ecf(p.grid(50, 15), p.flexibilities.L1, law, V0, V0 * 0.9)
    assert ok.converged


def test_bad_inputs(kp_contact):
    p = kp_contact.main
    law = ParameterSet("wet").law()
    g = p.grid(20, 5)
    with pytest.raises(InputError):
        run_ecf(g, p.flexibilities.L1, law, -1.0, 10.0)
    with pytest.raises(InputError):
        run_ecf(g, math.nan, law, 10.0, 9.0)
    with pytest.raises(InputError):
        ECFOptions(plastic_branch="guess")
    with pytest.raises(InputError, match="RollingState"):
        ecf(g, p.flexibilities, (83.3, 80.0), law)
    combined = RollingState(83.3, 80.0, lateral_creepage=0.01)
    with pytest.raises(InputError, match="incremental"):
        ecf(g, p.flexibilities, combined, law, ECFOptions(plastic_branch="series"))
    with pytest.raises(InputError, match="transient"):
        ecf(g, p.flexibilities, combined, law, displacement=np.zeros(g.shape))
    with pytest.raises(InputError, match="unknown ECF option"):
        ECFOptions.from_dict({"tolerence": 1.0})


WET_XI = np.concatenate([np.arange(0.1, 1.01, 0.1), np.arange(1.2, 6.01, 0.2), [8, 10, 15, 20, 25, 30]]) / 100


@pytest.fixture(scope="module")
def wet_curve(kp_contact):
    return creep_curve("ecf", WET_XI, V0, kp_contact, params="wet")


def test_wet_set_reproduces_fig8_features(wet_curve, assert_fig8_features):
    # the wet set's calibration target (reference paper Fig. 8; the check: tests/tangential/conftest.py)
    assert_fig8_features(wet_curve)


def test_isothermal_set_has_no_negative_slope_on_loading(kp_contact):
    # the paper's Fig. 11: with the pressure dependence only, the curve never falls
    c = creep_curve("ecf", WET_XI, V0, kp_contact, params="wet-isothermal")
    assert np.all(np.diff(c.mu.values) >= -1e-9)
    assert np.all(np.isfinite(c.T_max.values))  # temperature is still computed


def test_peaks_fall_with_speed(kp_contact):
    # higher speed -> more heat at the same creepage -> thermal softening earlier: lower peaks (paper Fig. 12)
    peaks = []
    for kmh in (200, 300, 400):
        c = creep_curve("ecf", WET_XI, kmh / 3.6, kp_contact, params="wet")
        peaks.append(float(c.mu.max()))
    assert peaks[0] > peaks[1] > peaks[2]


# ------------------------------------------------------------------ film law and slip memory (issue 12)
def _film_law():
    return ParameterSet("wet-film").law()


@pytest.mark.parametrize(
    "law_name, extra",
    [("wet-film", {}), ("wet", {"thermal_lag_time": 0.0, "slip_memory_length": 1e-5}),
     ("wet-film", {"thermal_lag_time": 3e-6, "slip_memory_length": 2e-5})],
)  # fmt: skip
def test_numpy_reference_agrees_with_film_law_and_slip_memory(kp_contact, law_name, extra):
    p = kp_contact.main
    g = p.grid(60, 15)
    law = ParameterSet(law_name).law()
    for xi in (0.006, 0.03, 0.3):
        a = run_ecf(g, p.flexibilities.L1, law, V0, V0 * (1 - xi), options=ECFOptions(**extra))
        b = run_ecf(g, p.flexibilities.L1, law, V0, V0 * (1 - xi), options=ECFOptions(engine="numpy", **extra))
        assert b.mu == pytest.approx(a.mu, rel=1e-9)
        # the film law's switch is sharp in the frictional energy: where its front falls in a cell, rounding
        # (fused multiply-adds in the kernel, numpy's exp) moves that cell's temperature by up to ~1e-6 K
        assert b.temperature_max == pytest.approx(a.temperature_max, rel=1e-9, abs=1e-5)
        assert np.allclose(b.extra["frictional_energy"], a.extra["frictional_energy"], rtol=1e-7, atol=1e-9)
        assert b.n_unconverged == a.n_unconverged == 0


def test_frictional_energy_adds_up_to_the_dissipated_power(kp_contact):
    # E is the work per unit area a surface point has received ahead of each cell, Σ q Δx / V: what leaves the
    # trailing edge of every strip (E there plus the last cell's own share), times V Δy, is the dissipated power
    p = kp_contact.main
    g = p.grid(80, 20)
    r = run_ecf(g, p.flexibilities.L1, _film_law(), V0, V0 * 0.97)
    V = 0.5 * (V0 + V0 * 0.97)
    E, q = r.extra["frictional_energy"], r.heat_flux  # grid order: the trailing edge is column 0
    leaving = E[:, 0] + q[:, 0] * g.dx / V
    assert float(np.sum(leaving * V * g.dy)) == pytest.approx(r.dissipated_power, rel=1e-9)
    assert np.all(np.diff(E[:, ::-1], axis=1) >= -1e-12)  # never decreases along the strip


def test_slip_memory_limits(kp_contact):
    # d_c -> 0: once it slips the layer follows the surface at once, the literal model (no lag; at 2 % the wet
    # set's literal model has several roots, so the limit is taken where it has one); d_c much longer than the
    # slip across the patch: the layer keeps the entry temperature's state (temperature_dependence = false)
    p = kp_contact.main
    g = p.grid(60, 15)
    for name in ("wet", "dry", "wet-film"):
        law = ParameterSet(name).law()
        for xi in (0.006, 0.02, 0.3):
            args = (g, p.flexibilities.L1, law, V0, V0 * (1 - xi))
            if not (name == "wet" and xi == 0.02):
                # the two iterate differently (the slip memory without Newton steps in T): compared converged
                # tightly, so that the limit and not the tolerance is tested
                tight = {"thermal_lag_time": 0.0, "tolerance": 1e-7}
                literal = run_ecf(*args, options=ECFOptions(**tight))
                tiny = run_ecf(*args, options=ECFOptions(slip_memory_length=1e-12, **tight))
                assert tiny.mu == pytest.approx(literal.mu, rel=1e-8)
            if xi < 0.1:
                frozen = run_ecf(*args, options=ECFOptions(thermal_lag_time=0.0, temperature_dependence=False))
                long = run_ecf(*args, options=ECFOptions(thermal_lag_time=0.0, slip_memory_length=1e-2))
                assert long.mu == pytest.approx(frozen.mu, rel=5e-3)


def test_film_set_reproduces_fig8_features_and_falls_with_speed_like_the_planning_curve(
    kp_contact, assert_fig8_features
):
    # the wet-film set's target is the wet set's (reference paper Fig. 8); its wet strengths scale with
    # (v_ref + 85)/(v + 85) km/h, the shape of the planning curve 13.6/(v + 85): the first peak falls with speed
    from wheelrail.calibration import planning_adhesion

    first = {}
    for kmh in (200.0, 300.0, 400.0):
        c = creep_curve("ecf", WET_XI, kmh / 3.6, kp_contact, params="wet-film")
        pts = assert_fig8_features(c) if kmh == 300.0 else loading_points(c.creepage.values, c.mu.values)
        assert None not in pts.values()
        first[kmh] = c.mu.values[pts["A"]]
    planning = planning_adhesion(400.0) / planning_adhesion(200.0)
    assert first[200.0] > first[300.0] > first[400.0]
    assert first[400.0] / first[200.0] == pytest.approx(planning, abs=0.1)


@pytest.mark.parametrize("lag", [0.0, 6e-6])
def test_every_cell_takes_the_lowest_root_above_base(kp_contact, lag):
    # docs/model.md §6.3: in each cell T solves r(T) = base + K w_own q(T) − T = 0, and of several roots (the
    # literal model at 4 % has cells with three) the iteration reports the lowest above base: r stays positive
    # from base up to the reported temperature (checked on a grid of temperatures in every cell)
    from wheelrail.tangential._kernels import law_eval, stress_incremental
    from wheelrail.thermal.flash import kernel_constant, kernel_weights

    p = kp_contact.main
    g = p.grid(100, 25)
    law = ParameterSet("wet").law()
    code, coef = law.kernel_spec()
    opts = ECFOptions(thermal_lag_time=lag)
    st = RollingState.from_creepage(V0, 0.04)
    r = ecf(g, p.flexibilities, st, law, opts)
    V, L = st.rolling_speed, p.flexibilities.L1
    K = kernel_constant(st.wheel_speed, st.vehicle_speed)
    back = (slice(None), slice(None, None, -1))  # kernel order: from the leading edge
    q, T, up = r.heat_flux[back], r.temperature[back], r.extra["plastic_displacement"][back]
    u = (st.sliding_speed / V) * g.distance_from_leading_edge[back]
    pr = g.pressure_from_leading_edge
    ny, nx = g.shape
    checked = 0
    for j in range(ny):
        h = g.dx[j]
        W = kernel_weights(nx, h, 0.0)
        al = np.exp(-h / (V * lag)) if lag > 0 else 0.0
        T3 = 25.0
        for k in range(nx):
            base = 25.0 + K * float(W[k, :k] @ q[j, :k])
            up_prev = up[j, k - 1] if k else 0.0
            for Tv in np.linspace(base, T[j, k] - 2 * opts.tolerance, 12):
                Tl = al * T3 + (1 - al) * Tv
                t1, t2, le, lp = law_eval(code, coef, pr[j, k], Tl, 0.0, V)
                tau, _, x, _, _ = stress_incremental(u[j, k], up_prev, L, t1, t2, le, lp, 0.0, 0.0, 0.0, 0.0, up_prev)
                res = base + K * np.sqrt(0.5 * h) * tau * (x - up_prev) * V / h - Tv
                assert res > -opts.tolerance, (j, k, Tv, T[j, k])
                checked += 1
            T3 = al * T3 + (1 - al) * T[j, k]
    assert checked == 12 * nx * ny and r.n_unconverged == 0
