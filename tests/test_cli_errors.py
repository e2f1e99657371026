"""Bad command-line input: one line on stderr (leglab: error: ...), exit 2 before any work, 1 for failures
during the run; outputs never lost or half-written; signals stop cleanly."""
import json
import os
import re
import signal
import subprocess
import sys
import time

import pytest

from leglab import cli


def _fails(capsys, argv, match, code=2):
    assert cli.main(argv) == code
    err = capsys.readouterr().err.strip().splitlines()
    assert err and err[-1].startswith("leglab: error: "), err
    assert match in err[-1], err[-1]
    return err[-1]


@pytest.mark.parametrize("argv,match", [
    (["jump", "--speed", "0"], "--speed = 0.0 is out of range"),
    (["jump", "--speed", "-1"], "--speed = -1.0 is out of range"),
    (["jump", "--speed", "nan"], "--speed = nan is out of range"),
    (["jump", "--speed", "inf"], "--speed = inf is out of range"),
    (["jump", "--fps", "0"], "--fps = 0 is out of range"),
    (["jump", "--fps", "-5"], "--fps = -5 is out of range"),
    (["jump", "--fps", "1000000"], "--fps = 1000000 is out of range"),
    (["jump", "--fps", "2.5"], "--fps = '2.5' is not an integer"),
    (["jump", "--flight", "x"], "--flight = 'x' is not a number"),
    (["squatjump", "--t-end", "0"], "--t-end = 0.0 is out of range"),
    (["threeseg", "bifurcation", "--design", "0:0:0"], "must be a finite number > 0"),
    (["threeseg", "bifurcation", "--design", "2:5"], "expected three numbers"),
    (["threeseg", "asymmetric", "--step", "0"], "--step = 0.0 is out of range"),
    (["threeseg", "asymmetric", "--step", "200"], "--step = 200.0 is out of range"),
    (["threeseg", "tables", "--png", "t.png"], "--png does not apply to 'threeseg tables'"),
    (["threeseg", "hop", "--png", "t.png"], "--png does not apply to 'threeseg hop'"),
    (["sweep", "simple", "--n", "1"], "--n = 1 is out of range"),
    (["sweep", "simple", "--k-min", "5e4"], "must be increasing"),
    (["springmass", "simple", "--v0", "0"], "--v0 = 0.0 is out of range"),
    (["optimize", "--max-evaluations", "0"], "--max-evaluations = 0 is out of range"),
    (["optimize", "--engine", "bullet"], "invalid choice: 'bullet'"),
    (["jump", "--out", "x.png"], "--out 'x.png' must end in .mp4"),
    (["jump", "--out", "x.avi"], "must end in .mp4"),
    (["jump", "--figure", "x.jpg"], "--figure 'x.jpg' must end in .png"),
    (["jump", "--no-video", "--figure", "x.pdf"], "must end in .png"),
    (["squatjump", "--out", "x.avi"], "must end in .mp4"),
    (["jump", "--heel", "soft"], "invalid choice"),
    (["nonsense"], "invalid choice"),
])
def test_bad_option_is_one_line_and_exit_2(tmp_path, capsys, monkeypatch, argv, match):
    monkeypatch.chdir(tmp_path)
    t = time.perf_counter()
    _fails(capsys, argv, match)
    assert time.perf_counter() - t < 3.0  # rejected before any simulation
    assert os.listdir(tmp_path) == []   # and nothing written (sweep --n 1 used to leave sweep.npz)


def test_outputs_that_collide_are_rejected_before_simulating(tmp_path):
    """leglab jump --out x.png used to write the video and then the figure over it; the suffix rule stops that
    (test above), and two outputs of the same kind may not share a file either."""
    from leglab.cli.common import UsageError, outputs
    with pytest.raises(UsageError, match="same file"):
        outputs(**{"--figure": (str(tmp_path / "a.png"), ".png"), "analysis figure": (str(tmp_path / "a.png"), ".png")})
    assert os.listdir(tmp_path) == []


