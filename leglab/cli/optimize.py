"""``leglab optimize``: the long jump's six switch times optimised for distance."""
from __future__ import annotations

import json

from leglab.cli.common import RunError, UsageError, jsonable, number, outputs


def add_parser(sub) -> None:
    """Add the subcommand to the ``leglab`` parser's subparsers ``sub``."""
    from leglab.optimization.search import METHODS
    from leglab.twins.planar import ENGINES
    op = sub.add_parser("optimize", help="optimise the long jump's six switch times for distance")
    op.add_argument("--method", choices=list(METHODS), default="nelder-mead")
    op.add_argument("--max-evaluations", type=number("--max-evaluations", 1, 100_000, integer=True), default=400)
    op.add_argument("--start", help="onset file to start from (default: the thesis's reported optimum)")
    op.add_argument("--wobbling", action="store_true")
    op.add_argument("--seed", type=number("--seed", 0, 2**31 - 2, integer=True), default=0)
    op.add_argument("--engine", choices=list(ENGINES), default="mujoco",
                    help="simulate the search on MuJoCo or on the compiled planar twin (the optimum is then "
                         "re-simulated in MuJoCo; default mujoco)")
    op.add_argument("--out", default="onsets.json", help="where to write the best onsets (JSON)")
    op.add_argument("--json", action="store_true")
    op.set_defaults(func=run)


def run(args) -> int:
    from leglab.jumpers import longjump
    from leglab.optimization import longjump as longjump_opt
    outputs(**{"--out": (args.out, ".json")})
    try:
        start = longjump.load_onsets(args.start) if args.start else None
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    try:
        res = longjump_opt.optimize(start, method=args.method, wobbling=args.wobbling,
                                                max_evaluations=args.max_evaluations, progress=True,
                                                out=args.out, seed=args.seed, engine=args.engine)
        best, distance = res.best, res.value
    except ValueError as exc:
        raise RunError(str(exc)) from None
    out = {"distance_m": distance, "onsets": best, "n_evaluations": res.n_evaluations, "method": args.method,
           "file": args.out, "on_bound": res.on_bound, "engine": args.engine, "distances_m": res.distances}
    if args.json:
        print(json.dumps(jsonable(out), sort_keys=True))
    else:
        print(f"best distance {distance:.4f} m after {res.n_evaluations} simulations ({args.method}, {args.engine}); "
              f"onsets written to {args.out}")
        if args.engine == "planar":
            print(f"  planar twin {res.distances['planar']:.6f} m, re-simulated in MuJoCo {res.distances['mujoco']:.6f} m")
        for m, v in best.items():
            print(f"  {m:4s} {'preactivation %.3f' % -v if v < 0 else f'switch at {v:.4f} s'}")
        for line in res.on_bound:
            print(f"  warning: optimum on a bound: {line}")
    return 0
