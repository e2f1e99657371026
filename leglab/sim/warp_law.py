"""The VSB muscle law and the long jumper's contact laws as MuJoCo Warp functions (``wp.func``, float32).

A line-for-line translation of :mod:`leglab.physics.muscle` (VSB §5A-C, §6) and :mod:`leglab.physics.contact`
(thesis ch. V Eq. 1, ch. II Eqs. 6, 9) for Warp kernels, which cannot call numba code.  The numba kernels stay the
one definition: ``tests/test_warp.py`` evaluates both on every branch (force-length, both force-velocity laws in both
directions and their degenerate and eccentric branches, SE, PE, Hatze activation, ball, friction, heel pad,
coupling) and requires agreement to float32 precision.  Parameters come as one row of ``actuator_user``
(:data:`leglab.physics.muscle.P_FMAX` ... order); SI units.
"""
from __future__ import annotations

import warp as wp

from leglab.physics import muscle as _mus

# the parameter-vector layout of leglab.physics.muscle, as Warp constants
P_FMAX = wp.constant(_mus.P_FMAX)
P_LOPT = wp.constant(_mus.P_LOPT)
P_LSE0 = wp.constant(_mus.P_LSE0)
P_SE_STRAIN = wp.constant(_mus.P_SE_STRAIN)
P_WIDTH = wp.constant(_mus.P_WIDTH)
P_AREL = wp.constant(_mus.P_AREL)
P_BREL = wp.constant(_mus.P_BREL)
P_FASYM = wp.constant(_mus.P_FASYM)
P_SLOPFAC = wp.constant(_mus.P_SLOPFAC)
P_SLIN = wp.constant(_mus.P_SLIN)
P_VFACTMIN = wp.constant(_mus.P_VFACTMIN)
P_QCRIT = wp.constant(_mus.P_QCRIT)
P_FV = wp.constant(_mus.P_FV)
P_PE_SLACK = wp.constant(_mus.P_PE_SLACK)
P_PE_STRESS = wp.constant(_mus.P_PE_STRESS)
P_HATZE_M = wp.constant(_mus.P_HATZE_M)
P_RHO0C = wp.constant(_mus.P_RHO0C)
P_NU = wp.constant(_mus.P_NU)
P_HATZE_K = wp.constant(_mus.P_HATZE_K)
P_Q0 = wp.constant(_mus.P_Q0)
P_LMTC0 = wp.constant(_mus.P_LMTC0)
P_A2_0 = wp.constant(_mus.P_A2_0)
SLIP_TAU_MIN = wp.constant(1e-3)   # leglab.physics.contact.SLIP_TAU_MIN


# ---- elastic elements, force-length, activation (VSB §5A, §6) -------------------------------------
@wp.func
def floor(x: float, low: float):
    """Python's max(x, low): a NaN passes (wp.max would return ``low``), as in the numba law."""
    if low > x:
        return low
    return x


@wp.func
def force_length(l_rel: float, width: float):
    """Parabolic CE force-length relation, floored at 1e-5 (VSB §5A)."""
    x = (l_rel - 1.0) / width
    return floor(1.0 - x * x, 1e-5)


@wp.func
def se_force(l_se: float, f_max: float, l_se0: float, strain: float):
    """Quadratic SE above slack (VSB §5A)."""
    d = l_se - l_se0
    if d <= 0.0:
        return 0.0
    s = strain * l_se0
    return f_max * d * d / (s * s)


@wp.func
def pe_force(l_rel: float, l_opt: float, f_max: float, width: float, slack: float, stress: float):
    """Quadratic PE above slack, ``stress`` F_MAX at l_rel = 1 + width (VSB §5A)."""
    if l_rel <= slack:
        return 0.0
    span = (1.0 + width - slack) * l_opt
    d = (l_rel - slack) * l_opt
    return stress * f_max * d * d / (span * span)


