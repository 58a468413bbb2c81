"""The Kik–Piotrowski (KP) method of non-Hertzian normal contact, with virtual penetration.

References
----------
.. [1] J. Piotrowski, W. Kik, "A simplified model of wheel/rail contact mechanics for non-Hertzian problems and
   its application in rail vehicle dynamic simulations", Vehicle System Dynamics 46 (2008) 27–48,
   doi:10.1080/00423110701586444.
.. [2] The reference paper (wet braking at 300 km/h), Eqs. 1–5; reconstructed in ``docs/model.md`` from
   ``docs/model.md`` §2.4–2.7.
"""

from __future__ import annotations

import math

import numpy as np

from wheelrail import _validate as check
from wheelrail.citations import cite
from wheelrail.errors import ConvergenceError, InputError, NoContactError
from wheelrail.normal.elliptic import complete_elliptic
from wheelrail.normal.patch import Patch

__all__ = ["kp_for_approach", "kp_for_load", "strip_kernel_integral", "EPSILON_KP", "JUMP_TOLERANCE"]

#: a load that falls in a jump of N(δ) is met at the jump's closer side when that side carries the load within this
#: fraction; the contact then carries (and reports) that side's load, ``NormalContact.requested_load`` the asked one
JUMP_TOLERANCE = 1e-2

#: Kik and Piotrowski's reduction factor of the virtual penetration
EPSILON_KP = 0.55
#: default lateral gap below which interpenetration regions form one patch (wheelrail's choice, after CONTACT's
#: DIST_COMB/DIST_SEP/ANGL_SEP patch-combination parameters, ``src/m_wrprof_data.f90``) [m]
COMBINE_DISTANCE = 4e-3
#: default difference of surface inclination that keeps regions apart [rad]
SEPARATE_ANGLE = 0.2


def strip_kernel_integral(half_length, distance):
    """I(x_l, y) = ∫ √(x_l² − x²)/√(x² + y²) dx over [−x_l, x_l] in closed form.

    Parameters
    ----------
    half_length : array_like
        Strip half-length x_l ≥ 0. [m]
    distance : array_like
        Lateral distance y ≠ 0 of the strip from the kernel origin. [m]

    Returns
    -------
    ndarray
        I = 2 √(x_l² + y²) [K(m) − E(m)], m = x_l²/(x_l² + y²). [m]
    """
    xl = np.asarray(half_length, float)
    y2 = np.asarray(distance, float) ** 2
    r2 = xl**2 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        m = np.where(r2 > 0, xl**2 / r2, 0.0)
    m = np.minimum(m, 1.0 - 1e-16)
    k, e = complete_elliptic(m)
    return 2.0 * np.sqrt(r2) * (k - e)


def _runs(mask):
    """Start/stop index pairs of the runs of True."""
    d = np.diff(np.concatenate(([0], mask.view(np.int8), [0])))
    return np.flatnonzero(d == 1), np.flatnonzero(d == -1)


