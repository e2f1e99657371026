"""leglab's tasks on MuJoCo Warp worlds: Gymnasium vector environments, N episodes stepped in one call.

``LongJumpVectorEnv(num_envs)`` is ``leglab/LongJump-v0`` (:mod:`leglab.tasks.gym`) N times, ``SquatJumpVectorEnv``
``leglab/SquatJump-v0``: the same action space (six STIM in [0, 1], clipped), the same observation Dict (joint angles
and velocities, COM position and velocity, active state, l_CE, F_SE, GRF), the same reward (the jump distance, ch. IV
Eq. A10 from the ball, or the apex height, VSB §8, at the step in which take-off happens, 0 before), termination at
take-off and truncation at the time limit.  Episodes reset on the step after they end (Gymnasium's ``NEXT_STEP``
autoreset: that step returns the new episode's first observation, reward 0).

Each control step is one captured Warp graph: per physics step MuJoCo Warp's forward pass, the take-off rule
(:mod:`leglab.physics.takeoff`, in a kernel; the squat jumper's toe is released there, ``SquatJumpRun.on_takeoff``),
the RK4 stages with leglab's callbacks; then a forward pass for the observations, as the single task's run settles.
Float32 (MuJoCo Warp); the take-off crossing and the reward are evaluated on the CPU in float64 from each world's last
two states by the single task's run (``takeoff_sample``, :func:`leglab.physics.takeoff.crossing`).  Needs the
``warp`` extra; tested against the single tasks on Warp's CPU device (tests/test_warp.py).
"""
from __future__ import annotations

import mujoco
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from leglab.jumpers.longjump.batch import ROLLOUT_STATE
from leglab.jumpers.longjump.warp_batch import DIVERGED_CODE, TOOK_OFF_CODE, _device, _require, capture, state_pair
from leglab.physics.params import MUSCLES
from leglab.sim import engine
from leglab.util.errors import SimulationDiverged
from leglab.util.validate import number


