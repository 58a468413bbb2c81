"""The result store verifies what it reuses (issue 11): checksums, damaged files, input-file identity, one writer."""

import json
import random

import pytest

from wheelrail.errors import InputError, WheelRailWarning
from wheelrail.studies import case_id, sweep, sweep_status
from wheelrail.studies.runner import check_scheduler, check_workers
from wheelrail.studies.store import store_lock

SMALL = {
    "name": "t",
    "base": {"duration_s": 1.0, "time_step_s": 0.1, "nx": 30, "ny": 8},
    "vary": {"speed_kmh": [200.0, 300.0], "max_creepage_pct": [2.0, 10.0]},
}


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    out = tmp_path_factory.mktemp("store") / "s"
    sweep(SMALL, out, workers=0)
    return out


def _copy(src, dst):
    import shutil

    shutil.copytree(src, dst)
    return dst


def _truncate(path, n=40):
    data = path.read_bytes()
    path.write_bytes(data[: min(n, len(data) // 2)])


def test_every_finished_case_records_the_checksum_of_its_data(finished):
    for rec in (finished / "cases").glob("*.json"):
        data = json.loads(rec.read_text())
        assert set(data["files"]) == {f"{data['case']}.nc"} and len(data["files"][f"{data['case']}.nc"]) == 64


@pytest.mark.parametrize("what", ["nc", "json"])
def test_a_damaged_case_is_reported_and_run_again(finished, tmp_path, what):
    out = _copy(finished, tmp_path / "s")
    victim = sorted((out / "cases").glob(f"*.{what}"))[0]
    cid = victim.name.split(".")[0]
    _truncate(victim)
    st = sweep_status(out)
    assert st["done"] == 3 and st["pending"] == 1 and cid in st["damaged"]
    ds = sweep(SMALL, out, workers=0)
    assert ds.sizes["case"] == 4 and sweep_status(out)["damaged"] == {}


def test_an_edited_value_in_a_record_is_found(finished, tmp_path):
    out = _copy(finished, tmp_path / "s")
    victim = sorted((out / "cases").glob("*.json"))[0]
    rec = json.loads(victim.read_text())
    rec["metrics"]["mu_max"] = 0.5
    victim.write_text(json.dumps(rec))
    assert "record does not match" in sweep_status(out)["damaged"][victim.stem]


def test_a_bit_flip_in_the_data_is_found(finished, tmp_path):
    out = _copy(finished, tmp_path / "s")
    victim = sorted((out / "cases").glob("*.nc"))[0]
    data = bytearray(victim.read_bytes())
    data[len(data) // 2] ^= 0x01
    victim.write_bytes(bytes(data))
    assert "checksum" in sweep_status(out)["damaged"][victim.stem]


def test_a_damaged_spec_is_reported_by_status_and_rewritten_by_a_run(finished, tmp_path):
    out = _copy(finished, tmp_path / "s")
    _truncate(out / "spec.json")
    st = sweep_status(out)
    assert st["total"] is None and st["done"] == 4 and "spec.json" in st["damaged"]
    with pytest.warns(WheelRailWarning, match="spec.json was damaged"):
        sweep(SMALL, out, workers=0)
    assert sweep_status(out)["done"] == 4


def test_a_damaged_failure_record_is_run_again(tmp_path, monkeypatch):
    from wheelrail.errors import ConvergenceError
    from wheelrail.simulation.braking import BrakingSimulation

    def fails(self, *a, **k):  # a case that fails at run time (a spec's set-ups are checked when it is loaded)
        raise ConvergenceError("the temperature iteration did not converge")

    monkeypatch.setattr(BrakingSimulation, "run", fails)
    spec = {**SMALL, "vary": {"speed_kmh": [200.0]}}
    out = tmp_path / "f"
    sweep(spec, out, workers=0)  # the case fails and is recorded
    failed = list((out / "cases").glob("*.failed.json"))
    assert len(failed) == 1 and sweep_status(out)["failed"] == 1
    _truncate(failed[0])
    st = sweep_status(out)
    assert st["failed"] == 0 and st["pending"] == 1 and "failure record" in next(iter(st["damaged"].values()))


def test_an_edited_input_file_makes_a_new_case(tmp_path):
    prog = tmp_path / "prog.csv"
    prog.write_text("time [s],creepage [%]\n0,0\n1,5\n")
    fields = {"programme": str(prog), "speed_kmh": 300.0}
    before = case_id(fields)
    prog.write_text("time [s],creepage [%]\n0,0\n1,6\n")
    assert case_id(fields) != before
    assert case_id({"programme": "sine", "speed_kmh": 300.0}) == case_id({"speed_kmh": 300.0, "programme": "sine"})


def test_one_writer_per_store(tmp_path):
    out = tmp_path / "s"
    out.mkdir()
    with store_lock(out):
        with pytest.raises(InputError, match="being written by another sweep"):
            sweep(SMALL, out, workers=0)
    sweep({**SMALL, "vary": {"speed_kmh": [200.0]}}, out, workers=0)  # the lock is released with its holder


@pytest.mark.parametrize("n", [-1, 10**6, 2.5, True])
def test_worker_counts_are_bounded(n):
    with pytest.raises(InputError, match="workers="):
        check_workers(n)


@pytest.mark.parametrize("address", ["nonsense", "http://127.0.0.1:8787", "tcp://host", "tcp://h:99999", ""])
def test_scheduler_addresses_are_checked_before_connecting(address):
    with pytest.raises(InputError, match="scheduler address"):
        check_scheduler(address)
    assert check_scheduler("127.0.0.1:8786") == "tcp://127.0.0.1:8786"


def test_random_damage_never_counts_a_damaged_case_as_done(finished, tmp_path):
    rng = random.Random(11)
    for trial in range(8):
        out = _copy(finished, tmp_path / f"s{trial}")
        files = sorted(p for p in (out / "cases").iterdir() if p.is_file())
        hit = rng.sample(files, 2)
        for f in hit:
            data = bytearray(f.read_bytes())
            how = rng.choice(["truncate", "flip", "garbage", "delete"])
            if how == "truncate":
                f.write_bytes(bytes(data[: rng.randrange(len(data))]))
            elif how == "flip":
                i = rng.randrange(len(data))
                data[i] ^= 1 << rng.randrange(8)
                f.write_bytes(bytes(data))
            elif how == "garbage":
                f.write_bytes(bytes(rng.randrange(256) for _ in range(rng.randrange(1, 200))))
            else:
                f.unlink()
        st = sweep_status(out)
        damaged_ids = {f.name.split(".")[0] for f in hit}
        assert st["done"] == 4 - len(damaged_ids)
        assert st["done"] + st["pending"] == 4
        ds = sweep(SMALL, out, workers=0)  # a re-run repairs the store
        assert ds.sizes["case"] == 4 and sweep_status(out)["done"] == 4


def test_a_sweep_does_not_read_back_what_it_wrote(tmp_path, monkeypatch):
    """The process that writes a case remembers it verified (by the stats of its files): the index, the dataset
    and the status after the run read no case back (their cost would otherwise follow the last case, serially)."""
    import wheelrail.studies.store as store

    real, reread = store._verified_record, []

    def spy(d, cid):
        rec, why = real(d, cid)
        if rec is not None:
            reread.append(cid)
        return rec, why

    monkeypatch.setattr(store, "_verified_record", spy)
    ds = sweep(SMALL, tmp_path / "s", workers=0)
    assert ds.sizes["case"] == 4 and reread == []


def test_what_this_process_wrote_is_checked_again_once_changed(tmp_path):
    out = tmp_path / "s"
    sweep(SMALL, out, workers=0)
    victim = sorted((out / "cases").glob("*.nc"))[0]
    data = bytearray(victim.read_bytes())
    data[len(data) // 2] ^= 0x01
    victim.write_bytes(bytes(data))  # in place: the same size and inode, another modification time
    assert "checksum" in sweep_status(out)["damaged"][victim.stem]


def test_a_case_a_worker_stored_is_adopted_only_with_the_stats_it_saw(tmp_path, monkeypatch):
    """The client takes a worker's case as verified without reading it back when the record's and the files'
    stats are those the worker saw after writing; a file changed since then is read and checked again."""
    import wheelrail.studies.store as store
    from wheelrail.studies.runner import STORED_KEY, run_case
    from wheelrail.studies.spec import SweepSpec

    out = tmp_path / "s"
    spec = SweepSpec(SMALL)
    store.prepare(out, spec)
    fields = spec.cases()[0]
    rec = run_case(fields, str(out))
    seen = rec.pop(STORED_KEY)
    assert rec == json.loads((out / "cases" / f"{rec['case']}.json").read_text())  # the record as stored
    reread = []
    real = store._verified_record
    monkeypatch.setattr(store, "_verified_record", lambda d, cid: (reread.append(cid), real(d, cid))[1])
    store._VERIFIED.clear()  # as in the client: it did not write the case
    assert store.adopt_record(out, rec["case"], rec, seen)
    assert store.verified_record(out, rec["case"])[0] == rec and reread == []
    store._VERIFIED.clear()
    nc = out / "cases" / f"{rec['case']}.nc"
    data = bytearray(nc.read_bytes())
    data[len(data) // 2] ^= 0x01
    nc.write_bytes(bytes(data))
    assert not store.adopt_record(out, rec["case"], rec, seen)
    assert store.verified_record(out, rec["case"])[0] is None and reread == [rec["case"]]
