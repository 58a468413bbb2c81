"""Braking scenarios (like PyBaMM's Experiment): what is done to the wheelset — initial speed, deceleration,
ambient temperature, time step and a creepage programme built from typed constructors. All quantities are SI;
user units are converted in :mod:`wheelrail.inputs`. How the contact and the model are set up is apart
(:mod:`wheelrail.simulation.setup`)."""

from __future__ import annotations

import csv
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from wheelrail import _validate as check
from wheelrail._io import Column, read_columns
from wheelrail.errors import InputError
from wheelrail.registry import Registry

__all__ = [
    "Programme",
    "SineProgramme",
    "RiseHoldFallProgramme",
    "TabulatedProgramme",
    "CallableProgramme",
    "BrakingScenario",
    "programme_from_name",
    "PROGRAMMES",
]


class Programme:
    """A creepage programme ξ(t) = (v0 − vw)/v0 over time. Subclasses implement :meth:`creepage`."""

    duration: float

    def creepage(self, t: ArrayLike):
        """The prescribed creepage.

        Parameters
        ----------
        t : float or array_like
            Time from the programme's start. [s]

        Returns
        -------
        ndarray
            ξ(t). [-]
        """
        raise NotImplementedError

    def __call__(self, t):
        return self.creepage(t)

    def describe(self) -> str:
        return type(self).__name__


def _check_max(max_creepage, name="maximum creepage"):
    return check.fraction(name, max_creepage)


@dataclass(frozen=True)
class SineProgramme(Programme):
    """The paper's trigonometric programme (Eq. 22, formula lost): 0 → ξmax at T/2 → 0 at T.

    Parameters
    ----------
    max_creepage : float
        ξmax. [-]
    duration : float
        T. [s]
    form : {"sine", "cosine"}
        ``"sine"`` (default): ξ = ξmax sin(π t/T), which rises almost linearly from t = 0 (the paper: "increases
        linearly to the first peak"); ``"cosine"``: ξ = ξmax (1 − cos(2π t/T))/2, which starts with zero slope.
    """

    max_creepage: float = 0.30
    duration: float = 10.0
    form: str = "sine"

    def __post_init__(self):
        _check_max(self.max_creepage)
        check.positive("programme duration", self.duration, "s")
        check.choice("sine-programme form", self.form, ("sine", "cosine"))

    def creepage(self, t: ArrayLike):
        t = np.clip(np.asarray(t, float), 0.0, self.duration)
        if self.form == "sine":
            return self.max_creepage * np.sin(math.pi * t / self.duration)
        return self.max_creepage * 0.5 * (1 - np.cos(2 * math.pi * t / self.duration))

    def describe(self):
        eq = "sin(pi t/T)" if self.form == "sine" else "(1 - cos(2 pi t/T))/2"
        return f"xi = {self.max_creepage * 100:g} % * {eq}, T = {self.duration:g} s"


@dataclass(frozen=True)
class RiseHoldFallProgramme(Programme):
    """wheelrail's stand-in for the paper's Eq. 23 (Fig. 13a; the formula was lost).

    Smooth (half-cosine) rise from 0 to ξpeak over ``rise``, hold until ``duration − fall``, smooth fall to 0 at
    ``duration``. ``limit`` caps the programme (Figs. 14–15: "controlled to be no more than 15 %" / "does not
    exceed 2 %"): ``limit_mode="cap"`` (default) clips it, so the creepage dwells at the limit; ``"scale"``
    rescales the whole programme to peak at the limit.

    Parameters
    ----------
    max_creepage : float
        ξpeak of the uncapped programme. [-]
    duration, rise, fall : float
        [s]
    limit : float, optional
        [-]
    limit_mode : {"cap", "scale"}
    """

    max_creepage: float = 0.30
    duration: float = 10.0
    rise: float = 3.0
    fall: float = 3.0
    limit: float | None = None
    limit_mode: str = "cap"

    def __post_init__(self):
        _check_max(self.max_creepage)
        check.positive("programme duration", self.duration, "s")
        rise = check.positive("rise", self.rise, "s")
        fall = check.positive("fall", self.fall, "s")
        if rise + fall > self.duration:
            raise InputError("rise and fall must fit in the duration [s]")
        if self.limit is not None:
            _check_max(self.limit, "creepage limit")
        check.choice("limit mode", self.limit_mode, ("cap", "scale"))

    def creepage(self, t: ArrayLike):
        t = np.clip(np.asarray(t, float), 0.0, self.duration)
        up = np.clip(t / self.rise, 0, 1)
        down = np.clip((self.duration - t) / self.fall, 0, 1)
        shape = 0.5 * (1 - np.cos(math.pi * np.minimum(up, down)))
        xi = self.max_creepage * shape
        if self.limit is not None:
            xi = np.minimum(xi, self.limit) if self.limit_mode == "cap" else xi * (self.limit / self.max_creepage)
        return xi

    def describe(self):
        s = (
            f"half-cosine rise 0->{self.max_creepage * 100:g} % in {self.rise:g} s, hold, fall in "
            f"{self.fall:g} s (T = {self.duration:g} s)"
        )
        if self.limit is not None:
            s += f", {self.limit_mode} at {self.limit * 100:g} %"
        return s


