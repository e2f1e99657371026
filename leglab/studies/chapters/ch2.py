"""Report section ch. II: spring-mass models of the long-jump take-off (thesis ch. II Results, Discussion)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from leglab.studies.chapters.section import Figure
from leglab.studies.scoring import Claim, about, above, below, composite, exact, plus_minus, printed, span

#: the section's figures, declared once: key -> (file, caption); claims refer to them by ``FIGURES[key].file``
FIGURES = {
    "fig5_simple": Figure("ch2_fig5_simple.png",
                    'Fig. 5 A–C (simple spring-mass model, v0 = 8.2 m/s): distance, leg shortening and force over '
                    'stiffness and angle of attack'),
    "fig5_lengthening": Figure("ch2_fig5_lengthening.png",
                    'Fig. 5 D–F (spring-mass model with leg lengthening)'),
    "fig5_twomass": Figure("ch2_fig5_twomass.png",
                    'Fig. 5 G–I (two-mass model with the wobbling mass)'),
    "fig4b_simple": Figure("ch2_fig4b_simple.png",
                    'Fig. 4B: GRF of the simple spring-mass model'),
    "fig6a_lengthening": Figure("ch2_fig6a_lengthening.png",
                    'Fig. 6A: GRF of the spring-mass model with leg lengthening'),
    "fig8a_twomass": Figure("ch2_fig8a_twomass.png",
                    'Fig. 8A: GRF of the two-mass model with the Tab. 1 mean values'),
}


SRC = "ch. II Results"


def twomass_claims(r, fig: str = "") -> list:
    """Claims of the two-mass model with the Tab. 1 means (``r``: its scipy result)."""
    from leglab.physics import params
    from leglab.physics.grf import grf_peaks
    t, fy = r.t, r.grf[:, 1]
    t_c = r.contact_time
    passive, active = grf_peaks(t, fy, t_c) if t_c else (None, None)
    ok = passive is not None and passive.time is not None and active.time is not None
    rise = decay = depth = None
    share_dp = None
    if ok:
        between = (t >= passive.time) & (t <= active.time)
        k_min = np.flatnonzero(between)[int(np.argmin(fy[between]))]
        rise, decay = passive.time, float(t[k_min] - passive.time)
        depth = float(fy[k_min] / min(passive.value, active.value))
        early = t <= t[k_min]
        weight = r.inputs["mass"] * 9.81
        share_dp = 100 * np.trapezoid(fy[early] - weight, t[early]) / np.trapezoid(fy - weight, t)
    # direction of the GRF against the leg (contact point -> body mass m1) in the first 40 ms
    leg = r.m1
    ang = np.degrees(np.abs(np.arctan2(r.grf[:, 0], r.grf[:, 1]) - np.arctan2(leg[:, 0], leg[:, 1])))
    first = (t <= 0.040) & (np.hypot(*r.grf.T) > 100.0)
    r0 = r.inputs["leg_length"]
    k_tab, k_meas = r.inputs["k"], params.CH2_TAB1_MEASURED_K[0]
    shortening_why = "" if not ok else (
        f"Δr_MAX = F_MAX,r / k (Eq. 3): the model's active peak {active.value / 1e3:.2f} kN over the Tab. 1 model "
        f"stiffness {k_tab / 1e3:.1f} kN/m is {100 * active.value / k_tab:.1f} cm (the simulated "
        f"{100 * r.max_leg_shortening:.1f} cm); 17 cm needs {0.17 * k_tab / 1e3:.2f} kN at that stiffness, or "
        f"{0.17 * k_meas / 1e3:.2f} kN at the measured {k_meas / 1e3:.1f} kN/m: the thesis's 17 cm and 15 % fit the "
        "measured stiffness with an active peak inside the measured 2.5–4.5 kN, not the model mean's stiffness and peak")
    share = None if r.passive_momentum_share is None else 100 * r.passive_momentum_share
    return [
        composite("two-mass model: passive peak and its time (the thesis's measured first peak, which the model "
                  "describes)", "A first high force peak (4000 – 8000 N) was observed within the first 30 - 40 ms",
                  [Claim("two-mass model: passive peak", span(4.0, 8.0, "4000 – 8000 N"),
                         None if not ok else passive.value / 1e3, "kN", "ch. V Results (experiment), ch. II Fig. 8A",
                         "the Tab. 1 means give a short, high impact (8.07 kN at 11 ms)", figure=fig),
                   Claim("two-mass model: passive peak time", below(40.0, "within the first 30 - 40 ms"),
                         None if not ok else passive.time * 1e3, "ms", "ch. V Results (experiment), ch. II Fig. 8A",
                         figure=fig)], "ch. V Results (experiment), ch. II Fig. 8A", figure=fig),
        Claim("two-mass model: the GRF rises gradually over the first 10 ms (passive peak not before 10 ms)",
              above(10.0, "gradual rise within the first 10 ms"), rise if rise is None else rise * 1e3, "ms",
              "ch. II Results (requirement 1 of Eq. 6)", figure=fig),
        Claim("two-mass model: the passive peak is symmetric in time (decay to the following minimum / rise; "
              "'symmetric' read as 0.8–1.25)", span(0.8, 1.25, "symmetric"),
              None if not ok else decay / rise, "", "ch. II Results (requirement 2)",
              "" if not ok else f"rise {1e3 * rise:.1f} ms, decay to the following minimum {1e3 * decay:.1f} ms",
              figure=fig),
        Claim("two-mass model: passive and active peaks are clearly separated (minimum between them / the lower "
              "peak; 'clearly' read as < 0.9)", below(0.9, "clearly separated"), depth, "",
              "ch. II Results (requirement 3)", figure=fig),
        composite("two-mass model: active peak and its time", "The sinusoidal second force peak reached a maximum "
                  "of 2500 - 4500 N at about half contact time",
                  [Claim("two-mass model: active peak", span(2.5, 4.5, "2500 - 4500 N"),
                         None if not ok else active.value / 1e3, "kN", "ch. V Results (experiment), ch. II Fig. 8A",
                         figure=fig),
                   Claim("two-mass model: active peak time / t_C", about(0.5, "at about half contact time"),
                         None if not ok else active.time / t_c, "", "ch. V Results (experiment)", figure=fig)],
                  "ch. V Results (experiment), ch. II Fig. 8A", figure=fig),
        Claim("two-mass model: share of the vertical impulse ∫F_y before the minimum after the passive peak "
              "('contribution to the total momentum')", about(25.0, "about 25 percent"), share, "%",
              "ch. II Introduction", "leglab cuts the passive phase at the minimum between the peaks", figure=fig),
        Claim("two-mass model: share of the change in vertical momentum ∫(F_y − mg) before the minimum after the "
              "passive peak", printed("25"), share_dp, "%", "ch. II Discussion (general significance)",
              "leglab cuts the passive phase at the minimum between the peaks; as a share of the impulse ∫F_y it is "
              + ("–" if share is None else f"{share:.1f} %"), figure=fig),
        Claim("two-mass model: the GRF turns away from the leg axis in the first 40 ms (largest angle; "
              "'significant' read as > 5°)", above(5.0, "significant deviations"),
              float(np.max(ang[first])) if first.any() else None, "°", SRC, figure=fig),
        Claim("two-mass model: leg shortening Δr_MAX / r0", about(15.0, "about 15 %"),
              100 * r.max_leg_shortening / r0, "%", "ch. II Discussion",
              shortening_why, figure=fig),
        Claim("two-mass model: leg shortening Δr_MAX", about(17.0, "in jumping: ca. 17 cm"),
              100 * r.max_leg_shortening, "cm", "ch. II Discussion", shortening_why, figure=fig),
    ]


def simple_claims(r, fig: str = "") -> list:
    """Fig. 4B: the simple model's active peak is either too short or too high (``r``: the Tab. 1 simple model)."""
    value, why = None, ""
    if r.contact_time:
        value = max(r.peak_force / 4500.0, 0.120 / r.contact_time)
        why = (f"with k = {r.inputs['k'] / 1e3:g} kN/m the peak is {r.peak_force / 1e3:.2f} kN and the contact "
               f"{1e3 * r.contact_time:.0f} ms: inside the measured ranges")
    short = Claim("Fig. 4B: the simple model's peak is too short or too high: max(peak / 4.5 kN, 120 ms / t_C), "
                  "against the measured active peak ≤ 4.5 kN and contact ≥ 120 ms", above(1.0, "either to short or "
                  "to high"), value, "", "ch. II Fig. 4B", why if value is not None and value <= 1 else "",
                  figure=fig)
    missing = Claim("the simple model has no passive peak", exact(0.0, 0.0, "The passive peak is missing"), None, "",
                    "ch. II Fig. 4B", construction="a single linear spring on a point mass has one force maximum",
                    figure=fig)
    return [composite("Fig. 4B: the simple model misses the passive peak, and its active peak is too short or too "
                      "high", "The passive peak is missing and the active peak is either to short or to high",
                      [missing, short], "ch. II Fig. 4B", figure=fig)]


