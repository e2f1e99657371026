"""Domain ``squatjump``: the Van Soest & Bobbert squat jump from the static squat to take-off.

Model: ``squatjump.xml`` beside this file (the task scene, which includes ``models/squatjump/squatjump.xml``),
compiled by :func:`leglab.jumpers.squatjump.build_model`.
Task ``max_height``: reward = apex height y + v_y^2 / (2 g) of the COM (VSB §8) at take-off, at the step in which
take-off happens, 0 before (the physics steps a
:class:`~leglab.jumpers.squatjump.SquatJumpRun`: the run's take-off).  The start is the Casius reference static state
(VSB §9).
"""
from __future__ import annotations

import numpy as np
from dm_control.utils import containers

from leglab.jumpers import squatjump as sj
from leglab.tasks.base import Environment, LeglabPhysics, MuscleTask, task_spec

_CONTROL_TIMESTEP = 0.001  # s (2 physics steps of 0.5 ms)
_DEFAULT_TIME_LIMIT = 0.6

SUITE = containers.TaggedTasks()


class Physics(LeglabPhysics):
    def grf(self):
        d = self.data.ptr
        return np.array([d.qfrc_constraint[self.model.ptr.jnt_dofadr[self.model.name2id(n, "joint")]]
                         for n in ("toe_x", "toe_z")])

    def apex_height(self) -> float | None:
        """The run's apex height (m, VSB §8) from the take-off values; None before take-off."""
        return self.run.apex_of(self.takeoff)


class MaxHeight(MuscleTask):
    JOINTS = sj.RECORD_JOINTS
    RUN = sj.SquatJumpRun

    def __init__(self, reference="casius2013", random=None):
        self._jumper, self._onsets = sj.reference(reference)
        super().__init__(random=random)

    def objective(self, physics):
        return physics.apex_height()


@SUITE.add("benchmarking")
def max_height(time_limit=_DEFAULT_TIME_LIMIT, random=None, environment_kwargs=None, reference="casius2013",
               control_timestep=_CONTROL_TIMESTEP):
    """``control_timestep`` (s): how long each action is held, a multiple of the physics step (0.5 ms)."""
    setup = sj.reference_inputs(reference)
    physics = Physics.from_mujoco_model(sj.build_model(setup["variant"], setup["segments"], spec=task_spec("squatjump"),
                                                      display=True))
    return Environment(physics, MaxHeight(reference, random=random), time_limit=time_limit,
                               control_timestep=control_timestep, **(environment_kwargs or {}))
