"""Take-off: when a contact ends and the state there -- one rule for every model, engine and task.

A jump takes off at the first sample after ``min_contact`` at which the vertical GRF is no longer positive
(:func:`took_off`).  A unilateral contact that lets go reads exactly 0 there, so the last sample carries no
slope: the crossing is extrapolated from the two samples before it (:func:`crossing_weight`, :func:`crossing`).
A force law that turns negative past take-off (a leg spring, ch. II) is interpolated inside its sign change
instead (:func:`sign_change_weight`).

The functions are compiled (numba) so the planar twin's jump loop runs the very same code as the MuJoCo runs, the
rollout batch and the tasks; called from Python they give the bits of plain IEEE arithmetic.
"""
from __future__ import annotations

import numpy as np
from numba import njit

#: s; take-off is searched after this (at touch-down the ball is at the surface: its force starts at 0)
MIN_CONTACT = 0.005


@njit(cache=True, nogil=True)
def took_off(t: float, fy: float, min_contact: float) -> bool:
    """The take-off test of one sample.

    Args:
        t: the sample's time (s) from touch-down.
        fy: its vertical ground reaction force (N).
        min_contact: time (s) before which no sample takes off.

    Returns:
        True at a sample past ``min_contact`` whose vertical force is no longer positive.
    """
    return t > min_contact and fy <= 0.0


@njit(cache=True, nogil=True)
def crossing_weight(f0: float, f1: float) -> float:
    """Take-off past a released contact: samples after ``f0`` at which the line through (0, f0), (1, f1) reaches
    zero, in (1, 2].

    Used where the sample after ``f1`` reads exactly 0 (a unilateral contact that let go, so the last sample
    carries no slope); a non-falling pair puts the crossing at that sample.

    Args:
        f0, f1: the vertical force (N) at the two samples before the first zero sample.

    Returns:
        The crossing as a fraction of samples after the ``f0`` sample.
    """
    return min(1.0 + (f1 / (f0 - f1) if f0 > f1 else 1.0), 2.0)


@njit(cache=True, nogil=True)
def sign_change_weight(f0: float, f1: float) -> float:
    """Take-off inside a sampled sign change: the fraction in [0, 1] of the step from ``f0 > 0`` to ``f1 <= 0`` at
    which the line through both reaches zero (a force law that is negative past take-off, e.g. a leg spring).

    Args:
        f0: the last positive force (N).
        f1: the first non-positive force (N).

    Returns:
        The crossing as a fraction of the step.
    """
    return f0 / (f0 - f1)


@njit(cache=True, nogil=True)
def lerp(a, b, w):
    """a + w (b - a): a value at weight ``w`` of the way from sample a to sample b (scalars or arrays)."""
    return a + w * (b - a)


def crossing(f0: float, f1: float, before: tuple, last: tuple) -> tuple:
    """The take-off values extrapolated from the two samples before the first sample with F_Y <= 0.

    Args:
        f0, f1: the vertical force (N) at those two samples.
        before, last: the values (time, COM, ...) at the two samples, in the same order.

    Returns:
        Each value at the crossing (:func:`crossing_weight`).
    """
    w = crossing_weight(f0, f1)
    return tuple(lerp(a, b, w) for a, b in zip(before, last))


def first_takeoff(t: np.ndarray, fy: np.ndarray, min_contact: float = MIN_CONTACT) -> int:
    """The take-off sample of a recorded series.

    Args:
        t: sample times (s).
        fy: vertical force (N) at each sample.
        min_contact: time (s) before which no sample takes off.

    Returns:
        The index of the first sample at which :func:`took_off` holds; -1 if none.
    """
    idx = np.flatnonzero((t > min_contact) & (fy <= 0.0))
    return int(idx[0]) if idx.size else -1


class TakeoffDetector:
    """The rule above fed one sample at a time (a stepped run or task): keeps the last two samples.

    ``push(t, fy, *values)`` returns True at the take-off sample; :attr:`state` then holds the values at the
    crossing (those of the take-off sample itself when fewer than two samples precede it, as the recorded runs).
    The first sample pushed never takes off: a run starts in contact.
    """

    def __init__(self, min_contact: float = MIN_CONTACT):
        self.min_contact = float(min_contact)
        self.reset()

    def reset(self) -> None:
        """Forget every sample (a new jump)."""
        self.state = None
        self.samples = 0
        self._hist = [None, None]   # (fy, values) of the two samples before the current one

    @property
    def done(self) -> bool:
        """True once take-off has been found."""
        return self.state is not None

    def push(self, t: float, fy: float, *values: object) -> bool:
        """Feed one sample.

        Args:
            t: the sample's time (s).
            fy: its vertical force (N).
            *values: what to report at take-off (time, COM, ...; arrays are copied).

        Returns:
            True if this sample is the take-off sample (only once per jump).
        """
        if self.state is not None:
            return False
        values = tuple(v.copy() if isinstance(v, np.ndarray) else v for v in values)
        if self.samples > 0 and took_off(t, fy, self.min_contact):
            h0, h1 = self._hist
            self.state = values if h0 is None else crossing(h0[0], h1[0], h0[1], h1[1])
            return True
        self._hist = [self._hist[1], (fy, values)]
        self.samples += 1
        return False
