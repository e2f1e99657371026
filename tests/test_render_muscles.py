"""Muscles in the video: each MTC drawn along its display path and coloured by its activation or force."""
import copy

import imageio_ffmpeg
import numpy as np
import pytest

from leglab.jumpers import longjump, squatjump
from leglab.outputs import render


@pytest.fixture(scope="module")
def jump():
    result = longjump.simulate()
    return longjump.build_model(display=True), result


def _with(result, key, muscle, value):
    r = copy.copy(result)
    trace = dict(getattr(result, key))
    trace[muscle] = np.full_like(trace[muscle], value)
    setattr(r, key, trace)
    return r


def _redness(a, b):
    """Mean (R - B) of frame a over the pixels where a and b differ, and how many differ."""
    diff = np.abs(a.astype(int) - b.astype(int)).sum(axis=2) > 60
    return float((a[diff, 0].astype(int) - a[diff, 2].astype(int)).mean()), int(diff.sum())


def _read(path):
    gen = imageio_ffmpeg.read_frames(str(path))
    meta = next(gen)
    w, h = meta["size"]
    return [np.frombuffer(f, np.uint8).reshape(h, w, 3) for f in gen]


@pytest.mark.slow
def test_a_muscles_colour_follows_its_activation(jump, tmp_path):
    model, result = jump
    k = int(np.searchsorted(result.t, 0.04))
    low, high = _with(result, "q", "VAS", 0.0), _with(result, "q", "VAS", 1.0)
    f_low = render.render_frames(model, low, samples=[k])[0]
    f_high = render.render_frames(model, high, samples=[k])[0]
    red_high, n = _redness(f_high, f_low)
    red_low, _ = _redness(f_low, f_high)
    assert n > 200                      # the VAS capsules (and its read-out swatch) changed colour
    assert red_high > 100 and red_low < 0   # red when active, grey-blue at rest
    # the same after H.264 encoding and reading the video back
    paths = []
    for name, r in (("low", low), ("high", high)):
        paths.append(render.render_video(model, r, tmp_path / f"{name}.mp4", fps=30, speed=0.5))
    v_low, v_high = _read(paths[0]), _read(paths[1])
    assert len(v_low) == len(v_high) > 3
    red_high, n = _redness(v_high[1], v_low[1])
    red_low, _ = _redness(v_low[1], v_high[1])
    assert n > 200 and red_high > 80 and red_low < 0


def test_colour_by_force_and_the_panel(jump):
    model, result = jump
    k = int(np.searchsorted(result.t, 0.04))
    f_max = float(model.actuator_user[model.actuator("GLM").id][0])
    low, high = _with(result, "fse", "GLM", 0.0), _with(result, "fse", "GLM", f_max)
    a = render.render_frames(model, high, samples=[k], color_by="force")[0]
    b = render.render_frames(model, low, samples=[k], color_by="force")[0]
    red, n = _redness(a, b)
    assert n > 100 and red > 100
    plain = render.render_frames(model, result, samples=[k], width=640, height=480)[0]
    panel = render.render_frames(model, result, samples=[k], width=640, height=480, panel=True)[0]
    assert plain.shape == (480, 640, 3) and panel.shape[0] == 480 and panel.shape[1] > 640
    side = panel[:, 640:]
    blue = (side[:, :, 2] > 150) & (side[:, :, 0] < 80)  # the F_y curve drawn so far
    assert blue.sum() > 20
    with pytest.raises(ValueError, match="color_by = 'colour' is unknown"):
        render.render_frames(model, result, samples=[k], color_by="colour")


def test_squat_jump_video_draws_its_muscles():
    kw = squatjump.reference_inputs("casius2013")
    result = squatjump.simulate(**kw, t_end=0.2)
    model = squatjump.build_model(kw["variant"], kw["segments"], display=True)
    k = len(result.t) // 2
    with_m = render.render_frames(model, result, samples=[k])[0]
    without = render.render_frames(model, result, samples=[k], muscles=False)[0]
    _, n = _redness(with_m, without)
    assert n > 500


