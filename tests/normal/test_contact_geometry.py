"""Contact geometry as CONTACT builds it: profiles as smooth curves along their arc length, the rolling-direction
curvature in an inclined contact plane, and the result against CONTACT's Manchester benchmark A-2.2."""

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from wheelrail.normal import solve_contact

REF = Path(__file__).resolve().parents[1] / "data" / "contact" / "mbench_a22_right_ref.csv"


def _tip_warning(case):
    """Δy 6.5 and 7 mm lie past the steepest point of S1002's flange (y = −38.5 mm; CONTACT's wheel contact points
    are at −40.3 and −41.1 mm), towards its tip: wheelrail says so."""
    import contextlib

    from wheelrail.errors import WheelRailWarning

    return pytest.warns(WheelRailWarning, match="flange tip") if case in (14, 15) else contextlib.nullcontext()


def _cases():
    with REF.open() as fh:
        return {int(r["case"]): r for r in csv.DictReader(fh)}


@pytest.mark.parametrize("interpolation", ["spline", "linear"])
def test_exact_p_max_converges_with_the_element_size_only_on_smooth_profiles(interpolation):
    # 10 kN, Δy 0 on the built-in S1002/UIC60 (the benchmark's files): the kinks of a piecewise-linear profile are
    # pressure singularities, so its p_max grows without bound as the elements shrink; the arc-length spline has none
    p = [
        solve_contact(1e4, method="exact", element_size=h, interpolation=interpolation).p_max
        for h in (2e-4, 1e-4, 5e-5)
    ]
    if interpolation == "spline":
        assert abs(p[1] / p[0] - 1) < 0.02 and abs(p[2] / p[1] - 1) < 0.02
    else:
        assert p[1] / p[0] - 1 > 0.1 and p[2] / p[1] - 1 > 0.05


@pytest.mark.parametrize(
    "case, area_tol",
    # the tread positions Δy 0 and 0.5 mm, the two-region position 5 mm (one patch in CONTACT) and the flange
    # positions 6, 6.5 and 7 mm, with the benchmark's roll and yaw; at 5 mm the area is 5.1 % small (10 µm of lateral
    # shift there moves it by 6 %)
    [(1, 0.05), (2, 0.05), (11, 0.055), (13, 0.05), (14, 0.05), (15, 0.05)],
)
def test_the_exact_solution_meets_contact_on_the_benchmark(case, area_tol):
    """At CONTACT's normal force of the patch (its friction changes the vertical balance, which a normal problem
    without tangential forces cannot), the exact method's approach within 3 %, p_max within 5 % and the area within
    the stated tolerance of CONTACT's full solution (0.2 mm elements, tests/data/contact/mbench_a22_right_ref.csv),
    with as many patches and the reference angle within 0.01 rad."""
    r = _cases()[case]
    with _tip_warning(case):
        nc = solve_contact(float(r["fn_N"]), dy=float(r["y_mm"]) * 1e-3, roll=float(r["roll_rad"]), method="exact",
                           load_direction="normal", yaw=float(r["yaw_rad"]))  # fmt: skip
    assert len(nc.patches) == int(r["patches"]) and not any("yaw" in w for w in nc.warnings)
    assert nc.approach == pytest.approx(float(r["approach_mm"]) * 1e-3, rel=0.031)
    assert nc.p_max == pytest.approx(float(r["pmax_MPa"]) * 1e6, rel=0.05)
    assert nc.area == pytest.approx(float(r["area_mm2"]) * 1e-6, rel=area_tol)
    assert abs(nc.contact_angle) == pytest.approx(abs(float(r["deltcp_rad"])), abs=0.01)


