"""The Extended Creep Force (ECF) model: elastic wheel and rail in series with an elasto-plastic third-body layer
whose strength depends on pressure and temperature, with flash temperature (docs/model.md §5–§7).

Each strip of the contact patch is a row of bristles entering at the leading edge. A bristle's total
displacement u is kinematic (model §5.2); wheel and rail (flexibility L, Kalker) and the 3BL (Le) act as springs
in series: τ = u/(L + Le) up to τc1, then Voce hardening towards τc2 (§5.3). The plastic 3BL work heats the
surfaces (§6.1), split between wheel and rail (§6.2), and the 1-D flash temperature (§6.3) feeds back into τc1,
τc2, Le, Lp (§5.4). Temperature and stress are iterated to a fixed point cell by cell, marching from the leading
edge (§7). Non-convergence is counted and reported.

References
----------
.. [1] A. Meierhofer, *A new wheel–rail creep force model based on elasto-plastic third body layers*, PhD thesis,
   TU Graz, 2015.
.. [2] The reference paper (wet braking at 300 km/h with the transient ECF model and flash temperature), §2.2.
"""

from __future__ import annotations

import os
import sys
import threading
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from wheelrail.kalker import Flexibilities
    from wheelrail.normal.patch import ContactGrid

from dataclasses import dataclass, fields

import numpy as np

from wheelrail import _aot
from wheelrail import _validate as check
from wheelrail.citations import cite
from wheelrail.errors import InputError
from wheelrail.materials import STEEL, Material
from wheelrail.tangential._codes import (
    MEMORY_MAXIT,
    NEWTON_MAXIT,
    NEWTON_RTOL,
    SERIES_ATOL,
    SERIES_MAXIT,
    PlasticBranch,
)
from wheelrail.tangential.result import TangentialResult
from wheelrail.tangential.state import RollingState
from wheelrail.thermal.flash import HEAT_PARTITIONS, kernel_constant, kernel_weights

__all__ = ["ECFOptions", "ecf", "steady_displacement", "PLASTIC_BRANCHES"]

_BRANCH_CODE = {b.name.lower(): int(b) for b in PlasticBranch}
#: the compiled kernel shares the strips among threads only where every thread gets at least this many (fewer
#: strips per thread leave too little to overlap within a thread, and the threads' start costs ~3 µs)
MIN_STRIPS_PER_THREAD = 8

PLASTIC_BRANCHES = {
    "incremental": "incremental plasticity with the plastic displacement as state (default; grid-convergent)",
    "series": "deformation (total-displacement) Voce form, wheel/rail in series, continuous at tau_c1",
    "paper": "deformation form with wheel/rail neglected in the plastic range (the paper's text)",
}


