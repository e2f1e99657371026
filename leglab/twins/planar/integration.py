"""The planar twin's forces and integration: MTC, contact and coupling forces, RK4, and the compiled jump loop.

The generalised forces use the *same* kernels as the MuJoCo callbacks: the Hill MTC (VSB §3-§6,
:mod:`leglab.physics.muscle`), the ball contact with its friction anchor, the heel pad and the coupling law
(:mod:`leglab.physics.contact`).  Integration: classic RK4 with the stage layout of ``mj_RungeKutta``; one compiled
call runs a whole jump, without the GIL, so populations run on threads.  Take-off is
:mod:`leglab.physics.takeoff`'s rule, the distance ch. IV Eq. A10.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from leglab.physics import contact, fibres
from leglab.physics import muscle as mus
from leglab.physics.ballistics import jump_distance
from leglab.physics.takeoff import MIN_CONTACT, crossing_weight, lerp, took_off
from leglab.twins.planar import limits
from leglab.twins.planar.kinematics import NB, cholesky_solve, com_state, dynamics

_jit = njit(cache=True, nogil=True)
NMUS = 6
NACT = 2 * NMUS + 1  # (gamma, l_CE) per MTC, then the friction anchor
# status codes of jump (and of batch: INFEASIBLE for a row without a touch-down muscle state)
TOOK_OFF, NO_TAKEOFF, DIVERGED, INFEASIBLE = 0, 1, 2, 3
# what diverged (code 2): index into the state vector, or these for a CE length out of range
CE_RANGE = -1
#: entries of the ball-law array: ch. V Eq. 1 constants (d_x, d_y, exponent, v_unit, x_exponent, x_tau) and the
#: friction coefficient (-1: no friction cone)
BALL_DX, BALL_DY, BALL_EXP, BALL_VUNIT, BALL_XEXP, BALL_XTAU, BALL_MU = range(7)
#: entries of the heel array: pad on (1) / off, its d, exponent, v_unit, lever (m) and the sole angle beta (rad)
HEEL_ON, HEEL_D, HEEL_EXP, HEEL_VUNIT, HEEL_LEVER, HEEL_SOLE = range(6)
#: entries of a jump's ``info`` array: take-off time, COM (x, y), COM velocity (x, y), ball (x, y), samples,
#: divergence step and variable, limit solves that did not settle
(INFO_T, INFO_COM_X, INFO_COM_Y, INFO_VX, INFO_VY, INFO_BALL_X, INFO_BALL_Y, INFO_SAMPLES, INFO_DIV_STEP,
 INFO_DIV_VAR, INFO_UNSETTLED) = range(11)
INFO_SIZE = 11


@_jit
def mtc_length(i, P, A1, A2, th0, th1, th2, th3):
    """l_MTC of MTC i at joint angles (ball, ankle, knee, hip): a0 sum + sum_j a1_j theta_j + a2_j theta_j^2
    (VSB §3)."""
    length = P[i, mus.P_LMTC0]
    length += A1[i, 0] * th0 + A2[i, 0] * th0 * th0
    length += A1[i, 1] * th1 + A2[i, 1] * th1 * th1
    length += A1[i, 2] * th2 + A2[i, 2] * th2 * th2
    length += A1[i, 3] * th3 + A2[i, 3] * th3 * th3
    return length


@_jit
def _mtc_length(i, q, P, A1, A2):
    return mtc_length(i, P, A1, A2, q[2], q[3], q[4], q[5])


@_jit
def foot_contact(x, y, phi1, vx, vy, w1, anchor, ball, heel):
    """(F_X, F_Y of the ball, anchor rate, F_H of the heel pad, its lever x_H) for the ball at (x, y) moving at
    (vx, vy), foot angle phi1 turning at w1: the ball of the foot (thesis ch. V Eq. 1, friction-limited, from the
    ``anchor``) and leglab's heel pad, a vertical force at the heel point."""
    fx, fy = contact.ball_contact_force(x - anchor, vx, y, vy, ball[BALL_DX], ball[BALL_DY],
                                        ball[BALL_EXP], ball[BALL_VUNIT], ball[BALL_XEXP], ball[BALL_XTAU])
    fx, rate = contact.ball_friction_force(fx, fy, x, anchor, vx, y, ball[BALL_DX], ball[BALL_XEXP],
                                           ball[BALL_XTAU], ball[BALL_MU])
    fh, x_h = 0.0, 0.0
    if heel[HEEL_ON] != 0.0:
        phi = phi1 + heel[HEEL_SOLE]
        x_h = heel[HEEL_LEVER] * math.cos(phi)
        fh = contact.heel_pad_force(-heel[HEEL_LEVER] * math.sin(phi), -x_h * w1, heel[HEEL_D], heel[HEEL_EXP],
                                    heel[HEEL_VUNIT])
    return fx, fy, rate, fh, x_h


