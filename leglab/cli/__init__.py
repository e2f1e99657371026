"""Command line: argument parsing and printing only; the physics lives in the model modules.

Errors: one line on stderr, ``leglab: error: <what>, <value>, <valid range>``; exit code 2 for bad usage
(checked before any work starts), 1 for a failure during the run, 130 after Ctrl-C, 143 after SIGTERM
(temporary files removed, earlier outputs untouched); ``--debug`` shows the traceback instead.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")  # headless rendering unless the user chose a backend

GL_BACKENDS = ("egl", "osmesa", "glfw")


class UsageError(Exception):
    """Bad command-line input (exit code 2)."""


class RunError(Exception):
    """A failure during the run (exit code 1)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line instead of argparse's usage block
        import re
        raise UsageError(re.sub(r"^argument [^:]+: (?=-)", "", message))  # our range messages name the option


def _number(name, lo=None, hi=None, *, lo_open=False, hi_open=False, integer=False):
    """argparse type: a finite number within a range (``validate.number`` on the parsed value)."""
    def parse(text):
        from leglab.util.validate import number
        try:
            value = int(text) if integer else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} = {text!r} is not {'an integer' if integer else 'a number'}")
        try:
            return number(name, value, lo, hi, lo_open=lo_open, hi_open=hi_open, integer=integer)
        except (TypeError, ValueError) as exc:
            raise argparse.ArgumentTypeError(str(exc))
    parse.__name__ = name
    return parse


def _load_onsets(path):
    from leglab.util.io import read_text
    from leglab.physics.params import MUSCLES
    from leglab.physics.stimulation import check_onsets
    try:
        obj = json.loads(read_text(path, "onset file"))
    except json.JSONDecodeError as exc:
        raise UsageError(f"onset file {path!r} is not valid JSON ({exc})") from None
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    onsets = obj.get("onsets", obj) if isinstance(obj, dict) else obj
    try:
        return check_onsets(onsets, MUSCLES)
    except ValueError as exc:
        raise UsageError(f"onset file {path!r}: {exc}") from None


def _outputs(**named):
    """Check output files before any work: writable, distinct, and named for the format leglab writes.

    ``named``: option -> (path or None, required suffix).  Returns the resolved paths.
    """
    from leglab.util.io import check_writable
    seen = {}
    for option, (path, suffix) in named.items():
        if not path:
            continue
        if Path(path).suffix.lower() != suffix:
            raise UsageError(f"{option} {path!r} must end in {suffix} (leglab writes {suffix[1:].upper()} there)")
        try:
            resolved = check_writable(path).resolve()
        except ValueError as exc:
            raise UsageError(str(exc)) from None
        if resolved in seen:
            raise UsageError(f"{option} {path!r} is the same file as {seen[resolved]}; give them different names")
        seen[resolved] = option
    return {o: p for o, (p, _) in named.items()}


def _video_backend():
    """Before simulating: check that off-screen rendering works with the chosen MUJOCO_GL."""
    from leglab.outputs import render
    try:
        render.check_backend()
    except RuntimeError as exc:
        raise UsageError(str(exc)) from None


def _say(msg):
    """Progress and warnings on stderr (so that --json output stays clean)."""
    print(msg, file=sys.stderr, flush=True)


def _squatjump(args) -> int:
    from leglab.outputs import render
    from leglab.jumpers import squatjump
    _outputs(**{"--out": (args.out, ".mp4"), "--figure": (args.figure, ".png"), **_table_outputs(args)})
    if args.out:
        _video_backend()
    kwargs = squatjump.reference_inputs(args.reference)
    kwargs.update(variant=args.variant or kwargs["variant"])
    if args.onsets:
        kwargs["onsets"] = _load_onsets(args.onsets)
    if args.static_start:
        kwargs.pop("stim0"), kwargs.pop("lce0")
    _say(f"simulating the squat jump ({kwargs['variant']}) ...")
    try:
        result = squatjump.simulate(**kwargs, t_end=args.t_end)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    summary = result.to_dict()
    summary["video"] = None
    summary["figure"] = None
    if args.out:
        model = squatjump.build_model(kwargs["variant"], kwargs["segments"])
        summary["video"] = render.render_video(model, result, args.out, speed=args.speed, fps=args.fps, progress=True,
                                               muscles=not args.no_muscles, color_by=args.color_by, panel=args.panel)
    if args.figure:
        summary["figure"] = render.grf_figure(result, args.figure, title="squat jump",
                                              peaks={"peak Fy": (result.peak_grf_y, result.peak_grf_y_time)})
    summary.update(_write_tables(args, result))
    if args.json:
        print(json.dumps(summary, sort_keys=True))
    else:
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
    return 0


