"""The long jumper's stimulation search: :func:`optimize` (a global search, or Nelder-Mead as the thesis ran it, or
CMA-ES) and :func:`optimum_bounds`, the parameters of an optimum on a bound of the feasible region.

The search sees an engine only through the batch interface (:mod:`leglab.optimization.engines`) and outcomes only
through :mod:`leglab.optimization.objectives`; every optimum is re-simulated once in MuJoCo.
"""
from __future__ import annotations

import os
from collections.abc import Mapping

import numpy as np

from leglab.jumpers.longjump import MUSCLES, check_longjump_onsets, preactivation_limits, save_onsets
from leglab.optimization import engines
from leglab.optimization.objectives import (  # noqa: F401  (re-exported: the search's objectives)
    FAILED,
    MEASURED_PASSIVE_PEAK_MAX,
    ONSET_SPAN,
    DistanceObjective,
    PassivePeakLimited,
    SearchObjective,
    onsets_from_search,
    score,
    search_from_onsets,
)
from leglab.optimization.search import AGREEMENT_TOL, OptimizationResult, maximize, multistart, on_bounds
from leglab.physics import params
from leglab.physics.longjumper import LongJumper
from leglab.util.validate import ArgumentError, choice, number

#: how close (in N_PREACT) a preactivation must come to its feasibility limit to count as "on the bound"
BOUND_TOL = 0.01
#: the long jumper's search methods: a multi-start global search in the scaled variables (default), or Nelder-Mead
#: (the thesis's fmins) / CMA-ES on the raw switch times
METHODS = ("global", "nelder-mead", "cma")
#: CMA-ES population of each global-search start: the package default for six variables (10) converges on a
#: secondary ridge (SOL/GAS trade-off, ~3 mm short) in about half of the starts; 24 finds the best one more often
GLOBAL_POPSIZE = 24
#: the simulation budget each method gets when none is given (global: 8 starts x 3000)
DEFAULT_EVALUATIONS = {"global": 24_000, "nelder-mead": 1200, "cma": 400}
#: the least budget of one global-search start
MIN_PER_START = 20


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


def global_budget(budget: int, starts: int) -> int:
    """The simulations of each start of a global search.

    Args:
        budget: simulations in all.
        starts: independent starts.

    Returns:
        The budget of each start; raises ArgumentError below :data:`MIN_PER_START` per start.
    """
    starts = number("starts", starts, 1, 1000, integer=True)
    return number("budget", budget, MIN_PER_START * starts, None, integer=True,
                  note=f" (at least {MIN_PER_START} per start, {starts} starts)") // starts


