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
import math
import os
import warnings
import weakref
from collections.abc import Iterator

import mujoco
import numpy as np
from numba import njit

from leglab.physics import muscle as mus
from leglab.sim import passive
from leglab.sim.hold import COND as _COND
from leglab.sim.hold import HOLD as _HOLD
from leglab.sim.hold import LOCAL as _HOLD_LOCAL
from leglab.sim.hold import getters as hold_getters
from leglab.sim.hold import own_depth
from leglab.util.errors import SimulationDiverged

_structures: weakref.WeakKeyDictionary[mujoco.MjModel, _Structure] = weakref.WeakKeyDictionary()


class _Structure:
    """Index arrays of a compiled model (structure never changes after compile; parameters are read live)."""

    def __init__(self, m: mujoco.MjModel):
        nu = m.nu
        self.is_mtc = np.zeros(nu, bool)
        # the long jumper's friction anchor: a one-state user actuator without force (passive.ANCHOR)
        self.is_anchor = np.array([m.actuator_dyntype[i] == mujoco.mjtDyn.mjDYN_USER and m.actuator_actnum[i] == 1
                                   and mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i) == passive.ANCHOR
                                   for i in range(nu)], bool)
        self.qadr = -np.ones((nu, mus.N_QUADRATIC), np.int64)
        self.dof = -np.ones((nu, mus.N_QUADRATIC), np.int64)
        for i in range(nu):
            if m.actuator_dyntype[i] != mujoco.mjtDyn.mjDYN_USER or m.actuator_actnum[i] != 2:
                continue
            self.is_mtc[i] = True
            if m.actuator_trntype[i] != mujoco.mjtTrn.mjTRN_TENDON:
                raise ValueError(f"MTC actuator {i} must act on a fixed tendon")
            tid = m.actuator_trnid[i, 0]
            adr, num = m.tendon_adr[tid], m.tendon_num[tid]
            if num > mus.N_QUADRATIC:
                raise ValueError(f"tendon of MTC actuator {i} crosses {num} joints; at most {mus.N_QUADRATIC}")
            for k in range(num):
                if m.wrap_type[adr + k] != mujoco.mjtWrap.mjWRAP_JOINT:
                    raise ValueError(f"tendon of MTC actuator {i} must be a fixed (joint) tendon")
                jid = m.wrap_objid[adr + k]
                self.qadr[i, k] = m.jnt_qposadr[jid]
                self.dof[i, k] = m.jnt_dofadr[jid]
        self.mtc_ids = np.flatnonzero(self.is_mtc)
        self.actadr = m.actuator_actadr.astype(np.int64).copy()


def structure(m: mujoco.MjModel) -> _Structure:
    s = _structures.get(m)
    if s is None:
        s = _structures[m] = _Structure(m)
    return s


# ---- the Python callbacks -----------------------------------------------------------------------
def _act_dyn(m, d, i):
    lay = layout(m)
    row = int(lay[passive.H_ROWS]) + passive.ROW * i
    if lay[row] == passive.ROW_ANCHOR:
        return passive.anchor_rate(lay, d.qpos, d.qvel, d.act, m.numeric_data)
    if lay[row] != passive.ROW_MTC:
        return 0.0
    adr = int(lay[row + passive.R_ACTADR])
    dg, dl = passive.mtc_dyn(lay, i, m.actuator_user[i], d.act, d.ctrl[i], d.actuator_length[i], d.qpos)
    d.act_dot[adr] = dg      # with actdim > 1 MuJoCo ignores the return value
    d.act_dot[adr + 1] = dl
    return 0.0


def _act_bias(m, d, i):
    lay = layout(m)
    if lay[int(lay[passive.H_ROWS]) + passive.ROW * i] != passive.ROW_MTC:
        return 0.0
    return passive.mtc_bias(lay, i, m.actuator_user[i], d.act, d.actuator_length[i], d.qpos)


def _passive(m, d):
    lay = layout(m)
    if m.nu:
        passive.quadratic_torques(lay, m.actuator_user.ravel(), m.nuser_actuator, d.act, d.actuator_length, d.qpos,
                                  d.qfrc_passive)
    passive.apply_laws(lay, d.qpos, d.qvel, d.act, d.qfrc_passive, m.numeric_data)