def _table_outputs(args) -> dict:
    return {"--sto": (args.sto, ".sto"), "--mot": (args.mot, ".mot"), "--csv": (args.csv, ".csv")}


def _write_tables(args, result) -> dict:
    """Write the OpenSim Storage / motion / CSV tables asked for; {kind: path or None}."""
    from leglab.outputs import export
    out = {"sto": None, "mot": None, "csv": None}
    if args.sto:
        out["sto"] = str(export.write_storage(result, args.sto, "states"))
    if args.mot:
        out["mot"] = str(export.write_storage(result, args.mot, "motion"))
    if args.csv:
        out["csv"] = str(export.write_csv(result, args.csv))
    return out


def _jump(args) -> int:
    from leglab.studies import analysis
    from leglab.jumpers import longjump
    from leglab.outputs import render
    video = None if args.no_video else args.out
    figure = args.figure or (str(Path(args.out).with_suffix(".png")) if args.out else None)
    analysis_png = str(Path(figure).with_name(Path(figure).stem + "_analysis.png")) if figure else None
    _outputs(**{"--out": (video, ".mp4"), "--figure": (figure, ".png"), "analysis figure": (analysis_png, ".png"),
                **_table_outputs(args)})
    if video:
        _video_backend()
        from leglab.outputs.render import frame_times
        try:
            frame_times(0.5, args.fps, args.speed)  # a typical jump's length: fails on a frame count out of range
        except ValueError as exc:
            raise UsageError(str(exc)) from None
    try:
        onsets = longjump.load_onsets(args.onsets) if args.onsets else None
        heel = {"mode": args.heel}
        td = longjump.make_touchdown(velocities=args.touchdown_velocities)
        _say(f"simulating the long jump ({'wobbling masses' if args.wobbling else 'rigid'}) ...")
        result = longjump.simulate(onsets, wobbling=args.wobbling, flight=args.flight if video else 0.0, heel=heel,
                                   touchdown=td)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if result.distance is None:
        raise RunError("no take-off within 0.4 s of contact")
    stats = analysis.summary(result)
    setup = longjump.LongJumpSetup(dict(result.inputs["onsets"]), args.wobbling, touchdown=td, heel=heel)
    on_bound = longjump.optimum_bounds(setup.onsets, longjump.preactivation_limits(setup), result.contact_time)
    summary = {
        "distance_m": result.distance, "contact_time_s": result.contact_time,
        "takeoff_angle_deg": result.takeoff_angle_deg, "takeoff_speed_m_s": result.takeoff_speed,
        **{k: stats[k] for k in ("passive_peak_N", "passive_peak_time_s", "active_peak_N", "active_peak_time_s",
                                 "k_act_N_per_m", "stv", "ankle_flexion_deg", "knee_flexion_deg")},
        "preactivation": result.scalars["preactivation"], "heel_load_interval_s": analysis.heel_load_interval(result),
        "passive_fx_fy_ratio": analysis.passive_fx_fy_ratio(result),
        "foot_dy_m": analysis.foot_vertical_displacement(result), "rc_active": stats.get("rc_active_range"),
        "optimum_on_bound": on_bound, "heel": args.heel, "touchdown_velocities": args.touchdown_velocities,
        "wobbling": args.wobbling, "onsets": result.inputs["onsets"], "video": None, "figure": None,
        "analysis_figure": None,
    }
    if video:
        model = longjump.build_model(wobbling=args.wobbling, heel=heel)
        ball = model.site("ball").id
        summary["video"] = render.render_video(model, result, video, speed=args.speed, fps=args.fps,
                                               grf_point=lambda m, d: d.site_xpos[ball].copy(), progress=True,
                                               muscles=not args.no_muscles, color_by=args.color_by, panel=args.panel)
    if figure:
        peaks = {"passive": (stats["passive_peak_N"], stats["passive_peak_time_s"]),
                 "active": (stats["active_peak_N"], stats["active_peak_time_s"])}
        stance = result.t <= result.contact_time + 0.005
        summary["figure"] = render.grf_figure(result, figure, peaks=peaks, t_max=float(result.t[stance][-1]),
                                              title=f"long jump take-off ({'wobbling' if args.wobbling else 'rigid'})")
        from leglab.outputs import figures
        summary["analysis_figure"] = figures.longjump_analysis_figure(result, analysis_png)
    summary.update(_write_tables(args, result))
    if args.json:
        print(json.dumps(_jsonable(summary), sort_keys=True))
    else:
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
        heel_iv = summary["heel_load_interval_s"]
        print("  heel loaded     " + ("  never" if heel_iv is None else
                                      f"{heel_iv[0] * 1e3:7.1f} to {heel_iv[1] * 1e3:.1f} ms"))
        pre = {m: n for m, n in summary["preactivation"].items() if n > 0}
        print("  preactivation   " + (", ".join(f"{m} {n:.3f}" for m, n in pre.items()) or "none"))
        for line in on_bound:
            print(f"  warning: optimum on a bound: {line}")
        for key in ("video", "figure", "analysis_figure", "sto", "mot", "csv"):
            if summary[key]:
                print(f"  {key:15s} {summary[key]}")
    return 0


