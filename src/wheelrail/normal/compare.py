"""The normal-contact methods side by side on a profile pair (the table of docs/normal-contact.md)."""

from __future__ import annotations

from wheelrail.normal.contact import solve_contact

__all__ = ["compare_methods", "methods_table"]


def compare_methods(
    loads=(1e4, 68670.0), shifts=(0.0, 0.5e-3, 5e-3), methods=("kp", "kpec", "exact"), wheel="S1002", rail="UIC60"
) -> list[dict]:
    """One row per (load, shift, method): area, p_max, approach, length, width, patches (SI). Loads are vertical."""
    rows = []
    for load in loads:
        for dy in shifts:
            for m in methods:
                s = solve_contact(load, wheel, rail, dy=dy, method=m).summary()
                rows.append(
                    {
                        "vertical_load_N": load,
                        "dy_m": dy,
                        "method": m,
                        "area_m2": s["area_m2"],
                        "p_max_Pa": s["p_max_Pa"],
                        "approach_m": s["approach_m"],
                        "length_m": s["length_m"],
                        "width_m": s["width_m"],
                        "n_patches": s["n_patches"],
                    }
                )
    return rows


def methods_table(rows) -> str:
    """The rows as a Markdown table (mm, MPa, µm, kN)."""
    out = [
        "| load [kN] | Δy [mm] | method | area [mm²] | p_max [MPa] | approach [µm] | L × W [mm] | patches |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        out.append(
            f"| {r['vertical_load_N'] / 1e3:.2f} | {r['dy_m'] * 1e3:g} | {r['method']} | {r['area_m2'] * 1e6:.1f} | "
            f"{r['p_max_Pa'] / 1e6:.0f} | {r['approach_m'] * 1e6:.2f} | {r['length_m'] * 1e3:.2f} × "
            f"{r['width_m'] * 1e3:.2f} | {r['n_patches']} |"
        )
    return "\n".join(out) + "\n"
