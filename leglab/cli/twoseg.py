"""``leglab twoseg``: the ch. IV two-segment leg with one knee extensor."""
from __future__ import annotations

from leglab.cli.common import RunError, UsageError, number, outcome, outputs, print_result


def add_parser(sub) -> None:
    """Add the subcommand to the ``leglab`` parser's subparsers ``sub``."""
    tsg = sub.add_parser("twoseg", help="thesis ch. IV two-segment leg with one knee extensor")
    tsg.add_argument("--moment-arm", type=number("--moment-arm", 0.0, 0.2, lo_open=True), default=0.0421)
    tsg.add_argument("--alpha0", type=number("--alpha0", 1.0, 90.0, hi_open=True), default=60.0)
    tsg.add_argument("--knee0", type=number("--knee0", 30.0, 180.0, hi_open=True), default=170.0)
    tsg.add_argument("--v0x", type=number("--v0x", 0.0, 50.0, lo_open=True, hi_open=True), default=9.0)
    tsg.add_argument("--v0y", type=number("--v0y", -20.0, 20.0, lo_open=True, hi_open=True), default=-0.4)
    tsg.add_argument("--mass", type=number("--mass", 1.0, 1000.0), default=80.0)
    tsg.add_argument("--png"), tsg.add_argument("--json", action="store_true")
    tsg.set_defaults(func=run)


def run(args) -> int:
    from leglab.analytic import twoseg as tw
    outputs(**{"--png": (args.png, ".png")})
    try:
        r = tw.simulate(moment_arm=args.moment_arm, alpha0_deg=args.alpha0, knee0_deg=args.knee0, v0x=args.v0x,
                        v0y=args.v0y, mass=args.mass)
    except (TypeError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    except RuntimeError as exc:
        raise RunError(str(exc)) from None
    out = {k: r.scalars.get(k) for k in ("distance", "takeoff_angle_deg", "contact_time", "first_peak",
                                         "first_peak_time", "peak_force", "energy_lost", "singular_knee", "f_max")}
    out["work_J"] = tw.work_loops(r)["work"] if r.contact_time else None
    out["outcome"] = "knee fully stretched during contact (singular)" if r.singular_knee else outcome(r, "0.5 s")
    if args.png:
        from leglab.outputs import figures
        out["figure"] = figures.twoseg_figures(r, args.png)
    print_result(out, args.json)
    return 0
