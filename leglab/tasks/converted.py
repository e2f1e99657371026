"""dm_control Physics for a converted MuJoCo model (:mod:`leglab.muscles`): the model's own steps, with leglab's
callbacks installed only while it computes, and its MTCs at rest after each reset.  A task on it is a plain
``dm_control.suite.base.Task`` (see scripts/myosuite_elbow_task.py)."""
from __future__ import annotations

import mujoco
from dm_control import mujoco as dm_mujoco
from dm_control.mujoco import wrapper

from leglab.sim import engine


class CompliantPhysics(dm_mujoco.Physics):
    """Physics of a model from :func:`leglab.muscles.compliant` (its ``.model``): ``step`` and ``forward`` run inside
    :func:`leglab.sim.engine.hill_callbacks`; :meth:`rest` gives the MTCs their resting fibres."""

    @classmethod
    def from_converted(cls, conversion) -> CompliantPhysics:
        return cls.from_model(wrapper.MjModel(conversion.model))

    def step(self, nstep: int = 1) -> None:
        with engine.hill_callbacks():
            super().step(nstep)

    def forward(self) -> None:
        with engine.hill_callbacks():
            super().forward()

    def rest(self) -> None:
        """Resting fibre state of every MTC at the current posture (:func:`leglab.muscles.rest`)."""
        from leglab.muscles import rest
        rest(self.model.ptr, self.data.ptr)
        with engine.hill_callbacks():
            mujoco.mj_forward(self.model.ptr, self.data.ptr)
