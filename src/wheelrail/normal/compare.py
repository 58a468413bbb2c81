"""The normal-contact methods side by side on a profile pair (the table of docs/normal-contact.md)."""

from __future__ import annotations

from wheelrail.normal.contact import solve_contact

__all__ = ["compare_methods", "methods_table", "benchmark_rows", "benchmark_table"]


def compare_methods(
    loads=(1e4, 68670.0), shifts=(0.0, 0.5e-3, 5e-3), methods=("kp", "kpec", "exact"), wheel="S1002", rail="UIC60"
) -> list[dict]:
    """The normal-contact methods side by side.

    Parameters
    ----------
    loads : sequence of float
        Vertical wheel loads. [N]
    shifts : sequence of float
        Lateral wheelset shifts. [m]
    methods : sequence of str
        Names of :data:`wheelrail.normal.NORMAL_METHODS`.
    wheel, rail : str
        Profiles.

    Returns
    -------
    list of dict
        One row per (load, shift, method): area, p_max, approach, length, width, patches (SI).
    """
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
    """:func:`compare_methods`' rows as a Markdown table (mm, MPa, µm, kN).

    Parameters
    ----------
    rows : list of dict

    Returns
    -------
    str
    """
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


def benchmark_rows(reference: list[dict], element_size: float = 2e-4, method: str = "exact") -> list[dict]:
    """wheelrail's exact solution beside a reference solver's, position by position (the Manchester benchmark
    A-2.2 as CONTACT solves it; the test suite passes CONTACT's rows, ``tests/data/contact/mbench_a22_right_ref.csv``).

    Each reference row gives ``y_mm``, ``roll_rad``, ``yaw_rad``, ``fn_N``, ``approach_mm``, ``area_mm2``,
    ``pmax_MPa``. wheelrail solves the built-in S1002/UIC60 (the benchmark's files) at the same lateral shift, roll
    and yaw, for the reference's normal force (its friction changes the vertical balance, which a normal problem
    without tangential forces does not have). Returns one dict per row with both solutions (SI) and wheelrail's
    region.

    Parameters
    ----------
    reference : list of dict
        The reference solver's rows.
    element_size : float
        Of wheelrail's exact method. [m]
    method : str
        wheelrail's method to set beside the reference (``"kpec"`` beside CONTACT's KPEC, which neglects the yaw and
        says so).

    Returns
    -------
    list of dict
    """
    import warnings

    rows = []
    for r in reference:
        with warnings.catch_warnings(record=True):
            warnings.simplefilter("always")
            extra = {"element_size": element_size} if method == "exact" else {}
            nc = solve_contact(float(r["fn_N"]), dy=float(r["y_mm"]) * 1e-3, roll=float(r["roll_rad"]), method=method,
                               load_direction="normal", yaw=float(r["yaw_rad"]), **extra)  # fmt: skip
        rows.append({
            "y_mm": float(r["y_mm"]), "yaw_mrad": float(r["yaw_rad"]) * 1e3, "fn_N": float(r["fn_N"]),
            "ref": (float(r["approach_mm"]) * 1e-3, float(r["area_mm2"]) * 1e-6, float(r["pmax_MPa"]) * 1e6),
            "wheelrail": (nc.approach, nc.area, nc.p_max), "patches": len(nc.patches), "region": nc.geometry.region,
        })  # fmt: skip
    return rows


def benchmark_table(rows) -> str:
    """:func:`benchmark_rows` as a Markdown table: CONTACT's values and wheelrail's differences in %.

    Parameters
    ----------
    rows : list of dict

    Returns
    -------
    str
    """
    out = [
        "| Δy [mm] | yaw [mrad] | Fn [kN] | approach [µm] | Δ | area [mm²] | Δ | p_max [MPa] | Δ | patches | region |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        (ra, rA, rp), (wa, wA, wp) = r["ref"], r["wheelrail"]
        out.append(
            f"| {r['y_mm']:g} | {r['yaw_mrad']:.1f} | {r['fn_N'] / 1e3:.2f} | {ra * 1e6:.2f} | {wa / ra - 1:+.1%} | "
            f"{rA * 1e6:.2f} | {wA / rA - 1:+.1%} | {rp / 1e6:.0f} | {wp / rp - 1:+.1%} | {r['patches']} | "
            f"{r['region']} |"
        )
    return "\n".join(out) + "\n"
