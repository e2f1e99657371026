"""The ch. V long jumper's touch-down state: posture, segment velocities, checks, onsets and the muscle state."""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import replace

import mujoco
import numpy as np
from scipy.optimize import brentq

from leglab.jumpers.longjump.model import JOINTS, MUSCLES
from leglab.physics import fibres as fibre_state
from leglab.physics import mtc_geometry as geo
from leglab.physics import params
from leglab.physics.stimulation import check_onsets
from leglab.sim import engine, mjcf
from leglab.twins.chain import Chain
from leglab.util.validate import choice, number


# ---- touch-down state ---------------------------------------------------------------------------
def touchdown_posture(td: params.TouchDown = params.TOUCHDOWN, segments: params.SegmentSet | None = None):
    """Joint angles (ball, ankle, knee, hip) in rad for the touch-down state.

    Foot angle, inner knee angle and trunk orientation are given; the ankle angle is solved so that the
    leg (ball -> COM) makes the angle of attack ``alpha0_deg`` with the ground, COM behind the ball.
    """
    _check_touchdown(td)
    chain = Chain(segments or params.ONE_LEG_SEGMENTS)
    phi1 = math.radians(td.foot_deg)
    knee = math.radians(180.0 - td.knee_deg)

    def phi(ankle):
        p = np.cumsum([phi1, ankle, knee, 0.0])
        p[3] = math.radians(td.trunk_deg)
        return p

    def angle(ankle):
        c = chain.com_position(phi(ankle))
        return math.degrees(math.atan2(c[1], -c[0])) - td.alpha0_deg

    lo, hi = -2.2, -0.1  # the ankle's range
    if angle(lo) * angle(hi) > 0:
        raise ValueError(f"no ankle angle in [{lo}, {hi}] rad gives alpha0_deg = {td.alpha0_deg} with knee_deg = "
                         f"{td.knee_deg}, foot_deg = {td.foot_deg}, trunk_deg = {td.trunk_deg}")
    p = phi(brentq(angle, lo, hi, xtol=1e-14))
    pts = chain.joint_positions(p)
    if np.any(pts[1:, 1] < 0.0):
        raise ValueError(f"touch-down posture starts under the ground: joint heights {np.round(pts[:, 1], 3)} m")
    return np.diff(p, prepend=0.0)


def touchdown_velocities(td: params.TouchDown, theta, segments: params.SegmentSet | None = None):
    """Ball velocity and joint angular velocities at touch-down.

    ``td.velocities == "segments"`` (default): the absolute segment angular velocities ``td.omega_*`` are
    given (docs/provenance.md: derived from the thesis's measured velocities) and the ball moves so that the
    whole-body COM has the velocity (v0x, v0y).
    ``"least_kinetic_energy"`` (leglab 0.1): the ball moves with the measured foot velocity (``foot_speed``
    at ``foot_dir_deg`` downward, thesis ch. II Tab. 1), the foot does not rotate, and the shank, thigh and
    HATL angular velocities are those of least kinetic energy of the motion relative to the ball,
    min 1/2 phi'^T M(phi) phi', that give the COM velocity (v0x, v0y).
    Returns ((v_ball_x, v_ball_y), joint angular velocities (ball, ankle, knee, hip)).
    """
    chain = Chain(segments or params.ONE_LEG_SEGMENTS)
    phi = np.cumsum(theta)
    jac = np.column_stack([chain.com_velocity(phi, e) for e in np.eye(4)])  # COM velocity per phi'_k
    v_com = np.array([td.v0x, td.v0y])
    if td.velocities == "segments":
        dphi = np.array([td.omega_foot, td.omega_shank, td.omega_thigh, td.omega_trunk])
        return v_com - jac @ dphi, np.diff(dphi, prepend=0.0)
    a = math.radians(td.foot_dir_deg)
    v_ball = np.array([td.foot_speed * math.cos(a), -td.foot_speed * math.sin(a)])
    rel = v_com - v_ball
    free = slice(1, 4)  # phi'_1 = 0: the foot does not rotate at touch-down
    jf = jac[:, free]
    m_inv_jt = np.linalg.solve(chain.mass_matrix(phi)[free, free], jf.T)
    dphi = np.zeros(4)
    dphi[free] = m_inv_jt @ np.linalg.solve(jf @ m_inv_jt, rel)
    return v_ball, np.diff(dphi, prepend=0.0)


