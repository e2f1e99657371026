"""The planar twin's multibody dynamics, written without MuJoCo (Kane's form of the Lagrange equations).

Generalised coordinates q = (x_ball, y_ball, phi_1, theta_ankle, theta_knee, theta_hip, soft-mass slides):
M(q) q'' = sum_b J_b^T (m_b g - m_b J_b' q') + Q, with J_b the Jacobian of body b's COM (and its angular
velocity), the segments of :data:`leglab.physics.params.ONE_LEG_SEGMENTS` (VSB §2) and the soft masses of
:func:`leglab.physics.longjumper.wobbling_masses` (thesis ch. II Eqs. 6, 9) on two slides along their segment's axes.
Also the whole-body COM and the Cholesky solve of M.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

_jit = njit(cache=True, nogil=True)
NB = 4          # rigid segments: foot, shank, thigh, HATL
#: columns of :func:`dynamics`' work rows: segment origin (x, y), cos / sin of its absolute angle, its rate, the
#: origin's acceleration J' q' (x, y); then the segment's (later the subtree's) mass, first moments S, second moment
#: Q, inertia I, force F (x, y) and moment T of the inertial and gravity forces
(W_OX, W_OY, W_COS, W_SIN, W_RATE, W_AX, W_AY, W_M, W_SX, W_SY, W_Q, W_I, W_FX, W_FY, W_T) = range(15)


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
def dynamics(q, v, seg, soft, g, M, f, wd):
    """M(q) and the bias f of :func:`mass_matrix_and_bias`, from subtree sums instead of Jacobians (the fast
    form used in the jump loop; the two agree to rounding, tested).

    With D_i the bodies distal of joint i (origin o_i), m, S = sum m p, Q = sum m |p|^2, I, F = sum F_b and
    T = sum p x F_b over D_i (F_b = -m_b (J_b' q' + g)): M_xx = M_yy = m_0, M_x,i = -(S_i,y - m_i o_i,y),
    M_y,i = S_i,x - m_i o_i,x, M_ij = Q_j - (o_i + o_j) . S_j + m_j o_i . o_j + I_j (i <= j),
    f_i = T_i - o_i x F_i; a soft mass adds its slide rows m_s e . J_b.
    ``wd``: work array (NB + nsoft, 16), columns :data:`W_OX` ... :data:`W_T` (segment origin, cos/sin of its
    angle, its rate, origin acceleration; then the sums over the segment: m, S, Q, I, F, T).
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
        wd[k, W_OX], wd[k, W_OY], wd[k, W_COS], wd[k, W_SIN], wd[k, W_RATE], wd[k, W_AX], wd[k, W_AY] = ox, oy, c, s, w, cx, cy
        r = seg[k, 1]
        m = seg[k, 2]
        px, py = ox + r * c, oy + r * s
        fx = -m * (cx - r * w * w * c)
        fy = -m * (cy - r * w * w * s + g)
        # per-segment sums (its soft masses are added below): m, Sx, Sy, Q, I, Fx, Fy, T
        wd[k, W_M], wd[k, W_SX], wd[k, W_SY] = m, m * px, m * py
        wd[k, W_Q], wd[k, W_I] = m * (px * px + py * py), seg[k, 3]
        wd[k, W_FX], wd[k, W_FY], wd[k, W_T] = fx, fy, px * fy - py * fx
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
        c, s, wk_ = wd[k, W_COS], wd[k, W_SIN], wd[k, W_RATE]
        px = wd[k, W_OX] + r * c - sz * s
        py = wd[k, W_OY] + r * s + sz * c
        ax = wd[k, W_AX] - r * wk_ * wk_ * c - 2.0 * vx * wk_ * s - 2.0 * vz * wk_ * c + sz * wk_ * wk_ * s
        ay = wd[k, W_AY] - r * wk_ * wk_ * s + 2.0 * vx * wk_ * c - 2.0 * vz * wk_ * s - sz * wk_ * wk_ * c
        fx, fy = -m * ax, -m * (ay + g)
        wd[k, W_M] += m
        wd[k, W_SX] += m * px
        wd[k, W_SY] += m * py
        wd[k, W_Q] += m * (px * px + py * py)
        wd[k, W_I] += soft[si, 3]
        wd[k, W_FX] += fx
        wd[k, W_FY] += fy
        wd[k, W_T] += px * fy - py * fx
        # slide rows: along (c, s) and normal (-s, c) to the segment
        M[iq, iq] = m
        M[iq + 1, iq + 1] = m
        M[iq, 0], M[iq, 1], M[iq + 1, 0], M[iq + 1, 1] = m * c, m * s, -m * s, m * c
        f[iq] = c * fx + s * fy
        f[iq + 1] = -s * fx + c * fy
        for i in range(k + 1):
            dx, dy = px - wd[i, W_OX], py - wd[i, W_OY]
            M[iq, 2 + i] = M[2 + i, iq] = m * (dx * s - dy * c)
            M[iq + 1, 2 + i] = M[2 + i, iq + 1] = m * (dx * c + dy * s)
        M[0, iq], M[1, iq], M[0, iq + 1], M[1, iq + 1] = M[iq, 0], M[iq, 1], M[iq + 1, 0], M[iq + 1, 1]
    # suffix sums over the chain: row k then holds the sums over D_k
    for k in range(NB - 2, -1, -1):
        for col in range(W_M, W_T + 1):
            wd[k, col] += wd[k + 1, col]
    M[0, 0] = M[1, 1] = wd[0, W_M]
    f[0], f[1] = wd[0, W_FX], wd[0, W_FY]
    for i in range(NB):
        oix, oiy = wd[i, W_OX], wd[i, W_OY]
        M[0, 2 + i] = M[2 + i, 0] = -(wd[i, W_SY] - wd[i, W_M] * oiy)
        M[1, 2 + i] = M[2 + i, 1] = wd[i, W_SX] - wd[i, W_M] * oix
        f[2 + i] = wd[i, W_T] - (oix * wd[i, W_FY] - oiy * wd[i, W_FX])
        for j in range(i, NB):
            ojx, ojy = wd[j, W_OX], wd[j, W_OY]
            M[2 + i, 2 + j] = M[2 + j, 2 + i] = (wd[j, W_Q] - (oix + ojx) * wd[j, W_SX] - (oiy + ojy) * wd[j, W_SY]
                                                 + wd[j, W_M] * (oix * ojx + oiy * ojy) + wd[j, W_I])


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
def cholesky_factor(M, L):
    """The Cholesky factor of symmetric positive definite M into L's lower triangle, its diagonal as 1 / L_ii."""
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


@_jit
def cholesky_substitute(L, b, x):
    """x = M^-1 b from the factor L of :func:`cholesky_factor`."""
    n = L.shape[0]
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
def cholesky_solve(M, b, x, L):
    """x = M^-1 b for symmetric positive definite M (L: work array; it keeps the factor, its diagonal 1 / L_ii)."""
    cholesky_factor(M, L)
    cholesky_substitute(L, b, x)
