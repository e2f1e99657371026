"""``leglab reproduce``: the thesis's tables and figures beside leglab's, with a scorecard.

Each section runs the model studies of one chapter, draws its figures (PNG, the thesis's stated numbers annotated
where the thesis gives them) and scores its claims: claim, thesis value, leglab value, the band that counts as
reproduced, and a verdict (``reproduced``: inside the band; ``close``: inside the band widened by half its width on
each side; ``not reproduced``; ``not comparable``: leglab has no value or the thesis gives no number), with the
documented reason for every miss.  The report (``index.md``, ``index.html``, ``scorecard.json``, the PNGs) is built
in a temporary folder and moved into place at the end, so an interrupted run leaves the previous report intact.

Thesis values are transcribed from the thesis (chapter and figure/table named with each claim); leglab values are
computed here, none copied.  Sections: ``vsb`` (the Van Soest & Bobbert squat jump the muscle model rests on),
``ch2`` (spring-mass models), ``ch3`` (three-segment spring leg), ``ch4`` (two-segment leg with one Hill muscle),
``ch5`` (the long jumper).  ``quick`` uses coarse grids (the test suite runs it).
"""
from __future__ import annotations

import html
import json
import math
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from leglab.results import jsonable

SECTIONS = ("vsb", "ch2", "ch3", "ch4", "ch5")
TITLES = {"vsb": "Van Soest & Bobbert squat jump (the muscle model's foundation)",
          "ch2": "Chapter II: spring-mass models", "ch3": "Chapter III: three-segment spring leg",
          "ch4": "Chapter IV: two-segment leg with one Hill-type knee extensor",
          "ch5": "Chapter V: the long jumper in MuJoCo"}
VERDICTS = ("reproduced", "close", "not reproduced", "not comparable")


@dataclass
class Claim:
    """One scored claim.  ``lo``/``hi``: the band that counts as reproduced (same unit as ``value``)."""

    claim: str
    thesis: str
    value: float | None
    lo: float | None
    hi: float | None
    unit: str = ""
    source: str = ""
    reason: str = ""
    absent: str = "not comparable"   # the verdict when leglab has no value (e.g. no active peak at all)
    verdict: str = ""

    def __post_init__(self):
        self.verdict = verdict(self.value, self.lo, self.hi) if self.value is not None else self.absent
        if self.verdict == "reproduced":
            self.reason = ""


def verdict(value, lo, hi) -> str:
    """reproduced / close / not reproduced / not comparable (see the module docstring)."""
    if value is None or lo is None or hi is None or not math.isfinite(value):
        return "not comparable"
    if lo <= value <= hi:
        return "reproduced"
    half = 0.5 * (hi - lo) if hi > lo else 0.05 * max(abs(hi), 1e-12)
    return "close" if lo - half <= value <= hi + half else "not reproduced"


@dataclass
class Section:
    key: str
    claims: list = field(default_factory=list)
    figures: list = field(default_factory=list)   # (file name, caption)
    tables: list = field(default_factory=list)    # (title, markdown table)
    seconds: float = 0.0


def _band(center, rel=None, abs_=None):
    d = abs(center) * rel if rel is not None else abs_
    return center - d, center + d


# ---- sections ------------------------------------------------------------------------------------------
def _vsb(out: Path, quick: bool, sec: Section):
    from leglab.jumpers import squatjump
    from leglab.outputs import render
    kw = squatjump.reference_inputs("casius2013")
    r = squatjump.simulate(**kw)
    sec.figures.append(("vsb_squat_grf.png", "Squat jump (Casius reference inputs): ground reaction force"))
    render.grf_figure(r, out / "vsb_squat_grf.png", title="VSB squat jump, casius2013 inputs",
                      peaks={"peak Fy (published 2173 N at 89 ms)": (r.peak_grf_y, r.peak_grf_y_time)})
    src = "VSB reference (Casius), docs/provenance.md"
    sec.claims += [
        Claim("take-off time", "0.287 s", r.takeoff_time, *_band(0.287, abs_=0.001), "s", src),
        Claim("take-off COM height", "1.138 m", r.takeoff_com[1], *_band(1.138, abs_=0.002), "m", src),
        Claim("take-off vertical velocity", "2.585 m/s", r.takeoff_velocity[1], *_band(2.585, abs_=0.01), "m/s", src),
        Claim("apex height", "1.479 m", r.apex_height, *_band(1.479, abs_=0.002), "m", src),
        Claim("peak vertical GRF", "2173 N", r.peak_grf_y, *_band(2173.0, rel=0.01), "N", src),
    ]


