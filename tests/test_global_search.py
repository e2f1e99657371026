"""The long jumper's global search: the scaled t_START variables, the multi-start optimiser on a known problem,
and the stored optima (both kinds) against an independent search."""
import json

import numpy as np
import pytest

from leglab.jumpers import longjump
from leglab.jumpers.longjump import MUSCLES
from leglab.optimization import longjump as longjump_opt
from leglab.optimization.search import AGREEMENT_TOL, multistart
from leglab.physics import params

LIMITS = {"SOL": 0.55, "GAS": 1.0, "VAS": 0.71, "RF": 0.89, "GLM": 0.57, "HAM": 0.40}


def test_search_variables_follow_the_thesis_convention_continuously():
    """u < 0 is N_PREACT = -u x limit (t_START = -N_PREACT), u > 0 an onset u x ONSET_SPAN; u = 0 is both."""
    o = longjump_opt.onsets_from_search([-1.0, -0.5, 0.0, 0.25, 1.0, -1e-12], LIMITS)
    assert o["SOL"] == -LIMITS["SOL"] and o["GAS"] == -0.5 and o["VAS"] == 0.0
    assert o["RF"] == pytest.approx(0.25 * longjump_opt.ONSET_SPAN) and o["GLM"] == longjump_opt.ONSET_SPAN
    assert abs(o["HAM"]) < 1e-12  # continuous through zero
    u = np.array([-0.9, -0.1, 0.0, 0.3, 0.7, -0.4])
    assert np.allclose(longjump_opt.search_from_onsets(longjump_opt.onsets_from_search(u, LIMITS), LIMITS), u,
                       atol=1e-15)
    assert longjump_opt.search_from_onsets({m: 1.0 for m in MUSCLES}, LIMITS).tolist() == [1.0] * 6  # clipped


def test_the_largest_preactivation_of_the_box_is_feasible_in_both_engines():
    """u = -1 sits on each muscle's feasibility limit; both the twin and MuJoCo simulate it (no cliff at the bound)."""
    limits = longjump.preactivation_limits(longjump.LongJumper())
    onsets = longjump_opt.onsets_from_search(-np.ones(6), limits)
    twin = longjump_opt.DistanceObjective(engine="planar")
    mj = longjump_opt.DistanceObjective(engine="mujoco")
    x = np.array([onsets[m] for m in MUSCLES])
    assert twin(x) > 4.0 and mj(x) == pytest.approx(twin(x), abs=1e-9)


def _toy(u):
    """A known problem shaped like the long jumper's: the best point has two coordinates on the lower bound (q -> 1),
    one interior preactivation and one onset past zero; a narrower secondary hill elsewhere is 2 cm lower."""
    u = np.asarray(u, float)
    best = np.array([-1.0, -1.0, -0.35, 0.28])
    main = 1.0 - 0.3 * np.sum((u - best) ** 2)
    second = 0.98 - 1.0 * np.sum((u - np.array([0.6, 0.5, 0.7, -0.6])) ** 2)
    return float(max(main, second))


def test_multistart_finds_a_known_optimum_across_the_preactivation_onset_boundary():
    res = multistart(_toy, -np.ones(4), np.ones(4), n_starts=5, evaluations_per_start=1200, polish_evaluations=300,
                     seed=1, progress=False)
    assert res.value == pytest.approx(1.0, abs=1e-6)
    assert np.allclose(res.x, [-1.0, -1.0, -0.35, 0.28], atol=2e-3)
    assert res.agreeing >= 3 and len(res.starts) == 5
    assert res.n_evaluations <= 5 * 1500
    again = multistart(_toy, -np.ones(4), np.ones(4), n_starts=5, evaluations_per_start=1200, polish_evaluations=300,
                       seed=1, progress=False)
    assert again.value == res.value and np.array_equal(again.x, res.x)  # reproducible


def test_single_nelder_mead_start_stays_on_the_secondary_hill():
    """What the global search is for: a local simplex from the secondary hill does not leave it."""
    from leglab.optimization.search import maximize
    res = maximize(_toy, np.array([0.6, 0.5, 0.7, -0.6]), method="nelder-mead", progress=False,
                   bounds=(-1.0, 1.0), max_evaluations=400)
    assert res.value == pytest.approx(0.98, abs=1e-6)


@pytest.mark.parametrize("kw, match", [
    (dict(n_starts=0), r"n_starts = 0 is out of range"),
    (dict(sigma0=0.0), r"sigma0 = 0.0 is out of range"),
    (dict(evaluations_per_start=5), r"evaluations_per_start = 5 is out of range"),
])
def test_multistart_bad_input(kw, match):
    with pytest.raises(ValueError, match=match):
        multistart(_toy, -np.ones(4), np.ones(4), progress=False, **kw)