@wp.func
def rho(l_rel: float, rho0c: float, k: float):
    """Hatze's length dependence rho(l_rel) c, exponent 1 (VSB §6); NaN outside (0, k)."""
    if l_rel <= 0.0 or l_rel >= k:
        return wp.nan
    return rho0c * (k - 1.0) / (k / l_rel - 1.0)


@wp.func
def active_state(gamma: float, l_rel: float, rho0c: float, nu: float, q0: float, k: float):
    """Hatze active state q = (q0 + (rho gamma)^nu) / (1 + (rho gamma)^nu) (VSB §6)."""
    if gamma < 0.0:
        return wp.nan
    x = wp.pow(rho(l_rel, rho0c, k) * gamma, nu)
    return (q0 + x) / (1.0 + x)


# ---- force-velocity, 2003 (VSB §5C) --------------------------------------------------------------
@wp.func
def fv2003_coeffs(q: float, fl: float, l_rel: float, a_rel: float, b_rel: float, slopfac: float, vfactmin: float,
                  q0: float, q_crit: float, width: float):
    a = a_rel
    if l_rel > 1.0:
        a = a_rel * fl
    b = b_rel
    if q < q_crit:
        r = (q - q_crit) / (q0 - q_crit)
        b = b_rel * (1.0 - (1.0 - vfactmin) * r * r)
    s_lin = vfactmin * b_rel / (slopfac * q0 * force_length(1.0 + 0.95 * width, width) * (1.0 + a_rel))
    return a, b, s_lin


@wp.func
def ce_velocity_2003(f: float, q: float, l_rel: float, width: float, a_rel: float, b_rel: float, f_asym: float,
                     slopfac: float, vfactmin: float, q0: float, q_crit: float):
    """CE velocity (l_opt/s) from the relative CE force, 2003 law (VSB §5C)."""
    fl = force_length(l_rel, width)
    a, b, s_lin = fv2003_coeffs(q, fl, l_rel, a_rel, b_rel, slopfac, vfactmin, q0, q_crit, width)
    f_iso = q * fl
    if f < 0.0:
        return -b / a
    if b / (q * (fl + a)) > s_lin:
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
    return 0.5 * (-bq + wp.sqrt(bq * bq - 4.0 * cq))


@wp.func
def ce_force_2003(v: float, q: float, l_rel: float, width: float, a_rel: float, b_rel: float, f_asym: float,
                  slopfac: float, vfactmin: float, q0: float, q_crit: float):
    """Relative CE force from the CE velocity (l_opt/s), 2003 law (VSB §5C)."""
    fl = force_length(l_rel, width)
    a, b, s_lin = fv2003_coeffs(q, fl, l_rel, a_rel, b_rel, slopfac, vfactmin, q0, q_crit, width)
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


# ---- force-velocity, 1993 (VSB §5B) --------------------------------------------------------------
@wp.func
def fv1993_coeffs(q: float, fl: float, l_rel: float, a_rel: float, b_rel: float, f_asym: float, slopfac: float,
                  s_lin: float, q_crit: float):
    a = a_rel
    if l_rel > 1.0:
        a = a_rel * fl
    vf = q / q_crit   # Python's min(1, q / q_crit): a NaN gives 1
    if not (vf < 1.0):
        vf = 1.0
    kk = vf * b_rel * fl * (f_asym - 1.0) / (slopfac * (fl + a))
    n_star = f_asym * fl - wp.sqrt(kk * fl * (f_asym - 1.0) / (vf * s_lin))
    if n_star < fl:
        n_star = fl
    v_star = kk * (n_star - fl) / (f_asym * fl - n_star)
    return a, vf, kk, n_star, v_star


@wp.func
def ce_velocity_1993(f: float, q: float, l_rel: float, width: float, a_rel: float, b_rel: float, f_asym: float,
                     slopfac: float, s_lin: float, q_crit: float):
    """CE velocity (l_opt/s) from the relative CE force, 1993 law with its linear eccentric branch (VSB §5B)."""
    fl = force_length(l_rel, width)
    a, vf, kk, n_star, v_star = fv1993_coeffs(q, fl, l_rel, a_rel, b_rel, f_asym, slopfac, s_lin, q_crit)
    n = f / q
    if n <= fl:
        return -vf * b_rel * (fl - n) / (n + a)
    if n < n_star:
        return kk * (n - fl) / (f_asym * fl - n)
    return v_star + vf * s_lin * (n - n_star)


