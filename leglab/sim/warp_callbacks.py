"""leglab's MTC callbacks on MuJoCo Warp: the kernels of :mod:`leglab.sim.passive` over N worlds at once (float32).

MuJoCo Warp calls ``Model.callback.act_dyn``, ``act_bias`` and ``passive`` with (Model, Data) once per stage, each a
Python function that launches Warp kernels over all worlds.  The callbacks belong to one Warp model, not to the
process, so nothing global is installed (unlike CPU MuJoCo's ``mjcb_*``, :mod:`leglab.sim.engine`).  MuJoCo Warp's
model has no ``actuator_user`` or ``numeric_data``: :func:`install` uploads both (the layout and every law constant
live in ``numeric_data``, :mod:`leglab.sim.passive`) and the callbacks read them.

Per MTC actuator (``dyntype="user"``, ``actdim=2``, ``act = [gamma, l_CE]``) ``act_dyn`` writes ``act_dot`` (VSB §5-§6)
and ``act_bias`` sets the actuator force to -F_SE; ``passive`` adds the quadratic length-angle torques (exact moment
arms, VSB §3), the ball contact with its friction anchor (thesis ch. V Eq. 1), the heel pad and the wobbling-mass
couplings (ch. II Eqs. 6, 9) -- the laws of :mod:`leglab.sim.warp_law`.
"""
from __future__ import annotations

import mujoco
import numpy as np
import warp as wp

from leglab.sim import passive as _pas
from leglab.sim import warp_law as law
from leglab.sim.structure import layout

H_ROWS = wp.constant(_pas.H_ROWS)
H_NU = wp.constant(_pas.H_NU)
H_KIND = wp.constant(_pas.H_KIND)
H_SECTION = wp.constant(_pas.H_SECTION)
ROW = wp.constant(_pas.ROW)
R_ACTADR = wp.constant(_pas.R_ACTADR)
R_QPOS = wp.constant(_pas.R_QPOS)
R_DOF = wp.constant(_pas.R_DOF)
ROW_MTC = wp.constant(_pas.ROW_MTC)
ROW_ANCHOR = wp.constant(_pas.ROW_ANCHOR)
KIND_LONGJUMP = wp.constant(float(_pas.KIND_LONGJUMP))
LJ_BALL_QX = wp.constant(_pas.LJ_BALL_QX)
LJ_BALL_QZ = wp.constant(_pas.LJ_BALL_QZ)
LJ_BALL_VX = wp.constant(_pas.LJ_BALL_VX)
LJ_BALL_VZ = wp.constant(_pas.LJ_BALL_VZ)
LJ_BALL_LAW = wp.constant(_pas.LJ_BALL_LAW)
LJ_FOOT_Q = wp.constant(_pas.LJ_FOOT_Q)
LJ_FOOT_V = wp.constant(_pas.LJ_FOOT_V)
LJ_HEEL_LAW = wp.constant(_pas.LJ_HEEL_LAW)
LJ_ANCHOR = wp.constant(_pas.LJ_ANCHOR)
LJ_NSLIDES = wp.constant(_pas.LJ_NSLIDES)
LJ_SLIDES = wp.constant(_pas.LJ_SLIDES)


@wp.func
def _at(lay: wp.array(dtype=float), k: int):
    """An index stored in the layout (float32 holds every integer below 2^24 exactly)."""
    return int(lay[k])


@wp.func
def mtc_length(lay: wp.array(dtype=float), p: wp.array2d(dtype=float), qpos: wp.array2d(dtype=float), w: int, i: int,
               l_tendon: float):
    """MTC length: a0 sum + tendon length + quadratic terms (VSB §3; leglab.sim.passive.mtc_length)."""
    row = _at(lay, H_ROWS) + ROW * i
    length = p[i, law.P_LMTC0] + l_tendon
    for k in range(3):
        q = _at(lay, row + R_QPOS + k)
        if q >= 0:
            th = qpos[w, q]
            length += p[i, law.P_A2_0 + k] * th * th
    return length


