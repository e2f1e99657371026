"""The planar twin over a population: many jumps stepped together, the jump as the inner (lane) dimension.

A structure of arrays: every state and work array has the lane last, ``x[k, lane]``, so the stage arithmetic of RK4,
the equations of motion (:func:`dynamics`, the subtree sums of :func:`leglab.twins.planar.kinematics.dynamics`)
and the Cholesky solve run as loops over contiguous lanes that the compiler can turn into SIMD.  The muscles
(:func:`leglab.physics.muscle.mtc_derivatives`), the contact laws
(:func:`~leglab.twins.planar.integration.foot_contact`), the joint-limit solve
(:func:`~leglab.twins.planar.limits.limit_forces`) and the take-off rule
(:func:`~leglab.twins.planar.integration.sample`) are the scalar kernels the one-jump loop runs, called per lane.
Each lane keeps the one-jump loop's order of operations, so a jump gives the same bits as
:func:`~leglab.twins.planar.integration.batch` (tested).

A lane that ends its jump takes the next jump of the population; when none is left the last running lane moves
into its place, so the running lanes stay contiguous.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from leglab.physics import contact
from leglab.physics import muscle as mus
from leglab.twins.planar import limits
from leglab.twins.planar.integration import (
    INFEASIBLE,
    INFO_SIZE,
    INFO_T,
    NACT,
    NMUS,
    RUNNING,
    TOOK_OFF,
    distance,
    foot_contact,
    mtc_length,
    sample,
)
from leglab.twins.planar.kinematics import (
    NB,
    W_AX,
    W_AY,
    W_COS,
    W_FX,
    W_FY,
    W_I,
    W_M,
    W_OX,
    W_OY,
    W_Q,
    W_RATE,
    W_SIN,
    W_SX,
    W_SY,
    W_T,
)
from leglab.twins.planar.limits import limit_forces

_jit = njit(cache=True, nogil=True)
#: most lanes of one population call on one thread (measured on 2026-12-20: 16 and 32 lanes 1.5-1.7 x one jump at
#: a time, 1 lane 0.6 x)
LANES = 32


@_jit
def _segments(q, v, seg, g, wd, tmp, n):
    """Each segment's row of ``wd`` (origin, angle cos / sin, rate, origin acceleration; its m, S, Q, I, F, T)."""
    ox, oy, phi, w, cx, cy = tmp[0], tmp[1], tmp[2], tmp[3], tmp[4], tmp[5]
    for la in range(n):
        ox[la], oy[la] = q[0, la], q[1, la]
        phi[la] = w[la] = cx[la] = cy[la] = 0.0
    for k in range(NB):
        length, r, m, inertia = seg[k, 0], seg[k, 1], seg[k, 2], seg[k, 3]
        for la in range(n):
            ph = phi[la] + q[2 + k, la]
            ww = w[la] + v[2 + k, la]
            phi[la], w[la] = ph, ww
            c, s = math.cos(ph), math.sin(ph)
            o_x, o_y, c_x, c_y = ox[la], oy[la], cx[la], cy[la]
            wd[k, W_OX, la], wd[k, W_OY, la], wd[k, W_COS, la], wd[k, W_SIN, la] = o_x, o_y, c, s
            wd[k, W_RATE, la], wd[k, W_AX, la], wd[k, W_AY, la] = ww, c_x, c_y
            px, py = o_x + r * c, o_y + r * s
            fx = -m * (c_x - r * ww * ww * c)
            fy = -m * (c_y - r * ww * ww * s + g)
            wd[k, W_M, la], wd[k, W_SX, la], wd[k, W_SY, la] = m, m * px, m * py
            wd[k, W_Q, la], wd[k, W_I, la] = m * (px * px + py * py), inertia
            wd[k, W_FX, la], wd[k, W_FY, la], wd[k, W_T, la] = fx, fy, px * fy - py * fx
            ox[la] = o_x + length * c
            oy[la] = o_y + length * s
            cx[la] = c_x - length * ww * ww * c
            cy[la] = c_y - length * ww * ww * s


