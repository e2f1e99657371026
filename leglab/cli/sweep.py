"""``leglab sweep``: angle of attack x stiffness sweep of a ch. II model (Fig. 5)."""
from __future__ import annotations

from leglab.cli.common import (
    SPRINGMASS_OPTIONS,
    UsageError,
    number,
    outputs,
    print_result,
    refuse_inapplicable,
    usage_error,
)
from leglab.physics.params import CH2_REFERENCE as REF

#: the sweep's options by the library parameter they set (its grid's ends set alpha0_deg and k)
OPTIONS = {**SPRINGMASS_OPTIONS, "alpha0_deg": "--alpha-min/--alpha-max", "k": "--k-min/--k-max",
           "max_lengthening": "--max-lengthening"}


def add_parser(sub) -> None:
    """Add the subcommand to the ``leglab`` parser's subparsers ``sub``."""
    from leglab.analytic.springmass import MODELS as SPRINGMASS_MODELS
    sw = sub.add_parser("sweep", help="angle of attack x stiffness sweep of a ch. II model (Fig. 5)")
    sw.add_argument("model", choices=list(SPRINGMASS_MODELS))
    sw.add_argument("--n", type=number("--n", 2, 400, integer=True), default=40,
                    help="grid points per axis, 2-400 (default 40)")
    # the grid's ranges are the library's (springmass.validate_inputs), checked before any work
    sw.add_argument("--alpha-min", type=number("--alpha-min"), default=30.0,
                    help="smallest angle of attack (deg, default 30)")
    sw.add_argument("--alpha-max", type=number("--alpha-max"), default=85.0,
                    help="largest angle of attack (deg, default 85)")
    sw.add_argument("--k-min", type=number("--k-min"), default=4e3,
                    help="smallest leg stiffness (N/m, default 4000)")
    sw.add_argument("--k-max", type=number("--k-max"), default=40e3,
                    help="largest leg stiffness (N/m, default 40000)")
    sw.add_argument("--v0", type=number("--v0"), default=REF["v0"],
                    help=f"horizontal touch-down speed (m/s, default {REF['v0']:g})")
    sw.add_argument("--max-lengthening", type=_lengthening, default=None,
                    help="the most the relaxed leg lengthens (m; default unbounded, Eq. 2); 'straight' bounds it by "
                         "the Tab. 1 jump's take-off lengthening (ch. II Discussion: a completely straight leg)")
    sw.add_argument("--workers", type=number("--workers", 1, 64, integer=True), default=1,
                    help="processes, 1-64 (default 1)")
    sw.add_argument("--png", default="sweep.png", help="figure of the three grids (default sweep.png)")
    sw.add_argument("--npz", default="sweep.npz", help="the grids as NumPy arrays (default sweep.npz)")
    sw.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    sw.set_defaults(func=run)


def _lengthening(text):
    """argparse type of --max-lengthening: 'straight' or a number (m)."""
    return "straight" if text == "straight" else number("--max-lengthening")(text)


#: the options a run may ignore, refused then (issue 35): {option: (applies(args), why not)}
RULES = {"--max-lengthening": (lambda a: a.model != "simple", "bounds the leg's lengthening, and the simple model "
                                                                "has none (eps = 0)")}


def run(args) -> int:
    import numpy as np

    from leglab.analytic import springmass as sm
    refuse_inapplicable(args, RULES)
    outputs(**{"--png": (args.png, ".png"), "--npz": (args.npz, ".npz")})
    if args.alpha_min >= args.alpha_max or args.k_min >= args.k_max:
        raise UsageError(f"sweep ranges must be increasing: --alpha-min {args.alpha_min} < --alpha-max "
                         f"{args.alpha_max}, --k-min {args.k_min} < --k-max {args.k_max}")
    alphas = np.linspace(args.alpha_min, args.alpha_max, args.n)
    ks = np.linspace(args.k_min, args.k_max, args.n)
    executor = None
    if args.workers > 1:
        from concurrent.futures import ProcessPoolExecutor

        from leglab.util.parallel import quiet_worker
        executor = ProcessPoolExecutor(args.workers, initializer=quiet_worker)
    try:
        bound = sm.reference_lengthening() if args.max_lengthening == "straight" else args.max_lengthening
        s = sm.sweep(args.model, alpha0_deg=alphas, k=ks, v0=args.v0, executor=executor, progress=True,
                     max_lengthening=bound)
    except (TypeError, ValueError) as exc:
        raise usage_error(exc, OPTIONS) from None
    finally:
        if executor:
            executor.shutdown()
    from leglab.outputs import figures
    from leglab.util.io import output_set
    with output_set([p for p in (args.npz, args.png) if p]) as staged:   # the grids and their figure as one set
        if args.npz:
            s.save(staged[args.npz])
        if args.png:
            figures.sweep_figure(s, staged[args.png])
    files = {k: v for k, v in (("npz", args.npz), ("png", args.png)) if v}
    print_result({"optimum": s.optimum, "minimal_stiffness_99_N_per_m": s.minimal_stiffness, **files}, args.json)
    return 0
