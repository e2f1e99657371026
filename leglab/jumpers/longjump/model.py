"""The ch. V long jumper's MuJoCo model: constants, muscle set, soft masses, contact laws, compilation, GRF."""
from __future__ import annotations

import math

import mujoco
import numpy as np

from leglab.physics import params
from leglab.physics.longjumper import (  # noqa: F401  (the MuJoCo-free inputs, re-exported with the model)
    BODIES,
    DEFAULT_TIMESTEP,
    DEFAULT_VARIANT,
    JOINTS,
    MUSCLES,
    STABLE_TIMESTEP,
    LongJumper,
    ball_contact_law,
    heel_law,
    muscle_constants,
    wobbling_masses,
)
from leglab.sim import engine, mjcf, passive
from leglab.util.validate import ArgumentError

MODEL = "longjump"


# ---- model construction -------------------------------------------------------------------------
def muscle_set(variant: str = DEFAULT_VARIANT, se_compliance: float = 1.0) -> mjcf.MuscleSet:
    """The six MTCs of ch. V Tab. 1 with one variant's constants (:func:`leglab.physics.longjumper.muscle_constants`)."""
    return mjcf.MuscleSet(table=dict(params.THESIS_MUSCLE_TABLE), constants=muscle_constants(variant, se_compliance),
                          geometry=dict(params.MTC_GEOMETRY))


def _add_soft_masses(spec: mujoco.MjSpec, seg: params.SegmentSet, fraction: float) -> None:
    """Shank and thigh soft-tissue bodies on two slide joints each, at the segment COM (ch. II Eqs. 6, 9)."""
    for name, w in wobbling_masses(fraction).items():
        k = BODIES.index(name)
        body = spec.body(name)
        body.mass = seg.mass[k] - w["mass"]          # rigid part keeps the segment COM
        body.inertia = [seg.inertia[k] - w["inertia"]] * 3
        soft = body.add_body(name=f"{name}_soft", pos=[w["com"], 0, 0], childclass="longjump")
        soft.add_joint(name=f"{name}_soft_x", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0],
                       limited=mujoco.mjtLimited.mjLIMITED_FALSE)
        soft.add_joint(name=f"{name}_soft_z", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1],
                       limited=mujoco.mjtLimited.mjLIMITED_FALSE)
        soft.mass, soft.inertia, soft.explicitinertial = w["mass"], [w["inertia"]] * 3, True
        soft.ipos = [0.0, 0.0, 0.0]  # the soft mass sits at the segment COM (body origin)
        soft.add_geom(type=mujoco.mjtGeom.mjGEOM_ELLIPSOID, size=[0.4 * w["length"], 0.05, 0.06],
                      rgba=[0.75, 0.2, 0.2, 0.45], contype=0, conaffinity=0, group=2, density=0)
        spec.add_numeric(name=f"wobble_{name}", data=[w["c"], w["d"], w["nu"]])