@_jit
def contact_forces(q, v, act, ball, heel):
    """:func:`foot_contact` at generalised positions q, velocities v and activations act (the anchor is
    act[12])."""
    return foot_contact(q[0], q[1], q[2], v[0], v[1], v[2], act[2 * NMUS], ball, heel)


@_jit
def _rhs(q, v, act, stim, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, M, f, L, qacc, dact, out, wk,
         stats, lw):
    """q'' into ``qacc`` and act' into ``dact``; ``out`` gets (F_X, F_Y ball, F_H heel, x_H); stats[0] counts limit
    solves whose active set did not settle."""
    dynamics(q, v, seg, soft, g, M, f, wk)
    # muscles: -F_SE times the exact moment arm a1 + 2 a2 theta on each joint (VSB §3)
    for i in range(NMUS):
        l_mtc = _mtc_length(i, q, P, A1, A2)
        dg, dl, fse = mus.mtc_derivatives(P[i], l_mtc, act[2 * i], act[2 * i + 1], stim[i])
        dact[2 * i], dact[2 * i + 1] = dg, dl
        for j in range(4):
            f[2 + j] -= fse * (A1[i, j] + 2.0 * A2[i, j] * q[2 + j])
    fx, fy, rate, fh, x_h = contact_forces(q, v, act, ball, heel)
    dact[2 * NMUS] = rate
    f[0] += fx
    f[1] += fy + fh
    f[2] += x_h * fh
    for i in range(soft.shape[0]):
        for a in range(2):
            k = NB + 2 + 2 * i + a
            f[k] += contact.coupling_force(q[k], v[k], soft[i, 4], soft[i, 5], soft[i, 6])
    cholesky_solve(M, f, qacc, L)
    for j in range(4):  # joint limits only when one is violated (MuJoCo adds a constraint row only then)
        if q[2 + j] < lim[j, 0] or q[2 + j] > lim[j, 1]:
            if limits.limit_forces(q, v, qacc, lim, limprm, invw, L, f, lw) < 0:
                stats[0] += 1
            break
    out[0], out[1], out[2], out[3] = fx, fy, fh, x_h


@_jit
def derivative(x, stim, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g):
    """dx/dt = (q', q'', act') at state x with stimulation ``stim`` (the right-hand side RK4 integrates)."""
    nx = x.shape[0]
    nv = (nx - NACT) // 2
    M, f, L, qacc, dact, out, xs, F, wk, stats, lw = _workspace(nv, nx, soft.shape[0])
    _rhs(x[:nv], x[nv:2 * nv], x[2 * nv:], stim, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, M, f, L,
         qacc, dact, out, wk, stats, lw)
    dx = np.empty(nx)
    dx[:nv] = x[nv:2 * nv]
    dx[nv:2 * nv] = qacc
    dx[2 * nv:] = dact
    return dx


@_jit
def _step(x, stim, h, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, w):
    """One RK4 step of x = (q, v, act) in place, the stage layout of MuJoCo's mj_RungeKutta."""
    nv = (x.shape[0] - NACT) // 2
    M, f, L, qacc, dact, out, xs, F, wk, stats, lw = w
    aa = (0.5, 0.5, 1.0)
    bw = (1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0)
    n = x.shape[0]
    for s in range(4):
        if s == 0:
            xs[:] = x
        else:
            c = aa[s - 1] * h
            for k in range(n):
                xs[k] = x[k] + c * F[s - 1, k]
        q, v, act = xs[:nv], xs[nv:2 * nv], xs[2 * nv:]
        _rhs(q, v, act, stim, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, M, f, L, qacc, dact, out, wk,
             stats, lw)
        F[s, :nv] = v
        F[s, nv:2 * nv] = qacc
        F[s, 2 * nv:] = dact
    for k in range(n):
        x[k] += h * (bw[0] * F[0, k] + bw[1] * F[1, k] + bw[2] * F[2, k] + bw[3] * F[3, k])


