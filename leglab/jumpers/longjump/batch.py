"""Many long jumps at once in MuJoCo: the MuJoCo engine of the batch interface (:class:`~leglab.results.BatchEngine`).

Threaded ``mujoco.rollout`` (native callbacks, no GIL) from each onset set's touch-down state, first for
:data:`BATCH_WINDOW` s; jumps still in contact are rolled out again from touch-down over windows 1.5x longer, up to
t_max (continuing from the saved state would lose MuJoCo's constraint warm start and change the last bits).  Take-off
is located in the states exactly as in the recorded run, so every outcome is that of
:meth:`~leglab.jumpers.longjump.LongJumpRun.run` bit for bit; one onset set (or the Python callbacks) takes the lean
path of :meth:`~leglab.jumpers.longjump.LongJumpRun.takeoff`, the same bits again (both tested).
"""
from __future__ import annotations

import os
import threading

import mujoco
import numpy as np

from leglab.jumpers.longjump.model import MUSCLES
from leglab.jumpers.longjump.run import LongJumpRun
from leglab.physics.longjumper import LongJumper, check_onset_rows
from leglab.physics.takeoff import MIN_CONTACT, first_takeoff
from leglab.results import DIVERGED, INFEASIBLE, NO_TAKEOFF, TOOK_OFF, LongJumpResult, Outcome
from leglab.sim import passive
from leglab.sim.engine import hill_callbacks, layout, resolve_backend
from leglab.util.errors import InfeasibleTouchdown, SimulationDiverged
from leglab.util.validate import ArgumentError, number

#: first rollout window (s): a little above the stored optimum's 90 ms contact
BATCH_WINDOW = 0.11
#: the most threads a batch may use
MAX_THREADS = 256
#: the state ``mujoco.rollout`` takes and returns
ROLLOUT_STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS


def outcome_of(run: LongJumpRun, takeoff: tuple | None) -> Outcome:
    """The outcome of a run's take-off values (t, COM, COM velocity, ball), None meaning no take-off in t_max."""
    if takeoff is None:
        return Outcome(NO_TAKEOFF)
    return Outcome(TOOK_OFF, run.distance_of(takeoff), float(takeoff[0]))


class MujocoBatch:
    """The MJCF long jumper as a batch engine: :meth:`outcomes` of many onset sets.

    Picklable (each process builds its own model on first use); each thread of the caller steps its own run.
    """

    def __init__(self, jumper: LongJumper | None = None, window: float | None = None):
        """The batch engine of one long jumper.

        Args:
            jumper: the long jumper; None for the default one.
            window: first rollout window (s); None for :data:`BATCH_WINDOW`.
        """
        self.jumper = LongJumper() if jumper is None else jumper
        if not isinstance(self.jumper, LongJumper):
            raise ArgumentError(f"MujocoBatch: jumper = {jumper!r} is not a LongJumper")
        self.window = BATCH_WINDOW if window is None else number("window (s)", window, 0.0, 2.0, lo_open=True)
        self._local = threading.local()

    def __getstate__(self):
        return {"jumper": self.jumper, "window": self.window}

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._local = threading.local()

    def run(self) -> LongJumpRun:
        """This thread's run of the jumper (built once per thread, no onsets until one is evaluated)."""
        run = getattr(self._local, "run", None)
        if run is None:
            run = self._local.run = LongJumpRun(self.jumper)
        return run

    def outcome(self, onsets: dict) -> Outcome:
        """One checked onset set by the lean path (:meth:`LongJumpRun.takeoff`)."""
        run = self.run()
        run.set_onsets(onsets, checked=True)
        try:
            run.reset()
        except InfeasibleTouchdown:
            return Outcome(INFEASIBLE)
        try:
            return outcome_of(run, run.takeoff())
        except SimulationDiverged:
            return Outcome(DIVERGED)

    def record(self, onsets: dict) -> LongJumpResult:
        """One jump with every sample recorded (:meth:`LongJumpRun.run`).

        Args:
            onsets: muscle -> onset (s; negative = N_PREACT), checked.

        Returns:
            The recorded jump.  Raises InfeasibleTouchdown or SimulationDiverged as the run does.
        """
        return LongJumpRun(self.jumper, onsets).run()

    def outcomes(self, onset_rows: np.ndarray, nthread: int | None = None) -> list:
        """The outcome of each onset row.

        Args:
            onset_rows: (n, 6) onsets (s; order SOL, GAS, VAS, RF, GLM, HAM; negative = N_PREACT), checked.
            nthread: threads of the rollout, 1 to :data:`MAX_THREADS`; None for all cores.

        Returns:
            One :class:`~leglab.results.Outcome` per row.
        """
        rows = check_onset_rows(onset_rows)
        nthread = number("nthread", nthread or os.cpu_count() or 1, 1, MAX_THREADS, integer=True)
        sets = [dict(zip(MUSCLES, r.tolist())) for r in rows]
        if len(sets) == 1 or resolve_backend("native") != "native":
            return [self.outcome(o) for o in sets]
        return _rollout(self, sets, nthread)