_OURS = (_act_dyn, _act_bias, _passive)
_GETTERS = hold_getters()
_SETTERS = (mujoco.set_mjcb_act_dyn, mujoco.set_mjcb_act_bias, mujoco.set_mjcb_passive)


def layout(m: mujoco.MjModel) -> np.ndarray:
    """The model's ``leglab_layout`` numeric (a view; see :mod:`leglab.sim.passive`)."""
    return m.numeric_data[:passive.SIZE]


def write_layout(m: mujoco.MjModel, kind: int = passive.KIND_NONE, section=()) -> None:
    """Write index tables and the passive-law ``kind`` with its ``section`` into ``leglab_layout``.

    Derived from the same structure the Python callbacks use, so both paths describe the model alike.
    """
    nid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_NUMERIC, "leglab_layout")
    if nid != 0 or m.numeric_adr[0] != 0 or m.numeric_size[0] < passive.SIZE:
        raise ValueError(f"the model needs <numeric name=\"leglab_layout\" size=\"{passive.SIZE}\"/> as its first numeric")
    s = structure(m)
    rows = []
    for i in range(m.nu):
        row_kind = passive.ROW_MTC if s.is_mtc[i] else passive.ROW_ANCHOR if s.is_anchor[i] else 0.0
        rows += [row_kind, float(s.actadr[i]), *s.qadr[i].astype(float), *s.dof[i].astype(float)]
    start = 8   # the header's size (passive.H_*, two spare entries)
    sec = start + len(rows)
    vec = [passive.VERSION, float(m.nu), float(m.nuser_actuator), float(kind), float(start), float(sec), 0.0, 0.0]
    vec += rows + [float(x) for x in section]
    if len(vec) > passive.SIZE:
        raise ValueError(f"leglab_layout needs {len(vec)} values; the numeric holds {passive.SIZE}")
    lay = m.numeric_data[:passive.SIZE]
    lay[:] = 0.0
    lay[:len(vec)] = vec


def installed() -> bool:
    return any(g() is not None for g in _GETTERS)


#: callback implementations: ``"native"`` (numba cfuncs, the default) and ``"python"`` (the reference path).  A run
#: takes its backend as an argument (``JumpRun(..., backend=)``, the ``simulate`` functions); None means the
#: ``LEGLAB_BACKEND`` environment variable, read when the run starts, else native.  No module-level switch.
BACKENDS = ("native", "python")


def _callback_set(backend: str):
    if backend == "python":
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


@njit(cache=True, nogil=True)
def _first_bad(qvel, qpos, act, user, actadr, mtc_ids):
    """0 if the state is fine; else 1 + index for qvel, 1 + nv + index for qpos, 1 + nv + nq + index for act,
    -1 - i for the CE length of MTC actuator i outside (0, k) l_opt (the order of :func:`check_state`)."""
    nv, nq = qvel.shape[0], qpos.shape[0]
    for k in range(nv):
        if not math.isfinite(qvel[k]):
            return 1 + k
    for k in range(nq):
        if not math.isfinite(qpos[k]):
            return 1 + nv + k
    for k in range(act.shape[0]):
        if not math.isfinite(act[k]):
            return 1 + nv + nq + k
    for i in mtc_ids:
        p = user[i]
        l_rel = act[actadr[i] + 1] / p[mus.P_LOPT]
        if not 0.0 < l_rel < p[mus.P_HATZE_K]:
            return -1 - i
    return 0


def check_state(m: mujoco.MjModel, d: mujoco.MjData, names=None) -> None:
    """Raise :class:`SimulationDiverged` naming the first non-finite or unphysical state variable.

    One compiled pass over the state (:func:`_first_bad`); the message is built only on failure.
    """
    s = structure(m)
    if _first_bad(d.qvel, d.qpos, d.act, m.actuator_user, s.actadr, s.mtc_ids) == 0:
        if d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number:
            raise SimulationDiverged(f"simulation diverged at t = {d.time:.6f} s: MuJoCo reports a bad acceleration")
        return
    _raise_diverged(m, d)


