"""What every ``leglab`` subcommand shares: the error types, range-checked argparse types, output checks,
printing."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from leglab.results import jsonable

#: the OpenGL backends MuJoCo can render with (the value of MUJOCO_GL)
GL_BACKENDS = ("egl", "osmesa", "glfw")


class UsageError(Exception):
    """Bad command-line input (exit code 2)."""


class RunError(Exception):
    """A failure during the run (exit code 1)."""


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line instead of argparse's usage block
        import re
        raise UsageError(re.sub(r"^argument [^:]+: (?=-)", "", message))  # our range messages name the option


def number(name, lo=None, hi=None, *, lo_open=False, hi_open=False, integer=False):
    """argparse type: a finite number within a range (``validate.number`` on the parsed value)."""
    def parse(text):
        from leglab.util.validate import number
        try:
            value = int(text) if integer else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} = {text!r} is not {'an integer' if integer else 'a number'}") from None
        try:
            return number(name, value, lo, hi, lo_open=lo_open, hi_open=hi_open, integer=integer)
        except (TypeError, ValueError) as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    parse.__name__ = name
    return parse


#: the spring-mass commands' options by the library parameter they set (for :func:`usage_error`)
SPRINGMASS_OPTIONS = {"k": "--k", "alpha0_deg": "--alpha0", "v0": "--v0", "v0y": "--v0y", "mass": "--mass",
                      "leg_length": "--leg-length", "eps": "--eps"}


def usage_error(exc: Exception, options: dict) -> UsageError:
    """The library's ArgumentError as the command's usage error: the parameter that starts the message
    (``validate``'s style, ``"name = value ..."``) replaced by its option (``options``: parameter -> option)."""
    import re
    msg = str(exc)
    for param, option in options.items():
        msg, n = re.subn(rf"^{re.escape(param)}(?= = | \()", option, msg)
        if n:
            break
    return UsageError(msg)


def load_onsets(path, check=None):
    """The onset file at ``path`` (:func:`leglab.physics.stimulation.read_onset_file`); its errors as UsageError."""
    from leglab.physics.stimulation import read_onset_file
    try:
        return read_onset_file(path, check)
    except ValueError as exc:
        raise UsageError(str(exc)) from None


def check_file_name(option: str, path: str, suffix: str) -> None:
    """UsageError unless ``path`` names a file (not a folder) ending in ``suffix`` that the file system can hold."""
    import os
    p = Path(path)
    kind = suffix[1:].upper()
    limit = 255
    try:
        limit = os.pathconf(p.parent if str(p.parent) else ".", "PC_NAME_MAX")
    except (OSError, ValueError):
        pass
    if len(p.name.encode()) > limit:
        raise UsageError(f"{option}: the file name is {len(p.name.encode())} bytes long; this file system allows "
                         f"{limit}")
    if p.name in ("", ".", "..") or str(path).endswith(("/", os.sep)) or p.is_dir():
        raise UsageError(f"{option} {path!r} is a folder; give a file name ending in {suffix} (leglab writes {kind})")
    if p.name.lower() == suffix:
        raise UsageError(f"{option} {path!r} has no name before its {suffix} suffix; give one, e.g. jump{suffix}")
    if p.suffix.lower() != suffix:
        raise UsageError(f"{option} {path!r} must end in {suffix} (leglab writes {kind} there)")


def outputs(**named):
    """Check output files before any work: writable, distinct, and named for the format leglab writes.

    ``named``: option -> (path or None, required suffix).  Returns the resolved paths.
    """
    from leglab.util.io import check_writable
    seen = {}
    for option, (path, suffix) in named.items():
        if not path:
            continue
        check_file_name(option, path, suffix)
        try:
            resolved = check_writable(path).resolve()
        except ValueError as exc:
            raise UsageError(str(exc)) from None
        if resolved in seen:
            raise UsageError(f"{option} {path!r} is the same file as {seen[resolved]}; give them different names")
        seen[resolved] = option
    return {o: p for o, (p, _) in named.items()}


def video_backend():
    """Before simulating: check that off-screen rendering works with the chosen MUJOCO_GL."""
    from leglab.outputs import render
    try:
        render.check_backend()
    except RuntimeError as exc:
        raise UsageError(str(exc)) from None


def say(msg):
    """Progress and warnings on stderr (so that --json output stays clean)."""
    print(msg, file=sys.stderr, flush=True)


def table_outputs(args, model: str) -> dict:
    """The table files asked for, as :func:`outputs` checks them, with every file of the --opensim set of skeleton
    ``model`` (so that ``--sto DIR/states.sto --opensim DIR`` is refused before any work, not overwritten)."""
    folder = getattr(args, "opensim", None)
    out = {"--sto": (args.sto, ".sto"), "--mot": (args.mot, ".mot"), "--csv": (args.csv, ".csv")}
    if folder:
        if Path(folder).exists() and not Path(folder).is_dir():
            raise UsageError(f"--opensim {folder!r} is a file; give a folder (leglab writes the model, states, "
                             "coordinates and GRF files into it)")
        from leglab.outputs import opensim
        paths = opensim.set_paths(folder, model)
        if Path(folder).is_dir():   # checked with the other outputs: writable, distinct
            for path in paths.values():
                out[f"--opensim's {path.name}"] = (str(path), path.suffix)
        else:   # a new folder (made by the export): its nearest existing folder must be writable, its files distinct
            import os
            base = Path(folder).resolve().parent
            while not base.exists():
                base = base.parent
            if not os.access(base, os.W_OK | os.X_OK):
                raise UsageError(f"--opensim {folder!r}: cannot create it in {str(base)!r} (not writable)")
            mine = {p.resolve(): p.name for p in paths.values()}
            for option, (path, _) in out.items():
                if path and Path(path).resolve() in mine:
                    raise UsageError(f"{option} {path!r} is the same file as --opensim's {mine[Path(path).resolve()]}; "
                                     "give them different names")
    return out


def write_tables(args, result) -> dict:
    """Write the OpenSim Storage / motion / CSV tables asked for; {kind: path or None}."""
    from leglab.outputs import export
    out = {"sto": None, "mot": None, "csv": None, "opensim": None}
    if getattr(args, "opensim", None):
        from leglab.outputs import opensim
        out["opensim"] = opensim.write_jump(result, args.opensim)
    if args.sto:  # OpenSim's states: radians under state paths, what StatesTrajectory loads
        from leglab.outputs import opensim
        out["sto"] = str(opensim.write_states(result, args.sto))
    if args.mot:
        out["mot"] = str(export.write_storage(result, args.mot, "motion"))
    if args.csv:
        out["csv"] = str(export.write_csv(result, args.csv))
    return out


def write_staged_tables(args, result, staged: dict) -> dict:
    """:func:`write_tables` into the staged names of an :func:`leglab.util.io.output_set`; {kind: the user's path
    (not the staged one) or None}."""
    from argparse import Namespace
    kinds = ("sto", "mot", "csv")
    out = write_tables(Namespace(**{**vars(args), **{k: staged.get(getattr(args, k)) for k in kinds}}), result)
    return {**out, **{k: getattr(args, k) for k in kinds if out.get(k)}}


def fmt(v) -> str:
    """Readable text of a JSON value: 4 significant digits, lists inline."""
    if isinstance(v, bool) or v is None:
        return str(v)
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, list):
        return "[" + ", ".join(fmt(x) for x in v) + "]"
    return str(v)


