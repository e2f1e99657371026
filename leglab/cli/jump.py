"""``leglab jump``: the thesis ch. V long jump -- simulate, render the mp4 and the GRF figure, summarise."""
from __future__ import annotations

import json
from pathlib import Path

from leglab.cli.common import (
    VIDEO_ONLY,
    RunError,
    UsageError,
    check_file_name,
    jsonable,
    number,
    outcome,
    outputs,
    refuse_inapplicable,
    say,
    table_options,
    table_outputs,
    video_backend,
    video_options,
    write_staged_tables,
)
from leglab.physics.params import GRAVITY

#: the longest flight the video shows by default (s); a long jump's COM is back at take-off height after ~0.5 s
AUTO_FLIGHT_MAX = 1.0


def add_parser(sub) -> None:
    """Add the subcommand to the ``leglab`` parser's subparsers ``sub``."""
    from leglab.physics.params import HEEL_MODES, HEEL_PAD, TOUCHDOWN, TOUCHDOWN_VELOCITY_MODES
    lj = sub.add_parser("jump", help="thesis ch. V long jump: simulate, render mp4 and GRF figure, summarise")
    lj.add_argument("--out", default="jump.mp4", help="mp4 file (default jump.mp4)")
    lj.add_argument("--no-video", action="store_true", help="skip the video")
    lj.add_argument("--figure", help="PNG of Fx, Fy with the peaks (default: --out with .png)")
    lj.add_argument("--wobbling", action="store_true", help="soft-tissue masses on shank and thigh (leglab extension)")
    lj.add_argument("--onsets", help="JSON onset file (as written by 'leglab optimize'); default: a stored optimum")
    lj.add_argument("--optimum", choices=["global", "thesis_procedure"], default="global",
                    help="which stored optimum to jump with when --onsets is not given: the global search's "
                         "(default) or Nelder-Mead with fmins' defaults from the thesis's onsets")
    lj.add_argument("--json", action="store_true", help="print one JSON object")
    lj.add_argument("--heel", choices=list(HEEL_MODES), default=HEEL_PAD["mode"],
                    help=f"heel: the thesis's fixation of the foot angle or a compliant heel pad (default {HEEL_PAD['mode']})")
    lj.add_argument("--touchdown-velocities", choices=list(TOUCHDOWN_VELOCITY_MODES), default=TOUCHDOWN.velocities,
                    help=f"touch-down segment angular velocities (default {TOUCHDOWN.velocities}; docs/provenance.md)")
    video_options(lj)
    lj.add_argument("--flight", type=number("--flight", 0.0, 2.0), default=None,
                    help="seconds of flight shown in the video, 0-2 (default: until the COM is back at its "
                         f"take-off height, at most {AUTO_FLIGHT_MAX:g} s)")
    table_options(lj)
    lj.set_defaults(func=run)


def run(args) -> int:
    from leglab import analysis
    from leglab.util.io import output_set
    video, figure, analysis_png = _check_outputs(args)
    result, jumper = _simulate(args, video)
    stats = analysis.summary(result)
    summary = _summary(args, result, jumper, stats)
    files = [p for p in (video, figure, analysis_png, args.sto, args.mot, args.csv) if p]
    with output_set(files) as staged:   # the video, figures and tables replace the earlier ones as one set
        _write_pictures(args, jumper, result, stats, summary, staged.get(video), staged.get(figure),
                        staged.get(analysis_png))
        tables = write_staged_tables(args, result, staged)
    for key, path in (("video", video), ("figure", figure), ("analysis_figure", analysis_png)):
        if summary.get(key):   # the files' own names, not the staged ones they were written under
            summary[key] = path
    summary.update(tables)
    if args.json:
        print(json.dumps(jsonable(summary), sort_keys=True))
    else:
        _print(args, result, stats, summary)
    return 0


def _with_video(args) -> bool:
    return not args.no_video


#: the options a run may ignore, refused then (issue 35): {option: (applies(args), why not)}
RULES = {**{o: (_with_video, "shapes the video, which --no-video leaves out") for o in (*VIDEO_ONLY, "--flight")},
         "--optimum": (lambda a: not a.onsets, "picks a stored optimum, which --onsets replaces")}


def _check_outputs(args):
    """(video, figure, analysis figure) paths, every output checked before any work."""
    refuse_inapplicable(args, RULES)
    video = None if args.no_video else args.out
    if args.out:   # the figure's default name is derived from it: check it first
        check_file_name("--out", args.out, ".mp4")
    figure = args.figure or (str(Path(args.out).with_suffix(".png")) if args.out else None)
    analysis_png = str(Path(figure).with_name(Path(figure).stem + "_analysis.png")) if figure else None
    outputs(**{"--out": (video, ".mp4"), "--figure": (figure, ".png"), "analysis figure": (analysis_png, ".png"),
                **table_outputs(args, "longjump")})
    if video:
        video_backend()
        from leglab.jumpers import longjump
        from leglab.outputs.render import frame_times
        try:
            # the longest jump simulated: contact up to the jumper's t_max, then the flight shown
            flight_bound = AUTO_FLIGHT_MAX if args.flight is None else args.flight
            frame_times(longjump.LongJumper().t_max + flight_bound, args.fps, args.speed)
        except ValueError as exc:
            raise UsageError(str(exc)) from None
    return video, figure, analysis_png


