"""The thesis ch. V long jumper in MuJoCo: touch-down to take-off, optimised stimulation, jump distance.

Model (thesis ch. V Methods): stance foot, shank, thigh and one HATL segment; six Hill MTCs with the
one-leg parameters of ch. V Tab. 1 and the VSB length-angle relations; the ball of the foot on the
ground through the nonlinear force laws of ch. V Eq. 1a,b; heel contact as a unilateral limit on the
foot rotation (phi_1 fixed while the ball torque M01 is negative, released when it turns positive).
``wobbling=True`` adds soft-tissue masses to shank and thigh, coupled by the visco-elastic law of
ch. II Eqs. 6, 9 (leglab's extension, ch. V Discussion).

Stimulation (ch. V "Optimisation of STIM(t)"): one switch time per muscle, STIM 0 -> 1; a negative
value -N means the muscle is preactivated at touch-down with force N F_MAX (N_PREACT = F_TD / F_MAX)
and STIM = 1 throughout.  Distance: ch. IV Eq. A10 from the ball position at take-off.
"""
from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import mujoco
import numpy as np
from scipy.optimize import brentq

from leglab.jumpers.base import JumpRun, RunSetup
from leglab.physics import fibres, params
from leglab.physics import mtc_geometry as geo
from leglab.physics import muscle as mus
from leglab.physics.ballistics import crossing_weight, jump_distance
from leglab.physics.stimulation import check_onsets
from leglab.results import LongJumpResult
from leglab.sim import engine, mjcf, passive
from leglab.sim.recording import Recorder, mtc_result
from leglab.twins.chain import Chain
from leglab.util import validate
from leglab.util.validate import choice, flag, number

MODEL = "longjump"
MUSCLES = params.MUSCLES
BODIES = ("foot", "shank", "thigh", "hatl")
JOINTS = ("ball", "ankle", "knee", "hip")
DEFAULT_VARIANT = "vansoest1993"
DEFAULT_TIMESTEP = 2e-4  # s, RK4; chosen by measured convergence (docs/accuracy.md)
STABLE_TIMESTEP = 4e-4   # s; above it the default jump's distance is off by 0.25 m at 0.5 ms (docs/provenance.md)
OPTIMUM_FILE = Path(__file__).resolve().parents[1] / "data" / "longjump_optimum.json"
OPTIMUM_FILE_WOBBLING = Path(__file__).resolve().parents[1] / "data" / "longjump_optimum_wobbling.json"
MIN_CONTACT = 0.005  # s; take-off is searched after this (the ball is at the surface at touch-down)


# ---- model construction -------------------------------------------------------------------------
def muscle_set(variant: str = DEFAULT_VARIANT, se_compliance: float = 1.0) -> mjcf.MuscleSet:
    """The six MTCs of ch. V Tab. 1 with one variant's constants.

    ``se_compliance`` scales the SE strain at F_MAX of every MTC (VSB §4b: 4 %); values above 1 add the
    compliance of the aponeurosis, which the thesis names as a cause of its high STV (ch. V Discussion;
    :data:`leglab.physics.params.APONEUROSIS_COMPLIANCE` is ch. IV's VAS series elasticity relative to Tab. 1's).
    """
    choice("variant", variant, params.VARIANTS)
    number("se_compliance", se_compliance, 0.25, 5.0)
    const = params.VARIANTS[variant]
    if se_compliance != 1.0:
        const = replace(const, se_strain=const.se_strain * se_compliance)
    return mjcf.MuscleSet(table=dict(params.THESIS_MUSCLE_TABLE), constants=const, geometry=dict(params.MTC_GEOMETRY))


def wobbling_masses(fraction: float = params.WOBBLING["fraction"]):
    """Soft-tissue masses of shank and thigh and their coupling constants (thesis ch. II Eqs. 6, 9).

    Ch. II's d (Tab. 1) belongs to the lumped distal mass m2 = mu/(1+mu) * 75 kg; each segment's soft
    mass gets c and d scaled by m_i / m2 so its coupling has the same acceleration response.
    """
    number("wobble fraction", fraction, 0.0, 1.0, lo_open=True, hi_open=True)
    w = params.WOBBLING
    m2 = w["mu"] / (1.0 + w["mu"]) * w["body_mass"]
    d_ref = 10.0 ** w["log10_d"]
    seg = params.ONE_LEG_SEGMENTS
    out = {}
    for k, name in ((1, "shank"), (2, "thigh")):
        m = fraction * seg.mass[k]
        d = d_ref * m / m2
        out[name] = {"mass": m, "c": d * w["c_over_d"], "d": d, "nu": w["nu"], "com": seg.com[k],
                     "inertia": fraction * seg.inertia[k], "length": seg.length[k]}
    return out