@wp.func
def ce_force_1993(v: float, q: float, l_rel: float, width: float, a_rel: float, b_rel: float, f_asym: float,
                  slopfac: float, s_lin: float, q_crit: float):
    """Relative CE force from the CE velocity, 1993 law (VSB §5B)."""
    fl = force_length(l_rel, width)
    a, vf, kk, n_star, v_star = fv1993_coeffs(q, fl, l_rel, a_rel, b_rel, f_asym, slopfac, s_lin, q_crit)
    n = 0.0
    if v <= 0.0:
        n = (vf * b_rel * fl + a * v) / (vf * b_rel - v)
    elif v < v_star:
        n = fl * (kk + f_asym * v) / (kk + v)
    else:
        n = n_star + (v - v_star) / (vf * s_lin)
    return q * n


# ---- the MTC on a parameter row (leglab.physics.muscle.mtc_*) -----------------------------------
@wp.func
def ce_velocity(p: wp.array2d(dtype=float), i: int, f: float, q: float, l_rel: float):
    """CE velocity (l_opt/s) of MTC row ``i`` from the relative CE force (the 1993/2003 switch, ``P_FV``)."""
    if p[i, P_FV] == 1993.0:
        return ce_velocity_1993(f, q, l_rel, p[i, P_WIDTH], p[i, P_AREL], p[i, P_BREL], p[i, P_FASYM],
                                p[i, P_SLOPFAC], p[i, P_SLIN], p[i, P_QCRIT])
    return ce_velocity_2003(f, q, l_rel, p[i, P_WIDTH], p[i, P_AREL], p[i, P_BREL], p[i, P_FASYM], p[i, P_SLOPFAC],
                            p[i, P_VFACTMIN], p[i, P_Q0], p[i, P_QCRIT])


@wp.func
def ce_force(p: wp.array2d(dtype=float), i: int, v: float, q: float, l_rel: float):
    """Relative CE force of MTC row ``i`` at the CE velocity ``v`` (l_opt/s)."""
    if p[i, P_FV] == 1993.0:
        return ce_force_1993(v, q, l_rel, p[i, P_WIDTH], p[i, P_AREL], p[i, P_BREL], p[i, P_FASYM], p[i, P_SLOPFAC],
                             p[i, P_SLIN], p[i, P_QCRIT])
    return ce_force_2003(v, q, l_rel, p[i, P_WIDTH], p[i, P_AREL], p[i, P_BREL], p[i, P_FASYM], p[i, P_SLOPFAC],
                         p[i, P_VFACTMIN], p[i, P_Q0], p[i, P_QCRIT])


@wp.func
def mtc_se_force(p: wp.array2d(dtype=float), i: int, l_mtc: float, lce: float):
    """F_SE (N) of MTC row ``i`` (VSB §5A)."""
    return se_force(l_mtc - lce, p[i, P_FMAX], p[i, P_LSE0], p[i, P_SE_STRAIN])


@wp.func
def mtc_pe_force(p: wp.array2d(dtype=float), i: int, lce: float):
    """F_PE (N) of MTC row ``i`` (VSB §5A)."""
    return pe_force(lce / p[i, P_LOPT], p[i, P_LOPT], p[i, P_FMAX], p[i, P_WIDTH], p[i, P_PE_SLACK],
                    p[i, P_PE_STRESS])


@wp.func
def mtc_active_state(p: wp.array2d(dtype=float), i: int, gamma: float, lce: float):
    return active_state(gamma, lce / p[i, P_LOPT], p[i, P_RHO0C], p[i, P_NU], p[i, P_Q0], p[i, P_HATZE_K])


