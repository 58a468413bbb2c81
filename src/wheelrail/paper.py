"""Reproduce the reference paper: every case, Figures 7–15, Table 1 and a report that sets each number the
paper reports beside wheelrail's, with the difference and, where the paper's number cannot follow from its own
model, why (spec ecf §13.3)."""

from __future__ import annotations

import html
import json
import time as _time

import numpy as np

from wheelrail._io import ensure_directory, write_atomic
from wheelrail.braking import BrakingScenario, BrakingSimulation
from wheelrail.braking.simulation import table_markdown
from wheelrail.errors import InputError

__all__ = ["PAPER_CASES", "PAPER_VALUES", "run_paper"]

#: case id -> (description, BrakingScenario.paper keyword arguments)
PAPER_CASES = {
    "fig8": ("300 km/h, trigonometric programme to 30 %, wet (Figs. 7-10, Table 1)", dict(speed_kmh=300)),
    "fig11": ("300 km/h, pressure-only law (Fig. 11)", dict(speed_kmh=300, params="wet-isothermal")),
    "fig12_200": ("200 km/h (Fig. 12)", dict(speed_kmh=200)),
    "fig12_400": ("400 km/h (Fig. 12)", dict(speed_kmh=400)),
    "fig13": ("Eq. 23 stand-in programme to 30 % (Fig. 13)", dict(speed_kmh=300, programme="eq23")),
    "fig14": ("Eq. 23 stand-in, capped at 15 % (Fig. 14)", dict(speed_kmh=300, programme="eq23", limit=0.15)),
    "fig15": ("Eq. 23 stand-in, capped at 2 % (Fig. 15)", dict(speed_kmh=300, programme="eq23", limit=0.02)),
    "fig8_memory": (
        "as fig8 with the wheel's thermal memory (option, spec §10.6)",
        dict(speed_kmh=300, thermal_memory=True),
    ),
    "fig14_memory": (
        "as fig14 with the wheel's thermal memory",
        dict(speed_kmh=300, programme="eq23", limit=0.15, thermal_memory=True),
    ),
    "fig15_memory": (
        "as fig15 with the wheel's thermal memory",
        dict(speed_kmh=300, programme="eq23", limit=0.02, thermal_memory=True),
    ),
}

#: the paper's reported numbers (§3.1 text and Table 1): point -> quantity -> value
PAPER_VALUES = {
    "A": {"mu": 0.04, "creepage_pct": 0.6, "T_max_C": 26.02},
    "B": {"mu": 0.035, "creepage_pct": 2.0, "T_max_C": 104.3, "tau_max_MPa": 42.7},
    "C": {"mu": 0.07, "creepage_pct": 4.0, "T_max_C": 28.1, "tau_max_MPa": 98.2},
    "D": {"mu": 0.03, "creepage_pct": 30.0, "T_max_C": 227.6, "tau_max_MPa": 45.4},
    "E": {"mu": 0.068, "T_max_C": 119.0},
}

EXPLANATIONS = {
    ("A", "T_max_C"): "Close: A lies in the partly elastic range, little heat.",
    ("B", "T_max_C"): "The paper's 104.3 °C at ξ ≈ 2 % cannot come out of its own heat model: even full sliding with "
    "μ = 0.035 heats the contact only to ~51 °C at 2 % and 300 km/h (spec §13.3); wheelrail's "
    "value follows the stated model.",
    ("C", "T_max_C"): "28.1 °C at the second peak (ξ ≈ 4 %, 300 km/h) is impossible in the stated model: the "
    "full-sliding bound is ~129 °C; 128.1 °C would fit, so 28.1 is probably a typo (the text "
    "repeats it).",
    ("D", "T_max_C"): "Lower than the paper at the same μ: the KP patch on S1002/UIC60 is large (181 mm², p_max "
    "554 MPa, half the Hertz pressure of the spec's 0.43 m / 0.30 m check case), so the heat flux density is "
    "lower; the paper's profiles and 3BL constants are not known.",
    ("E", "T_max_C"): "Without wheel thermal memory E retraces the loading branch near C, so T_max(E) ≈ T_max(C) "
    "here; the paper's 119 °C is close to its C too if 28.1 °C means 128.1 °C — consistent with no memory (with "
    "the memory the surfaces would enter hotter).",
    ("B", "tau_max_MPa"): "The set is calibrated on μ only; τ_max follows from the KP pressure (p_max 554 MPa).",
    ("C", "tau_max_MPa"): "As B.",
    ("D", "tau_max_MPa"): "As B.",
}


