"""Rail conditions along the track: which parameter set the wheels meet where (docs/closed-loop.md §4)."""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

from wheelrail._io import read_text
from wheelrail.errors import InputError

__all__ = ["TrackConditions", "Section"]


@dataclass(frozen=True)
class Section:
    """The rail condition from ``start`` to ``end`` (``inf``: to the end of the track). [m]"""

    start: float
    end: float
    params: str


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
        params = "wet"
        [[section]]
        start_m = 1200
        params = "dry"        # open-ended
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
            unknown = set(r) - {"start_m", "end_m", "params"}
            if unknown or "start_m" not in r or "params" not in r:
                raise InputError(f"{path}: section {i} needs start_m and params (and end_m but the last)")
            try:
                start, end = float(r["start_m"]), float(r.get("end_m", math.inf))
            except (TypeError, ValueError):
                raise InputError(f"{path}: section {i}: start_m and end_m must be numbers [m]") from None
            secs.append(Section(start, end, str(r["params"])))
        try:
            return cls(tuple(secs))
        except InputError as exc:
            raise InputError(f"{path}: {exc}") from None

    @property
    def parameter_sets(self) -> list[str]:
        """The distinct sets, in order of first appearance."""
        return list(dict.fromkeys(s.params for s in self.sections))

    def index_at(self, position: float) -> int:
        """Index (into :attr:`parameter_sets`) of the set at a position. [m]"""
        names = self.parameter_sets
        for s in self.sections:
            if position < s.end:
                return names.index(s.params)
        return names.index(self.sections[-1].params)