def _optimize(args) -> int:
    from leglab.jumpers import longjump
    _outputs(**{"--out": (args.out, ".json")})
    try:
        start = longjump.load_onsets(args.start) if args.start else None
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    try:
        best, distance, res = longjump.optimize(start, method=args.method, wobbling=args.wobbling,
                                                max_evaluations=args.max_evaluations, progress=True,
                                                out=args.out, seed=args.seed, engine=args.engine)
    except ValueError as exc:
        raise RunError(str(exc)) from None
    out = {"distance_m": distance, "onsets": best, "n_evaluations": res.n_evaluations, "method": args.method,
           "file": args.out, "on_bound": res.on_bound, "engine": args.engine, "distances_m": res.distances}
    if args.json:
        print(json.dumps(_jsonable(out), sort_keys=True))
    else:
        print(f"best distance {distance:.4f} m after {res.n_evaluations} simulations ({args.method}, {args.engine}); "
              f"onsets written to {args.out}")
        if args.engine == "planar":
            print(f"  planar twin {res.distances['planar']:.6f} m, re-simulated in MuJoCo {res.distances['mujoco']:.6f} m")
        for m, v in best.items():
            print(f"  {m:4s} {'preactivation %.3f' % -v if v < 0 else 'switch at %.4f s' % v}")
        for line in res.on_bound:
            print(f"  warning: optimum on a bound: {line}")
    return 0


def _reproduce(args) -> int:
    from leglab.studies import reproduce
    try:
        sections = reproduce.check_sections(args.only)
        out = reproduce.check_folder(args.out)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    _say(f"reproducing {', '.join(sections)}{' (quick grids)' if args.quick else ''} into {out}/ ...")
    card = reproduce.run(out, sections, quick=args.quick, progress=True)
    if args.json:
        print(json.dumps(card["counts"], sort_keys=True))
    else:
        c = card["counts"]
        print(f"report {out / 'index.md'} (and index.html, scorecard.json): {c['reproduced']} reproduced, "
              f"{c['close']} close, {c['not reproduced']} not reproduced, {c['not comparable']} not comparable")
    return 0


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


