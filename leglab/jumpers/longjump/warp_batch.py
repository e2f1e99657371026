"""Many long jumps at once on MuJoCo Warp: one world per onset set, all worlds stepped in one call (float32).

The same MJCF model as :class:`~leglab.jumpers.longjump.batch.MujocoBatch`, the same touch-down states (computed on the
CPU in float64 by :meth:`LongJumpRun.reset`) and control tables; MuJoCo Warp steps the worlds together with leglab's
callbacks as Warp kernels (:mod:`leglab.sim.warp_callbacks`).  After every step a kernel applies the take-off rule of
:mod:`leglab.physics.takeoff` to each world and keeps its last two states; the crossing is then evaluated on the CPU
from those two states exactly as the CPU batch does (:meth:`LongJumpRun.crossing_from_states`), so only the
trajectory differs: float32 on Warp against float64 in MuJoCo.  Needs the ``warp`` extra (``mujoco-warp``,
``warp-lang``); runs on Warp's CPU device without a GPU (for correctness, not speed) and on CUDA where one is present.
"""
from __future__ import annotations

import dataclasses
import threading

import mujoco
import numpy as np

from leglab.jumpers.longjump.batch import ROLLOUT_STATE, _recorded, _touchdown_states, outcome_of
from leglab.jumpers.longjump.model import MUSCLES
from leglab.jumpers.longjump.run import LongJumpRun
from leglab.physics.longjumper import LongJumper, check_onset_rows
from leglab.physics.takeoff import MIN_CONTACT
from leglab.results import DIVERGED, INFEASIBLE, NO_TAKEOFF, Outcome
from leglab.sim.engine import hill_callbacks
from leglab.util.validate import ArgumentError

#: the command that installs what this engine needs
INSTALL = 'pip install "leglab[warp]"  (mujoco-warp and warp-lang)'
#: world status codes of the take-off kernel (leglab.sim.warp_callbacks.RUNNING ...; tests/test_warp.py checks them)
RUNNING, TOOK_OFF_CODE, NO_TAKEOFF_CODE, DIVERGED_CODE = 0, 1, 2, 3
#: steps between the host's checks whether every world has finished
CHECK_EVERY = 16
#: replay one captured step (False: launch every kernel from Python, the reference the capture is tested against)
CAPTURE = True


def _advance(one_step, n_max: int, status) -> None:
    """``one_step`` up to ``n_max`` times, until no world runs: the first call plain (Warp compiles and loads its
    modules), the rest replayed from one captured graph (Warp's CPU device too: a replay costs microseconds, a plain
    step hundreds of kernel launches from Python).  Bit-identical to plain calls (tested)."""
    import warp as wp
    if n_max < 1:
        return
    one_step()
    graph = capture(one_step) if n_max > 1 and CAPTURE else None
    for j in range(2, n_max + 1):
        if graph is None:
            one_step()
        else:
            wp.capture_launch(graph)
        if j % CHECK_EVERY == 0 and not np.any(status.numpy() == RUNNING):
            return


def capture(fn):
    """``fn``'s kernels captured as one Warp graph (recorded, not run), or None where this device cannot capture them
    (a CUDA device without a memory pool for MuJoCo Warp's per-step arrays): the caller then launches ``fn`` itself,
    with the same results, and a RuntimeWarning says so once."""
    import warnings

    import warp as wp
    try:
        with wp.ScopedCapture() as cap:
            fn()
    except RuntimeError as exc:
        warnings.warn(f"leglab: Warp cannot capture the step on this device ({exc}); launching every kernel "
                      "instead (the same results, slower)", RuntimeWarning, stacklevel=3)
        return None
    return cap.graph


def available() -> bool:
    """True if MuJoCo Warp and Warp import here."""
    try:
        import mujoco_warp  # noqa: F401
        import warp  # noqa: F401
    except ImportError:
        return False
    return True


def _require():
    if not available():
        raise ImportError(f"the warp engine needs MuJoCo Warp: {INSTALL}")


def _device(device: str) -> str:
    """``device`` if Warp has it here, else an ArgumentError naming the devices it has."""
    import warp as wp
    try:
        wp.get_device(device)
    except (ValueError, RuntimeError, TypeError):
        raise ArgumentError(f"device = {device!r} is not a Warp device here; expected one of "
                            f"{[d.alias for d in wp.get_devices()]}") from None
    return device


