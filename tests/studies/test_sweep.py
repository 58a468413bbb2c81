import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import wheelrail
from wheelrail.errors import InputError
from wheelrail.studies import SweepSpec, case_id, open_sweep, sweep, sweep_status

SMALL = {
    "name": "t",
    "base": {"duration_s": 1.0, "time_step_s": 0.1, "nx": 30, "ny": 8},
    "vary": {"speed_kmh": [200.0, 300.0], "max_creepage_pct": [2.0, 10.0]},
}


def test_product_and_zip():
    s = SweepSpec(
        {
            "vary": {"speed_kmh": [200, 300, 400]},
            "zip": {"params": ["wet", "wet-isothermal"], "thermal_memory": [False, True]},
        }
    )
    cases = s.cases()
    assert len(cases) == 6
    assert {(c["params"], c["thermal_memory"]) for c in cases} == {("wet", False), ("wet-isothermal", True)}
    assert len({case_id(c) for c in cases}) == 6
    assert case_id(cases[0]) == case_id(dict(reversed(list(cases[0].items()))))  # order-independent id


@pytest.mark.parametrize(
    "data,needle",
    [
        ({"vary": {"speeds": [1]}}, "unknown field 'speeds'"),
        ({"vary": {"speed_kmh": []}}, "non-empty list"),
        ({"zip": {"speed_kmh": [1, 2], "params": ["wet"]}}, "equal lengths"),
        ({"base": {"nx": 2.5}}, "whole number"),
        ({"grid": {}}, "unknown section"),
    ],
)
def test_malformed_specs(data, needle):
    with pytest.raises(InputError, match=needle):
        SweepSpec(data)


def test_serial_run_resume_and_determinism(tmp_path):
    a = sweep(SMALL, tmp_path / "a", workers=0)
    assert a.sizes["case"] == 4 and np.all(np.isfinite(a.mu_max.values))
    stamp = {p.name: p.stat().st_mtime_ns for p in (tmp_path / "a" / "cases").iterdir()}
    again = sweep(SMALL, tmp_path / "a", workers=0)  # everything is finished: nothing is rerun
    assert {p.name: p.stat().st_mtime_ns for p in (tmp_path / "a" / "cases").iterdir()} == stamp
    assert np.array_equal(again.mu_max.values, a.mu_max.values)
    sweep(SMALL, tmp_path / "b", workers=0)
    for cid in a.case.values:  # bit-for-bit identical results
        fa = (tmp_path / "a" / "cases" / f"{cid}.nc").read_bytes()
        fb = (tmp_path / "b" / "cases" / f"{cid}.nc").read_bytes()
        assert fa == fb
    text = (tmp_path / "a" / "index.csv").read_text().splitlines()
    idx = [ln for ln in text if not ln.startswith("#")]
    assert len(idx) == 5 and idx[0].startswith("case,speed_kmh,max_creepage_pct")
    assert text[0].startswith(f"# wheelrail {wheelrail.__version__}")  # the version and command of each run
    runs = json.loads((tmp_path / "a" / "provenance.json").read_text())["runs"]
    assert len(runs) == 2 and all(r["version"] == wheelrail.__version__ for r in runs)
    per_case = xr.open_dataset(tmp_path / "a" / "cases" / f"{a.case.values[0]}.nc", engine="scipy")
    assert float(per_case.mu.max()) == pytest.approx(float(a.mu_max.values[0]))
    per_case.close()


def test_a_case_the_setups_refuse_is_refused_when_the_spec_is_loaded(tmp_path):
    """Probe M2 (bad-input round 3): a case every run of which would fail (5 km/h at 3 m/s^2 stops before 1 s) is
    refused when the spec is loaded, naming the case, before any case runs."""
    spec = {
        "base": {"duration_s": 1.0, "time_step_s": 0.1, "nx": 30, "ny": 8, "deceleration_mps2": 3.0},
        "vary": {"speed_kmh": [300.0, 5.0]},
    }
    with pytest.raises(InputError, match=r"case 2 \(speed_kmh=5.0\): .*stops the train"):
        sweep(spec, tmp_path, workers=0)
    assert not list(tmp_path.glob("cases/*.json"))


