"""Cause isolation of the long jumper's open choices (issue 30): each reading the thesis's text allows, one at a time.

Every case drives the thesis's published stimulation (``params.THESIS_OPTIMUM_ONSETS``) through one jumper and
changes one thing: a definition of the analysis (computed on the same jump) or a modelling choice (a new jump).  The
outcomes are every ch. V value the scorecard scores (:func:`leglab.studies.chapters.ch5.jump_values`) plus what the
choices themselves are about: the heel's loaded intervals, the active peak's rise, Fig. 4's shares with both ball
accelerations, the touch-down active states.  ``scripts/mechanics_study.py`` runs it and writes docs/mechanics.json;
docs/discussion.md tabulates it with the thesis lines that decide each choice.
"""
from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.optimize import brentq

from leglab import analysis
from leglab.jumpers import longjump as lj
from leglab.physics import fibres, params
from leglab.physics.chain import Chain
from leglab.physics.grf import grf_peaks
from leglab.util.errors import InfeasibleTouchdown

#: the thesis's q of VAS at touch-down (ch. V Results, Fig. 7 paragraph: "q = 0.31 for t=0")
THESIS_Q_VAS_0 = 0.31


# ---- the readings of the definitions (computed on one jump) ----------------------------------------------------
def k_act_reading(result, *, length_to: str = "ball", force: str = "magnitude", rest: str = "linear",
                  sampling: str = "samples", ddof: int = 0) -> tuple[float, float]:
    """(k_ACT in N/m, STV) of ch. V Eqs. 2-3 under one reading; the defaults are :func:`leglab.analysis.active_stiffness`.

    ``length_to``: "ball" (the ball r_B, which sinks into the ground by Eq. 1's Delta y) or "ground" (the ball's
    point on the ground surface, y = 0); ``force``: "magnitude" (|F|, "the amount of the ground reaction force"),
    "vertical" (F_Y) or "axial" (F along the leg); ``rest``: "linear" (l0 linear in time from touch-down to take-off)
    or "touchdown" (l0 = l(touch-down)); ``sampling``: "samples" (every recorded sample, 0.3 t_C <= t <= 0.9 t_C) or
    "1ms" (a 1 ms grid, strict inequalities as Eq. 3 writes them); ``ddof``: 0 or 1 (Matlab's std) for the SD.
    """
    mask, t_c = analysis.contact_phase(result)
    t = result.t[mask]
    base = result.ball[mask].copy()
    if length_to == "ground":
        base[:, 1] = 0.0
    rel = result.com[mask] - base
    length = np.hypot(*rel.T)
    f = result.grf[mask]
    amount = {"magnitude": np.hypot(*f.T), "vertical": f[:, 1],
              "axial": np.einsum("ij,ij->i", f, rel) / length}[force]
    if rest == "linear":
        l0 = analysis.rest_length(t, length, t_c)
    else:
        l0 = np.full_like(length, length[0])
    short = l0 - length
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(short > 1e-6, amount / short, np.nan)
    if sampling == "1ms":
        grid = np.arange(math.floor(0.3 * t_c * 1e3) + 1, math.ceil(0.9 * t_c * 1e3)) * 1e-3
        grid = grid[(grid > 0.3 * t_c) & (grid < 0.9 * t_c)]
        k = np.interp(grid, t, k)
    else:
        k = k[(t >= 0.3 * t_c) & (t <= 0.9 * t_c)]
    k = k[np.isfinite(k)]
    mean = float(np.mean(k))
    return mean, float(np.std(k, ddof=ddof) / mean)


#: the definition readings: (choice, reading, keyword arguments of :func:`k_act_reading`); the first of each choice
#: is leglab's (the text's) reading
K_ACT_READINGS = (
    ("leg length l", "ball r_B (sinks by Δy)", {}),
    ("leg length l", "ball's point on the ground (y = 0)", {"length_to": "ground"}),
    ("force F_G", "|F| (amount of the GRF)", {}),
    ("force F_G", "F_Y", {"force": "vertical"}),
    ("force F_G", "F along the leg", {"force": "axial"}),
    ("rest length l0(t)", "linear in time, l(TD) to l(TO)", {}),
    ("rest length l0(t)", "constant l(TD)", {"rest": "touchdown"}),
    ("STV sampling t_i", "every 0.2 ms sample, SD with 1/N", {}),
    ("STV sampling t_i", "1 ms grid, strict window", {"sampling": "1ms"}),
    ("STV sampling t_i", "every sample, SD with 1/(N-1) (Matlab's std)", {"ddof": 1}),
)


