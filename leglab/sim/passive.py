"""Passive force laws applied in ``mjcb_passive``, dispatched on the model's ``leglab_layout`` (numba kernels).

The same kernels run in the Python callbacks and in the native ones (:mod:`leglab.sim.native`), so the
two paths share one description of every model.  Layout (float64, the first numeric, at least
``numeric_data[0:96]``; :func:`layout_size`):

* [0] version (1), [1] nu, [2] nuser_actuator, [3] passive kind, [4] first actuator row (8), [5] passive section
* per actuator (8 values): is_mtc, actadr, qpos address of the tendon's joints (3, -1 = none: a spatial tendon or
  a joint without quadratic term), their dofs (3)
* kind 1 (long jump): ball qpos x, z; ball dof x, z; numeric address of the ball-contact law; foot-angle qpos,
  dof; numeric address of the heel-pad law; act address of the friction anchor (-1: none); n soft-mass slides;
  then per slide (qpos, dof, numeric address of its coupling constants)
* per actuator row, is_mtc = 1 marks a Hill MTC and 2 the long jumper's friction anchor (``ball_anchor``)
* kind 2 (two-mass): qpos rod, qpos r1, dof r1, qpos dq, dof dq, qpos ds, dof ds, numeric address of (k, r0, eps,
  alpha0, c, d, nu)
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from leglab.physics import contact
from leglab.physics import muscle as mus

SIZE = 96   # the smallest layout (the jumpers'); a model with more actuators has a longer one (layout_size)
VERSION = 1.0
ROW = 8
HEADER = 8
#: header entries of the layout
H_VERSION, H_NU, H_NUSER, H_KIND, H_ROWS, H_SECTION = range(6)
#: offsets in an actuator row: its kind, act address, then 3 joint qpos addresses and their 3 dofs
R_KIND, R_ACTADR, R_QPOS, R_DOF = 0, 1, 2, 5
#: offsets in the long jumper's section (KIND_LONGJUMP); slides follow as (qpos, dof, numeric) triples
(LJ_BALL_QX, LJ_BALL_QZ, LJ_BALL_VX, LJ_BALL_VZ, LJ_BALL_LAW, LJ_FOOT_Q, LJ_FOOT_V, LJ_HEEL_LAW, LJ_ANCHOR,
 LJ_NSLIDES, LJ_SLIDES) = range(11)
#: offsets in the two-mass section (KIND_TWOMASS)
TM_Q_ROD, TM_Q_R1, TM_V_R1, TM_Q_DQ, TM_V_DQ, TM_Q_DS, TM_V_DS, TM_LAW = range(8)
KIND_NONE, KIND_LONGJUMP, KIND_TWOMASS = 0, 1, 2
ROW_MTC, ROW_ANCHOR = 1.0, 2.0  # actuator row kinds
ANCHOR = "ball_anchor"  # name of the long jumper's friction-anchor actuator


def layout_size(nu: int, section: int = 0) -> int:
    """Values a model's ``leglab_layout`` needs: the header, one row per actuator and its passive section (at least
    :data:`SIZE`)."""
    return max(SIZE, HEADER + ROW * nu + section)


@njit(cache=True)
def mtc_length(lay, i, p, l_tendon, qpos):
    """MTC length of actuator i: a0 sum + fixed-tendon length + quadratic terms (VSB §3)."""
    row = int(lay[H_ROWS]) + ROW * i
    length = p[mus.P_LMTC0] + l_tendon
    for k in range(3):
        q = int(lay[row + R_QPOS + k])
        if q >= 0:
            th = qpos[q]
            length += p[mus.P_A2_0 + k] * th * th
    return length


@njit(cache=True)
def quadratic_torques(lay, user, nuser, act, lengths, qpos, qfrc):
    """-F_SE * 2 a2 theta on each joint with a quadratic length-angle term (exact moment arm, VSB §3)."""
    nu = int(lay[H_NU])
    for i in range(nu):
        row = int(lay[H_ROWS]) + ROW * i
        if lay[row] != ROW_MTC:
            continue
        p = user[i * nuser:(i + 1) * nuser]
        fse = -1.0
        for k in range(3):
            q = int(lay[row + R_QPOS + k])
            a2 = p[mus.P_A2_0 + k]
            if q < 0 or a2 == 0.0:
                continue
            if fse < 0.0:
                fse, _ = mus.mtc_forces(p, mtc_length(lay, i, p, lengths[i], qpos), act[int(lay[row + R_ACTADR]) + 1])
            qfrc[int(lay[row + R_DOF + k])] -= fse * 2.0 * a2 * qpos[q]


@njit(cache=True)
def _ball(lay, qpos, qvel, act, numeric):
    """(F_X, F_Y, anchor rate) of the long jumper's ball contact (thesis ch. V Eq. 1, leglab's horizontal law)."""
    s = int(lay[H_SECTION])
    a = int(lay[s + LJ_BALL_LAW])
    dx, vx = qpos[int(lay[s + LJ_BALL_QX])], qvel[int(lay[s + LJ_BALL_VX])]
    dy, vy = qpos[int(lay[s + LJ_BALL_QZ])], qvel[int(lay[s + LJ_BALL_VZ])]
    adr = int(lay[s + LJ_ANCHOR])
    anchor = act[adr] if adr >= 0 else 0.0
    fx, fy = contact.ball_contact_force(dx - anchor, vx, dy, vy, numeric[a], numeric[a + 1], numeric[a + 2],
                                        numeric[a + 3], numeric[a + 4], numeric[a + 5])
    fx, rate = contact.ball_friction_force(fx, fy, dx, anchor, vx, dy, numeric[a], numeric[a + 4], numeric[a + 5],
                                           numeric[a + 6])
    return fx, fy, rate


@njit(cache=True)
def ball_force(lay, qpos, qvel, act, numeric):
    """(F_X, F_Y) of the long jumper's ball contact (thesis ch. V Eq. 1, leglab's friction-limited law)."""
    fx, fy, _ = _ball(lay, qpos, qvel, act, numeric)
    return fx, fy


@njit(cache=True)
def anchor_rate(lay, qpos, qvel, act, numeric):
    """Rate (m/s) of the friction anchor of the ball contact (:func:`leglab.physics.contact.ball_friction_force`)."""
    return _ball(lay, qpos, qvel, act, numeric)[2]


@njit(cache=True)
def ball_force_y(lay, qpos, qvel, numeric):
    """F_Y of the ball contact (independent of the friction anchor)."""
    s = int(lay[H_SECTION])
    a = int(lay[s + LJ_BALL_LAW])
    return contact.ball_contact_force(0.0, 0.0, qpos[int(lay[s + LJ_BALL_QZ])], qvel[int(lay[s + LJ_BALL_VZ])],
                                      numeric[a],
                                      numeric[a + 1], numeric[a + 2], numeric[a + 3], numeric[a + 4],
                                      numeric[a + 5])[1]


@njit(cache=True)
def heel_state(lay, qpos, qvel, numeric):
    """(deformation m, its rate m/s, lever arm x_H m) of the long jumper's heel pad.

    The heel is a point on the sole, ``lever`` behind the ball; with the foot flat (phi_1 = pi - beta,
    beta = VSB §3 sole angle) it lies at the ball's level.  Its deformation is its depth below that level,
    delta = -lever sin(phi_1 + beta) (the thesis's heel fixes phi_1 relative to the ground, ch. V Methods);
    x_H = lever cos(phi_1 + beta) < 0 is its horizontal position relative to the ball.
    """
    s = int(lay[H_SECTION])
    a = int(lay[s + LJ_HEEL_LAW])
    phi = qpos[int(lay[s + LJ_FOOT_Q])] + numeric[a + 5]
    lever = numeric[a + 4]
    x_h = lever * math.cos(phi)
    return -lever * math.sin(phi), -x_h * qvel[int(lay[s + LJ_FOOT_V])], x_h


@njit(cache=True)
def heel_force(lay, qpos, qvel, numeric):
    """(F_H, x_H): upward ground force (N) of the heel pad at the heel point and the point's horizontal lever
    (m, < 0) relative to the ball; F_H = 0 when the heel pad is switched off (the thesis's fixation constraint
    is then a MuJoCo joint limit).  The heel's moment about the ball is M01 = x_H F_H (thesis ch. V Fig. 4)."""
    s = int(lay[H_SECTION])
    a = int(lay[s + LJ_HEEL_LAW])
    if numeric[a] == 0.0:
        return 0.0, 0.0
    depth, rate, x_h = heel_state(lay, qpos, qvel, numeric)
    return contact.heel_pad_force(depth, rate, numeric[a + 1], numeric[a + 2], numeric[a + 3]), x_h


@njit(cache=True)
def heel_torque(lay, qpos, qvel, numeric):
    """M01 (N m) of the heel pad: its force's moment about the ball (<= 0: it lifts the heel side)."""
    f, x_h = heel_force(lay, qpos, qvel, numeric)
    return x_h * f


@njit(cache=True)
def twomass_leg_force(lay, qpos, numeric):
    """Leg-spring force k (l(alpha) - r1) of the two-mass model (ch. II Eqs. 2, 5)."""
    s = int(lay[H_SECTION])
    a = int(lay[s + TM_LAW])
    alpha = 180.0 - qpos[int(lay[s + TM_Q_ROD])] * 180.0 / math.pi
    return numeric[a] * (numeric[a + 1] + numeric[a + 2] * (alpha - numeric[a + 3]) - qpos[int(lay[s + TM_Q_R1])])


@njit(cache=True)
def apply_laws(lay, qpos, qvel, act, qfrc, numeric):
    """Add the model's contact, soft-tissue and spring forces to ``qfrc`` (generalised forces)."""
    kind = int(lay[H_KIND])
    s = int(lay[H_SECTION])
    if kind == KIND_LONGJUMP:
        fx, fy = ball_force(lay, qpos, qvel, act, numeric)
        # the ball is the root body's origin on the axes of both slides: the force maps 1:1 onto them
        fh, x_h = heel_force(lay, qpos, qvel, numeric)
        qfrc[int(lay[s + LJ_BALL_VX])] += fx
        qfrc[int(lay[s + LJ_BALL_VZ])] += fy + fh
        qfrc[int(lay[s + LJ_FOOT_V])] += x_h * fh  # a vertical force at the heel point: its moment on phi_1
        for k in range(int(lay[s + LJ_NSLIDES])):
            j = s + LJ_SLIDES + 3 * k
            q, v, a = int(lay[j]), int(lay[j + 1]), int(lay[j + 2])
            qfrc[v] += contact.coupling_force(qpos[q], qvel[v], numeric[a], numeric[a + 1], numeric[a + 2])
    elif kind == KIND_TWOMASS:
        a = int(lay[s + TM_LAW])
        qfrc[int(lay[s + TM_V_R1])] += twomass_leg_force(lay, qpos, numeric)
        c, d, nu = numeric[a + 4], numeric[a + 5], numeric[a + 6]
        for qk, vk in ((TM_Q_DQ, TM_V_DQ), (TM_Q_DS, TM_V_DS)):
            q, v = int(lay[s + qk]), int(lay[s + vk])
            qfrc[v] += contact.coupling_force(qpos[q], qvel[v], c, d, nu)


@njit(cache=True)
def grf_y(lay, qpos, qvel, numeric):
    """Vertical GRF (ball F_Y + heel pad) at one state; take-off is where it reaches zero."""
    return ball_force_y(lay, qpos, qvel, numeric) + heel_force(lay, qpos, qvel, numeric)[0]


@njit(cache=True)
def grf_y_series(lay, qpos, qvel, numeric):
    """:func:`grf_y` for each row of (n, nq) qpos and (n, nv) qvel (recorded trajectories)."""
    out = np.empty(qpos.shape[0])
    for k in range(qpos.shape[0]):
        out[k] = grf_y(lay, qpos[k], qvel[k], numeric)
    return out


@njit(cache=True)
def grf_series(lay, qpos, qvel, act, numeric):
    """(n, 2) GRF (ball F_X with its friction anchor, ball F_Y + heel pad) and (n,) heel-pad M01 for recorded rows."""
    n = qpos.shape[0]
    out = np.empty((n, 2))
    m01 = np.empty(n)
    for k in range(n):
        fx, fy = ball_force(lay, qpos[k], qvel[k], act[k], numeric)
        fh, x_h = heel_force(lay, qpos[k], qvel[k], numeric)
        out[k, 0] = fx
        out[k, 1] = fy + fh
        m01[k] = x_h * fh
    return out, m01


@njit(cache=True)
def rigid_force(p, l_mtc, v_mtc, gamma):
    """F_CE + F_PE (N) of an MTC with a rigid tendon (``P_SE_STRAIN`` = 0, a converted model's ``tendon="rigid"``):
    l_CE = l_MTC - L_SE,0 and v_CE = v_MTC, so the VSB CE law (§5A-C, Hatze's q §6) gives the force directly.  Only
    for MTCs without quadratic length-angle terms (converted models): ``v_mtc`` is the tendon's velocity."""
    l_rel = (l_mtc - p[mus.P_LSE0]) / p[mus.P_LOPT]
    q = mus.k_active_state(gamma, l_rel, p[mus.P_RHO0C], p[mus.P_NU], p[mus.P_Q0], p[mus.P_HATZE_K])
    f = max(mus.k_ce_force(p, v_mtc / p[mus.P_LOPT], q, l_rel), 0.0)
    return p[mus.P_FMAX] * f + mus.k_pe_force(l_rel, p[mus.P_LOPT], p[mus.P_FMAX], p[mus.P_WIDTH], p[mus.P_PE_SLACK],
                                               p[mus.P_PE_STRESS])


@njit(cache=True)
def mtc_dyn(lay, i, p, act, ctrl_i, l_tendon, v_tendon, qpos):
    """(d gamma/dt, d l_CE/dt) of MTC actuator i (VSB §5-§6); STIM = ctrl clamped to [0, 1], as MuJoCo's
    ctrlrange does for built-in actuators (user dynamics receive ctrl unclamped).  A rigid tendon's l_CE follows
    the MTC (d l_CE/dt = v_MTC)."""
    adr = int(lay[int(lay[H_ROWS]) + ROW * i + R_ACTADR])
    stim = min(max(ctrl_i, 0.0), 1.0)
    if p[mus.P_SE_STRAIN] == 0.0:
        return p[mus.P_HATZE_M] * (stim - act[adr]), v_tendon
    dg, dl, _ = mus.mtc_derivatives(p, mtc_length(lay, i, p, l_tendon, qpos), act[adr], act[adr + 1], stim)
    return dg, dl


@njit(cache=True)
def mtc_bias(lay, i, p, act, l_tendon, v_tendon, qpos):
    """Actuator force -F_SE of MTC actuator i (muscles pull); a rigid tendon's is -(F_CE + F_PE)."""
    adr = int(lay[int(lay[H_ROWS]) + ROW * i + R_ACTADR])
    if p[mus.P_SE_STRAIN] == 0.0:
        return -rigid_force(p, mtc_length(lay, i, p, l_tendon, qpos), v_tendon, act[adr])
    fse, _ = mus.mtc_forces(p, mtc_length(lay, i, p, l_tendon, qpos), act[adr + 1])
    return -fse
