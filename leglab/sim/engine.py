"""MuJoCo glue: the Hill-MTC callbacks, installed only while a leglab model computes.

MuJoCo callbacks are process-wide (docs/sources.md, MuJoCo notes §0, §2).  leglab installs
``mjcb_act_dyn``, ``mjcb_act_bias`` and ``mjcb_passive`` only inside :func:`hill_callbacks` and
removes them on exit, also after an exception, so other models compile and step unaffected.
The callbacks read every parameter from the model they are called with (``actuator_user``), so
one set of callbacks serves any number of leglab models with different parameters.

Per MTC actuator (``dyntype="user"``, ``actdim=2``): ``act = [gamma_rel, l_CE]``, the callbacks write
``act_dot`` (VSB §5-§6) and return the force ``-F_SE`` through the bias (the fixed tendon carries the
linear moment arms a1; ``mjcb_passive`` adds the torque of the quadratic length-angle terms so the
moment arm is the exact r(theta) = dl/dtheta of VSB §3).
"""
from __future__ import annotations

import contextlib
import os
import warnings
from collections.abc import Iterator

import mujoco
import numpy as np

from leglab.sim import passive
from leglab.sim.diagnostics import (  # noqa: F401  (re-exported: the engine's state readout and checks)
    MTC_FPE,
    MTC_FSE,
    MTC_GAMMA,
    MTC_LCE,
    MTC_LENGTH,
    MTC_Q,
    MTC_ROWS,
    check_state,
    mtc_state,
    mtc_state_series,
    state_name,
)
from leglab.sim.hold import COND as _COND
from leglab.sim.hold import HOLD as _HOLD
from leglab.sim.hold import LOCAL as _HOLD_LOCAL
from leglab.sim.hold import getters as hold_getters
from leglab.sim.hold import own_depth
from leglab.sim.structure import layout, structure, write_layout  # noqa: F401  (re-exported)
from leglab.util.errors import SimulationDiverged  # noqa: F401  (re-exported)


# ---- the Python callbacks -----------------------------------------------------------------------
# MuJoCo's callbacks are process-wide: a model that is not leglab's (no leglab_layout of this version) passes through
# untouched, as with the native callbacks, so another thread's MuJoCo model steps as if leglab were not there
def _leglab_layout(m):
    lay = layout(m)
    if lay.size < passive.SIZE or lay[passive.H_VERSION] != passive.VERSION:
        return None
    return lay if lay[passive.H_NU] == m.nu and lay[passive.H_NUSER] == m.nuser_actuator else None


def _act_dyn(m, d, i):
    lay = _leglab_layout(m)
    if lay is None:
        return 0.0
    row = int(lay[passive.H_ROWS]) + passive.ROW * i
    if lay[row] == passive.ROW_ANCHOR:
        return passive.anchor_rate(lay, d.qpos, d.qvel, d.act, m.numeric_data)
    if lay[row] != passive.ROW_MTC:
        return 0.0
    adr = int(lay[row + passive.R_ACTADR])
    dg, dl = passive.mtc_dyn(lay, i, m.actuator_user[i], d.act, d.ctrl[i], d.actuator_length[i],
                             d.actuator_velocity[i], d.qpos)
    d.act_dot[adr] = dg      # with actdim > 1 MuJoCo ignores the return value
    d.act_dot[adr + 1] = dl
    return 0.0


def _act_bias(m, d, i):
    lay = _leglab_layout(m)
    if lay is None:
        return 0.0
    if lay[int(lay[passive.H_ROWS]) + passive.ROW * i] != passive.ROW_MTC:
        return 0.0
    return passive.mtc_bias(lay, i, m.actuator_user[i], d.act, d.actuator_length[i], d.actuator_velocity[i],
                            d.qpos)


def _passive(m, d):
    lay = _leglab_layout(m)
    if lay is None:
        return
    if m.nu:
        passive.quadratic_torques(lay, m.actuator_user.ravel(), m.nuser_actuator, d.act, d.actuator_length, d.qpos,
                                  d.qfrc_passive)
    passive.apply_laws(lay, d.qpos, d.qvel, d.act, d.qfrc_passive, m.numeric_data)


