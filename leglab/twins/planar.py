"""A compiled planar twin of the thesis ch. V long jumper: its independent check and a fast optimiser.

The equations of motion are written here without MuJoCo (Kane's form of the Lagrange equations): for
generalised coordinates q = (x_ball, y_ball, phi_1, theta_ankle, theta_knee, theta_hip, soft-mass slides),
M(q) q'' = sum_b J_b^T (m_b g - m_b J_b' q') + Q, with J_b the Jacobian of body b's COM (and its angular
velocity), the segments of :data:`leglab.physics.params.ONE_LEG_SEGMENTS` (VSB §2) and the soft masses of
:func:`leglab.jumpers.longjump.wobbling_masses` (thesis ch. II Eqs. 6, 9) on two slides along their segment's axes.
The generalised forces Q use the *same* kernels as the MuJoCo callbacks: the Hill MTC (VSB §3-§6,
:mod:`leglab.physics.muscle`), the ball contact with its friction anchor, the heel pad and the coupling law
(:mod:`leglab.physics.contact`).  Joint limits are MuJoCo's soft constraints (solref, solimp, the reference
acceleration and regularisation of MuJoCo's documented constraint model), so limit-bound jumps compare too.
Integration: classic RK4 with the stage layout of ``mj_RungeKutta``; one compiled call runs a whole jump,
without the GIL, so populations run on threads.

Take-off and distance follow :meth:`leglab.jumpers.longjump.LongJumpRun.run` (the first sample after 5 ms with
F_Y <= 0, the crossing extrapolated from the two samples before it, ch. IV Eq. A10).
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
from numba import njit

from leglab.physics import contact, fibres, params
from leglab.physics import mtc_geometry as geo
from leglab.physics import muscle as mus
from leglab.physics.ballistics import jump_distance
from leglab.physics.takeoff import MIN_CONTACT, crossing_weight, lerp, took_off
from leglab.sim.engine import SimulationDiverged
from leglab.util.validate import number

if TYPE_CHECKING:  # annotations only: the twin reads a long jumper's setup
    from leglab.jumpers.longjump import LongJumpSetup

_jit = njit(cache=True, nogil=True)
NB = 4          # rigid segments: foot, shank, thigh, HATL
NMUS = 6
NACT = 2 * NMUS + 1  # (gamma, l_CE) per MTC, then the friction anchor
# status codes of _jump
TOOK_OFF, NO_TAKEOFF, DIVERGED = 0, 1, 2
# what diverged (code 2): index into the state vector, or these for a CE length out of range
_CE_RANGE = -1


# ---- kinematics and dynamics -----------------------------------------------------------------------
@_jit
def _work(nv, nsoft):
    """Work arrays of the body loop (allocated once per jump)."""
    nbod = NB + nsoft
    return (np.empty((nbod, 2, nv)), np.empty((nbod, nv)), np.empty((nbod, 2)), np.empty((nbod, 2)),
            np.empty(nbod), np.empty(nbod), np.empty((NB, 2)), np.empty(NB), np.empty(NB), np.empty((NB, 2)),
            np.empty((nbod, NB + 4), np.int64), np.empty(nbod, np.int64))


@_jit
def _bodies(q, v, seg, soft, wk):
    """COM position, COM Jacobian (2 x nv), angular Jacobian and velocity-product acceleration J' q' of
    every body (4 segments, then the soft masses) into the work arrays ``wk``, with each body's nonzero
    Jacobian columns."""
    J, jw, a0, pos, mass, inertia, orig, phis, ws, acc, cols, ncol = wk
    ox, oy = q[0], q[1]
    phi = 0.0
    w = 0.0
    cx, cy = 0.0, 0.0   # accumulated J' q' of the segment origin
    for k in range(NB):
        phi += q[2 + k]
        w += v[2 + k]
        orig[k, 0], orig[k, 1] = ox, oy
        phis[k], ws[k] = phi, w
        acc[k, 0], acc[k, 1] = cx, cy
        c, s = math.cos(phi), math.sin(phi)
        ox += seg[k, 0] * c
        oy += seg[k, 0] * s
        cx -= seg[k, 0] * w * w * c
        cy -= seg[k, 0] * w * w * s
    nsoft = soft.shape[0]
    for b in range(NB + nsoft):
        if b < NB:
            k = b
            r = seg[k, 1]
            sz, vx, vz = 0.0, 0.0, 0.0
            mass[b], inertia[b] = seg[k, 2], seg[k, 3]
        else:
            i = b - NB
            k = int(soft[i, 0])
            iq = NB + 2 + 2 * i
            sz, vx, vz = q[iq + 1], v[iq], v[iq + 1]
            r = soft[i, 1] + q[iq]
            mass[b], inertia[b] = soft[i, 2], soft[i, 3]
        c, s = math.cos(phis[k]), math.sin(phis[k])
        px = orig[k, 0] + r * c - sz * s
        py = orig[k, 1] + r * s + sz * c
        pos[b, 0], pos[b, 1] = px, py
        J[b, 0, 0], J[b, 1, 0], J[b, 0, 1], J[b, 1, 1] = 1.0, 0.0, 0.0, 1.0
        cols[b, 0], cols[b, 1] = 0, 1
        for i in range(k + 1):
            # a rotation of joint i turns everything distal about its origin
            J[b, 0, 2 + i] = -(py - orig[i, 1])
            J[b, 1, 2 + i] = px - orig[i, 0]
            jw[b, 2 + i] = 1.0
            cols[b, 2 + i] = 2 + i
        n = k + 3
        wk_ = ws[k]
        a0[b, 0] = acc[k, 0] - r * wk_ * wk_ * c - 2.0 * vx * wk_ * s - 2.0 * vz * wk_ * c + sz * wk_ * wk_ * s
        a0[b, 1] = acc[k, 1] - r * wk_ * wk_ * s + 2.0 * vx * wk_ * c - 2.0 * vz * wk_ * s - sz * wk_ * wk_ * c
        if b >= NB:
            iq = NB + 2 + 2 * (b - NB)
            J[b, 0, iq], J[b, 1, iq] = c, s          # slide along the segment axis
            J[b, 0, iq + 1], J[b, 1, iq + 1] = -s, c  # slide normal to it
            jw[b, iq], jw[b, iq + 1] = 0.0, 0.0
            cols[b, n], cols[b, n + 1] = iq, iq + 1
            n += 2
        jw[b, 0], jw[b, 1] = 0.0, 0.0
        ncol[b] = n


@_jit
def _mass_matrix_and_bias(q, v, seg, soft, g, M, f, wk):
    J, jw, a0, pos, mass, inertia, orig, phis, ws, acc, cols, ncol = wk
    _bodies(q, v, seg, soft, wk)
    nv = q.shape[0]
    for i in range(nv):
        f[i] = 0.0
        for j in range(nv):
            M[i, j] = 0.0
    for b in range(NB + soft.shape[0]):
        m, ib = mass[b], inertia[b]
        fx, fy = -m * a0[b, 0], -m * (a0[b, 1] + g)
        n = ncol[b]
        for a in range(n):
            i = cols[b, a]
            jx, jy, wi = J[b, 0, i], J[b, 1, i], jw[b, i]
            f[i] += jx * fx + jy * fy
            for c in range(a, n):
                j = cols[b, c]
                M[i, j] += m * (jx * J[b, 0, j] + jy * J[b, 1, j]) + ib * wi * jw[b, j]
    for i in range(nv):
        for j in range(i):
            M[i, j] = M[j, i]


@_jit
def _dynamics(q, v, seg, soft, g, M, f, wd):
    """M(q) and the bias f of :func:`mass_matrix_and_bias`, from subtree sums instead of Jacobians (the fast
    form used in the jump loop; the two agree to rounding, tested).

    With D_i the bodies distal of joint i (origin o_i), m, S = sum m p, Q = sum m |p|^2, I, F = sum F_b and
    T = sum p x F_b over D_i (F_b = -m_b (J_b' q' + g)): M_xx = M_yy = m_0, M_x,i = -(S_i,y - m_i o_i,y),
    M_y,i = S_i,x - m_i o_i,x, M_ij = Q_j - (o_i + o_j) . S_j + m_j o_i . o_j + I_j (i <= j),
    f_i = T_i - o_i x F_i; a soft mass adds its slide rows m_s e . J_b.
    ``wd``: work array (NB + nsoft, 16).
    """
    nv = q.shape[0]
    nsoft = soft.shape[0]
    ox, oy = q[0], q[1]
    phi = 0.0
    w = 0.0
    cx, cy = 0.0, 0.0
    for k in range(NB):
        phi += q[2 + k]
        w += v[2 + k]
        c, s = math.cos(phi), math.sin(phi)
        # segment row: origin, angle cos/sin, rate, origin accel J' q'
        wd[k, 0], wd[k, 1], wd[k, 2], wd[k, 3], wd[k, 4], wd[k, 5], wd[k, 6] = ox, oy, c, s, w, cx, cy
        r = seg[k, 1]
        m = seg[k, 2]
        px, py = ox + r * c, oy + r * s
        fx = -m * (cx - r * w * w * c)
        fy = -m * (cy - r * w * w * s + g)
        # per-segment sums (its soft masses are added below): m, Sx, Sy, Q, I, Fx, Fy, T
        wd[k, 7], wd[k, 8], wd[k, 9] = m, m * px, m * py
        wd[k, 10], wd[k, 11] = m * (px * px + py * py), seg[k, 3]
        wd[k, 12], wd[k, 13], wd[k, 14] = fx, fy, px * fy - py * fx
        ox += seg[k, 0] * c
        oy += seg[k, 0] * s
        cx -= seg[k, 0] * w * w * c
        cy -= seg[k, 0] * w * w * s
    for i in range(nv):
        f[i] = 0.0
        for j in range(nv):
            M[i, j] = 0.0
    for si in range(nsoft):
        k = int(soft[si, 0])
        iq = NB + 2 + 2 * si
        sx, sz, vx, vz = q[iq], q[iq + 1], v[iq], v[iq + 1]
        r = soft[si, 1] + sx
        m = soft[si, 2]
        c, s, wk_ = wd[k, 2], wd[k, 3], wd[k, 4]
        px = wd[k, 0] + r * c - sz * s
        py = wd[k, 1] + r * s + sz * c
        ax = wd[k, 5] - r * wk_ * wk_ * c - 2.0 * vx * wk_ * s - 2.0 * vz * wk_ * c + sz * wk_ * wk_ * s
        ay = wd[k, 6] - r * wk_ * wk_ * s + 2.0 * vx * wk_ * c - 2.0 * vz * wk_ * s - sz * wk_ * wk_ * c
        fx, fy = -m * ax, -m * (ay + g)
        wd[k, 7] += m
        wd[k, 8] += m * px
        wd[k, 9] += m * py
        wd[k, 10] += m * (px * px + py * py)
        wd[k, 11] += soft[si, 3]
        wd[k, 12] += fx
        wd[k, 13] += fy
        wd[k, 14] += px * fy - py * fx
        # slide rows: along (c, s) and normal (-s, c) to the segment
        M[iq, iq] = m
        M[iq + 1, iq + 1] = m
        M[iq, 0], M[iq, 1], M[iq + 1, 0], M[iq + 1, 1] = m * c, m * s, -m * s, m * c
        f[iq] = c * fx + s * fy
        f[iq + 1] = -s * fx + c * fy
        for i in range(k + 1):
            dx, dy = px - wd[i, 0], py - wd[i, 1]
            M[iq, 2 + i] = M[2 + i, iq] = m * (dx * s - dy * c)
            M[iq + 1, 2 + i] = M[2 + i, iq + 1] = m * (dx * c + dy * s)
        M[0, iq], M[1, iq], M[0, iq + 1], M[1, iq + 1] = M[iq, 0], M[iq, 1], M[iq + 1, 0], M[iq + 1, 1]
    # suffix sums over the chain: row k then holds the sums over D_k
    for k in range(NB - 2, -1, -1):
        for col in range(7, 15):
            wd[k, col] += wd[k + 1, col]
    M[0, 0] = M[1, 1] = wd[0, 7]
    f[0], f[1] = wd[0, 12], wd[0, 13]
    for i in range(NB):
        oix, oiy = wd[i, 0], wd[i, 1]
        M[0, 2 + i] = M[2 + i, 0] = -(wd[i, 9] - wd[i, 7] * oiy)
        M[1, 2 + i] = M[2 + i, 1] = wd[i, 8] - wd[i, 7] * oix
        f[2 + i] = wd[i, 14] - (oix * wd[i, 13] - oiy * wd[i, 12])
        for j in range(i, NB):
            ojx, ojy = wd[j, 0], wd[j, 1]
            M[2 + i, 2 + j] = M[2 + j, 2 + i] = (wd[j, 10] - (oix + ojx) * wd[j, 8] - (oiy + ojy) * wd[j, 9]
                                                 + wd[j, 7] * (oix * ojx + oiy * ojy) + wd[j, 11])


@_jit
def mass_matrix_and_bias(q, v, seg, soft, g, M, f):
    """M(q) and f = sum_b J_b^T (m_b g - m_b J_b' q') (gravity and velocity products, no external force)."""
    _mass_matrix_and_bias(q, v, seg, soft, g, M, f, _work(q.shape[0], soft.shape[0]))


@_jit
def _com_state(q, v, seg, soft, wk, out):
    J, jw, a0, pos, mass, inertia, orig, phis, ws, acc, cols, ncol = wk
    _bodies(q, v, seg, soft, wk)
    out[:] = 0.0
    mt = 0.0
    for b in range(NB + soft.shape[0]):
        m = mass[b]
        mt += m
        out[0] += m * pos[b, 0]
        out[1] += m * pos[b, 1]
        for a in range(ncol[b]):
            j = cols[b, a]
            out[2] += m * J[b, 0, j] * v[j]
            out[3] += m * J[b, 1, j] * v[j]
    for i in range(4):
        out[i] /= mt


@_jit
def com_state(q, v, seg, soft):
    """Whole-body COM position and velocity (x, y, vx, vy)."""
    out = np.empty(4)
    _com_state(q, v, seg, soft, _work(q.shape[0], soft.shape[0]), out)
    return out


@_jit
def _cholesky_solve(M, b, x, L):
    """x = M^-1 b for symmetric positive definite M (L: work array; its diagonal holds 1 / L_ii)."""
    n = M.shape[0]
    for i in range(n):
        for j in range(i):
            s = M[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = s * L[j, j]
        s = M[i, i]
        for k in range(i):
            s -= L[i, k] * L[i, k]
        L[i, i] = 1.0 / math.sqrt(s)
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= L[i, k] * x[k]
        x[i] = s * L[i, i]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for k in range(i + 1, n):
            s -= L[k, i] * x[k]
        x[i] = s * L[i, i]


@_jit
def _impedance(r, solimp):
    """MuJoCo's constraint impedance d(r) (solimp = dmin, dmax, width, midpoint, power)."""
    dmin, dmax, width, mid, power = solimp[0], solimp[1], solimp[2], solimp[3], solimp[4]
    if dmin == dmax or width <= 1e-15:
        return dmin
    x = abs(r) / width
    if x >= 1.0:
        return dmax
    if x <= 0.0:
        return dmin
    if x <= mid:
        y = x ** power / mid ** (power - 1.0)
    else:
        y = 1.0 - (1.0 - x) ** power / (1.0 - mid) ** (power - 1.0)
    return dmin + y * (dmax - dmin)