def fig4_shares(result) -> dict:
    """Fig. 4's 'no muscle' share of the passive peak (F_no_muscle / F_Y at the passive peak's time, %) with the ball
    acceleration from MuJoCo's qacc (leglab's reading), from np.gradient of the ball velocity (the old one), and
    without it (M01 alone, the sentence "about 80 % due to ball torque M01")."""
    passive, _ = grf_peaks(result.t, result.grf[:, 1], result.contact_time, passive_until=analysis.PASSIVE_PEAK_UNTIL)
    if passive.time is None:
        return {"qacc": None, "gradient": None, "m01_only": None}
    chain = Chain(params.ONE_LEG_SEGMENTS)
    td, _, with_acc = analysis.force_decomposition(result, chain)
    _, _, m01_only = analysis.force_decomposition(result, chain, ball_acceleration=False)
    k = int(np.argmin(np.abs(td - passive.time)))
    mask, _ = analysis.contact_phase(result)
    acc = np.gradient(result.ball_velocity[mask], td, axis=0)[k]
    phi, dphi = np.cumsum(result.joint_angles[mask][k]), np.cumsum(result.joint_velocities[mask][k])
    tp = np.array([result.ball_torque[mask][k], 0.0, 0.0, 0.0])
    grad = chain.base_reaction(phi, dphi, chain.accelerations(phi, dphi, tp, base_acc=acc), base_acc=acc)[1]
    return {"qacc": 100 * float(with_acc[k] / passive.value), "gradient": 100 * float(grad / passive.value),
            "m01_only": 100 * float(m01_only[k] / passive.value)}


# ---- the modelling readings (one jump each) ---------------------------------------------------------------------
def jump(jumper: lj.LongJumper, onsets=None, *, v_ce_scale: float = 1.0, heel_limit_deg: float | None = None):
    """The thesis's stimulation in ``jumper`` with the touch-down CE velocity v_CE = ``v_ce_scale`` v_MTC (1: leglab's
    "steady" fibres) and the heel fixation's limit at ``heel_limit_deg`` (None: the touch-down foot angle)."""
    run = lj.LongJumpRun(jumper, dict(params.THESIS_OPTIMUM_ONSETS) if onsets is None else onsets)
    if v_ce_scale != 1.0:
        run.touchdown_state()["v_mtc"][:] *= v_ce_scale
        run.reset()
        run.begin()
    if heel_limit_deg is not None:
        ball = run.model.joint("ball").id
        run.model.jnt_range[ball] = (0.0, math.radians(heel_limit_deg))
    return run.run()


def touchdown_q(jumper: lj.LongJumper, v_ce_scale: float, muscle: str = "VAS", onsets=None) -> float:
    """The active state q of ``muscle`` at touch-down for v_CE = v_ce_scale v_MTC (NaN where none exists)."""
    onsets = dict(params.THESIS_OPTIMUM_ONSETS) if onsets is None else onsets
    td = lj.LongJumpRun(jumper).touchdown_state()
    i = lj.MUSCLES.index(muscle)
    s, _, _, q = fibres.fibre_state(td["P"][i], td["l_mtc"][i], v_ce_scale * td["v_mtc"][i], float(onsets[muscle]), True)
    return float(q) if s == fibres.OK else math.nan


def v_ce_scale_for_thesis_q(jumper: lj.LongJumper) -> float:
    """The v_CE / v_MTC at touch-down at which VAS has the thesis's q(0) = 0.31 (brentq on :func:`touchdown_q`)."""
    return float(brentq(lambda b: touchdown_q(jumper, b) - THESIS_Q_VAS_0, 0.0, 20.0, xtol=1e-10))


def isometric_needs(jumper: lj.LongJumper) -> dict:
    """{muscle: q it would need at touch-down with isometric fibres (v_CE = 0)} for the thesis's preactivations."""
    td = lj.LongJumpRun(jumper).touchdown_state()
    out = {}
    for i, m in enumerate(lj.MUSCLES):
        onset = float(params.THESIS_OPTIMUM_ONSETS[m])
        if onset < 0.0:
            out[m] = float(fibres.fibre_state(td["P"][i], td["l_mtc"][i], td["v_mtc"][i], onset, False)[3])
    return out


def heel_release_latched(jumper: lj.LongJumper):
    """The heel as a one-way switch: fixed until M01 first turns positive, then free for good (a reading of "the
    unilateral constraint was cancelled"), simulated by removing the limit after its first release."""
    return _Latched(jumper, dict(params.THESIS_OPTIMUM_ONSETS)).run()


class _Latched(lj.LongJumpRun):
    """A long-jump run whose heel limit is removed (range to pi) from the first step with the heel unloaded.

    A study reading only: it swaps :func:`leglab.sim.engine.advance` for the run's duration (restored on any exit), so
    it must not run beside other simulations in the same process's threads."""

    def run(self, fast: bool = False):
        from leglab.sim import engine
        ball = self.model.joint("ball").id
        dof = self.dof[0]
        advance = engine.advance
        state = {"loaded": False}

        def latched(m, d):
            loaded = d.qfrc_constraint[dof] < -analysis.HEEL_LOAD_THRESHOLD
            if state["loaded"] and not loaded:
                m.jnt_range[ball] = (0.0, math.pi)
            state["loaded"] = state["loaded"] or loaded
            advance(m, d)
        engine.advance = latched
        try:
            return super().run(fast)
        finally:
            engine.advance = advance