@wp.func
def mtc_lce_rate(p: wp.array2d(dtype=float), i: int, l_mtc: float, gamma: float, lce: float):
    """d l_CE/dt (m/s) of MTC row ``i``: the inverted force-velocity law at F_CE = max(F_SE - F_PE, 0) (VSB §5A-C)."""
    l_rel = lce / p[i, P_LOPT]
    q = mtc_active_state(p, i, gamma, lce)
    f = floor(mtc_se_force(p, i, l_mtc, lce) - mtc_pe_force(p, i, lce), 0.0) / p[i, P_FMAX]
    return ce_velocity(p, i, f, q, l_rel) * p[i, P_LOPT]


@wp.func
def rigid_force(p: wp.array2d(dtype=float), i: int, l_mtc: float, v_mtc: float, gamma: float):
    """F_CE + F_PE (N) of a rigid-tendon MTC (``P_SE_STRAIN`` = 0; leglab.sim.passive.rigid_force)."""
    l_rel = (l_mtc - p[i, P_LSE0]) / p[i, P_LOPT]
    q = active_state(gamma, l_rel, p[i, P_RHO0C], p[i, P_NU], p[i, P_Q0], p[i, P_HATZE_K])
    f = floor(ce_force(p, i, v_mtc / p[i, P_LOPT], q, l_rel), 0.0)
    return p[i, P_FMAX] * f + pe_force(l_rel, p[i, P_LOPT], p[i, P_FMAX], p[i, P_WIDTH], p[i, P_PE_SLACK],
                                       p[i, P_PE_STRESS])


# ---- contact and soft tissue (leglab.physics.contact) ---------------------------------------------
@wp.func
def sgn(x: float):
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0


@wp.func
def ball_contact_force(dx: float, vx: float, dy: float, vy: float, d_x: float, d_y: float, exponent: float,
                       v_unit: float, x_exponent: float, x_tau: float):
    """(F_X, F_Y) on the foot at the ball (thesis ch. V Eq. 1, F_Y floored at 0)."""
    if dy >= 0.0:
        return 0.0, 0.0
    fy = -d_y * (sgn(dy) + vy / v_unit) * wp.pow(wp.abs(dy), exponent)
    if fy <= 0.0:
        return 0.0, 0.0
    return -d_x * (dx + x_tau * vx) * wp.pow(wp.abs(dy), x_exponent), fy


@wp.func
def ball_friction_force(fx_trial: float, fy: float, dx: float, anchor: float, vx: float, dy: float, d_x: float,
                        x_exponent: float, x_tau: float, mu: float):
    """(F_X, anchor rate) of the friction-limited ball (|F_X| <= mu F_Y; leglab's elasto-plastic law)."""
    if mu < 0.0 or fy <= 0.0:
        return fx_trial, 0.0
    cap = mu * fy
    if fx_trial >= -cap and fx_trial <= cap:
        return fx_trial, 0.0
    fx = -cap
    if fx_trial > 0.0:
        fx = cap
    k = d_x * wp.pow(wp.abs(dy), x_exponent)
    tau = SLIP_TAU_MIN
    if x_tau > SLIP_TAU_MIN:
        tau = x_tau
    s_dot = (-fx / k - (dx - anchor)) / tau
    return fx, vx - s_dot


@wp.func
def heel_pad_force(depth: float, rate: float, d_h: float, exponent: float, v_unit: float):
    """Upward heel-pad force (N), the form of thesis ch. V Eq. 1a, floored at 0."""
    if depth <= 0.0:
        return 0.0
    f = d_h * (1.0 + rate / v_unit) * wp.pow(depth, exponent)
    if f > 0.0:
        return f
    return 0.0


@wp.func
def coupling_force(delta: float, rate: float, c: float, d: float, nu: float):
    """Visco-elastic coupling of a wobbling mass, -(c sgn + d rate) |delta|^nu (ch. II Eqs. 6, 9)."""
    return -(c * sgn(delta) + d * rate) * wp.pow(wp.abs(delta), nu)