@_jit
def _limit_forces(q, v, M, qacc, lim, limprm, invw, L, qfrc):
    """Joint-limit forces of MuJoCo's soft constraint model on the four hinges; updates ``qacc`` in place.

    Per violated limit (distance r < 0, Jacobian +-e_j): reference acceleration a_ref = -b J v - k d(r) r with
    b = 2 / (d_max tau), k = 1 / (d_max^2 tau^2 zeta^2), regulariser R = (1 - d) / d * invweight0; the forces
    minimise the Gauss cost with the constraint cost 1/(2R) (J a - a_ref)^2 on the rows that push (exact
    active-set solution of MuJoCo's convex problem).
    """
    tau, zeta = limprm[0], limprm[1]
    solimp = limprm[2:7]
    dmax = solimp[1]
    kk = 1.0 / (dmax * dmax * tau * tau * zeta * zeta)
    bb = 2.0 / (dmax * tau)
    nv = q.shape[0]
    hit = False
    for j in range(4):
        if q[2 + j] < lim[j, 0] or q[2 + j] > lim[j, 1]:
            hit = True
    if not hit:
        return 0
    rows = np.empty(4, np.int64)
    sgn = np.empty(4)
    aref = np.empty(4)
    R = np.empty(4)
    n = 0
    for j in range(4):
        dof = 2 + j
        lo_d, hi_d = q[dof] - lim[j, 0], lim[j, 1] - q[dof]
        if lo_d < 0.0 or hi_d < 0.0:
            s = 1.0 if lo_d < 0.0 else -1.0
            r = lo_d if lo_d < 0.0 else hi_d
            d = _impedance(r, solimp)
            rows[n], sgn[n] = dof, s
            aref[n] = -bb * s * v[dof] - kk * d * r
            R[n] = max(1e-15, (1.0 - d) / d * invw[j])
            n += 1
    if n == 0:
        return 0
    # columns of M^-1 for the constrained dofs
    Minv = np.empty((n, nv))
    e = np.zeros(nv)
    col = np.empty(nv)
    for i in range(n):
        e[:] = 0.0
        e[rows[i]] = 1.0
        _cholesky_solve(M, e, col, L)
        Minv[i] = col
    a0 = qacc.copy()
    active = np.zeros(n, np.bool_)
    for i in range(n):
        active[i] = sgn[i] * a0[rows[i]] - aref[i] < 0.0
    f = np.zeros(n)
    for _ in range(16):
        # solve (A + R) f = aref - J a0 on the active rows
        idx = np.flatnonzero(active)
        na = idx.shape[0]
        f[:] = 0.0
        if na > 0:
            A = np.empty((na, na))
            rhs = np.empty(na)
            for a in range(na):
                ia = idx[a]
                rhs[a] = aref[ia] - sgn[ia] * a0[rows[ia]]
                for b in range(na):
                    ib = idx[b]
                    A[a, b] = sgn[ia] * sgn[ib] * Minv[ib, rows[ia]]
                A[a, a] += R[ia]
            sol = np.linalg.solve(A, rhs)
            for a in range(na):
                f[idx[a]] = sol[a]
        for k in range(nv):
            qacc[k] = a0[k]
            for i in range(n):
                qacc[k] += Minv[i, k] * sgn[i] * f[i]
        changed = False
        for i in range(n):
            now = sgn[i] * qacc[rows[i]] - aref[i] < 0.0 if not active[i] else f[i] > 0.0
            if now != active[i]:
                active[i] = now
                changed = True
        if not changed:
            break
    for i in range(n):
        qfrc[rows[i]] += sgn[i] * f[i]
    return n


