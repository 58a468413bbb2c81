"""Studies of a wet set: how its Fig. 8 shape holds over rail entry temperature and speed, and how the ECF
regularisations change μ and T against grid size."""

from __future__ import annotations

from wheelrail.calibration.features import WET_XI, wet_features
from wheelrail.lubrication import planning_curve
from wheelrail.simulation.curves import creep_curve
from wheelrail.simulation.setup import ContactSetup, ModelSetup

#: planning adhesion of wet rail used for Shinkansen design, μ = 13.6/(v + 85) with v in km/h (a design curve for
#: braking, not a measurement of one wheel): :func:`wheelrail.lubrication.planning_curve`
planning_adhesion = planning_curve


def wet_robustness(params="wet", temperatures=(20.0, 25.0, 30.0, 35.0), speeds_kmh=(200.0, 300.0, 400.0)):
    """The Fig. 8 features (A, B, C, μ at 30 %) of a wet set's steady curve on the paper's contact, for several
    rail entry temperatures (at 300 km/h) and speeds (at 25 °C).

    Returns
    -------
    list of dict
        ``{"case", "speed_kmh", "temperature_C", "A", "B", "C", "D"}`` with each feature (ξ, μ) or None.
    """
    contact = ContactSetup().solve()
    rows = []
    cases = [(300.0, T) for T in temperatures] + [(v, 25.0) for v in speeds_kmh if v != 300.0]
    for v, T in cases:
        f = _features(params, v, contact, T)
        f.pop("T_max_C")
        rows.append({"speed_kmh": v, "temperature_C": T, **f})
    return rows


def _cell(pt) -> str:
    """A feature (ξ, μ) as Markdown text: μ at ξ [%], or a dash where the curve has none."""
    return "–" if pt is None else f"{pt[1]:.4f} at {pt[0] * 100:.1f} %"


def _table(head: str, rows, row) -> str:
    """A Markdown table: the header cells ``head`` (joined by |), then ``row(r)`` for each row."""
    n = head.count("|") + 1
    return "\n".join([f"| {head} |", "|" + "---|" * n, *(f"| {row(r)} |" for r in rows)])


def _features(params, speed_kmh, contact, entry_temperature=25.0) -> dict:
    """A wet set's Fig. 8 features (A, B, C, D) and its largest T_max on a contact."""
    ds = creep_curve(ModelSetup("ecf", params), WET_XI, speed_kmh / 3.6, contact, entry_temperature=entry_temperature)
    return {**wet_features(ds.creepage.values, ds.mu.values), "T_max_C": float(ds.T_max.max())}


def robustness_markdown(rows) -> str:
    """The rows of :func:`wet_robustness` as a Markdown table (ξ in %, μ), with the planning adhesion."""
    head = "speed [km/h] | rail entry [°C] | first peak A | dip B | second peak C | μ at 30 % | planning 13.6/(v+85)"
    return _table(head, rows, lambda r: (
        f"{r['speed_kmh']:.0f} | {r['temperature_C']:.0f} | {_cell(r['A'])} | {_cell(r['B'])} | {_cell(r['C'])} | "
        f"{r['D'][1]:.4f} | {float(planning_adhesion(r['speed_kmh'])):.4f}"))  # fmt: skip


def wet_set_curves(sets=("wet", "wet-film"), temperatures=(20.0, 25.0, 30.0, 35.0), speeds_kmh=(200.0, 300.0, 400.0)):
    """Steady curves of each set on the paper's contact at 300 km/h for each entry temperature and at 25 °C for
    each speed: a list of ``{"set", "speed_kmh", "temperature_C", "creepage", "mu"}`` (ξ, μ arrays [-])."""
    contact = ContactSetup().solve()
    cases = [(300.0, T) for T in temperatures] + [(v, 25.0) for v in speeds_kmh if v != 300.0]
    out = []
    for name in sets:
        for v, T in cases:
            ds = creep_curve(ModelSetup("ecf", name), WET_XI, v / 3.6, contact, entry_temperature=T)
            out.append({"set": name, "speed_kmh": v, "temperature_C": T, "creepage": ds.creepage.values,
                        "mu": ds.mu.values})  # fmt: skip
    return out


#: speeds [km/h] and water temperatures [°C] of :func:`wet_peaks`
PEAK_SPEEDS = (30.0, 50.0, 75.0, 100.0, 150.0, 200.0, 250.0, 300.0, 350.0)
PEAK_TEMPERATURES = (5.0, 15.0, 25.0, 40.0)


