"""One long-jump take-off in MuJoCo: the run (recorded and lean paths), ``simulate`` and the preactivation limits."""
from __future__ import annotations

import math
from collections.abc import Mapping

import mujoco
import numpy as np

from leglab.jumpers.base import JumpRun
from leglab.jumpers.longjump.model import JOINTS, MODEL, MUSCLES, build_model
from leglab.jumpers.longjump.onsets import stored_optimum
from leglab.jumpers.longjump.touchdown import (
    check_longjump_onsets,
    mtc_velocities,
    touchdown_posture,
    touchdown_velocities,
)
from leglab.physics import fibres, params
from leglab.physics import mtc_geometry as geo
from leglab.physics import muscle as mus
from leglab.physics.ballistics import forward_distance
from leglab.physics.longjumper import COORDINATES, LongJumper
from leglab.physics.takeoff import MIN_CONTACT, first_takeoff, took_off
from leglab.results import LongJumpResult
from leglab.sim import engine, mjcf, passive
from leglab.sim.recording import Recorder, mtc_result
from leglab.util.validate import ArgumentError, number

#: the lean path's state of the rolled-out samples (``mujoco.rollout``'s)
SCAN_STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS
#: the first window (s) of the lean path's take-off scan: a little above the stored optimum's 96 ms contact
SCAN_WINDOW = 0.11
#: the windows (s) of the recorded run's fast path (``run(fast=True)``), which steps its take-off window again
FAST_WINDOW = 0.0128


