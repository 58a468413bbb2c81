"""The compiled ECF kernel against its own un-jitted source (a scalar reference that is plain Python)."""

import numpy as np
import pytest

from wheelrail.parameters import ParameterSet
from wheelrail.tangential import RollingState
from wheelrail.tangential.ecf import ecf


def test_compiled_kernel_equals_its_python_source(kp_contact):
    from wheelrail.tangential._kernels import EcfScalars, ecf_kernel

    p = kp_contact.main
    g = p.grid(12, 4)
    law = ParameterSet("wet").law()
    code, coef = law.kernel_spec()
    state = RollingState.from_creepage(83.3, 0.04)
    u = np.ascontiguousarray(((state.sliding_speed / state.rolling_speed) * g.distance_from_leading_edge)[:, ::-1])
    fl = p.flexibilities
    for two_d in (False, True):
        s = EcfScalars(fl.L1, 1.0, 2e-5, 25.0, state.rolling_speed, code, True, 2, 1.0, 1e-2, 100, 5e-4, g.dy, 0.0,
                       fl.L2, two_d)  # fmt: skip
        uy = 0.3 * u if two_d else u  # a lateral displacement of its own when the bristles move in 2-D
        args = (u, uy, g.pressure_from_leading_edge, np.ascontiguousarray(g.dx), coef, s)
        fast = ecf_kernel(*args)
        slow = _python_kernel(*args)
        for a, b in zip(fast[:7], slow[:7]):
            assert np.allclose(a, b, rtol=1e-10, atol=1e-12)
        assert fast[7] == slow[7] and fast[8] == pytest.approx(slow[8], rel=1e-10)
        assert np.allclose(fast[12], slow[12], rtol=1e-10)
        assert (np.abs(fast[1]).max() > 0) == two_d


def _python_kernel(u, uy, p, dx, coef, s):
    """:func:`ecf_kernel` with its march (``_ecf_strips``) run as plain Python."""
    from wheelrail.tangential._kernels import STATS, SUMS, _ecf_strips, _strip_totals, ecf_outputs

    out = list(ecf_outputs(*u.shape, s.T_entry))
    stats = np.zeros(STATS)
    sums = np.zeros((u.shape[0], SUMS))
    nonconv = _ecf_strips.py_func(u, uy, p, dx, coef, s, *out, stats, sums)
    force, force_y, power = _strip_totals.py_func(sums, stats)
    return (*out[:7], nonconv, force, force_y, power, out[7], stats)


@pytest.mark.parametrize("xi, eta, spin", [(0.006, 0.0, 0.0), (0.04, 0.0, 0.0), (0.3, 0.0, 0.0), (0.04, 0.01, 0.1)])
def test_threads_share_the_strips_with_the_same_results(kp_contact, xi, eta, spin):
    from wheelrail.tangential.ecf import ECFOptions

    p = kp_contact.main
    g = p.grid(60, 24)  # three threads' worth of strips
    law = ParameterSet("wet").law()
    st = RollingState.from_creepage(83.3, xi, eta, spin)
    one = ecf(g, p.flexibilities, st, law, ECFOptions(threads=1))
    for n in (2, 3):
        many = ecf(g, p.flexibilities, st, law, ECFOptions(threads=n))
        for name in ("tau_x", "temperature", "heat_flux", "elastic", "iterations"):
            assert np.array_equal(getattr(one, name), getattr(many, name)), name
        # each strip's sums are added in strip order whatever the sharing: the totals agree to the last bit
        for name in ("force_x", "force_y", "dissipated_power", "slip_fraction", "temperature_max", "tau_max"):
            assert getattr(many, name) == getattr(one, name), name


def test_kernel_summary_is_the_maps_summary(kp_contact):
    import dataclasses

    p = kp_contact.main
    g = p.grid(40, 10)
    for st in (RollingState.from_creepage(83.3, 0.002), RollingState.from_creepage(83.3, 0.04, 0.01, 0.2)):
        r = ecf(g, p.flexibilities, st, ParameterSet("wet").law())
        plain = dataclasses.replace(r, summary=None)  # the properties reduce the maps themselves
        assert r.summary is not None
        for name in ("temperature_max", "tau_max", "slip_fraction", "max_iterations"):
            assert getattr(r, name) == pytest.approx(getattr(plain, name), rel=1e-12), name


