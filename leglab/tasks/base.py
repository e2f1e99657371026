"""dm_control Physics and Task bases shared by leglab's domains.

The Hill callbacks are installed only while this Physics computes (``step``/``forward``), the pattern of
docs/sources.md (MuJoCo notes, callbacks), so other MuJoCo models in the process are unaffected.
"""
from __future__ import annotations

import atexit
import collections
import weakref
from pathlib import Path

import mujoco
import numpy as np
from dm_control import mujoco as dm_mujoco
from dm_control.mujoco import wrapper
from dm_control.rl import control
from dm_control.suite import base

from leglab.physics import params
from leglab.sim import engine, mjcf

MUSCLES = params.MUSCLES


def task_spec(domain: str) -> mujoco.MjSpec:
    """The domain's ``<domain>.xml`` beside its ``.py`` (dm_control style), with ``$MODELS`` resolved."""
    xml = (Path(__file__).resolve().parent / f"{domain}.xml").read_text()
    return mujoco.MjSpec.from_string(xml.replace("$MODELS", str(mjcf.model_dir())))


class LeglabPhysics(dm_mujoco.Physics):
    """Physics of a leglab model, stepped by the model's :class:`~leglab.jumpers.base.JumpRun` (:meth:`attach`): the
    same steps, take-off rule and take-off values as the run the CLI makes; domains add ``grf()``."""

    run = None   #: the attached run (set by the task at each episode)

    @classmethod
    def from_mujoco_model(cls, model: mujoco.MjModel):
        return cls.from_model(wrapper.MjModel(model))

    def attach(self, run) -> None:
        """Drive this physics through ``run`` (a JumpRun built on this physics' model and data), from its start."""
        if run.model is not self.model.ptr or run.data is not self.data.ptr:
            raise ValueError("the run must be built on this physics' model and data (JumpRun(..., model=, data=))")
        self.run = run
        run.begin()

    # -- rendering contexts --------------------------------------------------------------------
    def _make_rendering_contexts(self):
        super()._make_rendering_contexts()
        _LIVE_CONTEXTS.add(self)
        _free_contexts_before_egl_terminates()

    def free_rendering_contexts(self) -> None:
        """Free this physics' OpenGL and MuJoCo render contexts now (run for every live physics at exit)."""
        with self._contexts_lock:
            if self._contexts:
                self._free_rendering_contexts()
        _LIVE_CONTEXTS.discard(self)

    # -- stepping ----------------------------------------------------------------------------
    def step(self, nstep: int = 1) -> None:
        """``nstep`` steps of the attached run (:meth:`leglab.jumpers.base.JumpRun.step`) with the current controls."""
        ctrl = self.data.ptr.ctrl.copy()
        with self.run.callbacks():
            for _ in range(nstep):
                self.run.step(ctrl)
            self.run.settle(ctrl)  # observations see consistent derived quantities

    def forward(self) -> None:
        with engine.hill_callbacks(None if self.run is None else self.run.backend):
            super().forward()

    def render(self, *args, **kwargs):
        """dm_control's render, with each muscle's path tendon (the MJCF's display paths) coloured by its active state
        in leglab's grey-blue to red scale (:func:`leglab.outputs.render.muscle_color`)."""
        from leglab.outputs.render import color_paths, path_tendons
        paths = self.__dict__.get("_paths")
        if paths is None:
            paths = self.__dict__["_paths"] = path_tendons(self.model.ptr)
        if paths:
            color_paths(self.model.ptr, paths, dict(zip(MUSCLES, self.active_state().tolist())))
        return super().render(*args, **kwargs)

    @property
    def takeoff(self):
        """The run's take-off values (t, COM, COM velocity, ...; :meth:`JumpRun.takeoff_sample`), None in contact."""
        return None if self.run is None else self.run.takeoff_state

    # -- named domain quantities ---------------------------------------------------------------
    def grf(self) -> np.ndarray:  # pragma: no cover - domains override
        raise NotImplementedError

    def base_position(self) -> np.ndarray:
        """(x, z) of the contact point (toe or ball of the foot)."""
        return self.data.ptr.xpos[1, [0, 2]].copy()

    def com(self) -> np.ndarray:
        return self.data.ptr.subtree_com[1, [0, 2]].copy()

    def com_velocity(self) -> np.ndarray:
        mujoco.mj_subtreeVel(self.model.ptr, self.data.ptr)
        return self.data.ptr.subtree_linvel[1, [0, 2]].copy()

    @property
    def muscle_ids(self) -> np.ndarray:
        """Actuator ids of the six muscles, order SOL, GAS, VAS, RF, GLM, HAM (models may have other actuators)."""
        ids = getattr(self, "_muscle_ids", None)
        if ids is None:
            ids = self._muscle_ids = np.array([mujoco.mj_name2id(self.model.ptr, mujoco.mjtObj.mjOBJ_ACTUATOR, n)
                                               for n in MUSCLES])
        return ids

    def mtc_state(self) -> np.ndarray:
        """(6, 6) MTC state, rows l_MTC (m), gamma, q, l_CE (m), F_SE (N), F_PE (N); columns SOL ... HAM."""
        return engine.mtc_state(self.model.ptr, self.data.ptr)[:, self.muscle_ids]

    def muscle_forces(self) -> np.ndarray:
        """F_SE per muscle (N), order SOL, GAS, VAS, RF, GLM, HAM."""
        return self.mtc_state()[engine.MTC_FSE]

    def active_state(self) -> np.ndarray:
        """Active state q per muscle (VSB §3), order SOL ... HAM."""
        return self.mtc_state()[engine.MTC_Q]

    def ce_length(self) -> np.ndarray:
        """CE length l_CE per muscle (m), order SOL ... HAM."""
        return self.mtc_state()[engine.MTC_LCE]

    def joint_angles(self, names) -> np.ndarray:
        return np.array([self.named.data.qpos[n][0] for n in names])

    def joint_velocities(self, names) -> np.ndarray:
        return np.array([self.named.data.qvel[n][0] for n in names])


