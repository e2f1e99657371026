"""The long-jump task on MuJoCo Warp worlds: a Gymnasium vector environment, N episodes stepped in one call.

``LongJumpVectorEnv(num_envs)`` is ``leglab/LongJump-v0`` (:mod:`leglab.tasks.gym`) N times: the same action space
(six STIM in [0, 1], clipped), the same observation Dict (joint angles and velocities, COM position and velocity,
active state, l_CE, F_SE, GRF), the same reward (the jump distance, ch. IV Eq. A10 from the ball, at the step in which
take-off happens, 0 before), termination at take-off and truncation at the time limit.  Episodes reset on the step
after they end (Gymnasium's ``NEXT_STEP`` autoreset: that step returns the new episode's first observation, reward 0).

Each control step is one captured Warp graph: per physics step the take-off rule (:mod:`leglab.physics.takeoff`, in
a kernel), MuJoCo Warp's step with leglab's callbacks, then a forward pass for the observations, as the single task's
run settles.  Float32 (MuJoCo Warp); the take-off crossing and the distance are evaluated on the CPU in float64 from
each world's last two states, as :class:`~leglab.jumpers.longjump.warp_batch.WarpBatch` does.  Needs the ``warp``
extra; tested against the single task on Warp's CPU device (tests/test_warp.py).
"""
from __future__ import annotations

import gymnasium
import mujoco
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from leglab.jumpers.longjump.batch import ROLLOUT_STATE
from leglab.jumpers.longjump.warp_batch import DIVERGED_CODE, TOOK_OFF_CODE, WarpBatch, _device
from leglab.physics.params import MUSCLES
from leglab.physics.takeoff import MIN_CONTACT
from leglab.sim.engine import hill_callbacks
from leglab.util.errors import SimulationDiverged
from leglab.util.validate import number


