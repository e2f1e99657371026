"""Progress of long work: a tqdm bar on a terminal, a plain line every few seconds in a log.

A bar redraws itself many times a second, which is right on a terminal and wrong in a log file or a CI capture (a
1500-simulation search wrote hundreds of kilobytes of bar updates).  :func:`bar` gives a tqdm bar only when the
stream is a terminal; elsewhere a :class:`LogProgress` that writes one line at most every :data:`LOG_EVERY` seconds
and one at the end.  Both have tqdm's ``update``, ``close``, context manager and iteration.
"""
from __future__ import annotations

import sys
import time
from collections.abc import Iterable

#: seconds between two lines of a :class:`LogProgress`
LOG_EVERY = 10.0


class LogProgress:
    """tqdm's interface for a stream that is not a terminal: a line ``desc: n/total unit (elapsed)`` when it starts,
    then at most every ``every`` seconds, and a last one on :meth:`close`."""

    def __init__(self, iterable: Iterable | None = None, total: int | None = None, desc: str = "", unit: str = "it",
                 file=None, every: float = LOG_EVERY):
        self.iterable, self.desc, self.unit, self.every = iterable, desc, unit, every
        self.total = total if total is not None else (len(iterable) if hasattr(iterable, "__len__") else None)
        self.file = file if file is not None else sys.stderr
        self.n, self.t0 = 0, time.monotonic()
        self._last, self._closed, self.postfix = self.t0, False, ""
        if type(self) is LogProgress:
            self._line()  # the log says at once that the work began

    def _line(self) -> None:
        of = f"/{self.total}" if self.total is not None else ""
        post = f", {self.postfix}" if self.postfix else ""
        print(f"{self.desc}: {self.n}{of} {self.unit} ({time.monotonic() - self.t0:.0f} s{post})", file=self.file,
              flush=True)

    def set_postfix(self, **values: object) -> None:
        """What the next line adds (tqdm's postfix): ``key=value`` pairs."""
        self.postfix = ", ".join(f"{k}={v}" for k, v in values.items())

    def update(self, n: int = 1) -> None:
        self.n += n
        now = time.monotonic()
        if now - self._last >= self.every:
            self._last = now
            self._line()

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._line()

    def __iter__(self):
        for item in self.iterable:
            yield item
            self.update()
        self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class _Silent(LogProgress):
    def update(self, n: int = 1) -> None:
        self.n += n

    def close(self) -> None:
        self._closed = True


def bar(iterable: Iterable | None = None, *, total: int | None = None, desc: str = "", unit: str = "it",
        file=None, enabled: bool = True, leave: bool = True):
    """A progress bar on ``file`` (default stderr): tqdm's on a terminal, :class:`LogProgress` otherwise, nothing
    shown when not ``enabled``.  Wraps ``iterable`` when given."""
    file = file if file is not None else sys.stderr
    if not enabled:
        return _Silent(iterable, total, desc, unit, file)
    if getattr(file, "isatty", lambda: False)():
        from tqdm import tqdm
        return tqdm(iterable, total=total, desc=desc, unit=unit, file=file, leave=leave)
    return LogProgress(iterable, total, desc, unit, file)
