"""The passive and active peaks of a vertical ground reaction force (thesis ch. II and ch. V definitions).

A definition, not an analysis of one model: the spring-mass models fill their results with it and
:mod:`leglab.analysis` uses it for every model.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: thesis ch. V Results: "a first high force peak ... within the first 30 - 40 ms" -- the long jumper's passive peak
#: is the largest local maximum of F_Y up to this time (s)
PASSIVE_PEAK_UNTIL = 0.040

#: the active peak is a peak only if it rises above the local minimum before it by at least this fraction of its own
#: value.  The thesis's test of separated peaks is that "a local minimum" lies between them (ch. IV Results, "the two
#: peaks were not separated by a local minimum"), and it calls them "clearly separated" (ch. II, ch. V Introduction);
#: a rise below 10 % is within the precision of every force the thesis states "about" (leglab.studies.scoring.ABOUT:
#: two-figure rounding), so it cannot be told from a plateau at the thesis's precision.  A convention, written down
#: once; every result reports the rise itself (``Peak.rise``), so another threshold can be applied to it.
ACTIVE_PEAK_MIN_RISE = 0.10


@dataclass
class Peak:
    """A force peak: value (N) and time (s); both None where the trace has no such peak.  ``rise``: for an active
    peak, (value - the local minimum before it) / value, also where it is too small to count (then value and time are
    None); None otherwise."""

    value: float | None
    time: float | None
    rise: float | None = None



def grf_peaks(t: np.ndarray, fy: np.ndarray, t_contact: float, passive_window: float = 0.5,
              passive_until: float | None = None) -> tuple[Peak, Peak]:
    """Passive and active peaks of the vertical GRF (thesis ch. II, ch. V Results).

    Passive: the first local maximum within ``passive_window`` * t_C, or, with ``passive_until``, the largest
    local maximum up to that time (thesis ch. V: "a first high force peak ... within the first 30 - 40 ms"; with a
    heel strike after the ball's impact the GRF has two early humps).  Active: the largest value after the local
    minimum that follows it, if it rises above that minimum by :data:`ACTIVE_PEAK_MIN_RISE` of its value (else None,
    with the rise reported).  With a single hump the passive peak is None and the active peak is the maximum; with
    ``passive_until``, a GRF that only decays after its passive peak has no active peak (None).

    Args:
        t: sample times (s).
        fy: vertical GRF (N) at ``t``.
        t_contact: the contact time (s); later samples are ignored.
        passive_window: fraction of the contact time searched for the passive peak.
        passive_until: search the passive peak up to this time (s) instead.

    Returns:
        (passive, active) peaks.
    """
    t, fy = np.asarray(t), np.asarray(fy)
    stance = t <= t_contact
    t, fy = t[stance], fy[stance]
    if fy.size < 5:
        return Peak(None, None), Peak(None, None)
    interior = np.flatnonzero((fy[1:-1] > fy[:-2]) & (fy[1:-1] >= fy[2:])) + 1
    if passive_until is None:
        early = interior[t[interior] <= passive_window * t_contact]
    else:
        early = interior[t[interior] <= passive_until]
        early = early[np.argsort(-fy[early], kind="stable")]  # the largest first
    k_max = int(np.argmax(fy))
    if early.size == 0 or early[0] == k_max and not np.any(fy[k_max + 1:] > 0.0):
        return Peak(None, None), Peak(float(fy[k_max]), float(t[k_max]))
    kp = int(early[0])
    minima = np.flatnonzero((fy[kp + 1:-1] < fy[kp:-2]) & (fy[kp + 1:-1] <= fy[kp + 2:])) + kp + 1
    if minima.size == 0:
        if passive_until is not None:
            return Peak(float(fy[kp]), float(t[kp])), Peak(None, None)
        return Peak(None, None), Peak(float(fy[k_max]), float(t[k_max]))
    km = int(minima[0])
    ka = km + int(np.argmax(fy[km:]))
    low = float(np.min(fy[kp:ka + 1]))  # the deepest point between the two peaks
    rise = float((fy[ka] - low) / fy[ka]) if fy[ka] > 0.0 else 0.0
    if rise < ACTIVE_PEAK_MIN_RISE:  # a bump on a decaying plateau is not a second peak
        return Peak(float(fy[kp]), float(t[kp])), Peak(None, None, rise)
    return Peak(float(fy[kp]), float(t[kp])), Peak(float(fy[ka]), float(t[ka]), rise)
