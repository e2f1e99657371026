"""The scorecard's band rule on examples, and every claim family failing on a deliberately wrong input."""
import dataclasses
import math

import numpy as np
import pytest

from leglab.studies import scoring
from leglab.studies.scoring import Claim, about, above, below, exact, plus_minus, printed, span


# ---- the band rule --------------------------------------------------------------------------------------
@pytest.mark.parametrize("text,lo,hi", [("0.464", 0.4635, 0.4645), ("174.3", 174.25, 174.35), ("115", 114.5, 115.5),
                                        ("−24", -24.5, -23.5), ("+35", 34.5, 35.5), ("6.3", 6.25, 6.35),
                                        ("12.5", 12.45, 12.55)])
def test_a_printed_number_gets_half_a_unit_of_its_last_digit(text, lo, hi):
    s = printed(text)
    assert (s.lo, s.hi, s.form) == (pytest.approx(lo, abs=1e-12), pytest.approx(hi, abs=1e-12), "printed")


def test_about_is_ten_percent_and_ranges_tolerances_inequalities_exact():
    assert (about(10.0).lo, about(10.0).hi) == (pytest.approx(9.0), pytest.approx(11.0))
    assert (about(-2.0).lo, about(-2.0).hi) == (pytest.approx(-2.2), pytest.approx(-1.8))
    assert (span(4.0, 8.0).lo, span(4.0, 8.0).hi) == (4.0, 8.0)
    assert (plus_minus(5.49, 0.86).lo, plus_minus(5.49, 0.86).hi) == (pytest.approx(4.63), pytest.approx(6.35))
    assert above(0.4).lo == 0.4 and math.isinf(above(0.4).hi)
    assert below(1.0).hi == 1.0 and math.isinf(below(1.0).lo)
    assert (exact(0.4, 1e-3).lo, exact(0.4, 1e-3).hi) == (pytest.approx(0.399), pytest.approx(0.401))
    with pytest.raises(ValueError, match="span"):
        span(8.0, 4.0)


def test_verdicts_close_only_for_two_sided_bands_and_strict_inequalities():
    v = scoring.verdict
    assert v(5.0, 4.0, 6.0) == "reproduced"
    assert v(6.9, 4.0, 6.0) == "close" and v(3.1, 4.0, 6.0) == "close"
    assert v(7.1, 4.0, 6.0) == "not reproduced"
    assert v(None, 4.0, 6.0) == v(float("nan"), 4.0, 6.0) == "not comparable"
    assert v(0.41, 0.4, math.inf) == "reproduced"
    assert v(0.39, 0.4, math.inf) == "not reproduced"      # no "close" for an inequality
    assert v(0.4, 0.4, math.inf) == "not reproduced"       # "more than 0.4" is strict
    assert v(70.0, 70.0, math.inf) == "not reproduced"


def test_reasons_are_kept_on_reproduced_claims_and_kinds_are_checked():
    c = Claim("x", printed("6.3"), 6.3, "m", "src", "calibrated to this value", kind="fitted")
    assert c.verdict == "reproduced" and c.reason == "calibrated to this value"
    assert not c.counted and c.to_dict()["reason"] == "calibrated to this value"
    assert Claim("y", above(1.0), None, absent="not reproduced").verdict == "not reproduced"
    with pytest.raises(ValueError, match="kind 'bogus'"):
        Claim("z", printed("1"), 1.0, kind="bogus")


def test_counts_take_one_kind():
    claims = [Claim("a", printed("1"), 1.0), Claim("b", printed("1"), 3.0),
              Claim("c", printed("1"), 1.0, kind="self"), Claim("d", printed("1"), 1.0, kind="fitted")]
    assert scoring.count(claims) == {"reproduced": 1, "close": 0, "not reproduced": 1, "not comparable": 0}
    assert scoring.count(claims, "self")["reproduced"] == 1


# ---- every claim family fails on a wrong input --------------------------------------------------------
def _verdicts(claims):
    return {c.claim: c.verdict for c in claims}