class LongJumpRun(JumpRun):
    """MuJoCo model + data of one long jumper's take-off from touch-down (see :class:`~leglab.jumpers.base.JumpRun`):
    ``LongJumpRun(jumper, onsets)`` with a :class:`~leglab.physics.longjumper.LongJumper` and its stimulation.

    Besides :meth:`run` (recorded), :meth:`takeoff` and :meth:`distance` give the take-off state and the distance
    by the lean path (no recording; the same bits).
    """

    DEFINITION = LongJumper

    @classmethod
    def build(cls, jumper: LongJumper) -> mujoco.MjModel:
        return build_model(jumper)

    @classmethod
    def check_onsets(cls, onsets) -> dict:
        return check_longjump_onsets(onsets)

    def bind(self) -> None:
        m = self.model
        self.theta0 = touchdown_posture(self.jumper.touchdown)
        self.qadr = mjcf.joint_qpos(m, JOINTS)
        self.dof = mjcf.joint_dof(m, JOINTS)
        self.ball_dof = mjcf.joint_dof(m, ("ball_x", "ball_z"))
        self.ball_q = mjcf.joint_qpos(m, ("ball_x", "ball_z"))
        self.coeffs = geo.coefficient_arrays(params.MTC_GEOMETRY, MUSCLES)
        self.coord_dofs = mjcf.joint_dof(m, COORDINATES)
        self._touchdown = None

    def touchdown_state(self):
        """The onset-independent part of the touch-down state, computed once: joint angles and rates, and each
        MTC's length and lengthening velocity there (with the parameter rows the compiled fibre state needs)."""
        if self._touchdown is None:
            m, d, s = self.model, self.data, self.jumper
            mujoco.mj_resetData(m, d)
            d.qpos[self.qadr] = self.theta0
            v_ball, dtheta = touchdown_velocities(s.touchdown, self.theta0)
            d.qvel[self.ball_dof], d.qvel[self.dof] = v_ball, dtheta
            mujoco.mj_fwdPosition(m, d)
            lengths = engine.mtc_state(m, d)[engine.MTC_LENGTH][self.act_ids]
            v_mtc = mtc_velocities(m, d)
            self._touchdown = dict(v_ball=v_ball, dtheta=dtheta, l_mtc=np.ascontiguousarray(lengths),
                                   v_mtc=np.array([v_mtc[n] for n in MUSCLES]),
                                   P=np.ascontiguousarray(m.actuator_user[self.act_ids]),
                                   actadr=m.actuator_actadr[self.act_ids].copy(), fibres=np.empty((len(MUSCLES), 4)))
        return self._touchdown

    def reset(self) -> None:
        """Back to the touch-down state with the current onsets (the onset-dependent muscle state by
        :func:`leglab.physics.fibres.touchdown_fibres`, as :func:`initial_muscle_state`, on cached MTC lengths).

        Raises:
            InfeasibleTouchdown: no touch-down muscle state exists for these onsets.
        """
        m, d, s = self.model, self.data, self.jumper
        td = self.touchdown_state()
        mujoco.mj_resetData(m, d)
        d.qpos[self.qadr] = self.theta0
        d.qvel[self.ball_dof], d.qvel[self.dof] = td["v_ball"], td["dtheta"]
        rows = fibres.touchdown_fibres(td["P"], td["l_mtc"], td["v_mtc"], self.onsets, s.touchdown.fibres == "steady",
                                       MUSCLES, td["fibres"])
        d.act[td["actadr"]] = rows[:, 1]
        d.act[td["actadr"] + 1] = rows[:, 2]
        self.q_td = dict(zip(MUSCLES, rows[:, 3].tolist()))

    def control_table(self) -> np.ndarray:
        """(n_max + 1, nu) controls of every step: step-mean STIM, preactivated muscles on from touch-down, the
        others switching 0 -> 1 at their onset (the switch enters as the step's mean, so it is not rounded to the grid)."""
        m = self.model
        dt = m.opt.timestep
        t = np.arange(self.n_steps() + 1) * dt
        frac = np.clip((t[:, None] + dt - self.onsets[None, :]) / dt, 0.0, 1.0)
        ctrl = np.zeros((t.size, m.nu))
        ctrl[:, self.act_ids] = np.where(self.onsets[None, :] < 0, 1.0, frac)
        return ctrl

    def n_steps(self) -> int:
        """Steps of the longest run: ``jumper.t_max + jumper.flight`` on the model's step."""
        return int(round((self.jumper.t_max + self.jumper.flight) / self.model.opt.timestep))

    def vertical_grf(self, d: mujoco.MjData | None = None) -> float:
        """F_Y (N) of the state in ``d`` (default this run's data): ball contact plus heel pad, from qpos and qvel."""
        d = self.data if d is None else d
        return float(passive.grf_y(engine.layout(self.model), d.qpos, d.qvel, self.model.numeric_data))

    def takeoff_sample(self, t: float) -> tuple:
        """(F_Y, (t, COM, COM velocity, ball)) of the current forward state: what take-off is found from."""
        d = self.data
        return self.vertical_grf(), (t, d.subtree_com[self.root, [0, 2]].copy(),
                                     d.subtree_linvel[self.root, [0, 2]].copy(), d.qpos[self.ball_q].copy())

    def takeoff(self) -> tuple | None:
        """The take-off state by the lean path (the optimiser's): :meth:`scan` for the first sample that takes off,
        then one forward pass on each of the two samples before it; nothing is recorded.  The values are those of
        :meth:`run` bit for bit (tested).  Call after :meth:`reset`.

        Returns:
            (contact time (s), COM (m), COM velocity (m/s), ball position (m)), or None without take-off within
            ``jumper.t_max``.
        """
        ctrl = self.control_table()
        with self.callbacks():
            found = self.scan(ctrl)
            if found is None:
                return None
            k, states, spec, _ = found
            if k < 2:  # too little history for the extrapolation (a coarse step): the recorded run decides
                self.reset()
                res = self.run()
                if res.contact_time is None:
                    return None
                return res.contact_time, res.takeoff_com, res.takeoff_velocity, res.takeoff_ball
            return self.crossing_from_states(states, k, ctrl, spec)

    def scan(self, ctrl: np.ndarray, window: float | None = None) -> tuple | None:
        """The first sample k that takes off (:func:`~leglab.physics.takeoff.took_off`) from the current state,
        every sample tested: a ground release shorter than a chunk of steps, with contact again after it, is the
        take-off, as in :meth:`run`.  Native callbacks: ``mujoco.rollout`` in windows (the first
        :data:`SCAN_WINDOW` s, then 1.5 x longer, each from the last state and its warm start), F_Y and the
        divergence check on the kept states; a window that diverged is stepped again one step at a time, which
        names the variable and time.  Python callbacks: one step at a time.  Callers hold :meth:`callbacks`.

        Args:
            ctrl: the control table (:meth:`control_table`).
            window: the first window (s); None for :data:`SCAN_WINDOW`.

        Returns:
            (k, the states of samples k - 2 and k - 1, their ``mjtState`` spec, (k0, state, warm start) of the
            window's first sample, from which ``mj_step`` repeats the window's steps bit for bit), or None without
            take-off within ``jumper.t_max``.

        Raises:
            SimulationDiverged: naming the time and the variable.
        """
        window = SCAN_WINDOW if window is None else number("window (s)", window, 0.0, 2.0, lo_open=True)
        if self.backend != "native":
            return self._scan_stepwise(ctrl)
        import mujoco.rollout as rollout
        m, d = self.model, self.data
        dt, n_max, nq, nv = m.opt.timestep, self.n_steps(), m.nq, m.nv
        kept = np.empty((1, mujoco.mj_stateSize(m, SCAN_STATE)))
        mujoco.mj_getState(m, d, kept[0], SCAN_STATE)
        warm = d.qacc_warmstart.copy()
        k0, nstep = 0, max(3, int(round(window / dt)))
        while k0 < n_max:
            n = min(nstep, n_max - k0)
            states = rollout.rollout(m, d, kept[-1], np.ascontiguousarray(ctrl[k0:k0 + n]), nstep=n,
                                     initial_warmstart=warm)[0][0]
            if not self._window_ok(states):
                self.reset()
                return self._scan_stepwise(ctrl)
            start = (k0, kept[-1].copy(), warm)
            warm = d.qacc_warmstart.copy()
            fy = passive.grf_y_series(engine.layout(m), np.ascontiguousarray(states[:, 1:1 + nq]),
                                      np.ascontiguousarray(states[:, 1 + nq:1 + nq + nv]), m.numeric_data)
            i = first_takeoff((k0 + 1 + np.arange(n)) * dt, fy, MIN_CONTACT)
            both = np.vstack([kept, states])   # row r holds sample k0 - len(kept) + 1 + r
            if i >= 0:
                row = kept.shape[0] + i      # the take-off sample's row
                return k0 + 1 + i, both[row - 2:row], SCAN_STATE, start
            kept = both[-2:]
            k0 += n
            nstep = int(nstep * 1.5)
        return None

    def _window_ok(self, states: np.ndarray) -> bool:
        """Whether rolled-out states (``SCAN_STATE`` rows) are finite, keep every CE length inside (0, k) l_opt, and
        MuJoCo reported no bad acceleration (it would have reset the data)."""
        m = self.model
        if not np.all(np.isfinite(states)) or self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number:
            return False
        s = engine.structure(m)
        col = 1 + m.nq + m.nv + s.actadr[s.mtc_ids] + 1
        user = m.actuator_user[s.mtc_ids]
        l_rel = states[:, col] / user[:, mus.P_LOPT]
        return bool(np.all((l_rel > 0.0) & (l_rel < user[:, mus.P_HATZE_K])))

    def _scan_stepwise(self, ctrl: np.ndarray) -> tuple | None:
        """:meth:`scan` one step at a time (``mj_step`` and the divergence check after each step)."""
        m, d = self.model, self.data
        dt, n_max = m.opt.timestep, self.n_steps()
        hist = np.empty((2, mujoco.mj_stateSize(m, engine.STATE_SPEC)))
        for k in range(n_max + 1):
            if k > 0 and took_off(k * dt, self.vertical_grf(), MIN_CONTACT):
                return k, hist, engine.STATE_SPEC, None
            if k == n_max:
                return None
            hist[0] = hist[1]
            mujoco.mj_getState(m, d, hist[1], engine.STATE_SPEC)
            d.ctrl[:] = ctrl[k]
            mujoco.mj_step(m, d)
            engine.check_state(m, d)
        return None

    def distance_of(self, takeoff: tuple | None) -> float | None:
        """The jump distance (m, ch. IV Eq. A10 from the ball) of take-off values (t, COM, COM velocity, ball); None
        without take-off or without a forward jump.  The one distance of the recorded run, the lean path, the batch
        and the task."""
        if takeoff is None:
            return None
        _, com, vel, ball = takeoff
        return forward_distance(com[0] - ball[0], com[1], vel[0], vel[1], -self.model.opt.gravity[2])

    def distance(self) -> float | None:
        """The jump distance by the lean :meth:`takeoff` path.  Call after :meth:`reset`.

        Returns:
            The distance (m, ch. IV Eq. A10) from the ball at take-off; None without take-off or without a forward jump.
        """
        return self.distance_of(self.takeoff())

    def run(self, fast: bool = False) -> LongJumpResult:
        """Simulate from touch-down and record (call :meth:`reset` first to start again).

        Args:
            fast: step in C until just before take-off and record only from there (the same take-off values and
                distance, bit for bit; traces then cover the last steps only).

        Returns:
            The recorded take-off (plus ``jumper.flight`` s of flight).
        """
        m, d, s = self.model, self.data, self.jumper
        dt = m.opt.timestep
        n_max = self.n_steps()
        ctrl = self.control_table()
        lay, numeric = engine.layout(m), m.numeric_data
        n_buf = n_max + 1
        qpos, qvel, act = np.empty((n_buf, m.nq)), np.empty((n_buf, m.nv)), np.empty((n_buf, m.na))
        com, com_vel = np.empty((n_buf, 2)), np.empty((n_buf, 2))
        lengths, qfrc_heel = np.empty((n_buf, m.nu)), np.empty(n_buf)
        # raw generalised accelerations and forces per sample (row copies: cheap); summed and selected afterwards
        qacc, f_act, f_pas, f_con = (np.empty((n_buf, m.nv)) for _ in range(4))
        foot_dof = self.dof[0]  # the foot-angle hinge: the heel fixation's constraint force acts there
        root = self.root
        k_t_stop = None
        k_start = 0
        with self.callbacks():
            if fast and s.flight == 0.0:
                # the take-off sample first (every sample tested, short windows), then C steps from the start of
                # its window to just before it
                found = self.scan(ctrl, window=FAST_WINDOW)
                k_take, k0 = n_max + 1, 0
                self.reset()
                if found is not None:
                    k_take = found[0]
                    if found[3] is not None and found[3][0] <= k_take - 2:  # else: from touch-down
                        k0, state, warm = found[3]
                        mujoco.mj_setState(m, d, state, SCAN_STATE)
                        d.qacc_warmstart[:] = warm
                k_min = int(MIN_CONTACT / dt) + 1
                k_start = engine.fast_forward(m, d, k0, n_max, ctrl, lambda k_, d_: k_ >= k_take - 1)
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
                qacc[i], f_act[i], f_pas[i], f_con[i] = d.qacc, d.qfrc_actuator, d.qfrc_passive, d.qfrc_constraint
                if k_t_stop is None and took_off(t, passive.grf_y(lay, d.qpos, d.qvel, numeric), MIN_CONTACT):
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
        torque = -np.einsum("km,kmj->kj", mtc[:, engine.MTC_FSE, :], geo.moment_arms(self.coeffs, theta[:, None, :]))
        stim = np.where(self.onsets[None, :] < 0, 1.0, (t[:, None] >= self.onsets[None, :]).astype(float))
        rec = Recorder.from_arrays(
            t=t, grf=force, com=com[:n], com_velocity=com_vel[:n], ball=qpos[:, self.ball_q],
            ball_velocity=qvel[:, self.ball_dof], joint_angles=theta, joint_velocities=qvel[:, self.dof],
            joint_torques=torque, ball_torque=m01 + qfrc_heel[:n], heel_pad_moment=m01, stim=stim, mtc=mtc, qpos=qpos,
            coordinate_values=np.column_stack([qpos[:, self.ball_q], theta]),
            coordinate_speeds=np.column_stack([qvel[:, self.ball_dof], qvel[:, self.dof]]),
            coordinate_accelerations=qacc[:n, self.coord_dofs],
            generalized_forces=(f_act[:n] + f_pas[:n] + f_con[:n])[:, self.coord_dofs])
        takeoff = None
        if k_t_stop is not None:
            rec.n = k_t_stop[0] - k_start + 1  # the recorder's crossing is taken at the first sample with F_Y <= 0
            takeoff = rec.zero_crossing("grf", 1, "t", "com", "com_velocity", "ball")
            rec.n = n
        return self._result(rec, takeoff)

    def _result(self, rec: Recorder, takeoff) -> LongJumpResult:
        scalars = dict(contact_time=None, takeoff_velocity=None, takeoff_com=None, takeoff_ball=None, distance=None,
                       takeoff_angle_deg=None, takeoff_speed=None, timestep=self.model.opt.timestep,
                       preactivation={m: float(-o) if o < 0 else 0.0 for m, o in zip(MUSCLES, self.onsets)},
                       q_touchdown=self.q_td, body_weight=self.body_weight)
        if takeoff is not None:
            t_to, com, vel, ball = takeoff
            scalars.update(contact_time=float(t_to), takeoff_velocity=vel, takeoff_com=com, takeoff_ball=ball,
                           distance=self.distance_of(takeoff),
                           takeoff_angle_deg=math.degrees(math.atan2(vel[1], vel[0])),
                           takeoff_speed=float(np.hypot(*vel)))
        return mtc_result(LongJumpResult, MODEL, rec, self.inputs(), JOINTS,
                          joint_torques=rec["joint_torques"].copy(), ball=rec["ball"].copy(),
                          ball_velocity=rec["ball_velocity"].copy(), ball_torque=rec["ball_torque"].copy(),
                          heel_pad_moment=rec["heel_pad_moment"].copy(),
                          joint_velocities=rec["joint_velocities"].copy(), coordinates=COORDINATES,
                          coordinate_values=rec["coordinate_values"].copy(),
                          coordinate_speeds=rec["coordinate_speeds"].copy(),
                          coordinate_accelerations=rec["coordinate_accelerations"].copy(),
                          generalized_forces=rec["generalized_forces"].copy(), **scalars)


