"""Thesis ch. IV's muscle (Appendix 1, 2): the knee extensor of the two-segment leg.

Same structure as the Van Soest & Bobbert law of :mod:`leglab.physics.muscle`: a forward force-velocity relation,
its exact inverse for the CE state equation, and elastic elements; here with Hill's curvature G, eccentric
enhancement N_ECC and a power-then-linear stress-strain law instead of the quadratic SE/PE.  Scalar numba kernels
(``k_*``) with numpy ufuncs of the same name without the prefix.
"""
from __future__ import annotations

from numba import njit, vectorize

_jit = njit(cache=True, fastmath=False)


def _ufunc(nargs):
    return vectorize(["float64(" + ", ".join(["float64"] * nargs) + ")"], cache=True)


K_ECC = 7.56  # constant of ch. IV Eq. A2


@_jit
def k_ce_force_ch4(v, v_max, g, n_ecc):
    """Relative CE force F_CE/F_MAX at velocity v (m/s, + = lengthening): ch. IV Eqs. A1 (v <= 0), A2 (v >= 0).

    A2 is written with N_ECC = 1.8 as F = F_MAX (1.8 + 0.8 (v - v_max) / (7.56 G v + v_max)); leglab keeps
    its form with 1.8 -> N_ECC and 0.8 -> N_ECC - 1 so that the isometric point stays at F_MAX.
    """
    if v <= 0.0:
        return (v_max + v) / (v_max - g * v)
    return n_ecc + (n_ecc - 1.0) * (v - v_max) / (K_ECC * g * v + v_max)


@_jit
def k_ce_velocity_ch4(f, v_max, g, n_ecc):
    """Exact inverse of :func:`k_ce_force_ch4`; above 99.9 % of the eccentric asymptote the velocity grows
    linearly with the slope at that point (the asymptote itself would need an infinite velocity)."""
    if f <= 1.0:
        return v_max * (f - 1.0) / (1.0 + g * f)
    f_asym = n_ecc + (n_ecc - 1.0) / (K_ECC * g)
    f_cap = 1.0 + 0.999 * (f_asym - 1.0)
    if f <= f_cap:
        return v_max * (f - 1.0) / ((n_ecc - 1.0) + K_ECC * g * (n_ecc - f))
    den = (n_ecc - 1.0) + K_ECC * g * (n_ecc - f_cap)
    v_cap = v_max * (f_cap - 1.0) / den
    slope = v_max * (den + K_ECC * g * (f_cap - 1.0)) / (den * den)
    return v_cap + slope * (f - f_cap)


@_jit
def k_stress_strain(eps, c2, c3, eps_c):
    """Elastic element stress (Pa): c1 eps^c2 up to eps_c, then c3 eps + c4 (ch. IV Eq. A4), zero in compression.

    c1 and c4 follow from continuity of stress and stiffness at eps_c: c1 = c3 / (c2 eps_c^(c2-1)),
    c4 = c3 eps_c (1/c2 - 1).
    """
    if eps <= 0.0:
        return 0.0
    if eps <= eps_c:
        return c3 / (c2 * eps_c ** (c2 - 1.0)) * eps ** c2
    return c3 * eps + c3 * eps_c * (1.0 / c2 - 1.0)


@_ufunc(4)
def ce_force_ch4(v, v_max, g, n_ecc):
    """Relative CE force of the ch. IV knee extensor (Eqs. A1, A2) at velocity v (m/s)."""
    return k_ce_force_ch4(v, v_max, g, n_ecc)


@_ufunc(4)
def ce_velocity_ch4(f, v_max, g, n_ecc):
    """CE velocity (m/s) of the ch. IV knee extensor at relative force f (inverse of Eqs. A1, A2)."""
    return k_ce_velocity_ch4(f, v_max, g, n_ecc)


@_ufunc(4)
def stress_strain(eps, c2, c3, eps_c):
    """Stress (Pa) of a ch. IV elastic element at strain eps (Eq. A4)."""
    return k_stress_strain(eps, c2, c3, eps_c)
