"""Produce leglab's stored long-jump optimum: CMA-ES from the thesis's reported onsets, then Nelder-Mead.

Usage: python scripts/optimize_longjump.py [--cma-evals 1500] [--nm-evals 600] [--wobbling] [--out FILE]
(default FILE: the model's stored optimum, leglab/data/longjump_optimum[_wobbling].json)
"""
import argparse
import time

from leglab.jumpers import longjump
from leglab.optimization import longjump as longjump_opt
from leglab.physics import params


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cma-evals", type=int, default=1500)
    ap.add_argument("--nm-evals", type=int, default=600)
    ap.add_argument("--wobbling", action="store_true")
    ap.add_argument("--out", default=None)
    ap.add_argument("--se-compliance", type=float, default=1.0,
                    help="SE strain factor (aponeurosis option; params.APONEUROSIS_COMPLIANCE = 2.30)")
    ap.add_argument("--start", default=None, help="onset file to start from (default: the thesis's reported onsets)")
    args = ap.parse_args()
    if args.out is None and args.se_compliance != 1.0:
        ap.error("--se-compliance changes the model: give --out (the stored optima belong to the default model)")
    args.out = args.out or str(longjump.optimum_file(args.wobbling))
    t0 = time.time()
    start = longjump.load_onsets(args.start) if args.start else dict(params.THESIS_OPTIMUM_ONSETS)
    res = longjump_opt.optimize(start, method="cma", max_evaluations=args.cma_evals, wobbling=args.wobbling,
                                      progress=True, se_compliance=args.se_compliance)
    best, jd = res.best, res.value
    print(f"CMA-ES: {jd:.4f} m after {res.n_evaluations} simulations")
    res2 = longjump_opt.optimize(best, method="nelder-mead", max_evaluations=args.nm_evals,
                                        wobbling=args.wobbling, progress=True, se_compliance=args.se_compliance)
    best, jd2 = res2.best, res2.value
    print(f"Nelder-Mead polish: {jd2:.4f} m after {res2.n_evaluations} simulations")
    longjump.save_onsets(args.out, best, distance_m=jd2, method="cma+nelder-mead", on_bound=res2.on_bound,
                         n_evaluations=res.n_evaluations + res2.n_evaluations, wobbling=args.wobbling,
                         se_compliance=args.se_compliance,
                         variant=longjump.DEFAULT_VARIANT, start=args.start or "thesis ch. V reported optimum",
                         wall_time_s=round(time.time() - t0, 1))
    print(f"wrote {args.out}: {best}")
    print("on a bound:", res2.on_bound or "none")


if __name__ == "__main__":
    main()
