"""The compiled planar twin (leglab.twins.planar) against the MJCF long jumper, and the lean MuJoCo paths.

The twin's equations of motion are written without MuJoCo; agreement with MuJoCo is the independent check of
both.  Tolerances are far tighter than the issue's (1 mm, one step, 1 %): the two integrate the same equations
with the same RK4 stages and agree to rounding, so any looser agreement means a modelling difference.
"""
import mujoco
import numpy as np
import pytest
from conftest import LEGLAB_0_2_OPTIMUM, assert_names_a_non_finite_state

from leglab.jumpers import longjump
from leglab.jumpers.longjump import MUSCLES, warp_batch
from leglab.jumpers.longjump.batch import MujocoBatch
from leglab.optimization import engines
from leglab.optimization import longjump as longjump_opt
from leglab.physics import fibres, params
from leglab.results import DIVERGED, INFEASIBLE, TOOK_OFF
from leglab.sim import engine
from leglab.studies import timestep as ts
from leglab.twins import planar
from leglab.util.errors import InfeasibleTouchdown
from leglab.util.validate import ArgumentError

RNG_SEED = 7


def _setups():
    """name -> (jumper, its optimum)."""
    return {
        "rigid": (longjump.LongJumper(), longjump.stored_optimum()),
        "wobbling": (longjump.LongJumper(wobbling=True), longjump.stored_optimum(True)),
        "pad": (longjump.LongJumper(heel={"mode": "pad"}, touchdown=params.TOUCHDOWN_LEGLAB_0_2), LEGLAB_0_2_OPTIMUM),
    }


@pytest.fixture(scope="module")
def study_sets():
    return ts.onset_set()


@pytest.mark.parametrize("name", ["rigid", "wobbling"])
def test_mass_matrix_and_bias_match_mujoco(name):
    """M(q) and the gravity/velocity-product forces: Kane's Jacobian form, the subtree-sum form and MuJoCo agree."""
    jumper, onsets = _setups()[name]
    run = longjump.LongJumpRun(jumper, onsets)
    twin = planar.PlanarTwin(jumper)
    m, d = run.model, run.data
    mj_names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt)]
    perm = np.array([mj_names.index(n) for n in twin.joint_names()])  # MuJoCo orders the soft slides otherwise
    rng = np.random.default_rng(RNG_SEED)
    nv = twin.nv
    for _ in range(5):
        d.qpos[:] = rng.normal(0, 0.5, m.nq)
        d.qvel[:] = rng.normal(0, 3.0, m.nv)
        mujoco.mj_forward(m, d)
        M_mj = np.zeros((nv, nv))
        mujoco.mj_fullM(m, d, M_mj)
        M_mj, bias = M_mj[np.ix_(perm, perm)], -d.qfrc_bias[perm]
        q, v = d.qpos[perm].copy(), d.qvel[perm].copy()
        M_j, f_j = np.empty((nv, nv)), np.empty(nv)
        planar.mass_matrix_and_bias(q, v, twin.seg, twin.soft, twin.g, M_j, f_j)
        M_s, f_s = np.empty((nv, nv)), np.empty(nv)
        planar.dynamics(q, v, twin.seg, twin.soft, twin.g, M_s, f_s, np.empty((planar.NB + twin.soft.shape[0], 16)))
        scale = np.abs(M_mj).max()
        assert np.allclose(M_j, M_mj, rtol=0, atol=1e-12 * scale)
        assert np.allclose(M_s, M_mj, rtol=0, atol=1e-12 * scale)
        assert np.allclose(f_j, bias, rtol=0, atol=1e-10 * np.abs(bias).max())
        assert np.allclose(f_s, bias, rtol=0, atol=1e-10 * np.abs(bias).max())
    # MuJoCo's limit regulariser uses M^-1 at the reference pose: the twin derives the same numbers itself
    assert np.allclose(twin.invw, m.dof_invweight0[2:6], rtol=1e-12)


