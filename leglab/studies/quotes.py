"""The thesis's own words each counted claim scores, and the check that they are the thesis's words.

:data:`QUOTES` maps a report section to its claims (by name) and the words of the thesis statement each one scores:
a sentence, a table cell with its column head, or a caption clause, copied from the thesis (Seyfarth, 2000).  Fragments
of one statement are joined by `` … `` (they must occur in that order within one stretch of text); the last one is
the statement scored, those before it its context (a table's column head, the sentence it refers to).  :func:`normalise`
sets aside what a copy cannot keep (LaTeX markup, Greek letters written as commands, spaces, dash variants, case), so
that ``"Δλ_B = 0.25"`` matches the thesis's ``$\\Delta \\lambda_B = 0.25$``; every word, digit and sign stays.

The thesis is not part of the repository: :func:`find` takes its text, tests read it from ``LEGLAB_THESIS`` or from
``../shared/seed/thesis.txt`` beside the checkout, and the report stores each claim's quote beside its verdict.
"""
from __future__ import annotations

import os
import re
import unicodedata
from pathlib import Path

#: LaTeX commands the thesis's text uses for letters and signs, as the character a copy writes
_LATEX = {"alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "Delta": "Δ", "epsilon": "ε", "varepsilon": "ε",
          "lambda": "λ", "mu": "μ", "nu": "ν", "phi": "φ", "varphi": "φ", "Phi": "Φ", "sigma": "σ", "omega": "ω",
          "theta": "θ", "Theta": "Θ", "pi": "π", "ell": "ℓ", "le": "≤", "leq": "≤", "ge": "≥", "geq": "≥",
          "approx": "≈", "pm": "±", "circ": "°", "times": "×", "cdot": "·", "rightarrow": "→", "to": "→",
          "neq": "≠", "infty": "∞", "sqrt": "√"}
#: the separator of the fragments of one statement in a quote
GAP = " … "
#: how far apart (normalised characters) the fragments of one quote may lie
SPAN = 1500


def normalise(text: str) -> str:
    """``text`` without LaTeX markup, spaces, dash variants and case (module docstring)."""
    s = unicodedata.normalize("NFKC", text)
    s = re.sub(r"\\([A-Za-z]+)", lambda m: _LATEX.get(m.group(1), ""), s)
    s = s.replace("ϕ", "φ").replace("ϵ", "ε")
    for dash in "–—−‐‑":
        s = s.replace(dash, "-")
    s = unicodedata.normalize("NFKC", s).lower()
    return re.sub(r"[\s$\\{}_^~*]", "", s)


def find(quote: str, thesis: str) -> list[tuple[int, int]] | None:
    """Where ``quote`` occurs in ``thesis``: the (start, end) of each fragment in the normalised text, the first
    fragment followed by the others in order, all within :data:`SPAN`; None if it does not occur.  The last fragment
    is the statement scored; fragments before it are its context (a table's column head, the sentence it refers to)."""
    parts = [normalise(p) for p in quote.split(GAP)]
    if not all(parts):
        raise ValueError(f"quote {quote!r} has an empty fragment")
    text = normalise(thesis)
    start = text.find(parts[0])
    while start >= 0:
        spans = [(start, start + len(parts[0]))]
        for p in parts[1:]:
            at = text.find(p, spans[-1][1])
            if at < 0 or at + len(p) - start > SPAN:
                break
            spans.append((at, at + len(p)))
        if len(spans) == len(parts):
            return spans
        start = text.find(parts[0], start + 1)
    return None


def thesis_text() -> str | None:
    """The thesis's text from ``LEGLAB_THESIS`` or ``../shared/seed/thesis.txt`` beside the checkout, or None."""
    env = os.environ.get("LEGLAB_THESIS")
    root = Path(__file__).resolve().parents[2]
    for p in ([Path(env)] if env else []) + [root.parent / "shared" / "seed" / "thesis.txt"]:
        if p.is_file():
            return p.read_text(encoding="utf-8")
    return None