class _WarpVectorEnv(VectorEnv):
    """The shared machinery; a domain sets :attr:`DOMAIN`, :attr:`TASK`, :meth:`_make_run` and :meth:`_objective`."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}
    DOMAIN = TASK = ""

    def __init__(self, num_envs: int, device: str | None = None, **task_kwargs):
        from shimmy.utils.dm_env import dm_spec2gym_space

        from leglab import tasks
        _require()
        self.num_envs = int(number("num_envs", num_envs, 1, 1 << 24, integer=True))
        self.device = None if device is None else _device(device)
        kwargs = {k: v for k, v in task_kwargs.items() if v is not None}
        self._single = env = tasks.load(self.DOMAIN, self.TASK, task_kwargs=kwargs)   # its specs, start and rules
        self.single_action_space = dm_spec2gym_space(env.action_spec())
        self.single_observation_space = dm_spec2gym_space(env.observation_spec())
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self._keys = list(self.single_observation_space.spaces)
        task, physics = env.task, env.physics
        self._n_sub = int(round(env.control_timestep() / physics.timestep()))
        self._step_limit = env._step_limit   # dm_control's own: time_limit / control_timestep
        run = self._run = task.RUN(task._jumper, task._onsets)   # the plain scene: the task's adds display only
        if run.model.opt.timestep != physics.timestep():
            raise ValueError(f"the task's physics step {physics.timestep()} s is not its run's "
                             f"{run.model.opt.timestep} s")
        run.reset()
        m = run.model
        self._muscles = np.array([m.actuator(n).id for n in MUSCLES])
        self._joints_q = np.array([m.jnt_qposadr[m.joint(n).id] for n in task.JOINTS])
        self._joints_v = np.array([m.jnt_dofadr[m.joint(n).id] for n in task.JOINTS])
        self._toe = self._toe_constraint(m)
        self._state0 = (run.data.qpos.copy(), run.data.qvel.copy(), run.data.act.copy())
        self._start = mujoco.MjData(m)   # the start state's equality activations (the toe held), for the crossing
        self._start.eq_active[:] = run.data.eq_active
        self._k_min = next(k for k in range(1 << 20) if k * m.opt.timestep > run.MIN_CONTACT)
        self._build()
        self._ended = np.ones(self.num_envs, bool)
        self._steps = np.zeros(self.num_envs, int)
        self._rewarded = np.zeros(self.num_envs, bool)
        self._graph = None

    def _toe_constraint(self, m) -> tuple:
        """((dof x, dof z), equality) of a toe whose constraint force is the GRF; (-1, -1), -1 where there is none."""
        return (-1, -1), -1

    def _objective(self, takeoff: tuple) -> float | None:  # pragma: no cover - domains override
        raise NotImplementedError

    # -- device arrays ------------------------------------------------------------------------------------
    def _build(self) -> None:
        import mujoco_warp as mjw
        import warp as wp

        from leglab.sim import warp_callbacks
        m, n = self._run.model, self.num_envs
        with wp.ScopedDevice(self.device):
            self._mw = mjw.put_model(m)
            self._cb = warp_callbacks.install(m, self._mw)
            self._dw = mjw.put_data(m, self._run.data, nworld=n, njmax=2 * m.njnt + 2 * m.neq)
            size = m.nq + m.nv + m.na
            self._w = dict(sample=wp.zeros(n, dtype=int), status=wp.zeros(n, dtype=wp.int32),
                           step=wp.full(n, -1, dtype=wp.int32), hist=wp.zeros((n, 2, size), dtype=float),
                           grf_rec=wp.zeros((1, 1, 2), dtype=float), mask=wp.zeros(n, dtype=wp.int32),
                           mtc=wp.zeros((n, 3, len(self._muscles)), dtype=float), grf=wp.zeros((n, 2), dtype=float),
                           muscles=wp.array(self._muscles.astype(np.int32), dtype=int),
                           q0=wp.array(self._state0[0].astype(np.float32), dtype=float),
                           v0=wp.array(self._state0[1].astype(np.float32), dtype=float),
                           a0=wp.array(self._state0[2].astype(np.float32), dtype=float),
                           toe=wp.vec2i(*self._toe[0]))

    def _launch_reset(self) -> None:
        import warp as wp

        from leglab.sim import warp_callbacks as wcb
        d, w = self._dw, self._w
        wp.launch(wcb.reset_kernel, dim=self.num_envs,
                  inputs=[w["mask"], w["q0"], w["v0"], w["a0"]],
                  outputs=[d.qpos, d.qvel, d.act, d.qacc_warmstart, d.time, w["sample"], w["status"], w["step"],
                           w["hist"], self._toe[1], d.eq_active])

    def _observe_device(self) -> None:
        import mujoco_warp as mjw
        import warp as wp

        from leglab.sim import warp_callbacks as wcb
        d, w = self._dw, self._w
        mjw.forward(self._mw, d)
        mjw.subtree_vel(self._mw, d)
        wp.launch(wcb.observe_kernel, dim=(self.num_envs, len(self._muscles)),
                  inputs=[self._cb.numeric, self._cb.user, d.qpos, d.qvel, d.act, d.actuator_length, w["muscles"],
                          d.qfrc_constraint, w["toe"]], outputs=[w["mtc"], w["grf"]])

    def _control_step(self) -> None:
        """One control step: per physics step the forward pass, the take-off rule at the current sample, the RK4
        stages (``mujoco_warp.step`` is forward + RK4); then the observations' forward pass (what the single task's
        run does between two actions)."""
        import mujoco_warp as mjw
        import warp as wp

        from leglab.sim import warp_callbacks as wcb
        d, w, cb = self._dw, self._w, self._cb
        for _ in range(self._n_sub):
            mjw.forward(self._mw, d)
            wp.launch(wcb.track_kernel, dim=self.num_envs,
                      inputs=[cb.numeric, cb.user, d.qpos, d.qvel, d.act, d.qfrc_constraint, w["sample"], self._k_min,
                              1 << 30, 0, w["toe"], self._toe[1]],
                      outputs=[w["status"], w["step"], w["hist"], w["grf_rec"], d.eq_active])
            mjw.rungekutta4(self._mw, d)
            wp.launch(wcb.next_sample_kernel, dim=self.num_envs, inputs=[w["sample"]])
        self._observe_device()

    def _observations(self) -> dict:
        d = self._dw
        qpos, qvel = d.qpos.numpy().astype(float), d.qvel.numpy().astype(float)
        com = d.subtree_com.numpy()[:, 1].astype(float)
        vel = d.subtree_linvel.numpy()[:, 1].astype(float)
        mtc = self._w["mtc"].numpy().astype(float)
        obs = {"joint_angles": qpos[:, self._joints_q], "joint_velocities": qvel[:, self._joints_v],
               "com_position": com[:, [0, 2]], "com_velocity": vel[:, [0, 2]], "active_state": mtc[:, 0],
               "ce_length": mtc[:, 1], "se_force": mtc[:, 2], "grf": self._w["grf"].numpy().astype(float)}
        return {k: obs[k] for k in self._keys}

    # -- the Gymnasium interface ----------------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        """Every world back to the start state; (observations, {})."""
        import warp as wp
        super().reset(seed=seed)
        with wp.ScopedDevice(self.device):
            self._w["mask"].fill_(1)
            self._launch_reset()
            self._observe_device()
            obs = self._observations()
        self._ended[:] = False
        self._steps[:] = 0
        self._rewarded[:] = False
        return obs, {}

    def step(self, actions):
        """One control step of every world: (observations, rewards, terminated, truncated, {})."""
        import warp as wp
        actions = np.asarray(actions, dtype=float)
        if actions.shape != (self.num_envs, len(self._muscles)):
            raise ValueError(f"actions has shape {actions.shape}; expected ({self.num_envs}, {len(self._muscles)}) "
                             "stimulations")
        if not np.all(np.isfinite(actions)):
            raise ValueError("actions contain NaN or infinity")
        ctrl = np.zeros((self.num_envs, self._run.model.nu), dtype=np.float32)
        ctrl[:, self._muscles] = np.clip(actions, 0.0, 1.0)   # as the single task: clipped to the action bounds
        restart = self._ended.copy()
        with wp.ScopedDevice(self.device):
            if restart.any():   # also before the step: an ended world does not step on from its last state
                self._w["mask"].assign(restart.astype(np.int32))
                self._launch_reset()
            self._dw.ctrl.assign(ctrl)
            if self._graph is None:
                self._control_step()       # compiles and loads every module (a capture cannot), and steps
                self._graph = capture(self._control_step) or False   # recorded, not run; False: cannot capture
            elif self._graph is False:
                self._control_step()
            else:
                wp.capture_launch(self._graph)
            if restart.any():   # NEXT_STEP autoreset: their step is the reset (the action is ignored)
                self._launch_reset()
                self._observe_device()
            obs = self._observations()
            status, step, hist = self._w["status"].numpy(), self._w["step"].numpy(), self._w["hist"].numpy()
        return self._outcome(obs, status, step, hist, restart)

    def _outcome(self, obs, status, step, hist, restart):
        rewards = np.zeros(self.num_envs)
        terminated = np.zeros(self.num_envs, bool)
        self._steps[restart] = 0
        self._rewarded[restart] = False
        self._steps[~restart] += 1
        for w in np.flatnonzero(~restart):
            if status[w] == DIVERGED_CODE:
                raise SimulationDiverged(f"simulation diverged in world {w} before t = "
                                         f"{self._steps[w] * self._n_sub * self._run.model.opt.timestep:.6f} s: a "
                                         "non-finite state or a CE length outside (0, k) l_opt")
            if status[w] == TOOK_OFF_CODE:
                terminated[w] = True
                if not self._rewarded[w]:
                    self._rewarded[w] = True
                    value = self._objective(self._crossing(hist[w], int(step[w])))
                    rewards[w] = 0.0 if value is None else float(value)
        truncated = ~restart & (self._steps >= self._step_limit)   # dm_control: the time limit before termination
        terminated &= ~truncated
        self._ended = terminated | truncated
        return obs, rewards, terminated, truncated, {}

    def _crossing(self, kept: np.ndarray, k: int) -> tuple:
        """Take-off values from a world's last two states (samples k - 2, k - 1), in float64 on the CPU by the run
        (:meth:`~leglab.jumpers.base.JumpRun.crossing_from_states`; the toe still held there, as at the start)."""
        if k < 2:
            raise RuntimeError(f"take-off at sample {k}: fewer than two samples before it")
        run = self._run
        states = state_pair(run.model, self._start, kept, k)
        with engine.hill_callbacks("native"):   # F_Y, COM and its velocity follow from the state, not the controls
            return run.crossing_from_states(states, k, np.zeros((k + 1, run.model.nu)), ROLLOUT_STATE)

    def close_extras(self, **kwargs) -> None:
        self._single.close()


class LongJumpVectorEnv(_WarpVectorEnv):
    """``num_envs`` long-jump episodes on MuJoCo Warp worlds (see the module docstring).

    Args:
        num_envs: worlds, >= 1.
        device: Warp device (``"cpu"``, ``"cuda:0"``); None for Warp's default.
        preactivation: muscle -> N_PREACT at touch-down, as the single task's ``task_kwargs``.
        wobbling: the jumper with wobbling masses.
        control_timestep: s each action is held (a multiple of the 0.2 ms physics step).
        time_limit: s of an episode before it is truncated.
    """

    DOMAIN, TASK = "longjump", "max_distance"

    def __init__(self, num_envs: int, device: str | None = None, preactivation: dict | None = None,
                 wobbling: bool = False, control_timestep: float | None = None, time_limit: float | None = None):
        super().__init__(num_envs, device, preactivation=preactivation, wobbling=wobbling,
                         control_timestep=control_timestep, time_limit=time_limit)

    def _objective(self, takeoff):
        return self._run.distance_of(takeoff)


class SquatJumpVectorEnv(_WarpVectorEnv):
    """``num_envs`` squat-jump episodes on MuJoCo Warp worlds (see the module docstring); the toe's equality is
    held per world until its take-off.

    Args:
        num_envs: worlds, >= 1.
        device: Warp device; None for Warp's default.
        reference: the VSB reference jumper (``"casius2013"``, ``"wong2016"``), as the single task's.
        control_timestep: s each action is held (a multiple of the 0.5 ms physics step).
        time_limit: s of an episode before it is truncated.
    """

    DOMAIN, TASK = "squatjump", "max_height"

    def __init__(self, num_envs: int, device: str | None = None, reference: str = "casius2013",
                 control_timestep: float | None = None, time_limit: float | None = None):
        super().__init__(num_envs, device, reference=reference, control_timestep=control_timestep,
                         time_limit=time_limit)

    def _toe_constraint(self, m):
        return (int(self._run.dof_x), int(self._run.dof_z)), int(self._run.eq_toe)

    def _objective(self, takeoff):
        return self._run.apex_of(takeoff)


VECTOR_ENVS = {("longjump", "max_distance"): LongJumpVectorEnv, ("squatjump", "max_height"): SquatJumpVectorEnv}


def make_vector_env(num_envs: int = 1, domain: str = "longjump", task: str = "max_distance",
                    task_kwargs: dict | None = None, device: str | None = None,
                    max_episode_steps: int | None = None) -> _WarpVectorEnv:
    """The vector entry point of ``leglab/LongJump-v0`` and ``leglab/SquatJump-v0``: ``gymnasium.make_vec(id,
    num_envs=N, device="cpu", task_kwargs={...})`` (Gymnasium's default mode for these ids; ``vectorization_mode=
    "sync"`` steps N single tasks on the CPU instead).  ``max_episode_steps`` truncates as the single id's TimeLimit."""
    cls = VECTOR_ENVS.get((domain, task))
    if cls is None:
        raise ValueError(f"{domain}/{task} has no MuJoCo Warp vector environment; expected one of "
                         f"{['/'.join(k) for k in VECTOR_ENVS]}, or vectorization_mode=\"sync\"")
    try:
        _require()
    except ImportError as exc:
        raise ImportError(f"{exc}; or use vectorization_mode=\"sync\" (N single tasks on the CPU)") from None
    kwargs = dict(task_kwargs or {})
    import inspect
    allowed = set(inspect.signature(cls.__init__).parameters) - {"self", "num_envs", "device"}
    if set(kwargs) - allowed:
        raise ValueError(f"task_kwargs {sorted(set(kwargs) - allowed)} are not accepted by {domain}/{task}; allowed "
                         f"{sorted(allowed)}")
    env = cls(num_envs, device=device, **kwargs)
    if max_episode_steps is not None:
        env._step_limit = min(env._step_limit, int(number("max_episode_steps", max_episode_steps, 1, None,
                                                          integer=True)))
    return env


__all__ = ["LongJumpVectorEnv", "SquatJumpVectorEnv", "make_vector_env", "VECTOR_ENVS"]