def kp_for_approach(
    s,
    separation,
    rolling_radius,
    approach,
    contact_modulus,
    epsilon=EPSILON_KP,
    method="kp",
    min_strips: int = 3,
    coupled: bool = True,
    combine_distance: float = COMBINE_DISTANCE,
    separate_angle: float = SEPARATE_ANGLE,
    slope=None,
    **patch_kw,
):
    """KP contact patches for a prescribed approach δ.

    Parameters
    ----------
    s : ndarray
        Uniform lateral grid in the contact plane. [m]
    separation : ndarray
        Undeformed separation f(s) ≥ 0 with min f = 0. [m]
    rolling_radius : float
        Wheel radius R at the contact point (longitudinal gap x²/(2R)). [m]
    approach : float
        Rigid-body approach δ > 0. [m]
    contact_modulus : float
        E* = E/(2(1−ν²)) for equal bodies. [Pa]
    epsilon : float or ndarray
        Virtual-penetration factor ε (0.55), or ε(s) per grid point (KPEC). [-]
    method : str
        Name stored in the patches.
    min_strips : int
        Runs of interpenetration narrower than this many grid points are ignored. [-]
    coupled : bool
        Couple separate patches elastically (default): the displacement at each patch's point of first
        contact includes the other patches' pressure, and a patch whose amplitude comes out negative (lifted
        by its neighbours) is dropped. ``False`` treats every patch on its own.
    combine_distance : float
        Regions of interpenetration whose lateral gap is at most this are combined into one patch with one
        pressure field (one p0, Eqs. 3–5 applied to the combined region). [m]
    separate_angle : float
        Regions whose surface inclinations differ by this much or more stay separate patches. [rad]
    slope : ndarray, optional
        Surface slope dn/ds of the rail in the contact plane on ``s`` (for ``separate_angle``). [-]

    Returns
    -------
    list of Patch
        One patch per run of virtual interpenetration g = εδ − f > 0, largest load first.

    Notes
    -----
    Eqs. 1–5 of the reference paper ([1]_): g(y) = εδ − f(y), x_l = √(2Rg) (Eq. 2),
    p = p0/x_l0 √(x_l² − x²) (Eq. 3), and the elastic condition that the Boussinesq displacement at the patch's
    point of first contact equals its approach δ_i = δ − f_min,i:

    .. math:: N_i = \\pi E^* \\delta_i \\frac{D_1}{D_3},\\quad D_1 = \\frac{\\pi}{2}\\int x_l^2\\,dy,\\quad
              D_3 = \\int I(x_l(y), y - y_0)\\,dy

    (Eqs. 4–5). The log-singular cell at the origin is integrated analytically, 4 x0 h ln(4 x0/h) over
    [−h, h]. Regions closer than ``combine_distance`` in one contact plane form one patch (one pressure
    field, as CONTACT combines nearby patches). Each patch has its own kernel origin and approach; with
    ``coupled=True`` the amplitudes solve Σ_k D3[i,k] p_k = π E* δ_i (a choice of wheelrail: P&K's rule for
    separate patches is not known).
    """
    if not (approach > 0 and math.isfinite(approach)):
        raise NoContactError(
            f"no contact: approach δ = {approach * 1e6:.4g} µm ≤ 0 (minimum gap {-approach * 1e6:.4g} µm)"
        )
    core = _kp_core(
        s,
        separation,
        rolling_radius,
        approach,
        contact_modulus,
        epsilon,
        min_strips,
        coupled,
        combine_distance,
        separate_angle,
        slope,
    )
    return _patches(core, float(s[1] - s[0]), rolling_radius, method, patch_kw)


def _kp_core(
    s,
    f,
    rolling_radius,
    approach,
    contact_modulus,
    epsilon,
    min_strips,
    coupled,
    combine_distance,
    separate_angle,
    slope,
):
    """The KP solution as plain arrays: list of (s, x_l, j0, δ_i, regions, amplitude, D1, D3_ii)."""
    h = float(s[1] - s[0])
    g = epsilon * approach - f
    starts, stops = _runs(g > 0)
    keep = stops - starts >= min_strips
    runs = list(zip(starts[keep].tolist(), stops[keep].tolist()))
    if not runs:
        return []
    groups = _group_runs(runs, s, f, slope, combine_distance, separate_angle) if len(runs) > 1 else [runs]
    hh = 0.5 * h
    items = []
    for grp in groups:
        i0, i1 = grp[0][0], grp[-1][1]
        xl = np.sqrt((2.0 * rolling_radius) * np.maximum(g[i0:i1], 0.0))
        j0 = int(np.argmin(f[i0:i1]))
        items.append((s[i0:i1], xl, j0, approach - f[i0 + j0], len(grp)))
    n = len(items)
    # d3[i, k]: displacement integral of patch k (unit amplitude) at the point of first contact of patch i
    d3 = np.empty((n, n))
    for i, (ssi, _, j0i, _, _) in enumerate(items):
        yi = ssi[j0i]
        for k, (ssk, xlk, j0k, _, _) in enumerate(items):
            kern = strip_kernel_integral(xlk, ssk - yi)
            if i == k:
                kern[j0k] = 0.0
                x0 = xlk[j0k]
                d3[i, k] = kern.sum() * h + 4.0 * x0 * hh * math.log(4.0 * x0 / hh)
            else:
                d3[i, k] = kern.sum() * h
    rhs = math.pi * contact_modulus * np.array([it[3] for it in items])
    if n == 1:
        alive, amp = [0], rhs / d3[0, 0]
    else:
        alive = list(range(n))
        while True:
            sub = np.ix_(alive, alive)
            amp = np.linalg.solve(d3[sub], rhs[alive]) if coupled else rhs[alive] / np.diag(d3)[alive]
            if np.all(amp > 0) or len(alive) == 1:
                break
            # a patch pressed apart by its neighbours carries no load: drop it and solve again
            alive = [a for a, v in zip(alive, amp) if v > 0]
    out = []
    for k, scale in zip(alive, amp):
        ss, xl, j0, delta_i, nreg = items[k]
        d1 = 0.5 * math.pi * float(np.dot(xl, xl)) * h
        out.append((ss, xl, j0, delta_i, nreg, float(scale), d1, float(d3[k, k])))
    return out


