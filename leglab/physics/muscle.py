"""The Van Soest & Bobbert Hill-type muscle-tendon complex (MTC) law -- the one place it lives.

Elements (VSB §5): contractile element CE in parallel with a parallel elastic element PE, in series
with a series elastic element SE; Hatze activation (VSB §6).  Two published force-velocity versions:
``1993`` (VSB §5B, [JW17] odeMuscleJumper.m) and ``2003`` (VSB §5C, [KLH] lcereldotnew_v2).

Conventions: lengths in m, forces in N, relative CE length ``l_rel = l_CE / l_CE,opt``, relative CE
velocity ``v`` in l_CE,opt/s with *positive = lengthening*, relative CE force ``f = F_CE / F_MAX``.
``gamma`` is the relative free Ca2+ concentration gamma/c (VSB §6), so STIM and gamma share a scale.

Each law is a scalar kernel compiled with numba (``k_*``: the public seam for compiled code elsewhere -- the MuJoCo
callbacks, the fibre state, the twins) and is exposed to users as a broadcasting numpy ufunc of the same name without
the prefix.  The 1993/2003 force-velocity switch is written once, in :func:`fv_law`.  Thesis ch. IV's knee extensor
(Hill's curvature, eccentric enhancement, power-then-linear elastic elements) is :mod:`leglab.physics.knee_extensor`.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, vectorize

from leglab.physics.params import MuscleConstants

# ---- layout of the per-MTC parameter vector (MuJoCo ``actuator_user``, one row per MTC) ----------
P_FMAX, P_LOPT, P_LSE0, P_SE_STRAIN, P_WIDTH, P_AREL, P_BREL, P_FASYM, P_SLOPFAC, P_SLIN, \
    P_VFACTMIN, P_QCRIT, P_FV, P_PE_SLACK, P_PE_STRESS, P_HATZE_M, P_RHO0C, P_NU, P_HATZE_K, P_Q0, \
    P_LMTC0, P_A2_0, P_A2_1, P_A2_2 = range(24)
N_PARAMS = 24
N_QUADRATIC = 3  # quadratic length-angle terms per MTC, one per joint of its fixed tendon (VSB §3)

_jit = njit(cache=True, fastmath=False)


# ---- elastic elements and force-length (VSB §5A) ------------------------------------------------
@_jit
def k_force_length(l_rel, width):
    """Parabolic CE force-length relation, floored at 1e-5 (VSB §5A)."""
    x = (l_rel - 1.0) / width
    return max(1.0 - x * x, 1e-5)


@_jit
def k_se_force(l_se, f_max, l_se0, strain):
    """Quadratic SE: F = k (l_SE - l_SE,0)^2 above slack, k = F_MAX / (strain l_SE,0)^2 (VSB §5A)."""
    d = l_se - l_se0
    if d <= 0.0:
        return 0.0
    s = strain * l_se0
    return f_max * d * d / (s * s)


@_jit
def k_pe_force(l_rel, l_opt, f_max, width, slack, stress):
    """Quadratic PE above slack, F_PE = stress F_MAX at l_rel = 1 + width (VSB §5A)."""
    if l_rel <= slack:
        return 0.0
    span = (1.0 + width - slack) * l_opt
    d = (l_rel - slack) * l_opt
    return stress * f_max * d * d / (span * span)


# ---- Hatze activation (VSB §6) ------------------------------------------------------------------
@_jit
def k_rho(l_rel, rho0c, k):
    """Length dependence rho(l_rel) * c of Hatze's model with exponent i = 1 (VSB §6); NaN outside (0, k)."""
    if l_rel <= 0.0 or l_rel >= k:
        return math.nan
    return rho0c * (k - 1.0) / (k / l_rel - 1.0)


@_jit
def k_active_state(gamma, l_rel, rho0c, nu, q0, k):
    """Active state q = (q0 + (rho gamma)^nu) / (1 + (rho gamma)^nu) (VSB §6)."""
    if gamma < 0.0:
        return math.nan
    x = (k_rho(l_rel, rho0c, k) * gamma) ** nu
    return (q0 + x) / (1.0 + x)