@_jit
def _mtc_length(i, q, P, A1, A2):
    """l_MTC of MTC i: a0 sum + sum_j a1_j theta_j + a2_j theta_j^2 (VSB §3)."""
    length = P[i, mus.P_LMTC0]
    for j in range(4):
        th = q[2 + j]
        length += A1[i, j] * th + A2[i, j] * th * th
    return length


@_jit
def _contact(q, v, act, ball, heel):
    """(F_X, F_Y of the ball, anchor rate, F_H of the heel pad, its lever x_H): the ball of the foot (thesis ch. V
    Eq. 1, friction-limited; the anchor is act[12]) and leglab's heel pad, a vertical force at the heel point."""
    anchor = act[2 * NMUS]
    fx, fy = contact.ball_contact_force(q[0] - anchor, v[0], q[1], v[1], ball[0], ball[1], ball[2], ball[3],
                                        ball[4], ball[5])
    fx, rate = contact.ball_friction_force(fx, fy, q[0], anchor, v[0], q[1], ball[0], ball[4], ball[5], ball[6])
    fh, x_h = 0.0, 0.0
    if heel[0] != 0.0:
        phi = q[2] + heel[5]
        x_h = heel[4] * math.cos(phi)
        fh = contact.heel_pad_force(-heel[4] * math.sin(phi), -x_h * v[2], heel[1], heel[2], heel[3])
    return fx, fy, rate, fh, x_h