def _compare_rows(result):
    table = {r["point"]: r for r in result.point_table()}
    rows = []
    for name, vals in PAPER_VALUES.items():
        ours = table.get(name)
        for q, ref in vals.items():
            if ours is None:
                got = None
            elif q == "creepage_pct":
                got = ours["creepage"] * 100
            else:
                got = ours[q]
            diff = None if got is None else got - ref
            rows.append(
                {
                    "point": name,
                    "quantity": q,
                    "paper": ref,
                    "wheelrail": got,
                    "difference": diff,
                    "explanation": EXPLANATIONS.get((name, q), ""),
                }
            )
    return rows


def run_paper(out, progress=None, cases=None) -> dict:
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
        Summary (per case: summary dict and file paths).
    """
    from wheelrail.plotting import braking as fig

    out = ensure_directory(out)
    ensure_directory(out / "data")
    ensure_directory(out / "figures")
    t0 = _time.perf_counter()
    chosen = cases or list(PAPER_CASES)
    unknown = [c for c in chosen if c not in PAPER_CASES]
    if unknown:
        raise InputError(f"unknown paper case(s) {', '.join(unknown)}; valid: {', '.join(PAPER_CASES)}")
    results = {}
    for cid in chosen:
        desc, kw = PAPER_CASES[cid]
        sc = BrakingScenario.paper(name=f"{cid}: {desc}", **kw)
        cb = (lambda i, n, cid=cid: progress(cid, i, n)) if progress else None
        res = BrakingSimulation(sc).run(progress=cb)
        res.save(out / "data", stem=cid)
        results[cid] = res
    figs = out / "figures"
    paths = {}
    if "fig8" in results:
        r = results["fig8"]
        paths["fig7"] = fig.save(fig.fig_speed(r, "Fig. 7"), figs, "fig07_speed")
        paths["fig8"] = fig.save(fig.fig_adhesion(r, "Fig. 8"), figs, "fig08_adhesion")
        paths["fig9"] = fig.save(fig.fig_maps(r, "tau_map", "Fig. 9"), figs, "fig09_stress_maps")
        paths["fig10"] = fig.save(fig.fig_maps(r, "T_map", "Fig. 10"), figs, "fig10_temperature_maps")
    if "fig11" in results:
        r = results["fig11"]
        curves = [r] + ([results["fig8"]] if "fig8" in results else [])
        labels = ["pressure only (wet-isothermal)"] + (["pressure and temperature (wet)"] if "fig8" in results else [])
        paths["fig11"] = fig.save(
            fig.fig_curves(curves, labels, "Fig. 11: without the temperature effect"), figs, "fig11_isothermal"
        )
    speed_runs = [(k, v) for k, v in (("fig12_200", 200), ("fig8", 300), ("fig12_400", 400)) if k in results]
    if len(speed_runs) > 1:
        paths["fig12"] = fig.save(
            fig.fig_curves(
                [results[k] for k, _ in speed_runs],
                [f"{v} km/h" for _, v in speed_runs],
                "Fig. 12: initial braking speed",
            ),
            figs,
            "fig12_speeds",
        )
    for k, n in (("fig13", 13), ("fig14", 14), ("fig15", 15)):
        if k in results:
            paths[k] = fig.save(fig.fig_adhesion(results[k], f"Fig. {n}"), figs, f"fig{n}_programme")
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
            labels = ["no thermal memory (default)", "wheel thermal memory"]
            paths[stem] = fig.save(fig.fig_curves([results[base], results[variant]], labels, title), figs, stem)
    if "fig8" in results:
        tab = results["fig8"].point_table()
        write_atomic(out / "table1.md", table_markdown(tab))
        write_atomic(out / "table1.csv", (out / "data" / "fig8_table1.csv").read_text())
    runtime = _time.perf_counter() - t0
    summary = {"runtime_s": runtime, "cases": {k: r.summary() for k, r in results.items()}}
    md = _report_markdown(results, runtime)
    write_atomic(out / "report.md", md)
    write_atomic(out / "report.html", markdown_to_html(md, "wheelrail: reproduction of the reference paper"))
    write_atomic(out / "summary.json", json.dumps(summary, indent=2))  # last: marks the run complete
    return summary


def _fmt(v, q):
    if v is None:
        return "—"
    return f"{v:.4f}" if q == "mu" else f"{v:.1f}" if q in ("T_max_C", "tau_max_MPa") else f"{v:.2f}"


def _report_markdown(results, runtime) -> str:
    L = ["# wheelrail: reproduction of the reference paper", ""]
    L.append(
        "300 km/h emergency braking on a wet rail, 14 t axle load, 25 °C, 0.75 m/s², Δy = 0, KP normal "
        "contact on S1002/UIC60, ECF tangential model with flash temperature. Parameter set `wet` is a "
        "calibration to the paper's Fig. 8 features (the paper's constants are not available). "
        f"All {len(results)} runs took {runtime:.1f} s."
    )
    L.append("")
    if "fig8" in results:
        r = results["fig8"]
        L += ["## Table 1 — typical parameters of the points A–E", "", table_markdown(r.point_table()).rstrip(), ""]
        miss = r.points.get("missing", {})
        if miss:
            L.append("Missing points: " + "; ".join(f"{k}: {v}" for k, v in miss.items()))
            L.append("")
        L += [
            "## The paper's numbers beside wheelrail's (Fig. 8 case)",
            "",
            "| point | quantity | paper | wheelrail | difference | why it differs |",
            "|---|---|---|---|---|---|",
        ]
        for row in _compare_rows(r):
            q = row["quantity"]
            diff = "—" if row["difference"] is None else _fmt(row["difference"], q)
            L.append(
                f"| {row['point']} | {q} | {_fmt(row['paper'], q)} | {_fmt(row['wheelrail'], q)} | {diff} | "
                f"{row['explanation']} |"
            )
        L += [
            "",
            "Stable/unstable phases (the paper's definition: stable while the adhesion rises in time): "
            + ", ".join(f"{s['from']}→{s['to']} {'stable' if s['stable'] else 'unstable'}" for s in r.segments),
            "",
            "![Fig. 8](figures/fig08_adhesion.png)",
            "",
            "![Fig. 9](figures/fig09_stress_maps.png)",
            "",
            "![Fig. 10](figures/fig10_temperature_maps.png)",
            "",
            "![Fig. 7](figures/fig07_speed.png)",
            "",
        ]
        ds = r.dataset
        pa, pb = r.points.get("A"), r.points.get("B")
        dip = f"{float(ds.mu[pa]):.4f} → {float(ds.mu[pb]):.4f}" if pa is not None and pb is not None else "absent"
        L += [
            "## Where wheelrail and the paper differ, and why",
            "",
            f"* **μ at ξ = 0.** The paper says μ does not return to 0 when the creepage returns to 0. With a transit "
            f"time of ~0.15 ms no bristle remembers a creepage from earlier steps; wheelrail gives μ = "
            f"{float(ds.mu[-1]):.4f} at the end of the run. wheelrail does not invent a memory to hide this.",
            "* **Temperatures at B and C** cannot follow from the paper's own heat model (see the table); "
            "wheelrail reports what the stated model gives.",
            f"* **The dip AB is shallower** ({dip}) than the paper's (0.04 → 0.035): a compromise of the "
            "calibration between the positions and heights of A, B and C.",
            "* **The wet-to-dry transition** had to be put near 39 °C, well below boiling, because the stated "
            "heat model warms the contact only to ~45 °C at ξ = 2 %.",
            "",
        ]
    if "fig11" in results:
        r = results["fig11"]
        mu = r.dataset.mu.values
        d = r.points["D"]
        falling = bool((mu[1 : d + 1] - mu[:d] < -1e-9).any())
        L += [
            "## Fig. 11 — pressure only",
            "",
            f"Without the temperature dependence the loading curve {'has' if falling else 'has no'} "
            "negative-slope segment (the paper: none, μ rises continuously).",
            "",
            "![Fig. 11](figures/fig11_isothermal.png)",
            "",
        ]
    runs = [(k, v) for k, v in (("fig12_200", 200), ("fig8", 300), ("fig12_400", 400)) if k in results]
    if len(runs) > 1:
        L += ["## Fig. 12 — initial braking speed", "", "| speed | A μ | C μ | E μ |", "|---|---|---|---|"]
        for k, v in runs:
            tab = {row["point"]: row for row in results[k].point_table()}
            L.append(
                f"| {v} km/h | "
                + " | ".join(_fmt(tab[p]["mu"], "mu") if p in tab else "—" for p in ("A", "C", "E"))
                + " |"
            )
        L += [
            "",
            "The paper: the peaks fall as the speed rises, the first peak less than the second and third.",
            "",
            "![Fig. 12](figures/fig12_speeds.png)",
            "",
        ]
    for k, n in (("fig13", 13), ("fig14", 14), ("fig15", 15)):
        if k in results:
            r = results[k]
            tab = r.point_table()
            L += [
                f"## Fig. {n} — {PAPER_CASES[k][0]}",
                "",
                "The paper's Eq. 23 was lost; wheelrail uses a documented "
                "stand-in (half-cosine rise in 3 s, hold, half-cosine fall in 3 s; capped programmes dwell at the "
                "cap).",
                "",
                table_markdown(tab).rstrip(),
                "",
                f"![Fig. {n}](figures/fig{n}_programme.png)",
                "",
            ]
    if "fig14" in results:
        L += [
            "Fig. 14 in the paper: at D μ first falls to ~0.041 and then rises to ~0.044 while the creepage dwells "
            "at 15 %. Fig. 15: μ rises from C to D while the creepage dwells at 2 %. In wheelrail's default model "
            "(no slow state) μ at constant creepage only drifts with the falling speed; an evolution at constant "
            "creepage needs a slow state such as the wheel's thermal memory:",
            "",
        ]
        dwell = [
            (k, m) for k, m in (("fig14", "fig14_memory"), ("fig15", "fig15_memory")) if k in results and m in results
        ]
        if dwell:
            L += [
                "| case | memory | μ at the start of the dwell | μ at D (end of the dwell) | tread T at D [°C] |",
                "|---|---|---|---|---|",
            ]
            for k, m in dwell:
                for lab, r in (("off", results[k]), ("on", results[m])):
                    ds = r.dataset
                    xi = ds.creepage.values
                    first = int(np.flatnonzero(xi >= xi.max() - 1e-12)[0])
                    d = r.points["D"]
                    L.append(
                        f"| {k} | {lab} | {float(ds.mu[first]):.4f} | {float(ds.mu[d]):.4f} | "
                        f"{float(ds.T_wheel[d]):.1f} |"
                    )
            L += [
                "",
                "With the memory the tread warms during the dwell, the layer turns dry and μ rises at "
                "constant creepage, as in the paper's Fig. 15 (C→D); without it the dwell is flat. The memory "
                "therefore explains the paper's dwell behaviour, while the default (no memory) explains its "
                "unloading peak E ≈ C: the paper's figures do not point to one choice.",
                "",
            ]
            if "fig15_memory" in results and "fig15" in results:
                L += ["![Fig. 15 with memory](figures/fig15_memory_comparison.png)", ""]
    if "fig8_memory" in results and "fig8" in results:
        a, b = results["fig8"], results["fig8_memory"]
        ta = {r["point"]: r for r in a.point_table()}
        tb = {r["point"]: r for r in b.point_table()}
        L += [
            "## Wheel thermal memory: the default",
            "",
            "| run | E μ | E T_max [°C] | tread temperature at the end [°C] |",
            "|---|---|---|---|",
        ]
        for lab, r, t in (("no memory (default)", a, ta), ("wheel memory", b, tb)):
            e = t.get("E")
            L.append(
                f"| {lab} | {_fmt(e['mu'] if e else None, 'mu')} | {_fmt(e['T_max_C'] if e else None, 'T_max_C')}"
                f" | {float(r.dataset.T_wheel[-1]):.1f} |"
            )
        ea, eb = ta.get("E"), tb.get("E")
        ref = PAPER_VALUES["E"]["mu"]
        closer = ""
        if ea and eb:
            which = "no memory" if abs(ea["mu"] - ref) <= abs(eb["mu"] - ref) else "the wheel memory"
            closer = f" E with {which} is closer to the paper's {ref}."
        L += [
            "",
            f"The paper's unloading peak E ({ref}, 119 °C) lies close to its C (0.07): the unloading branch nearly "
            "retraces the loading one. Without memory wheelrail retraces it up to the speed change; with the "
            "wheel's memory the tread enters hotter on unloading and the layer turns dry earlier." + closer,
            "The default is **no memory**: it reproduces the paper's unloading behaviour better and needs no "
            "assumption about how the tread cools; the option is there for repeated-braking studies.",
            "",
            "![memory](figures/memory_comparison.png)",
            "",
        ]
    L += [
        "## Provenance",
        "",
        "* Parameter set `wet`: calibration, `python -m wheelrail.parameters.calibrate wet`.",
        "* Profiles: S1002 and UIC60 of the Manchester Contact Benchmark via eve70a/CONTACT (Apache-2.0).",
        "* Data of every run: `data/<case>.nc` (netCDF, units in attributes), `data/<case>_timeseries.csv`, "
        "`data/<case>_summary.json`.",
        "",
    ]
    return "\n".join(L)


def markdown_to_html(md: str, title: str) -> str:
    """A small converter for the report's Markdown (headings, paragraphs, lists, tables, images, bold, code)."""
    import re

    def inline(s):
        s = html.escape(s)
        s = re.sub(r"!\[([^\]]*)\]\(([^)]+)\)", r'<img alt="\1" src="\2" style="max-width:100%">', s)
        s = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", s)
        s = re.sub(r"`([^`]+)`", r"<code>\1</code>", s)
        return s

    out = [
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}"
        "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 6px;font-size:90%}</style>"
        "</head><body>",
    ]
    lines = md.splitlines()
    i = 0
    while i < len(lines):
        ln = lines[i]
        if ln.startswith("#"):
            level = len(ln) - len(ln.lstrip("#"))
            out.append(f"<h{level}>{inline(ln[level:].strip())}</h{level}>")
        elif ln.startswith("|"):
            rows = []
            while i < len(lines) and lines[i].startswith("|"):
                rows.append([c.strip() for c in lines[i].strip().strip("|").split("|")])
                i += 1
            out.append("<table>")
            out.append("<tr>" + "".join(f"<th>{inline(c)}</th>" for c in rows[0]) + "</tr>")
            for r in rows[2:]:
                out.append("<tr>" + "".join(f"<td>{inline(c)}</td>" for c in r) + "</tr>")
            out.append("</table>")
            continue
        elif ln.startswith("* "):
            out.append("<ul>")
            while i < len(lines) and lines[i].startswith("* "):
                out.append(f"<li>{inline(lines[i][2:])}</li>")
                i += 1
            out.append("</ul>")
            continue
        elif ln.strip():
            out.append(f"<p>{inline(ln)}</p>")
        i += 1
    out.append("</body></html>")
    return "\n".join(out)
