"""Command line: argument parsing and printing only; the physics lives in the model modules.

Errors: one line on stderr, ``leglab: error: <what>, <value>, <valid range>``; exit code 2 for bad usage
(checked before any work starts), 1 for a failure during the run, 130 after Ctrl-C, 143 after SIGTERM
(temporary files removed, earlier outputs untouched); ``--debug`` shows the traceback instead.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import sys
from collections.abc import Sequence

from leglab.cli import convert, fit, jump, optimize, reproduce, springmass, squatjump, sweep, threeseg, twoseg
from leglab.cli.common import GL_BACKENDS, Parser, RunError, UsageError

#: the subcommands in the order of ``leglab --help``; each module has ``add_parser(sub)`` and ``run(args)``
SUBCOMMANDS = (squatjump, jump, optimize, reproduce, threeseg, springmass, sweep, fit, twoseg, convert)


def build_parser() -> argparse.ArgumentParser:
    """The ``leglab`` argument parser: every numeric option range-checked when parsed, choice lists from the
    registries.

    Returns:
        The parser, one subparser per module of :data:`SUBCOMMANDS`.
    """
    parser = Parser(prog="leglab", description="Spring-like leg models in MuJoCo")
    parser.add_argument("--debug", action="store_true", help="show tracebacks instead of one-line errors")
    from leglab.util.meta import package_version
    parser.add_argument("--version", action="version", version=f"leglab {package_version()}",
                        help="print leglab's version and exit")
    sub = parser.add_subparsers(dest="command", required=True)
    for command in SUBCOMMANDS:
        command.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``leglab`` command (see the module docstring for the exit codes).

    Args:
        argv: the arguments without the program name; None for ``sys.argv[1:]``.

    Returns:
        The exit code.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv  # accepted anywhere on the line
    argv = [a for a in argv if a != "--debug"]
    # the command renders off-screen unless the user chose a backend; set before mujoco is first imported
    os.environ.setdefault("MUJOCO_GL", "egl")
    from leglab.util.interrupts import Terminated, handled
    with handled(), _one_line_warnings(debug):
        return _run(argv, debug, Terminated)


@contextlib.contextmanager
def _one_line_warnings(debug: bool):
    """Python warnings as one line each, ``leglab: warning: <message>``, without the source line (``--debug``: as
    Python prints them)."""
    import warnings
    if debug:
        yield
        return
    previous = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):
        text = str(message).strip().splitlines()[0] if str(message).strip() else category.__name__
        text = text.removeprefix("leglab: ")
        print(f"leglab: warning: {text}", file=file or sys.stderr)
    warnings.showwarning = show
    try:
        yield
    finally:
        warnings.showwarning = previous


def _refuse_empty(args) -> None:
    """An empty value ("--opensim ''") is refused: taken as no option it ran the defaults without a word."""
    for key, value in vars(args).items():
        if isinstance(value, str) and value == "":
            raise UsageError(f"--{key.replace('_', '-')} = '' is empty; give a name, or leave the option out for "
                             "its default")


def _given_options(parser, command: str, argv) -> set:
    """The options the user typed for ``command``, each as its full name (argparse accepts unique prefixes:
    ``--ph`` is ``--phi0``)."""
    import argparse
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction)).choices[command]
    names = list(sub._option_string_actions)
    given = set()
    for token in (a.split("=", 1)[0] for a in argv if a.startswith("--")):
        full = [token] if token in names else [n for n in names if n.startswith(token)]
        if len(full) == 1:
            given.add(full[0])
    return given


def _error_text(exc: Exception) -> str:
    """One line for an error the run raised: a file problem names the file without Python's wording."""
    if isinstance(exc, FileNotFoundError) and "No usable temporary directory" in str(exc):
        return ("no temporary folder can be written (TMPDIR, /tmp, /var/tmp, the current folder: full or read-only); "
                "free some space or point TMPDIR at a writable folder")
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror + (f": {exc.filename}" if exc.filename else "")
    return f"{type(exc).__name__ + ': ' if not isinstance(exc, RunError) else ''}{exc}"


def _stopped(kind, terminated) -> int:
    """The line and exit code of a run that a signal stopped (\n: past a progress bar)."""
    if kind is terminated:
        print("\nleglab: terminated (SIGTERM); no output was left half-written", file=sys.stderr)
        return 143
    print("\nleglab: interrupted (Ctrl-C); no output was left half-written", file=sys.stderr)
    return 130


def _run(argv, debug, terminated) -> int:
    try:
        gl = os.environ.get("MUJOCO_GL", "egl")
        if gl not in GL_BACKENDS:  # checked before mujoco is imported: it would fail there with a traceback
            raise UsageError(f"MUJOCO_GL = {gl!r} is not a rendering backend; expected one of {list(GL_BACKENDS)} "
                             f"(egl is leglab's default)")
        from leglab.sim.engine import requested_backend
        try:   # LEGLAB_BACKEND checked before any work (the engine reads it again when a run starts)
            requested_backend()
        except ValueError as exc:
            raise UsageError(str(exc)) from None
        parser = build_parser()
        args = parser.parse_args(argv)
        _refuse_empty(args)
        args.given = _given_options(parser, args.command, argv)   # for subcommands that refuse ignored options
        from leglab.util.jitcache import announce_compilation
        announce_compilation()  # after the usage checks: a bad option is refused at once, not after a compile note
        code = args.func(args)
        from leglab.util import interrupts
        interrupts.checkpoint()  # a signal swallowed during the run (numba's first compile) still ends it: 130/143
        return code
    except UsageError as exc:
        if debug:
            raise
        print(f"leglab: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return _stopped(KeyboardInterrupt, terminated)
    except terminated:
        return _stopped(terminated, terminated)
    except Exception as exc:
        from leglab.util import interrupts
        if interrupts.pending_signal() is not None:   # the signal's exception was converted (an import's C code)
            return _stopped(interrupts.pending_signal(), terminated)
        if debug:
            raise
        print(f"leglab: error: {_error_text(exc)}", file=sys.stderr)
        return 1
    finally:
        from leglab.util import interrupts
        interrupts.clear()   # handled above (or the run ended): a later call in this process starts clean


if __name__ == "__main__":
    sys.exit(main())