def _ch2(out: Path, quick: bool, sec: Section):
    from leglab.analytic import springmass as sm
    from leglab.outputs import figures, render
    n = 8 if quick else 36
    alphas, ks = np.linspace(30, 85, n), np.linspace(4e3, 40e3, n)
    ex = "serial" if quick else "process"
    simple = sm.sweep("simple", alpha0_deg=alphas, k=ks, v0=8.2, executor=ex)
    figures.sweep_figure(simple, out / "ch2_fig5_simple.png")
    sec.figures.append(("ch2_fig5_simple.png", "Fig. 5 A–C (simple spring-mass model, v0 = 8.2 m/s): distance, leg "
                                               "shortening and force over stiffness and angle of attack"))
    leng = sm.sweep("lengthening", alpha0_deg=alphas, k=ks, v0=8.2, executor=ex)
    figures.sweep_figure(leng, out / "ch2_fig5_lengthening.png")
    sec.figures.append(("ch2_fig5_lengthening.png", "Fig. 5 D–F (spring-mass model with leg lengthening)"))
    m = 4 if quick else 12
    two = sm.sweep("twomass", alpha0_deg=np.linspace(40, 80, m), k=np.linspace(5e3, 40e3, m), v0=8.2, executor=ex)
    figures.sweep_figure(two, out / "ch2_fig5_twomass.png")
    sec.figures.append(("ch2_fig5_twomass.png", "Fig. 5 G–I (two-mass model with the wobbling mass)"))
    simple_r = sm.simulate("simple")
    render.grf_figure(simple_r, out / "ch2_fig4b_simple.png", title="simple spring-mass model, Tab. 1 stiffness "
                      "(ch. II Fig. 4B)", bands={"passive 4–8 kN (exp.)": (4000, 8000)})
    sec.figures.append(("ch2_fig4b_simple.png", "Fig. 4B: GRF of the simple spring-mass model: no passive peak"))
    from leglab.studies.analysis import grf_peaks
    passive, _ = grf_peaks(simple_r.t, simple_r.grf[:, 1], simple_r.contact_time)
    sec.claims.append(Claim("Fig. 4B: the simple spring-mass model has no passive peak (1 = none)", "none",
                            float(passive.value is None), 0.5, 1.5, "", "ch. II Fig. 4B"))
    lr = sm.simulate("lengthening")
    render.grf_figure(lr, out / "ch2_fig6a_lengthening.png", title="spring-mass model with leg lengthening "
                      "(ch. II Fig. 6A)", bands={"passive 4–8 kN (exp.)": (4000, 8000)})
    sec.figures.append(("ch2_fig6a_lengthening.png", "Fig. 6A: GRF of the spring-mass model with leg lengthening "
                                                     "(no passive peak)"))
    r = sm.simulate("twomass")
    render.grf_figure(r, out / "ch2_fig8a_twomass.png", title="two-mass model, Tab. 1 means (ch. II Fig. 8A)",
                      bands={"passive 4–8 kN (exp.)": (4000, 8000), "active 2.5–4.5 kN": (2500, 4500)})
    sec.figures.append(("ch2_fig8a_twomass.png", "Fig. 8A: GRF of the two-mass model with the Tab. 1 mean values"))
    sec.claims += [
        Claim("simple model: minimal stiffness for the optimum (99 % of the sweep maximum)", "about 10 kN/m",
              simple.minimal_stiffness / 1e3, 8.0, 12.0, "kN/m", "ch. II Fig. 5, Results",
              "the grid (coarse in --quick) sets the resolution"),
        Claim("two-mass model: passive peak", "4–8 kN (experiment, within 30–40 ms)", r.passive_peak / 1e3, 4.0, 8.0,
              "kN", "ch. II Fig. 8, Tab. 1",
              "the fitted Tab. 1 parameters give a short, high impact; the experiment's mean peak is the band"),
        Claim("two-mass model: active peak", "2.5–4.5 kN", r.active_peak / 1e3, 2.5, 4.5, "kN", "ch. II Fig. 8"),
        Claim("two-mass model: share of the vertical impulse in the passive peak", "about 25 %",
              100 * r.passive_momentum_share, 20.0, 30.0, "%", "ch. II Results",
              "the impulse split depends on where the passive peak is cut off (leglab: at the following minimum)"),
        Claim("two-mass model: jump distance", "5.49 m (mean of the jumps)", r.distance, *_band(5.49, abs_=0.15), "m",
              "ch. II Tab. 1"),
    ]


