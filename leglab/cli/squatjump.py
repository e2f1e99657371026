"""``leglab squatjump``: the Van Soest & Bobbert squat jump -- simulate, render, summarise."""
from __future__ import annotations

import json
from pathlib import Path

from leglab.cli.common import (
    VIDEO_ONLY,
    UsageError,
    load_onsets,
    number,
    outputs,
    refuse_inapplicable,
    say,
    table_options,
    table_outputs,
    video_backend,
    video_options,
    write_staged_tables,
)


def add_parser(sub) -> None:
    """Add the subcommand to the ``leglab`` parser's subparsers ``sub``."""
    from leglab.physics.params import REFERENCE_INPUTS, VARIANTS
    sj = sub.add_parser("squatjump", help="Van Soest & Bobbert squat jump: simulate, render, summarise")
    sj.add_argument("--out", help="write an mp4 of the jump here (off-screen EGL rendering)")
    sj.add_argument("--figure", help="write a PNG of the ground reaction force here")
    sj.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    sj.add_argument("--reference", default="casius2013", choices=list(REFERENCE_INPUTS),
                    help="published inputs to start from (default casius2013)")
    sj.add_argument("--variant", choices=list(VARIANTS), help="muscle variant")
    sj.add_argument("--onsets", help="JSON file with switch times {muscle: s} (or {'onsets': {...}})")
    sj.add_argument("--static-start", action="store_true", help="compute STIM0/l_CE0 from the static equilibrium")
    sj.add_argument("--t-end", type=number("--t-end", 0.0, 5.0, lo_open=True), default=0.6,
                    help="simulated time in s, (0, 5] (default 0.6)")
    video_options(sj)
    table_options(sj)
    sj.set_defaults(func=run)


def run(args) -> int:
    from leglab.jumpers import squatjump
    from leglab.outputs import figures, render
    from leglab.util.io import output_set
    from leglab.util.validate import ArgumentError
    _check_outputs(args)
    kwargs = _inputs(args)
    say(f"simulating the squat jump ({kwargs['variant']}) ...")
    try:
        result = squatjump.simulate(**kwargs, t_end=args.t_end)
    except ArgumentError as exc:  # the inputs (a failing simulation is not a usage error)
        raise UsageError(str(exc)) from None
    summary = result.to_dict()
    summary["video"] = None
    summary["figure"] = None
    files = [p for p in (args.out, args.figure, args.sto, args.mot, args.csv) if p]
    with output_set(files) as staged:   # the video, the figure and the tables replace the earlier ones as one set
        if args.out:
            model = squatjump.build_model(kwargs["variant"], kwargs["segments"], display=True)
            render.render_video(model, result, staged[args.out], speed=args.speed, fps=args.fps, progress=True,
                                muscles=not args.no_muscles, color_by=args.color_by, panel=args.panel)
            summary["video"] = args.out
        if args.figure:
            figures.grf_figure(result, staged[args.figure], title="squat jump",
                               peaks={"peak Fy": (result.peak_grf_y, result.peak_grf_y_time)})
            summary["figure"] = args.figure
        summary.update(write_staged_tables(args, result, staged))
    if args.json:
        print(json.dumps(summary, sort_keys=True))
    else:
        _print(args, kwargs, result, summary)
    return 0


#: the options a run may ignore, refused then (issue 35): {option: (applies(args), why not)}
RULES = {o: (lambda a: bool(a.out), "shapes the video, which only --out writes") for o in VIDEO_ONLY}


def _check_outputs(args) -> None:
    from leglab.outputs import render
    refuse_inapplicable(args, RULES)
    outputs(**{"--out": (args.out, ".mp4"), "--figure": (args.figure, ".png"), **table_outputs(args, "squatjump")})
    if args.out:
        video_backend()
        try:   # every frame cap before the simulation: the video shows t_end seconds
            render.frame_times(args.t_end, args.fps, args.speed)
        except ValueError as exc:
            raise UsageError(str(exc)) from None


def _inputs(args) -> dict:
    from leglab.jumpers import squatjump
    kwargs = squatjump.reference_inputs(args.reference)
    kwargs.update(variant=args.variant or kwargs["variant"])
    if args.onsets:
        kwargs["onsets"] = load_onsets(args.onsets)
    if args.static_start:
        kwargs.pop("stim0"), kwargs.pop("lce0")
    return kwargs


def _print(args, kwargs, result, summary) -> None:
    print(f"squat jump ({kwargs['variant']}, segment set {kwargs['segments']}, posture {kwargs['posture']})")
    if result.takeoff_time is None:
        print(f"  no take-off before t = {args.t_end} s")
    else:
        print(f"  take-off        {result.takeoff_time * 1e3:8.1f} ms")
        print(f"  take-off COM y  {result.takeoff_com[1]:8.4f} m, v_y {result.takeoff_velocity[1]:.4f} m/s")
        print(f"  apex height     {result.apex_height:8.4f} m (COM above the toe level)")
    print(f"  peak Fy         {result.peak_grf_y:8.1f} N at {result.peak_grf_y_time * 1e3:.1f} ms")
    if result.scalars.get("limit_active_in_stance"):
        print("  warning: a joint reached its range limit before take-off (the joint stops carried load); the "
              "jump is not a muscle-driven one")
    for key in ("video", "figure", "sto", "mot", "csv"):
        if summary[key]:
            print(f"  {key:15s} {summary[key]}")
    if summary["opensim"]:
        print(f"  {'opensim':15s} {Path(summary['opensim']['model']).parent}")
