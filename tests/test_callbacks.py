"""MuJoCo callbacks are process-wide: leglab installs them only while it computes (mujoco_notes §0, §2, §7)."""
import mujoco
import numpy as np
import pytest

from leglab.jumpers import squatjump
from leglab.physics import params
from leglab.sim import engine

REF = squatjump.reference_inputs("casius2013")


def test_callbacks_removed_after_an_exception(monkeypatch):
    def boom(*args):
        raise ZeroDivisionError("injected")
    monkeypatch.setattr(engine.passive, "mtc_dyn", boom)
    with pytest.raises(ZeroDivisionError, match="injected"):
        squatjump.simulate(**REF, t_end=0.05, backend="python")
    assert not engine.installed()


def test_foreign_callback_is_not_replaced():
    mujoco.set_mjcb_passive(lambda m, d: None)
    try:
        with pytest.raises(RuntimeError, match="will not replace"):
            with engine.hill_callbacks():
                pass
    finally:
        mujoco.set_mjcb_passive(None)


def test_compiling_inside_the_callbacks_fails_clearly():
    with engine.hill_callbacks():
        with pytest.raises(RuntimeError, match="compile models outside"):
            squatjump.build_model()


def test_blocks_in_two_threads_share_the_callbacks_until_the_last_ends():
    """The first thread to leave must not remove the callbacks under the other (issue 22: a thread executor got
    wrong distances from this race)."""
    import threading
    inside, first_left, seen = threading.Event(), threading.Event(), []

    def second():
        with engine.hill_callbacks("python"):
            inside.set()
            first_left.wait(10)
            seen.append(engine.installed())   # still installed after the first block ended
    t = threading.Thread(target=second)
    with engine.hill_callbacks("python"):
        t.start()
        assert inside.wait(10)
    first_left.set()
    t.join(10)
    assert seen == [True] and not engine.installed()


def test_a_compile_in_another_thread_waits_for_the_callbacks_to_go():
    import threading
    done, order = threading.Event(), []

    def compile_now():
        squatjump.build_model()
        order.append("compiled")
        done.set()
    with engine.hill_callbacks("python"):
        t = threading.Thread(target=compile_now)
        t.start()
        assert not done.wait(0.3)   # it waits: compiling with Python callbacks installed would fail
        order.append("released")
    t.join(30)
    assert order == ["released", "compiled"] and not engine.installed()


def test_two_backends_cannot_run_side_by_side():
    with engine.hill_callbacks("python"):
        with pytest.raises(RuntimeError, match="use one backend per process"):
            with engine.hill_callbacks("native"):
                pass
    assert not engine.installed()


def _trajectory(model, jumper, backend, n=300):
    run = squatjump.SquatJumpRun(jumper, REF["onsets"], model=model, backend=backend)
    out = []
    with run.callbacks():
        for _ in range(n):
            mujoco.mj_step(run.model, run.data)
            out.append(np.concatenate([run.data.qpos, run.data.act]))
    return run, np.array(out)


@pytest.fixture(params=engine.BACKENDS)
def backend(request):
    return request.param


@pytest.mark.slow
def test_native_and_python_callbacks_give_the_same_trajectories():
    """Issue 7: relative difference <= 1e-9 (in fact identical: the same kernels run in both)."""
    from leglab.jumpers import longjump
    from leglab.jumpers import twomass as twomass_mujoco
    runs = {}
    for be in engine.BACKENDS:
        runs[be] = (squatjump.simulate(**REF, t_end=0.35, backend=be), longjump.simulate(wobbling=True, backend=be),
                    twomass_mujoco.simulate(backend=be))
    for a, b in zip(*runs.values()):
        for key in ("grf", "com", "com_velocity"):
            x, y = getattr(a, key), getattr(b, key)
            assert np.max(np.abs(x - y)) <= 1e-9 * np.max(np.abs(x))
        for m in a.fse:
            assert np.max(np.abs(a.fse[m] - b.fse[m])) <= 1e-9 * max(np.max(np.abs(a.fse[m])), 1.0)


def test_native_callbacks_are_removed_and_other_models_still_compile(backend):
    """After a simulation of either backend nothing is installed (conftest checks that after every test) and, what
    only this test shows, a model compiles again (a compile with leglab's callbacks installed fails)."""
    squatjump.simulate(**REF, t_end=0.05, backend=backend)
    assert not engine.installed()
    squatjump.build_model()  # compiling a model works again


def test_two_models_with_different_parameters_do_not_disturb_each_other(backend):
    setup_a, _ = squatjump.reference("casius2013", stim0=REF["stim0"], lce0=REF["lce0"])
    setup_b = squatjump.SquatJumper.make(variant="vansoest1993", segments=2, posture="B")
    _, alone_a = _trajectory(squatjump.build_model("casius2013", 1), setup_a, backend)
    _, alone_b = _trajectory(squatjump.build_model("vansoest1993", 2), setup_b, backend)
    assert not np.allclose(alone_a[-1], alone_b[-1])
    run_a = squatjump.SquatJumpRun(setup_a, REF["onsets"], backend=backend)
    run_b = squatjump.SquatJumpRun(setup_b, REF["onsets"], backend=backend)
    mixed_a, mixed_b = [], []
    with engine.hill_callbacks(backend):
        for _ in range(300):  # interleaved stepping in one process
            mujoco.mj_step(run_a.model, run_a.data)
            mujoco.mj_step(run_b.model, run_b.data)
            mixed_a.append(np.concatenate([run_a.data.qpos, run_a.data.act]))
            mixed_b.append(np.concatenate([run_b.data.qpos, run_b.data.act]))
    assert np.array_equal(np.array(mixed_a), alone_a)
    assert np.array_equal(np.array(mixed_b), alone_b)