def wet_peaks(sets=("wet-mixed", "wet", "wet-film"), speeds_kmh=PEAK_SPEEDS, temperatures=PEAK_TEMPERATURES):
    """The wet peak (largest μ of the steady curve up to 30 % creepage) of each set on the paper's contact over the
    speed, for each water (= entry) temperature of the first set and at 25 °C for the others: a list of
    ``{"set", "speed_kmh", "temperature_C", "peak"}``."""
    contact = ContactSetup().solve()
    out = []
    for i, name in enumerate(sets):
        for T in temperatures if i == 0 else (25.0,):
            for v in speeds_kmh:
                ds = creep_curve(ModelSetup("ecf", name), WET_XI, v / 3.6, contact, entry_temperature=T)
                out.append({"set": name, "speed_kmh": v, "temperature_C": T, "peak": float(ds.mu.max())})
    return out


def contact_features(sets=("wet", "wet-film"), methods=("kp", "exact"), speed_kmh=300.0):
    """The Fig. 8 features of each set's steady curve on the paper's profiles with each normal-contact method
    (25 °C): a list of ``{"set", "method", "A", "B", "C", "D", "T_max_C"}``."""
    rows = []
    for method in methods:
        contact = ContactSetup(method=method).solve()
        for name in sets:
            rows.append({"set": name, "method": method, **_features(name, speed_kmh, contact)})
    return rows


def contact_markdown(rows) -> str:
    """The rows of :func:`contact_features` as a Markdown table."""
    head = "set | normal contact | first peak A | dip B | second peak C | μ at 30 % | largest T_max [°C]"
    return _table(head, rows, lambda r: (
        f"{r['set']} | {r['method']} | {_cell(r['A'])} | {_cell(r['B'])} | {_cell(r['C'])} | {r['D'][1]:.4f} | "
        f"{r['T_max_C']:.0f}"))  # fmt: skip


#: the regularisations compared by :func:`regularisation_study`: name -> ECF options (the layer temperature
#: follows the surface at once; lags it by 6 µs of rolling, the default; or follows it over 10 µm of plastic slip)
REGULARISATIONS = {
    "none": {"thermal_lag_time": 0.0},
    "thermal lag 6 µs": {"thermal_lag_time": 6e-6},
    "slip memory 10 µm": {"thermal_lag_time": 0.0, "slip_memory_length": 1e-5},
}
#: grids of the study (cells along x × strips), each halving the cell of the one before
STUDY_GRIDS = ((50, 12), (100, 25), (200, 50))


def regularisation_study(params="wet", creepages=(0.006, 0.02, 0.04, 0.3), grids=STUDY_GRIDS, speed_kmh=300.0):
    """μ and T_max of a wet set's steady passage on the paper's contact for each regularisation in
    :data:`REGULARISATIONS`, creepage and grid.

    Returns
    -------
    list of dict
        ``{"regularisation", "creepage", "grid", "mu", "T_max_C", "n_unconverged"}``.
    """
    contact = ContactSetup().solve()
    rows = []
    for name, extra in REGULARISATIONS.items():
        for nx, ny in grids:
            ds = creep_curve(ModelSetup("ecf", params, extra, nx, ny), list(creepages), speed_kmh / 3.6, contact)
            for i, xi in enumerate(creepages):
                rows.append(
                    {
                        "regularisation": name,
                        "creepage": float(xi),
                        "grid": (nx, ny),
                        "mu": float(ds.mu[i]),
                        "T_max_C": float(ds.T_max[i]),
                        "n_unconverged": int(ds.n_unconverged[i]),
                    }
                )
    return rows


def regularisation_markdown(rows) -> str:
    """The rows of :func:`regularisation_study` as a Markdown table: μ and T_max per grid, the change from the
    middle grid to the finest, and the cells whose temperature did not converge per grid."""
    grids = sorted({r["grid"] for r in rows})
    head = " | ".join(f"{nx}×{ny}" for nx, ny in grids)
    out = [
        f"| regularisation | ξ [%] | μ: {head} | Δμ last halving | T_max [°C]: {head} | ΔT last halving "
        "| unconverged cells |",
        "|---|---|" + "---|" * (2 * len(grids) + 3),
    ]
    keys = []
    for r in rows:
        if (r["regularisation"], r["creepage"]) not in keys:
            keys.append((r["regularisation"], r["creepage"]))
    for name, xi in keys:
        sel = sorted((r for r in rows if r["regularisation"] == name and r["creepage"] == xi), key=lambda r: r["grid"])
        mu = [r["mu"] for r in sel]
        T = [r["T_max_C"] for r in sel]
        dmu = (mu[-1] - mu[-2]) / mu[-2] * 100
        out.append(
            f"| {name} | {xi * 100:g} | " + " | ".join(f"{m:.4f}" for m in mu) + f" | {dmu:+.1f} % | "
            + " | ".join(f"{t:.1f}" for t in T) + f" | {T[-1] - T[-2]:+.1f} K | "
            + " / ".join(str(r["n_unconverged"]) for r in sel) + " |"
        )  # fmt: skip
    return "\n".join(out)