def _raise_diverged(m: mujoco.MjModel, d: mujoco.MjData) -> None:
    # mechanical states first: a diverging contact or soft-tissue law shows there before it reaches the muscles
    state = {"qpos": d.qpos.copy(), "qvel": d.qvel.copy(), "act": d.act.copy()}
    for label in ("qvel", "qpos", "act"):
        arr = state[label]
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            i = int(bad[0])
            raise SimulationDiverged(f"simulation diverged at t = {d.time:.6f} s: {state_name(m, label, i)} "
                                     f"= {arr[i]}", time=float(d.time), variable=(label, i), value=float(arr[i]),
                                     state=state)
    s = structure(m)
    for i in s.mtc_ids:
        adr = s.actadr[i]
        p = m.actuator_user[i]
        l_rel = d.act[adr + 1] / p[mus.P_LOPT]
        if not 0.0 < l_rel < p[mus.P_HATZE_K]:
            raise SimulationDiverged(f"simulation diverged at t = {d.time:.6f} s: CE length of "
                                     f"{_actuator_name(m, i)} = {l_rel:.4g} l_opt (valid 0 < l_CE < "
                                     f"{p[mus.P_HATZE_K]} l_opt)", time=float(d.time), variable=("act", int(adr + 1)),
                                     value=float(d.act[adr + 1]), state=state)
    warn = d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number
    if warn:
        raise SimulationDiverged(f"simulation diverged at t = {d.time:.6f} s: MuJoCo reports a bad acceleration")


def _actuator_name(m, i):
    return mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i) or f"actuator {i}"


def state_name(m, label, idx):
    if label == "act":
        for i in range(m.nu):
            a = m.actuator_actadr[i]
            if a <= idx < a + m.actuator_actnum[i]:
                if m.actuator_actnum[i] == 1:
                    return f"act[{idx}] ({_actuator_name(m, i)})"
                return f"act[{idx}] ({'gamma' if idx == a else 'l_CE'} of {_actuator_name(m, i)})"
    if label in ("qpos", "qvel"):
        adr = m.jnt_qposadr if label == "qpos" else m.jnt_dofadr
        for j in range(m.njnt):
            if adr[j] == idx:
                return f"{label} of joint {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)}"
    return f"{label}[{idx}]"


#: rows of :func:`mtc_state`: l_MTC (m), gamma, active state q, l_CE (m), F_SE (N), F_PE (N)
MTC_ROWS = ("l_mtc", "gamma", "q", "l_ce", "f_se", "f_pe")
MTC_LENGTH, MTC_GAMMA, MTC_Q, MTC_LCE, MTC_FSE, MTC_FPE = range(6)


@njit(cache=True)
def _mtc_state(lay, user, act, actadr, lengths, qpos, ids, out):
    for i in ids:
        p = user[i]
        adr = actadr[i]
        l_mtc = passive.mtc_length(lay, i, p, lengths[i], qpos)
        fse, fpe = mus.mtc_forces(p, l_mtc, act[adr + 1])
        out[MTC_LENGTH, i] = l_mtc
        out[MTC_GAMMA, i] = act[adr]
        out[MTC_Q, i] = mus.mtc_active_state(p, act[adr], act[adr + 1])
        out[MTC_LCE, i] = act[adr + 1]
        out[MTC_FSE, i] = fse
        out[MTC_FPE, i] = fpe


@njit(cache=True)
def _mtc_series(lay, user, act, actadr, lengths, qpos, ids, out):
    tmp = np.empty((6, out.shape[2]))
    for k in range(act.shape[0]):
        _mtc_state(lay, user, act[k], actadr, lengths[k], qpos[k], ids, tmp)
        out[k] = tmp


def mtc_state_series(m: mujoco.MjModel, act, actuator_length, qpos) -> np.ndarray:
    """(n, 6, nu) :func:`mtc_state` of recorded rows of act, actuator_length and qpos (the same kernel)."""
    s = structure(m)
    out = np.full((act.shape[0], 6, m.nu), np.nan)
    _mtc_series(layout(m), m.actuator_user, np.ascontiguousarray(act), s.actadr, np.ascontiguousarray(actuator_length),
                np.ascontiguousarray(qpos), s.mtc_ids, out)
    return out


def mtc_state(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
    """(6, nu) array with rows l_MTC, gamma, q, l_CE, F_SE, F_PE per actuator (NaN for non-MTC actuators); index
    the rows by :data:`MTC_LENGTH` ... :data:`MTC_FPE`.

    Call on data after ``mj_forward`` (it uses ``actuator_length``).
    """
    s = structure(m)
    out = np.full((6, m.nu), np.nan)
    _mtc_state(layout(m), m.actuator_user, d.act, s.actadr, d.actuator_length, d.qpos, s.mtc_ids, out)
    return out