#: physics objects that hold render contexts (weak: a collected physics frees its own)
_LIVE_CONTEXTS: weakref.WeakSet = weakref.WeakSet()
_teardown_registered = False


def _free_contexts_before_egl_terminates() -> None:
    """Free every live render context at exit, before dm_control's EGL display is terminated.

    dm_control registers ``eglTerminate`` with ``atexit`` when it is imported; a physics still referenced at exit
    (an environment in a script's globals) is otherwise collected during interpreter shutdown, after that, with its
    MuJoCo context freed against a terminated display.  Registered on the first context, so it runs first
    (``atexit`` is last in, first out).
    """
    global _teardown_registered
    if not _teardown_registered:
        atexit.register(lambda: [p.free_rendering_contexts() for p in list(_LIVE_CONTEXTS)])
        _teardown_registered = True


#: observation -> (unit, its elements): the task specs' names carry both (``"joints"``: the task's JOINTS)
OBSERVATIONS = {"joint_angles": ("rad", "joints"), "joint_velocities": ("rad/s", "joints"),
                "com_position": ("m", ("x", "z")), "com_velocity": ("m/s", ("x", "z")),
                "active_state": ("1", MUSCLES), "ce_length": ("m", MUSCLES), "se_force": ("N", MUSCLES),
                "grf": ("N", ("Fx", "Fy"))}


class Environment(control.Environment):
    """dm_control's environment, with leglab's two rules: a closed environment says so (it stepped on silently), and
    it is neither copied nor pickled (its run drives MuJoCo callbacks that belong to this process and this model;
    a copy lost them and failed with an AttributeError on its next step)."""

    _closed = False

    def close(self):
        super().close()
        self._closed = True

    def _check_open(self, what: str) -> None:
        if self._closed:
            raise RuntimeError(f"{what}: this leglab environment is closed (close() was called); make a new one with "
                               "leglab.tasks.load(domain, task)")

    def reset(self):
        self._check_open("reset()")
        return super().reset()

    def step(self, action):
        self._check_open("step()")
        return super().step(action)

    def _refuse_copy(self, *args):
        raise TypeError("a leglab task environment cannot be copied or pickled: its run drives MuJoCo callbacks of "
                        "this process and model; make another with leglab.tasks.load(domain, task, task_kwargs)")

    __deepcopy__ = __copy__ = __reduce_ex__ = __reduce__ = _refuse_copy


