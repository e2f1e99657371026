"""Example: a dm_control task on MyoSuite's elbow with leglab's compliant-tendon muscles (issue 34).

The task: hold the elbow at a target flexion; the action is the six muscles' excitations in [0, 1]; the reward is
1 - |angle error| / 90 deg.  The environment is a plain dm_control ``control.Environment`` over
:class:`leglab.tasks.converted.CompliantPhysics`, so any dm_control or Gymnasium (shimmy) agent can use it.
Needs MyoSuite's models: pip install --no-deps --require-hashes -r requirements-models.lock
Usage: python scripts/myosuite_elbow_task.py   (a fixed flexor/extensor policy for 200 control steps)
"""
import numpy as np
from dm_control.rl import control
from dm_control.suite import base

from leglab import muscles
from leglab.muscles import myosuite
from leglab.tasks.converted import CompliantPhysics

TARGET = np.radians(80.0)
FLEXORS = ("BIClong", "BICshort", "BRA")


class HoldElbow(base.Task):
    """Hold the elbow at :data:`TARGET`."""

    def initialize_episode(self, physics):
        physics.data.qpos[:] = 0.0
        physics.data.qvel[:] = 0.0
        physics.rest()

    def get_observation(self, physics):
        return {"angle": physics.data.qpos.copy(), "velocity": physics.data.qvel.copy(),
                "muscle_force": physics.data.actuator_force.copy()}

    def get_reward(self, physics):
        return float(max(0.0, 1.0 - abs(physics.data.qpos[0] - TARGET) / np.radians(90.0)))


def make_env(time_limit=2.0, n_sub_steps=5):
    physics = CompliantPhysics.from_converted(muscles.compliant(myosuite.path()))
    return control.Environment(physics, HoldElbow(), time_limit=time_limit, n_sub_steps=n_sub_steps)


def main():
    env = make_env()
    step = env.reset()
    names = [env.physics.model.id2name(i, "actuator") for i in range(env.physics.model.nu)]
    total = 0.0
    while not step.last():
        error = TARGET - float(step.observation["angle"][0])   # a proportional co-contraction policy
        action = np.array([np.clip(0.2 + (2.0 if n in FLEXORS else -2.0) * error, 0.0, 1.0) for n in names])
        step = env.step(action)
        total += step.reward
    print(f"elbow at {np.degrees(env.physics.data.qpos[0]):.1f} deg (target {np.degrees(TARGET):.0f}); "
          f"return {total:.1f} over {env._step_count} steps")


if __name__ == "__main__":
    main()
