"""Stimulation search of the ch. V long jumper: the distance objective, many jumps at once, and the optimiser.

:func:`optimize` maximises the jump distance over the six switch times (Nelder-Mead as the thesis, ch. V, or
CMA-ES), on the MJCF model or its compiled planar twin; :func:`batch_distances` evaluates many onset sets in one
threaded ``mujoco.rollout`` or on the twin's threads; :func:`optimum_bounds` reports the parameters of an optimum
that sit on a bound of the feasible region.
"""
from __future__ import annotations

import math
import os
import threading
from collections.abc import Mapping, Sequence
from dataclasses import replace

import mujoco
import numpy as np

from leglab.jumpers.longjump import (
    DEFAULT_VARIANT,
    MUSCLES,
    LongJumpRun,
    LongJumpSetup,
    check_longjump_onsets,
    preactivation_limits,
    save_onsets,
)
from leglab.optimization.search import AGREEMENT_TOL, OptimizationResult, maximize, multistart, on_bounds
from leglab.physics import params
from leglab.physics.grf import PASSIVE_PEAK_UNTIL, grf_peaks
from leglab.physics.takeoff import MIN_CONTACT, first_takeoff
from leglab.sim import passive
from leglab.sim.engine import SimulationDiverged, hill_callbacks, layout, resolve_backend
from leglab.twins.planar import ENGINES, PlanarTwin
from leglab.util.validate import choice, number

#: onsets with every muscle switched on after any take-off: no preactivation, so feasible in every touch-down state
ALL_OFF = {m: 1.0 for m in MUSCLES}


class DistanceObjective:
    """Jump distance as a function of the six onsets (clipped to [-1, 1] s); -1 for failed jumps.

    ``engine``: ``"mujoco"`` (the MJCF model, lean :meth:`LongJumpRun.distance` path) or ``"planar"`` (the
    compiled twin, :mod:`leglab.twins.planar`).  Picklable: each process builds its own model on first use, so CMA-ES
    populations can run on any executor; each thread of a thread executor steps its own run.  Every evaluation starts
    from the touch-down state, so the value depends neither on history nor on the executor.
    """

    def __init__(self, wobbling: bool = False, variant: str = DEFAULT_VARIANT, timestep: float | None = None,
                 touchdown: params.TouchDown | None = None, ball_law: Mapping | None = None, heel: Mapping | None = None,
                 se_compliance: float = 1.0, engine: str = "mujoco"):
        """The objective of one long-jump model.

        Args:
            wobbling: the soft-tissue model.
            variant: muscle parameter variant (VSB §6).
            timestep: RK4 step (s); None for the default.
            touchdown: the touch-down state; None for the default.
            ball_law: overrides of the ball-contact law.
            heel: overrides of the heel law.
            se_compliance: SE strain scale.
            engine: ``"mujoco"`` or ``"planar"`` (:data:`leglab.twins.planar.ENGINES`).
        """
        self.engine = choice("engine", engine, ENGINES)
        # placeholder onsets (every evaluation sets its own): all muscles off, feasible in every touch-down state
        self.setup = LongJumpSetup(dict(ALL_OFF), bool(wobbling), variant,
                                   touchdown or params.TOUCHDOWN, ball_law=ball_law, heel=heel,
                                   se_compliance=se_compliance)
        self.timestep = timestep
        self._local = threading.local()   # each thread steps its own run (an MjData per thread)
        self._lock = threading.Lock()
        self._twin = None

    def __getstate__(self):
        return {"setup": self.setup, "timestep": self.timestep, "engine": self.engine}

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._local, self._lock, self._twin = threading.local(), threading.Lock(), None

    def twin(self):
        """The planar twin of this objective's model (built once; thread-safe: its batch runs on threads)."""
        with self._lock:
            if self._twin is None:
                self._twin = PlanarTwin(self.setup, self.timestep)
        return self._twin

    def _thread_run(self):
        run = getattr(self._local, "run", None)
        if run is None:
            run = self._local.run = LongJumpRun(replace(self.setup), self.timestep)
        return run

    def batch(self, xs: Sequence[np.ndarray], nthread: int | None = None) -> list:
        """Distances of a population: one threaded rollout (MuJoCo) or the twin on threads; the same values as calls.

        Args:
            xs: onset vectors (order SOL, GAS, VAS, RF, GLM, HAM), clipped to [-1, 1].
            nthread: threads (default all cores).

        Returns:
            The distance (m) of each, -1 for a failed jump.
        """
        nthread = nthread or os.cpu_count() or 1
        rows = np.clip(np.asarray(xs, float).reshape(-1, len(MUSCLES)), -1.0, 1.0)
        if self.engine == "planar":
            ds = self.twin().distances(rows, nthread)
            return [-1.0 if math.isnan(v) else float(v) for v in ds]
        onsets = [dict(zip(MUSCLES, x.tolist())) for x in rows]
        try:
            ds = batch_distances(onsets, nthread=nthread, timestep=self.timestep, setup=self.setup)
        except SimulationDiverged:  # one member diverged: score each alone (a diverged jump scores -1)
            return [self(x) for x in rows]
        return [-1.0 if v is None else float(v) for v in ds]

    def __call__(self, x: np.ndarray) -> float:
        """The distance of one onset vector.

        Args:
            x: onsets (s; order SOL, GAS, VAS, RF, GLM, HAM), clipped to [-1, 1].

        Returns:
            The jump distance (m); -1 for an infeasible preactivation, a diverged jump or no take-off.
        """
        x = np.clip(np.asarray(x, float), -1.0, 1.0)
        if self.engine == "planar":
            v = float(self.twin().distances(x[None, :])[0])
            return -1.0 if math.isnan(v) else v
        run = self._thread_run()
        run.set_onsets(dict(zip(MUSCLES, x.tolist())), checked=True)
        try:
            run.reset()
            jd = run.distance()
        except (ValueError, SimulationDiverged):
            return -1.0
        return -1.0 if jd is None else float(jd)


