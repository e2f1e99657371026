"""Switch-time optimisation shared by the jump models: Nelder-Mead (as the thesis, ch. V) or CMA-ES.

Model details stay in the model modules; this module sees an objective ``f(onsets_vector) -> float``
(larger is better) and returns the best vector with its history.
"""
from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from leglab.util.progress import bar as progress_bar
from leglab.util.validate import choice, number

#: the search methods :func:`maximize` offers
METHODS = ("nelder-mead", "cma")
#: how close (in the objective's unit) two starts' optima must be to count as agreeing (1 mm of jump distance)
AGREEMENT_TOL = 1e-3


@dataclass
class OptimizationResult:
    """What every leglab optimiser returns.

    Fields:
        x: the best parameter vector as searched.
        value: the objective at the best parameters (the model's: m of jump distance, m of apex height).
        n_evaluations: objective evaluations spent.
        method: ``"nelder-mead"`` or ``"cma"``.
        history: (evaluation, best value so far) after each evaluation.
        message: why the search stopped.
        best: the best parameters by name (a model's onsets: muscle -> s), as the model reads them.
        on_bound: parameters of the optimum on a bound of the feasible region (readable strings; model's report).
        distances: objective value per engine where a model reports several (``{"planar": .., "mujoco": ..}``).
        preactivation_limits: the long jumper's largest feasible N_PREACT per muscle at the optimum.
        starts: (value, x) of every start of a multi-start search (:func:`multistart`).
        agreeing: how many of those starts came within the agreement tolerance of the best.
    """

    x: np.ndarray
    value: float
    n_evaluations: int
    method: str
    history: list = field(default_factory=list)
    message: str = ""
    best: dict = field(default_factory=dict)
    on_bound: list = field(default_factory=list)
    distances: dict = field(default_factory=dict)
    preactivation_limits: dict = field(default_factory=dict)
    starts: list = field(default_factory=list)
    agreeing: int = 0


def on_bounds(x: np.ndarray, lower: float | np.ndarray, upper: float | np.ndarray, *, atol: float = 1e-6,
              names: Sequence[str] | None = None) -> list:
    """The components of ``x`` that sit on the box [lower, upper].

    Args:
        x: the point.
        lower, upper: the box (scalars or one bound per component).
        atol: how close to a bound counts as on it.
        names: a name per component; None to report indices.

    Returns:
        The names (or indices) of the components within ``atol`` of a bound.
    """
    x = np.asarray(x, float)
    lo = np.broadcast_to(np.asarray(lower, float), x.shape)
    hi = np.broadcast_to(np.asarray(upper, float), x.shape)
    hit = np.flatnonzero((x - lo <= atol) | (hi - x <= atol))
    return [names[i] if names is not None else int(i) for i in hit]


class _BudgetReached(Exception):
    """Raised instead of an evaluation beyond the budget (scipy's simplex may ask for a few more)."""


class _Tracker:
    """Counts evaluations, keeps the best point and drives a progress bar."""

    def __init__(self, objective, max_evaluations, progress, desc):
        self.objective = objective
        self.limit = max_evaluations
        self.n = 0
        self.best_x = None
        self.best = -math.inf
        self.history = []
        self.bar = None
        if progress:
            self.bar = progress_bar(total=max_evaluations, desc=desc, unit="sim")

    def __call__(self, x):
        if self.n >= self.limit:
            raise _BudgetReached
        return self.record(np.asarray(x, float), float(self.objective(np.asarray(x, float))))

    def record(self, x, value):
        self.n += 1
        if value > self.best:
            self.best, self.best_x = value, np.array(x, float)
        self.history.append((self.n, self.best))
        if self.bar is not None:
            self.bar.update(1)
            self.bar.set_postfix(best=f"{self.best:.4f}")
        return value

    def batch(self, xs, executor, nthread=None):
        """Evaluate a population (in parallel on ``executor``, or as one threaded rollout), recorded in order."""
        from leglab.util.parallel import pmap
        xs = [np.asarray(x, float) for x in xs]
        if executor == "rollout":
            values = self.objective.batch(xs, nthread=nthread)
        else:
            values = pmap(self.objective, xs, executor)
        return [self.record(x, v) for x, v in zip(xs, values)]

    def close(self):
        if self.bar is not None:
            self.bar.close()