def test_bad_onset_files_name_the_file(tmp_path, capsys):
    latin = tmp_path / "latin1.json"
    latin.write_bytes(b'{"SOL": 0.1, "GAS": "\\xe9"}'.replace(b"\\xe9", bytes([0xE9])))
    for cmd in (["squatjump", "--onsets", str(latin)], ["jump", "--no-video", "--onsets", str(latin)]):
        _fails(capsys, cmd, "is not UTF-8 text")
    boolean = tmp_path / "bool.json"
    boolean.write_text(json.dumps({"SOL": True, "GAS": 0.1, "VAS": 0, "RF": 0.03, "GLM": 0.02, "HAM": 0.01}))
    _fails(capsys, ["squatjump", "--onsets", str(boolean)], "['SOL'] = True is not a number")
    _fails(capsys, ["squatjump", "--onsets", str(tmp_path / "none.json")], "does not exist")


@pytest.mark.slow
@pytest.mark.parametrize("backend", ["bogus", "osmesa", "glfw"])
def test_unusable_rendering_backend_is_one_line_naming_mujoco_gl(tmp_path, backend):
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    env["MUJOCO_GL"] = backend
    res = subprocess.run([sys.executable, "-m", "leglab", "squatjump", "--out", str(tmp_path / "v.mp4")],
                         capture_output=True, text=True, env=env, timeout=120)
    lines = [line for line in res.stderr.strip().splitlines() if line.startswith("leglab:")]
    assert res.returncode == 2 and lines, res.stderr
    assert "MUJOCO_GL" in lines[-1] and "egl" in lines[-1]
    assert "Traceback" not in res.stderr and os.listdir(tmp_path) == []


def test_debug_shows_the_traceback(capsys):
    with pytest.raises(cli.UsageError):
        cli.main(["jump", "--speed", "0", "--debug"])


def _run_and_signal(tmp_path, sig):
    """Start a squat-jump video that overwrites an existing one; signal it once it is rendering frames."""
    video = tmp_path / "v.mp4"
    video.write_bytes(b"previous output")
    log = tmp_path.parent / f"{tmp_path.name}.stderr"
    with open(log, "w") as err_fh:
        # -X faulthandler: a crash (seen once in CI as -11 after SIGINT) prints its Python stack into the log
        proc = subprocess.Popen([sys.executable, "-X", "faulthandler", "-m", "leglab", "squatjump", "--out", str(video),
                                 "--speed", "0.05"],
                                stdout=subprocess.DEVNULL, stderr=err_fh, env={**os.environ, "MUJOCO_GL": "egl"})
        deadline = time.time() + 120
        while "rendering" not in log.read_text() and proc.poll() is None and time.time() < deadline:
            time.sleep(0.1)
        proc.send_signal(sig)
        proc.wait(timeout=120)
    return proc.returncode, log.read_text(), video


@pytest.mark.slow
@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signals_stop_cleanly_and_leave_previous_output(tmp_path, sig, code):
    rc, err, video = _run_and_signal(tmp_path, sig)
    assert rc == code, err
    last = err.strip().splitlines()[-1].split("\r")[-1]  # what a terminal shows after a progress bar
    assert "Traceback" not in err and last.startswith("leglab: ")
    assert video.read_bytes() == b"previous output"  # untouched
    assert sorted(os.listdir(tmp_path)) == ["v.mp4"]  # no temporary file left


def test_stale_temporary_file_of_a_killed_writer_is_removed_by_the_next_write(tmp_path):
    from leglab.util import io
    target = tmp_path / "r.json"
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    stale = tmp_path / f".r.json.{int(dead.stdout)}.abc123.json"
    stale.write_text("half")
    io.write_json(target, {"a": 1})
    assert sorted(os.listdir(tmp_path)) == ["r.json"]


def test_unwritable_figure_fails_before_the_long_work(tmp_path, capsys):
    t = time.perf_counter()
    _fails(capsys, ["threeseg", "workrange", "--png", str(tmp_path / "no" / "f.png")], "does not exist")
    assert time.perf_counter() - t < 3.0  # was: after 97 s of computing