@_jit
def _zero(M, f, n):
    for i in range(M.shape[0]):
        for j in range(M.shape[0]):
            for la in range(n):
                M[i, j, la] = 0.0
        for la in range(n):
            f[i, la] = 0.0


@_jit
def _soft_mass(si, q, v, soft, g, M, f, wd, n):
    """Soft mass si: its slide rows of M and f, and its m, S, Q, I, F, T added to its segment's row of ``wd``."""
    k = int(soft[si, 0])
    iq = NB + 2 + 2 * si
    r0, m, inertia = soft[si, 1], soft[si, 2], soft[si, 3]
    for la in range(n):
        sx, sz, vx, vz = q[iq, la], q[iq + 1, la], v[iq, la], v[iq + 1, la]
        r = r0 + sx
        c, s, wk_ = wd[k, W_COS, la], wd[k, W_SIN, la], wd[k, W_RATE, la]
        px = wd[k, W_OX, la] + r * c - sz * s
        py = wd[k, W_OY, la] + r * s + sz * c
        ax = wd[k, W_AX, la] - r * wk_ * wk_ * c - 2.0 * vx * wk_ * s - 2.0 * vz * wk_ * c + sz * wk_ * wk_ * s
        ay = wd[k, W_AY, la] - r * wk_ * wk_ * s + 2.0 * vx * wk_ * c - 2.0 * vz * wk_ * s - sz * wk_ * wk_ * c
        fx, fy = -m * ax, -m * (ay + g)
        wd[k, W_M, la] += m
        wd[k, W_SX, la] += m * px
        wd[k, W_SY, la] += m * py
        wd[k, W_Q, la] += m * (px * px + py * py)
        wd[k, W_I, la] += inertia
        wd[k, W_FX, la] += fx
        wd[k, W_FY, la] += fy
        wd[k, W_T, la] += px * fy - py * fx
        M[iq, iq, la] = m
        M[iq + 1, iq + 1, la] = m
        M[iq, 0, la], M[iq, 1, la], M[iq + 1, 0, la], M[iq + 1, 1, la] = m * c, m * s, -m * s, m * c
        f[iq, la] = c * fx + s * fy
        f[iq + 1, la] = -s * fx + c * fy
        for i in range(k + 1):
            dx, dy = px - wd[i, W_OX, la], py - wd[i, W_OY, la]
            M[iq, 2 + i, la] = M[2 + i, iq, la] = m * (dx * s - dy * c)
            M[iq + 1, 2 + i, la] = M[2 + i, iq + 1, la] = m * (dx * c + dy * s)
        M[0, iq, la], M[1, iq, la] = M[iq, 0, la], M[iq, 1, la]
        M[0, iq + 1, la], M[1, iq + 1, la] = M[iq + 1, 0, la], M[iq + 1, 1, la]


@_jit
def _chain_rows(M, f, wd, n):
    """The suffix sums over the chain, then the rows of M and f of the ball and the four hinges."""
    for k in range(NB - 2, -1, -1):
        for col in range(W_M, W_T + 1):
            for la in range(n):
                wd[k, col, la] += wd[k + 1, col, la]
    for la in range(n):
        M[0, 0, la] = M[1, 1, la] = wd[0, W_M, la]
        f[0, la], f[1, la] = wd[0, W_FX, la], wd[0, W_FY, la]
    for i in range(NB):
        for la in range(n):
            oix, oiy = wd[i, W_OX, la], wd[i, W_OY, la]
            M[0, 2 + i, la] = M[2 + i, 0, la] = -(wd[i, W_SY, la] - wd[i, W_M, la] * oiy)
            M[1, 2 + i, la] = M[2 + i, 1, la] = wd[i, W_SX, la] - wd[i, W_M, la] * oix
            f[2 + i, la] = wd[i, W_T, la] - (oix * wd[i, W_FY, la] - oiy * wd[i, W_FX, la])
        for j in range(i, NB):
            for la in range(n):
                oix, oiy = wd[i, W_OX, la], wd[i, W_OY, la]
                ojx, ojy = wd[j, W_OX, la], wd[j, W_OY, la]
                M[2 + i, 2 + j, la] = M[2 + j, 2 + i, la] = (
                    wd[j, W_Q, la] - (oix + ojx) * wd[j, W_SX, la] - (oiy + ojy) * wd[j, W_SY, la]
                    + wd[j, W_M, la] * (oix * ojx + oiy * ojy) + wd[j, W_I, la])


