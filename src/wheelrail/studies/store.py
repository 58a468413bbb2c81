"""The result store of a sweep: one netCDF + one JSON file per case, written atomically, and ``index.csv``.

A case counts as finished only when its JSON record reads back, names the case, and the SHA-256 checksums it
recorded for its files (written after the netCDF is in place) match the files: a run killed at any moment (even
by SIGKILL) never leaves a partial file that looks finished, and a file damaged later is found, reported by
:func:`sweep_status` and run again. A case that raised is recorded in ``cases/<id>.failed.json`` with its error.
One writer at a time: :func:`store_lock` holds ``.lock`` in the directory while a sweep runs.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from wheelrail._io import directory_lock, ensure_directory, file_sha256, to_json, write_atomic
from wheelrail.errors import InputError
from wheelrail.studies.spec import KINDS, SweepSpec, case_id, field_units

__all__ = [
    "prepare",
    "case_state",
    "sweep_status",
    "write_index",
    "stored_stats",
    "adopt_record",
    "open_sweep",
    "store_lock",
    "METRICS",
    "metrics",
]

METRICS = KINDS["braking"][1]


def metrics(summary: dict, kind: str = "braking") -> dict:
    """The scalar metrics of a summary stored per case.

    Parameters
    ----------
    summary : dict
        A braking or stop summary.
    kind : {"braking", "stop"}

    Returns
    -------
    dict
        Metric name -> value (:data:`KINDS`' metrics).
    """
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


def _read_json(path: Path):
    """The parsed JSON object of a file, or (None, reason) when it cannot be read or is damaged."""
    try:
        data = json.loads(path.read_text())
    except OSError as exc:
        return None, f"unreadable ({exc.strerror or exc})"
    except (ValueError, UnicodeDecodeError) as exc:
        return None, f"damaged ({type(exc).__name__})"
    if not isinstance(data, dict):
        return None, "damaged (not a JSON object)"
    return data, ""


def _record_digest(record: dict) -> str:
    """Checksum of a record's own content (all but this checksum), so that an edited value is found too."""
    body = {k: v for k, v in record.items() if k != "record_sha256"}
    return hashlib.sha256(to_json(body, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


#: verified records of this process, by the stats of the record and its files: a sweep checks its store several
#: times (state, index, dataset, status) and each check of an unchanged case is then a few stat calls
_VERIFIED: dict = {}


def _stats(paths):
    out = []
    for p in paths:
        try:
            st = p.stat()
        except OSError:
            return None
        out.append((str(p), st.st_mtime_ns, st.st_size, st.st_ino))
    return tuple(out)


def verified_record(out: Path, cid: str):
    """A finished case's record if it is complete and intact, else (None, why not)."""
    d = out / "cases"
    key = _stats([d / f"{cid}.json"])
    hit = _VERIFIED.get(key) if key else None
    if hit is not None:
        rec, files_key = hit
        if _stats([d / name for name in rec["files"]]) == files_key:
            return rec, ""
    rec, why = _verified_record(d, cid)
    if rec is not None and key is not None:
        # the record's stats from before it was read: a change while it was checked is not cached
        _remember(rec, (*key, *(_stats([d / name for name in rec["files"]]) or (None,))))
    return rec, why


def _case_stats(d: Path, cid: str, rec: dict):
    """The stats of a case's record (first) and of its files, or None if one is missing."""
    return _stats([d / f"{cid}.json", *(d / name for name in rec.get("files", {}))])


def _remember(rec: dict, stats) -> None:
    """Cache a verified (or just written) record by the stats of its JSON and its files (:func:`_case_stats`)."""
    if stats is not None and None not in stats:
        if len(_VERIFIED) > 100_000:
            _VERIFIED.clear()
        _VERIFIED[stats[:1]] = (rec, stats[1:])


def _verified_record(d: Path, cid: str):
    rec, why = _read_json(d / f"{cid}.json")
    if rec is None:
        return None, why
    files = rec.get("files")
    if rec.get("case") != cid or rec.get("status") != "done" or not isinstance(files, dict) or not files:
        return None, "damaged (not a complete case record)"
    if rec.get("record_sha256") != _record_digest(rec):
        return None, "damaged (the record does not match its checksum)"
    for name, digest in files.items():
        f = d / name
        try:
            ok = f.is_file() and file_sha256(f) == digest
        except OSError:
            ok = False
        if not ok:
            return None, f"{name} is missing or does not match its checksum"
    return rec, ""


def prepare(out: Path, spec: SweepSpec) -> None:
    """Create the store and record its spec; a directory of another spec is refused, a damaged spec.json
    replaced (with a warning: the cases' identities do not depend on it).

    Parameters
    ----------
    out : Path
        The sweep's directory.
    spec : SweepSpec
    """
    ensure_directory(out / "cases")
    spec_file = out / "spec.json"
    text = json.dumps(spec.to_dict(), indent=1, sort_keys=True)
    if spec_file.exists():
        old, why = _read_json(spec_file)
        if old is None:
            import warnings

            from wheelrail.errors import WheelRailWarning

            warnings.warn(f"{spec_file} was {why}; written again from the spec given", WheelRailWarning, stacklevel=2)
        elif json.dumps(old, indent=1, sort_keys=True) != text:
            raise InputError(f"{out} holds the results of a different sweep spec; use another --out directory")
    write_atomic(spec_file, text)
    _add_run(out)


def _add_run(out: Path) -> None:
    """Append this run's provenance (version, date, command) to ``provenance.json`` of the store: one record per
    run of the sweep (a resumed sweep is a second run)."""
    from wheelrail.provenance import record

    old, _ = _read_json(out / "provenance.json")
    runs = old.get("runs", []) if isinstance(old, dict) else []
    runs.append(record(title="wheelrail sweep"))
    write_atomic(out / "provenance.json", to_json({"runs": runs}, indent=1))


def provenance_lines(out: Path) -> list[str]:
    """``#`` lines naming the version and command of the store's runs (the head of ``index.csv``)."""
    data, _ = _read_json(out / "provenance.json")
    runs = data.get("runs", []) if isinstance(data, dict) else []
    return [f"# wheelrail {r.get('version')}, {r.get('created_utc')}: {r.get('command')}" for r in runs[-3:]]


def store_lock(out: Path):
    """Hold the store's lock (``out/.lock``, see :func:`wheelrail._io.directory_lock`) while writing.

    Parameters
    ----------
    out : Path
        The sweep's directory.

    Returns
    -------
    contextmanager
    """
    return directory_lock(out, "sweep")


def case_state(out: Path, cases: list[dict], kind: str = "braking", ids: list[str] | None = None):
    """Where each case stands.

    Parameters
    ----------
    out : Path
        The sweep's directory.
    cases : list of dict
        The spec's cases (their fields).
    kind : {"braking", "stop"}
    ids : list of str, optional
        The cases' identities, when known (default: computed).

    Returns
    -------
    tuple
        (done, failed, pending): lists of case fields, and damaged: {case id: reason} of the cases whose files were
        damaged (they are pending again).
    """
    done, failed, pending, damaged = [], [], [], {}
    d = out / "cases"
    for k, f in enumerate(cases):
        cid = ids[k] if ids is not None else case_id(f, kind)
        if (d / f"{cid}.json").exists():
            rec, why = verified_record(out, cid)
            if rec is not None:
                done.append(f)
                continue
            damaged[cid] = why
        if (d / f"{cid}.failed.json").exists():
            rec, why = _read_json(d / f"{cid}.failed.json")
            if rec is not None:
                failed.append(f)
                continue
            damaged[cid] = f"failure record {why}"
        pending.append(f)
    return done, failed, pending, damaged


def write_dataset(out: Path, cid: str, dataset_writer) -> None:
    """Store a case's netCDF (first: a case is finished only once :func:`write_record` has run too)."""
    write_atomic(out / "cases" / f"{cid}.nc", dataset_writer)


def write_record(out: Path, cid: str, record: dict) -> dict:
    """Store the JSON record that marks a case finished (after its netCDF), with the netCDF's checksum; returns
    the record as stored."""
    cases = out / "cases"
    record = {**record, "files": {f"{cid}.nc": file_sha256(cases / f"{cid}.nc")}}
    record["record_sha256"] = _record_digest(record)
    (cases / f"{cid}.failed.json").unlink(missing_ok=True)
    text = to_json(record, indent=1, sort_keys=True)
    write_atomic(cases / f"{cid}.json", text)
    # this process knows what it wrote: its later checks of the case (index, dataset, status) are stat calls
    stored = json.loads(text)
    _remember(stored, _case_stats(cases, cid, stored))
    return stored


def stored_stats(out: Path, cid: str, record: dict):
    """The stats (modification time, size, inode) of a stored case's record and files as this process sees them
    (what :func:`adopt_record` compares).

    Parameters
    ----------
    out : Path
    cid : str
        The case's identity.
    record : dict
        Its record (naming its files).

    Returns
    -------
    list or None
    """
    return _as_seen(_case_stats(out / "cases", cid, record))


def _as_seen(st):
    """:func:`_case_stats` without the paths, as lists (what travels from a worker in a record)."""
    return None if st is None else [list(x[1:]) for x in st]


def adopt_record(out: Path, cid: str, record: dict, seen) -> bool:
    """Take a record another process (a worker) stored and verified as verified here, if its record's and files'
    stats here are those the writer saw right after writing (``seen``, from :func:`stored_stats`): then they are
    the files it wrote, and reading them back would only repeat its checks.

    Parameters
    ----------
    out : Path
    cid : str
    record : dict
    seen : list
        The stats the writer saw (:func:`stored_stats`).

    Returns
    -------
    bool
        Whether it was adopted.
    """
    st = _case_stats(out / "cases", cid, record)
    if not seen or st is None or _as_seen(st) != [list(x) for x in seen]:
        return False
    _remember(record, st)
    return True


def write_failed(out: Path, cid: str, record: dict) -> None:
    write_atomic(out / "cases" / f"{cid}.failed.json", to_json(record, indent=1, sort_keys=True))


def sweep_status(out: str | Path) -> dict:
    """Counts and lists of done, failed, pending and damaged cases of a sweep directory.

    A damaged ``spec.json`` is reported (``damaged["spec.json"]``) with the intact finished cases counted; the
    next run with the spec writes it again.

    Parameters
    ----------
    out : str or Path
        The sweep's directory.

    Returns
    -------
    dict
        ``name``, ``total``, ``done``, ``failed``, ``pending`` (counts; None where a damaged spec hides them),
        ``errors`` (case -> message) and ``damaged`` (case or file -> why).
    """
    out = Path(out)
    spec_file = out / "spec.json"
    if not spec_file.exists():
        raise InputError(f"{out} is not a sweep directory (no spec.json)")
    data, why = _read_json(spec_file)
    try:
        if data is None:
            raise InputError(why)
        spec = SweepSpec({k: data[k] for k in ("name", "kind", "base", "vary", "zip") if k in data}, str(spec_file))
    except InputError as exc:
        return {
            "name": None,
            "total": None,
            "done": len(_records(out)),
            "failed": None,
            "pending": None,
            "errors": {},
            "damaged": {"spec.json": f"{exc}; run the sweep again with its SPEC to repair it"},
        }
    return _status(out, spec)


def _status(out: Path, spec: SweepSpec, ids: list[str] | None = None) -> dict:
    """:func:`sweep_status` of a store whose spec is known (``ids``: its cases' identities, if known)."""
    cases = spec.cases()
    ids = ids if ids is not None else [case_id(f, spec.kind) for f in cases]
    done, failed, pending, damaged = case_state(out, cases, spec.kind, ids)
    errors = {}
    by_fields = {id(f): cid for f, cid in zip(cases, ids)}
    for f in failed:
        cid = by_fields[id(f)]
        rec, _ = _read_json(out / "cases" / f"{cid}.failed.json")
        errors[cid] = str(rec.get("error", ""))
    return {
        "name": spec.name,
        "total": len(done) + len(failed) + len(pending),
        "done": len(done),
        "failed": len(failed),
        "pending": len(pending),
        "errors": errors,
        "damaged": damaged,
    }


def _records(out: Path) -> list[dict]:
    """The intact finished records of the store (damaged ones are left out; :func:`sweep_status` names them)."""
    recs = []
    for p in sorted((out / "cases").glob("*.json")):
        if p.name.endswith(".failed.json") or p.name.startswith("."):
            continue
        rec, _ = verified_record(out, p.name[: -len(".json")])
        if rec is not None:
            recs.append(rec)
    return sorted(recs, key=lambda r: r["case"])


def _kind(out: Path) -> str:
    data, _ = _read_json(out / "spec.json")
    return str(data.get("kind", "braking")) if data is not None else "braking"


def write_index(out: Path) -> None:
    """Write ``index.csv``: one row per finished case, the fields then the metrics (the names carry their units, as
    in the spec: ``speed_kmh``, ``T_max_C``).

    Parameters
    ----------
    out : Path
        The sweep's directory.
    """
    fields, mets = KINDS[_kind(out)]
    cols = ["case", *fields, *mets, "runtime_s"]
    lines = [*provenance_lines(out), ",".join(cols)]
    for r in _records(out):
        vals = [r["case"]] + [r["fields"][k] for k in fields] + [r["metrics"].get(m) for m in mets]
        vals.append(r["meta"]["runtime_s"])
        lines.append(",".join("" if v is None else str(v) for v in vals))
    write_atomic(out / "index.csv", "\n".join(lines) + "\n")


def open_sweep(out: str | Path, _status_of: tuple | None = None):
    """The finished cases of a sweep directory as an xarray Dataset.

    Parameters
    ----------
    out : str or Path
        The sweep's directory.
    _status_of : tuple, optional
        The spec and case identities, when the caller knows them (internal).

    Returns
    -------
    xarray.Dataset
        Dimension ``case``: each case's fields and metrics.
    """
    import numpy as np
    import xarray as xr

    out = Path(out)
    if not (out / "cases").is_dir():
        raise InputError(f"{out} is not a sweep directory")
    recs = _records(out)
    kind = _kind(out)
    coords = {"case": [r["case"] for r in recs]}
    for k, (unit, desc) in field_units(kind).items():
        vals = [r["fields"][k] for r in recs]
        is_num = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals) and vals
        arr = np.array(vals, dtype=None if is_num or all(isinstance(v, bool) for v in vals) else object)
        coords[k] = ("case", arr, {"units": unit, "long_name": desc})
    data = {}
    for m in KINDS[kind][1]:
        vals = [np.nan if r["metrics"].get(m) is None else r["metrics"][m] for r in recs]
        data[m] = ("case", np.array(vals, float))
    if _status_of is not None:
        status = json.dumps(_status(out, *_status_of))
    else:
        status = json.dumps(sweep_status(out)) if (out / "spec.json").exists() else ""
    # one constructor call (adding the variables one by one re-aligns the growing dataset each time)
    return xr.Dataset(data, coords=coords, attrs={"status": status})