class LongJumpVectorEnv(VectorEnv):
    """``num_envs`` long-jump episodes on MuJoCo Warp worlds (see the module docstring).

    Args:
        num_envs: worlds, >= 1.
        device: Warp device (``"cpu"``, ``"cuda:0"``); None for Warp's default.
        preactivation: muscle -> N_PREACT at touch-down, as the single task's ``task_kwargs``.
        wobbling: the jumper with wobbling masses.
        control_timestep: s each action is held (a multiple of the 0.2 ms physics step).
        time_limit: s of an episode before it is truncated.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int, device: str | None = None, preactivation: dict | None = None,
                 wobbling: bool = False, control_timestep: float | None = None, time_limit: float | None = None):
        from shimmy.utils.dm_env import dm_spec2gym_space

        from leglab import tasks
        from leglab.tasks import longjump as domain
        self.num_envs = int(number("num_envs", num_envs, 1, 1 << 24, integer=True))
        self.device = None if device is None else _device(device)
        kwargs = dict(preactivation=preactivation, wobbling=wobbling)
        if control_timestep is not None:
            kwargs["control_timestep"] = control_timestep
        if time_limit is not None:
            kwargs["time_limit"] = time_limit
        self._single = tasks.load("longjump", "max_distance", task_kwargs=kwargs)   # its specs, episode and rules
        env = self._single
        self.single_action_space = dm_spec2gym_space(env.action_spec())
        self.single_observation_space = dm_spec2gym_space(env.observation_spec())
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self._keys = list(self.single_observation_space.spaces)
        task, physics = env.task, env.physics
        self._n_sub = int(round(env.control_timestep() / physics.timestep()))
        self._step_limit = env._step_limit   # dm_control's own: time_limit / control_timestep
        self._batch = WarpBatch(task._jumper, device=self.device)
        run = self._run = self._batch.run()   # the plain scene (the task's adds display only): Warp's model
        run.set_onsets(task._onsets)          # the task's touch-down state: its preactivation
        run.reset()
        m = run.model
        self._muscles = np.array([m.actuator(n).id for n in MUSCLES])
        self._joints_q = np.array([m.jnt_qposadr[m.joint(n).id] for n in domain.lj.JOINTS])
        self._joints_v = np.array([m.jnt_dofadr[m.joint(n).id] for n in domain.lj.JOINTS])
        self._state0 = (run.data.qpos.copy(), run.data.qvel.copy(), run.data.act.copy())
        self._k_min = next(k for k in range(1 << 20) if k * m.opt.timestep > MIN_CONTACT)
        self._build()
        self._ended = np.ones(self.num_envs, bool)
        self._steps = np.zeros(self.num_envs, int)
        self._rewarded = np.zeros(self.num_envs, bool)
        self._graph = None

    # -- device arrays ------------------------------------------------------------------------------------
    def _build(self) -> None:
        import mujoco_warp as mjw
        import warp as wp
        m, n = self._run.model, self.num_envs
        with wp.ScopedDevice(self.device):
            self._mw, self._cb = self._batch._warp_model()
            self._dw = mjw.put_data(m, self._run.data, nworld=n, njmax=2 * m.njnt)
            size = m.nq + m.nv + m.na
            self._w = dict(sample=wp.zeros(n, dtype=int), status=wp.zeros(n, dtype=wp.int32),
                           step=wp.full(n, -1, dtype=wp.int32), hist=wp.zeros((n, 2, size), dtype=float),
                           grf_rec=wp.zeros((1, 1, 2), dtype=float), mask=wp.zeros(n, dtype=wp.int32),
                           mtc=wp.zeros((n, 3, len(self._muscles)), dtype=float), grf=wp.zeros((n, 2), dtype=float),
                           muscles=wp.array(self._muscles.astype(np.int32), dtype=int),
                           q0=wp.array(self._state0[0].astype(np.float32), dtype=float),
                           v0=wp.array(self._state0[1].astype(np.float32), dtype=float),
                           a0=wp.array(self._state0[2].astype(np.float32), dtype=float))

    def _launch_reset(self) -> None:
        import warp as wp

        from leglab.sim import warp_callbacks as wcb
        d, w = self._dw, self._w
        wp.launch(wcb.reset_kernel, dim=self.num_envs,
                  inputs=[w["mask"], w["q0"], w["v0"], w["a0"]],
                  outputs=[d.qpos, d.qvel, d.act, d.qacc_warmstart, d.time, w["sample"], w["status"], w["step"],
                           w["hist"]])

    def _observe_device(self) -> None:
        import mujoco_warp as mjw
        import warp as wp

        from leglab.sim import warp_callbacks as wcb
        d, w = self._dw, self._w
        mjw.forward(self._mw, d)
        mjw.subtree_vel(self._mw, d)
        wp.launch(wcb.observe_kernel, dim=(self.num_envs, len(self._muscles)),
                  inputs=[self._cb.numeric, self._cb.user, d.qpos, d.qvel, d.act, d.actuator_length, w["muscles"]],
                  outputs=[w["mtc"], w["grf"]])

    def _control_step(self) -> None:
        """One control step: per physics step the take-off rule at the current sample, then the step; then the
        observations' forward pass (what the single task's run does between two actions)."""
        import mujoco_warp as mjw
        import warp as wp

        from leglab.sim import warp_callbacks as wcb
        d, w, cb = self._dw, self._w, self._cb
        for _ in range(self._n_sub):
            wp.launch(wcb.track_kernel, dim=self.num_envs,
                      inputs=[cb.numeric, cb.user, d.qpos, d.qvel, d.act, w["sample"], self._k_min, 1 << 30, 0],
                      outputs=[w["status"], w["step"], w["hist"], w["grf_rec"]])
            mjw.step(self._mw, d)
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
        """Every world back to the touch-down state; (observations, {})."""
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
                with wp.ScopedCapture() as cap:
                    self._control_step()   # recorded, not run
                self._graph = cap.graph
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
                    d = self._run.distance_of(self._crossing(hist[w], int(step[w])))
                    rewards[w] = 0.0 if d is None else float(d)
        truncated = ~restart & (self._steps >= self._step_limit)   # dm_control: the time limit before termination
        terminated &= ~truncated
        self._ended = terminated | truncated
        return obs, rewards, terminated, truncated, {}

    def _crossing(self, pair: np.ndarray, k: int) -> tuple:
        """Take-off values from a world's last two states (samples k - 2, k - 1), in float64 on the CPU."""
        m = self._run.model
        nq, nv = m.nq, m.nv
        d = mujoco.MjData(m)
        states = np.empty((2, mujoco.mj_stateSize(m, ROLLOUT_STATE)))
        for r in range(2):
            d.time = (k - 2 + r) * m.opt.timestep
            d.qpos[:], d.qvel[:], d.act[:] = pair[r, :nq], pair[r, nq:nq + nv], pair[r, nq + nv:]
            mujoco.mj_getState(m, d, states[r], ROLLOUT_STATE)
        with hill_callbacks("native"):   # F_Y, COM and its velocity depend on the state only, not on the controls
            return self._run.crossing_from_states(states, k, np.zeros((k + 1, m.nu)), ROLLOUT_STATE)

    def close_extras(self, **kwargs) -> None:
        self._single.close()


def make_vector_env(num_envs: int = 1, domain: str = "longjump", task: str = "max_distance",
                    task_kwargs: dict | None = None, device: str | None = None,
                    max_episode_steps: int | None = None) -> LongJumpVectorEnv:
    """The vector entry point of ``leglab/LongJump-v0``: ``gymnasium.make_vec("leglab/LongJump-v0", num_envs=N,
    device="cpu", task_kwargs={"preactivation": ...})`` (Gymnasium's default mode for the id; ``vectorization_mode=
    "sync"`` steps N single tasks on the CPU instead).  ``max_episode_steps`` truncates as the single id's TimeLimit."""
    from leglab.jumpers.longjump import warp_batch
    if (domain, task) != ("longjump", "max_distance"):
        raise ValueError(f"{domain}/{task} has no MuJoCo Warp vector environment (the long jump's max_distance has); "
                         "use vectorization_mode=\"sync\"")
    if not warp_batch.available():
        raise ImportError(f"the vector environment runs on MuJoCo Warp: {warp_batch.INSTALL}; or use "
                          "vectorization_mode=\"sync\" (N single tasks on the CPU)")
    kwargs = dict(task_kwargs or {})
    allowed = {"preactivation", "wobbling", "control_timestep", "time_limit"}
    if set(kwargs) - allowed:
        raise ValueError(f"task_kwargs {sorted(set(kwargs) - allowed)} are not accepted; allowed {sorted(allowed)}")
    env = LongJumpVectorEnv(num_envs, device=device, **kwargs)
    if max_episode_steps is not None:
        env._step_limit = min(env._step_limit, int(number("max_episode_steps", max_episode_steps, 1, None,
                                                          integer=True)))
    return env


__all__ = ["LongJumpVectorEnv", "make_vector_env", "gymnasium"]