def _core_load(core):
    return sum(c[5] * c[6] for c in core)


def _patches(core, h, rolling_radius, method, patch_kw):
    patches = []
    for ss, xl, j0, delta_i, nreg, scale, d1, d3 in core:
        # strip coordinates: pad one empty node on each side so that interpolation falls to zero at the edges
        yy = np.concatenate(([ss[0] - h], ss, [ss[-1] + h]))
        xx = np.concatenate(([0.0], xl, [0.0]))
        patches.append(
            Patch(
                y=yy,
                half_length=xx,
                x_centre=np.zeros_like(yy),
                p_strip=scale * xx,
                origin=float(ss[j0]),
                approach=float(delta_i),
                method=method,
                rolling_radius=float(rolling_radius),
                extra={"load": scale * d1, "D1": d1, "D3": d3, "regions": nreg},
                **patch_kw,
            )
        )
    patches.sort(key=lambda p: -p.load)
    return patches


def _group_runs(runs, s, f, slope, combine_distance, separate_angle):
    """Combine neighbouring interpenetration runs that lie close together in one contact plane."""
    groups = [[runs[0]]]
    for run in runs[1:]:
        prev = groups[-1][-1]
        gap = s[run[0]] - s[prev[1] - 1]
        same_plane = True
        if slope is not None:
            ja = prev[0] + int(np.argmin(f[prev[0] : prev[1]]))
            jb = run[0] + int(np.argmin(f[run[0] : run[1]]))
            same_plane = abs(math.atan(slope[ja]) - math.atan(slope[jb])) < separate_angle
        if gap <= combine_distance and same_plane:
            groups[-1].append(run)
        else:
            groups.append([run])
    return groups


def _total_load(patches):
    return sum(p.load for p in patches)


