import csv
import math

import numpy as np
import pytest
from _helpers import run_fastsim

from wheelrail.kalker import linear_stiffness
from wheelrail.normal import ContactGrid
from wheelrail.tangential.fastsim import parabolic_bound


def test_eurosprinter_ellipse(eurosprinter):
    h, _ = eurosprinter
    # CONTACT prints semi-axes 6.304 x 12.61 mm and the FASTSIM flexibility FLX1 = 0.5491e-4 mm^3/N
    assert h.a == pytest.approx(6.304e-3, abs=1e-6)
    assert h.b == pytest.approx(12.61e-3, abs=1e-5)
    assert eurosprinter[1].flexibilities.L1 == pytest.approx(0.5491e-13, rel=2e-4)


def test_small_creepage_slope_equals_kalker_linear_theory(eurosprinter):
    # FASTSIM with L1 = 8a/(3 c11 G): F = G a b c11 xi exactly in the continuum (flexibility weighting exact
    # for pure longitudinal creepage)
    h, patch = eurosprinter
    res = run_fastsim(patch.grid(100, 60), patch.flexibilities, creepage=1e-6, mu=0.33)
    f11 = linear_stiffness(h.a, h.b, 82e9, 0.28)["f11"]
    assert res.force_x == pytest.approx(f11 * 1e-6, rel=2e-3)


def test_saturation_at_mu_n(eurosprinter):
    _, patch = eurosprinter
    g = patch.grid(60, 40)
    res = run_fastsim(g, patch.flexibilities, creepage=0.05, mu=0.33)
    bound = parabolic_bound(g, patch.ellipse)  # the standard (parabolic) traction bound saturates
    assert res.force_x == pytest.approx(0.33 * float(np.sum(bound * g.area)), rel=1e-12)
    on_pressure = run_fastsim(g, patch.flexibilities, creepage=0.05, mu=0.33, bound="pressure")
    assert on_pressure.force_x == pytest.approx(0.33 * g.load, rel=1e-12)
    assert np.all(~res.elastic[g.pressure > 0][5:])  # essentially full slip


def _contact_grid_like(patch, h, mx=48, my=44, scale=1.1):
    """CONTACT's discretisation: rectangular 48 x 44 elements over 1.1 x the ellipse, element-centre pressure,
    traction sampled a full element behind the element's leading boundary (first-order marching)."""
    a, b = h.a, h.b
    dx, dy = 2 * scale * a / mx, 2 * scale * b / my
    xc = -scale * a + dx * (np.arange(mx) + 0.5)
    yc = -scale * b + dy * (np.arange(my) + 0.5)
    rows = []
    for y in yc:
        inside = np.flatnonzero((xc / a) ** 2 + (y / b) ** 2 < 1)
        if inside.size:
            rows.append((y, inside))
    n = max(len(r[1]) for r in rows)
    ny = len(rows)
    x = np.zeros((ny, n))
    p = np.zeros((ny, n))
    xlead = np.zeros(ny)
    y = np.zeros(ny)
    for j, (yy, idx) in enumerate(rows):
        xs = xc[idx]
        pad = n - len(xs)
        x[j] = np.concatenate((xs[0] - dx * np.arange(pad, 0, -1), xs))
        p[j, pad:] = 2 * h.load / (math.pi * a * b) * np.clip(1 - (xs / a) ** 2 - (yy / b) ** 2, 0, None)
        xlead[j] = xs[-1] + dx  # one full element ahead: CONTACT's first-order step
        y[j] = yy
    return ContactGrid(
        y=y, dy=dy, x=x, dx=np.full(ny, dx), x_lead=xlead, half_length=np.full(ny, 0.5 * n * dx), pressure=p
    )


def test_eurosprinter_fastsim_curve(eurosprinter, reference_dir):
    # Validation: CONTACT tractcurv.ref_out, 3rd series (original FASTSIM, Coulomb friction 0.33, parabolic
    # traction bound), Fx(xi) at 30 creepages. wheelrail's converged FASTSIM differs from CONTACT's at small
    # creepage by CONTACT's first-order discretisation (3 % at xi = 1e-5); on CONTACT's own grid and marching
    # the whole curve agrees within 1 %; in and near saturation both agree within 1 % on any fine grid.
    h, patch = eurosprinter
    with open(reference_dir / "tractcurv_ref.csv") as fh:
        rows = list(csv.DictReader(fh))[60:90]
    assert all(float(r["fn"]) == 106700.0 for r in rows)
    fine = patch.grid(100, 100)
    cgrid = _contact_grid_like(patch, h)
    for r in rows:
        xi, ref = float(r["cksi"]), -float(r["fx"])
        on_contact_grid = run_fastsim(cgrid, patch.flexibilities, creepage=xi, mu=0.33, bound="pressure")
        assert on_contact_grid.force_x == pytest.approx(ref, rel=0.01)
        converged = run_fastsim(fine, patch.flexibilities, creepage=xi, mu=0.33, bound="parabolic", ellipse=(h.a, h.b))
        if xi >= 0.0036:
            assert converged.force_x == pytest.approx(ref, rel=0.01)
        else:
            assert -0.035 < converged.force_x / ref - 1 < 0.0


