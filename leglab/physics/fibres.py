"""The onset-dependent part of the long jumper's touch-down state, compiled: each MTC's (gamma, l_CE).

The one implementation of the touch-down fibre state, in numba, so a reset costs microseconds instead of a Python
root search per muscle; used by the MuJoCo runs (:func:`leglab.jumpers.longjump.initial_muscle_state`, the reset of
:class:`~leglab.jumpers.longjump.LongJumpRun`) and by the planar twin.  The root finder is Brent's method as SciPy's
``brentq`` performs it (same iterates, default ``rtol`` 4 eps).

Physics (thesis ch. V, VSB §5-§6): a preactivated MTC (onset < 0) carries F_SE = N F_MAX at touch-down,
which fixes the SE and so the CE length; the active state q solves F_SE - F_PE = F_MAX f_V(v_CE, q, l_CE)
(``steady`` fibres: v_CE = v_MTC) or = F_MAX q f_L (``isometric``), and gamma follows from q (VSB §6).
A muscle that is not preactivated has gamma = 0 (q = q0) and its l_CE balances the same equation.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from leglab.physics import muscle as mus
from leglab.util.errors import InfeasibleTouchdown

#: status codes of :func:`fibre_state`
OK, SHORT_MTC, SHORT_CE, Q_LOW, Q_HIGH, NO_ROOT = 0, 1, 2, 3, 4, 5
_RTOL = 4.0 * np.finfo(float).eps  # scipy.optimize.brentq's default rtol
_jit = njit(cache=True, nogil=True)


@_jit
def _residual(kind, x, p, l_mtc, v_rel, l_rel, need):
    """kind 0: excess CE force at active state x (preactivated, steady fibres);
    kind 1: SE - PE - CE force at CE length x (not preactivated, steady); kind 2: the same, isometric."""
    if kind == 0:
        return mus.k_ce_force(p, v_rel, x, l_rel) - need
    q0 = p[mus.P_Q0]
    fse, fpe = mus.mtc_forces(p, l_mtc, x)
    if kind == 2:
        return fse - fpe - q0 * p[mus.P_FMAX] * mus.k_force_length(x / p[mus.P_LOPT], p[mus.P_WIDTH])
    return fse - fpe - p[mus.P_FMAX] * max(0.0, mus.k_ce_force(p, v_rel, q0, x / p[mus.P_LOPT]))


@_jit
def _brent_step(xpre, xcur, xblk, fpre, fcur, fblk, spre, scur, delta, sbis):
    """(spre, scur): Brent's next step -- inverse quadratic / secant interpolation where it is safe, else
    bisection (SciPy's brentq, step for step)."""
    if abs(spre) > delta and abs(fcur) < abs(fpre):
        if xpre == xblk:
            stry = -fcur * (xcur - xpre) / (fcur - fpre)
        else:
            dpre = (fpre - fcur) / (xpre - xcur)
            dblk = (fblk - fcur) / (xblk - xcur)
            stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
        if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
            return scur, stry
    return sbis, sbis


@_jit
def _brentq(kind, xa, xb, xtol, p, l_mtc, v_rel, l_rel, need):
    """Root of :func:`_residual` in [xa, xb]: SciPy's brentq, step for step (maxiter 100); NaN without a sign change."""
    xpre, xcur = xa, xb
    xblk, fblk, spre, scur = 0.0, 0.0, 0.0, 0.0
    fpre = _residual(kind, xpre, p, l_mtc, v_rel, l_rel, need)
    fcur = _residual(kind, xcur, p, l_mtc, v_rel, l_rel, need)
    if fpre == 0.0 or fcur == 0.0:
        return xpre if fpre == 0.0 else xcur
    if (fpre < 0.0) == (fcur < 0.0):
        return math.nan
    for _ in range(100):
        if fpre != 0.0 and fcur != 0.0 and (fpre < 0.0) != (fcur < 0.0):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + _RTOL * abs(xcur)) / 2.0
        sbis = (xblk - xcur) / 2.0
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur
        spre, scur = _brent_step(xpre, xcur, xblk, fpre, fcur, fblk, spre, scur, delta, sbis)
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0.0 else -delta)
        fcur = _residual(kind, xcur, p, l_mtc, v_rel, l_rel, need)
    return xcur


