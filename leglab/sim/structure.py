"""The index arrays of a compiled leglab model, read once (its MTC actuators, their fixed tendons' joints) and the
``leglab_layout`` numeric written from them (the table :mod:`leglab.sim.passive`'s kernels read)."""
from __future__ import annotations

import weakref

import mujoco
import numpy as np

from leglab.physics import muscle as mus
from leglab.sim import passive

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
                raise ValueError(f"MTC actuator {i} must act on a tendon (fixed or spatial)")
            tid = m.actuator_trnid[i, 0]
            adr, num = m.tendon_adr[tid], m.tendon_num[tid]
            if any(m.wrap_type[adr + k] != mujoco.mjtWrap.mjWRAP_JOINT for k in range(num)):
                continue   # a spatial tendon: length and moment arms are MuJoCo's, no quadratic terms (VSB §3)
            if num > mus.N_QUADRATIC:
                raise ValueError(f"fixed tendon of MTC actuator {i} crosses {num} joints; at most {mus.N_QUADRATIC}")
            for k in range(num):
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


def layout(m: mujoco.MjModel) -> np.ndarray:
    """The model's ``leglab_layout`` numeric, its first (a view; see :mod:`leglab.sim.passive`; empty without
    numerics)."""
    return m.numeric_data[:m.numeric_size[0] if m.nnumeric else 0]


def write_layout(m: mujoco.MjModel, kind: int = passive.KIND_NONE, section=()) -> None:
    """Write index tables and the passive-law ``kind`` with its ``section`` into ``leglab_layout``.

    Derived from the same structure the Python callbacks use, so both paths describe the model alike.
    """
    nid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_NUMERIC, "leglab_layout")
    need = passive.layout_size(m.nu, len(section))
    if nid != 0 or m.numeric_adr[0] != 0 or m.numeric_size[0] < need:
        raise ValueError(f"the model needs <numeric name=\"leglab_layout\" size=\"{need}\"/> as its first numeric")
    s = structure(m)
    rows = []
    for i in range(m.nu):
        row_kind = passive.ROW_MTC if s.is_mtc[i] else passive.ROW_ANCHOR if s.is_anchor[i] else 0.0
        rows += [row_kind, float(s.actadr[i]), *s.qadr[i].astype(float), *s.dof[i].astype(float)]
    start = passive.HEADER   # the header's size (passive.H_*, two spare entries)
    sec = start + len(rows)
    vec = [passive.VERSION, float(m.nu), float(m.nuser_actuator), float(kind), float(start), float(sec), 0.0, 0.0]
    vec += rows + [float(x) for x in section]
    lay = layout(m)
    lay[:] = 0.0
    lay[:len(vec)] = vec