def test_other_mujoco_models_compile_and_step_after_leglab(backend):
    squatjump.simulate(**REF, t_end=0.05, backend=backend)
    from dm_control import suite
    env = suite.load("hopper", "stand")
    ts = env.reset()
    for _ in range(5):
        ts = env.step(np.zeros(env.action_spec().shape))
    assert np.isfinite(ts.reward)
    cartpole = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><joint name='j' type='hinge'/><geom size='.1' mass='1'/></body></worldbody>"
        "<actuator><motor joint='j'/></actuator></mujoco>")
    d = mujoco.MjData(cartpole)
    mujoco.mj_step(cartpole, d)
    assert np.isfinite(d.qpos).all()


def test_callbacks_read_parameters_from_the_model(backend):
    """Changing F_MAX in one compiled model changes its force only."""
    m1, m2 = squatjump.build_model(), squatjump.build_model()
    vas = mujoco.mj_name2id(m2, mujoco.mjtObj.mjOBJ_ACTUATOR, "VAS")
    m2.actuator_user[vas, 0] *= 2.0
    forces = []
    for m in (m1, m2):
        run = squatjump.SquatJumpRun(squatjump.reference("casius2013")[0], REF["onsets"], model=m, backend=backend)
        with run.callbacks():
            mujoco.mj_forward(m, run.data)
        forces.append(run.data.actuator_force[vas])
    assert forces[1] == pytest.approx(2.0 * forces[0], rel=1e-12)
    assert params.MUSCLE_TABLE["VAS"][0] == 9000.0


_PENDULUM = """<mujoco><option timestep="0.002"/><worldbody><body><joint name="j" type="hinge" axis="0 1 0" damping="0.1"/>
<geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.05" mass="1"/></body></worldbody>
<actuator><motor joint="j" gear="1"/></actuator></mujoco>"""


def _foreign_run(m=None) -> np.ndarray:
    m = m or mujoco.MjModel.from_xml_string(_PENDULUM)
    d = mujoco.MjData(m)
    d.qpos[0] = 0.7
    for k in range(300):
        d.ctrl[0] = 0.1 * np.sin(0.01 * k)
        mujoco.mj_step(m, d)
    return np.concatenate([d.qpos, d.qvel, d.qfrc_passive])


@pytest.mark.parametrize("backend", ["native"])
def test_a_foreign_model_in_another_thread_steps_as_if_leglab_were_not_there(backend):
    """Issue 35, class 5: with the Python callbacks installed another thread's model failed ("Python exception
    raised") in 7724 of 7733 rounds.  Native: it steps bit for bit as without leglab.  (Python callbacks fail inside
    MuJoCo's bindings for a model being compiled or a step overlapping their removal, before any leglab code runs:
    the Python backend says so once, and passes foreign models through, the next tests.)"""
    import threading
    foreign = mujoco.MjModel.from_xml_string(_PENDULUM)
    expected = _foreign_run(foreign)
    stop, errors, rounds = threading.Event(), [], []

    def leglab_runs():
        try:
            while not stop.is_set():
                squatjump.simulate(**REF, t_end=0.02, backend=backend)
        except Exception as exc:   # pragma: no cover - reported below
            errors.append(exc)
    t = threading.Thread(target=leglab_runs)
    t.start()
    try:
        while len(rounds) < 30:
            if engine.installed():   # only rounds that ran while leglab's callbacks were in place count
                got = _foreign_run(foreign)
                if engine.installed():
                    rounds.append(np.array_equal(got, expected))
    finally:
        stop.set()
        t.join(60)
    assert not errors and all(rounds), (errors, rounds.count(False))
    assert not engine.installed()


def test_the_python_callbacks_pass_foreign_models_through():
    """A model that is not leglab's (no leglab_layout) is left untouched by every Python callback."""
    m = mujoco.MjModel.from_xml_string(_PENDULUM)
    d = mujoco.MjData(m)
    d.qfrc_passive[:] = 1.25
    assert engine._act_dyn(m, d, 0) == 0.0 and engine._act_bias(m, d, 0) == 0.0
    engine._passive(m, d)
    assert d.qfrc_passive.tolist() == [1.25] and not d.act_dot.size


def test_the_python_backend_says_once_that_it_cannot_share_mujoco_with_other_threads(monkeypatch):
    import threading
    import warnings
    monkeypatch.setitem(engine._SAID, "python_threads", False)
    stop = threading.Event()
    t = threading.Thread(target=stop.wait, args=(30,))
    t.start()
    try:
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            for _ in range(2):
                with engine.hill_callbacks("python"):
                    pass
        said = [w for w in seen if "beside other MuJoCo threads" in str(w.message)]
        assert len(said) == 1 and said[0].category is RuntimeWarning
    finally:
        stop.set()
        t.join(10)
    assert not engine.installed()