@_jit
def dynamics(q, v, seg, soft, g, M, f, wd, tmp, n):
    """M(q) and the bias f of :func:`leglab.twins.planar.kinematics.dynamics` for lanes [0, n): q, v (nv, lanes),
    M (nv, nv, lanes), f (nv, lanes), wd (NB + nsoft, 16, lanes), tmp (6, lanes) work; the same operations per lane."""
    _segments(q, v, seg, g, wd, tmp, n)
    _zero(M, f, n)
    for si in range(soft.shape[0]):
        _soft_mass(si, q, v, soft, g, M, f, wd, n)
    _chain_rows(M, f, wd, n)


@_jit
def _dot_down(s, A, i, B, j, m, n):
    """s -= sum_{k < m} A[i, k] B[j, k] per lane, k ascending."""
    for k in range(m):
        for la in range(n):
            s[la] -= A[i, k, la] * B[j, k, la]


@_jit
def _factor(M, L, s, n):
    """The Cholesky factor of each lane's M (:func:`leglab.twins.planar.kinematics.cholesky_factor`)."""
    for i in range(M.shape[0]):
        for j in range(i):
            for la in range(n):
                s[la] = M[i, j, la]
            _dot_down(s, L, i, L, j, j, n)
            for la in range(n):
                L[i, j, la] = s[la] * L[j, j, la]
        for la in range(n):
            s[la] = M[i, i, la]
        _dot_down(s, L, i, L, i, i, n)
        for la in range(n):
            L[i, i, la] = 1.0 / math.sqrt(s[la])


@_jit
def _forward(L, b, x, s, n):
    """Forward substitution L y = b per lane (y into x)."""
    for i in range(L.shape[0]):
        for la in range(n):
            s[la] = b[i, la]
        for k in range(i):
            for la in range(n):
                s[la] -= L[i, k, la] * x[k, la]
        for la in range(n):
            x[i, la] = s[la] * L[i, i, la]


@_jit
def _backward(L, x, s, n):
    """Back substitution L^T x = y per lane, in place."""
    nv = L.shape[0]
    for i in range(nv - 1, -1, -1):
        for la in range(n):
            s[la] = x[i, la]
        for k in range(i + 1, nv):
            for la in range(n):
                s[la] -= L[k, i, la] * x[k, la]
        for la in range(n):
            x[i, la] = s[la] * L[i, i, la]


@_jit
def cholesky_solve(M, b, x, L, s, n):
    """x = M^-1 b per lane (:func:`leglab.twins.planar.kinematics.cholesky_solve`, the same operations per lane;
    L (nv, nv, lanes) keeps the factor, s (lanes,) is work)."""
    _factor(M, L, s, n)
    _forward(L, b, x, s, n)
    _backward(L, x, s, n)


