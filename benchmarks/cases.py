"""Benchmark cases (each returns a callable). Times are collected in RESULTS for the ratio lines."""

from __future__ import annotations

RESULTS: dict[str, float] = {}
#: aim ratios found outside :func:`aims` (name -> (value, aim)), printed with its ``ratio`` lines
RATIOS: dict[str, tuple[float, float]] = {}
#: parallel efficiency of the sweep benchmarks, by label
EFFICIENCY: dict[str, float] = {}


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
        (
            "normal: exact, 0.2 mm elements (S1002/UIC60)",
            lambda: solve_normal(geo, load, "exact"),
            20,
            "aim <= 50 ms; CONTACT's exact solver ~1 s",
        ),
        ("geometry: place S1002 on UIC60", lambda: place_wheel_on_rail(), 50, "profile placement + f(s)"),
    ]


def _tangential_cases():
    from wheelrail.normal import ellipse_contact, solve_contact
    from wheelrail.parameters import ParameterSet
    from wheelrail.tangential import RollingState
    from wheelrail.tangential.ecf import ECFOptions, ecf
    from wheelrail.tangential.fastsim import FastsimOptions, fastsim
    from wheelrail.tangential.friction import FrictionLaw

    nc = solve_contact(68670.0)
    patch = nc.main
    g = patch.grid(100, 25)
    law = ParameterSet("wet").law()
    fl = patch.flexibilities
    v0 = 300 / 3.6
    s4, s30 = RollingState.from_creepage(v0, 0.04), RollingState.from_creepage(v0, 0.30)
    # combined creepage at the same longitudinal creepage: lateral 1 %, spin 0.1 1/m (issue 13: within 1.5x)
    s4c = RollingState.from_creepage(v0, 0.04, 0.01, 0.1)
    numpy_opts = ECFOptions(engine="numpy")
    hz = ellipse_contact(6.304e-3, 12.607e-3, 106.7e3).main
    gf = hz.grid(48, 44)
    flh = hz.flexibilities
    sk = RollingState.from_kalker_creepage(1.0, 0.002)
    mu = FrictionLaw(0.33)
    one = ECFOptions(threads=1)
    from wheelrail.tangential.exact import exact_tangential

    gx = hz.grid()
    euro = [RollingState.from_kalker_creepage(10.0, xi) for xi in EXACT_CREEPAGES]
    exact_tangential(gx, flh, euro[0], mu)  # the kernels' first compilation is not the benchmark
    return [
        ("ECF + temperature, 100x25, xi = 4 % (numba)", lambda: ecf(g, fl, s4, law), 200, "aim <= 1 ms; threads"),
        ("ECF + temperature, 100x25, xi = 4 % (1 thread)", lambda: ecf(g, fl, s4, law, one), 200, ""),
        ("ECF + temperature, 100x25, xi = 4 % (numpy ref)", lambda: ecf(g, fl, s4, law, numpy_opts), 3, ""),
        ("ECF + temperature, 100x25, xi = 30 % (numba)", lambda: ecf(g, fl, s30, law), 200, ""),
        (
            "ECF combined, 100x25, xi 4 %, eta 1 %, spin 0.1/m",
            lambda: ecf(g, fl, s4c, law),
            200,
            "aim <= 1.5x the longitudinal",
        ),
        (
            "FASTSIM 48x44, xi = 0.2 % (numba)",
            lambda: fastsim(gf, flh, sk, mu),
            500,
            "aim <= 0.25 ms; compiled Fortran ~0.5 ms",
        ),
        (
            EXACT_CASE,
            lambda: [exact_tangential(gx, flh, s, mu) for s in euro],
            5,
            "aim <= 50 ms a case (3 cases); CONTACT's ~1 s",
        ),
        (
            "FASTSIM 48x44, xi = 0.2 % (numpy ref)",
            lambda: fastsim(gf, flh, sk, mu, FastsimOptions(engine="numpy")),
            20,
            "",
        ),
    ]


#: the Eurosprinter's creepages of issue 24 (Kalker's ξ), and the name of their benchmark (time for all three)
EXACT_CREEPAGES = (0.0016, 0.0032, 0.008)
EXACT_CASE = "exact tangential 48x44, Eurosprinter xi 0.16/0.32/0.8 %"


def _braking_cases():
    from wheelrail.simulation import BrakingSimulation

    sim = BrakingSimulation()  # the paper's case
    return [("braking: 300 km/h, 10 s, 1001 steps, 100x25, temperature on", lambda: sim.run(), 1, "aim < 1 s")]


