"""Reproduce the reference paper: run every case, write Figures 7–15, Table 1 and a report that sets each number
the paper reports beside wheelrail's. Every number in the report's prose is computed from the results."""

from __future__ import annotations

import time as _time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import wheelrail.paper.compare as compare
from wheelrail._io import directory_lock, ensure_directory, to_json, write_atomic
from wheelrail.errors import InputError
from wheelrail.inputs import setup_from_fields
from wheelrail.paper._markdown import markdown_to_html
from wheelrail.paper.cases import MEMORY_PAIRS, PAPER_CASES, PAPER_VALUES, PROGRAMME_CASES, SPEED_CASES
from wheelrail.parameters import ParameterSet
from wheelrail.simulation.braking import BrakingSimulation, table_markdown

__all__ = ["run_paper", "report_markdown"]

FORMATS = ("png", "pdf")


def run_paper(out: str | Path, progress: Callable | None = None, cases: list[str] | None = None) -> dict:
    """Run the paper's cases and write figures, Table 1, ``report.md``, ``report.html`` and ``summary.json``.

    Parameters
    ----------
    out : str or Path
        Output directory (created). Each case's data are written as soon as it finishes (atomically), so an
        interrupted run keeps what it finished.
    progress : callable, optional
        ``progress(case_id, step, n_steps)``.
    cases : list of str, optional
        Subset of :data:`PAPER_CASES`.

    Returns
    -------
    dict
        Summary (per case: the run's summary).
    """
    unknown = [c for c in cases or [] if c not in PAPER_CASES]
    if unknown:
        raise InputError(f"unknown paper case(s) {', '.join(unknown)}; valid: {', '.join(PAPER_CASES)}")
    out = ensure_directory(out)
    with directory_lock(out, "paper run"):
        return _run_paper(out, progress, cases)


def _run_paper(out: Path, progress, cases):
    from wheelrail.plotting import braking as fig

    for stale in ("summary.json", "report.md", "report.html", "table1.md"):  # an earlier run's completion marks
        (out / stale).unlink(missing_ok=True)
    ensure_directory(out / "data")
    figs = ensure_directory(out / "figures")
    t0 = _time.perf_counter()
    chosen = cases or list(PAPER_CASES)
    results = {}
    for cid in chosen:
        desc, fields = PAPER_CASES[cid]
        sc, ct, md = setup_from_fields({**fields, "name": f"{cid}: {desc}"})
        cb = (lambda i, n, cid=cid: progress(cid, i, n)) if progress else None
        res = BrakingSimulation(sc, ct, md).run(progress=cb)
        res.save(out / "data", stem=cid)
        results[cid] = res
    if "fig8" in results:
        results["fig8"].save_figures(figs, FORMATS)
    if "fig11" in results:
        curves = [results["fig11"]] + ([results["fig8"]] if "fig8" in results else [])
        labels = ["pressure only (wet-isothermal)"] + (["pressure and temperature (wet)"] if "fig8" in results else [])
        fig.save(
            fig.fig_curves(curves, labels, "Fig. 11: without the temperature effect"), figs, "fig11_isothermal", FORMATS
        )
    speed_runs = [(k, v) for k, v in SPEED_CASES if k in results]
    if len(speed_runs) > 1:
        f = fig.fig_curves(
            [results[k] for k, _ in speed_runs], [f"{v} km/h" for _, v in speed_runs], "Fig. 12: initial braking speed"
        )
        fig.save(f, figs, "fig12_speeds", FORMATS)
    for k, n in PROGRAMME_CASES:
        if k in results:
            fig.save(fig.fig_adhesion(results[k], f"Fig. {n}"), figs, f"fig{n}_programme", FORMATS)
    labels = ["no thermal memory (default)", "wheel thermal memory"]
    for base, variant, title, stem in (
        (
            "fig15",
            "fig15_memory",
            "Fig. 15 programme (cap 2 %) with and without the wheel's memory",
            "fig15_memory_comparison",
        ),
        ("fig8", "fig8_memory", "Loading/unloading with and without the wheel's memory", "memory_comparison"),
    ):
        if base in results and variant in results:
            f = fig.fig_curves([results[base], results[variant]], labels, title)
            fig.save(f, figs, stem, FORMATS)
    from wheelrail.provenance import markdown_note, record

    rec = record(title="wheelrail: reproduction of the reference paper")
    if "fig8" in results:
        note = f"\n<!-- wheelrail {rec['version']}, {rec['created_utc']}: {rec['command']} -->\n"
        write_atomic(out / "table1.md", table_markdown(results["fig8"].point_table()) + note)
        write_atomic(out / "table1.csv", (out / "data" / "fig8_table1.csv").read_text())
    runtime = _time.perf_counter() - t0
    summary = {"runtime_s": runtime, "cases": {k: r.summary() for k, r in results.items()}, "provenance": rec}
    md = report_markdown(results, runtime) + "\n" + markdown_note(rec)
    write_atomic(out / "report.md", md)
    write_atomic(out / "report.html", markdown_to_html(md, "wheelrail: reproduction of the reference paper"))
    write_atomic(out / "summary.json", to_json(summary, indent=2))  # last: marks the run complete
    return summary


