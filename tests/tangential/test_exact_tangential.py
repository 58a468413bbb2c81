"""Kalker's exact tangential theory (wheelrail.tangential.exact): against CONTACT's exact results, Carter's 2-D
rolling solution, Cattaneo–Mindlin's shift, Kalker's linear theory, and its invariants."""

import csv
import json
import math

import numpy as np
import pytest

from wheelrail.cli import main
from wheelrail.normal.contact import ellipse_contact
from wheelrail.tangential.exact import ExactTangentialOptions, exact_tangential, solve_tangential, tangential_kernels
from wheelrail.tangential.friction import FrictionLaw
from wheelrail.tangential.state import RollingState

G, NU = 82.0e9, 0.28  # CONTACT's GG and POISS of these cases


@pytest.fixture(scope="module")
def eurosprinter():
    return ellipse_contact(6.304e-3, 12.607e-3, 106.7e3).main


def _rows(reference_dir, name):
    with open(reference_dir / name) as fh:
        return list(csv.DictReader(fh))


def test_the_eurosprinter_curve_is_contacts_exact_one(eurosprinter, reference_dir):
    """CONTACT's tractcurv example, first series (exact theory, Coulomb μ = 0.33, 106.7 kN): F_x(ξ) at its 30
    creepages within 0.5 % of μN on the default 48 × 44 grid (CONTACT's forces act on body 1: minus wheelrail's)."""
    rows = _rows(reference_dir, "tractcurv_ref.csv")[:30]
    g = eurosprinter.grid()
    mun = 0.33 * 106.7e3
    for r in rows:
        st = RollingState.from_kalker_creepage(10.0, float(r["cksi"]))
        res = exact_tangential(g, eurosprinter.flexibilities, st, FrictionLaw(0.33))
        assert abs(res.force_x + float(r["fx"])) < 0.005 * mun, r["cksi"]
        assert res.force_x <= 0.33 * res.normal_load * (1 + 1e-9)


