"""dm-control task interface: dm_env conformance over the registry, Gymnasium adapter, determinism."""
import unittest

import numpy as np
import pytest
from dm_env import test_utils

from leglab import tasks
from leglab.jumpers import longjump
from leglab.physics import params
from leglab.sim import engine


def _make_case(domain, task):
    class Conformance(test_utils.EnvironmentTestMixin, unittest.TestCase):
        def make_object_under_test(self):
            return tasks.load(domain, task)

        def tearDown(self):
            assert not engine.installed()
    Conformance.__name__ = f"TestConformance_{domain}_{task}"
    return Conformance


for _domain, _task in tasks.ALL_TASKS:  # a new task in the registry is tested without new test code
    globals()[f"TestConformance_{_domain}_{_task}"] = _make_case(_domain, _task)


def _run(env, policy):
    ts = env.reset()
    obs, ret = [], 0.0
    while not ts.last():
        ts = env.step(policy(env.physics.data.time))
        ret += ts.reward or 0.0
        obs.append(np.concatenate([v.ravel() for v in ts.observation.values()]))
    return ret, np.array(obs)


@pytest.mark.parametrize("domain,task", tasks.ALL_TASKS)
def test_observation_spec_names_elements_and_units_and_bounds_hold(domain, task):
    """Issue 24: the observations were unnamed, unitless, unbounded arrays."""
    from leglab.tasks.base import OBSERVATIONS
    env = tasks.load(domain, task)
    spec = env.observation_spec()
    assert set(spec) == set(OBSERVATIONS)
    for key, s in spec.items():
        unit, _ = OBSERVATIONS[key]
        assert s.name.startswith(f"{key} [{unit}]: ") and len(s.name.split(": ")[1].split(",")) == s.shape[0]
    assert np.all(spec["active_state"].minimum == 0.0) and np.all(spec["active_state"].maximum == 1.0)
    rng = np.random.default_rng(1)
    ts = env.reset()
    while not ts.last():
        ts = env.step(rng.uniform(0.0, 1.0, 6))
        for key, s in spec.items():
            s.validate(ts.observation[key])   # raises if an observation leaves its bounds


def _task_return_with_run_controls(env, run, controls):
    """The task's return when each physics step gets the run's own control row (control step = physics step)."""
    ts = env.reset()
    ret, k = 0.0, 0
    while not ts.last():
        ts = env.step(controls[k, run.act_ids])
        ret += ts.reward or 0.0
        k += 1
    return ret, env.physics.takeoff


def test_longjump_task_reward_is_the_runs_distance_for_the_same_controls():
    """Issue 23: the task detected take-off itself (no extrapolation) and scored a raw Eq. A10 distance, 0.13 mm
    from the number the CLI prints.  Now it steps a LongJumpRun: the same take-off and distance, bit for bit."""
    onsets = longjump.stored_optimum()
    pre = {m: -v for m, v in onsets.items() if v < 0}
    run = longjump.LongJumpRun(longjump.LongJumper(), onsets)
    res = run.run()
    env = tasks.load("longjump", "max_distance", task_kwargs={"preactivation": pre,
                                                              "control_timestep": run.model.opt.timestep})
    # the task's stimulation is the action itself: the run's control table row of each step
    ret, takeoff = _task_return_with_run_controls(env, run, run.control_table())
    assert ret == res.distance
    assert takeoff[0] == res.contact_time and np.array_equal(takeoff[1], res.takeoff_com)


def test_squatjump_task_reward_is_the_runs_apex_height_for_the_same_controls():
    from leglab.jumpers import squatjump as sj
    run = sj.SquatJumpRun(*sj.reference("casius2013"))
    res = run.run(stop_at_takeoff=True)
    env = tasks.load("squatjump", "max_height", task_kwargs={"control_timestep": run.model.opt.timestep})
    ret, takeoff = _task_return_with_run_controls(env, run, run.control_table())
    assert ret == res.apex_height and takeoff[0] == res.takeoff_time


def test_a_backward_takeoff_scores_zero_not_a_negative_distance():
    env = tasks.load("longjump", "max_distance", task_kwargs={"preactivation": {}})
    env.reset()
    assert env.physics.run.distance_of((0.1, np.array([0.0, 1.0]), np.array([-1.0, 1.0]), np.zeros(2))) is None
    env.physics.run.detector.state = (0.1, np.array([0.0, 1.0]), np.array([-1.0, 1.0]), np.zeros(2))
    assert env.task.get_reward(env.physics) == 0.0