def ball_contact_law(overrides: dict | None = None) -> dict:
    """The ball-contact law (:data:`leglab.physics.params.BALL_CONTACT`) with ``overrides`` applied and checked."""
    law = validate.overrides("ball_law", params.BALL_CONTACT, overrides)
    for key, v in law.items():
        if key == "mu":
            number("ball_law['mu']", v, 0.0, None, finite=False, note=" (inf: no friction cone)")
        else:
            number(f"ball_law[{key!r}]", v, 0.0, None, lo_open=key in ("d_y", "v_unit", "exponent"))
    return law


def heel_law(overrides: dict | None = None) -> dict:
    """The heel law (:data:`leglab.physics.params.HEEL_PAD`) with ``overrides`` applied and checked."""
    law = validate.overrides("heel", params.HEEL_PAD, overrides)
    choice("heel mode", law["mode"], params.HEEL_MODES)
    ranges = {"d": (0.0, 1e13), "exponent": (1.0, 5.0), "v_unit": (1e-3, 100.0), "lever": (0.05, 0.3)}
    for key, (lo, hi) in ranges.items():
        number(f"heel {key}", law[key], lo, hi, lo_open=True)
    return law


def _add_soft_masses(spec: mujoco.MjSpec, seg: params.SegmentSet, fraction: float) -> None:
    """Shank and thigh soft-tissue bodies on two slide joints each, at the segment COM (ch. II Eqs. 6, 9)."""
    for name, w in wobbling_masses(fraction).items():
        k = BODIES.index(name)
        body = spec.body(name)
        body.mass = seg.mass[k] - w["mass"]          # rigid part keeps the segment COM
        body.inertia = [seg.inertia[k] - w["inertia"]] * 3
        soft = body.add_body(name=f"{name}_soft", pos=[w["com"], 0, 0], childclass="longjump")
        soft.add_joint(name=f"{name}_soft_x", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0],
                       limited=mujoco.mjtLimited.mjLIMITED_FALSE)
        soft.add_joint(name=f"{name}_soft_z", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1],
                       limited=mujoco.mjtLimited.mjLIMITED_FALSE)
        soft.mass, soft.inertia, soft.explicitinertial = w["mass"], [w["inertia"]] * 3, True
        soft.ipos = [0.0, 0.0, 0.0]  # the soft mass sits at the segment COM (body origin)
        soft.add_geom(type=mujoco.mjtGeom.mjGEOM_ELLIPSOID, size=[0.4 * w["length"], 0.05, 0.06],
                      rgba=[0.75, 0.2, 0.2, 0.45], contype=0, conaffinity=0, group=2, density=0)
        spec.add_numeric(name=f"wobble_{name}", data=[w["c"], w["d"], w["nu"]])


def build_model(*, wobbling: bool = False, variant: str = DEFAULT_VARIANT, timestep: float | None = None,
                wobble_fraction: float = params.WOBBLING["fraction"], touchdown: params.TouchDown | None = None,
                scene: bool = True, ball_law: Mapping | None = None, heel: Mapping | None = None,
                se_compliance: float = 1.0, spec: mujoco.MjSpec | None = None) -> mujoco.MjModel:
    """Compile the ch. V long jumper (four segments, six MTCs, ball and heel contact).

    Args:
        wobbling: add the soft-tissue masses of shank and thigh (ch. II Eqs. 6, 9; a leglab extension).
        variant: muscle parameter variant (VSB §6).
        timestep: RK4 step (s) in (0, 0.001]; None for :data:`DEFAULT_TIMESTEP`.  Above :data:`STABLE_TIMESTEP` a
            RuntimeWarning says the results may be wrong.
        wobble_fraction: share of the shank and thigh masses that wobbles, in (0, 1).
        touchdown: the touch-down state (its foot angle sets the heel fixation); None for
            :data:`leglab.physics.params.TOUCHDOWN`.
        scene: load ``scene.xml`` (floor, light, cameras) rather than the bare model.
        ball_law: overrides of :data:`leglab.physics.params.BALL_CONTACT`, e.g. ``params.BALL_CONTACT_AS_PRINTED``.
        heel: overrides of :data:`leglab.physics.params.HEEL_PAD` (``{"mode": "fixation"}``: the thesis's heel, a
            limit on the foot angle at its touch-down value).
        se_compliance: scale of every MTC's SE strain at F_MAX (:func:`muscle_set`).
        spec: an MjSpec that includes ``longjump.xml`` (e.g. a task scene) instead of ``scene.xml``.

    Returns:
        The compiled model.
    """
    td = touchdown or params.TOUCHDOWN
    seg = params.ONE_LEG_SEGMENTS
    law = ball_contact_law(ball_law)
    hl = heel_law(heel)
    muscles = muscle_set(variant, se_compliance)
    beta = math.radians(params.SOLE_ANGLE_DEG)
    if hl["mode"] == "pad" and td.foot_deg > 180.0 - params.SOLE_ANGLE_DEG + 1e-9:
        raise ValueError(f"touch-down foot_deg = {td.foot_deg!r} starts the heel pad compressed (heel below the "
                         f"ball's level); with heel mode 'pad' expected foot_deg <= {180.0 - params.SOLE_ANGLE_DEG}")

    def edit(spec: mujoco.MjSpec) -> None:
        # heel drawn from the ankle to the heel contact point on the sole (foot frame: x along ball -> ankle)
        spec.geom("heel").fromto = [seg.length[0], 0.0, 0.0, hl["lever"] * math.cos(beta), 0.0,
                                    hl["lever"] * math.sin(beta)]
        if wobbling:
            _add_soft_masses(spec, seg, wobble_fraction)

    model = mjcf.load(MODEL, seg, muscles, scene=scene, spec=spec, bodies=BODIES, edit=edit,
                      layout=lambda m: (passive.KIND_LONGJUMP, _passive_section(m)))
    nid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, "ball_contact")
    model.numeric_data[model.numeric_adr[nid]:model.numeric_adr[nid] + 7] = (
        law["d_x"], law["d_y"], law["exponent"], law["v_unit"], law["x_exponent"], law["x_tau"],
        law["mu"] if math.isfinite(law["mu"]) else -1.0)
    hid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, "heel_pad")
    pad = hl["mode"] == "pad"
    model.numeric_data[model.numeric_adr[hid]:model.numeric_adr[hid] + 6] = (
        float(pad), hl["d"], hl["exponent"], hl["v_unit"], hl["lever"], beta)
    ball = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "ball")
    # fixation: the heel is the limit phi_1 <= phi_1(touch-down); pad: the limit is out of reach (the pad holds)
    model.jnt_range[ball] = (0.0, math.pi if pad else math.radians(td.foot_deg))
    dt = DEFAULT_TIMESTEP if timestep is None else number("timestep (s)", timestep, 0.0, 1e-3, lo_open=True)
    if dt > STABLE_TIMESTEP:
        import warnings
        warnings.warn(f"timestep = {dt} s is near RK4's stability limit for the long jumper (measured: 0.4 ms is "
                      f"within 0.14 mm, 0.5 ms off by 0.25 m; docs/provenance.md); results may be wrong",
                      RuntimeWarning, stacklevel=3)
    model.opt.timestep = dt
    return model



