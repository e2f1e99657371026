"""Example: MyoSuite's elbow with leglab's compliant-tendon muscles -- convert, flex, save an mp4 (EGL).

The biceps and brachialis are excited for 0.4 s, then the triceps; each muscle's tendon is drawn coloured by its
active state q (grey-blue 0 to red 1, as leglab's jump videos).  Needs MyoSuite's models:
    pip install --no-deps --require-hashes -r requirements-models.lock
Usage: MUJOCO_GL=egl python scripts/myosuite_elbow_video.py [--out elbow.mp4]   (~10 s)
"""
import argparse

import mujoco
import numpy as np

from leglab import muscles
from leglab.muscles import myosuite
from leglab.outputs.render import muscle_color
from leglab.physics import muscle as mus
from leglab.sim import engine
from leglab.util.io import atomic_path

FLEXORS = ("BIClong", "BICshort", "BRA")


def excitation(model, t):
    """Flexors on for 0.4 s, then the extensors for 0.4 s, then rest."""
    ctrl = np.zeros(model.nu)
    for i in range(model.nu):
        flexor = model.actuator(i).name in FLEXORS
        ctrl[i] = 0.8 if (flexor and t < 0.4) or (not flexor and 0.4 <= t < 0.8) else 0.0
    return ctrl


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="elbow.mp4")
    ap.add_argument("--seconds", type=float, default=1.2)
    args = ap.parse_args()
    conv = muscles.compliant(myosuite.path())
    m = conv.model
    d = mujoco.MjData(m)
    muscles.rest(m, d)
    fps, steps_per_frame = 50, int(round(1 / (50 * m.opt.timestep)))
    cam = mujoco.MjvCamera()
    cam.lookat[:], cam.distance, cam.azimuth, cam.elevation = (0.0, -0.2, 1.1), 1.2, 150.0, -15.0
    tendons = {i: m.actuator_trnid[i, 0] for i in range(m.nu)}
    import imageio_ffmpeg
    import mediapy
    mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())
    with atomic_path(args.out, suffix=".mp4") as tmp, mujoco.Renderer(m, 480, 640) as renderer, \
            mediapy.VideoWriter(str(tmp), shape=(480, 640), fps=fps) as writer, engine.hill_callbacks():
        for _ in range(int(args.seconds * fps)):
            for _ in range(steps_per_frame):
                d.ctrl[:] = excitation(m, d.time)
                mujoco.mj_step(m, d)
                engine.check_state(m, d)
            for i, tid in tendons.items():   # colour by the active state q (VSB §6) of each MTC
                p, adr = m.actuator_user[i], m.actuator_actadr[i]
                q = mus.mtc_active_state(p, d.act[adr], d.act[adr + 1])
                m.tendon_rgba[tid] = muscle_color(q)
            renderer.update_scene(d, cam)
            writer.add_image(renderer.render())
    print(f"wrote {args.out}: elbow angle {np.degrees(d.qpos[0]):.1f} deg at t = {d.time:.2f} s")


if __name__ == "__main__":
    main()