def _fmt(v, q):
    if v is None:
        return "—"
    return f"{v:.4f}" if q == "mu" else f"{v:.1f}" if q in ("T_max_C", "tau_max_MPa") else f"{v:.2f}"


def explanations(r: Any) -> dict:
    """Why wheelrail's numbers differ from the paper's, for the Fig. 8 run ``r``; every number is computed."""
    grid = r.contact.solve().main.grid(r.model.nx, r.model.ny)
    c = r.meta["contact"]
    tab = {row["point"]: row for row in r.point_table()}
    out = {}
    bB, bC = compare.point_bound(r, grid, "B"), compare.point_bound(r, grid, "C")
    if bB is not None:
        lowB = compare.paper_point_lower_bound(r, grid, "B")
        slideB = compare.paper_point_lower_bound(r, grid, "B", sliding=True)
        out[("B", "T_max_C")] = (
            f"The paper's {PAPER_VALUES['B']['T_max_C']} °C at B is not what the stated heat model gives on this "
            f"patch: turning all of B's frictional power into heat spread as μ p (full sliding) heats it to "
            f"{bB:.1f} °C with wheelrail's μ and creepage at B and to {slideB:.1f} °C with the paper's "
            f"(μ {PAPER_VALUES['B']['mu']} at {PAPER_VALUES['B']['creepage_pct']} %); no distribution of the "
            f"paper's power can stay below {lowB:.1f} °C (docs/model.md §6.3, Eq. 6.6). Reaching the paper's value "
            "would need that power concentrated on a small part of the patch or a smaller, hotter patch."
        )
    if bC is not None:
        low = compare.paper_point_lower_bound(r, grid, "C")
        out[("C", "T_max_C")] = (
            f"The paper gives {PAPER_VALUES['C']['T_max_C']} °C at C, lower than its own B "
            f"({PAPER_VALUES['B']['T_max_C']} °C) at twice B's creepage. The paper's own frictional power at C "
            f"(μ {PAPER_VALUES['C']['mu']} at {PAPER_VALUES['C']['creepage_pct']} %), however it is distributed over "
            f"this patch, heats it to at least {low:.1f} °C under the stated heat model (docs/model.md Eq. 6.6), and "
            f"full sliding with wheelrail's μ and creepage at C to {bC:.1f} °C; the paper's value cannot come from "
            "that model on this patch. wheelrail reports what its heat model gives."
        )
    out[("D", "T_max_C")] = (
        f"The KP patch on S1002/UIC60 is large ({c['area_m2'] * 1e6:.0f} mm², p_max {c['p_max_Pa'] / 1e6:.0f} MPa), "
        "so the heat flux density at a given μ is low; the paper's profiles and 3BL constants are not known."
    )
    if "C" in tab and "E" in tab:
        out[("E", "T_max_C")] = (
            f"Without wheel thermal memory the unloading branch retraces the loading one: T_max(E) = "
            f"{tab['E']['T_max_C']:.1f} °C beside T_max(C) = {tab['C']['T_max_C']:.1f} °C."
        )
    note = f"The set is calibrated on μ only; τ_max follows from the KP pressure (p_max {c['p_max_Pa'] / 1e6:.0f} MPa)."
    for p in ("B", "C", "D"):
        out[(p, "tau_max_MPa")] = note
    return out


#: the wet sets that reach the Fig. 8 features, with the model that runs each and the figures it makes here
WET_SETS = (
    ("wet", "ecf", "Figs. 8-10, 12-15 and Table 1"),
    ("wet-isothermal", "ecf", "Fig. 11"),
    ("wet-film", "ecf", "none (`--params wet-film`)"),
    ("wet-mixed", "mixed", "none (`--model mixed`)"),
)


