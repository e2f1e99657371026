"""µs per step of the squat jumper: leglab Hill callbacks vs MuJoCo's built-in <muscle> (same skeleton).

One run, side by side, same machine, same integrator (RK4) and time step.  Not part of the test suite.
Usage: python benchmarks/bench_squatjump.py [--steps 4000] [--repeats 5]
"""
from __future__ import annotations

import argparse
import platform
import time

import mujoco
import numpy as np

from leglab.jumpers import squatjump
from leglab.physics import params
from leglab.sim import engine, mjcf


def builtin_muscle_model(timestep):
    """The same MJCF with each user actuator replaced by MuJoCo's rigid-tendon <muscle> on the same tendon."""
    spec = mujoco.MjSpec.from_file(str(mjcf.scene_path("squatjump")))
    mjcf.apply_segments(spec, params.SEGMENT_SETS[1])
    lengthrange = _tendon_length_ranges(spec.copy().compile())
    for name in params.MUSCLES:
        act = spec.actuator(name)
        f_max = params.MUSCLE_TABLE[name][0]
        act.set_to_muscle(tausmooth=0.0, force=f_max, range=[0.75, 1.05])  # MuJoCo's default operating range
        act.actdim = -1
        act.actlimited = mujoco.mjtLimited.mjLIMITED_AUTO
        act.lengthrange = lengthrange[name]
    model = spec.compile()
    model.opt.timestep = timestep
    return model


def _tendon_length_ranges(model):
    """Tendon length range over the joint ranges (corners suffice: fixed tendons are linear)."""
    import itertools
    data = mujoco.MjData(model)
    names = ("ankle", "knee", "hip")
    qadr = mjcf.joint_qpos(model, names)
    ranges = [model.jnt_range[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)] for n in names]
    lengths = []
    for corner in itertools.product(*ranges):
        data.qpos[qadr] = corner
        mujoco.mj_fwdPosition(model, data)
        lengths.append(data.actuator_length.copy())
    lengths = np.array(lengths)
    return {n: [lengths[:, i].min(), lengths[:, i].max()] for i, n in enumerate(params.MUSCLES)}


def time_steps(model, data, n, ctrl, callbacks):
    data.ctrl[:] = ctrl
    ctx = engine.hill_callbacks(callbacks) if callbacks else _null()
    with ctx:
        t0 = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(model, data)
        return (time.perf_counter() - t0) / n * 1e6


class _null:
    def __enter__(self):
        return self

    def __exit__(self, *a):
        return False


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    dt = squatjump.DEFAULT_TIMESTEP
    ref = squatjump.reference_inputs("casius2013")
    hill = squatjump.SquatJumpRun(*squatjump.reference("casius2013"))
    builtin = builtin_muscle_model(dt)
    bdata = mujoco.MjData(builtin)
    bdata.qpos[:] = hill.data.qpos

    rows = {"leglab Hill, native callbacks": [], "leglab Hill, Python callbacks": [], "MuJoCo built-in <muscle>": []}
    for _ in range(args.repeats):
        hill.reset()
        rows["leglab Hill, native callbacks"].append(time_steps(hill.model, hill.data, args.steps, 0.5, "native"))
        hill.reset()
        rows["leglab Hill, Python callbacks"].append(time_steps(hill.model, hill.data, args.steps, 0.5, "python"))
        mujoco.mj_resetData(builtin, bdata)
        bdata.qpos[:] = hill.data.qpos
        rows["MuJoCo built-in <muscle>"].append(time_steps(builtin, bdata, args.steps, 0.5, False))

    # a whole jump, as users run it (recording every step, take-off detection)
    walls = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        r = squatjump.simulate(**ref, stop_at_takeoff=True)
        walls.append(time.perf_counter() - t0)

    print(f"machine: {platform.processor() or platform.machine()}, {platform.python_implementation()} "
          f"{platform.python_version()}, mujoco {mujoco.__version__}")
    print(f"integrator RK4, dt = {dt * 1e3:.2f} ms, {args.steps} steps x {args.repeats} repeats (median)")
    med = {k: float(np.median(v)) for k, v in rows.items()}
    base = med["MuJoCo built-in <muscle>"]
    for k, v in med.items():
        print(f"  {k:48s} {v:8.2f} us/step   ({v / base:5.2f} x built-in)   RTF {dt * 1e6 / v:7.1f}")
    w = float(np.median(walls))
    print(f"  full squat jump to take-off ({r.takeoff_time:.3f} s simulated): {w * 1e3:.1f} ms wall, "
          f"real-time factor {r.takeoff_time / w:.1f}")


if __name__ == "__main__":
    main()