@_jit
def k_gamma_from_active_state(q, l_rel, rho0c, nu, q0, k):
    """Inverse of the active state: gamma = [(q - q0) / (rho^nu (1 - q))]^(1/nu) (VSB §6, [JW17] equilibriumOpt.m)."""
    if q < q0 or q >= 1.0:
        return math.nan
    return ((q - q0) / (1.0 - q)) ** (1.0 / nu) / k_rho(l_rel, rho0c, k)


# ---- force-velocity, 2003 version (VSB §5C) -----------------------------------------------------
@_jit
def k_fv2003_coeffs(q, fl, l_rel, a_rel, b_rel, slopfac, vfactmin, q0, q_crit, width):
    a = a_rel if l_rel <= 1.0 else a_rel * fl
    if q < q_crit:
        r = (q - q_crit) / (q0 - q_crit)
        b = b_rel * (1.0 - (1.0 - vfactmin) * r * r)
    else:
        b = b_rel
    s_lin = vfactmin * b_rel / (slopfac * q0 * k_force_length(1.0 + 0.95 * width, width) * (1.0 + a_rel))
    return a, b, s_lin


@_jit
def k_ce_velocity_2003(f, q, l_rel, width, a_rel, b_rel, f_asym, slopfac, vfactmin, q0, q_crit):
    """CE velocity (l_opt/s) from relative CE force f, 2003 law (VSB §5C)."""
    fl = k_force_length(l_rel, width)
    a, b, s_lin = k_fv2003_coeffs(q, fl, l_rel, a_rel, b_rel, slopfac, vfactmin, q0, q_crit, width)
    f_iso = q * fl
    if f < 0.0:
        return -b / a
    if b / (q * (fl + a)) > s_lin:  # degenerate: straight lines through the isometric point
        if f <= f_iso:
            return s_lin * (f - f_iso)
        return s_lin / slopfac * (f - f_iso)
    if f <= f_iso:
        return b * (f - f_iso) / (f + q * a)
    k1 = f_iso * (1.0 - f_asym)
    k2 = slopfac * q * (fl + a) / b
    p1 = k1 * s_lin / (1.0 - k2 * s_lin)
    p2 = k1 * p1
    x = f - f_asym * f_iso
    bq = p1 - s_lin * x
    cq = -s_lin * (x * p1 - p2)
    return 0.5 * (-bq + math.sqrt(bq * bq - 4.0 * cq))


@_jit
def k_ce_force_2003(v, q, l_rel, width, a_rel, b_rel, f_asym, slopfac, vfactmin, q0, q_crit):
    """Relative CE force from CE velocity (l_opt/s), the forward form of the 2003 law (VSB §5C)."""
    fl = k_force_length(l_rel, width)
    a, b, s_lin = k_fv2003_coeffs(q, fl, l_rel, a_rel, b_rel, slopfac, vfactmin, q0, q_crit, width)
    f_iso = q * fl
    if b / (q * (fl + a)) > s_lin:
        if v <= 0.0:
            return f_iso + v / s_lin
        return f_iso + slopfac * v / s_lin
    if v <= 0.0:
        return q * (b * fl + a * v) / (b - v)
    k1 = f_iso * (1.0 - f_asym)
    k2 = slopfac * q * (fl + a) / b
    p1 = k1 * s_lin / (1.0 - k2 * s_lin)
    return f_asym * f_iso + v / s_lin + k1 * p1 / (v + p1)


# ---- force-velocity, 1993 version (VSB §5B) -----------------------------------------------------
@_jit
def k_fv1993_coeffs(q, fl, l_rel, a_rel, b_rel, f_asym, slopfac, s_lin, q_crit):
    a = a_rel if l_rel <= 1.0 else a_rel * fl
    vf = min(1.0, q / q_crit)
    kk = vf * b_rel * fl * (f_asym - 1.0) / (slopfac * (fl + a))
    n_star = f_asym * fl - math.sqrt(kk * fl * (f_asym - 1.0) / (vf * s_lin))
    if n_star < fl:
        n_star = fl
    v_star = kk * (n_star - fl) / (f_asym * fl - n_star)
    return a, vf, kk, n_star, v_star


