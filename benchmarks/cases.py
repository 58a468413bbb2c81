"""Benchmark cases (each returns a callable). Times are collected in RESULTS for the ratio lines."""

from __future__ import annotations

RESULTS: dict[str, float] = {}


def _normal_cases():
    from wheelrail.geometry import place_wheel_on_rail
    from wheelrail.normal import solve_normal

    geo = place_wheel_on_rail()
    load = 68670.0
    return [
        (
            "normal: KP for a given load (S1002/UIC60)",
            lambda: solve_normal(geo, load, "kp"),
            200,
            "aim <= 1 ms; 14 t axle, dy = 0",
        ),
        (
            "normal: KPEC for a given load (S1002/UIC60)",
            lambda: solve_normal(geo, load, "kpec"),
            100,
            "CONTACT KPEC+FASTSIM ~9 ms",
        ),
        ("normal: Hertz from profile curvature", lambda: solve_normal(geo, load, "hertz"), 500, ""),
        ("geometry: place S1002 on UIC60", lambda: place_wheel_on_rail(), 50, "profile placement + f(s)"),
    ]


def all_cases():
    yield from _normal_cases()


def ratios():
    return []