class MuscleTask(base.Task):
    """Task with six muscle stimulations in [0, 1] as actions; reward only at take-off (the objective)."""

    JOINTS: tuple = ()

    def before_step(self, action, physics):
        action = np.asarray(action, dtype=float)
        if action.shape != (len(MUSCLES),):
            raise ValueError(f"action has shape {action.shape}; expected ({len(MUSCLES)},) stimulations")
        if not np.all(np.isfinite(action)):
            raise ValueError(f"action {action.tolist()} contains NaN or infinity")
        # documented behaviour: stimulations outside [0, 1] are clipped to the action spec's bounds
        ctrl = np.zeros(physics.model.nu)
        ctrl[physics.muscle_ids] = np.clip(action, 0.0, 1.0)
        physics.set_control(ctrl)

    def action_spec(self, physics):
        """Six stimulations in [0, 1] (the muscles only; a model's other actuators are not actions)."""
        from dm_env import specs
        return specs.BoundedArray((len(MUSCLES),), float, np.zeros(len(MUSCLES)), np.ones(len(MUSCLES)),
                                  name=",".join(MUSCLES))

    def observation_spec(self, physics):
        """Each observation with its elements and unit in the spec's name (e.g. ``"active_state [1]: SOL,GAS,..."``);
        bounded where the physics bounds it: the active states in [0, 1].  Joint angles are not bounded in the spec:
        MuJoCo's joint ranges are soft limits that an angle passes slightly."""
        from dm_env import specs
        out = collections.OrderedDict()
        for key, value in self.get_observation(physics).items():
            unit, elements = OBSERVATIONS[key]
            names = self.JOINTS if elements == "joints" else elements
            name = f"{key} [{unit}]: {','.join(names)}"
            value = np.asarray(value, float)
            if key == "active_state":
                out[key] = specs.BoundedArray(value.shape, float, np.zeros(value.shape), np.ones(value.shape), name=name)
            else:   # joint angles too: MuJoCo's joint limits are soft (an angle passes its range slightly)
                out[key] = specs.Array(value.shape, float, name=name)
        return out

    def get_observation(self, physics):
        obs = collections.OrderedDict()
        obs["joint_angles"] = physics.joint_angles(self.JOINTS)
        obs["joint_velocities"] = physics.joint_velocities(self.JOINTS)
        obs["com_position"] = physics.com()
        obs["com_velocity"] = physics.com_velocity()
        mtc = physics.mtc_state()
        obs["active_state"] = mtc[engine.MTC_Q].copy()
        obs["ce_length"] = mtc[engine.MTC_LCE].copy()
        obs["se_force"] = mtc[engine.MTC_FSE].copy()
        obs["grf"] = physics.grf()
        return obs

    def get_termination(self, physics):
        return 0.0 if physics.takeoff is not None else None

    def objective(self, physics) -> float:  # pragma: no cover - tasks override
        raise NotImplementedError

    def get_reward(self, physics):
        """The objective once, at the control step in which take-off happens (0 before and after)."""
        if physics.takeoff is None or getattr(self, "_rewarded", False):
            return 0.0
        self._rewarded = True
        value = self.objective(physics)
        return 0.0 if value is None else float(value)

    #: the model's JumpRun class (set by each task); each task instance sets its jumper and onsets
    RUN: type = None
    _jumper = None
    _onsets = None

    def initialize_episode(self, physics):
        """The run's start state on this physics' model and data (one run per physics, reset each episode)."""
        self._rewarded = False
        with physics.reset_context():
            run = physics.run
            if run is None or run.jumper != self._jumper or run.onset_map != self._onsets:
                run = self.RUN(self._jumper, self._onsets, model=physics.model.ptr, data=physics.data.ptr)
            else:
                run.reset()
        physics.attach(run)
        super().initialize_episode(physics)