#: the measured passive peaks are 4-8 kN (thesis ch. V Fig. 2, experiment): the bound a constrained search may put
#: on the model's
MEASURED_PASSIVE_PEAK_MAX = 8000.0


class PassivePeakLimited:
    """The jump distance with the passive GRF peak bounded: an exterior-penalty objective on the planar twin.

    The passive peak is the one the scorecard reports (:func:`leglab.physics.grf.grf_peaks` up to
    :data:`~leglab.physics.grf.PASSIVE_PEAK_UNTIL`); a GRF with no separate early hump is bounded by its largest
    value in that window.
    A jump within ``limit`` scores its distance; one above scores ``-1 - excess / 1 kN``, below every feasible jump
    and ranked by how far it overshoots, so a ranking search (CMA-ES) is drawn to the feasible side.  Picklable.
    """

    def __init__(self, distance: DistanceObjective, limit: float = MEASURED_PASSIVE_PEAK_MAX):
        self.distance = distance
        self.limit = number("limit (N)", limit, 0.0, None, lo_open=True)

    def peak_and_distance(self, x) -> tuple:
        """(passive peak N, distance m) of one onset vector (order MUSCLES); (nan, None) if it fails."""
        try:
            r = self.distance.twin().simulate(dict(zip(MUSCLES, np.clip(np.asarray(x, float), -1, 1).tolist())))
        except (ValueError, SimulationDiverged):
            return math.nan, None
        if r.distance is None:
            return math.nan, None
        passive, _ = grf_peaks(r.t, r.grf[:, 1], r.contact_time, passive_until=PASSIVE_PEAK_UNTIL)
        if passive.value is None:
            return float(np.max(r.grf[r.t <= PASSIVE_PEAK_UNTIL, 1])), r.distance
        return passive.value, r.distance

    def __call__(self, x) -> float:
        peak, d = self.peak_and_distance(x)
        if d is None or math.isnan(peak):
            return -1e3
        return float(d) if peak <= self.limit else -1.0 - (peak - self.limit) / 1000.0

    def batch(self, xs, nthread: int | None = None) -> list:
        return [self(x) for x in xs]


#: how close (in N_PREACT) a preactivation must come to its feasibility limit to count as "on the bound"
BOUND_TOL = 0.01
#: the long jumper's search methods: a multi-start global search in the scaled variables (default), or Nelder-Mead
#: (the thesis's fmins) / CMA-ES on the raw switch times
METHODS = ("global", "nelder-mead", "cma")
#: s of onset time per unit of the search variable (u > 0): u in (0, 1] covers onsets up to 0.2 s, past every
#: take-off (contact 90-135 ms), so "switched on late" and "off during contact" are both inside the box
ONSET_SPAN = 0.2
#: CMA-ES population of each global-search start: the package default for six variables (10) converges on a
#: secondary ridge (SOL/GAS trade-off, ~3 mm short) in about half of the starts; 24 finds the best one more often
GLOBAL_POPSIZE = 24
#: the simulation budget each method gets from ``leglab optimize`` when none is given (global: 8 starts x 3000)
DEFAULT_EVALUATIONS = {"global": 24_000, "nelder-mead": 1200, "cma": 400}
#: the least budget of one global-search start
MIN_PER_START = 20