@pytest.mark.parametrize("domain,task", tasks.ALL_TASKS)
def test_episode_ends_at_takeoff_and_return_is_the_objective(domain, task):
    env = tasks.load(domain, task)
    ts = env.reset()
    rewards = []
    while not ts.last():
        ts = env.step(np.ones(6))
        rewards.append(ts.reward)
    assert ts.discount == 0.0 and env.physics.takeoff is not None  # terminated by take-off, not the time limit
    assert all(r == 0.0 for r in rewards[:-1]) and rewards[-1] > 0.5
    spec = env.action_spec()
    assert spec.shape == (6,) and np.all(spec.minimum == 0) and np.all(spec.maximum == 1)


@pytest.mark.parametrize("domain,task", tasks.ALL_TASKS)
def test_deterministic(domain, task):
    rng = np.random.default_rng(0)
    actions = rng.uniform(0, 1, (400, 6))
    def policy_factory():
        it = iter(actions)
        return lambda t: next(it)
    r1, o1 = _run(tasks.load(domain, task), policy_factory())
    r2, o2 = _run(tasks.load(domain, task), policy_factory())
    assert r1 == r2 and np.array_equal(o1, o2)


def test_bang_bang_policy_reproduces_simulate():
    on = longjump.stored_optimum()
    env = tasks.load("longjump", "max_distance", task_kwargs={"preactivation": {m: -v for m, v in on.items() if v < 0}})
    ret, _ = _run(env, lambda t: np.array([1.0 if on[m] < 0 or t >= on[m] else 0.0 for m in params.MUSCLES]))
    assert ret == pytest.approx(longjump.simulate(on).distance, abs=0.01)  # issue: within 1 cm
    assert ret == pytest.approx(longjump.simulate(on).distance, abs=2e-4)  # measured: 0.13 mm (pad default: 2.5 um)


def test_actions_are_clipped_and_nan_rejected():
    env = tasks.load("longjump", "max_distance")
    env.reset()
    ids = env.physics.muscle_ids
    env.step(np.full(6, 5.0))
    assert np.all(env.physics.data.ctrl[ids] == 1.0)
    env.step(np.full(6, -3.0))
    assert np.all(env.physics.data.ctrl[ids] == 0.0)
    assert np.all(np.delete(env.physics.data.ctrl, ids) == 0.0)  # the friction anchor is not an action
    with pytest.raises(ValueError, match="NaN"):
        env.step(np.full(6, np.nan))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.ones(5))


def test_physics_quantities_and_rendering():
    env = tasks.load("longjump", "max_distance")
    env.reset()
    for _ in range(30):
        env.step(np.ones(6))
    phys = env.physics
    assert phys.grf()[1] > 500 and phys.muscle_forces().shape == (6,)
    img = phys.render(120, 160, camera_id="side")
    assert img.shape == (120, 160, 3) and img.std() > 5


def test_pixels_wrapper():
    from dm_control.suite.wrappers import pixels
    env = pixels.Wrapper(tasks.load("squatjump", "max_height"), pixels_only=False,
                         render_kwargs={"height": 64, "width": 64, "camera_id": "side"})
    ts = env.reset()
    assert ts.observation["pixels"].shape == (64, 64, 3)
    ts = env.step(np.ones(6))
    assert ts.observation["pixels"].std() > 1


def test_suite_models_still_work_after_an_episode():
    _run(tasks.load("longjump", "max_distance"), lambda t: np.ones(6))
    from dm_control import suite
    env = suite.load("hopper", "stand")
    ts = env.reset()
    for _ in range(3):
        ts = env.step(np.zeros(env.action_spec().shape))
    assert np.isfinite(ts.reward)


def test_bad_load_arguments():
    with pytest.raises(ValueError, match="domain"):
        tasks.load("triplejump", "max_distance")
    with pytest.raises(ValueError, match="task"):
        tasks.load("longjump", "max_height")
    with pytest.raises(ValueError, match="not accepted"):
        tasks.load("longjump", "max_distance", task_kwargs={"speed": 3})
    with pytest.raises(ValueError, match="preactivation"):
        tasks.load("longjump", "max_distance", task_kwargs={"preactivation": {"XYZ": 0.2}})


gymnasium = pytest.importorskip("gymnasium")