def test_the_wheel_bodys_gap_has_meusniers_curvature_on_the_flange():
    """On the flange face (Δy 7 mm, γ ≈ 1.06 rad) the rolling circle seen in the inclined contact plane has the
    curvature cos γ/R (Meusnier): the gap of the wheel as a body of revolution at the contact strip grows as
    x² cos γ/(2R), less than half of x²/(2R); the strips beside it follow their own angle and radius."""
    from wheelrail.geometry import place_wheel_on_rail

    r = _cases()[15]
    geo = place_wheel_on_rail(dy=7e-3, roll=float(r["roll_rad"]))
    x = np.array([0.0, 1e-3, 2e-3, 3e-3])
    g = geo.gap(x, [0.0])[:, 0]
    g -= g[0]
    meusnier = x**2 * math.cos(geo.contact_angle) / (2 * geo.rolling_radius)
    assert g[1:] == pytest.approx(meusnier[1:], rel=0.02)
    assert math.cos(geo.contact_angle) < 0.5
    # the strips 0.4 mm to either side follow the wheel's own angle there, γ_w = γ0 − atan(dn_w/ds) (±0.02 rad)
    slope = np.gradient(geo.rail_height - geo.separation, geo.s)
    for s_side in (-0.4e-3, 0.4e-3):
        side = geo.gap(x, [s_side])[:, 0]
        gamma_w = geo.contact_angle - math.atan(float(np.interp(s_side, geo.s, slope)))
        expected = x[3] ** 2 * math.cos(gamma_w) / (2 * geo.rolling_radius)
        assert side[3] - side[0] == pytest.approx(expected, rel=0.02)
        assert abs(side[3] - side[0] - g[3]) > 0.025 * g[3]  # and differ from the contact strip's


def test_a_peak_pressure_beyond_the_elastic_limit_is_said():
    ok = solve_contact(1e4, method="exact").summary()
    assert ok["warnings"] == [] and ok["p_max_Pa"] < ok["elastic_limit_Pa"]
    r = _cases()[14]
    flange = solve_contact(float(r["fn_N"]), dy=6.5e-3, roll=float(r["roll_rad"]), method="exact",
                           load_direction="normal").summary()  # fmt: skip
    assert flange["p_max_Pa"] > flange["elastic_limit_Pa"] == pytest.approx(1.4e9)
    assert any("shakedown limit" in w for w in flange["warnings"])


def test_the_docs_benchmark_table_is_the_run():
    from wheelrail.normal.compare import benchmark_rows, benchmark_table

    with REF.open() as fh:
        rows = benchmark_rows(list(csv.DictReader(fh)))
    doc = (Path(__file__).resolve().parents[2] / "docs" / "normal-contact.md").read_text()
    block = doc.split("<!-- mbench -->")[1].split("<!-- /mbench -->")[0].strip()
    assert block == benchmark_table(rows).strip()

    # the claims made beside the table
    def err(r):
        return [w / c - 1 for w, c in zip(r["wheelrail"], r["ref"])]

    tread = [r for r in rows if r["y_mm"] <= 4.5 or r["y_mm"] == 5.5]
    assert all(max(abs(e) for e in err(r)) < 0.01 for r in tread)
    flange = [r for r in rows if r["y_mm"] >= 6.0]
    assert all(abs(err(r)[0]) < 0.01 and abs(err(r)[1]) < 0.02 and abs(err(r)[2]) < 0.015 for r in flange)
    five = next(r for r in rows if r["y_mm"] == 5.0)
    assert five["patches"] == 1 and max(abs(e) for e in err(five)) < 0.015
    assert all(r["patches"] == 1 for r in rows)  # one patch wherever CONTACT has one (all 21 positions)


def test_the_vertical_approach_balances_the_vertical_load_with_each_elements_inclination():
    """Δy 5 mm: the flange root and the tread touch together. Lowered vertically, the tread region (inclined by
    0.27 rad against the first contact's plane) closes faster and carries more than when the wheel moves along the
    first contact's normal, and Σ p ΔA cos γ carries the vertical load."""
    kw = dict(dy=5e-3, roll=-3.554e-4, method="exact")
    vert = solve_contact(1e4, **kw)
    norm = solve_contact(1e4, approach_direction="normal", **kw)
    assert vert.summary()["vertical_load_N"] == pytest.approx(1e4, rel=1e-4)

    def tread_share(nc):  # the load more than 4 mm laterally from the peak (the flange root's)
        loads = [(p.pressure_map.sum(axis=1), p.y) for p in nc.patches]
        y_peak = nc.main.y[int(np.argmax(nc.main.p_strip))]
        far = sum(float(w[np.abs(y - y_peak) > 4e-3].sum()) for w, y in loads)
        return far / sum(float(w.sum()) for w, _ in loads)

    assert tread_share(vert) > 1.2 * tread_share(norm) > 0


