"""Rail conditions along the track: which parameter set the wheels meet where (docs/closed-loop.md §4)."""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

from wheelrail._io import read_text, resolve_from
from wheelrail.errors import InputError

__all__ = ["TrackConditions", "Section"]


@dataclass(frozen=True)
class Section:
    """The rail condition from ``start`` to ``end`` (``inf``: to the end of the track). [m]

    A contaminated section (``clean`` given) holds a contamination level per track position, ``level`` (1: the
    rail of ``params``; 0: the rail of ``clean``) before the train, which each passing wheel lowers by the
    frictional energy it dissipates there: level ← level · exp(−e/``cleaning``), e the energy per unit area of
    the rail's running band [J/m²] (the degraded-adhesion mechanism of Allotta, Meli, Ridolfi & Rindi, Tribology
    International 69 (2014): the sliding energy cleans the surfaces and the adhesion recovers). An axle meets
    μ = level · μ_params + (1 − level) · μ_clean (docs/closed-loop.md §4). With ``recovery`` [s] the level
    relaxes back to its value before the train between passes, level ← level0 − (level0 − level) e^(−Δt/recovery)
    (fresh water running back; 0: no recovery).

    Attributes
    ----------
    start, end : float
        The section's extent (``end`` ``inf``: to the end of the track). [m]
    params : str
        The parameter set of its rail (a name or a file).
    clean : str, optional
        The set of the clean rail under a contamination.
    level : float
        The contamination before the train, in [0, 1]. [-]
    cleaning : float
        The frictional energy per unit area that lowers the level by 1/e. [J/m²]
    recovery : float
        The level's recovery time between passes (0: none). [s]
    """

    start: float
    end: float
    params: str
    clean: str | None = None
    level: float = 1.0
    cleaning: float = 0.0
    recovery: float = 0.0

    def __post_init__(self):
        if self.clean is None:
            if self.cleaning != 0.0 or self.level != 1.0 or self.recovery != 0.0:
                raise InputError("a track section's contamination and cleaning energy need its clean_params")
            return
        if not (isinstance(self.level, (int, float)) and 0.0 <= self.level <= 1.0):
            raise InputError(f"contamination = {self.level!r} must lie in [0, 1]")
        if not (isinstance(self.cleaning, (int, float)) and self.cleaning > 0.0 and math.isfinite(self.cleaning)):
            raise InputError(f"cleaning_energy_kJ_m2 = {self.cleaning / 1e3!r} must be positive [kJ/m²]")
        if not (isinstance(self.recovery, (int, float)) and self.recovery >= 0.0 and math.isfinite(self.recovery)):
            raise InputError(f"recovery_time_s = {self.recovery!r} must not be negative [s]")


@dataclass(frozen=True)
class TrackConditions:
    """Contiguous sections of rail condition from 0 m on; the last one runs to the end.

    A TOML file::

        [[section]]
        start_m = 0
        end_m = 800
        params = "dry"
        [[section]]
        start_m = 800
        end_m = 1200
        params = "very-low-adhesion"
        clean_params = "low-adhesion"      # optional: a contaminated patch the wheels clean
        contamination = 1.0                # its level before the train [0..1]
        cleaning_energy_kJ_m2 = 2.0        # the frictional energy that lowers it by 1/e
        recovery_time_s = 0.0              # how fast it comes back between passes (0: not at all)
        [[section]]
        start_m = 1200
        params = "dry"        # open-ended

    Attributes
    ----------
    sections : tuple of Section
        Contiguous, from 0 m on.
    """

    sections: tuple

    def __post_init__(self):
        secs = self.sections
        if not secs:
            raise InputError("a track needs at least one section")
        if secs[0].start != 0.0:
            raise InputError(f"the first track section must start at 0 m, not {secs[0].start:g} m")
        for a, b in zip(secs[:-1], secs[1:]):
            if b.start != a.end:
                kind = "a gap" if b.start > a.end else "an overlap"
                raise InputError(f"track sections leave {kind} between {a.end:g} m and {b.start:g} m")
        for s in secs:
            if not s.end > s.start:
                raise InputError(f"track section {s.start:g}..{s.end:g} m is empty")
        if math.isfinite(secs[-1].end):
            raise InputError("the last track section must be open-ended (no end_m)")

    @classmethod
    def uniform(cls, params: str) -> TrackConditions:
        return cls((Section(0.0, math.inf, params),))

    @classmethod
    def from_toml(cls, path) -> TrackConditions:
        path = Path(path)
        try:
            data = tomllib.loads(read_text(path, "track file"))
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"{path}: not valid TOML ({exc})") from None
        rows = data.get("section")
        extra = set(data) - {"section"}
        if extra or not isinstance(rows, list):
            raise InputError(f"{path}: a track file holds [[section]] tables (start_m, end_m, params) only")
        secs = []
        for i, r in enumerate(rows, 1):
            unknown = set(r) - {"start_m", "end_m", "params", "clean_params", "contamination", "cleaning_energy_kJ_m2",
                                "recovery_time_s"}  # fmt: skip
            if unknown or "start_m" not in r or "params" not in r:
                raise InputError(f"{path}: section {i} needs start_m and params (and end_m but the last)"
                                 + (f"; unknown: {', '.join(sorted(unknown))}" if unknown else ""))  # fmt: skip
            try:
                start, end = float(r["start_m"]), float(r.get("end_m", math.inf))
                level = float(r.get("contamination", 1.0))
                cleaning = float(r.get("cleaning_energy_kJ_m2", 0.0)) * 1e3
                recovery = float(r.get("recovery_time_s", 0.0))
            except (TypeError, ValueError):
                raise InputError(f"{path}: section {i}: start_m, end_m, contamination, cleaning_energy_kJ_m2 and "
                                 "recovery_time_s must be numbers") from None  # fmt: skip
            if not (math.isfinite(start) and (math.isfinite(end) or end == math.inf)):
                raise InputError(f"{path}: section {i}: start_m = {start:g} and end_m = {end:g} must be finite "
                                 "positions in m (leave end_m out on the last section for an open end)")  # fmt: skip
            clean = r.get("clean_params")

            def beside(name):  # a parameter file named by the track file is found beside it
                return resolve_from(name, path) if str(name).endswith(".toml") else str(name)

            try:
                secs.append(Section(start, end, beside(r["params"]), None if clean is None else beside(clean), level,
                                    cleaning, recovery))  # fmt: skip
            except InputError as exc:
                raise InputError(f"{path}: section {i}: {exc}") from None
        try:
            return cls(tuple(secs))
        except InputError as exc:
            raise InputError(f"{path}: {exc}") from None

    @property
    def parameter_sets(self) -> list[str]:
        """The distinct sets (a section's, then its clean rail's), in order of first appearance."""
        names = []
        for s in self.sections:
            names += [s.params] + ([s.clean] if s.clean is not None else [])
        return list(dict.fromkeys(names))

    @property
    def contaminated(self) -> bool:
        """Some section holds a contamination the wheels clean."""
        return any(s.clean is not None for s in self.sections)

    def index_at(self, position: float) -> int:
        """The parameter set at a track position.

        Parameters
        ----------
        position : float
            Track position. [m]

        Returns
        -------
        int
            Index into :attr:`parameter_sets`.
        """
        names = self.parameter_sets
        for s in self.sections:
            if position < s.end:
                return names.index(s.params)
        return names.index(self.sections[-1].params)
