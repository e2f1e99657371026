"""SIGINT / SIGTERM for the command line: raised as exceptions so atomic writes clean up, but never in the middle
of a rendered frame (an exception raised between the GL calls of one frame, with the context then freed while
unwinding, can crash Mesa's renderer: seen once as a segfault after SIGTERM)."""
from __future__ import annotations

import contextlib
import signal


class Terminated(BaseException):
    """SIGTERM, raised like KeyboardInterrupt so that ``finally`` blocks and atomic writes clean up."""


_state = {"deferring": 0, "pending": None}


def _handler(signum, frame):
    exc = KeyboardInterrupt if signum == signal.SIGINT else Terminated
    if _state["deferring"]:
        _state["pending"] = exc
        return
    raise exc()


@contextlib.contextmanager
def deferred():
    """Signals that arrive inside the block are raised at the next :func:`checkpoint` after it."""
    _state["deferring"] += 1
    try:
        yield
    finally:
        _state["deferring"] -= 1


def checkpoint() -> None:
    """Raise a signal that arrived during a :func:`deferred` block."""
    exc = _state["pending"]
    if exc is not None and not _state["deferring"]:
        _state["pending"] = None
        raise exc()


@contextlib.contextmanager
def handled():
    """Install the handlers for SIGINT and SIGTERM for the duration of the block (main thread only)."""
    import threading
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, _handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
        _state["pending"] = None