def onsets_from_search(u: Sequence[float], limits: Mapping[str, float]) -> dict:
    """The thesis's t_START convention from one search variable per muscle, scaled so the search crosses it.

    ch. V Methods: t_START < 0 is a preactivation N_PREACT = -t_START, t_START >= 0 an onset.  Here u in [-1, 0]
    is N_PREACT = -u x the muscle's feasibility limit (so u = -1 is the largest feasible preactivation, a box bound
    instead of a cliff), u in [0, 1] the onset u x :data:`ONSET_SPAN` s; u = 0 is both "no preactivation" and
    "on at touch-down", so the map is continuous.

    Args:
        u: search variables, order :data:`~leglab.jumpers.longjump.MUSCLES`, each in [-1, 1].
        limits: muscle -> largest feasible N_PREACT (:func:`~leglab.jumpers.longjump.preactivation_limits`).

    Returns:
        muscle -> t_START (s; negative = N_PREACT).
    """
    u = np.clip(np.asarray(u, float), -1.0, 1.0)
    return {m: float(v * limits[m]) if v < 0 else float(v * ONSET_SPAN) for m, v in zip(MUSCLES, u)}


def search_from_onsets(onsets: Mapping[str, float], limits: Mapping[str, float]) -> np.ndarray:
    """The inverse of :func:`onsets_from_search` (onsets past :data:`ONSET_SPAN` and preactivations past the limit
    are clipped to the box)."""
    return np.array([max(-1.0, onsets[m] / limits[m]) if onsets[m] < 0 else min(1.0, onsets[m] / ONSET_SPAN)
                     for m in MUSCLES])


class SearchObjective:
    """The distance as a function of the scaled search variables (:func:`onsets_from_search`); picklable."""

    def __init__(self, distance: DistanceObjective, limits: Mapping[str, float]):
        self.distance, self.limits = distance, dict(limits)

    def _x(self, u):
        o = onsets_from_search(u, self.limits)
        return np.array([o[m] for m in MUSCLES])

    def __call__(self, u: np.ndarray) -> float:
        return self.distance(self._x(u))

    def batch(self, us, nthread: int | None = None) -> list:
        return self.distance.batch([self._x(u) for u in us], nthread=nthread)


def optimum_bounds(onsets: Mapping[str, float], limits: Mapping[str, float], contact_time: float | None = None,
                   tol: float = BOUND_TOL) -> list:
    """Parameters of an onset set that lie on a bound of the feasible region, as readable strings.

    Bounds: the search box [-1, 1] s and, for a preactivated muscle, the largest feasible N_PREACT.  A muscle
    switched on after take-off (onset > ``contact_time``) is off: the distance does not depend on its onset, so it
    is not reported.

    Args:
        onsets: muscle -> onset (s; negative = N_PREACT).
        limits: muscle -> largest feasible N_PREACT (:func:`leglab.jumpers.longjump.preactivation_limits`).
        contact_time: the jump's contact time (s); None to report every muscle.
        tol: how close (in N_PREACT) a preactivation must come to its limit to count as on it.

    Returns:
        One line per parameter on a bound (empty if none).
    """
    out = [f"{m}: onset {onsets[m]:+.4f} s at the search bound" for m in on_bounds(
        [onsets[m] for m in MUSCLES], -1.0, 1.0, atol=1e-6, names=MUSCLES)
        if not (contact_time is not None and onsets[m] > contact_time)]
    for m in MUSCLES:
        n = -onsets[m]
        if n > 0 and limits[m] - n <= tol:
            out.append(f"{m}: N_PREACT {n:.4f} within {limits[m] - n:.4f} of its feasibility limit {limits[m]:.4f} "
                       f"(active state q -> 1 at the touch-down fibre length)")
    return out