def _ch3(out: Path, quick: bool, sec: Section):
    from leglab.analytic import threeseg as ts
    from leglab.outputs import figures
    tab1 = {1.0: (90.0, 0.0), 1.25: (126.9, 36.9), 1.5: (138.2, 48.1), 2.0: (150.0, 58.8), 2.5: (156.4, 65.1),
            3.0: (160.5, 70.1), 10.0: (174.3, 81.2)}
    rows = ["| λ2/λ1 | φ23,Crit leglab | thesis | φ12,Ref leglab | thesis |", "|---|---|---|---|---|"]
    for ratio, (p23, p12) in tab1.items():
        a, b = ts.knee_critical_angle(ratio)
        rows.append(f"| {ratio:g} | {a:.1f}° | {p23}° | {b:.1f}° | {p12}° |")
        sec.claims.append(Claim(f"Tab. 1: φ23,Crit for λ2/λ1 = {ratio:g}", f"{p23}°", a, *_band(p23, abs_=0.1), "°",
                                "ch. III Tab. 1"))
        sec.claims.append(Claim(f"Tab. 1: φ12,Ref for λ2/λ1 = {ratio:g}", f"{p12}°", b, *_band(p12, abs_=0.5), "°",
                                "ch. III Tab. 1", "the minimum of the h3 = 0 line is flat to 0.05° over several degrees "
                                                  "of φ12, so its location is ill-conditioned"))
    sec.tables.append(("Tab. 1: critical knee angle and reference angle", "\n".join(rows)))
    tab2 = {0.5: (0.483, 36.7, 100.8), 1.0: (0.464, 54.7, 135.8), 1.5: (0.442, 71.6, 157.5), 2.0: (0.414, 90.0, 171.0),
            2.5: (0.380, 114.1, 178.2)}
    rows = ["| ν | λ2,Crit leglab / thesis | φB,Crit leglab / thesis | φ0,Crit leglab / thesis |", "|---|---|---|---|"]
    for nu, (l2, pb, p0) in tab2.items():
        c = ts.critical_nominal_angle(nu)
        rows.append(f"| {nu:g} | {c[0]:.3f} / {l2} | {c[1]:.1f}° / {pb}° | {c[2]:.1f}° / {p0}° |")
        sec.claims += [Claim(f"Tab. 2: λ2,Crit for ν = {nu:g}", f"{l2}", c[0], *_band(l2, abs_=0.001), "",
                             "ch. III Tab. 2"),
                       Claim(f"Tab. 2: φ0,Crit for ν = {nu:g}", f"{p0}°", c[2], *_band(p0, abs_=0.1), "°",
                             "ch. III Tab. 2")]
    sec.tables.append(("Tab. 2: type II bifurcation", "\n".join(rows)))
    figures.threeseg_fig3(out / "ch3_fig3_hlines.png")
    sec.figures.append(("ch3_fig3_hlines.png", "Fig. 3A, B: the h1 = 0 and h3 = 0 lines for several segment ratios"))
    figures.threeseg_fig5(out / "ch3_fig5_phi0_phib.png")
    sec.figures.append(("ch3_fig5_phi0_phib.png", "Fig. 5: nominal angle against bifurcation angle, symmetric loading"))
    type2, l2s, nus = figures.threeseg_fig6_8(out / "ch3_figs6_8_regions.png", n=30 if quick else 80)
    sec.figures.append(("ch3_figs6_8_regions.png", "Figs. 6, 8: extremes of φ0(φB) over (λ2, ν) and the region of "
                                                   "type II bifurcations"))
    # the type II region starts at lambda2,Crit(nu) (Eq. A13): its left edge per nu row, in grid cells
    step = l2s[1] - l2s[0]
    gaps = [abs(l2s[np.flatnonzero(row)[0]] - ts.lambda2_crit(float(nu))) / step
            for row, nu in zip(type2, nus) if row.any()]
    sec.claims.append(Claim("Fig. 8: the type II region begins at λ2,Crit(ν) (largest gap over the ν rows, in grid "
                            "cells of λ2)", "boundary λ2,Crit(ν)", float(max(gaps)) if gaps else None, 0.0, 1.0, "",
                            "ch. III Fig. 8, Eq. A13"))
    figures.threeseg_fig4(out / "ch3_fig4_designs.png", n=30 if quick else 60)
    sec.figures.append(("ch3_fig4_designs.png", "Fig. 4A: the segment-length design triangle, coloured by φ23,Crit"))
    worst = figures.threeseg_fig10a(out / "ch3_fig10a_rlambda.png", lambda1s=np.linspace(0.12, 0.45, 4 if quick else 12))
    sec.figures.append(("ch3_fig10a_rlambda.png", "Fig. 10A: the bifurcation angle does not depend on R_λ under "
                                                  "stiffness equilibrium (general solver vs Eq. A10)"))
    sec.claims.append(Claim("Fig. 10A: with R_C = R_λ the bifurcation angle is independent of R_λ (largest "
                            "difference of the general solver from Eq. A10 over designs and φ0)", "independent",
                            worst, 0.0, 0.01, "°", "ch. III Fig. 10A"))
    _, _, nu_crit = figures.threeseg_fig10b(out / "ch3_fig10b_nu.png",
                                            nus=np.linspace(1.0, 2.6, 17 if quick else 65))
    sec.figures.append(("ch3_fig10b_nu.png", "Fig. 10B analogue: working range at φ0 = 170° against ν"))
    sec.claims.append(Claim("Fig. 10B: at φ0 = 170° the working range extends beyond a critical ν", "ν ≈ 1.7",
                            nu_crit, 1.6, 1.8, "", "ch. III Fig. 10B",
                            "leglab's value is the symmetric-loading working range of a λ2 = 0.42 leg; the thesis "
                            "follows the oblique (asymmetric) branch of its design, which leglab does not trace"))
    figures.threeseg_fig7(out / "ch3_fig7_critical.png")
    sec.figures.append(("ch3_fig7_critical.png", "Fig. 7A–C: λ2,Crit(ν), the critical nominal and bifurcation angles "
                                                 "and lengths with the working ranges Δφ,Crit and Δλ,Crit"))
    design = ts.HUMAN
    springs = [ts.Springs(math.radians(a), math.radians(b), design.r_lambda, 1.0)
               for a, b in ((130.0, 140.0), (140.0, 140.0), (140.0, 130.0))]
    figures.threeseg_configuration_map(design, springs, out / "ch3_fig2_map.png", title="2:5:5, ν = 1 (ch. III Fig. 2)")
    sec.figures.append(("ch3_fig2_map.png", "Fig. 2: configuration space of the 2:5:5 leg (ν = 1): Q = 0, h = 0 lines "
                                            "and shortening paths"))
    grid = np.linspace(0.25, 0.45, 3) if quick else np.linspace(0.2, 0.49, 12)
    figures.threeseg_working_range_curves(grid, (2.0,) if quick else (1.0, 1.5, 2.0, 3.0),
                                          out / "ch3_fig9_workrange.png")
    sec.figures.append(("ch3_fig9_workrange.png", "Fig. 9: maximal angular and translational working range against λ2"))
    g = np.arange(100.0, 176.0, 15.0 if quick else 5.0)
    maps = ts.working_range_map(design, 2.0, g, g)
    figures.threeseg_asymmetric_maps(g, g, maps, out / "ch3_fig11_maps.png", title="2:5:5, ν = 2 (ch. III Fig. 11)")
    sec.figures.append(("ch3_fig11_maps.png", "Fig. 11: working range and stiffness ratio R_C over the nominal angles"))
    w = ts.asymmetric_working_range(design, 120.0, 160.0, 2.0)
    sec.claims += [
        Claim("Fig. 11B: stiffness ratio R_C at the optimum (φ12⁰ = 120°, φ23⁰ = 160°, ν = 2)", "≈ 0.8",
              _get(w, "r_c"), 0.75, 0.85, "", "ch. III Fig. 11B"),
        Claim("Fig. 11B: working range Δλ there", "> 0.6", _get(w, "dlambda"), 0.6, 1.0, "", "ch. III Fig. 11B"),
    ]


