"""The ch. II two-mass model in MuJoCo (``models/twomass``), the same force laws as :mod:`leglab.analytic.springmass`.

Generalised coordinates are those of Eqs. 8a-d (rod angle, r1, dq, ds); the pin at the contact point is a
pair of joint equalities whose constraint forces are the GRF.  Leg spring (Eq. 2, 5) and coupling
(Eqs. 6, 9, :func:`leglab.physics.contact.coupling_force`) are applied in ``mjcb_passive``.
"""
from __future__ import annotations

import math

import mujoco
import numpy as np

from leglab.analytic.springmass import REF, TwoMass, passive_momentum_share, takeoff_scalars, validate_inputs
from leglab.physics.grf import grf_peaks
from leglab.physics.takeoff import lerp, sign_change_weight
from leglab.results import SpringMassResult
from leglab.sim import engine, mjcf, passive


def build_model(*, k: float = REF["k"], alpha0_deg: float = REF["alpha0_deg"], mass: float = REF["mass"],
                leg_length: float = REF["leg_length"], eps: float = REF["eps"], twomass: TwoMass | None = None,
                timestep: float = 1e-4) -> mujoco.MjModel:
    """Compile the ch. II two-mass model (leg spring on m1, m2 coupled visco-elastically; Eqs. 6, 9).

    Args:
        k: leg stiffness (N/m).
        alpha0_deg: angle of attack (deg).
        mass: total mass (kg).
        leg_length: leg length at touch-down (m).
        eps: leg lengthening (m/deg).
        twomass: the coupling parameters; None for Tab. 1's.
        timestep: RK4 step (s).

    Returns:
        The compiled model.
    """
    tm = twomass or TwoMass()
    validate_inputs("twomass", k, alpha0_deg, 1.0, 0.0, mass, leg_length, eps, tm)  # velocities: set by simulate()
    spec = mujoco.MjSpec.from_file(str(mjcf.scene_path("twomass")))
    m1 = mass / (1.0 + tm.mu)
    spec.body("m1").mass = m1
    spec.body("m2").mass = mass - m1
    spec.body("m2").pos = [tm.lam * leg_length, 0.0, 0.0]
    spec.geom("rod").fromto = [0, 0, 0, leg_length, 0, 0]
    model = mjcf.compile_spec(spec)
    nid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, "twomass")
    adr = model.numeric_adr[nid]
    model.numeric_data[adr:adr + 7] = (k, leg_length, eps, alpha0_deg, tm.c, tm.d, tm.nu)
    model.opt.timestep = timestep
    engine.write_layout(model, passive.KIND_TWOMASS, _passive_section(model))
    return model


def _addresses(m) -> dict:
    """qpos/qvel addresses of the Eq. 8 coordinates (rod angle, r1, dq, ds) and the law's numeric."""
    q = lambda n: int(m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)])
    v = lambda n: int(m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)])
    nid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_NUMERIC, "twomass")
    return dict(q_rod=q("rod"), q_r1=q("r1"), v_r1=v("r1"), q_dq=q("dq"), v_dq=v("dq"), q_ds=q("ds"), v_ds=v("ds"),
                numeric=int(m.numeric_adr[nid]))


def _passive_section(m):
    """The layout section of :mod:`leglab.sim.passive` (KIND_TWOMASS), in its documented order."""
    a = _addresses(m)
    return [a[k] for k in ("q_rod", "q_r1", "v_r1", "q_dq", "v_dq", "q_ds", "v_ds", "numeric")]