def test_yaw_moves_the_flange_patch_forward_and_kp_says_it_neglects_it():
    r = _cases()[14]  # Δy 6.5 mm, 15.6 mrad
    kw = dict(dy=6.5e-3, roll=float(r["roll_rad"]), load_direction="normal")
    with _tip_warning(14):
        yawed = solve_contact(float(r["fn_N"]), method="exact", yaw=float(r["yaw_rad"]), **kw)
    straight = solve_contact(float(r["fn_N"]), method="exact", **kw)
    lead = abs(float(np.average(yawed.main.x_centre, weights=yawed.main.p_strip)))
    R, g = yawed.rolling_radius, yawed.contact_angle
    assert lead == pytest.approx(float(r["yaw_rad"]) * R * math.tan(g), rel=0.3)  # the contact point's lead ψ R tan γ
    assert abs(straight.main.x_centre).max() < 1e-3
    kp = solve_contact(float(r["fn_N"]), method="kp", yaw=float(r["yaw_rad"]), **kw)
    assert any("yaw" in w and "neglected by the kp method" in w for w in kp.warnings)


def test_the_lateral_force_is_the_normal_pressure_seen_in_track_coordinates():
    """Σ p ΔA sin γ(y) beside Σ p ΔA cos γ(y): on the flange face their ratio is about tan γ of the first contact, on
    the tread it is small; both components are positive (towards the track centre, and down on the rail)."""
    flange = solve_contact(1e4, dy=6.5e-3, method="exact").summary()
    assert flange["vertical_load_N"] == pytest.approx(1e4, rel=1e-4)
    ratio = flange["lateral_load_N"] / flange["vertical_load_N"]
    assert ratio == pytest.approx(math.tan(flange["contact_angle_rad"]), rel=0.1)
    tread = solve_contact(1e4, method="exact").summary()
    assert 0 < tread["lateral_load_N"] < 0.05 * tread["vertical_load_N"]
    assert math.hypot(flange["lateral_load_N"], flange["vertical_load_N"]) == pytest.approx(
        flange["normal_load_N"], rel=0.01
    )


def test_the_docs_kpec_table_is_the_run():
    from wheelrail.normal.compare import benchmark_rows, benchmark_table

    with (REF.parent / "mbench_a22_kpec_ref.csv").open() as fh:
        ref = [r for r in csv.DictReader(fh) if r["method"] == "kpec"]
    rows = benchmark_rows(ref, method="kpec")
    doc = (Path(__file__).resolve().parents[2] / "docs" / "normal-contact.md").read_text()
    block = doc.split("<!-- mbench-kpec -->")[1].split("<!-- /mbench-kpec -->")[0].strip()
    assert block == benchmark_table(rows).strip()
    # the claims beside it: within 2 % at 0.5 and 5 mm; at 0 mm the same area, a larger approach, a lower peak
    err = {r["y_mm"]: [w / c - 1 for w, c in zip(r["wheelrail"], r["ref"])] for r in rows}
    assert all(abs(e) < 0.02 for y in (0.5, 5.0) for e in err[y])
    assert abs(err[0.0][1]) < 0.03 and err[0.0][0] > 0.1 and err[0.0][2] < -0.25


def test_two_patches_in_their_own_planes_meet_contact():
    """CONTACT's variant of the benchmark with D_SEP = 6 mm keeps the tread and the flange root at Δy 5 mm as two
    patches, each in its own contact plane, both lowered by one vertical approach
    (tests/data/contact/mbench_a22_varfric_ref.csv). At CONTACT's total normal force wheelrail splits it between the
    patches within 1 %, and each patch's approach, p_max and area agree within 3 %, its reference angle within
    0.01 rad."""
    with (REF.parent / "mbench_a22_varfric_ref.csv").open() as fh:
        ref = list(csv.DictReader(fh))
    r0 = ref[0]
    nc = solve_contact(sum(float(r["fn_N"]) for r in ref), dy=float(r0["y_mm"]) * 1e-3, roll=float(r0["roll_rad"]),
                       yaw=float(r0["yaw_rad"]), method="exact", load_direction="normal",
                       patch_separation=float(r0["d_sep_mm"]) * 1e-3,
                       patch_combination=float(r0["d_comb_mm"]) * 1e-3)  # fmt: skip
    assert len(nc.patches) == 2
    for p, r in zip(sorted(nc.patches, key=lambda q: q.load), sorted(ref, key=lambda q: float(q["fn_N"]))):
        assert p.load == pytest.approx(float(r["fn_N"]), rel=0.01)
        assert p.approach == pytest.approx(float(r["approach_mm"]) * 1e-3, rel=0.03)
        assert p.p_max == pytest.approx(float(r["pmax_MPa"]) * 1e6, rel=0.03)
        assert p.area == pytest.approx(float(r["area_mm2"]) * 1e-6, rel=0.03)
        assert abs(p.contact_angle) == pytest.approx(abs(float(r["deltcp_rad"])), abs=0.01)
    # with the benchmark's own D_SEP = 8 mm the same position is one patch (the table above)
    one = solve_contact(9619.0, dy=5e-3, roll=float(r0["roll_rad"]), yaw=float(r0["yaw_rad"]), method="exact",
                        load_direction="normal")  # fmt: skip
    assert len(one.patches) == 1