def _threeseg(args) -> int:
    import math

    import numpy as np

    from leglab.outputs import figures
    from leglab.analytic import threeseg as ts
    design = _design(args.design)
    figure_default = {"map": "threeseg_map.png", "workrange": "threeseg_fig9.png", "asymmetric": "threeseg_fig11.png"}
    if args.png and args.what not in figure_default:
        raise UsageError(f"--png {args.png!r}: 'threeseg {args.what}' draws no figure; --png is for "
                         f"{', '.join(figure_default)}")
    png = args.png or figure_default.get(args.what)
    if png:
        _outputs(**{"--png": (png, ".png")})
    out: dict = {"design": _ratio_text(design), "lambda": [design.lambda1, design.lambda2, design.lambda3]}
    if args.what in ("workrange", "asymmetric"):
        _say(f"computing threeseg {args.what} (this takes a while; progress below) ...")
    try:
        if args.what == "tables":
            out["tab1"] = [{"lambda2_over_lambda1": k, "phi23_crit_deg": a, "phi12_ref_deg": b}
                           for k in (1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 10.0) for a, b in [ts.knee_critical_angle(k)]]
            out["tab2"] = [{"nu": nu, "lambda2_crit": c[0], "phi_b_crit_deg": c[1], "phi_0_crit_deg": c[2]}
                           for nu in (0.5, 1.0, 1.5, 2.0, 2.5) for c in [ts.critical_nominal_angle(nu)]]
        elif args.what == "bifurcation":
            pb = ts.symmetric_bifurcation(args.phi0, design.lambda2, args.nu)
            dphi, dlam = ts.symmetric_working_range(args.phi0, design.lambda2, args.nu)
            out.update(phi0_deg=args.phi0, nu=args.nu, phi_b_deg=pb, working_range_deg=dphi, working_range_lambda=dlam)
            if args.phi23 is not None:
                out["asymmetric"] = ts.asymmetric_working_range(design, args.phi0, args.phi23, args.nu)
        elif args.what == "map":
            springs = [ts.Springs(math.radians(a), math.radians(b), design.r_lambda, args.nu)
                       for a, b in ((args.phi0 - 10, args.phi0), (args.phi0, args.phi0), (args.phi0, args.phi0 - 10))]
            out["figure"] = figures.threeseg_configuration_map(design, springs, png,
                                                               title=f"{args.design}, nu = {args.nu:g}")
        elif args.what == "workrange":
            grid = np.linspace(0.2, 0.49, 12)
            data = figures.threeseg_working_range_curves(grid, (1.0, 1.5, 2.0, 3.0), png, progress=True)
            out["fig9"] = {f"nu={nu:g}": {"lambda2": grid.tolist(), **{k: list(v) for k, v in rows.items()}}
                           for nu, rows in data.items()}
            out["figure"] = png
        elif args.what == "asymmetric":
            g12 = np.arange(60.0, 176.0, args.step)
            g23 = np.arange(60.0, 176.0, args.step)
            maps = ts.working_range_map(design, args.nu, g12, g23, progress=True)
            i, j = np.unravel_index(np.nanargmax(maps["dlambda"]), maps["dlambda"].shape)
            out["optimum"] = {"phi12_0_deg": g12[j], "phi23_0_deg": g23[i], "dlambda": maps["dlambda"][i, j],
                              "r_c": maps["r_c"][i, j]}
            out["figure"] = figures.threeseg_asymmetric_maps(g12, g23, maps, png,
                                                             title=f"{args.design}, nu = {args.nu:g}")
        elif args.what == "hop":
            setup = ts.HopSetup(design=design, springs=ts.Springs.symmetric(design, args.phi0, nu=args.nu),
                                v0=(args.vx, args.vy), alpha0_deg=args.alpha0, c23=args.c23, mass=args.mass)
            r = ts.simulate(setup)
            e = r.extra["energy"]
            out.update(contact_time_s=r.contact_time, takeoff_velocity=r.takeoff_velocity,
                       max_leg_shortening_m=r.max_leg_shortening, peak_force_N=r.peak_force,
                       energy_drift_rel=float((e.max() - e.min()) / e[0]))
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    except RuntimeError as exc:
        raise RunError(str(exc)) from None
    if args.json:
        print(json.dumps(_jsonable(out), sort_keys=True))
    elif args.what == "tables":
        print("Tab. 1  lambda2/lambda1  phi23,Crit  phi12,Ref")
        for row in out["tab1"]:
            print(f"        {row['lambda2_over_lambda1']:8.2f}   {row['phi23_crit_deg']:7.1f}    {row['phi12_ref_deg']:6.1f}")
        print("Tab. 2  nu   lambda2,Crit  phi_B,Crit  phi_0,Crit")
        for row in out["tab2"]:
            print(f"        {row['nu']:3.1f}  {row['lambda2_crit']:8.3f}   {row['phi_b_crit_deg']:8.1f}   {row['phi_0_crit_deg']:8.1f}")
    else:
        _print(out, False)
    return 0