def simulate(*, k: float = REF["k"], alpha0_deg: float = REF["alpha0_deg"], v0: float = REF["v0"], v0y: float = 0.0,
             mass: float = REF["mass"], leg_length: float = REF["leg_length"], eps: float = REF["eps"],
             twomass: TwoMass | None = None,
             timestep: float = 1e-4, t_max: float = 0.5, backend: str | None = None) -> SpringMassResult:
    """One stance of the two-mass model in MuJoCo (RK4): the independent check of the scipy model.

    Args:
        k: leg stiffness (N/m).
        alpha0_deg: angle of attack (deg).
        v0: horizontal touch-down velocity (m/s).
        v0y: vertical touch-down velocity (m/s).
        mass: total mass (kg).
        leg_length: leg length at touch-down (m).
        eps: leg lengthening (m/deg).
        twomass: the coupling parameters; None for Tab. 1's.
        timestep: RK4 step (s).
        t_max: longest stance simulated (s).
        backend: the callbacks (``"native"``/``"python"``); None for ``LEGLAB_BACKEND``, else native.

    Returns:
        A :class:`~leglab.results.SpringMassResult` with the fields of
        :func:`leglab.analytic.springmass.simulate`.
    """
    tm = twomass or TwoMass()
    m = build_model(k=k, alpha0_deg=alpha0_deg, mass=mass, leg_length=leg_length, eps=eps, twomass=tm,
                    timestep=timestep)
    d = mujoco.MjData(m)
    adr = _addresses(m)
    r0, r2 = leg_length, tm.lam * leg_length
    th0 = math.pi - math.radians(alpha0_deg)
    er, et = np.array([math.cos(th0), math.sin(th0)]), np.array([-math.sin(th0), math.cos(th0)])
    v1 = np.array([v0, v0y])
    a2 = math.radians(tm.alpha_v2_deg)
    v2 = tm.v2 * np.array([math.cos(a2), -math.sin(a2)])
    w = float(v1 @ et) / r0
    d.qpos[adr["q_rod"]], d.qpos[adr["q_r1"]] = th0, r0
    d.qvel[m.jnt_dofadr[m.joint("rod").id]] = w
    d.qvel[adr["v_r1"]] = float(v1 @ er)
    d.qvel[adr["v_dq"]], d.qvel[adr["v_ds"]] = float(v2 @ er), float(v2 @ et) - w * r2
    dofs = [m.jnt_dofadr[m.joint(n).id] for n in ("contact_x", "contact_z")]
    n_max = int(round(t_max / timestep))
    ts, grf, com, vel, legf = [], [], [], [], []
    with engine.hill_callbacks(backend):
        for kstep in range(n_max + 1):
            mujoco.mj_forward(m, d)
            engine.check_state(m, d)
            mujoco.mj_subtreeVel(m, d)
            f_leg = float(passive.twomass_leg_force(engine.layout(m), d.qpos, m.numeric_data))
            grf.append(d.qfrc_constraint[dofs].copy())
            # take-off: the spring relaxes or the ground would pull (as leglab.analytic.springmass)
            ts.append(d.time), legf.append(min(f_leg, float(grf[-1][1])))
            com.append(d.subtree_com[1, [0, 2]].copy()), vel.append(d.subtree_linvel[1, [0, 2]].copy())
            if kstep > 0 and legf[-1] <= 0.0:
                break
            engine.advance(m, d)
    ts, grf, com, vel, legf = map(np.array, (ts, grf, com, vel, legf))
    took_off = legf[-1] <= 0.0
    if took_off:  # the leg force (or F_y) crosses zero between the last two samples: interpolate
        w_ = sign_change_weight(legf[-2], legf[-1])
        t_to, c_to, v_to = lerp(ts[-2], ts[-1], w_), lerp(com[-2], com[-1], w_), lerp(vel[-2], vel[-1], w_)
        ts[-1], com[-1], vel[-1], grf[-1] = t_to, c_to, v_to, 0.0
    scalars = takeoff_scalars(took_off, float(ts[-1]), com[-1], vel[-1])
    scalars["peak_force"] = float(np.max(np.hypot(*grf.T)))
    res = SpringMassResult(model="springmass/twomass (MuJoCo)", t=ts, grf=grf, com=com, com_velocity=vel,
                           **scalars, inputs=dict(k=k, alpha0_deg=alpha0_deg, v0=v0, v0y=v0y, mass=mass,
                                                        leg_length=leg_length, eps=eps, timestep=timestep))
    if took_off:
        p_peak, a_peak = grf_peaks(ts, grf[:, 1], float(ts[-1]))
        res.passive_peak, res.passive_peak_time = p_peak.value, p_peak.time
        res.active_peak, res.active_peak_time = a_peak.value, a_peak.time
        res.passive_momentum_share = passive_momentum_share(res)
    return res
