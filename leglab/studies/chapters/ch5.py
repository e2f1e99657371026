"""Report section ch. V: the long jumper in MuJoCo (thesis ch. V Results, Discussion, Figs. 2-8)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from leglab.studies.chapters.section import Figure
from leglab.studies.scoring import Claim, about, above, below, composite, exact, printed, span

#: the section's figures, declared once: key -> (file, caption); claims refer to them by ``FIGURES[key].file``
FIGURES = {
    "fig3_grf": Figure("ch5_fig3_grf.png",
                    "Figs. 2/3A: GRF of leglab's optimal long jump (rigid model)"),
    "fig3b_4_analysis": Figure("ch5_fig3b_4_analysis.png",
                    'Figs. 3A, 3B, 4, 5, 8: leg force against leg length, leg stiffness, the GRF split into muscle and '
                    'no-muscle parts, muscle forces, ankle and knee rotational stiffness with R_C'),
    "fig6_lengths": Figure("ch5_fig6_lengths.png",
                    'Fig. 6: SE and CE displacements of SOL, VAS, RF and GLM against L_SE,0 and L_CE,OPT during contact'),
    "wobbling_grf": Figure("ch5_wobbling_grf.png",
                    'Beyond the thesis: GRF of the long jumper with wobbling masses (ch. V Discussion), its own optimum'),
    "fig7_vas_sensitivity": Figure("ch5_fig7_vas_sensitivity.png",
                    'Fig. 7: sensitivity of the VAS force pattern to ℓ_CE,OPT, width, q(t), N_ECC, curvature and v_MAX '
                    '(recorded ℓ_CE(t), q(t) of the optimum)'),
}


_STIFF = ("the default's stimulation is the global optimum of the identified model: five preactivations near their "
          "q → 1 feasibility bound (docs/discussion.md, docs/verdict.json)")

# the measured cause of a miss, by whether the thesis's own stimulation (params.THESIS_OPTIMUM_ONSETS) reproduces
# the claim in the same model (the report prints that run's value beside each miss)
_OPT = "the stimulation: the thesis's own stimulation reproduces it in this model"
_MODEL = ("the model, not the stimulation: the thesis's own stimulation misses it too in this model (its value under "
          "each open modelling choice: docs/mechanics.md)")
#: Fig. 6's fibre-extension onsets are identification targets since issue 30 (leglab.studies.identify.FIG6_TARGETS)
_CE_ONSET = {"SOL": "the model, not the stimulation: SOL's fibres extend from 0.2 ms in every "
             "touch-down state and fibre reading tried (docs/mechanics.md)",
             "VAS": _MODEL + "; a fitted target (the identification reaches 17.6 ms, a threshold crossing)",
             "RF": _OPT + "; a fitted target"}

#: Thesis ch. V claims on the default (rigid) long jumper: (key of :func:`jump_values`, stated value, label, unit,
#: source, measured cause of a miss ("" where leglab reproduces it)).  tests/test_longjump.py asserts each (misses
#: as strict xfails, so that a fix shows).
JUMP_TARGETS = (
    ("distance_m", printed("5.72"), "jump distance", "m", "ch. V Fig. 2",
     "the global optimum of the identified model jumps farther (docs/discussion.md, docs/verdict.json)"),
    ("contact_time_ms", about(115.0, "about 115 ms"), "contact time", "ms", "ch. V Results", _OPT),
    ("passive_peak_kN", span(4.0, 8.0, "4000–8000 N, described precisely"), "passive peak (largest local maximum "
     "in the first half of contact)", "kN", "ch. V Results", _STIFF),
    ("passive_peak_ms", below(40.0, "within the first 30–40 ms"), "passive peak time", "ms", "ch. V Results", ""),
    ("active_peak_kN", span(2.5, 4.5, "2500–4500 N"), "active peak", "kN", "ch. V Results", ""),
    ("active_peak_rel", below(0.5, "somewhat earlier than the measured half contact time"), "active peak time / t_C",
     "", "ch. V Results", ""),
    ("k_act_kN_per_m", printed("17.8"), "active leg stiffness k_ACT", "kN/m", "ch. V Fig. 3",
     _STIFF),
    ("stv_percent", printed("15.4"), "stiffness variation STV", "%", "ch. V Fig. 3",
     _STIFF + "; the identified aponeurosis compliance lowers it (docs/discussion.md)"),
    ("knee_flexion_deg", printed("25"), "knee flexion", "°", "ch. V Results", _STIFF),
    ("ankle_flexion_deg", printed("30"), "ankle flexion", "°", "ch. V Results", _STIFF),
    ("pre_VAS", printed("32"), "preactivation N_PREACT of VAS", "%", "ch. V Results", _STIFF),
    ("pre_SOL", printed("23"), "preactivation N_PREACT of SOL", "%", "ch. V Results", _STIFF),
    ("pre_GLM", printed("12.5"), "preactivation N_PREACT of GLM", "%", "ch. V Results", _STIFF),
    ("pre_RF", printed("7.1"), "preactivation N_PREACT of RF", "%", "ch. V Results", _STIFF),
    ("stim_GAS", exact(0.0, 1e-9, "dropped out (0)"), "largest stimulation of GAS during stance", "",
     "ch. V Results", "the optimum switches GAS on during contact (docs/discussion.md)"),
    ("stim_HAM", exact(0.0, 1e-9, "dropped out (0)"), "largest stimulation of HAM during stance", "",
     "ch. V Results", "the optimum preactivates HAM (docs/discussion.md)"),
    ("pre_ratio_VAS_SOL", about(1.5, "about 50 % higher"), "preactivation VAS / SOL", "", "ch. V Discussion",
     _STIFF),
    ("pre_RF_minus_GLM", below(0.0, "RF slightly less preactivated than GLM"), "preactivation RF − GLM", "%",
     "ch. V Discussion", _STIFF + " (RF highest)"),
    ("SOL_peak_N", about(7000.0, "almost 7000 N"), "SOL peak force", "N", "ch. V Results", _OPT),
    ("VAS_peak_N", about(7000.0, "almost 7000 N"), "VAS peak force", "N", "ch. V Results", ""),
    ("SOL_peak_fmax", printed("1.3"), "SOL peak force / F_MAX", "", "ch. V Results", _OPT),
    ("VAS_peak_fmax", printed("1.2"), "VAS peak force / F_MAX", "", "ch. V Results", _OPT),
    ("SOL_peak_rel", printed("0.47"), "SOL peak time / t_C", "", "ch. V Discussion", _MODEL),
    ("VAS_peak_rel", printed("0.43"), "VAS peak time / t_C", "", "ch. V Discussion", _MODEL),
    ("RF_peak_kN", printed("2.6"), "RF peak force", "kN", "ch. V Results", _OPT),
    ("RF_peak_fmax", printed("1.33"), "RF peak force / F_MAX", "", "ch. V Results", _MODEL),
    ("RF_peak_ms", printed("60"), "RF peak time", "ms", "ch. V Results", _MODEL),
    ("GLM_peak_N", about(1800.0, "about 1800 N"), "GLM early peak force", "N", "ch. V Results", _OPT),
    ("GLM_peak_fmax", about(0.55, "about 0.55 F_MAX"), "GLM peak force / F_MAX", "", "ch. V Results", _OPT),
    ("GLM_peak_ms", printed("35"), "GLM peak time", "ms", "ch. V Results", _MODEL),
    ("GLM_vce_max", below(0.0, "shortening during the whole contact"), "GLM: largest CE lengthening velocity in "
     "contact", "m/s", "ch. V Results, Fig. 6D", _MODEL),
    *[(f"{m}_se_stretch_cm", span(0.4, 1.0, "about 0.4–1 cm"), f"{m}: largest SE stretch l_SE − L_SE,0", "cm",
       "ch. V Results, Fig. 6", "" if m == "VAS" else _MODEL) for m in ("SOL", "VAS", "RF")],
    *[(f"{m}_ce_elong_cm", span(1.5, 2.0, "about 1.5–2 cm"), f"{m}: largest CE elongation from touch-down", "cm",
       "ch. V Results, Fig. 6", _OPT if m == "VAS" else "") for m in ("SOL", "VAS", "RF")],
    *[(f"{m}_ce_delay_ms", span(20.0, 40.0, "20–40 ms"), f"{m}: CE maximum after the SE maximum (delay)", "ms",
       "ch. V Results, Fig. 6", _OPT if m == "SOL" else "") for m in ("SOL", "VAS", "RF")],
    *[(f"{m}_ce_onset_ms", span(20.0, 30.0, "about 20–30 ms"), f"{m}: fibre extension starts (ℓ_CE 0.1 mm "
       "beyond its touch-down length)", "ms", "ch. V Fig. 6 caption", _CE_ONSET[m]) for m in ("SOL", "VAS", "RF")],
    *[(f"{m}_lce_max_rel", below(1.0, "below ℓ_CE,OPT"), f"{m}: largest ℓ_CE / ℓ_CE,OPT in contact", "",
       "ch. V Results", "") for m in ("SOL", "VAS", "RF", "GLM")],
    ("m01_share_percent", about(80.0, "about 80 %"), "Fig. 4: share of the passive peak from the ball torque M01 "
     "(inverse dynamics, M12 = M23 = M34 = 0, ball at rest)", "%", "ch. V Results, Fig. 4", ""),
    ("rc_min_active", above(0.4, "well above 0.4"), "Fig. 8: smallest R_C = c12 / c23 during 0.3–0.9 t_C", "",
     "ch. V Fig. 8", _MODEL),
    ("rc_min_40_100", span(0.4, 0.8, "0.4–0.8"), "Fig. 8: smallest R_C during 40–100 ms", "", "ch. V Results", _MODEL),
    ("rc_max_40_100", span(0.4, 0.8, "0.4–0.8"), "Fig. 8: largest R_C during 40–100 ms", "", "ch. V Results", ""),
    ("rc_max_10_30", below(0.4, "lower than 0.4"), "Fig. 8: largest R_C during 10–30 ms", "", "ch. V Results", _MODEL),
    ("rc_max_last_10", below(0.4, "lower than 0.4"), "Fig. 8: largest R_C in the last 10 ms of contact", "",
     "ch. V Results", ""),
    *[(f"{j}_early_ratio", above(1.0, "high rotational stiffnesses"), f"Fig. 8: {name} in the first 10 ms over its "
       "largest value after 40 ms ('high' read as above every later value)", "", "ch. V Results", why)
      for j, name, why in (("c12", "largest ankle stiffness c12", ""),
                           ("c23", "largest knee stiffness c23", "in leglab's jumps c23 is negative in the first 10 ms: "
                            "the knee extends past Eq. 4's linearly moving rest angle φ⁰ while its extensors pull"))],
    ("c12_max_late", below(20.0, "less than 20 N m/deg"), "Fig. 8: largest ankle stiffness c12 after 40 ms "
     "(until 10 ms before take-off)", "N m/deg", "ch. V Results", ""),
    ("c23_max_late", below(20.0, "less than 20 N m/deg"), "Fig. 8: largest knee stiffness c23 after 40 ms", "N m/deg",
     "ch. V Results", _OPT),
    ("foot_drop_cm", about(7.0, "Δy ≈ 7 cm"), "vertical displacement of the foot (ball)", "cm", "ch. V Discussion",
     _OPT),
    ("q_VAS_0", printed("0.31"), "Fig. 7: VAS active state q at touch-down", "", "ch. V Results",
     _STIFF + " (q = 1); the thesis's stimulation misses too: steady fibres are the nearest reading the text "
     "supports, isometric ones give 0.46 (docs/discussion.md, touch-down fibre state)"),
    ("q_VAS_mid", about(1.0, "q ≈ 1 at midstance"), "Fig. 7: VAS active state q at t_C / 2", "", "ch. V Results", ""),
    ("leg_lengthening_percent", below(12.6, "a limited ability of leg lengthening"),
     "leg lengthening from touch-down to take-off, (ℓ(t_E) − ℓ(0)) / ℓ(0) ('limited' read as less than the measured "
     "12.6 %)", "%", "ch. V Results, Fig. 3A", ""),
)


def jump_values(r) -> dict:
    """The values :data:`JUMP_TARGETS` scores, computed from a long-jump result ``r`` (None where undefined)."""
    from leglab import analysis
    from leglab.physics import params
    from leglab.physics.chain import Chain
    from leglab.physics.grf import grf_peaks
    mask, t_c = analysis.contact_phase(r)
    t = r.t[mask]
    fy = r.grf[mask, 1]
    passive, active = grf_peaks(t, fy, t_c, passive_until=0.5 * t_c)   # no 40 ms window: the time can fail
    k_act, stv = analysis.active_stiffness(r)
    ank, knee = analysis.flexion(r)
    pre = {m: 100 * v for m, v in r.preactivation.items()}
    onsets = analysis.ce_extension_onsets(r)
    v = dict(distance_m=r.distance, contact_time_ms=1e3 * t_c,
             passive_peak_kN=None if passive.value is None else passive.value / 1e3,
             passive_peak_ms=None if passive.time is None else passive.time * 1e3,
             active_peak_kN=None if active.value is None else active.value / 1e3,
             active_peak_rel=None if active.time is None else active.time / t_c,
             k_act_kN_per_m=None if k_act is None else k_act / 1e3, stv_percent=None if stv is None else 100 * stv,
             knee_flexion_deg=knee, ankle_flexion_deg=ank,
             pre_ratio_VAS_SOL=pre["VAS"] / pre["SOL"] if pre["SOL"] > 0 else None,
             pre_RF_minus_GLM=pre["RF"] - pre["GLM"], foot_drop_cm=100 * analysis.foot_vertical_displacement(r))
    v.update({f"pre_{m}": pre[m] for m in ("VAS", "SOL", "GLM", "RF")})
    v.update({f"stim_{m}": float(np.max(r.stim[m][mask])) for m in ("GAS", "HAM")})
    for m in r.muscles:
        f_max, l_opt, l_se0 = params.THESIS_MUSCLE_TABLE[m]
        f = r.fse[m][mask]
        k = int(np.argmax(f))
        lce, lse = r.lce[m][mask], r.lse[m][mask]
        vce = np.gradient(lce, t)
        k_ce, k_se = int(np.argmax(lce)), int(np.argmax(lse))
        v.update({f"{m}_peak_N": float(f[k]), f"{m}_peak_kN": float(f[k]) / 1e3, f"{m}_peak_fmax": float(f[k]) / f_max,
                  f"{m}_peak_rel": float(t[k] / t_c), f"{m}_peak_ms": float(t[k] * 1e3),
                  f"{m}_vce_max": float(np.max(vce)), f"{m}_se_stretch_cm": 100 * float(np.max(lse) - l_se0),
                  f"{m}_ce_elong_cm": 100 * float(lce[k_ce] - lce[0]), f"{m}_ce_delay_ms": 1e3 * float(t[k_ce] - t[k_se]),
                  f"{m}_ce_onset_ms": None if onsets[m] is None else 1e3 * onsets[m],
                  f"{m}_lce_max_rel": float(np.max(lce) / l_opt)})
    # Fig. 4: the ball torque's share of the passive peak (inverse dynamics of the rigid chain)
    v["m01_share_percent"] = None
    if not r.inputs.get("wobbling") and passive.time is not None:
        td, _, f_m01 = analysis.force_decomposition(r, Chain(params.ONE_LEG_SEGMENTS), ball_acceleration=False)
        k = int(np.argmin(np.abs(td - passive.time)))
        v["m01_share_percent"] = 100 * float(f_m01[k] / passive.value)
    # Fig. 8: joint stiffness and R_C in the windows the thesis names
    tj, c = analysis.joint_stiffness(r)
    _, rc = analysis.stiffness_ratio(r)

    def window(x, lo, hi, fn):
        sel = (tj >= lo) & (tj <= hi) & np.isfinite(x)
        return float(fn(x[sel])) if sel.any() else None
    deg = math.pi / 180.0
    v.update(rc_min_active=window(rc, 0.3 * t_c, 0.9 * t_c, np.min), rc_min_40_100=window(rc, 0.040, 0.100, np.min),
             rc_max_40_100=window(rc, 0.040, 0.100, np.max), rc_max_10_30=window(rc, 0.010, 0.030, np.max),
             c12_max_late=window(c[:, 0] * deg, 0.040, t_c - 0.010, np.max),
             c23_max_late=window(c[:, 1] * deg, 0.040, t_c - 0.010, np.max),
             rc_max_last_10=window(rc, t_c - 0.010, t_c, np.max))
    for j, name in ((0, "c12"), (1, "c23")):
        early, late = window(c[:, j], 0.0, 0.010, np.max), window(c[:, j], 0.040, t_c - 0.010, np.max)
        v[f"{name}_early_ratio"] = None if early is None or not late else early / late
    length = analysis.leg_length(r)[mask]
    v["leg_lengthening_percent"] = 100 * float(length[-1] / length[0] - 1)
    q = r.q["VAS"][mask]
    v.update(q_VAS_0=float(q[0]), q_VAS_mid=float(np.interp(0.5 * t_c, t, q)))
    return v


#: the figure that shows each :data:`JUMP_TARGETS` value, by its key (declared once; the others are on the GRF figure,
#: which marks the passive and active peaks)
SHOWN_IN = {
    "fig6_lengths": tuple(f"{m}_{q}" for q in ("se_stretch_cm", "ce_elong_cm", "ce_delay_ms", "ce_onset_ms")
                          for m in ("SOL", "VAS", "RF")) + tuple(f"{m}_lce_max_rel" for m in ("SOL", "VAS", "RF", "GLM")),
    "fig3b_4_analysis": ("k_act_kN_per_m", "stv_percent", "SOL_peak_N", "VAS_peak_N", "SOL_peak_fmax", "VAS_peak_fmax",
                         "SOL_peak_rel", "VAS_peak_rel", "RF_peak_kN", "RF_peak_fmax", "RF_peak_ms", "GLM_peak_N",
                         "GLM_peak_fmax", "GLM_peak_ms", "m01_share_percent", "rc_min_active", "rc_min_40_100",
                         "rc_max_40_100", "rc_max_10_30", "rc_max_last_10", "c12_max_late", "c23_max_late",
                         "c12_early_ratio", "c23_early_ratio", "leg_lengthening_percent"),
}


#: one thesis statement with several numbers: (claim, the thesis's words, source, the :data:`JUMP_TARGETS` keys it
#: holds); each is one composite claim (:func:`leglab.studies.scoring.composite`), its parts shown beneath it
STATEMENTS = (
    ("preactivation levels", "The maximum level of preactivation N_PREACT was observed in VAS (32%) and SOL (23%), "
     "followed by GLM (12.5%) and RF (7.1%)", "ch. V Results", ("pre_VAS", "pre_SOL", "pre_GLM", "pre_RF")),
    ("GAS and HAM dropped out", "or completely dropped out during the whole stance phase (GAS and HAM)",
     "ch. V Results", ("stim_GAS", "stim_HAM")),
    ("knee and ankle flexion", "a similar range of flexion (knee: 25°; ankle: 30°)", "ch. V Results",
     ("knee_flexion_deg", "ankle_flexion_deg")),
    ("active leg stiffness and its variation", "the variation in leg stiffness (STV) took 15.4 % of the mean "
     "stiffness k_ACT = 17.8 kN/m", "ch. V Results, Fig. 3", ("k_act_kN_per_m", "stv_percent")),
    ("SOL and VAS peak forces", "The highest forces were produced by SOL and VAS (almost 7000 N, 1.3 and 1.2 F_MAX)",
     "ch. V Results", ("SOL_peak_N", "VAS_peak_N", "SOL_peak_fmax", "VAS_peak_fmax")),
    ("SOL and VAS peak times", "maximum forces present at about half the contact time (VAS 0.43 t_C, SOL 0.47 t_C)",
     "ch. V Discussion", ("VAS_peak_rel", "SOL_peak_rel")),
    ("RF maximum", "RF had broad maximum of 2.6 kN (1.33 F_MAX) at 60 ms after touch-down", "ch. V Results",
     ("RF_peak_kN", "RF_peak_fmax", "RF_peak_ms")),
    ("GLM early peak", "The force shape of GLM was characterised by an early peak of about 1800 N (0.55 F_MAX) at "
     "35 ms after touch-down", "ch. V Results", ("GLM_peak_N", "GLM_peak_fmax", "GLM_peak_ms")),
    ("SE stretch of SOL, VAS, RF", "Within the MTC's of SOL, VAS and RF the stretch occurred first in the serial "
     "elements (SE) with maximum displacements of about 0.4 - 1 cm", "ch. V Results, Fig. 6",
     tuple(f"{m}_se_stretch_cm" for m in ("SOL", "VAS", "RF"))),
    ("CE delay after the SE and CE elongation of SOL, VAS, RF", "The contractile elements (CE) followed the stretch "
     "with a delay of 20 - 40 ms and reach their maximum elongations (about 1.5 - 2 cm) in the second half of the "
     "stance phase", "ch. V Results, Fig. 6",
     tuple(f"{m}_{q}" for q in ("ce_delay_ms", "ce_elong_cm") for m in ("SOL", "VAS", "RF"))),
    ("fibre extension delayed in SOL, VAS, RF", "(A–C) In SOL, VAS and RF extension of the muscle fibres was delayed "
     "by about 20 – 30 ms", "ch. V Fig. 6 caption", tuple(f"{m}_ce_onset_ms" for m in ("SOL", "VAS", "RF"))),
    ("fibres below the optimal length", "In all four muscles, muscle fibres were operating below the optimal fibre "
     "length", "ch. V Results", tuple(f"{m}_lce_max_rel" for m in ("SOL", "VAS", "RF", "GLM"))),
    ("high joint stiffness in the first 10 ms", "muscle preactivation resulted in high rotational stiffnesses at knee "
     "and ankle joint (c_12, c_23) during the first 10 ms after touch-down", "ch. V Results",
     ("c12_early_ratio", "c23_early_ratio")),
    ("joint stiffness after 30–40 ms", "After 30 – 40 ms steadily descending stiffness values of less than 20 Nm/deg "
     "(1146 Nm/rad) were observed", "ch. V Results", ("c12_max_late", "c23_max_late")),
    ("R_C during 40–100 ms", "During the active phase (40 – 100 ms) stiffness ratios R_C between 0.4 and 0.8 were "
     "observed", "ch. V Results", ("rc_min_40_100", "rc_max_40_100")),
    ("R_C below 0.4 early and late", "The first 10–30 ms and at the end of the ground contact (last 10 ms) R_C values "
     "lower than 0.4 were found", "ch. V Results", ("rc_max_10_30", "rc_max_last_10")),
    ("VAS activation from touch-down to midstance", "The increasing activation level (q = 0.31 for t=0) till midstance "
     "(q ≈ 1)", "ch. V Results", ("q_VAS_0", "q_VAS_mid")),
)

#: the identification's targets (leglab.studies.identify.TARGETS keys) and the :data:`JUMP_TARGETS` key of each: these
#: claims are fitted values (kind "fitted"), shown with their residual, never counted (tests check the two lists agree)
FITTED = {"distance_m": "distance_m", "contact_time_s": "contact_time_ms", "passive_peak_N": "passive_peak_kN",
          "passive_peak_time_s": "passive_peak_ms", "active_peak_N": "active_peak_kN",
          "active_peak_rel": "active_peak_rel", "k_act_N_per_m": "k_act_kN_per_m", "stv": "stv_percent",
          "knee_flexion_deg": "knee_flexion_deg", "ankle_flexion_deg": "ankle_flexion_deg",
          "SOL_ce_onset_s": "SOL_ce_onset_ms", "VAS_ce_onset_s": "VAS_ce_onset_ms", "RF_ce_onset_s": "RF_ce_onset_ms"}


def _fitted_reason(key: str, value, unit: str, optimum) -> str:
    from leglab.studies import identify
    ident = {FITTED[k]: (k, v, p) for k, v, p, _ in identify.TARGETS}
    k, target, precision = ident[key]
    scale = {"contact_time_s": 1e3, "passive_peak_N": 1e-3, "active_peak_N": 1e-3, "k_act_N_per_m": 1e-3,
             "stv": 100.0, "passive_peak_time_s": 1e3, "SOL_ce_onset_s": 1e3, "VAS_ce_onset_s": 1e3,
             "RF_ce_onset_s": 1e3}.get(k, 1.0)
    res = "missing" if value is None else f"{(value / scale - target) / precision:+.2f} precisions"
    opt = "–" if optimum is None else f"{optimum:.4g} {unit}".strip()
    return (f"a target of the touch-down identification (leglab.studies.identify, precision {precision * scale:g} "
            f"{unit}): the value is the thesis's stimulation's, residual {res}; leglab's optimum gives {opt}")


def jump_claims(r, fig: str = "", thesis_run=None, figures: dict | None = None) -> list:
    """The thesis's ch. V statements on a long-jump result: :data:`JUMP_TARGETS`, grouped into one composite claim per
    statement (:data:`STATEMENTS`), a missing value *not reproduced*.  The identification's targets (:data:`FITTED`)
    are fitted values: with ``thesis_run`` (the same model driven by the thesis's stimulation, the run they were
    fitted on) they show that run's value and residual; every other miss states that run's value beside its own.
    ``figures``: the figure file of a value's key (the others get ``fig``)."""
    from leglab.studies.scoring import verdict
    values = jump_values(r)
    alt = jump_values(thesis_run) if thesis_run is not None else {}
    fitted = set(FITTED.values())
    parts = {}
    for key, stated, label, unit, source, reason in JUMP_TARGETS:
        fig_k = (figures or {}).get(key, fig)
        if key in fitted:
            value = alt[key] if thesis_run is not None else values[key]
            c = Claim(label, stated, value, unit, source, _fitted_reason(key, value, unit, values[key]), kind="fitted",
                      figure=fig_k, absent="not reproduced")
        elif key == "q_VAS_mid" and values["q_VAS_0"] is not None and values["q_VAS_0"] >= 1.0 - 1e-3:
            c = Claim(label, stated, values[key], unit, source, reason, figure=fig_k, absent="not reproduced",
                      construction=f"VAS is at q = {values['q_VAS_0']:.3f} from touch-down (preactivated to its limit)")
        else:
            c = Claim(label, stated, values[key], unit, source, reason, figure=fig_k, absent="not reproduced")
            if c.verdict != "reproduced" and alt.get(key) is not None:
                v = alt[key]
                c.reason = (c.reason + "; " if c.reason else "") + (
                    f"with the thesis's stimulation: {v:.4g} {unit}".strip() + f" ({verdict(v, stated.lo, stated.hi)})")
        parts[key] = c
    grouped = {k: st for st in STATEMENTS for k in st[3]}
    out = []
    for key, *_ in JUMP_TARGETS:
        if key not in grouped:
            out.append(parts[key])
        elif key == grouped[key][3][0]:
            label, words, source, keys = grouped[key]
            members = [parts[k] for k in keys]
            kind = "fitted" if all(p.kind == "fitted" for p in members) else "thesis"
            out.append(composite(label, words, members, source, kind=kind))
    return out