def test_ch3_tables_fail_with_a_wrong_closed_form():
    from leglab.analytic import threeseg as ts
    from leglab.studies.chapters import ch3
    right, _ = ch3.table_claims()
    wrong, _ = ch3.table_claims(knee_critical_angle=lambda k: tuple(a + 1.0 for a in ts.knee_critical_angle(k)),
                                critical_nominal_angle=lambda nu: ts.critical_nominal_angle(nu * 1.05))
    assert sum(c.verdict == "reproduced" for c in right) >= 20
    assert all(c.verdict != "reproduced" for c in wrong if "φ23,Crit" in c.claim or "Tab. 2" in c.claim)


def test_ch3_regions_fail_with_a_wrong_eq_a10():
    from leglab.analytic import threeseg as ts
    from leglab.studies.chapters import ch3
    right = ch3.region_claims()
    wrong = ch3.region_claims(a10=lambda pb, l2, nu: ts.nominal_angle_at_bifurcation(pb, l2, 1.2 * nu))
    edges = [c.claim for c in right if "edge" in c.claim]
    assert all(_verdicts(right)[k] == "reproduced" for k in edges if "2.5" not in k)
    assert all(_verdicts(wrong)[k] != "reproduced" for k in edges)


def test_ch3_fig10a_fails_when_the_solver_cannot_converge(monkeypatch):
    from leglab.analytic import threeseg as ts
    from leglab.studies.chapters import ch3
    assert ch3.fig10a_claim(np.linspace(0.15, 0.4, 3)).verdict == "reproduced"
    monkeypatch.setattr(ts, "solve_bifurcation", lambda *a, **k: None)
    c = ch3.fig10a_claim(np.linspace(0.15, 0.4, 3))
    assert c.verdict == "not reproduced" and "9 of 9" in c.reason


def test_ch2_twomass_and_simple_claims_fail_on_a_wrong_model():
    from leglab.analytic import springmass as sm
    from leglab.studies.chapters import ch2
    def active(claims):   # the active peak: a part of the statement "a maximum of 2500 - 4500 N at about half ..."
        return next(p for c in claims for p in c.parts if p.claim == "two-mass model: active peak").verdict
    right = ch2.twomass_claims(sm.simulate("twomass"))
    wrong = ch2.twomass_claims(sm.simulate("twomass", k=40e3))   # a leg spring 2.7 x too stiff
    assert active(right) == "reproduced" and active(wrong) == "not reproduced"
    stiff = ch2.simple_claims(sm.simulate("simple", k=40e3))[0]
    assert stiff.parts[0].verdict == "not comparable"   # "the passive peak is missing": true by construction
    assert stiff.parts[1].verdict == "reproduced"   # a stiff spring's peak is too high: the claim's test passes ...
    assert stiff.verdict == "not comparable"   # ... and the statement as a whole has a part that cannot fail
    soft = ch2.simple_claims(sm.simulate("simple", k=8e3))[0].parts[1]
    assert soft.verdict != "reproduced" or soft.value > 1   # ... and its value is the measured ratio


def test_ch2_sweep_claims_fail_when_the_models_are_swapped():
    from leglab.analytic import springmass as sm
    from leglab.studies.chapters import ch2
    grid = dict(alpha0_deg=np.linspace(40, 80, 6), k=np.linspace(6e3, 30e3, 5), v0=8.2, executor="serial")
    simple, leng = sm.sweep("simple", **grid), sm.sweep("lengthening", **grid)
    rs, rl, rt = sm.simulate("simple"), sm.simulate("lengthening"), sm.simulate("twomass")
    right = _verdicts(ch2.sweep_claims(simple, leng, rs, rl, rt, ""))
    wrong = _verdicts(ch2.sweep_claims(simple, leng, rs, rt, rl, ""))   # the two-mass and lengthening runs swapped
    name = next(k for k in right if k.startswith("leg lengthening predicts longer jumps"))
    assert right[name] == "reproduced" and wrong[name] == "not reproduced"