def minimal_stiffness(k, best) -> float:
    """The smallest stiffness (N/m) whose best jump reaches 99 % of the longest of the scan (``k``, ``best``: a
    :func:`leglab.analytic.springmass.stiffness_scan`), interpolated in log k between scan points."""
    target = 0.99 * float(np.nanmax(best))
    i = int(np.argmax(best >= target))
    if i == 0:
        return float(k[0])
    f = (target - best[i - 1]) / (best[i] - best[i - 1])
    return float(math.exp(math.log(k[i - 1]) + f * (math.log(k[i]) - math.log(k[i - 1]))))


def stiffness_claims(scan, grid_note: str, fig: str = "") -> list:
    """The simple model over stiffness, from a scan reaching a rigid leg (``scan``: k, best angle, best distance of
    :func:`leglab.analytic.springmass.stiffness_scan`): the minimal stiffness, the distance above it, the angle."""
    k, alpha, best = scan
    k_min = minimal_stiffness(k, best)
    above_min = k >= k_min
    drops = -np.diff(best[above_min])
    i_min = int(np.argmax(above_min))
    src = "ch. II Fig. 5, General Discussion"
    rigid = f"the best jump rises monotonically towards the rigid leg's {best[-1]:.3f} m at {k[-1] / 1e3:g} kN/m"
    return [
        Claim("simple model: minimal stiffness for the optimum (99 % of the longest jump up to a rigid leg)",
              about(10.0, "about 10 kN/m"), k_min / 1e3, "kN/m", "General Discussion, ch. II Fig. 5A",
              f"{rigid}; 99 % of the best up to 40 kN/m (Fig. 5's axis) would give "
              f"{minimal_stiffness(k[k <= 40e3], best[k <= 40e3]) / 1e3:.1f} kN/m: the minimal stiffness follows the "
              "reference the 99 % is taken of, and the simple model has no optimum at a finite stiffness", grid=grid_note,
              figure=fig),
        composite("simple model: above the minimal stiffness the distance stays nearly constant and even decreases "
                  "slightly", "With a higher stiffness and a corresponding optimal angle of attack (that is steeper "
                  "angles and shorter contact times) the jumping distance remains nearly constant and even decreases "
                  "slightly", [
                      Claim("range of the best distance from the minimal stiffness to a rigid leg, over its largest "
                            "('nearly constant' read as below 10 %)", below(10.0, "remains nearly constant"),
                            100 * float(np.ptp(best[above_min]) / np.nanmax(best)), "%", src, grid=grid_note,
                            figure=fig),
                      Claim("largest fall of the best distance between successive stiffer legs above the minimal "
                            "stiffness", above(0.0, "even decreases slightly"), 100 * float(drops.max()) if drops.size
                            else None, "cm", src, rigid + ": an energy-conserving spring approaches the rigid strut "
                            "without passing a maximum", grid=grid_note, figure=fig)], src, figure=fig),
        Claim("simple model: a stiffer leg needs a steeper angle (best angle at a rigid leg minus at the minimal "
              "stiffness)", above(0.0, "steeper"), float(alpha[-1] - alpha[i_min]), "°", "General Discussion",
              grid=grid_note, figure=fig),
    ]


