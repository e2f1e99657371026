"""Joint limits of the planar twin: MuJoCo's soft constraint model (solref, solimp, the reference acceleration and
regularisation of MuJoCo's documented constraint model), solved exactly on the violated rows (active set)."""
from __future__ import annotations

import numpy as np
from numba import njit

from leglab.twins.planar.kinematics import cholesky_substitute

_jit = njit(cache=True, nogil=True)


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


#: active-set iterations before the limit solve gives up (4 rows have 16 active sets: every one visited)
MAX_ACTIVE_SET_ITERATIONS = 16


@_jit
def workspace(nv):
    """Work arrays of :func:`limit_forces` (allocated once per jump): rows, signs, a_ref, R, the rows of M^-1,
    the unconstrained qacc, the active set, the forces, a unit vector and the active rows' indices."""
    return (np.empty(4, np.int64), np.empty(4), np.empty(4), np.empty(4), np.empty((4, nv)), np.empty(nv),
            np.zeros(4, np.bool_), np.zeros(4), np.empty(nv), np.empty(4, np.int64))


@_jit
def _violated_rows(q, v, lim, limprm, invw, rows, sgn, aref, R):
    """The violated hinge limits as constraint rows (dof, sign, a_ref, R); returns their number."""
    tau, zeta = limprm[0], limprm[1]
    solimp = limprm[2:7]
    dmax = solimp[1]
    kk = 1.0 / (dmax * dmax * tau * tau * zeta * zeta)
    bb = 2.0 / (dmax * tau)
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
    return n


@_jit
def _inverse_columns(L, rows, n, Minv, e):
    """Rows of M^-1 (its columns: M is symmetric) for the ``n`` constrained dofs, from M's Cholesky factor L."""
    for i in range(n):
        e[:] = 0.0
        e[rows[i]] = 1.0
        cholesky_substitute(L, e, Minv[i])


@_jit
def _active_forces(active, aref, sgn, a0, rows, Minv, R, f, n, idx):
    """f on the active rows from (A + R) f = a_ref - J a0 (A = J M^-1 J^T), 0 on the others."""
    na = 0
    for i in range(n):
        f[i] = 0.0
        if active[i]:
            idx[na] = i
            na += 1
    if na == 0:
        return
    if na == 1:  # the usual case, one limit: LAPACK's 1 x 1 solve is this division (tested bit for bit)
        ia = idx[0]
        f[ia] = (aref[ia] - sgn[ia] * a0[rows[ia]]) / (sgn[ia] * sgn[ia] * Minv[ia, rows[ia]] + R[ia])
        return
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


@_jit
def _accelerations(a0, Minv, sgn, f, n, qacc):
    """qacc = a0 + M^-1 J^T f."""
    for k in range(qacc.shape[0]):
        qacc[k] = a0[k]
        for i in range(n):
            qacc[k] += Minv[i, k] * sgn[i] * f[i]


@_jit
def _update_active(active, sgn, qacc, rows, aref, f, n):
    """Rows join where they would be violated, leave where they pull; True if the set changed."""
    changed = False
    for i in range(n):
        now = sgn[i] * qacc[rows[i]] - aref[i] < 0.0 if not active[i] else f[i] > 0.0
        if now != active[i]:
            active[i] = now
            changed = True
    return changed


@_jit
def limit_forces(q, v, qacc, lim, limprm, invw, L, qfrc, lw):
    """Joint-limit forces of MuJoCo's soft constraint model on the four hinges; updates ``qacc`` in place.

    Per violated limit (distance r < 0, Jacobian +-e_j): reference acceleration a_ref = -b J v - k d(r) r with
    b = 2 / (d_max tau), k = 1 / (d_max^2 tau^2 zeta^2), regulariser R = (1 - d) / d * invweight0; the forces
    minimise the Gauss cost with the constraint cost 1/(2R) (J a - a_ref)^2 on the rows that push (exact
    active-set solution of MuJoCo's convex problem).  ``L``: the Cholesky factor of M
    (:func:`~leglab.twins.planar.kinematics.cholesky_factor`); ``lw``: :func:`workspace`.

    Returns:
        The number of constraint rows; its negative when the active set still changed after
        :data:`MAX_ACTIVE_SET_ITERATIONS` iterations (the last iterate is applied; the twin counts and reports it).
    """
    rows, sgn, aref, R, Minv, a0, active, f, e, idx = lw
    n = _violated_rows(q, v, lim, limprm, invw, rows, sgn, aref, R)
    if n == 0:
        return 0
    _inverse_columns(L, rows, n, Minv, e)
    a0[:] = qacc
    for i in range(n):
        active[i] = sgn[i] * a0[rows[i]] - aref[i] < 0.0
        f[i] = 0.0
    settled = False
    for _ in range(MAX_ACTIVE_SET_ITERATIONS):
        _active_forces(active, aref, sgn, a0, rows, Minv, R, f, n, idx)
        _accelerations(a0, Minv, sgn, f, n, qacc)
        if not _update_active(active, sgn, qacc, rows, aref, f, n):
            settled = True
            break
    for i in range(n):
        qfrc[rows[i]] += sgn[i] * f[i]
    return n if settled else -n