def test_frames_stream_to_the_encoder_one_at_a_time(jump, tmp_path, monkeypatch):
    """Issue 22: every frame was held in memory before encoding (17.7 GB for 19 201 frames).  Now each frame goes to
    the writer as soon as it is drawn: never more than one frame is alive between the renderer and the encoder."""
    model, result = jump
    alive, most, written = [0], [0], []
    real = render._frame

    def counted(*a, **k):
        alive[0] += 1
        most[0] = max(most[0], alive[0])
        return real(*a, **k)

    class Writer:
        def __init__(self, path, shape, fps):
            self.shape = shape

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            return False

        def add_image(self, img):
            assert img.shape[:2] == self.shape
            written.append(img.shape)
            alive[0] -= 1

    class Media:
        VideoWriter = Writer
    monkeypatch.setattr(render, "_frame", counted)
    monkeypatch.setattr(render, "_ffmpeg", lambda: Media)
    render.render_video(model, result, tmp_path / "v.mp4", fps=10, speed=1.0, width=160, height=120, panel=True)
    assert len(written) == len(render.frame_times(float(result.t[-1]), 10, 1.0)) and most[0] == 1
    assert [f.name for f in tmp_path.iterdir()] == ["v.mp4"]   # moved into place; no temporary is left


def test_frame_caps_are_checked_before_the_simulation(tmp_path, monkeypatch, capsys):
    from leglab import cli
    from leglab.jumpers import squatjump as sj

    def never(*a, **k):
        raise AssertionError("simulated")
    monkeypatch.setattr(sj, "simulate", never)
    monkeypatch.setattr(longjump, "simulate", never)
    argv = ["squatjump", "--t-end", "5", "--speed", "0.01", "--fps", "240", "--out", str(tmp_path / "a.mp4")]
    assert cli.main(argv) == 2
    assert "frames; at most" in capsys.readouterr().err
    assert cli.main(["jump", "--flight", "2", "--speed", "0.01", "--fps", "240", "--out", str(tmp_path / "b.mp4")]) == 2
    err = capsys.readouterr().err
    assert "2.4 s" in err and "ValueError" not in err


def test_the_grf_arrow_has_a_colour_no_muscle_has(jump):
    levels = np.linspace(0.0, 1.0, 101)
    gap = min(float(np.linalg.norm(render.muscle_color(x)[:3] - np.array(render.GRF_RGBA[:3]))) for x in levels)
    assert gap > 0.3   # was the same red as a fully active muscle
    result = longjump.simulate(flight=0.35)   # the video's jump: contact, then flight
    panel = render._Panel(result, 200, 120)
    assert result.contact_time < panel.t_end <= 1.2 * result.contact_time + 1e-12 < float(result.t[-1])


@pytest.mark.parametrize("domain,task", [("longjump", "max_distance"), ("squatjump", "max_height")])
def test_a_task_render_shows_the_muscles_coloured_by_activation(domain, task):
    """Issue 24: dm_control renders showed bare segments.  The MJCF's path tendons are drawn, red when active: the
    frame with full stimulation differs from one with the tendons hidden in many pixels, and those are red."""
    import mujoco

    from leglab import tasks
    env = tasks.load(domain, task)
    env.reset()
    for _ in range(15):
        env.step(np.ones(6))
    phys = env.physics
    shown = phys.render(240, 320, camera_id="side")
    from dm_control.mujoco import wrapper
    from dm_control.mujoco.engine import Physics
    option = wrapper.core.MjvOption()
    option.flags[mujoco.mjtVisFlag.mjVIS_TENDON] = False
    hidden = Physics.render(phys, 240, 320, camera_id="side", scene_option=option)
    red, n = _redness(shown, hidden)
    q = phys.active_state()
    assert n > 150, n                                  # the six paths are drawn
    paths = render.path_tendons(phys.model.ptr)
    for i, m in enumerate(("SOL", "GAS", "VAS", "RF", "GLM", "HAM")):   # each in leglab's colour of its q
        assert np.array_equal(phys.model.ptr.tendon_rgba[paths[m]], render.muscle_color(q[i]))
    # red where active (R - B of the colour is 255 (1.09 q - 0.25), lowered by the shading), grey-blue where not
    assert (red > 30) if q.mean() > 0.6 else (red < 60), (red, q.mean())


def test_the_model_files_open_without_leglab():
    """python -m mujoco.viewer opens the scene files as they are: they compile and step with plain MuJoCo (no leglab
    callbacks: the muscles are inert, zero force) and carry the six display paths."""
    import mujoco

    from leglab.sim import engine, mjcf
    for name in ("longjump", "squatjump"):
        m = mujoco.MjModel.from_xml_path(str(mjcf.model_dir() / name / "scene.xml"))
        assert not engine.installed()
        d = mujoco.MjData(m)
        for _ in range(50):
            mujoco.mj_step(m, d)
        assert np.all(np.isfinite(d.qpos)) and np.all(d.actuator_force == 0.0)
        assert len(render.path_tendons(m)) == 6