def maximize(objective: Callable[[np.ndarray], float], x0: np.ndarray, *, method: str = "nelder-mead",
             max_evaluations: int = 400, initial_step: float | None = 0.02, xatol: float = 1e-4, fatol: float = 1e-6,
             seed: int = 0, progress: bool = True, desc: str = "optimise", executor: object = "serial",
             max_workers: int | None = None, popsize: int | None = None,
             bounds: tuple | None = None) -> OptimizationResult:
    """Maximise ``objective`` from ``x0``.

    ``nelder-mead``: scipy's simplex (Lagarias et al. 1998, the thesis's fmins) with an initial simplex of
    ``initial_step`` around x0 (sequential).  ``cma``: CMA-ES from the ``cma`` package with sigma0 =
    ``initial_step``.  Results do not depend on the executor.  CMA-ES draws from its own stream seeded by ``seed``,
    never from (or into) numpy's global RNG.

    Args:
        objective: f(x) -> value, larger is better (picklable for a process pool; with a ``batch`` method for
            ``executor="rollout"``).
        x0: the start.
        method: one of :data:`METHODS`.
        max_evaluations: a hard budget of objective evaluations.
        initial_step: simplex size (Nelder-Mead) or sigma0 (CMA-ES); None with Nelder-Mead: MATLAB fmins' initial
            simplex (each non-zero coordinate +5 %, a zero one +0.00025; Lagarias et al. 1998, scipy's default).
        xatol, fatol: Nelder-Mead's and CMA-ES's convergence tolerances.
        seed: CMA-ES seed.
        progress: show a progress bar.
        desc: the progress bar's label.
        executor: where CMA-ES populations run (:mod:`leglab.util.parallel`), or ``"rollout"`` for the objective's
            ``batch``.
        max_workers: pool size / threads.
        popsize: CMA-ES population size; None for the package's default.
        bounds: ``(lower, upper)`` box (scalars or arrays): CMA-ES samples inside it (the ``cma`` package's
            boundary handling), Nelder-Mead clips its simplex to it (scipy's ``bounds``); None: unbounded.

    Returns:
        An :class:`OptimizationResult` (``x``, ``value``, ``n_evaluations``, ``history``, ``message``); the model's
        optimiser fills ``best`` and its reports.
    """
    x0 = np.asarray(x0, float)
    if not np.all(np.isfinite(x0)):
        raise ValueError(f"x0 = {x0.tolist()} must be finite")
    max_evaluations = number("max_evaluations", max_evaluations, 1, None, integer=True)
    choice("method", method, METHODS)
    track = _Tracker(objective, max_evaluations, progress, desc)
    try:
        if method == "nelder-mead":
            message = _nelder_mead(track, x0, max_evaluations, initial_step, xatol, fatol, bounds)
        else:
            message = _cma(track, objective, x0, max_evaluations, initial_step, xatol, seed, executor, max_workers,
                           popsize, bounds)
    finally:
        track.close()
    return OptimizationResult(track.best_x, track.best, track.n, method, track.history, message)


def _nelder_mead(track, x0, max_evaluations, initial_step, xatol, fatol, bounds) -> str:
    """scipy's Nelder-Mead on -objective from the simplex :func:`maximize` describes; returns its message."""
    from scipy.optimize import minimize
    if initial_step is None:  # fmins' (and scipy's) own simplex: +5 % of each non-zero coordinate, 0.00025
        simplex = np.vstack([x0] + [x0 + (0.05 * x0[i] if x0[i] != 0 else 0.00025) * e
                                    for i, e in enumerate(np.eye(x0.size))])
    else:
        simplex = np.vstack([x0] + [x0 + initial_step * e for e in np.eye(x0.size)])
    nm_bounds = None
    if bounds is not None:
        lo, hi = (np.broadcast_to(np.asarray(b, float), x0.shape) for b in bounds)
        # a vertex outside the box is reflected inside (scipy would clip it onto the bound, collapsing it)
        simplex = np.where(simplex > hi, 2 * x0 - simplex, simplex)
        simplex = np.where(simplex < lo, 2 * x0 - simplex, simplex)
        nm_bounds = list(zip(lo, hi))
    try:
        res = minimize(lambda x: -track(x), x0, method="Nelder-Mead", bounds=nm_bounds,
                       options=dict(maxfev=max_evaluations, xatol=xatol, fatol=fatol, initial_simplex=simplex))
        return str(res.message)
    except _BudgetReached:
        return f"evaluation budget of {max_evaluations} reached"