@_jit
def _rhs(q, v, act, stim, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, M, f, L, qacc, dact, out, wk):
    """q'' into ``qacc`` and act' into ``dact``; ``out`` gets (F_X, F_Y ball, F_H heel, x_H)."""
    _dynamics(q, v, seg, soft, g, M, f, wk)
    # muscles: -F_SE times the exact moment arm a1 + 2 a2 theta on each joint (VSB §3)
    for i in range(NMUS):
        l_mtc = _mtc_length(i, q, P, A1, A2)
        dg, dl, fse = mus.mtc_derivatives(P[i], l_mtc, act[2 * i], act[2 * i + 1], stim[i])
        dact[2 * i], dact[2 * i + 1] = dg, dl
        for j in range(4):
            f[2 + j] -= fse * (A1[i, j] + 2.0 * A2[i, j] * q[2 + j])
    fx, fy, rate, fh, x_h = _contact(q, v, act, ball, heel)
    dact[2 * NMUS] = rate
    f[0] += fx
    f[1] += fy + fh
    f[2] += x_h * fh
    for i in range(soft.shape[0]):
        for a in range(2):
            k = NB + 2 + 2 * i + a
            f[k] += contact.coupling_force(q[k], v[k], soft[i, 4], soft[i, 5], soft[i, 6])
    _cholesky_solve(M, f, qacc, L)
    for j in range(4):  # joint limits only when one is violated (MuJoCo adds a constraint row only then)
        if q[2 + j] < lim[j, 0] or q[2 + j] > lim[j, 1]:
            _limit_forces(q, v, M, qacc, lim, limprm, invw, L, f)
            break
    out[0], out[1], out[2], out[3] = fx, fy, fh, x_h