def test_ch4_claims_fail_on_a_wrong_leg():
    from leglab.analytic import twoseg as tw
    from leglab.studies.chapters import ch4
    right, wrong = _verdicts(ch4.fig2_claims(tw.simulate())), _verdicts(ch4.fig2_claims(tw.simulate(m_mtc=8.0)))
    for key in ("Fig. 2 case: jump distance", "Fig. 2 case: leg-force peak in the first 20 ms"):
        assert right[key] == "reproduced" and wrong[key] == "not reproduced"
    sens = _verdicts(ch4.sensitivity_claims(n_ecc=2.6))   # around a wrong N_ECC the 1.4 / 2.2 steps are others
    assert sens["change of the distance for N_ECC 2.2"] == "not reproduced"
    knee = _verdicts(ch4.knee_angle_claims(m_mtc=8.0))
    assert knee["φ0 = 160°: change of take-off / touch-down energy"] != "reproduced"
    claims, best = ch4.speed_claims(np.arange(50.0, 80.1, 5.0), "5°", fibre_ratio=0.03)   # very short fibres
    per_speed = [v for k, v in _verdicts(claims).items() if "optimal angle of attack at" in k]
    assert len(per_speed) == 7 and per_speed.count("not reproduced") >= 4   # 60° from 9 m/s on (measured)


def test_ch5_jump_claims_fail_on_a_wrong_result(jump_result):
    from leglab.studies.chapters import ch5
    right = _verdicts(ch5.jump_claims(jump_result))
    wrong = _verdicts(ch5.jump_claims(dataclasses.replace(jump_result, grf=1.6 * jump_result.grf)))
    assert right["active peak"] == "reproduced" and wrong["active peak"] == "not reproduced"
    lce = {m: 1.3 * v for m, v in jump_result.lce.items()}   # fibres 30 % longer: above the optimum
    wrong = _verdicts(ch5.jump_claims(dataclasses.replace(jump_result, lce=lce)))
    assert right["fibres below the optimal length"] == "reproduced"
    assert wrong["fibres below the optimal length"] == "not reproduced"


def test_a_composite_statement_holds_only_if_every_part_holds():
    from leglab.studies.scoring import Claim, about, combined, composite, printed
    good = Claim("a", printed("35"), 35.2, "ms")
    close = Claim("b", printed("35"), 35.7, "ms")
    bad = Claim("c", about(1800.0), 2500.0, "N")
    none = Claim("d", printed("1.3"), None)
    assert composite("s", "words", [good, good]).verdict == "reproduced"
    assert composite("s", "words", [good, close]).verdict == "close"
    assert composite("s", "words", [good, close, bad]).verdict == "not reproduced"
    assert composite("s", "words", [good, none]).verdict == "not comparable"
    c = composite("s", "the thesis's words", [good, bad])
    assert c.value is None and c.to_dict()["thesis"] == "the thesis's words" and len(c.to_dict()["parts"]) == 2
    assert combined(["reproduced"]) == "reproduced"
    with pytest.raises(ValueError, match="no parts"):
        composite("s", "words", [])


def test_the_qualifier_binds_to_the_number_it_precedes():
    """ch. V: "an early peak of about 1800 N (0.55 F_MAX) at 35 ms": about 1800 N, the 35 ms as printed."""
    from leglab.studies.chapters import ch5
    bands = {key: (st.lo, st.hi, st.form) for key, st, *_ in ch5.JUMP_TARGETS}
    assert bands["GLM_peak_ms"] == (34.5, 35.5, "printed")
    assert bands["GLM_peak_N"] == (pytest.approx(1620.0), pytest.approx(1980.0), "about")


def test_each_ch5_statement_is_scored_once_and_the_fitted_values_are_the_identifications_targets():
    from leglab.studies import identify
    from leglab.studies.chapters import ch5
    keys = [k for k, *_ in ch5.JUMP_TARGETS]
    assert len(keys) == len(set(keys))
    grouped = [k for st in ch5.STATEMENTS for k in st[3]]
    assert len(grouped) == len(set(grouped)) and set(grouped) <= set(keys)
    assert set(ch5.FITTED) == {k for k, *_ in identify.TARGETS}   # every target of the fit, and nothing else
    assert set(ch5.FITTED.values()) <= set(keys)


