"""Domain ``squatjump``: the Van Soest & Bobbert squat jump from the static squat to take-off.

Model: ``squatjump.xml`` beside this file (the task scene, which includes ``models/squatjump/squatjump.xml``),
compiled by :func:`leglab.jumpers.squatjump.build_model`.
Task ``max_height``: reward = apex height y + v_y^2 / (2 g) of the COM (VSB §8) at the step in which
take-off happens, 0 before.  The start is the Casius reference static state (VSB §9).
"""
from __future__ import annotations

import numpy as np
from dm_control.rl import control
from dm_control.utils import containers

from leglab.jumpers import squatjump as sj
from leglab.physics import params
from leglab.physics.ballistics import apex_height
from leglab.tasks.base import LeglabPhysics, MuscleTask, task_spec

_CONTROL_TIMESTEP = 0.001  # s (2 physics steps of 0.5 ms)
_DEFAULT_TIME_LIMIT = 0.6

SUITE = containers.TaggedTasks()


class Physics(LeglabPhysics):
    def grf(self):
        d = self.data.ptr
        return np.array([d.qfrc_constraint[self.model.ptr.jnt_dofadr[self.model.name2id(n, "joint")]]
                         for n in ("toe_x", "toe_z")])

    def _on_takeoff(self):
        self.data.ptr.eq_active[self.model.name2id("toe_fixed_x", "equality")] = 0

    def apex_height(self) -> float:
        """Apex height (m) of a ballistic COM from now on (VSB §8)."""
        com, vel = self.com(), self.com_velocity()
        return float(apex_height(com[1], vel[1], params.GRAVITY))


class MaxHeight(MuscleTask):
    JOINTS = sj.RECORD_JOINTS

    def __init__(self, reference="casius2013", random=None):
        self._setup = sj.SquatJumpSetup.make(**sj.reference_inputs(reference))
        super().__init__(random=random)

    def initialize_episode(self, physics):
        with physics.reset_context():  # the run's static start, on this physics' model and data
            sj.SquatJumpRun(self._setup, model=physics.model.ptr, data=physics.data.ptr)
        super().initialize_episode(physics)

    def objective(self, physics):
        return physics.apex_height()


@SUITE.add("benchmarking")
def max_height(time_limit=_DEFAULT_TIME_LIMIT, random=None, environment_kwargs=None, reference="casius2013"):
    setup = sj.reference_inputs(reference)
    physics = Physics.from_mujoco_model(sj.build_model(setup["variant"], setup["segments"], spec=task_spec("squatjump")))
    return control.Environment(physics, MaxHeight(reference, random=random), time_limit=time_limit,
                               control_timestep=_CONTROL_TIMESTEP, **(environment_kwargs or {}))
