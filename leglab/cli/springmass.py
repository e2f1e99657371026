"""``leglab springmass``: one contact of a ch. II spring-mass model."""
from __future__ import annotations

from leglab.cli.common import SPRINGMASS_OPTIONS, number, outcome, outputs, print_result, usage_error
from leglab.physics.params import CH2_REFERENCE as REF


def add_parser(sub) -> None:
    """Add the subcommand to the ``leglab`` parser's subparsers ``sub``."""
    from leglab.analytic.springmass import MODELS as SPRINGMASS_MODELS
    sm = sub.add_parser("springmass", help="thesis ch. II spring-mass models: one contact")
    sm.add_argument("model", choices=list(SPRINGMASS_MODELS))
    # the ranges are the library's (springmass.validate_inputs), checked there and named by the option
    sm.add_argument("--k", type=number("--k"), default=REF["k"],
                    help=f"leg stiffness N/m (default Tab. 1: {REF['k'] / 1e3:g} kN/m)")
    sm.add_argument("--alpha0", type=number("--alpha0"), default=REF["alpha0_deg"],
                    help=f"angle of attack in deg (default {REF['alpha0_deg']:g})")
    sm.add_argument("--v0", type=number("--v0"), default=REF["v0"],
                    help=f"horizontal touch-down speed (m/s, default {REF['v0']:g})")
    sm.add_argument("--v0y", type=number("--v0y"), default=0.0,
                    help="vertical touch-down velocity (m/s, up positive, default 0)")
    sm.add_argument("--mass", type=number("--mass"), default=REF["mass"],
                    help=f"body mass (kg, default {REF['mass']:g})")
    sm.add_argument("--leg-length", type=number("--leg-length"), default=REF["leg_length"],
                    help=f"leg length at touch-down r0 (m, default {REF['leg_length']:g})")
    sm.add_argument("--eps", type=number("--eps"),
                    help="leg lengthening in m/deg (default Tab. 1; 0 for simple)")
    sm.add_argument("--png", help="write a PNG of the ground reaction force here")
    sm.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    sm.set_defaults(func=run)


def run(args) -> int:
    from leglab import analysis
    from leglab.analytic import springmass as sm
    from leglab.outputs import figures
    outputs(**{"--png": (args.png, ".png")})
    try:
        r = sm.simulate(args.model, k=args.k, alpha0_deg=args.alpha0, v0=args.v0, v0y=args.v0y, mass=args.mass,
                        leg_length=args.leg_length, eps=args.eps)
    except (TypeError, ValueError) as exc:
        raise usage_error(exc, SPRINGMASS_OPTIONS) from None
    keys = ("contact_time", "distance", "takeoff_angle_deg", "max_leg_shortening", "peak_force", "passive_peak",
            "passive_peak_time", "active_peak", "active_peak_time", "passive_momentum_share")
    out = {k: r.scalars.get(k) for k in keys if k in r.scalars}
    out["outcome"] = outcome(r, "t_max")
    if args.png:
        peaks = {}
        if r.contact_time:
            passive, active = analysis.grf_peaks(r.t, r.grf[:, 1], r.contact_time)
            peaks = {"passive": (passive.value, passive.time), "active": (active.value, active.time)}
        out["figure"] = figures.grf_figure(r, args.png, title=r.model, peaks=peaks)
    print_result(out, args.json)
    return 0