def _get(d, key):
    v = d.get(key) if isinstance(d, dict) else None
    return None if v is None else float(v)


def _ch4(out: Path, quick: bool, sec: Section):
    from leglab.analytic import twoseg as tw
    from leglab.outputs import figures
    r = tw.simulate()
    figures.twoseg_figures(r, out / "ch4_figs2-4.png")
    sec.figures.append(("ch4_figs2-4.png", "Figs. 2–4: GRF and MTC force, CE and SE strain, work loops, power (the "
                                           "ch. IV case)"))
    sec.claims += [
        Claim("Fig. 2 case: jump distance", "6.3 m", r.distance, *_band(6.3, abs_=0.05), "m", "ch. IV Fig. 2",
              "not an independent check: the moment arm (not given in the thesis) is calibrated to this distance"),
        Claim("Fig. 2 case: take-off angle", "about 14°", r.takeoff_angle_deg, 13.0, 15.0, "°", "ch. IV Fig. 2"),
        Claim("Fig. 2 case: first force peak", "about 5 kN", r.first_peak / 1e3, 4.5, 5.5, "kN", "ch. IV Fig. 2"),
        Claim("Fig. 2 case: energy lost in contact", "about 280 J", r.energy_lost, 250.0, 310.0, "J", "ch. IV Results",
              "the PE slack of ch. IV's muscle is a choice (docs/provenance.md)"),
    ]
    base = tw.simulate(v0y=-0.4).distance
    for label, kw, thesis, (lo, hi) in (("m_MTC × 2", dict(m_mtc=8.0), "+25 %", (22.0, 28.0)),
                                        ("m_MTC × 0.5", dict(m_mtc=2.0), "−24 %", (-27.0, -21.0)),
                                        ("σ_MAX × 2", dict(sigma_max=600e3), "+35 %", (32.0, 38.0)),
                                        ("N_ECC 2.2", dict(n_ecc=2.2), "+8 %", (6.0, 10.0))):
        d = tw.simulate(v0y=-0.4, **kw).distance
        sec.claims.append(Claim(f"sensitivity of the distance to {label}", thesis, 100 * (d / base - 1), lo, hi, "%",
                                "ch. IV Results (sensitivity)"))
    a5 = np.arange(55.0, 81.0, 12.5 if quick else 2.5)
    speeds = np.arange(5.0, 12.1, 3.5 if quick else 1.0)
    figures.twoseg_fig5(out / "ch4_fig5.png", tw.speed_angle_grid(a5, speeds), a5, speeds)
    sec.figures.append(("ch4_fig5.png", "Fig. 5: distance, energy ratio and take-off angle over angle of attack and "
                                        "approach speed"))
    designs = tw.FIG6_DESIGNS if not quick else (("m_mtc", (2.0, 8.0), "m_MTC (kg)"),
                                                 ("area_ratio", (30.0, 140.0), "R_A"),
                                                 ("fibre_ratio", (0.05, 0.25), "R_l"))
    f6 = figures.twoseg_fig6(out / "ch4_fig6.png", tw.design_angle_grids(a5, designs), a5)
    sec.figures.append(("ch4_fig6.png", "Fig. 6: distance over angle of attack and muscle design (m_MTC, R_A, R_l)"))
    values, best_a, best_d = f6["fibre_ratio"]
    sec.claims.append(Claim("Fig. 6C: distance with short fibres (R_l = 0.05)", "~9 m", float(best_d[0]),
                            *_band(9.0, abs_=0.5), "m", "ch. IV Fig. 6C",
                            "the best angle of attack is searched on the grid (12.5° steps in --quick)"))
    speeds = (6.0, 9.0, 12.0) if quick else (6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0)
    alphas = np.arange(58.0, 78.1, 4.0 if quick else 1.0)
    best = []
    for v in speeds:
        d = [tw.simulate(alpha0_deg=a, v0x=v, v0y=0.0, rtol=1e-8, atol=1e-10).distance or np.nan for a in alphas]
        best.append(float(alphas[int(np.nanargmax(d))]))
    from leglab.analytic import springmass as sm
    sm_alphas = np.arange(20.0, 80.1, 4.0 if quick else 1.0)
    best_sm = []
    for v in speeds:  # the thesis's spring-mass comparison: leg stiffness 16 kN/m (ch. IV Fig. 7)
        d = [sm.simulate("simple", k=16e3, alpha0_deg=a, v0=v).distance or np.nan for a in sm_alphas]
        best_sm.append(float(sm_alphas[int(np.nanargmax(d))]))
    best_fl = []
    for v in speeds:  # the same leg with an extensor force-length relation, l_opt = 1.4 l_f (ch. IV Fig. 7, x)
        d = [tw.simulate(alpha0_deg=a, v0x=v, v0y=0.0, rtol=1e-8, atol=1e-10, fl_opt_ratio=1.4).distance or np.nan
             for a in alphas]
        best_fl.append(float(alphas[int(np.nanargmax(d))]))
    _xy_plot(speeds, best, out / "ch4_fig7_alpha_opt.png", "approach speed (m/s)", "optimal angle of attack (deg)",
             "ch. IV Fig. 7: optimal angle of attack (thesis two-segment: 65–70°, insensitive above 6 m/s)",
             band=(65, 70), extra=(best_sm, "spring-mass model, k = 16 kN/m"),
             extra2=(best_fl, "with force-length, l_opt = 1.4 l_f"))
    sec.figures.append(("ch4_fig7_alpha_opt.png", "Fig. 7: optimal angle of attack against speed: two-segment leg, "
                                                  "spring-mass model (16 kN/m), and the leg with a force-length "
                                                  "relation (ℓ_opt = 1.4 ℓ_f)"))
    sec.claims.append(Claim("Fig. 7: a force-length relation (ℓ_opt = 1.4 ℓ_f) increases the speed dependency of the "
                            "optimal angle (change over 6–12 m/s, with minus without)", "slightly increased",
                            abs(best_fl[-1] - best_fl[0]) - abs(best[-1] - best[0]), 1.0, 1e9, "°", "ch. IV Discussion"))
    sec.claims.append(Claim("Fig. 7: the spring-mass model's optimal angle of attack depends more on speed than the "
                            "two-segment leg's (change over 6–12 m/s, spring-mass minus two-segment)",
                            "constant stiffness: not robust; the muscle adapts (ch. IV Discussion)",
                            abs(best_sm[-1] - best_sm[0]) - abs(best[-1] - best[0]), 5.0, 1e9, "°", "ch. IV Fig. 7"))
    sec.claims.append(Claim("Fig. 7: optimal angle of attack, 6–12 m/s (mean)", "65–70°", float(np.mean(best)),
                            65.0, 70.0, "°", "ch. IV Fig. 7"))


