"""The result store of a sweep: one netCDF + one JSON file per case, written atomically, and ``index.csv``.

A case counts as finished only when its JSON exists, and the JSON is written after the netCDF is in place, so a
run killed at any moment (even by SIGKILL) never leaves a partial file that looks finished. A case that raised is
recorded in ``cases/<id>.failed.json`` with its error.
"""

from __future__ import annotations

import json
from pathlib import Path

from wheelrail._io import ensure_directory, write_atomic
from wheelrail.errors import InputError
from wheelrail.studies.spec import KINDS, SweepSpec, case_id, field_units

__all__ = ["prepare", "case_state", "sweep_status", "write_index", "open_sweep", "METRICS", "metrics"]

METRICS = KINDS["braking"][1]


def metrics(summary: dict, kind: str = "braking") -> dict:
    """The scalar metrics of a summary stored per case."""
    if kind == "stop":
        m = {k: summary[k] for k in KINDS["stop"][1] if k in summary}
        m["n_locked_axles"] = len(summary["locked_axles"])
        return m
    m = {k: summary[k] for k in ("mu_max", "T_max_C", "converged_fraction")}
    for p in "ABCDE":
        pt = summary["points"].get(p)
        for q in ("mu", "creepage_pct", "T_max_C"):
            m[f"{q}_{p}"] = None if pt is None else pt[q]
    return m


def prepare(out: Path, spec: SweepSpec) -> None:
    """Create the store and record its spec; a directory of another spec is refused."""
    ensure_directory(out / "cases")
    spec_file = out / "spec.json"
    text = json.dumps(spec.to_dict(), indent=1, sort_keys=True)
    if spec_file.exists() and spec_file.read_text() != text:
        raise InputError(f"{out} holds the results of a different sweep spec; use another --out directory")
    write_atomic(spec_file, text)


def case_state(out: Path, cases: list[dict], kind: str = "braking"):
    """(done, failed, pending) lists of case fields."""
    done, failed, pending = [], [], []
    d = out / "cases"
    for f in cases:
        cid = case_id(f, kind)
        if (d / f"{cid}.json").exists():
            done.append(f)
        elif (d / f"{cid}.failed.json").exists():
            failed.append(f)
        else:
            pending.append(f)
    return done, failed, pending


def write_dataset(out: Path, cid: str, dataset_writer) -> None:
    """Store a case's netCDF (first: a case is finished only once :func:`write_record` has run too)."""
    write_atomic(out / "cases" / f"{cid}.nc", dataset_writer)


def write_record(out: Path, cid: str, record: dict) -> None:
    """Store the JSON record that marks a case finished (after its netCDF)."""
    cases = out / "cases"
    (cases / f"{cid}.failed.json").unlink(missing_ok=True)
    write_atomic(cases / f"{cid}.json", json.dumps(record, indent=1, sort_keys=True))


def write_failed(out: Path, cid: str, record: dict) -> None:
    write_atomic(out / "cases" / f"{cid}.failed.json", json.dumps(record, indent=1, sort_keys=True))


def sweep_status(out: str | Path) -> dict:
    """Counts and lists of done, failed and pending cases of a sweep directory."""
    out = Path(out)
    spec_file = out / "spec.json"
    if not spec_file.exists():
        raise InputError(f"{out} is not a sweep directory (no spec.json)")
    data = json.loads(spec_file.read_text())
    spec = SweepSpec({k: data[k] for k in ("name", "kind", "base", "vary", "zip") if k in data}, str(spec_file))
    done, failed, pending = case_state(out, spec.cases(), spec.kind)
    errors = {}
    for f in failed:
        cid = case_id(f, spec.kind)
        rec = json.loads((out / "cases" / f"{cid}.failed.json").read_text())
        errors[cid] = rec.get("error", "")
    return {
        "name": spec.name,
        "total": len(done) + len(failed) + len(pending),
        "done": len(done),
        "failed": len(failed),
        "pending": len(pending),
        "errors": errors,
    }


def _records(out: Path) -> list[dict]:
    recs = []
    for p in sorted((out / "cases").glob("*.json")):
        if p.name.endswith(".failed.json") or p.name.startswith("."):
            continue
        recs.append(json.loads(p.read_text()))
    return sorted(recs, key=lambda r: r["case"])


def _kind(out: Path) -> str:
    spec_file = out / "spec.json"
    return json.loads(spec_file.read_text()).get("kind", "braking") if spec_file.exists() else "braking"


def write_index(out: Path) -> None:
    """``index.csv``: one row per finished case, the fields then the metrics (the names carry their units, as in
    the spec: ``speed_kmh``, ``T_max_C``)."""
    fields, mets = KINDS[_kind(out)]
    cols = ["case", *fields, *mets, "runtime_s"]
    lines = [",".join(cols)]
    for r in _records(out):
        vals = [r["case"]] + [r["fields"][k] for k in fields] + [r["metrics"].get(m) for m in mets]
        vals.append(r["meta"]["runtime_s"])
        lines.append(",".join("" if v is None else str(v) for v in vals))
    write_atomic(out / "index.csv", "\n".join(lines) + "\n")


def open_sweep(out: str | Path):
    """The finished cases of a sweep directory as an xarray Dataset (dimension ``case``)."""
    import numpy as np
    import xarray as xr

    out = Path(out)
    if not (out / "cases").is_dir():
        raise InputError(f"{out} is not a sweep directory")
    recs = _records(out)
    kind = _kind(out)
    ds = xr.Dataset(coords={"case": [r["case"] for r in recs]})
    for k, (unit, desc) in field_units(kind).items():
        vals = [r["fields"][k] for r in recs]
        is_num = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals) and vals
        arr = np.array(vals, dtype=None if is_num or all(isinstance(v, bool) for v in vals) else object)
        ds = ds.assign_coords({k: ("case", arr)})
        ds[k].attrs.update(units=unit, long_name=desc)
    for m in KINDS[kind][1]:
        vals = [np.nan if r["metrics"].get(m) is None else r["metrics"][m] for r in recs]
        ds[m] = ("case", np.array(vals, float))
    ds.attrs["status"] = json.dumps(sweep_status(out)) if (out / "spec.json").exists() else ""
    return ds
