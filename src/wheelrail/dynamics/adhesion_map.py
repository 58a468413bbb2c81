"""Tabulated adhesion μ(ξ, v, T_entry) of any tangential model: nodes placed from the model, built once, cached
on disk, its error measured, interpolated fast (docs/closed-loop.md §3).

A closed-loop stop needs the creep force of every axle at some 10⁵–10⁶ instants; evaluating ECF with its
temperature iteration each time would take minutes. The map evaluates the model once on a grid of creepage ×
vehicle speed × entry temperature and is interpolated linearly in the loop. Where the nodes go is decided by the
model: starting from a few nodes per axis, every interval whose midpoint plane (the model evaluated at the
midpoint, at all nodes of the other two axes) differs from the interpolation by more than the tolerance is split,
until none does. So the nodes crowd where μ changes fastest — the wet set's water-film transition in temperature,
the peaks in creepage, the low speeds — and stay sparse where the curve is smooth. The error is then measured,
not assumed: at random points in every stratum of creepage × speed × temperature (:meth:`AdhesionMap.check`), and
after a stop along the states it visited (:func:`error_along`). :class:`DirectModel` evaluates the model itself at
any state, for those checks and for the stop's direct mode.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
import zipfile
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from wheelrail import __version__
from wheelrail._io import cache_folder, ensure_directory, write_atomic
from wheelrail.errors import ConvergenceError, InputError
from wheelrail.simulation.setup import ContactSetup, ModelSetup
from wheelrail.tangential.result import combine
from wheelrail.tangential.state import RollingState

__all__ = ["AdhesionMap", "MapAxes", "DirectModel", "build_map", "cache_directory", "error_along", "STRATA"]

#: the creepage a locked wheel slides at: the largest creepage the model is evaluated at with a rotating wheel
LOCKED_CREEPAGE = 0.99
#: creepage nodes to start from (refinement adds where the curve needs them)
_XI0 = (0.0, 0.001, 0.002, 0.004, 0.006, 0.008, 0.01, 0.0125, 0.015, 0.02, 0.025, 0.03, 0.04, 0.05, 0.06, 0.08, 0.1,
        0.13, 0.16, 0.2, 0.25, 0.3, 0.4, 0.55, 0.75, 1.0)  # fmt: skip
#: speed nodes to start from [m/s] (between the stop speed and the top speed of the stop): a geometric series of
#: ratio ``_V_RATIO`` from the stop speed up to ``_V_GEOMETRIC``, then these
_V0 = (10.0, 15.0, 20.0, 30.0, 40.0, 55.0, 70.0, 85.0, 100.0, 115.0)
_V_RATIO = 1.5
_V_GEOMETRIC = 10.0
#: entry-temperature nodes to start from, above the ambient [K]
_DT0 = (0.0, 10.0, 25.0, 45.0, 70.0, 100.0, 140.0, 200.0)
#: strata of the error checks: creepage bands [-], speed bands (fractions of the top speed), temperature bands (K
#: above the first node)
STRATA = {
    "creepage": ((0.0, 0.01), (0.01, 0.03), (0.03, 0.1), (0.1, 0.3), (0.3, 1.0)),
    "speed": ((0.0, 0.15), (0.15, 0.5), (0.5, 1.0)),
    "temperature": ((0.0, 10.0), (10.0, 40.0), (40.0, 200.0)),
}
#: the shortest interval refinement makes on each axis: creepage [-], speed [m/s], temperature [K]
_MIN_WIDTH = (5e-5, 0.02, 0.2)
#: the most nodes of each axis
_MAX_NODES = (240, 64, 80)


@dataclass(frozen=True)
class MapAxes:
    """The nodes of a map and how they are refined.

    Parameters
    ----------
    creepage : tuple of float
        Creepage nodes to start from, 0 first, in [0, 1]. [-]
    speed : tuple of float, optional
        Speed nodes to start from [m/s]; default: 0.5–115 m/s, cut at the stop's top speed.
    temperature : tuple of float, optional
        Entry-temperature nodes to start from [°C]; default: the ambient and 10–200 K above it.
    tolerance : float
        Refinement splits every interval whose midpoint differs from the interpolation by more than this. [-]
    refine : bool
        Refine (default) or use the nodes as given.

    Examples
    --------
    >>> MapAxes().resolved(ambient=25.0, top_speed=300 / 3.6).speed[-1]
    83.33333333333333
    """

    creepage: tuple = _XI0
    speed: tuple | None = None
    temperature: tuple | None = None
    tolerance: float = 0.003
    refine: bool = True

    def __post_init__(self):
        for name in ("creepage", "speed", "temperature"):
            ax = getattr(self, name)
            if ax is None:
                continue
            a = np.asarray(ax, float)
            if a.ndim != 1 or a.size < 1 or np.any(np.diff(a) <= 0) or not np.all(np.isfinite(a)):
                raise InputError(f"map axis {name} must be finite and increasing")
            object.__setattr__(self, name, tuple(float(x) for x in a))
        if self.creepage[0] != 0.0 or len(self.creepage) < 3 or self.creepage[-1] > 1.0:
            raise InputError("the creepage axis starts at 0, ends at most at 1 and has at least 3 nodes")
        if self.speed is not None and self.speed[0] <= 0:
            raise InputError("map speeds must be positive [m/s]")
        if not (isinstance(self.tolerance, (int, float)) and 1e-5 <= self.tolerance <= 0.1):
            raise InputError(f"map tolerance={self.tolerance!r} must lie in [1e-5, 0.1] (|Δμ|)")
        if not isinstance(self.refine, bool):
            raise InputError(f"map refine={self.refine!r} must be true or false")

    def resolved(self, ambient: float, top_speed: float, bottom_speed: float = 0.1) -> MapAxes:
        """Axes with every node given.

        Parameters
        ----------
        ambient : float
            Where unset temperature nodes start. [°C]
        top_speed, bottom_speed : float
            The range of unset speed nodes (the bottom: the stop speed). [m/s]

        Returns
        -------
        MapAxes
        """
        speed = self.speed
        if speed is None:  # geometric at low speed, where the flash temperatures change as 1/√v
            low = bottom_speed * _V_RATIO ** np.arange(1, 64)
            inner = [v for v in low if v < _V_GEOMETRIC] + [v for v in _V0 if v >= _V_GEOMETRIC]
            inner = [float(v) for v in inner if bottom_speed * 1.05 < v < top_speed / 1.05]
            speed = (float(bottom_speed), *inner, float(top_speed))
        temperature = self.temperature
        if temperature is None:
            temperature = tuple(float(ambient) + d for d in _DT0)
        return replace(self, speed=speed, temperature=temperature)

    @classmethod
    def fixed(cls, creepage=_XI0, speed=None, temperature=None) -> MapAxes:
        """Nodes used as given (no refinement)."""
        return cls(creepage, speed, temperature, refine=False)


def cache_directory() -> Path:
    """Where maps are cached: wheelrail's cache folder ``maps`` (:func:`wheelrail._io.cache_folder`)."""
    return cache_folder("maps")


