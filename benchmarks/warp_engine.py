"""The long jump on MuJoCo Warp against the CPU engines, one table, one machine (issue 33).  Not part of the tests.

Usage: python benchmarks/warp_engine.py [--worlds N ...] [--devices cpu cuda:0] [--json]

For each Warp device (default: Warp's CPU device, and every CUDA device Warp sees) and each world count: jumps/s and
world-steps/s of ``WarpBatch.rollout`` on random feasible onset sets from the stored optimum's neighbourhood (the
first call, which compiles, is timed apart), and for the CPU device the largest distance difference from CPU MuJoCo on
the same sets.  Beside it, on this machine's CPU: the planar twin on 2 threads and the threaded MuJoCo rollout.  The
CPU device is for correctness, not speed: its figures say what the capture costs there, not what a GPU does.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time

import numpy as np


def neighbourhood(jumper, n: int, seed: int = 0) -> np.ndarray:
    """``n`` onset rows near the stored optimum (what a converging search evaluates): preactivations up to 5 % below
    their limits, switch times within 5 ms (the first row the optimum itself)."""
    from leglab.jumpers import longjump
    x0 = np.array([longjump.stored_optimum(jumper.wobbling)[m] for m in longjump.MUSCLES])
    rng = np.random.default_rng(seed)
    pre = x0 < 0
    rows = [np.where(pre, x0 * (1 - rng.uniform(0, 0.05, 6)), np.maximum(x0 + rng.uniform(-0.005, 0.005, 6), 0.0))
            for _ in range(n)]
    rows[0] = x0
    return np.array(rows)


def warp_figures(jumper, device: str, worlds: list, agreement: bool) -> dict:
    from leglab.jumpers.longjump.batch import MujocoBatch
    from leglab.jumpers.longjump.warp_batch import WarpBatch
    wb = WarpBatch(jumper, device=device)
    out = {}
    t0 = time.perf_counter()
    wb.rollout(neighbourhood(jumper, 2))
    out["first_call_s"] = time.perf_counter() - t0          # compiles (or loads the kernel cache)
    for n in worlds:
        rows = neighbourhood(jumper, n)
        t0 = time.perf_counter()
        r = wb.rollout(rows)
        wall = time.perf_counter() - t0
        steps = int(np.max(r.step)) + 1
        entry = dict(wall_s=wall, jumps_per_s=n / wall, world_steps_per_s=n * steps / wall, steps=steps)
        if agreement:
            cpu = MujocoBatch(jumper).outcomes(rows, os.cpu_count())
            both = [(a.distance, b.distance) for a, b in zip(r.outcomes, cpu) if a.distance and b.distance]
            entry["max_distance_difference_m"] = max(abs(a - b) for a, b in both)
            entry["statuses_equal"] = [o.status for o in r.outcomes] == [o.status for o in cpu]
        out[f"{n}_worlds"] = entry
    return out


def cpu_figures(jumper, n: int = 400) -> dict:
    from leglab.jumpers.longjump.batch import MujocoBatch
    from leglab.twins.planar import PlanarTwin
    rows = neighbourhood(jumper, n)
    twin = PlanarTwin(jumper)
    twin.outcomes(rows[:2], 2)
    t0 = time.perf_counter()
    twin.outcomes(rows, 2)
    tw = time.perf_counter() - t0
    mj = MujocoBatch(jumper)
    mj.outcomes(rows[:2], 2)
    t0 = time.perf_counter()
    mj.outcomes(rows[:64], 2)
    tm = time.perf_counter() - t0
    return {"planar_twin_2_threads_jumps_per_s": n / tw, "mujoco_rollout_2_threads_jumps_per_s": 64 / tm}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worlds", type=int, nargs="+", default=None,
                    help="world counts (default: 16 64 on the CPU device, 1024 8192 65536 on CUDA)")
    ap.add_argument("--devices", nargs="+", default=None, help="Warp devices (default: cpu and every CUDA device)")
    ap.add_argument("--json", action="store_true", help="print JSON instead of the table")
    args = ap.parse_args(argv)
    import mujoco
    import warp as wp
    wp.config.log_level = wp.LOG_WARNING

    from leglab.jumpers.longjump import warp_batch
    from leglab.physics.longjumper import LongJumper
    devices = args.devices or ["cpu"] + [d.alias for d in wp.get_cuda_devices()]
    jumper = LongJumper()
    res = {"machine": f"{platform.machine()}, {os.cpu_count()} cores, CPython {platform.python_version()}, mujoco "
                      f"{mujoco.__version__}, warp {wp.__version__}",
           "devices": {d: str(wp.get_device(d).name) for d in devices}, "date": time.strftime("%Y-%m-%d %H:%M"),
           "capture": warp_batch.CAPTURE, "cpu": cpu_figures(jumper), "warp": {}}
    for d in devices:
        cuda = wp.get_device(d).is_cuda
        worlds = args.worlds or ([1024, 8192, 65536] if cuda else [16, 64])
        print(f"warp on {d}: {worlds} worlds ...", file=sys.stderr, flush=True)
        res["warp"][d] = warp_figures(jumper, d, worlds, agreement=not cuda or max(worlds) <= 1024)
    if args.json:
        print(json.dumps(res, indent=1, default=float))
        return 0
    print(f"{res['machine']}; {res['date']}")
    print(f"planar twin, 2 threads: {res['cpu']['planar_twin_2_threads_jumps_per_s']:.0f} jumps/s; CPU MuJoCo rollout, "
          f"2 threads: {res['cpu']['mujoco_rollout_2_threads_jumps_per_s']:.0f} jumps/s")
    print(f"{'device':10s} {'worlds':>7s} {'jumps/s':>10s} {'world-steps/s':>14s} {'max |d - d_cpu| (mm)':>22s}")
    for d, fig in res["warp"].items():
        for key, e in fig.items():
            if key == "first_call_s":
                continue
            diff = e.get("max_distance_difference_m")
            print(f"{d:10s} {key.split('_')[0]:>7s} {e['jumps_per_s']:10.0f} {e['world_steps_per_s']:14.3g} "
                  f"{'' if diff is None else f'{diff * 1e3:.3f}':>22s}")
        print(f"{d:10s} first call (compile or cache load): {fig['first_call_s']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
