"""Touch-down state, heel pad and bound reporting of the ch. V long jumper (issue: grounded in human data)."""
import math

import numpy as np
import pytest

from leglab import analysis
from leglab.jumpers import longjump
from leglab.optimization import longjump as longjump_opt
from leglab.optimization.search import maximize, on_bounds
from leglab.physics import params
from leglab.physics.chain import Chain
from leglab.studies.touchdown import sensitivity

PAD = {"mode": "pad"}
SEGMENTS = params.TOUCHDOWN_LEGLAB_0_2  # leglab 0.2: segment rates derived from the thesis's velocities


def test_segment_rates_reproduce_the_thesis_velocities():
    """leglab 0.2's omega_* (segments mode) give the measured COM velocity (ch. IV Fig. 2), the measured foot
    velocity (ch. II Tab. 1: 3.96 m/s, 30.05 deg down) and the fitted distal-mass velocity at the shank COM
    (ch. II Tab. 1: 5.31 m/s, 32.7 deg down), to the rounding of the stored rates."""
    theta = longjump.touchdown_posture(SEGMENTS)
    phi = np.cumsum(theta)
    v_ball, dtheta = longjump.touchdown_velocities(SEGMENTS, theta)
    dphi = np.cumsum(dtheta)
    chain = Chain(params.ONE_LEG_SEGMENTS)
    assert np.allclose(v_ball + chain.com_velocity(phi, dphi), [9.0, -0.4], atol=1e-12)
    assert np.hypot(*v_ball) == pytest.approx(3.96, abs=0.01)
    assert -math.degrees(math.atan2(v_ball[1], v_ball[0])) == pytest.approx(30.05, abs=0.2)
    c = chain.c[1]
    v_shank = v_ball + np.array([c @ (-np.sin(phi) * dphi), c @ (np.cos(phi) * dphi)])
    assert np.hypot(*v_shank) == pytest.approx(5.31, abs=0.02)
    assert -math.degrees(math.atan2(v_shank[1], v_shank[0])) == pytest.approx(32.7, abs=0.2)
    assert dtheta[2] == pytest.approx(0.4, abs=0.05)  # the knee barely moves at touch-down


LATE_SOL = dict(params.THESIS_OPTIMUM_ONSETS, SOL=0.03)  # loads the heel in the passive phase (test_longjump)


@pytest.fixture(scope="module")
def padded():
    return longjump.simulate(LATE_SOL, heel=PAD, touchdown=params.TOUCHDOWN_LEGLAB_0_2)  # leglab 0.2: flat foot


def test_heel_pad_loads_in_the_passive_phase_and_releases_smoothly(padded):
    r = padded
    m01 = r.ball_torque
    assert np.all(m01 <= 0.0)  # the pad only pushes the heel up
    intervals = analysis.heel_load_intervals(r)
    assert intervals and intervals[0][0] < 0.04 < intervals[0][1]  # the pad carries the passive phase
    # continuous: between two 0.2 ms samples M01 changes by < 10 % of its peak while loading and < 3 % through
    # release (the fixation limit switches its whole peak, 465 N m, within one step: next test)
    steps = np.abs(np.diff(m01))
    peak, k_peak = np.abs(m01).max(), int(np.argmin(m01))
    assert steps.max() < 0.10 * peak and steps[k_peak:].max() < 0.03 * peak
    loaded = np.flatnonzero(m01 < -analysis.HEEL_LOAD_THRESHOLD)
    assert abs(m01[loaded[-1] + 1]) < 0.01 * peak  # it fades to zero, it does not snap off
    # the pad's deformation stays of the order the thesis names (~1 cm, ch. III), heel never far below the ball
    beta = math.radians(params.SOLE_ANGLE_DEG)
    depth = -params.HEEL_PAD["lever"] * np.sin(r.joint_angles[:, 0] + beta)
    assert 0.003 < depth.max() < 0.02


def test_fixation_release_is_a_jump_the_pad_removes(padded):
    """With the thesis's fixation the heel moment snaps off in one step; with the pad it does not."""
    fix = longjump.simulate(LATE_SOL, heel={"mode": "fixation"}, touchdown=params.TOUCHDOWN_LEGLAB_0_2)
    pad = padded
    jump_fix = np.abs(np.diff(fix.ball_torque)).max() / np.abs(fix.ball_torque).max()
    jump_pad = np.abs(np.diff(pad.ball_torque)).max() / np.abs(pad.ball_torque).max()
    assert jump_pad < 0.5 * jump_fix


def test_heel_pad_parameters_do_not_act_under_the_fixation():
    a = longjump.simulate(heel={"mode": "fixation"})
    b = longjump.simulate(heel={"mode": "fixation", "d": 5e9, "v_unit": 0.5})
    assert a.distance == b.distance and np.array_equal(a.grf, b.grf)


def test_leglab_0_1_long_jumper_is_still_available():
    """Fixation heel, unbounded ball law, least-kinetic-energy touch-down, isometric fibres: leglab 0.1's jump
    with its stored onsets (5.352728 m, docs/discussion.md)."""
    onsets = {"GAS": 0.9145910304286191, "GLM": -0.7503810401208111, "HAM": 0.9731489027151042,
              "RF": -0.7053867729919858, "SOL": -0.3944482264410546, "VAS": -0.6574747855522595}
    r = longjump.simulate(onsets, touchdown=params.TOUCHDOWN_LEGLAB_0_1, heel={"mode": "fixation"},
                          ball_law=params.BALL_CONTACT_UNBOUNDED)
    assert r.distance == pytest.approx(5.352728087816553, abs=1e-12)