def _springmass(args) -> int:
    from leglab.studies import analysis
    from leglab.outputs import render
    from leglab.analytic import springmass as sm
    _outputs(**{"--png": (args.png, ".png")})
    try:
        r = sm.simulate(args.model, k=args.k, alpha0_deg=args.alpha0, v0=args.v0, v0y=args.v0y, mass=args.mass,
                        leg_length=args.leg_length, eps=args.eps)
    except (TypeError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    keys = ("contact_time", "distance", "takeoff_angle_deg", "max_leg_shortening", "peak_force", "passive_peak",
            "passive_peak_time", "active_peak", "active_peak_time", "passive_momentum_share")
    out = {k: r.scalars.get(k) for k in keys if k in r.scalars}
    if args.png:
        peaks = {}
        if r.contact_time:
            passive, active = analysis.grf_peaks(r.t, r.grf[:, 1], r.contact_time)
            peaks = {"passive": (passive.value, passive.time), "active": (active.value, active.time)}
        out["figure"] = render.grf_figure(r, args.png, title=r.model, peaks=peaks)
    _print(out, args.json)
    return 0


def _sweep(args) -> int:
    import numpy as np

    from leglab.analytic import springmass as sm
    _outputs(**{"--png": (args.png, ".png"), "--npz": (args.npz, ".npz")})
    if args.alpha_min >= args.alpha_max or args.k_min >= args.k_max:
        raise UsageError(f"sweep ranges must be increasing: --alpha-min {args.alpha_min} < --alpha-max "
                         f"{args.alpha_max}, --k-min {args.k_min} < --k-max {args.k_max}")
    alphas = np.linspace(args.alpha_min, args.alpha_max, args.n)
    ks = np.linspace(args.k_min, args.k_max, args.n)
    executor = None
    if args.workers > 1:
        from concurrent.futures import ProcessPoolExecutor
        executor = ProcessPoolExecutor(args.workers)
    try:
        s = sm.sweep(args.model, alpha0_deg=alphas, k=ks, v0=args.v0, executor=executor, progress=True)
    except (TypeError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    finally:
        if executor:
            executor.shutdown()
    files = sm.save_sweep(s, args.npz, args.png)
    _print({"optimum": s["optimum"], "minimal_stiffness_99_N_per_m": s["minimal_stiffness"], **files}, args.json)
    return 0


def _fit(args) -> int:
    from leglab.analytic import springmass as sm
    try:
        t, fx, fy = sm.read_force_csv(args.csv)
        res = sm.fit(t, fx, fy, mass=args.mass, v0=args.v0, alpha0_deg=args.alpha0, v0y=args.v0y,
                     leg_length=args.leg_length, max_nfev=args.max_evaluations)
    except (OSError, TypeError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    _print(res, args.json)
    if not res["converged"]:
        raise RunError(f"the fit did not converge: {res['message']}")
    return 0


def _twoseg(args) -> int:
    from leglab.analytic import twoseg as tw
    _outputs(**{"--png": (args.png, ".png")})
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
    if args.png:
        from leglab.outputs import figures
        out["figure"] = figures.twoseg_figures(r, args.png)
    _print(out, args.json)
    return 0


def _fmt(v) -> str:
    """Readable text of a JSON value: 4 significant digits, lists inline."""
    if isinstance(v, bool) or v is None:
        return str(v)
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, list):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return str(v)


def _print(obj, as_json, indent=""):
    obj = _jsonable(obj)
    if as_json:
        print(json.dumps(obj, sort_keys=True))
        return
    for k, v in obj.items():
        if isinstance(v, dict):
            print(f"{indent}{k}:")
            _print(v, False, indent + "  ")
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            print(f"{indent}{k}:")
            for row in v:
                print(f"{indent}  " + ", ".join(f"{a} {_fmt(b)}" for a, b in row.items()))
        else:
            print(f"{indent}{k}: {_fmt(v)}")


def _jsonable(obj):
    from leglab.results import _jsonable as conv
    return conv(obj)


def _video_options(p):
    from leglab.outputs.render import FPS_RANGE, SPEED_RANGE
    p.add_argument("--speed", type=_number("--speed", *SPEED_RANGE), default=0.25,
                   help=f"video playback speed, 1 = real time, {SPEED_RANGE[0]}-{SPEED_RANGE[1]} (default 0.25)")
    p.add_argument("--fps", type=_number("--fps", *FPS_RANGE, integer=True), default=30,
                   help=f"video frame rate, {FPS_RANGE[0]}-{FPS_RANGE[1]} (default 30)")
    p.add_argument("--color-by", choices=["activation", "force"], default="activation",
                   help="colour the muscles by their active state q or by F_SE / F_MAX (default activation)")
    p.add_argument("--no-muscles", action="store_true", help="do not draw the muscles")
    p.add_argument("--panel", action="store_true", help="put the GRF curve, drawn up to the current frame, beside "
                                                         "the video")


def _table_options(p) -> None:
    p.add_argument("--sto", help="write an OpenSim Storage file (.sto) of the joint angles, muscle states and GRF")
    p.add_argument("--mot", help="write an OpenSim motion file (.mot) of the coordinates")
    p.add_argument("--csv", help="write the same table as --sto as CSV (angles in rad)")


def build_parser() -> argparse.ArgumentParser:
    """The ``leglab`` argument parser (every numeric option range-checked when parsed)."""
    from leglab.physics.params import HEEL_MODES, HEEL_PAD, TOUCHDOWN, TOUCHDOWN_VELOCITY_MODES, VARIANTS
    from leglab.analytic.springmass import MODELS as SPRINGMASS_MODELS
    parser = _Parser(prog="leglab", description="Spring-like leg models in MuJoCo")
    parser.add_argument("--debug", action="store_true", help="show tracebacks instead of one-line errors")
    sub = parser.add_subparsers(dest="command", required=True)

    sj = sub.add_parser("squatjump", help="Van Soest & Bobbert squat jump: simulate, render, summarise")
    sj.add_argument("--out", help="write an mp4 of the jump here (off-screen EGL rendering)")
    sj.add_argument("--figure", help="write a PNG of the ground reaction force here")
    sj.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    sj.add_argument("--reference", default="casius2013", choices=["casius2013", "wong2016"],
                    help="published inputs to start from (default casius2013)")
    sj.add_argument("--variant", choices=list(VARIANTS), help="muscle variant")
    sj.add_argument("--onsets", help="JSON file with switch times {muscle: s} (or {'onsets': {...}})")
    sj.add_argument("--static-start", action="store_true", help="compute STIM0/l_CE0 from the static equilibrium")
    sj.add_argument("--t-end", type=_number("--t-end", 0.0, 5.0, lo_open=True), default=0.6,
                    help="simulated time in s, (0, 5] (default 0.6)")
    _video_options(sj)
    _table_options(sj)
    sj.set_defaults(func=_squatjump)

    lj = sub.add_parser("jump", help="thesis ch. V long jump: simulate, render mp4 and GRF figure, summarise")
    lj.add_argument("--out", default="jump.mp4", help="mp4 file (default jump.mp4)")
    lj.add_argument("--no-video", action="store_true", help="skip the video")
    lj.add_argument("--figure", help="PNG of Fx, Fy with the peaks (default: --out with .png)")
    lj.add_argument("--wobbling", action="store_true", help="soft-tissue masses on shank and thigh (leglab extension)")
    lj.add_argument("--onsets", help="JSON onset file (as written by 'leglab optimize'); default: stored optimum")
    lj.add_argument("--json", action="store_true", help="print one JSON object")
    lj.add_argument("--heel", choices=list(HEEL_MODES), default=HEEL_PAD["mode"],
                    help=f"heel: the thesis's fixation of the foot angle or a compliant heel pad (default {HEEL_PAD['mode']})")
    lj.add_argument("--touchdown-velocities", choices=list(TOUCHDOWN_VELOCITY_MODES), default=TOUCHDOWN.velocities,
                    help=f"touch-down segment angular velocities (default {TOUCHDOWN.velocities}; docs/provenance.md)")
    _video_options(lj)
    lj.add_argument("--flight", type=_number("--flight", 0.0, 2.0), default=0.35,
                    help="seconds of flight shown in the video, 0-2 (default 0.35)")
    _table_options(lj)
    lj.set_defaults(func=_jump)

    op = sub.add_parser("optimize", help="optimise the long jump's six switch times for distance")
    op.add_argument("--method", choices=["nelder-mead", "cma"], default="nelder-mead")
    op.add_argument("--max-evaluations", type=_number("--max-evaluations", 1, 100_000, integer=True), default=400)
    op.add_argument("--start", help="onset file to start from (default: the thesis's reported optimum)")
    op.add_argument("--wobbling", action="store_true")
    op.add_argument("--seed", type=_number("--seed", 0, 2**31 - 2, integer=True), default=0)
    op.add_argument("--engine", choices=["mujoco", "planar"], default="mujoco",
                    help="simulate the search on MuJoCo or on the compiled planar twin (the optimum is then "
                         "re-simulated in MuJoCo; default mujoco)")
    op.add_argument("--out", default="onsets.json", help="where to write the best onsets (JSON)")
    op.add_argument("--json", action="store_true")
    op.set_defaults(func=_optimize)

    rp = sub.add_parser("reproduce", help="every thesis table and figure beside leglab's, with a scorecard")
    rp.add_argument("--out", default="report", help="report folder (default report/; replaced when complete)")
    rp.add_argument("--quick", action="store_true", help="coarse grids (about a minute)")
    rp.add_argument("--only", nargs="+", metavar="SECTION",
                    help="run only these sections: vsb ch2 ch3 ch4 ch5 (default all)")
    rp.add_argument("--json", action="store_true", help="print the verdict counts as JSON")
    rp.set_defaults(func=_reproduce)

    ts = sub.add_parser("threeseg", help="thesis ch. III three-segment spring leg: tables, bifurcations, maps, hop")
    ts.add_argument("what", choices=["tables", "bifurcation", "map", "workrange", "asymmetric", "hop"])
    ts.add_argument("--design", default="2:5:5", help="segment ratio foot:shank:thigh (default 2:5:5)")
    ts.add_argument("--nu", type=_number("--nu", 0.0, 10.0, lo_open=True), default=2.0,
                    help="torque exponent, (0, 10] (default 2)")
    ts.add_argument("--phi0", type=_number("--phi0", 0.0, 180.0, lo_open=True, hi_open=True), default=150.0,
                    help="nominal (ankle) angle in deg (default 150)")
    ts.add_argument("--phi23", type=_number("--phi23", 0.0, 180.0, lo_open=True, hi_open=True),
                    help="nominal knee angle in deg for an asymmetric bifurcation")
    ts.add_argument("--step", type=_number("--step", 0.5, 20.0), default=5.0,
                    help="grid step of the asymmetric map in deg, 0.5-20 (default 5)")
    ts.add_argument("--png", help="figure file (map, workrange, asymmetric)")
    ts.add_argument("--vx", type=_number("--vx", -20.0, 20.0), default=0.0)
    ts.add_argument("--vy", type=_number("--vy", -20.0, 20.0), default=-1.0)
    ts.add_argument("--alpha0", type=_number("--alpha0", 0.0, 180.0, lo_open=True, hi_open=True), default=90.0)
    ts.add_argument("--c23", type=_number("--c23", 0.0, None, lo_open=True), default=2000.0)
    ts.add_argument("--mass", type=_number("--mass", 0.0, None, lo_open=True), default=80.0)
    ts.add_argument("--json", action="store_true")
    ts.set_defaults(func=_threeseg)

    sm = sub.add_parser("springmass", help="thesis ch. II spring-mass models: one contact")
    sm.add_argument("model", choices=list(SPRINGMASS_MODELS))
    sm.add_argument("--k", type=_number("--k", 0.0, 1e7, lo_open=True), default=14.6e3,
                    help="leg stiffness N/m (default Tab. 1: 14.6 kN/m)")
    sm.add_argument("--alpha0", type=_number("--alpha0", 0.0, 90.0, lo_open=True, hi_open=True), default=61.0,
                    help="angle of attack in deg")
    sm.add_argument("--v0", type=_number("--v0", 0.0, 50.0, lo_open=True, hi_open=True), default=8.2)
    sm.add_argument("--v0y", type=_number("--v0y", -20.0, 20.0, lo_open=True, hi_open=True), default=0.0)
    sm.add_argument("--mass", type=_number("--mass", 1.0, 1000.0), default=75.0)
    sm.add_argument("--leg-length", type=_number("--leg-length", 0.1, 10.0, hi_open=True), default=1.19)
    sm.add_argument("--eps", type=_number("--eps", -0.05, 0.05, lo_open=True, hi_open=True),
                    help="leg lengthening in m/deg (default Tab. 1; 0 for simple)")
    sm.add_argument("--png"), sm.add_argument("--json", action="store_true")
    sm.set_defaults(func=_springmass)

    sw = sub.add_parser("sweep", help="angle of attack x stiffness sweep of a ch. II model (Fig. 5)")
    sw.add_argument("model", choices=list(SPRINGMASS_MODELS))
    sw.add_argument("--n", type=_number("--n", 2, 400, integer=True), default=40,
                    help="grid points per axis, 2-400 (default 40)")
    sw.add_argument("--alpha-min", type=_number("--alpha-min", 0.0, 90.0, lo_open=True, hi_open=True), default=30.0)
    sw.add_argument("--alpha-max", type=_number("--alpha-max", 0.0, 90.0, lo_open=True, hi_open=True), default=85.0)
    sw.add_argument("--k-min", type=_number("--k-min", 0.0, 1e7, lo_open=True), default=4e3)
    sw.add_argument("--k-max", type=_number("--k-max", 0.0, 1e7, lo_open=True), default=40e3)
    sw.add_argument("--v0", type=_number("--v0", 0.0, 50.0, lo_open=True, hi_open=True), default=8.2)
    sw.add_argument("--workers", type=_number("--workers", 1, 64, integer=True), default=1,
                    help="processes, 1-64 (default 1)")
    sw.add_argument("--png", default="sweep.png"), sw.add_argument("--npz", default="sweep.npz")
    sw.add_argument("--json", action="store_true")
    sw.set_defaults(func=_sweep)

    ft = sub.add_parser("fit", help="fit the two-mass model to a measured GRF (CSV with columns t, Fx, Fy)")
    ft.add_argument("csv")
    ft.add_argument("--mass", type=_number("--mass", 1.0, 1000.0), required=True)
    ft.add_argument("--v0", type=_number("--v0", 0.0, 50.0, lo_open=True, hi_open=True), required=True)
    ft.add_argument("--alpha0", type=_number("--alpha0", 0.0, 90.0, lo_open=True, hi_open=True), required=True)
    ft.add_argument("--v0y", type=_number("--v0y", -20.0, 20.0, lo_open=True, hi_open=True), default=0.0)
    ft.add_argument("--leg-length", type=_number("--leg-length", 0.1, 10.0, hi_open=True), default=1.19)
    ft.add_argument("--max-evaluations", type=_number("--max-evaluations", 1, 100_000, integer=True), default=200)
    ft.add_argument("--json", action="store_true")
    ft.set_defaults(func=_fit)

    tsg = sub.add_parser("twoseg", help="thesis ch. IV two-segment leg with one knee extensor")
    tsg.add_argument("--moment-arm", type=_number("--moment-arm", 0.0, 0.2, lo_open=True), default=0.0421)
    tsg.add_argument("--alpha0", type=_number("--alpha0", 1.0, 90.0, hi_open=True), default=60.0)
    tsg.add_argument("--knee0", type=_number("--knee0", 30.0, 180.0, hi_open=True), default=170.0)
    tsg.add_argument("--v0x", type=_number("--v0x", 0.0, 50.0, lo_open=True, hi_open=True), default=9.0)
    tsg.add_argument("--v0y", type=_number("--v0y", -20.0, 20.0, lo_open=True, hi_open=True), default=-0.4)
    tsg.add_argument("--mass", type=_number("--mass", 1.0, 1000.0), default=80.0)
    tsg.add_argument("--png"), tsg.add_argument("--json", action="store_true")
    tsg.set_defaults(func=_twoseg)

    return parser


def main(argv=None) -> int:
    """Run the ``leglab`` command; returns the exit code (see the module docstring)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv  # accepted anywhere on the line
    argv = [a for a in argv if a != "--debug"]
    from leglab.util.interrupts import Terminated, handled
    with handled():
        return _run(argv, debug, Terminated)


def _run(argv, debug, terminated) -> int:
    try:
        gl = os.environ.get("MUJOCO_GL", "egl")
        if gl not in GL_BACKENDS:  # checked before mujoco is imported: it would fail there with a traceback
            raise UsageError(f"MUJOCO_GL = {gl!r} is not a rendering backend; expected one of {list(GL_BACKENDS)} "
                             f"(egl is leglab's default)")
        args = build_parser().parse_args(argv)
        return args.func(args)
    except UsageError as exc:
        if debug:
            raise
        print(f"leglab: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("\nleglab: interrupted (Ctrl-C); no output was left half-written", file=sys.stderr)  # \n: past a progress bar
        return 130
    except terminated:
        print("\nleglab: terminated (SIGTERM); no output was left half-written", file=sys.stderr)
        return 143
    except Exception as exc:  # noqa: BLE001 - a failure during the run: one line unless --debug
        if debug:
            raise
        print(f"leglab: error: {type(exc).__name__ + ': ' if not isinstance(exc, RunError) else ''}{exc}",
              file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