def sweep_claims(simple, leng, r_simple, r_leng, r_two, grid_note: str, k_min: float | None = None) -> list:
    """Fig. 5 claims from the simple and lengthening sweeps and the Tab. 1 runs of the three models (``k_min``: the
    simple model's minimal stiffness, N/m; None: the sweep's own)."""
    def best(s):
        return float(np.nanmax(s.distance))

    def edge_margin(s):  # the optimum's margin over the best jump at either end of the angle grid
        return best(s) - max(np.nanmax(s.distance[:, 0]), np.nanmax(s.distance[:, -1]))

    def drop(s):  # relative fall of the best jump from the optimum to the stiffest leg of the grid
        return float(np.nanmax(s.distance[-1])) / best(s) - 1.0
    k_min = simple.minimal_stiffness if k_min is None else k_min
    src = "ch. II Fig. 5"
    i_tab = int(np.argmin(np.abs(simple.k - r_simple.inputs["k"])))
    f_opt = leng.max_active_force[tuple(np.unravel_index(np.nanargmax(leng.distance), leng.distance.shape))]
    return [
        Claim("simple model: an optimal angle of attack exists (the optimum's margin over the best jump at either "
              "end of the angle grid)", above(0.0, "an optimum"), edge_margin(simple), "m", src, grid=grid_note,
              figure=FIGURES["fig5_simple"].file),
        Claim("leg lengthening shifts the close-to-optimum jumps to larger angles of attack (best angle at the Tab. 1 "
              "stiffness, lengthening minus simple)", above(0.0, "larger angles"),
              float(leng.best_alpha_per_k[i_tab] - simple.best_alpha_per_k[i_tab]), "°", "ch. II Results, Fig. 5D",
              grid=grid_note, edge=", ".join(e for e in (leng.row_best_edge(i_tab), simple.row_best_edge(i_tab)) if e),
              figure=FIGURES["fig5_lengthening"].file),
        composite("leg lengthening makes the optimum more pronounced and shifts it to a low stiffness", "The optimum "
                  "itself becomes more pronounced and shifts to low stiffness", [
                      Claim("fall from the optimum to the stiffest leg of the grid, lengthening minus simple model "
                            "(relative)", below(0.0, "more pronounced"), 100 * (drop(leng) - drop(simple)), "% points",
                            "ch. II Results, Fig. 5D", grid=grid_note, edge=leng.edges(),
                            figure=FIGURES["fig5_lengthening"].file),
                      Claim("stiffness of the lengthening optimum minus the simple model's minimal stiffness",
                            below(0.0, "shifts to low stiffness"), (leng.optimum["k"] - k_min) / 1e3, "kN/m",
                            "ch. II Results, Fig. 5D", f"the lengthening optimum ({leng.optimum['distance']:.2f} m at "
                            f"α0 = {leng.optimum['alpha0_deg']:.1f}°, k = {leng.optimum['k'] / 1e3:.1f} kN/m) against "
                            f"the simple model's minimal stiffness {k_min / 1e3:.1f} kN/m", grid=grid_note,
                            edge=leng.edges(), figure=FIGURES["fig5_lengthening"].file)],
                  "ch. II Results, Fig. 5D", figure=FIGURES["fig5_lengthening"].file),
        Claim("leg lengthening predicts longer jumps than the two-mass model, whose passive peak it lacks (Tab. 1 "
              "values, lengthening minus two-mass)", above(0.0, "longer jumps"),
              None if r_two.distance is None or r_leng.distance is None else r_leng.distance - r_two.distance, "m",
              "ch. II Fig. 5 caption", figure=FIGURES["fig6a_lengthening"].file),
        Claim("very long jumps need higher active forces (peak force at the lengthening optimum minus at the Tab. 1 "
              "jump)", above(0.0, "higher forces"), None if r_leng.peak_force is None or math.isnan(f_opt)
              else (float(f_opt) - r_leng.peak_force) / 1e3, "kN", "ch. II Results, Fig. 5F", grid=grid_note,
              edge=leng.edges(), figure=FIGURES["fig5_lengthening"].file),
    ]