def _check_touchdown(td: params.TouchDown):
    checks = (("v0x", td.v0x, 0.0, 15.0), ("v0y", td.v0y, -3.0, 3.0), ("alpha0_deg", td.alpha0_deg, 30.0, 90.0),
              ("knee_deg", td.knee_deg, 90.0, 180.0), ("foot_deg", td.foot_deg, 90.0, 180.0),
              ("trunk_deg", td.trunk_deg, 45.0, 135.0), ("foot_speed", td.foot_speed, 0.0, 15.0),
              ("foot_dir_deg", td.foot_dir_deg, -30.0, 90.0), ("omega_foot", td.omega_foot, -40.0, 40.0),
              ("omega_shank", td.omega_shank, -40.0, 40.0), ("omega_thigh", td.omega_thigh, -40.0, 40.0),
              ("omega_trunk", td.omega_trunk, -40.0, 40.0))
    for name, v, lo, hi in checks:
        unit = " (rad/s)" if name.startswith("omega") else " (deg)" if name.endswith("_deg") else ""
        note = " (180 is full knee extension: larger is beyond full knee extension)" if name == "knee_deg" else ""
        number(f"touch-down {name}{unit}", v, lo, hi, note=note)
    choice("touch-down fibres", td.fibres, params.FIBRE_STATES)
    choice("touch-down velocities", td.velocities, params.TOUCHDOWN_VELOCITY_MODES)


# ---- stimulation and initial muscle state ------------------------------------------------------
def check_longjump_onsets(onsets: Mapping[str, float]) -> dict:
    """Validate the long jumper's onsets: values >= 0 are switch times (s, STIM 0 -> 1), values in [-1, 0)
    preactivation levels N_PREACT = -onset (F_TD / F_MAX, ch. V).

    Args:
        onsets: muscle -> onset for all six muscles.

    Returns:
        A plain dict of floats in muscle order.

    Raises:
        ArgumentError: naming the muscle and its value.
    """
    out = check_onsets(onsets, MUSCLES, allow_negative=True)
    for m, v in out.items():
        number(f"onsets[{m!r}]", v, -1.0, None, note=" (a preactivation level N_PREACT = -onset is at most 1)")
    return out


def mtc_velocities(model: mujoco.MjModel, data: mujoco.MjData) -> dict:
    """{muscle: MTC lengthening velocity (m/s)} from the joint angles and rates in ``data`` (VSB §3 moment arms)."""
    theta = data.qpos[mjcf.joint_qpos(model, JOINTS)]
    dtheta = data.qvel[mjcf.joint_dof(model, JOINTS)]
    v = geo.moment_arms(geo.coefficient_arrays(params.MTC_GEOMETRY, MUSCLES), theta) @ dtheta
    return dict(zip(MUSCLES, v.tolist()))


def initial_muscle_state(model: mujoco.MjModel, data: mujoco.MjData, onsets: dict,
                         fibres: str = params.TOUCHDOWN.fibres) -> dict:
    """Set gamma and l_CE of every MTC at touch-down (data holds the touch-down qpos and qvel).

    ``fibres`` is how the CE moves at touch-down (a choice the thesis leaves open, docs/provenance.md):
    ``"isometric"`` (v_CE = 0) or ``"steady"`` (v_CE = v_MTC: the force was steady before touch-down, so the
    SE length was constant and the fibres moved with the MTC).
    Preactivated (onset < 0): F_SE = N F_MAX (thesis ch. V: N_PREACT = F_TD / F_MAX), which fixes the SE and
    so the CE length; q solves F_SE - F_PE = F_MAX q f_L f_V(v_CE) (VSB §5); STIM = 1.
    Otherwise gamma = 0 (q = q0) and l_CE solves F_SE = F_MAX q0 f_L f_V(v_CE) + F_PE.
    The state is :func:`leglab.physics.fibres.touchdown_fibres` (the one implementation, compiled).
    Returns {muscle: q at touch-down}.
    """
    choice("fibres", fibres, params.FIBRE_STATES)
    mujoco.mj_fwdPosition(model, data)
    ids = np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in MUSCLES])
    l_mtc = np.ascontiguousarray(engine.mtc_state(model, data)[engine.MTC_LENGTH][ids])
    v = mtc_velocities(model, data)
    rows = fibre_state.touchdown_fibres(np.ascontiguousarray(model.actuator_user[ids]), l_mtc,
                                        np.array([v[n] for n in MUSCLES]), np.array([float(onsets[n]) for n in MUSCLES]),
                                        fibres == "steady", MUSCLES)
    adr = model.actuator_actadr[ids]
    data.act[adr], data.act[adr + 1] = rows[:, 1], rows[:, 2]
    return dict(zip(MUSCLES, rows[:, 3].tolist()))


def make_touchdown(touchdown: params.TouchDown | None = None, **overrides: object) -> params.TouchDown:
    """A touch-down state with some fields changed, checked.

    Args:
        touchdown: the state to start from; None for :data:`leglab.physics.params.TOUCHDOWN`.
        **overrides: fields of :class:`~leglab.physics.params.TouchDown` (v0x, v0y, alpha0_deg, knee_deg,
            foot_deg, trunk_deg, omega_*, velocities, fibres).

    Returns:
        The new touch-down state.
    """
    td = touchdown or params.TOUCHDOWN
    unknown = sorted(set(overrides) - set(td.__dataclass_fields__))
    if unknown:
        raise ValueError(f"unknown touch-down override(s) {unknown}; allowed: {sorted(td.__dataclass_fields__)}")
    td = replace(td, **overrides)
    _check_touchdown(td)
    return td
