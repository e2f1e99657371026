"""``leglab threeseg``: the ch. III three-segment spring leg -- tables, bifurcations, maps, hop."""
from __future__ import annotations

import json
import math

from leglab.cli.common import RunError, UsageError, jsonable, number, outputs, print_result, say


def add_parser(sub) -> None:
    """Add the subcommand to the ``leglab`` parser's subparsers ``sub``."""
    ts = sub.add_parser("threeseg", help="thesis ch. III three-segment spring leg: tables, bifurcations, maps, hop")
    ts.add_argument("what", choices=list(WHAT))
    ts.add_argument("--design", default="2:5:5", help="segment ratio foot:shank:thigh (default 2:5:5)")
    ts.add_argument("--nu", type=number("--nu", 0.0, 10.0, lo_open=True), default=2.0,
                    help="torque exponent, (0, 10] (default 2)")
    ts.add_argument("--phi0", type=number("--phi0", 0.0, 180.0, lo_open=True, hi_open=True), default=150.0,
                    help="nominal (ankle) angle in deg (default 150)")
    ts.add_argument("--phi23", type=number("--phi23", 0.0, 180.0, lo_open=True, hi_open=True),
                    help="nominal knee angle in deg for an asymmetric bifurcation")
    ts.add_argument("--step", type=number("--step", 0.5, 20.0), default=5.0,
                    help="grid step of the asymmetric map in deg, 0.5-20 (default 5)")
    ts.add_argument("--png", help="figure file (map, workrange, asymmetric)")
    ts.add_argument("--vx", type=number("--vx", -20.0, 20.0), default=0.0,
                    help="hop: horizontal touch-down velocity (m/s, default 0)")
    ts.add_argument("--vy", type=number("--vy", -20.0, 20.0), default=-1.0,
                    help="hop: vertical touch-down velocity (m/s, default -1)")
    ts.add_argument("--alpha0", type=number("--alpha0", 0.0, 90.0, lo_open=True), default=90.0,
                    help="hop: leg angle to the ground at touch-down (deg)")
    ts.add_argument("--c23", type=number("--c23", 0.0, None, lo_open=True), default=2000.0,
                    help="hop: knee rotational stiffness c23 (N m/rad^nu, default 2000)")
    ts.add_argument("--mass", type=number("--mass", 0.0, None, lo_open=True), default=80.0,
                    help="hop: body mass (kg, default 80)")
    ts.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    ts.set_defaults(func=run)


def _design(text):
    from leglab.analytic.threeseg import LegDesign
    try:
        parts = [float(x) for x in text.split(":")]
        if len(parts) != 3:
            raise ValueError
    except ValueError:
        raise UsageError(f"--design {text!r}: expected three numbers foot:shank:thigh, e.g. 2:5:5") from None
    if not all(math.isfinite(x) and x > 0 for x in parts):
        raise UsageError(f"--design {text!r}: every segment ratio must be a finite number > 0, e.g. 2:5:5")
    try:
        return LegDesign.from_ratio(*parts)
    except ValueError as exc:
        raise UsageError(f"--design {text!r}: {exc}") from None


def _ratio_text(design) -> str:
    """2:5:5 style text of a design's relative segment lengths (smallest integer ratio if there is one)."""
    lam = [design.lambda1, design.lambda2, design.lambda3]
    for scale in range(1, 101):
        r = [x / min(lam) * scale for x in lam]
        if all(abs(v - round(v)) < 1e-6 for v in r):
            return ":".join(str(int(round(v))) for v in r)
    return ":".join(f"{x:.3f}" for x in lam)


FIGURE_DEFAULT = {"map": "threeseg_map.png", "workrange": "threeseg_fig9.png", "asymmetric": "threeseg_fig11.png"}


#: the options each ``threeseg WHAT`` uses (``--json`` always); any other option given is refused, not ignored
USES = {"tables": set(), "bifurcation": {"--design", "--nu", "--phi0", "--phi23"},
        "map": {"--design", "--nu", "--phi0", "--png"}, "workrange": {"--png"},
        "asymmetric": {"--design", "--nu", "--step", "--png"},
        "hop": {"--design", "--nu", "--phi0", "--c23", "--vx", "--vy", "--alpha0", "--mass"}}


def run(args) -> int:
    ignored = sorted(o for o in getattr(args, "given", ()) if o not in USES[args.what] | {"--json"})
    if ignored:
        uses = ", ".join(sorted(USES[args.what])) or "no option but --json"
        raise UsageError(f"{ignored[0]} does not apply to 'threeseg {args.what}', which uses {uses}")
    design = _design(args.design)
    png = args.png or FIGURE_DEFAULT.get(args.what)
    if png:
        outputs(**{"--png": (png, ".png")})
    out: dict = {"design": _ratio_text(design), "lambda": [design.lambda1, design.lambda2, design.lambda3]}
    if args.what in ("workrange", "asymmetric"):
        say(f"computing threeseg {args.what} (this takes a while; progress below) ...")
    try:
        out.update(WHAT[args.what](args, design, png))
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    except RuntimeError as exc:
        raise RunError(str(exc)) from None
    if args.json:
        print(json.dumps(jsonable(out), sort_keys=True))
    elif args.what == "tables":
        _print_tables(out)
    else:
        print_result(out, False)
    return 0