def test_joint_limit_force_matches_mujoco():
    """A state beyond the knee's and the hip's range: the twin's soft-constraint accelerations are MuJoCo's."""
    jumper, onsets = _setups()["rigid"]
    run = longjump.LongJumpRun(jumper, onsets)
    twin = planar.PlanarTwin(jumper)
    m, d = run.model, run.data
    d.qpos[5] = 0.36        # hip beyond 0.35 rad
    d.qpos[4] = -0.0004     # knee beyond full extension
    d.qvel[4], d.qvel[5] = -2.0, 1.5
    stim = np.ones(6)
    d.ctrl[:6] = stim
    with engine.hill_callbacks("native"):
        mujoco.mj_forward(m, d)
    assert d.nefc == 2
    x = np.concatenate([d.qpos, d.qvel, d.act])
    dx = twin.derivative(x, stim)
    assert np.allclose(dx[twin.nv:2 * twin.nv], d.qacc, rtol=1e-9, atol=1e-9 * np.abs(d.qacc).max())
    assert np.allclose(dx[2 * twin.nv:], d.act_dot, rtol=1e-12, atol=1e-12)


def test_the_one_row_limit_solve_is_lapacks_division():
    """The limit solve of one active row divides (limits._active_forces) where it called LAPACK's gesv; the twin's
    bits hold only if that is LAPACK's 1 x 1 result, bit for bit (measured: gesv divides, b * (1 / a) does not)."""
    from numba import njit

    @njit
    def solve(a, b, out):
        A, r = np.empty((1, 1)), np.empty(1)
        for i in range(a.shape[0]):
            A[0, 0], r[0] = a[i], b[i]
            out[i] = np.linalg.solve(A, r)[0]
    rng = np.random.default_rng(RNG_SEED)
    a = rng.uniform(0.1, 10.0, 20000) * 10.0 ** rng.uniform(-6, 6, 20000)
    b = rng.normal(size=20000) * 10.0 ** rng.uniform(-6, 6, 20000)
    out = np.empty_like(a)
    solve(a, b, out)
    assert out.tobytes() == (b / a).tobytes()
    assert out.tobytes() != (b * (1.0 / a)).tobytes()     # the check can tell the two apart


def _compare(jumper, onsets):
    ref = longjump.LongJumpRun(jumper, onsets).run()
    r = planar.PlanarTwin(jumper).simulate(onsets)
    assert ref.distance is not None and r.distance is not None
    # the bounds are 1 mm, one step and 1 %; the twin is far inside them
    assert abs(r.distance - ref.distance) < 1e-9
    assert abs(r.contact_time - ref.contact_time) < 1e-9 * ref.timestep
    n = min(len(r.t), len(ref.t))
    assert np.allclose(r.grf[:n], ref.grf[:n], rtol=0, atol=1e-6)
    assert np.allclose(r.joint_angles[:n], ref.joint_angles[:n], atol=1e-10)
    for a, b in zip(*(longjump_peaks(x) for x in (ref, r))):
        assert (a.value is None) == (b.value is None)
        if a.value is not None:
            assert abs(a.value - b.value) <= 1e-9 * a.value and a.time == pytest.approx(b.time, abs=1e-12)
    return ref, r


def longjump_peaks(res):
    from leglab import analysis
    return analysis.grf_peaks(res.t, res.grf[:, 1], res.contact_time, passive_until=analysis.PASSIVE_PEAK_UNTIL)


@pytest.mark.parametrize("name", ["rigid", "wobbling", "pad"])
def test_twin_agrees_with_mujoco_at_the_optimum(name):
    _compare(*_setups()[name])


def test_twin_agrees_with_mujoco_on_the_study_set(study_sets):
    """Heel-loaded, joint-limit and other jumps of the time-step study's fixed set (every third one, for time),
    on the model of that study (leglab 0.2's heel pad)."""
    jumper = ts.study_jumper()[0]
    kinds = set()
    for label, onsets in study_sets[::3]:
        _compare(jumper, onsets)
        kinds.add(label.split("(")[-1].split(":")[0].rstrip(")"))
    assert {"heel", "limit", "other"} <= kinds