@wp.func
def ball(lay: wp.array(dtype=float), qpos: wp.array2d(dtype=float), qvel: wp.array2d(dtype=float),
         act: wp.array2d(dtype=float), w: int):
    """(F_X, F_Y, anchor rate) of the ball contact (leglab.sim.passive._ball)."""
    s = _at(lay, H_SECTION)
    a = _at(lay, s + LJ_BALL_LAW)
    dx = qpos[w, _at(lay, s + LJ_BALL_QX)]
    vx = qvel[w, _at(lay, s + LJ_BALL_VX)]
    dy = qpos[w, _at(lay, s + LJ_BALL_QZ)]
    vy = qvel[w, _at(lay, s + LJ_BALL_VZ)]
    adr = _at(lay, s + LJ_ANCHOR)
    anchor = 0.0
    if adr >= 0:
        anchor = act[w, adr]
    fx0, fy = law.ball_contact_force(dx - anchor, vx, dy, vy, lay[a], lay[a + 1], lay[a + 2], lay[a + 3], lay[a + 4],
                                     lay[a + 5])
    fx, rate = law.ball_friction_force(fx0, fy, dx, anchor, vx, dy, lay[a], lay[a + 4], lay[a + 5], lay[a + 6])
    return fx, fy, rate


@wp.func
def heel(lay: wp.array(dtype=float), qpos: wp.array2d(dtype=float), qvel: wp.array2d(dtype=float), w: int):
    """(F_H, x_H) of the heel pad; 0 when the pad is off (leglab.sim.passive.heel_force)."""
    s = _at(lay, H_SECTION)
    a = _at(lay, s + LJ_HEEL_LAW)
    if lay[a] == 0.0:
        return 0.0, 0.0
    phi = qpos[w, _at(lay, s + LJ_FOOT_Q)] + lay[a + 5]
    lever = lay[a + 4]
    x_h = lever * wp.cos(phi)
    depth = -lever * wp.sin(phi)
    rate = -x_h * qvel[w, _at(lay, s + LJ_FOOT_V)]
    return law.heel_pad_force(depth, rate, lay[a + 1], lay[a + 2], lay[a + 3]), x_h


@wp.func
def grf_y(lay: wp.array(dtype=float), qpos: wp.array2d(dtype=float), qvel: wp.array2d(dtype=float),
          act: wp.array2d(dtype=float), w: int):
    """Vertical GRF: ball F_Y + heel pad (leglab.sim.passive.grf_y)."""
    fx, fy, rate = ball(lay, qpos, qvel, act, w)
    fh, x_h = heel(lay, qpos, qvel, w)
    return fy + fh


@wp.kernel
def act_dyn_kernel(lay: wp.array(dtype=float), p: wp.array2d(dtype=float), ctrl: wp.array2d(dtype=float),
                   act: wp.array2d(dtype=float), length: wp.array2d(dtype=float),
                   velocity: wp.array2d(dtype=float), qpos: wp.array2d(dtype=float), qvel: wp.array2d(dtype=float),
                   act_dot: wp.array2d(dtype=float)):
    """d gamma/dt and d l_CE/dt of each MTC, the anchor rate of the ball contact (leglab.sim.passive.mtc_dyn)."""
    w, i = wp.tid()
    row = _at(lay, H_ROWS) + ROW * i
    kind = lay[row]
    adr = _at(lay, row + R_ACTADR)
    if kind == ROW_MTC:
        stim = wp.clamp(ctrl[w, i], 0.0, 1.0)
        gamma = act[w, adr]
        act_dot[w, adr] = p[i, law.P_HATZE_M] * (stim - gamma)
        if p[i, law.P_SE_STRAIN] == 0.0:
            act_dot[w, adr + 1] = velocity[w, i]
        else:
            l_mtc = mtc_length(lay, p, qpos, w, i, length[w, i])
            act_dot[w, adr + 1] = law.mtc_lce_rate(p, i, l_mtc, gamma, act[w, adr + 1])
    elif kind == ROW_ANCHOR:
        fx, fy, rate = ball(lay, qpos, qvel, act, w)
        act_dot[w, adr] = rate