def _tables(args, design, png) -> dict:
    from leglab.analytic import threeseg as ts
    return {"tab1": [{"lambda2_over_lambda1": k, "phi23_crit_deg": a, "phi12_ref_deg": b}
                     for k in (1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 10.0) for a, b in [ts.knee_critical_angle(k)]],
            "tab2": [{"nu": nu, "lambda2_crit": c[0], "phi_b_crit_deg": c[1], "phi_0_crit_deg": c[2]}
                     for nu in (0.5, 1.0, 1.5, 2.0, 2.5) for c in [ts.critical_nominal_angle(nu)]]}


def _bifurcation(args, design, png) -> dict:
    from leglab.analytic import threeseg as ts
    pb = ts.symmetric_bifurcation(args.phi0, design.lambda2, args.nu)
    dphi, dlam = ts.symmetric_working_range(args.phi0, design.lambda2, args.nu)
    out = dict(phi0_deg=args.phi0, nu=args.nu, phi_b_deg=pb, working_range_deg=dphi, working_range_lambda=dlam)
    if args.phi23 is not None:
        out["asymmetric"] = ts.asymmetric_working_range(design, args.phi0, args.phi23, args.nu)
    return out


def _map(args, design, png) -> dict:
    import math

    from leglab.analytic import threeseg as ts
    from leglab.outputs import figures
    if args.phi0 <= 10.0:   # the map draws paths from phi0 and from 10 deg below it (in each joint)
        raise UsageError(f"--phi0 = {args.phi0:g} is out of range for the map, which also starts paths "
                         "10° below it; expected a number in (10, 180)")
    springs = [ts.Springs(math.radians(a), math.radians(b), design.r_lambda, args.nu)
               for a, b in ((args.phi0 - 10, args.phi0), (args.phi0, args.phi0), (args.phi0, args.phi0 - 10))]
    return {"figure": figures.threeseg_configuration_map(design, springs, png, title=f"{args.design}, nu = {args.nu:g}")}


def _workrange(args, design, png) -> dict:
    import numpy as np

    from leglab.outputs import figures
    grid = np.linspace(0.2, 0.49, 12)
    data = figures.threeseg_working_range_curves(grid, (1.0, 1.5, 2.0, 3.0), png, progress=True)
    return {"fig9": {f"nu={nu:g}": {"lambda2": grid.tolist(), **{k: list(v) for k, v in rows.items()}}
                     for nu, rows in data.items()}, "figure": png}


def _asymmetric(args, design, png) -> dict:
    import numpy as np

    from leglab.analytic import threeseg as ts
    from leglab.outputs import figures
    g12 = np.arange(60.0, 176.0, args.step)
    g23 = np.arange(60.0, 176.0, args.step)
    maps = ts.working_range_map(design, args.nu, g12, g23, progress=True)
    i, j = np.unravel_index(np.nanargmax(maps["dlambda"]), maps["dlambda"].shape)
    return {"optimum": {"phi12_0_deg": g12[j], "phi23_0_deg": g23[i], "dlambda": maps["dlambda"][i, j],
                        "r_c": maps["r_c"][i, j]},
            "figure": figures.threeseg_asymmetric_maps(g12, g23, maps, png, title=f"{args.design}, nu = {args.nu:g}")}


def _hop(args, design, png) -> dict:
    from leglab.analytic import threeseg as ts
    setup = ts.HopSetup(design=design, springs=ts.Springs.symmetric(design, args.phi0, nu=args.nu, c23=args.c23),
                        v0=(args.vx, args.vy), alpha0_deg=args.alpha0, mass=args.mass)
    r = ts.simulate(setup)
    e = r.energy
    return dict(contact_time_s=r.contact_time, takeoff_velocity=r.takeoff_velocity,
                max_leg_shortening_m=r.max_leg_shortening, peak_force_N=r.peak_force,
                energy_drift_rel=float((e.max() - e.min()) / e[0]),
                outcome="take-off" if r.contact_time else "no take-off within 1 s (the mass stays on the leg)")


#: what ``threeseg WHAT`` computes: each returns the fields it adds to the output
WHAT = {"tables": _tables, "bifurcation": _bifurcation, "map": _map, "workrange": _workrange,
        "asymmetric": _asymmetric, "hop": _hop}


def _print_tables(out) -> None:
    print("Tab. 1  lambda2/lambda1  phi23,Crit  phi12,Ref")
    for row in out["tab1"]:
        print(f"        {row['lambda2_over_lambda1']:8.2f}   {row['phi23_crit_deg']:7.1f}    {row['phi12_ref_deg']:6.1f}")
    print("Tab. 2  nu   lambda2,Crit  phi_B,Crit  phi_0,Crit")
    for row in out["tab2"]:
        print(f"        {row['nu']:3.1f}  {row['lambda2_crit']:8.3f}   {row['phi_b_crit_deg']:8.1f}   "
              f"{row['phi_0_crit_deg']:8.1f}")