def test_fitted_ch5_claims_are_shown_with_their_residual_and_not_counted(jump_result):
    from leglab.studies.chapters import ch5
    from leglab.studies.scoring import count
    claims = ch5.jump_claims(jump_result)
    fitted = [c for c in claims if c.kind == "fitted"]
    names = {c.claim for c in fitted}
    assert {"contact time", "active leg stiffness and its variation", "knee and ankle flexion",
            "fibre extension delayed in SOL, VAS, RF"} <= names
    assert all("residual" in p.reason for c in fitted for p in (c.parts or [c]))
    assert sum(count(claims).values()) == len(claims) - len(fitted)


def test_ch5_sensitivity_self_check_fails_on_a_wrong_result(jump_result):
    from leglab.studies.chapters import ch5
    ok = _verdicts(ch5.sensitivity_claims(ch5.vas_sensitivity(jump_result)))
    fse = dict(jump_result.fse, VAS=1.1 * jump_result.fse["VAS"])
    bad = _verdicts(ch5.sensitivity_claims(ch5.vas_sensitivity(dataclasses.replace(jump_result, fse=fse))))
    key = next(k for k in ok if k.startswith("Fig. 7 check"))
    assert ok[key] == "reproduced" and bad[key] == "not reproduced"


def test_foundation_claims_fail_on_a_wrong_squat_jump():
    from leglab.jumpers import squatjump
    from leglab.studies.chapters import vsb
    r = squatjump.simulate(**squatjump.reference_inputs("casius2013"))
    right = vsb.squat_claims(r)
    assert all(c.kind == "foundation" and not c.counted for c in right)
    assert _verdicts(right)["apex height"] == "reproduced"
    wrong = _verdicts(vsb.squat_claims(dataclasses.replace(r, apex_height=r.apex_height + 0.01)))
    assert wrong["apex height"] == "not reproduced"


@pytest.fixture(scope="module")
def jump_result():
    from leglab.jumpers import longjump
    return longjump.simulate()


@pytest.mark.slow  # ~5 s
def test_ch3_working_range_claims_fail_with_a_wrong_bifurcation(monkeypatch):
    from leglab.analytic import threeseg as ts
    from leglab.studies.chapters import ch3
    right = _verdicts(ch3.working_range_claims())
    true = ts.symmetric_bifurcation
    # a wrong model: the torque exponent's effect reversed (nu -> 4 - nu), so stiffer torques bifurcate earlier
    wrong_law = lambda p, l2, nu: true(p, l2, 4.0 - nu)
    monkeypatch.setattr(ts, "symmetric_bifurcation", wrong_law)
    monkeypatch.setattr(ts.bifurcations, "symmetric_bifurcation", wrong_law)  # where the working range calls it
    wrong = _verdicts(ch3.working_range_claims())
    key = next(k for k in right if k.startswith("Fig. 2C"))
    changed = [k for k in right if right[k] != wrong[k]]
    assert right[key] == "reproduced" and len(changed) >= 2, changed


@pytest.mark.slow  # ~5 s
def test_ch3_map_claims_fail_on_swapped_maps():
    from leglab.analytic import threeseg as ts
    from leglab.studies.chapters import ch3
    g = np.arange(100.0, 176.0, 15.0)
    m1, m2 = ts.working_range_map(ts.HUMAN, 1.0, g, g), ts.working_range_map(ts.HUMAN, 2.0, g, g)
    right = _verdicts(ch3.map_claims(m1, m2, g, "15°"))
    mirrored = {k: v.T for k, v in m2.items()}   # knee and ankle swapped: the optimum flexes the knee more
    wrong = _verdicts(ch3.map_claims(m1, mirrored, g, "15°"))
    key = "Fig. 11: ν = 2: the optimum flexes the ankle more than the knee (φ23⁰ − φ12⁰ at the largest Δλ)"
    assert right[key] == "reproduced" and wrong[key] == "not reproduced"


@pytest.mark.slow  # ~5 s
def test_ch4_design_claims_fail_on_a_wrong_leg():
    from leglab.studies.chapters import ch4
    alphas = np.arange(55.0, 85.1, 2.5)   # wide enough that the wrong leg's optimum (80°) lies inside the grid
    right = _verdicts(ch4.design_claims(alphas, "2.5°"))
    wrong = _verdicts(ch4.design_claims(alphas, "2.5°", sigma_max=60e3))   # weak fibres: the optimum steepens
    key = "Fig. 6A: optimal angle of attack at m_MTC = 4 kg"
    assert right[key] == "reproduced" and wrong[key] == "not reproduced"
    narrow = {c.claim: c for c in ch4.design_claims(np.arange(55.0, 80.1, 2.5), "2.5°", sigma_max=60e3)}
    assert narrow[key].verdict == "not comparable" and "steepest" in narrow[key].edge   # on the edge: flagged