@_jit
def _derivative(x, stim, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g):
    """dx/dt = (q', q'', act') at state x with stimulation ``stim`` (the right-hand side RK4 integrates)."""
    nx = x.shape[0]
    nv = (nx - NACT) // 2
    M, f, L, qacc, dact, out, xs, F, wk = _workspace(nv, nx, soft.shape[0])
    _rhs(x[:nv], x[nv:2 * nv], x[2 * nv:], stim, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, M, f, L,
         qacc, dact, out, wk)
    dx = np.empty(nx)
    dx[:nv] = x[nv:2 * nv]
    dx[nv:2 * nv] = qacc
    dx[2 * nv:] = dact
    return dx


@_jit
def _step(x, stim, h, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, w):
    """One RK4 step of x = (q, v, act) in place, the stage layout of MuJoCo's mj_RungeKutta."""
    nv = (x.shape[0] - NACT) // 2
    M, f, L, qacc, dact, out, xs, F, wk = w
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
        _rhs(q, v, act, stim, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, M, f, L, qacc, dact, out, wk)
        F[s, :nv] = v
        F[s, nv:2 * nv] = qacc
        F[s, 2 * nv:] = dact
    for k in range(n):
        x[k] += h * (bw[0] * F[0, k] + bw[1] * F[1, k] + bw[2] * F[2, k] + bw[3] * F[3, k])


@_jit
def _grf(x, ball, heel, nv):
    """(F_X, F_Y) on the foot at state x: the friction-limited ball plus the heel pad's vertical force."""
    fx, fy, _, fh, _ = _contact(x[:nv], x[nv:2 * nv], x[2 * nv:], ball, heel)
    return fx, fy + fh


@_jit
def _channels(x, seg, soft, nv, out):
    """(COM x, y, vx, vy, ball x, y) at state x into out[2:8]."""
    c = com_state(x[:nv], x[nv:2 * nv], seg, soft)
    out[2], out[3], out[4], out[5], out[6], out[7] = c[0], c[1], c[2], c[3], x[0], x[1]


@_jit
def _workspace(nv, nx, nsoft):
    return (np.empty((nv, nv)), np.empty(nv), np.empty((nv, nv)), np.empty(nv), np.empty(NACT), np.empty(4),
            np.empty(nx), np.empty((4, nx)), np.empty((NB + nsoft, 16)))


@_jit
def _check(x, P, nv):
    """-2 if all is well, else the index of the first non-finite state, or _CE_RANGE - i for MTC i's l_CE."""
    for k in range(x.shape[0]):
        if not math.isfinite(x[k]):
            return k
    for i in range(NMUS):
        l_rel = x[2 * nv + 2 * i + 1] / P[i, mus.P_LOPT]
        if not 0.0 < l_rel < P[i, mus.P_HATZE_K]:
            return _CE_RANGE - i
    return -2


@_jit
def _jump(x0, onsets, dt, n_max, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, trace, info):
    """Simulate one jump from touch-down state x0; returns the status (TOOK_OFF, NO_TAKEOFF, DIVERGED).

    ``trace`` (n_max + 1, 8 + nx) receives per sample (F_X, F_Y, COM, COM velocity, ball, state) if it has
    rows; ``info`` gets (t_takeoff, COM x, y, vx, vy, ball x, y, samples, divergence step, variable).
    """
    nx = x0.shape[0]
    nv = (nx - NACT) // 2
    w = _workspace(nv, nx, soft.shape[0])
    smp = np.empty(8)
    x = x0.copy()
    stim = np.empty(NMUS)
    rec = trace.shape[0] > 0
    hist = np.empty((2, nx))  # the states of the two samples before the current one
    fyh = np.empty(2)
    smp = np.empty(8)
    for k in range(n_max + 1):
        t = k * dt
        bad = _check(x, P, nv)
        if bad != -2:
            info[7], info[8], info[9] = k, k, bad
            return DIVERGED
        fx, fy = _grf(x, ball, heel, nv)
        if rec:
            trace[k, 0], trace[k, 1] = fx, fy
            _channels(x, seg, soft, nv, smp)
            trace[k, 2:8] = smp[2:8]
            trace[k, 8:] = x
        if k > 0 and took_off(t, fy, MIN_CONTACT):
            # leglab.physics.takeoff.crossing: extrapolated from the two samples before this one
            info[7] = k + 1
            if k < 2:
                _channels(x, seg, soft, nv, smp)
                info[0] = t
                info[1:7] = smp[2:8]
                return TOOK_OFF
            wgt = crossing_weight(fyh[0], fyh[1])
            info[0] = lerp((k - 2) * dt, (k - 1) * dt, wgt)
            _channels(hist[0], seg, soft, nv, smp)
            s0 = smp[2:8].copy()
            _channels(hist[1], seg, soft, nv, smp)
            for j in range(6):
                info[1 + j] = lerp(s0[j], smp[2 + j], wgt)
            return TOOK_OFF
        hist[0] = hist[1]
        hist[1] = x
        fyh[0], fyh[1] = fyh[1], fy
        if k == n_max:
            break
        for i in range(NMUS):  # step-mean STIM, as LongJumpRun.stim
            o = onsets[i]
            if o < 0.0:
                stim[i] = 1.0
            else:
                stim[i] = min(max((t + dt - o) / dt, 0.0), 1.0)
        _step(x, stim, dt, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, w)
    info[7] = n_max + 1
    return NO_TAKEOFF


