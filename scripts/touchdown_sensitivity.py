"""Touch-down sensitivity table of the long jumper (docs/discussion.md): each touch-down angle +-5 deg and each
angular velocity (least-kinetic-energy mode: the foot speed) x 0.5 / x 1.5, onsets re-optimised by the global search
(2 starts, 3000 simulations each case, planar twin).

Usage: python scripts/touchdown_sensitivity.py [--velocities least_kinetic_energy|segments] [--heel fixation|pad]
                                              [--evals 3000] [--starts 2] [--out table.json]
"""
import argparse
import time

from leglab.physics import params
from leglab.studies.touchdown import markdown_table, sensitivity
from leglab.util import io


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--velocities", choices=params.TOUCHDOWN_VELOCITY_MODES, default=params.TOUCHDOWN.velocities)
    ap.add_argument("--heel", choices=params.HEEL_MODES, default=params.HEEL_PAD["mode"])
    ap.add_argument("--evals", type=int, default=3000)
    ap.add_argument("--starts", type=int, default=2)
    ap.add_argument("--no-reoptimize", action="store_true")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    t0 = time.time()
    from dataclasses import replace
    td = replace(params.TOUCHDOWN, velocities=args.velocities)
    rows = sensitivity(td, heel={"mode": args.heel}, reoptimize=not args.no_reoptimize, max_evaluations=args.evals,
                       n_starts=args.starts)
    how = "kept" if args.no_reoptimize else f"re-optimised (global search, {args.starts} starts, {args.evals} simulations each)"
    print(f"touch-down velocities: {args.velocities}, heel: {args.heel}, onsets {how}, {time.time() - t0:.0f} s")
    print(markdown_table(rows))
    if args.out:
        io.write_json(args.out, {"velocities": args.velocities, "heel": args.heel, "evals": args.evals, "rows": rows})


if __name__ == "__main__":
    main()
