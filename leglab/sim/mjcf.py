"""Find the shipped MJCF files and compile them with a parameter set applied.

Data flow: ``leglab.physics.params`` (published numbers) -> MJCF structure in ``models/`` -> compiled
``mujoco.MjModel``.  The MJCF files hold structure; every published number (segment lengths, masses,
inertias, the length-angle coefficients and the muscle parameters) is applied here from the
parameter set, so one file serves all variants.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from leglab.physics import muscle, params
from leglab.sim.engine import write_layout
from leglab.sim.hold import compile_guard

SEGMENT_BODIES = params.SEGMENTS  # body names in the MJCF
MODEL_FILES = {"squatjump": "squatjump/squatjump.xml", "longjump": "longjump/longjump.xml",
               "twomass": "twomass/twomass.xml"}
SCENE_FILES = {name: f"{name}/scene.xml" for name in MODEL_FILES}


def model_dir() -> Path:
    """Directory holding the MJCF files: ``leglab/models`` in an installed wheel, ``models/`` in a checkout."""
    here = Path(__file__).resolve().parents[1]  # the leglab package
    for path in (here / "models", here.parent / "models"):
        if (path / "common").is_dir():
            return path
    raise FileNotFoundError(f"leglab's MJCF directory was not found (looked in {here / 'models'} and "
                            f"{here.parent / 'models'})")


def scene_path(name: str) -> Path:
    if name not in SCENE_FILES:
        raise ValueError(f"model = {name!r} is unknown; expected one of {sorted(SCENE_FILES)}")
    return model_dir() / SCENE_FILES[name]


@dataclass(frozen=True)
class MuscleSet:
    """Which MTCs a model has and their specific parameters, with one variant's shared constants."""

    table: dict            # name -> (F_max, l_opt, l_se0)
    constants: params.MuscleConstants
    geometry: dict         # name -> {joint: (a0, a1, a2)}


def apply_segments(spec: mujoco.MjSpec, seg: params.SegmentSet, bodies=SEGMENT_BODIES) -> None:
    """Write segment lengths, COM positions, masses and inertias (VSB §2) into the spec."""
    for k, name in enumerate(bodies):
        body = spec.body(name)
        body.mass = seg.mass[k]
        body.ipos = [seg.com[k], 0.0, 0.0]
        body.inertia = [seg.inertia[k]] * 3  # planar: only the y component acts
        body.explicitinertial = True
        geom = spec.geom(name)
        geom.fromto = [0.0, 0.0, 0.0, seg.length[k], 0.0, 0.0]
        if k + 1 < len(bodies):
            spec.body(bodies[k + 1]).pos = [seg.length[k], 0.0, 0.0]


def apply_muscles(model: mujoco.MjModel, muscles: MuscleSet) -> None:
    """Write fixed-tendon coefficients and per-MTC parameter vectors (VSB §3-§6) into a compiled model.

    The tendon of each MTC must cross exactly the joints its length-angle relation names.
    """
    if model.nuser_actuator < muscle.N_PARAMS:
        raise ValueError(f"model has nuser_actuator = {model.nuser_actuator}; leglab MTCs need {muscle.N_PARAMS}")
    for name, (f_max, l_opt, l_se0) in muscles.table.items():
        aid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        if aid < 0:
            raise ValueError(f"muscle {name!r} has no actuator in the model")
        tid = model.actuator_trnid[aid, 0]
        geo = muscles.geometry[name]
        adr, num = model.tendon_adr[tid], model.tendon_num[tid]
        joints = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, model.wrap_objid[adr + k]) for k in range(num)]
        if sorted(joints) != sorted(geo):
            raise ValueError(f"tendon of {name} crosses {joints}; its length-angle relation names {sorted(geo)}")
        quadratic = []
        for k, jname in enumerate(joints):
            a0, a1, a2 = geo[jname]
            model.wrap_prm[adr + k] = a1
            quadratic.append(a2)
        l_mtc0 = sum(c[0] for c in geo.values())
        model.actuator_user[aid] = muscle.parameter_vector(f_max, l_opt, l_se0, muscles.constants, l_mtc0, quadratic)


def compile_spec(spec: mujoco.MjSpec) -> mujoco.MjModel:
    """Compile with leglab's callbacks guaranteed absent (a compile with Python callbacks installed fails); waits
    while another thread's block holds them."""
    with compile_guard():
        return spec.compile()


def center_tracking_cameras(model: mujoco.MjModel) -> None:
    """Make a ``trackcom`` camera's ``pos`` its offset from the COM.

    MuJoCo takes that offset in qpos0, where leglab's chains lie flat along +x, far from any real posture.
    """
    for i in range(model.ncam):
        if model.cam_mode[i] == mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM:
            model.cam_poscom0[i] = model.cam_pos[i]


#: the display-only muscle paths of the MJCF files: spatial tendons ``<muscle>_path`` through sites ``<muscle>_path<i>``
PATH_SUFFIX = "_path"


def strip_display_paths(spec: mujoco.MjSpec) -> None:
    """Remove the display-only muscle paths (tendons and their sites) from ``spec``.  They exert no force, so the
    results are the same bit for bit; the spatial tendons cost MuJoCo 2.7 ms of a 14 ms long jump, so simulations
    leave them out and only models built to be drawn keep them."""
    for tendon in list(spec.tendons):
        if tendon.name.endswith(PATH_SUFFIX):
            spec.delete(tendon)
    for site in list(spec.sites):
        if PATH_SUFFIX in site.name:
            spec.delete(site)


def load(name: str, segments: params.SegmentSet, muscles: MuscleSet, *, scene: bool = True,
         spec: mujoco.MjSpec | None = None, bodies: Sequence[str] = SEGMENT_BODIES, edit: Callable | None = None,
         layout: Callable | None = None, display: bool = False) -> mujoco.MjModel:
    """Compile a leglab model with its published parameters applied (the one loading pipeline of every model).

    Args:
        name: the model in ``models/`` (:data:`MODEL_FILES`).
        segments: the segment set written into the bodies ``bodies`` (lengths, masses, COMs, inertias).
        muscles: the MTC parameters written into the actuators' user rows.
        scene: load ``scene.xml`` (floor, light, cameras) rather than the bare model.
        spec: an MjSpec that includes the model (e.g. a task scene) instead of the file.
        bodies: the body names, from the ground up, that receive ``segments``.
        edit: ``edit(spec)`` before compiling, for what a model adds to its MJCF (e.g. soft masses).
        layout: ``layout(model) -> (kind, section)`` of the callbacks' data layout (:func:`leglab.sim.engine.
            write_layout`); default the MTCs alone.
        display: keep the display-only muscle paths (for videos, task renders); else they are stripped
            (:func:`strip_display_paths`: the same results, faster).

    Returns:
        The compiled model, ready for :func:`leglab.sim.engine.hill_callbacks`.
    """
    if spec is None:
        path = scene_path(name) if scene else model_dir() / MODEL_FILES[name]
        spec = mujoco.MjSpec.from_file(str(path))
    apply_segments(spec, segments, bodies=bodies)
    if edit is not None:
        edit(spec)
    if not display:
        strip_display_paths(spec)
    model = compile_spec(spec)
    apply_muscles(model, muscles)
    center_tracking_cameras(model)
    write_layout(model, *(layout(model) if layout is not None else ()))
    return model


def joint_qpos(model: mujoco.MjModel, names) -> np.ndarray:
    return np.array([model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)] for n in names])


def joint_dof(model: mujoco.MjModel, names) -> np.ndarray:
    return np.array([model.jnt_dofadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)] for n in names])