def test_failing_case_is_recorded_and_others_finish(tmp_path, monkeypatch):
    from wheelrail.errors import ConvergenceError
    from wheelrail.simulation.braking import BrakingSimulation

    real = BrakingSimulation.run

    def run(self, *a, **k):  # the 5 km/h case fails at run time, as a solver that does not converge would
        if self.scenario.initial_speed < 2.0:
            raise ConvergenceError("the temperature iteration did not converge")
        return real(self, *a, **k)

    monkeypatch.setattr(BrakingSimulation, "run", run)
    spec = {"base": {"duration_s": 1.0, "time_step_s": 0.1, "nx": 30, "ny": 8}, "vary": {"speed_kmh": [5.0, 300.0]}}
    ds = sweep(spec, tmp_path, workers=0)
    st = sweep_status(tmp_path)
    assert st["done"] == 1 and st["failed"] == 1
    (err,) = st["errors"].values()
    assert "did not converge" in err
    assert ds.sizes["case"] == 1


def test_other_spec_in_same_directory_is_refused(tmp_path):
    sweep(SMALL, tmp_path, workers=0)
    other = json.loads(json.dumps(SMALL))
    other["vary"]["speed_kmh"] = [250.0]
    with pytest.raises(InputError, match="different sweep spec"):
        sweep(other, tmp_path, workers=0)


def _write_spec(path, n):
    speeds = ", ".join(str(150 + 10 * i) for i in range(n))
    path.write_text(
        f'name = "kill"\n[base]\nduration_s = 1.0\ntime_step_s = 0.02\nnx = 40\nny = 10\n'
        f"[vary]\nspeed_kmh = [{speeds}]\n"
    )


def test_sigkill_then_restart_loses_nothing(tmp_path):
    spec = tmp_path / "spec.toml"
    _write_spec(spec, 12)
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1] / "src"))
    cmd = [sys.executable, "-m", "wheelrail.cli", "sweep", str(spec), "--out", str(out), "--workers", "0"]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline:
        if len(list((out / "cases").glob("*.json"))) >= 3 if (out / "cases").exists() else False:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    partial = sweep_status(out)
    assert 3 <= partial["done"] < 12
    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=300)
    st = sweep_status(out)
    assert st["done"] == 12 and st["failed"] == 0 and st["pending"] == 0
    files = [p.name for p in (out / "cases").iterdir()]
    assert sorted(f for f in files if f.endswith(".nc")) == sorted({f[:-3] + ".nc" for f in files if f.endswith(".nc")})
    assert len([f for f in files if f.endswith(".json")]) == 12  # every case exactly once
    ds = open_sweep(out)
    assert ds.sizes["case"] == 12 and len(set(ds.case.values)) == 12