@pytest.mark.slow
def test_text_output_warns_when_joint_stops_carry_load(capsys):
    assert cli.main(["squatjump", "--variant", "vansoest1993", "--t-end", "0.5"]) == 0
    out = capsys.readouterr().out
    assert "warning: a joint reached its range limit" in out


def test_squatjump_json_has_no_duplicate_keys(capsys):
    assert cli.main(["squatjump", "--json", "--t-end", "0.35"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert "peak_grf_y_N" in out and "peak_grf_y" not in out and "peak_grf_y_time" not in out


def test_threeseg_text_output_is_tidy(capsys):
    assert cli.main(["threeseg", "bifurcation"]) == 0
    out = capsys.readouterr().out
    assert "design: 2:5:5" in out and "0.1666" not in out


def _catches_sigterm(pid: int) -> bool:
    """True once the process has installed a SIGTERM handler (leglab's CLI does, Python itself does not)."""
    with open(f"/proc/{pid}/status") as fh:
        caught = next(line.split()[1] for line in fh if line.startswith("SigCgt:"))
    return bool(int(caught, 16) >> (signal.SIGTERM - 1) & 1)


def _optimize_and_signal(tmp_path, sig, after_s):
    """``leglab optimize`` over an existing onsets file with a fresh numba cache, signalled ``after_s`` seconds after
    its CLI installed the signal handlers: in its imports or its first compile (issue 22: 3 of 8 SIGINTs were
    swallowed there).  Timed from the handlers, not from the start: under CI's load the interpreter's own imports
    took over 1.5 s, and a signal there is Python's (a traceback), not leglab's."""
    out = tmp_path / "onsets.json"
    out.write_text('{"previous": true}\n')
    env = {**os.environ, "MUJOCO_GL": "egl", "LEGLAB_CACHE_DIR": str(tmp_path / "cache")}
    log = tmp_path / "stderr.txt"
    with open(log, "w") as err_fh:
        proc = subprocess.Popen([sys.executable, "-m", "leglab", "optimize", "--method", "nelder-mead",
                                 "--max-evaluations", "40", "--out", str(out)], stdout=subprocess.DEVNULL,
                                stderr=err_fh, env=env, cwd=tmp_path)
        deadline = time.time() + 60
        while proc.poll() is None and not _catches_sigterm(proc.pid) and time.time() < deadline:
            time.sleep(0.01)
        time.sleep(after_s)
        proc.send_signal(sig)
        proc.wait(timeout=180)
    return proc.returncode, log.read_text(), out


@pytest.mark.slow
@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="needs Linux's /proc to see the handlers")
@pytest.mark.parametrize("sig,code,after_s", [(signal.SIGINT, 130, t) for t in (0.0, 0.5, 1.0, 2.0)] +
                         [(signal.SIGTERM, 143, t) for t in (0.3, 0.8, 1.5)])
def test_a_signal_during_the_first_compile_ends_the_run_and_keeps_the_old_output(tmp_path, sig, code, after_s):
    rc, err, out = _optimize_and_signal(tmp_path, sig, after_s)
    assert rc == code, err
    assert out.read_text() == '{"previous": true}\n'
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != "cache") == ["onsets.json", "stderr.txt"]
    assert "Traceback" not in err


@pytest.mark.slow
def test_ctrl_c_to_the_process_group_stops_a_pooled_search_quietly(tmp_path):
    """The terminal sends SIGINT to every process of the group: pool workers ignore it and the parent ends the run
    (the workers printed KeyboardInterrupt tracebacks before)."""
    out = tmp_path / "onsets.json"
    out.write_text('{"previous": true}\n')
    log = tmp_path / "stderr.txt"
    with open(log, "w") as err_fh:
        proc = subprocess.Popen([sys.executable, "-m", "leglab", "optimize", "--method", "cma", "--engine", "mujoco",
                                 "--max-evaluations", "400", "--out", str(out)], stdout=subprocess.DEVNULL,
                                stderr=err_fh, env={**os.environ, "MUJOCO_GL": "egl"}, cwd=tmp_path,
                                start_new_session=True)
        deadline = time.time() + 120
        while "cma" not in log.read_text().lower() and proc.poll() is None and time.time() < deadline:
            time.sleep(0.2)
        time.sleep(3.0)   # the pool is working
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=120)
    err = log.read_text()
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err
    assert out.read_text() == '{"previous": true}\n'