@dataclass(frozen=True)
class ECFOptions:
    """Numerical and modelling options of the ECF solver.

    Parameters
    ----------
    plastic_branch : {"incremental", "series", "paper"}
        ``"incremental"`` (default): incremental plasticity with the plastic displacement u_p as state
        (docs/model.md §5.3): elastic predictor τ = (u − u_p)/(L + Le), Voce yield stress
        τ_y = τc2 − Δτ exp(−u_p/(Δτ Lp)) at the current p and T, u_p never decreasing. It stays consistent when
        the temperature falls along a strip (the layer re-hardens and unloads elastically) and converges under
        grid refinement. ``"series"``: the deformation (total-displacement) Voce form, u3 = u − Lτ, continuous
        at τc1; path-independent, so a strength that recovers along the strip is not unloaded elastically.
        ``"paper"``: the deformation form with wheel and rail neglected in the plastic range (u3 ≈ u), as the
        reference paper's text says; the stress jumps at τc1.
    temperature_dependence : bool
        Evaluate τc1, τc2, Le, Lp at the local temperature (default) or at the entry temperature (pressure only,
        the paper's Fig. 11). The temperature is computed either way.
    heat_partition : {"speed", "effusivity", "half"}
        See :func:`wheelrail.thermal.heat_partition`.
    dissipation : float
        kq, the fraction of plastic work turned into heat (paper: ≈ 1). [-]
    own_weight : float
        Weight of a cell's own heat in the kernel (1 exact; 2 is CONTACT's). [-]
    tolerance : float
        Temperature tolerance of the cell fixed point. [K]
    max_iterations : int
        Cap on the evaluations per cell. [-]
    thermal_lag_time : float
        Relaxation time τ_th of the layer temperature behind the surface flash temperature: the 3BL law sees
        T3 with dT3/dt = (T − T3)/τ_th along the bristle path, i.e. over the length ℓ = V τ_th. 0 gives T3 = T,
        the paper's literal model, which is ill-posed when the strength softens strongly with T (docs/model.md
        §7.3). [s]
    slip_memory_length : float
        d_c of a state memory over slip distance, the alternative regularisation known from CONTACT and
        rate-and-state friction: the layer's temperature state θ follows the (lagged) surface temperature as the
        layer slips, dθ/du_p = (T − θ)/d_c, so it does not change in stick and catches up within a few d_c of
        plastic slip (docs/model.md §7.3). 0 (default) switches it off; use it with ``thermal_lag_time=0``. [m]
    engine : {"numba", "numpy"}
        Compiled kernel (default) or the pure-numpy reference implementation. A law that is a plain callable
        (no :meth:`kernel_spec`) always runs on the numpy engine.
    threads : int or None
        Threads sharing the strips of the compiled kernel (the strips are independent; the results are the same
        to the last bit). None (default): numba's thread count (``NUMBA_NUM_THREADS``, all cores unless set), as
        far as every thread gets at least :data:`MIN_STRIPS_PER_THREAD` strips, once numba is loaded in the
        process; until then one thread on the compiled-ahead kernel when it is built (``make install`` builds it:
        a short command then never pays numba's half-second load; a long braking run loads numba first, see
        :func:`prefer_threads` and ``docs/tangential.md``). 1: one thread.
        The sweep workers wheelrail starts run with one thread each (they share the cores already).
    softening_reference : {"water", "law"}
        Where the thermal softening of a transition, film or mixed law starts: ``"water"`` (default) at the
        temperature of the water on the rail (the law's T_ref, and a transition temperature with it, move there:
        a warm rail keeps the calibrated strength and loses it to heating only — the contact's flash heating, a
        wheel's stored heat, the axles ahead); ``"law"`` at the law's own T_ref (the strength falls with the rail
        temperature, so a wet set calibrated at 25 °C loses its adhesion on a rail at 60 °C).
        :meth:`ThirdBodyLaw.for_contact`; the water's temperature is the ``water_temperature`` of :func:`ecf`.
    wheel_material, rail_material : Material
        Thermal properties of the two bodies (and their elastic moduli, for the film thickness of a mixed law).
    """

    plastic_branch: str = "incremental"
    temperature_dependence: bool = True
    heat_partition: str = "speed"
    dissipation: float = 1.0
    own_weight: float = 1.0
    tolerance: float = 1e-2
    max_iterations: int = 100
    thermal_lag_time: float = 6e-6
    slip_memory_length: float = 0.0
    engine: str = "numba"
    threads: int | None = None
    softening_reference: str = "water"
    wheel_material: Material = STEEL
    rail_material: Material = STEEL

    def __post_init__(self):
        check.choice("plastic_branch", self.plastic_branch, PLASTIC_BRANCHES)
        check.choice("engine", self.engine, ("numba", "numpy"))
        check.choice("heat_partition", self.heat_partition, HEAT_PARTITIONS)
        check.choice("softening_reference", self.softening_reference, ("water", "law"))
        if not isinstance(self.temperature_dependence, (bool, np.bool_)):
            raise InputError(f"temperature_dependence={self.temperature_dependence!r} must be true or false")
        check.in_range("dissipation", self.dissipation, 0.0, 1.0, "-")
        check.positive("own_weight", self.own_weight, "-")
        check.positive("tolerance", self.tolerance, "K")
        check.whole("max_iterations", self.max_iterations, 1)
        check.non_negative("thermal_lag_time", self.thermal_lag_time, "s")
        check.in_range("slip_memory_length", self.slip_memory_length, 0.0, 1e-2, "m")
        if self.threads is not None:
            check.whole("threads", self.threads, 1)

    @classmethod
    def from_dict(cls, values: dict) -> ECFOptions:
        """Options from a mapping (a parameter set's ``[options]``); unknown keys are refused by name."""
        valid = [f.name for f in fields(cls)]
        unknown = [k for k in values if k not in valid]
        if unknown:
            raise InputError(f"unknown ECF option(s) {', '.join(unknown)}; valid: {', '.join(valid)}")
        return cls(**values)

    def as_dict(self) -> dict:
        """JSON-ready options (materials as their property dicts)."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        for key in ("wheel_material", "rail_material"):
            m = out[key]
            out[key] = {f.name: getattr(m, f.name) for f in fields(m)}
        return out


def combined_displacement(grid: ContactGrid, flexibilities: Flexibilities, state: RollingState):
    """Steady bristle displacements (u_x, u_y) of combined creepage, grid order (docs/model.md Eq. 5.7). [m]

    The rigid slip of the wheel over the rail per unit rolled distance is (ξ_K − φ y, η + φ x); the spin parts
    are weighted by L1/L3 and L2/L3, so that the elastic limit τ = (u_x/L1, u_y/L2) is FASTSIM's with Kalker's
    three flexibilities: u_x = (ξ_K − φ y L1/L3) s, u_y = η s + φ (L2/L3)(x_lead² − x²)/2, s = x_lead − x.
    """
    d = grid.distance_from_leading_edge
    phi = state.spin
    r1, r2 = flexibilities.L1 / flexibilities.L3, flexibilities.L2 / flexibilities.L3
    ux = (state.kalker_creepage - phi * r1 * grid.y[:, None]) * d
    uy = state.lateral_creepage * d + phi * r2 * 0.5 * (grid.x_lead[:, None] ** 2 - grid.x**2)
    return ux, uy


def steady_displacement(grid: ContactGrid, state: RollingState) -> np.ndarray:
    """Bristle displacement of a steady passage, u = (w/V)(x_lead − x) (docs/model.md §5.2).

    Parameters
    ----------
    grid : ContactGrid
    state : RollingState

    Returns
    -------
    ndarray
        u, grid order. [m]
    """
    return (state.sliding_speed / state.rolling_speed) * grid.distance_from_leading_edge


def ecf(
    grid: ContactGrid,
    flexibilities: Flexibilities,
    state: RollingState,
    parameters: Any,
    options: ECFOptions | None = None,
    *,
    entry_temperature: float = 25.0,
    displacement: np.ndarray | None = None,
    water_temperature: float | None = None,
) -> TangentialResult:
    """Evaluate the ECF model with flash temperature on one contact patch.

    Parameters
    ----------
    grid : wheelrail.normal.ContactGrid
        Strip-adapted grid with pressure (from ``patch.grid(nx, ny)``).
    flexibilities : wheelrail.kalker.Flexibilities
        Wheel + rail flexibility; ECF uses L1 (FASTSIM L1 of the equivalent ellipse, docs/model.md §3.3). [m/Pa]
    state : RollingState
        Vehicle and wheel speed; pure longitudinal creepage.
    parameters : wheelrail.parameters.laws.ThirdBodyLaw or callable
        τc1, τc2, Le, Lp as functions of (p [Pa], T [°C]); a plain callable runs on the numpy engine.
    options : ECFOptions, optional
    entry_temperature : float
        Temperature of both surfaces entering the contact. [°C]
    displacement : ndarray, optional
        Bristle displacements (grid order) for transient kinematics; default the steady passage. [m]
    water_temperature : float, optional
        Temperature of the water (the rail's surface film) where the law's softening starts
        (``softening_reference="water"``); default the entry temperature. Above it, the entry temperature is
        heat the contact brought (a wheel's stored heat, the axles ahead). [°C]

    Returns
    -------
    TangentialResult
        ``extra["plastic_displacement"]`` holds u_p [m], ``extra["frictional_energy"]`` the frictional energy
        per unit area the surface received ahead of each cell, Σ q Δx / V [J/m²] (what the ``film`` law reads).

    Notes
    -----
    Elastic: τ = u/(L + Le) while τ ≤ τc1 (docs/model.md Eq. 5.3). Heat: q = kq τ Δu_p V/Δx with u_p
    non-decreasing along the strip (Eq. 6.1). Temperature: T = T_entry + K Σ_j q_j [√(s − s_{j−1}) − √(s − s_j)]
    with K = 2/(√π(β_w√v_w + β_r√v)) (Eq. 6.4).
    """
    cite("Meierhofer2015", "ReferencePaper", "ErtzKnothe2002")
    opts = options or ECFOptions()
    if not isinstance(state, RollingState):
        raise InputError("ecf needs a RollingState (vehicle and wheel speed)")
    L = check.positive("flexibility L1", flexibilities.L1, "m/Pa")
    T_entry = check.temperature("entry_temperature", entry_temperature)
    w = state.sliding_speed
    V = state.rolling_speed
    two_d = not state.is_pure_longitudinal
    sign = 1.0 if (w >= 0 or two_d) else -1.0
    uy = None
    if two_d:
        if opts.plastic_branch != "incremental":
            raise InputError("combined creepage (lateral creepage or spin) needs plastic_branch='incremental'")
        if displacement is not None:
            raise InputError("combined creepage is steady in wheelrail's ECF: it takes no transient displacement")
        u, uy = combined_displacement(grid, flexibilities, state)
    elif displacement is None:
        u = None  # the steady passage, Eq. 5.2, made below in kernel order
    else:
        u = np.abs(np.asarray(displacement, float))
        if u.shape != grid.shape:
            raise InputError(f"displacement has shape {u.shape}, the grid {grid.shape}")
    K = kernel_constant(
        state.wheel_speed, state.vehicle_speed, opts.wheel_material, opts.rail_material, opts.heat_partition
    )
    # kernel order: leading edge first
    if u is None:
        uf = (abs(w) / V) * grid.distance_from_leading_edge_kernel
    else:
        uf = np.ascontiguousarray(u[:, ::-1])
    uyf = np.ascontiguousarray(uy[:, ::-1]) if two_d else uf
    pf = grid.pressure_from_leading_edge
    law = parameters
    if hasattr(law, "for_contact"):
        T_water = T_entry if water_temperature is None else check.temperature("water_temperature", water_temperature)
        law = _bind(law, grid, opts, T_water)
    if opts.engine == "numba" and hasattr(law, "kernel_spec"):
        from wheelrail.tangential._scalars import EcfScalars

        code, coef = law.kernel_spec()
        scalars = EcfScalars(
            L=L,
            kq=float(opts.dissipation),
            K=float(K),
            T_entry=T_entry,
            V=float(V),
            law=code,
            temp_dep=bool(opts.temperature_dependence),
            branch=_BRANCH_CODE[opts.plastic_branch],
            own_weight=float(opts.own_weight),
            tol=float(opts.tolerance),
            maxit=int(opts.max_iterations),
            lag=float(V * opts.thermal_lag_time),
            dy=float(grid.dy),
            dc=float(opts.slip_memory_length),
            L2=float(flexibilities.L2),
            two_d=two_d,
        )
        chunks = min(kernel_threads(opts.threads), grid.shape[0] // MIN_STRIPS_PER_THREAD)
        args = (uf, uyf, pf, grid.dx_contiguous, coef, scalars)
        if chunks > 1:
            from wheelrail.tangential._kernels import ecf_kernel_threads

            out = ecf_kernel_threads(*args, chunks)
        else:
            out = _aot.run("ecf_kernel", args, _jit_ecf)
        tau, tauy, T, up, q, el, its, nonconv, force, force_y, power, energy, stats = out
        summary = {"temperature_max": float(stats[0]), "tau_max": float(stats[1]),
                   "slip_area": float(stats[2]), "max_iterations": int(stats[3])}  # fmt: skip
    else:
        L2 = float(flexibilities.L2) if two_d else None
        tau, tauy, T, up, q, el, its, nonconv, energy = _ecf_numpy(
            uf, uyf if two_d else None, pf, grid.dx, L, opts, K, T_entry, V, law, L2
        )
        force, power = float(np.sum(tau * grid.area)), float(np.sum(q * grid.area))
        force_y = float(np.sum(tauy * grid.area))
        summary = None
    back = (slice(None), slice(None, None, -1))
    tau, tauy, T, up, q, el, its, energy = (a[back] for a in (tau, tauy, T, up, q, el, its, energy))
    moment = float(np.sum((grid.x * tauy - grid.y[:, None] * tau) * grid.area)) if two_d else 0.0
    return TangentialResult(
        model="ecf",
        force_x=sign * force,
        force_y=force_y if two_d else 0.0,
        moment_z=moment,
        normal_load=grid.load,
        tau_x=tau if sign > 0 else -tau,
        tau_y=tauy if two_d else None,
        temperature=T,
        elastic=el,
        heat_flux=q,
        dissipated_power=power,
        iterations=its,
        n_unconverged=int(nonconv),
        extra={"plastic_displacement": up, "frictional_energy": energy},
        grid=grid,
        summary=summary,
    )


#: laws bound to a contact (:func:`_bind`), per law object: a curve, a braking run or a map evaluates one contact many
#: times, and binding checks the coefficients and builds the kernel's vector anew
BOUND_CACHE_SIZE = 64


def _bind(law, grid: ContactGrid, opts: ECFOptions, T_water: float):
    """The law as it applies to this contact (:meth:`ThirdBodyLaw.for_contact`): softening from the chosen
    reference; a mixed law bound to the grid's load and extent (a = the longest half-length, b = half the width)
    and Hamrock & Dowson's reduced modulus E' = 2E*. Kept per law object for the next call with the same contact."""
    if law.kind != "mixed":
        key, contact = (opts.softening_reference, T_water), {}
    else:
        from wheelrail.materials import combined_elastic

        a = float(np.max(grid.half_length))
        b = 0.5 * (float(grid.y[-1] - grid.y[0]) + grid.dy)
        modulus = 2.0 * combined_elastic(opts.wheel_material, opts.rail_material).contact_modulus
        contact = {"load": grid.load, "semi_axes": (a, b), "modulus": modulus}
        key = (opts.softening_reference, T_water, grid.load, a, b, modulus)
    memo = law.__dict__.setdefault("_bound", {})
    bound = memo.get(key)
    if bound is None:
        if len(memo) >= BOUND_CACHE_SIZE:
            memo.clear()
        bound = memo[key] = law.for_contact(T_water, opts.softening_reference, **contact)
    return bound


#: cells a job must march (time steps × loaded cells) before its default threads load numba: about 2 s of the
#: single-thread kernel, several times what loading numba costs (≈ 0.5 s), which the threads then save back
THREADS_MIN_WORK = 10_000_000


#: the calling thread's choice of :func:`one_thread`
_THREAD = threading.local()


def one_thread(on: bool = True) -> None:
    """Make ``threads=None`` mean one thread for the ECF evaluations of the calling thread, and keep its long jobs
    from loading numba for threads (:func:`prefer_threads`): what a sweep worker's tasks set, since the workers share
    the cores already. Other threads keep their default."""
    _THREAD.one = bool(on)


def prefer_threads(work_cells: float) -> bool:
    """Before a long job: load numba (so that ``threads=None`` shares the strips among its threads) when the job
    marches at least :data:`THREADS_MIN_WORK` cells on a machine of more than one core, unless the calling thread
    asked for :func:`one_thread`. Returns whether the default threads are numba's now. A short job keeps the
    compiled-ahead kernel and never loads numba."""
    if _one_thread_here():
        return False
    if "numba" not in sys.modules and work_cells >= THREADS_MIN_WORK and (os.cpu_count() or 1) > 1:
        import numba  # noqa: F401

    return _numba_threads_by_default()


def _one_thread_here() -> bool:
    return getattr(_THREAD, "one", False)


def _numba_threads_by_default() -> bool:
    """Whether ``threads=None`` means numba's threads: not in a thread that asked for :func:`one_thread`; else once
    numba is loaded, or when there is no compiled-ahead kernel (else it means that kernel, on one thread, without
    loading numba)."""
    return not _one_thread_here() and ("numba" in sys.modules or _aot.load() is None)


def kernel_threads(threads: int | None = None) -> int:
    """Threads the compiled ECF kernel may use: ``threads``; when None 1 in a thread that asked for
    :func:`one_thread`, else numba's thread count once numba is loaded (or when there is no compiled-ahead kernel),
    else 1 (the compiled-ahead kernel, without loading numba)."""
    if threads is not None:
        return int(threads)
    if not _numba_threads_by_default():
        return 1
    import numba

    return int(numba.get_num_threads())


# ------------------------------------------------------------------------------------------ numpy reference
def _stress_numpy(u, L, t1, t2, le, lp, branch):
    u1 = (L + le) * t1
    elastic = u <= u1
    tau = u / (L + le)
    dt = t2 - t1
    du = t1 * le
    if branch == "paper":
        tp = t2 - dt * np.exp(-(u - du) / (dt * lp))
    else:
        cc = (L * t2 + du - u) / dt
        z = np.minimum(0.0, (cc - L) / lp)
        for _ in range(SERIES_MAXIT):
            ez = np.exp(z)
            dz = (L * ez + lp * z - cc) / (L * ez + lp)
            z = z - dz
            if np.all(np.abs(dz) < SERIES_ATOL):
                break
        tp = t2 - dt * np.exp(np.minimum(z, 0.0))
    return np.where(elastic, tau, tp), elastic


def _stress_incremental_numpy(u, up_old, L, t1, t2, le, lp, guess=None, derivs=None):
    """The kernel's ``stress_incremental`` vectorised over strips: the same start (``guess`` where it lies right
    of u_p,old), the same elastic test and each strip's Newton iteration stopped by the kernel's own test.
    ``derivs`` = (dτc1, dτc2, dLe, dLp)/dT. Returns (τ, elastic, u_p, du_p/dT, dτ/dT)."""
    icl = 1.0 / (L + le)
    dt = t2 - t1
    ia = 1.0 / (dt * lp)
    ttr = (u - up_old) * icl
    elastic = (ttr <= t1) | ((ttr <= t2) & (ttr <= t2 - dt * np.exp(-up_old * ia)))
    x = up_old.copy() if guess is None else np.where(guess > up_old, guess, up_old)
    e = np.zeros_like(x)
    live = ~elastic
    for _ in range(NEWTON_MAXIT):
        if not np.any(live):
            break
        en = dt * np.exp(-x * ia)
        f = (u - x) * icl - t2 + en
        g = icl + en * ia
        step = f / g
        x = np.where(live, x + step, x)
        e = np.where(live, en, e)
        live = live & ~(en * ia * ia * step * step <= 2.0 * NEWTON_RTOL * (np.abs(x) + 1e-9) * g)
    d1, d2, dle, dlp = (0.0, 0.0, 0.0, 0.0) if derivs is None else derivs
    tau = (u - x) * icl
    ddt = d2 - d1
    da = ddt * lp + dt * dlp
    dx = (-tau * dle * icl - d2 + e * ia * (ddt * lp + x * da * ia)) / (icl + e * ia)
    dtau = -(dx + tau * dle) * icl
    return (np.where(elastic, ttr, tau), elastic, np.where(elastic, up_old, x), np.where(elastic, 0.0, dx),
            np.where(elastic, -ttr * dle * icl, dtau))  # fmt: skip


def _stress_incremental_2d_numpy(ux, uy, upx, upy, ub, L1, L2, t1, t2, le, lp, guess=None, derivs=None):
    """The kernel's two-dimensional incremental law (``stress_incremental_2d``), vectorised over strips.
    Returns (τx, τy, elastic, u_p,x, u_p,y, ū_p, d(τ·Δu_p)/dT, dū_p/dT)."""
    cx, cy = L1 + le, L2 + le
    tx, ty = (ux - upx) / cx, (uy - upy) / cy
    m = np.hypot(tx, ty)
    safe = np.where(m > 0, m, 1.0)
    nx_, ny_ = np.where(m > 0, tx / safe, 1.0), np.where(m > 0, ty / safe, 0.0)
    cn = np.hypot(cx * nx_, cy * ny_)
    d1, d2, dle, dlp = (0.0, 0.0, 0.0, 0.0) if derivs is None else derivs
    zero = np.zeros_like(cn)
    tau, elastic, ub_new, dx, dtau = _stress_incremental_numpy(ub + cn * m, ub, cn, t1, t2, zero, lp, guess,
                                                               (d1, d2, zero, dlp))  # fmt: skip
    elastic = elastic | (m <= 0)
    d = m - tau
    dwork = np.where(np.asarray(dle) == 0.0, dtau * (m - 2.0 * tau) * (cx * nx_ * nx_ + cy * ny_ * ny_), np.nan)
    return (np.where(elastic, tx, tau * nx_), np.where(elastic, ty, tau * ny_), elastic,
            np.where(elastic, upx, upx + cx * nx_ * d), np.where(elastic, upy, upy + cy * ny_ * d),
            np.where(elastic, ub, ub_new), np.where(elastic, 0.0, dwork), np.where(elastic, 0.0, dx))  # fmt: skip


def _ecf_numpy(u, uy, p, dx, L, opts, K, T_start, V, law, L2=None):
    """Pure-numpy reference: the kernel's algorithm vectorised over strips, marching along them (``uy`` and
    ``L2`` given: two-dimensional bristles, the incremental law)."""
    ny, nx = u.shape
    two_d = uy is not None
    dx = np.asarray(dx, float)
    h = np.where(dx > 0, dx, 1.0)
    W = kernel_weights(nx, 1.0, 1.0)
    sq = np.sqrt(h)
    tau, tauy, T, up, q = (np.zeros((ny, nx)) for _ in range(5))
    el = np.ones((ny, nx), bool)
    its = np.zeros((ny, nx), np.int64)
    nonconv = 0
    up_prev, upx_prev, upy_prev = np.zeros(ny), np.zeros(ny), np.zeros(ny)
    c_own = K * opts.own_weight * np.sqrt(0.5 * h)
    tol, maxit = opts.tolerance, opts.max_iterations
    branch = opts.plastic_branch
    lag = V * opts.thermal_lag_time
    al = np.exp(-h / lag) if lag > 0 else np.zeros(ny)
    T3 = np.full(ny, float(T_start))
    dc = opts.slip_memory_length
    history = getattr(law, "needs_history", False)
    # the derivative of the heat flux with respect to the temperature (Newton steps) is known for the built-in
    # laws with the incremental plastic branch and no slip memory; elsewhere the step needs no derivative
    derivative = hasattr(law, "evaluate_with_derivative") and branch == "incremental" and dc <= 0
    E = np.zeros(ny)
    energy = np.zeros((ny, nx))
    theta = np.full(ny, float(T_start))
    dup_prev = np.zeros(ny)
    kap = np.zeros(ny)
    nan = np.full(ny, np.nan)

    def stress_at(Tl, uk, uyk, pk, guess):
        """(τx, τy, elastic, ū_p, u_p,x, u_p,y, d(τ·Δu_p)/dTl, dū_p/dTl) of every strip's cell with the layer at
        Tl (the derivatives NaN and 0 where unknown)."""
        args = (pk, Tl, E, V) if history else (pk, Tl)
        if derivative:
            vals = law.evaluate_with_derivative(*args)
        else:
            vals = (*law(*args), 0.0, 0.0, 0.0, 0.0)
        t1, t2, le, lp, d1, d2, dle, dlp = (np.broadcast_to(np.asarray(a, float), (ny,)) for a in vals)
        if two_d:
            tx, ty, ek, px, py, ub, dw, dxl = _stress_incremental_2d_numpy(uk, uyk, upx_prev, upy_prev, up_prev, L,
                                                                           L2, t1, t2, le, lp, guess,
                                                                           (d1, d2, dle, dlp))  # fmt: skip
            return tx, ty, ek, ub, px, py, (dw if derivative else nan), dxl
        if branch == "incremental":
            tk, ek, upk, dxl, dtau = _stress_incremental_numpy(uk, up_prev, L, t1, t2, le, lp, guess,
                                                               (d1, d2, dle, dlp))  # fmt: skip
            dw = dtau * (upk - up_prev) + tk * dxl if derivative else nan
            return tk, np.zeros(ny), ek, upk, upk, np.zeros(ny), dw, dxl
        tk, ek = _stress_numpy(uk, L, t1, t2, le, lp, branch)
        upk = np.where(ek, up_prev, np.maximum(up_prev, uk - (L + le) * tk))
        return tk, np.zeros(ny), ek, upk, upk, np.zeros(ny), nan, np.zeros(ny)

    def state(Tv, uk, uyk, pk, guess):
        """The cell of every strip at surface temperature Tv: (τx, τy, elastic, ū_p, u_p,x, u_p,y, q, T_layer,
        dq/dTv, dū_p/dTv)."""
        if not opts.temperature_dependence:
            Tl = np.full(ny, float(T_start))
            cell = stress_at(Tl, uk, uyk, pk, guess)
        elif dc > 0:  # the kernel's substitution on the cell's plastic slip, all strips at once
            T_lag = al * T3 + (1 - al) * Tv
            x, todo = guess.copy(), np.ones(ny, bool)
            cell, Tl = None, T_lag.copy()
            for _ in range(MEMORY_MAXIT):
                Tm = theta + (1 - np.exp(-np.maximum(x - up_prev, 0.0) / dc)) * (T_lag - theta)
                new = stress_at(Tm, uk, uyk, pk, x)
                cell = new if cell is None else tuple(np.where(todo, n, o) for n, o in zip(new, cell))
                Tl = np.where(todo, Tm, Tl)
                conv = np.abs(cell[3] - x) <= NEWTON_RTOL * (np.abs(cell[3]) + 1e-9)
                x = np.where(todo, cell[3], x)
                todo = todo & ~conv
                if not np.any(todo):
                    break
            cell = (*cell[:6], nan, np.zeros(ny))
        else:
            Tl = al * T3 + (1 - al) * Tv
            cell = stress_at(Tl, uk, uyk, pk, guess)
        tk, tyk, ek, ub, px, py, dw, dxl = cell
        work = tk * (px - upx_prev) + tyk * (py - upy_prev) if two_d else tk * (ub - up_prev)
        f = opts.dissipation * V / h
        return tk, tyk, ek, ub, px, py, f * work, Tl, (1 - al) * f * dw, (1 - al) * dxl

    for k in range(nx):
        s = (q[:, :k] @ W[k, :k]) * sq if k else np.zeros(ny)
        base = T_start + K * s
        uk, pk = u[:, k], p[:, k]
        uyk = uy[:, k] if two_d else None
        active = (pk > 0) & (dx > 0)
        energy[:, k] = E
        # the kernel's iteration on every strip at once (see ecf_kernel): ``phase`` 0 at base, 1 climbing from the
        # cold side, 2 bracketed between ``ta`` and ``Tb``
        Tt, Tb, ta = base.copy(), base.copy(), base.copy()
        ra, rb, r0, d0, del0 = (np.zeros(ny) for _ in range(5))
        phase, nev, side = (np.zeros(ny, np.int64) for _ in range(3))
        xg, Tg, sg = up_prev + dup_prev, base.copy(), np.zeros(ny)
        live = active.copy()
        done_ok = ~active
        cur = None
        while np.any(live):
            new = state(Tt, uk, uyk, pk, xg + sg * (Tt - Tg))
            cur = new if cur is None else tuple(np.where(live, n, o) for n, o in zip(new, cur))
            xg, Tg, sg = np.where(live, new[3], xg), np.where(live, Tt, Tg), np.where(live, new[9], sg)
            nev = nev + live
            with np.errstate(divide="ignore", invalid="ignore"):
                r = base + c_own * new[6] - Tt
                dr = c_own * new[8] - 1.0
                newton = dr < 0.0
                upd = live & (nev == 2) & (d0 != 0.0)
                kap = np.where(upd, 2.0 * (r - r0 - d0 * del0) / (del0 * del0), kap)
                # phase 0: at base
                p0 = live & (phase == 0)
                conv0 = p0 & ((r < tol) | (not opts.temperature_dependence))
                go0 = p0 & ~conv0
                sN = -r / dr
                sK = np.maximum(2.0 * r / (-dr + np.sqrt(dr * dr - 2.0 * kap * r)), 0.5 * sN)
                step0 = np.where(newton, np.minimum(np.where(kap < 0.0, sK, sN), 10.0 * r), r)
                ra, rb = np.where(p0, r, ra), np.where(p0, r, rb)
                r0 = np.where(go0 & newton, r, r0)
                d0 = np.where(go0, np.where(newton, dr, 0.0), d0)
                del0 = np.where(go0 & newton, step0, del0)
                Tn_ = np.where(go0, base + step0, Tt)
                # phase 1, still below the root: Newton, or a secant-accelerated fixed-point step
                p1 = live & (phase == 1) & (r >= tol)
                slope = np.where(Tt != ta, (r - ra) / (Tt - ta), 0.0)
                sec = np.where(slope < 0.0, np.minimum(np.maximum(-r / slope, r), 10.0 * r), r)
                step1 = np.where(newton, np.minimum(-r / dr, 10.0 * r), sec)
                stop1 = p1 & (nev >= maxit)
                ta, ra = np.where(p1, Tt, ta), np.where(p1, r, ra)
                # the bracket (phase 1 on overshooting, then 2)
                p2 = live & (phase >= 1) & ~p1
                first = p2 & (phase == 1)
                flip = p2 & ~first & (r * rb < 0.0)
                keep = p2 & ~first & ~flip
                ta, ra = np.where(flip, Tb, ta), np.where(flip, rb, ra)
                side = np.where(flip, 0, np.where(keep, side + 1, side))
                ra = np.where(keep & (side > 1), 0.5 * ra, ra)
                Tb, rb = np.where(p1 | p2, Tt, Tb), np.where(p1 | p2, r, rb)
                conv2 = p2 & (np.abs(r) < tol)
                stop2 = p2 & ~conv2 & (nev >= maxit)
                cont2 = p2 & ~conv2 & ~stop2
                Tn = Tt - r / dr
                inside = newton & (((ta < Tn) & (Tn < Tt)) | ((Tt < Tn) & (Tn < ta)))
                Tn_ = np.where(p1, Tt + step1, Tn_)
                Tn_ = np.where(cont2, np.where(inside, Tn, Tt - r * (Tt - ta) / (r - ra)), Tn_)
            phase = np.where(go0, 1, np.where(first, 2, phase))
            done_ok = done_ok | conv0 | conv2
            live = live & ~(conv0 | stop1 | conv2 | stop2)
            Tt = Tn_
        if cur is None:
            cur = state(base, uk, uyk, pk, up_prev)
        tk, tyk, ek, ub, px, py, qk, Tl, _, _ = cur
        nonconv += int(np.sum(active & ~done_ok))
        tau[:, k] = np.where(active, tk, 0.0)
        tauy[:, k] = np.where(active, tyk, 0.0)
        T[:, k] = np.where(active, Tb + rb, base)
        up[:, k] = np.where(active, ub, up_prev)
        q[:, k] = np.where(active, qk, 0.0)
        el[:, k] = np.where(active, ek, True)
        its[:, k] = np.where(active, nev, 0)
        dup_prev = np.where(active, up[:, k] - up_prev, dup_prev)
        up_prev = up[:, k]
        upx_prev = np.where(active, px, upx_prev)
        upy_prev = np.where(active, py, upy_prev)
        T3 = al * T3 + (1 - al) * T[:, k]
        theta = np.where(active, Tl, theta)
        E = E + np.where(active, q[:, k] * h / V, 0.0)
    return tau, tauy, T, up, q, el, its, nonconv, energy


def _jit_ecf():
    from wheelrail.tangential._kernels import ecf_kernel

    return ecf_kernel


def ecf_parameters(params, default: str = "wet", kind: str | None = None, name: str = "ecf") -> tuple:
    """An ECF-family model's parameter choice as (law, options stored with the set, set name, provenance): a set
    name or ``.toml`` file (None: ``default``), a :class:`~wheelrail.parameters.ParameterSet`, a
    :class:`~wheelrail.parameters.laws.ThirdBodyLaw` or (ECF only) a callable ``(p, T) -> law values``; ``kind``
    requires the law's kind (``"mixed"``)."""
    from wheelrail.parameters import ParameterSet
    from wheelrail.parameters.laws import ThirdBodyLaw

    if params is None or isinstance(params, (str, ParameterSet)):
        ps = params if isinstance(params, ParameterSet) else ParameterSet(params or default, "ecf")
        out = ps.law(), ps.options, ps.name, ps.provenance
    elif isinstance(params, ThirdBodyLaw) or (callable(params) and kind is None):
        out = params, {}, None, {}
    else:
        raise InputError(f"{name} parameters: a set name, a ParameterSet, a ThirdBodyLaw or a callable (p, T)")
    got = getattr(out[0], "kind", None)
    if kind is not None and got != kind:
        raise InputError(f'the {name} model takes a set with law = "{kind}" (e.g. wet-{kind}), not a {got} law')
    return out