def _ch5(out: Path, quick: bool, sec: Section):
    from leglab.jumpers import longjump
    from leglab.outputs import figures, render
    from leglab.physics import params
    from leglab.studies import analysis
    r = longjump.simulate()
    s = analysis.summary(r)
    stance = r.t <= r.contact_time + 0.005
    render.grf_figure(r, out / "ch5_fig3_grf.png", t_max=float(r.t[stance][-1]),
                      peaks={"passive": (s["passive_peak_N"], s["passive_peak_time_s"]),
                             "active": (s["active_peak_N"], s["active_peak_time_s"])},
                      title="long jump take-off, rigid model (thesis: passive 4–8 kN, active 2.5–4.5 kN)")
    sec.figures.append(("ch5_fig3_grf.png", "Figs. 2/3A: GRF of leglab's optimal long jump (rigid model)"))
    figures.longjump_analysis_figure(r, out / "ch5_fig3b_4_analysis.png")
    sec.figures.append(("ch5_fig3b_4_analysis.png", "Figs. 3A, 3B, 4, 5, 8: leg force against leg length, leg "
                                                    "stiffness, the GRF split into muscle and no-muscle parts, muscle "
                                                    "forces, ankle and knee rotational stiffness with R_C"))
    rc = s.get("rc_active_range")
    sec.claims.append(Claim("Fig. 8: R_C = c12/c23 during the active peak (0.3–0.9 t_C), its minimum", "well above 0.4",
                            None if not rc else float(rc[0]), 0.4, 1e9, "", "ch. V Fig. 8",
                            "stiff leg at the q → 1 bound: the knee and ankle stiffnesses change sign during contact"))
    _lengths_plot(r, out / "ch5_fig6_lengths.png")
    sec.figures.append(("ch5_fig6_lengths.png", "Fig. 6: CE and SE lengths of SOL, VAS, RF and GLM during contact"))
    w = longjump.simulate(wobbling=True)
    render.grf_figure(w, out / "ch5_wobbling_grf.png", title="long jump with wobbling masses (own optimum)",
                      bands={"passive 4–8 kN": (4000, 8000), "active 2.5–4.5 kN": (2500, 4500)},
                      t_max=w.contact_time)
    sec.figures.append(("ch5_wobbling_grf.png", "Beyond the thesis: GRF of the long jumper with wobbling masses "
                                                "(ch. V Discussion), its own optimum"))
    ratio, drift = vas_sensitivity(r, out / "ch5_fig7_vas_sensitivity.png")
    sec.figures.append(("ch5_fig7_vas_sensitivity.png", "Fig. 7: sensitivity of the VAS force pattern to ℓ_CE,OPT, "
                                                         "width, q(t), N_ECC, curvature and v_MAX (recorded ℓ_CE(t), "
                                                         "q(t) of the optimum)"))
    sec.claims.append(Claim("Fig. 7: the peak VAS force depends more on ℓ_CE,OPT, width, q and N_ECC than on G and "
                            "v_MAX (smallest change of the first four / largest of the last two, ±10 %)",
                            "yes (A–D vs E–F)", ratio, 1.0, 1e9, "", "ch. V Fig. 7"))
    sec.claims.append(Claim("Fig. 7 check: the recomputed VAS force matches the simulated F_SE − F_PE (largest "
                            "difference / F_MAX)", "(consistency)", drift, 0.0, 0.02, "", "leglab",
                            "the CE velocity is differentiated from the sampled ℓ_CE(t)"))
    rows = ["| MTC | F_MAX (N) | ℓ_CE,opt (m) | ℓ_SE,0 (m) |", "|---|---|---|---|"]
    rows += [f"| {m} | {f:.0f} | {lo:.3f} | {ls:.3f} |" for m, (f, lo, ls) in params.THESIS_MUSCLE_TABLE.items()]
    sec.tables.append(("Tab. 1: specific muscle parameters (as used; one leg)", "\n".join(rows)))
    values = longjump_target_values(r)
    for key, lo, hi, label, thesis, reason in LONGJUMP_TARGETS:
        scale = 1e-3 if key.endswith("_N") or key == "k_act_N_per_m" else 100.0 if key == "stv" else 1.0
        unit = {"distance_m": "m", "contact_time_s": "s", "passive_peak_time_s": "s", "stv": "%"}.get(
            key, "kN" if key.endswith("_N") else "kN/m" if key == "k_act_N_per_m" else "°" if "deg" in key else "")
        v = values[key]
        sec.claims.append(Claim(label, thesis, None if v is None else v * scale, lo * scale, hi * scale, unit,
                                "ch. V Results", reason, absent="not reproduced"))