@_jit
def k_ce_velocity_1993(f, q, l_rel, width, a_rel, b_rel, f_asym, slopfac, s_lin, q_crit):
    """CE velocity (l_opt/s) from relative CE force, 1993 law with its linear eccentric branch (VSB §5B)."""
    fl = k_force_length(l_rel, width)
    a, vf, kk, n_star, v_star = k_fv1993_coeffs(q, fl, l_rel, a_rel, b_rel, f_asym, slopfac, s_lin, q_crit)
    n = f / q
    if n <= fl:
        return -vf * b_rel * (fl - n) / (n + a)
    if n < n_star:
        return kk * (n - fl) / (f_asym * fl - n)
    return v_star + vf * s_lin * (n - n_star)


@_jit
def k_ce_force_1993(v, q, l_rel, width, a_rel, b_rel, f_asym, slopfac, s_lin, q_crit):
    """Relative CE force from CE velocity, forward form of the 1993 law (VSB §5B)."""
    fl = k_force_length(l_rel, width)
    a, vf, kk, n_star, v_star = k_fv1993_coeffs(q, fl, l_rel, a_rel, b_rel, f_asym, slopfac, s_lin, q_crit)
    if v <= 0.0:
        n = (vf * b_rel * fl + a * v) / (vf * b_rel - v)
    elif v < v_star:
        n = fl * (kk + f_asym * v) / (kk + v)
    else:
        n = n_star + (v - v_star) / (vf * s_lin)
    return q * n


@_jit
def fv_law(inverse, version, x, q, l_rel, width, a_rel, b_rel, f_asym, slopfac, s_lin, vfactmin, q0, q_crit):
    """The one 1993/2003 force-velocity switch (VSB §5B / §5C): ``inverse`` gives the CE velocity v (l_opt/s) from
    the relative force ``x``, else the relative force from the velocity ``x``; ``version`` 1993 or 2003 (the 1993
    law uses ``s_lin``, the 2003 law ``vfactmin`` and ``q0``)."""
    if version == 1993.0:
        if inverse:
            return k_ce_velocity_1993(x, q, l_rel, width, a_rel, b_rel, f_asym, slopfac, s_lin, q_crit)
        return k_ce_force_1993(x, q, l_rel, width, a_rel, b_rel, f_asym, slopfac, s_lin, q_crit)
    if inverse:
        return k_ce_velocity_2003(x, q, l_rel, width, a_rel, b_rel, f_asym, slopfac, vfactmin, q0, q_crit)
    return k_ce_force_2003(x, q, l_rel, width, a_rel, b_rel, f_asym, slopfac, vfactmin, q0, q_crit)


# ---- the complete MTC right-hand side, on a parameter vector (used by every model) ---------------
@_jit
def _fv_of(p, inverse, x, q, l_rel):
    return fv_law(inverse, p[P_FV], x, q, l_rel, p[P_WIDTH], p[P_AREL], p[P_BREL], p[P_FASYM], p[P_SLOPFAC],
                  p[P_SLIN], p[P_VFACTMIN], p[P_Q0], p[P_QCRIT])


@_jit
def k_ce_velocity(p, f, q, l_rel):
    """CE velocity (l_opt/s) of the MTC with parameter vector ``p`` from the relative CE force ``f``."""
    return _fv_of(p, True, f, q, l_rel)


@_jit
def k_ce_force(p, v, q, l_rel):
    """Relative CE force of the MTC with parameter vector ``p`` at CE velocity ``v`` (l_opt/s)."""
    return _fv_of(p, False, v, q, l_rel)


@_jit
def mtc_forces(p, l_mtc, lce):
    """(F_SE, F_PE) in N for MTC length ``l_mtc`` and CE length ``lce`` (m) (VSB §5A)."""
    l_rel = lce / p[P_LOPT]
    fse = k_se_force(l_mtc - lce, p[P_FMAX], p[P_LSE0], p[P_SE_STRAIN])
    fpe = k_pe_force(l_rel, p[P_LOPT], p[P_FMAX], p[P_WIDTH], p[P_PE_SLACK], p[P_PE_STRESS])
    return fse, fpe