def _passive_section(m: mujoco.MjModel):
    """Layout section of the ball contact and the soft-mass slides (see :mod:`leglab.sim.passive`)."""
    jid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)
    nid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_NUMERIC, n)
    sec = [m.jnt_qposadr[jid("ball_x")], m.jnt_qposadr[jid("ball_z")], m.jnt_dofadr[jid("ball_x")],
           m.jnt_dofadr[jid("ball_z")], m.numeric_adr[nid("ball_contact")], m.jnt_qposadr[jid("ball")],
           m.jnt_dofadr[jid("ball")], m.numeric_adr[nid("heel_pad")],
           m.actuator_actadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, passive.ANCHOR)]]
    slides = []
    for seg in ("shank", "thigh"):
        if nid(f"wobble_{seg}") < 0:
            continue
        for axis in ("x", "z"):
            j = jid(f"{seg}_soft_{axis}")
            slides += [m.jnt_qposadr[j], m.jnt_dofadr[j], m.numeric_adr[nid(f"wobble_{seg}")]]
    return sec + [len(slides) // 3] + slides


def ball_force(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
    """(F_X, F_Y) of the ball contact alone (the GRF without the heel pad) at the current state."""
    return np.array(passive.ball_force(engine.layout(m), d.qpos, d.qvel, d.act, m.numeric_data))


def grf(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
    """Ground reaction force (F_X, F_Y) on the foot: the ball contact plus the heel pad's vertical force."""
    force = ball_force(m, d)
    force[1] += passive.heel_force(engine.layout(m), d.qpos, d.qvel, m.numeric_data)[0]
    return force


def heel_moment(m: mujoco.MjModel, d: mujoco.MjData) -> float:
    """M01 (N m): the heel's external moment on the foot about the ball, heel pad or fixation limit (<= 0)."""
    dof = m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "ball")]
    return float(passive.heel_torque(engine.layout(m), d.qpos, d.qvel, m.numeric_data) + d.qfrc_constraint[dof])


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
    Returns {muscle: q at touch-down}.
    """
    if fibres not in params.FIBRE_STATES:
        raise ValueError(f"fibres = {fibres!r} is unknown; expected one of {list(params.FIBRE_STATES)}")
    mujoco.mj_fwdPosition(model, data)
    lengths = engine.mtc_state(model, data)[0]
    v_mtc = mtc_velocities(model, data) if fibres == "steady" else dict.fromkeys(MUSCLES, 0.0)
    q_td = {}
    for name in MUSCLES:
        i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        p = model.actuator_user[i]
        const = _constants_of(p)
        adr = model.actuator_actadr[i]
        l_mtc = lengths[i]
        f_max, l_opt, l_se0 = p[mus.P_FMAX], p[mus.P_LOPT], p[mus.P_LSE0]
        v_rel = v_mtc[name] / l_opt
        if l_mtc - l_se0 <= 0.05 * l_opt:
            raise ValueError(f"touch-down posture leaves {name} an MTC length of {l_mtc:.4f} m, no longer than its "
                             f"tendon slack length {l_se0} m; no CE length exists")
        if onsets[name] < 0:
            force = -onsets[name] * f_max
            l_ce = l_mtc - l_se0 * (1.0 + p[mus.P_SE_STRAIN] * math.sqrt(force / f_max))
            l_rel = l_ce / l_opt
            if l_rel <= 0.05:
                raise ValueError(f"onsets[{name!r}] = {onsets[name]!r}: touch-down posture and preactivation of {name} = "
                                 f"{-onsets[name]:.3f} F_MAX leave a "
                                 f"CE length of {l_rel:.3f} l_opt; feasible is l_CE > 0.05 l_opt")
            f_pe = mus.pe_force(l_rel, l_opt, f_max, const.width, const.pe_slack, const.pe_stress)
            if fibres == "isometric":  # leglab 0.1's arithmetic, kept bit for bit
                q = (force - f_pe) / (f_max * mus.force_length(l_rel, const.width))
                bad = f"{q:.3f}"
            else:
                need = (force - f_pe) / f_max
                def excess(q_):
                    return float(mus.ce_force(v_rel, q_, l_rel, const)) - need
                lo, hi = excess(const.q0), excess(1.0 - 1e-12)
                q = brentq(excess, const.q0, 1.0 - 1e-12, xtol=1e-14) if lo <= 0.0 <= hi else math.nan
                bad = f"> 1 (q = 1 gives {hi + need:.3f} F_MAX)" if hi < 0.0 else f"< q0 (q0 gives {lo + need:.3f} F_MAX)"
            if not const.q0 <= q < 1.0:
                raise ValueError(f"onsets[{name!r}] = {onsets[name]!r}: touch-down posture and preactivation of {name} = "
                                 f"{-onsets[name]:.3f} F_MAX needs active "
                                 f"state {bad} at l_CE = {l_rel:.3f} l_opt, v_CE = {v_rel:.2f} l_opt/s ({fibres} "
                                 f"fibres); feasible is {const.q0} <= q < 1")
            gamma = float(mus.gamma_from_active_state(q, l_rel, const))
        else:
            q, gamma = const.q0, 0.0

            def residual(l_ce):
                f_se, f_pe = mus.mtc_forces(p, l_mtc, l_ce)
                if fibres == "isometric":
                    return f_se - f_pe - q * f_max * mus.force_length(l_ce / l_opt, const.width)
                # beyond v_max the concentric law has no force left (VSB §5): floor at 0
                return f_se - f_pe - f_max * max(0.0, float(mus.ce_force(v_rel, q, l_ce / l_opt, const)))
            l_ce = brentq(residual, 1e-3 * l_opt, l_mtc - l_se0 + 1e-9, xtol=1e-13)
        data.act[adr] = gamma
        data.act[adr + 1] = l_ce
        q_td[name] = float(q)
    return q_td


def _constants_of(p) -> params.MuscleConstants:
    """MuscleConstants view of a parameter vector (for the numpy helpers)."""
    base = params.VARIANTS["casius2013"]
    return replace(base, width=p[mus.P_WIDTH], a_rel=p[mus.P_AREL], b_rel=p[mus.P_BREL], pe_slack=p[mus.P_PE_SLACK],
                   pe_stress=p[mus.P_PE_STRESS], nu=p[mus.P_NU], rho0=p[mus.P_RHO0C] / base.hatze_c,
                   q0=p[mus.P_Q0], hatze_k=p[mus.P_HATZE_K], fv_version=int(p[mus.P_FV]))


def optimum_file(wobbling: bool = False) -> Path:
    """Where leglab's stored optimum of the rigid (or wobbling-mass) long jumper lives.

    Args:
        wobbling: the wobbling-mass model's optimum.

    Returns:
        The JSON file inside the package.
    """
    return OPTIMUM_FILE_WOBBLING if wobbling else OPTIMUM_FILE


def stored_optimum(wobbling: bool = False) -> dict:
    """leglab's optimised onsets of the rigid or wobbling-mass model, shipped with the package
    (``scripts/optimize_longjump.py`` made them; ``leglab optimize`` writes this format).

    Args:
        wobbling: the wobbling-mass model's optimum.

    Returns:
        muscle -> onset (s; negative = preactivation level).
    """
    return load_onsets(optimum_file(wobbling))


def load_onsets(path: str | os.PathLike) -> dict:
    """Read onsets from a JSON file written by :func:`save_onsets` (or a plain {muscle: value} object).

    Args:
        path: the JSON file.

    Returns:
        muscle -> onset (s), validated (:func:`check_longjump_onsets`).
    """
    from leglab.util.io import read_text
    path = Path(path)
    try:
        obj = json.loads(read_text(path, "onset file"))
    except json.JSONDecodeError as exc:
        raise ValueError(f"onset file {str(path)!r} is not valid JSON: {exc}") from None
    onsets = obj.get("onsets", obj) if isinstance(obj, dict) else obj
    try:
        return check_longjump_onsets(onsets)
    except ValueError as exc:
        raise ValueError(f"onset file {str(path)!r}: {exc}") from None


def save_onsets(path: str | os.PathLike, onsets: Mapping[str, float], **info: object) -> Path:
    """Write onsets as JSON, atomically, with any further ``info`` (distance, method, ...).

    Args:
        path: the JSON file.
        onsets: muscle -> onset (s; negative = preactivation level).
        **info: further JSON-serialisable fields.

    Returns:
        The path written.
    """
    from leglab.util.io import write_json
    return write_json(path, {"model": MODEL, "onsets": check_longjump_onsets(onsets), **info})


# ---- simulation ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class LongJumpSetup(RunSetup):
    """Inputs of one long-jump take-off.

    Fields: ``onsets`` muscle -> switch time (s), negative = preactivation N_PREACT (:func:`check_longjump_onsets`);
    ``wobbling`` the soft-tissue model; ``variant`` the VSB §6 muscle variant; ``touchdown`` the touch-down state
    (:class:`~leglab.physics.params.TouchDown`); ``wobble_fraction`` the wobbling share of the shank and thigh
    masses; ``t_max`` the longest contact simulated (s); ``flight`` the time simulated after take-off (s, for
    videos); ``ball_law`` and ``heel`` overrides of the contact laws; ``se_compliance`` the SE strain scale.
    """

    wobbling: bool = False
    variant: str = DEFAULT_VARIANT
    touchdown: params.TouchDown = params.TOUCHDOWN
    wobble_fraction: float = params.WOBBLING["fraction"]
    t_max: float = 0.4
    flight: float = 0.0
    ball_law: dict | None = None
    heel: dict | None = None
    se_compliance: float = 1.0

    def as_dict(self) -> dict:
        return dict(onsets=self.onsets, wobbling=self.wobbling, variant=self.variant,
                    touchdown=self.touchdown.__dict__, wobble_fraction=self.wobble_fraction if self.wobbling else None,
                    ball_law=ball_contact_law(self.ball_law), heel=heel_law(self.heel), se_compliance=self.se_compliance)


class LongJumpRun(JumpRun):
    """MuJoCo model + data of one long-jump take-off from touch-down (see :class:`~leglab.jumpers.base.JumpRun`).

    Besides :meth:`run` (recorded), :meth:`takeoff` and :meth:`distance` give the take-off state and the distance
    by the lean path (no recording; the same bits).
    """

    @classmethod
    def build(cls, setup: LongJumpSetup, timestep: float | None) -> mujoco.MjModel:
        return build_model(wobbling=setup.wobbling, variant=setup.variant, timestep=timestep,
                           wobble_fraction=setup.wobble_fraction, touchdown=setup.touchdown, ball_law=setup.ball_law,
                           heel=setup.heel, se_compliance=setup.se_compliance)

    @classmethod
    def check_onsets(cls, onsets) -> dict:
        return check_longjump_onsets(onsets)

    def bind(self) -> None:
        m = self.model
        self.theta0 = touchdown_posture(self.setup.touchdown)
        self.qadr = mjcf.joint_qpos(m, JOINTS)
        self.dof = mjcf.joint_dof(m, JOINTS)
        self.ball_dof = mjcf.joint_dof(m, ("ball_x", "ball_z"))
        self.ball_q = mjcf.joint_qpos(m, ("ball_x", "ball_z"))
        self.coeffs = geo.coefficient_arrays(params.MTC_GEOMETRY, MUSCLES)
        self._touchdown = None

    def _touchdown_state(self):
        """The onset-independent part of the touch-down state, computed once: joint angles and rates, and each
        MTC's length and lengthening velocity there (with the parameter rows the compiled fibre state needs)."""
        if self._touchdown is None:
            m, d, s = self.model, self.data, self.setup
            mujoco.mj_resetData(m, d)
            d.qpos[self.qadr] = self.theta0
            v_ball, dtheta = touchdown_velocities(s.touchdown, self.theta0)
            d.qvel[self.ball_dof], d.qvel[self.dof] = v_ball, dtheta
            mujoco.mj_fwdPosition(m, d)
            lengths = engine.mtc_state(m, d)[0][self.act_ids]
            v_mtc = mtc_velocities(m, d)
            self._touchdown = dict(v_ball=v_ball, dtheta=dtheta, l_mtc=np.ascontiguousarray(lengths),
                                   v_mtc=np.array([v_mtc[n] for n in MUSCLES]),
                                   P=np.ascontiguousarray(m.actuator_user[self.act_ids]),
                                   actadr=m.actuator_actadr[self.act_ids].copy(), fibres=np.empty((len(MUSCLES), 4)))
        return self._touchdown

    def reset(self) -> None:
        """Back to the touch-down state with the current ``setup.onsets`` (the onset-dependent muscle state in
        compiled code, :mod:`leglab.physics.fibres`; the same bits as :func:`initial_muscle_state`)."""
        m, d, s = self.model, self.data, self.setup
        td = self._touchdown_state()
        mujoco.mj_resetData(m, d)
        d.qpos[self.qadr] = self.theta0
        d.qvel[self.ball_dof], d.qvel[self.dof] = td["v_ball"], td["dtheta"]
        steady = s.touchdown.fibres == "steady"
        rows = td["fibres"]
        bad = fibres.fibre_states(td["P"], td["l_mtc"], td["v_mtc"], self.onsets, steady, rows)
        if bad >= 0:
            raise ValueError(fibres.error_message(MUSCLES[bad], s.onsets[MUSCLES[bad]], rows[bad], td["P"][bad],
                                                  td["v_mtc"][bad], steady))
        d.act[td["actadr"]] = rows[:, 1]
        d.act[td["actadr"] + 1] = rows[:, 2]
        self.q_td = dict(zip(MUSCLES, rows[:, 3].tolist()))

    def _ctrl_table(self) -> np.ndarray:
        """(n_max + 1, nu) controls of every step: step-mean STIM, preactivated muscles on from touch-down, the
        others switching 0 -> 1 at their onset (the switch enters as the step's mean, so it is not rounded to the grid)."""
        m, s = self.model, self.setup
        dt = m.opt.timestep
        n = int(round((s.t_max + s.flight) / dt)) + 1
        t = np.arange(n) * dt
        frac = np.clip((t[:, None] + dt - self.onsets[None, :]) / dt, 0.0, 1.0)
        ctrl = np.zeros((n, m.nu))
        ctrl[:, self.act_ids] = np.where(self.onsets[None, :] < 0, 1.0, frac)
        return ctrl

    def takeoff(self) -> tuple | None:
        """The take-off state by the lean path (the optimiser's): C steps in chunks to just before take-off, then
        single steps that keep the last two states, and one forward pass on each of them; nothing is recorded.  The
        values are those of :meth:`run` bit for bit (tested).  Call after :meth:`reset`.

        Returns:
            (contact time (s), COM (m), COM velocity (m/s), ball position (m)), or None without take-off within
            ``setup.t_max``.
        """
        m, d, s = self.model, self.data, self.setup
        dt = m.opt.timestep
        n_max = int(round((s.t_max + s.flight) / dt))
        ctrl = self._ctrl_table()
        lay = engine.layout(m)
        numeric = m.numeric_data

        def fy_of(d_):
            return passive.grf_y(lay, d_.qpos, d_.qvel, numeric)
        breaks = [int(o // dt) for o in self.onsets if o > 0] + [int(o // dt) + 1 for o in self.onsets if o > 0]
        spec = engine._STATE
        hist = np.empty((2, mujoco.mj_stateSize(m, spec)))
        with engine.hill_callbacks():
            k = engine.fast_forward(m, d, 0, n_max, breaks, lambda j: ctrl[j],
                                    lambda m_, d_: d_.time > MIN_CONTACT and fy_of(d_) <= 0.0)
            kept = 0
            for j in range(k, n_max + 1):
                if j * dt > MIN_CONTACT and fy_of(d) <= 0.0:
                    break
                if j == n_max:
                    return None
                hist[0] = hist[1]
                mujoco.mj_getState(m, d, hist[1], spec)
                kept += 1
                d.ctrl[:] = ctrl[j]
                mujoco.mj_step(m, d)
                engine.check_state(m, d)
            if kept < 2 or j < 3:  # too little history for the recorder's extrapolation: the recorded run decides
                self.reset()
                res = self.run()
                if res.contact_time is None:
                    return None
                return res.contact_time, res.takeoff_com, res.takeoff_velocity, res.takeoff_ball
            return self._crossing(hist, spec, j, ctrl)

    def _crossing(self, states, spec, k, ctrl):
        """(t, COM, COM velocity, ball) where F_Y reaches zero, extrapolated from the two samples before sample k
        (their ``states`` in ``spec``), as the recorder does (:meth:`Recorder.zero_crossing`).  Callers hold the
        callbacks."""
        m, d = self.model, self.data
        dt = m.opt.timestep
        lay = engine.layout(m)
        samples, fys = [], []
        for state, j in zip(states, (k - 2, k - 1)):
            mujoco.mj_setState(m, d, state, spec)
            engine.forward_at(m, d, j * dt, ctrl[j])
            fys.append(passive.grf_y(lay, d.qpos, d.qvel, m.numeric_data))
            samples.append((j * dt, d.subtree_com[self.root, [0, 2]].copy(),
                            d.subtree_linvel[self.root, [0, 2]].copy(), d.qpos[self.ball_q].copy()))
        w = crossing_weight(fys[0], fys[1])
        return tuple(samples[0][i] + w * (samples[1][i] - samples[0][i]) for i in range(4))

    def distance(self) -> float | None:
        """The jump distance by the lean :meth:`takeoff` path.  Call after :meth:`reset`.

        Returns:
            The distance (m, ch. IV Eq. A10) from the ball at take-off; None without take-off.
        """
        to = self.takeoff()
        if to is None:
            return None
        _, com, vel, ball = to
        return jump_distance(com[0] - ball[0], com[1], vel[0], vel[1], -self.model.opt.gravity[2])

    def run(self, fast: bool = False) -> LongJumpResult:
        """Simulate from touch-down and record (call :meth:`reset` first to start again).

        Args:
            fast: step in C until just before take-off and record only from there (the same take-off values and
                distance, bit for bit; traces then cover the last steps only).

        Returns:
            The recorded take-off (plus ``setup.flight`` s of flight).
        """
        m, d, s = self.model, self.data, self.setup
        dt = m.opt.timestep
        n_max = int(round((s.t_max + s.flight) / dt))
        ctrl = self._ctrl_table()
        lay, numeric = engine.layout(m), m.numeric_data
        n_buf = n_max + 1
        qpos, qvel, act = np.empty((n_buf, m.nq)), np.empty((n_buf, m.nv)), np.empty((n_buf, m.na))
        com, com_vel = np.empty((n_buf, 2)), np.empty((n_buf, 2))
        lengths, qfrc_heel = np.empty((n_buf, m.nu)), np.empty(n_buf)
        foot_dof = self.dof[0]  # the foot-angle hinge: the heel fixation's constraint force acts there
        root = self.root
        k_t_stop = None
        k_start = 0
        with engine.hill_callbacks():
            if fast and s.flight == 0.0:
                breaks = [int(o // dt) for o in self.onsets if o > 0] + [int(o // dt) + 1 for o in self.onsets if o > 0]
                k_min = int(MIN_CONTACT / dt) + 1

                def ended(m_, d_):
                    return d_.time > MIN_CONTACT and grf(m_, d_)[1] <= 0.0
                k_start = engine.fast_forward(m, d, 0, n_max, breaks, lambda k: ctrl[k], ended)
                k_start = max(0, min(k_start, n_max) if k_start >= k_min else 0)
                if k_start == 0:
                    self.reset()
            # raw state per sample; every channel is computed afterwards from these by the same kernels
            i = -1
            for k in range(k_start, n_max + 1):
                t = k * dt
                engine.forward_at(m, d, t, ctrl[k])
                i += 1
                qpos[i], qvel[i], act[i] = d.qpos, d.qvel, d.act
                com[i], com_vel[i] = d.subtree_com[root, 0:3:2], d.subtree_linvel[root, 0:3:2]
                lengths[i], qfrc_heel[i] = d.actuator_length, d.qfrc_constraint[foot_dof]
                if k_t_stop is None and t > MIN_CONTACT and passive.grf_y(lay, d.qpos, d.qvel, numeric) <= 0.0:
                    k_t_stop = k, t + s.flight
                if (k_t_stop is not None and t >= k_t_stop[1] - 1e-12) or k == n_max:
                    break
                engine.advance(m, d)
        n = i + 1
        qpos, qvel, act = qpos[:n], qvel[:n], act[:n]
        steps = np.arange(k_start, k_start + n)
        t = steps * dt
        force, m01 = passive.grf_series(lay, qpos, qvel, act, numeric)
        mtc = engine.mtc_state_series(m, act, lengths[:n], qpos)[:, :, self.act_ids]
        theta = qpos[:, self.qadr]
        torque = -np.einsum("km,kmj->kj", mtc[:, 4, :], geo.moment_arms(self.coeffs, theta[:, None, :]))
        stim = np.where(self.onsets[None, :] < 0, 1.0, (t[:, None] >= self.onsets[None, :]).astype(float))
        rec = Recorder.from_arrays(
            t=t, grf=force, com=com[:n], com_velocity=com_vel[:n], ball=qpos[:, self.ball_q],
            ball_velocity=qvel[:, self.ball_dof], joint_angles=theta, joint_velocities=qvel[:, self.dof],
            joint_torques=torque, ball_torque=m01 + qfrc_heel[:n], stim=stim, mtc=mtc, qpos=qpos)
        takeoff = None
        if k_t_stop is not None:
            rec.n = k_t_stop[0] - k_start + 1  # the recorder's crossing is taken at the first sample with F_Y <= 0
            takeoff = rec.zero_crossing("grf", 1, "t", "com", "com_velocity", "ball")
            rec.n = n
        return self._result(rec, takeoff)

    def _result(self, rec: Recorder, takeoff) -> LongJumpResult:
        g = -self.model.opt.gravity[2]
        scalars = dict(contact_time=None, takeoff_velocity=None, takeoff_com=None, takeoff_ball=None, distance=None,
                       takeoff_angle_deg=None, takeoff_speed=None, timestep=self.model.opt.timestep,
                       preactivation={m: float(-o) if o < 0 else 0.0 for m, o in zip(MUSCLES, self.onsets)},
                       q_touchdown=self.q_td, body_weight=float(g * mujoco.mj_getTotalmass(self.model)))
        if takeoff is not None:
            t_to, com, vel, ball = takeoff
            scalars.update(contact_time=float(t_to), takeoff_velocity=vel, takeoff_com=com, takeoff_ball=ball,
                           distance=jump_distance(com[0] - ball[0], com[1], vel[0], vel[1], g),
                           takeoff_angle_deg=math.degrees(math.atan2(vel[1], vel[0])),
                           takeoff_speed=float(np.hypot(*vel)))
        return mtc_result(LongJumpResult, MODEL, rec, self.setup.as_dict(), JOINTS,
                          joint_torques=rec["joint_torques"].copy(), ball=rec["ball"].copy(),
                          ball_velocity=rec["ball_velocity"].copy(), ball_torque=rec["ball_torque"].copy(),
                          joint_velocities=rec["joint_velocities"].copy(), **scalars)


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


def simulate(onsets: Mapping[str, float] | None = None, *, wobbling: bool = False, variant: str = DEFAULT_VARIANT,
             touchdown: params.TouchDown | None = None, timestep: float | None = None, flight: float = 0.0,
             wobble_fraction: float = params.WOBBLING["fraction"], ball_law: Mapping | None = None,
             heel: Mapping | None = None, se_compliance: float = 1.0, **overrides: object) -> LongJumpResult:
    """Simulate the long-jump take-off from touch-down to take-off (plus ``flight`` s for videos).

    Args:
        onsets: muscle -> switch time (s), negative = preactivation level N_PREACT; None for leglab's stored
            optimum of the chosen model (rigid or wobbling).
        wobbling: the soft-tissue model (shank and thigh wobbling masses).
        variant: muscle parameter variant (VSB §6).
        touchdown: the touch-down state; None for :data:`leglab.physics.params.TOUCHDOWN`.
        timestep: RK4 step (s); None for :data:`DEFAULT_TIMESTEP`.
        flight: time (s) simulated after take-off, in [0, 2].
        wobble_fraction: share of the shank and thigh masses that wobbles.
        ball_law: overrides of :data:`leglab.physics.params.BALL_CONTACT`.
        heel: overrides of :data:`leglab.physics.params.HEEL_PAD`.
        se_compliance: scale of every MTC's SE strain at F_MAX (:func:`muscle_set`).
        **overrides: fields of :class:`~leglab.physics.params.TouchDown` (v0x, v0y, alpha0_deg, knee_deg,
            foot_deg, trunk_deg, omega_*, velocities).

    Returns:
        A :class:`~leglab.results.LongJumpResult` (distance, contact time, take-off state, GRF and muscle traces).

    Example:
        >>> r = simulate()                  # doctest: +SKIP
        >>> round(r.distance, 3)            # doctest: +SKIP
        5.92
    """
    flag("wobbling", wobbling)
    onsets = stored_optimum(wobbling) if onsets is None else check_longjump_onsets(onsets)
    td = make_touchdown(touchdown, **overrides)
    number("flight (s)", flight, 0.0, 2.0)
    setup = LongJumpSetup(onsets, wobbling, variant, td, wobble_fraction, flight=flight, ball_law=ball_law, heel=heel,
                          se_compliance=se_compliance)
    return LongJumpRun(setup, timestep).run()


def preactivation_limits(setup: LongJumpSetup, timestep: float | None = None) -> dict:
    """The largest feasible preactivation of each muscle at the touch-down state of ``setup`` (the active state
    must stay below 1 at the touch-down fibre length).

    Args:
        setup: the model, touch-down state and contact laws (its onsets are ignored).
        timestep: RK4 step (s); None for the default.

    Returns:
        muscle -> largest feasible N_PREACT in [0, 1] (bisection to 1e-12).
    """
    run = LongJumpRun(replace(setup, onsets={m: 1.0 for m in MUSCLES}), timestep)
    m, d = run.model, run.data
    out = {}
    for name in MUSCLES:
        def feasible(n):
            try:
                initial_muscle_state(m, d, {**run.setup.onsets, name: -n}, run.setup.touchdown.fibres)
                return True
            except ValueError:
                return False
        lo, hi = 0.0, 1.0
        if feasible(hi):
            out[name] = 1.0
            continue
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if feasible(mid) else (lo, mid)
        out[name] = lo
    run.reset()
    return out
