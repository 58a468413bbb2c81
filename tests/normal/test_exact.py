"""Exact normal contact (half-space theory, FFT-CG): Hertz limits, convergence, CONTACT's own numbers, profiles."""

import csv
import math

import numpy as np
import pytest
from scipy.special import ellipe, ellipk

from wheelrail.errors import InputError
from wheelrail.geometry import place_wheel_on_rail
from wheelrail.materials import combined_elastic
from wheelrail.normal import solve_contact, solve_normal
from wheelrail.normal.exact import exact_patches, influence_kernel, solve_exact
from wheelrail.normal.hertz import curvature_ratio, hertz
from wheelrail.simulation import creep_curve

EL = combined_elastic()


def _elliptic(A, B, load, element, E=EL.contact_modulus, semi=None):
    a, b = semi or (hertz(A, B, load, E).a, hertz(A, B, load, E).b)
    x = np.arange(-1.3 * a, 1.3 * a + element / 2, element)
    y = np.arange(-1.3 * b, 1.3 * b + element / 2, element)
    x, y = x - x.mean(), y - y.mean()
    sol = solve_exact(A * x[:, None] ** 2 + B * y[None, :] ** 2, x, y, E, load=load)
    return sol, exact_patches(sol, 0)[0]


def test_hertz_on_a_fine_grid_and_the_convergence_order():
    # docs/model.md §2.9: the 14 t Hertz case of §2.3; on 0.1 mm elements p0, a, b, delta within 0.5 %
    A, B, N = 1 / 0.86, 1 / 0.6, 68670.0
    h = hertz(A, B, N, EL.contact_modulus)
    errs = []
    for e in (0.4e-3, 0.2e-3, 0.1e-3):
        sol, p = _elliptic(A, B, N, e)
        errs.append(abs(sol.pressure.max() / h.p0 - 1))
    assert errs[-1] < 5e-3
    assert sol.approach == pytest.approx(h.approach, rel=5e-3)
    assert p.length / 2 == pytest.approx(h.a, rel=5e-3) and p.width / 2 == pytest.approx(h.b, rel=5e-3)
    assert p.load == pytest.approx(N, rel=1e-9)
    assert errs[0] / errs[1] > 3 and errs[1] / errs[2] > 3  # p0 converges at least as fast as h^1.6


@pytest.mark.parametrize("case_file,a,b", [("tractcurv_ref.csv", None, None), ("fastsim_ref.csv", 8e-3, 4e-3)])
def test_contacts_own_exact_solutions(reference_dir, case_file, a, b):
    # CONTACT's exact solver on its Hertzian test cases prints the approach and p_max (tests/data/contact)
    with open(reference_dir / case_file) as fh:
        row = next(csv.DictReader(fh))
    N = float(row["fn"])
    E = 82e9 / 0.72  # G = 82 GPa, nu = 0.28 in CONTACT's cases
    if a is None:  # the Eurosprinter ellipse: A = 0.8 /m, a/b = 0.5
        A = 0.8
        B = A / float(curvature_ratio(0.75))
        semi = None
    else:  # an ellipse of given semi-axes: the curvatures from the Hertz relations
        m = 1 - (b / a) ** 2
        A = 3 * N * (ellipk(m) - ellipe(m)) / (2 * math.pi * E * m * a**3)
        B = A * float(curvature_ratio(m))
        semi = (a, b)
    sol, _ = _elliptic(A, B, N, 0.1e-3, E, semi)
    assert sol.approach * 1e3 == pytest.approx(float(row["approach"]), rel=3e-3)
    assert sol.pressure.max() / 1e6 == pytest.approx(float(row["pmax"]), rel=5e-3)


def test_given_approach_gives_the_load():
    A, B, N = 1 / 0.86, 1 / 0.6, 68670.0
    h = hertz(A, B, N, EL.contact_modulus)
    e = 0.15e-3
    x = np.arange(-1.3 * h.a, 1.3 * h.a, e)
    y = np.arange(-1.3 * h.b, 1.3 * h.b, e)
    x, y = x - x.mean(), y - y.mean()
    sol = solve_exact(A * x[:, None] ** 2 + B * y[None, :] ** 2, x, y, EL.contact_modulus, approach=h.approach)
    assert sol.load == pytest.approx(N, rel=5e-3)


def test_influence_kernel_is_symmetric_and_positive():
    k = influence_kernel(5, 4, 2e-4, 3e-4, EL.contact_modulus)
    assert np.all(k > 0) and np.allclose(k, k[::-1, ::-1]) and k.argmax() == np.ravel_multi_index((4, 3), k.shape)


@pytest.fixture(scope="module")
def geo():
    return place_wheel_on_rail()


def test_exact_beside_kp_on_the_builtin_pair(geo):
    # at the paper's 68.67 kN the exact patch is smaller and its pressure higher than KP's
    kp = solve_normal(geo, 68670.0, "kp")
    ex = solve_normal(geo, 68670.0, "exact")
    assert ex.load == pytest.approx(68670.0, rel=1e-9)
    assert ex.area < 0.9 * kp.area and ex.p_max > 1.3 * kp.p_max
    assert ex.approach == pytest.approx(kp.approach, rel=0.1)
    s = ex.summary()
    assert s["method"] == "exact" and s["n_patches"] == 1


def test_tangential_models_run_on_the_exact_patch(geo):
    nc = solve_contact(68670.0, method="exact")
    g = nc.main.grid(60, 15)
    assert g.load == pytest.approx(nc.load, rel=1e-9)  # the grid carries the patch's load
    ds = creep_curve("ecf", [0.006, 0.04], 300 / 3.6, nc, params="wet", nx=60, ny=15)
    assert np.all(np.isfinite(ds.mu.values)) and bool(ds.converged.all())
    assert float(ds.tau_max[1]) > 0


def test_bad_element_size(geo):
    with pytest.raises(InputError, match="element_size"):
        solve_normal(geo, 68670.0, "exact", element_size=0.0)


def test_the_docs_table_is_the_codes():
    # docs/normal-contact.md's side-by-side table is produced by wheelrail.normal.compare (examples/contact_exact.py)
    from pathlib import Path

    from wheelrail.normal.compare import compare_methods, methods_table

    doc = (Path(__file__).resolve().parents[2] / "docs" / "normal-contact.md").read_text()
    for line in methods_table(compare_methods()).splitlines():
        assert line in doc, line