@_jit
def mtc_derivatives(p, l_mtc, gamma, lce, stim):
    """State derivatives (d gamma/dt, d l_CE/dt in m/s) and F_SE (N) of one MTC.

    gamma' = m (STIM - gamma) (VSB §6); l_CE' from the inverted force-velocity law with
    F_CE = max(F_SE - F_PE, 0) (VSB §5A-C).  ``stim`` is clamped to [0, 1] by the caller.
    """
    l_rel = lce / p[P_LOPT]
    fse, fpe = mtc_forces(p, l_mtc, lce)
    q = k_active_state(gamma, l_rel, p[P_RHO0C], p[P_NU], p[P_Q0], p[P_HATZE_K])
    f = max(fse - fpe, 0.0) / p[P_FMAX]
    v = k_ce_velocity(p, f, q, l_rel)
    return p[P_HATZE_M] * (stim - gamma), v * p[P_LOPT], fse


@_jit
def mtc_active_state(p, gamma, lce):
    return k_active_state(gamma, lce / p[P_LOPT], p[P_RHO0C], p[P_NU], p[P_Q0], p[P_HATZE_K])


# ---- public numpy (ufunc) interface -------------------------------------------------------------
def _ufunc(nargs):
    return vectorize(["float64(" + ", ".join(["float64"] * nargs) + ")"], cache=True)


@_ufunc(2)
def force_length(l_rel, width):
    """Parabolic CE force-length relation f_L(l_rel), floored at 1e-5 (VSB §5A)."""
    return k_force_length(l_rel, width)


@_ufunc(4)
def se_force(l_se, f_max, l_se0, strain):
    """SE force (N): F_MAX ((l_SE - l_SE,0) / (strain l_SE,0))^2 above slack, else 0 (VSB §5A)."""
    return k_se_force(l_se, f_max, l_se0, strain)


@_ufunc(6)
def pe_force(l_rel, l_opt, f_max, width, slack, stress):
    """PE force (N), quadratic above ``slack`` l_opt, ``stress`` F_MAX at l_rel = 1 + width (VSB §5A)."""
    return k_pe_force(l_rel, l_opt, f_max, width, slack, stress)


@_ufunc(6)
def _active_state(g, l, r, nu, q0, k):
    return k_active_state(g, l, r, nu, q0, k)


@_ufunc(6)
def _gamma_from_q(q, l, r, nu, q0, k):
    return k_gamma_from_active_state(q, l, r, nu, q0, k)


@_ufunc(14)
def _fv(inverse, version, x, q, l_rel, width, a_rel, b_rel, f_asym, slopfac, s_lin, vfactmin, q0, q_crit):
    return fv_law(inverse != 0.0, version, x, q, l_rel, width, a_rel, b_rel, f_asym, slopfac, s_lin, vfactmin, q0,
                  q_crit)


def _fv_const(inverse, x, q, l_rel, c: MuscleConstants):
    return _fv(1.0 if inverse else 0.0, float(c.fv_version), x, q, l_rel, c.width, c.a_rel, c.b_rel, c.f_asym,
               c.slopfac, c.s_lin, c.vfactmin, c.q0, c.q_crit)


def _check(name, value, low=None, high=None, low_open=True):
    arr = np.asarray(value, dtype=float)
    if np.any(np.isnan(arr)):
        raise ValueError(f"{name} contains NaN; expected finite numbers")
    if low is not None and (np.any(arr <= low) if low_open else np.any(arr < low)):
        bad = arr[(arr <= low) if low_open else (arr < low)].ravel()[0]
        raise ValueError(f"{name} = {bad!r} is out of range; expected {name} {'>' if low_open else '>='} {low}")
    if high is not None and np.any(arr > high):
        raise ValueError(f"{name} = {arr[arr > high].ravel()[0]!r} is out of range; expected {name} <= {high}")
    return arr