def _simulate(args, video):
    """The jump (with the flight the video shows) and its jumper; a jump without take-off is a RunError."""
    from leglab.jumpers import longjump
    from leglab.util.errors import InfeasibleTouchdown
    from leglab.util.validate import ArgumentError
    try:  # the inputs: the onset file and the jumper
        onsets = (longjump.load_onsets(args.onsets) if args.onsets
                  else longjump.stored_optimum(args.wobbling, kind=args.optimum))
        jumper = longjump.LongJumper(wobbling=args.wobbling, heel={"mode": args.heel},
                                     touchdown=longjump.make_touchdown(velocities=args.touchdown_velocities))
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    try:  # the given onsets may have no touch-down state in this jumper: the user's input, named
        say(f"simulating the long jump ({'wobbling masses' if args.wobbling else 'rigid'}) ...")
        result = longjump.simulate(onsets, jumper)
        flight = args.flight
        if video and result.distance is not None and flight is None:
            # until the COM is back at its take-off height (the ballistic 2 v_y / g)
            flight = min(max(2.0 * float(result.takeoff_velocity[1]) / GRAVITY, 0.0), AUTO_FLIGHT_MAX)
        if video and result.distance is not None and flight > 0.0:
            result = longjump.simulate(onsets, jumper.with_(flight=flight))
    except (ArgumentError, InfeasibleTouchdown) as exc:
        raise UsageError(str(exc)) from None
    if result.distance is None:
        raise RunError(outcome(result, "0.4 s of contact"))
    return result, jumper


def _summary(args, result, jumper, stats) -> dict:
    from leglab import analysis
    from leglab.jumpers import longjump
    from leglab.optimization import longjump as longjump_opt
    on_bound = longjump_opt.optimum_bounds(result.inputs["onsets"], longjump.preactivation_limits(jumper),
                                           result.contact_time)
    return {
        "distance_m": result.distance, "contact_time_s": result.contact_time,
        "takeoff_angle_deg": result.takeoff_angle_deg, "takeoff_speed_m_s": result.takeoff_speed,
        **{k: stats[k] for k in ("passive_peak_N", "passive_peak_time_s", "active_peak_N", "active_peak_time_s",
                                 "k_act_N_per_m", "stv", "ankle_flexion_deg", "knee_flexion_deg")},
        "preactivation": result.preactivation, "heel_load_intervals_s": analysis.heel_load_intervals(result),
        "passive_fx_fy_ratio": analysis.passive_fx_fy_ratio(result),
        "foot_dy_m": analysis.foot_vertical_displacement(result), "rc_active": stats.get("rc_active_range"),
        "optimum_on_bound": on_bound, "heel": args.heel, "touchdown_velocities": args.touchdown_velocities,
        "wobbling": args.wobbling, "onsets": result.inputs["onsets"], "video": None, "figure": None,
        "analysis_figure": None,
    }


def _write_pictures(args, jumper, result, stats, summary, video, figure, analysis_png) -> None:
    """The video and the two figures, their paths into ``summary``."""
    from leglab.jumpers import longjump
    from leglab.outputs import figures, render
    if video:
        model = longjump.build_model(jumper, display=True)
        ball = model.site("ball").id
        summary["video"] = render.render_video(model, result, video, speed=args.speed, fps=args.fps,
                                               grf_point=lambda m, d: d.site_xpos[ball].copy(), progress=True,
                                               muscles=not args.no_muscles, color_by=args.color_by, panel=args.panel)
    if figure:
        peaks = {"passive": (stats["passive_peak_N"], stats["passive_peak_time_s"]),
                 "active": (stats["active_peak_N"], stats["active_peak_time_s"])}
        stance = result.t <= result.contact_time + 0.005
        summary["figure"] = figures.grf_figure(result, figure, peaks=peaks, t_max=float(result.t[stance][-1]),
                                               title=f"long jump take-off ({'wobbling' if args.wobbling else 'rigid'})")
        summary["analysis_figure"] = figures.longjump_analysis_figure(result, analysis_png)


def _print(args, result, stats, summary) -> None:
    print(f"long jump take-off ({'with' if args.wobbling else 'no'} wobbling masses)")
    print(f"  distance        {result.distance:7.3f} m (from the ball at take-off, ch. IV Eq. A10)")
    print(f"  contact time    {result.contact_time * 1e3:7.1f} ms")
    print(f"  take-off        {result.takeoff_speed:7.3f} m/s at {result.takeoff_angle_deg:.1f} deg")
    for name in ("passive", "active"):
        v, t = stats[f"{name}_peak_N"], stats[f"{name}_peak_time_s"]
        print(f"  {name} peak    " + ("   none" if v is None else f"{v:7.0f} N at {t * 1e3:.1f} ms"))
    if stats["k_act_N_per_m"] is not None:
        print(f"  k_ACT, STV      {stats['k_act_N_per_m'] / 1e3:7.1f} kN/m, {stats['stv'] * 100:.1f} %")
    print(f"  knee, ankle     {stats['knee_flexion_deg']:7.1f} deg, {stats['ankle_flexion_deg']:.1f} deg flexion")
    heel_iv = summary["heel_load_intervals_s"]
    print("  heel loaded     " + (", ".join(f"{a * 1e3:.1f} to {b * 1e3:.1f} ms" for a, b in heel_iv) or "  never"))
    pre = {m: n for m, n in summary["preactivation"].items() if n > 0}
    print("  preactivation   " + (", ".join(f"{m} {n:.3f}" for m, n in pre.items()) or "none"))
    for line in summary["optimum_on_bound"]:
        print(f"  warning: optimum on a bound: {line}")
    for key in ("video", "figure", "analysis_figure", "sto", "mot", "csv"):
        if summary[key]:
            print(f"  {key:15s} {summary[key]}")
    if summary["opensim"]:
        print(f"  {'opensim':15s} {Path(summary['opensim']['model']).parent}")
