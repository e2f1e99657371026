"""``leglab springmass``: one contact of a ch. II spring-mass model."""
from __future__ import annotations

from leglab.cli.common import UsageError, number, outcome, outputs, print_result


def add_parser(sub) -> None:
    """Add the subcommand to the ``leglab`` parser's subparsers ``sub``."""
    from leglab.analytic.springmass import MODELS as SPRINGMASS_MODELS
    sm = sub.add_parser("springmass", help="thesis ch. II spring-mass models: one contact")
    sm.add_argument("model", choices=list(SPRINGMASS_MODELS))
    sm.add_argument("--k", type=number("--k", 0.0, 1e7, lo_open=True), default=14.6e3,
                    help="leg stiffness N/m (default Tab. 1: 14.6 kN/m)")
    sm.add_argument("--alpha0", type=number("--alpha0", 0.0, 90.0, lo_open=True, hi_open=True), default=61.0,
                    help="angle of attack in deg")
    sm.add_argument("--v0", type=number("--v0", 0.0, 50.0, lo_open=True, hi_open=True), default=8.2,
                    help="horizontal touch-down speed (m/s, default 8.2)")
    sm.add_argument("--v0y", type=number("--v0y", -20.0, 20.0, lo_open=True, hi_open=True), default=0.0,
                    help="vertical touch-down velocity (m/s, up positive, default 0)")
    sm.add_argument("--mass", type=number("--mass", 1.0, 1000.0), default=75.0, help="body mass (kg, default 75)")
    sm.add_argument("--leg-length", type=number("--leg-length", 0.1, 10.0, hi_open=True), default=1.19,
                    help="leg length at touch-down r0 (m, default 1.19)")
    sm.add_argument("--eps", type=number("--eps", -0.05, 0.05, lo_open=True, hi_open=True),
                    help="leg lengthening in m/deg (default Tab. 1; 0 for simple)")
    sm.add_argument("--png", help="write a PNG of the ground reaction force here")
    sm.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    sm.set_defaults(func=run)


def run(args) -> int:
    from leglab import analysis
    from leglab.analytic import springmass as sm
    from leglab.outputs import render
    outputs(**{"--png": (args.png, ".png")})
    try:
        r = sm.simulate(args.model, k=args.k, alpha0_deg=args.alpha0, v0=args.v0, v0y=args.v0y, mass=args.mass,
                        leg_length=args.leg_length, eps=args.eps)
    except (TypeError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    keys = ("contact_time", "distance", "takeoff_angle_deg", "max_leg_shortening", "peak_force", "passive_peak",
            "passive_peak_time", "active_peak", "active_peak_time", "passive_momentum_share")
    out = {k: r.scalars.get(k) for k in keys if k in r.scalars}
    out["outcome"] = outcome(r, "t_max")
    if args.png:
        peaks = {}
        if r.contact_time:
            passive, active = analysis.grf_peaks(r.t, r.grf[:, 1], r.contact_time)
            peaks = {"passive": (passive.value, passive.time), "active": (active.value, active.time)}
        out["figure"] = render.grf_figure(r, args.png, title=r.model, peaks=peaks)
    print_result(out, args.json)
    return 0
