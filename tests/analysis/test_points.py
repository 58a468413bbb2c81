import numpy as np

from wheelrail.analysis import classify_segments, find_points


def _synthetic():
    # loading: rise to A at 0.6 %, dip B at 2 %, peak C at 4 %, fall to D at 30 %; unloading: rise to E, fall
    xi_up = np.linspace(0, 0.30, 301)
    mu_up = np.interp(xi_up, [0, 0.006, 0.02, 0.04, 0.30], [0, 0.04, 0.035, 0.07, 0.03])
    xi_dn = xi_up[::-1][1:]
    mu_dn = np.interp(xi_dn, [0, 0.01, 0.05, 0.30], [0, 0.05, 0.068, 0.03])
    return np.concatenate([xi_up, xi_dn]), np.concatenate([mu_up, mu_dn])


def test_known_points():
    xi, mu = _synthetic()
    p = find_points(xi, mu)
    assert xi[p["A"]] == 0.006 and xi[p["B"]] == 0.02 and xi[p["C"]] == 0.04
    assert p["D"] == 300 and xi[p["D"]] == 0.30
    assert mu[p["E"]] == 0.068
    assert p["missing"] == {}
    segs = classify_segments(p, np.arange(len(mu)), mu)
    kinds = {(s["from"], s["to"]): s["stable"] for s in segs}
    # the paper's phases: AB, CD unstable; BC (loading) and DE (unloading) stable
    assert kinds[("A", "B")] is False and kinds[("B", "C")] is True
    assert kinds[("C", "D")] is False and kinds[("D", "E")] is True


def test_curve_without_dip_reports_missing_points():
    xi = np.concatenate([np.linspace(0, 0.3, 301), np.linspace(0.3, 0, 301)[1:]])
    mu = np.concatenate(
        [np.interp(xi[:301], [0, 0.01, 0.3], [0, 0.05, 0.03]), np.interp(xi[301:], [0, 0.01, 0.3], [0, 0.05, 0.03])]
    )
    p = find_points(xi, mu)
    assert p["A"] is not None and p["B"] is None and p["C"] is None
    assert "B" in p["missing"] and "C" in p["missing"]
    assert p["E"] is not None


def test_monotone_curve_has_no_peaks():
    xi = np.concatenate([np.linspace(0, 0.3, 101), np.linspace(0.3, 0, 101)[1:]])
    mu = 0.2 * xi
    p = find_points(xi, mu)
    assert p["A"] is None and p["E"] is None
    assert set(p["missing"]) >= {"A", "B", "C", "E"}


def test_dwell_puts_d_at_the_start_of_unloading():
    xi = np.concatenate([np.linspace(0, 0.02, 21), np.full(30, 0.02), np.linspace(0.02, 0, 21)[1:]])
    mu = np.concatenate([np.linspace(0, 0.04, 21), np.linspace(0.04, 0.05, 30), np.linspace(0.05, 0, 21)[1:]])
    assert find_points(xi, mu)["D"] == 50