def discussion_claims(r, fig: str = "") -> list:
    """Ch. V statements beyond :data:`JUMP_TARGETS`: the HATL's alignment, the heel during the passive peak, the fully
    activated monoarticular muscles (by construction) and the Discussion's studies leglab does not run."""
    from leglab import analysis
    mask, t_c = analysis.contact_phase(r)
    phi4 = np.cumsum(r.joint_angles[mask], axis=1)[-1, 3]
    leg = r.com[mask][-1] - r.ball[mask][-1]
    hatl = abs(math.degrees(phi4 - math.atan2(leg[1], leg[0])))
    t = r.t[mask]
    window = (t >= 0.010) & (t <= 0.030)
    heel = 100.0 * float(np.mean(r.ball_torque[mask][window] < -analysis.HEEL_LOAD_THRESHOLD)) if window.any() \
        else None
    leg0 = r.com[mask][0] - r.ball[mask][0]
    hatl0 = abs(math.degrees(np.cumsum(r.joint_angles[mask][0])[3] - math.atan2(leg0[1], leg0[0])))
    study = "the study (a re-optimised long jump per setting) is not implemented"
    tk, k, _ = analysis.leg_stiffness(r)
    act = (tk >= 0.3 * t_c) & (tk <= 0.9 * t_c) & np.isfinite(k)
    slope = r2 = None
    if act.sum() > 3:
        coef = np.polyfit(tk[act], k[act], 1)
        fit = np.polyval(coef, tk[act])
        slope, r2 = float(coef[0]) * 1e-3 * 1e-3, float(1.0 - np.sum((k[act] - fit) ** 2) / np.sum((k[act] - k[act].mean()) ** 2))
    tj, c = analysis.joint_stiffness(r)
    cw = (tj >= 0.3 * t_c) & (tj <= 0.9 * t_c)
    factor = [None if not np.any(cw & np.isfinite(c[:, j]) & (c[:, j] > 0)) else
              float(np.nanmax(c[cw, j]) / np.nanmin(np.where(c[cw, j] > 0, c[cw, j], np.nan))) for j in (0, 1)]
    return [
        composite("an almost linear decrease in leg stiffness during the active phase", "An almost linear decrease in "
                  "leg stiffness was found during the active phase (Fig. 3B)", [
                      Claim("k_LEG(t) decreases over 0.3–0.9 t_C (slope of a line)", below(0.0, "decrease"), slope,
                            "kN/m per ms", "ch. V Results", figure=fig),
                      Claim("k_LEG(t) is almost linear over 0.3–0.9 t_C (R² of that line; 'almost linear' read as "
                            "R² ≥ 0.95)", above(0.95, "almost linear"), r2, "", "ch. V Results",
                            "the model's stiff leg, whose k_ACT and STV (fitted targets) miss too (docs/mechanics.md)",
                            figure=fig)],
                  "ch. V Results"),
        composite("the joint stiffnesses change by a factor 2–3 during the active phase", "although the instantaneous "
                  "joint stiffness values were changing by a factor 2 - 3", [
                      Claim(f"{name}: largest / smallest value over 0.3–0.9 t_C", span(2.0, 3.0, "a factor 2 - 3"), f_,
                            "", "ch. V Discussion", "R_C misses in this phase too; the thesis's own stimulation misses "
                            "R_C as well (the model, not the stimulation: docs/mechanics.md)", figure=fig)
                      for name, f_ in (("ankle stiffness c12", factor[0]), ("knee stiffness c23", factor[1]))],
                  "ch. V Discussion"),
        Claim("the HATL segment aligns with the leg axis (angle between the HATL and ball → COM at take-off; "
              "'aligned' read as within 10°)", below(10.0, "aligned with the leg axis"), hatl, "°", "ch. V Results",
              f"the HATL is {hatl0:.0f}° off the leg axis at touch-down", figure=fig),
        Claim("heel contact during the passive peak: share of 10–30 ms with the heel loaded ('compensated by heel "
              "contact' read as loaded for more than half of it)", above(50.0, "compensated by heel contact"), heel, "%",
              "ch. V Discussion", figure=fig),
        Claim("VAS and SOL are fully activated during the whole stance", exact(1.0, 1e-12, "fully activated"),
              float(min(np.min(r.stim["VAS"][mask]), np.min(r.stim["SOL"][mask]))), "", "ch. V Discussion",
              construction="every muscle's STIM switches once to 1 and stays there (the thesis's parametrisation)",
              figure=fig),
        Claim("aponeurosis and tendon compliance reduce STV below 10 %", below(10.0, "below 10 %"), None, "%",
              "ch. V Discussion", study + " (the identification's fit 2, 2.03 × SE strain, gives STV 19.1 % with the "
              "thesis's stimulation: docs/discussion.md)", absent="not reproduced", figure=fig),
        Claim("a delayed onset of GAS reduces the variance of leg stiffness", below(0.0, "reduced STV"), None, "%",
              "ch. V Discussion", study, absent="not reproduced", figure=fig),
        Claim("an SE exponent of about 1.7 gives a linear leg force-length relation", above(0.95, "linear"), None, "",
              "ch. V Discussion", study, absent="not reproduced", figure=fig),
    ]


