import numpy as np

from wheelrail.tangential.kinematics import SlidingHistory, transient_displacement


def test_steady_when_step_exceeds_transit():
    s = np.linspace(0, 0.012, 50)
    V = 80.0
    u = transient_displacement(s, V, [0.01, 0.02], [1.0, 2.5])  # step 10 ms >> transit 0.15 ms
    assert np.allclose(u, 2.5 * s / V, rtol=1e-14)


def test_step_change_travels_through_the_patch_in_one_transit():
    # fine steps: w = 1 m/s before t* = 1 ms, 3 m/s after; a bristle at s has u = w_old (s - V dt) + w_new dt
    # for dt = t - t* < s/V, and the steady 3 s/V once dt >= s/V
    V, length = 80.0, 0.012
    transit = length / V
    dt = transit / 40
    ends = np.arange(1, 400) * dt
    tstar = ends[99]
    w = np.where(np.arange(len(ends)) <= 99, 1.0, 3.0)
    s = np.linspace(0, length, 31)
    for k in (110, 120, 135):
        tn = ends[k]
        u = transient_displacement(s, V, ends[: k + 1], w[: k + 1])
        el = tn - tstar
        expected = np.where(s / V <= el, 3.0 * s / V, 1.0 * (s / V - el) + 3.0 * el)
        assert np.allclose(u, expected, rtol=1e-9, atol=1e-15)
    u_after = transient_displacement(s, V, ends[:160], w[:160])  # more than one transit after the step
    assert np.allclose(u_after, 3.0 * s / V)


def test_history_gives_none_when_steady_and_the_transient_otherwise():
    from wheelrail.normal import ellipse_contact

    g = ellipse_contact(6e-3, 6e-3, 50e3).main.grid(20, 5)
    V = 80.0
    h = SlidingHistory()
    h.append(0.0, 1.0)
    h.append(0.01, 2.0)
    assert h.displacement(g, V) is None  # 10 ms steps, 0.15 ms transit
    fine = SlidingHistory()
    for k, w in enumerate([1.0] * 5 + [3.0] * 2):
        fine.append(k * 1e-5, w)
    u = fine.displacement(g, V)
    ref = transient_displacement(g.distance_from_leading_edge, V, [k * 1e-5 for k in range(7)], [1.0] * 5 + [3.0] * 2)
    assert np.array_equal(u, ref)
    early = fine.displacement(g, V, upto=4)  # before the jump: the steady passage at 1 m/s counts as transient
    assert np.allclose(early, 1.0 * g.distance_from_leading_edge / V)
