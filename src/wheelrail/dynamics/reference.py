"""Reference stops outside the closed loop (docs/closed-loop.md §8): the analytic stop below adhesion and the stop
at the available adhesion, the yardsticks the closed loop and a WSP test are measured against.

Both treat the wheels as quasi-static (their creepage does not change, so each wheelset's rotation decelerates
with the vehicle) and integrate the vehicle alone with classical fourth-order Runge–Kutta steps, independently of
the closed loop's integrator:

* below adhesion the rail carries whatever the brake asks: M_eq dv/dt = −n T(t)/r − R(v), with M_eq = M(1 +
  allowance) + n J/r² and T(t) the brake's response to the demand with the valves always filling;
* at the available adhesion μ̂ the rail force of an axle is at most μ̂ N: an axle whose brake asks for more
  contributes μ̂ N (its own brake decelerates its rotation), the others T/r − J a/r².

Without resistance and below adhesion with a constant demand a (on the equivalent mass), a dead time t_d and a
first-order fill τ (the rate limit not binding), the distance has the closed form s = v0²/(2a) + v0 (t_d + τ) −
a τ²/2 (:func:`closed_form_distance`), once the fill's exponential has died out before the stop.
"""

from __future__ import annotations

import bisect

from wheelrail import _validate as check
from wheelrail.errors import ConvergenceError

__all__ = ["closed_form_distance", "reference_stop", "available_adhesion"]


def closed_form_distance(v0: float, deceleration: float, dead_time: float, fill_time: float) -> float:
    """s = v0²/(2a) + v0 (t_d + τ) − a τ²/2: the stop of a constant demand a through a dead time and a first-order
    fill, without resistance, once e^(−t/τ) has died out before the stop.

    Parameters
    ----------
    v0 : float
        Initial speed. [m/s]
    deceleration : float
        The demand a. [m/s²]
    dead_time : float
        t_d. [s]
    fill_time : float
        The fill's time constant τ. [s]

    Returns
    -------
    float
        The stopping distance. [m]

    Examples
    --------
    >>> round(closed_form_distance(200 / 3.6, 1.0, 0.2, 1.0), 2)
    1609.38
    """
    check.positive("v0", v0, "m/s")
    check.positive("deceleration", deceleration, "m/s^2")
    return v0 * v0 / (2 * deceleration) + v0 * (dead_time + fill_time) - deceleration * fill_time**2 / 2


def _brake_torque(simulation, t: float, state: list) -> float:
    """The brake's torque per axle at t with the valves always filling (the actuator's exact update at the
    reference's own steps; ``state`` holds [time, torque])."""
    sc = simulation.scenario
    act, tpd = sc.actuator, simulation.torque_per_decel
    t0, torque = state
    if t > t0:
        target = tpd * sc.demand(t0 - act.dead_time)
        torque = act.step(torque, target, 0, t - t0, max(tpd * sc.demand(t0), 1e-9))[0]
        state[0], state[1] = t, torque
    return torque


def reference_stop(simulation, available=None, resistance: bool = True, dt: float = 0.01) -> dict:
    """The reference stop of a :class:`~wheelrail.dynamics.StopSimulation`'s vehicle, demand and brake.

    Parameters
    ----------
    simulation : StopSimulation
    available : callable, optional
        ``available(v, positions)``: the available adhesion μ̂ [-] of every axle at vehicle speed v [m/s] and the
        axles' track positions [m] (lists); None: the adhesion never limits (the analytic stop).
    resistance : bool
        Include the vehicle's running resistance and gradient.
    dt : float
        Step. [s]

    Returns
    -------
    dict
        ``distance_m``, ``time_s``, ``adhesion_limited_fraction`` (of the distance), ``path`` (positions [m] and
        speeds [m/s] every 0.1 s).
    """
    check.positive("dt", dt, "s")
    return _integrate(_Deceleration(simulation, available, resistance), simulation.scenario, dt)


