"""Stimulation search of the VSB squat jumper: the six switch times that maximise the apex height (VSB §8)."""
from __future__ import annotations

import numpy as np

from leglab.jumpers.squatjump import MUSCLES, SquatJumpRun, SquatJumpSetup
from leglab.optimization.search import OptimizationResult, maximize
from leglab.physics import params


def optimize(onsets0=None, *, variant: str = "casius2013", segments: int = 1, posture: str = "A", stim0=None,
             lce0=None, method: str = "nelder-mead", max_evaluations: int = 300, progress: bool = True,
             timestep: float | None = None) -> OptimizationResult:
    """Switch times that maximise the apex height (Nelder-Mead, as the thesis did).

    Starts from ``onsets0`` (default: the Casius reference switch times).  Switch times are searched
    as |x| so they stay >= 0.

    Returns:
        An :class:`~leglab.optimization.search.OptimizationResult`: ``best`` the switch times (muscle -> s),
        ``value`` the apex height (m), ``n_evaluations``, ``history``.
    """
    if onsets0 is None:
        onsets0 = params.REFERENCE_INPUTS["casius2013"].onsets
    setup = SquatJumpSetup.make(onsets0, variant, segments, posture, stim0, lce0, t_end=0.6)
    run = SquatJumpRun(setup, timestep)

    def apex(x):
        run.set_onsets(dict(zip(MUSCLES, np.abs(np.asarray(x, float)).tolist())), checked=True)
        run.reset()
        h = run.run(stop_at_takeoff=True, fast=True).apex_height
        return -1.0 if h is None else h

    x0 = np.array([setup.onsets[m] for m in MUSCLES])
    res = maximize(apex, x0, method=method, max_evaluations=max_evaluations, initial_step=0.02, progress=progress,
                   desc="squat jump onsets")
    res.best = dict(zip(MUSCLES, np.abs(res.x).tolist()))
    return res