@_jit
def _limits(q, v, L, qacc, f, lim, limprm, invw, lw, n):
    """The joint-limit solve of each lane with a violated limit (MuJoCo adds a constraint row only then), on the
    lane's own copies of q, v, qacc, qfrc and M's Cholesky factor L (``lw``: (4, nv), (nv, nv) and the solve's
    work)."""
    nv = q.shape[0]
    vec, mat, work = lw
    for la in range(n):
        hit = False
        for j in range(4):
            if q[2 + j, la] < lim[j, 0] or q[2 + j, la] > lim[j, 1]:
                hit = True
                break
        if not hit:
            continue
        for i in range(nv):
            vec[0, i], vec[1, i], vec[2, i], vec[3, i] = q[i, la], v[i, la], qacc[i, la], f[i, la]
            for j in range(i + 1):
                mat[i, j] = L[i, j, la]
        limit_forces(vec[0], vec[1], vec[2], lim, limprm, invw, mat, vec[3], work)
        for i in range(nv):
            qacc[i, la] = vec[2, i]


@_jit
def _rhs(xs, stim, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, wk, fs, n):
    """q'' and act' of every lane into F[fs] (rows nv.. of stage ``fs``), the right-hand side of
    :func:`leglab.twins.planar.integration._rhs` per lane."""
    M, f, L, wd, tmp, s, lw, F = wk
    nv = (xs.shape[0] - NACT) // 2
    q, v, act = xs[:nv], xs[nv:2 * nv], xs[2 * nv:]
    dynamics(q, v, seg, soft, g, M, f, wd, tmp, n)
    dact = F[fs, 2 * nv:]
    for i in range(NMUS):  # muscles: -F_SE times the exact moment arm a1 + 2 a2 theta on each joint (VSB §3)
        p = P[i]
        for la in range(n):
            l_mtc = mtc_length(i, P, A1, A2, q[2, la], q[3, la], q[4, la], q[5, la])
            dg, dl, fse = mus.mtc_derivatives(p, l_mtc, act[2 * i, la], act[2 * i + 1, la], stim[la, i])
            dact[2 * i, la], dact[2 * i + 1, la] = dg, dl
            for j in range(4):
                f[2 + j, la] -= fse * (A1[i, j] + 2.0 * A2[i, j] * q[2 + j, la])
    for la in range(n):
        fx, fy, rate, fh, x_h = foot_contact(q[0, la], q[1, la], q[2, la], v[0, la], v[1, la], v[2, la],
                                             act[2 * NMUS, la], ball, heel)
        dact[2 * NMUS, la] = rate
        f[0, la] += fx
        f[1, la] += fy + fh
        f[2, la] += x_h * fh
    for i in range(soft.shape[0]):
        c, d, nu = soft[i, 4], soft[i, 5], soft[i, 6]
        for a in range(2):
            k = NB + 2 + 2 * i + a
            for la in range(n):
                f[k, la] += contact.coupling_force(q[k, la], v[k, la], c, d, nu)
    qacc = F[fs, nv:2 * nv]
    cholesky_solve(M, f, qacc, L, s, n)
    _limits(q, v, L, qacc, f, lim, limprm, invw, lw, n)


@_jit
def _stage_state(x, xs, F, s, c, n):
    """Stage s's state: x (s = 0), else x + c F[s - 1]."""
    for k in range(x.shape[0]):
        if s == 0:
            for la in range(n):
                xs[k, la] = x[k, la]
        else:
            for la in range(n):
                xs[k, la] = x[k, la] + c * F[s - 1, k, la]


@_jit
def step(x, xs, stim, h, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, wk, n):
    """One RK4 step of lanes [0, n) of x (nx, lanes) in place: :func:`leglab.twins.planar.integration._step` per
    lane (the stage layout of MuJoCo's mj_RungeKutta)."""
    F = wk[7]
    nx = x.shape[0]
    nv = (nx - NACT) // 2
    aa = (0.0, 0.5, 0.5, 1.0)
    b0, b1, b2, b3 = 1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0
    for s in range(4):
        _stage_state(x, xs, F, s, aa[s] * h, n)
        for k in range(nv):
            for la in range(n):
                F[s, k, la] = xs[nv + k, la]
        _rhs(xs, stim, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, wk, s, n)
    for k in range(nx):
        for la in range(n):
            x[k, la] += h * (b0 * F[0, k, la] + b1 * F[1, k, la] + b2 * F[2, k, la] + b3 * F[3, k, la])


