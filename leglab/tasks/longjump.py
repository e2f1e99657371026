"""Domain ``longjump``: the thesis ch. V take-off, from touch-down to take-off.

Model: ``longjump.xml`` beside this file (the task scene, which includes ``models/longjump/longjump.xml``),
compiled by :func:`leglab.jumpers.longjump.build_model` (no second copy of the model).
Task ``max_distance``: reward = jump distance (ch. IV Eq. A10, from the ball at take-off) at the step in
which take-off happens, 0 before, so the return is the distance: the number ``leglab jump`` prints for the same
controls (the physics steps a :class:`~leglab.jumpers.longjump.LongJumpRun`).  A take-off without a forward jump
scores 0.  Episodes end at take-off or after
``_DEFAULT_TIME_LIMIT``.
"""
from __future__ import annotations

import numpy as np
from dm_control.utils import containers

from leglab.jumpers import longjump as lj
from leglab.tasks.base import MUSCLES, Environment, LeglabPhysics, MuscleTask, task_spec
from leglab.util.validate import keys, number

_CONTROL_TIMESTEP = 0.001  # s (5 physics steps of 0.2 ms)
_DEFAULT_TIME_LIMIT = 0.4   # s; contact lasts about 0.12 s

SUITE = containers.TaggedTasks()


class Physics(LeglabPhysics):
    def grf(self):
        return lj.grf(self.model.ptr, self.data.ptr)

    def base_position(self):
        return np.array([self.named.data.qpos["ball_x"][0], self.named.data.qpos["ball_z"][0]])

    def distance(self) -> float | None:
        """The run's jump distance (m, Eq. A10 from the ball at take-off; :meth:`LongJumpRun.distance_of`), the
        number ``leglab jump`` prints; None before take-off or without a forward jump."""
        return self.run.distance_of(self.takeoff)


def get_model(jumper: lj.LongJumper):
    return lj.build_model(jumper, spec=task_spec("longjump"), display=True)


class MaxDistance(MuscleTask):
    """Maximise the jump distance.  ``preactivation``: muscle -> N_PREACT (F_TD / F_MAX) at touch-down; ``jumper``
    the long jumper the physics was built from."""

    JOINTS = lj.JOINTS

    RUN = lj.LongJumpRun

    def __init__(self, preactivation=None, jumper: lj.LongJumper | None = None, random=None):
        pre = keys("preactivation", preactivation or {}, MUSCLES, required=False, what="level", key="muscle")
        for m, level in pre.items():   # N_PREACT in [0, 1]: a negative level became a switch time without a word
            number(f"preactivation[{m!r}] (N_PREACT = F_TD / F_MAX)", level, 0.0, 1.0)
        # the run's onsets set only the touch-down state: preactivated muscles, the others not (an onset >= 0 gives
        # the same state at any time); the actions give STIM from then on
        self._onsets = lj.check_longjump_onsets({m: -float(pre[m]) if pre.get(m) else 1.0 for m in MUSCLES})
        self._jumper = lj.LongJumper() if jumper is None else jumper
        super().__init__(random=random)

    def objective(self, physics):
        return physics.distance()


@SUITE.add("benchmarking")
def max_distance(time_limit=_DEFAULT_TIME_LIMIT, random=None, environment_kwargs=None, preactivation=None,
                 wobbling=False, control_timestep=_CONTROL_TIMESTEP):
    """``control_timestep`` (s): how long each action is held, a multiple of the physics step (0.2 ms)."""
    jumper = lj.LongJumper(wobbling=wobbling)
    physics = Physics.from_mujoco_model(get_model(jumper))
    task = MaxDistance(preactivation=preactivation, jumper=jumper, random=random)
    return Environment(physics, task, time_limit=time_limit, control_timestep=control_timestep,
                               **(environment_kwargs or {}))
