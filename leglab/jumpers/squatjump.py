"""The Van Soest & Bobbert squat jump in MuJoCo (VSB §1-§9): simulate, static start, optimise.

The toe is a hinge to the ground that holds while the vertical reaction pushes (a unilateral
MuJoCo limit on the toe's vertical slide) and lets go when it would pull (VSB §8); a joint equality
stops the toe sliding until take-off.  Apex height h = y_COM(TO) + v_y(TO)^2 / (2 g) (VSB §8).
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import mujoco
import numpy as np

from leglab.jumpers.base import JumpRun
from leglab.physics import mtc_geometry as geo
from leglab.physics import muscle as mus
from leglab.physics import params
from leglab.physics.ballistics import apex_height
from leglab.physics.chain import Chain
from leglab.physics.stimulation import check_levels, check_onsets, stim_at, stim_step_average
from leglab.physics.takeoff import took_off
from leglab.results import SquatJumpResult
from leglab.sim import engine, mjcf
from leglab.sim.recording import Recorder, mtc_result
from leglab.util.validate import ArgumentError, choice, number

MODEL = "squatjump"
MUSCLES = params.MUSCLES
JOINTS = params.JOINTS
DEFAULT_TIMESTEP = 5e-4  # s, RK4; chosen by measured accuracy against the scipy reference (docs/accuracy.md)
RECORD_JOINTS = ("toe", "ankle", "knee", "hip")
#: the skeleton's coordinates (MJCF joint names; the OpenSim model's): the toe's world position, then the hinges
COORDINATES = ("toe_x", "toe_z") + RECORD_JOINTS


def muscle_set(variant: str = "casius2013") -> mjcf.MuscleSet:
    choice("variant", variant, params.VARIANTS)
    return mjcf.MuscleSet(table=dict(params.MUSCLE_TABLE), constants=params.VARIANTS[variant],
                            geometry=dict(params.MTC_GEOMETRY))


def build_model(variant: str = "casius2013", segments: int = 1, *, timestep: float | None = None,
                spec: mujoco.MjSpec | None = None, display: bool = False) -> mujoco.MjModel:
    """Compile the squat jumper with a published muscle variant and segment set.

    Args:
        variant: muscle parameter variant (VSB §6): ``vansoest1993``, ``casius2013`` or ``wong2016``.
        segments: VSB segment set 1 or 2 (§2a, §2b).
        timestep: RK4 step (s) in (0, 0.002]; None for :data:`DEFAULT_TIMESTEP`.
        spec: an MjSpec that includes ``squatjump.xml`` (e.g. a task scene) instead of ``scene.xml``.
        display: keep the display-only muscle paths (a model to draw: videos, task renders).

    Returns:
        The compiled model.
    """
    choice("segments", segments, params.SEGMENT_SETS)
    model = mjcf.load(MODEL, params.SEGMENT_SETS[segments], muscle_set(variant), spec=spec, display=display)
    timestep = DEFAULT_TIMESTEP if timestep is None else timestep
    model.opt.timestep = number("timestep (s)", timestep, 0.0, 2e-3, lo_open=True)
    return model


def static_equilibrium(variant: str = "casius2013", segments: int = 1, posture: str = "A",
                       biarticular_force: float = params.STATIC_BIARTICULAR_FORCE) -> tuple[dict, dict]:
    """STIM0 and l_CE/l_opt that hold ``posture`` still (VSB §7).

    The biarticular MTCs (GAS, RF, HAM) carry ``biarticular_force``; SOL, VAS and GLM then balance the gravity
    moments at ankle, knee and hip.  Each CE is isometric: F_CE = q f_L F_MAX.

    Args:
        variant: muscle parameter variant (VSB §6).
        segments: VSB segment set 1 or 2.
        posture: initial posture ``"A"`` or ``"B"`` (VSB §2d).
        biarticular_force: force of each biarticular MTC (N, >= 0).

    Returns:
        (stim0, lce0): muscle -> STIM0 and muscle -> l_CE / l_CE,opt.
    """
    choice("variant", variant, params.VARIANTS)
    choice("segments", segments, params.SEGMENT_SETS)
    choice("posture", posture, params.POSTURES)
    if not (math.isfinite(biarticular_force) and biarticular_force >= 0):
        raise ArgumentError(f"biarticular_force = {biarticular_force!r} N; expected a finite force >= 0")
    const = params.VARIANTS[variant]
    theta = np.asarray(params.POSTURES[posture])
    q_grav = Chain(params.SEGMENT_SETS[segments]).joint_gravity_torques(theta)
    coeffs = geo.coefficient_arrays(params.MTC_GEOMETRY, MUSCLES)
    r = geo.moment_arms(coeffs, theta)
    i = {m: k for k, m in enumerate(MUSCLES)}
    j = {n: k for k, n in enumerate(JOINTS)}
    force = dict(GAS=biarticular_force, RF=biarticular_force, HAM=biarticular_force)
    # sum_m F_m r_mj = Q_grav,j at each joint (T_j = -sum F r balances gravity)
    force["SOL"] = (q_grav[j["ankle"]] - force["GAS"] * r[i["GAS"], j["ankle"]]) / r[i["SOL"], j["ankle"]]
    force["VAS"] = (q_grav[j["knee"]] - sum(force[m] * r[i[m], j["knee"]] for m in ("GAS", "RF", "HAM"))) \
        / r[i["VAS"], j["knee"]]
    force["GLM"] = (q_grav[j["hip"]] - sum(force[m] * r[i[m], j["hip"]] for m in ("RF", "HAM"))) / r[i["GLM"], j["hip"]]
    l_mtc = geo.lengths(coeffs, theta)
    stim0, lce0 = {}, {}
    for m in MUSCLES:
        f_max, l_opt, l_se0 = params.MUSCLE_TABLE[m]
        f = force[m]
        if f < 0:
            raise ArgumentError(f"posture {posture!r} needs a pushing force in {m} ({f:.1f} N); no static start exists")
        l_se = l_se0 * (1.0 + const.se_strain * math.sqrt(f / f_max))
        l_rel = (l_mtc[i[m]] - l_se) / l_opt
        f_ce = f - float(mus.pe_force(l_rel, l_opt, f_max, const.width, const.pe_slack, const.pe_stress))
        q = f_ce / (f_max * float(mus.force_length(l_rel, const.width)))
        if not const.q0 <= q < 1.0:
            raise ArgumentError(f"static start of {m}: active state {q:.4f} needed, outside [{const.q0}, 1)")
        stim0[m] = float(mus.gamma_from_active_state(q, l_rel, const))
        lce0[m] = float(l_rel)
    return stim0, lce0


@dataclass(frozen=True)
class SquatJumper:
    """One squat jumper and its static start, apart from its stimulation (build with :meth:`make`).

    Fields: ``variant`` the VSB §6 parameter variant; ``segments`` the VSB segment set (1 or 2); ``posture`` "A" or
    "B" (VSB §2d); ``stim0`` and ``lce0`` the initial STIM and l_CE / l_CE,opt per muscle; ``t_end`` the simulated
    time (s); ``timestep`` the RK4 step (s).  The onsets (muscle -> s at which STIM steps from STIM0 to 1) are a
    separate value.
    """

    variant: str = "casius2013"
    segments: int = 1
    posture: str = "A"
    stim0: dict = field(default_factory=dict)
    lce0: dict = field(default_factory=dict)
    t_end: float = 0.6
    timestep: float = DEFAULT_TIMESTEP

    @classmethod
    def make(cls, variant: str = "casius2013", segments: int = 1, posture: str = "A",
             stim0: Mapping[str, float] | None = None, lce0: Mapping[str, float] | None = None,
             t_end: float = 0.6, timestep: float | None = None) -> SquatJumper:
        """Check every input and fill ``stim0`` / ``lce0`` from the static equilibrium (VSB §7) where None.

        Args:
            variant: muscle parameter variant (VSB §6).
            segments: VSB segment set 1 or 2.
            posture: initial posture ``"A"`` or ``"B"``.
            stim0: muscle -> initial STIM in [0, 1]; None for the static equilibrium.
            lce0: muscle -> initial l_CE / l_CE,opt; None for the static equilibrium.
            t_end: simulated time (s) in (0, 5].
            timestep: RK4 step (s) in (0, 0.002]; None for :data:`DEFAULT_TIMESTEP`.

        Returns:
            The validated jumper.
        """
        choice("variant", variant, params.VARIANTS)
        choice("segments", segments, params.SEGMENT_SETS)
        choice("posture", posture, params.POSTURES)
        number("t_end (s)", t_end, 0.0, 5.0, lo_open=True)
        timestep = DEFAULT_TIMESTEP if timestep is None else timestep
        number("timestep (s)", timestep, 0.0, 2e-3, lo_open=True)
        if stim0 is None or lce0 is None:
            eq_stim, eq_lce = static_equilibrium(variant, segments, posture)
            stim0 = eq_stim if stim0 is None else stim0
            lce0 = eq_lce if lce0 is None else lce0
        stim0 = check_levels(stim0, MUSCLES, "stim0", low=0.0, high=1.0)
        lce0 = check_levels(lce0, MUSCLES, "lce0", low=0.0, high=params.VARIANTS[variant].hatze_k, low_open=True)
        return cls(variant, segments, posture, stim0, lce0, float(t_end), float(timestep))

    def as_dict(self, onsets: Mapping[str, float]) -> dict:
        """The jumper and its stimulation as plain values (a result's ``inputs``)."""
        return dict(onsets=dict(onsets), variant=self.variant, segments=self.segments, posture=self.posture,
                    stim0=self.stim0, lce0=self.lce0, t_end=self.t_end)


class SquatJumpRun(JumpRun):
    """MuJoCo model + data of one squat jump from its static start (see :class:`~leglab.jumpers.base.JumpRun`):
    ``SquatJumpRun(jumper, onsets)`` with a :class:`SquatJumper`."""

    DEFINITION = SquatJumper

    @classmethod
    def build(cls, jumper: SquatJumper) -> mujoco.MjModel:
        return build_model(jumper.variant, jumper.segments, timestep=jumper.timestep)

    @classmethod
    def check_onsets(cls, onsets) -> dict:
        return check_onsets(onsets, MUSCLES)

    def bind(self) -> None:
        m = self.model
        self.qadr = mjcf.joint_qpos(m, RECORD_JOINTS)
        self.dof_x, self.dof_z = mjcf.joint_dof(m, ("toe_x", "toe_z"))
        self.eq_toe = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_EQUALITY, "toe_fixed_x")
        self.coord_dofs = mjcf.joint_dof(m, COORDINATES)
        self.stim0 = np.array([self.jumper.stim0[n] for n in MUSCLES])

    def reset(self) -> None:
        """The static start: posture, toe on the ground and held, STIM0 and l_CE0 of the jumper."""
        self.require_onsets()
        m, d, s = self.model, self.data, self.jumper
        mujoco.mj_resetData(m, d)
        toe_z = mjcf.joint_qpos(m, ("toe_z",))[0]
        # the limit is active for dist < margin and holds dist = margin (world z = 0): start just inside
        d.qpos[toe_z] = m.jnt_margin[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "toe_z")] * (1 - 1e-6)
        d.qpos[self.qadr] = params.POSTURES[s.posture]
        for n, aid in zip(MUSCLES, self.act_ids):
            adr = m.actuator_actadr[aid]
            d.act[adr] = s.stim0[n]
            d.act[adr + 1] = s.lce0[n] * m.actuator_user[aid, mus.P_LOPT]
        d.eq_active[self.eq_toe] = 1

    def _ctrl(self, t, dt):
        ctrl = np.zeros(self.model.nu)
        ctrl[self.act_ids] = stim_step_average(t, dt, self.onsets, self.stim0)
        return ctrl

    def n_steps(self) -> int:
        """Steps of the longest run: ``jumper.t_end`` on the model's step."""
        return int(round(self.jumper.t_end / self.model.opt.timestep))

    def control_table(self) -> np.ndarray:
        """(n_max + 1, nu) controls of every step: STIM0 switching to 1 at each onset, as the step's mean."""
        dt = self.model.opt.timestep
        t = np.arange(self.n_steps() + 1) * dt   # k * dt, as each step's own time
        ctrl = np.zeros((t.size, self.model.nu))
        ctrl[:, self.act_ids] = stim_step_average(t[:, None], dt, self.onsets[None, :], self.stim0[None, :])
        return ctrl

    #: s; the toe is held from the start (its constraint force is positive), so any sample after the first counts
    MIN_CONTACT = 0.0

    def takeoff_sample(self, t: float) -> tuple:
        """(F_Y, (t, COM, COM velocity)) of the current forward state."""
        d = self.data
        return float(self.grf()[1]), (t, d.subtree_com[self.root, [0, 2]].copy(),
                                      d.subtree_linvel[self.root, [0, 2]].copy())

    def on_takeoff(self) -> None:
        """Release the toe's horizontal hold (the toe leaves the ground)."""
        self.data.eq_active[self.eq_toe] = 0

    def apex_of(self, takeoff: tuple | None) -> float | None:
        """Apex height (m, VSB §8) of take-off values (t, COM, COM velocity); None without take-off: the one apex of
        the recorded run and the task."""
        if takeoff is None:
            return None
        return float(apex_height(takeoff[1][1], takeoff[2][1], -self.model.opt.gravity[2]))

    def grf(self):
        """Ground reaction force (Fx, Fy) on the body, from the toe constraint (data after mj_forward)."""
        d = self.data
        return np.array([d.qfrc_constraint[self.dof_x], d.qfrc_constraint[self.dof_z]])

    def run(self, fast: bool = False, stop_at_takeoff: bool = False) -> SquatJumpResult:
        """Simulate from the current state (call :meth:`reset` first to start again).

        Args:
            fast: with ``stop_at_takeoff``, step in C until just before take-off and record only from there (the same
                take-off values, bit for bit; traces then cover the last steps only).
            stop_at_takeoff: end at take-off instead of ``jumper.t_end``.

        Returns:
            The recorded jump.
        """
        m, d = self.model, self.data
        dt = m.opt.timestep
        n_max = self.n_steps()
        rec = Recorder(n_max + 1)
        takeoff = None
        k_start = 0
        with self.callbacks():
            if fast and stop_at_takeoff:
                toe_z = mjcf.joint_qpos(m, ("toe_z",))[0]
                margin = m.jnt_margin[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "toe_z")]
                k_start = engine.fast_forward(  # until the toe left its unilateral ground limit
                    m, d, 0, n_max, self.control_table(), lambda k_, d_: d_.qpos[toe_z] > margin)
            for k in range(k_start, n_max + 1):
                t = k * dt
                engine.forward_at(m, d, t, self._ctrl(t, dt))
                rec.add(t=t, grf=self.grf() if takeoff is None else np.zeros(2),
                        com=d.subtree_com[self.root, [0, 2]], com_velocity=d.subtree_linvel[self.root, [0, 2]],
                        joint_angles=d.qpos[self.qadr], stim=stim_at(t, self.onsets, self.stim0),
                        mtc=engine.mtc_state(m, d)[:, self.act_ids], qpos=d.qpos, root=d.xpos[self.root],
                        qvel=d.qvel, qacc=d.qacc, f_act=d.qfrc_actuator, f_pas=d.qfrc_passive, f_con=d.qfrc_constraint)
                if takeoff is None and k > k_start and took_off(t, rec["grf"][-1, 1], self.MIN_CONTACT):
                    takeoff = rec.zero_crossing("grf", 1, "t", "com", "com_velocity")
                    self.on_takeoff()
                    if stop_at_takeoff:
                        break
                if k == n_max:
                    break
                engine.advance(m, d)
        return self._result(rec, takeoff)

    def _result(self, rec: Recorder, takeoff) -> SquatJumpResult:
        scalars = {"takeoff_time": None, "takeoff_com": None, "takeoff_velocity": None, "apex_height": None}
        if takeoff is not None:
            t_to, com_to, vel_to = takeoff
            scalars.update(takeoff_time=float(t_to), takeoff_com=com_to, takeoff_velocity=vel_to,
                           apex_height=self.apex_of(takeoff))
        t, fy = rec["t"], rec["grf"][:, 1]
        k = int(np.argmax(fy))
        scalars.update(peak_grf_y=float(fy[k]), peak_grf_y_time=float(t[k]),
                       body_weight=self.body_weight, timestep=self.model.opt.timestep,
                       limit_active_in_stance=_limits_hit(rec["joint_angles"], self.model, self.qadr, takeoff))
        cd = self.coord_dofs   # the raw rows, selected once: the toe's world position, then the hinges
        coords = dict(coordinate_values=np.column_stack([rec["root"][:, [0, 2]], rec["qpos"][:, self.qadr]]),
                      coordinate_speeds=rec["qvel"][:, cd], coordinate_accelerations=rec["qacc"][:, cd],
                      generalized_forces=(rec["f_act"] + rec["f_pas"] + rec["f_con"])[:, cd])
        return mtc_result(SquatJumpResult, MODEL, rec, self.inputs(), RECORD_JOINTS, coordinates=COORDINATES,
                          **coords, **scalars)


