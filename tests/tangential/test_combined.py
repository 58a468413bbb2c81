"""Combined creepage (longitudinal, lateral, spin) in FASTSIM, Polach and ECF (issue 13): Kalker's linear theory,
CONTACT's FASTSIM and exact results, the 3220-case Hertzian table, ECF's elastic limit, saturation, symmetry."""

import csv
import math

import numpy as np
import pytest

from wheelrail.cli import main
from wheelrail.errors import InputError
from wheelrail.parameters import ParameterSet
from wheelrail.parameters.laws import ThirdBodyLaw
from wheelrail.simulation import creep_curve
from wheelrail.simulation.setup import ContactSetup
from wheelrail.tangential import RollingState
from wheelrail.tangential.ecf import ECFOptions, ecf
from wheelrail.tangential.fastsim import FastsimOptions, fastsim
from wheelrail.tangential.friction import FrictionLaw

#: CONTACT's examples/fastsim case: a = 8 mm, b = 4 mm, 82 kN, G = 82 GPa, ν = 0.28, μ = 0.3
ELLIPSE = ContactSetup(semi_axes=(8e-3, 4e-3), wheel_load=82e3)
COULOMB = {"mu0": 0.3, "A": 1.0, "B": 0.0, "kA": 1.0, "kS": 1.0}  # Polach without reduction or falling friction


def _strong_law(k1=1e3, k2=2e3, le=0.0, lp=1.0):
    """τc1 = k1 p, τc2 = k2 p, Le = le, Lp = lp [µm/MPa], no temperature (default: ECF's elastic limit)."""
    return ThirdBodyLaw(
        "quadratic",
        {"tau_c1": [0, k1, 0, 0, 0, 0], "tau_c2": [0, k2, 0, 0, 0, 0], "Le": [le, 0, 0, 0, 0, 0],
         "Lp": [lp, 0, 0, 0, 0, 0]},
    )  # fmt: skip


@pytest.fixture(scope="module")
def ellipse():
    return ELLIPSE.solve().main


@pytest.mark.parametrize("creepages", [(1e-6, 0.0, 0.0), (0.0, 1e-6, 0.0), (0.0, 0.0, 1e-4), (1e-6, -1e-6, 2e-4)])
@pytest.mark.parametrize("model", ["fastsim", "polach"])
def test_small_creepage_forces_are_kalkers_linear_theory(ellipse, model, creepages):
    # F_x = G a b c11 ξ_K, F_y = G a b (c22 η + √(ab) c23 φ) (Kalker's linear theory; c_ij from Kalker's table).
    # Polach's method combines ξ and η through one c_jj = √((c11 ξ/s)² + (c22 η/s)²), so its linear limit is
    # Kalker's only for one creepage at a time (and spin); with ξ and η together it is off by |c_jj/c11 − 1|.
    xi, eta, phi = creepages
    params = {"mu0": 0.3} if model == "fastsim" else COULOMB
    ds = creep_curve(model, [xi], 30.0, ELLIPSE, params=params, lateral_creepage=eta, spin=phi, nx=200, ny=100)
    k, G, ab = ellipse.kalker, ellipse.shear_modulus, 8e-3 * 4e-3
    fx = G * ab * k.c11 * xi / (1 - xi / 2)
    fy = G * ab * (k.c22 * eta + math.sqrt(ab) * k.c23 * phi)
    if model == "polach" and xi and eta:  # |ξ| = |η|, |η + φ a| < |η|: s_C = √2 |ξ|, c_jj = √((c11² + c22²)/2)
        cjj = math.sqrt((k.c11**2 + k.c22**2) / 2)
        fx = G * ab * cjj * xi
        fy = G * ab * (cjj * eta + math.sqrt(ab) * k.c23 * phi / math.sqrt(2))
    assert float(ds.Fx[0]) == pytest.approx(fx, rel=2e-3, abs=1e-9)
    assert float(ds.Fy[0]) == pytest.approx(fy, rel=2e-3, abs=1e-9)


def test_fastsim_spin_moment_is_the_simplified_theorys(ellipse):
    # FASTSIM's three flexibilities fit c11, c22 and c23; its M_z is the simplified theory's, about 20 % below
    # Kalker's linear c23 and c33 terms (a known limit of FASTSIM, which CONTACT's output shows too)
    k, G, ab = ellipse.kalker, ellipse.shear_modulus, 8e-3 * 4e-3
    for eta, phi in ((1e-6, 0.0), (0.0, 1e-4)):
        ds = creep_curve("fastsim", [0.0], 30.0, ELLIPSE, params={"mu0": 0.3}, lateral_creepage=eta, spin=phi,
                         nx=200, ny=100)  # fmt: skip
        mz = G * ab**1.5 * (-k.c23 * eta + math.sqrt(ab) * k.c33 * phi)
        assert 0.75 < float(ds.Mz[0]) / mz < 0.82


