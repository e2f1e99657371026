"""The thesis ch. V long jumper: construction, touch-down state, physics checks, GRF regression."""
import json
from pathlib import Path

import mujoco
import numpy as np
import pytest

from leglab import analysis
from leglab.jumpers import longjump
from leglab.physics import params
from leglab.physics.ballistics import jump_distance
from leglab.physics.chain import Chain


@pytest.fixture(scope="module")
def jump():
    return longjump.simulate()


@pytest.fixture(scope="module")
def wobbly():
    """The wobbling-mass model with the rigid model's onsets (the same input, so the soft tissue's effect shows)."""
    return longjump.simulate(longjump.stored_optimum(), wobbling=True)


def test_one_leg_model_mass_and_segments():
    m = longjump.build_model()
    seg = params.ONE_LEG_SEGMENTS
    assert mujoco.mj_getTotalmass(m) == pytest.approx(params.SEGMENT_SETS[1].total_mass, rel=1e-9)
    assert seg.mass[3] == pytest.approx(69.010, abs=1e-3)  # VSB §2c HATL
    assert seg.inertia[3] == pytest.approx(3.90151 * 69.0096 / 55.76702, rel=1e-6)
    vas = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "VAS")
    assert m.actuator_user[vas, 0] == 5850.0  # thesis ch. V Tab. 1
    for name, (f_max, _, _) in params.THESIS_MUSCLE_TABLE.items():
        assert f_max == pytest.approx(0.65 * params.MUSCLE_TABLE[name][0])


def test_wobbling_keeps_mass_and_com_at_rest():
    rigid, soft = longjump.build_model(), longjump.build_model(wobbling=True)
    d1, d2 = mujoco.MjData(rigid), mujoco.MjData(soft)
    theta = longjump.touchdown_posture()
    for m, d in ((rigid, d1), (soft, d2)):
        d.qpos[[m.joint(n).qposadr[0] for n in longjump.JOINTS]] = theta
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
    assert mujoco.mj_getTotalmass(soft) == pytest.approx(mujoco.mj_getTotalmass(rigid), rel=1e-12)
    assert np.allclose(d1.subtree_com[1], d2.subtree_com[1], atol=1e-12)
    w = longjump.wobbling_masses()
    assert w["thigh"]["mass"] == pytest.approx(0.7 * params.ONE_LEG_SEGMENTS.mass[2])


def test_touchdown_state_matches_the_thesis_experiment():
    theta = longjump.touchdown_posture()
    chain = Chain(params.ONE_LEG_SEGMENTS)
    phi = np.cumsum(theta)
    com = chain.com_position(phi)
    assert np.degrees(np.arctan2(com[1], -com[0])) == pytest.approx(61.0, abs=1e-9)  # angle of attack
    assert 180 - np.degrees(theta[2]) == pytest.approx(160.0)  # inner knee angle
    thesis_ball = np.array([3.96 * np.cos(np.radians(30.05)), -3.96 * np.sin(np.radians(30.05))])  # ch. II Tab. 1
    for td, tol in ((params.TOUCHDOWN_LEGLAB_0_2, 0.01), (params.TOUCHDOWN_LEGLAB_0_1, 1e-9),
                    (params.TOUCHDOWN_LEGLAB_0_3, 0.3), (params.TOUCHDOWN, None)):
        # derived rates / least kinetic energy / identified (precision 0.3 m/s) / re-identified with Fig. 6 (below)
        theta = longjump.touchdown_posture(td)
        phi = np.cumsum(theta)
        v_ball, dtheta = longjump.touchdown_velocities(td, theta)
        assert np.allclose(v_ball + chain.com_velocity(phi, np.cumsum(dtheta)), [9.0, -0.4], atol=1e-12)
        if tol is not None:
            assert np.all(np.abs(v_ball - thesis_ball) <= tol), (td, v_ball)
    # the re-identified default (Fig. 6's timings among the targets) trades the ball's forward speed: a documented
    # miss of 1.15 precisions (0.34 m/s, docs/discussion.md); the vertical component stays within its precision
    v_default, _ = longjump.touchdown_velocities(params.TOUCHDOWN, longjump.touchdown_posture(params.TOUCHDOWN))
    miss = v_default - thesis_ball
    assert 0.3 < miss[0] < 0.35 and abs(miss[1]) <= 0.3


def test_takeoff_and_distance(jump):
    r = jump
    assert r.distance == pytest.approx(jump_distance(r.takeoff_com[0] - r.takeoff_ball[0], r.takeoff_com[1],
                                                     *r.takeoff_velocity, params.GRAVITY))
    # Eq. A10 against a brute-force ballistic flight
    t = np.linspace(0, 2, 200001)
    x = r.takeoff_com[0] + r.takeoff_velocity[0] * t
    y = r.takeoff_com[1] + r.takeoff_velocity[1] * t - 0.5 * params.GRAVITY * t * t
    assert x[np.argmax(y < 0)] - r.takeoff_ball[0] == pytest.approx(r.distance, abs=1e-4)
    assert 0.08 < r.contact_time < 0.16
    assert 4.5 < r.distance < 6.5