def optimize(onsets0: Mapping[str, float] | None = None, *, method: str = "global", wobbling: bool = False,
             variant: str = DEFAULT_VARIANT, max_evaluations: int | None = None, progress: bool = True,
             out: str | os.PathLike | None = None, timestep: float | None = None, seed: int = 0,
             executor: object = "process", max_workers: int | None = None,
             touchdown: params.TouchDown | None = None, ball_law: Mapping | None = None, heel: Mapping | None = None,
             se_compliance: float = 1.0, engine: str = "planar", n_starts: int = 8,
             passive_peak_max: float | None = None) -> OptimizationResult:
    """Switch times that maximise the jump distance: a global search, or Nelder-Mead from one start as the thesis.

    ``method="global"``: :func:`~leglab.optimization.search.multistart` in the scaled variables of
    :func:`onsets_from_search` -- ``n_starts`` independent CMA-ES runs from random points of the box, each polished
    by a bounded Nelder-Mead, ``max_evaluations`` split evenly between the starts (4/5 CMA-ES, 1/5 polish);
    ``onsets0`` is ignored.  ``"nelder-mead"`` is the thesis's procedure: MATLAB fmins (Lagarias et al. 1998) with
    its defaults -- initial simplex +5 % of each coordinate, TolX = TolFun = 1e-4 -- on the raw switch times from
    ``onsets0``; ``"cma"`` searches the raw switch times from ``onsets0`` with sigma0 = 0.05 s.

    Args:
        onsets0: start (muscle -> s); None for the thesis's reported optimum.  Onsets are bounded to [-1, 1] s.
        method: one of :data:`METHODS`.
        wobbling: the soft-tissue model.
        variant: muscle parameter variant (VSB §6).
        max_evaluations: simulations allowed (a hard budget); None for :data:`DEFAULT_EVALUATIONS` of the method.
        progress: show a progress bar.
        out: write the result as JSON here (:func:`leglab.jumpers.longjump.save_onsets`).
        timestep: RK4 step (s); None for the default.
        seed: CMA-ES seed.
        executor: where CMA-ES populations run (:mod:`leglab.util.parallel`: ``"process"``, ``"serial"``,
            ``"rollout"`` or an Executor, e.g. a Dask client's).
        max_workers: pool size / threads.
        touchdown: the touch-down state; None for the default.
        ball_law: overrides of the ball-contact law.
        heel: overrides of the heel law.
        se_compliance: SE strain scale.
        engine: ``"planar"`` (default): search on the compiled planar twin (CMA-ES populations on
            ``max_workers`` threads) and re-simulate the optimum in MuJoCo; or ``"mujoco"``.
        n_starts: independent starts of the global search.
        passive_peak_max: bound (N) on the passive GRF peak (as the scorecard defines it, up to 40 ms), e.g.
            :data:`MEASURED_PASSIVE_PEAK_MAX`; searched with :class:`PassivePeakLimited` on the planar twin.  None:
            unconstrained.

    Returns:
        An :class:`~leglab.optimization.search.OptimizationResult`: ``best`` the onsets (muscle -> s, negative =
        N_PREACT), ``value`` the distance (m; MuJoCo's), ``n_evaluations``, ``history``, ``on_bound`` the
        parameters of the optimum on a bound of the feasible region (:func:`optimum_bounds`),
        ``preactivation_limits`` and ``distances`` per engine ({"planar": ..., "mujoco": ...}); for the global
        search also ``starts`` (distance and onsets of each start) and ``agreeing`` (starts within 1 mm of the best).
    """
    choice("method", method, METHODS)
    max_evaluations = DEFAULT_EVALUATIONS[method] if max_evaluations is None else max_evaluations
    onsets0 = dict(params.THESIS_OPTIMUM_ONSETS) if onsets0 is None else check_longjump_onsets(onsets0)
    distance = DistanceObjective(wobbling, variant, timestep, touchdown, ball_law, heel, se_compliance, engine)
    if engine == "planar" and executor == "process":
        executor = "rollout"  # the twin's own threads: no processes, no pickling, no GIL in the compiled loop

    desc = f"long jump onsets ({method}, {engine})"
    objective = distance
    if passive_peak_max is not None:
        if engine != "planar":
            raise ValueError(f"passive_peak_max = {passive_peak_max}: the constrained search runs on engine='planar' "
                             f"(engine = {engine!r})")
        objective = PassivePeakLimited(distance, passive_peak_max)
    run_search = _global_search if method == "global" else _local_search
    res = run_search(objective, distance, onsets0, method, max_evaluations, timestep, seed, executor, max_workers,
                     n_starts, progress, desc)
    if res.value <= -1.0:
        raise ValueError(f"no feasible onset set found in {res.n_evaluations} simulations from onsets0 = {onsets0} "
                         f"(every jump failed, had an infeasible preactivation"
                         + (f" or a passive peak above {passive_peak_max} N)" if passive_peak_max else ")"))
    best = dict(zip(MUSCLES, np.clip(res.x, -1.0, 1.0).tolist()))
    res.distances = {engine: res.value}
    if engine == "planar":
        check = DistanceObjective(wobbling, variant, timestep, touchdown, ball_law, heel, se_compliance)
        res.distances["mujoco"] = check(np.array([best[m] for m in MUSCLES]))
        res.value = res.distances["mujoco"]
    if passive_peak_max is not None:
        peak = objective.peak_and_distance(np.array([best[m] for m in MUSCLES]))[0]
        res.message += f"; passive peak {peak:.0f} N (bound {passive_peak_max:.0f} N)"
    limits = preactivation_limits(replace(distance.setup, onsets=best), timestep)
    try:
        t_c = LongJumpRun(replace(distance.setup, onsets=best), timestep).run(fast=True).contact_time
    except (ValueError, SimulationDiverged):
        t_c = None
    res.best = best
    res.on_bound = optimum_bounds(best, limits, t_c)
    res.preactivation_limits = limits
    if out is not None:
        extra = {"passive_peak_max_N": passive_peak_max} if passive_peak_max is not None else {}
        if method == "global":
            extra |= {"n_starts": len(res.starts), "agreeing_starts": res.agreeing, "agreement_tol_m": AGREEMENT_TOL,
                     "start_distances_m": sorted((v for v, _ in res.starts), reverse=True), "seed": seed}
        save_onsets(out, best, distance_m=res.value, method=method, n_evaluations=res.n_evaluations,
                    wobbling=wobbling, variant=variant, on_bound=res.on_bound, engine=engine,
                    distances_m=res.distances, **extra)
    return res