def simulate(onsets: Mapping[str, float] | None = None, jumper: LongJumper | None = None, *,
             backend: str | None = None, **fields: object) -> LongJumpResult:
    """Simulate one long jumper's take-off from touch-down to take-off (plus ``jumper.flight`` s for videos).

    Args:
        onsets: muscle -> switch time (s), negative = preactivation level N_PREACT; None for leglab's stored
            optimum of the jumper's model (rigid or wobbling).
        jumper: the :class:`~leglab.physics.longjumper.LongJumper`; None for the default one.
        backend: the callbacks (``"native"``/``"python"``); None for ``LEGLAB_BACKEND``, else native.
        **fields: fields of :class:`~leglab.physics.longjumper.LongJumper` to change (``wobbling``, ``heel``,
            ``timestep``, ``flight`` ...) and of its :class:`~leglab.physics.params.TouchDown` (``v0x``,
            ``alpha0_deg``, ``knee_deg`` ...).

    Returns:
        A :class:`~leglab.results.LongJumpResult` (distance, contact time, take-off state, GRF and muscle traces).

    Example:
        >>> r = simulate()                  # doctest: +SKIP
        >>> round(r.distance, 3)            # doctest: +SKIP
        6.195
    """
    jumper = (LongJumper() if jumper is None else jumper).with_(**fields)
    onsets = stored_optimum(jumper.wobbling) if onsets is None else check_longjump_onsets(onsets)
    return LongJumpRun(jumper, onsets, backend=backend).run()


def preactivation_limits(jumper: LongJumper) -> dict:
    """The largest feasible preactivation of each muscle at ``jumper``'s touch-down state (the active state must stay
    below 1 at the touch-down fibre length; each muscle's state is its own, :func:`leglab.physics.fibres.fibre_state`).

    Args:
        jumper: the model, touch-down state and contact laws.

    Returns:
        muscle -> largest feasible N_PREACT in [0, 1] (bisection to 1e-12).
    """
    if not isinstance(jumper, LongJumper):
        raise ArgumentError(f"preactivation_limits: jumper = {jumper!r} is not a LongJumper")
    td = LongJumpRun(jumper).touchdown_state()
    steady = jumper.touchdown.fibres == "steady"
    out = {}
    for i, name in enumerate(MUSCLES):
        def feasible(n):
            return fibres.fibre_state(td["P"][i], td["l_mtc"][i], td["v_mtc"][i], -n, steady)[0] == fibres.OK
        lo, hi = 0.0, 1.0
        if feasible(hi):
            out[name] = 1.0
            continue
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if feasible(mid) else (lo, mid)
        out[name] = lo
    return out