@wp.kernel
def act_bias_kernel(lay: wp.array(dtype=float), p: wp.array2d(dtype=float), act: wp.array2d(dtype=float),
                    length: wp.array2d(dtype=float), velocity: wp.array2d(dtype=float),
                    qpos: wp.array2d(dtype=float), force: wp.array2d(dtype=float)):
    """Actuator force -F_SE of each MTC; a rigid tendon's -(F_CE + F_PE) (leglab.sim.passive.mtc_bias)."""
    w, i = wp.tid()
    row = _at(lay, H_ROWS) + ROW * i
    if lay[row] != ROW_MTC:
        return
    adr = _at(lay, row + R_ACTADR)
    l_mtc = mtc_length(lay, p, qpos, w, i, length[w, i])
    if p[i, law.P_SE_STRAIN] == 0.0:
        force[w, i] = -law.rigid_force(p, i, l_mtc, velocity[w, i], act[w, adr])
    else:
        force[w, i] = -law.mtc_se_force(p, i, l_mtc, act[w, adr + 1])


@wp.kernel
def passive_kernel(lay: wp.array(dtype=float), p: wp.array2d(dtype=float), act: wp.array2d(dtype=float),
                   length: wp.array2d(dtype=float), qpos: wp.array2d(dtype=float), qvel: wp.array2d(dtype=float),
                   qfrc: wp.array2d(dtype=float)):
    """Quadratic moment-arm torques, then the long jumper's ball, heel pad and couplings (leglab.sim.passive)."""
    w = wp.tid()
    nu = _at(lay, H_NU)
    for i in range(nu):
        row = _at(lay, H_ROWS) + ROW * i
        if lay[row] == ROW_MTC:
            adr = _at(lay, row + R_ACTADR)
            fse = float(-1.0)  # noqa: UP018  (Warp: a variable changed inside a dynamic loop is declared so)
            for k in range(3):
                q = _at(lay, row + R_QPOS + k)
                a2 = p[i, law.P_A2_0 + k]
                if q >= 0 and a2 != 0.0:
                    if fse < 0.0:
                        fse = law.mtc_se_force(p, i, mtc_length(lay, p, qpos, w, i, length[w, i]), act[w, adr + 1])
                    dof = _at(lay, row + R_DOF + k)
                    qfrc[w, dof] = qfrc[w, dof] - fse * 2.0 * a2 * qpos[w, q]
    if lay[H_KIND] == KIND_LONGJUMP:
        s = _at(lay, H_SECTION)
        fx, fy, rate = ball(lay, qpos, qvel, act, w)
        fh, x_h = heel(lay, qpos, qvel, w)
        vx = _at(lay, s + LJ_BALL_VX)
        vz = _at(lay, s + LJ_BALL_VZ)
        vf = _at(lay, s + LJ_FOOT_V)
        qfrc[w, vx] = qfrc[w, vx] + fx
        qfrc[w, vz] = qfrc[w, vz] + fy + fh
        qfrc[w, vf] = qfrc[w, vf] + x_h * fh
        for k in range(_at(lay, s + LJ_NSLIDES)):
            j = s + LJ_SLIDES + 3 * k
            q = _at(lay, j)
            v = _at(lay, j + 1)
            a = _at(lay, j + 2)
            qfrc[w, v] = qfrc[w, v] + law.coupling_force(qpos[w, q], qvel[w, v], lay[a], lay[a + 1], lay[a + 2])


