"""Report section ch. III: the three-segment spring leg (thesis ch. III Results, Discussion, Tabs. 1 and 2)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from leglab.physics import params
from leglab.studies.chapters.section import Figure
from leglab.studies.scoring import Claim, about, above, below, composite, exact, grouped, printed, span

#: the section's figures, declared once: key -> (file, caption); claims refer to them by ``FIGURES[key].file``
FIGURES = {
    "fig3_hlines": Figure("ch3_fig3_hlines.png",
                    'Fig. 3A, B: the h1 = 0 and h3 = 0 lines for several segment ratios'),
    "fig5_phi0_phib": Figure("ch3_fig5_phi0_phib.png",
                    'Fig. 5: nominal angle against bifurcation angle, symmetric loading'),
    "figs6_8_regions": Figure("ch3_figs6_8_regions.png",
                    'Figs. 6, 8: extremes of φ0(φB) over (λ2, ν) and the regions of type I and type II bifurcations'),
    "fig4_designs": Figure("ch3_fig4_designs.png",
                    'Fig. 4A: the segment-length design triangle, coloured by φ23,Crit'),
    "fig10a_rlambda": Figure("ch3_fig10a_rlambda.png",
                    'Fig. 10A: the bifurcation angle does not depend on R_λ under stiffness equilibrium (general solver '
                    'vs Eq. A10)'),
    "fig10b_nu": Figure("ch3_fig10b_nu.png",
                    'Fig. 10B: working range at φ0 = 170° against ν (closed form and traced Q = 0 paths)'),
    "fig7_critical": Figure("ch3_fig7_critical.png",
                    'Fig. 7A–C: λ2,Crit(ν), the critical nominal and bifurcation angles and lengths with the working '
                    'ranges Δφ,Crit and Δλ,Crit (Tab. 2 values marked)'),
    "fig2_map": Figure("ch3_fig2_map.png",
                    'Fig. 2A–C: configuration spaces (1:1:1 and 2:5:5, ν = 1 and 2): Q = 0 and h = 0 lines and shortening'
                    ' paths'),
    "fig9_workrange": Figure("ch3_fig9_workrange.png",
                    'Fig. 9: maximal angular and translational working range and their nominal angles against λ2'),
    "fig11_maps": Figure("ch3_fig11_maps.png",
                    'Fig. 11: working range, stiffness ratio R_C and direction of shortening over the nominal angles, ν ='
                    ' 1 and 2'),
}


_MAP = "ch. III Fig. 11, Results 4.2"
#: thesis statements whose numbers the section scores as separate claims: (statement, the thesis's words, its parts'
#: names, source); each becomes one composite claim (:func:`leglab.studies.scoring.grouped`)
GROUPS = (
    ("Eq. A10, property 2: one pole in φ0(φB) if λ2 ≥ 1/2 (and none below)", "(2) there is one pole in φ0(φB) if "
     "λ2 ≥ 1/2", ("Eq. A10: φ0(φB) has one pole for λ2 ≥ 1/2 (λ2 = 0.55, poles counted)",
                  "Eq. A10: no pole for λ2 < 1/2 (λ2 = 0.45)"), "ch. III Results 4.1, property 2"),
    ("Fig. 8: the type II region ends at λ2 = 1/ν (sampled at ν = 1.25 and 1.5)", "(3) In a region within "
     "λ2,Crit(ν) < λ2 < 1/ν a sudden decrease in angular working range occurs",
     ("Fig. 8: upper edge of the type II region at ν = 1.25 (sampled)",
      "Fig. 8: upper edge of the type II region at ν = 1.5 (sampled)"), "ch. III Fig. 8 caption"),
    ("Fig. 7C: at ν = 1.75 the largest loss Δλ_B = 0.25 of translational working range", "At v = 1.75 there is a "
     "maximum loss of Δλ_B = 0.25 in translational working range",
     ("Fig. 7C: the largest loss Δλ_B of translational working range at the inset of type II",
      "Fig. 7C: the ν of that largest loss"), "ch. III Fig. 8 caption"),
    ("Fig. 5C/D: the quadratic torque design gains most at λ2 = 0.3–0.5 and λ0 > 0.8", "The highest advantage of "
     "nonlinear (quadratic) torque design is found for λ2 = 0.3 - 0.5 and λ0 > 0.8",
     ("Fig. 5C/D: λ2 of the largest gain of ν = 2 over ν = 1 in working range", "Fig. 5C/D: nominal leg length λ0 "
      "there"), "ch. III Fig. 5 caption"),
    ("Fig. 9: with increasing ν the optimal nominal angle and the maximal working range grow", "With increasing v the "
     "nominal angle φ0,MAX (A, B) and the corresponding maximum working ranges Δφ_MAX (C) or Δλ_MAX (D) are shifted to "
     "higher values", ("Fig. 9: with increasing ν the maximal working range grows (smallest step, ν = 1, 1.5, 2, 3, "
                       "λ2 = 0.42)", "Fig. 9: with increasing ν the optimal nominal angle φ0,MAX grows (smallest "
                       "step)"), "ch. III Fig. 9"),
    ("Fig. 11: for ν = 1 and 2 the optimum flexes the ankle more than the knee", "In both cases flexing the ankle more "
     "than the knee is of advantage", tuple(f"Fig. 11: ν = {n}: the optimum flexes the ankle more than the knee "
                                            "(φ23⁰ − φ12⁰ at the largest Δλ)" for n in (1, 2)), _MAP),
    ("Fig. 11B/D: ν = 2: the optimum beside the symmetric axis at φ12⁰ ≈ 120°, φ23⁰ ≈ 160°, R_C ≈ 0.8", "But still "
     "for v = 2 the optimum in working range is observed beside the symmetrical axis for φ12⁰ ≈ 120°, φ23⁰ ≈ 160° and "
     "R_C ≈ 0.8", ("Fig. 11B: ν = 2: nominal ankle angle of the optimum", "Fig. 11B: ν = 2: nominal knee angle of the "
                   "optimum", "Fig. 11D: ν = 2: stiffness ratio R_C at the optimum"), _MAP),
    ("Fig. 11: on the symmetric axis the working range is Fig. 5's, with R_C = 0.4", "The working range on the "
     "symmetrical axis (φ12⁰ = φ23⁰) corresponds to the findings in Fig. 5C, D fulfilling R_C = 0.4",
     ("Fig. 11: on the symmetric axis the working range is Fig. 5's (general solver minus Eq. A10)",
      "Fig. 11: on the symmetric axis R_C = R_λ = 0.4 (general solver at φ12⁰ = φ23⁰ = 140°, ν = 2)"), _MAP),
)

PB = np.linspace(0.01, 179.99, 18000)   # bifurcation angles (deg) sampled for the extremes of phi0(phi_B)


def table_claims(knee_critical_angle=None, critical_nominal_angle=None) -> tuple[list, list]:
    """Tab. 1 and Tab. 2 against leglab's closed forms (Eqs. 12b, A10-A13); the functions can be replaced (a test's
    wrong input).  Returns (claims, tables as (title, header, rows))."""
    from leglab.analytic import threeseg as ts
    kca = knee_critical_angle or ts.knee_critical_angle
    cna = critical_nominal_angle or ts.critical_nominal_angle
    claims, rows1, rows2 = [], [], []
    for ratio, (p23, p12) in params.CH3_TAB1.items():
        a, b = kca(float(ratio))
        rows1.append([ratio, f"{a:.1f}°", f"{p23}°", f"{b:.1f}°", f"{p12}°"])
        claims += [Claim(f"Tab. 1: φ23,Crit for λ2/λ1 = {ratio}", printed(p23), a, "°", "ch. III Tab. 1"),
                   Claim(f"Tab. 1: φ12,Ref for λ2/λ1 = {ratio}", printed(p12), b, "°", "ch. III Tab. 1",
                         "leglab's value is the exact minimum, arccos(λ1/λ2); at the thesis's φ12,Ref the h3 = 0 "
                         "line lies at most 0.008° above its minimum, so both read the same flat minimum")]
    for nu, (l2, pb, p0) in params.CH3_TAB2.items():
        c = cna(float(nu))
        rows2.append([nu, f"{c[0]:.3f} / {l2}", f"{c[1]:.1f}° / {pb}°", f"{c[2]:.1f}° / {p0}°"])
        claims += [Claim(f"Tab. 2: λ2,Crit for ν = {nu}", printed(l2), c[0], "", "ch. III Tab. 2"),
                   Claim(f"Tab. 2: φB,Crit for ν = {nu}", printed(pb), c[1], "°", "ch. III Tab. 2"),
                   Claim(f"Tab. 2: φ0,Crit for ν = {nu}", printed(p0), c[2], "°", "ch. III Tab. 2")]
    tables = [("Tab. 1: critical knee angle and reference angle",
               ["λ2/λ1", "φ23,Crit leglab", "thesis", "φ12,Ref leglab", "thesis"], rows1),
              ("Tab. 2: type II bifurcation", ["ν", "λ2,Crit leglab / thesis", "φB,Crit leglab / thesis",
                                              "φ0,Crit leglab / thesis"], rows2)]
    return claims, tables


def has_type2(lambda2: float, nu: float, a10=None) -> bool:
    """A type II bifurcation exists: sampled φ0(φB) (Eq. A10) has an upper extreme (a local minimum away from a
    pole) whose nominal angle lies in (0°, 180°).  Found by sampling, not by Eqs. A12/A13."""
    from leglab.analytic import threeseg as ts
    p0 = (a10 or ts.nominal_angle_at_bifurcation)(PB, lambda2, nu)
    d = np.diff(p0)
    k = np.flatnonzero((d[:-1] < 0) & (d[1:] >= 0)) + 1
    return bool(np.any((p0[k] > 0) & (p0[k] < 180)))


def _edge(fn, lo, hi):
    """The switch of the boolean ``fn`` on [lo, hi] by bisection (fn(lo) != fn(hi)), or None."""
    f_lo = fn(lo)
    if f_lo == fn(hi):
        return None
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if fn(mid) == f_lo:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def region_claims(a10=None) -> list:
    """Fig. 8 and Eq. A10's properties, by sampling φ0(φB) (``a10``: replace Eq. A10, a test's wrong input)."""
    from leglab.analytic import threeseg as ts
    f = a10 or ts.nominal_angle_at_bifurcation
    src = "ch. III Fig. 8, Results 4.1"
    out = []
    for nu, (l2, _, _) in params.CH3_TAB2.items():
        edge = _edge(lambda x, n=float(nu): has_type2(x, n, f), 0.25, min(0.4999, 1.0 / float(nu) - 1e-4))
        out.append(Claim(f"Fig. 8: lower edge of the type II region at ν = {nu} (sampled φ0(φB), bisection)",
                         printed(l2), edge, "", src + ", Tab. 2", "Tab. 2's λ2,Crit (scored there from the closed form) "
                         "found again by sampling: a self-check, not a new thesis claim", kind="self"))
    for nu in (1.25, 1.5):
        edge = _edge(lambda x, n=nu: has_type2(x, n, f), 0.51, 0.99)
        out.append(Claim(f"Fig. 8: upper edge of the type II region at ν = {nu:g} (sampled)",
                         exact(1.0 / nu, 1e-3, f"λ2 = 1/ν = {1 / nu:.4f}"), edge, "", src))
    l2c = ts.lambda2_crit(3.5)
    n_type2 = sum(has_type2(x, 3.5, f) for x in np.linspace(l2c + 0.005, 0.495, 20))
    out.append(Claim("Fig. 8: no type II bifurcation for ν = 3.5 above λ2,Crit (λ2 values of 20 with one)",
                     below(0.5, "none for 3 < ν ≤ 4"), float(n_type2), "", "ch. III Fig. 7A, 8"))
    n_missing = sum(ts.symmetric_bifurcation(170.0, x, nu) is None for x in (0.2, 0.3, 0.42, 0.49)
                    for nu in (1.0, 2.0))
    out.append(Claim("type I: a bifurcation always exists for λ2 < 1/2 (φ0 = 170°, λ2 0.2–0.49, ν 1 and 2: cases "
                     "without one)", below(0.5, "always"), float(n_missing), "", "ch. III Results 4.1"))

    def poles(l2, nu=1.0):
        p0 = f(PB, l2, nu)
        return float(np.sum((np.abs(p0[:-1]) > 1e4) & (np.sign(p0[:-1]) != np.sign(p0[1:]))))
    out += [Claim("Eq. A10: φ0(φB) has one pole for λ2 ≥ 1/2 (λ2 = 0.55, poles counted)", exact(1.0, 0.5, "one pole"),
                  poles(0.55), "", "ch. III Results 4.1, property 2"),
            Claim("Eq. A10: no pole for λ2 < 1/2 (λ2 = 0.45)", exact(0.0, 0.5, "none"), poles(0.45), "",
                  "ch. III Results 4.1, property 2")]
    most = 0
    for l2 in np.linspace(0.05, 0.49, 12):
        for nu in np.linspace(0.25, 3.9, 12):
            d = np.diff(f(PB, l2, nu))
            most = max(most, int(np.sum(np.sign(d[1:]) != np.sign(d[:-1]))))
    out.append(Claim("Eq. A10: at most two local extremes in 0 ≤ φB ≤ 180° (largest count over λ2 < 1/2, ν < 4)",
                     below(2.5, "0, 1 or 2"), float(most), "", "ch. III Results 4.1, property 3"))
    return out


def crit_loss(nus):
    """Fig. 7C: the loss Δλ_B = λ_B,II − λ_B,I in translational working range at λ2 = λ2,Crit(ν) when φ0 passes
    φ0,Crit (± 0.9°, the thesis's 1.8° step).  Returns an array of the losses (NaN where undefined)."""
    from leglab.analytic import threeseg as ts
    out = []
    for nu in nus:
        try:
            l2, _, p0 = ts.critical_nominal_angle(float(nu))
        except ValueError:
            out.append(np.nan)
            continue
        if not 0.9 < p0 < 179.1:
            out.append(np.nan)
            continue
        b1, b2 = ts.symmetric_bifurcation(p0 - 0.9, l2, nu), ts.symmetric_bifurcation(p0 + 0.9, l2, nu)
        out.append(np.nan if b1 is None or b2 is None else
                   float(ts.symmetric_leg_length(b2, l2) - ts.symmetric_leg_length(b1, l2)))
    return np.array(out)


def working_range_claims() -> list:
    """Figs. 2, 5C/D, 7, 9 and the Discussion: working ranges of symmetric loading."""
    from leglab.analytic import threeseg as ts
    src = "ch. III Results"
    nus = np.arange(0.2, 2.95, 0.01)
    loss = crit_loss(nus)
    k = int(np.nanargmax(loss))
    at175 = float(loss[int(np.argmin(np.abs(nus - 1.75)))])
    out = [Claim("Fig. 7C: the largest loss Δλ_B of translational working range at the inset of type II",
                 printed("0.25"), float(loss[k]), "", "ch. III Fig. 8 caption",
                 f"φ0,Crit ± 0.9° at λ2 = λ2,Crit(ν) (the thesis's 1.8° step); at ν = 1.75 the loss is {at175:.3f}",
                 figure=FIGURES["fig7_critical"].file),
           Claim("Fig. 7C: the ν of that largest loss", printed("1.75"), float(nus[k]), "", "ch. III Fig. 8 caption",
                 "see the loss's claim", grid="ν grid 0.01", figure=FIGURES["fig7_critical"].file)]

    def lam_b(l2, nu, lam0=0.94):
        phi0 = brentq(lambda p: float(ts.symmetric_leg_length(p, l2)) - lam0, 1.0, 179.9)
        pb = ts.symmetric_bifurcation(phi0, l2, nu)
        return None if pb is None else float(ts.symmetric_leg_length(pb, l2))
    b111, b255, b255_2 = lam_b(1 / 3, 1.0), lam_b(5 / 12, 1.0), lam_b(5 / 12, 2.0)
    out += [Claim("Fig. 2B: the 2:5:5 design bifurcates at a shorter leg than 1:1:1 (λ_B, 2:5:5 minus 1:1:1, "
                  "λ0 = 0.94, ν = 1)", below(0.0, "shifted to smaller leg lengths"),
                  None if None in (b111, b255) else b255 - b111, "", src + " 2, Fig. 2", figure=FIGURES["fig2_map"].file),
            Claim("Fig. 2C: ν = 2 bifurcates at a shorter leg than ν = 1 (λ_B difference, 2:5:5, λ0 = 0.94)",
                  below(0.0, "shifted to smaller leg lengths"), None if None in (b255, b255_2) else b255_2 - b255, "",
                  src + " 2, Fig. 2", figure=FIGURES["fig2_map"].file)]
    # Fig. 5C, D: where quadratic torques gain most working range over linear ones
    l2s, phis = np.linspace(0.1, 0.49, 40), np.linspace(100.0, 179.0, 80)
    gain = np.array([[ts.symmetric_working_range(p, l2, 2.0)[1] - ts.symmetric_working_range(p, l2, 1.0)[1]
                      for p in phis] for l2 in l2s])
    i, j = np.unravel_index(int(np.argmax(gain)), gain.shape)
    out += [Claim("Fig. 5C/D: λ2 of the largest gain of ν = 2 over ν = 1 in working range", span(0.3, 0.5),
                  float(l2s[i]), "", "ch. III Fig. 5 caption", grid="λ2 grid 0.01"),
            Claim("Fig. 5C/D: nominal leg length λ0 there", above(0.8, "λ0 > 0.8"),
                  float(ts.symmetric_leg_length(phis[j], l2s[i])), "", "ch. III Fig. 5 caption", grid="φ0 grid 1°")]
    w1, w2 = ts.maximal_working_range(0.42, 1.0)[1], ts.maximal_working_range(0.42, 2.0)[1]
    out.append(Claim("ν 1 → 2 enhances the working range significantly (maximal Δλ, λ2 = 0.42; 'significantly' "
                     "read as > 10 %)", above(10.0, "significantly enhanced"), 100 * (w2 / w1 - 1), "%", src + " 4.1"))
    seq = [ts.maximal_working_range(0.42, nu) for nu in (1.0, 1.5, 2.0, 3.0)]
    out += [Claim("Fig. 9: with increasing ν the maximal working range grows (smallest step, ν = 1, 1.5, 2, 3, "
                  "λ2 = 0.42)", above(0.0, "higher values"), min(b[1] - a[1] for a, b in zip(seq, seq[1:])), "",
                  "ch. III Fig. 9", figure=FIGURES["fig9_workrange"].file),
            Claim("Fig. 9: with increasing ν the optimal nominal angle φ0,MAX grows (smallest step)",
                  above(0.0, "higher values"), min(b[0] - a[0] for a, b in zip(seq, seq[1:])), "°", "ch. III Fig. 9",
                  figure=FIGURES["fig9_workrange"].file)]
    seq = [ts.maximal_working_range(l2, 2.0)[1] for l2 in (0.25, 0.3, 0.35, 0.4, 0.45)]
    out.append(Claim("Fig. 9: a longer middle segment gives a larger maximal working range (smallest step, λ2 = "
                     "0.25–0.45, ν = 2)", above(0.0, "higher"), min(b - a for a, b in zip(seq, seq[1:])), "",
                     "ch. III Fig. 9", figure=FIGURES["fig9_workrange"].file))
    tr, an = ts.maximal_working_range(0.42, 2.0, "translational")[0], ts.maximal_working_range(0.42, 2.0, "angular")[0]
    out.append(Claim("Fig. 9: the translational optimum needs a lower nominal angle than the angular one (φ0,MAX "
                     "angular minus translational, λ2 = 0.42, ν = 2)", above(0.0, "slightly lower"), an - tr, "°",
                     "ch. III Fig. 9", figure=FIGURES["fig9_workrange"].file))
    lo, hi = ts.lambda2_crit(2.0), ts.lambda2_crit(1.0)
    out.append(Claim("Discussion: the human λ2 ≈ 0.42 lies where type II threatens for 1 ≤ ν ≤ 2 (distance of 0.42 "
                     "inside [λ2,Crit(2), λ2,Crit(1)])", above(0.0, "about the region"), min(0.42 - lo, hi - 0.42), "",
                     "ch. III Discussion"))
    return out


def fig10a_claim(lambda1s) -> Claim:
    """Fig. 10A: the general solver (Q = 0, grad Q = 0, R_C free), started 3-9° off the closed form and at R_C = 0.7 or
    1.3 R_λ (never at the answer), finds the symmetric bifurcation of Eq. A10 for every R_λ.  Per design the converged
    solution nearest the symmetric axis counts; a design with no converged start makes the claim fail."""
    from leglab.analytic import threeseg as ts
    worst, failed, n = 0.0, 0, 0
    for phi0 in (130.0, 150.0, 170.0):
        pb = ts.symmetric_bifurcation(phi0, 0.42, 2.0)
        for l1 in lambda1s:
            n += 1
            d = ts.LegDesign(float(l1), 0.42, 1.0 - float(l1) - 0.42)
            found = [x for dg in (3.0, 6.0, 9.0) for rc in (0.7, 1.3)
                     if (x := ts.solve_bifurcation(d, math.radians(phi0), math.radians(phi0), 2.0,
                                                   [math.radians(pb + dg), math.radians(pb + dg - 1.0),
                                                    rc * d.r_lambda])) is not None]
            if not found:
                failed += 1
                continue
            x = min(found, key=lambda y: abs(y[0] - y[1]))
            worst = max(worst, abs(math.degrees(x[0]) - pb), abs(math.degrees(x[1]) - pb))
    return Claim("Fig. 10A: with R_C = R_λ the bifurcation angle does not depend on R_λ (largest difference of the "
                 "general solver from Eq. A10)", exact(0.0, 0.01, "independent of R_λ"), None if failed else worst,
                 "°", "ch. III Fig. 10A", f"designs × φ0 without a converged start: {failed} of {n} (6 starts each, "
                 "3–9° off the closed form)", figure=FIGURES["fig10a_rlambda"].file, absent="not reproduced")


def fig10b_claim(nus) -> Claim:
    """Fig. 10B: the ν above which the working range at φ0 = 170° extends (2:5:5, R_C = R_λ), from Q = 0 paths
    traced from a nominal ankle angle 0.5° below the knee's (the oblique branch side)."""
    from leglab.analytic import threeseg as ts
    d = ts.HUMAN
    ranges = []
    for nu in nus:
        p = ts.shortening_path(d, ts.Springs(math.radians(169.5), math.radians(170.0), d.r_lambda, float(nu)))
        dev = np.degrees(np.abs(p.phi12 - p.phi23))
        k = np.flatnonzero(dev > 10.0)
        ranges.append(float(p.length[0] - (p.length[k[0]] if k.size else p.length[-1])))
    j = int(np.argmax(np.diff(ranges)))
    return Claim("Fig. 10B: the ν above which the working range at φ0 = 170° extends (largest increase of the "
                 "quasi-symmetric shortening, |φ12 − φ23| ≤ 10°, traced Q = 0 paths)", printed("1.7"),
                 0.5 * (nus[j] + nus[j + 1]), "", "ch. III Fig. 10B",
                 "the closed form agrees with the traced paths (jump between ν = 1.9 and 2.0 where φ0,Crit(ν) passes "
                 "170°, Tab. 2: 171° at ν = 2); the thesis's 1.7 is not found for λ2 = 5/12",
                 grid=f"ν grid {nus[1] - nus[0]:.2g}", figure=FIGURES["fig10b_nu"].file)


def map_claims(maps1, maps2, g, grid_note: str) -> list:
    """Fig. 11: the asymmetric working-range maps for ν = 1 (``maps1``) and ν = 2 (``maps2``) on the grid ``g``."""
    from leglab.analytic import threeseg as ts
    fig, src = FIGURES["fig11_maps"].file, "ch. III Fig. 11, Results 4.2"
    out = []
    p12, p23 = np.meshgrid(g, g)  # maps are (phi23, phi12)
    for nu, m in ((1.0, maps1), (2.0, maps2)):
        dl = np.nan_to_num(m["dlambda"], nan=-1.0)
        i, j = np.unravel_index(int(np.argmax(dl)), dl.shape)
        out.append(Claim(f"Fig. 11: ν = {nu:g}: the optimum flexes the ankle more than the knee (φ23⁰ − φ12⁰ at the "
                         "largest Δλ)", above(0.0, "ankle more flexed"), float(g[i] - g[j]), "°", src, grid=grid_note,
                         figure=fig))
        if nu == 2.0:
            out += [Claim("Fig. 11B: ν = 2: nominal ankle angle of the optimum", about(120.0, "≈ 120°"), float(g[j]),
                          "°", src, grid=grid_note, figure=fig),
                    Claim("Fig. 11B: ν = 2: nominal knee angle of the optimum", about(160.0, "≈ 160°"), float(g[i]),
                          "°", src, grid=grid_note, figure=fig),
                    Claim("Fig. 11D: ν = 2: stiffness ratio R_C at the optimum", about(0.8, "≈ 0.8"),
                          float(m["r_c"][i, j]), "", src, grid=grid_note, figure=fig)]
            region = (p23 >= 120.0) & (p12 >= 90.0) & (p12 <= 140.0)
            kk = np.unravel_index(int(np.argmin(np.where(region, dl, np.inf))), dl.shape)
            out.append(Claim("Fig. 11B: ν = 2: Δλ > 0.6 for knee angles above about 120° and ankle angles 90–140° "
                             "(smallest Δλ there)", above(0.6, "> 0.6"), float(np.min(dl[region])), "", src,
                             f"smallest at φ12⁰ = {g[kk[1]]:g}°, φ23⁰ = {g[kk[0]]:g}° (near the symmetric axis, "
                             "where Fig. 5's range applies)", grid=grid_note, figure=fig))
    a = ts.asymmetric_working_range(ts.HUMAN, 120.0, 150.0, 1.0)
    b = ts.asymmetric_working_range(ts.HUMAN, 120.0, 165.0, 1.0)
    out.append(Claim("Fig. 11A: ν = 1: the working range collapses when φ23⁰ exceeds φ23,Crit = 156.4° (Δλ at "
                     "(120°, 165°) / at (120°, 150°); 'dramatically' read as < 0.5)", below(0.5, "dramatically "
                     "reduced"), None if not (a and b) else b["dlambda"] / a["dlambda"], "", src,
                     "" if not (a and b) else f"Δλ = {a['dlambda']:.3f} (R_C {a['r_c']:.2f}) at 150° and "
                     f"{b['dlambda']:.3f} (R_C {b['r_c']:.2f}) at 165°: with R_C free the general solver finds a "
                     "quasi-symmetric bifurcation beyond φ23,Crit"))
    sym = ts.asymmetric_working_range(ts.HUMAN, 140.0, 140.0, 2.0)
    ref = ts.symmetric_working_range(140.0, ts.HUMAN.lambda2, 2.0)[1]
    out += [Claim("Fig. 11: on the symmetric axis R_C = R_λ = 0.4 (general solver at φ12⁰ = φ23⁰ = 140°, ν = 2)",
                  exact(0.4, 1e-3, "R_C = 0.4"), None if not sym else sym["r_c"], "", src),
            Claim("Fig. 11: on the symmetric axis the working range is Fig. 5's (general solver minus Eq. A10)",
                  exact(0.0, 1e-3, "corresponds to Fig. 5C, D"), None if not sym else sym["dlambda"] - ref, "", src)]
    for nu, stated, words in ((2.0, above(45.0, "R_Δφ > 45°"), "reduces"),
                              (1.0, below(45.0, "an increased asymmetry"), "increases")):
        w = ts.asymmetric_working_range(ts.HUMAN, 130.0, 150.0, nu)
        out.append(Claim(f"Fig. 11{'F' if nu == 2 else 'E'}: ν = {nu:g}: loading {words} the asymmetry of "
                         "φ12⁰ = 130° < φ23⁰ = 150° (angle of leg shortening α_Δφ)", stated,
                         None if not w else w["alpha_dphi_deg"], "°", src))
    return out


def biarticular_claim() -> Claim:
    """Fig. 2D: a biarticular spring (c13 = 0.05 c23, ν = 1, 2:5:5, symmetric nominal angles at λ0 = 0.94) and the
    bifurcation's leg length, from the traced Q = 0 path (the bifurcation where grad Q reverses)."""
    from leglab.analytic import threeseg as ts
    from leglab.analytic.threeseg.statics import Springs, shortening_path
    d = ts.HUMAN
    phi0 = math.radians(brentq(lambda p: float(ts.symmetric_leg_length(p, d.lambda2)) - 0.94, 1.0, 179.9))
    ends = []
    for c13 in (0.0, 0.05):
        path = shortening_path(d, Springs(phi0, phi0, r_c=d.r_lambda, nu=1.0, c13=c13))
        ends.append(float(path.length[-1]) if path.ended_at_bifurcation else None)
    ok = None not in ends
    return Claim("Fig. 2D: a biarticular spring (c13 = 0.05 c23) leaves the bifurcation where it is (|λ_B with − "
                 "without|, 2:5:5, ν = 1, λ0 = 0.94; 'not influenced' read as below 0.01)", below(0.01, "not "
                 "influenced"), abs(ends[1] - ends[0]) if ok else None, "", "ch. III Results 2",
                 "" if not ok else f"λ_B = {ends[0]:.3f} without and {ends[1]:.3f} with the spring: on the symmetric "
                 "path the spring exerts no torque (Δφ12 = Δφ23), but its stiffness adds to the asymmetric mode "
                 "whose softening is the bifurcation", figure=FIGURES["fig2_map"].file)


def focus_claim() -> Claim:
    """Results 3: a type (3) focus (a joint on the leg's line of action at its nominal angle) lies on Q = 0 for any
    other nominal angle, R_C and ν; in leglab's torque equilibrium that is an identity of Eq. 5, shown by |Q| there."""
    from leglab.analytic import threeseg as ts
    from leglab.analytic.threeseg.statics import Springs, h_zero_lines, q_function
    d = ts.HUMAN
    p12 = math.radians(130.0)
    p23 = float(h_zero_lines(d, np.array([p12]))[0][0])
    worst = max(abs(float(q_function(d, Springs(p12, math.radians(b), r_c=rc, nu=nu), p12, p23)))
                for b in (140.0, 160.0, 175.0) for rc in (0.2, 0.4, 1.0) for nu in (1.0, 2.0))
    return Claim("Results 3: the focus where the ankle lies on the leg axis at its nominal angle attracts the Q = 0 "
                 "solutions of any knee angle, R_C and ν (largest |Q| there over 18 settings)", exact(0.0, 1e-9,
                 "no influence"), worst, "", "ch. III Results 3", construction="Eq. 5 vanishes identically where "
                 "h1 = 0 and M12 = 0 (the thesis's own argument)", figure=FIGURES["fig3_hlines"].file)


def proportional_claims(maps1, maps2, g, grid_note: str) -> list:
    """Fig. 11C, D: the R_C adjustment against the difference of the nominal angles, from the ν = 1 and ν = 2 maps
    (``working_range_map`` dicts on the grid ``g``): about proportional, and scaling with the exponent."""
    from leglab.analytic import threeseg as ts
    p12, p23 = np.meshgrid(g, g)
    slopes, prop = {}, []
    for nu, m in ((1.0, maps1), (2.0, maps2)):
        ok = np.isfinite(m["dlambda"]) & np.isfinite(m["r_c"]) & (p12 != p23)
        ok &= m["dlambda"] >= 0.5 * np.nanmax(m["dlambda"])
        x, y = np.radians(p23 - p12)[ok], (m["r_c"] / ts.HUMAN.r_lambda - 1.0)[ok]
        slopes[nu] = float(np.sum(x * y) / np.sum(x * x)) if x.size else None
        rel = None if not x.size else float(np.sqrt(np.mean((y - slopes[nu] * x) ** 2)) / np.sqrt(np.mean(y ** 2)))
        prop.append(Claim(f"ν = {nu:g}: RMS deviation of R_C / R_λ − 1 from the best line through the origin over "
                          "φ23⁰ − φ12⁰, relative to its RMS (nominal angles with at least half the map's largest Δλ; "
                          "'about' read as 10 %)", below(0.10, "about proportional"), rel, "", "ch. III Results 4.2",
                          "R_C grows monotonically but faster than linearly with the angular difference"
                          if rel is not None and rel >= 0.10 else "", grid=grid_note,
                          figure=FIGURES["fig11_maps"].file))
    src = "ch. III Results 4.2, Fig. 11C, D"
    return [
        composite("Fig. 11C/D: the more flexed joint is stiffened about in proportion to the angular difference",
                  "The more flexed joint has to be stiffened with respect to the other joint about proportional to "
                  "the angular differences between both joints (Fig. 11C, D)", prop, src),
        Claim("Fig. 11C/D: the R_C adjustment scales with the exponent (slope of R_C / R_λ − 1 over φ23⁰ − φ12⁰ at "
              "ν = 2 over ν = 1; 'scales with' read as in proportion to ν)", about(2.0, "scales with the exponent"),
              None if None in slopes.values() else slopes[2.0] / slopes[1.0], "", src,
              "the slopes are those of the lines through the origin, which miss R_C's faster-than-linear growth (the "
              "proportionality claim)", grid=grid_note, figure=FIGURES["fig11_maps"].file)]


def more_claims(maps1, maps2, g, grid_note: str, quick: bool) -> list:
    """ch. III statements beyond the tables and maps: the design that an optimal working range needs (λ2 > 0.4,
    ν > 1), bent ankles under ν = 1, the R_C adjustment (:func:`proportional_claims`), the biarticular spring
    (Fig. 2D) and the type (3) focus."""
    from leglab.analytic import threeseg as ts
    lam2 = np.array([0.25, 0.3, 0.35, 0.4, 0.42, 0.45, 0.48]) if not quick else np.array([0.3, 0.4, 0.45, 0.48])
    nus = np.array([0.75, 1.0, 1.5, 2.0, 2.5, 3.0]) if not quick else np.array([1.0, 1.5, 3.0])
    excluded = (lam2[:, None] <= 0.4) | (nus[None, :] <= 1.0)
    design = []
    for kind, unit in (("translational", "Δλ_MAX"), ("angular", "Δφ_MAX")):
        w = np.array([[ts.maximal_working_range(x, n, kind)[1] for n in nus] for x in lam2])
        design.append(Claim(f"Fig. 9: the best {kind} working range {unit} with λ2 ≤ 0.4 or ν ≤ 1 over the best of "
                            f"all designs (λ2 {lam2[0]:g}–{lam2[-1]:g}, ν {nus[0]:g}–{nus[-1]:g}; 'optimum' read as "
                            "within 10 %)", below(0.9, "necessary"), float(np.nanmax(w[excluded]) / np.nanmax(w)), "",
                            "ch. III Discussion", grid=f"λ2 × ν grid {lam2.size} × {nus.size}",
                            figure=FIGURES["fig9_workrange"].file))
    bent = [ts.asymmetric_working_range(ts.HUMAN, a, b, 1.0) for a in (80.0, 90.0, 95.0) for b in (110.0, 130.0, 150.0)]
    angles = [w["alpha_dphi_deg"] for w in bent if w]
    src = "ch. III Results 4.2, Fig. 11C, D"
    return [
        composite("Fig. 9: an optimal working range needs λ2 > 0.4 and ν > 1", "To reach an optimum angular or "
                  "translational working range relative middle segment lengths higher than 0.4 and exponents of the "
                  "torque characteristic larger than one are necessary (Fig. 9)", design, "ch. III Discussion"),
        Claim("Fig. 11E: ν = 1: only clearly bent ankles (φ12⁰ 80–95°, φ23⁰ 110–150°) shorten with α_Δφ above 45° "
              "(smallest α_Δφ there)", above(45.0, "higher than 45°"), min(angles) if len(angles) == len(bent)
              else None, "°", src, figure=FIGURES["fig11_maps"].file),
        *proportional_claims(maps1, maps2, g, grid_note),
        biarticular_claim(),
        focus_claim(),
    ]


def run(out: Path, quick: bool, sec) -> None:
    from leglab.analytic import threeseg as ts
    from leglab.outputs import figures
    claims, tables = table_claims()
    sec.claims += claims
    sec.tables += tables
    figures.threeseg_fig3(sec.figure(FIGURES["fig3_hlines"], out))
    figures.threeseg_fig5(sec.figure(FIGURES["fig5_phi0_phib"], out))
    figures.threeseg_fig6_8(sec.figure(FIGURES["figs6_8_regions"], out), n=40 if quick else 100)
    for c in region_claims():
        c.figure = FIGURES["figs6_8_regions"].file
        sec.claims.append(c)
    figures.threeseg_fig4(sec.figure(FIGURES["fig4_designs"], out), n=30 if quick else 60)
    lambda1s = np.linspace(0.12, 0.45, 4 if quick else 12)
    figures.threeseg_fig10a(sec.figure(FIGURES["fig10a_rlambda"], out), lambda1s=lambda1s)
    sec.claims.append(fig10a_claim(lambda1s))
    nus = np.arange(1.0, 2.61, 0.1 if quick else 0.05)
    figures.threeseg_fig10b(sec.figure(FIGURES["fig10b_nu"], out), lambda2=ts.HUMAN.lambda2, nus=nus)
    sec.claims.append(fig10b_claim(nus))
    figures.threeseg_fig7(sec.figure(FIGURES["fig7_critical"], out))
    figures.threeseg_fig2(sec.figure(FIGURES["fig2_map"], out))
    grid = np.linspace(0.2, 0.49, 8) if quick else np.linspace(0.2, 0.49, 16)
    figures.threeseg_working_range_curves(grid, (1.0, 1.5, 2.0, 3.0), sec.figure(FIGURES["fig9_workrange"], out))
    note = f"nominal-angle grid {15 if quick else 5}°"
    wr = working_range_claims()
    sec.claims += wr
    g = np.arange(100.0, 176.0, 15.0 if quick else 5.0)
    maps1, maps2 = ts.working_range_map(ts.HUMAN, 1.0, g, g), ts.working_range_map(ts.HUMAN, 2.0, g, g)
    figures.threeseg_asymmetric_maps(g, g, {1.0: maps1, 2.0: maps2}, sec.figure(FIGURES["fig11_maps"], out),
                                     title="2:5:5 (ch. III Fig. 11)")
    sec.claims += map_claims(maps1, maps2, g, note)
    sec.claims += more_claims(maps1, maps2, g, note, quick)
    sec.claims += [
        Claim("a heel pad deformation of about 1 cm corresponds to full knee extension from about 165°",
              about(165.0, "about 165°"), None, "°", "ch. III Discussion",
              "leglab's three-segment leg has no heel pad (a missing capability)")]
    sec.claims = grouped(sec.claims, GROUPS)