def warm_env(**extra):
    """The environment of a user's second command: Python may keep its bytecode cache (this machine's
    ``PYTHONDONTWRITEBYTECODE=1`` would recompile every wheelrail module at each start, ≈ 0.1 s), plus ``extra``."""
    import os

    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env.update(extra)
    return env


def braking_cli_ratio(repeat: int = 3):
    """Wall time of the whole ``wheelrail braking --json`` process over the runtime_s it reports (aim <= 1.5), and
    of ``wheelrail braking --out DIR --json``, which writes the netCDF, CSV, tables and summary (issue 25: aim
    <= 1.5 too; the netCDF is written without importing xarray, wheelrail._netcdf).

    The process starts warm (compiled kernels cached on disk by an earlier run)."""
    import json
    import subprocess
    import sys
    import tempfile
    import time

    env = warm_env()
    lines = []
    with tempfile.TemporaryDirectory() as tmp:
        for label, extra in (("braking --json", []), ("braking --out DIR --json", ["--out", tmp])):
            cmd = [sys.executable, "-m", "wheelrail.cli", "braking", *extra, "--json"]
            subprocess.run(cmd, capture_output=True, check=True, env=env)  # warm the caches
            best = None
            for _ in range(repeat):
                t0 = time.perf_counter()
                out = subprocess.run(cmd, capture_output=True, check=True, text=True, env=env).stdout
                wall = time.perf_counter() - t0
                runtime = json.loads(out)["runtime_s"]
                if best is None or wall / runtime < best[0] / best[1]:
                    best = (wall, runtime)
            wall, runtime = best
            lines.append(f"wheelrail {label}: wall {wall:.2f} s, reported runtime_s {runtime:.2f} s: ratio "
                         f"{wall / runtime:.2f} (aim <= 1.5)")  # fmt: skip
    return lines


STOP = {}  # stop_benchmark's real-time ratios, printed by run.py as aim lines


def stop_benchmark(quick=False):
    """A full closed-loop stop from 300 km/h of a 4-axle car with a wet-ECF map (the map built once, then cached):
    the one-off map build, and the stop's speed over real time at the default 10 ms period and at a 2 ms period
    (issue 21: aim >= 100x on one core at 2 ms)."""
    import os
    import tempfile
    import time

    from wheelrail.dynamics import MapAxes, StopScenario, StopSimulation, WSPController, build_map
    from wheelrail.simulation import ModelSetup

    lines = []
    with tempfile.TemporaryDirectory() as d:
        old = os.environ.get("WHEELRAIL_CACHE")
        os.environ["WHEELRAIL_CACHE"] = d
        try:
            model = ModelSetup("ecf", "wet", nx=60, ny=15) if quick else ModelSetup()
            axes = (
                MapAxes(speed=(1.0, 20.0, 50.0, 85.0), temperature=(25.0, 90.0), refine=False) if quick else MapAxes()
            )
            t0 = time.perf_counter()
            amap = build_map(model, axes=axes)
            t_map = time.perf_counter() - t0
            lines.append(
                f"adhesion map ({amap.mu.size} nodes, {model.nx}x{model.ny}): built in {t_map:.1f} s, "
                f"max |dmu| {amap.meta['max_error']:.4f}"
            )
            speed = 300 / 3.6
            for period in (0.010, 0.002):
                sim = StopSimulation(
                    scenario=StopScenario(initial_speed=speed),
                    controller=WSPController(period=period),
                    model=model,
                    map_axes=axes,
                    check_points=0,
                )
                sim.run()  # warm (numba)
                r = sim.run()
                s = r.summary()
                ratio = s["stopping_time_s"] / s["simulation_runtime_s"]
                STOP[f"stop_realtime_{period * 1e3:.0f}ms"] = ratio
                lines.append(
                    f"stop from {speed * 3.6:.0f} km/h, 4 axles, WSP, {period * 1e3:.0f} ms period: "
                    f"{s['stopping_time_s']:.0f} s simulated in {s['simulation_runtime_s']:.2f} s: "
                    f"{ratio:.0f}x real time"
                )
        finally:
            if old is None:
                os.environ.pop("WHEELRAIL_CACHE", None)
            else:
                os.environ["WHEELRAIL_CACHE"] = old
    return lines


def paper_case():
    import tempfile

    from wheelrail.paper import run_paper

    def go():
        with tempfile.TemporaryDirectory() as d:
            run_paper(d)

    return ("paper: every case, figures, report", go, 1, "aim < 30 s")


def all_cases(quick=False):
    yield from _normal_cases()
    yield from _tangential_cases()
    yield from _braking_cases()
    if not quick:
        yield paper_case()