def _vas_recompute(result):
    """The VAS CE force recomputed from a jump's recorded ℓ_CE(t), q(t) over the contact (VSB §5): (t, the contact
    mask, the muscle constants, F_MAX, ℓ_CE,OPT, q(t), force(c=constants, lo=ℓ_CE,OPT, qq=q) -> F_CE(t) in N)."""
    from leglab.jumpers import longjump
    from leglab.physics import params
    from leglab.physics.muscle import ce_force
    const = longjump.muscle_set().constants
    f_max, l_opt, _ = params.THESIS_MUSCLE_TABLE["VAS"]
    st = result.t <= result.contact_time
    t, lce = result.t[st], result.lce["VAS"][st]
    q = np.clip(result.q["VAS"][st], 1e-6, 1.0)
    vel = np.gradient(lce, t)

    def force(c=const, lo=l_opt, qq=q):
        return f_max * np.maximum(ce_force(vel / lo, np.clip(qq, 1e-6, 1.0), lce / lo, c), 0.0)
    return t, st, const, f_max, l_opt, q, force


def fig7_design_claims(result, fig: str = "") -> list:
    """Ch. V Fig. 7 and Discussion on the VAS force recomputed from the recorded ℓ_CE(t), q(t) (VSB §5):
    ℓ_CE,OPT = 10.3 cm or width 0.28 synchronise its peak with the maximum knee flexion, at a considerable loss of
    force; higher G or v_MAX steepen its descent; (5) the fibres reach v_MAX at take-off."""
    from dataclasses import replace

    from leglab import analysis
    t, st, const, f_max, l_opt, q, force = _vas_recompute(result)
    base = force()
    knee = analysis.inner_angles(result.joint_angles[st])[:, 1]
    t_flex = float(t[int(np.argmin(knee))])
    cases = {"ℓ_CE,OPT = 10.3 cm": force(lo=0.103), "width = 0.28": force(c=replace(const, width=0.28))}
    src = "ch. V Results (Fig. 7A, B)"

    def descent(f):     # mean slope from the peak to take-off (N/s; more negative: steeper)
        k = int(np.argmax(f))
        return float((f[-1] - f[k]) / (t[-1] - t[k])) if t[-1] > t[k] else None
    # G = 1 / A_REL and v_MAX = B_REL / A_REL (VSB §5): each raised and lowered by 10 % with the other fixed
    g_hi, g_lo = (force(c=replace(const, a_rel=const.a_rel / k, b_rel=const.b_rel / k)) for k in (1.1, 0.9))
    v_hi, v_lo = (force(c=replace(const, b_rel=const.b_rel * k)) for k in (1.1, 0.9))
    diff = (lambda a, b: None if a is None or b is None else (a - b) / f_max)
    v_ce = np.gradient(result.lce["VAS"][st], t)
    v_max = const.b_rel / const.a_rel * l_opt
    return [
        composite("Fig. 7A/B: ℓ_CE,OPT = 10.3 cm or width 0.28 synchronise the VAS force peak with the maximum knee "
                  "flexion", "Within the force time series (Fig. 7A: ℓ_CE,OPT = 10.3 cm; Fig. 7B: width = 0.28) "
                  "this could synchronise the force peak with the maximum joint flexion", [
                      Claim(f"{name}: |peak time − time of the maximum knee flexion| ('synchronise' read as within "
                            "5 ms)", below(5.0, "synchronise"), 1e3 * abs(float(t[int(np.argmax(f))]) - t_flex), "ms",
                            src, f"baseline peak {1e3 * float(t[int(np.argmax(base))]):.0f} ms, maximum knee flexion "
                            f"{1e3 * t_flex:.0f} ms", figure=fig) for name, f in cases.items()], src, figure=fig),
        composite("Fig. 7A/B: both cost a considerable loss of muscle force", "In both cases a considerable loss in "
                  "muscle force is observed", [
                      Claim(f"{name}: peak VAS force below the baseline's ('considerable' read as more than 10 %)",
                            above(10.0, "a considerable loss"), 100 * (1 - float(f.max() / base.max())), "%", src,
                            figure=fig) for name, f in cases.items()], src, figure=fig),
        composite("Fig. 7E/F: higher G and v_MAX steepen the descent of the VAS force", "A steeper decent of the "
                  "muscle force was observed for higher values for G and v_MAX", [
                      Claim(f"{name} + 10 % minus − 10 %: mean slope from the peak to take-off / F_MAX (negative: "
                            "steeper)", below(0.0, "steeper"), diff(descent(hi), descent(lo)), "1/s",
                            "ch. V Results (Fig. 7E, F)", why, figure=fig)
                      for name, hi, lo, why in (("G", g_hi, g_lo, ""),
                                                ("v_MAX", v_hi, v_lo, "at the recorded shortening speeds a higher v_MAX "
                                                 "leaves more concentric force (VSB's Hill law), so the descent is "
                                                 "shallower"))], "ch. V Results (Fig. 7E, F)",
                  figure=fig),
        Claim("(5) VAS's fibres reach v_MAX at take-off (shortening speed at take-off / v_MAX = B_REL / A_REL × "
              "ℓ_CE,OPT; 'reach' read as at least 0.9)", above(0.9, "to reach the maximum shortening velocity"),
              float(-v_ce[-1] / v_max), "", "ch. V Discussion", f"v_MAX = {const.b_rel / const.a_rel:.1f} ℓ_CE,OPT/s "
              "(the thesis's '12.7 m/s' is this value in ℓ_CE,OPT/s)", figure=fig),
    ]


