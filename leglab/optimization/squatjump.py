"""Stimulation search of the VSB squat jumper: the six switch times that maximise the apex height (VSB §8)."""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from leglab.jumpers.squatjump import MUSCLES, SquatJumper, SquatJumpRun, check_onsets
from leglab.optimization.search import OptimizationResult, maximize
from leglab.physics import params


def optimize(onsets0: Mapping[str, float] | None = None, *, variant: str = "casius2013", segments: int = 1,
             posture: str = "A", stim0: Mapping[str, float] | None = None, lce0: Mapping[str, float] | None = None,
             method: str = "nelder-mead", max_evaluations: int = 300, progress: bool = True,
             timestep: float | None = None) -> OptimizationResult:
    """Switch times that maximise the squat jump's apex height (VSB §8; Nelder-Mead, as the thesis did).

    Switch times are searched as |x| so they stay >= 0.

    Args:
        onsets0: start (muscle -> s); None for the Casius reference switch times.
        variant: muscle parameter variant (VSB §6).
        segments: VSB segment set 1 or 2.
        posture: initial posture ``"A"`` or ``"B"``.
        stim0: muscle -> initial STIM; None for the static equilibrium.
        lce0: muscle -> initial l_CE / l_CE,opt; None for the static equilibrium.
        method: ``"nelder-mead"`` or ``"cma"``.
        max_evaluations: simulations allowed.
        progress: show a progress bar.
        timestep: RK4 step (s); None for the default.

    Returns:
        An :class:`~leglab.optimization.search.OptimizationResult`: ``best`` the switch times (muscle -> s),
        ``value`` the apex height (m), ``n_evaluations``, ``history``.
    """
    if onsets0 is None:
        onsets0 = params.REFERENCE_INPUTS["casius2013"].onsets
    onsets0 = check_onsets(onsets0, MUSCLES)
    run = SquatJumpRun(SquatJumper.make(variant, segments, posture, stim0, lce0, t_end=0.6, timestep=timestep),
                       onsets0)

    def apex(x):
        run.set_onsets(dict(zip(MUSCLES, np.abs(np.asarray(x, float)).tolist())), checked=True)
        run.reset()
        h = run.run(stop_at_takeoff=True, fast=True).apex_height
        return -1.0 if h is None else h

    x0 = np.array([onsets0[m] for m in MUSCLES])
    res = maximize(apex, x0, method=method, max_evaluations=max_evaluations, initial_step=0.02, progress=progress,
                   desc="squat jump onsets")
    res.best = dict(zip(MUSCLES, np.abs(res.x).tolist()))
    return res
