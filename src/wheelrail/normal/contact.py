"""Normal-contact solutions: the :class:`NormalContact` result, :func:`solve_normal` (a placed geometry and a
load), :func:`solve_contact` (profiles in, one call), :func:`hertz_from_radii` and :func:`ellipse_contact`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from wheelrail import _validate as check
from wheelrail.errors import ConvergenceError, InputError, NoContactError
from wheelrail.geometry import place_wheel_on_rail
from wheelrail.materials import STEEL, CombinedElastic, Material, combined_elastic
from wheelrail.normal.hertz import HertzSolution, curvatures_from_radii
from wheelrail.normal.hertz import hertz as hertz_solution
from wheelrail.normal.kik_piotrowski import COMBINE_DISTANCE, EPSILON_KP, SEPARATE_ANGLE, kp_for_load
from wheelrail.normal.kpec import kpec_epsilon
from wheelrail.normal.patch import ContactGrid, Patch
from wheelrail.registry import Registry

__all__ = [
    "NormalProblem",
    "NORMAL_METHODS",
    "solve_normal",
    "ellipse_contact",
    "normal_methods",
    "NormalContact",
    "Patch",
    "ContactGrid",
    "hertz_patch",
    "hertz_from_radii",
    "profile_curvature",
]

#: an exact patch resolved by fewer elements than this along its length is warned of (NormalContact.warnings)
MIN_ELEMENTS_ACROSS = 10

NORMAL_METHODS = Registry("normal-contact method")
NORMAL_METHODS.register(
    "hertz",
    lambda pb: _hertz_method(pb),
    "Hertz ellipse from the curvatures at the contact point (exact elliptic integrals)",
    ("Johnson1985",),
)
NORMAL_METHODS.register(
    "kp",
    lambda pb: _kp_method(pb),
    "Kik–Piotrowski virtual penetration with ε = 0.55 (the reference paper's method)",
    ("PiotrowskiKik2008",),
)
NORMAL_METHODS.register(
    "kpec",
    lambda pb: _kpec_method(pb),
    "Kik–Piotrowski with ellipse correction ε(y), region by region (CONTACT's KPEC on one region; gives Hertz on "
    "elliptic gaps; CONTACT's own beside it in docs/normal-contact.md)",
    ("PiotrowskiKik2008", "CONTACT"),
)

NORMAL_METHODS.register(
    "exact",
    lambda pb: _exact_method(pb),
    "Kalker's half-space theory on a grid (FFT-accelerated conjugate gradients, Polonsky & Keer 1999)",
    ("Kalker1990", "PolonskyKeer1999"),
)


def normal_methods() -> dict[str, str]:
    """Names and one-line descriptions of the normal-contact methods."""
    return NORMAL_METHODS.describe()


@dataclass(frozen=True)
class NormalContact:
    """Result of a normal-contact solution (SI units).

    Attributes
    ----------
    method : str
    load : float
        Total normal force. [N]
    approach : float
        Rigid-body approach δ. [m]
    patches : list of Patch
        Largest load first.
    contact_angle : float
        [rad]
    rolling_radius : float
        [m]
    elastic : CombinedElastic
    hertz : HertzSolution or None
        The Hertz solution for the same curvatures (reference).
    requested_load : float or None
        The normal force asked for, where the patches carry another (a KP/KPEC load that falls in a jump of
        N(δ), met within :data:`~wheelrail.normal.kik_piotrowski.JUMP_TOLERANCE` at its closer side). [N]
    vertical_load : float or None
        The vertical force the pressure carries, Σ p ΔA cos γ with each element's own inclination, where the
        solution balanced it (the exact method lowering the wheel vertically); else load · cos γ of the first
        contact. [N]
    lateral_load : float or None
        The lateral component of the normal force on the wheel, Σ p ΔA sin γ, positive towards the track centre (a
        flange contact's guiding force); the exact method sums it element by element, else N sin γ of the first
        contact. [N]
    elastic_limit : float
        The peak pressure above which the elastic solution is beyond the steel's elastic limit: the shakedown
        pressure 4k of the weaker body (:attr:`wheelrail.materials.Material.shakedown_pressure`). [Pa]
    neglected_yaw : float
        A wheelset yaw that the method does not see (Hertz, KP and KPEC work on the 2-D profile section; the exact
        method takes it into its gap). [rad]
    """

    @property
    def warnings(self) -> list[str]:
        """What the result's reader must know: a peak pressure beyond the elastic limit, a load met in a jump."""
        out = []
        if self.p_max > self.elastic_limit:
            out.append(
                f"p_max {self.p_max / 1e6:.0f} MPa exceeds the shakedown limit 4k = {self.elastic_limit / 1e6:.0f} MPa "
                "of the steel: an elastic solution beyond the elastic limit (plastic flow would lower the peak and "
                "widen the patch)"
            )
        if self.neglected_yaw:
            out.append(
                f"the wheelset's yaw of {self.neglected_yaw * 1e3:g} mrad is neglected by the {self.method} method "
                "(the 2-D profile section; it gives the creepages only): in CONTACT 12 mrad moves the area by about "
                "20 % in flange-root contact; the exact method takes yaw into its gap"
            )
        for k, p in enumerate(self.patches, 1):
            xn = getattr(p, "x_nodes", None)
            if xn is not None and len(xn) > 1:
                n = int(round(p.length / float(xn[1] - xn[0])))
                if n < MIN_ELEMENTS_ACROSS:
                    out.append(
                        f"patch {k} is {p.length * 1e3:.3g} mm long and resolved by {n} elements of "
                        f"{float(xn[1] - xn[0]) * 1e3:.3g} mm (fewer than {MIN_ELEMENTS_ACROSS}): its pressure and "
                        "area are coarse; use smaller elements"
                    )
        if self.requested_load is not None:
            out.append(
                f"the load falls in a jump of N(δ) (a region appears or merges): the patches carry "
                f"{self.load / 1e3:.4g} kN of the {self.requested_load / 1e3:.4g} kN asked"
            )
        return out

    method: str
    load: float
    approach: float
    patches: list[Patch]
    contact_angle: float
    rolling_radius: float
    elastic: CombinedElastic
    hertz: HertzSolution | None = None
    geometry: object = field(default=None, compare=False, repr=False)
    requested_load: float | None = None
    vertical_load: float | None = None
    lateral_load: float | None = None
    elastic_limit: float = math.inf
    neglected_yaw: float = 0.0

    @property
    def main(self) -> Patch:
        """The patch carrying the largest load."""
        return self.patches[0]

    @property
    def area(self) -> float:
        """Total contact area. [m²]"""
        return float(sum(p.area for p in self.patches))

    @property
    def p_max(self) -> float:
        """Largest pressure. [Pa]"""
        return float(max(p.p_max for p in self.patches))

    def summary(self) -> dict:
        """Scalar results as a JSON-ready dict (SI units, keys carry the unit).

        Length, width, equivalent ellipse and Kalker coefficients are those of the main patch; area and load
        are totals over all patches. ``patches`` lists each patch.
        """
        m = self.main
        a_e, b_e = m.equivalent_ellipse
        c = m.kalker
        fl = m.flexibilities
        out = {
            "method": self.method,
            "normal_load_N": self.load,
            "vertical_load_N": self.load * math.cos(self.contact_angle)
            if self.vertical_load is None
            else self.vertical_load,
            "lateral_load_N": self.load * math.sin(self.contact_angle)
            if self.lateral_load is None
            else self.lateral_load,
            "approach_m": self.approach,
            "area_m2": self.area,
            "length_m": m.length,
            "width_m": m.width,
            "p_max_Pa": self.p_max,
            "a_e_m": a_e,
            "b_e_m": b_e,
            "c11": c.c11,
            "c22": c.c22,
            "c23": c.c23,
            "c33": c.c33,
            "L1_m_per_Pa": fl.L1,
            "L2_m_per_Pa": fl.L2,
            "L3_m_per_Pa": fl.L3,
            "n_patches": len(self.patches),
            **({"requested_normal_load_N": self.requested_load} if self.requested_load is not None else {}),
            "elastic_limit_Pa": self.elastic_limit,
            "warnings": self.warnings,
            "n_regions": sum(p.extra.get("regions", 1) for p in self.patches),
            "contact_angle_rad": self.contact_angle,
            "rolling_radius_m": self.rolling_radius,
        }
        geo = self.geometry
        if geo is not None and hasattr(geo, "region"):
            out["contact_region"] = geo.region
            out["cant_applied"] = geo.cant
            out["cant_source"] = _cant_source(geo)
        out["patches"] = [
            {
                "normal_load_N": p.load,
                "area_m2": p.area,
                "regions": p.extra.get("regions", 1),
                "length_m": p.length,
                "width_m": p.width,
                "p_max_Pa": p.p_max,
                "y_min_m": p.y_limits[0],
                "y_max_m": p.y_limits[1],
                "origin_m": p.origin,
                "approach_m": p.approach,
            }
            for p in self.patches
        ]
        return out


def _cant_source(geo) -> str:
    if geo.track.cant is not None:
        return "as given"
    if geo.rail.canted:
        who = geo.rail.meta.get("canted_source", "the caller")
        return f"the rail profile is stored canted, says {who}"
    return "the default: the rail profile does not say it is stored canted"


def hertz_patch(
    h: HertzSolution,
    elastic: CombinedElastic,
    contact_angle: float = 0.0,
    rolling_radius: float = math.inf,
    origin: float = 0.0,
) -> Patch:
    """The Hertz ellipse as a :class:`Patch`.

    Parameters
    ----------
    h : HertzSolution
    elastic : CombinedElastic
        The pair's elastic constants.
    contact_angle : float
        γ of the patch. [rad]
    rolling_radius : float
        The wheel's rolling radius there. [m]
    origin : float
        Lateral position of the ellipse's centre in the patch's coordinate. [m]

    Returns
    -------
    Patch
    """
    y = origin + np.linspace(-h.b, h.b, 2001)
    xl = h.a * np.sqrt(np.clip(1 - ((y - origin) / h.b) ** 2, 0, None))
    return Patch(
        y=y,
        half_length=xl,
        x_centre=np.zeros_like(y),
        p_strip=h.p0 * xl / h.a,
        origin=origin,
        approach=h.approach,
        method="hertz",
        contact_angle=contact_angle,
        rolling_radius=rolling_radius,
        poisson_ratio=elastic.poisson_ratio,
        shear_modulus=elastic.shear_modulus,
        ellipse=(h.a, h.b),
    )


def hertz_from_radii(
    load: float,
    wheel_radius: float,
    rail_crown_radius: float,
    wheel_profile_radius: float = math.inf,
    wheel: Material = STEEL,
    rail: Material = STEEL,
) -> NormalContact:
    """Pure Hertz contact from radii (no profiles).

    Parameters
    ----------
    load : float
        Normal force. [N]
    wheel_radius : float
        Wheel rolling radius. [m]
    rail_crown_radius : float
        Transverse radius of the rail head. [m]
    wheel_profile_radius : float
        Transverse radius of the wheel profile (``inf``: conical tread). [m]
    wheel, rail : Material

    Returns
    -------
    NormalContact
    """
    load = _check_load(load)
    el = combined_elastic(wheel, rail)
    A, B = curvatures_from_radii(wheel_radius, wheel_profile_radius, rail_crown_radius)
    h = hertz_solution(A, B, load, el.contact_modulus)
    return NormalContact(
        method="hertz",
        load=float(load),
        approach=h.approach,
        patches=[hertz_patch(h, el, 0.0, wheel_radius)],
        contact_angle=0.0,
        rolling_radius=wheel_radius,
        elastic=el,
        hertz=h,
        elastic_limit=min(wheel.shakedown_pressure, rail.shakedown_pressure),
    )


def profile_curvature(s: ArrayLike, separation: ArrayLike, window: float = 2e-3) -> float:
    """Relative lateral curvature B = f''(0)/2 from a least-squares parabola f ≈ B s².

    Parameters
    ----------
    s : array_like
        Lateral positions from the contact point. [m]
    separation : array_like
        The profiles' separation there. [m]
    window : float
        The fit uses |s| ≤ window. [m]

    Returns
    -------
    float
        B. [1/m]
    """
    sel = np.abs(s) <= window
    ss, ff = s[sel], separation[sel]
    B = float(np.sum(ff * ss**2) / np.sum(ss**4))
    if not B > 0:
        raise InputError("the separation is not convex at the contact point: Hertz cannot be applied (use method='kp')")
    return B


def _curvature_or_none(s, separation, window):
    sel = np.abs(s) <= window
    ss, ff = s[sel], separation[sel]
    B = float(np.sum(ff * ss**2) / np.sum(ss**4))
    return B if B > 0 else None


def _check_load(load) -> float:
    return check.positive("normal load", load, "N")


def solve_normal(
    geometry: Any,
    load: float,
    method: str = "kp",
    wheel: Material = STEEL,
    rail: Material = STEEL,
    epsilon: float = EPSILON_KP,
    curvature_window: float = 2e-3,
    combine_distance: float = COMBINE_DISTANCE,
    separate_angle: float = SEPARATE_ANGLE,
    coupled: bool = True,
    element_size: float = 2e-4,
    approach_direction: str = "vertical",
    vertical_load: float | None = None,
    yaw: float = 0.0,
    patch_separation: float = 8e-3,
    patch_combination: float | None = None,
) -> NormalContact:
    """Solve the normal contact of a placed wheel/rail pair for a given load.

    Parameters
    ----------
    geometry : wheelrail.geometry.ContactGeometry
        From :func:`wheelrail.geometry.place_wheel_on_rail`.
    load : float
        Normal force > 0. [N]
    method : {"hertz", "kp", "kpec", "exact"}
        See :func:`normal_methods`.
    wheel, rail : Material
    epsilon : float
        KP virtual-penetration factor (method "kp"). [-]
    curvature_window : float
        Half width of the parabola fit giving the lateral curvature for "hertz". [m]
    combine_distance, separate_angle, coupled :
        How separate regions of interpenetration become patches (KP/KPEC); see
        :func:`wheelrail.normal.kik_piotrowski.kp_for_approach`. [m], [rad], [-]
    element_size : float
        Side of the square elements of the exact solution (method "exact"). [m]
    approach_direction : {"vertical", "normal"}
        How the exact solution closes the gap: the wheel lowered vertically (default, CONTACT's: regions at other
        angles than the first contact's close at their own rate) or moved along the first contact's normal.
    vertical_load : float, optional
        The vertical load the exact solution's pressure must carry, Σ p ΔA cos γ(y) with each element's own
        inclination (``load`` is then only the start); ``None``: ``load`` is the normal force. [N]
    yaw : float
        Wheelset yaw ψ, in the gap of the exact method (the geometry's wheel body turned by ψ: each element's gap to
        the yawed surface of revolution, so the patch leads by about ψ R tan γ where the contact angle is large and
        changes its shape there; place the wheel with ``place_wheel_on_rail(yaw=ψ)`` for the yawed contact locus,
        as :func:`solve_contact` does); the other methods neglect it and say so (``NormalContact.warnings``). [rad]
    patch_separation : float
        CONTACT's D_SEP for the exact method: regions of interpenetration whose bounding boxes lie closer form one
        patch in one plane (their weighted reference angle); farther apart, each is a patch in its own plane, all
        lowered by one vertical approach (8 mm, the Manchester benchmark's input). [m]
    patch_combination : float, optional
        CONTACT's D_COMB for the exact method: regions closer than this are combined fully; between it and
        D_SEP they are sub-patches of one patch, solved together with their mutual elastic influence reduced by
        ((D_SEP − d)/(D_SEP − D_COMB))^0.8 (default the smaller of 4 mm, CONTACT's default and the benchmark's
        input, and D_SEP). [m]

    Returns
    -------
    NormalContact
        With ``elastic_limit`` the shakedown pressure of the weaker material (its ``warnings`` say when p_max
        exceeds it).
    """
    check.choice("approach direction", approach_direction, ("vertical", "normal"))
    if vertical_load is not None:
        check.positive("vertical load", vertical_load, "N")
    yaw = check.in_range("yaw", yaw, -0.1, 0.1, "rad")
    check.positive("patch separation", patch_separation, "m")
    if patch_combination is not None:
        check.in_range("patch combination", patch_combination, 0.0, patch_separation, "m")
    nc = _solve_normal(geometry, load, method, wheel, rail, epsilon, curvature_window, combine_distance,
                       separate_angle, coupled, element_size, approach_direction, vertical_load, yaw,
                       patch_separation, patch_combination)  # fmt: skip
    return replace(nc, elastic_limit=min(wheel.shakedown_pressure, rail.shakedown_pressure),
                   neglected_yaw=0.0 if nc.method == "exact" else yaw)  # fmt: skip


@dataclass(frozen=True)
class NormalProblem:
    """What a normal-contact method is given (its registry entry's function takes this one argument): the
    wheel's geometry at the contact, the load [N], the combined elastic constants, the Hertz reference (None
    where the separation is not convex), the contact-plane constants and the methods' options (``epsilon``,
    ``combine_distance``, ``separate_angle``, ``coupled``, ``element_size``, ``approach_direction``,
    ``vertical_load``, ``yaw``, ``patch_separation``, ``patch_combination``).

    Attributes
    ----------
    geometry : ContactGeometry
    load : float
        The normal load to carry. [N]
    elastic : CombinedElastic
    hertz : HertzSolution or None
    kw : dict
        The contact-plane constants every method's patches take.
    options : dict
        The methods' options.
    """

    geometry: Any
    load: float
    elastic: Any
    hertz: Any
    kw: dict
    options: dict


def _hertz_method(pb: NormalProblem) -> NormalContact:
    """The Hertz ellipse at the contact point (method ``hertz``)."""
    g, hz = pb.geometry, pb.hertz
    if hz is None:
        raise InputError("the separation is not convex at the contact point: Hertz cannot be applied (use method='kp')")
    return NormalContact(method="hertz", load=float(pb.load), approach=hz.approach,
                         patches=[hertz_patch(hz, pb.elastic, g.contact_angle, g.rolling_radius)],
                         contact_angle=g.contact_angle, rolling_radius=g.rolling_radius, elastic=pb.elastic, hertz=hz,
                         geometry=g)  # fmt: skip


def _exact_method(pb: NormalProblem) -> NormalContact:
    """Kalker's half-space theory on a grid (method ``exact``)."""
    o = pb.options
    check.in_range("element_size", o["element_size"], 1e-5, 2e-3, "m")
    return _solve_exact(pb.geometry, float(pb.load), pb.elastic, pb.hertz, o["element_size"], pb.kw,
                        o["approach_direction"], o["vertical_load"], o["yaw"], o["patch_separation"],
                        o["patch_combination"])  # fmt: skip


def _kp_method(pb: NormalProblem, method: str = "kp") -> NormalContact:
    """Kik–Piotrowski's virtual penetration (method ``kp``; ``kpec`` with the ellipse correction)."""
    g, o, el = pb.geometry, pb.options, pb.elastic
    s, f, R = g.s, g.separation, g.rolling_radius
    Rx = _normal_section_radius(g)
    eps_fn = kpec_epsilon(s, f, Rx, el.contact_modulus) if method == "kpec" else None
    delta, patches = kp_for_load(
        s,
        f,
        Rx,
        float(pb.load),
        el.contact_modulus,
        epsilon=o["epsilon"],
        method=method,
        epsilon_of_approach=eps_fn,
        combine_distance=o["combine_distance"],
        separate_angle=o["separate_angle"],
        coupled=o["coupled"],
        slope=g.rail_slope,
        approach_guess=None if pb.hertz is None else 0.97 * pb.hertz.approach,
        **pb.kw,
    )
    _check_window(patches, s, g)
    patches = [replace(p, rolling_radius=R) for p in patches]  # (KP was given R/cos γ for the gap)
    carried = float(sum(p.load for p in patches))
    load = float(pb.load)
    return NormalContact(
        method=method,
        load=carried,
        requested_load=load if abs(carried / load - 1) > 1e-3 else None,
        approach=delta,
        patches=patches,
        contact_angle=g.contact_angle,
        rolling_radius=R,
        elastic=el,
        hertz=pb.hertz,
        geometry=g,
    )


def _kpec_method(pb: NormalProblem) -> NormalContact:
    return _kp_method(pb, "kpec")


def _solve_normal(geometry, load, method, wheel, rail, epsilon, curvature_window, combine_distance, separate_angle,
                  coupled, element_size, approach_direction="vertical", vertical_load=None,
                  yaw=0.0, patch_separation=None, patch_combination=None) -> NormalContact:  # fmt: skip
    """The common part of every method (the load, the elastic constants, the Hertz reference), then the method's
    own function from its registry entry."""
    load = _check_load(load)
    entry = NORMAL_METHODS[method]
    check.in_range("epsilon", epsilon, 0.0, 1.0, "-", low_open=True)
    el = combined_elastic(wheel, rail)
    A = 0.5 / _normal_section_radius(geometry)
    # the Hertz reference needs a convex separation at the contact point; where it is not (flange root, a
    # concave worn tread) there is no Hertz reference (``hertz is None``), and method "hertz" is refused
    B = _curvature_or_none(geometry.s, geometry.separation, curvature_window)
    hz = None if B is None else hertz_solution(A, B, load, el.contact_modulus)
    kw = dict(contact_angle=geometry.contact_angle, poisson_ratio=el.poisson_ratio, shear_modulus=el.shear_modulus)
    options = dict(epsilon=epsilon, combine_distance=combine_distance, separate_angle=separate_angle,
                   coupled=coupled, element_size=element_size, approach_direction=approach_direction,
                   vertical_load=vertical_load, yaw=yaw, patch_separation=patch_separation,
                   patch_combination=patch_combination)  # fmt: skip
    return entry.function(NormalProblem(geometry, float(load), el, hz, kw, options))


def _normal_section_radius(geometry) -> float:
    """The wheel's radius of curvature along the rolling direction in the contact plane, R/cos γ (Meusnier: the
    rolling circle seen in a plane inclined by the contact angle γ). [m]"""
    return geometry.rolling_radius / math.cos(geometry.contact_angle)


#: the shared vertical approach's secant iteration stops when the load it carries is within this of the target; it
#: gives up after 4 APPROACH_MAXIT rounds
APPROACH_RTOL = 1e-4
APPROACH_MAXIT = 12
#: the pressure tolerance of the vertical approach's rounds before the last (the last uses the solver's own)
COARSE_TOLERANCE = 1e-4


def _solve_exact(geometry, load, el, hz, element, kw, approach_direction="vertical", vertical_load=None,
                 yaw=0.0, separation=None, combination=None) -> NormalContact:  # fmt: skip
    """The exact solution on a window sized from the KP estimate, widened while the contact touches its border."""
    from wheelrail.normal.exact import EXACT_COMBINE_DISTANCE, combine_regions, exact_patches, solve_exact

    separation = EXACT_COMBINE_DISTANCE if separation is None else separation

    if geometry.wheel_body is None:
        raise InputError("the exact method needs the wheel as a body: place it with place_wheel_on_rail")
    if geometry.wheel_body.yaw != yaw:  # the gap of the yaw asked for
        geometry = replace(geometry, wheel_body=replace(geometry.wheel_body, yaw=float(yaw)))

    def estimate(geometry):
        Rx = _normal_section_radius(geometry)
        kwp = {**kw, "contact_angle": geometry.contact_angle}
        return (Rx, *kp_for_load(geometry.s, geometry.separation, Rx, load, el.contact_modulus,
                                 slope=geometry.rail_slope, approach_guess=None if hz is None else 0.97 * hz.approach,
                                 **kwp))  # fmt: skip

    Rx, delta_kp, kp = estimate(geometry)
    # CONTACT's patches: the vertical interpenetration's regions joined by its rule; a single patch is solved in
    # its own plane (the weighted reference angle through the weighted reference point)
    regions = geometry.interpenetration(delta_kp / math.cos(geometry.contact_angle))
    if approach_direction == "vertical":
        return _solve_exact_planes(geometry, regions, separation, load, el, hz, element, kw, vertical_load,
                                   delta_kp / math.cos(geometry.contact_angle), start=kp,
                                   combination=combination)  # fmt: skip
    # the wheel moved along the first contact's normal: one plane, the first contact's, for every region
    groups = combine_regions(regions, separation)
    s, f, R = geometry.s, geometry.separation, geometry.rolling_radius
    kw = {**kw, "contact_angle": geometry.contact_angle}
    reach = 1.25 * delta_kp
    s_ref = geometry.reference_s(delta_kp / math.cos(geometry.contact_angle))
    groups_s = [tuple(geometry.plane_s(np.array(g["y"]))) for g in groups]
    for _ in range(4):
        inside = s[f < reach]
        y_lo = min(inside.min(), min(p.y_limits[0] for p in kp)) - 2 * element
        y_hi = max(inside.max(), max(p.y_limits[1] for p in kp)) + 2 * element
        if y_lo <= s[0] or y_hi >= s[-1]:
            raise InputError(
                "the exact contact reaches the end of the lateral window "
                f"({s[0] * 1e3:.1f}..{s[-1] * 1e3:.1f} mm around the contact point): reduce the load"
            )
        x_half = math.sqrt(2 * Rx * reach) + 2 * element
        # CONTACT's grid: an element centred on the reference point (the interpenetration's weighted centre)
        y = s_ref + element * np.arange(math.floor((y_lo - s_ref) / element), math.ceil((y_hi - s_ref) / element) + 1)
        x_lo, x_hi, x_ref = -x_half, x_half, 0.0
        if yaw:  # the patch leads or lags where the contact angle is large: place the window on the yawed gap
            lead = abs(yaw) * R * (abs(math.tan(geometry.contact_angle)) + 1.0)
            xp = np.linspace(-lead - 2 * x_half, lead + 2 * x_half, 801)
            gp = geometry.gap(xp, y)
            near = gp - gp.min() < reach
            ix, iy = np.flatnonzero(near.any(axis=1)), np.flatnonzero(near.any(axis=0))
            x_lo, x_hi = xp[ix[0]] - 2 * element, xp[ix[-1]] + 2 * element
            x_ref = float(xp[np.argmin(gp[:, int(np.argmin(np.abs(y - s_ref)))])])
            y = y[max(iy[0] - 2, 0) : iy[-1] + 3]
        x = x_ref + element * np.arange(math.floor((x_lo - x_ref) / element), math.ceil((x_hi - x_ref) / element) + 1)
        gap = geometry.gap(x, y)  # the wheel as a body of revolution (yawed, rolled): CONTACT's 3-D distance
        gap -= gap.min()  # the approach counts from the first contact of the yawed wheel
        xc = x[np.argmin(gap, axis=0)]  # the KP start moved to each strip's least gap
        p0 = _kp_pressure(kp, x - x_ref, y)
        p_kp = np.stack([np.interp(x - xc[j], x - x_ref, p0[:, j], left=0.0, right=0.0)
                         for j in range(y.size)], axis=1)  # fmt: skip
        sol = solve_exact(gap, x, y, el.contact_modulus, load=load, initial=p_kp)
        pm = sol.pressure
        if not (pm[0].any() or pm[-1].any() or pm[:, 0].any() or pm[:, -1].any()):
            break
        reach *= 1.5
    else:
        raise ConvergenceError("the exact contact kept reaching the border of its window", [])
    patches = exact_patches(sol, 0, groups=groups_s, **kw, rolling_radius=R)
    vertical, lateral = _track_components(geometry, sol, element)
    return NormalContact(
        method="exact",
        load=float(sum(p.load for p in patches)),
        approach=sol.approach,
        patches=patches,
        contact_angle=geometry.contact_angle,
        rolling_radius=R,
        elastic=el,
        hertz=hz,
        geometry=geometry,
        vertical_load=vertical,
        lateral_load=lateral,
    )


def _track_components(geometry, sol, element) -> tuple[float, float]:
    """Σ p ΔA cos γ(y) and Σ p ΔA sin γ(y) of an exact solution in the plane of ``geometry``: the normal pressure's
    vertical and lateral components in track coordinates, each element with its own inclination. [N]"""
    local = geometry.local_angle(sol.y)
    force = sol.pressure.sum(axis=0) * element**2
    return float(np.sum(force * np.cos(local))), float(np.sum(force * np.sin(local)))


def _solve_exact_planes(geometry, regions, separation, load, el, hz, element, kw, vertical_load, dz0, rounds=2,
                        reach=1.3, start=None, combination=None):  # fmt: skip
    """The exact solution as CONTACT builds it: the regions of interpenetration joined into patches by its rule,
    each patch in its own contact plane (the weighted reference angle, turned where two patches part, through the
    weighted reference point) on a grid with an element centred there, all solved together for one vertical
    approach Δz of the wheel: each patch's gap closes by Δz c_k(s) (its plane's vertical closure), and Δz is found
    by the secant method so that Σ_k Σ p ΔA cos γ(s) carries the vertical load (or Σ p ΔA the normal load). The
    windows reach ``reach`` times the first estimate of the approach and grow while a patch touches their border.
    A patch of sub-patches (regions between D_COMB and D_SEP apart) is solved on one grid with their mutual
    influence reduced; each sub-patch's elements are those within 0.4 D_COMB of its lateral extent, the others
    take no contact (CONTACT's planform; the x limits it adds lie beyond the interpenetration and are left out)."""
    from wheelrail.normal.exact import blend_distance, combine_regions, exact_patches, solve_exact, turn_angles

    combination = blend_distance(separation, combination)

    def patches_of(regions):
        return turn_angles(combine_regions(regions, separation, combination=combination), separation,
                           combination=combination)  # fmt: skip

    groups = patches_of(regions)
    wide = geometry.interpenetration(reach * dz0)
    planes = []
    for k, g in enumerate(groups):
        # the window: the regions at the reach that overlap this patch's, cut half-way to its neighbours
        cut_lo = -math.inf if k == 0 else 0.5 * (groups[k - 1]["y"][1] + g["y"][0])
        cut_hi = math.inf if k == len(groups) - 1 else 0.5 * (g["y"][1] + groups[k + 1]["y"][0])
        over = [w["y"] for w in wide if w["y"][1] >= g["y"][0] and w["y"][0] <= g["y"][1]] or [g["y"]]
        span = np.array([max(min(w[0] for w in over), cut_lo), min(max(w[1] for w in over), cut_hi)])
        geo = geometry.in_plane(g["angle"], g["y_ref"])
        lo, hi = sorted(geo.plane_s(span))
        s_ref = float(geo.plane_s(g["y_ref"]))
        y = s_ref + element * np.arange(math.floor((lo - s_ref) / element) - 3, math.ceil((hi - s_ref) / element) + 4)
        if y[0] <= geo.s[0] or y[-1] >= geo.s[-1]:
            raise InputError(
                "the exact contact reaches the end of the lateral window "
                f"({geo.s[0] * 1e3:.1f}..{geo.s[-1] * 1e3:.1f} mm around the contact point): reduce the load"
            )
        Rx = _normal_section_radius(geo)
        x_half = math.sqrt(2 * Rx * reach * dz0) + 3 * element
        x_ref = 0.0
        if geo.wheel_body.yaw:  # a yawed patch leads (or lags) its axle's plane: find it on the yawed gap
            lead = abs(geo.wheel_body.yaw) * geo.rolling_radius * (abs(math.tan(geo.contact_angle)) + 1.0)
            xp = np.linspace(-lead - x_half, lead + x_half, 601)
            gp = geo.gap(xp, y)
            x_ref = float(xp[np.argmin(gp[:, int(np.argmin(np.abs(y - s_ref)))])])
            near = np.flatnonzero((gp - gp.min() < reach * dz0).any(axis=1))
            x_lo, x_hi = xp[near[0]] - 3 * element, xp[near[-1]] + 3 * element
        else:
            x_lo, x_hi = -x_half, x_half
        x = x_ref + element * np.arange(math.floor((x_lo - x_ref) / element), math.ceil((x_hi - x_ref) / element) + 1)
        c = np.interp(y, geo.s, geo.vertical_closure)
        blend = None
        if len(g["subs"]) > 1:  # the sub-patches' elements: within 0.4 D_COMB of their lateral extents
            labels = np.zeros((x.size, y.size), dtype=int)
            for k_sub, sub in enumerate(g["subs"], start=1):
                s_lo, s_hi = sorted(geo.plane_s(np.array(sub["y"])))
                labels[:, (y >= s_lo - 0.4 * combination) & (y <= s_hi + 0.4 * combination)] = k_sub
            blend = (labels, g["blend"])
        planes.append({"geo": geo, "x": x, "y": y, "gap": geo.gap(x, y), "c": c, "p": None, "blend": blend,
                       "cos": np.cos(geo.local_angle(y))})  # fmt: skip
    if start is not None and len(planes) == 1:  # the KP pressure as the first start (its plane is nearly this one)
        q = planes[0]
        q["p"] = _kp_pressure(start, q["x"] - float(q["x"][np.argmin(q["gap"].min(axis=1))]), q["y"])
    floor = min(float(q["gap"].min()) for q in planes)  # the approach counts from the first touch of them all
    target = load if vertical_load is None else vertical_load

    def carried(dz, tol, scale=None):
        """Σ over the planes of the load the target counts, the wheel lowered by dz; with ``scale`` each plane's
        normal load is its last one times ``scale``, imposed exactly (the last round)."""
        total = 0.0
        for q in planes:
            c_ref = float(np.interp(0.0, q["geo"].s, q["geo"].vertical_closure))
            h = q["gap"] - floor - dz * (q["c"] - c_ref)[None, :]
            if scale is not None and q.get("sol") is None:
                continue
            given = ({"approach": dz * c_ref} if scale is None
                     else {"load": float(q["sol"].pressure.sum()) * element**2 * scale})  # fmt: skip
            try:
                sol = solve_exact(h, q["x"], q["y"], el.contact_modulus, initial=q["p"], blend=q["blend"], **given,
                                  **({} if tol is None else {"tolerance": tol}))  # fmt: skip
            except NoContactError:
                q["sol"], q["p"] = None, None
                continue
            q["sol"], q["p"], q["own"] = sol, sol.pressure, float(sol.approach - h.min())  # its own penetration
            weight = q["cos"] if vertical_load is not None else 1.0
            total += float(np.sum(sol.pressure * weight)) * element**2
        return total

    dz, f = dz0, carried(dz0, COARSE_TOLERANCE)
    history = [(dz, f)]
    for _ in range(4 * APPROACH_MAXIT):
        if f > 0 and abs(f / target - 1) < APPROACH_RTOL:
            break
        if len(history) >= 2 and history[-1][1] > 0 and history[-2][1] > 0 and history[-1][1] != history[-2][1]:
            (d0, f0), (d1, f1) = history[-2], history[-1]
            new = d1 + (target - f1) * (d1 - d0) / (f1 - f0)
            dz = new if new > 0 else 0.5 * d1
        else:
            dz = dz * (target / f) ** (2.0 / 3.0) if f > 0 else 1.5 * dz
        f = carried(dz, COARSE_TOLERANCE)
        history.append((dz, f))
    else:
        raise ConvergenceError(f"the shared vertical approach of {len(planes)} contact planes did not settle", [])
    # the planes follow the regions at the approach found (CONTACT locates its patches at its final position)
    again = patches_of(geometry.interpenetration(dz))
    if rounds > 1 and len(again) == len(groups):
        moved = max(abs(a["angle"] - b["angle"]) for a, b in zip(again, groups))
        if moved > 2e-3:
            return _solve_exact_planes(geometry, geometry.interpenetration(dz), separation, load, el, hz, element, kw,
                                       vertical_load, dz, rounds - 1, reach, combination=combination)  # fmt: skip
    f = carried(dz, None, scale=target / f)  # the last round: the solver's own tolerance, the target exactly
    patches, vertical, lateral = [], 0.0, 0.0
    for q in planes:
        sol = q.get("sol")
        if sol is None or not sol.pressure.any():
            continue
        pm = sol.pressure
        if pm[0].any() or pm[-1].any() or pm[:, 0].any() or pm[:, -1].any():
            if reach > 6.0:
                raise ConvergenceError("the exact contact kept reaching the border of its window", [])
            return _solve_exact_planes(geometry, regions, separation, load, el, hz, element, kw, vertical_load, dz0,
                                       rounds, 1.5 * reach, combination=combination)  # fmt: skip
        geo = q["geo"]
        kwq = {**kw, "contact_angle": geo.contact_angle}
        patches += [
            replace(p, approach=q["own"])  # each patch's own penetration, as CONTACT reports it
            for p in exact_patches(sol, 0, combine_distance=math.inf, **kwq, rolling_radius=geo.rolling_radius)
        ]
        v, h = _track_components(geo, sol, element)
        vertical, lateral = vertical + v, lateral + h
    patches.sort(key=lambda p: -p.load)
    main_geo = next(q["geo"] for q in planes if q.get("sol") is not None and
                    abs(q["geo"].contact_angle - patches[0].contact_angle) < 1e-12)  # fmt: skip
    return NormalContact(
        method="exact",
        load=float(sum(p.load for p in patches)),
        approach=patches[0].approach,
        patches=patches,
        contact_angle=patches[0].contact_angle,
        rolling_radius=main_geo.rolling_radius,
        elastic=el,
        hertz=hz,
        geometry=main_geo,
        vertical_load=vertical,
        lateral_load=lateral,
    )


def _kp_pressure(patches, x, y):
    """The KP pressure sampled at the element centres (the exact iteration's starting point). [Pa]"""
    p = np.zeros((x.size, y.size))
    for q in patches:
        xl = np.interp(y, q.y, q.half_length, left=0.0, right=0.0)
        xc = np.interp(y, q.y, q.x_centre)
        amp = np.interp(y, q.y, q.p_strip, left=0.0, right=0.0)
        with np.errstate(invalid="ignore", divide="ignore"):
            r = np.where(xl > 0, 1 - ((x[:, None] - xc[None, :]) / np.where(xl > 0, xl, 1.0)[None, :]) ** 2, 0.0)
        p += amp[None, :] * np.sqrt(np.clip(r, 0.0, None))
    return p


def _check_window(patches, s, geometry):
    h = s[1] - s[0]
    for p in patches:
        lo, hi = p.y_limits
        if lo <= s[0] + 2 * h or hi >= s[-1] - 2 * h:
            raise InputError(
                "the contact patch reaches the end of the lateral window "
                f"({s[0] * 1e3:.1f}..{s[-1] * 1e3:.1f} mm around the contact point): widen the window or "
                "reduce the load"
            )


def solve_contact(
    load: float,
    wheel: Any = "S1002",
    rail: Any = "UIC60",
    dy: float = 0.0,
    method: str = "kp",
    roll: float = 0.0,
    track: Any = None,
    wheel_material: Material = STEEL,
    rail_material: Material = STEEL,
    epsilon: float = EPSILON_KP,
    spacing: float = 2e-5,
    smooth: float | None = None,
    load_direction: str = "vertical",
    roll_axis: str = "wheelset",
    interpolation: str = "spline",
    **options,
) -> NormalContact:
    """Place a wheel on its rail and solve the normal contact (the common one-call case).

    Parameters
    ----------
    load : float
        Wheel load. [N]
    wheel, rail : str, Path or Profile
        Built-in names or files (see :func:`wheelrail.profiles.builtin_profiles`).
    dy : float
        Lateral wheelset shift. [m]
    method : {"hertz", "kp", "kpec"}
    roll : float
        Wheel roll relative to the rail. [rad]
    track : wheelrail.geometry.TrackGeometry, optional
    wheel_material, rail_material : Material
    epsilon : float
        KP factor. [-]
    spacing : float
        Lateral grid spacing of the separation. [m]
    smooth : float, optional
        λ of a smoothing spline along the profiles' arc length (default: the interpolating spline). [m³]
    interpolation : {"spline", "linear"}
        How the profiles join their points (:func:`wheelrail.geometry.place_wheel_on_rail`).
    load_direction : {"vertical", "normal"}
        ``load`` is the vertical wheel load (default: what 14 t per axle means; CONTACT's FZ), so the normal force in
        the contact plane is load / cos γ with the contact angle γ; or it is that normal force itself.
    roll_axis : {"wheelset", "datum"}
        See :func:`wheelrail.geometry.place_wheel_on_rail`.
    **options
        Further keywords of :func:`solve_normal` (``combine_distance``, ``coupled``, …).

    Returns
    -------
    NormalContact

    Examples
    --------
    >>> nc = solve_contact(68670.0)
    >>> len(nc.patches), round(nc.p_max / 1e6)
    (1, 553)
    """
    load = _check_load(load)
    check.choice("load direction", load_direction, ("vertical", "normal"))
    geo = place_wheel_on_rail(
        wheel,
        rail,
        dy=dy,
        roll=roll,
        track=track,
        spacing=spacing,
        smooth=smooth,
        roll_axis=roll_axis,
        interpolation=interpolation,
        # the yawed wheel's contact locus places the exact method's wheel; KP and KPEC neglect the yaw altogether
        yaw=float(options.get("yaw", 0.0) or 0.0) if method == "exact" else 0.0,
    )
    if geo.region in ("flange tip", "flange back"):
        import warnings

        from wheelrail.errors import WheelRailWarning

        warnings.warn(
            f"the wheel touches the rail on its {geo.region} at dy = {dy * 1e3:g} mm (contact angle "
            f"{math.degrees(geo.contact_angle):.1f}°, rolling radius {geo.rolling_radius * 1e3:.1f} mm): beyond "
            "flange climbing, not an ordinary tread or flange contact",
            WheelRailWarning,
            stacklevel=2,
        )
    vertical = load_direction == "vertical"
    normal = load / math.cos(geo.contact_angle) if vertical else load
    if method == "exact" and vertical:
        options = {"vertical_load": load, **options}
    return solve_normal(geo, normal, method, wheel_material, rail_material, epsilon, **options)


def ellipse_contact(a: float, b: float, load: float, wheel: Material = STEEL, rail: Material = STEEL) -> NormalContact:
    """A Hertz contact from given semi-axes and load (p0 = 3N/(2πab)), e.g. to compare with published cases.

    Parameters
    ----------
    a : float
        Semi-axis in the rolling direction. [m]
    b : float
        Lateral semi-axis. [m]
    load : float
        Normal force. [N]
    wheel, rail : Material

    Returns
    -------
    NormalContact

    Examples
    --------
    >>> nc = ellipse_contact(6.304e-3, 12.607e-3, 106.7e3)
    >>> round(nc.p_max / 1e6, 1)
    641.0
    """
    a = check.positive("semi-axis a", a, "m")
    b = check.positive("semi-axis b", b, "m")
    load = _check_load(load)
    el = combined_elastic(wheel, rail)
    p0 = 3 * load / (2 * math.pi * a * b)
    h = HertzSolution(a=a, b=b, p0=p0, approach=math.nan, load=load, A=math.nan, B=math.nan)
    return NormalContact(
        method="hertz",
        load=load,
        approach=math.nan,
        patches=[hertz_patch(h, el)],
        contact_angle=0.0,
        rolling_radius=math.inf,
        elastic=el,
        hertz=h,
        elastic_limit=min(wheel.shakedown_pressure, rail.shakedown_pressure),
    )