def test_momentum_balance(jump):
    r = jump
    stance = r.t <= r.contact_time
    m = params.SEGMENT_SETS[1].total_mass
    imp = np.trapezoid(r.grf[stance] - [0.0, r.body_weight], r.t[stance], axis=0)
    assert np.allclose(imp, m * (r.takeoff_velocity - [9.0, -0.4]), rtol=0, atol=0.01 * m)


PAD_0_2 = dict(heel={"mode": "pad"}, touchdown=params.TOUCHDOWN_LEGLAB_0_2)  # leglab 0.2: heel pad, flat foot


@pytest.mark.parametrize("onsets,kw", [(None, {}), (dict(params.THESIS_OPTIMUM_ONSETS, SOL=0.03), PAD_0_2),
                                       (dict(params.THESIS_OPTIMUM_ONSETS, SOL=0.03), {"heel": {"mode": "fixation"}})],
                         ids=["stored", "late-SOL-pad", "late-SOL-fixation"])
def test_heel_and_ball_contact_behave(jump, onsets, kw):
    r = jump if onsets is None else longjump.simulate(onsets, **kw)
    stance = r.t <= r.contact_time
    assert np.all(r.grf[stance, 1] >= 0)
    assert np.all(r.ball_torque <= 1e-6)  # the heel only pushes: M01 <= 0
    loaded = r.t[r.ball_torque < -50]
    assert loaded.size and 0.0 <= loaded[0] < 0.04  # the heel carries load in the passive phase
    foot = r.joint_angles[:, 0]
    td = kw.get("touchdown", params.TOUCHDOWN)
    if kw.get("heel", params.HEEL_PAD)["mode"] == "fixation":  # the heel never sinks further (soft limit: < 0.2 deg)
        assert np.all(foot <= np.radians(td.foot_deg + 0.2))
    else:  # the heel pad: deformations of about 1 cm (thesis ch. III)
        depth = -params.HEEL_PAD["lever"] * np.sin(foot + np.radians(params.SOLE_ANGLE_DEG))
        assert 0.003 < depth.max() < 0.025
    if onsets is None:  # leglab's optimum: the ball slips a few cm while the friction cone binds in the impact
        assert np.max(np.abs(r.ball[stance, 0])) < 0.08
    depth = -np.min(r.ball[stance, 1])
    assert 0.04 < depth < 0.09  # thesis: predicted foot displacement ~7 cm with rigid segments


def test_friction_cone_holds_at_every_step(jump):
    """|F_X| <= mu F_Y,ball at every recorded step, and the cone binds during the impact (the ball slips)."""
    from leglab.physics import contact
    r = jump
    st = r.t <= r.contact_time
    bc = params.BALL_CONTACT
    fy_ball = np.array([contact.ball_contact_force(0.0, 0.0, dy, vy, bc["d_x"], bc["d_y"], bc["exponent"], bc["v_unit"],
                                                   bc["x_exponent"], bc["x_tau"])[1]
                        for dy, vy in zip(r.ball[st, 1], r.ball_velocity[st, 1])])
    fx = r.grf[st, 0]  # the heel pad pushes vertically only: the GRF's F_X is the ball's
    assert np.all(np.abs(fx) <= bc["mu"] * fy_ball * (1 + 1e-12) + 1e-9)
    binding = np.abs(fx) >= bc["mu"] * fy_ball * (1 - 1e-9)
    assert binding.any() and binding.mean() < 0.5


def test_without_the_cone_the_ball_law_is_leglab_0_1(jump):
    """mu = inf gives back the unbounded spring-damper (deviation D1): |F_X| then exceeds 0.8 F_Y."""
    r = longjump.simulate(ball_law={"mu": float("inf")})
    st = r.t <= r.contact_time
    assert np.max(np.abs(r.grf[st, 0]) / np.maximum(r.grf[st, 1], 1e-9)) > params.BALL_CONTACT["mu"]


# Thesis ch. V claims on the default (rigid) model, defined once in leglab.studies.chapters.ch5 (the scorecard shows
# them, scored by the one band rule); each miss carries its measured cause there and is kept here as a strict xfail so
# that a fix shows.
def _targets():
    from leglab.studies.chapters.ch5 import JUMP_TARGETS
    miss = pytest.mark.xfail(strict=True, reason="documented miss (docs/results.md, ch. V)")
    return [pytest.param(key, stated, id=f"{label} ({stated.text})", marks=miss if reason else ())
            for key, stated, label, unit, source, reason in JUMP_TARGETS]


@pytest.fixture(scope="module")
def target_values(jump):
    from leglab.studies.chapters.ch5 import jump_values
    return jump_values(jump)


@pytest.mark.parametrize("key,stated", _targets())
def test_thesis_target(target_values, key, stated):
    from leglab.studies.scoring import verdict
    v = target_values[key]
    assert v is not None and verdict(v, stated.lo, stated.hi) == "reproduced", f"{key} = {v}"


