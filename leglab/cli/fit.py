"""``leglab fit``: the two-mass model fitted to a measured GRF."""
from __future__ import annotations

from leglab.cli.common import SPRINGMASS_OPTIONS, RunError, number, print_result, usage_error
from leglab.physics.params import CH2_REFERENCE as REF


def add_parser(sub) -> None:
    """Add the subcommand to the ``leglab`` parser's subparsers ``sub``."""
    ft = sub.add_parser("fit", help="fit the two-mass model to a measured GRF (CSV with columns t, Fx, Fy)")
    ft.add_argument("csv")
    # the ranges are the library's (springmass.validate_inputs), checked by fit before any model run
    ft.add_argument("--mass", type=number("--mass"), required=True, help="body mass (kg; required)")
    ft.add_argument("--v0", type=number("--v0"), required=True, help="horizontal touch-down speed (m/s; required)")
    ft.add_argument("--alpha0", type=number("--alpha0"), required=True,
                    help="angle of attack at touch-down (deg; required)")
    ft.add_argument("--v0y", type=number("--v0y"), default=0.0, help="vertical touch-down velocity (m/s, default 0)")
    ft.add_argument("--leg-length", type=number("--leg-length"), default=REF["leg_length"],
                    help=f"leg length at touch-down (m, default {REF['leg_length']:g})")
    ft.add_argument("--max-evaluations", type=number("--max-evaluations", 1, 100_000, integer=True), default=200,
                    help="largest number of model runs of the fit (default 200)")
    ft.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    ft.set_defaults(func=run)


def run(args) -> int:
    from leglab.analytic import springmass as sm
    try:
        t, fx, fy = sm.read_force_csv(args.csv)
        res = sm.fit(t, fx, fy, mass=args.mass, v0=args.v0, alpha0_deg=args.alpha0, v0y=args.v0y,
                     leg_length=args.leg_length, max_nfev=args.max_evaluations)
    except (OSError, TypeError, ValueError) as exc:
        raise usage_error(exc, SPRINGMASS_OPTIONS) from None
    print_result(res.to_dict(), args.json)
    if not res.converged:
        raise RunError(f"the fit did not converge: {res.message}")
    return 0