@dataclass(frozen=True)
class TabulatedProgramme(Programme):
    """A programme from samples, linear in between.

    Attributes
    ----------
    times : tuple of float
        From 0, increasing. [s]
    creepages : tuple of float
        ξ at each time, in [0, 1). [-]
    source : str
        Where the samples came from (file and the columns read), for reports.
    """

    times: tuple
    creepages: tuple
    #: where the samples came from (file and the columns read), for reports
    source: str = field(default="", compare=False)

    def __post_init__(self):
        t, x = np.asarray(self.times, float), np.asarray(self.creepages, float)
        if t.size < 2 or t.shape != x.shape:
            raise InputError("a tabulated programme needs at least two (t, creepage) samples")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(x))):
            raise InputError("programme samples must be finite")
        if np.any(np.diff(t) <= 0) or t[0] != 0:
            raise InputError("programme times must start at 0 s and increase")
        if np.any(x < 0) or np.any(x >= 1):
            raise InputError("programme creepages must lie in [0, 100) %")

    @property
    def duration(self):
        return float(self.times[-1])

    def creepage(self, t: ArrayLike):
        return np.interp(np.asarray(t, float), self.times, self.creepages)

    @classmethod
    def from_csv(cls, path: str | Path) -> TabulatedProgramme:
        """Read a CSV of time and creepage.

        With a header, the columns are found by name (``time``/``t``, ``creepage``/``xi``/``slip``) and their units
        must be stated: ``time [s]`` or ``[ms]``; ``creepage [%]`` or ``creepage [-]`` (a fraction); also
        ``t_s, creepage_pct``. A header that leaves the unit open is refused rather than guessed. Without a
        header the file has two columns, in s and %. Errors name the file's own line numbers.
        """
        (t, x), said = read_columns(path, "programme file", _PROGRAMME_COLUMNS)
        try:
            return cls(tuple(t), tuple(x), source=f"{Path(path).name}: {said}")
        except InputError as exc:
            raise InputError(f"{path}: {exc} (read {said})") from None

    def to_csv(self, path: str | Path) -> None:
        """Write the programme as the CSV :meth:`from_csv` reads (``time [s], creepage [%]``).

        Parameters
        ----------
        path : str or Path
        """
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["time [s]", "creepage [%]"])
            for t, x in zip(self.times, self.creepages):
                w.writerow([repr(float(t)), repr(float(x) * 100)])

    def describe(self):
        where = f" from {self.source}" if self.source else ""
        return f"tabulated{where}, {len(self.times)} samples over {self.duration:g} s"


@dataclass(frozen=True)
class CallableProgramme(Programme):
    """A programme from a Python callable.

    Attributes
    ----------
    function : callable
        t [s] ↦ ξ [-] (vectorised or scalar), in [0, 1).
    duration : float
        [s]
    """

    function: Callable[[float], float]
    duration: float = 10.0

    def creepage(self, t: ArrayLike):
        t = np.asarray(t, float)
        out = np.vectorize(lambda s: float(self.function(s)))(t) if t.ndim else float(self.function(float(t)))
        out = np.asarray(out, float)
        if not np.all(np.isfinite(out)) or np.any(out < 0) or np.any(out >= 1):
            raise InputError("the programme returned a creepage outside [0, 100) % or a non-finite value")
        return out


#: the most time steps a braking run takes (each records every series; 10^6 steps hold some GB)
MAX_STEPS = 1_000_000

_PROGRAMME_COLUMNS = [
    Column(("time", "t"), {"s": 1.0, "ms": 1e-3}),
    Column(("creepage", "xi", "slip"), {"%": 0.01, "pct": 0.01, "percent": 0.01, "-": 1.0, "1": 1.0, "fraction": 1.0}),
]


def _trigonometric(form):
    def make(max_creepage, duration, limit, limit_mode):
        if limit is not None:
            raise InputError("a limit applies to the eq23 programme only")
        return SineProgramme(max_creepage, duration, form)

    return make


def _eq23(max_creepage, duration, limit, limit_mode):
    return RiseHoldFallProgramme(max_creepage, duration, limit=limit, limit_mode=limit_mode)


#: the programmes chosen by name: name -> programme(max_creepage, duration, limit, limit_mode), description
PROGRAMMES = Registry("creepage programme")
PROGRAMMES.register("sine", _trigonometric("sine"), "xi_max sin(pi t/T) (default for Eq. 22)")
PROGRAMMES.register("cosine", _trigonometric("cosine"), "xi_max (1 - cos(2 pi t/T))/2")
PROGRAMMES.register("eq23", _eq23, "rise-hold-fall stand-in for Eq. 23 (Fig. 13a)")
LIMIT_MODES = {"cap": "clip the programme at the limit (it dwells there)", "scale": "rescale it to peak there"}