def kp_for_load(
    s,
    separation,
    rolling_radius,
    load,
    contact_modulus,
    epsilon=EPSILON_KP,
    method="kp",
    epsilon_of_approach=None,
    rtol: float = 1e-9,
    max_iter: int = 120,
    min_strips: int = 3,
    coupled: bool = True,
    combine_distance: float = COMBINE_DISTANCE,
    separate_angle: float = SEPARATE_ANGLE,
    slope=None,
    approach_guess: float | None = None,
    **patch_kw,
):
    """KP contact for a prescribed normal load: root-find of N(δ) = load.

    Parameters
    ----------
    s : ndarray
        Uniform lateral grid in the contact plane. [m]
    separation : ndarray
        Undeformed separation f(s) ≥ 0 with min f = 0. [m]
    rolling_radius : float
        Wheel radius at the contact point. [m]
    load : float
        Normal force > 0. [N]
    contact_modulus : float
        E*. [Pa]
    epsilon : float or ndarray
        Virtual-penetration factor. [-]
    method : str
        Name stored in the patches.
    epsilon_of_approach : callable, optional
        δ ↦ ε(s) for methods whose ε depends on δ (KPEC).
    rtol : float
        Relative tolerance on the load. [-]
    max_iter : int
        Cap on the evaluations of N(δ). [-]
    min_strips, coupled, combine_distance, separate_angle, slope :
        As :func:`kp_for_approach`.
    approach_guess : float, optional
        Starting value of δ (e.g. the Hertz approach). [m]

    Returns
    -------
    approach : float
        δ. [m]
    patches : list of Patch

    Raises
    ------
    ConvergenceError
        The root-find did not reach ``rtol`` within ``max_iter`` evaluations (the residuals are attached).

    Notes
    -----
    N(δ) grows about as δ^(3/2); the root is found by the secant method on (ln δ, ln N), safeguarded by
    bisection inside a bracket. Where N(δ) jumps (a region appears or merges: KPEC's correction changes there) and
    the load lies inside the jump, the bracket closes on it and the error names both sides.
    """
    if not (check.is_real(load) and math.isfinite(load) and load > 0):
        raise InputError(f"normal load {load!r} N is not allowed: must be a finite positive force")

    cite("PiotrowskiKik2008", "ReferencePaper")
    opts = (min_strips, coupled, combine_distance, separate_angle, slope)
    h = float(s[1] - s[0])

    def n_of(delta):
        eps = epsilon_of_approach(delta) if epsilon_of_approach is not None else epsilon
        core = _kp_core(s, separation, rolling_radius, delta, contact_modulus, eps, *opts)
        return _core_load(core), core

    d = 5e-5 if approach_guess is None else approach_guess
    n, core = n_of(d)
    tries = 0
    while n <= 0 and tries < 40:
        d *= 2.0
        n, core = n_of(d)
        tries += 1
    if n <= 0:
        raise NoContactError(
            f"no contact patch forms for any approach up to {d * 1e3:.3g} mm: check the profiles and the grid window"
        )
    name = method.upper()
    lo = hi = None  # bracket in ln δ, with the loads at its ends
    n_lo = n_hi = None
    x, y = math.log(d), math.log(n / load)
    hist = [abs(n / load - 1)]
    xp = yp = None
    for _ in range(max_iter):
        if abs(n / load - 1) <= rtol:
            return math.exp(x), _patches(core, h, rolling_radius, method, patch_kw)
        if y < 0:
            if lo is None or x > lo:
                lo, n_lo = x, n
        elif hi is None or x < hi:
            hi, n_hi = x, n
        if lo is not None and hi is not None and hi - lo < 1e-9:
            # N(δ) steps here (a region appears or merges; KPEC's ε(δ) jumps with it): a step whose closer side
            # lies within JUMP_TOLERANCE of the load is accepted there, and the contact reports the load it carries
            best = min((abs(n_lo / load - 1), lo), (abs(n_hi / load - 1), hi))
            if best[0] < JUMP_TOLERANCE:
                n, core = n_of(math.exp(best[1]))
                return math.exp(best[1]), _patches(core, h, rolling_radius, method, patch_kw)
            if n_lo == 0 or n_lo < 1e-3 * n_hi:
                # the first strips of the grid already carry more than the load: below the grid's resolution
                raise InputError(
                    f"{name}: the load {load:.4g} N is below what the lateral grid resolves (spacing "
                    f"{(s[1] - s[0]) * 1e6:.3g} µm): the smallest patch it forms carries {n_hi:.4g} N; give a "
                    "larger load or a finer spacing"
                )
            raise ConvergenceError(
                f"{name}: the load {load / 1e3:.4g} kN falls in a jump of N(δ): δ = {math.exp(lo) * 1e6:.6g} µm "
                f"carries {n_lo / 1e3:.4g} kN, δ = {math.exp(hi) * 1e6:.6g} µm carries {n_hi / 1e3:.4g} kN "
                "(a region appears or merges there); choose a load outside the jump",
                hist,
            )
        if xp is None or yp == y:
            xn = x - y / 1.5
        else:
            xn = x - y * (x - xp) / (y - yp)
        if lo is not None and hi is not None and not (lo < xn < hi):
            xn = 0.5 * (lo + hi)
        xp, yp = x, y
        x = xn
        n, core = n_of(math.exp(x))
        if n <= 0:
            y = -50.0
            hist.append(1.0)
            continue
        y = math.log(n / load)
        hist.append(abs(n / load - 1))
    raise ConvergenceError(
        f"{name} load iteration did not converge: |N/N_target − 1| = {hist[-1]:.2e} after {max_iter} evaluations",
        hist,
    )