def vas_sensitivity(result) -> dict:
    """Ch. V Fig. 7: the VAS CE force recomputed from the recorded ℓ_CE(t), q(t) of a jump with one parameter changed
    by ±10 % (ℓ_CE,OPT, width, q, N_ECC = VSB's f_asym, curvature = a_rel, v_MAX = b_rel; VSB §5).

    Returns {"peak": smallest peak-force change of A-D / largest of E-F, "descent": smallest descent change of E-F /
    largest of A-D (descent: RMS force change after the peak, over F_MAX), "n_ecc_early": largest force change over
    F_MAX of N_ECC ±10 % in the first 20 ms, "drift": largest difference of the recomputed baseline from the simulated
    F_SE - F_PE, over F_MAX, "curves": (t, baseline force, {parameter: [(factor, force)]}, peak change per
    parameter), what :func:`leglab.outputs.figures.vas_sensitivity_figure` draws}.
    """
    from dataclasses import replace
    t, st, const, f_max, l_opt, q, force = _vas_recompute(result)
    base = force()
    drift = float(np.max(np.abs(base - (result.fse["VAS"][st] - result.f_pe["VAS"][st]))) / f_max)
    cases = {"ℓ_CE,OPT": lambda k: force(lo=l_opt * k), "width": lambda k: force(c=replace(const, width=const.width * k)),
             "q(t)": lambda k: force(qq=q * k), "N_ECC": lambda k: force(c=replace(const, f_asym=const.f_asym * k)),
             "curvature G": lambda k: force(c=replace(const, a_rel=const.a_rel * k)),
             "v_MAX": lambda k: force(c=replace(const, b_rel=const.b_rel * k))}
    after = t > t[int(np.argmax(base))]
    early = t <= 0.020
    peak, descent, n_ecc_early, curves = {}, {}, 0.0, {}
    for name, fn in cases.items():
        curves[name] = [(k, fn(k)) for k in (0.9, 1.1)]
        peak[name] = max(abs(f.max() / base.max() - 1.0) for _, f in curves[name])
        descent[name] = max(float(np.sqrt(np.mean((f[after] - base[after]) ** 2))) / f_max for _, f in curves[name])
        if name == "N_ECC":
            n_ecc_early = max(float(np.max(np.abs(f[early] - base[early]))) / f_max for _, f in curves[name])
    a_d, e_f = ("ℓ_CE,OPT", "width", "q(t)", "N_ECC"), ("curvature G", "v_MAX")
    last = max(peak[k] for k in e_f)
    return {"peak": float(min(peak[k] for k in a_d) / last) if last > 0 else math.inf,
            "descent": float(min(descent[k] for k in e_f) / max(descent[k] for k in a_d)),
            "descent_each": descent, "n_ecc_early": n_ecc_early, "drift": drift, "curves": (t, base, curves, peak)}


