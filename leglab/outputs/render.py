"""Off-screen video (EGL) and figures from a result.  No physics here: frames replay recorded states."""
from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterator, Sequence
from typing import TYPE_CHECKING

import numpy as np

from leglab.results import MuscleJumpResult
from leglab.util.io import atomic_path, check_writable
from leglab.util.validate import choice, number

if TYPE_CHECKING:  # mujoco is imported where frames are drawn
    import mujoco


def _ffmpeg():
    import imageio_ffmpeg
    import mediapy
    mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())
    return mediapy


FPS_RANGE = (1, 240)
SPEED_RANGE = (0.01, 10.0)   # playback speed, x real time
MAX_FRAMES = 20_000         # ~10 min at 30 fps; beyond that a video of a 1 s jump is a mistyped option


def check_video_options(fps, speed) -> tuple[int, float]:
    """Validated (fps, speed) of a video (TypeError/ValueError naming the option and its range)."""
    return (number("fps", fps, *FPS_RANGE, integer=True), number("speed", speed, *SPEED_RANGE))


def frame_times(t_end: float, fps: int, speed: float) -> np.ndarray:
    """Simulation times shown in a video of ``fps`` frames/s played at ``speed`` x real time."""
    fps, speed = check_video_options(fps, speed)
    n = max(int(np.floor(t_end / speed * fps)) + 1, 2)
    if n > MAX_FRAMES:
        raise ValueError(f"a video of {t_end:.3g} s at speed {speed:g} and {fps} fps needs {n} frames; at most "
                         f"{MAX_FRAMES} are allowed (raise speed or lower fps)")
    return np.linspace(0.0, t_end, n)


def check_backend() -> None:
    """Fail early, with one line naming MUJOCO_GL and what to try, if off-screen rendering does not work here."""
    import warnings
    backend = os.environ.get("MUJOCO_GL", "egl")
    with warnings.catch_warnings(record=True) as caught:   # GLFW warns (DISPLAY missing ...) before it fails
        warnings.simplefilter("always")
        try:
            import mujoco
            m = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='.1'/></worldbody></mujoco>")
            with mujoco.Renderer(m, 32, 32) as r:
                r.render()
            return
        except Exception as exc:
            first = (str(exc).strip().splitlines() or [type(exc).__name__])[0][:160]
            cause = f"{type(exc).__name__}: {first}"
    if caught:   # the first warning names the real cause (e.g. "X11: The DISPLAY environment variable is missing")
        cause = str(caught[0].message).strip()[:160]
    raise RuntimeError(f"off-screen rendering with MUJOCO_GL={backend} failed ({cause}); use MUJOCO_GL=egl "
                       f"(leglab's default, needs libEGL/Mesa) or MUJOCO_GL=osmesa with OSMesa installed") from None


def _add_arrow(scene, start, vec, rgba, scale):
    import mujoco
    if scene.ngeom >= scene.maxgeom or not np.all(np.isfinite(vec)) or np.linalg.norm(vec) < 1e-9:
        return
    g = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3), np.zeros(9),
                        np.asarray(rgba, np.float32))
    end = np.asarray(start) + scale * np.asarray(vec)
    mujoco.mjv_connector(g, mujoco.mjtGeom.mjGEOM_ARROW, 0.018, np.asarray(start, float), end)
    scene.ngeom += 1


COLOR_MODES = ("activation", "force")
_REST = np.array([0.55, 0.62, 0.80])   # muscle colour at zero activation / force
_FULL = np.array([0.92, 0.08, 0.08])   # at full activation / F_MAX
#: the GRF arrow's colour: green, which the grey-blue to red muscle scale never uses
GRF_RGBA = (0.1, 0.75, 0.2, 1.0)
PANEL_FRACTION = 0.6                   # width of the --panel GRF plot relative to the video


def muscle_color(level: float) -> np.ndarray:
    """RGBA of a muscle at ``level`` in [0, 1] (activation, or F_SE / F_MAX), grey-blue to red."""
    x = float(np.clip(level, 0.0, 1.0))
    return np.array([*(_REST + x * (_FULL - _REST)), 1.0], np.float32)


def _muscle_levels(model, result, k, color_by):
    """{muscle: level in [0, 1]} at sample k: active state q, or F_SE / F_MAX."""
    import mujoco

    from leglab.physics.muscle import P_FMAX
    out = {}
    for m in result.muscles:
        if color_by == "activation":
            out[m] = float(result.q[m][k])
        else:
            f_max = model.actuator_user[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, m)][P_FMAX]
            out[m] = float(result.fse[m][k] / f_max)
    return out