def test_ecf_elastic_limit_is_fastsim_with_the_same_flexibilities(ellipse):
    g = ellipse.grid(80, 40)
    for xi, eta, phi in ((1e-5, 0.0, 0.0), (0.0, 1e-5, 0.0), (0.0, 0.0, 1e-3), (1e-5, -1e-5, 2e-3)):
        st = RollingState.from_kalker_creepage(30.0, xi, eta, phi)
        e = ecf(g, ellipse.flexibilities, st, _strong_law(), ECFOptions(temperature_dependence=False))
        f = fastsim(g, ellipse.flexibilities, st, FrictionLaw(0.3), FastsimOptions(bound="pressure"))
        assert e.force_x == pytest.approx(f.force_x, rel=1e-9, abs=1e-9)
        assert e.force_y == pytest.approx(f.force_y, rel=1e-9, abs=1e-9)
        assert e.moment_z == pytest.approx(f.moment_z, rel=1e-9, abs=1e-12)
        assert e.slip_fraction == 0.0


def test_fastsim_agrees_with_contacts_fastsim_and_keeps_its_known_distance_from_the_exact_theory(capsys, reference_dir):
    # CONTACT examples/fastsim: case 5 is FASTSIM with the parabolic bound on 200 x 200 elements, case 1 the
    # exact theory. Forces on body 1 in CONTACT are minus wheelrail's (a positive creepage gives a positive force).
    with open(reference_dir / "fastsim_ref.csv") as fh:
        rows = {int(r["case"]): r for r in csv.DictReader(fh)}
    args = "curve --model fastsim --semi-axes 8,4 --load 82kN --mu 0.3 --creepage 0 --lateral -0.0625 --spin 0.625"
    assert main([*args.split(), "--json"]) == 0
    import json

    d = json.loads(capsys.readouterr().out)
    fy, mz = d["Fy_N"][0], d["Mz_Nm"][0]
    fast, exact = rows[5], rows[1]
    assert float(fast["ceta"]) == -0.000625 and float(fast["cphi"]) == 0.000625  # per mm: 0.625 1/m
    # within 2.5 % (Fy) and 1.5 % (Mz): Kalker-table flexibilities 1.2-1.6 % softer than CONTACT's printed ones,
    # and CONTACT's first-order marching
    assert fy == pytest.approx(-float(fast["fy"]), rel=0.025)
    assert mz == pytest.approx(-float(fast["mz"]) * 1e-3, rel=0.015)
    # FASTSIM against the exact theory: F_y 5-10 % high, M_z about a fifth low (the simplified theory)
    assert 1.05 < fy / -float(exact["fy"]) < 1.10
    assert 0.70 < mz / (-float(exact["mz"]) * 1e-3) < 0.85