def _global_search(objective, distance, onsets0, method, max_evaluations, timestep, seed, executor, max_workers,
                   n_starts, progress, desc):
    """:func:`~leglab.optimization.search.multistart` in the scaled variables; ``res.x`` and the starts as onsets."""
    n_starts = number("n_starts", n_starts, 1, 1000, integer=True)
    per_start = number("max_evaluations", max_evaluations, MIN_PER_START * n_starts, None, integer=True,
                       note=f" (at least {MIN_PER_START} per start, {n_starts} starts)") // n_starts
    limits0 = preactivation_limits(distance.setup, timestep)
    res = multistart(SearchObjective(objective, limits0), -np.ones(len(MUSCLES)), np.ones(len(MUSCLES)),
                     n_starts=n_starts, evaluations_per_start=per_start - per_start // 5,
                     polish_evaluations=per_start // 5, seed=seed, progress=progress, desc=desc,
                     executor=executor, max_workers=max_workers, popsize=GLOBAL_POPSIZE)
    res.starts = [(v, onsets_from_search(u, limits0)) for v, u in res.starts]
    res.x = np.array([onsets_from_search(res.x, limits0)[m] for m in MUSCLES])
    return res


def _local_search(objective, distance, onsets0, method, max_evaluations, timestep, seed, executor, max_workers,
                  n_starts, progress, desc):
    """Nelder-Mead as the thesis ran it (MATLAB fmins' simplex, +5 % per coordinate, tolerances 1e-4) or CMA-ES on
    the raw switch times from ``onsets0``."""
    x0 = np.array([onsets0[m] for m in MUSCLES])
    fmins = method == "nelder-mead"
    return maximize(objective, x0, method=method, max_evaluations=max_evaluations,
                    initial_step=None if fmins else 0.05, xatol=1e-4, fatol=1e-4 if fmins else 1e-6,
                    progress=progress, desc=desc, seed=seed, executor=executor, max_workers=max_workers)


#: first rollout window (s) of :func:`batch_distances`: a little above the stored optimum's 90 ms contact; jumps
#: still in contact at its end are rolled out again from touch-down over windows 1.5x longer, up to t_max
#: (continuing from the saved state would lose MuJoCo's constraint warm start and change the last bits)
BATCH_WINDOW = 0.11
#: the most threads a batch may use
MAX_THREADS = 256
#: the state ``mujoco.rollout`` takes and returns
ROLLOUT_STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS


def batch_distances(onsets_list: Sequence[Mapping[str, float]], *, engine: str = "mujoco", nthread: int = 2,
                    window: float | None = None, wobbling: bool = False, variant: str = DEFAULT_VARIANT,
                    timestep: float | None = None, setup: LongJumpSetup | None = None) -> list:
    """Jump distances of many onset sets at once.

    ``engine="mujoco"``: threaded ``mujoco.rollout`` (native callbacks, no GIL), first for ``window`` s; jumps still
    in contact are rolled out again from touch-down over windows 1.5x longer, up to t_max; take-off is located in
    the states exactly as in the recorded run, so the distances are those of
    :meth:`~leglab.jumpers.longjump.LongJumpRun.run` bit for bit.  ``engine="planar"``: the compiled planar twin
    (it agrees with MuJoCo to ~1e-13 m, tested).

    Args:
        onsets_list: onset sets (muscle -> s; negative = N_PREACT).
        engine: ``"mujoco"`` or ``"planar"``.
        nthread: threads, 1 to :data:`MAX_THREADS`.
        window: first rollout window (s); None for :data:`BATCH_WINDOW`.
        wobbling: the soft-tissue model (when ``setup`` is None).
        variant: muscle parameter variant (when ``setup`` is None).
        timestep: RK4 step (s); None for the default.
        setup: a :class:`~leglab.jumpers.longjump.LongJumpSetup` (onsets ignored) that sets the model, touch-down
            and contact laws instead of ``wobbling`` and ``variant``.

    Returns:
        The distance (m) of each set; None for an infeasible preactivation or no take-off.
    """
    choice("engine", engine, ENGINES)
    nthread = number("nthread", nthread, 1, MAX_THREADS, integer=True)
    window = BATCH_WINDOW if window is None else number("window (s)", window, 0.0, 2.0, lo_open=True)
    setup = replace(setup) if setup is not None else LongJumpSetup(dict(ALL_OFF), wobbling, variant)
    onsets_list = [check_longjump_onsets(o) for o in onsets_list]
    if engine == "planar":
        rows = np.array([[o[m] for m in MUSCLES] for o in onsets_list], float).reshape(-1, len(MUSCLES))
        ds = PlanarTwin(setup, timestep).distances(rows, nthread)
        return [None if math.isnan(v) else float(v) for v in ds]
    return _rollout_distances(onsets_list, nthread, window, setup, timestep)


def _rollout_distances(onsets_list, nthread, window, setup, timestep) -> list:
    if resolve_backend("native") != "native":
        return [_single_distance(setup, o, timestep) for o in onsets_list]
    runs = LongJumpRun(replace(setup, onsets=dict(ALL_OFF)), timestep)  # every set gets its own onsets below
    m = runs.model
    n_max = runs.n_steps()
    valid, trajs, controls = _touchdown_states(runs, onsets_list)
    out = [None] * len(trajs)
    datas = [mujoco.MjData(m) for _ in range(max(1, nthread))]
    pending, alone = list(range(len(trajs))), []
    first = max(3, int(round(window / m.opt.timestep)))
    windows = sorted({min(n_max, int(first * 1.5 ** i)) for i in range(12)})  # growing, up to t_max
    for nstep in windows:
        if not pending:
            break
        pending = _rollout_window(runs, datas, pending, trajs, controls, nstep, n_max, out, alone)
    feasible = [o for o, v in zip(onsets_list, valid) if v]
    for b in alone:  # outside the callbacks: a recorded run compiles its own model
        out[b] = _single_distance(setup, feasible[b], timestep)
    it = iter(out)
    return [next(it) if v else None for v in valid]


def _single_distance(setup, onsets, timestep):
    """The recorded run's distance of one onset set (the batch's fallback)."""
    return LongJumpRun(replace(setup, onsets=onsets), timestep).run().distance


def _touchdown_states(runs, onsets_list):
    """(valid flags, touch-down state rows, control tables) of the feasible sets (``FULLPHYSICS`` states)."""
    m = runs.model
    trajs, controls, valid = [], [], []
    for onsets in onsets_list:
        runs.set_onsets(onsets, checked=True)
        try:
            runs.reset()
        except ValueError:  # infeasible preactivation at touch-down: no jump (as DistanceObjective)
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
                out[b] = runs.distance_of(runs.crossing_from_states(traj[k - 2:k], k, controls[b], ROLLOUT_STATE))
    return still
