"""Progress of a long stage on stderr, through tqdm (one way for every command).

On a terminal a stage shows a tqdm bar with its rate and ETA. Off a terminal (a log, ``make demo``, CI), or
with ``--json``, there are no bars: a stage that is still running after :data:`QUIET_SECONDS` says so in one
line (with the count and the ETA so far), and says once more when it ends; a short stage says nothing. tqdm is
imported only when a bar is drawn, so a short command does not pay for it.
"""

from __future__ import annotations

import sys
import time

__all__ = ["Progress", "QUIET_SECONDS"]

#: a stage quieter than this says nothing off a terminal [s]
QUIET_SECONDS = 2.0


class Progress:
    """One stage's progress.

    Parameters
    ----------
    label : str
        What runs (``"braking"``, ``"adhesion map"``).
    total : int, optional
        How many items the stage has (unknown: a count without ETA).
    unit : str
        What an item is (``"steps"``, ``"evaluations"``).
    bar : bool, optional
        Draw a bar (default: stderr is a terminal).
    stream : file, optional
        Default ``sys.stderr``.

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> p = Progress("demo", total=3, bar=False, stream=out)
    >>> for i in range(1, 4):
    ...     p.update(i)
    >>> p.close()
    >>> out.getvalue()  # a stage shorter than QUIET_SECONDS says nothing off a terminal
    ''
    """

    def __init__(self, label: str, total: int | None = None, unit: str = "it", bar: bool | None = None,
                 stream=None):  # fmt: skip
        self.label, self.total, self.unit = label, total, unit
        self._stream = stream
        self.bar = (getattr(self.stream, "isatty", lambda: False)()) if bar is None else bool(bar)
        self.t0 = time.perf_counter()
        self.done = 0
        self._tqdm = None
        self._said = False
        self._closed = False

    @property
    def stream(self):
        """Where the stage writes: the given stream, or the current ``sys.stderr`` (looked up at each write)."""
        return self._stream or sys.stderr

    def _say(self, line: str) -> None:
        try:
            self.stream.write(line + "\n")
            self.stream.flush()
        except (OSError, ValueError):  # a closed or broken stream: progress is never worth an error
            pass

    @property
    def closed(self) -> bool:
        """The stage has ended."""
        return self._closed

    def _eta(self) -> str:
        if not self.total or not self.done:
            return ""
        rate = self.done / max(time.perf_counter() - self.t0, 1e-9)
        return f", ETA {max(self.total - self.done, 0) / rate:.0f} s"

    def update(self, done: int, total: int | None = None, note: str | None = None) -> None:
        """The stage has ``done`` items (of ``total``, if it is now known); ``note`` is shown beside the bar."""
        if total is not None and total != self.total:
            self.total = total
            if self._tqdm is not None:
                self._tqdm.total = total
        if self.bar:
            if self._tqdm is None:
                from tqdm import tqdm

                self._tqdm = tqdm(total=self.total, desc=self.label, unit=f" {self.unit}", file=self.stream,
                                  leave=True)  # fmt: skip
            self._tqdm.update(done - self.done)
            if note:
                self._tqdm.set_postfix_str(note, refresh=False)
        elif not self._said and time.perf_counter() - self.t0 > QUIET_SECONDS:
            of = f"/{self.total}" if self.total else ""
            extra = f" ({note})" if note else ""
            self._say(f"wheelrail: {self.label}: {done}{of} {self.unit}{self._eta()}{extra} ...")
            self._said = True
        self.done = done

    def __call__(self, done: int, total: int | None = None) -> None:
        """The callback form ``progress(i, n)`` the computations take; the stage closes when ``i == n``."""
        self.update(done, total)
        if self.total is not None and done >= self.total:
            self.close()

    def close(self, note: str | None = None) -> None:
        """End the stage (a line off a terminal when it took longer than :data:`QUIET_SECONDS`)."""
        if self._closed:
            return
        self._closed = True
        elapsed = time.perf_counter() - self.t0
        if self._tqdm is not None:
            try:
                self._tqdm.close()
            except (OSError, ValueError):
                pass
        elif not self.bar and (self._said or elapsed > QUIET_SECONDS):
            extra = f"; {note}" if note else ""
            self._say(f"wheelrail: {self.label}: done, {self.done} {self.unit} in {elapsed:.1f} s{extra}")
        if self._tqdm is not None and note:
            self._say(f"wheelrail: {self.label}: {note}")
