"""Menagerie-style checks parameterised over every shipped model, and the MTC length-angle relation."""
import itertools

import mujoco
import numpy as np
import pytest

from leglab import tasks
from leglab.jumpers import squatjump
from leglab.physics import mtc_geometry as geo
from leglab.physics import params
from leglab.sim import engine, mjcf

SCENES = sorted(mjcf.SCENE_FILES)


@pytest.mark.parametrize("name", SCENES)
def test_scene_compiles_and_steps_without_warnings(name):
    """Compile the bare scene file and step 1 s with deterministic random controls (no callbacks)."""
    m = mujoco.MjModel.from_xml_path(str(mjcf.scene_path(name)))
    d = mujoco.MjData(m)
    rng = np.random.default_rng(0)
    for _ in range(int(1.0 / m.opt.timestep)):
        d.ctrl[:] = rng.uniform(0, 1, m.nu)
        mujoco.mj_step(m, d)
    assert np.all(d.warning.number == 0), d.warning.number


@pytest.mark.parametrize("variant,segments", list(itertools.product(params.VARIANTS, params.SEGMENT_SETS)))
def test_parameterised_model_steps_with_callbacks_without_warnings(variant, segments):
    m = squatjump.build_model(variant, segments)
    d = mujoco.MjData(m)
    run = squatjump.SquatJumpRun(squatjump.SquatJumper.make(variant, segments, "A"),
                                 params.REFERENCE_INPUTS["casius2013"].onsets, model=m)
    d = run.data
    with engine.hill_callbacks():
        for _ in range(400):
            d.ctrl[:] = 0.5
            mujoco.mj_step(m, d)
    engine.check_state(m, d)
    assert np.all(d.warning.number == 0)


def test_segment_parameters_applied():
    for k, seg in params.SEGMENT_SETS.items():
        m = squatjump.build_model("casius2013", k)
        assert mujoco.mj_getTotalmass(m) == pytest.approx(seg.total_mass, rel=1e-12)
        for i, body in enumerate(params.SEGMENTS):
            bid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, body)
            assert m.body_ipos[bid, 0] == pytest.approx(seg.com[i])
            assert m.body_inertia[bid, 1] == pytest.approx(seg.inertia[i])
            if i:
                assert m.body_pos[bid, 0] == pytest.approx(seg.length[i - 1])


def _grid(m):
    names = ("ankle", "knee", "hip")
    ranges = [m.jnt_range[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)] for n in names]
    rng = np.random.default_rng(3)
    return names, np.column_stack([rng.uniform(lo, hi, 300) for lo, hi in ranges])


def test_length_angle_relation_within_0p1_mm():
    """MTC length seen by the callbacks equals the VSB polynomials over each joint's range (VSB §3)."""
    m = squatjump.build_model()
    d = mujoco.MjData(m)
    names, grid = _grid(m)
    qadr = mjcf.joint_qpos(m, names)
    coeffs = geo.coefficient_arrays(params.MTC_GEOMETRY, params.MUSCLES)
    worst = 0.0
    for theta in grid:
        d.qpos[:] = 0
        d.qpos[qadr] = theta
        mujoco.mj_forward(m, d)
        l_model = engine.mtc_state(m, d)[0]
        l_vsb = geo.lengths(coeffs, np.concatenate([[0.0], theta]))
        worst = max(worst, np.max(np.abs(l_model - l_vsb)))
    assert worst < 1e-4
    assert worst < 1e-12  # in fact exact


def test_muscle_torque_uses_exact_moment_arm():
    """Generalised force of each MTC equals -F_SE * dl/dtheta, quadratic terms included (VSB §1, §3)."""
    m = squatjump.build_model()
    d = mujoco.MjData(m)
    names, grid = _grid(m)
    qadr = mjcf.joint_qpos(m, names)
    dof = mjcf.joint_dof(m, names)
    coeffs = geo.coefficient_arrays(params.MTC_GEOMETRY, params.MUSCLES)
    for theta in grid[:40]:
        d.qpos[:] = 0
        d.qpos[qadr] = theta
        d.qvel[:] = 0
        mujoco.mj_forward(m, d)
        # CE lengths that stretch each SE to some force
        l_mtc = engine.mtc_state(m, d)[0]
        for i, name in enumerate(params.MUSCLES):
            d.act[m.actuator_actadr[i] + 1] = l_mtc[i] - params.MUSCLE_TABLE[name][2] * 1.02
        with engine.hill_callbacks():
            mujoco.mj_forward(m, d)
        fse = engine.mtc_state(m, d)[4]
        assert np.all(fse > 100)
        expected = geo.joint_torques(coeffs, np.concatenate([[0.0], theta]), fse)[1:]
        got = (d.qfrc_actuator + d.qfrc_passive)[dof]
        assert np.allclose(got, expected, rtol=1e-10, atol=1e-9)
        assert np.allclose(d.actuator_force, -fse)


@pytest.mark.parametrize("domain", sorted({domain for domain, _ in tasks.ALL_TASKS}))
def test_task_scenes_compile_and_step_without_warnings(domain):
    """Each dm_control domain's .xml (beside its .py) includes the one model file and steps cleanly."""
    from leglab.tasks.base import task_spec
    m = task_spec(domain).compile()
    d = mujoco.MjData(m)
    for _ in range(500):
        mujoco.mj_step(m, d)
    assert np.all(d.warning.number == 0)
    muscles = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in ("SOL", "GAS", "VAS", "RF", "GLM", "HAM")]
    assert min(muscles) >= 0 and mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "overview") >= 0
    # the long jumper has one more actuator: the friction anchor of its ball contact (no force, one state)
    assert m.nu == 6 + (domain == "longjump")