def _limits_hit(angles, model, qadr, takeoff):
    """Names of joints whose range limit was reached before take-off (the reference model has none)."""
    t_end = np.inf if takeoff is None else takeoff[0]
    hit = []
    n = angles.shape[0]
    dt = model.opt.timestep
    stance = np.arange(n) * dt <= t_end
    for c, name in enumerate(RECORD_JOINTS):
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        lo, hi = model.jnt_range[jid]
        a = angles[stance, c]
        if np.any(a <= lo) or np.any(a >= hi):
            hit.append(name)
    return hit


def simulate(onsets: Mapping[str, float], *, variant: str = "casius2013", segments: int = 1, posture: str = "A",
             stim0: Mapping[str, float] | None = None, lce0: Mapping[str, float] | None = None, t_end: float = 0.6,
             timestep: float | None = None, stop_at_takeoff: bool = False,
             backend: str | None = None) -> SquatJumpResult:
    """Simulate a squat jump from a static start (VSB §1-§9).

    Args:
        onsets: muscle -> switch time (s) at which STIM steps from STIM0 to 1, for all six of SOL, GAS, VAS, RF,
            GLM, HAM.
        variant: published muscle parameter variant (VSB §6).
        segments: VSB segment set 1 or 2.
        posture: initial posture ``"A"`` or ``"B"`` (VSB §2d).
        stim0: muscle -> initial STIM; None for the static equilibrium (:func:`static_equilibrium`).
        lce0: muscle -> initial l_CE / l_CE,opt; None for the static equilibrium.
        t_end: simulated time (s), flight included.
        timestep: RK4 step (s); None for :data:`DEFAULT_TIMESTEP`.
        stop_at_takeoff: end at take-off.
        backend: the callbacks (``"native"``/``"python"``); None for ``LEGLAB_BACKEND``, else native.

    Returns:
        A :class:`~leglab.results.SquatJumpResult` (take-off time, COM, velocity, apex height, traces).

    Example:
        >>> r = simulate(**reference_inputs("casius2013"))   # doctest: +SKIP
        >>> round(r.apex_height, 3)                           # doctest: +SKIP
        1.479
    """
    jumper = SquatJumper.make(variant, segments, posture, stim0, lce0, t_end, timestep)
    return SquatJumpRun(jumper, check_onsets(onsets, MUSCLES), backend=backend).run(stop_at_takeoff=stop_at_takeoff)


def reference_inputs(name: str = "casius2013") -> dict:
    """Keyword arguments of :func:`simulate` for a published reference jump (VSB §9).

    Args:
        name: ``casius2013`` or ``wong2016`` (:data:`leglab.physics.params.REFERENCE_INPUTS`).

    Returns:
        {onsets, variant, segments, posture, stim0, lce0}.
    """
    choice("reference", name, params.REFERENCE_INPUTS)
    ref = params.REFERENCE_INPUTS[name]
    return dict(onsets=dict(ref.onsets), variant=ref.variant, segments=ref.segments, posture=ref.posture,
                stim0=dict(ref.stim0), lce0=dict(ref.lce0_rel))


def reference(name: str = "casius2013", **fields: object) -> tuple:
    """A published reference jump (VSB §9) as a jumper and its stimulation.

    Args:
        name: ``casius2013`` or ``wong2016``.
        **fields: arguments of :meth:`SquatJumper.make` to change (``timestep``, ``t_end`` ...).

    Returns:
        (:class:`SquatJumper`, onsets).
    """
    kw = {**reference_inputs(name), **fields}
    onsets = check_onsets(kw.pop("onsets"), MUSCLES)
    return SquatJumper.make(**kw), onsets