def vas_sensitivity(result, path):
    """Ch. V Fig. 7: the VAS CE force recomputed from the recorded ℓ_CE(t), q(t) of a jump with one parameter
    changed by ±10 % (ℓ_CE,OPT, width, q, N_ECC = VSB's f_asym, curvature = a_rel, v_MAX = b_rel; VSB §5).

    Returns (the smallest relative peak-force change of ℓ_CE,OPT, width, q, N_ECC divided by the largest of curvature
    and v_MAX; the largest difference between the recomputed baseline and the simulated F_SE - F_PE, over F_MAX).
    """
    from dataclasses import replace

    from leglab.jumpers import longjump
    from leglab.physics import params
    from leglab.physics.muscle import ce_force
    const = longjump.muscle_set().constants
    f_max, l_opt, _ = params.THESIS_MUSCLE_TABLE["VAS"]
    st = result.t <= result.contact_time
    t, lce = result.t[st], result.lce["VAS"][st]
    q = np.clip(result.q["VAS"][st], 1e-6, 1.0)
    v = np.gradient(lce, t)

    def force(c=const, lo=l_opt, qq=q):
        return f_max * np.maximum(ce_force(v / lo, np.clip(qq, 1e-6, 1.0), lce / lo, c), 0.0)
    base = force()
    fpe = result.f_pe["VAS"][st]
    drift = float(np.max(np.abs(base - (result.fse["VAS"][st] - fpe))) / f_max)
    cases = {"ℓ_CE,OPT": lambda k: force(lo=l_opt * k), "width": lambda k: force(c=replace(const, width=const.width * k)),
             "q(t)": lambda k: force(qq=q * k), "N_ECC": lambda k: force(c=replace(const, f_asym=const.f_asym * k)),
             "curvature G": lambda k: force(c=replace(const, a_rel=const.a_rel * k)),
             "v_MAX": lambda k: force(c=replace(const, b_rel=const.b_rel * k))}
    plt = _plt()
    fig, axes = plt.subplots(2, 3, figsize=(12, 6), dpi=100, sharex=True, sharey=True)
    change = {}
    for ax, (name, fn) in zip(axes.ravel(), cases.items()):
        ax.plot(t * 1e3, base / 1e3, "k", label="optimum")
        peaks = []
        for k, style in ((0.9, "--"), (1.1, ":")):
            f = fn(k)
            peaks.append(abs(f.max() / base.max() - 1.0))
            ax.plot(t * 1e3, f / 1e3, style, label=f"× {k:g}")
        change[name] = max(peaks)
        ax.set_title(f"{name}: peak ±{100 * change[name]:.1f} %", fontsize=9)
        ax.legend(fontsize=7)
    for ax in axes[1]:
        ax.set_xlabel("time (ms)")
    for ax in axes[:, 0]:
        ax.set_ylabel("VAS CE force (kN)")
    fig.suptitle("ch. V Fig. 7: VAS force sensitivity (thesis: peak set by A–D, descent by E–F)")
    fig.tight_layout()
    _save(fig, path)
    first = min(change[k] for k in ("ℓ_CE,OPT", "width", "q(t)", "N_ECC"))
    last = max(change[k] for k in ("curvature G", "v_MAX"))
    return float(first / last) if last > 0 else math.inf, drift


# Thesis ch. V targets for the default (rigid) long jumper: key, band, label, thesis value, documented reason for
# a miss (docs/discussion.md).  tests/test_longjump.py asserts them (misses as strict xfails).
LONGJUMP_TARGETS = (
    ("distance_m", 5.42, 6.02, "jump distance", "5.72 m",
     "the global optimum jumps farther (6.05 m): five preactivations up to q → 1 (more initial force always pays); "
     "the thesis's own stimulation gives 5.52 m in this model (docs/discussion.md)"),
    ("contact_time_s", 0.090, 0.160, "contact time", "~115 ms (90–160 ms)", ""),
    ("passive_peak_N", 4000.0, 8000.0, "passive peak", "4–8 kN",
     "the preactivations at their q → 1 bound stiffen the impact (9.5 kN); the thesis's stimulation gives 5.5 kN"),
    ("passive_peak_time_s", 0.0, 0.040, "passive peak time", "within 30–40 ms", ""),
    ("active_peak_N", 2500.0, 4500.0, "active peak", "2.5–4.5 kN", ""),
    ("k_act_N_per_m", 14240.0, 21360.0, "active leg stiffness k_ACT", "17.8 kN/m",
     "stiff leg: the optimum's preactivations sit on their feasibility limits (thesis stimulation: 28.9 kN/m)"),
    ("stv", 0.0, 0.20, "stiffness variation STV", "15.4 %",
     "stiff leg at the bound; with the thesis's stimulation 31 %, with the identified aponeurosis compliance 16 %"),
    ("knee_flexion_deg", 20.0, 30.0, "knee flexion", "25°", "stiff leg (see k_ACT): 19.9°, just below"),
    ("ankle_flexion_deg", 25.0, 35.0, "ankle flexion", "30°", ""),
    ("passive_fx_fy_ratio", 0.0, 0.6, "|F_X|/F_Y at the passive peak", "steeper than the two-mass model", ""),
    ("heel_loaded_in_passive_phase", 0.5, 1.5, "heel loaded in the passive phase (1 = yes)", "yes, 10–30 ms", ""),
    ("sol_peak_N", 5950.0, 8050.0, "SOL peak force", "~7 kN", ""),
    ("vas_peak_N", 5950.0, 8050.0, "VAS peak force", "~7 kN", ""),
    ("sol_peak_rel", 0.35, 0.60, "SOL peak time / t_C", "0.47", ""),
    ("vas_peak_rel", 0.35, 0.60, "VAS peak time / t_C", "0.43", ""),
)


