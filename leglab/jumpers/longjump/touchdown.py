"""The ch. V long jumper's touch-down state: posture, segment velocities, checks, onsets and the muscle state."""
from __future__ import annotations

import mujoco
import numpy as np

from leglab.physics import fibres as fibre_state
from leglab.physics import mtc_geometry as geo
from leglab.physics import params
from leglab.physics.longjumper import (  # noqa: F401  (re-exported: the MuJoCo-free touch-down inputs)
    JOINTS,
    MUSCLES,
    check_longjump_onsets,
    check_touchdown,
    make_touchdown,
    touchdown_posture,
    touchdown_velocities,
)
from leglab.sim import engine, mjcf
from leglab.util.validate import choice


# ---- stimulation and initial muscle state ------------------------------------------------------
def mtc_velocities(model: mujoco.MjModel, data: mujoco.MjData) -> dict:
    """{muscle: MTC lengthening velocity (m/s)} from the joint angles and rates in ``data`` (VSB §3 moment arms)."""
    theta = data.qpos[mjcf.joint_qpos(model, JOINTS)]
    dtheta = data.qvel[mjcf.joint_dof(model, JOINTS)]
    v = geo.moment_arms(geo.coefficient_arrays(params.MTC_GEOMETRY, MUSCLES), theta) @ dtheta
    return dict(zip(MUSCLES, v.tolist()))


def initial_muscle_state(model: mujoco.MjModel, data: mujoco.MjData, onsets: dict,
                         fibres: str = params.TOUCHDOWN.fibres) -> dict:
    """Set gamma and l_CE of every MTC at touch-down (data holds the touch-down qpos and qvel).

    ``fibres`` is how the CE moves at touch-down (a choice the thesis leaves open, docs/provenance.md):
    ``"isometric"`` (v_CE = 0) or ``"steady"`` (v_CE = v_MTC: the force was steady before touch-down, so the
    SE length was constant and the fibres moved with the MTC).
    Preactivated (onset < 0): F_SE = N F_MAX (thesis ch. V: N_PREACT = F_TD / F_MAX), which fixes the SE and
    so the CE length; q solves F_SE - F_PE = F_MAX q f_L f_V(v_CE) (VSB §5); STIM = 1.
    Otherwise gamma = 0 (q = q0) and l_CE solves F_SE = F_MAX q0 f_L f_V(v_CE) + F_PE.
    The state is :func:`leglab.physics.fibres.touchdown_fibres` (the one implementation, compiled).
    Returns {muscle: q at touch-down}.
    """
    choice("fibres", fibres, params.FIBRE_STATES)
    mujoco.mj_fwdPosition(model, data)
    ids = np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in MUSCLES])
    l_mtc = np.ascontiguousarray(engine.mtc_state(model, data)[engine.MTC_LENGTH][ids])
    v = mtc_velocities(model, data)
    rows = fibre_state.touchdown_fibres(np.ascontiguousarray(model.actuator_user[ids]), l_mtc,
                                        np.array([v[n] for n in MUSCLES]), np.array([float(onsets[n]) for n in MUSCLES]),
                                        fibres == "steady", MUSCLES)
    adr = model.actuator_actadr[ids]
    data.act[adr], data.act[adr + 1] = rows[:, 1], rows[:, 2]
    return dict(zip(MUSCLES, rows[:, 3].tolist()))


