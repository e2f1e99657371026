"""The planar twin's Python interface: the long jumper's inputs as compiled arrays, one jump, many jumps.

The twin builds itself from :mod:`leglab.physics.params` and :mod:`leglab.physics.longjumper` (the MuJoCo-free
inputs) and its own equations (:mod:`~leglab.twins.planar.kinematics`, :mod:`~leglab.twins.planar.limits`,
:mod:`~leglab.twins.planar.integration`); it imports nothing of the MuJoCo model it checks (tested).
"""
from __future__ import annotations

import math
import os
import warnings
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from leglab import results
from leglab.physics import fibres, params
from leglab.physics import longjumper as lj
from leglab.physics import mtc_geometry as geo
from leglab.physics import muscle as mus
from leglab.results import Outcome
from leglab.twins.planar import integration as ig
from leglab.twins.planar import population
from leglab.twins.planar.integration import (
    CE_RANGE,
    DIVERGED,
    INFEASIBLE,
    NACT,
    NMUS,
    NO_TAKEOFF,
    TOOK_OFF,
    batch,
    contact_forces,
    derivative,
    distance,
    initial_states,
    jump,
    mtc_kinematics,
)
from leglab.twins.planar.kinematics import NB, mass_matrix_and_bias
from leglab.twins.planar.limits import MAX_ACTIVE_SET_ITERATIONS
from leglab.util.errors import SimulationDiverged
from leglab.util.validate import ArgumentError

#: fewer rows per thread than this run one jump after another (measured 2026-12-20: 2 lanes 0.8 x, 4 lanes 1.1 x
#: one jump at a time)
MIN_LANES = 4
#: the twin's jump status codes as :class:`~leglab.results.Outcome` statuses
STATUS = {TOOK_OFF: results.TOOK_OFF, NO_TAKEOFF: results.NO_TAKEOFF, DIVERGED: results.DIVERGED,
          INFEASIBLE: results.INFEASIBLE}


@dataclass
class PlanarResult:
    """One jump of the twin: the recorded samples (every step until take-off) and the take-off values.

    Fields: ``t`` (s), ``grf`` (n, 2) N (F_X, F_Y with the heel pad), ``com``, ``com_velocity`` (n, 2), ``ball``
    (n, 2) m, ``joint_angles`` (n, 4) rad (ball, ankle, knee, hip), ``states`` (n, nx) the full state
    (q, q', act); ``contact_time`` s, ``distance`` m (ch. IV Eq. A10), ``takeoff_*`` as in the MuJoCo result
    (None without take-off).
    """

    t: np.ndarray
    grf: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    ball: np.ndarray
    joint_angles: np.ndarray
    states: np.ndarray
    contact_time: float | None
    distance: float | None
    takeoff_com: np.ndarray | None
    takeoff_velocity: np.ndarray | None
    takeoff_ball: np.ndarray | None
    timestep: float