def path_tendons(model) -> dict:
    """{muscle: tendon id} of the model's display paths (spatial tendons ``<muscle>_path``; none: {})."""
    import mujoco

    from leglab.physics.params import MUSCLES
    from leglab.sim.mjcf import PATH_SUFFIX
    ids = {m: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, m + PATH_SUFFIX) for m in MUSCLES}
    return {m: i for m, i in ids.items() if i >= 0}


def color_paths(model, paths: dict, levels: dict) -> None:
    """Colour each muscle's path tendon by its level (:func:`muscle_color`), in ``model.tendon_rgba``."""
    for m, level in levels.items():
        if m in paths:
            model.tendon_rgba[paths[m]] = muscle_color(level)


def _readout(img, result, k, levels, color_by):
    """Time, GRF and per-muscle level written onto the frame (top left)."""
    from PIL import Image, ImageDraw
    im = Image.fromarray(img)
    dr = ImageDraw.Draw(im)
    f = result.grf[k]
    dr.text((8, 6), f"t = {result.t[k] * 1e3:6.1f} ms   Fx = {f[0] / 1e3:+5.2f} kN   Fy = {f[1] / 1e3:5.2f} kN",
            fill=(0, 0, 0))
    label = "q" if color_by == "activation" else "F/Fmax"
    for i, (m, level) in enumerate(levels.items()):
        col = tuple(int(255 * c) for c in muscle_color(level)[:3])
        y = 22 + 12 * i
        dr.rectangle((8, y + 2, 16, y + 10), fill=col)
        dr.text((20, y), f"{m:4s} {label} {level:4.2f}", fill=(0, 0, 0))
    return np.asarray(im)


class _Panel:
    """The GRF curves up to the current frame, drawn beside the video (``panel=True``)."""

    def __init__(self, result, width, height):
        self.w, self.h = width, height
        self.t = result.t
        self.f = result.grf
        # the time axis spans the contact and a short margin (over the whole flight it squeezed the contact into the
        # left fifth); after it the curves end and the cursor rests on the right edge
        t_c = getattr(result, "contact_time", None) or getattr(result, "takeoff_time", None)
        self.t_end = min(float(self.t[-1]), 1.2 * t_c) if t_c else float(self.t[-1])
        self.x0, self.x1, self.y0, self.y1 = 46, width - 10, 24, height - 30
        lo = min(0.0, float(np.nanmin(self.f)))
        hi = max(1.0, float(np.nanmax(self.f)))
        self.lo, self.hi = lo, hi + 0.05 * (hi - lo)

    def _xy(self, t, v):
        tx = self.x0 + (self.x1 - self.x0) * min(t, self.t_end) / max(self.t_end, 1e-9)
        ty = self.y1 - (self.y1 - self.y0) * (v - self.lo) / (self.hi - self.lo)
        return float(tx), float(ty)

    def draw(self, k):
        from PIL import Image, ImageDraw
        im = Image.new("RGB", (self.w, self.h), (255, 255, 255))
        dr = ImageDraw.Draw(im)
        dr.rectangle((self.x0, self.y0, self.x1, self.y1), outline=(120, 120, 120))
        dr.line([self._xy(0.0, 0.0), self._xy(self.t_end, 0.0)], fill=(180, 180, 180))
        shown = self.t[:k + 1] <= self.t_end
        for comp, col, _name in ((1, (31, 119, 180), "Fy"), (0, (255, 127, 14), "Fx")):
            pts = [self._xy(t, v) for t, v in zip(self.t[:k + 1][shown], self.f[:k + 1, comp][shown])]
            if len(pts) > 1:
                dr.line(pts, fill=col, width=2)
        x, _ = self._xy(self.t[k], 0.0)
        dr.line([(x, self.y0), (x, self.y1)], fill=(200, 0, 0))
        dr.text((self.x0, 6), "ground reaction force (N): Fy blue, Fx orange", fill=(0, 0, 0))
        dr.text((self.x0, self.y1 + 8), f"0 ... {self.t_end * 1e3:.0f} ms", fill=(0, 0, 0))
        dr.text((4, self.y0), f"{self.hi:.0f}", fill=(0, 0, 0))
        dr.text((4, self.y1 - 10), f"{self.lo:.0f}", fill=(0, 0, 0))
        return np.asarray(im)