def _sweep(i_best, j_best, n=7):
    from leglab.results import SweepResult
    k, a = np.linspace(5e3, 40e3, n), np.linspace(30.0, 80.0, n)
    kk, aa = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    dist = 7.0 - 0.01 * ((kk - i_best) ** 2 + (aa - j_best) ** 2)
    i, j = np.unravel_index(np.nanargmax(dist), dist.shape)
    best_k = np.nanmax(dist, axis=1)
    return SweepResult("simple", a, k, dist, 0 * dist, 1e3 + 0 * dist, dict(k=k[i], alpha0_deg=a[j], distance=dist[i, j]),
                       float(k[np.argmax(best_k >= 0.99 * dist[i, j])]), a[np.nanargmax(dist, axis=1)])


def test_a_value_on_the_edge_of_its_grid_is_not_comparable():
    """Every ch. II sweep claim that reads an optimum's position flags it when the optimum sits on the grid's edge
    (the value then depends on where the grid stops), and only then; ch. IV's best angles the same way."""
    from types import SimpleNamespace

    from leglab.studies.chapters import ch2, ch4
    from leglab.studies.scoring import Claim, printed
    assert _sweep(3, 3).edges() == "" and "stiffest" in _sweep(6, 3).edges() and "flattest" in _sweep(3, 0).edges()
    assert _sweep(6, 3).row_best_edge(2) == "" and "steepest" in _sweep(3, 6).row_best_edge(2)
    tab = SimpleNamespace(inputs={"k": 14.6e3}, peak_force=2000.0, contact_time=0.1, distance=5.0)
    inside = {c.claim: c for c in ch2.sweep_claims(_sweep(3, 3), _sweep(2, 4), tab, tab, tab, "")}
    stiff = {c.claim: c for c in ch2.sweep_claims(_sweep(6, 3), _sweep(2, 4), tab, tab, tab, "")}
    flat = {c.claim: c for c in ch2.sweep_claims(_sweep(3, 3), _sweep(2, 0), tab, tab, tab, "")}
    low_k = next(k for k in inside if "shifts it to a low stiffness" in k)
    part = (lambda claims: next(p for p in claims[low_k].parts if "minimal stiffness" in p.claim))
    assert not part(inside).edge and "flattest" in part(flat).edge and part(flat).verdict == "not comparable"
    assert all(not c.edge for c in inside.values()) and not stiff[low_k].parts[1].edge   # the simple sweep's edge
    # no longer matters: the minimal stiffness comes from a scan up to a rigid leg (stiffness_claims)
    grid = np.arange(55.0, 80.1, 2.5)
    assert ch4.grid_edge(65.0, grid) == "" and "steepest" in ch4.grid_edge(80.0, grid) and ch4.grid_edge(None, grid) == ""
    c = Claim("x", printed("70"), 70.0, "°", edge="α0 = 70° (steepest of the grid)")
    assert c.verdict == "not comparable" and "grid's edge" in c.reason and c.to_dict()["edge"]


def test_ch4_peaks_separated_claim_counts_local_minima():
    """ch. IV: "the two peaks were not separated by a local minimum": a trace that dips between them fails."""
    from types import SimpleNamespace

    from leglab.studies.chapters import ch4
    t = np.linspace(0.0, 0.1, 501)
    plateau = 3000.0 * (0.1 - t) / 0.1   # a prolonged force, strictly falling
    merged = 4500.0 * np.exp(-0.5 * ((t - 0.012) / 0.004) ** 2) + plateau * np.clip(t / 0.012, 0, 1)
    dip = merged - 1500.0 * np.exp(-0.5 * ((t - 0.03) / 0.004) ** 2)
    as_result = (lambda fy: SimpleNamespace(t=t, grf=np.column_stack([0 * t, fy])))
    assert ch4._minima_after_first_peak(as_result(merged)) == 0.0
    assert ch4._minima_after_first_peak(as_result(dip)) >= 1.0


