"""A wheel-slide-protection test in the style of EN 15595 (docs/closed-loop.md §9): stops on stated low-adhesion
rails, each measured against the same stop at the available adhesion.

EN 15595 (Railway applications — Braking — Wheel slide protection) judges a WSP by track tests on rails made
slippery on purpose: at a low and at a very low adhesion level, and with a sudden change of adhesion; the result
is the extension of the stopping distance over the one the available adhesion allows (CEN/TR 17315 gives the
calculation), with the slide and lock behaviour. The standard's figures are not public; what this module runs is
wheelrail's reading, every number of it a setting of :class:`WSPTestSpec`:

* ``low``: the whole stop on a rail of the low level (the ``low-adhesion`` set: peak μ 0.06, in the band
  0.05–0.08 of low-adhesion tests); ``very-low``: on the very-low level (``very-low-adhesion``: peak 0.03);
  ``sudden-change``: a high-adhesion rail (``dry``) with a very-low patch ``patch_length`` metres long from
  ``patch_start`` metres after the brake application;
* from each initial speed of ``speeds_kmh`` with the demand ``demand`` [m/s², on the equivalent mass];
* the reference: the stop whose every axle uses the available adhesion (the peak of its rail's adhesion curve
  at the current speed, surfaces at ambient) wherever its brake asks for more
  (:func:`wheelrail.dynamics.reference.reference_stop`);
* reported per run: the stopping distance, the reference, the extension in %, the distance-weighted adhesion
  utilisation, the slide time (creepage above 15 %), the locked axles (wheel-rotation monitoring), the dumps and
  the probes of the reference axle.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field, replace

from wheelrail import _validate as check
from wheelrail.dynamics.brake import BrakeDemand
from wheelrail.dynamics.controllers import WSPController
from wheelrail.dynamics.reference import available_adhesion, reference_stop
from wheelrail.dynamics.stopping import StopSimulation
from wheelrail.dynamics.track import Section, TrackConditions
from wheelrail.errors import InputError

__all__ = ["WSPTestSpec", "WSPTestResult", "run_wsp_test", "CONDITIONS"]

#: the test's rail conditions: name -> description
CONDITIONS = {
    "low": "the whole stop on the low-adhesion rail",
    "very-low": "the whole stop on the very-low-adhesion rail",
    "sudden-change": "a high-adhesion rail with a very-low patch (a sudden fall and rise of adhesion)",
}
#: the table's columns: key -> (header, unit)
COLUMNS = {
    "condition": ("condition", ""),
    "speed_kmh": ("v0", "km/h"),
    "available_mu": ("available mu (range)", "-"),
    "distance_m": ("s", "m"),
    "reference_m": ("s at available adhesion", "m"),
    "extension_pct": ("extension", "%"),
    "utilisation": ("utilisation", "-"),
    "slide_time_s": ("slide time (max axle)", "s"),
    "locked_axles": ("locked axles", ""),
    "dumps": ("dumps (all axles)", ""),
    "probes": ("probes", ""),
    "max_creepage_pct": ("max creepage", "%"),
}


@dataclass(frozen=True)
class WSPTestSpec:
    """The settings of the test (defaults: wheelrail's reading of an EN 15595-style programme, module docstring).

    Parameters
    ----------
    speeds_kmh : tuple of float
        Initial speeds. [km/h]
    demand : float
        Demanded deceleration (on the equivalent mass). [m/s²]
    conditions : tuple of str
        Which of :data:`CONDITIONS` to run.
    low, very_low, high : str
        Parameter sets (names or files) of the low, very-low and high adhesion rails.
    patch_start, patch_length : float
        Where the sudden change's very-low patch begins (after the brake application) and how long it is. [m]
    """

    speeds_kmh: tuple = (300.0, 200.0, 120.0)
    demand: float = 1.0
    conditions: tuple = tuple(CONDITIONS)
    low: str = "low-adhesion"
    very_low: str = "very-low-adhesion"
    high: str = "dry"
    patch_start: float = 200.0
    patch_length: float = 400.0

    def __post_init__(self):
        if not self.speeds_kmh:
            raise InputError("a WSP test needs at least one initial speed")
        for v in self.speeds_kmh:
            check.in_range("test speed", v, 0.0, 600.0, "km/h", low_open=True)
        check.in_range("demand", self.demand, 0.0, 5.0, "m/s^2", low_open=True)
        if not self.conditions:
            raise InputError("a WSP test needs at least one condition")
        for c in self.conditions:
            check.choice("WSP-test condition", c, CONDITIONS)
        check.non_negative("patch_start", self.patch_start, "m")
        check.positive("patch_length", self.patch_length, "m")

    def track(self, condition: str) -> TrackConditions:
        """The rail of a test condition.

        Parameters
        ----------
        condition : {"low", "very-low", "sudden-change"}

        Returns
        -------
        TrackConditions
        """
        if condition == "low":
            return TrackConditions.uniform(self.low)
        if condition == "very-low":
            return TrackConditions.uniform(self.very_low)
        a, b = self.patch_start, self.patch_start + self.patch_length
        secs = (Section(0.0, a, self.high),) if a > 0 else ()
        return TrackConditions(secs + (Section(a, b, self.very_low), Section(b, math.inf, self.high)))


@dataclass
class WSPTestResult:
    """The runs of a WSP test.

    Attributes
    ----------
    spec : WSPTestSpec
    rows : list of dict
        One per run, keys of :data:`COLUMNS`.
    stops : list of StopResult
        The stops themselves.
    references : list of dict
        Each run's reference stop at the available adhesion (:func:`reference_stop`).
    controller : str
    """

    spec: WSPTestSpec
    rows: list
    stops: list = field(repr=False, default_factory=list)
    references: list = field(repr=False, default_factory=list)
    controller: str = ""

    def table(self) -> dict:
        """JSON-ready: the spec, the controller and the rows."""
        return {"controller": self.controller, "spec": self.spec.__dict__ | {"speeds_kmh": list(self.spec.speeds_kmh),
                "conditions": list(self.spec.conditions)}, "columns": {k: list(v) for k, v in COLUMNS.items()},
                "runs": self.rows}  # fmt: skip

    def csv(self) -> str:
        """The table as CSV, units in the header."""
        heads = [f"{h} [{u}]" if u else h for h, u in COLUMNS.values()]
        out = [",".join(f'"{h}"' for h in heads)]
        for r in self.rows:
            cells = []
            for k in COLUMNS:
                v = r[k]
                if k == "available_mu":
                    cells.append(f'"{v[0]:.4f}-{v[1]:.4f}"')
                elif k == "locked_axles":
                    cells.append('"' + " ".join(str(a + 1) for a in v) + '"')
                else:
                    cells.append(f"{v:.6g}" if isinstance(v, float) else str(v))
            out.append(",".join(cells))
        return "\n".join(out) + "\n"

    def markdown(self) -> str:
        heads = [f"{h} [{u}]" if u else h for h, u in COLUMNS.values()]
        lines = ["| " + " | ".join(heads) + " |", "|" + "---|" * len(heads)]
        for r in self.rows:
            lines.append("| " + " | ".join(_cell(k, r[k]) for k in COLUMNS) + " |")
        return "\n".join(lines)


def _cell(key, value) -> str:
    if key == "available_mu":
        return f"{value[0]:.3f}–{value[1]:.3f}"
    if key == "locked_axles":
        return ", ".join(str(k + 1) for k in value) or "none"
    if key == "speed_kmh":
        return f"{value:.0f}"
    if isinstance(value, float):
        return f"{value:.1f}" if key in ("distance_m", "reference_m", "extension_pct", "slide_time_s",
                                         "max_creepage_pct") else f"{value:.3f}"  # fmt: skip
    return str(value)


def run_wsp_test(
    spec: WSPTestSpec | None = None,
    controller=None,
    simulation: StopSimulation | None = None,
    progress=None,
    map_progress=None,
    on_run=None,
) -> WSPTestResult:
    """Run the test.

    Parameters
    ----------
    spec : WSPTestSpec
    controller : optional
        The controller under test (default: the reference :class:`WSPController`); each run gets its own copy.
    simulation : StopSimulation, optional
        The vehicle, contact, model, sensors and map settings of every run (its scenario's actuator and ambient
        temperature are kept; speed, demand and track are the test's).
    progress : callable, optional
        ``progress(i, n, label)`` before each run.
    map_progress : callable, optional
        Passed to the map builds (:func:`~wheelrail.dynamics.build_map`'s ``progress``).
    on_run : callable, optional
        ``on_run(result)`` after each run with the runs so far (e.g. to write them: a long test never loses the
        finished runs).
    """
    spec = spec or WSPTestSpec()
    base = simulation or StopSimulation(controller=WSPController())
    ctl = controller if controller is not None else base.controller
    rows, stops, refs = [], [], []
    runs = [(c, v) for c in spec.conditions for v in spec.speeds_kmh]
    for i, (cond, v) in enumerate(runs):
        if progress is not None:
            progress(i, len(runs), f"{cond} from {v:g} km/h")
        scenario = replace(base.scenario, initial_speed=v / 3.6, demand=BrakeDemand(spec.demand))
        sim = StopSimulation(
            vehicle=base.vehicle, scenario=scenario, controller=copy.deepcopy(ctl), contact=base.contact,
            model=base.model, track=spec.track(cond), map_axes=base.map_axes, rail=base.rail, sensors=base.sensors,
            cache=base.cache, check_points=base.check_points,
        )  # fmt: skip
        maps = sim.maps(progress=map_progress)
        res = sim.run()
        avail = available_adhesion(sim, maps)
        ref = reference_stop(sim, avail)
        s = res.summary()
        step = max(1, res.times.size // 200)  # the available adhesion the leading axle met along the stop
        mus = [float(avail(float(u), [float(x)])[0]) for u, x in zip(res.vehicle_speed[::step], res.position[::step])]
        rows.append({
            "condition": cond,
            "speed_kmh": float(v),
            "available_mu": [min(mus), max(mus)],
            "distance_m": float(s["stopping_distance_m"]),
            "reference_m": ref["distance_m"],
            "extension_pct": 100.0 * (s["stopping_distance_m"] - ref["distance_m"]) / ref["distance_m"],
            "utilisation": s["adhesion_utilisation"],
            "slide_time_s": float(max(s["slide_time_s"])),
            "locked_axles": s["locked_axles"],
            "dumps": int(sum(s["dumps"])),
            "probes": int(s["probes"]),
            "max_creepage_pct": float(100.0 * abs(res.axles["creepage"]).max()),
        })  # fmt: skip
        stops.append(res)
        refs.append(ref)
        if on_run is not None:
            on_run(WSPTestResult(spec, list(rows), list(stops), list(refs), type(ctl).__name__))
    return WSPTestResult(spec, rows, stops, refs, type(ctl).__name__)
