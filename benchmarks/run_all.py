"""All leglab speed figures in one run, side by side on this machine (issues 7, 11).  Not part of the tests.

Usage: python benchmarks/run_all.py [--quick] [--out FILE.json] [--update] [--json]
Progress goes to stderr, a side-by-side table (leglab against each anchor) to stdout (``--json``: the JSON instead);
``--out`` writes the results to a file, and only ``--update`` replaces the tracked benchmarks/results.json.
Every timing is reported with the accuracy it was measured at.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time

import mujoco
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from bench_squatjump import builtin_muscle_model, time_steps

from leglab.analytic import springmass
from leglab.jumpers import longjump, squatjump
from leglab.optimization import longjump as longjump_opt
from leglab.sim import engine
from leglab.twins import squatjump_ode as reference

REF = squatjump.reference_inputs("casius2013")


def median_time(fn, repeats=5):
    fn()
    ws = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        ws.append(time.perf_counter() - t0)
    return float(np.median(ws)), out


def step_costs(steps, repeats):
    hill = squatjump.SquatJumpRun(*squatjump.reference("casius2013"))
    builtin = builtin_muscle_model(squatjump.DEFAULT_TIMESTEP)
    bdata = mujoco.MjData(builtin)
    out = {}
    for name, backend in (("hill_native", "native"), ("hill_python", "python")):
        vals = []
        for _ in range(repeats):
            hill.reset()
            vals.append(time_steps(hill.model, hill.data, steps, 0.5, backend))
        out[name] = float(np.median(vals))
    vals = []
    for _ in range(repeats):
        mujoco.mj_resetData(builtin, bdata)
        bdata.qpos[:] = hill.data.qpos
        vals.append(time_steps(builtin, bdata, steps, 0.5, False))
    out["builtin_muscle"] = float(np.median(vals))
    lj = longjump.LongJumpRun(longjump.LongJumper(), longjump.stored_optimum())
    for name, backend in (("longjump_native", "native"), ("longjump_python", "python")):
        vals = []
        for _ in range(repeats):
            lj.reset()
            with engine.hill_callbacks(backend):
                t0 = time.perf_counter()
                for _ in range(400):
                    mujoco.mj_step(lj.model, lj.data)
                vals.append((time.perf_counter() - t0) / 400 * 1e6)
        out[name] = float(np.median(vals))
    return out


def jumps():
    out = {}
    ode = reference.simulate_reference(**REF, rtol=1e-11, atol=1e-13)
    for dt in (2e-3, 1.5e-3, 1e-3, 5e-4):
        run = squatjump.SquatJumpRun(*squatjump.reference("casius2013", timestep=dt))

        def fast(run=run):
            run.reset()
            return run.run(stop_at_takeoff=True, fast=True)
        w, r = median_time(fast)
        out[f"squat_fast_dt{dt * 1e3:g}ms"] = dict(
            wall_ms=w * 1e3, simulated_s=r.takeoff_time, rtf=r.takeoff_time / w,
            com_error_mm=float(np.hypot(*(r.takeoff_com - ode.takeoff_com)) * 1e3),
            apex_error_mm=(r.apex_height - ode.apex_height) * 1e3)
    w, r = median_time(lambda: squatjump.simulate(**REF, stop_at_takeoff=True), 3)
    out["squat_recorded_dt0.5ms"] = dict(wall_ms=w * 1e3, rtf=r.takeoff_time / w)
    ljr = longjump.LongJumpRun(longjump.LongJumper(), longjump.stored_optimum())
    fine = longjump.simulate(timestep=2.5e-5)
    t_c = fine.contact_time

    def ljlean():
        ljr.reset()
        return ljr.distance()
    w_lean, d = median_time(ljlean)
    out["longjump_lean_dt0.2ms"] = dict(wall_ms=w_lean * 1e3, simulated_s=t_c, rtf=t_c / w_lean,
                                        distance_error_mm=(d - fine.distance) * 1e3)

    def ljfast():
        ljr.reset()
        return ljr.run(fast=True)
    w, r = median_time(ljfast)
    out["longjump_fast_dt0.2ms"] = dict(wall_ms=w * 1e3, simulated_s=r.contact_time, rtf=r.contact_time / w,
                                        distance_error_mm=(r.distance - fine.distance) * 1e3)
    ljc = longjump.LongJumpRun(longjump.LongJumper(timestep=5e-4), longjump.stored_optimum())

    def ljcoarse():
        ljc.reset()
        return ljc.distance()
    w, d = median_time(ljcoarse)
    out["longjump_lean_dt0.5ms"] = dict(wall_ms=w * 1e3, rtf=t_c / w, distance_error_mm=(d - fine.distance) * 1e3)

    def ljrec():
        ljr.reset()
        return ljr.run()
    w, r = median_time(ljrec, 3)
    out["longjump_recorded_dt0.2ms"] = dict(wall_ms=w * 1e3, rtf=r.contact_time / w, over_lean=w / w_lean)
    return out, ode


def long_jump_engines(repeats=5):
    """The long jump on MuJoCo (lean path, its floor) and on the planar twin, side by side."""
    from leglab.jumpers.longjump.batch import MujocoBatch
    from leglab.twins import planar
    out = {}
    jumper, optimum = longjump.LongJumper(), longjump.stored_optimum()
    run = longjump.LongJumpRun(jumper, optimum)
    t_c = run.run().contact_time
    n_steps = int(t_c / run.model.opt.timestep) + 1
    # MuJoCo's own floor: the same model and steps without leglab's callbacks (forces then wrong; cost only)
    run.reset()
    m, d = run.model, run.data
    ws = []
    for _ in range(repeats):
        run.reset()
        t0 = time.perf_counter()
        mujoco.mj_step(m, d, n_steps)
        ws.append(time.perf_counter() - t0)
    floor = float(np.median(ws))
    out["mujoco_floor_no_callbacks"] = dict(wall_ms=floor * 1e3, rtf=t_c / floor, steps=n_steps)
    ws = []
    for _ in range(repeats):
        run.reset()
        with engine.hill_callbacks("native"):
            t0 = time.perf_counter()
            mujoco.mj_step(m, d, n_steps)
            ws.append(time.perf_counter() - t0)
    w = float(np.median(ws))
    out["mujoco_native_callbacks_c_loop"] = dict(wall_ms=w * 1e3, rtf=t_c / w)
    twin = planar.PlanarTwin(jumper)
    row = np.array([[optimum[k] for k in longjump.MUSCLES]])
    w, dist = median_time(lambda: twin.outcomes(row)[0].distance, repeats)
    run.reset()
    out["planar_one_jump"] = dict(wall_ms=w * 1e3, rtf=t_c / w, distance_m=float(dist),
                                  mujoco_distance_m=run.run().distance)
    rng = np.random.default_rng(0)
    limits = longjump.preactivation_limits(jumper)
    rows = np.array([[(-rng.uniform(0, 0.99 * limits[k]) if rng.random() < 0.4 else rng.uniform(0, 0.12))
                      for k in longjump.MUSCLES] for _ in range(400)])
    rows[0] = row[0]
    for nthread in (1, 2):
        w, ds = median_time(lambda: [o.distance for o in twin.outcomes(rows, nthread)], 3)
        out[f"planar_400_random_jumps_{nthread}_threads"] = dict(wall_s=w, jumps_per_s=len(rows) / w)
    mj = MujocoBatch(jumper)
    w, dm = median_time(lambda: [o.distance for o in mj.outcomes(rows[:64], 2)], 1)
    out["mujoco_rollout_64_random_jumps_2_threads"] = dict(wall_s=w, jumps_per_s=64 / w)
    both = [(a, b) for a, b in zip(dm, ds[:64]) if a is not None and b is not None]
    out["planar_vs_mujoco_max_distance_difference_m"] = max(abs(a - b) for a, b in both)
    return out


def scipy_matched(ode):
    """Cheapest solve_ivp run (per method, loosest rtol first) whose take-off COM is within 1 mm of the reference."""
    out = {}
    for method in ("RK23", "RK45", "DOP853", "LSODA"):
        for rtol in (1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 1e-5, 1e-6):
            w, r = median_time(lambda: reference.simulate_reference(**REF, rtol=rtol, atol=rtol * 1e-3,
                                                                    method=method), 3)
            err = float(np.hypot(*(r.takeoff_com - ode.takeoff_com)) * 1e3)
            if err < 1.0:
                out[method] = dict(rtol=rtol, wall_ms=w * 1e3, com_error_mm=err, rhs_evaluations=r.n_rhs)
                break
    return out


def opensim_figures():
    try:
        import opensim as osim
        import opensim_squatjump as osj
    except ImportError:
        return {"skipped": "opensim not installed (pip install opensim)"}
    osim.Logger.setLevelString("error")
    out = {}
    _, ref, _ = osj.run(1e-9)
    for acc in (1e-3, 1e-5):
        ws = []
        for _ in range(3):
            w, com, _ = osj.run(acc)
            ws.append(w)
        out[f"acc{acc:g}"] = dict(wall_ms=float(np.median(ws)) * 1e3, rtf=0.3 / float(np.median(ws)),
                                  com_error_mm=float(np.hypot(com[0] - ref[0], com[1] - ref[1]) * 1e3))
    _, _, samples = osj.run(1e-5, t_end=0.28, sample=0.02)
    lr = squatjump.simulate(**REF, t_end=0.3)
    diffs = [abs(np.interp(t, lr.t, lr.com[:, 1]) - y) * 1e3 for t, y in samples]
    out["com_height_difference_to_leglab_mm"] = dict(max=float(np.max(diffs)), at_0_28s=float(diffs[-1]),
                                                     note="different muscle model (Millard2012) and fitted paths")
    return out


def optimisation(quick):
    out = {}
    n = 300 if quick else 1500
    for workers in (1, 2):
        t0 = time.perf_counter()
        res = longjump_opt.optimize(method="cma", budget=n, progress=False, engine="planar",
                                    executor="serial" if workers == 1 else "rollout")
        best, dist = res.best, res.value
        out[f"cma_{n}_evals_planar_{workers}_threads"] = dict(
            wall_s=time.perf_counter() - t0, distance_m=dist, distances_m=res.distances, evaluations=res.n_evaluations,
            onsets=best)
    for workers in (1, 2):
        ex = "serial" if workers == 1 else "process"
        t0 = time.perf_counter()
        res = longjump_opt.optimize(method="cma", budget=n, progress=False, engine="mujoco", executor=ex)
        _, dist = res.best, res.value
        out[f"cma_{n}_evals_{workers}_workers"] = dict(wall_s=time.perf_counter() - t0, distance_m=dist,
                                                       evaluations=res.n_evaluations)
    t0 = time.perf_counter()
    res = longjump_opt.optimize(method="cma", budget=n, progress=False, engine="mujoco", executor="rollout")
    best, dist = res.best, res.value
    out[f"cma_{n}_evals_rollout_2_threads"] = dict(wall_s=time.perf_counter() - t0, distance_m=dist,
                                                   evaluations=res.n_evaluations, onsets=best)
    planar = out[f"cma_{n}_evals_planar_2_threads"]
    out["planar_and_mujoco_optimum_distance_difference_m"] = abs(planar["distance_m"] - dist)
    t0 = time.perf_counter()
    res = longjump_opt.optimize(method="nelder-mead", budget=400, progress=False, engine="mujoco")
    _, dist = res.best, res.value
    out["nelder_mead_400_evals"] = dict(wall_s=time.perf_counter() - t0, distance_m=dist)
    return out


def sweeps(quick):
    out = {}
    n = 20 if quick else 40
    grid = dict(alpha0_deg=np.linspace(30, 85, n), k=np.linspace(4e3, 40e3, n))
    for model in ("simple", "lengthening", "twomass"):
        for workers in ((1, 2) if model != "twomass" else (2,)):
            t0 = time.perf_counter()
            springmass.sweep(model, executor="serial" if workers == 1 else "process", max_workers=workers, **grid)
            out[f"{model}_{n}x{n}_{workers}_workers_s"] = time.perf_counter() - t0
    return out


def dask_speedup():
    """Dask LocalCluster (2 workers) against serial: short tasks (CMA-ES long jumps, ~7 ms each) and
    longer ones (a 12 x 12 two-mass sweep, ~40 ms each)."""
    try:
        import logging

        import distributed
    except ImportError:
        return {"skipped": "dask.distributed not installed"}
    out = {}
    grid = dict(alpha0_deg=np.linspace(40, 80, 12), k=np.linspace(5e3, 40e3, 12))
    t0 = time.perf_counter()
    a = longjump_opt.optimize(method="cma", budget=400, progress=False, engine="mujoco", executor="serial")
    out["cma_400_serial_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    sw = springmass.sweep("twomass", executor="serial", **grid)
    out["twomass_12x12_serial_s"] = time.perf_counter() - t0
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=logging.ERROR) as cluster, distributed.Client(cluster) as client:
        ex = client.get_executor()
        longjump_opt.optimize(method="cma", budget=20, progress=False, engine="mujoco", executor=ex)  # warm-up
        t0 = time.perf_counter()
        b = longjump_opt.optimize(method="cma", budget=400, progress=False, engine="mujoco", executor=ex)
        out["cma_400_dask_2_workers_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        sw2 = springmass.sweep("twomass", executor=ex, **grid)
        out["twomass_12x12_dask_2_workers_s"] = time.perf_counter() - t0
    out["cma_speedup"] = out["cma_400_serial_s"] / out["cma_400_dask_2_workers_s"]
    out["sweep_speedup"] = out["twomass_12x12_serial_s"] / out["twomass_12x12_dask_2_workers_s"]
    out["identical_results"] = (a.best == b.best and a.value == b.value
                                and bool(np.array_equal(sw.distance, sw2.distance, equal_nan=True)))
    return out


TRACKED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results.json")


def _stage(k, n, name, fn, *a):
    """Run one benchmark stage with a progress line on stderr (a full run takes several minutes)."""
    print(f"[{k}/{n}] {name} ...", file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    out = fn(*a)
    print(f"[{k}/{n}] {name}: {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
    return out


def myosuite_converted(quick):
    """µs per step of MyoSuite's elbow and legs, converted (leglab's compliant-tendon MTC, native callbacks) and as
    MuJoCo's own muscles, on the same steps (issue 34); None where MyoSuite's models are not installed."""
    from leglab import muscles
    from leglab.muscles import myosuite
    from leglab.muscles.validation import step_costs
    if not myosuite.available():
        return None
    elbow = mujoco.MjModel.from_xml_path(str(myosuite.path()))
    out = {"elbow": step_costs({"converted": muscles.compliant(myosuite.path()).model, "mujoco": elbow}, 0.5,
                               repeats=3 if quick else 5)}
    legs = myosuite.legs_spec()
    names = [n for n in muscles.muscle_actuators(legs) if not n.startswith("glmax3")]
    original = myosuite.legs_model(timestep=5e-4)   # the converted legs' step (MyoSuite's 2 ms diverges with the SE)
    out["legs_dt0.5ms"] = step_costs({"converted": muscles.compliant(legs, muscles=names, timestep=5e-4).model,
                                      "mujoco": original}, 0.3, steps=1000, repeats=3 if quick else 5)
    for v in out.values():
        v["ratio"] = v["converted"] / v["mujoco"]
    return out


def warp_engine(quick):
    """The long jump on MuJoCo Warp (issue 33): on Warp's CPU device (correctness: distance against CPU MuJoCo on the
    same sets) and on every CUDA device present (speed), plus CMA-ES on each device; None without MuJoCo Warp."""
    from leglab.jumpers.longjump import warp_batch
    if not warp_batch.available():
        return None
    import warp as wp
    from warp_engine import warp_figures
    wp.config.log_level = wp.LOG_WARNING
    jumper = longjump.LongJumper()
    out = {}
    n = 300 if quick else 1500
    for device in ["cpu"] + [d.alias for d in wp.get_cuda_devices()]:
        cuda = wp.get_device(device).is_cuda
        out[device] = warp_figures(jumper, device, [1024, 8192] if cuda else [64], agreement=True)
        t0 = time.perf_counter()
        res = longjump_opt.optimize(method="cma", budget=n, progress=False, executor="rollout",
                                    engine=warp_batch.WarpBatch(jumper, device=device))
        out[device][f"cma_{n}_evals"] = dict(wall_s=time.perf_counter() - t0, distance_m=res.value,
                                             distances_m=res.distances, onsets=res.best)
    return out


def table(res) -> str:
    """leglab against each anchor, side by side: (what, leglab, anchor, ratio anchor / leglab)."""
    s, r = res["us_per_step_rk4"], res["ratios"]
    best = res["jumps"][r["leglab_matched_1mm"]]["wall_ms"]
    rows = [("RK4 step, squat jumper (us)", s["hill_native"], "MuJoCo built-in muscle", s["builtin_muscle"]),
            ("squat jump to take-off within 1 mm (ms)", best, "scipy solve_ivp, matched",
             min(v["wall_ms"] for v in res["scipy_solve_ivp_matched_1mm"].values())),
            ("squat jump to take-off within 1 mm (ms)", best, "OpenSim 4.6, accuracy 1e-3",
             res["opensim_4.6_squat_0.3s"].get("acc0.001", {}).get("wall_ms", float("nan"))),
            ("long jump, lean MuJoCo (ms)", res["jumps"]["longjump_lean_dt0.2ms"]["wall_ms"], "planar twin",
             res["long_jump_engines"]["planar_one_jump"]["wall_ms"])]
    lj = res["long_jump_engines"]
    twin = lj["planar_400_random_jumps_2_threads"]["jumps_per_s"]
    rows.append(("long jumps/s, planar twin, 2 threads", twin, "MuJoCo rollout, 2 threads",
                 lj["mujoco_rollout_64_random_jumps_2_threads"]["jumps_per_s"]))
    rows.append(("long jump, MuJoCo native callbacks (ms)", lj["mujoco_native_callbacks_c_loop"]["wall_ms"],
                 "same steps without callbacks", lj["mujoco_floor_no_callbacks"]["wall_ms"]))
    opt = res["long_jump_optimisation"]
    cma = next((k for k in opt if k.endswith("_planar_2_threads")), None)
    if cma:
        rows.append((f"CMA-ES {cma.split('_')[1]} on the twin, 2 threads (s)", opt[cma]["wall_s"],
                     "on MuJoCo, rollout, 2 threads", opt[cma.replace("planar_2_threads", "rollout_2_threads")]["wall_s"]))
    for device, fig in (res.get("warp_engine") or {}).items():
        for key, v in fig.items():
            if key.endswith("_worlds"):
                rows.append((f"long jumps/s, Warp {device}, {key.split('_')[0]} worlds", v["jumps_per_s"],
                             "planar twin, 2 threads", twin))
                if "max_distance_difference_m" in v:
                    rows.append((f"Warp {device} vs CPU MuJoCo, max |distance| (mm)",
                                 v["max_distance_difference_m"] * 1e3, "limit", 1.0))
            elif key.startswith("cma_"):
                rows.append((f"CMA-ES {key.split('_')[1]} on Warp {device} (s)", v["wall_s"], "on the twin, 2 threads",
                             opt[cma]["wall_s"] if cma else float("nan")))
    for name, v in (res.get("myosuite_converted") or {}).items():
        rows.append((f"MyoSuite {name} step, converted (us)", v["converted"], "its MuJoCo <muscle>s", v["mujoco"]))
    lines = [f"{'what':42s} {'leglab':>10s}  {'anchor':30s} {'anchor':>10s} {'ratio':>7s}"]
    for what, mine, name, theirs in rows:
        if theirs != theirs:   # NaN: that anchor was not measured here (e.g. OpenSim not installed)
            lines.append(f"{what:42s} {mine:10.3g}  {name:30s} {'not measured':>18s}")
        else:
            lines.append(f"{what:42s} {mine:10.3g}  {name:30s} {theirs:10.3g} {theirs / mine:7.2f}")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer repeats and smaller studies")
    ap.add_argument("--out", default=None, help="write the results (JSON) here")
    ap.add_argument("--update", action="store_true", help="write the tracked benchmarks/results.json")
    ap.add_argument("--json", action="store_true", help="print the JSON instead of the table")
    ap.add_argument("--steps", type=int, default=3000, help="RK4 steps per step-cost sample")
    args = ap.parse_args()
    if args.out and os.path.abspath(args.out) == TRACKED and not args.update:
        ap.error(f"--out {args.out} is the tracked results file; pass --update to replace it")
    for target in [t for t in (args.out, TRACKED if args.update else None) if t]:
        if not os.access(os.path.dirname(os.path.abspath(target)), os.W_OK):
            ap.error(f"cannot write {target}: its folder is not writable")
    res = {"machine": f"{platform.machine()} {platform.processor()}, {os.cpu_count()} cores, CPython "
                      f"{platform.python_version()}, mujoco {mujoco.__version__}",
           "date": time.strftime("%Y-%m-%d %H:%M")}
    stages = [("us_per_step_rk4", "RK4 step costs", step_costs, args.steps, 3 if args.quick else 5),
              ("jumps", "jumps against the scipy reference", jumps),
              ("long_jump_engines", "long-jump engines", long_jump_engines, 3 if args.quick else 5),
              ("scipy_solve_ivp_matched_1mm", "scipy at matched accuracy", None),
              ("opensim_4.6_squat_0.3s", "OpenSim 4.6 figures", opensim_figures),
              ("long_jump_optimisation", "long-jump optimisation", optimisation, args.quick),
              ("spring_mass_sweeps", "spring-mass sweeps", sweeps, args.quick),
              ("dask_localcluster", "Dask LocalCluster", dask_speedup),
              ("myosuite_converted", "MyoSuite models converted", myosuite_converted, args.quick),
              ("warp_engine", "MuJoCo Warp engine", warp_engine, args.quick)]
    ode = None
    for k, (key, name, fn, *a) in enumerate(stages, start=1):
        if key == "jumps":
            res[key], ode = _stage(k, len(stages), name, fn)
        elif key == "scipy_solve_ivp_matched_1mm":
            res[key] = _stage(k, len(stages), name, scipy_matched, ode)
        else:
            res[key] = _stage(k, len(stages), name, fn, *a)
    s = res["us_per_step_rk4"]
    # matched accuracy: leglab's largest step and scipy's loosest tolerance that keep the take-off COM within 1 mm
    matched = {k: v for k, v in res["jumps"].items() if k.startswith("squat_fast") and v["com_error_mm"] < 1.0}
    best_key = min(matched, key=lambda k: matched[k]["wall_ms"])
    best = matched[best_key]["wall_ms"]
    res["ratios"] = {
        "leglab_matched_1mm": best_key,
        "hill_native_over_builtin": s["hill_native"] / s["builtin_muscle"],
        "hill_python_over_builtin": s["hill_python"] / s["builtin_muscle"],
        "longjump_recorded_over_lean": res["jumps"]["longjump_recorded_dt0.2ms"]["over_lean"],
        "longjump_lean_over_mujoco_floor": res["jumps"]["longjump_lean_dt0.2ms"]["wall_ms"]
        / res["long_jump_engines"]["mujoco_floor_no_callbacks"]["wall_ms"],
        "longjump_mujoco_lean_over_planar": res["jumps"]["longjump_lean_dt0.2ms"]["wall_ms"]
        / res["long_jump_engines"]["planar_one_jump"]["wall_ms"],
        "opensim_1e-3_over_leglab_matched": res["opensim_4.6_squat_0.3s"].get("acc0.001", {}).get("wall_ms", np.nan)
        / best,
        "scipy_matched_over_leglab_matched": min(v["wall_ms"] for v in res["scipy_solve_ivp_matched_1mm"].values())
        / best,
    }
    text = json.dumps(res, indent=1, default=float)
    print(text if args.json else table(res))
    for target in [t for t in (args.out, TRACKED if args.update else None) if t]:
        tmp = f"{target}.{os.getpid()}.tmp"
        with open(tmp, "w") as fh:  # atomically: an interrupted run leaves the previous results
            fh.write(text + "\n")
        os.replace(tmp, target)
        print(f"results written to {target}", file=sys.stderr)


if __name__ == "__main__":
    main()