class _Deceleration:
    """The reference vehicle's deceleration at (t, v): each axle's rail force is what its brake asks of the rail,
    T/r − J a/r² (the wheelset decelerating with the vehicle), or its available adhesion where that is less."""

    def __init__(self, simulation, available, resistance: bool):
        veh = simulation.vehicle
        self.simulation, self.available = simulation, available
        self.n, self.r, self.N = veh.n_axles, veh.wheel_radius, veh.axle_load
        self.m_tr, self.jr2 = veh.inertial_mass, veh.axle_inertia / veh.wheel_radius**2
        self.behind = [float(b) for b in veh.axle_positions]
        self.coef = veh.resistance_coefficients() if resistance else (0.0, 0.0, 0.0, 0.0)
        self.torque_state = [0.0, 0.0]
        self.position = 0.0  # of the leading axle [m], set by the integration

    def __call__(self, t: float, v: float) -> tuple[float, bool]:
        n, r, jr2, coef = self.n, self.r, self.jr2, self.coef
        res = coef[0] + coef[1] * v + coef[2] * v * v + coef[3]
        T = _brake_torque(self.simulation, t, self.torque_state)
        if self.available is None:
            return (n * T / r + res) / (self.m_tr + n * jr2), False
        caps = [mu * self.N for mu in self.available(v, [self.position - b for b in self.behind])]
        limited = [False] * n
        a = 0.0
        for _ in range(n + 1):  # the axles the rail cannot carry, found one by one (a grows as they go)
            free = limited.count(False)
            a = (free * T / r + sum(c for c, lim in zip(caps, limited) if lim) + res) / (self.m_tr + free * jr2)
            need = T / r - jr2 * a
            over = [k for k in range(n) if not limited[k] and need > caps[k]]
            if not over:
                break
            for k in over:
                limited[k] = True
        return a, any(limited)


def _integrate(decel: _Deceleration, sc, dt: float) -> dict:
    """RK4 on (x, v) to rest; the brake torque is evaluated at each step's start and end (its own exact update)."""
    t, v, x = 0.0, sc.initial_speed, 0.0
    limited = 0.0
    path_x, path_v = [0.0], [v]
    while v > 0.0:
        if t > sc.max_time:
            raise ConvergenceError(f"the reference stop did not end within max_time = {sc.max_time:g} s")
        a1, lim = decel(t, v)
        a2, _ = decel(t + dt / 2, v - a1 * dt / 2)
        a3, _ = decel(t + dt / 2, v - a2 * dt / 2)
        a4, _ = decel(t + dt, v - a3 * dt)
        dv = dt * (a1 + 2 * a2 + 2 * a3 + a4) / 6
        if dv >= v:  # the last step: to rest at the step's deceleration
            a = dv / dt
            x += v * v / (2 * a)
            t += v / a
            break
        dx = dt * (v + 2 * (v - a1 * dt / 2) + 2 * (v - a2 * dt / 2) + (v - a3 * dt)) / 6
        x += dx
        decel.position = x
        limited += dx if lim else 0.0
        v -= dv
        t += dt
        if len(path_x) < t / 0.1:
            path_x.append(x)
            path_v.append(v)
    path_x.append(x)
    path_v.append(0.0)
    return {
        "distance_m": float(x),
        "time_s": float(t),
        "adhesion_limited_fraction": float(limited / x) if x else 0.0,
        "path": (path_x, path_v),
    }


def available_adhesion(simulation, maps=None):
    """``available(v, positions)`` of a stop: each axle's available adhesion, the peak over creepage of the map of
    its track section with the surfaces entering at the ambient temperature, linear in speed.

    Parameters
    ----------
    simulation : StopSimulation
    maps : list of AdhesionMap, optional
        Its maps (default ``simulation.maps()``).

    Returns
    -------
    callable
        ``available(v, positions)`` -> list of μ̂ [-], for vehicle speed v [m/s] and the axles' track positions [m]
        (:func:`reference_stop`'s ``available``).
    """
    maps = maps if maps is not None else simulation.maps()
    ambient = simulation.scenario.ambient_temperature
    tables = []
    for amap in maps:
        vs = amap.arrays[1]
        tables.append(([float(v) for v in vs], [amap.peak(v, ambient) for v in vs]))
    track = simulation.track

    def at(tab, v):
        vs, mus = tab
        i = min(max(bisect.bisect_right(vs, v) - 1, 0), len(vs) - 2)
        if len(vs) == 1:
            return mus[0]
        f = min(max((v - vs[i]) / (vs[i + 1] - vs[i]), 0.0), 1.0)
        return mus[i] + f * (mus[i + 1] - mus[i])

    def available(v, positions):
        if track is None:
            return [at(tables[0], v)] * len(positions)
        return [at(tables[track.index_at(p)], v) for p in positions]

    return available
