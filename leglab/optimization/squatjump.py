"""Stimulation search of the VSB squat jumper: the six switch times that maximise the apex height (VSB §8)."""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from leglab.jumpers.squatjump import MUSCLES, SquatJumper, SquatJumpRun, check_onsets
from leglab.optimization.search import OptimizationResult, maximize
from leglab.physics import params
from leglab.util.validate import ArgumentError


def optimize(jumper: SquatJumper | None = None, start: Mapping[str, float] | None = None, *,
             method: str = "nelder-mead", budget: int = 300, progress: bool = True) -> OptimizationResult:
    """Switch times that maximise a squat jumper's apex height (VSB §8; Nelder-Mead, as the thesis did).

    Switch times are searched as |x| so they stay >= 0.

    Args:
        jumper: the squat jumper (:class:`~leglab.jumpers.squatjump.SquatJumper`); None for
            ``SquatJumper.make()`` (Casius 2013 parameters, posture A, the static equilibrium).
        start: the start (muscle -> s); None for the Casius reference switch times.
        method: ``"nelder-mead"`` or ``"cma"``.
        budget: simulations allowed.
        progress: show progress.

    Returns:
        An :class:`~leglab.optimization.search.OptimizationResult`: ``best`` the switch times (muscle -> s),
        ``value`` the apex height (m), ``n_evaluations``, ``history``.
    """
    jumper = SquatJumper.make() if jumper is None else jumper
    if not isinstance(jumper, SquatJumper):
        raise ArgumentError(f"optimize: jumper = {jumper!r} is not a SquatJumper")
    start = check_onsets(params.REFERENCE_INPUTS["casius2013"].onsets if start is None else start, MUSCLES)
    run = SquatJumpRun(jumper, start)

    def apex(x):
        run.set_onsets(dict(zip(MUSCLES, np.abs(np.asarray(x, float)).tolist())), checked=True)
        run.reset()
        h = run.run(stop_at_takeoff=True, fast=True).apex_height
        return -1.0 if h is None else h

    x0 = np.array([start[m] for m in MUSCLES])
    res = maximize(apex, x0, method=method, max_evaluations=budget, initial_step=0.02, progress=progress,
                   desc="squat jump onsets")
    res.best = dict(zip(MUSCLES, np.abs(res.x).tolist()))
    return res
