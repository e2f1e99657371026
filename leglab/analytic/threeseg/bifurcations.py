"""Thesis ch. III: bifurcations of the three-segment spring leg and its working range -- the symmetric closed forms
of Appendix 4 (Eqs. A9-A13, Tab. 2, Figs. 5, 9) and the general (asymmetric) case solved numerically (Fig. 11)."""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq, fsolve, minimize_scalar

from leglab.analytic.threeseg.statics import (
    LegDesign,
    Springs,
    leg_length,
    q_function,
    q_gradient,
)
from leglab.util.progress import bar as progress_bar
from leglab.util.validate import number


# ---- bifurcations: symmetric closed forms (Appendix 4) ------------------------------------------
def _big_lambda(lambda2):
    number("lambda2", lambda2, 0.0, 1.0, lo_open=True, hi_open=True)
    return (1.0 - lambda2) / lambda2


def nominal_angle_at_bifurcation(phi_b_deg, lambda2: float, nu: float):
    """phi0(phi_B) in degrees (Eq. A10): the symmetric nominal angle whose bifurcation lies at phi_B."""
    number("nu", nu, 0.0, None, lo_open=True)
    big = _big_lambda(lambda2)
    pb = np.radians(np.asarray(phi_b_deg, float))
    with np.errstate(divide="ignore"):
        return np.degrees(nu * np.sin(pb) / (big - np.cos(pb)) + pb)


def lambda2_crit(nu: float) -> float:
    """lambda2,Crit(nu) = 1 / (1 + sqrt(1 / (1 - nu/4))) (Eq. A13); defined for 0 < nu < 4."""
    number("nu", nu, 0.0, 4.0, lo_open=True, hi_open=True, note=" (Eq. A13)")
    return 1.0 / (1.0 + math.sqrt(1.0 / (1.0 - nu / 4.0)))


def bifurcation_extremes(lambda2: float, nu: float):
    """cos(phi_B,Extr) = A +/- sqrt(B) (Eq. A12) as (A, B, [phi_B,Extr in deg for + and - where in [-1, 1]])."""
    big = _big_lambda(lambda2)
    a = big * (2.0 - nu) / 2.0
    b = (big ** 2 * nu * (nu - 4.0) + 4.0 * nu) / 4.0
    out = []
    if b >= 0:
        for sign in (1.0, -1.0):
            c = a + sign * math.sqrt(b)
            out.append(math.degrees(math.acos(c)) if -1.0 <= c <= 1.0 else None)
    else:
        out = [None, None]
    return a, b, out


def critical_nominal_angle(nu: float) -> tuple[float, float, float]:
    """The critical design of the symmetric leg (ch. III Tab. 2, Eqs. A12, A13).

    Args:
        nu: torque exponent in (0, 4).

    Returns:
        (lambda2_Crit, phi_B,Crit in deg, phi_0,Crit in deg) at lambda2 = lambda2,Crit.
    """
    nu = number("nu", nu, 0.1, 10.0)  # Tab. 2: 0.5-2.5; below 0.1 the bifurcation search underflows
    l2 = lambda2_crit(nu)
    a, _, _ = bifurcation_extremes(l2, nu)
    pb = math.degrees(math.acos(a))
    return l2, pb, float(nominal_angle_at_bifurcation(pb, l2, nu))


def symmetric_bifurcation(phi0_deg: float, lambda2: float, nu: float) -> float | None:
    """The first bifurcation met when flexing the symmetric leg from phi0 (ch. III Eq. A10).

    Args:
        phi0_deg: nominal angle (deg) in (0, 180).
        lambda2: shank fraction of the leg length, in (0, 1).
        nu: torque exponent, > 0.

    Returns:
        The largest phi_B < phi0 (deg) with phi0(phi_B) = phi0; None if there is none (the leg can then flex
        fully symmetrically).
    """
    number("phi0_deg", phi0_deg, 0.0, 180.0, lo_open=True, hi_open=True)
    grid = np.linspace(phi0_deg - 1e-9, 1e-6, 4000)
    f = nominal_angle_at_bifurcation(grid, lambda2, nu) - phi0_deg
    f[~np.isfinite(f)] = np.nan
    a, b = f[:-1], f[1:]
    with np.errstate(invalid="ignore"):
        hit = np.flatnonzero(np.isfinite(a) & np.isfinite(b) & (a * b <= 0) & (np.abs(a - b) < 90))  # not a pole
    if hit.size == 0:
        return None
    i = int(hit[0])
    return float(brentq(lambda x: float(nominal_angle_at_bifurcation(x, lambda2, nu)) - phi0_deg,
                        grid[i + 1], grid[i], xtol=1e-12))


def symmetric_leg_length(phi_deg, lambda2: float):
    """Relative leg length with phi12 = phi23 = phi (independent of R_lambda)."""
    p = np.radians(np.asarray(phi_deg, float))
    return np.sqrt((1 - lambda2) ** 2 + lambda2 ** 2 - 2 * lambda2 * (1 - lambda2) * np.cos(p))