def test_preactivation_pattern_against_the_thesis(jump):
    """Thesis: VAS highest, then SOL, GLM, RF; GAS and HAM off.  leglab's global optimum (identified default): VAS
    above SOL, GAS not preactivated; RF highest, HAM preactivated and GAS switched on during contact are documented
    misses (docs/discussion.md)."""
    pre = jump.preactivation
    assert pre["VAS"] > 1.5 * pre["SOL"] > 0  # thesis: "the level of preactivation at VAS was about 50 % higher"
    assert pre["GAS"] == 0.0  # GAS is not preactivated (leglab switches it on during contact, the thesis never)


REFERENCE_FILE = Path(__file__).resolve().parent / "data" / "longjump_reference.json"


def test_grf_peaks_match_stored_reference(jump):
    """Tight regression against leglab's own stored values (regenerate with scripts/longjump_reference.py)."""
    with open(REFERENCE_FILE) as fh:
        ref = json.load(fh)
    s = analysis.summary(jump)
    for key in ("passive_peak_N", "active_peak_N"):
        assert (s[key] is None and ref[key] is None) or s[key] == pytest.approx(ref[key], rel=1e-6), key
    for key in ("passive_peak_time_s", "active_peak_time_s", "contact_time_s"):
        assert (s[key] is None and ref[key] is None) or s[key] == pytest.approx(ref[key], abs=1e-6), key
    assert jump.distance == pytest.approx(ref["distance_m"], abs=1e-6)


def test_wobbling_masses_move_and_soften_the_impact(jump, wobbly):
    soft = wobbly.qpos[:, -4:]  # shank_soft_x, _z, thigh_soft_x, _z
    assert 1e-3 < np.max(np.abs(soft)) < 0.05
    pj, pw = analysis.summary(jump), analysis.summary(wobbly)
    assert pw["passive_peak_N"] < pj["passive_peak_N"]
    # the ball's own law (Eq. 1) sets the foot's displacement: the soft masses change it by less than a tenth
    # (measured: 7.39 -> 7.18 cm; leglab 0.2's pad model: within 1 mm), far from the ~2 cm measured (docs/discussion.md;
    # the thesis's hope that soft tissue explains it is not borne out by this model)
    depth_rigid = -np.min(jump.ball[:, 1])
    depth_soft = -np.min(wobbly.ball[:, 1])
    assert abs(depth_soft - depth_rigid) < 0.1 * depth_rigid and depth_soft > 0.05


def test_deterministic():
    a, b = longjump.simulate(), longjump.simulate()
    assert np.array_equal(a.grf, b.grf) and a.to_dict() == b.to_dict()


def test_stored_optimum_ships_and_reloads(tmp_path):
    on = longjump.stored_optimum()
    assert set(on) == set(params.MUSCLES)
    p = longjump.save_onsets(tmp_path / "o.json", on, distance_m=1.0)
    assert longjump.load_onsets(p) == on


@pytest.mark.parametrize("kwargs,match", [
    (dict(onsets={"SOL": 0.1}), "missing"),
    (dict(onsets={**params.THESIS_OPTIMUM_ONSETS, "VAS": -1.5}), "preactivation"),
    (dict(knee_deg=185.0), "beyond full knee extension"),
    (dict(alpha0_deg=95.0), "alpha0_deg"),
    (dict(foot_speed=-1.0), "foot_speed"),
    (dict(spin=3.0), "unknown touch-down override"),
    (dict(onsets=dict(params.THESIS_OPTIMUM_ONSETS), alpha0_deg=35.0), "alpha0_deg = 35.0"),
])
def test_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        longjump.simulate(**kwargs)


def test_bad_onset_file(tmp_path):
    p = tmp_path / "bad.json"
    p.write_text(json.dumps({"onsets": {**params.THESIS_OPTIMUM_ONSETS, "SOL": "soon"}}))
    with pytest.raises(ValueError, match="not a number"):
        longjump.load_onsets(p)
    with pytest.raises(ValueError, match="does not exist"):
        longjump.load_onsets(tmp_path / "nope.json")


def test_lean_path_is_the_recorded_run_for_onsets_on_the_step_grid():
    """Issue 23: the chunked stepping missed the control row after an onset on the 0.2 ms grid, so the lean path
    differed from the recorded run by 2.8e-14 m for these onsets."""
    on = {"SOL": 0.02, "GAS": 0.03, "VAS": 0.0, "RF": 0.05, "GLM": 0.01, "HAM": 0.2}
    run = longjump.LongJumpRun(longjump.LongJumper(), on)
    lean = run.distance()
    run.reset()
    rec = run.run()
    run.reset()
    assert lean == rec.distance == run.run(fast=True).distance


def test_fast_path_gives_identical_distance(jump):
    run = longjump.LongJumpRun(longjump.LongJumper(), longjump.stored_optimum())
    fast = run.run(fast=True)
    assert fast.distance == jump.distance and fast.contact_time == jump.contact_time