class Callbacks:
    """The three callbacks of one leglab model on MuJoCo Warp, with its layout and parameter rows on the device."""

    def __init__(self, mjm: mujoco.MjModel):
        lay = layout(mjm)
        if lay.size < _pas.SIZE or lay[_pas.H_VERSION] != _pas.VERSION:
            raise ValueError("the MuJoCo model has no leglab_layout: build it with leglab (leglab.jumpers, "
                             "leglab.muscles.compliant)")
        kind = int(lay[_pas.H_KIND])
        if kind not in (_pas.KIND_NONE, _pas.KIND_LONGJUMP):
            raise ValueError(f"leglab_layout kind {kind} has no MuJoCo Warp kernels (the long jumper's and converted "
                             f"models' have)")
        self.numeric = wp.array(np.asarray(mjm.numeric_data, dtype=np.float32), dtype=float)
        self.user = wp.array(np.asarray(mjm.actuator_user, dtype=np.float32).reshape(mjm.nu, mjm.nuser_actuator),
                             dtype=float)
        self.nu = mjm.nu

    def act_dyn(self, m, d):
        wp.launch(act_dyn_kernel, dim=(d.nworld, self.nu),
                  inputs=[self.numeric, self.user, d.ctrl, d.act, d.actuator_length, d.actuator_velocity, d.qpos,
                          d.qvel], outputs=[d.act_dot])

    def act_bias(self, m, d):
        wp.launch(act_bias_kernel, dim=(d.nworld, self.nu),
                  inputs=[self.numeric, self.user, d.act, d.actuator_length, d.actuator_velocity, d.qpos],
                  outputs=[d.actuator_force])

    def passive(self, m, d):
        wp.launch(passive_kernel, dim=d.nworld,
                  inputs=[self.numeric, self.user, d.act, d.actuator_length, d.qpos, d.qvel], outputs=[d.qfrc_passive])


def install(mjm: mujoco.MjModel, m) -> Callbacks:
    """Attach leglab's callbacks to the MuJoCo Warp model ``m`` made from ``mjm`` (``mujoco_warp.put_model``).

    Only ``m`` is changed: another Warp model, and every CPU MuJoCo model, steps as before.

    Returns:
        The callbacks (their device arrays live as long as the model holds them).
    """
    import mujoco_warp as mjw
    cb = Callbacks(mjm)
    # MuJoCo Warp 4.1 leaves dyntype="user" activations unintegrated (its support.next_act returns act for USER), where
    # MuJoCo C integrates act_dot with the model's integrator.  leglab's rows are marked integrators on this Warp model
    # only: Warp then integrates them as C does, and act_dyn overwrites the integrator's act_dot = ctrl every stage.
    lay = layout(mjm)
    dyntype = m.actuator_dyntype.numpy()
    for i in range(mjm.nu):
        row = lay[int(lay[_pas.H_ROWS]) + _pas.ROW * i]
        if mjm.actuator_dyntype[i] == mujoco.mjtDyn.mjDYN_USER and row in (_pas.ROW_MTC, _pas.ROW_ANCHOR):
            dyntype[i] = int(mjw.DynType.INTEGRATOR)
    m.actuator_dyntype.assign(dyntype)
    m.callback = mjw.Callback(act_dyn=cb.act_dyn, act_bias=cb.act_bias, passive=cb.passive)
    return cb


# ---- the batch's per-step kernels (leglab.jumpers.longjump.warp_batch) ------------------------------
RUNNING = wp.constant(0)
TOOK_OFF = wp.constant(1)
NO_TAKEOFF = wp.constant(2)
DIVERGED = wp.constant(3)