# ---- messages name what the user gave (issue 22) ---------------------------------------------------------
def test_messages_name_the_users_input(tmp_path, capsys, monkeypatch):
    _fails(capsys, ["squatjump", "--t-end", "0.1", "--sto", ".sto"], "has no name before its .sto suffix")
    _fails(capsys, ["jump", "--out", "."], "--out '.' is a folder")
    _fails(capsys, ["squatjump", "--out", str(tmp_path) + "/"], "is a folder")
    _fails(capsys, ["squatjump", "--sto", str(tmp_path / ("a" * 260 + ".sto"))], "bytes long; this file system")
    _fails(capsys, ["threeseg", "hop", "--alpha0", "91"], "--alpha0 = 91.0 is out of range")
    _fails(capsys, ["threeseg", "map", "--phi0", "5", "--png", str(tmp_path / "m.png")],
           "--phi0 = 5 is out of range for the map")   # was: "phi12_0 (rad) = -0.087 ..."
    monkeypatch.setenv("LEGLAB_BACKEND", "bogus")
    _fails(capsys, ["squatjump", "--t-end", "0.1"], "the environment variable LEGLAB_BACKEND = 'bogus'")


def test_run_errors_name_the_input_that_caused_them(capsys):
    assert cli.main(["threeseg", "hop", "--phi0", "5"]) == 1
    err = capsys.readouterr().err
    assert "nominal angles 5.0° / 5.0°" in err and "Traceback" not in err


def test_a_legal_long_output_name_is_written(tmp_path, capsys):
    name = tmp_path / ("b" * 250 + ".sto")   # its temporary beside it would be longer than 255 bytes
    assert cli.main(["squatjump", "--t-end", "0.1", "--sto", str(name)]) == 0
    assert name.stat().st_size > 1000 and sorted(p.name for p in tmp_path.iterdir()) == [name.name]


def test_storage_files_that_are_not_tables_are_named_with_the_line(tmp_path):
    from leglab.outputs import export
    cases = {"binary.sto": (bytes(range(256)), "is not UTF-8 text"),
             "truncated.sto": (b"x\nendheader\ntime\tq\n0\t1\n0.1\t", "line 5: an empty value (a truncated row)"),
             "ragged.sto": (b"x\nendheader\ntime\tq\n0\t1\n0.1\n", "line 5: 1 values for 2 columns"),
             "garbled.sto": (b"x\nendheader\ntime\tq\n0\t1x\n", "line 4: '1x' is not a number"),
             "header.sto": (b"x\nnRows=two\nendheader\ntime\n0\n", "header nRows='two' is not a whole number"),
             "empty.sto": (b"x\nendheader\n", "no column labels")}
    for name, (data, expect) in cases.items():
        (tmp_path / name).write_bytes(data)
        with pytest.raises(ValueError, match=re.escape(expect)) as info:
            export.read_storage(tmp_path / name)
        assert name in str(info.value)


@pytest.mark.skipif(sys.platform != "linux", reason="RLIMIT_FSIZE")
def test_a_full_disk_names_the_file_the_user_asked_for(tmp_path):
    import resource

    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (2000, 2000))
    target = tmp_path / "big.sto"
    r = subprocess.run([sys.executable, "-m", "leglab", "squatjump", "--t-end", "0.2", "--sto", str(target)],
                       preexec_fn=limit, capture_output=True, text=True, env={**os.environ, "MUJOCO_GL": "egl"})
    assert r.returncode == 1
    assert r.stderr.strip().splitlines()[-1] == f"leglab: error: file too large while writing {str(target)!r}"
    assert list(tmp_path.iterdir()) == []