def test_cluster_with_scheduler_and_two_workers(tmp_path):
    # a scheduler and two worker processes on 127.0.0.1, started here; the sweep connects with --scheduler
    pytest.importorskip("distributed")
    sched_file = tmp_path / "scheduler.json"
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1] / "src"))
    procs = [
        subprocess.Popen(
            [
                sys.executable,
                "-m",
                "distributed.cli.dask_scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--dashboard-address",
                "127.0.0.1:0",
                "--scheduler-file",
                str(sched_file),
            ],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    ]
    try:
        deadline = time.time() + 60
        while not sched_file.exists() and time.time() < deadline:
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        for _ in range(2):
            procs.append(
                subprocess.Popen(
                    [
                        sys.executable,
                        "-m",
                        "distributed.cli.dask_worker",
                        address,
                        "--nthreads",
                        "1",
                        "--host",
                        "127.0.0.1",
                        "--no-dashboard",
                    ],
                    env=env,
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL,
                )
            )
        from distributed import Client

        with Client(address, timeout=30) as c:
            c.wait_for_workers(2, timeout=60)
        ds = sweep(SMALL, tmp_path / "out", scheduler=address)
        assert ds.sizes["case"] == 4
        ref = sweep(SMALL, tmp_path / "ref", workers=0)
        assert np.array_equal(ds.mu_max.values, ref.mu_max.values)
    finally:
        for p in procs[::-1]:
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def test_local_cluster_and_cli_status(tmp_path, capsys):
    from wheelrail.cli import main

    spec = tmp_path / "s.toml"
    _write_spec(spec, 3)
    assert (
        main(
            [
                "sweep",
                str(spec),
                "--out",
                str(tmp_path / "o"),
                "--workers",
                "2",
                "--plot",
                str(tmp_path / "p.png"),
                "--x",
                "speed_kmh",
                "--y",
                "max_creepage_pct",
            ]
        )
        == 0
    )
    capsys.readouterr()
    assert main(["sweep", "--status", str(tmp_path / "o"), "--json"]) == 0
    st = json.loads(capsys.readouterr().out)
    assert st["done"] == 3 and st["pending"] == 0
    assert (tmp_path / "p.png").stat().st_size > 5000


def test_a_sweep_of_closed_loop_stops(tmp_path, monkeypatch):
    monkeypatch.setenv("WHEELRAIL_CACHE", str(tmp_path / "maps"))
    spec = {
        "kind": "stop",
        "base": {"demand_mps2": 0.6, "nx": 30, "ny": 8, "model": "polach", "params": "dry"},
        "vary": {"speed_kmh": [40.0, 60.0], "controller": ["wsp", "ideal"]},
    }
    ds = sweep(spec, tmp_path / "s", workers=0)
    assert ds.sizes["case"] == 4 and set(ds.controller.values) == {"wsp", "ideal"}
    d = ds.stopping_distance_m.values
    assert np.all(np.isfinite(d)) and np.all(d > 0)
    fast = ds.speed_kmh.values == 60.0
    assert d[fast].min() > d[~fast].max()  # from a higher speed the stop is longer
    assert sweep_status(tmp_path / "s")["done"] == 4
    idx = [ln for ln in (tmp_path / "s" / "index.csv").read_text().splitlines() if not ln.startswith("#")][0]
    assert "stopping_distance_m" in idx and "controller" in idx
    with pytest.raises(InputError, match="unknown field 'programme'"):
        SweepSpec({"kind": "stop", "vary": {"programme": ["sine"]}})


def test_batch_size_follows_the_measured_case_time_and_keeps_the_workers_busy():
    from wheelrail.studies.runner import IN_FLIGHT_PER_WORKER, TARGET_TASK_S, batch_size

    assert batch_size([], 100, 2) == 1  # nothing measured yet: one case per task
    assert batch_size([0.025, 0.03, 0.02], 1000, 2) == int(TARGET_TASK_S / 0.025)  # ~0.5 s of cases
    assert batch_size([2.0], 1000, 2) == 1  # long cases run alone
    # never so large that fewer than IN_FLIGHT_PER_WORKER tasks per worker remain
    assert batch_size([0.001], 40, 2) == 40 // (IN_FLIGHT_PER_WORKER * 2)
    assert batch_size([0.001], 3, 2) == 1
    assert batch_size([None, 0.05], 0, 2) == 1


def test_batched_local_cluster_gives_the_serial_results(tmp_path):
    # 12 short cases on two local workers, batched after the first measured ones: the same numbers, every case
    # stored on its own
    pytest.importorskip("distributed")
    spec = {"name": "batched", "base": dict(SMALL["base"]), "vary": {"speed_kmh": [150.0 + 10 * i for i in range(12)]}}
    par = sweep(spec, tmp_path / "par", workers=2)
    ser = sweep(spec, tmp_path / "ser", workers=0)
    assert par.sizes["case"] == 12
    assert np.array_equal(par.mu_max.values, ser.mu_max.values)
    assert len(list((tmp_path / "par" / "cases").glob("*.nc"))) == 12


def test_worker_tasks_run_the_kernel_on_one_thread_and_leave_the_environment_alone(tmp_path):
    # the workers share the cores already: a worker's task sets numba's thread count of its own thread to 1 (the
    # ECF kernel then runs serially); NUMBA_NUM_THREADS is left as it was, since numba refuses to see it change
    # once its threads run (a sweep in the same process followed by a new compilation would fail)
    import threading

    import numba

    from wheelrail.studies.runner import WORKER_CONFIG, run_cases
    from wheelrail.tangential.ecf import kernel_threads

    before = os.environ.get("NUMBA_NUM_THREADS")
    seen = {}

    def task():
        run_cases([], str(tmp_path))
        seen["threads"] = kernel_threads()

    t = threading.Thread(target=task)
    t.start()
    t.join()
    assert seen["threads"] == 1
    assert kernel_threads() == numba.get_num_threads()  # this thread's count is untouched
    assert os.environ.get("NUMBA_NUM_THREADS") == before
    assert not any("NUMBA" in k for k in WORKER_CONFIG)


def test_worker_settings_are_settings_dask_knows():
    # a misspelt key would be accepted by dask.config.set and silently do nothing: each must be one of Dask's own
    # (its defaults, loaded with distributed, hold every key), and the intervals must parse as times
    import dask
    import distributed  # noqa: F401 (loads distributed's defaults into dask.config)
    from dask.utils import parse_timedelta

    from wheelrail.studies.runner import WORKER_CONFIG

    for key, value in WORKER_CONFIG.items():
        assert dask.config.get(key, default=KeyError) is not KeyError, key
        if key.endswith("interval"):
            assert 0 < parse_timedelta(value) <= 5