def test_python_native_and_planar_agree():
    jumper, onsets = _setups()["rigid"]
    d_py = longjump.LongJumpRun(jumper, onsets, backend="python").run().distance
    d_nat = longjump.LongJumpRun(jumper, onsets, backend="native").run().distance
    d_tw = planar.PlanarTwin(jumper).simulate(onsets).distance
    assert abs(d_py - d_nat) < 1e-12 and abs(d_tw - d_nat) < 1e-9


def test_touchdown_fibre_state_satisfies_the_muscle_law():
    """The one fibre-state implementation (physics.fibres, issue 23) checked by the law it inverts, over random
    onsets: a preactivated MTC carries F_SE = N F_MAX; every CE then moves, by the muscle's own force-velocity law
    (mtc_derivatives), at the prescribed speed (v_MTC for steady fibres, 0 for isometric); a muscle that is not
    preactivated starts at gamma = 0.  Infeasible sets raise a message that names the muscle and its onset."""
    from leglab.physics import muscle as mus
    run = longjump.LongJumpRun(longjump.LongJumper())  # no onsets: the model and its touch-down state
    td = run.touchdown_state()
    rng = np.random.default_rng(RNG_SEED)
    n_ok = n_bad = n_floor = 0
    for steady in (True, False):
        for _ in range(60):
            ons = np.array([-rng.uniform(0, 0.8) if rng.random() < 0.5 else rng.uniform(0, 0.1) for _ in MUSCLES])
            try:
                rows = fibres.touchdown_fibres(td["P"], td["l_mtc"], td["v_mtc"], ons, steady, MUSCLES)
            except InfeasibleTouchdown as exc:
                assert any(f"{m!r}] = {o!r}" in str(exc) or m in str(exc) for m, o in zip(MUSCLES, ons))
                assert exc.muscle in MUSCLES
                n_bad += 1
                continue
            for i, p in enumerate(td["P"]):
                gamma, l_ce, q = rows[i, 1:]
                _, v_ce, f_se = mus.mtc_derivatives(p, td["l_mtc"][i], gamma, l_ce, 1.0)
                v_target = td["v_mtc"][i] if steady else 0.0
                f_pe = mus.mtc_forces(p, td["l_mtc"][i], l_ce)[1]
                if abs(f_se - f_pe) < 1e-9 * p[mus.P_FMAX]:
                    # the MTC shortens faster than an unloaded CE can: the documented floor (no CE force left)
                    assert ons[i] >= 0 and steady and v_target < v_ce, (MUSCLES[i], v_ce, v_target)
                    n_floor += 1
                else:
                    assert abs(v_ce - v_target) < 1e-7 * p[mus.P_LOPT] + 1e-9, (MUSCLES[i], v_ce, v_target)
                assert q == pytest.approx(mus.mtc_active_state(p, gamma, l_ce), rel=1e-12)
                if ons[i] < 0:
                    assert f_se == pytest.approx(-ons[i] * p[mus.P_FMAX], rel=1e-12)
                else:
                    assert gamma == 0.0
            n_ok += 1
    assert n_ok > 20 and n_bad > 20


def test_initial_muscle_state_is_the_runs_reset():
    """initial_muscle_state (MjData API) and LongJumpRun.reset give the same act bits (one implementation)."""
    jumper, onsets = _setups()["rigid"]
    run = longjump.LongJumpRun(jumper, onsets)
    act = run.data.act.copy()
    m, d = run.model, mujoco.MjData(run.model)
    td = run.touchdown_state()
    d.qpos[run.qadr] = run.theta0
    d.qvel[run.ball_dof], d.qvel[run.dof] = td["v_ball"], td["dtheta"]
    q = longjump.initial_muscle_state(m, d, onsets, jumper.touchdown.fibres)
    assert np.array_equal(d.act, act) and q == run.q_td