def more_claims(simple, two, scan, fig_simple: str = "", fig_two: str = "", grid_note: str = "") -> list:
    """ch. II statements on the sweeps beyond :func:`sweep_claims`: the measured stiffness near the predicted optimum,
    and many angles within 95 % of the theoretical maximum (a rigid leg's, from the stiffness ``scan``) at a stiff
    leg."""
    from leglab.physics import params
    k_mean, k_sd = params.CH2_TAB1_MEASURED_K
    stiff = simple.distance[-1]
    top = float(np.nanmax(scan[2]))
    span95 = simple.alpha0_deg[stiff >= 0.95 * top]
    return [
        Claim("measured leg stiffness (Tab. 1: 16.2 ± 3.8 kN/m) is fairly close to the predicted optimum (the two-mass "
              "sweep's optimal k, Fig. 5G, within the measured mean ± SD)", plus_minus(k_mean / 1e3, k_sd / 1e3,
              "16.2 ± 3.80"), two.optimum["k"] / 1e3, "kN/m", "ch. II Discussion, Tab. 1",
              f"the two-mass sweep's best jump: {two.optimum['distance']:.2f} m at k = {two.optimum['k'] / 1e3:.1f} kN/m, "
              f"α0 = {two.optimum['alpha0_deg']:.1f}°; at k = 16.2 kN/m its best is "
              f"{float(np.nanmax(two.distance[int(np.argmin(np.abs(two.k - k_mean)))])):.2f} m: the two-mass "
              "distance keeps rising with stiffness, like the simple model's", grid=grid_note, edge=two.edges(),
              figure=fig_two),
        Claim("for a stiff leg many angles of attack come close (up to 95 %) to the maximum (span of the angles whose "
              "jump at the sweep's stiffest leg reaches 95 % of a rigid leg's longest jump; 'many strategies' read as "
              "at least 10°)", above(10.0, "many strategies"), float(span95.max() - span95.min()) if span95.size
              else 0.0, "°", "ch. II Discussion", f"angles reaching 95 % at k = {simple.k[-1] / 1e3:g} kN/m: "
              + ("none" if not span95.size else f"{span95.min():g}–{span95.max():g}°"), grid=grid_note,
              figure=fig_simple),
    ]