def test_on_bounds_toy_problem_with_a_known_bound():
    """Maximise -(x0 - 2)^2 - (x1 - 0.3)^2 over the box [-1, 1]^2: x0 sits on the upper bound, x1 inside."""
    def f(x):
        x = np.clip(x, -1.0, 1.0)
        return -(x[0] - 2.0) ** 2 - (x[1] - 0.3) ** 2
    res = maximize(f, [0.0, 0.0], method="nelder-mead", max_evaluations=400, progress=False)
    x = np.clip(res.x, -1, 1)
    assert on_bounds(x, -1.0, 1.0, atol=1e-4, names=["x0", "x1"]) == ["x0"]
    assert x[1] == pytest.approx(0.3, abs=1e-3)


def test_preactivation_limit_is_where_the_active_state_reaches_one():
    on = longjump.stored_optimum()
    limits = longjump.preactivation_limits(longjump.LongJumper())
    run = longjump.LongJumpRun(longjump.LongJumper(), on)
    for m in ("SOL", "VAS"):
        q = longjump.initial_muscle_state(run.model, run.data, {**on, m: -(limits[m] - 1e-6)})[m]
        assert q == pytest.approx(1.0, abs=1e-3)
        with pytest.raises(ValueError, match="feasible is"):
            longjump.initial_muscle_state(run.model, run.data, {**on, m: -(limits[m] + 1e-3)})
    report = longjump_opt.optimum_bounds(on, limits, contact_time=0.12)
    assert any(r.startswith("SOL: N_PREACT") for r in report)
    assert not any(r.startswith("GAS") for r in report)  # off (switched after take-off): not a bound
    inside = {**on, "SOL": -(limits["SOL"] - 0.1)}
    assert not any(r.startswith("SOL") for r in longjump_opt.optimum_bounds(inside, limits, 0.12))


def test_sensitivity_function_on_one_case():
    rows = sensitivity(only=["touch-down as given", "knee_deg -5", "knee_deg +5"], reoptimize=False)
    assert [r["case"] for r in rows] == ["touch-down as given", "knee_deg -5", "knee_deg +5"]
    base, knee = rows[0]["metrics"], rows[1]["metrics"]
    assert base["distance_m"] == longjump.simulate().distance
    assert rows[1]["touchdown"]["knee_deg"] == params.TOUCHDOWN.knee_deg - 5
    assert knee["distance_m"] < base["distance_m"] and knee["knee_flexion_deg"] > 0
    # the stored optimum's SOL preactivation sits on its feasibility limit: a straighter knee makes it infeasible
    assert rows[2]["metrics"] is None and "SOL" in rows[2]["error"]


def test_each_model_has_its_own_stored_optimum():
    for wobbling in (False, True):
        stored = longjump.load_onsets(longjump.optimum_file(wobbling))
        import json
        info = json.loads(longjump.optimum_file(wobbling).read_text())
        assert info["wobbling"] is wobbling
        assert longjump.simulate(stored, wobbling=wobbling).distance == pytest.approx(info["distance_m"], abs=1e-9)
    assert longjump.stored_optimum(True) != longjump.stored_optimum(False)


@pytest.mark.parametrize("kwargs,match", [
    (dict(heel={"mode": "soft"}), "heel mode"),
    (dict(heel={"d": -1.0, "mode": "pad"}), "heel d"),
    (dict(heel={"lever": float("nan"), "mode": "pad"}), "heel lever"),
    (dict(heel={"stiffness": 1.0}), "heel key"),
    (dict(ball_law={"d_y": 0.0}), "ball_law"),
    (dict(ball_law={"friction": 0.8}), "ball_law key"),
    (dict(velocities="measured"), "velocities"),
    (dict(omega_thigh=100.0), "omega_thigh"),
    (dict(omega_foot=True), "omega_foot"),
    (dict(wobbling="no"), "wobbling"),
    (dict(heel=PAD, foot_deg=160.0), "heel pad compressed"),
])
def test_bad_touchdown_and_contact_input(kwargs, match):
    with pytest.raises((ValueError, TypeError), match=match):
        longjump.simulate(**kwargs)


def test_aponeurosis_option_scales_every_se_and_is_validated():
    import mujoco

    from leglab.physics import muscle as mus
    base, apo = longjump.build_model(), longjump.build_model(se_compliance=params.APONEUROSIS_COMPLIANCE)
    for name in params.MUSCLES:
        i = mujoco.mj_name2id(base, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        assert base.actuator_user[i, mus.P_SE_STRAIN] == 0.04
        assert apo.actuator_user[i, mus.P_SE_STRAIN] == pytest.approx(0.04 * 2.296875)
    with pytest.raises(ValueError, match="se_compliance"):
        longjump.simulate(se_compliance=0.1)
    with pytest.raises(ValueError, match="se_compliance"):
        longjump.simulate(se_compliance=True)


def test_a_diverging_heel_law_stops_with_time_and_variable():
    from conftest import LEGLAB_0_2_OPTIMUM, assert_names_a_non_finite_state

    from leglab.sim import engine
    with pytest.raises(engine.SimulationDiverged) as err:
        longjump.simulate(LEGLAB_0_2_OPTIMUM, heel={"mode": "pad", "d": 1e13}, timestep=1e-3,  # far too stiff
                          touchdown=params.TOUCHDOWN_LEGLAB_0_2)                          # a pad for RK4 at 1 ms
    model = longjump.build_model(heel={"mode": "pad", "d": 1e13}, timestep=1e-3)
    t = assert_names_a_non_finite_state(err.value, model)
    assert 0.0 < t < 0.1  # during contact, long before the window ends


def test_a_timestep_near_the_stability_limit_warns():
    with pytest.warns(RuntimeWarning, match="stability limit"):
        longjump.build_model(timestep=5e-4)
