"""``leglab convert``: an MJCF's MuJoCo muscles replaced by leglab's compliant-tendon MTCs (:mod:`leglab.muscles`)."""
from __future__ import annotations

from leglab.cli.common import UsageError, number, outputs, print_result


def add_parser(sub) -> None:
    """Add the subcommand to the ``leglab`` parser's subparsers ``sub``."""
    from leglab.physics.params import VARIANTS
    cv = sub.add_parser("convert", help="replace an MJCF's MuJoCo muscles by leglab's compliant-tendon MTCs")
    cv.add_argument("model", help="the MJCF file (e.g. one of MyoSuite's)")
    cv.add_argument("--out", required=True, help="the converted MJCF (.xml; load it with leglab.muscles.load)")
    cv.add_argument("--muscles", nargs="+", metavar="NAME", help="convert only these actuators (default all muscles)")
    cv.add_argument("--se-strain", type=number("--se-strain", 0.0, 0.2, lo_open=True), default=0.04,
                    help="SE strain at F_MAX, (0, 0.2] (default 0.04, VSB)")
    cv.add_argument("--variant", choices=list(VARIANTS), default="casius2013",
                    help="VSB constants of the muscle law (default casius2013)")
    cv.add_argument("--tendon", choices=["compliant", "rigid"], default="compliant",
                    help="compliant: the SE (default); rigid: l_CE = l_MTC - L_SE,0, for comparison")
    cv.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    cv.set_defaults(func=run)


def run(args) -> int:
    from leglab import muscles
    from leglab.util.validate import ArgumentError
    outputs(**{"--out": (args.out, ".xml")})
    try:
        conv = muscles.compliant(args.model, muscles=args.muscles, se_strain=args.se_strain, variant=args.variant,
                                     tendon=args.tendon)
    except ArgumentError as exc:
        raise UsageError(str(exc)) from None
    except ValueError as exc:   # MuJoCo could not compile the file: its own message
        raise UsageError(f"{args.model}: {str(exc).strip().splitlines()[0]}") from None
    muscles.write(conv, args.out)
    out = {"file": args.out, "tendon": args.tendon, "se_strain": conv.se_strain, "variant": conv.variant,
           "muscles": {m: {"f_max_N": f, "l_opt_m": lo, "l_se0_m": ls} for m, (f, lo, ls) in conv.parameters.items()}}
    print_result(out, args.json)
    return 0