def test_cached_touchdown_and_lean_paths_are_bit_identical(study_sets):
    """Repeated resets (cached touch-down state), the lean take-off path, the recorded run and the contact-sized
    rollout batch give the same distance bits (the time-step study's sets, on its model)."""
    jumper = ts.study_jumper()[0]
    run = longjump.LongJumpRun(jumper)
    onsets = [o for _, o in study_sets[:8]]
    recorded = []
    for o in onsets:
        fresh = longjump.LongJumpRun(jumper, o).run().distance
        run.set_onsets(o)
        run.reset()
        lean = run.distance()
        run.reset()
        again = run.run()
        recorded.append(again.distance)
        assert fresh == lean == again.distance
        run.reset()
        assert run.run(fast=True).distance == fresh
    rows = np.array([[o[m] for m in MUSCLES] for o in onsets])
    batch = engines.make("mujoco", jumper).outcomes(rows, 2)
    assert [o.distance for o in batch] == recorded
    assert [o.contact_time for o in batch] == [longjump.LongJumpRun(jumper, o).run().contact_time for o in onsets]


#: two onset sets of benchmarks/run_all.py's random draw (rounded) whose ball leaves the ground for about 1.2 ms
#: (6 samples) and lands again before the leg finally leaves it: shorter than the 8-step chunks the lean path once
#: tested at, which missed it and took off 58 ms later (4.826 m instead of 4.868 m, 4.462 m instead of 4.473 m)
BRIEF_RELEASE_SETS = [{"SOL": -0.232, "GAS": 0.0034, "VAS": 0.0019, "RF": 0.0615, "GLM": 0.0079, "HAM": 0.0080},
                      {"SOL": 0.0979, "GAS": -0.0702, "VAS": 0.0230, "RF": -0.711, "GLM": 0.0478, "HAM": -0.0448}]


@pytest.mark.parametrize("onsets", BRIEF_RELEASE_SETS)
def test_a_ground_release_shorter_than_a_chunk_is_the_takeoff_on_every_path(onsets):
    jumper = longjump.LongJumper()
    flight = longjump.LongJumpRun(jumper.with_(flight=0.03), onsets).run()
    tc = flight.contact_time
    released = flight.t[(flight.t > tc) & (flight.grf[:, 1] <= 0.0)]
    again = flight.t[(flight.t > tc) & (flight.grf[:, 1] > 0.0)]
    assert again.size and again[0] - tc < 8 * jumper.timestep and released[0] < again[0]   # the case is present
    recorded = longjump.LongJumpRun(jumper, onsets).run()
    assert recorded.contact_time == tc
    run = longjump.LongJumpRun(jumper, onsets)
    run.reset()
    assert run.distance() == recorded.distance
    run.reset()
    fast = run.run(fast=True)
    assert (fast.distance, fast.contact_time) == (recorded.distance, recorded.contact_time)
    row = np.array([[onsets[m] for m in MUSCLES]])
    batch = MujocoBatch(jumper)
    assert batch.outcomes(row, 1)[0].distance == recorded.distance                       # one row: the lean path
    assert batch.outcomes(np.vstack([row, row]), 1)[1].distance == recorded.distance     # the rollout batch
    python = longjump.LongJumpRun(jumper, onsets, backend="python")                      # the stepwise scan
    python.reset()
    assert python.distance() == recorded.distance
    twin = planar.PlanarTwin(jumper).outcomes(row, 1)[0]
    assert abs(twin.distance - recorded.distance) < 1e-9 and abs(twin.contact_time - tc) < 1e-9 * jumper.timestep


@pytest.mark.parametrize("window", [0.0, -0.01, 3.0, float("nan")])
def test_a_bad_scan_window_is_named_before_any_step(window):
    run = longjump.LongJumpRun(longjump.LongJumper(), longjump.stored_optimum())
    run.reset()
    with pytest.raises(ArgumentError, match=r"window \(s\) = .*"):
        run.scan(run.control_table(), window=window)
    assert run.data.time == 0.0


def test_optimiser_on_twin_and_on_mujoco_agree():
    kw = dict(method="cma", budget=40, progress=False, seed=3)
    res_t = longjump_opt.optimize(engine="planar", **kw)
    best_t, d_t = res_t.best, res_t.value
    res_m = longjump_opt.optimize(engine="mujoco", **kw)
    best_m, d_m = res_m.best, res_m.value
    assert set(res_t.distances) == {"planar", "mujoco"}
    assert abs(res_t.distances["planar"] - res_t.distances["mujoco"]) < 1e-9
    assert abs(d_t - d_m) < 1e-3
    assert max(abs(best_t[k] - best_m[k]) for k in MUSCLES) < 1e-6