@_jit
def _distance(info, g):
    """Ch. IV Eq. A10 from the take-off values in ``info``; NaN without a forward jump (as
    :func:`leglab.physics.ballistics.forward_distance`)."""
    d = jump_distance(info[1] - info[5], info[2], info[3], info[4], g)
    return d if info[3] > 0.0 and d >= 0.0 else np.nan


@_jit
def _batch(x0s, onsets, dt, n_max, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, out):
    """Distances (NaN: no take-off or diverged) of jumps from the rows of ``x0s`` (NaN rows: infeasible)."""
    trace = np.empty((0, 8 + x0s.shape[1]))
    info = np.empty(10)
    for b in range(x0s.shape[0]):
        if math.isnan(x0s[b, 0]):
            out[b] = math.nan
            continue
        st = _jump(x0s[b], onsets[b], dt, n_max, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, trace, info)
        out[b] = _distance(info, g) if st == TOOK_OFF else math.nan


@_jit
def _mtc_kinematics(q, v, P, A1, A2, l_mtc, v_mtc):
    for i in range(NMUS):
        l_mtc[i] = _mtc_length(i, q, P, A1, A2)
        s = 0.0
        for j in range(4):
            s += (A1[i, j] + 2.0 * A2[i, j] * q[2 + j]) * v[2 + j]
        v_mtc[i] = s


@_jit
def _initial_states(q0, v0, P, A1, A2, onsets, steady, x0s, status):
    """Touch-down states for each row of ``onsets`` (the compiled fibre state); infeasible rows NaN."""
    nv = q0.shape[0]
    l_mtc = np.empty(NMUS)
    v_mtc = np.empty(NMUS)
    _mtc_kinematics(q0, v0, P, A1, A2, l_mtc, v_mtc)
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


# ---- the Python interface ---------------------------------------------------------------------------
ENGINES = ("mujoco", "planar")


@dataclass
class PlanarResult:
    """One jump of the twin: the recorded samples (every step until take-off) and the take-off values.

    Fields: ``t`` (s), ``grf`` (n, 2) N (F_X, F_Y with the heel pad), ``com``, ``com_velocity`` (n, 2), ``ball``
    (n, 2) m, ``joint_angles`` (n, 4) rad (ball, ankle, knee, hip), ``states`` (n, nx) the full state
    (q, q', act); ``contact_time`` s, ``distance`` m (ch. IV Eq. A10), ``takeoff_*`` as in the MuJoCo result
    (None without take-off).
    """

    t: np.ndarray
    grf: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    ball: np.ndarray
    joint_angles: np.ndarray
    states: np.ndarray
    contact_time: float | None
    distance: float | None
    takeoff_com: np.ndarray | None
    takeoff_velocity: np.ndarray | None
    takeoff_ball: np.ndarray | None
    timestep: float


