"""``leglab optimize``: the long jump's six switch times optimised for distance."""
from __future__ import annotations

import json

from leglab.cli.common import RunError, UsageError, jsonable, number, outputs, refuse_inapplicable, usage_error


def add_parser(sub) -> None:
    """Add the subcommand to the ``leglab`` parser's subparsers ``sub``."""
    from leglab.optimization.engines import ENGINES
    from leglab.optimization.longjump import DEFAULT_EVALUATIONS, METHODS
    op = sub.add_parser("optimize", help="optimise the long jump's six switch times for distance")
    op.add_argument("--method", choices=list(METHODS), default="global",
                    help="global: independent CMA-ES starts in the scaled preactivation/onset variables, each "
                         "polished by Nelder-Mead (default; reproduces the stored optimum); nelder-mead: the "
                         "thesis's procedure (fmins defaults) from --start; cma: CMA-ES from --start")
    op.add_argument("--max-evaluations", type=number("--max-evaluations", 1, 1_000_000, integer=True), default=None,
                    help="simulations allowed in all (default: " +
                         ", ".join(f"{k} {v}" for k, v in DEFAULT_EVALUATIONS.items()) + ")")
    op.add_argument("--starts", type=number("--starts", 1, 1000, integer=True), default=8,
                    help="independent starts of the global search (default 8)")
    op.add_argument("--start", help="onset file to start from (nelder-mead, cma; default: the thesis's reported "
                                    "optimum)")
    op.add_argument("--wobbling", action="store_true", help="optimise the model with wobbling masses (default: rigid)")
    op.add_argument("--seed", type=number("--seed", 0, 2**31 - 2, integer=True), default=0,
                    help="seed of the global search's and CMA-ES's random starts (default 0)")
    op.add_argument("--engine", choices=list(ENGINES), default="planar",
                    help="simulate the search on the compiled planar twin (default; the optimum is then "
                         "re-simulated in MuJoCo, agreement ~1e-13 m), on MuJoCo itself, or on MuJoCo Warp (one "
                         "world per onset set, float32, agreement ~0.1 mm; needs leglab[warp])")
    op.add_argument("--device", help="Warp device of --engine warp: cpu, cuda, cuda:N (default: Warp's default, a "
                                     "GPU where there is one; the CPU device is for checking, not speed)")
    op.add_argument("--out", default="onsets.json", help="where to write the best onsets (JSON)")
    op.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    op.set_defaults(func=run)


#: the options a run may ignore, refused then (issue 35): {option: (applies(args), why not)}
RULES = {"--start": (lambda a: a.method != "global", "is for --method nelder-mead or cma; the global search draws "
                                                      "its own starts"),
         "--starts": (lambda a: a.method == "global", "counts the global search's starts; --method nelder-mead and "
                                                       "cma make one"),
         "--seed": (lambda a: a.method != "nelder-mead", "seeds random draws, and --method nelder-mead makes none"),
         "--device": (lambda a: a.engine == "warp", "is the Warp device of --engine warp")}


def _inputs(args) -> tuple:
    """(jumper, start, budget), checked by the library's rules before any simulation."""
    from leglab.jumpers import longjump
    from leglab.optimization import longjump as longjump_opt
    refuse_inapplicable(args, RULES)
    budget = args.max_evaluations or longjump_opt.DEFAULT_EVALUATIONS[args.method]
    try:
        if args.method == "global":
            longjump_opt.global_budget(budget, args.starts)
        start = longjump.load_onsets(args.start) if args.start else None
    except ValueError as exc:
        raise usage_error(exc, {"budget": "--max-evaluations", "starts": "--starts"}) from None
    return longjump.LongJumper(wobbling=args.wobbling), start, budget


def _engine(args, jumper):
    """The engine's name, or for --engine warp the Warp engine on --device (checked before any simulation)."""
    if args.engine != "warp":
        return args.engine
    from leglab.jumpers.longjump import warp_batch
    if not warp_batch.available():
        raise UsageError(f"--engine warp needs MuJoCo Warp: {warp_batch.INSTALL}")
    import warp as wp
    wp.config.log_level = wp.LOG_WARNING   # leglab's own process: no line per compiled Warp module
    try:
        return warp_batch.WarpBatch(jumper, device=args.device)
    except ValueError as exc:
        raise UsageError(str(exc).replace("device = ", "--device ", 1)) from None


def run(args) -> int:
    from leglab.optimization import longjump as longjump_opt
    from leglab.util.validate import ArgumentError
    outputs(**{"--out": (args.out, ".json")})
    jumper, start, budget = _inputs(args)
    engine = _engine(args, jumper)
    try:
        res = longjump_opt.optimize(jumper, start, method=args.method, budget=budget, progress=True, seed=args.seed,
                                    engine=engine, starts=args.starts)
    except ArgumentError as exc:
        raise UsageError(str(exc)) from None
    except RuntimeError as exc:
        raise RunError(str(exc)) from None
    longjump_opt.save_result(args.out, res, jumper, args.method, args.engine, seed=args.seed)
    best, distance = res.best, res.value
    out = {"distance_m": distance, "onsets": best, "n_evaluations": res.n_evaluations, "method": args.method,
           "file": args.out, "on_bound": res.on_bound, "engine": args.engine, "distances_m": res.distances,
           "agreeing_starts": res.agreeing if args.method == "global" else None,
           "start_distances_m": [v for v, _ in res.starts]}
    if args.json:
        print(json.dumps(jsonable(out), sort_keys=True))
    else:
        print(f"best distance {distance:.4f} m after {res.n_evaluations} simulations ({args.method}, {args.engine}); "
              f"onsets written to {args.out}")
        for name, d in res.distances.items():  # the search's engine, then the reference it was re-simulated in
            print(f"  {name}: {d:.6f} m")
        for m, v in best.items():
            print(f"  {m:4s} {'preactivation %.3f' % -v if v < 0 else f'switch at {v:.4f} s'}")
        if args.method == "global":
            ds = sorted((v for v, _ in res.starts), reverse=True)
            print(f"  {res.agreeing} of {len(ds)} independent starts within 1 mm of the best; start optima (m): "
                  + ", ".join(f"{v:.4f}" for v in ds))
        for line in res.on_bound:
            print(f"  warning: optimum on a bound: {line}")
    return 0