def longjump_target_values(result) -> dict:
    """The values :data:`LONGJUMP_TARGETS` scores, from a long-jump result."""
    from leglab.studies import analysis
    s = analysis.summary(result)
    heel = analysis.heel_load_interval(result)
    mp = s["muscle_peaks"]
    return {**s, "distance_m": result.distance, "passive_fx_fy_ratio": analysis.passive_fx_fy_ratio(result),
            "heel_loaded_in_passive_phase": float(heel is not None and heel[0] < 0.040),
            "sol_peak_N": mp["SOL"]["force_N"], "vas_peak_N": mp["VAS"]["force_N"],
            "sol_peak_rel": mp["SOL"]["time_rel"], "vas_peak_rel": mp["VAS"]["time_rel"]}


# ---- small figures -------------------------------------------------------------------------------------
def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path):
    from leglab.util.io import atomic_path
    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, format="png")
    _plt().close(fig)


def _xy_plot(x, y, path, xlabel, ylabel, title, band=None, extra=None, extra2=None):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.5, 4), dpi=110)
    ax.plot(x, y, "o-", label="leglab")
    for e, style in ((extra, "s--"), (extra2, "x:")):
        if e is not None:
            ax.plot(x, e[0], style, label=f"leglab, {e[1]}")
    if band:
        ax.axhspan(*band, color="C1", alpha=0.2, label="thesis")
    ax.set_xlabel(xlabel), ax.set_ylabel(ylabel), ax.set_title(title, fontsize=9), ax.legend()
    fig.tight_layout()
    _save(fig, path)


def _lengths_plot(r, path):
    plt = _plt()
    st = r.t <= r.contact_time
    fig, ax = plt.subplots(1, 4, figsize=(16, 3.8), dpi=110)
    for a, m in zip(ax, ("SOL", "VAS", "RF", "GLM")):
        a.plot(r.t[st] * 1e3, r.lce[m][st] * 100, label="CE")
        a.plot(r.t[st] * 1e3, r.lse[m][st] * 100, label="SE")
        a.set_title(f"{m} (ch. V Fig. 6)"), a.set_xlabel("time (ms)"), a.set_ylabel("length (cm)"), a.legend()
    fig.tight_layout()
    _save(fig, path)


# ---- the report ----------------------------------------------------------------------------------------
RUNNERS = {"vsb": _vsb, "ch2": _ch2, "ch3": _ch3, "ch4": _ch4, "ch5": _ch5}


def check_sections(only) -> list:
    """The sections to run (all if ``only`` is empty), or ValueError naming the unknown one."""
    if not only:
        return list(SECTIONS)
    for s in only:
        if s not in SECTIONS:
            raise ValueError(f"--only {s!r} is unknown; expected some of {list(SECTIONS)}")
    return [s for s in SECTIONS if s in only]


def check_folder(out) -> Path:
    """``out`` as a Path if a report can be written there (a folder or a new name in a writable folder)."""
    from leglab.util.io import check_writable
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {str(out)!r} exists and is not a folder")
    check_writable(out.parent / ".leglab-report-check")  # the report is built beside it, then moved into place
    if out.is_dir() and not os.access(out, os.W_OK):
        raise ValueError(f"--out {str(out)!r} is not writable")
    return out