def test_twin_batch_matches_single_jumps_and_threads(study_sets):
    twin = planar.PlanarTwin(ts.study_jumper()[0])
    rows = np.array([[o[k] for k in MUSCLES] for _, o in study_sets])
    serial = twin.outcomes(rows, 1)
    threaded = twin.outcomes(rows, 2)
    assert serial == threaded and all(o.status == TOOK_OFF for o in serial)
    first = twin.simulate(study_sets[0][1])
    assert (serial[0].distance, serial[0].contact_time) == (first.distance, first.contact_time)


def test_twin_reports_divergence_like_mujoco():
    # leglab 0.2's jump: its ball law diverges into NaN (not a CE-range stop)
    with pytest.warns(RuntimeWarning, match="stability limit"):
        jumper = longjump.LongJumper(ball_law={"v_unit": 1e-4}, heel={"mode": "pad"},
                                     touchdown=params.TOUCHDOWN_LEGLAB_0_2, timestep=9e-4)
    run = longjump.LongJumpRun(jumper, LEGLAB_0_2_OPTIMUM)
    with pytest.raises(engine.SimulationDiverged) as mj:
        run.run()
    assert assert_names_a_non_finite_state(mj.value, run.model) == pytest.approx(0.0072, abs=1e-12)
    twin = planar.PlanarTwin(jumper)
    # the twin's own loop (numba, no MuJoCo) checks its states in a fixed order: its report is version-proof
    with pytest.raises(engine.SimulationDiverged, match=r"^planar twin diverged at t = 0\.007200 s: qvel of joint ball_x"):
        twin.simulate(LEGLAB_0_2_OPTIMUM)


def test_twin_infeasible_preactivation_message():
    onsets = {**longjump.stored_optimum(), "SOL": -0.99}
    with pytest.raises(InfeasibleTouchdown, match=r"onsets\['SOL'\] = -0.99: .*feasible is"):
        planar.twin().simulate(onsets)


#: each engine, the Warp one (float32, slow on Warp's CPU device) only where MuJoCo Warp is installed
ENGINE_NAMES = [pytest.param(n, marks=[pytest.mark.slow, pytest.mark.xdist_group("warp"),
                                       pytest.mark.skipif(not warp_batch.available(), reason=warp_batch.INSTALL)])
                if n == "warp" else n for n in engines.ENGINES]
#: how close each engine's distance is to MuJoCo's (m): the twin to round-off, Warp to float32 (tests/test_warp.py)
AGREEMENT = {"mujoco": 1e-9, "planar": 1e-9, "warp": 1e-3}


@pytest.mark.parametrize("engine_name", ENGINE_NAMES)
def test_an_infeasible_preactivation_is_the_infeasible_status_in_every_engine(engine_name):
    """One outcome type: an infeasible touch-down is a status (never a bare ValueError, never a number), in a batch
    of one and of several, beside a feasible set that keeps its distance."""
    bad = {**longjump.stored_optimum(), "SOL": -0.99}
    good = longjump.stored_optimum()
    rows = np.array([[o[k] for k in MUSCLES] for o in (bad, good, bad)])
    eng = engines.make(engine_name, longjump.LongJumper())
    one = eng.outcomes(rows[:1], 1)
    many = eng.outcomes(rows, 2)
    assert one[0].status == INFEASIBLE and one[0].distance is None and one[0].contact_time is None
    assert [o.status for o in many] == [INFEASIBLE, TOOK_OFF, INFEASIBLE]
    assert many[1].distance == pytest.approx(longjump.simulate(good).distance, abs=AGREEMENT[engine_name])
    assert longjump_opt.DistanceObjective(engine=eng)(rows[0]) == longjump_opt.FAILED


