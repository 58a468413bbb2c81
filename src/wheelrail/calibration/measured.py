"""Calibration of a tangential model's parameters to measured creep-curve points (bounded least squares)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np

from wheelrail._io import Column
from wheelrail.errors import InputError
from wheelrail.parameters.laws import ThirdBodyLaw
from wheelrail.simulation.curves import creep_curve
from wheelrail.simulation.setup import ContactSetup, ModelSetup

#: the parameters each model can fit: name -> (lower bound, upper bound, default start, unit)
FIT_SPACES = {
    "polach": {
        "mu0": (0.01, 1.0, 0.3, "-"),
        "A": (0.0, 1.0, 0.4, "-"),
        "B": (0.0, 10.0, 0.2, "s/m"),
        "kA": (0.01, 1.0, 0.3, "-"),
        "kS": (0.01, 1.0, 0.1, "-"),
    },
    "fastsim": {
        "mu0": (0.01, 1.0, 0.3, "-"),
        "A": (0.0, 1.0, 0.4, "-"),
        "B": (0.0, 10.0, 0.2, "s/m"),
    },
}


#: the columns of a measurement file (:meth:`Measurements.from_csv`): names, units with their factors to SI, and
#: the bounds of the values (refused with the file and line)
MEASUREMENT_COLUMNS = [
    Column(("creepage", "xi"), {"%": 0.01, "pct": 0.01, "-": 1.0, "1": 1.0}, low=-1.0, high=1.0, open=True),
    Column(("mu",), {"-": 1.0, "1": 1.0, "": 1.0}, low=-2.0, high=2.0),
    Column(
        ("speed", "v"), {"km/h": 1 / 3.6, "kmh": 1 / 3.6, "m/s": 1.0, "mps": 1.0}, True, low=0.0, high=300.0, open=True
    ),  # fmt: skip
    Column(("load", "n"), {"kN": 1e3, "N": 1.0, "MN": 1e6}, True, low=0.0, high=1e7, open=True),
    Column(("temperature", "t"), {"°C": 1.0, "degC": 1.0, "C": 1.0}, True, low=-273.15, high=2000.0),
    Column(("weight", "w"), {"-": 1.0, "1": 1.0, "": 1.0}, True, 1.0, low=0.0),
]


@dataclass(frozen=True)
class Measurements:
    """Measured creep-curve points (SI), grouped into curves by speed, load and temperature.

    Attributes
    ----------
    creepage, mu, weight : ndarray
        [-]
    speed, load, temperature : ndarray
        Vehicle speed [m/s], wheel load [N] and entry temperature [°C] of each point (NaN: not given, the
        calibration's own value is used).
    source : str
        Where the points come from; ``sha256`` the file's checksum (empty for arrays).
    """

    creepage: np.ndarray
    mu: np.ndarray
    weight: np.ndarray
    speed: np.ndarray
    load: np.ndarray
    temperature: np.ndarray
    source: str = ""
    sha256: str = ""

    def __post_init__(self):
        n = len(self.creepage)
        if n < 2:
            raise InputError(f"{self.source or 'measurements'}: at least two points are needed to fit, got {n}")
        for name in ("creepage", "mu", "weight", "speed", "load", "temperature"):
            if len(getattr(self, name)) != n:
                raise InputError(f"measurements: {name} has {len(getattr(self, name))} values, creepage {n}")
        for name in ("creepage", "mu", "weight"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise InputError(f"{self.source or 'measurements'}: {name} must be finite numbers")
        if np.any(np.abs(self.creepage) >= 1):
            raise InputError(f"{self.source or 'measurements'}: creepages must lie in (-100, 100) %")
        if np.any(self.weight < 0) or not np.any(self.weight > 0):
            raise InputError(f"{self.source or 'measurements'}: weights must be >= 0, and not all 0")

    @classmethod
    def from_arrays(cls, creepage, mu, weight=None, speed=None, load=None, temperature=None, source=""):
        """Points from arrays (creepage and mu as fractions; speed [m/s], load [N], temperature [°C])."""
        xi = np.asarray(creepage, float).ravel()
        n = len(xi)

        def col(v, fill):
            return np.full(n, fill, float) if v is None else np.broadcast_to(np.asarray(v, float), (n,)).copy()

        return cls(xi, col(mu, np.nan), col(weight, 1.0), col(speed, np.nan), col(load, np.nan),
                   col(temperature, np.nan), source)  # fmt: skip

    @classmethod
    def from_csv(cls, path) -> Measurements:
        """Read ``creepage [%]``, ``mu [-]`` and optionally ``speed [km/h]``, ``load [kN]``, ``temperature [°C]``,
        ``weight [-]`` columns (:data:`MEASUREMENT_COLUMNS`: found by name, every unit stated and converted: creepage
        in % or as a fraction, speed in km/h or m/s, load in N, kN or MN; ``,``/``;``/tab separated)."""
        from pathlib import Path

        from wheelrail._io import file_sha256, read_columns

        path = Path(path)
        values, _ = read_columns(path, "measurement file", MEASUREMENT_COLUMNS, header=True)
        digest = file_sha256(path)  # of the bytes on disk (a byte-order mark and all), as sha256sum gives it
        cols = dict(zip(("creepage", "mu", "speed", "load", "temperature", "weight"), values))
        order = ("creepage", "mu", "weight", "speed", "load", "temperature")
        return cls(*(np.asarray(cols[k], float) for k in order), source=str(path), sha256=digest)

    def curves(self, speed: float, load: float, temperature: float) -> list[tuple[dict, np.ndarray]]:
        """(conditions, indices) of each curve: the points that share speed, load and temperature (the given
        values fill columns that were not measured)."""
        s = np.where(np.isnan(self.speed), speed, self.speed)
        n = np.where(np.isnan(self.load), load, self.load)
        t = np.where(np.isnan(self.temperature), temperature, self.temperature)

        def key(a, b, c):  # NaN (not given anywhere) groups as one value
            return tuple(None if math.isnan(x) else x for x in (a, b, c))

        keys = [key(*r) for r in zip(s.tolist(), n.tolist(), t.tolist())]
        out = []
        for k in sorted(set(keys), key=lambda k: tuple(-math.inf if x is None else x for x in k)):
            idx = np.array([i for i, kk in enumerate(keys) if kk == k], dtype=int)
            cond = dict(zip(("speed", "load", "temperature"), (math.nan if x is None else x for x in k)))
            out.append((cond, idx))
        return out


@dataclass
class CalibrationResult:
    """A fitted parameter set with its uncertainty and fit statistics (see :func:`calibrate`)."""

    model: str
    parameters: dict
    fitted: tuple
    fixed: dict
    stderr: dict
    correlation: np.ndarray
    rms: float
    bias: float
    n_points: int
    per_curve: list
    converged: bool
    warnings: list
    cost: float
    data: Measurements
    fit_mu: np.ndarray
    message: str = ""
    ecf_law: dict | None = None

    def summary(self) -> dict:
        """JSON-ready: model, parameters, ci95, correlation, rms, bias, n_points, per_curve, converged, warnings."""
        return {
            "model": self.model,
            "parameters": dict(self.parameters),
            "fitted": list(self.fitted),
            "ci95": {k: 1.96 * v for k, v in self.stderr.items()},
            "correlation": {
                a: {b: float(self.correlation[i, j]) for j, b in enumerate(self.fitted)}
                for i, a in enumerate(self.fitted)
            },  # fmt: skip
            "rms": self.rms,
            "bias": self.bias,
            "n_points": self.n_points,
            "per_curve": self.per_curve,
            "converged": self.converged,
            "warnings": list(self.warnings),
            "data_sha256": self.data.sha256 or None,
        }

    def to_toml(self, name: str = "calibrated") -> str:
        """The fitted set as a parameter-set TOML that ``--params PATH`` reads, with its provenance."""
        import datetime

        src = self.data.source or "arrays"
        q = json.dumps  # a TOML basic string: quotes, backslashes and control characters escaped as in JSON
        lines = [
            f"description = {q(f'{name}: {self.model} fitted to measured creep curves', ensure_ascii=False)}",
            'status = "calibration"',
            "source = " + q(f"wheelrail calibrate: {self.model} fitted to {src} (sha256 {self.data.sha256 or 'n/a'}), "
                            f"{self.n_points} points, RMS {self.rms:.6g}, bias {self.bias:.3g}, fitted "
                            f"{', '.join(self.fitted)}", ensure_ascii=False),
            "calibrated_to = " + q(f"{len(self.per_curve)} measured creep curve(s) in {src}, {self.n_points} points",
                                   ensure_ascii=False),
            f'checked = "by the fit itself: RMS {self.rms:.6g} over {self.n_points} points"',
            f'fitted_on = "{datetime.date.today().isoformat()}"',
            f"model = {json.dumps(self.model)}",
        ]  # fmt: skip
        if self.ecf_law is not None:
            lines.append(f"law = {json.dumps(self.ecf_law['kind'])}")
            lines.append(
                f"extends_description = {json.dumps('coefficients started from the ' + self.ecf_law['base'] + ' set')}"
            )
        lines += ["", "[coefficients]"]
        for k, v in self.parameters.items():
            lines.append(f"{k} = {json.dumps([float(e) for e in v]) if isinstance(v, list) else repr(float(v))}")
        if self.ecf_law is not None and self.ecf_law["options"]:
            lines += ["", "[options]"]
            lines += [f"{k} = {json.dumps(v)}" for k, v in self.ecf_law["options"].items()]
        return "\n".join(lines) + "\n"


def _ecf_base(base_set):
    """The ECF set a fit starts from: its law kind, options and a fit space of its coefficients (list-valued
    coefficients of the polynomial kinds as ``name[i]``), bounded by the law's schema or ±10× the start."""
    from wheelrail.parameters import ParameterSet
    from wheelrail.parameters.laws import LAW_SCHEMAS

    ps = base_set if isinstance(base_set, ParameterSet) else ParameterSet(base_set or "wet", "ecf")
    kind = ps.data["law"]
    schema = LAW_SCHEMAS[kind]
    space = {}
    for k, v in ps.coefficients.items():
        if isinstance(v, (list, tuple)):
            for i, e in enumerate(v):
                w = 10 * abs(e) + 1e-6
                space[f"{k}[{i}]"] = [e - w, e + w, e, schema[k][0]]
        else:
            unit, lo, hi = schema[k]
            space[k] = [lo, hi, v, unit]
    return {"kind": kind, "options": ps.options, "space": space, "name": ps.name}


def _ecf_coefficients(values):
    """Coefficients of a law from fit values (``name[i]`` back into lists)."""
    out = {}
    for k, v in values.items():
        if k.endswith("]") and "[" in k:
            name, i = k[:-1].split("[")
            out.setdefault(name, {})[int(i)] = v
        else:
            out[k] = v
    return {k: ([v[i] for i in sorted(v)] if isinstance(v, dict) else v) for k, v in out.items()}


def _model_params(model, values):
    if model == "polach":
        v = dict(values)
        v["kS"] = min(v["kS"], v["kA"])  # Polach's condition kS <= kA, kept on the boundary
        return v
    return dict(values)


def _predict(model, values, data, contacts, curves, setup_kw):
    """μ of the model at every measured point."""
    params = _model_params(model, values)
    kw = dict(setup_kw)
    kind = kw.pop("kind", None)
    if model == "ecf":
        params = ThirdBodyLaw(kind, _ecf_coefficients(params))
    mu = np.empty(len(data.creepage))
    for cond, idx in curves:
        setup = ModelSetup(model, params=params, **kw)
        ds = creep_curve(setup, data.creepage[idx], cond["speed"], contacts[cond["load"]],
                         entry_temperature=cond["temperature"] if model == "ecf" else None)  # fmt: skip
        mu[idx] = ds.mu.values
    return mu


def calibrate(
    model: str,
    data,
    contact: ContactSetup | None = None,
    speed: float | None = None,
    temperature: float = 25.0,
    fit: tuple | None = None,
    fixed: dict | None = None,
    bounds: dict | None = None,
    start: dict | None = None,
    starts: int = 4,
    seed: int = 0,
    nx: int = 100,
    ny: int = 25,
    base_set=None,
    retry: bool = True,
) -> CalibrationResult:
    """Fit a tangential model's parameters to measured creep curves by bounded least squares.

    Parameters
    ----------
    model : {"polach", "fastsim", "ecf"}
    data : Measurements or path of a CSV (:meth:`Measurements.from_csv`)
    contact : ContactSetup, optional
        The contact (profiles or semi-axes). A measured ``load`` column replaces its load, curve by curve.
    speed : float, optional
        Vehicle speed for points without one. [m/s]
    temperature : float
        Entry temperature for points without one. [°C]
    fit : tuple of str, optional
        Parameters to fit (default all of :data:`FIT_SPACES` [model] that are not fixed).
    fixed : dict, optional
        Parameters held at given values.
    bounds : dict, optional
        ``name -> (low, high)`` replacing the defaults.
    start : dict, optional
        Start values (default the model's published wet set).
    starts : int
        Number of starts (the first from ``start``, the others spread over the bounds, seeded). [-]
    retry : bool
        When the best fit's RMS lies above the data's precision (:func:`data_precision`: the resolution μ is
        written to), fit again from ``max(2 starts, 4)`` further starts: a better minimum found that way is taken and
        said (the first starts ended in a local one), and another set that fits as well but lies outside the first's
        95 % intervals is said too (the data do not single one out). Noise-free data from the model itself are so
        fitted to their precision or the result says why not.
    seed : int
    nx, ny : int
        Grid of the contact patch. [-]
    base_set : str or ParameterSet, optional
        ECF only: the set whose law kind, options and coefficients the fit starts from (default ``wet``); ``fit``
        names the coefficients to fit (``name[i]`` for an element of a polynomial law's list).

    Returns
    -------
    CalibrationResult
        Residuals are w (μ_model − μ_measured); standard errors from the Jacobian at the optimum,
        σ = sqrt(diag((JᵀJ)⁻¹) · SSR/(n − p)); warnings name parameters on a bound, with a relative uncertainty above
        50 % or correlated above 0.95 with another (the data do not determine them).
    """
    from scipy.optimize import least_squares

    ecf_base, space, names, fixed = _fit_space(model, fit, fixed, bounds, start, base_set)
    data = data if isinstance(data, Measurements) else Measurements.from_csv(data)
    contact = contact or ContactSetup()
    curves, contacts = _curves(model, data, contact, speed, temperature, len(names))
    base = {k: v[2] for k, v in space.items()}
    base.update(start or {})
    base.update(fixed)
    lo = np.array([space[k][0] for k in names])
    hi = np.array([space[k][1] for k in names])
    w = np.sqrt(data.weight)
    setup_kw = {"nx": nx, "ny": ny}
    if ecf_base is not None:
        setup_kw["options"] = ecf_base["options"] or None
        setup_kw["kind"] = ecf_base["kind"]

    def residual(x):
        vals = {**base, **dict(zip(names, x))}
        return w * (_predict(model, vals, data, contacts, curves, setup_kw) - data.mu)

    def fit_from(points):
        out = None
        for x0 in points:
            r = least_squares(residual, x0, bounds=(lo, hi), x_scale="jac", diff_step=1e-4)
            if out is None or r.cost < out.cost:
                out = r
        return out

    rng = np.random.default_rng(seed)
    x0s = [np.clip([base[k] for k in names], lo, hi)]
    x0s += [lo + (hi - lo) * rng.uniform(0.05, 0.95, len(names)) for _ in range(max(0, starts - 1))]
    best = fit_from(x0s)
    best, other, notes = _retried(best, fit_from, rng, lo, hi, len(x0s), starts, data, retry)
    values = {**base, **{k: float(v) for k, v in zip(names, best.x)}}
    params = {k: float(v) for k, v in _model_params(model, values).items()}
    mu_fit = _predict(model, values, data, contacts, curves, setup_kw)
    res = mu_fit - data.mu
    wsum = float(np.sum(data.weight))
    stderr, corr = _uncertainty(best, names, len(res), notes)
    notes += _fit_notes(best, other, names, lo, hi, stderr, corr)
    if model == "polach" and values["kS"] > values["kA"]:
        notes.append("kS was held at kA (Polach's condition kS <= kA)")
    if ecf_base is not None:
        params = _ecf_coefficients(params)
    return CalibrationResult(
        ecf_law=None
        if ecf_base is None
        else {"kind": ecf_base["kind"], "options": ecf_base["options"], "base": ecf_base["name"]},  # fmt: skip
        model=model,
        parameters=params,
        fitted=names,
        fixed=fixed,
        stderr=stderr,
        correlation=corr,
        rms=float(math.sqrt(np.sum(data.weight * res**2) / wsum)),
        bias=float(np.sum(data.weight * res) / wsum),
        n_points=len(res),
        per_curve=_per_curve(curves, data, res),
        converged=bool(best.success),
        warnings=notes,
        cost=float(best.cost),
        data=data,
        fit_mu=mu_fit,
        message=str(best.message),
    )


def _fit_space(model, fit, fixed, bounds, start, base_set):
    """(ECF base, space name -> [low, high, start, unit], names fitted, fixed values) of a fit, every name and
    bound checked."""
    ecf_base = None
    if model == "ecf":
        ecf_base = _ecf_base(base_set)
        space = ecf_base["space"]
        if not fit:
            raise InputError(
                f"calibrate: say which ECF coefficients to fit (fit=...); the {ecf_base['kind']} law has "
                f"{', '.join(space)}"
            )
    elif model not in FIT_SPACES:
        raise InputError(f"calibrate: model {model!r} cannot be fitted; valid: {', '.join(FIT_SPACES)}, ecf")
    else:
        space = {k: list(v) for k, v in FIT_SPACES[model].items()}

    def known(keys, what):
        for k in keys:
            if k not in space:
                raise InputError(f"calibrate: {what} {k!r}: {model} has no parameter {k!r}; valid: {', '.join(space)}")

    fixed = dict(fixed or {})
    names = tuple(fit) if fit else tuple(k for k in space if k not in fixed)
    known(bounds or {}, "bounds for")
    known(start or {}, "a start value for")
    known(fixed, "fixed")
    known(names, "fit")
    for k, (lo, hi) in (bounds or {}).items():
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise InputError(f"calibrate: bounds of {k} must be finite with low < high, got ({lo}, {hi})")
        space[k][0], space[k][1] = float(lo), float(hi)
    both = [k for k in names if k in fixed]
    if both:
        raise InputError(f"calibrate: {', '.join(both)} both fitted and fixed")
    if not names:
        raise InputError("calibrate: nothing to fit (every parameter is fixed)")
    return ecf_base, space, names, fixed


def _curves(model, data, contact, speed, temperature, n_fitted):
    """The data's curves (points of one speed, load and temperature) and a solved contact per load; data a fit
    must not use are refused."""
    from dataclasses import replace

    if len(data.creepage) <= n_fitted:
        raise InputError(f"calibrate: {len(data.creepage)} points cannot determine {n_fitted} parameters")
    if speed is None and np.any(np.isnan(data.speed)):
        raise InputError("calibrate: give the speed (the data have no speed column)")
    wrong = (np.sign(data.creepage) * np.sign(data.mu) < 0) & (np.abs(data.mu) > 1e-9)
    if wrong.any():
        raise InputError(f"{data.source or 'measurements'}: {int(wrong.sum())} point(s) with μ of the opposite sign to "
                         "the creepage (μ is negative in traction, where the creepage is): give braking data with "
                         "positive creepage, or traction data with both negative")  # fmt: skip
    if model != "ecf" and not np.all(np.isnan(data.temperature)):
        raise InputError(f"{data.source or 'measurements'}: a temperature column, but {model} has no temperature: the "
                         "curves it splits the data into are fitted alike (drop the column, or fit ecf)")  # fmt: skip
    curves = data.curves(speed if speed is not None else math.nan, contact.wheel_load, temperature)
    contacts = {}
    for cond, _ in curves:
        if cond["load"] not in contacts:
            contacts[cond["load"]] = replace(contact, wheel_load=cond["load"]).solve()
    return curves, contacts


def _retried(best, fit_from, rng, lo, hi, n_starts, starts, data, retry):
    """(best, other, notes): the fit again from more starts when the RMS lies above the data's precision
    (:func:`calibrate`'s ``retry``); ``other`` is the worse of the two (None without a retry)."""
    notes = []
    wsum = float(np.sum(data.weight))
    rms0 = math.sqrt(2 * best.cost / wsum)
    if not (retry and rms0 > 2 * data_precision(data.mu)):
        return best, None, notes
    more = [lo + (hi - lo) * rng.uniform(0.02, 0.98, lo.size) for _ in range(max(2 * starts, 4))]
    other = fit_from(more)
    if other.cost < best.cost * (1 - 1e-3):
        notes.append(f"the first {n_starts} start(s) ended in a local minimum (RMS {rms0:.4g}); {len(more)} more "
                     f"found RMS {math.sqrt(2 * other.cost / wsum):.4g}, which is taken")  # fmt: skip
        best, other = other, best
    return best, other, notes


def _uncertainty(best, names, n, notes):
    """Standard errors and correlations from the Jacobian at the optimum, σ² = diag((JᵀJ)⁻¹) · SSR/(n − p)."""
    p = len(names)
    stderr, corr = {}, np.full((p, p), np.nan)
    try:
        cov = np.linalg.pinv(best.jac.T @ best.jac) * (2 * best.cost / max(n - p, 1))
        sd = np.sqrt(np.clip(np.diag(cov), 0, None))
        with np.errstate(invalid="ignore", divide="ignore"):
            corr = cov / np.outer(sd, sd)
        stderr = {k: float(s) for k, s in zip(names, sd)}
    except np.linalg.LinAlgError:
        notes.append("the Jacobian is singular: no uncertainty estimate")
    return stderr, corr


def _fit_notes(best, other, names, lo, hi, stderr, corr) -> list[str]:
    """What the fit's reader must know: parameters on a bound, not determined, correlated, or another set that
    fits as well outside the intervals."""
    notes = []
    p = len(names)
    for i, k in enumerate(names):
        # on a bound: the optimiser says so (active_mask), or the value is the bound to 1e-6 of the wider of
        # value and bound (a distance relative to the interval's span called 0.82 of [0, 1000] "on its bound")
        gap = min(best.x[i] - lo[i], hi[i] - best.x[i])
        near = lo[i] if best.x[i] - lo[i] <= hi[i] - best.x[i] else hi[i]
        active = getattr(best, "active_mask", None)
        if (active is not None and active[i] != 0) or gap <= 1e-6 * max(abs(best.x[i]), abs(near), 1e-12):
            notes.append(f"{k} = {best.x[i]:.4g} lies on its bound [{lo[i]:g}, {hi[i]:g}]")
        s = stderr.get(k)
        if s is not None and (not math.isfinite(s) or s > 0.5 * max(abs(best.x[i]), 1e-12)):
            notes.append(f"{k} is not determined by the data (±{1.96 * s:.3g} at 95 %)")
        for j in range(i + 1, p):
            if abs(corr[i, j]) > 0.95:
                notes.append(f"{k} and {names[j]} are correlated ({corr[i, j]:+.3f}): the data fix only a combination")
    if other is not None and other.cost <= best.cost * 1.01 and stderr:
        apart = [k for i, k in enumerate(names) if abs(other.x[i] - best.x[i]) > 1.96 * stderr.get(k, math.inf)]
        if apart:
            notes.append(f"another fit as good (RMS within 0.5 %) is outside the 95 % intervals of {', '.join(apart)} "
                         f"({', '.join(f'{k} = {other.x[names.index(k)]:.4g}' for k in apart)}): the data do not "
                         "single out one set")  # fmt: skip
    return notes


def _per_curve(curves, data, res) -> list[dict]:
    """RMS and bias of each curve."""
    out = []
    for cond, idx in curves:
        ww = data.weight[idx]
        out.append(
            {
                "speed_kmh": cond["speed"] * 3.6,
                "load_kN": cond["load"] / 1e3,
                "temperature_C": cond["temperature"],
                "n_points": int(len(idx)),
                "rms": float(math.sqrt(np.sum(ww * res[idx] ** 2) / max(np.sum(ww), 1e-300))),
                "bias": float(np.sum(ww * res[idx]) / max(np.sum(ww), 1e-300)),
            }
        )
    return out


def data_precision(values) -> float:
    """Half the resolution the values are written to: 0.5e-3 for ``0.253``, ``0.31`` and ``0.4``; for values
    at full float precision about 1e-12 of their size. [same unit]"""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    scale = float(np.max(np.abs(v))) if v.size else 1.0
    for d in range(0, 13):
        q = v * 10.0**d
        if np.all(np.abs(q - np.round(q)) <= 1e-6 * np.maximum(1.0, np.abs(q))):
            return max(0.5 * 10.0**-d, 1e-12 * scale)
    return 1e-12 * max(scale, 1e-300)


#: the parameters behind :func:`synthetic_measurements` (a Polach curve with falling friction, an assumption)
SYNTHETIC_TRUTH = {"mu0": 0.36, "A": 0.38, "B": 0.7, "kA": 0.8, "kS": 0.4}


def synthetic_measurements(noise: float = 0.003, seed: int = 1, speeds_kmh=(36.0, 100.0)) -> Measurements:
    """Measured-like creep curves for trying the calibration: Polach's model with :data:`SYNTHETIC_TRUTH` on the
    ellipse of Polach's locomotive example (a = 6.304 mm, b = 12.607 mm, 106.7 kN), at the given speeds, with
    Gaussian scatter of standard deviation ``noise`` in μ (seeded). Not a measurement: an example whose truth is
    known, so that the fit and its confidence intervals can be judged."""
    xi = np.concatenate([np.linspace(0.1, 2.0, 12), np.linspace(2.5, 15.0, 12)]) / 100
    contact = ContactSetup(semi_axes=(6.304e-3, 12.607e-3), wheel_load=106.7e3)
    rng = np.random.default_rng(seed)
    cx, cm, cv = [], [], []
    for v in speeds_kmh:
        mu = creep_curve(ModelSetup("polach", params=SYNTHETIC_TRUTH), xi, v / 3.6, contact).mu.values
        cx.append(xi)
        cm.append(mu + rng.normal(0.0, noise, mu.size))
        cv.append(np.full(xi.size, v / 3.6))
    return Measurements.from_arrays(np.concatenate(cx), np.concatenate(cm), speed=np.concatenate(cv),
                                    source=f"synthetic Polach curves (noise {noise}, seed {seed})")  # fmt: skip


def write_measurements(data: Measurements, path) -> None:
    """Write points as the CSV :meth:`Measurements.from_csv` reads (speed column where known)."""
    from wheelrail._io import write_csv

    cols = [("creepage", "%", data.creepage * 100), ("mu", "-", data.mu)]
    if np.any(np.isfinite(data.speed)):
        cols.append(("speed", "km/h", data.speed * 3.6))
    cols.append(("weight", "-", data.weight))
    write_csv(path, cols)