class PlanarTwin:
    """The long jumper of a :class:`leglab.jumpers.longjump.LongJumpSetup` as compiled arrays (built without MuJoCo).

    ``timestep`` (s, default :data:`leglab.jumpers.longjump.DEFAULT_TIMESTEP`).  Segment and soft-mass values come
    from :mod:`leglab.physics.params`, the muscles from :func:`leglab.jumpers.longjump.muscle_set`, the contact laws from
    :func:`leglab.jumpers.longjump.ball_contact_law` / :func:`~leglab.jumpers.longjump.heel_law`, the touch-down posture and
    velocities from :func:`~leglab.jumpers.longjump.touchdown_posture` / :func:`~leglab.jumpers.longjump.touchdown_velocities`
    (both MuJoCo-free); joint ranges and the soft-constraint parameters are those of ``models/longjump``.
    """

    #: MuJoCo soft-limit parameters of models/longjump/longjump.xml (class "longjump")
    SOLREF = (0.0004, 1.0)
    SOLIMP = (0.999, 0.9999, 0.001, 0.5, 2.0)
    RANGES = ((0.0, math.pi), (-2.2, -0.1), (0.0, 2.7), (-3.0, 0.35))  # ball (pad mode), ankle, knee, hip

    def __init__(self, setup: LongJumpSetup, timestep: float | None = None):
        """Compile the arrays of ``setup``'s long jumper.

        Args:
            setup: the long jumper's setup (model, touch-down state, contact laws; its onsets are not used).
            timestep: RK4 step (s) in (0, 0.001]; None for the long jumper's default.
        """
        from leglab.jumpers import longjump as lj
        self.setup = setup
        dt = lj.DEFAULT_TIMESTEP if timestep is None else number("timestep (s)", timestep, 0.0, 1e-3, lo_open=True)
        self.timestep = float(dt)
        if dt > lj.STABLE_TIMESTEP:
            import warnings
            warnings.warn(f"timestep = {dt} s is near RK4's stability limit for the long jumper (docs/accuracy.md); "
                          f"results may be wrong", RuntimeWarning, stacklevel=2)
        seg = params.ONE_LEG_SEGMENTS
        segs = np.array([seg.length, seg.com, seg.mass, seg.inertia], float).T.copy()
        soft = []
        if setup.wobbling:
            for name, w in lj.wobbling_masses(setup.wobble_fraction).items():
                k = lj.BODIES.index(name)
                segs[k, 2] = seg.mass[k] - w["mass"]
                segs[k, 3] = seg.inertia[k] - w["inertia"]
                soft.append([k, w["com"], w["mass"], w["inertia"], w["c"], w["d"], w["nu"]])
        self.seg = segs
        self.soft = np.array(soft, float).reshape(-1, 7)
        self.nv = 2 + NB + 2 * self.soft.shape[0]
        self.nx = 2 * self.nv + NACT
        ms = lj.muscle_set(setup.variant, setup.se_compliance)
        coeffs = geo.coefficient_arrays(ms.geometry, lj.MUSCLES)
        self.A1 = np.ascontiguousarray(coeffs[1])
        self.A2 = np.ascontiguousarray(coeffs[2])
        P = []
        for name in lj.MUSCLES:
            f_max, l_opt, l_se0 = ms.table[name]
            geom = ms.geometry[name]
            P.append(mus.parameter_vector(f_max, l_opt, l_se0, ms.constants, sum(c[0] for c in geom.values())))
        self.P = np.array(P)
        law = lj.ball_contact_law(setup.ball_law)
        self.ball = np.array([law["d_x"], law["d_y"], law["exponent"], law["v_unit"], law["x_exponent"],
                              law["x_tau"], law["mu"] if math.isfinite(law["mu"]) else -1.0])
        hl = lj.heel_law(setup.heel)
        pad = hl["mode"] == "pad"
        self.heel = np.array([float(pad), hl["d"], hl["exponent"], hl["v_unit"], hl["lever"],
                              math.radians(params.SOLE_ANGLE_DEG)])
        td = setup.touchdown
        lim = np.array(self.RANGES, float)
        if not pad:  # the thesis's heel: a limit of the foot angle at its touch-down value
            lim[0, 1] = math.radians(td.foot_deg)
        self.lim = lim
        tau = max(self.SOLREF[0], 2.0 * self.timestep)  # MuJoCo's safe time constant (mjENBL_REFSAFE)
        self.limprm = np.array([tau, self.SOLREF[1], *self.SOLIMP])
        self.g = params.GRAVITY
        # MuJoCo's diagonal approximation of the limit rows: M^-1 at the reference pose q = 0
        M = np.empty((self.nv, self.nv))
        mass_matrix_and_bias(np.zeros(self.nv), np.zeros(self.nv), self.seg, self.soft, self.g, M, np.empty(self.nv))
        self.invw = np.diag(np.linalg.inv(M))[2:6].copy()
        theta = lj.touchdown_posture(td)
        vb, dtheta = lj.touchdown_velocities(td, theta)
        self.q0 = np.zeros(self.nv)
        self.v0 = np.zeros(self.nv)
        self.q0[2:6] = theta
        self.v0[:2] = vb
        self.v0[2:6] = dtheta
        self.steady = td.fibres == "steady"
        self.n_max = int(round((setup.t_max + setup.flight) / self.timestep))

    def _args(self):
        return (self.seg, self.soft, self.P, self.A1, self.A2, self.ball, self.heel, self.lim, self.limprm,
                self.invw, self.g)

    def initial_states(self, onset_rows: np.ndarray):
        """(x0s, status): touch-down states of each onset row; status -1, or the first infeasible MTC (NaN row)."""
        onset_rows = np.ascontiguousarray(onset_rows, float).reshape(-1, NMUS)
        x0s = np.empty((onset_rows.shape[0], self.nx))
        status = np.empty(onset_rows.shape[0], np.int64)
        _initial_states(self.q0, self.v0, self.P, self.A1, self.A2, onset_rows, self.steady, x0s, status)
        return x0s, status

    def simulate(self, onsets: Mapping[str, float]) -> PlanarResult:
        """One jump with every sample recorded.

        Args:
            onsets: muscle -> onset (s; negative = N_PREACT).

        Returns:
            The recorded jump.

        Raises:
            ValueError: an infeasible touch-down state.
            SimulationDiverged: with the time and the variable.
        """
        from leglab.jumpers.longjump import MUSCLES, check_longjump_onsets
        onsets = check_longjump_onsets(onsets)
        row = np.array([onsets[m] for m in MUSCLES])
        x0s, status = self.initial_states(row[None, :])
        if status[0] >= 0:
            i = int(status[0])
            l_mtc, v_mtc = np.empty(NMUS), np.empty(NMUS)
            _mtc_kinematics(self.q0, self.v0, self.P, self.A1, self.A2, l_mtc, v_mtc)
            rows = np.empty((NMUS, 4))
            fibres.fibre_states(self.P, l_mtc, v_mtc, row, self.steady, rows)
            raise ValueError(fibres.error_message(MUSCLES[i], onsets[MUSCLES[i]], rows[i], self.P[i], v_mtc[i],
                                                  self.steady))
        trace = np.empty((self.n_max + 1, 8 + self.nx))
        info = np.zeros(10)
        st = _jump(x0s[0], row, self.timestep, self.n_max, *self._args(), trace, info)
        n = int(info[7])
        if st == DIVERGED:
            raise SimulationDiverged(f"planar twin diverged at t = {info[8] * self.timestep:.6f} s: "
                                     f"{self.state_name(int(info[9]))}")
        tr = trace[:n]
        took = st == TOOK_OFF
        return PlanarResult(
            t=np.arange(n) * self.timestep, grf=tr[:, 0:2].copy(), com=tr[:, 2:4].copy(),
            com_velocity=tr[:, 4:6].copy(), ball=tr[:, 6:8].copy(), joint_angles=tr[:, 8 + 2:8 + 6].copy(),
            states=tr[:, 8:].copy(), contact_time=float(info[0]) if took else None,
            distance=float(_distance(info, self.g)) if took else None,
            takeoff_com=info[1:3].copy() if took else None, takeoff_velocity=info[3:5].copy() if took else None,
            takeoff_ball=info[5:7].copy() if took else None, timestep=self.timestep)

    def derivative(self, x, stim) -> np.ndarray:
        """dx/dt at state x = (q, q', act) with per-MTC stimulation ``stim`` (6,)."""
        return _derivative(np.ascontiguousarray(x, float), np.ascontiguousarray(stim, float), *self._args())

    def jacobian(self, x, stim, rel_step: float = 1e-7) -> np.ndarray:
        """d(dx/dt)/dx at x by central differences (step rel_step * max(|x_i|, 1e-3)): the linearised dynamics
        whose eigenvalues set the stable RK4 step (stiffness analysis, docs/accuracy.md)."""
        x = np.asarray(x, float)
        f0 = self.derivative(x, stim)
        J = np.empty((x.size, x.size))
        for i in range(x.size):
            h = rel_step * max(abs(x[i]), 1e-3)
            xp, xm = x.copy(), x.copy()
            xp[i] += h
            xm[i] -= h
            fp, fm = self.derivative(xp, stim), self.derivative(xm, stim)
            if np.all(np.isfinite(fm)):
                J[:, i] = (fp - fm) / (2.0 * h)
            else:  # at the edge of a law's domain (gamma = 0): one-sided
                J[:, i] = (fp - f0) / h
        return J

    def joint_names(self) -> list:
        """Names of the generalised coordinates, as the MJCF joints are named (MuJoCo orders the soft slides
        differently: map by name)."""
        joints = ["ball_x", "ball_z", "ball", "ankle", "knee", "hip"]
        for s in range(self.soft.shape[0]):
            seg = ("foot", "shank", "thigh", "hatl")[int(self.soft[s, 0])]
            joints += [f"{seg}_soft_x", f"{seg}_soft_z"]
        return joints

    def state_names(self) -> list:
        """Names of the state components (q, q', act)."""
        from leglab.jumpers.longjump import MUSCLES
        joints = self.joint_names()
        acts = [f"{kind} {m}" for m in MUSCLES for kind in ("gamma", "l_CE")] + ["ball anchor"]
        return [f"q {j}" for j in joints] + [f"v {j}" for j in joints] + acts

    def state_name(self, idx: int) -> str:
        """Readable name of a state index (or of a CE-range code) reported by a diverged jump."""
        from leglab.jumpers.longjump import MUSCLES
        if idx <= _CE_RANGE:
            i = _CE_RANGE - idx
            return f"CE length of {MUSCLES[i]} out of range (valid 0 < l_CE < {self.P[i, mus.P_HATZE_K]} l_opt)"
        names = self.joint_names()
        nv = self.nv
        if idx < nv:
            return f"qpos of joint {names[idx]} is not finite"
        if idx < 2 * nv:
            return f"qvel of joint {names[idx - nv]} is not finite"
        a = idx - 2 * nv
        if a == 2 * NMUS:
            return "friction anchor of the ball is not finite"
        return f"{'gamma' if a % 2 == 0 else 'l_CE'} of {MUSCLES[a // 2]} is not finite"

    def distances(self, onset_rows: np.ndarray, nthread: int = 1) -> np.ndarray:
        """Distances of many jumps, the compiled loop on ``nthread`` threads in parallel (no GIL).

        Args:
            onset_rows: (n, 6) onsets (s; order SOL, GAS, VAS, RF, GLM, HAM; negative = N_PREACT).
            nthread: threads.

        Returns:
            (n,) distances (m); NaN for an infeasible preactivation, a diverged jump or no take-off.
        """
        x0s, _ = self.initial_states(onset_rows)
        rows = np.ascontiguousarray(onset_rows, float).reshape(-1, NMUS)
        out = np.empty(rows.shape[0])
        args = self._args()
        if nthread <= 1 or rows.shape[0] < 2:
            _batch(x0s, rows, self.timestep, self.n_max, *args, out)
            return out
        parts = np.array_split(np.arange(rows.shape[0]), min(nthread, rows.shape[0]))

        def work(ix):
            o = np.empty(ix.size)
            _batch(np.ascontiguousarray(x0s[ix]), np.ascontiguousarray(rows[ix]), self.timestep, self.n_max, *args, o)
            return ix, o
        with ThreadPoolExecutor(len(parts)) as ex:
            for ix, o in ex.map(work, parts):
                out[ix] = o
        return out