@_jit
def _workspace(nx, nsoft, lanes):
    nv = (nx - NACT) // 2
    return (np.empty((nv, nv, lanes)), np.empty((nv, lanes)), np.empty((nv, nv, lanes)),
            np.empty((NB + nsoft, 16, lanes)), np.empty((6, lanes)), np.empty(lanes),
            (np.empty((4, nv)), np.empty((nv, nv)), limits.workspace(nv)), np.empty((4, nx, lanes)))


@_jit
def _next_job(x0s, start):
    """The first feasible row at or after ``start`` (x0s.shape[0] if none)."""
    j = start
    while j < x0s.shape[0] and math.isnan(x0s[j, 0]):
        j += 1
    return j


@_jit
def _sample_lanes(x0s, onsets, dt, n_max, seg, soft, P, ball, heel, g, out, status, t_c, lanes_state, n, nxt):
    """Sample every running lane; a lane whose jump ends records it and takes the next jump, or, with none left,
    the last running lane moves into it.  Returns (running lanes, next row)."""
    x, stim, hist, fyh, info, smp, xl, k, job = lanes_state
    nj, nx = x0s.shape
    nv = (nx - NACT) // 2
    la = 0
    while la < n:
        for i in range(nx):
            xl[i] = x[i, la]
        j = job[la]
        st = sample(xl, k[la], dt, n_max, onsets[j], hist[la], fyh[la], stim[la], info[la], smp, seg, soft, P,
                    ball, heel, nv)
        if st == RUNNING:
            la += 1
            continue
        status[j] = st
        if st == TOOK_OFF:
            out[j], t_c[j] = distance(info[la], g), info[la, INFO_T]
        if nxt < nj:  # this lane takes the next jump (and samples it at once)
            x[:, la] = x0s[nxt]
            job[la], k[la] = nxt, 0
            nxt = _next_job(x0s, nxt + 1)
            continue
        n -= 1
        if la < n:  # the last running lane moves here (its sample of this step is still to come)
            x[:, la] = x[:, n]
            job[la], k[la] = job[n], k[n]
            hist[la] = hist[n]
            fyh[la] = fyh[n]
    return n, nxt


@_jit
def batch(x0s, onsets, dt, n_max, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, out, status, t_c, lanes):
    """:func:`leglab.twins.planar.integration.batch` with up to ``lanes`` jumps stepped together: each row's
    ``status``, contact time ``t_c`` (s) and distance ``out`` (m), the same values and bits."""
    nj, nx = x0s.shape
    state = (np.empty((nx, lanes)), np.empty((lanes, NMUS)), np.empty((lanes, 2, nx)), np.empty((lanes, 2)),
             np.empty((lanes, INFO_SIZE)), np.empty(8), np.empty(nx), np.zeros(lanes, np.int64),
             np.zeros(lanes, np.int64))
    x, stim, k, job = state[0], state[1], state[7], state[8]
    xs = np.empty((nx, lanes))
    wk = _workspace(nx, soft.shape[0], lanes)
    for b in range(nj):
        out[b] = t_c[b] = math.nan
        status[b] = INFEASIBLE if math.isnan(x0s[b, 0]) else TOOK_OFF
    nxt = _next_job(x0s, 0)
    n = 0
    while n < lanes and nxt < nj:
        x[:, n] = x0s[nxt]
        job[n], k[n] = nxt, 0
        nxt = _next_job(x0s, nxt + 1)
        n += 1
    while n > 0:
        n, nxt = _sample_lanes(x0s, onsets, dt, n_max, seg, soft, P, ball, heel, g, out, status, t_c, state, n, nxt)
        if n > 0:
            step(x, xs, stim, dt, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, wk, n)
            k[:n] += 1