_OURS = (_act_dyn, _act_bias, _passive)
_GETTERS = hold_getters()
_SETTERS = (mujoco.set_mjcb_act_dyn, mujoco.set_mjcb_act_bias, mujoco.set_mjcb_passive)


def installed() -> bool:
    return any(g() is not None for g in _GETTERS)


#: callback implementations: ``"native"`` (numba cfuncs, the default) and ``"python"`` (the reference path).  A run
#: takes its backend as an argument (``JumpRun(..., backend=)``, the ``simulate`` functions); None means the
#: ``LEGLAB_BACKEND`` environment variable, read when the run starts, else native.  No module-level switch.
BACKENDS = ("native", "python")


def _callback_set(backend: str):
    if backend == "python":
        _warn_python_beside_threads()
        return _OURS
    if backend == "native":
        from leglab.sim import native
        return tuple(cb.ctypes for cb in native.callbacks())
    raise ValueError(f"backend = {backend!r} is unknown; expected one of {list(BACKENDS)}")


def requested_backend(backend: str | None = None) -> str:
    """The backend asked for: the argument, else ``LEGLAB_BACKEND`` (read now), else native; ValueError naming where
    an unknown name came from.  No probe: cheap enough to check before any work."""
    source = "backend"
    if backend is None:
        source = "the environment variable LEGLAB_BACKEND"
        backend = os.environ.get("LEGLAB_BACKEND", "native")
    if backend not in BACKENDS:
        raise ValueError(f"{source} = {backend!r} is unknown; expected one of {list(BACKENDS)} (native is the "
                         "default)")
    return backend


def resolve_backend(backend: str | None = None) -> str:
    """The backend to use (:func:`requested_backend`); native falls back to Python, with a RuntimeWarning (shown once
    per calling line by Python's warning filter), where the native callbacks cannot be compiled."""
    backend = requested_backend(backend)
    if backend == "native":
        from leglab.sim import native
        if not native.available():
            warnings.warn("leglab: native callbacks unavailable here, using the Python callbacks", RuntimeWarning,
                          stacklevel=2)
            return "python"
    return backend


@contextlib.contextmanager
def hill_callbacks(backend: str | None = None) -> Iterator[None]:
    """Install leglab's callbacks for the duration of the block, then remove them (also on error).

    Nested use is allowed, and so are blocks in several threads at once: they share one installation, which the
    last block to end removes (a compile in another thread waits for it, :func:`leglab.sim.hold.compile_guard`).  Raises
    RuntimeError if a foreign callback is installed, or if a block of the other backend is running.

    Args:
        backend: ``"native"`` (numba cfuncs) or ``"python"`` (the reference implementation; both run the same
            kernels); None for :func:`resolve_backend`'s choice.

    Yields:
        Nothing; step leglab models inside the block.
    """
    with _COND:
        active = _HOLD["set"]
    if active is not None and backend in (None, active):
        name = active   # join the running blocks (resolving "native" would compile a probe model: not now)
    elif active is not None:
        raise RuntimeError(f"leglab's {active} callbacks are in use (another block or thread); a {backend} block "
                           "cannot run beside them: use one backend per process")
    else:
        name = resolve_backend(backend)
    ours = _callback_set(name)
    with _COND:
        if not own_depth():   # an outer block waits for compiles (a nested one holds the callbacks already)
            _COND.wait_for(lambda: _HOLD["compiling"] == 0 and _HOLD["waiting"] == 0)
        if _HOLD["holders"] == 0:
            current = tuple(g() for g in _GETTERS)
            if any(c is not None and c is not o for c, o in zip(current, ours)):
                raise RuntimeError("another MuJoCo act_dyn/act_bias/passive callback is installed; "
                                   "leglab will not replace it")
            for setter, cb in zip(_SETTERS, ours):
                setter(cb)
            _HOLD["set"] = name
        elif _HOLD["set"] != name:
            raise RuntimeError(f"leglab's {_HOLD['set']} callbacks are in use (another block or thread); a "
                               f"{name} block cannot run beside them: use one backend per process")
        _HOLD["holders"] += 1
    _HOLD_LOCAL.depth = own_depth() + 1
    try:
        yield
    finally:
        _HOLD_LOCAL.depth = own_depth() - 1
        with _COND:
            _HOLD["holders"] -= 1
            if _HOLD["holders"] == 0:   # the last block out removes them, whichever thread it is
                for setter in _SETTERS:
                    setter(None)
                _HOLD["set"] = None
            _COND.notify_all()