def test_global_search_bad_input():
    with pytest.raises(ValueError, match=r"method = 'simplex' is unknown"):
        longjump_opt.optimize(method="simplex", progress=False)
    with pytest.raises(ValueError, match=r"budget = 10 is out of range.*at least 20 per start"):
        longjump_opt.optimize(method="global", budget=10, starts=2, progress=False)
    with pytest.raises(ValueError, match=r"jumper = .* is not a LongJumper"):
        longjump_opt.optimize({"wobbling": True}, progress=False)


@pytest.mark.parametrize("wobbling", [False, True])
@pytest.mark.parametrize("kind", longjump.OPTIMUM_KINDS)
def test_stored_optima_of_both_kinds_reproduce_their_distance(kind, wobbling):
    path = longjump.optimum_file(wobbling, kind)
    info = json.loads(path.read_text())
    assert info["wobbling"] is wobbling
    onsets = longjump.stored_optimum(wobbling, kind=kind)
    assert longjump.simulate(onsets, wobbling=wobbling).distance == pytest.approx(info["distance_m"], abs=1e-9)
    if kind == "global":
        assert info["agreeing_starts"] >= 3 and info["agreeing_spread_m"] <= AGREEMENT_TOL
        assert info["distance_m"] >= max(info["start_distances_m"]) - 1e-9
    else:
        assert info["start"] == "thesis ch. V reported optimum"
        assert info["distance_m"] >= info["start_distance_m"]


def test_the_global_optimum_beats_the_thesis_procedure():
    for wobbling in (False, True):
        g = json.loads(longjump.optimum_file(wobbling, "global").read_text())["distance_m"]
        t = json.loads(longjump.optimum_file(wobbling, "thesis_procedure").read_text())["distance_m"]
        assert g > t


def test_bad_optimum_kind():
    with pytest.raises(ValueError, match=r"kind = 'best' is unknown; expected one of \['global', 'thesis_procedure'\]"):
        longjump.stored_optimum(kind="best")


@pytest.mark.slow
def test_an_independent_search_does_not_beat_the_stored_optimum():
    """A fixed seed the stored search did not use (its seeds are 0, 1, 2), fewer simulations: it may fall short, it
    must not exceed the stored optimum."""
    stored = json.loads(longjump.optimum_file().read_text())
    assert 97 not in stored["seeds"]
    res = longjump_opt.optimize(method="global", starts=3, budget=7500, seed=97, progress=False)
    assert res.value <= stored["distance_m"] + 1e-9
    assert res.value >= stored["distance_m"] - 0.01  # and it is a real search: within 1 cm of it


def test_thesis_onsets_are_the_thesis_procedure_start():
    assert dict(params.THESIS_OPTIMUM_ONSETS) == {"SOL": -0.23, "GAS": 1.0, "VAS": -0.32, "RF": -0.071,
                                                  "GLM": -0.125, "HAM": 1.0}


def test_the_default_touchdown_is_the_identified_one():
    """The stored identification (docs/identification.json) is what params.TOUCHDOWN holds (rounded to 1e-3), and the
    thesis's stimulation in the default model meets the targets the note calls met, within their precision.  Since
    issue 30 the active peak must rise clearly above the trough before it (physics.grf.ACTIVE_PEAK_MIN_RISE): the
    default's 3 % bump is no active peak, a documented miss (docs/discussion.md), so its residual is the missing one."""
    from pathlib import Path

    from leglab.physics.grf import ACTIVE_PEAK_MIN_RISE
    from leglab.studies import identify
    doc = json.loads((Path(__file__).resolve().parent.parent / "docs" / "identification.json").read_text())
    fitted = doc["touchdown"]["values"]
    for u in identify.UNKNOWNS:
        assert getattr(params.TOUCHDOWN, u.name) == pytest.approx(fitted[u.name], abs=5e-4), u.name
    r, out = identify.residuals({u.name: getattr(params.TOUCHDOWN, u.name) for u in identify.UNKNOWNS})
    res = dict(zip([k for k, *_ in identify.TARGETS] + ["ball_vx", "ball_vy"], r))
    for key in ("distance_m", "contact_time_s", "passive_peak_N", "passive_peak_time_s", "knee_flexion_deg",
                "ankle_flexion_deg", "RF_ce_onset_s", "ball_vy"):
        assert abs(res[key]) <= 1.0, (key, res[key])
    # the documented misses: the leg stays too stiff, SOL's fibres extend at once, VAS's a little early, the ball's
    # forward speed is 0.34 m/s high, and the GRF has no clear active peak
    assert res["k_act_N_per_m"] > 4.0 and res["stv"] > 3.0 and res["SOL_ce_onset_s"] < -4.0
    assert 1.0 < abs(res["VAS_ce_onset_s"]) < 2.0 and 1.0 < res["ball_vx"] < 1.2
    assert out["active_peak_N"] is None and res["active_peak_N"] == identify.MISSING
    jump = longjump.simulate(dict(params.THESIS_OPTIMUM_ONSETS))
    assert jump.distance == pytest.approx(out["distance_m"], abs=1e-12)
    from leglab.physics.grf import grf_peaks
    _, active = grf_peaks(jump.t, jump.grf[:, 1], jump.contact_time, passive_until=0.04)
    assert 0.0 < active.rise < ACTIVE_PEAK_MIN_RISE