def _read_cached(path: Path, key: str):
    """(map, None) from the cache file, or (None, why it cannot be used) (None, None: there is none)."""
    if not path.exists():
        return None, None
    try:
        amap = AdhesionMap.load(path)
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, json.JSONDecodeError) as exc:
        return None, str(exc) or type(exc).__name__
    if amap.key != key:
        return None, "its key does not match"
    amap.meta["cached"] = True
    return amap, None


class DirectModel:
    """The model itself on the map's contact: μ and T_max at any (ξ, v, T_entry), as the map tabulates them (μ odd
    in ξ; a locked wheel slides at ξ = 0.99).

    Parameters
    ----------
    model : ModelSetup
    contact : ContactSetup
        Solved once, here.
    water_temperature : float, optional
        Where a temperature model's softening starts (the ambient). [°C]
    """

    def __init__(self, model: ModelSetup, contact: ContactSetup, water_temperature: float | None = 25.0):
        self.setup = model
        self.model = model.resolve()
        #: the temperature of the water on the rail, where the softening starts (None: at each entry temperature);
        #: :func:`build_map` gives its ``ambient``
        self.water_temperature = water_temperature
        nc = contact.solve()
        self.grids = [p.grid(model.nx, model.ny) for p in nc.patches]
        self.flex = [p.flexibilities for p in nc.patches]
        self.evaluations = 0

    @property
    def has_temperature(self) -> bool:
        return bool(self.model.has_temperature)

    def __call__(self, xi: float, v: float, T: float) -> tuple[float, float]:
        """(μ, T_max [°C]) at creepage ξ, speed v [m/s], entry temperature T [°C]."""
        sign = -1.0 if xi < 0 else 1.0
        xi = abs(xi)
        if xi == 0.0:
            return 0.0, T
        xi = min(xi, LOCKED_CREEPAGE)
        state = RollingState.from_creepage(v, xi)
        Tw = self.water_temperature
        tot = combine(self.model.evaluate(g, f, state, entry_temperature=T, water_temperature=Tw)
                      for g, f in zip(self.grids, self.flex))  # fmt: skip
        self.evaluations += 1
        tmax = tot.temperature_max
        return sign * tot.mu, (T if not math.isfinite(tmax) else tmax)

    def lookup(self, xi: float, v: float, T: float, step: float = 2e-4) -> tuple[float, float, float]:
        """(μ, ∂μ/∂ξ, T_max) of the model as :func:`wheelrail.dynamics._kernels.map_lookup` gives the map's.

        Parameters
        ----------
        xi : float
            Creepage (odd: negative is traction). [-]
        v : float
            Vehicle speed. [m/s]
        T : float
            Entry temperature. [°C]
        step : float
            The slope's one-sided difference, away from 0 and 0.99 (0 beyond 0.99). [-]

        Returns
        -------
        tuple of float
            μ [-], ∂μ/∂ξ [-], T_max [°C].
        """
        a = abs(xi)
        mu, tm = self(a, v, T)
        sign = -1.0 if xi < 0 else 1.0
        if a >= LOCKED_CREEPAGE:
            return sign * mu, 0.0, tm
        h = step if a + step <= LOCKED_CREEPAGE else -step
        mu2, _ = self(a + h, v, T)
        return sign * mu, (mu2 - mu) / h, tm  # μ is odd in ξ, so its slope is even