def programme_from_name(
    name: str, max_creepage: float = 0.30, duration: float = 10.0, limit=None, limit_mode: str = "cap"
) -> Programme:
    """A creepage programme by name or file.

    Parameters
    ----------
    name : str
        ``sine``, ``cosine``, ``eq23`` (:data:`PROGRAMMES`) or a CSV file path (time [s], creepage [%]).
    max_creepage : float
        The named programmes' maximum. [-]
    duration : float
        The named programmes' duration. [s]
    limit : float, optional
        A cap on the ``eq23`` programme. [-]
    limit_mode : {"cap", "scale"}
        Dwell at the cap, or scale the programme to it.

    Returns
    -------
    Programme
    """
    if name in PROGRAMMES:
        return PROGRAMMES[name].function(max_creepage, duration, limit, limit_mode)
    if Path(name).exists():  # (a folder or a device: the reader says what it is)
        return TabulatedProgramme.from_csv(name)
    if Path(name).suffix or "/" in str(name) or "\\" in str(name):
        raise InputError(f"creepage programme file {name!r} not found")
    raise InputError(
        f"unknown creepage programme {name!r}; valid: {', '.join(PROGRAMMES)} or a CSV file (time [s], creepage [%])"
    )


@dataclass(frozen=True)
class BrakingScenario:
    """What is done to the wheelset in a braking run (operating conditions only, SI).

    The defaults are the reference paper's case: 300 km/h, 0.75 m/s², 25 °C, the trigonometric programme to
    30 % over 10 s, Δt = 10 ms.

    Parameters
    ----------
    initial_speed : float
        Vehicle speed v0 at t = 0. [m/s]
    deceleration : float
        Constant train deceleration a (v = v0 − a t, the paper's Fig. 7). [m/s²]
    ambient_temperature : float
        Temperature of wheel and rail away from the contact. [°C]
    programme : Programme
        Creepage ξ(t); its duration is the run's.
    time_step : float
        [s]
    name : str
        A label for reports.
    """

    initial_speed: float = 300 / 3.6
    deceleration: float = 0.75
    ambient_temperature: float = 25.0
    programme: Programme = field(default_factory=SineProgramme)
    time_step: float = 0.01
    name: str = ""

    def __post_init__(self):
        v0 = check.positive("initial_speed", self.initial_speed, "m/s")
        a = check.real("deceleration", self.deceleration, "m/s²")
        check.temperature("ambient_temperature", self.ambient_temperature)
        dt = check.positive("time_step", self.time_step, "s")
        if not isinstance(self.programme, Programme):
            raise InputError("programme must be a Programme (SineProgramme, RiseHoldFallProgramme, ...)")
        T = self.duration
        if v0 - a * T <= 0:
            raise InputError(
                f"a deceleration of {a:g} m/s² stops the train after {v0 / a:.2f} s, before the run ends at {T:g} s"
            )
        if dt > T:
            raise InputError(f"time step {dt:g} s exceeds the duration {T:g} s")
        n = T / dt
        if n > MAX_STEPS:
            raise InputError(f"time step {dt:g} s makes {n:.3g} steps of the {T:g} s run, more than {MAX_STEPS:g}: use "
                             f"at least {T / MAX_STEPS:.3g} s")  # fmt: skip
        if abs(n - round(n)) > 1e-6 * max(1.0, n):
            nice = [c * 10.0**e for e in range(-4, 2) for c in (1, 2, 2.5, 5)]
            ok = [c for c in nice if c <= dt and abs(T / c - round(T / c)) < 1e-9 * T / c]
            suggestion = max(ok) if ok else T / max(1, math.ceil(n))
            raise InputError(
                f"time step {dt:g} s does not divide the duration {T:g} s into whole steps (the run would end at "
                f"{round(n) * dt:g} s): use e.g. {suggestion:.6g} s"
            )

    @property
    def duration(self) -> float:
        """The programme's duration. [s]"""
        return float(self.programme.duration)

    @property
    def times(self) -> np.ndarray:
        """The step ends 0, Δt, …, T. [s]"""
        n = int(round(self.duration / self.time_step))
        return np.linspace(0.0, n * self.time_step, n + 1)

    def vehicle_speed(self, t: ArrayLike):
        """Vehicle speed v(t) = v0 − a t.

        Parameters
        ----------
        t : float or array_like
            Time. [s]

        Returns
        -------
        ndarray
            v. [m/s]
        """
        return self.initial_speed - self.deceleration * np.asarray(t, float)

    def describe(self) -> dict:
        """JSON-ready description (SI)."""
        return {
            "name": self.name,
            "initial_speed_mps": self.initial_speed,
            "deceleration_mps2": self.deceleration,
            "ambient_temperature_C": self.ambient_temperature,
            "duration_s": self.duration,
            "time_step_s": self.time_step,
            "programme": self.programme.describe(),
        }