def active_state(gamma, l_rel, const: MuscleConstants):
    """Hatze active state q(gamma, l_rel) in [q0, 1) (VSB §6)."""
    _check("gamma", gamma, 0.0, low_open=False)
    _check("l_rel", l_rel, 0.0, const.hatze_k)
    return _active_state(gamma, l_rel, const.rho0c, const.nu, const.q0, const.hatze_k)


def gamma_from_active_state(q, l_rel, const: MuscleConstants):
    """Relative Ca2+ concentration that gives active state ``q`` at ``l_rel`` (inverse of :func:`active_state`)."""
    _check("q", q, const.q0, 1.0, low_open=False)
    if np.any(np.asarray(q) >= 1.0):
        raise ValueError(f"q = {np.max(q)!r} is out of range; expected {const.q0} <= q < 1")
    _check("l_rel", l_rel, 0.0, const.hatze_k)
    return _gamma_from_q(q, l_rel, const.rho0c, const.nu, const.q0, const.hatze_k)


def ce_velocity(f, q, l_rel, const: MuscleConstants):
    """CE velocity (l_opt/s, + = lengthening) from relative CE force ``f`` (inverse force-velocity law)."""
    _check("f", f, 0.0, low_open=False)
    _check("q", q, 0.0, 1.0)
    _check("l_rel", l_rel, 0.0)
    return _fv_const(True, f, q, l_rel, const)


def ce_force(v, q, l_rel, const: MuscleConstants):
    """Relative CE force f = F_CE / F_MAX from CE velocity ``v`` (l_opt/s) (forward force-velocity law).

    Valid for v >= -v_max(q, l_rel), where the concentric force reaches zero.
    """
    _check("q", q, 0.0, 1.0)
    _check("l_rel", l_rel, 0.0)
    return _fv_const(False, v, q, l_rel, const)


def max_shortening_velocity(q, l_rel, const: MuscleConstants):
    """v_max (l_opt/s, positive) at which the concentric force vanishes: minus the inverse law at zero force."""
    return -_fv_const(True, 0.0, q, l_rel, const)


def parameter_vector(f_max, l_opt, l_se0, const: MuscleConstants, l_mtc0=0.0, quadratic=(0.0, 0.0, 0.0)):
    """Per-MTC parameter vector in the layout the callbacks read from ``actuator_user``.

    ``l_mtc0`` is the constant part of the MTC length (sum of a0 terms) and ``quadratic`` the a2
    coefficients of the length-angle relation, one per joint of the MTC's fixed tendon (VSB §3).
    """
    for name, val in (("f_max", f_max), ("l_opt", l_opt), ("l_se0", l_se0)):
        if not np.isfinite(val) or val <= 0:
            raise ValueError(f"{name} = {val!r} is out of range; expected a finite value > 0")
    if len(quadratic) > N_QUADRATIC:
        raise ValueError(f"quadratic has {len(quadratic)} terms; at most {N_QUADRATIC} are supported")
    p = np.zeros(N_PARAMS)
    p[P_FMAX], p[P_LOPT], p[P_LSE0], p[P_SE_STRAIN] = f_max, l_opt, l_se0, const.se_strain
    p[P_WIDTH], p[P_AREL], p[P_BREL], p[P_FASYM] = const.width, const.a_rel, const.b_rel, const.f_asym
    p[P_SLOPFAC], p[P_SLIN], p[P_VFACTMIN], p[P_QCRIT] = const.slopfac, const.s_lin, const.vfactmin, const.q_crit
    p[P_FV], p[P_PE_SLACK], p[P_PE_STRESS] = float(const.fv_version), const.pe_slack, const.pe_stress
    p[P_HATZE_M], p[P_RHO0C], p[P_NU], p[P_HATZE_K], p[P_Q0] = (const.hatze_m, const.rho0c, const.nu,
                                                                const.hatze_k, const.q0)
    p[P_LMTC0] = l_mtc0
    p[P_A2_0:P_A2_0 + len(quadratic)] = quadratic
    return p