def technique_claims(alphas, executor, grid_note: str, fig: str = "") -> list:
    """ch. IV Introduction on the ch. II two-mass model (Seyfarth et al., 1999): its optimal angle of attack at
    k = 20 kN/m and 10 m/s, the angle's trends with speed and stiffness, and the distal mass's small influence
    (against the lengthening model, which has none); all on the 1-D angle grid ``alphas``."""
    from leglab.analytic import springmass as sm

    def best(model, k, v0):
        s = sm.sweep(model, alpha0_deg=alphas, k=np.array([k]), v0=v0, executor=executor)
        j = int(np.nanargmax(s.distance[0]))
        return float(alphas[j]), s.edges(j=j)
    a, e = best("twomass", 20e3, 10.0)
    a_fast, e_fast = best("twomass", 20e3, 11.0)
    a_stiff, e_stiff = best("twomass", 25e3, 10.0)
    a_leng, e_leng = best("lengthening", 20e3, 10.0)
    src = "ch. IV Introduction (the ch. II model)"
    return [
        Claim("two-mass model: optimal angle of attack at k = 20 kN/m and v0 = 10 m/s", span(45.0, 55.0,
              "approximately 45 - 55°"), a, "°", src, grid=grid_note, edge=e, figure=fig),
        composite("two-mass model: the optimal angle falls with speed, rises with stiffness and hardly depends on the "
                  "distal mass", "The optimal angle decreased for a higher approach speed and increased for a higher "
                  "leg stiffness, but was not much influenced by the representation of the distal mass", [
                      Claim("optimal angle at 11 m/s minus at 10 m/s (k = 20 kN/m)", below(0.0, "decreased"),
                            a_fast - a, "°", src, grid=grid_note, edge=", ".join(x for x in (e, e_fast) if x),
                            figure=fig),
                      Claim("optimal angle at 25 kN/m minus at 20 kN/m (10 m/s)", above(0.0, "increased"), a_stiff - a,
                            "°", src, grid=grid_note, edge=", ".join(x for x in (e, e_stiff) if x), figure=fig),
                      Claim("|optimal angle with minus without the distal mass| (two-mass minus lengthening model, "
                            "20 kN/m, 10 m/s; 'not much' read as less than half the width of the 45–55° range)",
                            below(5.0, "not much influenced"), abs(a - a_leng), "°", src, grid=grid_note,
                            edge=", ".join(x for x in (e, e_leng) if x), figure=fig)], src, figure=fig),
    ]