@pytest.mark.parametrize("env_id", ["leglab/LongJump-v0", "leglab/SquatJump-v0"])
def test_gymnasium_adapter(env_id):
    from gymnasium.utils.env_checker import check_env

    import leglab.tasks.gym  # registers the ids
    env = gymnasium.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    obs, _ = env.reset(seed=0)
    assert env.action_space.shape == (6,) and set(obs) >= {"grf", "se_force", "com_position"}
    total, done = 0.0, False
    while not done:
        obs, r, term, trunc, _ = env.step(np.ones(6, dtype=np.float64))
        total += r
        done = term or trunc
    assert term and total > 0.5
    domain, task = leglab.tasks.gym.IDS[env_id]
    control_dt = tasks.load(domain, task).control_timestep()
    assert env.metadata["render_fps"] == round(1.0 / control_dt) > 1   # was 1.0


def test_gymnasium_step_after_termination_raises_and_rewards_are_floats():
    from gymnasium.utils.env_checker import check_env

    import leglab.tasks.gym  # noqa: F401
    from leglab.tasks.gym import make_env
    check_env(make_env("longjump", "max_distance"), skip_render_check=True)
    with pytest.raises(RuntimeError, match="reset"):
        make_env("longjump", "max_distance").step(np.ones(6))  # never reset (gymnasium.make's own wrapper too)
    env = gymnasium.make("leglab/LongJump-v0")
    env.reset(seed=0)
    done = False
    while not done:
        _, r, term, trunc, _ = env.step(np.ones(6))
        assert type(r) is float
        done = term or trunc
    with pytest.raises(RuntimeError, match="has ended"):
        env.step(np.ones(6))
    env.reset(seed=1)
    assert env.step(np.ones(6))[1] == 0.0  # a new episode steps again


@pytest.mark.slow
def test_rendering_from_tasks_is_headless_without_mujoco_gl():
    import subprocess
    import sys
    code = ("import numpy as np, gymnasium, leglab.tasks.gym; "
            "env = gymnasium.make('leglab/SquatJump-v0', render_mode='rgb_array'); env.reset(seed=0); "
            "print(env.render().shape)")
    env = {k: v for k, v in __import__("os").environ.items() if k not in ("MUJOCO_GL", "DISPLAY", "PYOPENGL_PLATFORM")}
    # -X faulthandler: a crash in the child prints its Python stack instead of a bare SIGSEGV
    res = subprocess.run([sys.executable, "-X", "faulthandler", "-c", code], capture_output=True, text=True, env=env,
                         timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.strip().startswith("(") and "3)" in res.stdout


def test_the_overview_camera_frames_the_jump_over_ground():
    """Issue 24: the runway was a thin strip with sky below it.  Now the lower half of the frame is ground."""
    env = tasks.load("longjump", "max_distance")
    env.reset()
    img = env.physics.render(120, 160, camera_id="overview").astype(int)
    lower = img[60:]
    sky = (lower[..., 2] > lower[..., 0] + 30) & (lower[..., 2] > 150)   # blue, bright: the sky's colour
    assert sky.mean() < 0.02


@pytest.mark.parametrize("domain,task", tasks.ALL_TASKS)
def test_a_closed_or_copied_environment_says_so(domain, task):
    """Issue 35, class 3: after close() an environment stepped on silently; a copy or pickle taken mid-episode failed on
    its next step with an AttributeError about a private field."""
    import copy
    import pickle
    env = tasks.load(domain, task)
    env.reset()
    env.step(np.zeros(env.action_spec().shape))
    for fn in (copy.deepcopy, copy.copy, pickle.dumps):
        with pytest.raises(TypeError, match="cannot be copied or pickled"):
            fn(env)
    env.close()
    for call in (env.reset, lambda: env.step(np.zeros(env.action_spec().shape))):
        with pytest.raises(RuntimeError, match="this leglab environment is closed"):
            call()


@pytest.mark.parametrize("level", [-0.5, 1.5, float("nan"), "0.3"])
def test_a_preactivation_level_outside_0_to_1_is_refused(level):
    """Issue 35, class 2: a negative level was taken as a switch time."""
    from leglab.util.validate import ArgumentError
    with pytest.raises(ArgumentError, match="preactivation"):
        tasks.load("longjump", "max_distance", task_kwargs={"preactivation": {"SOL": level}})
