"""Tabulated adhesion μ(ξ, v, T_entry) of any tangential model, built once, cached on disk, interpolated fast
(docs/closed-loop.md §3).

A closed-loop stop from 300 km/h needs the creep force of every axle at some 10⁵ instants; evaluating ECF with its
temperature iteration each time would take minutes. The map evaluates the model once on a grid of creepage ×
vehicle speed × entry temperature (the entry temperature carries the wheel's tread memory and the rail heated by
the axles ahead), stores it under a key of everything it depends on, and is interpolated linearly (μ, T_max) in
the closed loop. ``map_error`` compares it with direct evaluations between the nodes; ``direct=True`` in the
simulation skips the map altogether, for checking.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wheelrail import __version__
from wheelrail._io import ensure_directory, write_atomic
from wheelrail.errors import InputError
from wheelrail.simulation.setup import ContactSetup, ModelSetup
from wheelrail.tangential.state import RollingState

__all__ = ["AdhesionMap", "MapAxes", "build_map", "cache_directory"]

#: creepage nodes: dense where the curve turns (docs/closed-loop.md §3)
_XI = np.unique(
    np.concatenate(
        [np.linspace(0, 0.01, 21), np.linspace(0.01, 0.06, 26), np.linspace(0.06, 0.3, 25), [0.4, 0.55, 0.75, 1.0]]
    )
)


@dataclass(frozen=True)
class MapAxes:
    """Nodes of a map. Creepage in [0, 1] [-], vehicle speed [m/s], entry temperature [°C]."""

    creepage: tuple = tuple(_XI.tolist())
    speed: tuple = (1.0, 5.0, 12.0, 22.0, 35.0, 50.0, 65.0, 80.0, 95.0, 115.0)
    temperature: tuple = (25.0, 50.0, 90.0, 150.0)

    def __post_init__(self):
        for name, ax in (("creepage", self.creepage), ("speed", self.speed), ("temperature", self.temperature)):
            a = np.asarray(ax, float)
            if a.ndim != 1 or a.size < 1 or np.any(np.diff(a) <= 0) or not np.all(np.isfinite(a)):
                raise InputError(f"map axis {name} must be finite and increasing")
        if self.creepage[0] != 0.0 or len(self.creepage) < 3:
            raise InputError("the creepage axis starts at 0 and has at least 3 nodes")
        if self.speed[0] <= 0:
            raise InputError("map speeds must be positive [m/s]")


def cache_directory() -> Path:
    """Where maps are cached: ``$WHEELRAIL_CACHE`` or ``~/.cache/wheelrail``, sub-folder ``maps``."""
    base = os.environ.get("WHEELRAIL_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "wheelrail")
    return Path(base) / "maps"


@dataclass
class AdhesionMap:
    """μ and T_max on the nodes of :class:`MapAxes` (arrays of shape (n_creepage, n_speed, n_temperature))."""

    axes: MapAxes
    mu: np.ndarray
    T_max: np.ndarray
    key: str
    meta: dict = field(default_factory=dict)

    @property
    def arrays(self):
        """(creepage, speed, temperature) node arrays."""
        return tuple(np.asarray(a, float) for a in (self.axes.creepage, self.axes.speed, self.axes.temperature))

    def evaluate(self, creepage, speed, temperature):
        """Interpolated (μ, ∂μ/∂ξ, T_max) at creepage ξ (odd in ξ), speed and entry temperature (clamped to the axes;
        beyond the last creepage node μ is held). Vectorised."""
        from wheelrail.dynamics._kernels import map_lookup

        xs, vs, ts = self.arrays
        xi = np.atleast_1d(np.asarray(creepage, float))
        v = np.broadcast_to(np.asarray(speed, float), xi.shape)
        T = np.broadcast_to(np.asarray(temperature, float), xi.shape)
        out = np.array([map_lookup(xs, vs, ts, self.mu, self.T_max, a, b, c) for a, b, c in zip(xi, v, T)])
        mu, dmu, tmax = out.T
        if np.ndim(creepage) == 0:
            return float(mu[0]), float(dmu[0]), float(tmax[0])
        return mu, dmu, tmax

    def peak(self, speed, temperature=None):
        """Largest μ over the creepage at a speed (and entry temperature, default the first node). [-]"""
        xs, vs, ts = self.arrays
        T = ts[0] if temperature is None else temperature
        mu, _, _ = self.evaluate(xs, np.full(xs.shape, speed), np.full(xs.shape, T))
        return float(np.max(mu))

    def save(self, path) -> Path:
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
                )

        return write_atomic(p, writer)

    @classmethod
    def load(cls, path) -> AdhesionMap:
        with np.load(path, allow_pickle=False) as d:
            axes = MapAxes(tuple(d["xi"].tolist()), tuple(d["v"].tolist()), tuple(d["T"].tolist()))
            return cls(axes, d["mu"], d["T_max"], str(d["key"]), json.loads(str(d["meta"])))


def _key(model: ModelSetup, contact: ContactSetup, axes: MapAxes) -> str:
    m = model.resolve()
    what = {
        "version": __version__,
        "model": model.describe(),
        "parameters": repr(m.parameters),
        "options": m.options_dict(),
        "contact": contact.describe(),
        "axes": [list(axes.creepage), list(axes.speed), list(axes.temperature)],
    }
    text = json.dumps(what, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _direct(m, grids, flex, xi, v, T):
    if xi == 0.0:
        return 0.0, T
    xi = min(xi, 0.99)  # the wheel speed must stay positive; a locked wheel slides at the ξ = 0.99 value
    state = RollingState.from_creepage(v, xi)
    res = [m.evaluate(g, fl, state, entry_temperature=T) for g, fl in zip(grids, flex)]
    load = sum(r.normal_load for r in res)
    tmax = max(r.temperature_max for r in res)
    return sum(r.force_x for r in res) / load, (T if not np.isfinite(tmax) else tmax)


def build_map(
    model: ModelSetup | None = None,
    contact: ContactSetup | None = None,
    axes: MapAxes | None = None,
    cache: bool = True,
    check_points: int = 24,
    progress=None,
) -> AdhesionMap:
    """Tabulate a model on the axes (or load the cached map with the same key) and measure its error.

    Parameters
    ----------
    model, contact : ModelSetup, ContactSetup
        Default: ECF with the ``wet`` set on the paper's contact. Models without temperature get one temperature
        node.
    axes : MapAxes
    cache : bool
        Read and write the cache (:func:`cache_directory`).
    check_points : int
        Random points between the nodes evaluated directly to measure the interpolation error (0: none). [-]
    progress : callable, optional
        ``progress(i, n)``.

    Returns
    -------
    AdhesionMap
        ``meta`` holds ``build_time_s``, ``cached`` and ``max_error`` (largest |Δμ| at the check points).
    """
    model = model or ModelSetup()
    contact = contact or ContactSetup()
    axes = axes or MapAxes()
    m = model.resolve()
    if not m.has_temperature:
        axes = MapAxes(axes.creepage, axes.speed, (axes.temperature[0],))
    key = _key(model, contact, axes)
    path = cache_directory() / f"{key}.npz"
    if cache and path.exists():
        try:
            amap = AdhesionMap.load(path)
            if amap.key == key:
                amap.meta["cached"] = True
                return amap
        except (OSError, ValueError, KeyError):
            pass  # a damaged cache file is rebuilt
    t0 = time.perf_counter()
    nc = contact.solve()
    grids = [p.grid(model.nx, model.ny) for p in nc.patches]
    flex = [p.flexibilities for p in nc.patches]
    xs, vs, ts = (np.asarray(a, float) for a in (axes.creepage, axes.speed, axes.temperature))
    mu = np.zeros((xs.size, vs.size, ts.size))
    tmax = np.zeros_like(mu)
    n, k = vs.size * ts.size * xs.size, 0
    for j, v in enumerate(vs):
        for l, T in enumerate(ts):
            for i, x in enumerate(xs):
                mu[i, j, l], tmax[i, j, l] = _direct(m, grids, flex, float(x), float(v), float(T))
                k += 1
                if progress and k % 50 == 0:
                    progress(k, n)
    amap = AdhesionMap(axes, mu, tmax, key, {"model": model.describe(), "contact": contact.describe()})
    err = 0.0
    if check_points:
        rng = np.random.default_rng(20261215)
        for _ in range(check_points):
            x = float(rng.uniform(0.001, 0.5))
            v = float(rng.uniform(vs[0], vs[-1]))
            T = float(rng.uniform(ts[0], ts[-1]))
            exact, _ = _direct(m, grids, flex, x, v, T)
            err = max(err, abs(amap.evaluate(x, v, T)[0] - exact))
    amap.meta.update(build_time_s=time.perf_counter() - t0, max_error=err, check_points=check_points, cached=False)
    if cache:
        try:
            amap.save(path)
        except InputError:
            pass  # an unwritable cache is not an error: the map is used from memory
    return amap