def test_the_flange_root_to_face_transition_holds_together():
    """Δy 6.60–6.68 mm (no roll): the contact moves from the flange root (γ ≈ 0.6 rad) onto the face (1.2 rad). Each
    position converges with the vertical load balanced, and the normal force rises steadily with the shift (no jump
    of more than 35 % per 0.02 mm; before the shared vertical approach was solved by the secant method, 6.62–6.66
    did not converge)."""
    normal = []
    for dy in (6.60e-3, 6.62e-3, 6.64e-3, 6.66e-3, 6.68e-3):
        nc = solve_contact(1e4, dy=dy, method="exact")
        assert nc.summary()["vertical_load_N"] == pytest.approx(1e4, rel=2e-4)
        normal.append(nc.load)
    steps = np.diff(normal) / np.array(normal[:-1])
    assert np.all(steps > 0) and np.all(steps < 0.35)


def test_regions_combine_and_turn_by_contacts_rule():
    """combine_regions and turn_angles on two boxes: joined within D_SEP with the weighted angle; apart beyond it;
    between D_SEP and D_TURN the angles turn towards the combined one, by (D_TURN − d)/(D_TURN − D_SEP)."""
    from wheelrail.normal.exact import combine_regions, turn_angles

    def two(gap):
        a = {"y": (0.0, 2e-3), "z": (0.0, 0.0), "weight": 3.0, "y_ref": 1e-3, "angle": 0.3}
        b = {"y": (2e-3 + gap, 4e-3 + gap), "z": (0.0, 0.0), "weight": 1.0, "y_ref": 3e-3 + gap, "angle": 0.1}
        return [a, b]

    joined = combine_regions(two(5e-3), separation=6e-3)
    assert len(joined) == 1 and joined[0]["angle"] == pytest.approx(0.25) and joined[0]["regions"] == 2
    apart = combine_regions(two(7e-3), separation=6e-3)
    assert len(apart) == 2
    turned = turn_angles(apart, separation=6e-3, turn=9e-3)
    fac = (9e-3 - 7e-3) / 3e-3
    assert turned[0]["angle"] == pytest.approx(0.3 + fac * (0.25 - 0.3))
    assert turned[1]["angle"] == pytest.approx(0.1 + fac * (0.25 - 0.1))
    assert [q["angle"] for q in turn_angles(combine_regions(two(10e-3), 6e-3), 6e-3, 9e-3)] == [0.3, 0.1]
    # the two passes: within D_COMB one region, between D_COMB and D_SEP two sub-patches whose mutual influence is
    # ((D_SEP − d)/(D_SEP − D_COMB))^0.8, beyond D_SEP two patches; D_TURN defaults to 2 D_SEP − D_COMB
    close = combine_regions(two(2e-3), separation=6e-3, combination=3e-3)
    assert len(close) == 1 and len(close[0]["subs"]) == 1 and close[0]["blend"].tolist() == [[1.0]]
    subs = combine_regions(two(5e-3), separation=6e-3, combination=3e-3)[0]
    assert len(subs["subs"]) == 2 and subs["angle"] == pytest.approx(0.25)
    assert subs["blend"][0, 1] == subs["blend"][1, 0] == pytest.approx((1.0 / 3.0) ** 0.8)
    assert np.diag(subs["blend"]).tolist() == [1.0, 1.0]
    apart = combine_regions(two(7e-3), separation=6e-3, combination=3e-3)
    default_turn = turn_angles(apart, separation=6e-3, combination=3e-3)
    assert default_turn[0]["angle"] == pytest.approx(turned[0]["angle"])  # 2 × 6 − 3 = 9 mm