def test_parabolic_bound_carries_the_load(eurosprinter):
    h, patch = eurosprinter
    g = patch.grid(80, 60)
    pb = parabolic_bound(g, (h.a, h.b))
    assert float(np.sum(pb * g.area)) == pytest.approx(g.load, rel=2e-3)
    assert pb.max() == pytest.approx(2 * h.load / (math.pi * h.a * h.b), rel=5e-3)


def test_numpy_reference_agrees(eurosprinter):
    _, patch = eurosprinter
    g = patch.grid(40, 30)
    for kw in [
        dict(creepage=0.001),
        dict(creepage=0.0005, lateral_creepage=-0.0004, spin=0.3),
        dict(creepage=0.002, falling=(0.4, 0.6)),
    ]:
        a = run_fastsim(g, patch.flexibilities, mu=0.3, speed=30.0, **kw)
        b = run_fastsim(g, patch.flexibilities, mu=0.3, speed=30.0, engine="numpy", **kw)
        assert a.force_x == pytest.approx(b.force_x, rel=1e-9)
        assert a.force_y == pytest.approx(b.force_y, rel=1e-9, abs=1e-9)
        assert a.moment_z == pytest.approx(b.moment_z, rel=1e-9, abs=1e-12)


def test_odd_symmetry_and_falling_friction(eurosprinter):
    _, patch = eurosprinter
    g = patch.grid(50, 30)
    fl = patch.flexibilities
    a = run_fastsim(g, fl, creepage=0.002, mu=0.3)
    b = run_fastsim(g, fl, creepage=-0.002, mu=0.3)
    assert b.force_x == pytest.approx(-a.force_x, rel=1e-12)
    # falling friction lowers the force at large creepage, more at higher speed (larger slip speed)
    slow = run_fastsim(g, fl, creepage=0.05, mu=0.36, falling=(0.38, 0.7), speed=10.0)
    fast = run_fastsim(g, fl, creepage=0.05, mu=0.36, falling=(0.38, 0.7), speed=50.0)
    coulomb = run_fastsim(g, fl, creepage=0.05, mu=0.36, speed=10.0)
    assert fast.force_x < slow.force_x < coulomb.force_x
    assert fast.force_x > 0.38 * 0.36 * g.load


def test_spin_gives_lateral_force_and_moment(eurosprinter):
    _, patch = eurosprinter
    res = run_fastsim(patch.grid(60, 40), patch.flexibilities, spin=0.5, mu=0.3)
    assert abs(res.force_y) > 0
    assert res.force_x == pytest.approx(0.0, abs=1e-6 * abs(res.force_y))


def test_cli_fastsim_on_the_eurosprinter_ellipse_is_contacts_fastsim(capsys, reference_dir):
    # issue 10's acceptance: `wheelrail curve --model fastsim --semi-axes 6.304,12.607 --load 106.7kN --mu 0.33`
    # uses Kalker's parabolic bound by default and agrees with CONTACT's FASTSIM curve within CONTACT's grid error
    # (its first-order marching is stiffer at small creepage)
    import json

    from wheelrail.cli import main

    with open(reference_dir / "tractcurv_ref.csv") as fh:
        rows = list(csv.DictReader(fh))[60:90]
    xis = [float(r["cksi"]) for r in rows]
    ref = [-float(r["fx"]) / float(r["fn"]) for r in rows]
    argv = ["curve", "--model", "fastsim", "--semi-axes", "6.304,12.607", "--load", "106.7kN", "--mu", "0.33",
            "--speed", "36", "--nx", "100", "--ny", "100", "--creepage", ",".join(f"{x * 100:.8g}" for x in xis),
            "--json"]  # fmt: skip
    assert main(argv) == 0
    mu = json.loads(capsys.readouterr().out)["mu"]
    for xi, m, r in zip(xis, mu, ref):
        if xi >= 0.0036:
            assert m == pytest.approx(r, rel=0.01)
        else:
            assert -0.035 < m / r - 1 < 0.0