def symmetric_working_range(phi0_deg, lambda2: float, nu: float):
    """(angular working range dphi in deg, translational dlambda) for symmetric loading (Figs. 5, 9)."""
    pb = symmetric_bifurcation(phi0_deg, lambda2, nu)
    pb = 0.0 if pb is None else pb
    return phi0_deg - pb, float(symmetric_leg_length(phi0_deg, lambda2) - symmetric_leg_length(pb, lambda2))


def maximal_working_range(lambda2: float, nu: float, kind: str = "translational"):
    """(phi0_MAX in deg, maximal working range) over symmetric nominal angles (Fig. 9)."""
    idx = {"angular": 0, "translational": 1}
    if kind not in idx:
        raise ValueError(f"kind = {kind!r}; expected 'angular' or 'translational'")
    grid = np.linspace(5.0, 179.5, 350)
    vals = np.array([symmetric_working_range(p, lambda2, nu)[idx[kind]] for p in grid])
    k = int(np.argmax(vals))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
    res = minimize_scalar(lambda p: -symmetric_working_range(p, lambda2, nu)[idx[kind]], bounds=(lo, hi),
                          method="bounded", options={"xatol": 1e-6})
    best = (res.x, -res.fun) if -res.fun >= vals[k] else (grid[k], vals[k])
    return float(best[0]), float(best[1])


# ---- bifurcations: general (asymmetric) case, numerically ---------------------------------------
def solve_bifurcation(design: LegDesign, phi12_0, phi23_0, nu, guess):
    """(phi12_B, phi23_B, R_C) with Q = 0 and grad Q = 0 (Eqs. 6, A8) near ``guess``; None if not converged."""
    def eqs(x):
        s = Springs(phi12_0, phi23_0, r_c=max(x[2], 1e-9), nu=nu)
        g = q_gradient(design, s, x[0], x[1])
        return [q_function(design, s, x[0], x[1]) * design.lambda1 * design.lambda3, g[0], g[1]]
    try:
        x, info, _, _ = fsolve(eqs, guess, full_output=True, xtol=1e-12)
    except ValueError:
        return None
    if not np.all(np.isfinite(x)) or np.max(np.abs(info["fvec"])) > 1e-10 or x[2] <= 0:
        return None
    if not (0 < x[0] < phi12_0 and 0 < x[1] < phi23_0):
        return None
    return x


def asymmetric_working_range(design: LegDesign, phi12_0_deg: float, phi23_0_deg: float, nu: float,
                             n_guess: int = 6) -> dict | None:
    """Largest translational working range over the bifurcations of a nominal configuration (ch. III Fig. 11).

    Args:
        design: the segment lengths.
        phi12_0_deg, phi23_0_deg: nominal ankle and knee angles (deg).
        nu: torque exponent.
        n_guess: start points per stiffness ratio for the bifurcation solver.

    Returns:
        {dlambda, r_c, phi12_b_deg, phi23_b_deg, r_dphi, alpha_dphi_deg}, or None when no bifurcation with flexion
        in both joints exists.
    """
    p12, p23 = math.radians(phi12_0_deg), math.radians(phi23_0_deg)
    lam0 = float(leg_length(design, p12, p23))
    best = None
    for f in np.linspace(0.15, 0.9, n_guess):
        for rc in (0.3 * design.r_lambda, design.r_lambda, 2.5 * design.r_lambda):
            x = solve_bifurcation(design, p12, p23, nu, [f * p12, f * p23, rc])
            if x is None:
                continue
            dl = lam0 - float(leg_length(design, x[0], x[1]))
            if dl > 0 and (best is None or dl > best["dlambda"]):
                r = (p12 - x[0]) / (p23 - x[1])
                best = dict(dlambda=dl, r_c=float(x[2]), phi12_b_deg=math.degrees(x[0]), phi23_b_deg=math.degrees(x[1]),
                            r_dphi=float(r), alpha_dphi_deg=math.degrees(math.atan(1.0 / r)))
    return best


def working_range_map(design: LegDesign, nu, phi12_deg, phi23_deg, progress=False):
    """Fig. 11 maps: arrays (len(phi23), len(phi12)) of dlambda, R_C and alpha_dphi (NaN where none)."""
    out = {k: np.full((len(phi23_deg), len(phi12_deg)), np.nan) for k in ("dlambda", "r_c", "alpha_dphi_deg")}
    it = [(i, j) for i in range(len(phi23_deg)) for j in range(len(phi12_deg))]
    if progress:
        it = progress_bar(it, desc="Fig. 11 map", unit="config")
    for i, j in it:
        res = asymmetric_working_range(design, phi12_deg[j], phi23_deg[i], nu)
        if res:
            for k in out:
                out[k][i, j] = res[k]
    return out