def _recorded(jumper: LongJumper, onsets: dict) -> Outcome:
    """The recorded run's outcome of one onset set (the rollout's fallback)."""
    try:
        r = LongJumpRun(jumper, onsets).run()
    except SimulationDiverged:
        return Outcome(DIVERGED)
    if r.contact_time is None:
        return Outcome(NO_TAKEOFF)
    return Outcome(TOOK_OFF, r.distance, r.contact_time)


def _rollout(batch: MujocoBatch, sets: list, nthread: int) -> list:
    runs = batch.run()
    m = runs.model
    n_max = runs.n_steps()
    valid, trajs, controls = _touchdown_states(runs, sets)
    out = [None] * len(trajs)
    datas = [mujoco.MjData(m) for _ in range(max(1, nthread))]
    pending, alone = list(range(len(trajs))), []
    first = max(3, int(round(batch.window / m.opt.timestep)))
    windows = sorted({min(n_max, int(first * 1.5 ** i)) for i in range(12)})  # growing, up to t_max
    for nstep in windows:
        if not pending:
            break
        pending = _rollout_window(runs, datas, pending, trajs, controls, nstep, n_max, out, alone)
    feasible = [o for o, v in zip(sets, valid) if v]
    for b in alone:  # outside the callbacks: a recorded run compiles its own model
        out[b] = _recorded(batch.jumper, feasible[b])
    it = iter(out)
    return [next(it) if v else Outcome(INFEASIBLE) for v in valid]


def _touchdown_states(runs: LongJumpRun, sets: list):
    """(valid flags, touch-down state rows, control tables) of the feasible sets (``FULLPHYSICS`` states)."""
    m = runs.model
    trajs, controls, valid = [], [], []
    for onsets in sets:
        runs.set_onsets(onsets, checked=True)
        try:
            runs.reset()
        except InfeasibleTouchdown:
            valid.append(False)
            continue
        valid.append(True)
        s0 = np.empty(mujoco.mj_stateSize(m, ROLLOUT_STATE))
        mujoco.mj_getState(m, runs.data, s0, ROLLOUT_STATE)
        trajs.append(s0[None, :])
        controls.append(runs.control_table())
    return valid, trajs, controls


def _rollout_window(runs, datas, pending, trajs, controls, nstep, n_max, out, alone) -> list:
    """Roll the pending sets out for ``nstep`` steps from touch-down; fill ``out`` where take-off was found, append
    to ``alone`` those the recorded run must decide; return those still in contact."""
    import mujoco.rollout as rollout
    m = runs.model
    dt = m.opt.timestep
    lay, nq, nv = layout(m), m.nq, m.nv
    state0 = np.array([trajs[b][0] for b in pending])
    ctrl = np.array([controls[b][:nstep] for b in pending])
    with hill_callbacks("native"):
        states, _ = rollout.rollout(m, datas, state0, ctrl, nstep=nstep)
    still = []
    with hill_callbacks("native"):
        for row, b in enumerate(pending):
            # sample k of the recorded run is the state at time k dt: sample 0 = the touch-down state
            traj = np.vstack([trajs[b], states[row]])
            finite = bool(np.all(np.isfinite(traj)))
            qpos, qvel = traj[:, 1:1 + nq], traj[:, 1 + nq:1 + nq + nv]
            fy = passive.grf_y_series(lay, np.ascontiguousarray(qpos), np.ascontiguousarray(qvel), m.numeric_data)
            k = first_takeoff(np.arange(traj.shape[0]) * dt, fy, MIN_CONTACT) if finite else -1
            if k < 0:   # still in contact, or no take-off within t_max / diverged: the recorded run says which
                (still if finite and nstep < n_max else alone).append(b)
            elif k < 3:
                alone.append(b)
            else:
                out[b] = outcome_of(runs, runs.crossing_from_states(traj[k - 2:k], k, controls[b], ROLLOUT_STATE))
    return still