def test_grouped_makes_one_statement_of_its_parts_and_refuses_a_missing_part():
    from leglab.studies.scoring import Claim, grouped, printed
    a, b, c = (Claim(n, printed("1"), v) for n, v in (("a", 1.0), ("b", 1.0), ("c", 9.0)))
    out = grouped([a, b, c], [("a and c", "the words of a and c", ("a", "c"), "src")])
    assert [x.claim for x in out] == ["a and c", "b"] and out[0].verdict == "not reproduced"
    assert out[0].quote == "the words of a and c" and [p.claim for p in out[0].parts] == ["a", "c"]
    with pytest.raises(ValueError, match="no claim named 'd'"):
        grouped([a, b], [("a and d", "w", ("a", "d"), "src")])


def test_ch3_proportionality_holds_for_a_line_and_fails_for_a_curve():
    from leglab.analytic import threeseg as ts
    from leglab.studies.chapters import ch3
    g = np.arange(100.0, 176.0, 15.0)
    p12, p23 = np.meshgrid(g, g)
    dlam = np.full(p12.shape, 0.6)

    def maps(r_c):
        return {"dlambda": dlam, "r_c": r_c, "alpha_dphi_deg": np.full(p12.shape, 45.0)}
    x = np.radians(p23 - p12)
    line = [maps(ts.HUMAN.r_lambda * (1.0 + k * x)) for k in (0.9, 1.8)]
    curve = [maps(ts.HUMAN.r_lambda * np.exp(k * x)) for k in (1.5, 3.0)]
    prop_line, scale_line = ch3.proportional_claims(*line, g, "")
    prop_curve, _ = ch3.proportional_claims(*curve, g, "")
    assert prop_line.verdict == "reproduced" and scale_line.verdict == "reproduced"   # slope ratio 2
    assert prop_curve.verdict == "not reproduced"


def test_ch4_fig6_claims_follow_the_distance_ranges_and_sharpness():
    from leglab.studies.chapters import ch4
    alphas = np.arange(50.0, 85.1, 2.5)

    def rows(best, width):   # a peaked distance curve per design value: height best[i], width width[i]
        return np.array([b - ((alphas - 65.0) / w) ** 2 for b, w in zip(best, width)])
    strong = {"m_mtc": ((2.0, 8.0), "m", rows((6.0, 8.0), (20, 20))),
              "area_ratio": ((30.0, 140.0), "R_A", rows((6.8, 7.0), (20, 20))),
              "fibre_ratio": ((0.05, 0.25), "R_l", rows((7.0, 7.1), (30, 10)))}
    claims = {c.claim.split(" (")[0]: c for c in ch4.fig6_claims(strong, alphas, "")}
    assert all(c.verdict == "reproduced" for c in claims.values())
    weak = {**strong, "fibre_ratio": ((0.05, 0.25), "R_l", rows((9.0, 6.0), (10, 30)))}
    claims = {c.claim.split(" (")[0]: c for c in ch4.fig6_claims(weak, alphas, "")}
    assert all(c.verdict == "not reproduced" for c in claims.values())


def test_ch2_stiffness_claims_need_a_fall_and_the_minimal_stiffness_interpolates():
    from leglab.studies.chapters import ch2
    k = np.array([5e3, 10e3, 20e3, 40e3, 1000e3])
    rising = (k, np.array([20.0, 30.0, 40.0, 45.0, 50.0]), np.array([7.0, 7.35, 7.40, 7.42, 7.45]))
    falling = (k, rising[1], np.array([7.0, 7.44, 7.45, 7.43, 7.42]))
    assert ch2.minimal_stiffness(k, rising[2]) == pytest.approx(
        np.exp(np.log(10e3) + (0.99 * 7.45 - 7.35) / 0.05 * np.log(2.0)), rel=1e-12)
    verdicts = {name: {c.claim.split(" (")[0]: c for c in ch2.stiffness_claims(scan, "")}
                for name, scan in (("rising", rising), ("falling", falling))}
    const = "simple model: above the minimal stiffness the distance stays nearly constant and even decreases slightly"
    assert verdicts["rising"][const].verdict == "not reproduced" and verdicts["falling"][const].verdict == "reproduced"