def outcomes(result) -> dict:
    """Every scored ch. V value of one jump (:func:`leglab.studies.chapters.ch5.jump_values`) and the values the open
    choices are about (heel intervals, active-peak rise, Fig. 4 shares, q at touch-down)."""
    from leglab.studies.chapters import ch5
    v = ch5.jump_values(result)
    _, active = grf_peaks(result.t, result.grf[:, 1], result.contact_time, passive_until=analysis.PASSIVE_PEAK_UNTIL)
    v.update(heel_load_intervals_ms=[[1e3 * a, 1e3 * b] for a, b in analysis.heel_load_intervals(result)],
             active_peak_rise_percent=None if active.rise is None else 100 * active.rise,
             fig4_share_percent=fig4_shares(result), q_touchdown=dict(result.q_touchdown))
    return v


def _case(choice: str, reading: str, make: Callable, lines: str) -> dict:
    try:
        r = make()
    except InfeasibleTouchdown as exc:
        return {"choice": choice, "reading": reading, "thesis_lines": lines, "failed": str(exc)}
    if r.distance is None:
        return {"choice": choice, "reading": reading, "thesis_lines": lines, "failed": "no take-off"}
    return {"choice": choice, "reading": reading, "thesis_lines": lines, "outcomes": outcomes(r), "result": r}


def study(jumper: lj.LongJumper | None = None) -> dict:
    """Run every case; returns {"definitions": [...], "models": [...], "fibres": {...}} (results under "result")."""
    jumper = jumper or lj.LongJumper()
    base = jump(jumper)
    definitions = [{"choice": c, "reading": rd, "k_act_N_per_m": k, "stv": s}
                   for c, rd, kw in K_ACT_READINGS for k, s in [k_act_reading(base, **kw)]]
    beta = v_ce_scale_for_thesis_q(jumper)
    flat = 180.0 - params.SOLE_ANGLE_DEG
    fixation = "ch. V Methods: 'Heel contact was described by fixation of the foot rotation (φ1 = const) ... If the " \
               "ball torque became positive (M01 > 0) the unilateral constraint (φ̈1 = 0) was cancelled'"
    fibre_lines = "ch. V Methods: state variables 'CE lengths and joint angles' and the active state; N_PREACT = " \
                  "F_TD / F_MAX; Results: 'q = 0.31 for t=0' (VAS), 'The first 20 ms ... the fibres were shortening'"
    models = [
        {"choice": "reference", "reading": "the default (steady fibres, fixation at the touch-down angle, "
         "foot rotating into it)", "thesis_lines": "", "outcomes": outcomes(base), "result": base},
        _case("touch-down fibres", "isometric (v_CE = 0)", lambda: jump(jumper.with_(fibres="isometric")), fibre_lines),
        _case("touch-down fibres", "v_CE = 0.5 v_MTC", lambda: jump(jumper, v_ce_scale=0.5), fibre_lines),
        _case("touch-down fibres", f"v_CE = {beta:.3f} v_MTC (VAS q(0) = 0.31)", lambda: jump(jumper, v_ce_scale=beta),
              fibre_lines),
        _case("heel", "φ̇1 = 0 at touch-down (φ1 = const from touch-down)", lambda: jump(jumper.with_(omega_foot=0.0)),
              fixation),
        _case("heel", f"fixation at the flat foot ({flat:.1f}°): heel strikes after the ball",
              lambda: jump(jumper, heel_limit_deg=flat), fixation + "; ch. III Discussion: 'an almost flat touch-down "
              "orientation of the foot and the kinematic constraint due to the heel contact'"),
        _case("heel", "one-way release (never re-fixed after M01 > 0)", lambda: heel_release_latched(jumper), fixation),
        _case("touch-down rates", "leglab 0.3's identification (params.TOUCHDOWN_LEGLAB_0_3: no Fig. 6 targets)",
              lambda: jump(jumper.with_(touchdown=params.TOUCHDOWN_LEGLAB_0_3)),
              "ch. V Fig. 6: 'In SOL, VAS and RF extension of the muscle fibres was delayed by about 20 – 30 ms'"),
        _case("SE compliance", f"× {params.SE_FIT2:.3f} with its touch-down (aponeurosis, identification fit 2)",
              lambda: jump(jumper.with_(se_compliance=params.SE_FIT2, touchdown=params.TOUCHDOWN_FIT2)),
              "ch. V Discussion: 'the serial elastic structures within the muscle belly (aponeurosis) ... might "
              "explain the higher predicted variation in active leg stiffness STV (15.4%) in part'"),
    ]
    fibre_info = {"v_ce_scale_for_thesis_q": beta, "q_VAS_steady": touchdown_q(jumper, 1.0),
                  "q_VAS_isometric": touchdown_q(jumper, 0.0), "isometric_needs_q": isometric_needs(jumper)}
    return {"definitions": definitions, "models": models, "fibres": fibre_info}