def twin(setup: LongJumpSetup | None = None, timestep: float | None = None, **setup_fields: object) -> PlanarTwin:
    """The planar twin of a long jumper.

    Args:
        setup: the long jumper's setup; None for the default one.
        timestep: RK4 step (s); None for the default.
        **setup_fields: fields of the setup to replace.

    Returns:
        A :class:`PlanarTwin`.
    """
    from leglab.jumpers import longjump as lj
    base = setup if setup is not None else lj.LongJumpSetup(dict(params.THESIS_OPTIMUM_ONSETS))
    return PlanarTwin(replace(base, **setup_fields) if setup_fields else base, timestep)


def simulate(onsets: Mapping[str, float] | None = None, *, wobbling: bool = False, timestep: float | None = None,
             **setup_fields: object) -> PlanarResult:
    """One jump of the planar twin.

    Args:
        onsets: muscle -> onset (s; negative = N_PREACT); None for the stored optimum of the chosen model.
        wobbling: the soft-tissue model.
        timestep: RK4 step (s); None for the long jumper's default.
        **setup_fields: further fields of :class:`~leglab.jumpers.longjump.LongJumpSetup`.

    Returns:
        A :class:`PlanarResult`.
    """
    from leglab.jumpers import longjump as lj
    onsets = lj.stored_optimum(wobbling) if onsets is None else onsets
    return twin(None, timestep, onsets=onsets, wobbling=wobbling, **setup_fields).simulate(onsets)