def run(out: str | os.PathLike, only: Sequence[str] = (), quick: bool = False, progress: bool = True) -> dict:
    """Run the sections and write the report to ``out`` (built beside it, moved into place when complete).

    Args:
        out: the report folder.
        only: sections to run (:data:`SECTIONS`); empty for all.
        quick: coarse grids (about a minute).
        progress: show a progress bar.

    Returns:
        The scorecard (as written to ``scorecard.json``).
    """
    sections = check_sections(only)
    out = check_folder(out)
    parent = out.resolve().parent
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.{os.getpid()}.", dir=parent))
    try:
        results = []
        from tqdm import tqdm
        bar = tqdm(sections, desc="reproduce", unit="section", file=sys.stderr, disable=not progress)
        for key in bar:
            bar.set_postfix_str(key)
            sec = Section(key)
            t0 = time.perf_counter()
            RUNNERS[key](tmp, quick, sec)
            sec.seconds = time.perf_counter() - t0
            results.append(sec)
        bar.close()
        card = _scorecard(results, quick)
        (tmp / "scorecard.json").write_text(json.dumps(card, indent=1, ensure_ascii=False) + "\n")
        (tmp / "index.md").write_text(_markdown(results, card))
        (tmp / "scorecard.md").write_text(scorecard_markdown(card))
        (tmp / "index.html").write_text(_html(results, card))
        _replace(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return card


def _replace(new: Path, out: Path) -> None:
    """Move the finished report into place; the previous one is removed only after the new one is there."""
    old = None
    if out.exists():
        old = out.with_name(f".{out.name}.old.{os.getpid()}")
        os.replace(out, old)
    os.replace(new, out)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def _scorecard(results, quick) -> dict:
    counts = {v: 0 for v in VERDICTS}
    sections = {}
    for sec in results:
        for c in sec.claims:
            counts[c.verdict] += 1
        sections[sec.key] = {"title": TITLES[sec.key], "seconds": sec.seconds,
                             "claims": [jsonable(asdict(c)) for c in sec.claims],
                             "figures": [f for f, _ in sec.figures]}
    return {"quick": quick, "counts": counts, "sections": sections, "date": time.strftime("%Y-%m-%d %H:%M"),
            "verdict_rule": "reproduced: inside [lo, hi]; close: inside the band widened by half its width on each "
                            "side; not comparable: no leglab value or no thesis number"}


def _fmt(v, unit):
    if v is None:
        return "–"
    return f"{v:.4g} {unit}".strip()


def _markdown(results, card) -> str:
    c = card["counts"]
    lines = ["# leglab reproduces the thesis: report and scorecard", "",
             f"Generated by `leglab reproduce{' --quick' if card['quick'] else ''}` on {card['date']}. "
             f"Verdicts: **{c['reproduced']} reproduced, {c['close']} close, {c['not reproduced']} not reproduced, "
             f"{c['not comparable']} not comparable** ({sum(c.values())} claims).", "",
             "A claim is *reproduced* inside its band, *close* inside the band widened by half its width on each "
             "side; every miss carries its documented reason.", ""]
    for sec in results:
        lines += [f"## {TITLES[sec.key]}", "", f"({sec.seconds:.1f} s)", "",
                  "| claim | thesis | leglab | band | verdict | reason for a miss | source |", "|---|---|---|---|---|---|---|"]
        for cl in sec.claims:
            band = "–" if cl.lo is None else f"[{cl.lo:.4g}, {cl.hi:.4g}]"
            lines.append(f"| {cl.claim} | {cl.thesis} | {_fmt(cl.value, cl.unit)} | {band} | {cl.verdict} | "
                         f"{cl.reason} | {cl.source} |")
        lines.append("")
        for title, table in sec.tables:
            lines += [f"**{title}**", "", table, ""]
        for f, caption in sec.figures:
            lines += [f"![{caption}]({f})", "", f"*{caption}*", ""]
    return "\n".join(lines) + "\n"


def scorecard_markdown(card: dict) -> str:
    """The scorecard alone (no figures) as Markdown, from ``scorecard.json``'s content (docs/scorecard.md is this)."""
    c = card["counts"]
    lines = ["# Scorecard: leglab against the thesis", "",
             f"Generated by `leglab reproduce{' --quick' if card['quick'] else ''}` ({card['date']}); do not edit: "
             f"rerun and copy `report/scorecard.md`. **{c['reproduced']} reproduced, {c['close']} close, "
             f"{c['not reproduced']} not reproduced, {c['not comparable']} not comparable.** Rule: "
             f"{card['verdict_rule']}.", ""]
    for sec in card["sections"].values():
        lines += [f"## {sec['title']}", "", "| claim | thesis | leglab | band | verdict | reason for a miss |",
                  "|---|---|---|---|---|---|"]
        for cl in sec["claims"]:
            band = "–" if cl["lo"] is None else f"[{cl['lo']:.4g}, {cl['hi']:.4g}]"
            lines.append(f"| {cl['claim']} | {cl['thesis']} | {_fmt(cl['value'], cl['unit'])} | {band} | "
                         f"{cl['verdict']} | {cl['reason']} |")
        lines.append("")
    return "\n".join(lines)


def _html(results, card) -> str:
    e = html.escape
    c = card["counts"]
    parts = ["<!doctype html><html><head><meta charset='utf-8'><title>leglab reproduce</title>",
             "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:collapse}"
             "td,th{border:1px solid #ccc;padding:3px 6px;font-size:13px}.reproduced{background:#d8f5d0}"
             ".close{background:#fff3c4}.not.reproduced{background:#f8d0d0}img{max-width:100%}</style></head><body>",
             "<h1>leglab reproduces the thesis: report and scorecard</h1>",
             f"<p>{e(card['date'])}: <b>{c['reproduced']} reproduced, {c['close']} close, {c['not reproduced']} not "
             f"reproduced, {c['not comparable']} not comparable</b>.</p>"]
    for sec in results:
        parts.append(f"<h2>{e(TITLES[sec.key])}</h2><table><tr><th>claim</th><th>thesis</th><th>leglab</th>"
                     "<th>band</th><th>verdict</th><th>reason for a miss</th><th>source</th></tr>")
        for cl in sec.claims:
            band = "–" if cl.lo is None else f"[{cl.lo:.4g}, {cl.hi:.4g}]"
            parts.append(f"<tr class='{e(cl.verdict)}'><td>{e(cl.claim)}</td><td>{e(cl.thesis)}</td>"
                         f"<td>{e(_fmt(cl.value, cl.unit))}</td><td>{e(band)}</td><td>{e(cl.verdict)}</td>"
                         f"<td>{e(cl.reason)}</td><td>{e(cl.source)}</td></tr>")
        parts.append("</table>")
        for title, table in sec.tables:
            parts.append(f"<h3>{e(title)}</h3><pre>{e(table)}</pre>")
        for f, caption in sec.figures:
            parts.append(f"<figure><img src='{e(f)}' alt='{e(caption)}'><figcaption>{e(caption)}</figcaption></figure>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"