def distal_mass_claims(fig: str = "") -> list:
    """ch. II Results on the two-mass model: the results' stability to the distal mass's position (λ) and size (μ)
    over their Tab. 1 SDs, and Fig. 5I's growing dominance of the passive peak at steep angles and a soft leg."""
    from dataclasses import replace

    from leglab.analytic import springmass as sm
    from leglab.physics import params
    base = sm.simulate("twomass")
    parts = []
    for name, what in (("lam", "position λ"), ("mu", "size μ")):
        change = []
        for sign in (-1.0, 1.0):
            tm = replace(sm.TwoMass(), **{name: params.CH2_TAB1_TWOMASS[name] + sign * params.CH2_TAB1_TWOMASS_SD[name]})
            d = sm.simulate("twomass", twomass=tm).distance
            change.append(None if d is None or base.distance is None else abs(100 * (d / base.distance - 1)))
        parts.append(Claim(f"largest change of the distance for the distal mass's {what} at its Tab. 1 mean ± SD "
                           "('fairly stable' read as below 10 %, the scorecard's 'about' precision)",
                           below(10.0, "fairly stable"), None if None in change else max(change), "%", SRC,
                           figure=fig))

    def ratio(k, a):
        r = sm.simulate("twomass", k=k, alpha0_deg=a)
        return None if r.passive_peak is None or not r.active_peak else r.passive_peak / r.active_peak
    r50, r70, r70_stiff = ratio(8e3, 50.0), ratio(8e3, 70.0), ratio(20e3, 70.0)
    diff = (lambda x, y: None if x is None or y is None else x - y)
    return [
        composite("two-mass model: the results are fairly stable to the distal mass's position and size",
                  "The results are fairly stable with respect to the position and size of the second mass", parts,
                  SRC, figure=fig),
        composite("Fig. 5I: the passive peak dominates more at larger angles of attack and a low stiffness",
                  "an increasing dominance of the passive peak for larger angles of attack at low leg stiffness", [
                      Claim("passive / active peak at α0 = 70° minus at 50° (k = 8 kN/m)", above(0.0, "increasing "
                            "for larger angles"), diff(r70, r50), "", "ch. II Discussion, Fig. 5I", figure=fig),
                      Claim("passive / active peak at k = 8 minus 20 kN/m (α0 = 70°)", above(0.0, "at low leg "
                            "stiffness"), diff(r70, r70_stiff), "", "ch. II Discussion, Fig. 5I", figure=fig)],
                  "ch. II Discussion, Fig. 5I", figure=fig),
    ]


