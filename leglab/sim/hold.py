"""Who holds leglab's MuJoCo callbacks, across threads (used by :mod:`leglab.sim.engine` and the compiles).

Blocks of :func:`leglab.sim.engine.hill_callbacks` in any thread share one installation, counted in :data:`HOLD`; a
compile waits until no block holds them, because compiling with Python callbacks installed fails
(MuJoCo notes §0, docs/sources.md)."""
from __future__ import annotations

import contextlib
import threading
from collections.abc import Iterator

COND = threading.Condition()
#: holders: open blocks in all threads; set: the backend installed ("native" / "python") or None; compiling: compiles
#: in progress; waiting: compiles waiting for the holders (new outer blocks wait behind them, so a compile cannot
#: starve while other threads keep stepping)
HOLD = {"holders": 0, "set": None, "compiling": 0, "waiting": 0}
LOCAL = threading.local()   # per thread: how many hill_callbacks() blocks it is inside


def getters() -> tuple:
    """MuJoCo's getters of the three callbacks leglab installs (act_dyn, act_bias, passive)."""
    import mujoco
    return (mujoco.get_mjcb_act_dyn, mujoco.get_mjcb_act_bias, mujoco.get_mjcb_passive)


def own_depth() -> int:
    """How many hill_callbacks() blocks the calling thread is inside."""
    return getattr(LOCAL, "depth", 0)


@contextlib.contextmanager
def compile_guard() -> Iterator[None]:
    """Hold off leglab's callbacks while a model compiles: waits for other threads' blocks to end (and keeps new ones
    out until the compile is done).  Inside one's own block it raises RuntimeError."""
    if own_depth():
        raise RuntimeError("a model is compiled inside hill_callbacks(); compile models outside it")
    with COND:
        HOLD["waiting"] += 1
        try:
            COND.wait_for(lambda: HOLD["holders"] == 0)
        finally:
            HOLD["waiting"] -= 1
        HOLD["compiling"] += 1
    try:
        names = [g.__name__.replace("get_", "") for g in getters() if g() is not None]
        if names:
            raise RuntimeError(f"MuJoCo callbacks {names} are installed; compile models outside hill_callbacks()")
        yield
    finally:
        with COND:
            HOLD["compiling"] -= 1
            COND.notify_all()
