"""Identify the long jumper's open touch-down quantities from the thesis's own results (leglab.studies.identify).

Fit 1: the segment angular velocities and the foot's orientation at touch-down, Tab. 1's SE (the default model's
touch-down, params.TOUCHDOWN, holds its result).  Fit 2: the same plus the SE compliance (aponeurosis).
Both: the thesis's published stimulation, heel fixation, CMA-ES starts + Nelder-Mead on the scaled residuals.

Usage: python scripts/identify_longjump.py [--evaluations 3000] [--starts 3] [--out docs/identification.json]
Targets: identify.TARGETS (since issue 30 with Fig. 6's fibre-extension delays, identify.FIG6_TARGETS).
"""
import argparse
import json
import time

from leglab.physics import params
from leglab.studies import identify as idf
from leglab.util import io


def report(name, res):
    print(f"== {name}: cost {res.cost:.3f} after {res.n_evaluations} simulations; {res.message}")
    for u in res.unknowns:
        print(f"  {u.name:14s} {res.values[u.name]:9.4f}  ({res.position_in_range()[u.name]:.2f} of [{u.lo:g}, "
              f"{u.hi:g}]: {u.source})")
    for k, v in res.residuals.items():
        print(f"  residual {k:20s} {v:+6.2f}   model {res.outcomes.get(k, '')}")
    for k, v in res.held_out.items():
        print(f"  held out {k:16s} model {v['model']:.3f}  thesis {v['thesis']}  ({v['source']})")
    print("  column norms (how well the targets pin each unknown down):",
          {k: round(v, 2) for k, v in res.sensitivity["pinned"].items()}, "one-sided:", res.sensitivity["one_sided"])
    return {"values": res.values, "position_in_range": res.position_in_range(), "cost": res.cost,
            "residuals": res.residuals, "outcomes": res.outcomes, "held_out": res.held_out,
            "sensitivity": res.sensitivity, "converged": res.converged, "message": res.message,
            "n_evaluations": res.n_evaluations,
            "unknowns": {u.name: {"lo": u.lo, "hi": u.hi, "source": u.source} for u in res.unknowns}}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--evaluations", type=int, default=3000)
    ap.add_argument("--starts", type=int, default=3)
    ap.add_argument("--out", default="docs/identification.json")
    args = ap.parse_args()
    t0 = time.time()
    leglab_0_2 = {"omega_foot": 10.52, "omega_shank": -7.39, "omega_thigh": -6.99, "omega_trunk": -3.89,
                  "foot_deg": 180.0 - params.SOLE_ANGLE_DEG}  # leglab 0.2's touch-down: the first start
    fit1 = idf.identify(max_evaluations=args.evaluations, n_starts=args.starts, start=leglab_0_2)
    out = {"targets": [{"key": k, "thesis": v, "precision": p, "source": s} for k, v, p, s in idf.TARGETS],
           "ball_velocity": {"thesis": idf.BALL_VELOCITY, "precision": idf.BALL_VELOCITY_PRECISION},
           "touchdown": report("fit 1: touch-down (Tab. 1 SE)", fit1)}
    fit2 = idf.identify(se=True, max_evaluations=args.evaluations, n_starts=args.starts,
                        start={**fit1.values, "se_compliance": 1.5})
    out["touchdown_and_se"] = report("fit 2: touch-down + SE compliance", fit2)
    out["wall_time_s"] = round(time.time() - t0, 1)
    io.write_json(args.out, json.loads(json.dumps(out, default=float)))
    print("wrote", args.out)


if __name__ == "__main__":
    main()
