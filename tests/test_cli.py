"""The command line, end to end: video, figure, JSON, and errors that leave no partial files."""
import json
import os
import subprocess
import sys

import imageio_ffmpeg
import pytest

from leglab import cli


@pytest.mark.slow
def test_squatjump_json_video_and_figure(tmp_path, capsys):
    video, fig = tmp_path / "j.mp4", tmp_path / "j.png"
    assert cli.main(["squatjump", "--json", "--out", str(video), "--figure", str(fig), "--speed", "1"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["video"] == str(video) and out["figure"] == str(fig)
    assert out["apex_height"] == pytest.approx(1.479, abs=2e-3)
    frames, secs = imageio_ffmpeg.count_frames_and_secs(str(video))
    assert frames == 19 and secs == pytest.approx(0.63, abs=0.05)  # 0.6 s at 30 fps, real time
    assert fig.stat().st_size > 10_000
    assert sorted(os.listdir(tmp_path)) == ["j.mp4", "j.png"]  # no temporary files left
    umask = os.umask(0)
    os.umask(umask)
    assert (video.stat().st_mode & 0o777) == 0o666 & ~umask


def _error(capsys, argv, match, code=2):
    assert cli.main(argv) == code
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith("leglab: error: ") and match in err, err


def test_unwritable_output_is_a_clear_error(tmp_path, capsys):
    _error(capsys, ["squatjump", "--out", str(tmp_path / "missing" / "j.mp4")], "does not exist")


def test_bad_onset_file(tmp_path, capsys):
    bad = tmp_path / "on.json"
    bad.write_text(json.dumps({"SOL": 0.1}))
    _error(capsys, ["squatjump", "--onsets", str(bad)], "missing switch time")
    bad.write_text("{not json")
    _error(capsys, ["squatjump", "--onsets", str(bad)], "not valid JSON")


@pytest.mark.slow
def test_module_entry_point_runs_from_any_directory(tmp_path):
    res = subprocess.run([sys.executable, "-m", "leglab", "squatjump", "--json", "--t-end", "0.35"],
                         cwd=tmp_path, capture_output=True, text=True, check=True)
    assert json.loads(res.stdout)["takeoff_time"] == pytest.approx(0.2867, abs=1e-3)


@pytest.mark.slow
def test_jump_json_video_and_figure(tmp_path, capsys):
    video = tmp_path / "jump.mp4"
    assert cli.main(["jump", "--json", "--out", str(video), "--speed", "1", "--flight", "0.1"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("distance_m", "contact_time_s", "takeoff_angle_deg", "takeoff_speed_m_s", "passive_peak_N",
                "passive_peak_time_s", "active_peak_N", "active_peak_time_s", "k_act_N_per_m", "stv", "video",
                "figure"):
        assert key in out, key
    assert out["video"] == str(video) and out["figure"] == str(tmp_path / "jump.png")
    # the ch. V quantities of the touch-down issue, with their physical ranges
    assert 0 < out["knee_flexion_deg"] < 90 and 0 < out["ankle_flexion_deg"] < 90
    assert set(out["preactivation"]) == {"SOL", "GAS", "VAS", "RF", "GLM", "HAM"}
    assert all(0.0 <= v <= 1.0 for v in out["preactivation"].values())
    starts_ends = [x for iv in out["heel_load_intervals_s"] for x in iv]
    assert starts_ends == sorted(starts_ends) and all(0 <= x for x in starts_ends)
    assert out["passive_fx_fy_ratio"] > 0 and 0.0 < out["foot_dy_m"] < 0.2
    assert len(out["rc_active"]) == 2 and out["rc_active"][0] <= out["rc_active"][1]
    # leglab's stored optimum preactivates SOL right up to its feasibility limit (docs/discussion.md)
    assert any(line.startswith("SOL: N_PREACT") for line in out["optimum_on_bound"])
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(video))
    assert frames >= 6
    assert sorted(os.listdir(tmp_path)) == ["jump.mp4", "jump.png", "jump_analysis.png"]


def test_jump_rejects_bad_onsets_and_paths(tmp_path, capsys):
    bad = tmp_path / "o.json"
    bad.write_text(json.dumps({"onsets": {"SOL": 0.1}}))
    _error(capsys, ["jump", "--onsets", str(bad), "--no-video"], "missing")
    _error(capsys, ["jump", "--out", str(tmp_path / "no" / "j.mp4")], "does not exist")
    assert os.listdir(tmp_path) == ["o.json"]


@pytest.mark.slow
def test_optimize_writes_onsets_that_jump_accepts(tmp_path, capsys):
    out = tmp_path / "best.json"
    assert cli.main(["optimize", "--method", "nelder-mead", "--max-evaluations", "8", "--out", str(out), "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["n_evaluations"] == 8 and out.exists()
    assert cli.main(["jump", "--onsets", str(out), "--no-video", "--figure", str(tmp_path / "f.png"), "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["distance_m"] == pytest.approx(res["distance_m"], abs=1e-9)


@pytest.mark.slow
def test_optimize_global_reports_its_starts(tmp_path, capsys):
    out = tmp_path / "g.json"
    assert cli.main(["optimize", "--starts", "2", "--max-evaluations", "60", "--out", str(out), "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["method"] == "global" and len(res["start_distances_m"]) == 2 and 1 <= res["agreeing_starts"] <= 2
    assert res["n_evaluations"] <= 60 and abs(res["distance_m"] - max(res["start_distances_m"])) < 1e-9
    stored = json.loads(out.read_text())
    assert stored["n_starts"] == 2 and stored["onsets"] == res["onsets"]


def test_optimize_refuses_a_budget_below_the_starts_before_any_work(capsys):
    _error(capsys, ["optimize", "--max-evaluations", "8"],  # the library's rule, named by the option
           "--max-evaluations = 8 is out of range; expected an integer in [160, inf) (at least 20 per start, 8 starts)")
    _error(capsys, ["optimize", "--start", "x.json"], "--start is for --method nelder-mead or cma")


@pytest.mark.slow
def test_optimize_on_the_planar_twin_reports_both_engines(tmp_path, capsys):
    out = tmp_path / "best.json"
    assert cli.main(["optimize", "--method", "cma", "--max-evaluations", "12", "--engine", "planar", "--out", str(out),
                     "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["engine"] == "planar" and res["distances_m"]["mujoco"] == res["distance_m"]
    assert abs(res["distances_m"]["planar"] - res["distances_m"]["mujoco"]) < 1e-9
    assert json.loads(out.read_text())["engine"] == "planar"


def test_threeseg_tables_json(capsys):
    assert cli.main(["threeseg", "tables", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["tab2"][3]["phi_0_crit_deg"] == pytest.approx(171.0, abs=0.05)
    assert out["tab1"][4]["phi23_crit_deg"] == pytest.approx(156.4, abs=0.05)


@pytest.mark.slow
def test_springmass_sweep_fit_twoseg(tmp_path, capsys):
    assert cli.main(["springmass", "twomass", "--json", "--png", str(tmp_path / "g.png")]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["passive_peak"] > out["active_peak"] > 0 and (tmp_path / "g.png").exists()
    assert cli.main(["sweep", "simple", "--n", "5", "--json", "--png", str(tmp_path / "s.png"),
                     "--npz", str(tmp_path / "s.npz")]) == 0
    assert json.loads(capsys.readouterr().out)["optimum"]["distance"] > 5
    from leglab.analytic import springmass
    r = springmass.simulate("twomass")
    csv = tmp_path / "grf.csv"
    csv.write_text("t,Fx,Fy\n" + "\n".join(f"{t},{fx},{fy}" for t, (fx, fy) in zip(r.t[::4], r.grf[::4])))
    assert cli.main(["fit", str(csv), "--mass", "75", "--v0", "8.2", "--alpha0", "61", "--json"]) == 0
    fit = json.loads(capsys.readouterr().out)
    assert fit["parameters"]["k"] == pytest.approx(14.6e3, rel=1e-3)
    assert cli.main(["twoseg", "--json", "--png", str(tmp_path / "t.png")]) == 0
    assert json.loads(capsys.readouterr().out)["distance"] == pytest.approx(6.3, abs=0.01)
    assert (tmp_path / "t.png").stat().st_size > 20_000
    bad = tmp_path / "bad.csv"
    bad.write_text("time,F\n1,2\n")
    _error(capsys, ["fit", str(bad), "--mass", "75", "--v0", "8.2", "--alpha0", "61"], "missing column")


@pytest.mark.slow
def test_installed_package_finds_all_its_data(tmp_path):
    """From outside the checkout: models, the stored optimum and the task scenes come from the package."""
    code = ("import leglab, numpy as np; from leglab import tasks; from leglab.jumpers import longjump; "
            "from leglab.sim import mjcf; "
            "print(mjcf.model_dir()); print(longjump.stored_optimum()['VAS']); "
            "env = tasks.load('longjump', 'max_distance'); env.reset(); print(env.step(np.ones(6)).reward)")
    res = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True,
                         env={**os.environ, "MUJOCO_GL": "egl"})
    lines = res.stdout.split()
    assert lines[0].endswith("models") and float(lines[1]) < 0 and float(lines[2]) == 0.0


def test_readme_documents_every_subcommand_and_option():
    """Issue 24: the README omitted four subcommands and many options.  Its command reference is generated from the
    parser, and every option has a help text."""
    import argparse
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    readme = (root / "README.md").read_text()
    sub = next(a for a in cli.build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, sp in sub.choices.items():
        assert f"#### `leglab {name}`" in readme and f"leglab {name}" in readme.split("### Command reference")[0]
        for a in sp._actions:
            if a.option_strings and not isinstance(a, argparse._HelpAction):
                assert a.help, f"leglab {name} {a.option_strings[-1]} has no help text"
                assert f"`{', '.join(a.option_strings)}" in readme, (name, a.option_strings)
    r = subprocess.run([sys.executable, str(root / "scripts" / "cli_reference.py"), "--check"], capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr


def test_sweep_max_lengthening_straight_is_the_library_s_bounded_sweep(tmp_path, capsys):
    """The ch. II Fig. 5 D-I sweeps of the report are bounded by the straight leg (issue 31); the CLI offers it."""

    import numpy as np

    from leglab.analytic import springmass as sm
    argv = ["sweep", "lengthening", "--n", "3", "--alpha-min", "40", "--alpha-max", "70", "--k-min", "8000",
            "--k-max", "30000", "--png", str(tmp_path / "s.png"), "--npz", str(tmp_path / "s.npz"), "--json"]
    assert cli.main([*argv, "--max-lengthening", "straight"]) == 0
    got = json.loads(capsys.readouterr().out)
    ref = sm.sweep("lengthening", alpha0_deg=np.linspace(40, 70, 3), k=np.linspace(8000, 30000, 3), executor="serial",
                   max_lengthening=sm.reference_lengthening())
    assert got["optimum"]["distance"] == pytest.approx(ref.optimum["distance"], rel=1e-12)
    assert cli.main(argv) == 0   # unbounded: a different grid of distances
    assert json.loads(capsys.readouterr().out)["optimum"]["distance"] != got["optimum"]["distance"]