def optimize(jumper: LongJumper | None = None, start: Mapping[str, float] | None = None, *, method: str = "global",
             budget: int | None = None, engine: str | object = "planar", starts: int = 8, seed: int = 0,
             executor: object = "rollout", passive_peak_max: float | None = None,
             progress: bool = True) -> OptimizationResult:
    """Switch times that maximise ``jumper``'s jump distance: a global search, or Nelder-Mead from one start as the
    thesis.

    ``method="global"``: :func:`~leglab.optimization.search.multistart` in the scaled variables of
    :func:`~leglab.optimization.objectives.onsets_from_search` -- ``starts`` independent CMA-ES runs from random points
    of the box, each polished by a bounded Nelder-Mead, ``budget`` split evenly between the starts (4/5 CMA-ES,
    1/5 polish); ``start`` is not used.  ``"nelder-mead"`` is the thesis's procedure: MATLAB fmins (Lagarias et al.
    1998) with its defaults -- initial simplex +5 % of each coordinate, TolX = TolFun = 1e-4 -- on the raw switch
    times from ``start``; ``"cma"`` searches the raw switch times from ``start`` with sigma0 = 0.05 s.  The optimum
    is re-simulated once in MuJoCo (:data:`leglab.optimization.engines.REFERENCE`), which gives ``value``.

    Args:
        jumper: the long jumper; None for the default one.
        start: the local methods' start (muscle -> s); None for the thesis's reported optimum.  Onsets are bounded to
            [-1, 1] s.
        method: one of :data:`METHODS`.
        budget: simulations allowed (a hard budget); None for :data:`DEFAULT_EVALUATIONS` of the method.
        engine: where the search simulates: ``"planar"`` (the compiled twin, default), ``"mujoco"``, or an engine
            object of this jumper (:class:`~leglab.results.BatchEngine`).
        starts: independent starts of the global search.
        seed: the random starts' and CMA-ES's seed.
        executor: where CMA-ES populations run: ``"rollout"`` (the engine's own threads, default), or
            (:mod:`leglab.util.parallel`) ``"serial"``, ``"process"`` or an Executor, e.g. a Dask client's.
        passive_peak_max: bound (N) on the passive GRF peak (as the scorecard defines it, up to 40 ms), e.g.
            :data:`MEASURED_PASSIVE_PEAK_MAX`, searched with :class:`PassivePeakLimited`; None: unconstrained.
        progress: show progress (a bar on a terminal, a line every few seconds otherwise).

    Returns:
        An :class:`~leglab.optimization.search.OptimizationResult`: ``best`` the onsets (muscle -> s, negative =
        N_PREACT), ``value`` the distance (m; MuJoCo's), ``n_evaluations``, ``history``, ``on_bound`` the
        parameters of the optimum on a bound of the feasible region (:func:`optimum_bounds`),
        ``preactivation_limits`` and ``distances`` per engine ({"planar": ..., "mujoco": ...}); for the global
        search also ``starts`` (distance and onsets of each start) and ``agreeing`` (starts within 1 mm of the best).

    Raises:
        ArgumentError: a bad argument, before any simulation.
        RuntimeError: no onset set with a distance found (every jump failed).
    """
    jumper = LongJumper() if jumper is None else jumper
    if not isinstance(jumper, LongJumper):
        raise ArgumentError(f"optimize: jumper = {jumper!r} is not a LongJumper")
    choice("method", method, METHODS)
    budget = DEFAULT_EVALUATIONS[method] if budget is None else budget
    start = dict(params.THESIS_OPTIMUM_ONSETS) if start is None else check_longjump_onsets(start)
    distance = DistanceObjective(jumper, engine)
    objective = distance if passive_peak_max is None else PassivePeakLimited(distance, passive_peak_max)
    desc = f"long jump onsets ({method}, {engines.name_of(distance.engine)})"
    search = dict(seed=seed, progress=progress, desc=desc, executor=executor)
    per_start = global_budget(budget, starts) if method == "global" else number("budget", budget, 1, None, integer=True)
    limits = preactivation_limits(jumper)  # the global search's scale, and the on-bound report
    if method == "global":
        res = _global_search(SearchObjective(objective, limits), per_start, starts, search)
    else:
        res = _local_search(objective, start, method, per_start, search)
    if res.value <= FAILED:
        raise RuntimeError(f"no feasible onset set found in {res.n_evaluations} simulations from start = {start} "
                           f"(every jump failed, had an infeasible preactivation"
                           + (f" or a passive peak above {passive_peak_max} N)" if passive_peak_max else ")"))
    best = dict(zip(MUSCLES, np.clip(res.x, -1.0, 1.0).tolist()))
    x = np.array([best[m] for m in MUSCLES])
    check = engines.make(engines.REFERENCE, jumper).outcomes(x[None, :], 1)[0]
    res.distances = {engines.name_of(distance.engine): res.value, engines.REFERENCE: score(check)}
    res.value = score(check)
    if passive_peak_max is not None:
        res.message += f"; passive peak {objective.peak_and_distance(x)[0]:.0f} N (bound {passive_peak_max:.0f} N)"
    res.best = best
    res.on_bound = optimum_bounds(best, limits, check.contact_time)
    res.preactivation_limits = limits
    return res


def _global_search(objective: SearchObjective, per_start: int, starts: int, search: dict) -> OptimizationResult:
    """:func:`~leglab.optimization.search.multistart` in the scaled variables; ``res.x`` and the starts as onsets."""
    limits = objective.limits
    res = multistart(objective, -np.ones(len(MUSCLES)), np.ones(len(MUSCLES)), n_starts=starts,
                     evaluations_per_start=per_start - per_start // 5, polish_evaluations=per_start // 5,
                     popsize=GLOBAL_POPSIZE, **search)
    res.starts = [(v, onsets_from_search(u, limits)) for v, u in res.starts]
    res.x = np.array([onsets_from_search(res.x, limits)[m] for m in MUSCLES])
    return res


def _local_search(objective, start: dict, method: str, budget: int, search: dict) -> OptimizationResult:
    """Nelder-Mead as the thesis ran it (MATLAB fmins' simplex, +5 % per coordinate, tolerances 1e-4) or CMA-ES on
    the raw switch times from ``start``."""
    fmins = method == "nelder-mead"
    return maximize(objective, np.array([start[m] for m in MUSCLES]), method=method, max_evaluations=budget,
                    initial_step=None if fmins else 0.05, xatol=1e-4, fatol=1e-4 if fmins else 1e-6, **search)


def save_result(path: str | os.PathLike, res: OptimizationResult, jumper: LongJumper, method: str, engine: str,
                seed: int = 0, **info: object):
    """Write an optimisation result as an onset file (:func:`leglab.jumpers.longjump.save_onsets`), atomically, with
    what produced it (method, engine, distances, on-bound parameters, the global search's starts and seed) and
    ``info``."""
    extra = dict(info)
    if method == "global":
        extra |= {"n_starts": len(res.starts), "agreeing_starts": res.agreeing, "agreement_tol_m": AGREEMENT_TOL,
                  "start_distances_m": sorted((v for v, _ in res.starts), reverse=True), "seed": seed}
    return save_onsets(path, res.best, distance_m=res.value, method=method, n_evaluations=res.n_evaluations,
                       wobbling=jumper.wobbling, variant=jumper.variant, on_bound=res.on_bound, engine=engine,
                       distances_m=res.distances, **extra)