@_jit
def _grf(x, ball, heel, nv):
    """(F_X, F_Y) on the foot at state x: the friction-limited ball plus the heel pad's vertical force."""
    fx, fy, _, fh, _ = contact_forces(x[:nv], x[nv:2 * nv], x[2 * nv:], ball, heel)
    return fx, fy + fh


@_jit
def _channels(x, seg, soft, nv, out):
    """(COM x, y, vx, vy, ball x, y) at state x into out[2:8]."""
    c = com_state(x[:nv], x[nv:2 * nv], seg, soft)
    out[2], out[3], out[4], out[5], out[6], out[7] = c[0], c[1], c[2], c[3], x[0], x[1]


@_jit
def _workspace(nv, nx, nsoft):
    return (np.empty((nv, nv)), np.empty(nv), np.empty((nv, nv)), np.empty(nv), np.empty(NACT), np.empty(4),
            np.empty(nx), np.empty((4, nx)), np.empty((NB + nsoft, 16)), np.zeros(1, np.int64), limits.workspace(nv))


@_jit
def _check(x, P, nv):
    """-2 if all is well, else the index of the first non-finite state, or CE_RANGE - i for MTC i's l_CE."""
    for k in range(x.shape[0]):
        if not math.isfinite(x[k]):
            return k
    for i in range(NMUS):
        l_rel = x[2 * nv + 2 * i + 1] / P[i, mus.P_LOPT]
        if not 0.0 < l_rel < P[i, mus.P_HATZE_K]:
            return CE_RANGE - i
    return -2


