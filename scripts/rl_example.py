"""leglab through dm_control: a random policy and a bang-bang policy that replays the stored optimal onsets.

The bang-bang return equals ``leglab.jumpers.longjump.simulate`` for the same onsets.  Also times one episode
and one environment step of each task.  Usage: python scripts/rl_example.py
"""
import time

import numpy as np

from leglab import tasks
from leglab.jumpers import longjump, squatjump
from leglab.physics import params


def run(env, policy):
    ts = env.reset()
    ret, steps = 0.0, 0
    t0 = time.perf_counter()
    while not ts.last():
        ts = env.step(policy(env.physics.data.time))
        ret += ts.reward or 0.0
        steps += 1
    return ret, steps, time.perf_counter() - t0


def main():
    rng = np.random.default_rng(0)
    on = longjump.stored_optimum()
    pre = {m: -v for m, v in on.items() if v < 0}
    env = tasks.load("longjump", "max_distance", task_kwargs={"preactivation": pre})
    bang = lambda t: np.array([1.0 if on[m] < 0 or t >= on[m] else 0.0 for m in params.MUSCLES])
    run(env, bang)  # warm-up (numba kernels compiled or loaded from cache)
    ret, steps, wall = run(env, bang)
    ref = longjump.simulate(on).distance
    print(f"longjump/max_distance, bang-bang (stored optimum): return {ret:.5f} m, simulate() {ref:.5f} m, "
          f"difference {abs(ret - ref) * 1e3:.3f} mm; {steps} steps, {wall * 1e3:.1f} ms per episode, "
          f"{wall / steps * 1e6:.0f} us per step")
    ret, steps, wall = run(tasks.load("longjump", "max_distance"), lambda t: rng.uniform(0, 1, 6))
    print(f"longjump/max_distance, random policy: return {ret:.3f} m; {steps} steps, {wall * 1e3:.1f} ms per episode, "
          f"{wall / steps * 1e6:.0f} us per step")
    ref_in = squatjump.reference_inputs()
    sq = lambda t: np.array([1.0 if t >= ref_in["onsets"][m] else ref_in["stim0"][m] for m in params.MUSCLES])
    ret, steps, wall = run(tasks.load("squatjump", "max_height"), sq)
    print(f"squatjump/max_height, bang-bang (Casius onsets at 1 ms control): return {ret:.4f} m, "
          f"simulate() {squatjump.simulate(**ref_in, stop_at_takeoff=True).apex_height:.4f} m; {steps} steps, "
          f"{wall * 1e3:.1f} ms per episode, {wall / steps * 1e6:.0f} us per step")
    ret, steps, wall = run(tasks.load("squatjump", "max_height"), lambda t: rng.uniform(0, 1, 6))
    print(f"squatjump/max_height, random policy: return {ret:.3f} m; {steps} steps, {wall * 1e3:.1f} ms per episode")


if __name__ == "__main__":
    main()