def run(out: Path, quick: bool, sec) -> None:
    from leglab.analytic import springmass as sm
    from leglab.outputs import figures
    n = 12 if quick else 36
    alphas, ks = np.linspace(30, 85, n), np.linspace(4e3, 40e3, n)
    note = f"{n} × {n} grid (α0 30–85°, k 4–40 kN/m)"
    ex = "serial" if quick else "process"
    simple = sm.sweep("simple", alpha0_deg=alphas, k=ks, v0=sm.REF["v0"], executor=ex)
    figures.sweep_figure(simple, sec.figure(FIGURES["fig5_simple"], out))
    cap = sm.reference_lengthening()   # the leg takes off "with a completely straight leg" (Discussion)
    leng = sm.sweep("lengthening", alpha0_deg=alphas, k=ks, v0=sm.REF["v0"], executor=ex, max_lengthening=cap)
    figures.sweep_figure(leng, sec.figure(FIGURES["fig5_lengthening"], out))
    m = 6 if quick else 12
    two = sm.sweep("twomass", alpha0_deg=np.linspace(40, 80, m), k=np.geomspace(5e3, 100e3, m), v0=sm.REF["v0"],
                   executor=ex, max_lengthening=cap)
    k_scan = np.array([6, 10, 15, 20, 40, 100, 1000] if quick else [4, 6, 8, 10, 12, 15, 20, 30, 40, 60, 100, 200,
                                                                       500, 1000]) * 1e3
    scan = sm.stiffness_scan("simple", k_scan, xtol=0.2 if quick else 0.05)
    scan_note = f"stiffness scan {k_scan.size} legs, 4–1000 kN/m"
    figures.sweep_figure(two, sec.figure(FIGURES["fig5_twomass"], out))
    simple_r = sm.simulate("simple")
    figures.grf_figure(simple_r, sec.figure(FIGURES["fig4b_simple"], out), title="simple spring-mass model, Tab. 1 stiffness "
                      "(ch. II Fig. 4B)", bands={"measured active peak 2.5–4.5 kN": (2500, 4500)})
    sec.claims += simple_claims(simple_r, FIGURES["fig4b_simple"].file)
    lr = sm.simulate("lengthening")
    figures.grf_figure(lr, sec.figure(FIGURES["fig6a_lengthening"], out), title="spring-mass model with leg lengthening "
                      "(ch. II Fig. 6A)", bands={"measured active peak 2.5–4.5 kN": (2500, 4500)})
    r = sm.simulate("twomass")
    sec.claims += stiffness_claims(scan, scan_note, FIGURES["fig5_simple"].file)
    sec.claims += sweep_claims(simple, leng, simple_r, lr, r, note, minimal_stiffness(scan[0], scan[2]))
    sec.claims += more_claims(simple, two, scan, FIGURES["fig5_simple"].file, FIGURES["fig5_twomass"].file,
                              f"{m} × {m} grid (α0 40–80°, k 5–100 kN/m) for the two-mass sweep; " + note)
    figures.grf_figure(r, sec.figure(FIGURES["fig8a_twomass"], out), title="two-mass model, Tab. 1 means (ch. II Fig. 8A)",
                      bands={"passive 4–8 kN (exp.)": (4000, 8000), "active 2.5–4.5 kN": (2500, 4500)})
    sec.claims += twomass_claims(r, FIGURES["fig8a_twomass"].file)
    step = 2.0 if quick else 0.5
    sec.claims += technique_claims(np.arange(30.0, 80.01, step), ex, f"angle grid {step:g}° (30–80°)",
                                   FIGURES["fig5_twomass"].file)
    sec.claims += distal_mass_claims(FIGURES["fig5_twomass"].file)
