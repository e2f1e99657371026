"""Switch-time optimisation shared by the jump models: Nelder-Mead (as the thesis, ch. V) or CMA-ES.

Model details stay in the model modules; this module sees an objective ``f(onsets_vector) -> float``
(larger is better) and returns the best vector with its history.
"""
from __future__ import annotations

import contextlib
import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from leglab.util.validate import choice, number

#: the search methods :func:`maximize` offers
METHODS = ("nelder-mead", "cma")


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
            from tqdm import tqdm
            self.bar = tqdm(total=max_evaluations, desc=desc, unit="sim", file=sys.stderr, leave=True)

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
             max_evaluations: int = 400, initial_step: float = 0.02, xatol: float = 1e-4, fatol: float = 1e-6,
             seed: int = 0, progress: bool = True, desc: str = "optimise", executor: object = "serial",
             max_workers: int | None = None, popsize: int | None = None) -> OptimizationResult:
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
        initial_step: simplex size (Nelder-Mead) or sigma0 (CMA-ES).
        xatol, fatol: Nelder-Mead's and CMA-ES's convergence tolerances.
        seed: CMA-ES seed.
        progress: show a progress bar.
        desc: the progress bar's label.
        executor: where CMA-ES populations run (:mod:`leglab.util.parallel`), or ``"rollout"`` for the objective's
            ``batch``.
        max_workers: pool size / threads.
        popsize: CMA-ES population size; None for the package's default.

    Returns:
        An :class:`OptimizationResult` (``x``, ``value``, ``n_evaluations``, ``history``, ``message``); the model's
        optimiser fills ``best`` and its reports.
    """
    x0 = np.asarray(x0, float)
    if not np.all(np.isfinite(x0)):
        raise ValueError(f"x0 = {x0.tolist()} must be finite")
    max_evaluations = number("max_evaluations", max_evaluations, 1, None, integer=True)
    track = _Tracker(objective, max_evaluations, progress, desc)
    try:
        if method == "nelder-mead":
            from scipy.optimize import minimize
            simplex = np.vstack([x0] + [x0 + initial_step * e for e in np.eye(x0.size)])
            try:
                res = minimize(lambda x: -track(x), x0, method="Nelder-Mead",
                               options=dict(maxfev=max_evaluations, xatol=xatol, fatol=fatol, initial_simplex=simplex))
                message = str(res.message)
            except _BudgetReached:
                message = f"evaluation budget of {max_evaluations} reached"
        elif method == "cma":
            try:
                import cma
            except ImportError as exc:  # pragma: no cover - cma is an optional dependency
                raise ImportError("method='cma' needs the 'cma' package: pip install cma") from exc
            from leglab.util.parallel import executor_context
            # cma samples from numpy's global RNG by default, which anything else in the process (the objective,
            # another library's thread) can advance; a private stream with the same seed keeps runs reproducible
            # (the same numbers as np.random.seed(seed + 1) followed by np.random.randn).
            rng = np.random.RandomState(seed + 1)
            opts = {"seed": math.nan, "randn": rng.randn, "maxfevals": max_evaluations, "verbose": -9, "tolx": xatol}
            if popsize:
                opts["popsize"] = popsize
            es = cma.CMAEvolutionStrategy(x0, initial_step, opts)
            if executor == "rollout":
                if not hasattr(objective, "batch"):
                    raise ValueError("executor='rollout' needs an objective with a batch() method")
                ctx = contextlib.nullcontext("rollout")
            else:
                ctx = executor_context(executor, max_workers)
            message = ""
            with ctx as ex:
                while not es.stop():
                    xs = es.ask()
                    remaining = max_evaluations - track.n
                    if len(xs) > remaining:  # the budget is a hard limit: evaluate what it allows, then stop
                        if remaining > 0:
                            track.batch(xs[:remaining], ex, nthread=max_workers)
                        message = f"evaluation budget of {max_evaluations} reached"
                        break
                    es.tell(xs, [-v for v in track.batch(xs, ex, nthread=max_workers)])
            message = message or str(es.stop())
        else:
            choice("method", method, METHODS)
    finally:
        track.close()
    return OptimizationResult(track.best_x, track.best, track.n, method, track.history, message)