@_jit
def fibre_state(p, l_mtc, v_mtc, onset, steady):
    """(status, gamma, l_CE m, q) of one MTC at touch-down; status :data:`OK` or why no state exists.

    ``p``: the MTC's parameter vector (:func:`leglab.physics.muscle.parameter_vector`); ``l_mtc`` (m), ``v_mtc``
    (m/s): its length and lengthening velocity at touch-down; ``onset`` < 0: preactivation N = -onset;
    ``steady``: v_CE = v_MTC (else isometric fibres).  On failure the returned gamma and q are NaN and
    l_CE (or q) holds the value that failed, for the error message.
    """
    f_max, l_opt, l_se0 = p[mus.P_FMAX], p[mus.P_LOPT], p[mus.P_LSE0]
    q0 = p[mus.P_Q0]
    v_rel = v_mtc / l_opt if steady else 0.0
    if l_mtc - l_se0 <= 0.05 * l_opt:
        return SHORT_MTC, math.nan, l_mtc, math.nan
    if onset < 0.0:
        force = -onset * f_max
        l_ce = l_mtc - l_se0 * (1.0 + p[mus.P_SE_STRAIN] * math.sqrt(force / f_max))
        l_rel = l_ce / l_opt
        if l_rel <= 0.05:
            return SHORT_CE, math.nan, l_ce, math.nan
        f_pe = mus.k_pe_force(l_rel, l_opt, f_max, p[mus.P_WIDTH], p[mus.P_PE_SLACK], p[mus.P_PE_STRESS])
        if steady:
            need = (force - f_pe) / f_max
            hi_q = 1.0 - 1e-12
            lo = _residual(0, q0, p, l_mtc, v_rel, l_rel, need)
            hi = _residual(0, hi_q, p, l_mtc, v_rel, l_rel, need)
            if hi < 0.0:
                return Q_HIGH, math.nan, l_ce, hi + need
            if lo > 0.0:
                return Q_LOW, math.nan, l_ce, lo + need
            q = _brentq(0, q0, hi_q, 1e-14, p, l_mtc, v_rel, l_rel, need)
        else:
            q = (force - f_pe) / (f_max * mus.k_force_length(l_rel, p[mus.P_WIDTH]))
        if not q0 <= q < 1.0:
            return (Q_HIGH if q >= 1.0 else Q_LOW), math.nan, l_ce, q
        gamma = mus.k_gamma_from_active_state(q, l_rel, p[mus.P_RHO0C], p[mus.P_NU], q0, p[mus.P_HATZE_K])
        return OK, gamma, l_ce, q
    l_ce = _brentq(1 if steady else 2, 1e-3 * l_opt, l_mtc - l_se0 + 1e-9, 1e-13, p, l_mtc, v_rel, 0.0, 0.0)
    if math.isnan(l_ce):
        return NO_ROOT, math.nan, l_ce, math.nan
    return OK, 0.0, l_ce, q0


@_jit
def fibre_states(P, l_mtc, v_mtc, onsets, steady, out):
    """:func:`fibre_state` of every MTC (rows of ``P``) into ``out`` (n, 4); returns the first failing row or -1."""
    for i in range(P.shape[0]):
        s, g, l, q = fibre_state(P[i], l_mtc[i], v_mtc[i], onsets[i], steady)
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = s, g, l, q
        if s != OK:
            return i
    return -1


def touchdown_fibres(P: np.ndarray, l_mtc: np.ndarray, v_mtc: np.ndarray, onsets: np.ndarray, steady: bool,
                     names, out: np.ndarray | None = None) -> np.ndarray:
    """The touch-down fibre state of every MTC, or an :class:`~leglab.util.errors.InfeasibleTouchdown` that names
    the first infeasible one.

    Args:
        P: (n, k) parameter vectors (:func:`leglab.physics.muscle.parameter_vector`).
        l_mtc, v_mtc: (n,) MTC lengths (m) and lengthening velocities (m/s) at touch-down.
        onsets: (n,) onsets (s; negative = N_PREACT).
        steady: steady fibres (v_CE = v_MTC) instead of isometric.
        names: the MTCs' names (for the message).
        out: (n, 4) array to fill (default a new one).

    Returns:
        ``out``: rows (status, gamma, l_CE m, q).

    Raises:
        InfeasibleTouchdown: the MTC, its onset and why no state exists (:func:`error_message`).
    """
    out = np.empty((P.shape[0], 4)) if out is None else out
    bad = fibre_states(P, l_mtc, v_mtc, onsets, steady, out)
    if bad >= 0:
        raise InfeasibleTouchdown(error_message(names[bad], float(onsets[bad]), out[bad], P[bad], float(v_mtc[bad]),
                                                steady), muscle=names[bad])
    return out


def error_message(name: str, onset: float, row, p, v_mtc: float, steady: bool) -> str:
    """The message for a failed :func:`fibre_state` ``row`` (status, gamma, l_CE, q) of MTC ``name``."""
    status, _, l_ce, q = row
    l_opt = p[mus.P_LOPT]
    fibres = "steady" if steady else "isometric"
    if status == SHORT_MTC:
        return (f"touch-down posture leaves {name} an MTC length of {l_ce:.4f} m, no longer than its tendon slack "
                f"length {p[mus.P_LSE0]} m; no CE length exists")
    if status == SHORT_CE:
        return (f"onsets[{name!r}] = {onset!r}: touch-down posture and preactivation of {name} = {-onset:.3f} F_MAX "
                f"leave a CE length of {l_ce / l_opt:.3f} l_opt; feasible is l_CE > 0.05 l_opt")
    if status in (Q_LOW, Q_HIGH):
        what = (f"> 1 (q = 1 gives {q:.3f} F_MAX)" if status == Q_HIGH else f"< q0 (q0 gives {q:.3f} F_MAX)") \
            if steady else f"{q:.3f}"
        return (f"onsets[{name!r}] = {onset!r}: touch-down posture and preactivation of {name} = {-onset:.3f} F_MAX "
                f"needs active state {what} at l_CE = {l_ce / l_opt:.3f} l_opt, v_CE = "
                f"{(v_mtc / l_opt if steady else 0.0):.2f} l_opt/s ({fibres} fibres); feasible is "
                f"{p[mus.P_Q0]} <= q < 1")
    return f"no CE length of {name} balances its MTC force at touch-down ({fibres} fibres)"