def _cma(track, objective, x0, max_evaluations, sigma0, xatol, seed, executor, max_workers, popsize, bounds) -> str:
    """CMA-ES (the ``cma`` package) on -objective, populations on ``executor``; returns its stop message."""
    try:
        import cma
    except ImportError as exc:  # pragma: no cover - cma is an optional dependency
        raise ImportError("method='cma' needs the 'cma' package: pip install cma") from exc
    # cma samples from numpy's global RNG by default, which anything else in the process (the objective,
    # another library's thread) can advance; a private stream with the same seed keeps runs reproducible
    # (the same numbers as np.random.seed(seed + 1) followed by np.random.randn).
    rng = np.random.RandomState(seed + 1)
    opts = {"seed": math.nan, "randn": rng.randn, "maxfevals": max_evaluations, "verbose": -9, "tolx": xatol}
    if popsize:
        opts["popsize"] = popsize
    if bounds is not None:
        opts["bounds"] = [np.broadcast_to(np.asarray(b, float), x0.shape).tolist() for b in bounds]
    es = cma.CMAEvolutionStrategy(x0, sigma0, opts)
    with _population_executor(objective, executor, max_workers) as ex:
        while not es.stop():
            xs = es.ask()
            remaining = max_evaluations - track.n
            if len(xs) > remaining:  # the budget is a hard limit: evaluate what it allows, then stop
                if remaining > 0:
                    track.batch(xs[:remaining], ex, nthread=max_workers)
                return f"evaluation budget of {max_evaluations} reached"
            es.tell(xs, [-v for v in track.batch(xs, ex, nthread=max_workers)])
    return str(es.stop())


def _population_executor(objective, executor, max_workers):
    """Where CMA-ES populations run: ``"rollout"`` (the objective's own ``batch``) or an executor context."""
    from leglab.util.parallel import executor_context
    if executor == "rollout":
        if not hasattr(objective, "batch"):
            raise ValueError("executor='rollout' needs an objective with a batch() method")
        return contextlib.nullcontext("rollout")
    return executor_context(executor, max_workers)


