"""``leglab twoseg``: the ch. IV two-segment leg with one knee extensor."""
from __future__ import annotations

from leglab.cli.common import RunError, UsageError, number, outcome, outputs, print_result


def add_parser(sub) -> None:
    """Add the subcommand to the ``leglab`` parser's subparsers ``sub``."""
    tsg = sub.add_parser("twoseg", help="thesis ch. IV two-segment leg with one knee extensor")
    tsg.add_argument("--moment-arm", type=number("--moment-arm", 0.0, 0.2, lo_open=True), default=0.0421,
                     help="patella moment arm r (m, default 0.0421: calibrated to the thesis's 6.3 m)")
    tsg.add_argument("--alpha0", type=number("--alpha0", 1.0, 90.0, hi_open=True), default=60.0,
                     help="angle of attack at touch-down (deg, default 60)")
    tsg.add_argument("--knee0", type=number("--knee0", 30.0, 180.0, hi_open=True), default=170.0,
                     help="knee angle at touch-down (deg, 180 = straight, default 170)")
    tsg.add_argument("--v0x", type=number("--v0x", 0.0, 50.0, lo_open=True, hi_open=True), default=9.0,
                     help="horizontal touch-down speed (m/s, default 9)")
    tsg.add_argument("--v0y", type=number("--v0y", -20.0, 20.0, lo_open=True, hi_open=True), default=-0.4,
                     help="vertical touch-down velocity (m/s, default -0.4)")
    tsg.add_argument("--mass", type=number("--mass", 1.0, 1000.0), default=80.0, help="body mass (kg, default 80)")
    tsg.add_argument("--png", help="write a PNG of ch. IV Figs. 2-4 here")
    tsg.add_argument("--json", action="store_true", help="print one JSON object instead of text")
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
