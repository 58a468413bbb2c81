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
    """Δy 7 mm lies past the steepest point of S1002's flange, towards its tip: wheelrail says so."""
    import contextlib

    from wheelrail.errors import WheelRailWarning

    return pytest.warns(WheelRailWarning, match="flange tip") if case == 15 else contextlib.nullcontext()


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
    "case, approach_tol",
    # the tread positions Δy 0 and 0.5 mm and the flange positions 6, 6.5 and 7 mm, where CONTACT has one region,
    # with the benchmark's roll and yaw; the approach at 6.5 mm is off by 3.9 %
    [(1, 0.03), (2, 0.03), (13, 0.03), (14, 0.04), (15, 0.03)],
)
def test_the_exact_solution_meets_contact_on_the_benchmark(case, approach_tol):
    """At CONTACT's normal force of the patch (its friction changes the vertical balance, which a normal problem
    without tangential forces cannot), the exact method's approach within the stated tolerance, p_max and area within
    5 % of CONTACT's full solution (0.2 mm elements, tests/data/contact/mbench_a22_right_ref.csv)."""
    r = _cases()[case]
    with _tip_warning(case):
        nc = solve_contact(float(r["fn_N"]), dy=float(r["y_mm"]) * 1e-3, roll=float(r["roll_rad"]), method="exact",
                           load_direction="normal", yaw=float(r["yaw_rad"]))  # fmt: skip
    assert len(nc.patches) == int(r["patches"]) and not any("yaw" in w for w in nc.warnings)
    assert nc.approach == pytest.approx(float(r["approach_mm"]) * 1e-3, rel=approach_tol)
    assert nc.p_max == pytest.approx(float(r["pmax_MPa"]) * 1e6, rel=0.05)
    assert nc.area == pytest.approx(float(r["area_mm2"]) * 1e-6, rel=0.05)
    assert abs(nc.contact_angle) == pytest.approx(abs(float(r["deltcp_rad"])), abs=0.12)


def test_the_flange_needs_the_normal_section_radius():
    """On the flange face (Δy 7 mm, γ ≈ 1.07 rad) the rolling circle seen in the inclined contact plane has the
    radius R/cos γ (Meusnier): with R itself the patch is too short and the approach too large by about a quarter."""
    import wheelrail.normal.contact as contact

    r = _cases()[15]
    kw = dict(dy=float(r["y_mm"]) * 1e-3, roll=float(r["roll_rad"]), method="exact", load_direction="normal")
    with _tip_warning(15):
        good = solve_contact(float(r["fn_N"]), **kw)
    original = contact._normal_section_radius
    try:
        contact._normal_section_radius = lambda geo: geo.rolling_radius
        with _tip_warning(15):
            bad = solve_contact(float(r["fn_N"]), **kw)
    finally:
        contact._normal_section_radius = original
    ref = float(r["approach_mm"]) * 1e-3
    assert abs(good.approach / ref - 1) < 0.03 < bad.approach / ref - 1
    assert good.main.length > 1.2 * bad.main.length
    assert math.cos(good.contact_angle) < 0.5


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
    assert all(abs(err(r)[0]) < 0.04 and abs(err(r)[2]) < 0.025 and 0.0 < err(r)[1] < 0.065 for r in flange)
    five = next(r for r in rows if r["y_mm"] == 5.0)
    assert five["patches"] == 2 and err(five)[1] < -0.1  # the open part: one plane per region


def test_the_vertical_approach_balances_the_vertical_load_with_each_elements_inclination():
    """Δy 5 mm: the flange root and the tread touch together. Lowered vertically, the tread region (inclined by
    0.27 rad against the first contact's plane) closes faster and carries more than when the wheel moves along the
    first contact's normal, and Σ p ΔA cos γ carries the vertical load."""
    kw = dict(dy=5e-3, roll=-3.554e-4, method="exact")
    vert = solve_contact(1e4, **kw)
    norm = solve_contact(1e4, approach_direction="normal", **kw)
    assert vert.summary()["vertical_load_N"] == pytest.approx(1e4, rel=1e-4)

    def tread_share(nc):
        far = [p for p in nc.patches if p.y_limits[0] > 2e-3]
        return sum(p.load for p in far) / nc.load

    assert tread_share(vert) > 1.2 * tread_share(norm) > 0


def test_yaw_moves_the_flange_patch_forward_and_kp_says_it_neglects_it():
    r = _cases()[14]  # Δy 6.5 mm, 15.6 mrad
    kw = dict(dy=6.5e-3, roll=float(r["roll_rad"]), load_direction="normal")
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
