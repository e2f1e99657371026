"""Executors for embarrassingly parallel work (sweeps, fits, population optimisers).

``executor`` arguments accept ``"process"`` (default: a local process pool, one worker per core),
``"serial"`` (or ``None``), or any ``concurrent.futures.Executor`` -- e.g. a Dask cluster's
``distributed.Client(...).get_executor()``.  Each worker builds its own models and installs the
MuJoCo callbacks in its own process; every evaluation starts from a reset state, so results do not
depend on the executor.
"""
from __future__ import annotations

import contextlib
import os
from concurrent.futures import Executor, ProcessPoolExecutor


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
        with ProcessPoolExecutor(max_workers=workers) as pool:
            yield pool
    elif isinstance(executor, Executor) or hasattr(executor, "map"):
        yield executor
    else:
        raise ValueError(f"executor = {executor!r}; expected 'process', 'serial', None or a concurrent.futures.Executor")


def pmap(fn, items, executor=None, chunksize: int = 1) -> list:
    """``list(map(fn, items))`` on ``executor`` (order preserved)."""
    items = list(items)
    if executor is None:
        return [fn(x) for x in items]
    try:
        return list(executor.map(fn, items, chunksize=chunksize))
    except TypeError:  # executors without chunksize (e.g. Dask's ClientExecutor)
        return list(executor.map(fn, items))
