"""What the fast tangential models give up: FASTSIM and Polach against Kalker's exact theory on Hertzian cases
(docs/tangential.md, the table is this module's, checked by the tests).

Every case is a Hertz ellipse with Coulomb friction; each model runs on the same patch, the exact theory on its
48 × 44 elements. The errors are the differences of F_x and F_y over μN and of M_z over μN c, c = √(ab) (the
measure of CONTACT's comparisons).
"""

from __future__ import annotations

import math

__all__ = ["EXACT_CASES", "exact_errors", "errors_markdown"]

#: (label, a [m], b [m], N [N], μ, ξ_K, η, φ [1/m]): the Eurosprinter ellipse of CONTACT's tractcurv example, the
#: 8 × 4 mm ellipse of its fastsim example, and a circle
EXACT_CASES = (
    ("Eurosprinter, ξ 0.04 %", 6.304e-3, 12.607e-3, 106.7e3, 0.33, 0.0004, 0.0, 0.0),
    ("Eurosprinter, ξ 0.16 %", 6.304e-3, 12.607e-3, 106.7e3, 0.33, 0.0016, 0.0, 0.0),
    ("Eurosprinter, ξ 0.32 %", 6.304e-3, 12.607e-3, 106.7e3, 0.33, 0.0032, 0.0, 0.0),
    ("Eurosprinter, η 0.16 %", 6.304e-3, 12.607e-3, 106.7e3, 0.33, 0.0, 0.0016, 0.0),
    ("8 × 4 mm, η −0.0625 %, φ 0.625 1/m", 8e-3, 4e-3, 82e3, 0.3, 0.0, -0.000625, 0.625),
    ("8 × 4 mm, φ 1.5 1/m", 8e-3, 4e-3, 82e3, 0.3, 0.0, 0.0, 1.5),
    ("circle 5 mm, ξ 0.1 %, η 0.1 %", 5e-3, 5e-3, 50e3, 0.3, 0.001, 0.001, 0.0),
)


def exact_errors(cases=EXACT_CASES) -> list[dict]:
    """One row per case and fast model (FASTSIM with its parabolic and its pressure bound, Polach with constant
    friction): the exact theory's forces and the fast model's errors (keys ``exact`` (F_x, F_y, M_z) [N, N, N m],
    ``dFx``, ``dFy`` [μN], ``dMz`` [μN c], NaN where the model has no M_z).

    Parameters
    ----------
    cases : sequence of tuple
        (label, a [m], b [m], normal load [N], μ [-], ξ [-], η [-], φ [1/m]) (default :data:`EXACT_CASES`).

    Returns
    -------
    list of dict
    """
    from wheelrail.normal.contact import ellipse_contact
    from wheelrail.tangential.exact import exact_tangential
    from wheelrail.tangential.fastsim import FastsimOptions, fastsim
    from wheelrail.tangential.friction import FrictionLaw
    from wheelrail.tangential.polach import PolachParameters, polach
    from wheelrail.tangential.state import RollingState

    rows = []
    for label, a, b, n, mu, xi, eta, phi in cases:
        patch = ellipse_contact(a, b, n).main
        g = patch.grid(100, 100)
        st = RollingState.from_kalker_creepage(10.0, xi, eta, phi)
        law = FrictionLaw(mu)
        ex = exact_tangential(patch.grid(), patch.flexibilities, st, law)
        models = {
            "FASTSIM (parabolic bound)": fastsim(g, patch.flexibilities, st, law),
            "FASTSIM (pressure bound)": fastsim(g, patch.flexibilities, st, law, FastsimOptions(bound="pressure")),
            "Polach": polach(g, patch.flexibilities, st, PolachParameters(mu0=mu, A=1.0, B=0.0, kA=1.0, kS=1.0)),
        }
        c = math.sqrt(a * b)
        for name, r in models.items():
            rows.append({
                "case": label, "model": name, "exact": (ex.force_x, ex.force_y, ex.moment_z),
                "dFx": (r.force_x - ex.force_x) / (mu * n), "dFy": (r.force_y - ex.force_y) / (mu * n),
                "dMz": (r.moment_z - ex.moment_z) / (mu * n * c) if math.isfinite(r.moment_z) else math.nan,
            })  # fmt: skip
    return rows


def errors_markdown(rows) -> str:
    """:func:`exact_errors` as a Markdown table (errors in % of μN and of μN c).

    Parameters
    ----------
    rows : list of dict

    Returns
    -------
    str
    """

    def pct(v):
        return "—" if not math.isfinite(v) else f"{100 * v:+.1f}".replace("-0.0", "+0.0")

    def num(v, digits):
        return f"{v:.{digits}f}".replace(f"-{0:.{digits}f}", f"{0:.{digits}f}")

    out = [
        "| case | exact F_x, F_y [kN], M_z [N m] | model | ΔF_x [% μN] | ΔF_y [% μN] | ΔM_z [% μN c] |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        fx, fy, mz = r["exact"]
        out.append(f"| {r['case']} | {num(fx / 1e3, 2)}, {num(fy / 1e3, 2)}, {num(mz, 1)} | {r['model']} | "
                   f"{pct(r['dFx'])} | {pct(r['dFy'])} | {pct(r['dMz'])} |")  # fmt: skip
    return "\n".join(out) + "\n"
