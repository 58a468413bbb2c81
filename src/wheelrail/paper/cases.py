"""The reference paper's cases (as fields in user units, converted by :mod:`wheelrail.inputs`) and the numbers it
reports (§3.1 text and Table 1)."""

from __future__ import annotations

__all__ = ["PAPER_CASES", "PAPER_VALUES", "SPEED_CASES", "PROGRAMME_CASES", "MEMORY_PAIRS"]

#: case id -> (description, fields); every other field takes the set-ups' defaults (the paper's case: 14 t axle,
#: 25 °C, 0.75 m/s², 10 s, Δy = 0, KP on S1002/UIC60, ECF with the wet set)
PAPER_CASES = {
    "fig8": ("300 km/h, trigonometric programme to 30 %, wet (Figs. 7-10, Table 1)", {"speed_kmh": 300.0}),
    "fig11": ("300 km/h, pressure-only law (Fig. 11)", {"speed_kmh": 300.0, "params": "wet-isothermal"}),
    "fig12_200": ("200 km/h (Fig. 12)", {"speed_kmh": 200.0}),
    "fig12_400": ("400 km/h (Fig. 12)", {"speed_kmh": 400.0}),
    "fig13": ("Eq. 23 stand-in programme to 30 % (Fig. 13)", {"speed_kmh": 300.0, "programme": "eq23"}),
    "fig14": (
        "Eq. 23 stand-in, capped at 15 % (Fig. 14)",
        {"speed_kmh": 300.0, "programme": "eq23", "limit_pct": 15.0},
    ),
    "fig15": (
        "Eq. 23 stand-in, capped at 2 % (Fig. 15)",
        {"speed_kmh": 300.0, "programme": "eq23", "limit_pct": 2.0},
    ),
    "fig8_memory": (
        "as fig8 with the wheel's thermal memory (option, docs/model.md §6.5)",
        {"speed_kmh": 300.0, "thermal_memory": True},
    ),
    "fig14_memory": (
        "as fig14 with the wheel's thermal memory",
        {"speed_kmh": 300.0, "programme": "eq23", "limit_pct": 15.0, "thermal_memory": True},
    ),
    "fig15_memory": (
        "as fig15 with the wheel's thermal memory",
        {"speed_kmh": 300.0, "programme": "eq23", "limit_pct": 2.0, "thermal_memory": True},
    ),
    "fig8_exact": (
        "as fig8 on the exact (half-space) normal pressure instead of KP",
        {"speed_kmh": 300.0, "method": "exact"},
    ),
}

#: the cases of Fig. 12 with their initial speeds [km/h]
SPEED_CASES = (("fig12_200", 200), ("fig8", 300), ("fig12_400", 400))
#: the programme figures
PROGRAMME_CASES = (("fig13", 13), ("fig14", 14), ("fig15", 15))
#: (case without, case with the wheel's thermal memory)
MEMORY_PAIRS = (("fig8", "fig8_memory"), ("fig14", "fig14_memory"), ("fig15", "fig15_memory"))

#: the paper's reported numbers (§3.1 text and Table 1): point -> quantity -> value
PAPER_VALUES = {
    "A": {"mu": 0.04, "creepage_pct": 0.6, "T_max_C": 26.02},
    "B": {"mu": 0.035, "creepage_pct": 2.0, "T_max_C": 104.3, "tau_max_MPa": 42.7},
    "C": {"mu": 0.07, "creepage_pct": 4.0, "T_max_C": 28.1, "tau_max_MPa": 98.2},
    "D": {"mu": 0.03, "creepage_pct": 30.0, "T_max_C": 227.6, "tau_max_MPa": 45.4},
    "E": {"mu": 0.068, "T_max_C": 119.0},
}