@wp.func
def _diverged(lay: wp.array(dtype=float), p: wp.array2d(dtype=float), qpos: wp.array2d(dtype=float),
              qvel: wp.array2d(dtype=float), act: wp.array2d(dtype=float), w: int):
    """A non-finite state, or a CE length outside Hatze's (0, k) l_opt (leglab.sim.diagnostics.check_state)."""
    for k in range(qpos.shape[1]):
        if not wp.isfinite(qpos[w, k]):
            return True
    for k in range(qvel.shape[1]):
        if not wp.isfinite(qvel[w, k]):
            return True
    for k in range(act.shape[1]):
        if not wp.isfinite(act[w, k]):
            return True
    for i in range(_at(lay, H_NU)):
        row = _at(lay, H_ROWS) + ROW * i
        if lay[row] == ROW_MTC:
            l_rel = act[w, _at(lay, row + R_ACTADR) + 1] / p[i, law.P_LOPT]
            if l_rel <= 0.0 or l_rel >= p[i, law.P_HATZE_K]:
                return True
    return False


@wp.func
def task_grf(lay: wp.array(dtype=float), qpos: wp.array2d(dtype=float), qvel: wp.array2d(dtype=float),
             act: wp.array2d(dtype=float), qfrc_constraint: wp.array2d(dtype=float), toe_dofs: wp.vec2i, w: int):
    """(F_X, F_Y) on the body: the squat jumper's toe constraint forces where ``toe_dofs`` (x, z) are given (of the
    forward pass just run; SquatJumpRun.grf), else the long jumper's ball and heel pad (leglab.sim.passive)."""
    if toe_dofs[1] >= 0:
        return qfrc_constraint[w, toe_dofs[0]], qfrc_constraint[w, toe_dofs[1]]
    fx, fy, rate = ball(lay, qpos, qvel, act, w)
    fh, x_h = heel(lay, qpos, qvel, w)
    return fx, fy + fh


@wp.func
def keep(qpos: wp.array2d(dtype=float), qvel: wp.array2d(dtype=float), act: wp.array2d(dtype=float), w: int,
         hist: wp.array3d(dtype=float)):
    """World w's state (qpos, qvel, act) as the last of its two kept samples; the last becomes the one before."""
    nq = qpos.shape[1]
    nv = qvel.shape[1]
    for k in range(hist.shape[2]):
        hist[w, 0, k] = hist[w, 1, k]
    for k in range(nq):
        hist[w, 1, k] = qpos[w, k]
    for k in range(nv):
        hist[w, 1, nq + k] = qvel[w, k]
    for k in range(act.shape[1]):
        hist[w, 1, nq + nv + k] = act[w, k]


@wp.kernel
def track_kernel(lay: wp.array(dtype=float), p: wp.array2d(dtype=float), qpos: wp.array2d(dtype=float),
                 qvel: wp.array2d(dtype=float), act: wp.array2d(dtype=float), qfrc_constraint: wp.array2d(dtype=float),
                 sample: wp.array(dtype=int), k_min: int, n_max: int, record: int, toe_dofs: wp.vec2i, toe_eq: int,
                 status: wp.array(dtype=wp.int32), step: wp.array(dtype=wp.int32), hist: wp.array3d(dtype=float),
                 grf: wp.array3d(dtype=float), eq_active: wp.array2d(dtype=bool)):
    """The take-off rule of leglab.physics.takeoff at sample j = ``sample[w]`` of each running world: take-off at the
    first sample from ``k_min`` on (the first past MIN_CONTACT, found in float64 by the host) with F_Y <= 0; else keep
    the state as the last of two (qpos, qvel, act), the crossing's input.  F_Y: the long jumper's ball and heel pad,
    or with ``toe_dofs`` (x, z) >= 0 the squat jumper's toe constraint force (of the forward pass just run), whose
    equality ``toe_eq`` is released at take-off (``SquatJumpRun.on_takeoff``)."""
    w = wp.tid()
    j = sample[w]
    if status[w] != RUNNING:
        return
    if _diverged(lay, p, qpos, qvel, act, w):
        status[w] = DIVERGED
        return
    fx, f_y = task_grf(lay, qpos, qvel, act, qfrc_constraint, toe_dofs, w)
    if record != 0:
        grf[w, j, 0] = fx
        grf[w, j, 1] = f_y
    if j >= k_min and f_y <= 0.0:
        status[w] = TOOK_OFF
        step[w] = j
        if toe_eq >= 0:
            eq_active[w, toe_eq] = False
        return
    if j == n_max:
        status[w] = NO_TAKEOFF
        return
    keep(qpos, qvel, act, w, hist)



