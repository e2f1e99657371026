"""Produce leglab's stored long-jump optima, both kinds, for the rigid and the wobbling-mass model.

global            the best of ``--seeds`` global searches (``optimize(method="global")``, each ``--starts``
                  independent CMA-ES starts + Nelder-Mead polish on the planar twin, re-simulated in MuJoCo);
                  stored only when at least ``--min-agreeing`` starts in all agree within 1 mm with the best.
thesis_procedure  Nelder-Mead with MATLAB fmins' defaults (simplex +5 %, TolX = TolFun = 1e-4, 1200 simulations)
                  from the thesis's reported onsets (ch. V Results), the procedure ch. V describes.

Usage: python scripts/optimize_longjump.py [--seeds 3] [--starts 8] [--evaluations 24000] [--wobbling] [--dry-run]
(writes leglab/data/longjump_optimum[_wobbling].json and longjump_thesis_procedure[_wobbling].json)
"""
import argparse
import sys
import time

from leglab.jumpers import longjump
from leglab.optimization import longjump as longjump_opt
from leglab.optimization.search import AGREEMENT_TOL
from leglab.physics import params


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=3, help="independent global searches (seeds 0..N-1)")
    ap.add_argument("--starts", type=int, default=8, help="starts per global search")
    ap.add_argument("--evaluations", type=int, default=24_000, help="simulations per global search")
    ap.add_argument("--min-agreeing", type=int, default=3, help="starts within 1 mm of the best needed to store it")
    ap.add_argument("--wobbling", action="store_true")
    ap.add_argument("--dry-run", action="store_true", help="report, write nothing")
    args = ap.parse_args()

    t0 = time.time()
    jumper = longjump.LongJumper(wobbling=args.wobbling)
    runs = []
    for seed in range(args.seeds):
        res = longjump_opt.optimize(jumper, method="global", budget=args.evaluations, starts=args.starts, seed=seed,
                                    progress=True)
        print(f"seed {seed}: {res.value:.9f} m (planar {res.distances['planar']:.9f}); {res.message}; starts: "
              + ", ".join(f"{v:.6f}" for v, _ in sorted(res.starts, key=lambda t: -t[0])))
        runs.append((seed, res))
    all_starts = [v for _, r in runs for v, _ in r.starts]
    seed, best = max(runs, key=lambda t: t[1].value)
    agreeing = sum(1 for v in all_starts if best.distances["planar"] - v <= AGREEMENT_TOL)
    spread = best.distances["planar"] - min(v for v in all_starts if best.distances["planar"] - v <= AGREEMENT_TOL)
    print(f"global: best {best.value:.9f} m (seed {seed}); {agreeing} of {len(all_starts)} starts within "
          f"{AGREEMENT_TOL * 1e3:.0f} mm (spread {spread * 1e3:.4f} mm)")
    print("  onsets:", {m: round(v, 6) for m, v in best.best.items()})
    print("  on a bound:", best.on_bound or "none")
    if agreeing < args.min_agreeing:
        sys.exit(f"only {agreeing} starts agree within 1 mm (need {args.min_agreeing}): not stored")

    thesis = dict(params.THESIS_OPTIMUM_ONSETS)
    nm = longjump_opt.optimize(jumper, thesis, method="nelder-mead", progress=True)
    start_d = longjump.simulate(thesis, wobbling=args.wobbling).distance
    moved = {m: nm.best[m] - thesis[m] for m in longjump.MUSCLES}
    print(f"thesis procedure: {start_d:.6f} m at the thesis's onsets -> {nm.value:.6f} m after {nm.n_evaluations} "
          f"simulations ({nm.message}); moved {moved}")
    if args.dry_run:
        return
    longjump.save_onsets(longjump.optimum_file(args.wobbling, "global"), best.best, distance_m=best.value,
                         distances_m=best.distances, method="global", engine="planar",
                         n_evaluations=sum(r.n_evaluations for _, r in runs), wobbling=args.wobbling,
                         variant=longjump.DEFAULT_VARIANT, on_bound=best.on_bound, seeds=list(range(args.seeds)),
                         best_seed=seed, starts_per_seed=args.starts, evaluations_per_seed=args.evaluations,
                         agreeing_starts=agreeing, n_starts=len(all_starts), agreement_tol_m=AGREEMENT_TOL,
                         agreeing_spread_m=spread, start_distances_m=sorted(all_starts, reverse=True),
                         wall_time_s=round(time.time() - t0, 1))
    longjump.save_onsets(longjump.optimum_file(args.wobbling, "thesis_procedure"), nm.best, distance_m=nm.value,
                         distances_m=nm.distances, method="nelder-mead (fmins defaults)", engine="planar",
                         n_evaluations=nm.n_evaluations, message=nm.message, wobbling=args.wobbling,
                         variant=longjump.DEFAULT_VARIANT, on_bound=nm.on_bound, start="thesis ch. V reported optimum",
                         start_distance_m=start_d)
    print("wrote", longjump.optimum_file(args.wobbling, "global"), "and",
          longjump.optimum_file(args.wobbling, "thesis_procedure"))


if __name__ == "__main__":
    main()