def _sets_section() -> list[str]:
    """Which set makes which figure, and the steady Fig. 8 features each wet set reaches on the paper's case."""
    from wheelrail.calibration.features import WET_XI, wet_features
    from wheelrail.simulation.curves import creep_curve
    from wheelrail.simulation.setup import ContactSetup, ModelSetup

    def cell(pt):
        return "–" if pt is None else f"{pt[1]:.4f} at {pt[0] * 100:.1f} %"

    contact = ContactSetup().solve()
    L = [
        "## Which set makes which figure",
        "",
        "The paper's Fig. 8 features (A 0.04 at 0.6 %, B 0.035 near 2 %, C 0.07 near 4 %, 0.03 at 30 %) on the "
        "steady curve at 300 km/h and 25 °C, as each wet set reaches them, and the figures of this report each makes:",
        "",
        "| set | model | first peak A | dip B | second peak C | μ at 30 % | figures here |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, model, figs in WET_SETS:
        ds = creep_curve(ModelSetup(model, name), WET_XI, 300 / 3.6, contact)
        f = wet_features(ds.creepage.values, ds.mu.values)
        L.append(
            f"| `{name}` | {model} | {cell(f['A'])} | {cell(f['B'])} | {cell(f['C'])} | {f['D'][1]:.4f} | {figs} |"
        )
    L += [
        "",
        "`wet` is the paper's stated mechanism (a strength that changes with temperature); `wet-film` removes its "
        "film by frictional work, `wet-mixed` is mixed lubrication by water (docs/model.md §5.4-5.5). "
        "`wet-isothermal` has no temperature dependence by design (Fig. 11) and does not reach the features.",
        "",
    ]
    return L


def report_markdown(results: Any, runtime: float) -> str:
    """The paper's report as Markdown.

    Parameters
    ----------
    results : dict
        Case id -> BrakingResult.
    runtime : float
        The runs' wall time. [s]

    Returns
    -------
    str
    """
    L = ["# wheelrail: reproduction of the reference paper", ""]
    wet = ParameterSet("wet")
    L.append(
        "300 km/h emergency braking on a wet rail, 14 t axle load, 25 °C, 0.75 m/s², Δy = 0, KP normal "
        "contact on S1002/UIC60, ECF tangential model with flash temperature. Parameter set `wet` is a "
        "calibration to the paper's Fig. 8 features (the paper's constants are not available). "
        f"All {len(results)} runs took {runtime:.1f} s."
    )
    L.append("")
    L += _sets_section()
    if "fig8" in results:
        L += _fig8_section(results["fig8"], wet)
    if "fig11" in results:
        falls = compare.loading_falls(results["fig11"])
        L += [
            "## Fig. 11 — pressure only",
            "",
            f"Without the temperature dependence the loading curve {'has a' if falls else 'has no'} "
            "negative-slope segment (the paper: none, μ rises continuously).",
            "",
            "![Fig. 11](figures/fig11_isothermal.png)",
            "",
        ]
    runs = [(k, v) for k, v in SPEED_CASES if k in results]
    if len(runs) > 1:
        L += ["## Fig. 12 — initial braking speed", "", "| speed | A μ | C μ | E μ |", "|---|---|---|---|"]
        for k, v in runs:
            tab = {row["point"]: row for row in results[k].point_table()}
            L.append(f"| {v} km/h | " + " | ".join(_fmt(tab[p]["mu"], "mu") if p in tab else "—" for p in "ACE") + " |")
        L += [
            "",
            "The paper: the peaks fall as the speed rises, the first peak less than the second and third.",
            "",
            "![Fig. 12](figures/fig12_speeds.png)",
            "",
        ]
    for k, n in PROGRAMME_CASES:
        if k in results:
            L += [
                f"## Fig. {n} — {PAPER_CASES[k][0]}",
                "",
                "The paper's Eq. 23 was lost; wheelrail uses a documented stand-in (half-cosine rise in 3 s, hold, "
                "half-cosine fall in 3 s; capped programmes dwell at the cap).",
                "",
                table_markdown(results[k].point_table()).rstrip(),
                "",
                f"![Fig. {n}](figures/fig{n}_programme.png)",
                "",
            ]
    L += _exact_section(results)
    L += _dwell_section(results)
    L += _memory_section(results)
    L += [
        "## Provenance",
        "",
        f"* Parameter set `wet`: {wet.provenance['status']}, `{wet.provenance.get('calibration_script', '')}`.",
        "* Profiles: S1002 and UIC60 of the Manchester Contact Benchmark via eve70a/CONTACT (Apache-2.0).",
        "* Data of every run: `data/<case>.nc` (netCDF, units in attributes), `data/<case>_timeseries.csv`, "
        "`data/<case>_summary.json`.",
        "",
    ]
    return "\n".join(L)


def _fig8_section(r, wet) -> list[str]:
    L = ["## Table 1 — typical parameters of the points A–E", "", table_markdown(r.point_table()).rstrip(), ""]
    miss = r.points.get("missing", {})
    if miss:
        L += ["Missing points: " + "; ".join(f"{k}: {v}" for k, v in miss.items()), ""]
    why = explanations(r)
    L += [
        "## The paper's numbers beside wheelrail's (Fig. 8 case)",
        "",
        "| point | quantity | paper | wheelrail | difference | why it differs |",
        "|---|---|---|---|---|---|",
    ]
    for row in compare.compare_rows(r):
        q = row["quantity"]
        diff = "—" if row["difference"] is None else _fmt(row["difference"], q)
        L.append(
            f"| {row['point']} | {q} | {_fmt(row['paper'], q)} | {_fmt(row['wheelrail'], q)} | {diff} | "
            f"{why.get((row['point'], q), '')} |"
        )
    s = r.series
    pa, pb = r.points.get("A"), r.points.get("B")
    dip = f"{s['mu'][pa]:.4f} → {s['mu'][pb]:.4f}" if pa is not None and pb is not None else "absent"
    t_tr = wet.coefficients.get("T_transition")
    tb = f"{s['T_max'][pb]:.1f} °C" if pb is not None else "—"
    L += [
        "",
        "Stable/unstable phases (the paper's definition: stable while the adhesion rises in time): "
        + ", ".join(f"{g['from']}→{g['to']} {'stable' if g['stable'] else 'unstable'}" for g in r.segments),
        "",
        "![Fig. 8](figures/fig08_adhesion.png)",
        "",
        "![Fig. 9](figures/fig09_stress_maps.png)",
        "",
        "![Fig. 10](figures/fig10_temperature_maps.png)",
        "",
        "![Fig. 7](figures/fig07_speed.png)",
        "",
        "## Where wheelrail and the paper differ, and why",
        "",
        f"* **μ at ξ = 0.** The paper says μ does not return to 0 when the creepage returns to 0. A surface point "
        f"crosses the patch in {compare.transit_time(r) * 1e3:.2f} ms, so no bristle remembers a creepage from "
        f"earlier steps; wheelrail gives μ = {s['mu'][-1]:.4f} at the end of the run. wheelrail does not invent a "
        "memory to hide this.",
        "* **Temperatures at B and C** cannot follow from the paper's own heat model (see the table); "
        "wheelrail reports what the stated model gives.",
        f"* **The dip AB** is {dip} (the paper: 0.04 → 0.035): a compromise of the calibration between the "
        "positions and heights of A, B and C.",
        f"* **The wet-to-dry transition** of the `wet` set lies at {t_tr:g} °C, well below boiling, because the "
        f"stated heat model warms the contact only to {tb} at B.",
        "",
    ]
    return L


def _exact_section(results) -> list[str]:
    if not ("fig8" in results and "fig8_exact" in results):
        return []
    kp, ex = results["fig8"], results["fig8_exact"]
    ck, ce = kp.meta["contact"], ex.meta["contact"]
    tk = {r["point"]: r for r in kp.point_table()}
    te = {r["point"]: r for r in ex.point_table()}
    L = [
        "## The paper's case on the exact normal pressure",
        "",
        f"KP (ε = 0.55, the paper's method) gives a patch of {ck['area_m2'] * 1e6:.0f} mm² with p_max "
        f"{ck['p_max_Pa'] / 1e6:.0f} MPa; the exact half-space solution on the same profiles and load gives "
        f"{ce['area_m2'] * 1e6:.0f} mm² and {ce['p_max_Pa'] / 1e6:.0f} MPa (docs/normal-contact.md). The same `wet` "
        "set (calibrated on the KP patch) then gives:",
        "",
        "| point | μ KP | μ exact | τ_max KP [MPa] | τ_max exact [MPa] | T_max KP [°C] | T_max exact [°C] |",
        "|---|---|---|---|---|---|---|",
    ]
    for p in "ABCDE":
        a, b = tk.get(p), te.get(p)

        def v(r, q, fmt):
            return "—" if r is None or r[q] is None else format(r[q], fmt)

        L.append(
            f"| {p} | {v(a, 'mu', '.4f')} | {v(b, 'mu', '.4f')} | {v(a, 'tau_max_MPa', '.1f')} | "
            f"{v(b, 'tau_max_MPa', '.1f')} | {v(a, 'T_max_C', '.1f')} | {v(b, 'T_max_C', '.1f')} |"
        )
    miss = ex.points.get("missing", {})
    L += [
        "",
        "The higher, more concentrated pressure raises τ_max and the flash temperature; because the layer's strength "
        "is proportional to p and softens with T, the curve shape the wet set was fitted to moves"
        + (f" (missing on the exact pressure: {', '.join(miss)})" if miss else "")
        + ". A set meant for the exact pressure needs a calibration of its own on that pressure.",
        "",
    ]
    return L


def _dwell_section(results) -> list[str]:
    pairs = [(k, m) for k, m in MEMORY_PAIRS[1:] if k in results and m in results]
    if not pairs:
        return []
    L = [
        "## Dwelling at the cap (Figs. 14–15) and the wheel's thermal memory",
        "",
        "The paper: in Fig. 14 μ first falls and then rises while the creepage dwells at 15 %; in Fig. 15 μ rises "
        "from C to D while the creepage dwells at 2 %. A change of μ at constant creepage needs a slow state; "
        "wheelrail's optional one is the wheel's tread temperature:",
        "",
        "| case | memory | μ at the start of the dwell | μ at D (end of the dwell) | change | tread T at D [°C] |",
        "|---|---|---|---|---|---|",
    ]
    for k, m in pairs:
        for lab, r in (("off", results[k]), ("on", results[m])):
            a, d, t = compare.dwell_values(r)
            L.append(f"| {k} | {lab} | {a:.4f} | {d:.4f} | {d - a:+.4f} | {t:.1f} |")
    L.append("")
    if "fig15" in results and "fig15_memory" in results:
        a0, d0, _ = compare.dwell_values(results["fig15"])
        a1, d1, _ = compare.dwell_values(results["fig15_memory"])
        verdict = (
            "rises during the dwell only with the memory, as in the paper's Fig. 15"
            if d1 - a1 > abs(d0 - a0)
            else "does not rise more with the memory than without it"
        )
        L += [
            f"At the 2 % cap μ changes by {d0 - a0:+.4f} without and by {d1 - a1:+.4f} with the memory: it {verdict}.",
            "",
            "![Fig. 15 with memory](figures/fig15_memory_comparison.png)",
            "",
        ]
    return L


def _memory_section(results) -> list[str]:
    if not ("fig8" in results and "fig8_memory" in results):
        return []
    a, b = results["fig8"], results["fig8_memory"]
    ta = {r["point"]: r for r in a.point_table()}
    tb = {r["point"]: r for r in b.point_table()}
    L = [
        "## Wheel thermal memory: the default",
        "",
        "| run | E μ | E T_max [°C] | tread temperature at the end [°C] |",
        "|---|---|---|---|",
    ]
    for lab, r, t in (("no memory (default)", a, ta), ("wheel memory", b, tb)):
        e = t.get("E")
        L.append(
            f"| {lab} | {_fmt(e['mu'] if e else None, 'mu')} | {_fmt(e['T_max_C'] if e else None, 'T_max_C')}"
            f" | {float(r.series['T_tread'][-1]):.1f} |"
        )
    ea, eb = ta.get("E"), tb.get("E")
    ref = PAPER_VALUES["E"]["mu"]
    closer = ""
    if ea and eb:
        which = "no memory" if abs(ea["mu"] - ref) <= abs(eb["mu"] - ref) else "the wheel memory"
        closer = f" E with {which} is closer to the paper's {ref}."
    L += [
        "",
        f"The paper's unloading peak E ({ref}) lies close to its C ({PAPER_VALUES['C']['mu']}): the unloading "
        "branch nearly retraces the loading one. With the wheel's memory the tread enters hotter on unloading."
        + closer,
        "The default is **no memory**: it needs no assumption about how the tread cools; the option is there for "
        "repeated-braking studies.",
        "",
        "![memory](figures/memory_comparison.png)",
        "",
    ]
    return L