def test_sub_patches_interact_by_their_factor():
    """Two Hertzian bumps 8 mm apart on one grid, each its own sub-patch, at a prescribed approach: with the factor
    1 the blended solution is the plain one (both feel each other fully), with 0 each sub-patch carries what it
    carries alone, and in between the load lies between the two (less mutual pushing, more load)."""
    from wheelrail.normal.exact import solve_exact

    e = 2e-4
    x = e * np.arange(-15, 16)
    y = e * np.arange(-15, 56)
    X, Y = np.meshgrid(x, y, indexing="ij")
    r = 0.3
    bump = lambda yc: (X**2 + (Y - yc) ** 2) / (2 * r)  # noqa: E731
    h = np.minimum(bump(0.0), bump(8e-3))
    labels = np.where(Y < 4e-3, 1, 2)
    E = 115e9
    plain = solve_exact(h, x, y, E, approach=10e-6)
    full = solve_exact(h, x, y, E, approach=10e-6, blend=(labels, np.array([[1.0, 1.0], [1.0, 1.0]])))
    assert full.load == pytest.approx(plain.load, rel=1e-6)
    alone = solve_exact(np.where(labels == 1, h, 1.0), x, y, E, approach=10e-6)
    none = solve_exact(h, x, y, E, approach=10e-6, blend=(labels, np.eye(2)))
    assert none.pressure[labels == 1].sum() == pytest.approx(alone.pressure.sum(), rel=1e-5)
    half = solve_exact(h, x, y, E, approach=10e-6, blend=(labels, np.array([[1.0, 0.5], [0.5, 1.0]])))
    assert plain.load < half.load < none.load
    # elements outside every sub-patch take no contact
    holed = solve_exact(h, x, y, E, approach=10e-6, blend=(np.where(Y < 4e-3, 1, 0), np.eye(1)))
    assert not holed.pressure[Y >= 4e-3].any() and holed.load == pytest.approx(alone.load, rel=1e-5)


@pytest.mark.parametrize("case", [1, 2, 11, 13, 14, 15])
def test_p_max_holds_from_02_to_01_mm_elements_on_the_benchmark(case):
    """At the benchmark positions of issue 23's acceptance (Δy 0, 0.5, 5, 6, 6.5, 7 mm with their roll and yaw) the
    exact p_max moves by less than 2 % when the elements are halved from 0.2 to 0.1 mm."""
    r = _cases()[case]
    kw = dict(dy=float(r["y_mm"]) * 1e-3, roll=float(r["roll_rad"]), yaw=float(r["yaw_rad"]), method="exact",
              load_direction="normal")  # fmt: skip
    with _tip_warning(case):
        coarse = solve_contact(float(r["fn_N"]), element_size=2e-4, **kw)
    with _tip_warning(case):
        fine = solve_contact(float(r["fn_N"]), element_size=1e-4, **kw)
    assert abs(fine.p_max / coarse.p_max - 1) < 0.02


def test_the_yawed_locus_puts_the_reference_point_where_contact_does():
    """The yawed wheelset's contact locus (the wheel compressed laterally by cos ψ about the wheelset centre, its lowest
    points leading and dropping by ψ² R z′²/2) and CONTACT's reference point (the p^{5/2}-weighted centre of the
    vertical interpenetration at CONTACT's approach): within 5 µm of CONTACT's YCP(TR) at 19 of the 21 benchmark
    positions; within 20 µm at Δy 0.5 mm (a nearly flat gap, where the centre follows the approach) and 50 µm at Δy
    5 mm (two regions, whose weights follow it); without the locus the flange positions are more than 25 µm off."""
    from wheelrail.geometry import place_wheel_on_rail

    for case, r in _cases().items():
        tol = {0.5: 20e-6, 5.0: 50e-6}.get(float(r["y_mm"]), 5e-6)
        kw = dict(dy=float(r["y_mm"]) * 1e-3, roll=float(r["roll_rad"]))
        dv = float(r["approach_mm"]) * 1e-3 / math.cos(float(r["deltcp_rad"]))
        ref = float(r["ycp_mm"]) * 1e-3
        off = []
        for yaw in (float(r["yaw_rad"]), 0.0):
            geo = place_wheel_on_rail(yaw=yaw, **kw)
            pen = np.clip(dv - (geo.z_rail - geo.z_wheel), 0.0, None) ** 2.5
            off.append(float(np.sum(pen * geo.y_track) / np.sum(pen)) - ref)
        assert abs(off[0]) < tol, (case, off)
        if float(r["y_mm"]) >= 6.5:
            assert abs(off[1]) > 2.5e-5