def render_video(model: mujoco.MjModel, result: MuscleJumpResult, path: str | os.PathLike, *, fps: int = 30,
                 speed: float = 0.25, width: int = 640, height: int = 480, camera: str = "follow",
                 grf_scale: float = 8e-4, grf_point: Callable | None = None, distance: float = 4.0,
                 progress: bool = False, muscles: bool = True, color_by: str = "activation",
                 panel: bool = False) -> str:
    """Replay a jump's recorded ``qpos`` in ``model`` and write an H.264 mp4, rendered off-screen, atomically.

    Args:
        model: the model the result was simulated with, built to be drawn (``build_model(display=True)`` of its
            module: with the muscles' display paths; without them no muscles are drawn).
        result: the jump.
        path: the ``.mp4`` file.
        fps: frame rate, in :data:`FPS_RANGE`.
        speed: playback speed (1 = real time, < 1 slow motion), in :data:`SPEED_RANGE`.
        width, height: frame size (pixels).
        camera: ``"follow"`` (a side view following the COM horizontally) or a camera of the model.
        grf_scale: length of the GRF arrow (m per N).
        grf_point: f(model, data) -> the arrow's origin (the contact point); None for the root body's origin.
        distance: the follow camera's distance (m).
        progress: progress bars (frames, then encoding) on stderr.
        muscles: draw each MTC along its display path (the MJCF's spatial tendon ``<muscle>_path``), coloured by
            its level, with a read-out of time, GRF and each muscle's level.
        color_by: ``"activation"`` (active state q) or ``"force"`` (F_SE / F_MAX), grey-blue (0) to red (1).
        panel: the GRF curves up to the current frame beside the video.

    Returns:
        The path written, as text.
    """
    path = check_writable(path)
    frames = iter_frames(model, result, fps=fps, speed=speed, width=width, height=height, camera=camera,
                         grf_scale=grf_scale, grf_point=grf_point, distance=distance, progress=progress,
                         muscles=muscles, color_by=color_by, panel=panel)
    media = _ffmpeg()
    shape = (height, width + (panel_width(width) if panel else 0))
    # each frame goes to the encoder as it is rendered: memory does not grow with the video's length
    # closing: an error or a signal while a frame is encoded closes the GL context here, not whenever (or, at
    # interpreter exit, after the EGL display is gone) the suspended generator is collected
    with atomic_path(path, suffix=".mp4") as tmp, contextlib.closing(frames):
        try:
            with media.VideoWriter(str(tmp), shape=shape, fps=fps) as writer:
                for img in frames:
                    writer.add_image(img)
        except (RuntimeError, BrokenPipeError) as exc:   # ffmpeg failed: name the target, not the temporary
            first = (str(exc).strip().splitlines() or [type(exc).__name__])[0].replace(str(tmp), str(path))
            import errno
            raise OSError(errno.EIO, f"writing the video {str(path)!r} failed: ffmpeg reported {first[:200]!r} "
                                     "(a full disk or a file-size limit?)") from None
    return str(path)


def panel_width(width: int) -> int:
    """Width (pixels) of the GRF panel beside a video ``width`` pixels wide."""
    return 2 * int(PANEL_FRACTION * width / 2)


def render_frames(model: mujoco.MjModel, result: MuscleJumpResult, **options: object) -> list:
    """The frames of :func:`render_video` as a list, for short clips and tests (a video streams
    :func:`iter_frames`).

    Args:
        model: the model the result was simulated with.
        result: the jump.
        **options: keyword arguments of :func:`iter_frames` (fps, speed, width, height, camera, samples, ...).

    Returns:
        (height, width [+ panel], 3) uint8 arrays.
    """
    return list(iter_frames(model, result, **options))


