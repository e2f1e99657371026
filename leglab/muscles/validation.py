"""Checks of a converted model against MuJoCo's own muscle on the same MJCF: isometric moment-angle curves, the
SE's delay of force in a stretch, energy bookkeeping.  The joint is prescribed (its qpos and qvel are set each
step), so only the muscles' states integrate; both models take the same steps with the same integrator."""
from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from leglab.muscles.convert import Conversion, rest
from leglab.physics import muscle as mus
from leglab.sim import engine


@dataclass(frozen=True)
class Trace:
    """A prescribed-motion run: times (s), actuator force of every actuator (N, < 0 pulls), actuator length (m) and,
    for leglab MTCs, l_CE (m) and F_CE + F_PE of every actuator (NaN for MuJoCo's)."""

    t: np.ndarray
    force: np.ndarray
    length: np.ndarray
    l_ce: np.ndarray


def prescribed(model: mujoco.MjModel, joint: str, angle, ctrl, duration: float, *, rate: float = 0.0,
               hold: float | None = None, backend: str | None = None) -> Trace:
    """Run ``model`` for ``duration`` s with ``joint`` at ``angle`` (rad), then (after ``hold`` s, default the whole
    run) moving at ``rate`` rad/s; controls ``ctrl`` (nu,).  leglab MTCs start at rest (:func:`rest`), MuJoCo's
    muscles at zero activation."""
    m = model
    d = mujoco.MjData(m)
    j = m.joint(joint)
    qadr, dadr = int(j.qposadr[0]), int(j.dofadr[0])
    d.qpos[qadr] = angle
    rest(m, d)
    d.ctrl[:] = ctrl
    hold = duration if hold is None else hold
    n = int(round(duration / m.opt.timestep))
    t, force, length, l_ce = (np.empty(n + 1), np.empty((n + 1, m.nu)), np.empty((n + 1, m.nu)),
                              np.full((n + 1, m.nu), np.nan))
    mtcs = engine.structure(m).mtc_ids   # the engine's own list of leglab MTCs
    with engine.hill_callbacks(backend):
        for k in range(n + 1):
            time = k * m.opt.timestep
            d.qpos[qadr] = angle + rate * max(time - hold, 0.0)
            d.qvel[:] = 0.0
            d.qvel[dadr] = rate if time >= hold else 0.0
            d.time = time
            mujoco.mj_forward(m, d)
            engine.check_state(m, d)
            t[k], force[k], length[k] = time, d.actuator_force, d.actuator_length
            for i in mtcs:
                l_ce[k, i] = d.act[m.actuator_actadr[i] + 1]
            if k < n:
                mujoco.mj_step(m, d)
    return Trace(t, force, length, l_ce)


def moment_arms(model: mujoco.MjModel, joint: str, angle: float, h: float = 1e-6) -> np.ndarray:
    """dL/dq of every actuator at ``angle`` (m/rad), by central differences of MuJoCo's actuator lengths."""
    d = mujoco.MjData(model)
    qadr = int(model.joint(joint).qposadr[0])
    out = []
    for q in (angle + h, angle - h):
        d.qpos[qadr] = q
        mujoco.mj_fwdPosition(model, d)
        out.append(d.actuator_length.copy())
    return (out[0] - out[1]) / (2.0 * h)


def isometric_moments(conversion: Conversion, original: mujoco.MjModel, joint: str, angles, *,
                      settle: float = 0.6, backend: str | None = None) -> dict:
    """Isometric joint moment (N m) of each converted muscle alone at full excitation, after ``settle`` s, at each
    ``angle`` (rad): {muscle: (leglab's (n,), MuJoCo's (n,))}; the moment is the actuator force times dL/dq."""
    out = {}
    for name in conversion.parameters:
        i = conversion.model.actuator(name).id
        ctrl = np.zeros(conversion.model.nu)
        ctrl[i] = 1.0
        rows = []
        for model in (conversion.model, original):
            col = []
            for a in angles:
                tr = prescribed(model, joint, a, ctrl, settle, backend=backend)
                col.append(tr.force[-1, i] * moment_arms(model, joint, a)[i])
            rows.append(np.array(col))
        out[name] = tuple(rows)
    return out


def force_delay(trace: Trace, i: int, start: float, window: float = 0.02) -> float:
    """Time (s) after ``start`` (the stretch's onset) at which actuator ``i``'s force has made half of its change
    from the last sample before the onset over the next ``window`` s: the SE's delay of force (a rigid tendon's
    force-velocity jump comes at the onset itself, 0)."""
    f = -trace.force[:, i]
    k0 = int(np.searchsorted(trace.t, start - 1e-12))   # the first sample of the stretch
    k1 = int(np.searchsorted(trace.t, start + window - 1e-12))
    before = f[k0 - 1]
    change = f[k1] - before
    k = k0 + int(np.argmax((f[k0:k1 + 1] - before) * np.sign(change) >= 0.5 * abs(change)))
    return float(trace.t[k] - trace.t[k0])


def energy_balance(conversion: Conversion, trace: Trace, name: str) -> dict:
    """Work done on the MTC, -∫F dl_MTC (J, its force F = F_SE > 0 pulling), against the CE's and PE's work
    -∫(F_CE + F_PE) dl_CE plus the SE's change of stored energy (VSB §5A: F_SE = F_CE + F_PE in series, so
    l_MTC = l_CE + l_SE gives the balance exactly; here from the recorded samples, trapezoidal)."""
    m = conversion.model
    i = m.actuator(name).id
    p = m.actuator_user[i]
    f = -trace.force[:, i]
    l_mtc = trace.length[:, i] + p[mus.P_LMTC0]
    l_ce = trace.l_ce[:, i]
    l_se = l_mtc - l_ce
    # the SE's energy: the integral of its force law from slack to l_SE (quadratic law, VSB §5A)
    grid = np.linspace(p[mus.P_LSE0], max(float(l_se.max()), p[mus.P_LSE0]), 4001)
    f_se = mus.se_force(grid, p[mus.P_FMAX], p[mus.P_LSE0], p[mus.P_SE_STRAIN])
    stored = np.concatenate([[0.0], np.cumsum(0.5 * (f_se[1:] + f_se[:-1]) * np.diff(grid))])
    e_se = np.interp(l_se, grid, stored)
    w_mtc = -float(np.trapezoid(f, l_mtc))
    w_fibre = -float(np.trapezoid(f, l_ce))    # F_CE + F_PE = F_SE along the run
    return {"work_on_mtc_J": w_mtc, "fibre_work_J": w_fibre, "se_energy_change_J": float(e_se[-1] - e_se[0]),
            "residual_J": w_mtc - (w_fibre - float(e_se[-1] - e_se[0]))}


def _one_run(model, ctrl, steps, backend):
    import time
    d = mujoco.MjData(model)
    rest(model, d)
    d.ctrl[:] = ctrl
    with engine.hill_callbacks(backend):
        mujoco.mj_step(model, d, 50)   # warm
        t = time.perf_counter()
        mujoco.mj_step(model, d, steps)
        return (time.perf_counter() - t) / steps * 1e6


def step_costs(models: dict, ctrl, steps: int = 4000, repeats: int = 5, backend: str | None = None) -> dict:
    """Median µs per ``mj_step`` of each model (from rest, constant ``ctrl``), the models' runs interleaved so that a
    change of the machine's load falls on all of them alike: {name: µs}."""
    runs = {k: [] for k in models}
    for _ in range(repeats):
        for k, model in models.items():
            runs[k].append(_one_run(model, ctrl, steps, backend))
    return {k: float(np.median(v)) for k, v in runs.items()}
