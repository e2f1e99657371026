"""What the long jumper's searches maximise: outcomes mapped to scores (in one place), the distance objective on
any batch engine, the passive-peak-bounded objective, and the scaled search variables.

Every engine returns :class:`~leglab.results.Outcome` values; :func:`score` is the only place they become numbers.
An argument bug (``ArgumentError``) is never an outcome: it raises through every objective.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from leglab.jumpers.longjump import MUSCLES
from leglab.optimization import engines
from leglab.physics.grf import PASSIVE_PEAK_UNTIL, grf_peaks
from leglab.physics.longjumper import LongJumper
from leglab.results import Outcome
from leglab.util.errors import InfeasibleTouchdown, SimulationDiverged
from leglab.util.validate import number

#: the score of a jump without a distance (no take-off, diverged, infeasible touch-down, backwards): below every jump
FAILED = -1.0
#: the score of such a jump in a passive-peak-bounded search: below every bound-violating jump too
FAILED_BOUNDED = -1e3
#: the measured passive peaks are 4-8 kN (thesis ch. V Fig. 2, experiment): the bound a constrained search may put
#: on the model's
MEASURED_PASSIVE_PEAK_MAX = 8000.0
#: s of onset time per unit of the search variable (u > 0): u in (0, 1] covers onsets up to 0.2 s, past every
#: take-off (contact 90-135 ms), so "switched on late" and "off during contact" are both inside the box
ONSET_SPAN = 0.2


def score(outcome: Outcome) -> float:
    """The distance (m) of a jump that has one, else :data:`FAILED`."""
    return FAILED if outcome.distance is None else float(outcome.distance)


class DistanceObjective:
    """Jump distance as a function of the six onsets (clipped to [-1, 1] s), scored by :func:`score`.

    ``engine``: a name of :data:`leglab.optimization.engines.ENGINES` (``"mujoco"``, ``"planar"``) or an engine
    object of this jumper.  Picklable (an engine builds its model in each process on first use); every evaluation
    starts from the touch-down state, so the value depends neither on history nor on the executor.
    """

    def __init__(self, jumper: LongJumper | None = None, engine: str | object = "mujoco"):
        """The distance objective of one jumper on one engine.

        Args:
            jumper: the long jumper; None for the default one.
            engine: the engine's name or an engine object.
        """
        self.jumper = LongJumper() if jumper is None else jumper
        self.engine = engines.make(engine, self.jumper)

    @staticmethod
    def rows(xs) -> np.ndarray:
        """Onset vectors (order SOL, GAS, VAS, RF, GLM, HAM) as rows, clipped to the search box [-1, 1] s."""
        return np.clip(np.asarray(xs, float).reshape(-1, len(MUSCLES)), -1.0, 1.0)

    def outcomes(self, xs, nthread: int | None = None) -> list:
        """The outcome of each onset vector (clipped to [-1, 1] s)."""
        return self.engine.outcomes(self.rows(xs), nthread)

    def batch(self, xs: Sequence[np.ndarray], nthread: int | None = None) -> list:
        """Scores of a population, the engine's batch; the same values as calls.

        Args:
            xs: onset vectors (order SOL, GAS, VAS, RF, GLM, HAM), clipped to [-1, 1] s.
            nthread: threads (default all cores).

        Returns:
            The score of each (:func:`score`).
        """
        return [score(o) for o in self.outcomes(xs, nthread)]

    def __call__(self, x: np.ndarray) -> float:
        """The score of one onset vector.

        Args:
            x: onsets (s; order SOL, GAS, VAS, RF, GLM, HAM), clipped to [-1, 1].

        Returns:
            The jump distance (m); :data:`FAILED` for a jump without one.
        """
        return score(self.outcomes(x, 1)[0])


class PassivePeakLimited:
    """The jump distance with the passive GRF peak bounded: an exterior-penalty objective on a recorded jump.

    The passive peak is the one the scorecard reports (:func:`leglab.physics.grf.grf_peaks` up to
    :data:`~leglab.physics.grf.PASSIVE_PEAK_UNTIL`); a GRF with no separate early hump is bounded by its largest
    value in that window.  A jump within ``limit`` scores its distance; one above scores ``-1 - excess / 1 kN``; one
    without a distance :data:`FAILED_BOUNDED`, below both, so a ranking search (CMA-ES) is drawn to the feasible side.
    Picklable.
    """

    def __init__(self, distance: DistanceObjective, limit: float = MEASURED_PASSIVE_PEAK_MAX):
        self.distance = distance
        self.limit = number("limit (N)", limit, 0.0, None, lo_open=True)

    def peak_and_distance(self, x) -> tuple:
        """(passive peak N, distance m) of one onset vector (order MUSCLES); (nan, None) without a distance."""
        onsets = dict(zip(MUSCLES, self.distance.rows(x)[0].tolist()))
        try:
            r = self.distance.engine.record(onsets)
        except (InfeasibleTouchdown, SimulationDiverged):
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
            return FAILED_BOUNDED
        return float(d) if peak <= self.limit else -1.0 - (peak - self.limit) / 1000.0

    def batch(self, xs, nthread: int | None = None) -> list:
        return [self(x) for x in xs]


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
    """An objective as a function of the scaled search variables (:func:`onsets_from_search`); picklable."""

    def __init__(self, objective, limits: Mapping[str, float]):
        self.objective, self.limits = objective, dict(limits)

    def _x(self, u):
        o = onsets_from_search(u, self.limits)
        return np.array([o[m] for m in MUSCLES])

    def __call__(self, u: np.ndarray) -> float:
        return self.objective(self._x(u))

    def batch(self, us, nthread: int | None = None) -> list:
        return self.objective.batch([self._x(u) for u in us], nthread=nthread)
