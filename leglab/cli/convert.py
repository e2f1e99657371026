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
    cv.add_argument("--overrides", metavar="FILE.json",
                    help="per-muscle values replacing the derived ones, {muscle: {f_max: N, l_opt: m, l_se0: m}} "
                         "(e.g. OpenSim's optimal fibre and tendon slack lengths)")
    cv.add_argument("--tendon", choices=["compliant", "rigid"], default="compliant",
                    help="compliant: the SE (default); rigid: l_CE = l_MTC - L_SE,0, for comparison")
    cv.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    cv.set_defaults(func=run)


def run(args) -> int:
    from leglab import muscles
    from leglab.util.validate import ArgumentError
    outputs(**{"--out": (args.out, ".xml")})
    overrides = _overrides(args.overrides) if args.overrides else None
    try:
        conv = muscles.compliant(args.model, muscles=args.muscles, se_strain=args.se_strain, variant=args.variant,
                                 tendon=args.tendon, overrides=overrides)
    except ArgumentError as exc:
        raise UsageError(str(exc)) from None
    except ValueError as exc:   # MuJoCo could not compile the file: its own message
        raise UsageError(f"{args.model}: {str(exc).strip().splitlines()[0]}") from None
    muscles.write(conv, args.out)
    out = {"file": args.out, "tendon": args.tendon, "se_strain": conv.se_strain, "variant": conv.variant,
           "muscles": {m: {"f_max_N": f, "l_opt_m": lo, "l_se0_m": ls} for m, (f, lo, ls) in conv.parameters.items()}}
    print_result(out, args.json)
    return 0


def _overrides(path) -> dict:
    """The --overrides file: a JSON object of objects of numbers; UsageError naming the file and what is wrong."""
    import json

    from leglab.util.io import read_text
    try:
        data = json.loads(read_text(path, "--overrides file"))
    except ValueError as exc:
        raise UsageError(str(exc) if "--overrides" in str(exc) else f"--overrides file {path!r} is not JSON: {exc}") from None
    if not isinstance(data, dict) or not all(isinstance(v, dict) for v in data.values()):
        raise UsageError(f"--overrides file {path!r} must hold {{muscle: {{f_max, l_opt, l_se0}}}}")
    for name, values in data.items():
        for key, value in values.items():
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise UsageError(f"--overrides file {path!r}: {name}.{key} = {value!r} is not a number")
    return data