def test_no_warning_lines_leak_to_stderr(tmp_path):
    from leglab.physics import params
    onsets = {m: 1.7e308 for m in params.MUSCLES}   # far-off onsets overflowed inside the stimulation (warning)
    f = tmp_path / "on.json"
    f.write_text(json.dumps(onsets))
    env = {**os.environ, "MUJOCO_GL": "egl"}
    r = subprocess.run([sys.executable, "-m", "leglab", "squatjump", "--t-end", "0.1", "--onsets", str(f)],
                       capture_output=True, text=True, env=env)
    assert "Warning" not in r.stderr and ".py:" not in r.stderr, r.stderr
    env = {k: v for k, v in env.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    r = subprocess.run([sys.executable, "-m", "leglab", "squatjump", "--t-end", "0.1", "--out",
                        str(tmp_path / "v.mp4")], capture_output=True, text=True, env={**env, "MUJOCO_GL": "glfw"})
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert "MUJOCO_GL=glfw failed" in r.stderr


def test_warnings_are_one_line_without_source(monkeypatch, capsys):
    """Issue 22: warnings leaked with their source file and line to stderr; now one 'leglab: warning:' line each
    (``--debug`` shows Python's form)."""
    import warnings

    from leglab.cli import twoseg

    def warn_then_run(args, run=twoseg.run):
        warnings.warn("something to know\nsecond line", RuntimeWarning, stacklevel=1)
        return run(args)
    monkeypatch.setattr(cli, "build_parser", lambda real=cli.build_parser: _with_func(real(), warn_then_run))
    assert cli.main(["twoseg", "--json"]) == 0
    err = capsys.readouterr().err
    assert "leglab: warning: something to know" in err and ".py:" not in err and "second line" not in err


def _with_func(parser, func):
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    sub.choices["twoseg"].set_defaults(func=func)
    return parser


@pytest.mark.parametrize("argv, match", [
    # the library's ranges (springmass.validate_inputs), named by the option: 1e7 and 1000 passed argparse before
    (["springmass", "simple", "--k", "1e7"], "--k = 10000000.0 is out of range; expected a number in (0.0, 10000000.0)"),
    (["springmass", "simple", "--mass", "1000"], "--mass = 1000.0 is out of range; expected a number in [1.0, 1000.0)"),
    (["springmass", "lengthening", "--eps", "0.05"], "--eps = 0.05 is out of range"),
    (["sweep", "simple", "--n", "3", "--alpha-max", "90"], "--alpha-min/--alpha-max = 90.0 is out of range"),
    (["sweep", "twomass", "--n", "3", "--v0", "50"], "--v0 = 50.0 is out of range"),
])
def test_spring_mass_options_are_checked_by_the_library_and_named_by_the_option(capsys, argv, match):
    _fails(capsys, argv, match)


def test_a_sweep_and_a_fit_refuse_a_bad_input_before_any_simulation(monkeypatch):
    """The grid's corners (and the fit's givens) are checked first: no simulation runs for a box partly outside the
    valid range, and an argument error never becomes a NaN grid point or a 1e4 residual."""
    import numpy as np

    from leglab.analytic import springmass as sm
    from leglab.util.validate import ArgumentError
    calls = []
    monkeypatch.setattr(sm.studies, "_sweep_point", lambda args: calls.append(args) or (1.0, 0.1, 1.0))
    with pytest.raises(ArgumentError, match=r"alpha0_deg = 95.0 is out of range"):
        sm.sweep("simple", alpha0_deg=np.array([40.0, 95.0]), k=np.array([1e4]), executor="serial")
    with pytest.raises(ArgumentError, match=r"unexpected keyword argument 'spin'"):
        sm.sweep("simple", alpha0_deg=np.array([40.0]), k=np.array([1e4]), executor="serial", spin=1.0)
    assert calls == []
    t = np.linspace(0.0, 0.1, 20)
    with pytest.raises(ArgumentError, match=r"mass = 0.5 is out of range"):
        sm.fit(t, np.zeros(20), np.ones(20), mass=0.5, v0=8.0, alpha0_deg=60.0, executor="serial")


def _subcommand_options():
    """(subcommand, positional arguments that make a valid line, option) for every option that takes a value,
    from the parser itself: a new option is covered without new test code."""
    import argparse
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for name, p in sub.choices.items():
        positionals = [a.choices and next(iter(a.choices)) for a in p._actions if not a.option_strings
                       and not isinstance(a, argparse._HelpAction)]
        required = [a.option_strings[-1] for a in p._actions if a.option_strings and a.required]
        for a in p._actions:
            if a.option_strings and a.nargs is None and not isinstance(a, (argparse._StoreTrueAction,
                                                                           argparse._StoreFalseAction,
                                                                           argparse._HelpAction)):
                others = [x for o in required if o != a.option_strings[-1] for x in (o, "1")]   # any non-empty value
                yield name, [str(x) for x in positionals] + others, a.option_strings[-1]


@pytest.mark.parametrize("sub,positionals,option", list(_subcommand_options()))
def test_an_empty_value_is_refused_naming_the_option(sub, positionals, option, capsys):
    """Issue 35, class 2: an empty name ("--opensim ''") was taken as no option and ran the defaults."""
    assert cli.main([sub, *positionals, option, ""]) == 2
    err = capsys.readouterr().err
    assert err.startswith("leglab: error:") and err.count("\n") == 1 and (option in err or "''" in err), err


def test_threeseg_refuses_every_option_its_action_ignores(capsys):
    """Issue 35, class 2: 'threeseg tables --nu 7' printed the tables and ignored --nu."""
    from leglab.cli import threeseg
    values = {"--design": "2:5:5", "--png": "x.png"}
    options = [o for _, pos, o in _subcommand_options() if _ == "threeseg"]
    for what, uses in threeseg.USES.items():
        for option in options:
            if option in uses or option == "--json":
                continue
            assert cli.main(["threeseg", what, option, values.get(option, "5")]) == 2, (what, option)
            assert f"{option} does not apply to 'threeseg {what}'" in capsys.readouterr().err
    assert cli.main(["threeseg", "bifurcation", "--desi", "2:5:5", "--json"]) == 0   # a prefix argparse accepts
    assert cli.main(["threeseg", "tables", "--n", "7"]) == 2 and "--nu does not apply" in capsys.readouterr().err


@pytest.mark.parametrize("existing", [True, False])
def test_a_table_file_inside_the_opensim_set_is_refused_before_any_work(tmp_path, capsys, existing):
    """Issue 35, class 1: '--sto DIR/states.sto --opensim DIR' overwrote one file with the other's content."""
    folder = tmp_path / "osim"
    if existing:
        folder.mkdir()
    for option, name in (("--sto", "states.sto"), ("--mot", "grf.mot"), ("--mot", "coordinates.mot")):
        assert cli.main(["jump", "--no-video", option, str(folder / name), "--opensim", str(folder)]) == 2
        err = capsys.readouterr().err
        assert "is the same file as" in err and name in err, err
    assert not any(folder.iterdir()) if existing else not folder.exists()


def _rows(rows):
    return "t,Fx,Fy\n" + "".join(f"{r}\n" for r in rows)


_GOOD = [f"{i * 0.001},{i},{100 + i}" for i in range(12)]


@pytest.mark.parametrize("kind,content,match", [
    ("onsets", '{"SOL": 1' + "0" * 5000 + "}", "holds a value that cannot be read as a number"),
    ("csv", _rows(_GOOD[:3] + ["0.003,1,\xe9"] + _GOOD[4:]).encode("latin-1"), "is not UTF-8 text"),
    ("csv", _rows(_GOOD[:3] + ["0.003,nan,5"] + _GOOD[4:]), "line 5 has a non-finite fx"),
    ("csv", _rows(_GOOD[:3] + ["inf,1,5"] + _GOOD[4:]), "line 5 has a non-finite t"),
])
def test_a_bad_input_file_is_named_with_what_is_wrong(tmp_path, capsys, kind, content, match):
    """Issue 35, class 6: these messages named neither the file nor the value."""
    path = tmp_path / ("in.json" if kind == "onsets" else "in.csv")
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    argv = (["jump", "--no-video", "--onsets", str(path)] if kind == "onsets"
            else ["fit", str(path), "--mass", "75", "--v0", "8", "--alpha0", "60"])
    assert cli.main(argv) in (1, 2)
    err = capsys.readouterr().err
    assert match in err and str(path) in err and err.count("\n") == 1, err


def test_no_usable_temporary_folder_is_one_line_with_what_to_do(monkeypatch, capsys):
    from leglab.cli import threeseg

    def full(*args):
        raise FileNotFoundError(2, "No usable temporary directory found in ['/tmp', '/var/tmp', '/usr/tmp']")
    monkeypatch.setitem(threeseg.WHAT, "tables", full)
    assert cli.main(["threeseg", "tables"]) == 1
    err = capsys.readouterr().err
    assert "no temporary folder can be written" in err and "TMPDIR" in err


_VALUES = {"--speed": ["0.5"], "--fps": ["60"], "--color-by": ["force"], "--no-muscles": [], "--panel": [],
           "--flight": ["0.2"], "--optimum": ["global"], "--start": ["x.json"], "--starts": ["3"], "--seed": ["3"],
           "--max-lengthening": ["0.1"], "--device": ["cpu"]}
#: a context in which each rule's option does not apply, and one in which it does
_CONTEXTS = {"jump": {"--optimum": (["--onsets", "x.json"], []), "*": (["--no-video"], [])},
             "squatjump": {"*": ([], ["--out", "v.mp4"])},
             "optimize": {"--start": (["--method", "global"], ["--method", "cma"]),
                          "--starts": (["--method", "cma"], ["--method", "global"]),
                          "--seed": (["--method", "nelder-mead"], ["--method", "cma"]),
                          "--device": (["--engine", "planar"], ["--engine", "warp"])},
             "sweep": {"--max-lengthening": (["simple"], ["lengthening"])}}


def _rule_cases():
    from leglab.cli import jump, optimize, squatjump, sweep
    for module in (jump, optimize, squatjump, sweep):
        command = module.__name__.rsplit(".", 1)[-1]
        for option in module.RULES:
            ctx = _CONTEXTS[command]
            yield pytest.param(command, option, *ctx.get(option, ctx.get("*")), id=f"{command} {option}")


@pytest.mark.parametrize("command,option,off,on", list(_rule_cases()))
def test_an_option_the_run_would_ignore_is_refused_before_any_work(capsys, command, option, off, on):
    """Issue 35, class 2: '--no-video --fps 60', 'optimize --method cma --starts 3', 'jump --onsets F --optimum ...'
    ignored the option without a word.  Every rule of every subcommand (jump, squatjump, optimize: RULES) is refused
    where it does not apply, at once (before any file is read), and passes the rule where it does."""
    from leglab.cli import build_parser
    from leglab.cli.__init__ import _given_options
    from leglab.cli.common import refuse_inapplicable
    t = time.perf_counter()
    assert cli.main([command, *off, option, *_VALUES[option]]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"leglab: error: {option} ") and "drop it" in err, err
    assert time.perf_counter() - t < 5.0
    argv = [command, *on, option, *_VALUES[option]]
    args = build_parser().parse_args(argv)
    args.given = _given_options(build_parser(), command, argv)
    module = __import__(f"leglab.cli.{command}", fromlist=["RULES"])
    refuse_inapplicable(args, module.RULES)   # applies: no refusal


def test_a_jump_that_fails_while_writing_leaves_the_earlier_outputs_whole(tmp_path, monkeypatch, capsys):
    """Issue 35, class 1: the figures and tables were written one after another, so a failure (a full disk, Ctrl-C)
    in the middle left a new figure beside the earlier tables.  They are staged and moved in as one set."""
    from leglab.outputs import figures
    argv = ["jump", "--no-video", "--figure", str(tmp_path / "g.png"), "--sto", str(tmp_path / "s.sto"),
            "--csv", str(tmp_path / "s.csv"), "--heel", "fixation"]
    assert cli.main(argv) == 0
    before = {f.name: f.read_bytes() for f in tmp_path.iterdir()}
    assert set(before) == {"g.png", "g_analysis.png", "s.sto", "s.csv"}

    def full_disk(*args, **kwargs):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(figures, "longjump_analysis_figure", full_disk)   # after g.png is written
    assert cli.main([*argv[:-1], "pad"]) == 1
    assert "No space left" in capsys.readouterr().err
    assert {f.name: f.read_bytes() for f in tmp_path.iterdir()} == before   # nothing new, nothing staged left


def test_a_squat_jump_that_fails_while_writing_leaves_the_earlier_outputs_whole(tmp_path, monkeypatch, capsys):
    """Issue 35, class 1, for ``leglab squatjump``: its figure and tables were written one after another."""
    from leglab.outputs import export
    argv = ["squatjump", "--figure", str(tmp_path / "g.png"), "--mot", str(tmp_path / "s.mot"),
            "--csv", str(tmp_path / "s.csv"), "--t-end", "0.35"]
    assert cli.main(argv) == 0
    before = {f.name: f.read_bytes() for f in tmp_path.iterdir()}
    assert set(before) == {"g.png", "s.mot", "s.csv"}

    def full_disk(*args, **kwargs):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(export, "write_csv", full_disk)   # after the figure and the motion file are written
    assert cli.main([*argv[:-1], "0.3"]) == 1
    assert "No space left" in capsys.readouterr().err
    assert {f.name: f.read_bytes() for f in tmp_path.iterdir()} == before   # nothing new, nothing staged left


def test_a_sweep_that_fails_while_writing_leaves_the_earlier_outputs_whole(tmp_path, monkeypatch, capsys):
    """Issue 35, class 1, for ``leglab sweep``: its grids (.npz) and figure were written one after another."""
    from leglab.outputs import figures
    argv = ["sweep", "simple", "--n", "2", "--png", str(tmp_path / "s.png"), "--npz", str(tmp_path / "s.npz")]
    assert cli.main([*argv, "--k-max", "30000"]) == 0
    before = {f.name: f.read_bytes() for f in tmp_path.iterdir()}
    assert set(before) == {"s.png", "s.npz"}

    def full_disk(*args, **kwargs):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(figures, "sweep_figure", full_disk)   # after the grids are written
    assert cli.main([*argv, "--k-max", "20000"]) == 1
    assert "No space left" in capsys.readouterr().err
    assert {f.name: f.read_bytes() for f in tmp_path.iterdir()} == before   # nothing new, nothing staged left


@pytest.mark.parametrize("kind,code,word", [("int", 130, "interrupted"), ("term", 143, "terminated")])
def test_a_signal_whose_exception_an_import_converted_still_stops_the_run(monkeypatch, capsys, kind, code, word):
    """CI: a SIGINT inside a C extension's import came out as 'leglab: error: ImportError: initialization failed'
    (exit 1); the pending signal decides the outcome."""
    from leglab.util import interrupts

    def run(args):
        interrupts._state["pending"] = KeyboardInterrupt if kind == "int" else interrupts.Terminated
        raise ImportError("initialization failed")
    monkeypatch.setattr(cli, "build_parser", lambda real=cli.build_parser: _with_func(real(), run))
    assert cli.main(["twoseg"]) == code
    err = capsys.readouterr().err
    assert f"leglab: {word}" in err and "ImportError" not in err
    assert not interrupts.pending()