@dataclass
class AdhesionMap:
    """μ and T_max on the nodes of :class:`MapAxes`.

    Attributes
    ----------
    axes : MapAxes
        The nodes (creepage [-], speed [m/s], entry temperature [°C]).
    mu : ndarray
        μ, shape (n_creepage, n_speed, n_temperature). [-]
    T_max : ndarray
        The largest contact temperature, same shape. [°C]
    key : str
        What the map depends on, hashed (:func:`map_key`).
    meta : dict
        How it was built: ``build_time_s``, ``cached``, ``evaluations``, ``max_error``, ``check``, …
    """

    axes: MapAxes
    mu: np.ndarray
    T_max: np.ndarray
    key: str
    meta: dict = field(default_factory=dict)

    @property
    def arrays(self):
        """(creepage, speed, temperature) node arrays."""
        return tuple(np.asarray(a, float) for a in (self.axes.creepage, self.axes.speed, self.axes.temperature))

    def tables(self):
        """This map alone as the kernel's :class:`~wheelrail.dynamics._records.MapTables`."""
        return tables_of([self])

    def evaluate(self, creepage, speed, temperature):
        """Interpolated (μ, ∂μ/∂ξ, T_max), odd in ξ, clamped to the axes (beyond the last creepage node μ is held).

        Parameters
        ----------
        creepage : float or array_like
            ξ. [-]
        speed : float or array_like
            Vehicle speed. [m/s]
        temperature : float or array_like
            Entry temperature. [°C]

        Returns
        -------
        tuple of ndarray
            μ [-], ∂μ/∂ξ [-], T_max [°C], broadcast together.
        """
        from wheelrail.dynamics._kernels import map_lookup

        tab = self.tables()
        xi = np.atleast_1d(np.asarray(creepage, float))
        v = np.broadcast_to(np.asarray(speed, float), xi.shape)
        T = np.broadcast_to(np.asarray(temperature, float), xi.shape)
        out = np.array([map_lookup(tab, 0, a, b, c) for a, b, c in zip(xi, v, T)])
        mu, dmu, tmax = out.T
        if np.ndim(creepage) == 0:
            return float(mu[0]), float(dmu[0]), float(tmax[0])
        return mu, dmu, tmax

    def peak(self, speed, temperature=None):
        """Largest μ over the creepage.

        Parameters
        ----------
        speed : float
            Vehicle speed. [m/s]
        temperature : float, optional
            Entry temperature (default the first node). [°C]

        Returns
        -------
        float
            The peak adhesion. [-]
        """
        xs, vs, ts = self.arrays
        T = ts[0] if temperature is None else temperature
        mu, _, _ = self.evaluate(xs, np.full(xs.shape, speed), np.full(xs.shape, T))
        return float(np.max(mu))

    def check(self, direct: DirectModel, per_stratum: int = 4, seed: int = 20261219) -> dict:
        """The map against the model at random points of every stratum (:data:`STRATA`: creepage × speed ×
        temperature bands within the axes), with the slope's sign where the model's slope is clear (> 0.01).

        Parameters
        ----------
        direct : DirectModel
            The model the map tabulates.
        per_stratum : int
            Random points per stratum. [-]
        seed : int
            Of the points (equal seeds, equal points).

        Returns
        -------
        dict
            ``max_error``, ``points``, ``slope_sign_errors``, ``slope_points`` and ``strata`` (each stratum's bands,
            points and largest |Δμ|).
        """
        xs, vs, ts = self.arrays
        rng = np.random.default_rng(seed)
        strata = []
        worst = 0.0
        points = sign_err = sign_pts = 0
        t_bands = STRATA["temperature"] if ts.size > 1 else ((0.0, 0.0),)
        for xb in STRATA["creepage"]:
            for vb in STRATA["speed"]:
                for tb in t_bands:
                    lo = (xb[0], max(vs[0], vb[0] * vs[-1]), ts[0] + tb[0])
                    hi = (min(xb[1], xs[-1]), min(vs[-1], vb[1] * vs[-1]), min(ts[-1], ts[0] + tb[1]))
                    if hi[0] <= lo[0] or hi[1] < lo[1] or hi[2] < lo[2]:
                        continue
                    err = 0.0
                    for _ in range(per_stratum):
                        x, v, T = (float(rng.uniform(a, b)) for a, b in zip(lo, hi))
                        x = max(x, 1e-4)
                        mu_d, slope_d, _ = direct.lookup(x, v, T)
                        mu_m, slope_m, _ = self.evaluate(x, v, T)
                        err = max(err, abs(mu_m - mu_d))
                        points += 1
                        if abs(slope_d) > 0.01:
                            sign_pts += 1
                            sign_err += int(np.sign(slope_d) != np.sign(slope_m))
                    worst = max(worst, err)
                    strata.append({"creepage": list(xb), "speed_mps": [lo[1], hi[1]], "T_entry_C": [lo[2], hi[2]],
                                   "points": per_stratum, "max_error": err})  # fmt: skip
        return {
            "max_error": worst,
            "points": points,
            "slope_sign_errors": sign_err,
            "slope_points": sign_pts,
            "strata": strata,
        }

    def save(self, path) -> Path:
        """Write the map (npz: its axes, tables, key and meta), whole or not at all.

        Parameters
        ----------
        path : str or Path

        Returns
        -------
        Path
        """
        p = Path(path)
        ensure_directory(p.parent)

        def writer(tmp):
            with open(tmp, "wb") as fh:
                np.savez(
                    fh,
                    mu=self.mu,
                    T_max=self.T_max,
                    xi=self.arrays[0],
                    v=self.arrays[1],
                    T=self.arrays[2],
                    meta=np.array(json.dumps(self.meta)),
                    key=np.array(self.key),
                    tolerance=np.array(self.axes.tolerance),
                    refine=np.array(self.axes.refine),
                )

        return write_atomic(p, writer)

    @classmethod
    def load(cls, path) -> AdhesionMap:
        import io

        raw = Path(path).read_bytes()  # (np.load of a damaged file would leave it open)
        with np.load(io.BytesIO(raw), allow_pickle=False) as d:
            axes = MapAxes(tuple(d["xi"].tolist()), tuple(d["v"].tolist()), tuple(d["T"].tolist()),
                           float(d["tolerance"]), bool(d["refine"]))  # fmt: skip
            mu, tm = np.array(d["mu"]), np.array(d["T_max"])
            if mu.shape != (len(axes.creepage), len(axes.speed), len(axes.temperature)) or mu.shape != tm.shape:
                raise ValueError("the map's tables do not match its axes")
            if not (np.all(np.isfinite(mu)) and np.all(np.isfinite(tm))):
                raise ValueError("the map holds non-finite values")
            return cls(axes, mu, tm, str(d["key"]), json.loads(str(d["meta"])))