def _tables() -> dict:
    """ch. III Tabs. 1 and 2: each cell's column head and the printed value (leglab.physics.params transcribes them)."""
    from leglab.physics import params
    out = {}
    for ratio, (p23, p12) in params.CH3_TAB1.items():
        out[f"Tab. 1: φ23,Crit for λ2/λ1 = {ratio}"] = f"Φ23,Crit{GAP}{p23}°"
        out[f"Tab. 1: φ12,Ref for λ2/λ1 = {ratio}"] = f"φ12,Ref{GAP}{p12}°"
    for nu, (l2, pb, p0) in params.CH3_TAB2.items():
        out[f"Tab. 2: λ2,Crit for ν = {nu}"] = f"λ2,Crit(ν){GAP}{l2}"
        out[f"Tab. 2: φB,Crit for ν = {nu}"] = f"φB,Crit(λ2,Crit,ν){GAP}{pb}°"
        out[f"Tab. 2: φ0,Crit for ν = {nu}"] = f"φ0,Crit (φB,Crit){GAP}{p0}°"
    return out


#: section -> claim name -> the thesis's words it scores (composite claims carry their own words)
QUOTES = {
    "ch2": {
        "simple model: minimal stiffness for the optimum (99 % of the longest jump up to a rigid leg)":
            "a minimal stiffness is necessary to achieve the maximum jumping distance for a given run-up speed (about "
            "10 kN/m for a speed of 8.2 m/s)",
        "simple model: an optimal angle of attack exists (the optimum's margin over the best jump at either end of "
        "the angle grid)":
            "There is an optimum in jumping distance for a proper angle of attack and the appropriate leg stiffness.",
        "simple model: a stiffer leg needs a steeper angle (best angle at a rigid leg minus at the minimal stiffness)":
            "A further increase in leg stiffness will not improve the performance of the jump and requires a steeper "
            "angle of attack for maximum distance.",
        "leg lengthening shifts the close-to-optimum jumps to larger angles of attack (best angle at the Tab. 1 "
        "stiffness, lengthening minus simple)":
            "Introduction of the leg lengthening shifts the range of close to optimum jumps to larger angles of attack "
            "(Fig. 5D).",
        "leg lengthening predicts longer jumps than the two-mass model, whose passive peak it lacks (Tab. 1 values, "
        "lengthening minus two-mass)":
            "The spring-mass model with leg lengthening predicts longer jumps due to the absence of the passive peak "
            "(fig. 6).",
        "very long jumps need higher active forces (peak force at the lengthening optimum minus at the Tab. 1 jump)":
            "In general very long jumps require higher active forces (Fig. 5F)",
        "for a stiff leg many angles of attack come close (up to 95 %) to the maximum (span of the angles whose jump "
        "at the sweep's stiffest leg reaches 95 % of a rigid leg's longest jump; 'many strategies' read as at least "
        "10°)":
            "For sufficient high stiffness values many strategies with different angles of attack are possible to "
            "achieve distances which come close (up to 95 percent) to the theoretical maximum.",
        "measured leg stiffness (Tab. 1: 16.2 ± 3.8 kN/m) is fairly close to the predicted optimum (the two-mass "
        "sweep's optimal k, Fig. 5G, within the measured mean ± SD)":
            f"Measured values for the leg stiffness come fairly close to the predicted optimum (Fig. 5G).{GAP}"
            "16.2 ± 3.80",
        "two-mass model: optimal angle of attack at k = 20 kN/m and v0 = 10 m/s":
            "It predicted an optimal angle of attack of approximately 45 - 55° for a leg stiffness of approximately "
            "20 kN/m and an approach speed of 10 m/s.",
        "two-mass model: the GRF rises gradually over the first 10 ms (passive peak not before 10 ms)":
            "due to the nonlinearity the ground reaction force increases gradually within the first 10 ms",
        "two-mass model: the passive peak is symmetric in time (decay to the following minimum / rise; 'symmetric' "
        "read as 0.8–1.25)":
            "the first peak is symmetric with time",
        "two-mass model: passive and active peaks are clearly separated (minimum between them / the lower peak; "
        "'clearly' read as < 0.9)":
            "the active and passive peak are clearly separated",
        "two-mass model: share of the vertical impulse ∫F_y before the minimum after the passive peak ('contribution "
        "to the total momentum')":
            "In the long jump this contribution accounts to about 25 percent of the total momentum and can not be "
            "neglected.",
        "two-mass model: share of the change in vertical momentum ∫(F_y − mg) before the minimum after the passive "
        "peak":
            "the landing impact (contributing 25% of the total change in momentum) is not described adequately",
        "two-mass model: the GRF turns away from the leg axis in the first 40 ms (largest angle; 'significant' read "
        "as > 5°)":
            "During the actual long jump, however, significant deviations in the force direction can be observed "
            "within the first 40 ms.",
        "two-mass model: leg shortening Δr_MAX / r0":
            "The shortening of the leg amounts to about 15 percent (Δr_MAX/r_0).",
        "two-mass model: leg shortening Δr_MAX":
            "This stiffness and the leg shortening (Tab. 1) are not very different from that necessary for running "
            f"(leg stiffness about 12...15 kN/m, leg shortening in running about 14 cm{GAP}in jumping: ca. 17 cm)",
    },
    "ch3": {
        "Fig. 8: no type II bifurcation for ν = 3.5 above λ2,Crit (λ2 values of 20 with one)":
            "For 3 < ν ≤ 4 no type II-bifurcations occur for λ2 above λ2,Crit",
        "type I: a bifurcation always exists for λ2 < 1/2 (φ0 = 170°, λ2 0.2–0.49, ν 1 and 2: cases without one)":
            "In general, there is always a bifurcation within [0, 180°] as long as λ2 < 1/2 (type I-bifurcation).",
        "Eq. A10: at most two local extremes in 0 ≤ φB ≤ 180° (largest count over λ2 < 1/2, ν < 4)":
            "(3) there are 0, 1, or 2 local extremes in 0 ≤ φB ≤ 180°.",
        "Fig. 10A: with R_C = R_λ the bifurcation angle does not depend on R_λ (largest difference of the general "
        "solver from Eq. A10)":
            "The φ0(φB) -dependency is uniquely determined by the relative length of middle segment λ2 and the exponent "
            "of the torque characteristic v, but not by R_λ (Fig. 10A).",
        "Fig. 10B: the ν above which the working range at φ0 = 170° extends (largest increase of the quasi-symmetric "
        "shortening, |φ12 − φ23| ≤ 10°, traced Q = 0 paths)":
            "Depending on the nominal angle (here 170°) a critical value of v (here 1.7) must be exceeded to extend "
            "the working range significantly",
        "Fig. 2B: the 2:5:5 design bifurcates at a shorter leg than 1:1:1 (λ_B, 2:5:5 minus 1:1:1, λ0 = 0.94, ν = 1)":
            "The bifurcation is shifted to smaller leg lengths due to the changed segment lengths (Fig. 2B).",
        "Fig. 2C: ν = 2 bifurcates at a shorter leg than ν = 1 (λ_B difference, 2:5:5, λ0 = 0.94)":
            "Introducing a nonlinear torque characteristic (exponent v = 2) shifts the bifurcation to smaller leg "
            "lengths (Fig. 2C).",
        "ν 1 → 2 enhances the working range significantly (maximal Δλ, λ2 = 0.42; 'significantly' read as > 10 %)":
            "With increasing v from 1 to 2 the working range is significantly enhanced.",
        "Fig. 9: a longer middle segment gives a larger maximal working range (smallest step, λ2 = 0.25–0.45, ν = 2)":
            "A large working range can be achieved either by long middle segments (λ2 near to 1/2) or high exponents "
            "of the torque characteristic ν.",
        "Fig. 9: the translational optimum needs a lower nominal angle than the angular one (φ0,MAX angular minus "
        "translational, λ2 = 0.42, ν = 2)":
            "For maximum translational working range (D) slightly lower nominal angles (B) are necessary than for "
            "maximum angular working range (A, C).",
        "Discussion: the human λ2 ≈ 0.42 lies where type II threatens for 1 ≤ ν ≤ 2 (distance of 0.42 inside "
        "[λ2,Crit(2), λ2,Crit(1)])":
            "In a human leg the relative length of the middle segment (shank) is approximately λ2 = 0.42."
            f"{GAP}This is about the region where the inserted type II-bifurcation threatens to reduce the working "
            "range dramatically for exponents v between 1 and 2",
        "Fig. 11B: ν = 2: Δλ > 0.6 for knee angles above about 120° and ankle angles 90–140° (smallest Δλ there)":
            "An almost optimal working range can be achieved for a wide area of different nominal angles (e.g. "
            "Δλ > 0.6 for nominal knee angles higher than about 120° and nominal ankle angles between 90° and 140°).",
        "Fig. 11A: ν = 1: the working range collapses when φ23⁰ exceeds φ23,Crit = 156.4° (Δλ at (120°, 165°) / at "
        "(120°, 150°); 'dramatically' read as < 0.5)":
            "For v = 1 the working range is dramatically reduced if φ23⁰ exceeds φ23,Crit (Tab. 1).",
        "Fig. 11F: ν = 2: loading reduces the asymmetry of φ12⁰ = 130° < φ23⁰ = 150° (angle of leg shortening α_Δφ)":
            "For v = 2 (Fig. 11F) and unequal nominal angles (φ12⁰ ≠ φ23⁰) the ratio R_Δφ reduces the asymmetry in "
            "joint angles (e.g. R_Δφ > 45° for φ12⁰ < φ23⁰ and vice versa).",
        "Fig. 11E: ν = 1: loading increases the asymmetry of φ12⁰ = 130° < φ23⁰ = 150° (angle of leg shortening α_Δφ)":
            "For nominal angles near the symmetrical axis and higher than about 100° the ratio of joint flexions R_Δφ "
            "indicates an increased asymmetry in joint angles at leg shortening.",
        "Fig. 2D: a biarticular spring (c13 = 0.05 c23) leaves the bifurcation where it is (|λ_B with − without|, "
        "2:5:5, ν = 1, λ0 = 0.94; 'not influenced' read as below 0.01)":
            "In contrast to Fig. 2C the location of the bifurcation point is not influenced.",
        "Results 3: the focus where the ankle lies on the leg axis at its nominal angle attracts the Q = 0 solutions "
        "of any knee angle, R_C and ν (largest |Q| there over 18 settings)":
            "there is no influence of neither the remaining nominal angle (Fig. 3C, here φ⁰₂₃), the stiffness ratio "
            "R_C (Fig. 3D) nor the exponent v on the location of this focus.",
        "Fig. 11E: ν = 1: only clearly bent ankles (φ12⁰ 80–95°, φ23⁰ 110–150°) shorten with α_Δφ above 45° "
        "(smallest α_Δφ there)":
            "Only for clearly bent ankle joints (less than about 100°) a reduced asymmetry in joint angles during leg "
            "shortening is indicated by angles α_Δφ higher than 45°.",
        "Fig. 11C/D: the R_C adjustment scales with the exponent (slope of R_C / R_λ − 1 over φ23⁰ − φ12⁰ at ν = 2 "
        "over ν = 1; 'scales with' read as in proportion to ν)":
            "The stiffness adaptation compensating the asymmetry in nominal angles scales with the exponent of the "
            "torque characteristic.",
        "a heel pad deformation of about 1 cm corresponds to full knee extension from about 165°":
            "In effect deformations of about 1 cm are allowed due to the highly nonlinear force-displacement "
            f"characteristic of the human heel pad{GAP}This corresponds to a complete leg extension starting at "
            "initial knee angles of about 165°.",
        **_tables(),
    },
    "ch4": {
        "Fig. 2 case: take-off angle":
            "at an angle of the take-off velocity of approximately 14° (measured angle: 21°)",
        "Fig. 2 case: leg-force peak in the first 20 ms":
            "Due to a high ground reaction force (up to approximately 5 kN) during the first 20 ms of ground contact",
        "Fig. 2A: the first peak and the prolonged second peak are not separated by a local minimum (local minima of "
        "F_Y between the first peak, within 20 ms, and take-off)":
            "In both cases, a sharp rise in ground reaction force (first peak) was followed by a prolonged force at a "
            "lower level (second peak), but the two peaks were not separated by a local minimum in the simulation.",
        "Fig. 2B: the tendon strain stays positive during contact (its minimum before the take-off event, where it "
        "returns to 0 by definition)":
            "The serial tendon had a positive strain during the whole ground contact period (SE in Fig. 2B).",
        "Fig. 2B: duration of the final concentric phase of the fibres":
            "The muscle fibres were shortening during the first few milliseconds and during the last 35 ms before "
            "take-off (CE in Fig. 2B)",
        "share of the energy taken up by the CE that it gives back":
            "Only 8 % of the energy transferred to the CE was given back to the point mass during the concentric phase "
            "(Fig. 4).",
        "share of the energy stored in the SE that is reused (SE release less the CE's simultaneous uptake, over the "
        "SE's stored energy)":
            "In contrast, in the SE approximately 80 % of the stored energy was reusable as mechanical energy.",
        "Fig. 3B: after maximal knee flexion the leg's force-length curve is almost linear (R² of a line; 'almost "
        "linear' read as R² ≥ 0.95)":
            "After maximum knee flexion, the path of the force-length curve was almost linear (Fig. 3B)",
        "Fig. 5B: size of the energy change at the optimal angle (9 m/s)":
            "The change in mechanical energy during the take-off phase was approximately ± 5 % while using an optimal "
            "angle of attack (Fig. 5B).",
        "Fig. 5B: above 5 m/s the optimum loses energy (largest energy change at the optimum, 6–12 m/s)":
            "For running speeds greater than 5 m/s optimal performance required a net loss of energy.",
        "Fig. 5B: at a low speed (4 m/s) the optimum gains energy (take-off / touch-down − 1)":
            "At lower approach velocities, the leg generated net positive work for optimal performance.",
        "Fig. 5B: at a low speed (4 m/s) the optimal angle is steeper than 70°":
            "This required optimum angles of attack that were steeper than 70° (Fig. 5B).",
        "Fig. 5C: at 6 m/s the take-off angle increases from α0 = 70° to 60° (difference)":
            "The angle of the velocity vector at take-off relative to the horizontal plane (take-off velocity angle, "
            "Fig. 5C) increased for decreased angles of attack if the running speed was less than 8 m/s.",
        "Fig. 5C: at 11 m/s the take-off angle does not increase (< 1°) from α0 = 70° to 60° (difference)":
            "At higher speeds, the angle of take-off velocity was insensitive to the angle of attack or even decreased "
            "slightly for small angles of attack.",
        "Fig. 6B: optimal angle of attack at R_A = 100":
            "For a realistic ratio of the fibre to tendon cross-sectional area of approximately 100"
            f"{GAP}the optimal angle of attack was approximately 65 - 70° (Fig. 6B).",
        "Fig. 6B: at R_A > 140 and α0 < 65° slightly higher distances (R_A = 150 minus R_A = 100 at α0 = 60°)":
            "At high ratios (R_A > 140) and angles of attack less than 65° slightly higher distances can be achieved.",
        "Fig. 6B: thick tendons (R_A < 30: 10, 20, 25) shift the optimum to steeper angles (the smallest best angle "
        "of the three)":
            "In contrast, for thick tendons (R_A < 30) this optimum shifted to steeper angles (more than 70°).",
        "Fig. 6C: the optimum is sharper for longer fibres (mean distance loss 5° either side of the best angle at "
        "R_ℓ = 25 % minus at 5 %)":
            "For longer fibres (larger R_ℓ) the optimum for α0 becomes more pronounced.",
        "Fig. 7: a force-length relation (ℓ_opt = 1.4 ℓ_f) increases the speed dependency of the optimal angle "
        "(spread over 6–12 m/s, with minus without)":
            "this leads to a slightly increased dependency of the predicted optimal angle on running speed "
            "(ℓ_f = ℓ_opt / 1.4 in Fig. 7)",
        "Fig. 7: the spring-mass model's (16 kN/m) optimal angle depends more on speed than the two-segment leg's "
        "(spread over 6–12 m/s, spring-mass minus two-segment)":
            "In contrast to a spring-mass system with a constant leg stiffness (Seyfarth et al., 1999), a realistic "
            "muscle automatically adapts its stiffness at different leg shortening velocities which keeps the optimal "
            "jumping techniques robust (Fig. 7).",
    },
    "ch5": {
        "preactivation VAS / SOL":
            "The level of preactivation at VAS was about 50% higher compared to SOL.",
        "preactivation RF − GLM":
            "the biarticular RF which was slightly less preactivated than the GLM",
        "GLM: largest CE lengthening velocity in contact":
            "(D) In GLM muscle fibres (CE) were shortening during the whole contact phase.",
        "Fig. 4: share of the passive peak from the ball torque M01 (inverse dynamics, M12 = M23 = M34 = 0, ball at "
        "rest)":
            "The passive force peak was largely (about 80%) due to ball torque M_01 which corresponded to the heel pad "
            "deformation.",
        "Fig. 8: smallest R_C = c12 / c23 during 0.3–0.9 t_C":
            "During active peak (0.3-0.9 t_C) the stiffness ratio R_C was well above 0.4.",
        "vertical displacement of the foot (ball)":
            "This led to displacements of the contacting foot which were clearly larger than observed experimentally "
            "(predicted vertical displacement Δy ≈ 7 cm).",
        "leg lengthening from touch-down to take-off, (ℓ(t_E) − ℓ(0)) / ℓ(0) ('limited' read as less than the "
        "measured 12.6 %)":
            "The predicted leg force-length relationship was characterised by a limited ability of leg lengthening "
            "during the take-off (Fig. 3A).",
        "the HATL segment aligns with the leg axis (angle between the HATL and ball → COM at take-off; 'aligned' "
        "read as within 10°)":
            "The orientation of the HATL segment aligned with the leg axis.",
        "heel contact during the passive peak: share of 10–30 ms with the heel loaded ('compensated by heel "
        "contact' read as loaded for more than half of it)":
            "During the passive peak (10 - 30 ms), shortfall in ankle joint stiffness (R_C < 0.4) was compensated by "
            "heel contact which prevents ankle over-flexion.",
        "VAS and SOL are fully activated during the whole stance":
            "To gain maximum performance, these muscles had to be fully activated during the whole stance phase.",
        "aponeurosis and tendon compliance reduce STV below 10 %":
            "the mechanical properties of aponeurosis and tendon of the serial elastic structures would reduce the "
            "stiffness variation below 10%.",
        "a delayed onset of GAS reduces the variance of leg stiffness":
            "For instance, a delayed inset of biarticular GAS resulted in a reduced variance in leg stiffness, e.g. a "
            "more elastic behaviour.",
        "an SE exponent of about 1.7 gives a linear leg force-length relation":
            "In fact, an exponent of about 1.7 would be necessary to result in a linear leg length – force "
            "relationship in the segmented system.",
        "Fig. 7: the peak VAS force depends more on ℓ_CE,OPT, width, q and N_ECC than on G and v_MAX (smallest "
        "change of A–D / largest of E–F, ±10 %)":
            "The increase in muscle force and the instant of peak muscle force were mainly influenced by ℓ_CE,OPT, "
            "width, q(t) and N_ECC (A–D).",
        "Fig. 7: the force descent depends more on G and v_MAX than on ℓ_CE,OPT, width, q and N_ECC (smallest RMS "
        "change after the peak of E–F / largest of A–D)":
            "The shape of force descent was sensitive to G and v_MAX (E–F).",
        "(5) VAS's fibres reach v_MAX at take-off (shortening speed at take-off / v_MAX = B_REL / A_REL × ℓ_CE,OPT; "
        "'reach' read as at least 0.9)":
            "(5) to reach the maximum shortening velocity v_MAX (here 12.7 m/s) at take-off",
        "Fig. 7D: N_ECC has no influence in the first 20 ms (largest force change / F_MAX, ±10 %; 'no influence' "
        "read as < 1 %)":
            "The first 20 ms no influence of N_ECC was found as the fibres were shortening.",
    },
}