def _exact_each(repeat: int = 3):
    """Best-of time of the exact tangential model at each of :data:`EXACT_CREEPAGES`. [s]"""
    from wheelrail.normal import ellipse_contact
    from wheelrail.tangential import RollingState
    from wheelrail.tangential.exact import exact_tangential
    from wheelrail.tangential.friction import FrictionLaw

    hz = ellipse_contact(6.304e-3, 12.607e-3, 106.7e3).main
    g, fl, mu = hz.grid(), hz.flexibilities, FrictionLaw(0.33)
    out = []
    for xi in EXACT_CREEPAGES:
        st = RollingState.from_kalker_creepage(10.0, xi)
        out.append((xi, _best(lambda st=st: exact_tangential(g, fl, st, mu), repeat)))
    return out


def ratios():
    out = []
    pairs = [
        ("ECF + temperature, 100x25, xi = 4 % (numpy ref)", "ECF + temperature, 100x25, xi = 4 % (numba)"),
        ("FASTSIM 48x44, xi = 0.2 % (numpy ref)", "FASTSIM 48x44, xi = 0.2 % (numba)"),
    ]
    for slow, fast in pairs:
        if slow in RESULTS and fast in RESULTS:
            out.append(f"ratio numpy/numba: {RESULTS[slow] / RESULTS[fast]:8.1f}   ({fast.split(',')[0]})")
    if EXACT_CASE in RESULTS:
        per = RESULTS[EXACT_CASE] / len(EXACT_CREEPAGES)
        out.append(f"exact tangential: {per * 1e3:.1f} ms a case (mean of the three creepages); each: "
                   + ", ".join(f"{xi * 100:g} % {t * 1e3:.1f} ms" for xi, t in _exact_each()))  # fmt: skip
        RATIOS["exact_tangential_vs_contact_1s"] = (1.0 / per, 20.0)
    comb, lon = "ECF combined, 100x25, xi 4 %, eta 1 %, spin 0.1/m", "ECF + temperature, 100x25, xi = 4 % (numba)"
    if comb in RESULTS and lon in RESULTS:
        out.append(f"ratio combined/longitudinal ECF: {RESULTS[comb] / RESULTS[lon]:5.2f}   (aim <= 1.5)")
    return out


def _warm_worker():
    from wheelrail.simulation import BrakingScenario, BrakingSimulation, ModelSetup, SineProgramme

    sc = BrakingScenario(programme=SineProgramme(0.05, 0.2), time_step=0.1)
    BrakingSimulation(sc, model=ModelSetup(nx=20, ny=5)).run()


def _timed_sweeps(spec, d, workers, repeat=1):
    """(serial time, parallel time, cluster start time, store times) of one spec, workers warmed; the times the
    best of ``repeat`` runs (the machine's two cores are shared with other guests: single runs vary by ±10 %)."""
    import json
    import time
    from pathlib import Path

    import numba
    from distributed import Client, LocalCluster

    from wheelrail.studies import sweep

    _warm_worker()  # the serial run gets the same warm start
    n = numba.get_num_threads()
    numba.set_num_threads(1)  # one core, as each worker (parallel efficiency is against one core)
    t_serial = t_par = float("inf")
    try:
        for r in range(repeat):  # best of ``repeat``, each into a store of its own
            t0 = time.perf_counter()
            sweep(spec, Path(d) / f"serial{r}", workers=0)
            t_serial = min(t_serial, time.perf_counter() - t0)
    finally:
        numba.set_num_threads(n)
    t0 = time.perf_counter()
    import dask

    from wheelrail.studies.runner import WORKER_CONFIG

    with dask.config.set(WORKER_CONFIG):  # the workers `wheelrail sweep --workers N` starts
        cluster = LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address="127.0.0.1:0", host="127.0.0.1"
        )
    client = Client(cluster)
    client.run(_warm_worker)  # imports, numba cache, profiles: the one-off cost of a fresh worker process
    t_start = time.perf_counter() - t0
    for r in range(repeat):
        t0 = time.perf_counter()
        sweep(spec, Path(d) / f"parallel{r}", scheduler=cluster.scheduler_address)
        t_par = min(t_par, time.perf_counter() - t0)
    client.close()
    cluster.close()
    stores = [
        json.loads(p.read_text())["meta"]["store_s"]
        for p in (Path(d) / "serial0" / "cases").glob("*.json")
        if not p.name.endswith(".failed.json")
    ]
    return t_serial, t_par, t_start, stores