def multistart(objective: Callable[[np.ndarray], float], lower: np.ndarray, upper: np.ndarray, *, n_starts: int = 6,
               evaluations_per_start: int = 3000, polish_evaluations: int = 600, sigma0: float = 0.3,
               popsize: int | None = None, seed: int = 0, progress: bool = True, desc: str = "global search",
               executor: object = "serial", max_workers: int | None = None, tol: float = AGREEMENT_TOL,
               starts: Sequence[np.ndarray] | None = None) -> OptimizationResult:
    """Global maximisation in a box: independent CMA-ES runs from random starts, each polished by Nelder-Mead.

    Start ``i`` draws its point uniformly in the box and its CMA-ES stream from ``seed + i`` (so runs are
    reproducible and the starts independent); CMA-ES (sigma0 = ``sigma0`` x the box width, boundary handling of the
    ``cma`` package) is followed by a bounded Nelder-Mead polish from its best point.  The result is the best of
    all starts; ``starts`` lists every start's ``(value, x)`` and ``agreeing`` counts those within ``tol`` of the best
    -- an optimum is trusted when several independent starts find it.

    Args:
        objective: f(x) -> value, larger is better (with ``batch`` for ``executor="rollout"``).
        lower, upper: the box.
        n_starts: independent starts (>= 1).
        evaluations_per_start: CMA-ES budget of each start.
        polish_evaluations: Nelder-Mead budget of each start's polish (0: none).
        sigma0: CMA-ES initial step as a fraction of the box width.
        popsize: CMA-ES population size; None for the package's default.
        seed: base seed.
        progress: show one progress bar over all starts.
        desc: the progress bar's label.
        executor, max_workers: where CMA-ES populations run (as :func:`maximize`).
        tol: how close to the best value a start must come to agree with it.
        starts: explicit start points instead of random ones (their number replaces ``n_starts``).

    Returns:
        An :class:`OptimizationResult` (``method="multistart"``) with ``starts`` and ``agreeing`` filled.
    """
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    if lower.shape != upper.shape or lower.ndim != 1 or not np.all(upper > lower):
        raise ValueError(f"lower = {lower.tolist()}, upper = {upper.tolist()}: need 1-d boxes with upper > lower")
    n_starts = number("n_starts", n_starts, 1, 1000, integer=True)
    evaluations_per_start = number("evaluations_per_start", evaluations_per_start, 10, None, integer=True)
    polish_evaluations = number("polish_evaluations", polish_evaluations, 0, None, integer=True)
    sigma0 = number("sigma0", sigma0, 0.0, 1.0, lo_open=True)
    width = upper - lower
    if starts is None:
        points = [lower + width * np.random.default_rng([seed, i]).random(lower.size) for i in range(n_starts)]
    else:
        points = [np.clip(np.asarray(x, float), lower, upper) for x in starts]
    bar = None
    if progress:
        bar = progress_bar(total=len(points) * (evaluations_per_start + polish_evaluations), desc=desc, unit="sim")
    counted = _Counted(objective, bar)
    found, history, n = [], [], 0
    try:
        for i, x0 in enumerate(points):
            # CMA-ES works in box-width units so one sigma fits every coordinate
            scaled = _Scaled(counted, lower, width)
            res = maximize(scaled, (x0 - lower) / width, method="cma", max_evaluations=evaluations_per_start,
                           initial_step=sigma0, seed=seed + i, progress=False, executor=executor,
                           max_workers=max_workers, popsize=popsize, bounds=(0.0, 1.0), xatol=1e-9)
            best_x, best_v, n_i = lower + width * res.x, res.value, res.n_evaluations
            if polish_evaluations:
                pol = maximize(counted, best_x, method="nelder-mead", max_evaluations=polish_evaluations,
                               initial_step=0.002, progress=False, bounds=(lower, upper), xatol=1e-7, fatol=1e-9)
                n_i += pol.n_evaluations
                if pol.value > best_v:
                    best_x, best_v = pol.x, pol.value
            n += n_i
            found.append((float(best_v), np.asarray(best_x, float)))
            history.append((n, max(v for v, _ in found)))
            if bar is not None:
                bar.set_postfix(best=f"{history[-1][1]:.4f}", start=f"{i + 1}/{len(points)}")
    finally:
        if bar is not None:
            bar.close()
    best_v, best_x = max(found, key=lambda t: t[0])
    agreeing = sum(1 for v, _ in found if best_v - v <= tol)
    out = OptimizationResult(best_x, best_v, n, "multistart", history,
                             f"{agreeing} of {len(found)} starts within {tol:g} of the best")
    out.starts = found
    out.agreeing = agreeing
    return out


class _Counted:
    """The objective, with one progress bar across the searches of :func:`multistart` (picklable)."""

    def __init__(self, objective, bar):
        self.objective, self.bar = objective, bar

    def __getstate__(self):
        return {"objective": self.objective, "bar": None}

    def __call__(self, x):
        v = self.objective(x)
        if self.bar is not None:
            self.bar.update(1)
        return v

    def batch(self, xs, nthread=None):
        vs = self.objective.batch(xs, nthread=nthread)
        if self.bar is not None:
            self.bar.update(len(vs))
        return vs


class _Scaled:
    """``objective(lower + width * y)``: the search in box-width units (picklable)."""

    def __init__(self, objective, lower, width):
        self.objective, self.lower, self.width = objective, lower, width

    def __call__(self, y):
        return self.objective(self.lower + self.width * np.asarray(y, float))

    def batch(self, ys, nthread=None):
        return self.objective.batch([self.lower + self.width * np.asarray(y, float) for y in ys], nthread=nthread)