def iter_frames(model: mujoco.MjModel, result: MuscleJumpResult, *, fps: int = 30, speed: float = 0.25,
                width: int = 640, height: int = 480, camera: str = "follow", grf_scale: float = 8e-4,
                grf_point: Callable | None = None, distance: float = 4.0, progress: bool = False,
                muscles: bool = True, color_by: str = "activation", panel: bool = False,
                samples: Sequence[int] | None = None) -> Iterator[np.ndarray]:
    """The frames of :func:`render_video` (same arguments), one at a time, without encoding.

    Args:
        model: the model the result was simulated with.
        result: the jump.
        fps: frame rate.
        speed: playback speed.
        width, height: frame size (pixels).
        camera: ``"follow"`` or a camera of the model.
        grf_scale: length of the GRF arrow (m per N).
        grf_point: f(model, data) -> the arrow's origin.
        distance: the follow camera's distance (m).
        progress: a progress bar on stderr.
        muscles: draw the MTCs.
        color_by: ``"activation"`` or ``"force"``.
        panel: the GRF curves beside the frame.
        samples: sample indices of the result to draw instead of the frame times.

    Returns:
        An iterator of (height, width [+ panel], 3) uint8 arrays (the options are checked before it is returned).
    """
    import mujoco
    choice("color_by", color_by, COLOR_MODES)
    qpos_traj = getattr(result, "qpos", None)
    if qpos_traj is None:
        raise ValueError("result has no recorded qpos; simulate with leglab to render a video")
    if not (16 <= width <= model.vis.global_.offwidth and 16 <= height <= model.vis.global_.offheight):
        raise ValueError(f"video size {width}x{height} is out of range; expected 16..{model.vis.global_.offwidth} x "
                         f"16..{model.vis.global_.offheight}")
    data = mujoco.MjData(model)
    if samples is None:
        times = frame_times(float(result.t[-1]), fps, speed)
        idx = np.clip(np.searchsorted(result.t, times), 0, result.t.size - 1)
    else:
        idx = np.asarray(samples, int)
    paths = path_tendons(model)
    side = _Panel(result, panel_width(width), height) if panel else None
    return _frames(model, data, result, qpos_traj, idx, paths, side, width, height, camera, distance, grf_point,
                   grf_scale, muscles, color_by, progress)


def _frames(model, data, result, qpos_traj, idx, paths, side, width, height, camera, distance, grf_point, grf_scale,
            muscles, color_by, progress):

    import mujoco

    from leglab.util.progress import bar as progress_bar
    bar = progress_bar(total=len(idx), desc="rendering", unit="frame", enabled=progress, leave=False)
    cam = camera
    if camera == "follow":
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.distance, cam.azimuth, cam.elevation = distance, 90.0, -8.0
    from leglab.util import interrupts
    option = mujoco.MjvOption()
    option.flags[mujoco.mjtVisFlag.mjVIS_TENDON] = bool(muscles and paths)   # only the paths are tendons drawn
    rgba = model.tendon_rgba.copy()   # the frames colour the paths; the caller's model gets its colours back
    renderer = None
    try:
        with interrupts.deferred():  # GL set-up, every frame and the tear-down run uninterrupted
            renderer = mujoco.Renderer(model, height=height, width=width)
        with contextlib.closing(bar):
            for k in idx:
                interrupts.checkpoint()  # a Ctrl-C / SIGTERM that arrived during the last frame stops here
                with interrupts.deferred():
                    levels = _muscle_levels(model, result, k, color_by) if muscles else {}
                    color_paths(model, paths, levels)
                    img = _frame(model, data, renderer, result, qpos_traj, k, cam, camera, grf_point, grf_scale,
                                 option)
                    if muscles:
                        img = _readout(img, result, k, levels, color_by)
                    if side is not None:
                        img = np.concatenate([img, side.draw(k)], axis=1)
                bar.update(1)
                yield img
    finally:
        model.tendon_rgba[:] = rgba
        if renderer is not None:
            with interrupts.deferred():
                renderer.close()


def _frame(model, data, renderer, result, qpos_traj, k, cam, camera, grf_point, grf_scale, option):
    """One video frame: the recorded state k with the GRF arrow; the muscles are the model's path tendons."""
    import mujoco
    data.qpos[:] = qpos_traj[k]
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_tendon(model, data)   # the path tendons' points
    mujoco.mj_camlight(model, data)
    if camera == "follow":
        cam.lookat[:] = (data.subtree_com[1, 0], 0.0, 0.75)
    renderer.update_scene(data, camera=cam, scene_option=option)
    start = data.xpos[1].copy() if grf_point is None else grf_point(model, data)
    start[1] -= 0.12  # in front of the leg: the GRF points almost along the shank and would hide in it
    f = result.grf[k]
    _add_arrow(renderer.scene, start, (f[0], 0.0, f[1]), GRF_RGBA, grf_scale)
    return renderer.render().copy()


