"""wheelrail benchmarks: prints time per call (best of several repeats) and ratios.

Usage: ``python benchmarks/run.py`` (full) or ``--quick`` (CI: checks that every benchmark runs).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import cases  # noqa: E402


def timeit(fn, repeat: int, number: int) -> float:
    fn()  # warm-up (and JIT compilation)
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t0) / number)
    return best


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="one short repeat per benchmark (CI)")
    ap.add_argument("--only", default=None, help="run benchmarks whose name contains this")
    args = ap.parse_args(argv)
    repeat, scale = (1, 0.1) if args.quick else (3, 1.0)
    print(f"{'benchmark':48s} {'time':>12s}   note")
    for name, fn, number, note in cases.all_cases(quick=args.quick):
        if args.only and args.only not in name:
            continue
        t = timeit(fn, repeat, max(1, int(number * scale)))
        unit, val = ("ms", t * 1e3) if t < 1 else ("s", t)
        print(f"{name:48s} {val:9.3f} {unit:2s}   {note}")
        cases.RESULTS[name] = t
    for line in cases.ratios():
        print(line)
    if not args.only or "stop" in args.only:
        for line in cases.stop_benchmark(quick=args.quick):
            print(line)
    if not args.only or "cli" in args.only:
        for line in cases.braking_cli_ratio(1 if args.quick else 3):
            print(line)
    if not args.only or "sweep" in args.only:
        for line in cases.sweep_benchmark(20, long_cases=4, repeat=1) if args.quick else cases.sweep_benchmark():
            print(line)
    if not args.only or "aim" in args.only:
        lines, ratios = cases.aims(quick=args.quick)
        for line in lines:
            print(line)
        if "short" in cases.EFFICIENCY:  # the aim is for the 200 short cases; --quick runs 20 (CI: it runs)
            name = "sweep_efficiency_quick_20_cases" if args.quick else "sweep_efficiency"
            ratios[name] = (cases.EFFICIENCY["short"], 0.85)
        if "stop_realtime_2ms" in cases.STOP:
            ratios["stop_realtime_2ms"] = (cases.STOP["stop_realtime_2ms"], 100.0)
        ratios.update(cases.RATIOS)
        # one machine-readable line per aim (issue 14): VALUE should be at least AIM
        for name, (value, aim) in ratios.items():
            print(f"ratio {name} {value:.3g} aim {aim:g}")


if __name__ == "__main__":
    main()
