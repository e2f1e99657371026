"""Bit fingerprints of leglab's simulations: every take-off path, every engine, every task.

Run before and after a refactor that must not change behaviour; ``--check FILE`` compares against a stored
run and names every value that differs.  The values are exact (``float.hex``) and hold for one locked
environment (requirements.lock: mujoco, numpy and numba as pinned there).

    python scripts/fingerprints.py --out fp.json
    python scripts/fingerprints.py --check tests/data/fingerprints.json
"""
from __future__ import annotations

import argparse
import hashlib
import json
import sys

import numpy as np


def _h(a) -> str:
    """A short hash of an array's bytes (float64)."""
    return hashlib.sha256(np.ascontiguousarray(np.asarray(a, float)).tobytes()).hexdigest()[:16]


def _x(v):
    if v is None:
        return None
    if isinstance(v, (list, tuple, np.ndarray)):
        return [_x(float(e)) for e in np.ravel(v)]
    return float(v).hex()


def fingerprints() -> dict:
    """name -> exact value (hex floats or array hashes) of each simulation path."""
    from leglab.jumpers import longjump as lj
    from leglab.jumpers import squatjump as sj
    from leglab.jumpers import twomass
    from leglab.optimization import engines
    from leglab.optimization.objectives import DistanceObjective
    from leglab.physics import params
    from leglab.twins import planar

    out = {}
    sets = {"stored": lj.stored_optimum(False), "thesis": dict(params.THESIS_OPTIMUM_ONSETS),
            "late": {"SOL": 0.02, "GAS": 0.03, "VAS": 0.0, "RF": 0.05, "GLM": 0.01, "HAM": 0.2}}
    for wob in (False, True):
        for name, ons in sets.items():
            key = f"longjump{'_wob' if wob else ''}_{name}"
            r = lj.simulate(ons, wobbling=wob)
            out[key] = dict(distance=_x(r.distance), contact_time=_x(r.contact_time), com=_x(r.takeoff_com),
                            vel=_x(r.takeoff_velocity), ball=_x(r.takeoff_ball), grf=_h(r.grf), qpos=_h(r.qpos),
                            fse=_h(np.array([r.fse[m] for m in lj.MUSCLES])), torque=_h(r.joint_torques),
                            q_td=[_x(r.q_touchdown[m]) for m in lj.MUSCLES])
            jumper = lj.LongJumper(wobbling=wob)
            run = lj.LongJumpRun(jumper, ons)
            out[key]["lean"] = _x(run.distance())
            out[key]["fast"] = _x(lj.LongJumpRun(jumper, ons).run(fast=True).distance)
            tw = planar.simulate(ons, wobbling=wob)
            out[key]["planar"] = dict(distance=_x(tw.distance), contact_time=_x(tw.contact_time), grf=_h(tw.grf),
                                      states=_h(tw.states))
        rows = [sets[n] for n in sets]
        onset_rows = np.array([[o[m] for m in lj.MUSCLES] for o in rows])
        jumper = lj.LongJumper(wobbling=wob)
        for eng in ("mujoco", "planar"):
            outcomes = engines.make(eng, jumper).outcomes(onset_rows, 2)
            out[f"batch_{eng}{'_wob' if wob else ''}"] = [_x(o.distance) for o in outcomes]
        obj = DistanceObjective(jumper)
        out[f"objective{'_wob' if wob else ''}"] = [_x(obj(np.array([o[m] for m in lj.MUSCLES]))) for o in rows]
    steady = lj.make_touchdown(fibres="steady")
    r = lj.simulate(sets["stored"], touchdown=steady)
    out["longjump_steady"] = dict(distance=_x(r.distance), q_td=[_x(r.q_touchdown[m]) for m in lj.MUSCLES])
    out["longjump_fixation"] = _x(lj.simulate(sets["stored"], heel={"mode": "fixation"}).distance)
    out["longjump_flight"] = _h(lj.simulate(sets["stored"], flight=0.1).qpos)
    # the squat jump (VSB reference) and the two-mass model
    ref = sj.reference_inputs("casius2013")
    s = sj.simulate(**ref, stop_at_takeoff=True)
    out["squatjump"] = dict(t=_x(s.takeoff_time), h=_x(s.apex_height), grf=_h(s.grf), qpos=_h(s.qpos))
    run = sj.SquatJumpRun(sj.SquatJumper.make(**{k: v for k, v in ref.items() if k != "onsets"}), ref["onsets"])
    f = run.run(fast=True, stop_at_takeoff=True)
    out["squatjump"]["fast"] = dict(t=_x(f.takeoff_time), h=_x(f.apex_height))
    s = sj.simulate(**ref)
    out["squatjump_full"] = dict(t=_x(s.takeoff_time), h=_x(s.apex_height), grf=_h(s.grf))
    tm = twomass.simulate()
    out["twomass"] = dict(distance=_x(tm.distance), contact_time=_x(tm.contact_time), grf=_h(tm.grf))
    out["tasks"] = _tasks(sets["stored"])
    return out


def _tasks(onsets) -> dict:
    """Each task's return for one fixed action sequence (the stored optimum's switch times on the control grid)."""
    from leglab import tasks
    from leglab.jumpers import longjump as lj
    out = {}
    for domain, task, kwargs in (("longjump", "max_distance", {"preactivation": {m: -v for m, v in onsets.items()
                                                                                 if v < 0}}),
                                 ("squatjump", "max_height", {})):
        env = tasks.load(domain, task, task_kwargs=kwargs)
        ts = env.reset()
        total, steps = 0.0, 0
        while not ts.last():
            t = env.physics.data.time
            a = np.array([1.0 if (domain == "squatjump" or onsets[m] <= t) else 0.0 for m in lj.MUSCLES])
            ts = env.step(a)
            total += ts.reward or 0.0
            steps += 1
        out[domain] = dict(total=_x(total), steps=steps)
    return out


def versions() -> dict:
    """The versions the bits hold for (the lock's pins of what computes them)."""
    import importlib.metadata as md
    return {name: md.version(name) for name in ("mujoco", "numpy", "numba", "scipy", "dm-control")}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", help="write the fingerprints here (JSON)")
    ap.add_argument("--check", help="compare with a stored fingerprint file; exit 1 on any difference")
    a = ap.parse_args(argv)
    fp = {"versions": versions(), **fingerprints()}
    if a.out:
        with open(a.out, "w") as f:
            json.dump(fp, f, indent=1, sort_keys=True)
    if a.check:
        with open(a.check) as f:
            ref = json.load(f)
        diffs = _diff(ref, fp)
        for d in diffs:
            print(d)
        print(f"{len(diffs)} difference(s)")
        return 1 if diffs else 0
    if not a.out:
        json.dump(fp, sys.stdout, indent=1, sort_keys=True)
    return 0


def _diff(a, b, path="") -> list:
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(f"{path}/{k}: only in {'new' if k in b else 'stored'}")
            else:
                out += _diff(a[k], b[k], f"{path}/{k}")
        return out
    return [] if a == b else [f"{path}: stored {a} != now {b}"]


if __name__ == "__main__":
    sys.exit(main())