def sensitivity_claims(s: dict, fig: str = "") -> list:
    """Fig. 7's claims from :func:`vas_sensitivity`'s result ``s``."""
    src = "ch. V Fig. 7"
    return [
        Claim("Fig. 7: the peak VAS force depends more on ℓ_CE,OPT, width, q and N_ECC than on G and v_MAX (smallest "
              "change of A–D / largest of E–F, ±10 %)", above(1.0, "mainly influenced by A–D"), s["peak"], "", src,
              figure=fig),
        Claim("Fig. 7: the force descent depends more on G and v_MAX than on ℓ_CE,OPT, width, q and N_ECC (smallest "
              "RMS change after the peak of E–F / largest of A–D)", above(1.0, "descent sensitive to E–F"),
              s["descent"], "", src + ", Discussion", "RMS changes after the peak / F_MAX: " + ", ".join(
                  f"{k} {v:.3f}" for k, v in s.get("descent_each", {}).items()), figure=fig),
        Claim("Fig. 7D: N_ECC has no influence in the first 20 ms (largest force change / F_MAX, ±10 %; 'no "
              "influence' read as < 1 %)", below(0.01, "no influence"), s["n_ecc_early"], "", "ch. V Results",
              "leglab's VAS fibres lengthen from the first millisecond (see 'fibre extension starts'), so N_ECC acts "
              "at once; the thesis's fibres shorten for 20 ms", figure=fig),
        Claim("Fig. 7 check: the recomputed VAS force matches the simulated F_SE − F_PE (largest difference / F_MAX)",
              below(0.02, "(consistency)"), s["drift"], "", "leglab",
              "the CE velocity is differentiated from the sampled ℓ_CE(t)", kind="self", figure=fig),
    ]