def test_fastsim_against_contacts_3220_hertzian_cases(reference_dir):
    # CONTACT's exact theory on 31 x 31 elements (μ = 0.3, 82 kN) over five ellipses, four spins, creepage
    # directions and magnitudes: FASTSIM (parabolic bound) within its known error
    with open(reference_dir / "hertz_table_3220_mx31.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 3220
    patches, got, ref, spins = {}, [], [], []
    for r in rows:
        key = (r["a_mm"], r["b_mm"])
        if key not in patches:
            p = ContactSetup(semi_axes=(float(r["a_mm"]) * 1e-3, float(r["b_mm"]) * 1e-3), wheel_load=82e3).solve()
            patches[key] = (p.main, p.main.grid(60, 60))
        p, g = patches[key]
        st = RollingState.from_kalker_creepage(30.0, float(r["cksi"]), float(r["ceta"]), float(r["cphi_per_mm"]) * 1e3)
        res = fastsim(g, p.flexibilities, st, FrictionLaw(0.3), FastsimOptions())
        cp = float(r["cp_mm"]) * 1e-3
        got.append((res.force_x / (0.3 * 82e3), res.force_y / (0.3 * 82e3), res.moment_z / (0.3 * 82e3 * cp)))
        ref.append(tuple(-float(r[k]) for k in ("Fx_over_muFn", "Fy_over_muFn", "Mz_over_muFn_cp")))
        spins.append(float(r["spin_nd"]))
    got, ref, spins = np.array(got), np.array(ref), np.array(spins)
    err = np.abs(got - ref)
    for i in range(3):
        assert np.median(err[:, i]) < 0.025
        assert np.percentile(err[:, i], 95) < 0.11
        assert err[:, i].max() < 0.2
        assert np.corrcoef(got[:, i], ref[:, i])[0, 1] > 0.98
    assert np.hypot(got[:, 0], got[:, 1]).max() <= 1.0 + 1e-3  # never above μN
    # the error grows with spin (FASTSIM's known weakness)
    p95 = [np.percentile(err[spins == s, 2], 95) for s in (0.0, 0.5, 1.0, 2.0)]
    assert p95 == sorted(p95)


@pytest.mark.parametrize("model", ["fastsim", "polach", "ecf"])
def test_symmetry_mirror_of_lateral_creepage_and_spin(model):
    # (ξ, η, φ) -> (ξ, −η, −φ) is the mirror image: F_x stays, F_y and M_z change sign
    params = {"fastsim": {"mu0": 0.3}, "polach": COULOMB, "ecf": "wet"}[model]
    kw = {"nx": 40, "ny": 12}
    a = creep_curve(model, [0.01], 30.0, ELLIPSE, params=params, lateral_creepage=0.004, spin=0.3, **kw)
    b = creep_curve(model, [0.01], 30.0, ELLIPSE, params=params, lateral_creepage=-0.004, spin=-0.3, **kw)
    assert float(b.Fx[0]) == pytest.approx(float(a.Fx[0]), rel=1e-9)
    assert float(b.Fy[0]) == pytest.approx(-float(a.Fy[0]), rel=1e-9)
    if model != "polach":
        assert float(b.Mz[0]) == pytest.approx(-float(a.Mz[0]), rel=1e-9, abs=1e-9)
    else:
        assert math.isnan(float(a.Mz[0]))  # Polach's method gives no spin moment


@pytest.mark.parametrize("model", ["fastsim", "polach", "ecf"])
def test_large_combined_creepage_saturates_along_the_creepage(model, ellipse):
    # |F| -> μN (ECF: Σ τc2 ΔA = 0.3 N with τc2 = 0.3 p), directed along (ξ, η) when there is no spin
    if model == "ecf":
        g = ellipse.grid(100, 30)
        st = RollingState.from_kalker_creepage(30.0, 0.6, 0.8, 0.0)
        law = _strong_law(k1=0.25, k2=0.3, lp=0.01)
        r = ecf(g, ellipse.flexibilities, st, law, ECFOptions(temperature_dependence=False))
        f = np.hypot(r.force_x, r.force_y) / r.normal_load
        angle, expected = math.atan2(r.force_y, r.force_x), math.atan2(0.8, 0.6)
        # an elastic strip near the leading edge and the hardening tail keep it slightly below
        assert 0.285 < f <= 0.3 * (1 + 1e-9)
    else:
        params = {"mu0": 0.3} if model == "fastsim" else COULOMB
        ds = creep_curve(model, [0.3], 30.0, ELLIPSE, params=params, lateral_creepage=0.4, nx=100, ny=40)
        f = math.hypot(float(ds.Fx[0]), float(ds.Fy[0])) / ds.attrs["grid_load"]
        angle, expected = math.atan2(float(ds.Fy[0]), float(ds.Fx[0])), math.atan2(0.4, 0.3 / (1 - 0.15))
        assert f == pytest.approx(0.3, rel=0.02) and f <= 0.3 * (1 + 3e-3)  # the parabolic bound's integral
    # along the rigid slip (ξ_K, η) up to the elastic part, which L1 ≠ L2 turns by a few hundredths of a radian
    assert angle == pytest.approx(expected, abs=0.03)


def test_ecf_combined_creepage_reports_convergence_and_agrees_with_its_numpy_twin(kp_contact):
    p = kp_contact.main
    g = p.grid(40, 10)
    law = ParameterSet("wet").law()
    for st in (RollingState.from_creepage(83.3, 0.01, 0.005, 0.0), RollingState.from_creepage(83.3, 0.0, 0.0, 0.5),
               RollingState.from_creepage(83.3, 0.03, -0.01, -0.2)):  # fmt: skip
        a = ecf(g, p.flexibilities, st, law)
        b = ecf(g, p.flexibilities, st, law, ECFOptions(engine="numpy"))
        for q in ("force_x", "force_y", "moment_z", "temperature_max", "dissipated_power"):
            assert getattr(b, q) == pytest.approx(getattr(a, q), rel=1e-9, abs=1e-9)
        assert a.n_unconverged == b.n_unconverged == 0 and a.converged
    starved = ecf(g, p.flexibilities, RollingState.from_creepage(83.3, 0.03, 0.01, 0.1), law,
                  ECFOptions(max_iterations=1))  # fmt: skip
    assert starved.n_unconverged > 0 and not starved.converged


def test_ecf_energy_balance_with_combined_creepage(kp_contact):
    # the layer turns at most the frictional power F·(sliding velocity) into heat (no spin: Fx w + Fy η V)
    p = kp_contact.main
    g = p.grid(80, 20)
    st = RollingState.from_creepage(83.3, 0.02, 0.01)
    r = ecf(g, p.flexibilities, st, ParameterSet("wet").law())
    work = r.force_x * st.sliding_speed + r.force_y * st.lateral_creepage * st.rolling_speed
    assert 0.9 * work < r.dissipated_power < work


def test_combined_creepage_inputs_are_checked():
    with pytest.raises(InputError, match="only one of"):
        creep_curve("fastsim", [0.0, 0.01], 30.0, ELLIPSE, params={"mu0": 0.3}, lateral_creepage=[0.0, 0.01])
    with pytest.raises(InputError, match="lateral creepage"):
        creep_curve("fastsim", [0.0], 30.0, ELLIPSE, params={"mu0": 0.3}, lateral_creepage=1.5)
    with pytest.raises(InputError, match="spin"):
        creep_curve("fastsim", [0.0], 30.0, ELLIPSE, params={"mu0": 0.3}, spin=math.nan)