def tables_of(maps):
    """The kernel's :class:`~wheelrail.dynamics._records.MapTables` of several maps (concatenated)."""
    from wheelrail.dynamics._records import MapTables

    xs, vs, ts, mu, tm = [], [], [], [], []
    offs = {"x": [0], "v": [0], "t": [0], "m": [0]}
    for m in maps:
        x, v, t = m.arrays
        xs.append(x)
        vs.append(v)
        ts.append(t)
        mu.append(m.mu.ravel())
        tm.append(m.T_max.ravel())
        offs["x"].append(offs["x"][-1] + x.size)
        offs["v"].append(offs["v"][-1] + v.size)
        offs["t"].append(offs["t"][-1] + t.size)
        offs["m"].append(offs["m"][-1] + m.mu.size)

    def cat(parts, dtype=float):
        return np.ascontiguousarray(np.concatenate(parts).astype(dtype))

    def off(name):
        return np.asarray(offs[name][:-1], np.int64)

    def length(parts):
        return np.asarray([p.size for p in parts], np.int64)

    return MapTables(cat(xs), off("x"), length(xs), cat(vs), off("v"), length(vs), cat(ts), off("t"), length(ts),
                     cat(mu), cat(tm), off("m"))  # fmt: skip


def _key(model: ModelSetup, contact: ContactSetup, axes: MapAxes, ambient: float = 25.0) -> str:
    m = model.resolve()
    what = {
        "version": __version__,
        "model": model.describe() | {"thermal_memory": None},  # the tread memory is the loop's, not the map's
        "parameters": repr(m.parameters),
        "options": m.options_dict(),
        "contact": contact.identity(),  # profile files by their content, not their names
        "axes": [list(axes.creepage), list(axes.speed), list(axes.temperature), axes.tolerance, axes.refine],
        "water_temperature": ambient,
    }
    text = json.dumps(what, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


class _Table:
    """The model's values on a growing tensor grid, each evaluation kept (refinement re-reads them)."""

    def __init__(self, direct: DirectModel, axes, progress):
        self.direct = direct
        self.axes = [list(a) for a in axes]
        self.values: dict = {}
        self.progress = progress

    def value(self, x, v, T):
        key = (round(x, 12), round(v, 12), round(T, 12))
        got = self.values.get(key)
        if got is None:
            got = self.direct(x, v, T)
            self.values[key] = got
            if self.progress is not None and len(self.values) % 200 == 0:
                self.progress(len(self.values), None)
        return got

    def plane(self, axis: int, at: float) -> np.ndarray:
        """μ on the plane where axis ``axis`` is ``at`` (the other two axes' nodes, in order)."""
        others = [self.axes[a] for a in range(3) if a != axis]
        out = np.empty((len(others[0]), len(others[1])))
        for i, p in enumerate(others[0]):
            for j, q in enumerate(others[1]):
                c = [p, q]
                c.insert(axis, at)
                out[i, j] = self.value(*c)[0]
        return out

    def refine_axis(self, axis: int, tol: float) -> bool:
        """Split every interval of one axis whose midpoint plane is off the interpolation by more than ``tol``;
        True if any was split."""
        nodes = self.axes[axis]
        new = [nodes[0]]
        added = 0
        for a, b in zip(nodes[:-1], nodes[1:]):
            if len(nodes) + added < _MAX_NODES[axis] and b - a > 2 * _MIN_WIDTH[axis]:
                mid = math.sqrt(a * b) if axis == 1 else 0.5 * (a + b)  # speeds: geometric
                w = (mid - a) / (b - a)
                err = np.max(np.abs(self.plane(axis, mid) - (1 - w) * self.plane(axis, a) - w * self.plane(axis, b)))
                if err > tol:
                    new.append(mid)
                    added += 1
            new.append(b)
        self.axes[axis] = new
        return added > 0

    def arrays(self):
        xs, vs, ts = self.axes
        mu = np.empty((len(xs), len(vs), len(ts)))
        tm = np.empty_like(mu)
        for i, x in enumerate(xs):
            for j, v in enumerate(vs):
                for l, T in enumerate(ts):
                    mu[i, j, l], tm[i, j, l] = self.value(x, v, T)
        return mu, tm


def map_key(model, contact, axes=None, ambient: float = 25.0, top_speed: float = 115.0, bottom_speed: float = 0.1):
    """(key, resolved axes) of the map :func:`build_map` would build: a hash of what the map depends on, the
    parameter values (so the content of a parameter file and of its ``extends`` chain), the contact with its
    profiles' contents, the options, the axes and the version."""
    axes = (axes or MapAxes()).resolved(ambient, top_speed, bottom_speed)
    if not model.resolve().has_temperature:
        axes = replace(axes, temperature=(axes.temperature[0],))
    return _key(model, contact, axes, ambient), axes


def build_map(
    model: ModelSetup | None = None,
    contact: ContactSetup | None = None,
    axes: MapAxes | None = None,
    cache: bool = True,
    per_stratum: int = 4,
    progress=None,
    ambient: float = 25.0,
    top_speed: float = 115.0,
    bottom_speed: float = 0.1,
) -> AdhesionMap:
    """Tabulate a model (or load the cached map with the same key), with nodes placed by refinement, and measure
    its error.

    Parameters
    ----------
    model, contact : ModelSetup, ContactSetup
        Default: ECF with the ``wet`` set on the paper's contact. Models without temperature get one temperature
        node.
    axes : MapAxes
        Nodes to start from and the tolerance (default :class:`MapAxes`); unset speed and temperature nodes are
        placed from ``bottom_speed`` and ``top_speed`` [m/s] and ``ambient`` [°C]; ``ambient`` is also the
        temperature of the water on the rail, where the softening starts (``ECFOptions.softening_reference``).
    cache : bool
        Read and write the cache (:func:`cache_directory`); a damaged cache file is rebuilt.
    per_stratum : int
        Random points per stratum of the error check (0: none). [-]
    progress : callable, optional
        ``progress(evaluations, None)`` during the build (``progress(0, None)`` when it starts).

    Returns
    -------
    AdhesionMap
        ``meta`` holds ``build_time_s``, ``cached``, ``evaluations``, ``max_error`` (largest |Δμ| of the
        stratified check) and ``check`` (per stratum).
    """
    model = model or ModelSetup()
    contact = contact or ContactSetup()
    key, axes = map_key(model, contact, axes, ambient, top_speed, bottom_speed)
    path = cache_directory() / f"{key}.npz"
    if not cache:
        return _build(model, contact, axes, ambient, key, per_stratum, progress, None)
    amap, notice = _read_cached(path, key)
    if amap is not None:
        return amap
    from filelock import FileLock, Timeout

    try:
        ensure_directory(path.parent)
        lock = FileLock(str(path) + ".lock", timeout=3600)
    except InputError:  # an unwritable cache: built and used from memory
        return _build(model, contact, axes, ambient, key, per_stratum, progress, notice)
    try:
        with lock:  # another process building the same map: wait for it, then read what it wrote
            amap, why = _read_cached(path, key)
            if amap is not None:
                return amap
            amap = _build(model, contact, axes, ambient, key, per_stratum, progress, notice or why)
            try:
                amap.save(path)
            except InputError:
                pass  # an unwritable cache is not an error: the map is used from memory
            return amap
    except Timeout:
        raise ConvergenceError(f"another process has been building the map {path.name} for an hour; "
                               f"remove {path}.lock if it is gone") from None  # fmt: skip


def _build(model, contact, axes, ambient, key, per_stratum, progress, notice) -> AdhesionMap:
    """Tabulate the model with refinement and check it (:func:`build_map` without the cache)."""
    t0 = time.perf_counter()
    direct = DirectModel(model, contact, ambient)  # the contact solved first: a bad profile is refused before
    if progress is not None:  # ... the build is announced
        progress(0, None)  # a build starts (not a read from the cache)
    table = _Table(direct, (axes.creepage, axes.speed, axes.temperature), progress)
    if axes.refine:
        order = (2, 1, 0) if len(axes.temperature) > 1 else (1, 0)
        for _ in range(8):  # passes over the axes until no interval is split
            split = False
            for axis in order:
                while table.refine_axis(axis, axes.tolerance):
                    split = True
            if not split:
                break
    mu, tmax = table.arrays()
    final = replace(axes, creepage=tuple(table.axes[0]), speed=tuple(table.axes[1]), temperature=tuple(table.axes[2]))
    amap = AdhesionMap(final, mu, tmax, key, {"model": model.describe(), "contact": contact.describe()})
    check = amap.check(direct, per_stratum) if per_stratum else {"max_error": None, "points": 0}
    amap.meta.update(
        build_time_s=time.perf_counter() - t0,
        evaluations=direct.evaluations,
        max_error=check["max_error"],
        check_points=check["points"],
        check=check,
        tolerance=axes.tolerance,
        nodes=list(mu.shape),
        cached=False,
        rebuilt_because=notice,
    )
    return amap


def error_along(amap_index_points: dict, maps: list, directs: list, per_stratum: int = 6, seed: int = 7) -> dict:
    """The maps against the model at states a stop visited, sampled at random within each creepage × speed stratum
    that the stop visited.

    Parameters
    ----------
    amap_index_points : dict
        Map index -> (ξ [-], v [m/s], T_entry [°C]) arrays of the states.
    maps : list of AdhesionMap
    directs : list of DirectModel
        The model behind each map.
    per_stratum : int
        Points per stratum. [-]
    seed : int

    Returns
    -------
    dict
        ``max_error``, ``points`` and ``strata`` (bands, points, largest |Δμ|).
    """
    rng = np.random.default_rng(seed)
    worst = 0.0
    points = 0
    strata = []
    for m, (xi, v, T) in amap_index_points.items():
        amap, direct = maps[m], directs[m]
        top = float(amap.arrays[1][-1])
        for xb in STRATA["creepage"]:
            for vb in STRATA["speed"]:
                sel = np.flatnonzero((xi >= xb[0]) & (xi < xb[1]) & (v >= vb[0] * top) & (v <= vb[1] * top))
                if sel.size == 0:
                    continue
                pick = rng.choice(sel, size=min(per_stratum, sel.size), replace=False)
                err = 0.0
                for i in pick:
                    mu_d, _ = direct(float(xi[i]), float(v[i]), float(T[i]))
                    mu_m, _, _ = amap.evaluate(float(xi[i]), float(v[i]), float(T[i]))
                    err = max(err, abs(mu_m - mu_d))
                points += pick.size
                worst = max(worst, err)
                strata.append({"map": int(m), "creepage": list(xb), "speed_mps": [vb[0] * top, vb[1] * top],
                               "points": int(pick.size), "max_error": err})  # fmt: skip
    return {"max_error": worst, "points": points, "strata": strata}