def build_model(jumper: LongJumper | None = None, *, scene: bool = True, spec: mujoco.MjSpec | None = None,
                display: bool = False, **fields: object) -> mujoco.MjModel:
    """Compile the ch. V long jumper (four segments, six MTCs, ball and heel contact) of one definition.

    Args:
        jumper: the :class:`~leglab.physics.longjumper.LongJumper` (its variant, soft masses, touch-down foot angle
            -- the heel fixation's limit --, contact laws, SE compliance and time step); None for the default.
        scene: load ``scene.xml`` (floor, light, cameras) rather than the bare model.
        spec: an MjSpec that includes ``longjump.xml`` (e.g. a task scene) instead of ``scene.xml``.
        display: keep the display-only muscle paths (a model to draw: videos, task renders); simulations leave them
            out (the same results, 20 % faster).
        **fields: fields of the jumper to change (e.g. ``wobbling=True``, ``heel={"mode": "pad"}``).

    Returns:
        The compiled model.
    """
    jumper = LongJumper() if jumper is None else jumper
    if not isinstance(jumper, LongJumper):
        raise ArgumentError(f"build_model: jumper = {jumper!r} is not a LongJumper")
    jumper = jumper.with_(**fields)
    td = jumper.touchdown
    seg = params.ONE_LEG_SEGMENTS
    law = jumper.ball_law.as_dict()
    hl = jumper.heel.as_dict()
    muscles = muscle_set(jumper.variant, jumper.se_compliance)
    beta = math.radians(params.SOLE_ANGLE_DEG)

    def edit(spec: mujoco.MjSpec) -> None:
        # heel drawn from the ankle to the heel contact point on the sole (foot frame: x along ball -> ankle)
        spec.geom("heel").fromto = [seg.length[0], 0.0, 0.0, hl["lever"] * math.cos(beta), 0.0,
                                    hl["lever"] * math.sin(beta)]
        if jumper.wobbling:
            _add_soft_masses(spec, seg, jumper.wobble_fraction)

    model = mjcf.load(MODEL, seg, muscles, scene=scene, spec=spec, bodies=BODIES, edit=edit,
                      layout=lambda m: (passive.KIND_LONGJUMP, _passive_section(m)), display=display)
    nid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, "ball_contact")
    model.numeric_data[model.numeric_adr[nid]:model.numeric_adr[nid] + 7] = (
        law["d_x"], law["d_y"], law["exponent"], law["v_unit"], law["x_exponent"], law["x_tau"],
        law["mu"] if math.isfinite(law["mu"]) else -1.0)
    hid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, "heel_pad")
    pad = hl["mode"] == "pad"
    model.numeric_data[model.numeric_adr[hid]:model.numeric_adr[hid] + 6] = (
        float(pad), hl["d"], hl["exponent"], hl["v_unit"], hl["lever"], beta)
    ball = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "ball")
    # fixation: the heel is the limit phi_1 <= phi_1(touch-down); pad: the limit is out of reach (the pad holds)
    model.jnt_range[ball] = (0.0, math.pi if pad else math.radians(td.foot_deg))
    model.opt.timestep = jumper.timestep
    return model


def _passive_section(m: mujoco.MjModel):
    """Layout section of the ball contact and the soft-mass slides (see :mod:`leglab.sim.passive`)."""
    jid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)
    nid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_NUMERIC, n)
    sec = [m.jnt_qposadr[jid("ball_x")], m.jnt_qposadr[jid("ball_z")], m.jnt_dofadr[jid("ball_x")],
           m.jnt_dofadr[jid("ball_z")], m.numeric_adr[nid("ball_contact")], m.jnt_qposadr[jid("ball")],
           m.jnt_dofadr[jid("ball")], m.numeric_adr[nid("heel_pad")],
           m.actuator_actadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, passive.ANCHOR)]]
    slides = []
    for seg in ("shank", "thigh"):
        if nid(f"wobble_{seg}") < 0:
            continue
        for axis in ("x", "z"):
            j = jid(f"{seg}_soft_{axis}")
            slides += [m.jnt_qposadr[j], m.jnt_dofadr[j], m.numeric_adr[nid(f"wobble_{seg}")]]
    return sec + [len(slides) // 3] + slides


def ball_force(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
    """(F_X, F_Y) of the ball contact alone (the GRF without the heel pad) at the current state."""
    return np.array(passive.ball_force(engine.layout(m), d.qpos, d.qvel, d.act, m.numeric_data))


def grf(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
    """Ground reaction force (F_X, F_Y) on the foot: the ball contact plus the heel pad's vertical force."""
    force = ball_force(m, d)
    force[1] += passive.heel_force(engine.layout(m), d.qpos, d.qvel, m.numeric_data)[0]
    return force


def heel_moment(m: mujoco.MjModel, d: mujoco.MjData) -> float:
    """M01 (N m): the heel's external moment on the foot about the ball, heel pad or fixation limit (<= 0)."""
    dof = m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "ball")]
    return float(passive.heel_torque(engine.layout(m), d.qpos, d.qvel, m.numeric_data) + d.qfrc_constraint[dof])