def idle_cluster_cpu(config: dict, workers: int = 2, seconds: float = 4.0) -> float:
    """CPU share of a core [%] that an idle local cluster of ``workers`` (client, scheduler, nannies, workers)
    uses under the Dask ``config`` given, measured over ``seconds`` after it settled."""
    import time

    import dask
    import psutil
    from distributed import Client, LocalCluster

    with dask.config.set(config):
        cluster = LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address="127.0.0.1:0", host="127.0.0.1"
        )
    client = Client(cluster)
    me = psutil.Process()

    def cpu():
        total = sum(me.cpu_times()[:2])
        for child in me.children(recursive=True):
            try:
                total += sum(child.cpu_times()[:2])
            except psutil.Error:
                pass
        return total

    try:
        time.sleep(1.0)
        c0 = cpu()
        time.sleep(seconds)
        return 100.0 * (cpu() - c0) / seconds
    finally:
        client.close()
        cluster.close()


#: the memory a braking run may hold at its peak (Python and numpy heap, tracemalloc): 1 MB plus 300 bytes per grid
#: cell plus 400 bytes per time step (stated in the README; measured below)
MEMORY_BOUND = {"base_B": 1.0e6, "per_cell_B": 300.0, "per_step_B": 400.0}


def _best(fn, repeat):
    import time

    fn()
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def _best_interleaved(fns, repeat):
    """Best time of each callable over ``repeat`` rounds that call them in turn: a machine whose speed drifts
    (a shared VM's cores) slows all of them alike, so their ratios hold."""
    import time

    for fn in fns:
        fn()
    best = [float("inf")] * len(fns)
    for _ in range(repeat):
        for i, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            best[i] = min(best[i], time.perf_counter() - t0)
    return best


def aims(quick=False):
    """The issue-14 figures against the previous version in the same run, and the aim lines
    ``ratio NAME VALUE aim AIM`` (every VALUE should be at least its AIM)."""
    import subprocess
    import sys
    import tracemalloc
    from pathlib import Path

    import numba
    import numpy as np
    from baseline import use_baseline_kernel

    from wheelrail.normal import solve_contact
    from wheelrail.parameters import ParameterSet
    from wheelrail.simulation import BrakingScenario, BrakingSimulation, ModelSetup, SineProgramme
    from wheelrail.simulation.setup import _solve_cached
    from wheelrail.tangential import RollingState
    from wheelrail.tangential.ecf import ECFOptions, ecf, kernel_threads

    lines, ratios = [], {}
    patch = solve_contact(68670.0).main
    law = ParameterSet("wet").law()
    fl = patch.flexibilities
    reps = 3 if quick else 20
    grids = ((100, 25),) if quick else ((100, 25), (200, 50))
    n = kernel_threads()  # the default: numba's thread count (all cores unless NUMBA_NUM_THREADS says otherwise)
    one = ECFOptions(threads=1)
    for nx, ny in grids:
        g = patch.grid(nx, ny)
        for xi in (0.006, 0.04, 0.30):
            st = RollingState.from_creepage(300 / 3.6, xi)
            baseline = use_baseline_kernel()

            def previous(g=g, st=st, baseline=baseline):
                with baseline:
                    ecf(g, fl, st, law)

            t1, tn, old = _best_interleaved(
                [lambda g=g, st=st: ecf(g, fl, st, law, one), lambda g=g, st=st: ecf(g, fl, st, law), previous], reps
            )
            r_now = ecf(g, fl, st, law)
            with baseline:
                r_old = ecf(g, fl, st, law)
            cells = float(np.sum(g.pressure > 0))
            lines.append(f"ECF {nx}x{ny}, xi = {xi * 100:g} %: previous {old * 1e3:.3f} ms, now {t1 * 1e3:.3f} ms "
                         f"on 1 thread (ratio {old / t1:.2f}), {tn * 1e3:.3f} ms on {n} "
                         f"(ratio {old / tn:.2f}); evaluations per cell {r_old.iterations.sum() / cells:.2f} -> "
                         f"{r_now.iterations.sum() / cells:.2f}")  # fmt: skip
            if (nx, ny, xi) == (100, 25, 0.04):
                ratios["ecf_kernel_speedup_1_thread"] = (old / t1, 3.0)
                ratios[f"ecf_kernel_speedup_{n}_threads"] = (old / tn, 3.0)
    sc = BrakingScenario(programme=SineProgramme(0.30, 1.0 if quick else 10.0))
    sim = BrakingSimulation(sc)

    def one_thread():
        numba.set_num_threads(1)
        try:
            sim.run()
        finally:
            numba.set_num_threads(n)

    def previous():
        with use_baseline_kernel():
            sim.run()

    t1, tn, old = _best_interleaved([one_thread, sim.run, previous], 1 if quick else 3)
    lines.append(f"braking run ({(len(sc.times) - 1)} steps): previous {old:.3f} s, now {t1:.3f} s on 1 thread "
                 f"(ratio {old / t1:.2f}), {tn:.3f} s on {n} (ratio {old / tn:.2f})")  # fmt: skip
    ratios["braking_speedup_1_thread"] = (old / t1, 3.0)
    ratios[f"braking_speedup_{n}_threads"] = (old / tn, 3.0)
    # start-up of a second command (warm caches): the aim is 0.5 s; "previous": the JIT kernels only, as before the
    # compiled-ahead module (WHEELRAIL_AOT=0), timed in turn
    exe = [sys.executable, "-m", "wheelrail.cli"]
    envs = (warm_env(), warm_env(WHEELRAIL_AOT="0"))
    for name, args in (("curve", ["curve", "--creepage", "1,2"]),
                       ("braking", ["braking", "--speed", "100", "--duration", "0.2", "--dt", "0.1", "--nx", "20",
                                    "--ny", "5"])):  # fmt: skip
        t, t_jit = _best_interleaved(
            [lambda args=args, env=env: subprocess.run([*exe, *args], capture_output=True, check=True, env=env)
             for env in envs], 1 if quick else 3)  # fmt: skip
        lines.append(f"start-up: wheelrail {name} (short, warm) {t:.2f} s, JIT kernels only {t_jit:.2f} s "
                     f"(ratio {t_jit / t:.2f}; aim <= 0.5 s)")  # fmt: skip
        ratios[f"startup_{name}"] = (0.5 / t, 1.0)
    # memory of a braking run against the stated bound
    for nx, ny in ((100, 25), (200, 50)):
        sim = BrakingSimulation(sc, model=ModelSetup(nx=nx, ny=ny))
        sim.run()
        _solve_cached.cache_clear()  # the measured run solves its normal contact too, as a first run does
        tracemalloc.start()
        sim.run()
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        b = MEMORY_BOUND
        bound = b["base_B"] + b["per_cell_B"] * nx * ny + b["per_step_B"] * (len(sc.times) - 1)
        lines.append(f"memory: braking run {nx}x{ny}, {(len(sc.times) - 1)} steps: peak {peak / 1e6:.2f} MB "
                     f"(bound {bound / 1e6:.2f} MB)")  # fmt: skip
        ratios[f"memory_bound_{nx}x{ny}"] = (bound / peak, 1.0)
    del Path
    return lines, ratios


