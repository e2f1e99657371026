"""Time-step study of the long jumper (docs/accuracy.md): convergence over a fixed set of 22 onset sets on the planar
twin, the largest step within 1 mm of the dt/8 reference on every set, that step checked in MuJoCo, and the stiffest
modes of the linearised dynamics (eigenvalues) along every jump.

Usage: python scripts/timestep_study.py [--model pad|default] [--out study.json]
(pad: leglab 0.2's heel-pad model the study was designed on, studies.timestep.study_jumper; default: the current
default model, heel fixation, at its stored optimum)
"""
import argparse
import time

import numpy as np

from leglab.jumpers import longjump
from leglab.optimization import engines
from leglab.studies import timestep as ts
from leglab.util import io


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=None)
    ap.add_argument("--model", choices=["pad", "default"], default="pad")
    args = ap.parse_args()
    t0 = time.time()
    jumper, optimum = ts.study_jumper() if args.model == "pad" else (longjump.LongJumper(), longjump.stored_optimum())
    sets = ts.onset_set(jumper=jumper, optimum=optimum)
    conv = ts.convergence(sets, jumper=jumper)
    best = ts.largest_step(conv)
    print(f"{len(sets)} onset sets ({len(ts.onset_set.grazing)} grazing candidates left out: "
          f"{ts.onset_set.grazing}); reference dt {conv['reference_dt'] * 1e6:.1f} us")
    print("| set | " + " | ".join(f"{dt * 1e3:g} ms" for dt in conv["dts"]) + " |")
    print("|---|" + "---|" * len(conv["dts"]))
    for lab, row in zip(conv["labels"], conv["error"]):
        print(f"| {lab} | " + " | ".join(f"{e * 1e3:.3f}" for e in row) + " |")
    print("| **max** | " + " | ".join(f"**{e * 1e3:.3f}**" for e in conv["max_error"]) + " |  (errors in mm)")
    print(f"largest step within {ts.TOLERANCE * 1e3:g} mm on every set: {best * 1e3:g} ms "
          f"(default {longjump.DEFAULT_TIMESTEP * 1e3:g} ms)")
    # the chosen step in MuJoCo: the twin's numbers are the MJCF model's
    rows = np.array([[o[m] for m in longjump.MUSCLES] for _, o in sets])
    at_best = jumper.with_(timestep=best)
    d_mj = [o.distance for o in engines.make("mujoco", at_best).outcomes(rows, 2)]
    d_tw = [o.distance for o in engines.make("planar", at_best).outcomes(rows, 2)]
    agree = max(abs(a - b) for a, b in zip(d_mj, d_tw))
    print(f"MuJoCo vs twin at {best * 1e3:g} ms over the set: max |difference| {agree:.2e} m")
    stiff = []
    for lab, o in sets:
        s = ts.stiffness(o, every=5, jumper=jumper)
        i = int(np.argmin(s["lambda_min"]))
        stiff.append({"set": lab, "lambda_min": s["lambda_min"][i], "dominant": s["dominant"][i], "t": s["t"][i],
                      "rk4_dt_limit": s["dt_limit"][i]})
    stiff.sort(key=lambda r: r["lambda_min"])
    print("stiffest modes (eigenvalue 1/s, dominant state, time, RK4 real-axis limit):")
    for r in stiff[:6]:
        print(f"  {r['set']}: {r['lambda_min']:.0f} ({r['dominant']}, t = {r['t'] * 1e3:.1f} ms) -> "
              f"{r['rk4_dt_limit'] * 1e3:.3f} ms")
    opt = next(r for r in stiff if r["set"] == "stored optimum")
    if opt not in stiff[:6]:
            print(f"  stored optimum: {opt['lambda_min']:.0f} ({opt['dominant']}, t = {opt['t'] * 1e3:.1f} ms) -> "
              f"{opt['rk4_dt_limit'] * 1e3:.3f} ms")
    print(f"{time.time() - t0:.0f} s")
    if args.out:
        io.write_json(args.out, {"labels": conv["labels"], "dts": conv["dts"], "reference_dt": conv["reference_dt"],
                                 "error_m": conv["error"].tolist(), "max_error_m": conv["max_error"].tolist(),
                                 "largest_step": best,
                                 "mujoco_vs_twin_m": agree, "grazing_left_out": ts.onset_set.grazing,
                                 "stiffness": stiff, "onsets": rows})


if __name__ == "__main__":
    main()