@_jit
def jump(x0, onsets, dt, n_max, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, trace, info):
    """Simulate one jump from touch-down state x0; returns the status (TOOK_OFF, NO_TAKEOFF, DIVERGED).

    ``trace`` (n_max + 1, 8 + nx) receives per sample (F_X, F_Y, COM, COM velocity, ball, state) if it has
    rows; ``info`` (11,) gets (t_takeoff, COM x, y, vx, vy, ball x, y, samples, divergence step, variable, limit
    solves that did not settle).
    """
    w = _workspace((x0.shape[0] - NACT) // 2, x0.shape[0], soft.shape[0])
    status = _jump_loop(x0, onsets, dt, n_max, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, trace, info, w)
    info[INFO_UNSETTLED] = w[9][0]
    return status


#: :func:`sample`'s status of a jump that goes on
RUNNING = -1


@_jit
def sample(x, k, dt, n_max, onsets, hist, fyh, stim, info, smp, seg, soft, P, ball, heel, nv):
    """Sample k of a jump at state x: the divergence check, the take-off rule (the crossing extrapolated from the
    two samples before, :mod:`leglab.physics.takeoff`) and the step-mean STIM of step k -> k + 1 into ``stim``
    (as LongJumpRun.stim).  ``hist`` (2, nx) / ``fyh`` (2,) keep the two samples before; ``info`` gets the
    take-off values; ``smp`` (8,) is work.  Returns RUNNING, or the jump's status (TOOK_OFF, NO_TAKEOFF, DIVERGED)."""
    t = k * dt
    bad = _check(x, P, nv)
    if bad != -2:
        info[INFO_SAMPLES], info[INFO_DIV_STEP], info[INFO_DIV_VAR] = k, k, bad
        return DIVERGED
    fx, fy = _grf(x, ball, heel, nv)
    if k > 0 and took_off(t, fy, MIN_CONTACT):
        info[INFO_SAMPLES] = k + 1
        if k < 2:
            _channels(x, seg, soft, nv, smp)
            info[INFO_T] = t
            info[INFO_COM_X:INFO_BALL_Y + 1] = smp[2:8]
            return TOOK_OFF
        wgt = crossing_weight(fyh[0], fyh[1])
        info[INFO_T] = lerp((k - 2) * dt, (k - 1) * dt, wgt)
        _channels(hist[0], seg, soft, nv, smp)
        s0 = smp[2:8].copy()
        _channels(hist[1], seg, soft, nv, smp)
        for j in range(6):
            info[INFO_COM_X + j] = lerp(s0[j], smp[2 + j], wgt)
        return TOOK_OFF
    hist[0] = hist[1]
    hist[1] = x
    fyh[0], fyh[1] = fyh[1], fy
    if k == n_max:
        info[INFO_SAMPLES] = n_max + 1
        return NO_TAKEOFF
    for i in range(NMUS):
        o = onsets[i]
        if o < 0.0:
            stim[i] = 1.0
        else:
            stim[i] = min(max((t + dt - o) / dt, 0.0), 1.0)
    return RUNNING


@_jit
def _jump_loop(x0, onsets, dt, n_max, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, trace, info, w):
    nx = x0.shape[0]
    nv = (nx - NACT) // 2
    x = x0.copy()
    stim = np.empty(NMUS)
    rec = trace.shape[0] > 0
    hist = np.empty((2, nx))  # the states of the two samples before the current one
    fyh = np.empty(2)
    smp = np.empty(8)
    for k in range(n_max + 1):
        if rec:  # a diverged sample is recorded too, but lies past info[INFO_SAMPLES]
            trace[k, 0], trace[k, 1] = _grf(x, ball, heel, nv)
            _channels(x, seg, soft, nv, smp)
            trace[k, 2:8] = smp[2:8]
            trace[k, 8:] = x
        status = sample(x, k, dt, n_max, onsets, hist, fyh, stim, info, smp, seg, soft, P, ball, heel, nv)
        if status != RUNNING:
            return status
        _step(x, stim, dt, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, w)
    return NO_TAKEOFF


@_jit
def distance(info, g):
    """Ch. IV Eq. A10 from the take-off values in ``info``; NaN without a forward jump (as
    :func:`leglab.physics.ballistics.forward_distance`)."""
    d = jump_distance(info[INFO_COM_X] - info[INFO_BALL_X], info[INFO_COM_Y], info[INFO_VX], info[INFO_VY], g)
    return d if info[INFO_VX] > 0.0 and d >= 0.0 else np.nan


@_jit
def batch(x0s, onsets, dt, n_max, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, out, status, t_c):
    """Jumps from the rows of ``x0s`` (NaN rows: infeasible): each one's ``status`` (TOOK_OFF, NO_TAKEOFF, DIVERGED,
    INFEASIBLE) and, where it took off, its contact time ``t_c`` (s) and distance ``out`` (m; NaN without a forward
    jump); both NaN where it did not take off."""
    trace = np.empty((0, 8 + x0s.shape[1]))
    info = np.empty(INFO_SIZE)
    for b in range(x0s.shape[0]):
        out[b] = t_c[b] = math.nan
        if math.isnan(x0s[b, 0]):
            status[b] = INFEASIBLE
            continue
        st = jump(x0s[b], onsets[b], dt, n_max, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, trace, info)
        status[b] = st
        if st == TOOK_OFF:
            out[b], t_c[b] = distance(info, g), info[INFO_T]


@_jit
def mtc_kinematics(q, v, P, A1, A2, l_mtc, v_mtc):
    for i in range(NMUS):
        l_mtc[i] = _mtc_length(i, q, P, A1, A2)
        s = 0.0
        for j in range(4):
            s += (A1[i, j] + 2.0 * A2[i, j] * q[2 + j]) * v[2 + j]
        v_mtc[i] = s


@_jit
def initial_states(q0, v0, P, A1, A2, onsets, steady, x0s, status):
    """Touch-down states for each row of ``onsets`` (the compiled fibre state); infeasible rows NaN."""
    nv = q0.shape[0]
    l_mtc = np.empty(NMUS)
    v_mtc = np.empty(NMUS)
    mtc_kinematics(q0, v0, P, A1, A2, l_mtc, v_mtc)
    rows = np.empty((NMUS, 4))
    for b in range(onsets.shape[0]):
        bad = fibres.fibre_states(P, l_mtc, v_mtc, onsets[b], steady, rows)
        status[b] = bad
        if bad >= 0:
            x0s[b, :] = math.nan
            continue
        x0s[b, :nv] = q0
        x0s[b, nv:2 * nv] = v0
        for i in range(NMUS):
            x0s[b, 2 * nv + 2 * i] = rows[i, 1]
            x0s[b, 2 * nv + 2 * i + 1] = rows[i, 2]
        x0s[b, 2 * nv + 2 * NMUS] = 0.0