def test_an_identification_that_does_not_converge_says_so():
    from leglab.studies import identify
    res = identify.identify(max_evaluations=40, n_starts=1, progress=False)
    assert res.converged is False and res.message.startswith("not every target within its precision")
    assert "k_act_N_per_m" in res.message and res.n_evaluations <= 40
    assert set(res.position_in_range()) == {u.name for u in identify.UNKNOWNS}
    assert all(0.0 <= v <= 1.0 for v in res.position_in_range().values())


@pytest.mark.parametrize("kw, match", [
    (dict(bounds={"omega_knee": (0, 1)}), r"omega_knee"),
    (dict(bounds={"foot_deg": (150.0, 140.0)}), r"bounds\['foot_deg'\] = \[150.0, 140.0\]: need lo < hi"),
    (dict(max_evaluations=10, n_starts=2), r"max_evaluations = 10 is out of range"),
    (dict(n_starts=0), r"n_starts = 0 is out of range"),
])
def test_identification_bad_input(kw, match):
    from leglab.studies import identify
    with pytest.raises(ValueError, match=match):
        identify.identify(progress=False, **kw)


def test_objectives_work_where_the_thesis_onsets_are_infeasible():
    """A touch-down state in which the thesis's SOL preactivation (0.23) is infeasible (angle of attack 56 deg): the
    objectives do not depend on any placeholder onsets, so a feasible set is scored on both engines alike."""
    td = longjump.make_touchdown(alpha0_deg=56.0)
    with pytest.raises(ValueError, match=r"onsets\['SOL'\] = -0.23"):
        longjump.simulate(dict(params.THESIS_OPTIMUM_ONSETS), touchdown=td)
    x = np.array([0.0, 1.0, -0.1, 1.0, 0.0, 1.0])  # SOL and GLM on at touch-down, VAS slightly preactivated
    jumper = longjump.LongJumper(touchdown=td)
    mj, tw = (longjump_opt.DistanceObjective(jumper, engine=e) for e in ("mujoco", "planar"))
    assert mj(x) > 3.0 and mj(x) == pytest.approx(tw(x), abs=1e-9)
    assert mj.engine.outcomes(np.vstack([x, x]), 2)[0].distance == mj(x)  # the rollout: the lean path's bits


def test_passive_peak_bound_bad_input():
    with pytest.raises(ValueError, match=r"limit \(N\) = -1.0 is out of range"):
        longjump_opt.optimize(method="nelder-mead", budget=2, passive_peak_max=-1.0, progress=False)


@pytest.mark.parametrize("engine", ["planar", "mujoco"])
def test_passive_peak_bound_is_honoured_by_its_objective(engine):
    """The bound is measured on the engine's recorded jump (the batch interface's ``record``), on either engine."""
    obj = longjump_opt.PassivePeakLimited(longjump_opt.DistanceObjective(engine=engine))
    best = np.array([longjump.stored_optimum()[m] for m in MUSCLES])  # the unconstrained optimum: 9.5 kN
    peak, d = obj.peak_and_distance(best)
    assert peak > longjump_opt.MEASURED_PASSIVE_PEAK_MAX and obj(best) == pytest.approx(-1.0 - (peak - 8000.0) / 1000.0)
    thesis = np.array([params.THESIS_OPTIMUM_ONSETS[m] for m in MUSCLES])  # 5.5 kN: within the bound
    peak_t, d_t = obj.peak_and_distance(thesis)
    assert peak_t < 8000.0 and obj(thesis) == d_t