class PlanarTwin:
    """One :class:`~leglab.physics.longjumper.LongJumper` as compiled arrays, built without MuJoCo; an engine of the
    batch interface (:meth:`outcomes`, :class:`~leglab.results.BatchEngine`).

    The RK4 step is the jumper's ``timestep``.  Segment and soft-mass values come
    from :mod:`leglab.physics.params` and :func:`~leglab.physics.longjumper.wobbling_masses`, the muscles from
    ch. V Tab. 1 (:data:`~leglab.physics.params.THESIS_MUSCLE_TABLE`, :data:`~leglab.physics.params.MTC_GEOMETRY`,
    :func:`~leglab.physics.longjumper.muscle_constants`), the contact laws from
    :func:`~leglab.physics.longjumper.ball_contact_law` / :func:`~leglab.physics.longjumper.heel_law`, the touch-down
    posture and velocities from :func:`~leglab.physics.longjumper.touchdown_posture` /
    :func:`~leglab.physics.longjumper.touchdown_velocities`; joint ranges and the soft-constraint parameters are
    those written in ``models/longjump/longjump.xml`` (class "longjump"), copied here (a test compares them).
    """

    #: MuJoCo soft-limit parameters of models/longjump/longjump.xml (class "longjump")
    SOLREF = (0.0004, 1.0)
    SOLIMP = (0.999, 0.9999, 0.001, 0.5, 2.0)
    RANGES = ((0.0, math.pi), (-2.2, -0.1), (0.0, 2.7), (-3.0, 0.35))  # ball (pad mode), ankle, knee, hip

    def __init__(self, jumper: lj.LongJumper | None = None):
        """Compile the arrays of one long jumper.

        Args:
            jumper: the long jumper (model, touch-down state, contact laws, time step); None for the default.
        """
        jumper = lj.LongJumper() if jumper is None else jumper
        if not isinstance(jumper, lj.LongJumper):
            raise ArgumentError(f"PlanarTwin: jumper = {jumper!r} is not a LongJumper")
        self.jumper = jumper
        self.timestep = jumper.timestep
        seg = params.ONE_LEG_SEGMENTS
        segs = np.array([seg.length, seg.com, seg.mass, seg.inertia], float).T.copy()
        soft = []
        if jumper.wobbling:
            for name, w in lj.wobbling_masses(jumper.wobble_fraction).items():
                k = lj.BODIES.index(name)
                segs[k, 2] = seg.mass[k] - w["mass"]
                segs[k, 3] = seg.inertia[k] - w["inertia"]
                soft.append([k, w["com"], w["mass"], w["inertia"], w["c"], w["d"], w["nu"]])
        self.seg = segs
        self.soft = np.array(soft, float).reshape(-1, 7)
        self.nv = 2 + NB + 2 * self.soft.shape[0]
        self.nx = 2 * self.nv + NACT
        const = lj.muscle_constants(jumper.variant, jumper.se_compliance)
        coeffs = geo.coefficient_arrays(params.MTC_GEOMETRY, lj.MUSCLES)
        self.A1 = np.ascontiguousarray(coeffs[1])
        self.A2 = np.ascontiguousarray(coeffs[2])
        P = []
        for name in lj.MUSCLES:
            f_max, l_opt, l_se0 = params.THESIS_MUSCLE_TABLE[name]
            geom = params.MTC_GEOMETRY[name]
            P.append(mus.parameter_vector(f_max, l_opt, l_se0, const, sum(c[0] for c in geom.values())))
        self.P = np.array(P)
        law = jumper.ball_law.as_dict()
        self.ball = np.empty(ig.BALL_MU + 1)   # in the order of integration.BALL_*
        self.ball[[ig.BALL_DX, ig.BALL_DY, ig.BALL_EXP, ig.BALL_VUNIT, ig.BALL_XEXP, ig.BALL_XTAU, ig.BALL_MU]] = (
            law["d_x"], law["d_y"], law["exponent"], law["v_unit"], law["x_exponent"], law["x_tau"],
            law["mu"] if math.isfinite(law["mu"]) else -1.0)
        hl = jumper.heel.as_dict()
        pad = hl["mode"] == "pad"
        self.heel = np.empty(ig.HEEL_SOLE + 1)   # in the order of integration.HEEL_*
        self.heel[[ig.HEEL_ON, ig.HEEL_D, ig.HEEL_EXP, ig.HEEL_VUNIT, ig.HEEL_LEVER, ig.HEEL_SOLE]] = (
            float(pad), hl["d"], hl["exponent"], hl["v_unit"], hl["lever"], math.radians(params.SOLE_ANGLE_DEG))
        td = jumper.touchdown
        lim = np.array(self.RANGES, float)
        if not pad:  # the thesis's heel: a limit of the foot angle at its touch-down value
            lim[0, 1] = math.radians(td.foot_deg)
        self.lim = lim
        tau = max(self.SOLREF[0], 2.0 * self.timestep)  # MuJoCo's safe time constant (mjENBL_REFSAFE)
        self.limprm = np.array([tau, self.SOLREF[1], *self.SOLIMP])
        self.g = params.GRAVITY
        # MuJoCo's diagonal approximation of the limit rows: M^-1 at the reference pose q = 0
        M = np.empty((self.nv, self.nv))
        mass_matrix_and_bias(np.zeros(self.nv), np.zeros(self.nv), self.seg, self.soft, self.g, M, np.empty(self.nv))
        self.invw = np.diag(np.linalg.inv(M))[2:6].copy()
        theta = lj.touchdown_posture(td)
        vb, dtheta = lj.touchdown_velocities(td, theta)
        self.q0 = np.zeros(self.nv)
        self.v0 = np.zeros(self.nv)
        self.q0[2:6] = theta
        self.v0[:2] = vb
        self.v0[2:6] = dtheta
        self.steady = td.fibres == "steady"
        self.n_max = int(round((jumper.t_max + jumper.flight) / self.timestep))

    def _args(self):
        return (self.seg, self.soft, self.P, self.A1, self.A2, self.ball, self.heel, self.lim, self.limprm,
                self.invw, self.g)

    def initial_states(self, onset_rows: np.ndarray):
        """(x0s, status): touch-down states of each onset row; status -1, or the first infeasible MTC (NaN row)."""
        onset_rows = np.ascontiguousarray(onset_rows, float).reshape(-1, NMUS)
        x0s = np.empty((onset_rows.shape[0], self.nx))
        status = np.empty(onset_rows.shape[0], np.int64)
        initial_states(self.q0, self.v0, self.P, self.A1, self.A2, onset_rows, self.steady, x0s, status)
        return x0s, status

    def simulate(self, onsets: Mapping[str, float]) -> PlanarResult:
        """One jump with every sample recorded.

        Args:
            onsets: muscle -> onset (s; negative = N_PREACT).

        Returns:
            The recorded jump.

        Raises:
            InfeasibleTouchdown: no touch-down muscle state for these onsets.
            SimulationDiverged: with the time and the variable.
        """
        onsets = lj.check_longjump_onsets(onsets)
        row = np.array([onsets[m] for m in lj.MUSCLES])
        x0s, status = self.initial_states(row[None, :])
        if status[0] >= 0:  # the message of the one fibre-state implementation
            l_mtc, v_mtc = np.empty(NMUS), np.empty(NMUS)
            mtc_kinematics(self.q0, self.v0, self.P, self.A1, self.A2, l_mtc, v_mtc)
            fibres.touchdown_fibres(self.P, l_mtc, v_mtc, row, self.steady, lj.MUSCLES)
        trace = np.empty((self.n_max + 1, 8 + self.nx))
        info = np.zeros(ig.INFO_SIZE)
        st = jump(x0s[0], row, self.timestep, self.n_max, *self._args(), trace, info)
        n = int(info[ig.INFO_SAMPLES])
        if st == DIVERGED:
            raise SimulationDiverged(f"planar twin diverged at t = {info[ig.INFO_DIV_STEP] * self.timestep:.6f} s: "
                                     f"{self.state_name(int(info[ig.INFO_DIV_VAR]))}")
        unsettled = int(info[ig.INFO_UNSETTLED])
        if unsettled > 0:
            warnings.warn(f"planar twin: the joint-limit solve did not settle in {unsettled} stage(s) of this jump "
                          f"(active set still changing after {MAX_ACTIVE_SET_ITERATIONS} iterations; the last iterate "
                          f"was used)", RuntimeWarning, stacklevel=2)
        tr = trace[:n]
        took = st == TOOK_OFF
        return PlanarResult(
            t=np.arange(n) * self.timestep, grf=tr[:, 0:2].copy(), com=tr[:, 2:4].copy(),
            com_velocity=tr[:, 4:6].copy(), ball=tr[:, 6:8].copy(), joint_angles=tr[:, 8 + 2:8 + 6].copy(),
            states=tr[:, 8:].copy(), contact_time=float(info[ig.INFO_T]) if took else None,
            distance=float(distance(info, self.g)) if took else None,
            takeoff_com=info[ig.INFO_COM_X:ig.INFO_COM_Y + 1].copy() if took else None,
            takeoff_velocity=info[ig.INFO_VX:ig.INFO_VY + 1].copy() if took else None,
            takeoff_ball=info[ig.INFO_BALL_X:ig.INFO_BALL_Y + 1].copy() if took else None, timestep=self.timestep)

    def record(self, onsets: Mapping[str, float]) -> PlanarResult:
        """:meth:`simulate`: the batch interface's recorded jump."""
        return self.simulate(onsets)

    def heel_forces(self, states: np.ndarray) -> np.ndarray:
        """The heel pad's vertical force F_H (N) at each row of ``states`` (n, nx), by the kernel the jump uses."""
        nv = self.nv
        return np.array([contact_forces(x[:nv], x[nv:2 * nv], x[2 * nv:], self.ball, self.heel)[3]
                         for x in np.atleast_2d(states)])

    def derivative(self, x, stim) -> np.ndarray:
        """dx/dt at state x = (q, q', act) with per-MTC stimulation ``stim`` (6,)."""
        return derivative(np.ascontiguousarray(x, float), np.ascontiguousarray(stim, float), *self._args())

    def jacobian(self, x, stim, rel_step: float = 1e-7) -> np.ndarray:
        """d(dx/dt)/dx at x by central differences (step rel_step * max(|x_i|, 1e-3)): the linearised dynamics
        whose eigenvalues set the stable RK4 step (stiffness analysis, docs/accuracy.md)."""
        x = np.asarray(x, float)
        f0 = self.derivative(x, stim)
        J = np.empty((x.size, x.size))
        for i in range(x.size):
            h = rel_step * max(abs(x[i]), 1e-3)
            xp, xm = x.copy(), x.copy()
            xp[i] += h
            xm[i] -= h
            fp, fm = self.derivative(xp, stim), self.derivative(xm, stim)
            if np.all(np.isfinite(fm)):
                J[:, i] = (fp - fm) / (2.0 * h)
            else:  # at the edge of a law's domain (gamma = 0): one-sided
                J[:, i] = (fp - f0) / h
        return J

    def joint_names(self) -> list:
        """Names of the generalised coordinates, as the MJCF joints are named (MuJoCo orders the soft slides
        differently: map by name)."""
        joints = ["ball_x", "ball_z", "ball", "ankle", "knee", "hip"]
        for s in range(self.soft.shape[0]):
            seg = ("foot", "shank", "thigh", "hatl")[int(self.soft[s, 0])]
            joints += [f"{seg}_soft_x", f"{seg}_soft_z"]
        return joints

    def state_names(self) -> list:
        """Names of the state components (q, q', act)."""
        joints = self.joint_names()
        acts = [f"{kind} {m}" for m in lj.MUSCLES for kind in ("gamma", "l_CE")] + ["ball anchor"]
        return [f"q {j}" for j in joints] + [f"v {j}" for j in joints] + acts

    def state_name(self, idx: int) -> str:
        """Readable name of a state index (or of a CE-range code) reported by a diverged jump."""
        MUSCLES = lj.MUSCLES
        if idx <= CE_RANGE:
            i = CE_RANGE - idx
            return f"CE length of {MUSCLES[i]} out of range (valid 0 < l_CE < {self.P[i, mus.P_HATZE_K]} l_opt)"
        names = self.joint_names()
        nv = self.nv
        if idx < nv:
            return f"qpos of joint {names[idx]} is not finite"
        if idx < 2 * nv:
            return f"qvel of joint {names[idx - nv]} is not finite"
        a = idx - 2 * nv
        if a == 2 * NMUS:
            return "friction anchor of the ball is not finite"
        return f"{'gamma' if a % 2 == 0 else 'l_CE'} of {MUSCLES[a // 2]} is not finite"

    def _batch(self, x0s, rows, dist, status, t_c):
        """The compiled jumps of one thread: the population kernel (:mod:`~leglab.twins.planar.population`, up to
        :data:`~leglab.twins.planar.population.LANES` jumps stepped together), or one jump after another for fewer
        than :data:`MIN_LANES` rows, where lanes cost more than they save; both give the same bits (tested)."""
        if rows.shape[0] >= MIN_LANES:
            population.batch(x0s, rows, self.timestep, self.n_max, *self._args(), dist, status, t_c,
                             population.LANES)
        else:
            batch(x0s, rows, self.timestep, self.n_max, *self._args(), dist, status, t_c)

    def outcomes(self, onset_rows: np.ndarray, nthread: int | None = 1) -> list:
        """The outcome of each onset row, the compiled population loop on ``nthread`` threads in parallel (no GIL).

        Args:
            onset_rows: (n, 6) onsets (s; order SOL, GAS, VAS, RF, GLM, HAM; negative = N_PREACT), checked
                (:func:`leglab.physics.longjumper.check_onset_rows`).
            nthread: threads (None: all cores).

        Returns:
            One :class:`~leglab.results.Outcome` per row.
        """
        rows = lj.check_onset_rows(onset_rows)
        nthread = nthread or os.cpu_count() or 1
        x0s, _ = self.initial_states(rows)
        n = rows.shape[0]
        dist, t_c, status = np.empty(n), np.empty(n), np.empty(n, np.int64)
        parts = np.array_split(np.arange(n), max(1, min(nthread, n)))

        def work(ix):
            d, t, st = np.empty(ix.size), np.empty(ix.size), np.empty(ix.size, np.int64)
            self._batch(np.ascontiguousarray(x0s[ix]), np.ascontiguousarray(rows[ix]), d, st, t)
            return ix, d, t, st
        if len(parts) == 1:
            self._batch(x0s, rows, dist, status, t_c)
        else:
            with ThreadPoolExecutor(len(parts)) as ex:
                for ix, d, t, st in ex.map(work, parts):
                    dist[ix], t_c[ix], status[ix] = d, t, st
        return [Outcome(STATUS[int(st)], None if math.isnan(d) else float(d), float(t)) if st == TOOK_OFF
                else Outcome(STATUS[int(st)]) for d, t, st in zip(dist, t_c, status)]


def twin(jumper: lj.LongJumper | None = None, **fields: object) -> PlanarTwin:
    """The planar twin of a long jumper.

    Args:
        jumper: the long jumper; None for the default one.
        **fields: fields of the jumper to change.

    Returns:
        A :class:`PlanarTwin`.
    """
    base = lj.LongJumper() if jumper is None else jumper
    return PlanarTwin(base.with_(**fields))


def simulate(onsets: Mapping[str, float] | None = None, jumper: lj.LongJumper | None = None,
             **fields: object) -> PlanarResult:
    """One jump of the planar twin.

    Args:
        onsets: muscle -> onset (s; negative = N_PREACT); None for the stored optimum of the jumper's model
            (:func:`leglab.physics.longjumper.stored_optimum`).
        jumper: the long jumper; None for the default one.
        **fields: fields of the jumper to change (``wobbling``, ``timestep`` ...).

    Returns:
        A :class:`PlanarResult`.
    """
    tw = twin(jumper, **fields)
    return tw.simulate(lj.stored_optimum(tw.jumper.wobbling) if onsets is None else onsets)
