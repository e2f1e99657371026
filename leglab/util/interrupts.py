"""SIGINT / SIGTERM for the command line: raised as exceptions so atomic writes clean up, but never in the middle
of a rendered frame (an exception raised between the GL calls of one frame, with the context then freed while
unwinding, can crash Mesa's renderer: seen once as a segfault after SIGTERM).  A signal whose exception was
swallowed (raised inside a C callback) stays pending: the next checkpoint or atomic write raises it, so the run
still ends (130 / 143) and no output is replaced."""
from __future__ import annotations

import contextlib
import signal


class Terminated(BaseException):
    """SIGTERM, raised like KeyboardInterrupt so that ``finally`` blocks and atomic writes clean up."""


_state = {"deferring": 0, "pending": None}


#: modules whose Python code runs inside C callbacks during a numba compile: an exception raised there is printed as
#: "Exception ignored" and lost, so a signal that lands in them is delivered again a moment later
_COMPILER_MODULES = ("llvmlite", "numba")
_REDELIVER_S = 0.05


def _in_compiler(frame) -> bool:
    while frame is not None:
        if str(frame.f_globals.get("__name__", "")).startswith(_COMPILER_MODULES):
            return True
        frame = frame.f_back
    return False


def _redeliver(signum) -> None:
    import os
    import threading
    timer = threading.Timer(_REDELIVER_S, os.kill, (os.getpid(), signum))
    timer.daemon = True
    timer.start()


def _handler(signum, frame):
    exc = KeyboardInterrupt if signum == signal.SIGINT else Terminated
    # recorded before anything else: should its exception still be lost, the next checkpoint and every atomic write
    # raise it again
    _state["pending"] = exc
    if _state["deferring"]:
        return
    if _in_compiler(frame):   # numba is compiling: try again when it has left its C callbacks
        _redeliver(signum)
        return
    raise exc()


def pending() -> bool:
    """True if a SIGINT / SIGTERM arrived that has not been handled (the CLI clears it when it exits)."""
    return _state["pending"] is not None


def pending_signal():
    """The exception class of a SIGINT / SIGTERM that arrived and was not handled (KeyboardInterrupt, Terminated), or
    None.  Set before its exception is raised, so it survives an exception that a C extension converted (a Ctrl-C
    during an import becomes "ImportError: initialization failed")."""
    return _state["pending"]


def clear() -> None:
    """Forget a signal that was handled (the command line's exit handlers call this)."""
    _state["pending"] = None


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