def outcome(result, window: str) -> str:
    """One line on how a stance ended: a forward jump, no forward jump (and why) or no take-off within ``window``."""
    from leglab.physics.ballistics import no_forward_jump
    if result.contact_time is None:
        return f"no take-off within {window}"
    if result.distance is None:
        v = result.takeoff_velocity
        return no_forward_jump(float(v[0]), float(v[1]))
    return "forward jump"


def print_result(obj, as_json, indent=""):
    obj = jsonable(obj)
    if as_json:
        print(json.dumps(obj, sort_keys=True))
        return
    for k, v in obj.items():
        if isinstance(v, dict):
            print(f"{indent}{k}:")
            print_result(v, False, indent + "  ")
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            print(f"{indent}{k}:")
            for row in v:
                print(f"{indent}  " + ", ".join(f"{a} {fmt(b)}" for a, b in row.items()))
        else:
            print(f"{indent}{k}: {fmt(v)}")


#: the options that only shape a video
VIDEO_ONLY = ("--speed", "--fps", "--color-by", "--no-muscles", "--panel")


def refuse_inapplicable(args, rules: dict) -> None:
    """Refuse an option the user typed that this run would ignore (issue 35: ignored without a word).

    Args:
        args: the parsed arguments, with ``given`` (the options typed, full names).
        rules: {option: (applies(args) -> bool, why it does not apply)}.
    """
    for option in sorted(set(getattr(args, "given", ())) & set(rules)):
        applies, why = rules[option]
        if not applies(args):
            raise UsageError(f"{option} {why}; drop it")


def video_options(p):
    from leglab.outputs.render import COLOR_MODES, FPS_RANGE, SPEED_RANGE
    p.add_argument("--speed", type=number("--speed", *SPEED_RANGE), default=0.25,
                   help=f"video playback speed, 1 = real time, {SPEED_RANGE[0]}-{SPEED_RANGE[1]} (default 0.25)")
    p.add_argument("--fps", type=number("--fps", *FPS_RANGE, integer=True), default=30,
                   help=f"video frame rate, {FPS_RANGE[0]}-{FPS_RANGE[1]} (default 30)")
    p.add_argument("--color-by", choices=list(COLOR_MODES), default="activation",
                   help="colour the muscles by their active state q or by F_SE / F_MAX (default activation)")
    p.add_argument("--no-muscles", action="store_true", help="do not draw the muscles")
    p.add_argument("--panel", action="store_true", help="put the GRF curve, drawn up to the current frame, beside "
                                                         "the video")


def table_options(p) -> None:
    p.add_argument("--sto", help="write the skeleton's OpenSim states (.sto: coordinate values and speeds in rad "
                                 "under OpenSim's state paths; StatesTrajectory loads it)")
    p.add_argument("--mot", help="write an OpenSim motion file (.mot) of the coordinates (the .osim model's names, "
                                 "angles in degrees)")
    p.add_argument("--opensim", metavar="DIR", help="write the OpenSim skeleton (.osim), its states (.sto, rad), "
                                                    "coordinates (.mot) and the GRF as ExternalLoads (grf.mot, "
                                                    "grf.xml) into DIR")
    p.add_argument("--csv", help="write the display table as CSV: joint angles (rad), COM, muscle excitation, "
                                 "activation, fibre length, tendon force, GRF")