@wp.kernel
def control_kernel(table: wp.array3d(dtype=float), sample: wp.array(dtype=int), ctrl: wp.array2d(dtype=float)):
    """Each world's controls of its step j = ``sample[w]`` from its own control table (its own onsets)."""
    w, i = wp.tid()
    ctrl[w, i] = table[w, sample[w], i]


@wp.kernel
def next_sample_kernel(sample: wp.array(dtype=int)):
    """Each world's j += 1 on the device, so that one captured step serves every step of a rollout."""
    w = wp.tid()
    sample[w] = sample[w] + 1


# ---- the vector task's kernels (leglab.tasks.warp_vector) ------------------------------------------------------
@wp.kernel
def reset_kernel(mask: wp.array(dtype=wp.int32), qpos0: wp.array(dtype=float), qvel0: wp.array(dtype=float),
                 act0: wp.array(dtype=float), qpos: wp.array2d(dtype=float), qvel: wp.array2d(dtype=float),
                 act: wp.array2d(dtype=float), qacc_warmstart: wp.array2d(dtype=float), time: wp.array(dtype=float),
                 sample: wp.array(dtype=int), status: wp.array(dtype=wp.int32), step: wp.array(dtype=wp.int32),
                 hist: wp.array3d(dtype=float), toe_eq: int, eq_active: wp.array2d(dtype=bool)):
    """The worlds with ``mask[w]`` back to the start state (a fresh run: no warm start, sample 0, running, the toe's
    equality ``toe_eq`` held again where there is one)."""
    w = wp.tid()
    if mask[w] == 0:
        return
    if toe_eq >= 0:
        eq_active[w, toe_eq] = True
    for k in range(qpos.shape[1]):
        qpos[w, k] = qpos0[k]
    for k in range(qvel.shape[1]):
        qvel[w, k] = qvel0[k]
        qacc_warmstart[w, k] = 0.0
    for k in range(act.shape[1]):
        act[w, k] = act0[k]
    for r in range(2):
        for k in range(hist.shape[2]):
            hist[w, r, k] = 0.0
    time[w] = 0.0
    sample[w] = 0
    status[w] = RUNNING
    step[w] = -1


@wp.kernel
def observe_kernel(lay: wp.array(dtype=float), p: wp.array2d(dtype=float), qpos: wp.array2d(dtype=float),
                   qvel: wp.array2d(dtype=float), act: wp.array2d(dtype=float), length: wp.array2d(dtype=float),
                   muscles: wp.array(dtype=int), qfrc_constraint: wp.array2d(dtype=float), toe_dofs: wp.vec2i,
                   mtc: wp.array3d(dtype=float), grf: wp.array2d(dtype=float)):
    """Per world and muscle (order of ``muscles``): active state q, l_CE (m), F_SE (N) (VSB §5-§6; the rows of
    leglab.sim.diagnostics.mtc_state the task observes), and the GRF (F_X, F_Y): ball + heel pad, or with ``toe_dofs``
    the toe's constraint forces."""
    w, k = wp.tid()
    i = muscles[k]
    adr = _at(lay, _at(lay, H_ROWS) + ROW * i + R_ACTADR)
    lce = act[w, adr + 1]
    mtc[w, 0, k] = law.mtc_active_state(p, i, act[w, adr], lce)
    mtc[w, 1, k] = lce
    mtc[w, 2, k] = law.mtc_se_force(p, i, mtc_length(lay, p, qpos, w, i, length[w, i]), lce)
    if k == 0:
        fx, fy = task_grf(lay, qpos, qvel, act, qfrc_constraint, toe_dofs, w)
        grf[w, 0] = fx
        grf[w, 1] = fy
