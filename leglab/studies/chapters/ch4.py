"""Report section ch. IV: the two-segment leg with one Hill-type knee extensor (thesis ch. IV Results, Discussion)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from leglab.studies.chapters.section import Figure
from leglab.studies.scoring import Claim, about, above, below, composite, grouped, printed, span

#: the section's figures, declared once: key -> (file, caption); claims refer to them by ``FIGURES[key].file``
FIGURES = {
    "figs2-4": Figure("ch4_figs2-4.png",
                    'Figs. 2–4: GRF and MTC force, CE and SE strain, work loops, power (the ch. IV case)'),
    "fig5": Figure("ch4_fig5.png",
                    'Fig. 5: distance, energy ratio and take-off angle over angle of attack and approach speed'),
    "fig6": Figure("ch4_fig6.png",
                    'Fig. 6: distance over angle of attack and muscle design (m_MTC, R_A, R_l)'),
    "fig7_alpha_opt": Figure("ch4_fig7_alpha_opt.png",
                    'Fig. 7: optimal angle of attack against speed: two-segment leg, spring-mass model (16 kN/m), and the'
                    ' leg with a force-length relation (ℓ_opt = 1.4 ℓ_f)'),
}


SPEEDS = (6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0)   # ch. IV Fig. 7's speeds (m/s)
_SENS = "ch. IV Results (sensitivity)"
_KNEE = "ch. IV Results (initial knee angle)"
#: thesis statements whose numbers the section scores as separate claims: (statement, the thesis's words, its parts'
#: names, source); each becomes one composite claim (:func:`leglab.studies.scoring.grouped`)
GROUPS = (
    ("Fig. 2 case: the muscle force peaks by 15 ms, when the fibres stretch fastest", "The predicted muscle force had "
     "achieved the maximum value by 15 ms after touch-down, when the muscle fibres were at their maximum stretching "
     "velocity", ("Fig. 2 case: the muscle force reaches its maximum by 15 ms after touch-down",
                  "Fig. 2 case: the muscle force peaks when the fibres stretch fastest (|t(max F) − t(max v_CE)|; "
                  "'when' read as within 2 ms)"), "ch. IV Results"),
    ("change of the distance for v_MAX × 2 and × 0.5", "less than 1% change in distance for twice or half the original "
     "speed", ("change of the distance for v_MAX × 2 (its size)", "change of the distance for v_MAX × 0.5 (its size)"),
     _SENS),
    ("change of the distance for tendon compliance × 2 and × 0.5", "Halving or doubling of the tendon compliance led "
     "to a surprisingly small change in jumping distance (less than 3%)",
     ("change of the distance for tendon compliance × 2 (its size)",
      "change of the distance for tendon compliance × 0.5 (its size)"), _SENS),
    ("change of the distance for m_MTC, σ_MAX and N_ECC", "led to a considerable change in jumping distance (m_MTC : "
     "-24 % or +25 %, σ_MAX : -22 % or +35 %, N_ECC : -8 % or +8 %)",
     tuple(f"change of the distance for {x}" for x in ("m_MTC × 0.5", "m_MTC × 2", "σ_MAX × 0.5", "σ_MAX × 2",
                                                       "N_ECC 1.4", "N_ECC 2.2")), _SENS),
    ("φ0 = 160° and 150°: shorter jumps with flatter take-off angles", "a smaller knee angle φ0 led to a shorter "
     "jumping distance (for φ0 = 160° a difference of -19 cm and for φ0 = 150° a difference of -38 cm) and a decreased "
     "angle of take-off velocity (for φ0 = 160° a difference of -2° and for φ0 = 150° a difference of -4°)",
     tuple(f"φ0 = {k}°: change of the {q}" for k in (160, 150) for q in ("distance", "take-off angle")), _KNEE),
    ("φ0 = 160° and 150°: more of the touch-down energy kept", "the percentage of the take-off to touch-down "
     "mechanical energy increased for smaller knee angles φ0 (for φ0 = 160° a difference of +1.7% and for φ0 = 150° "
     "a difference of +3.2%)", tuple(f"φ0 = {k}°: change of take-off / touch-down energy" for k in (160, 150)), _KNEE),
    ("Fig. 5A/7: above 6 m/s the optimal angle of attack is approximately 65–70° at every speed", "For high approach "
     "speeds (greater than 6 m/s), the optimal angle of attack (approximately 65 - 70°) was insensitive to the approach "
     "speed", tuple(f"Fig. 7: optimal angle of attack at {v:g} m/s" for v in SPEEDS), "ch. IV Results, Fig. 5A, 7"),
    ("Fig. 6A: above 4 kg the optimal angle of attack is approximately 65°", "For masses higher than 4 kg, the optimal "
     "angle of attack (approximately 65°) was fairly insensitive to changes in muscle mass",
     tuple(f"Fig. 6A: optimal angle of attack at m_MTC = {m} kg" for m in (4, 6, 8)), "ch. IV Results, Fig. 6A"),
    ("Fig. 6C: R_ℓ = 1 %: more than 9 m at optimal angles of 60–65°", "Very short muscle fibres (R_ℓ = 1 %) led to "
     "unrealistically large jumping distances (for humans more than 9 m at 9 m/s approach speed) at realistic optimal "
     "angles of attack α_opt of 60 – 65°", ("Fig. 6C: distance at R_ℓ = 1 % (best angle)",
                                            "Fig. 6C: optimal angle of attack at R_ℓ = 1 %"), "ch. IV Results, Fig. 6C"),
    ("Fig. 6C: R_ℓ = 5 %: the smallest optimal angle, approximately 60°, and approximately 9 m", "A relative fibre "
     "length of approximately 5 % predicted the smallest α_opt of approximately 60° and a jumping distance of "
     "approximately 9 m", ("Fig. 6C: optimal angle of attack at R_ℓ = 5 %", "Fig. 6C: distance at R_ℓ = 5 % (best "
                           "angle)"), "ch. IV Results, Fig. 6C"),
    ("Fig. 6C: R_ℓ = 15 %: 6.7 m at an optimal angle of 65–70°", "at R_ℓ = 15 % a realistic jumping distance (6.7 m) "
     "with an α_opt of 65 – 70° was calculated", ("Fig. 6C: distance at R_ℓ = 15 % (best angle)",
                                                  "Fig. 6C: optimal angle of attack at R_ℓ = 15 %"),
     "ch. IV Results, Fig. 6C"),
)


def _sim(**kw):
    from leglab.analytic import twoseg as tw
    return tw.simulate(rtol=1e-8, atol=1e-10, **kw)


def best_alpha(alphas, **kw):
    """(best angle of attack in deg, its distance in m, its result) over ``alphas`` on the grid (v0y = 0 unless
    given), or (None, None, None) if no angle takes off."""
    kw.setdefault("v0y", 0.0)
    runs = [(a, _sim(alpha0_deg=float(a), **kw)) for a in alphas]
    runs = [(a, r) for a, r in runs if r.distance is not None]
    if not runs:
        return None, None, None
    a, r = max(runs, key=lambda ar: ar[1].distance)
    return float(a), float(r.distance), r


def grid_edge(a, alphas) -> str:
    """"" if the best angle ``a`` lies inside the angle grid ``alphas``, else where it sits (a value taken there
    depends on where the grid stops: the scorecard shows it as not comparable)."""
    if a is None or len(alphas) < 2 or alphas[0] < a < alphas[-1]:
        return ""
    return f"α0 = {a:g}° ({'flattest' if a <= alphas[0] else 'steepest'} of the grid {alphas[0]:g}–{alphas[-1]:g}°)"


def _minima_after_first_peak(r) -> float | None:
    """The number of local minima of the vertical GRF after its largest value within 20 ms (ch. IV Results: "the two
    peaks were not separated by a local minimum in the simulation"); None without a contact."""
    fy, t = r.grf[:, 1], r.t
    early = t <= 0.020
    if not early.any() or fy.size < 3:
        return None
    kp = int(np.argmax(fy[early]))
    inner = (fy[kp + 1:-1] < fy[kp:-2]) & (fy[kp + 1:-1] <= fy[kp + 2:])
    return float(np.count_nonzero(inner))


def fig2_claims(r, fig: str = "") -> list:
    """Claims of the Fig. 2 case (ch. IV Results, Figs. 2-4) from its two-segment result ``r``."""
    from leglab.analytic import twoseg as tw
    src = "ch. IV Results"
    t, f, v = r.t, r.fse["knee_extensor"], r.v_ce
    t_c = r.contact_time
    w = tw.work_loops(r)
    absorbed, net = w["absorbed"], w["work"]
    released = {k: absorbed[k] - net[k] for k in absorbed}
    # the SE energy that reaches the point mass: at each instant the SE's release, less what the CE takes up then
    p_se, p_mtc = w["power"]["SE"], w["power"]["MTC"]
    se_to_mass = float(np.trapezoid(np.clip(np.minimum(-p_se, -p_mtc), 0.0, None), t))
    # the tendon is at slack length at touch-down and at the take-off event (both by definition): inside them
    inside = (t > 0.001) & (t < t_c - 0.001) if t_c else np.zeros(t.size, bool)
    # CE lengthening phase (v_CE > 0): its first start and last end; the final concentric phase's duration
    lengthening = np.flatnonzero(v > 0)
    l_start = float(t[lengthening[0]] * 1e3) if lengthening.size else None
    l_end = float(t[lengthening[-1]] * 1e3) if lengthening.size else None
    final_short = float((t_c - t[lengthening[-1]]) * 1e3) if lengthening.size and t_c else None
    # the leg's force-length curve after maximal knee flexion (shortest leg): straight-line fit
    k_min = int(np.argmin(r.leg_length))
    x, y = r.leg_length[k_min:], r.f_g[k_min:]
    r2 = None
    if x.size > 3:
        fit = np.polyval(np.polyfit(x, y, 1), x)
        r2 = float(1.0 - np.sum((y - fit) ** 2) / np.sum((y - y.mean()) ** 2))
    ke0 = 0.5 * r.inputs["mass"] * (r.inputs["v0x"] ** 2 + r.inputs["v0y"] ** 2)
    lost = r.energy_lost
    return [
        Claim("Fig. 2 case: jump distance", printed("6.3"), r.distance, "m", "ch. IV Fig. 2",
              "the patella moment arm (not given in the thesis) is calibrated to this distance "
              "(leglab.analytic.twoseg.calibrate_moment_arm)", kind="fitted", figure=fig),
        Claim("Fig. 2 case: take-off angle", about(14.0, "approximately 14°"), r.takeoff_angle_deg, "°", src,
              figure=fig),
        Claim("Fig. 2 case: leg-force peak in the first 20 ms", about(5.0, "up to approximately 5 kN"),
              None if r.first_peak is None else r.first_peak / 1e3, "kN", src, figure=fig),
        Claim("Fig. 2A: the first peak and the prolonged second peak are not separated by a local minimum (local "
              "minima of F_Y between the first peak, within 20 ms, and take-off)", below(0.5, "not separated by a "
              "local minimum"), _minima_after_first_peak(r), "", src, figure=fig),
        Claim("Fig. 2 case: the muscle force reaches its maximum by 15 ms after touch-down", below(15.0, "by 15 ms"),
              float(t[np.argmax(f)] * 1e3), "ms", src, figure=fig),
        Claim("Fig. 2 case: the muscle force peaks when the fibres stretch fastest (|t(max F) − t(max v_CE)|; "
              "'when' read as within 2 ms)", below(2.0, "same instant"), abs(float(t[np.argmax(f)] - t[np.argmax(v)]))
              * 1e3, "ms", src, figure=fig),
        Claim("Fig. 2B: the tendon strain stays positive during contact (its minimum before the take-off event, "
              "where it returns to 0 by definition)", above(0.0, "positive during the whole contact"),
              float(np.min(r.se_strain[inside])) if inside.any() else None, "", src, figure=fig),
        Claim("Fig. 2B: duration of the final concentric phase of the fibres", printed("35"), final_short, "ms", src,
              "the text's 'during the last 35 ms before take-off' is scored; the caption says 30 ms", figure=fig),
        composite("Fig. 2B: the fibres lengthen during approximately 10 – 80 ms", "During most of the ground contact "
                  "period (approximately 10 - 80 ms), the muscle fibres were lengthening", [
                      Claim("the fibres start lengthening at", about(10.0, "approximately 10 ms"), l_start, "ms", src,
                            "the caption's 'concentric only within the first 10 ms' holds; the text's 'approximately "
                            "10 ms' start of lengthening does not: 6.2–6.5 ms under every ingredient the text leaves "
                            "open, 8.7 ms only with the Fig. 2 case at v0y = 0, which its caption rules out (" + _OPEN
                            + ")", figure=fig),
                      Claim("the fibres stop lengthening at", about(80.0, "approximately 80 ms"), l_end, "ms", src,
                            figure=fig)], src),
        composite("energy lost in contact", "The total energy lost (approximately 280 J, i.e. 44 % of the total muscle "
                  "work or 9 % of the initial kinetic energy)", [
                      Claim("energy lost", about(280.0, "approximately 280 J"), lost, "J", src, figure=fig),
                      Claim("energy lost / total muscle work (work absorbed + work released by the MTC)",
                            printed("44"),
                            None if lost is None else 100 * lost / (absorbed["MTC"] + released["MTC"]), "%", src,
                            f"MTC work absorbed {absorbed['MTC']:.0f} J, released {released['MTC']:.0f} J; 'total "
                            f"muscle work' read as their sum, {absorbed['MTC'] + released['MTC']:.0f} J against the "
                            "thesis's implied 280 J / 44 % = 636 J: the share follows the energy lost "
                            + ("–" if lost is None else f"({lost:.0f} J, 'approximately 280 J')"), figure=fig),
                      Claim("energy lost / initial kinetic energy", printed("9"),
                            None if lost is None else 100 * lost / ke0, "%", src, figure=fig)], src),
        Claim("share of the energy taken up by the CE that it gives back", printed("8"),
              100 * released["CE"] / absorbed["CE"] if absorbed["CE"] > 0 else None, "%", src, figure=fig),
        Claim("share of the energy stored in the SE that is reused (SE release less the CE's simultaneous uptake, "
              "over the SE's stored energy)", about(80.0, "approximately 80 %"),
              100 * se_to_mass / absorbed["SE"] if absorbed["SE"] > 0 else None, "%", src,
              "the thesis's 'the remainder was absorbed by the CE' is read as the CE's uptake while the SE recoils",
              figure=fig),
        Claim("Fig. 3B: the leg shows a negative work loop (net work done on the leg)", above(0.0, "negative loop"),
              net["leg"], "J", src, "the net work on the leg is the energy lost in contact (scored above) by another "
              "route: a self-check", kind="self", figure=fig),
        Claim("Fig. 3B: after maximal knee flexion the leg's force-length curve is almost linear (R² of a line; "
              "'almost linear' read as R² ≥ 0.95)", above(0.95, "almost linear"), r2, "", src, figure=fig),
    ]


#: ch. IV Results (sensitivity): (label, overrides, how the thesis states the change in distance)
SENSITIVITY = (("v_MAX × 2", dict(strain_rate_max=28.0), below(1.0, "less than 1 %")),
               ("v_MAX × 0.5", dict(strain_rate_max=7.0), below(1.0, "less than 1 %")),
               ("tendon compliance × 2", dict(tendon_compliance=2.0), below(3.0, "less than 3 %")),
               ("tendon compliance × 0.5", dict(tendon_compliance=0.5), below(3.0, "less than 3 %")),
               ("m_MTC × 0.5", dict(m_mtc=2.0), printed("−24")), ("m_MTC × 2", dict(m_mtc=8.0), printed("+25")),
               ("σ_MAX × 0.5", dict(sigma_max=150e3), printed("−22")),
               ("σ_MAX × 2", dict(sigma_max=600e3), printed("+35")),
               ("N_ECC 1.4", dict(n_ecc=1.4), printed("−8")), ("N_ECC 2.2", dict(n_ecc=2.2), printed("+8")))


_OPEN = "docs/causes.md: the moment arm's calibration band, the PE slack, the tendon reading, v0y, the tolerance, a " \
        "re-optimised angle"
#: the measured cause of each sensitivity's difference (leglab.studies.causes, docs/causes.md)
SENSITIVITY_CAUSE = {
    "v_MAX": "insensitive under every ingredient (" + _OPEN + ")",
    "tendon compliance": "no reading of 'compliance' keeps both within 3 %: scaled strain (leglab) −3.9 / +2.2 %, "
                         "scaled tangent modulus c3 −2.9 / +5.1 %; the other ingredients move × 0.5 by < 0.2 points "
                         "(" + _OPEN + ")",
    "m_MTC": "within 0.7–1.5 points of the thesis; only the moment arm's calibration band (6.25–6.35 m) moves it, by up "
             "to ± 0.8 points, never both × 0.5 and × 2 into their bands (" + _OPEN + ")",
    "σ_MAX": "within 0.5–2.1 points of the thesis; × 0.5 does not move under any text-supported ingredient (−24.1 %), "
             "× 2 reaches the band with the 6.25 m calibration (" + _OPEN + ")",
    "N_ECC": "inside the band under the moment arm, PE slack, tendon and tolerance ingredients (" + _OPEN + ")",
}
_KNEE_CAUSE = ("every fixed-angle ingredient the text leaves open moves the distance change by at most 1.2 cm, and a "
               "re-optimised angle moves it away (−31 and −61 cm; " + _OPEN + "); the text excludes a prestretched "
               "MTC at touch-down ('prestretch was excluded'), so the tendon is slack at every φ0 as in leglab: the "
               "model as specified misses it")


def sensitivity_claims(base=None, **fixed) -> list:
    """The distance's sensitivity to muscle properties around the Fig. 2 case (ch. IV Results); ``fixed``
    overrides the case (a test's wrong input)."""
    from leglab.analytic import twoseg as tw
    d0 = (base or tw.simulate(**fixed)).distance
    out = []
    for label, kw, stated in SENSITIVITY:
        d = tw.simulate(**{**fixed, **kw}).distance
        change = None if d is None or d0 is None else 100 * (d / d0 - 1)
        if stated.form == "inequality" and change is not None:
            change = abs(change)   # "less than x %" bounds the size of the change
        cause = next(v for k, v in SENSITIVITY_CAUSE.items() if label.startswith(k))
        why = "" if change is None else f"distances {d0:.3f} → {d:.3f} m; {cause}"
        out.append(Claim(f"change of the distance for {label}" + (" (its size)" if stated.form == "inequality" else ""),
                         stated, change, "%", "ch. IV Results (sensitivity)", why))
    return out


#: ch. IV Results (initial knee angle): φ0 (deg) -> the printed changes of distance (cm), take-off angle (°) and
#: take-off / touch-down energy (% points) against the Fig. 2 case's 170°
KNEE_ANGLE = {160.0: ("−19", "−2", "+1.7"), 150.0: ("−38", "−4", "+3.2")}
#: thick tendons ("R_A < 30", ch. IV Results), sampled; the statement holds for every one of them or not at all
THICK_TENDONS = (10.0, 20.0, 25.0)


def knee_angle_claims(base=None, **fixed) -> list:
    """Touch-down knee angle 160° and 150° against the Fig. 2 case's 170° (ch. IV Results)."""
    from leglab.analytic import twoseg as tw
    r0 = base or tw.simulate(**fixed)
    out = []
    for knee, (dd, da, de) in KNEE_ANGLE.items():
        r = tw.simulate(**{**fixed, "knee0_deg": knee})
        ok = r.distance is not None and r0.distance is not None
        src = "ch. IV Results (initial knee angle)"
        why = "" if not ok else f"distance {r0.distance:.3f} → {r.distance:.3f} m; " + _KNEE_CAUSE
        out += [Claim(f"φ0 = {knee:g}°: change of the distance", printed(dd),
                      100 * (r.distance - r0.distance) if ok else None, "cm", src, why),
                Claim(f"φ0 = {knee:g}°: change of the take-off angle", printed(da),
                      r.takeoff_angle_deg - r0.takeoff_angle_deg if ok else None, "°", src, why),
                Claim(f"φ0 = {knee:g}°: change of take-off / touch-down energy", printed(de),
                      100 * (r.energy_ratio - r0.energy_ratio) if ok else None, "% points", src, why)]
    return out


def speed_claims(alphas, grid_note, fig="", **fixed) -> tuple[list, list]:
    """Fig. 5/7: the optimal angle of attack per speed, the energy change there, low-speed behaviour and the take-off
    angle's dependence on the angle of attack.  Returns (claims, best angle per speed of :data:`SPEEDS`)."""
    out, best, ratio = [], [], []
    for v in SPEEDS:
        a, _, r = best_alpha(alphas, v0x=v, **fixed)
        best.append(a)
        ratio.append(None if r is None else 100 * (r.energy_ratio - 1))
        out.append(Claim(f"Fig. 7: optimal angle of attack at {v:g} m/s", span(65.0, 70.0, "approximately 65–70°"),
                         a, "°", "ch. IV Fig. 5, 7", grid=grid_note, edge=grid_edge(a, alphas), figure=fig))
    r9 = ratio[SPEEDS.index(9.0)]
    out.append(Claim("Fig. 5B: size of the energy change at the optimal angle (9 m/s)",
                     below(5.5, "approximately ± 5 %"), None if r9 is None else abs(r9), "%",
                     "ch. IV Fig. 5B", grid=grid_note, edge=grid_edge(best[SPEEDS.index(9.0)], alphas)))
    finite = [(x, v) for x, v in zip(ratio, SPEEDS) if x is not None]
    worst = max(finite) if finite else (None, None)
    out.append(Claim("Fig. 5B: above 5 m/s the optimum loses energy (largest energy change at the optimum, 6–12 m/s)",
                     below(0.0, "net loss"), worst[0], "%", "ch. IV Fig. 5B",
                     "" if worst[0] is None else f"largest at {worst[1]:g} m/s; its sign follows the moment arm "
                     "within the printed 6.3 m's band (6.25 m: +0.07 %, 6.35 m: −0.0004 %; " + _OPEN + "), so the "
                     "statement is not decided at the thesis's precision", grid=grid_note))
    grid4 = np.arange(60.0, 88.1, alphas[1] - alphas[0])
    a4, _, r4 = best_alpha(grid4, v0x=4.0, **fixed)
    out += [Claim("Fig. 5B: at a low speed (4 m/s) the optimum gains energy (take-off / touch-down − 1)",
                  above(0.0, "net positive work"), None if r4 is None else 100 * (r4.energy_ratio - 1), "%",
                  "ch. IV Fig. 5B", grid=grid_note, edge=grid_edge(a4, grid4)),
            Claim("Fig. 5B: at a low speed (4 m/s) the optimal angle is steeper than 70°", above(70.0, "> 70°"), a4,
                  "°", "ch. IV Fig. 5B", "leglab's optimum gets flatter at lower speeds (68° at 5 m/s, 63° at 4 m/s; "
                  "no take-off below 4 m/s) under every ingredient the text leaves open (" + _OPEN + "); the 4 m/s "
                  "optimum already gains energy at this flatter angle",
                  grid=grid_note, edge=grid_edge(a4, grid4))]
    for v, stated, words in ((6.0, above(0.0, "increases for flatter angles"), "increases"),
                             (11.0, below(1.0, "insensitive or decreasing slightly"), "does not increase (< 1°)")):
        r60, r70 = _sim(alpha0_deg=60.0, v0x=v, v0y=0.0, **fixed), _sim(alpha0_deg=70.0, v0x=v, v0y=0.0, **fixed)
        ok = r60.distance is not None and r70.distance is not None
        out.append(Claim(f"Fig. 5C: at {v:g} m/s the take-off angle {words} from α0 = 70° to 60° (difference)",
                         stated, r60.takeoff_angle_deg - r70.takeoff_angle_deg if ok else None, "°", "ch. IV Fig. 5C"))
    return out, best


def preactivation_claims(r) -> list:
    """ch. IV Discussion on preactivation: the fully activated leg's first peak (``r``: the Fig. 2 case, which leglab
    activates fully from touch-down) and the 60 % case, which leglab's leg cannot compute (no activation parameter)."""
    src = "ch. IV Discussion"
    return [composite("a preactivation of 60 % (F_MAX 10 kN) does not reproduce the 7–8 kN first peak; full "
                      "preactivation does", "a realistic preactivation of 60 % did not reproduce the high force peak "
                      "observed experimentally of approximately 7 – 8 kN … Only the unrealistic assumption of a "
                      "completely preactivated extensor without an antagonist produced an appropriate initial peak", [
                          Claim("full preactivation: first leg-force peak", span(7.0, 8.0, "7–8 kN"),
                                None if r.first_peak is None else r.first_peak / 1e3, "kN", src,
                                "leglab's leg is fully activated from touch-down: this is its first peak"),
                          Claim("60 % preactivation: the first peak stays below 7 kN", below(7.0, "does not reproduce"),
                                None, "kN", src, "leglab's two-segment leg has no activation parameter (a missing "
                                "capability)")], src)]


def design_claims(alphas, grid_note, fig="", **fixed) -> list:
    """Fig. 6: the optimal angle and distance for muscle designs the thesis names (ch. IV Results)."""
    src = "ch. IV Fig. 6, Results"
    out = []
    for m in (4.0, 6.0, 8.0):
        a, _, _ = best_alpha(alphas, **{**fixed, "m_mtc": m})
        out.append(Claim(f"Fig. 6A: optimal angle of attack at m_MTC = {m:g} kg", about(65.0, "approximately 65°"), a,
                         "°", src, grid=grid_note, edge=grid_edge(a, alphas), figure=fig))
    a, _, _ = best_alpha(alphas, **{**fixed, "area_ratio": 100.0})
    out.append(Claim("Fig. 6B: optimal angle of attack at R_A = 100", span(65.0, 70.0, "approximately 65–70°"), a,
                     "°", src, grid=grid_note, edge=grid_edge(a, alphas), figure=fig))
    d150, d100 = (_sim(alpha0_deg=60.0, v0y=0.0, **{**fixed, "area_ratio": ra}).distance for ra in (150.0, 100.0))
    out.append(Claim("Fig. 6B: at R_A > 140 and α0 < 65° slightly higher distances (R_A = 150 minus R_A = 100 at "
                     "α0 = 60°)", above(0.0, "slightly higher"), None if None in (d150, d100) else 100 * (d150 - d100),
                     "cm", src, figure=fig))
    grid25 = np.arange(60.0, 88.1, alphas[1] - alphas[0])
    thick = [best_alpha(grid25, **{**fixed, "area_ratio": ra})[0] for ra in THICK_TENDONS]
    a = None if None in thick else min(thick)
    out.append(Claim("Fig. 6B: thick tendons (R_A < 30: 10, 20, 25) shift the optimum to steeper angles (the smallest "
                     "best angle of the three)", above(70.0, "more than 70°"), a, "°", src,
                     "" if a is None else "best angles " + ", ".join(f"{x:g}°" for x in thick) + " at R_A = 10, 20, "
                     "25 (67.5° at R_A = 100): the optimum steepens but reaches 'more than 70°' at most at R_A = 10; "
                     "robust to every ingredient the text leaves open (docs/causes.md)", grid=grid_note,
                     edge=", ".join(e for e in (grid_edge(x, grid25) for x in thick) if e), figure=fig))
    for rl, (d_stated, a_stated) in ((0.01, (above(9.0, "more than 9 m"), span(60.0, 65.0, "60–65°"))),
                                     (0.05, (about(9.0, "approximately 9 m"), about(60.0, "approximately 60°"))),
                                     (0.15, (printed("6.7"), span(65.0, 70.0, "65–70°")))):
        grid_c = np.arange(50.0, 80.1, alphas[1] - alphas[0])
        a, d, _ = best_alpha(grid_c, **{**fixed, "fibre_ratio": rl})
        out += [Claim(f"Fig. 6C: distance at R_ℓ = {100 * rl:g} % (best angle)", d_stated, d, "m", src,
                      "robust to every ingredient the text leaves open (" + _OPEN + "); the trend of Fig. 6C is "
                      "reproduced (shorter fibres jump farther)", grid=grid_note, edge=grid_edge(a, grid_c),
                      figure=fig),
                Claim(f"Fig. 6C: optimal angle of attack at R_ℓ = {100 * rl:g} %", a_stated, a, "°", src,
                      grid=grid_note, edge=grid_edge(a, grid_c), figure=fig)]
    return out


def fig6_claims(grids: dict, alphas, grid_note: str, fig: str = "") -> list:
    """Fig. 6 caption: the distance's dependence on muscle mass against the tissue partitioning (R_A, R_ℓ), and the
    optimum's sharpness for longer fibres, from :func:`leglab.analytic.twoseg.design_angle_grids` (``grids``)."""
    src = "ch. IV Fig. 6 caption"

    def spread(name):   # range of the best distance over the design values
        best = np.nanmax(grids[name][2], axis=1)
        return float(np.nanmax(best) - np.nanmin(best))

    def loss(row):      # mean relative loss 5° either side of the row's best angle
        j = int(np.nanargmax(row))
        side = [np.interp(alphas[j] + s, alphas, row) for s in (-5.0, 5.0)]
        return float(100 * (1 - np.mean(side) / row[j]))
    m = spread("m_mtc")
    values, _, fibre = grids["fibre_ratio"]
    edge = ", ".join(e for e in (grid_edge(float(alphas[int(np.nanargmax(fibre[i]))]), alphas)
                                 for i in (0, len(values) - 1)) if e)
    return [
        composite("Fig. 6: the distance depends strongly on muscle mass and much less on the tissue partitioning",
                  "Jumping distance depends strongly on muscle mass (A) and much less on the partitioning between "
                  "elastic and contractile tissues (B, C)", [
                      Claim(f"range of the best distance over {label} / over m_MTC (the Fig. 6 values; 'much less' "
                            "read as below one half)", below(0.5, "much less"), spread(name) / m if m > 0 else None,
                            "", src, f"ranges: m_MTC {m:.2f} m, {label} {spread(name):.2f} m", grid=grid_note,
                            figure=fig)
                      for name, label in (("area_ratio", "R_A"), ("fibre_ratio", "R_ℓ"))], src, figure=fig),
        Claim(f"Fig. 6C: the optimum is sharper for longer fibres (mean distance loss 5° either side of the best "
              f"angle at R_ℓ = {100 * values[-1]:g} % minus at {100 * values[0]:g} %)", above(0.0, "more "
              "pronounced"), loss(fibre[-1]) - loss(fibre[0]), "% points", src,
              f"losses {loss(fibre[0]):.2f} % at R_ℓ = {100 * values[0]:g} % and {loss(fibre[-1]):.2f} % at "
              f"{100 * values[-1]:g} %: leglab's optimum flattens for longer fibres", grid=grid_note, edge=edge,
              figure=fig),
    ]


def general_discussion_claims(best, alphas, grid_note: str, fig: str = "") -> list:
    """General Discussion: the two-segment leg's almost constant optimal angle (about 65°) for 6-12 m/s (``best``:
    the best angle per speed of :data:`SPEEDS`, from :func:`speed_claims`)."""
    src = "General Discussion"
    return [composite("General Discussion: an almost constant optimal angle of attack of about 65° for 6–12 m/s",
                      "This led to an almost constant angle of attack (about 65°) predicted to result in maximum "
                      "jumping performance for largely different run-up speeds (6 - 12 m/s)", [
                          Claim(f"General Discussion: optimal angle of attack at {v:g} m/s", about(65.0, "about 65°"),
                                a, "°", src, grid=grid_note, edge=grid_edge(a, alphas), figure=fig)
                          for v, a in zip(SPEEDS, best)], src, figure=fig)]


def run(out: Path, quick: bool, sec) -> None:
    from leglab.analytic import springmass as sm
    from leglab.analytic import twoseg as tw
    from leglab.outputs import figures
    r = tw.simulate()
    figures.twoseg_figures(r, sec.figure(FIGURES["figs2-4"], out))
    sec.claims += fig2_claims(r, FIGURES["figs2-4"].file)
    sec.claims += sensitivity_claims(r)
    sec.claims += knee_angle_claims(r)
    step = 2.5 if quick else 1.0
    note = f"angle of attack grid {step:g}°"
    alphas = np.arange(55.0, 80.1, step)
    a5 = np.arange(50.0, 85.1, 5.0 if quick else 2.5)
    speeds = np.arange(5.0, 12.1, 1.0)
    figures.twoseg_fig5(sec.figure(FIGURES["fig5"], out), tw.speed_angle_grid(a5, speeds), a5, speeds)
    claims, best = speed_claims(alphas, note, FIGURES["fig7_alpha_opt"].file)
    sec.claims += claims
    grids = tw.design_angle_grids(a5)
    figures.twoseg_fig6(sec.figure(FIGURES["fig6"], out), grids, a5)
    sec.claims += design_claims(alphas, note, FIGURES["fig6"].file)
    sec.claims += fig6_claims(grids, a5, f"angle of attack grid {a5[1] - a5[0]:g}°", FIGURES["fig6"].file)
    sec.claims += general_discussion_claims(best, alphas, note, FIGURES["fig7_alpha_opt"].file)
    sec.claims += preactivation_claims(r)
    sm_alphas = np.arange(20.0, 80.1, step)
    best_sm, best_fl = [], []
    for v in SPEEDS:  # the thesis's spring-mass comparison: leg stiffness 16 kN/m (ch. IV Fig. 7, +)
        d = [sm.simulate("simple", k=16e3, alpha0_deg=a, v0=v).distance or np.nan for a in sm_alphas]
        best_sm.append(float(sm_alphas[int(np.nanargmax(d))]))
        best_fl.append(best_alpha(alphas, v0x=v, fl_opt_ratio=1.4)[0])  # with force-length, l_opt = 1.4 l_f (x)
    figures.twoseg_fig7(SPEEDS, best, best_sm, best_fl, sec.figure(FIGURES["fig7_alpha_opt"], out))
    spread = (lambda xs: None if None in xs else max(xs) - min(xs))
    s2, s_sm, s_fl = spread(best), spread(best_sm), spread(best_fl)
    edges = (lambda xs, g: ", ".join(sorted({e for x in xs for e in [grid_edge(x, g)] if e})))
    sec.claims += [
        Claim("Fig. 7: a force-length relation (ℓ_opt = 1.4 ℓ_f) increases the speed dependency of the optimal angle "
              "(spread over 6–12 m/s, with minus without)", above(0.0, "slightly increased"),
              None if None in (s2, s_fl) else s_fl - s2, "°", "ch. IV Discussion", grid=note,
              edge=edges(best + best_fl, alphas), figure=FIGURES["fig7_alpha_opt"].file),
        Claim("Fig. 7: the spring-mass model's (16 kN/m) optimal angle depends more on speed than the two-segment "
              "leg's (spread over 6–12 m/s, spring-mass minus two-segment)",
              above(0.0, "constant stiffness: not robust"), None if None in (s2, s_sm) else s_sm - s2, "°",
              "ch. IV Discussion, Fig. 7", grid=note,
              edge=", ".join(e for e in (edges(best, alphas), edges(best_sm, sm_alphas)) if e),
              figure=FIGURES["fig7_alpha_opt"].file),
    ]


    sec.claims = grouped(sec.claims, GROUPS)