def sweep_benchmark(n_cases: int = 200, workers: int = 2, long_cases: int = 40, repeat: int = 3):
    """Serial versus local-cluster sweeps of short braking runs (21 steps) and of longer ones (101 steps on the
    paper's grid); prints the parallel efficiency and the store overhead."""
    import tempfile

    lines = []
    for label, n, base in (
        ("short", n_cases, {"duration_s": 1.0, "time_step_s": 0.05, "nx": 60, "ny": 15}),
        ("longer", long_cases, {"duration_s": 2.0, "time_step_s": 0.02, "nx": 100, "ny": 25}),
    ):
        spec = {"name": f"bench-{label}", "base": base, "vary": {"speed_kmh": [150.0 + i for i in range(n)]}}
        with tempfile.TemporaryDirectory() as d:
            t_serial, t_par, t_start, stores = _timed_sweeps(spec, d, workers, repeat)
        eff = t_serial / (workers * t_par)
        EFFICIENCY[label] = eff
        lines.append(
            f"sweep {n} {label} cases ({1e3 * t_serial / n:.0f} ms each): serial {t_serial:.2f} s, {workers} workers "
            f"{t_par:.2f} s (+ {t_start:.2f} s cluster start): parallel efficiency {eff * 100:.0f} % "
            f"({t_serial / (workers * (t_par + t_start)) * 100:.0f} % with the start-up); "
            f"store {1e3 * sum(stores) / len(stores):.1f} ms per case"
        )
    from wheelrail.studies.runner import WORKER_CONFIG

    default, ours = idle_cluster_cpu({}, workers), idle_cluster_cpu(WORKER_CONFIG, workers)
    lines.append(f"idle local cluster of {workers} workers: {default:.1f} % of a core with Dask's defaults, "
                 f"{ours:.1f} % with wheelrail's WORKER_CONFIG")  # fmt: skip
    return lines