#: numbers a stated value's band is built from (each must be among its quote's numbers)
_NUM = re.compile(r"\d+(?:\.\d+)?")
#: the stated forms whose numbers the thesis prints (an exact relation's value is computed, e.g. 1/ν)
_PRINTED_FORMS = ("printed", "about", "range", "tolerance", "inequality")


def _numbers(text: str) -> set:
    return {float(x) for x in _NUM.findall(normalise(text))}


def problems(claims: list, thesis: str | None) -> list:
    """What is wrong with the counted claims' quotes (claim dicts, as in ``scorecard.json``): a claim without thesis
    words (at least three), a stated number (its own or a part's) missing from them, words not in ``thesis`` (when
    given), or two claims whose scored statements overlap (one statement, two claims).  Empty when all is well."""
    out, spans = [], []
    for c in claims:
        if c["kind"] != "thesis":
            continue
        q = c.get("quote") or ""
        if len(q.split()) < 3:
            out.append(f"{c['claim']}: no quote of at least three words ({q!r})")
            continue
        for p in c.get("parts") or [c]:
            if p["form"] in _PRINTED_FORMS and not _numbers(p["thesis"]) <= _numbers(q):
                out.append(f"{p['claim']}: stated {p['thesis']!r} has numbers not in the quote {q!r}")
        if thesis is not None:
            at = find(q, thesis)
            if at is None:
                out.append(f"{c['claim']}: quote not in the thesis: {q!r}")
            else:
                spans.append((at[-1], c["claim"]))   # the statement scored (fragments before it: context)
    spans.sort()
    for (a, na), (b, nb) in zip(spans, spans[1:]):
        if b[0] < a[1]:
            out.append(f"'{na}' and '{nb}' quote overlapping words: one statement, two claims")
    return out


def attach(key: str, claims) -> None:
    """Set each claim's ``quote`` from :data:`QUOTES` (composite claims keep their own words)."""
    table = QUOTES.get(key, {})
    for c in claims:
        if not c.quote and c.claim in table:
            c.quote = table[c.claim]