@pytest.mark.parametrize("name", ["wet", "wet-film", "dry"])
def test_law_temperature_derivatives_are_the_slopes(name):
    from wheelrail.parameters.laws import ThirdBodyLaw
    from wheelrail.tangential._kernels import law_eval_d

    laws = [ParameterSet(name).law()]
    if name == "dry":  # and the polynomial families, with a floor and the clamp of the calibrated range
        laws += [
            ThirdBodyLaw("quadratic", {"tau_c1": [5, 0.03, -0.05, 0, 0, 1e-4], "tau_c2": [8, 0.05, -0.08, 0, 0, 2e-4],
                                       "Le": [0.8, 0, 1e-3, 0, 0, 0], "Lp": [3, 0, 0.01, 0, 0, 0]},
                         T_range=(-50.0, 150.0)),
            ThirdBodyLaw("exponential", {"tau_c1": [5, 0.03, 0, 0.01, 0, 0], "tau_c2": [8, 0.05, 0, 0.012, 0, 0],
                                         "Le": [0.8, 0, 0, 0.002, 0, 0], "Lp": [3, 0, 0, -0.004, 0, 0]}),
        ]  # fmt: skip
    for law in laws:
        code, coef = law.kernel_spec()
        for p in (80e6, 600e6, 1500e6):
            for T in (10.0, 38.5, 39.5, 80.0, 140.0, 160.0):
                for E in (1000.0, 3300.0, 6000.0):
                    h = 1e-4
                    hi = law.evaluate(p, T + h, E, 83.3)
                    lo = law.evaluate(p, T - h, E, 83.3)
                    k = law_eval_d(code, coef, p, T, E, 83.3)
                    v = law.evaluate_with_derivative(p, T, E, 83.3)
                    for i in range(4):
                        slope = (float(hi[i]) - float(lo[i])) / (2 * h)
                        scale = abs(float(v[i])) / 10.0 + 1e-30  # a value's change over 10 K
                        assert float(v[4 + i]) == pytest.approx(slope, rel=1e-5, abs=1e-7 * scale)
                        assert k[4 + i] == pytest.approx(float(v[4 + i]), rel=1e-12, abs=1e-30)
                        assert k[i] == pytest.approx(float(v[i]), rel=1e-12)


def test_incremental_law_derivatives_are_the_slopes():
    # du_p/dT and dτ/dT by implicit differentiation against central differences through the law, in 1-D and 2-D
    from wheelrail.tangential._kernels import law_eval_d, stress_incremental, stress_incremental_2d

    law = ParameterSet("wet").law()
    code, coef = law.kernel_spec()
    L1, L2, p, up_old = 4.7e-14, 5.8e-14, 600e6, 3e-6

    def one_d(T):
        t1, t2, le, lp, d1, d2, dle, dlp = law_eval_d(code, coef, p, T, 0.0, 83.3)
        tau, el, x, dx, dtau = stress_incremental(4e-5, up_old, L1, t1, t2, le, lp, d1, d2, dle, dlp, up_old)
        return tau, x, tau * (x - up_old), dx, dtau

    def two_d(T):
        t1, t2, le, lp, d1, d2, dle, dlp = law_eval_d(code, coef, p, T, 0.0, 83.3)
        tx, ty, el, px, py, ub, dw, dx = stress_incremental_2d(3e-5, 2e-5, 1e-6, 5e-7, up_old, L1, L2, t1, t2, le, lp,
                                                               d1, d2, dle, dlp, up_old)  # fmt: skip
        assert not el
        return ub, tx * (px - 1e-6) + ty * (py - 5e-7), dx, dw

    h = 1e-3
    for T in (30.0, 39.0, 60.0):
        lo, hi, mid = one_d(T - h), one_d(T + h), one_d(T)
        assert mid[3] == pytest.approx((hi[1] - lo[1]) / (2 * h), rel=1e-5)
        assert mid[4] == pytest.approx((hi[0] - lo[0]) / (2 * h), rel=1e-5)
        lo, hi, mid = two_d(T - h), two_d(T + h), two_d(T)
        assert mid[2] == pytest.approx((hi[0] - lo[0]) / (2 * h), rel=1e-5)
        assert mid[3] == pytest.approx((hi[1] - lo[1]) / (2 * h), rel=1e-5)


def test_wrapper_result_is_the_kernel_output(kp_contact):
    p = kp_contact.main
    g = p.grid(30, 8)
    r = ecf(g, p.flexibilities, RollingState.from_creepage(83.3, 0.04), ParameterSet("wet").law())
    assert r.force_x == pytest.approx(float(np.sum(r.tau_x * g.area)))
    assert r.dissipated_power == pytest.approx(float(np.sum(r.heat_flux * g.area)))


@pytest.mark.parametrize("name", ["wet", "dry"])
def test_results_are_the_previous_kernels_with_fewer_evaluations(kp_contact, name):
    # issue 14: the kernel as it was (benchmarks/baseline, kept for `make bench`) against the current one; both
    # converge every cell to the 0.01 K tolerance, so they agree to what that tolerance moves downstream. (The
    # baseline predates the film law: the sets it knew.)
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
    from baseline import use_baseline_kernel

    from wheelrail.tangential.ecf import ECFOptions

    p = kp_contact.main
    g = p.grid(60, 15)
    law = ParameterSet(name).law()
    tol = ECFOptions().tolerance
    ratios = []
    for xi in (0.006, 0.02, 0.04, 0.3):
        st = RollingState.from_creepage(83.3, xi)
        now = ecf(g, p.flexibilities, st, law)
        with use_baseline_kernel():
            before = ecf(g, p.flexibilities, st, law)
        assert now.n_unconverged == before.n_unconverged == 0
        assert now.force_x == pytest.approx(before.force_x, rel=3e-4)
        assert np.max(np.abs(now.temperature - before.temperature)) < 3 * tol
        ratios.append(now.iterations.sum() / before.iterations.sum())
    assert max(ratios) < 0.92 and np.mean(ratios) < 0.8, ratios