@dataclasses.dataclass(frozen=True)
class WarpRollout:
    """What a Warp batch measured, one row per feasible onset set (``valid`` marks them among the rows asked for).

    ``status`` one of leglab.results' statuses; ``step`` the take-off sample (-1 without one); ``grf`` (n, steps, 2)
    (F_X, F_Y) per sample from touch-down, NaN after a world finished (only with ``grf=True``); ``outcomes`` one
    :class:`~leglab.results.Outcome` per row asked for.
    """

    valid: np.ndarray
    status: list
    step: np.ndarray
    outcomes: list
    grf: np.ndarray | None
    timestep: float
    steps: int


class WarpBatch:
    """The MJCF long jumper on MuJoCo Warp as a batch engine (:class:`~leglab.results.BatchEngine`).

    Args:
        jumper: the long jumper; None for the default one.
        device: Warp device (``"cpu"``, ``"cuda:0"``); None for Warp's default (a GPU where there is one).
    """

    def __init__(self, jumper: LongJumper | None = None, device: str | None = None):
        _require()
        self.jumper = LongJumper() if jumper is None else jumper
        if not isinstance(self.jumper, LongJumper):
            raise ArgumentError(f"WarpBatch: jumper = {jumper!r} is not a LongJumper")
        self.device = None if device is None else _device(device)
        self._lock = threading.Lock()
        self._run = None
        self._model = None

    def __getstate__(self):
        return {"jumper": self.jumper, "device": self.device}

    def __setstate__(self, state):
        self.__init__(state["jumper"], state["device"])

    def run(self) -> LongJumpRun:
        """The CPU run that gives touch-down states, control tables and the take-off crossing."""
        if self._run is None:
            self._run = LongJumpRun(self.jumper)
        return self._run

    def _warp_model(self):
        """(MuJoCo Warp model on this batch's device, its leglab callbacks), made once."""
        import mujoco_warp as mjw
        import warp as wp

        from leglab.sim import warp_callbacks
        if self._model is None:
            m = self.run().model
            with wp.ScopedDevice(self.device):
                mw = mjw.put_model(m)
                self._model = mw, warp_callbacks.install(m, mw)
        return self._model

    def outcomes(self, onset_rows: np.ndarray, nthread: int | None = None) -> list:
        """One :class:`~leglab.results.Outcome` per row of ``onset_rows`` ((n, 6) s, order of MUSCLES); ``nthread``
        is accepted for the interface and unused (Warp decides its own parallelism)."""
        return self.rollout(onset_rows).outcomes

    def record(self, onsets: dict):
        """One jump recorded in CPU MuJoCo (float64; :meth:`LongJumpRun.run`): the reference the search re-checks."""
        return LongJumpRun(self.jumper, onsets).run()

    def rollout(self, onset_rows: np.ndarray, grf: bool = False) -> WarpRollout:
        """Step one world per onset row from touch-down until every world has taken off, diverged or reached t_max.

        Args:
            onset_rows: (n, 6) onsets (s; negative = N_PREACT), checked.
            grf: also record (F_X, F_Y) of every world at every sample.

        Returns:
            A :class:`WarpRollout`.
        """
        import warp as wp
        rows = check_onset_rows(onset_rows)
        with self._lock, wp.ScopedDevice(self.device):
            return self._rollout(rows, grf)

    def _rollout(self, rows: np.ndarray, record_grf: bool) -> WarpRollout:
        import mujoco_warp as mjw
        import warp as wp

        from leglab.sim import warp_callbacks as wcb
        runs = self.run()
        m = runs.model
        sets = [dict(zip(MUSCLES, r.tolist())) for r in rows]
        valid, states, controls = _touchdown_states(runs, sets)
        n = len(states)
        n_max = runs.n_steps()
        dt = m.opt.timestep
        mw, cb = self._warp_model()
        status = np.full(n, NO_TAKEOFF_CODE, dtype=np.int32)
        step = np.full(n, -1, dtype=np.int32)
        hist = np.zeros((n, 2, m.nq + m.nv + m.na), dtype=np.float32)
        fgrf = np.full((n, n_max + 1, 2), np.nan, dtype=np.float32) if record_grf else None
        if n:
            state0 = np.vstack(states)
            dw = mjw.put_data(m, runs.data, nworld=n, njmax=2 * m.njnt)
            nq, nv, na = m.nq, m.nv, m.na
            dw.qpos.assign(state0[:, 1:1 + nq].astype(np.float32))
            dw.qvel.assign(state0[:, 1 + nq:1 + nq + nv].astype(np.float32))
            dw.act.assign(state0[:, 1 + nq + nv:1 + nq + nv + na].astype(np.float32))
            dw.time.assign(np.zeros(n, dtype=np.float32))
            ctrl = wp.array(np.stack(controls).astype(np.float32), dtype=float, ndim=3)
            w_status = wp.zeros(n, dtype=wp.int32)
            w_step = wp.full(n, -1, dtype=wp.int32)
            w_hist = wp.zeros((n, 2, nq + nv + na), dtype=float)
            w_grf = wp.array(fgrf, dtype=float, ndim=3) if record_grf else wp.zeros((1, 1, 2), dtype=float)
            sample = wp.zeros(n, dtype=int)
            k_min = next(k for k in range(n_max + 2) if k * dt > MIN_CONTACT)   # in float64, as the CPU runs

            def track():
                wp.launch(wcb.track_kernel, dim=n,
                          inputs=[cb.numeric, cb.user, dw.qpos, dw.qvel, dw.act, dw.qfrc_constraint, sample, k_min,
                                  n_max, int(record_grf), wp.vec2i(-1, -1), -1],
                          outputs=[w_status, w_step, w_hist, w_grf, dw.eq_active])

            def one_step():
                wp.launch(wcb.control_kernel, dim=(n, m.nu), inputs=[ctrl, sample], outputs=[dw.ctrl])
                mjw.step(mw, dw)
                wp.launch(wcb.next_sample_kernel, dim=n, inputs=[sample])
                track()
            track()
            _advance(one_step, n_max, w_status)
            status, step, hist = w_status.numpy(), w_step.numpy(), w_hist.numpy()
            if record_grf:
                fgrf = w_grf.numpy()
        outs = self._outcomes(runs, status, step, hist, controls, [s for s, v in zip(sets, valid) if v])
        it = iter(outs)
        outcomes = [next(it) if v else Outcome(INFEASIBLE) for v in valid]
        return WarpRollout(valid=np.array(valid), status=[o.status for o in outs], step=step, outcomes=outcomes,
                           grf=fgrf, timestep=dt, steps=n_max)

    def _outcomes(self, runs: LongJumpRun, status, step, hist, controls, feasible) -> list:
        out = []
        with hill_callbacks("native"):
            for b in range(len(status)):
                if status[b] == DIVERGED_CODE:
                    out.append(Outcome(DIVERGED))
                elif status[b] != TOOK_OFF_CODE:
                    out.append(Outcome(NO_TAKEOFF))
                elif step[b] < 3:
                    out.append(None)   # too little history: the recorded CPU run decides, below
                else:
                    pair = state_pair(runs.model, runs.data, hist[b], int(step[b]))
                    out.append(outcome_of(runs, runs.crossing_from_states(pair, int(step[b]), controls[b],
                                                                          ROLLOUT_STATE)))
        return [_recorded(self.jumper, feasible[b]) if o is None else o for b, o in enumerate(out)]


def state_pair(m: mujoco.MjModel, start: mujoco.MjData, kept: np.ndarray, k: int) -> np.ndarray:
    """(2, n) ``ROLLOUT_STATE`` vectors of samples k - 2 and k - 1 from a world's two kept (qpos, qvel, act) rows, the
    rest of the state (equality activations) as in ``start`` (the run's start state): the input of
    :meth:`~leglab.jumpers.base.JumpRun.crossing_from_states`."""
    nq, nv = m.nq, m.nv
    d = mujoco.MjData(m)
    d.eq_active[:] = start.eq_active
    out = np.empty((2, mujoco.mj_stateSize(m, ROLLOUT_STATE)))
    for r in range(2):
        d.time = (k - 2 + r) * m.opt.timestep
        d.qpos[:], d.qvel[:], d.act[:] = kept[r, :nq], kept[r, nq:nq + nv], kept[r, nq + nv:]
        mujoco.mj_getState(m, d, out[r], ROLLOUT_STATE)
    return out