@pytest.mark.parametrize(
    "argv, case, file",
    [
        (
            "--semi-axes 6.304,12.607 --load 106.7kN --mu 0.33 --speed 36 --creepage 0.16,0.32,0.8",
            (5, 9, 17),
            "tractcurv_ref.csv",
        ),
        (
            "--semi-axes 8,4 --load 82kN --mu 0.3 --speed 108 --creepage 0 --lateral -0.0625 --spin 0.625",
            (1,),
            "fastsim_ref.csv",
        ),
    ],  # fmt: skip
)
def test_the_issues_commands_give_contacts_exact_forces(capsys, reference_dir, argv, case, file):
    """Issue 24's acceptance: the CLI's exact model gives CONTACT's exact forces within 1 % of μN and its spin moment
    within 3 % (Eurosprinter: cases 5, 9, 17 of tractcurv, ξ = 0.16/0.32/0.8 %; the 8 × 4 mm ellipse with η and φ:
    case 1 of CONTACT's fastsim example, the exact theory). The CLI's creepage is (v − v_w)/v, CONTACT's Kalker's:
    the 0.08 % difference at 0.16 % stays far inside the tolerance."""
    rows = {int(r["case"]): r for r in _rows(reference_dir, file)}
    assert main(["curve", "--model", "exact", *argv.split(), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    for k, c in enumerate(case):
        r = rows[c]
        mun = 0.33 * 106.7e3 if file == "tractcurv_ref.csv" else 0.3 * 82e3
        assert abs(d["Fx_N"][k] + float(r["fx"])) < 0.01 * mun
        assert abs(d["Fy_N"][k] + float(r["fy"])) < 0.01 * mun
        if float(r["mz"]):
            assert d["Mz_Nm"][k] == pytest.approx(-float(r["mz"]) * 1e-3, rel=0.03)


def test_carters_two_dimensional_rolling_is_the_middle_of_a_long_strip():
    """A strip 20 a long with the plane-strain Hertz pressure p0 √(1 − x²/a²): its middle carries Carter's traction,
    F/(μP) = 1 − (1 − ξ/ξ_s)² with ξ_s = μa/R = 2μp0/E*, E* = G/(1 − ν) (Johnson 1985 Eq. 8.43), within 2 %."""
    a, p0, mu = 1e-3, 1e9, 0.3
    nx, ny = 40, 40
    dx, dy = 2 * a / nx, 20 * a / ny
    x = -a + dx * (np.arange(nx) + 0.5)
    y = -10 * a + dy * (np.arange(ny) + 0.5)
    p = p0 * np.sqrt(np.clip(1 - (x / a) ** 2, 0, None))[:, None] * np.ones(ny)[None, :]
    xi_s = 2 * mu * p0 * (1 - NU) / G
    mid = slice(ny // 2 - 2, ny // 2 + 2)
    for frac in (0.25, 0.5, 0.75):
        xi = frac * xi_s
        sol = solve_tangential(x, y, mu * p, np.full((nx, ny), xi * dx), np.zeros((nx, ny)), G, NU)
        q = sol.tau_x[:, mid].sum(axis=0) * dx / (mu * p[:, mid].sum(axis=0) * dx)
        carter = 1 - (1 - frac) ** 2
        assert np.all(np.abs(q - carter) < 0.02), (frac, q, carter)


def test_cattaneo_mindlin_shift_of_a_hertzian_circle():
    """A tangential shift δ of a Hertz circle (a = 5 mm) from rest: Q/(μP) = 1 − (1 − δ/δ_s)^{3/2},
    δ_s = 3μP(2 − ν)/(8Ga), and a stick circle of radius a (1 − Q/μP)^{1/3} (Mindlin 1949; Johnson Eqs. 7.38, 7.42;
    ν's small coupling neglected there): Q within 2 % of μP, the stick area within 10 %."""
    a, P, mu = 5e-3, 50e3, 0.3
    n = 40
    d = 2 * a / n
    c = -a + d * (np.arange(n) + 0.5)
    r2 = c[:, None] ** 2 + c[None, :] ** 2
    p = np.sqrt(np.clip(1 - r2 / a**2, 0, None))
    p *= P / (p.sum() * d * d)
    ds = 3 * mu * P * (2 - NU) / (8 * G * a)
    for frac in (0.3, 0.6, 0.9):
        sol = solve_tangential(c, c, mu * p, np.full((n, n), frac * ds), np.zeros((n, n)), G, NU, rolling=False)
        q = float(sol.tau_x.sum()) * d * d / (mu * P)
        expect = 1 - (1 - frac) ** 1.5
        assert q == pytest.approx(expect, abs=0.02)
        stick = float(np.count_nonzero(sol.stick)) * d * d
        assert stick == pytest.approx(math.pi * (a * (1 - q) ** (1 / 3)) ** 2, rel=0.1)


def test_the_linear_limit_is_kalkers_c11_and_c22(eurosprinter):
    """At vanishing creepage F = G a b c11 ξ and G a b c22 η with Kalker's coefficients of the ellipse (a/b = 0.5,
    ν = 0.28), within 2 % on 48 × 44 elements."""
    k = eurosprinter.kalker
    a, b = eurosprinter.ellipse
    g = eurosprinter.grid()
    law = FrictionLaw(0.33)
    fx = exact_tangential(g, eurosprinter.flexibilities, RollingState.from_kalker_creepage(10.0, 1e-6), law)
    fy = exact_tangential(g, eurosprinter.flexibilities, RollingState.from_kalker_creepage(10.0, 0.0, 1e-6), law)
    gm = eurosprinter.shear_modulus
    assert fx.force_x == pytest.approx(gm * a * b * k.c11 * 1e-6, rel=0.02)
    assert fy.force_y == pytest.approx(gm * a * b * k.c22 * 1e-6, rel=0.02)


def test_invariants_full_slip_odd_symmetry_and_the_slip_area(eurosprinter):
    """Full slip carries μN (less by the slight turn of the slip that ν's coupling gives the traction: 1e-5 here,
    CONTACT's 0.9999 at 1 %); F_x is odd in ξ; the slip area grows with ξ and the stick cells have no slip."""
    g = eurosprinter.grid()
    law = FrictionLaw(0.33)

    def run(xi):
        return exact_tangential(g, eurosprinter.flexibilities, RollingState.from_kalker_creepage(10.0, xi), law)

    full = run(0.05)
    assert full.force_x == pytest.approx(0.33 * full.normal_load, rel=1e-4)
    assert full.force_x <= 0.33 * full.normal_load
    assert run(-0.001).force_x == pytest.approx(-run(0.001).force_x, rel=1e-6)
    fractions = []
    for xi in (0.0004, 0.0012, 0.002):
        r = run(xi)
        loaded = r.grid.pressure > 0
        fractions.append(1 - np.count_nonzero(r.elastic & loaded) / np.count_nonzero(loaded))
        assert np.all(np.hypot(r.extra["slip_x"], r.extra["slip_y"])[r.elastic] == 0)
    assert fractions == sorted(fractions) and fractions[0] > 0


def test_the_kernels_are_the_point_force_integrated():
    """Far from the element the influence coefficients are Cerruti's point force times the element's area:
    C_xx → [(1 − ν)/ρ + ν x²/ρ³]/(πG) ΔA (both bodies), C_xy → ν x y/ρ³/(πG) ΔA."""
    dx = dy = 1e-4
    cxx, cxy, cyy = tangential_kernels(np.array([300]), np.array([400]), dx, dy, G, NU)
    x, y = 300 * dx, 400 * dy
    rho = math.hypot(x, y)
    area = dx * dy
    assert cxx[0] == pytest.approx(((1 - NU) / rho + NU * x * x / rho**3) / (math.pi * G) * area, rel=1e-4)
    assert cyy[0] == pytest.approx(((1 - NU) / rho + NU * y * y / rho**3) / (math.pi * G) * area, rel=1e-4)
    assert cxy[0] == pytest.approx(NU * x * y / rho**3 / (math.pi * G) * area, rel=1e-4)


def test_options_and_bad_input_are_refused(eurosprinter):
    g = eurosprinter.grid()
    st = RollingState.from_kalker_creepage(10.0, 0.001)
    with pytest.raises(Exception, match="steady"):
        exact_tangential(g, eurosprinter.flexibilities, st, FrictionLaw(0.3), displacement=np.zeros(3))
    with pytest.raises(Exception, match="unknown option"):
        ExactTangentialOptions.from_dict({"nxx": 3})


def test_the_docs_error_table_is_the_run():
    """docs/tangential.md's table of what the fast models give up is produced by wheelrail.tangential.compare; and
    its claims: FASTSIM (parabolic bound) within 5 % of μN for pure creepage, up to 10 % with spin, its spin moment
    up to a tenth of μN c low; the pressure bound within 6 %."""
    from pathlib import Path

    from wheelrail.tangential.compare import errors_markdown, exact_errors

    rows = exact_errors()
    doc = (Path(__file__).resolve().parents[2] / "docs" / "tangential.md").read_text()
    block = doc.split("<!-- exact-errors -->")[1].split("<!-- /exact-errors -->")[0].strip()
    assert block == errors_markdown(rows).strip()
    para = [r for r in rows if r["model"] == "FASTSIM (parabolic bound)"]
    pure = [r for r in para if "φ" not in r["case"]]
    assert max(max(abs(r["dFx"]), abs(r["dFy"])) for r in pure) < 0.05
    spin = [r for r in para if "φ" in r["case"]]
    assert 0.05 < max(abs(r["dFy"]) for r in spin) < 0.10
    assert -0.12 < min(r["dMz"] for r in spin) < -0.05
    press = [r for r in rows if r["model"] == "FASTSIM (pressure bound)"]
    assert max(max(abs(r["dFx"]), abs(r["dFy"])) for r in press) < 0.06


@pytest.mark.parametrize("method", ["hertz", "kp", "kpec", "exact"])
def test_the_exact_theory_runs_on_every_normal_methods_patch(method):
    """S1002/UIC60 at 68.67 kN: on the patch of each normal method (the exact one on its own 0.2 mm elements) full
    slip carries μ0, and in partial slip the exact theory lies above FASTSIM (parabolic bound) by less than a tenth
    of μ0 — FASTSIM's known shortfall for longitudinal creepage."""
    from wheelrail.normal.contact import solve_contact
    from wheelrail.tangential.fastsim import fastsim

    patch = solve_contact(68670.0, method=method).main
    g = patch.grid()
    law = FrictionLaw(0.3)
    full = exact_tangential(g, patch.flexibilities, RollingState.from_creepage(30.0, 0.05), law)
    assert full.mu == pytest.approx(0.3, rel=1e-4)
    st = RollingState.from_creepage(30.0, 0.002)
    ex = exact_tangential(g, patch.flexibilities, st, law)
    fs = fastsim(g, patch.flexibilities, st, law)
    assert 0.0 < ex.mu - fs.mu < 0.03
    if method == "exact":  # its own element grid
        assert ex.grid.pressure.shape == patch.pressure_map.shape


def test_falling_friction_follows_the_local_slip_speed(eurosprinter):
    """μ(w) = μ0 [(1 − A) e^{−Bw} + A] with the local slip speed: in full slip each element slides at nearly the rigid
    speed ξV, so F/N → μ(ξV) within 1 %; the curve falls beyond its peak; at vanishing creepage the slope is
    Coulomb's (the bound is not reached)."""
    g = eurosprinter.grid()
    law = FrictionLaw(0.33, A=0.4, B=0.6)
    coulomb = FrictionLaw(0.33)

    def run(xi, f=law):
        return exact_tangential(g, eurosprinter.flexibilities, RollingState.from_kalker_creepage(10.0, xi), f)

    for xi in (0.05, 0.2):
        r = run(xi)
        assert r.mu == pytest.approx(float(law(xi * 10.0)), rel=0.01)
    assert run(0.01).mu > run(0.05).mu > run(0.2).mu
    assert run(1e-5).force_x == pytest.approx(run(1e-5, coulomb).force_x, rel=1e-6)
    peak = run(0.003).mu
    assert peak < 0.33 and peak > run(0.05).mu


def test_an_interfacial_layer_meets_contacts_second_series(eurosprinter, reference_dir):
    """CONTACT's tractcurv example, second series: the Eurosprinter with an elastic interfacial layer in series
    (M = 4: 1.25 mm over G3 = 8.2 GPa) and exponential falling friction μ = 0.14 + 0.19 exp(−w/1.25 m/s). At ξ =
    1e-5, where the layer quarters the slope, within 1.5 % of CONTACT's force; up to ξ = 0.3 % within 0.5 % of μN.
    (Beyond, CONTACT's friction memory, not modelled here, keeps its μ higher: 2 % of μN at 1.6 %.)"""
    rows = _rows(reference_dir, "tractcurv_ref.csv")[30:34]
    g = eurosprinter.grid()
    law = FrictionLaw(0.33, A=0.14 / 0.33, B=1 / 1.25)
    opts = ExactTangentialOptions(layer_compliance=1.25e-3 / 8.2e9)
    for r in rows:
        xi = float(r["cksi"])
        res = exact_tangential(g, eurosprinter.flexibilities, RollingState.from_kalker_creepage(10.0, xi), law, opts)
        if xi < 1e-4:
            assert res.force_x == pytest.approx(-float(r["fx"]), rel=0.015)
        assert abs(res.force_x + float(r["fx"])) < 0.005 * 0.33 * 106.7e3


def test_a_compliant_layer_tends_to_fastsim_with_its_flexibility(eurosprinter):
    """A layer 200 times more compliant than the half-spaces makes the contact local: the exact theory tends to the
    simplified theory with L = L_i + L_e (FASTSIM, pressure bound). The difference is Kalker's first-order step
    along x (the leading element counted a whole step from the edge): it halves with the element size."""
    from dataclasses import replace

    from wheelrail.tangential.fastsim import FastsimOptions, fastsim

    le = 1e-11
    fl = eurosprinter.flexibilities
    series = replace(fl, L1=fl.L1 + le, L2=fl.L2 + le, L3=fl.L3 + le)
    st = RollingState.from_kalker_creepage(10.0, 0.005)
    ref = fastsim(eurosprinter.grid(200, 100), series, st, FrictionLaw(0.33), FastsimOptions(bound="pressure"))
    err = []
    for nx in (48, 96):
        o = ExactTangentialOptions(nx=nx, ny=44, layer_compliance=le)
        err.append(exact_tangential(eurosprinter.grid(), fl, st, FrictionLaw(0.33), o).force_x / ref.force_x - 1)
    assert 0 < err[0] < 0.04 and 0 < err[1] < 0.6 * err[0]


def test_the_papers_layer_on_the_exact_theory_is_close_to_ecf(capsys):
    """`--model exact --params wet`: the ECF third-body layer (Le, Voce hardening τc1 → τc2, flash temperature of the
    plastic work, the 6 µs thermal lag) in series with the exact half-spaces. At the paper's 300 km/h on the KP
    patch it gives the wet curve's features (A 0.5 %, B 1.6 %, C 5 %, 30 %) within 0.002 of the ECF strip model,
    whose wheel/rail elasticity is Kalker's simplified L1, and the same largest temperatures within 3 K."""
    args = ["curve", "--params", "wet", "--speed", "300", "--creepage", "0.5,1.6,5,30", "--json"]
    assert main([*args, "--model", "exact"]) == 0
    ex = json.loads(capsys.readouterr().out)
    assert main([*args, "--model", "ecf"]) == 0
    ec = json.loads(capsys.readouterr().out)
    assert np.all(np.abs(np.array(ex["mu"]) - np.array(ec["mu"])) < 0.002)
    assert np.all(np.abs(np.array(ex["T_max_C"]) - np.array(ec["T_max_C"])) < 3.0)
    assert ex["mu"][2] > ex["mu"][1] < ex["mu"][0]  # the dip and the second peak


def test_in_full_slip_the_layers_heat_is_the_sliding_power():
    """At 30 % the elastic rates are small against the rigid slip: Σ q ΔA = F_x ξ_K V within 1 %, and the layer's
    plastic displacement grows from the leading edge."""
    from wheelrail.normal.contact import solve_contact
    from wheelrail.parameters import ParameterSet

    patch = solve_contact(68670.0).main
    st = RollingState.from_creepage(300 / 3.6, 0.3)
    r = exact_tangential(patch.grid(), patch.flexibilities, st, ParameterSet("dry").law())
    assert r.dissipated_power == pytest.approx(r.force_x * st.kalker_creepage * st.rolling_speed, rel=0.01)
    up = r.extra["plastic_displacement"]  # (ny, nx), x increasing: the leading edge last
    mid = up.shape[0] // 2
    assert np.all(np.diff(up[mid]) <= 1e-15)


def test_a_law_of_frictional_energy_is_refused_with_a_pointer():
    from wheelrail.normal.contact import solve_contact
    from wheelrail.parameters import ParameterSet

    patch = solve_contact(68670.0).main
    with pytest.raises(Exception, match="--model ecf"):
        exact_tangential(patch.grid(), patch.flexibilities, RollingState.from_creepage(30.0, 0.01),
                         ParameterSet("wet-film").law())  # fmt: skip
