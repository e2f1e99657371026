"""Gymnasium ids for leglab's tasks through Farama's shimmy (``DmControlCompatibilityV0``).

Importing this module registers ``leglab/LongJump-v0`` and ``leglab/SquatJump-v0``.  Spaces (from the
dm_env specs): action Box(0, 1, (6,), float64) -- STIM of SOL, GAS, VAS, RF, GLM, HAM; observation Dict
of joint_angles, joint_velocities, com_position (2,), com_velocity (2,), active_state (6,), ce_length (6,)
in m, se_force (6,) in N, grf (2,) in N (each spec's name lists its elements and unit; active_state is bounded to
[0, 1]).  Reward: the task objective at take-off, 0.0 before.  ``step`` after
the episode ended (or before the first ``reset``) raises ``RuntimeError``.  ``render_fps`` is 1 / the control time
step (one frame per step).  The long jump's preactivation is a task option:
``gymnasium.make("leglab/LongJump-v0", task_kwargs={"preactivation": {"VAS": 0.9, ...}})`` (muscle -> N_PREACT;
leglab's stored optimum: ``{m: -o for m, o in leglab.jumpers.longjump.stored_optimum().items() if o < 0}``).
``gymnasium.make_vec("leglab/LongJump-v0", num_envs=N, device="cpu")`` gives N long jumps on MuJoCo Warp worlds,
stepped in one call (:mod:`leglab.tasks.warp_vector`, also ``leglab/SquatJump-v0``; the ``warp`` extra);
``vectorization_mode="sync"`` gives N single tasks (the default where MuJoCo Warp is not installed).
"""
from __future__ import annotations

import importlib.util

import gymnasium
from shimmy import DmControlCompatibilityV0

from leglab.tasks import load

IDS = {"leglab/LongJump-v0": ("longjump", "max_distance"), "leglab/SquatJump-v0": ("squatjump", "max_height")}


class _EpisodeGuard(gymnasium.Wrapper):
    """Stepping an ended episode raises instead of silently starting a new one; rewards are floats."""

    def __init__(self, env):
        super().__init__(env)
        self._ended = True

    def reset(self, **kwargs):
        self._ended = False
        return self.env.reset(**kwargs)

    def step(self, action):
        if self._ended:
            raise RuntimeError("step() called on an episode that has ended (terminated or truncated) or was never "
                               "reset; call reset() first")
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._ended = bool(terminated or truncated)
        return obs, float(reward), terminated, truncated, info


def make_env(domain, task, render_mode=None, render_kwargs=None, task_kwargs=None, environment_kwargs=None):
    env = load(domain, task, task_kwargs=task_kwargs, environment_kwargs=environment_kwargs)
    gym_env = DmControlCompatibilityV0(env, render_mode=render_mode, render_kwargs=render_kwargs)
    # one rendered frame per step: real time plays at 1 / control time step (shimmy reported 1.0)
    gym_env.metadata = {**gym_env.metadata, "render_fps": int(round(1.0 / env.control_timestep()))}
    return _EpisodeGuard(gym_env)


#: ids with a batched MuJoCo Warp entry point (``gymnasium.make_vec``; :mod:`leglab.tasks.warp_vector`), registered
#: where MuJoCo Warp is installed (elsewhere ``make_vec`` keeps Gymnasium's default, N single tasks)
VECTOR = {"leglab/LongJump-v0": "leglab.tasks.warp_vector:make_vector_env",
          "leglab/SquatJump-v0": "leglab.tasks.warp_vector:make_vector_env"}
_WARP = importlib.util.find_spec("mujoco_warp") is not None and importlib.util.find_spec("warp") is not None

for _id, (_domain, _task) in IDS.items():
    if _id not in gymnasium.registry:
        gymnasium.register(_id, entry_point=make_env, kwargs={"domain": _domain, "task": _task},
                           max_episode_steps=1000, vector_entry_point=VECTOR.get(_id) if _WARP else None)
