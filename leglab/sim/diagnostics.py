"""Reading a leglab model's state: the divergence check every step runs (the first non-finite or unphysical state
variable, named) and the MTC state readout (l_MTC, gamma, q, l_CE, F_SE, F_PE per actuator)."""
from __future__ import annotations

import math

import mujoco
import numpy as np
from numba import njit

from leglab.physics import muscle as mus
from leglab.sim import passive
from leglab.sim.structure import layout, structure
from leglab.util.errors import SimulationDiverged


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