_SAID = {"python_threads": False}


def _warn_python_beside_threads() -> None:
    """Say once per process that the Python backend cannot share the process with other threads' MuJoCo work: its
    callbacks are Python functions behind MuJoCo's global hooks, and MuJoCo's bindings fail a model being compiled
    (no Python wrapper yet) or a step that overlaps their removal ("Python exception raised", "py_mjcb_passive is
    null").  Foreign models that are only stepped pass through untouched; the native backend has neither limit."""
    import threading
    if _SAID["python_threads"] or threading.active_count() < 2:
        return
    _SAID["python_threads"] = True
    warnings.warn("leglab: the Python callbacks are process-wide Python functions: another thread that compiles a "
                  "MuJoCo model, or steps one while they are installed or removed, can fail inside MuJoCo's bindings; "
                  "use the native backend (the default) beside other MuJoCo threads", RuntimeWarning, stacklevel=3)


# ---- stepping -----------------------------------------------------------------------------------
def advance(m: mujoco.MjModel, d: mujoco.MjData) -> None:
    """Integrate one step from a state on which ``mj_forward`` has just run (no repeated first stage)."""
    integ = m.opt.integrator
    if integ == mujoco.mjtIntegrator.mjINT_RK4:
        mujoco.mj_RungeKutta(m, d, 4)
    elif integ == mujoco.mjtIntegrator.mjINT_EULER:
        mujoco.mj_Euler(m, d)
    elif integ == mujoco.mjtIntegrator.mjINT_IMPLICITFAST:
        mujoco.mj_implicit(m, d)
    else:
        raise ValueError(f"integrator {integ} is not supported by leglab's stepping; use RK4, Euler or implicitfast")


#: the state a run saves and restores to rewind (``mj_getState``/``mj_setState``): everything integration reads
STATE_SPEC = mujoco.mjtState.mjSTATE_INTEGRATION


def forward_at(m: mujoco.MjModel, d: mujoco.MjData, t: float, ctrl) -> None:
    """Set time and controls, run mj_forward, check the state and compute subtree velocities (for recording)."""
    d.time = t
    d.ctrl[:] = ctrl
    mujoco.mj_forward(m, d)
    check_state(m, d)
    mujoco.mj_subtreeVel(m, d)


def control_changes(controls: np.ndarray) -> list:
    """Step indices at which a control table's row differs from the row before (where a chunk must end)."""
    return (np.flatnonzero(np.any(controls[1:] != controls[:-1], axis=1)) + 1).tolist()


def fast_forward(m: mujoco.MjModel, d: mujoco.MjData, k0: int, k_end: int, controls: np.ndarray, ended,
                 chunk: int = 8) -> int:
    """Step in C (``mj_step(m, d, n)``) from step ``k0`` towards ``k_end`` until ``ended(k, d)``.

    ``controls`` holds one row per step; a chunk never spans a change of row (:func:`control_changes`), so every
    step gets its own row, as a step-by-step pass.  ``ended(k, d)`` is asked of the state of step k after each
    chunk.  When it becomes true the state is rewound to the start of the chunk before, so a step-by-step pass can
    locate the event exactly; returns that step index (or ``k_end`` if nothing ended).  Same arithmetic as
    ``mj_forward`` + :func:`advance` per step; callers hold :func:`hill_callbacks`.
    """
    size = mujoco.mj_stateSize(m, STATE_SPEC)
    prev, cur = np.empty(size), np.empty(size)
    k, k_prev = k0, k0
    mujoco.mj_getState(m, d, prev, STATE_SPEC)
    bounds = [b for b in control_changes(controls) if k0 < b < k_end] + [k_end]
    while k < k_end:
        nxt = min(k + chunk, next(b for b in bounds if b > k))
        mujoco.mj_getState(m, d, cur, STATE_SPEC)
        d.ctrl[:] = controls[k]
        mujoco.mj_step(m, d, nxt - k)
        check_state(m, d)
        if ended(nxt, d):
            mujoco.mj_setState(m, d, prev, STATE_SPEC)
            return k_prev
        prev, cur = cur, prev
        k_prev, k = k, nxt
    return k_end