def test_springmass_best_angle_refuses_an_optimum_on_its_bound_and_the_lengthening_bound_holds():
    from leglab.analytic import springmass as sm
    from leglab.util.validate import ArgumentError
    with pytest.raises(ArgumentError, match="on the search's bound"):
        sm.best_angle("simple", 4e3, lo=40.0, hi=60.0, step=5.0)   # a soft leg's best angle is flatter than 40°
    a, d = sm.best_angle("simple", 20e3, lo=20.0, hi=70.0, step=5.0, xtol=0.5)
    assert 35.0 < a < 55.0 and d > 7.0
    cap = sm.reference_lengthening()
    flat = sm.simulate("lengthening", alpha0_deg=30.0, k=4e3, max_lengthening=cap)
    assert flat.rest_length.max() <= flat.inputs["leg_length"] + cap + 1e-12   # Eq. 2 alone lengthens 35 cm here
    assert sm.simulate("lengthening", alpha0_deg=30.0, k=4e3).rest_length.max() > 1.19 + 1.5 * cap
    with pytest.raises(ArgumentError, match="max_lengthening"):
        sm.simulate("lengthening", max_lengthening=-0.1)


def test_the_bounded_lengthening_sweep_contains_its_optimum_and_eq2_alone_does_not():
    """Issue 31: Eq. 2 alone lengthens the leg with the swept angle, so the optimum runs to the flattest angle; bounded
    by the Tab. 1 jump's r_+ (the straight leg at take-off) the optimum is interior."""
    from leglab.analytic import springmass as sm
    grid = dict(alpha0_deg=np.arange(30.0, 70.1, 5.0), k=np.array([8e3, 15e3, 25e3, 40e3]), v0=8.2, executor="serial")
    free = sm.sweep("lengthening", **grid)
    bound = sm.sweep("lengthening", **grid, max_lengthening=sm.reference_lengthening())
    assert free.edges() and bound.edges() == ""   # Eq. 2 alone: on the soft or flat edge of any grid
    assert bound.optimum["distance"] < free.optimum["distance"]


def test_twoseg_compliance_readings_agree_at_one_and_differ_otherwise():
    from leglab.analytic import twoseg as tw
    from leglab.util.validate import ArgumentError
    base = tw.simulate()
    assert tw.simulate(compliance_reading="modulus").distance == base.distance   # factor 1: the same law
    strain, modulus = (tw.simulate(tendon_compliance=0.5, compliance_reading=r).distance for r in ("strain", "modulus"))
    assert abs(strain - modulus) > 0.05   # −3.9 % against −2.9 % (docs/causes.md)
    with pytest.raises(ArgumentError, match="compliance_reading"):
        tw.TwoSegLeg(compliance_reading="stress")


@pytest.mark.slow
def test_the_cause_study_recomputes_the_scorecard_s_ch4_values():
    """leglab.studies.causes' default column is the scorecard's own ch. IV value by another route (rtol 1e-8 against
    1e-10): they agree to 0.01 points, and each variant changes only what it names."""
    from leglab.studies import causes
    from leglab.studies.chapters import ch4
    m = causes.misses({}, {})
    for c in ch4.sensitivity_claims() + ch4.knee_angle_claims():
        label = c.claim.replace("change of the distance for ", "distance change, ").replace(" (its size)", "")
        key = next((k for k in m if k.startswith(label)), None)
        if key is None:   # the knee-angle claims' names
            knee, what = c.claim.split(": change of ")
            key = {"the distance": f"{knee}: distance change (cm)", "the take-off angle": f"{knee}: take-off angle "
                   "change (°)", "take-off / touch-down energy": f"{knee}: energy change (% points)"}[what]
        assert m[key] == pytest.approx(c.value, abs=0.01), key
    tendon = causes.misses({}, {"modulus": True})
    assert tendon["distance change, tendon compliance × 0.5 (%)"] == pytest.approx(2.91, abs=0.02)
    assert tendon["φ0 = 160°: distance change (cm)"] == pytest.approx(m["φ0 = 160°: distance change (cm)"], abs=1e-9)
