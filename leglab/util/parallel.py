"""Executors for embarrassingly parallel work (sweeps, fits, population optimisers).

``executor`` arguments accept ``"process"`` (default: a local process pool, one worker per core),
``"serial"`` (or ``None``), or any ``concurrent.futures.Executor`` -- e.g. a Dask cluster's
``distributed.Client(...).get_executor()``.  Each worker builds its own models and installs the
MuJoCo callbacks in its own process; every evaluation starts from a reset state, so results do not
depend on the executor.
"""
from __future__ import annotations

import contextlib
import inspect
import os
import sys
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Executor, ProcessPoolExecutor


def quiet_worker() -> None:
    """A pool worker ignores Ctrl-C (the terminal sends SIGINT to the whole process group, and the parent, which
    handles it, shuts the pool down) and dies with its parent: a parent killed by SIGKILL cannot shut its pool down,
    and its workers (~240 MB each) ran on for ever, re-parented to init.  On Linux the kernel sends the worker
    SIGTERM when the parent dies (prctl PR_SET_PDEATHSIG); elsewhere a daemon thread watches the parent's pid."""
    import signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    import multiprocessing
    signal.signal(signal.SIGTERM, signal.SIG_DFL)   # a fork inherits the parent's handler: let SIGTERM end it
    known = multiprocessing.parent_process()   # the pool's process, known before this worker could be orphaned
    parent = known.pid if known is not None else os.getppid()
    if not _parent_death_signal(signal.SIGTERM):
        import threading
        import time

        def watch():
            while os.getppid() == parent:
                time.sleep(1.0)
            os._exit(1)
        threading.Thread(target=watch, name="leglab-parent-watch", daemon=True).start()
    if os.getppid() != parent:   # the parent died before the signal was armed
        os._exit(1)


def _parent_death_signal(sig) -> bool:
    """Ask the kernel to send ``sig`` to this process when its parent dies (Linux prctl); False where unavailable."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        import ctypes
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(1, int(sig), 0, 0, 0) == 0   # 1 = PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        return False


@contextlib.contextmanager
def executor_context(executor="process", max_workers: int | None = None):
    """Yield an Executor (or None for serial); a pool created here is shut down on exit."""
    if executor is None or executor == "serial":
        yield None
    elif executor == "process":
        workers = max_workers or os.cpu_count() or 1
        if workers <= 1:
            yield None
            return
        with ProcessPoolExecutor(max_workers=workers, initializer=quiet_worker) as pool:
            yield pool
    elif isinstance(executor, Executor) or hasattr(executor, "map"):
        yield executor
    else:
        raise ValueError(f"executor = {executor!r}; expected 'process', 'serial', None or a concurrent.futures.Executor")


def _takes_chunksize(executor) -> bool:
    """Whether ``executor.map`` accepts ``chunksize`` (concurrent.futures' do; Dask's ClientExecutor does not)."""
    try:
        params = inspect.signature(executor.map).parameters
    except (TypeError, ValueError):  # a builtin without a signature: call it plainly
        return False
    return "chunksize" in params or any(p.kind is p.VAR_KEYWORD for p in params.values())


def imap(fn: Callable, items: Iterable, executor: Executor | None = None, chunksize: int = 1) -> Iterator:
    """``map(fn, items)`` on ``executor`` (None: serial), lazily and in order; ``chunksize`` where supported."""
    items = list(items)
    if executor is None:
        return map(fn, items)
    if _takes_chunksize(executor):
        return executor.map(fn, items, chunksize=chunksize)
    return executor.map(fn, items)


def pmap(fn: Callable, items: Iterable, executor: Executor | None = None, chunksize: int = 1) -> list:
    """``list(map(fn, items))`` on ``executor``, order preserved.

    Args:
        fn: the function, applied to each item (picklable for a process pool).
        items: the inputs.
        executor: None for serial, or a ``concurrent.futures.Executor``-like object with ``map``.
        chunksize: items per task where the executor supports it.

    Returns:
        The results in the order of ``items``.  An exception raised by ``fn`` propagates unchanged.
    """
    return list(imap(fn, items, executor, chunksize))