def run(out: Path, quick: bool, sec) -> None:
    from leglab import analysis
    from leglab.jumpers import longjump
    from leglab.outputs import figures
    from leglab.physics import params
    r = longjump.simulate()
    s = analysis.summary(r)
    stance = r.t <= r.contact_time + 0.005
    figures.grf_figure(r, sec.figure(FIGURES["fig3_grf"], out), t_max=float(r.t[stance][-1]),
                      peaks={"passive": (s["passive_peak_N"], s["passive_peak_time_s"]),
                             "active": (s["active_peak_N"], s["active_peak_time_s"])},
                      bands={"thesis passive 4–8 kN": (4000, 8000), "thesis active 2.5–4.5 kN": (2500, 4500)},
                      title="long jump take-off, rigid model, leglab's optimum")
    figures.longjump_analysis_figure(r, sec.figure(FIGURES["fig3b_4_analysis"], out))
    figures.longjump_lengths_figure(r, sec.figure(FIGURES["fig6_lengths"], out))
    shown = {key: FIGURES[fig].file for fig, keys in SHOWN_IN.items() for key in keys}
    sec.claims += jump_claims(r, FIGURES["fig3_grf"].file, longjump.simulate(dict(params.THESIS_OPTIMUM_ONSETS)),
                              shown)
    w = longjump.simulate(wobbling=True)
    figures.grf_figure(w, sec.figure(FIGURES["wobbling_grf"], out), title="long jump with wobbling masses (own optimum)",
                      bands={"passive 4–8 kN": (4000, 8000), "active 2.5–4.5 kN": (2500, 4500)},
                      t_max=w.contact_time)
    sec.claims += discussion_claims(r, FIGURES["fig3b_4_analysis"].file)
    sens = vas_sensitivity(r)
    figures.vas_sensitivity_figure(*sens["curves"], sec.figure(FIGURES["fig7_vas_sensitivity"], out))
    sec.claims += sensitivity_claims(sens, FIGURES["fig7_vas_sensitivity"].file)
    sec.claims += fig7_design_claims(r, FIGURES["fig7_vas_sensitivity"].file)
    rows = [[m, f"{f:.0f}", f"{lo:.3f}", f"{ls:.3f}"] for m, (f, lo, ls) in params.THESIS_MUSCLE_TABLE.items()]
    sec.tables.append(("Tab. 1: specific muscle parameters (as used; one leg)",
                       ["MTC", "F_MAX (N)", "ℓ_CE,opt (m)", "ℓ_SE,0 (m)"], rows))