@pytest.mark.parametrize("engine_name", ENGINE_NAMES)
def test_an_argument_bug_inside_a_search_raises_instead_of_scoring(engine_name):
    """A bad value reaching an engine (NaN onsets, a wrong shape) is an ArgumentError out of the search, not a failed
    jump; so is an ArgumentError raised by an engine itself."""
    from leglab.util.validate import ArgumentError
    obj = longjump_opt.DistanceObjective(engine=engine_name)
    with pytest.raises(ArgumentError, match=r"onset_rows\[0\] SOL = nan"):
        obj(np.full(6, np.nan))
    with pytest.raises(ArgumentError, match=r"onset_rows has shape"):
        obj.engine.outcomes(np.zeros((2, 5)))

    class Broken:
        jumper = longjump.LongJumper()

        def outcomes(self, rows, nthread=None):
            raise ArgumentError("a bug in the engine")
    with pytest.raises(ArgumentError, match="a bug in the engine"):
        longjump_opt.optimize(method="nelder-mead", budget=5, engine=Broken(), progress=False)


@pytest.mark.parametrize("make, match", [
    (lambda: engines.make("bullet", longjump.LongJumper()),
     r"engine = 'bullet' is unknown; expected one of \['mujoco', 'planar', 'warp'\]"),
    (lambda: engines.make("mujoco", longjump.LongJumper()).outcomes(np.zeros((2, 6)), nthread=-1),
     r"nthread = -1 is out of range"),
    (lambda: engines.make("mujoco", longjump.LongJumper()).outcomes(np.zeros((2, 6)), nthread=2.5),
     r"nthread = 2.5 is not an integer"),
    (lambda: MujocoBatch(window=-0.1), r"window \(s\) = -0.1 is out of range"),
    (lambda: engines.make("planar", longjump.LongJumper()).outcomes(np.full((1, 6), -1.5)),
     r"onset_rows\[0\] SOL = -1.5 is out of range"),
])
def test_batch_bad_input(make, match):
    with pytest.raises((ValueError, TypeError), match=match):
        make()


def test_bad_engine_and_timestep():
    with pytest.raises(ValueError, match="engine = 'fast' is unknown"):
        longjump_opt.optimize(engine="fast", budget=2, progress=False)
    with pytest.raises(ValueError, match=r"timestep \(s\) = 0.002 is out of range"):
        planar.twin(timestep=0.002)


@pytest.mark.parametrize("heel", [None, {"mode": "pad"}])
def test_twin_limit_constants_are_the_mjcf_models(heel):
    """The twin keeps its own copy of the joint ranges and soft-limit parameters (it is built without MuJoCo):
    they must be those of models/longjump (and the fixation's touch-down foot angle)."""
    jumper = longjump.LongJumper(heel=heel)
    m = longjump.build_model(jumper)
    twin = planar.PlanarTwin(jumper)
    hinges = [m.joint(n).id for n in ("ball", "ankle", "knee", "hip")]
    assert np.allclose(twin.lim, m.jnt_range[hinges], rtol=0, atol=1e-12)
    assert np.allclose(twin.SOLREF, m.jnt_solref[hinges].T[:, 0]) and np.all(m.jnt_solref[hinges] == m.jnt_solref[hinges[0]])
    assert np.allclose(twin.SOLIMP, m.jnt_solimp[hinges[0]]) and np.all(m.jnt_solimp[hinges] == m.jnt_solimp[hinges[0]])


def test_a_diverging_population_scores_minus_one_on_both_engines():
    x = np.array([LEGLAB_0_2_OPTIMUM[k] for k in MUSCLES])
    with pytest.warns(RuntimeWarning):
        jumper = longjump.LongJumper(ball_law={"v_unit": 1e-4}, timestep=9e-4, heel={"mode": "pad"},
                                     touchdown=params.TOUCHDOWN_LEGLAB_0_2)
    for eng in ("mujoco", "planar"):   # Warp's: tests/test_warp.py
        obj = longjump_opt.DistanceObjective(jumper, engine=eng)
        assert obj.batch([x, x], nthread=2) == [-1.0, -1.0] == [obj(x), obj(x)]
        assert [o.status for o in obj.outcomes([x, x], 2)] == [DIVERGED, DIVERGED]
