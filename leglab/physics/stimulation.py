"""Bang-bang muscle stimulation: each MTC holds STIM0 until its switch time, then STIM = 1 (VSB §7).

Also the input checks shared by every model that takes switch times.
"""
from __future__ import annotations

import math
from numbers import Real
from typing import Mapping

import numpy as np


def check_onsets(onsets, muscles, *, allow_negative: bool = False, name: str = "onsets") -> dict:
    """Validate a mapping muscle -> switch time (s) and return it as a plain dict of floats."""
    if not isinstance(onsets, Mapping):
        raise ValueError(f"{name} must be a mapping of muscle name to switch time (s); got {type(onsets).__name__}")
    unknown = sorted(set(onsets) - set(muscles))
    if unknown:
        raise ValueError(f"{name}: unknown muscle name(s) {unknown}; allowed: {list(muscles)}")
    missing = [m for m in muscles if m not in onsets]
    if missing:
        raise ValueError(f"{name}: missing switch time(s) for {missing}; every one of {list(muscles)} is required")
    out = {}
    for m in muscles:
        v = onsets[m]
        if isinstance(v, bool) or not isinstance(v, Real):  # true is not 1.0 s, "0.1" is not a time
            raise ValueError(f"{name}[{m!r}] = {v!r} is not a number; expected a switch time in s")
        t = float(v)
        if not math.isfinite(t):
            raise ValueError(f"{name}[{m!r}] = {t!r}; expected a finite time in s")
        if t < 0 and not allow_negative:
            raise ValueError(f"{name}[{m!r}] = {t!r} s is negative; expected a switch time >= 0 s")
        out[m] = t
    return out


def check_levels(levels, muscles, name: str, *, low: float, high: float | None, low_open: bool = False) -> dict:
    """Validate a complete mapping muscle -> value within [low, high] (or (low, high] if ``low_open``)."""
    if not isinstance(levels, Mapping):
        raise ValueError(f"{name} must be a mapping of muscle name to value; got {type(levels).__name__}")
    unknown = sorted(set(levels) - set(muscles))
    missing = [m for m in muscles if m not in levels]
    if unknown or missing:
        raise ValueError(f"{name}: unknown {unknown}, missing {missing}; expected exactly {list(muscles)}")
    out = {}
    for m in muscles:
        if isinstance(levels[m], bool) or not isinstance(levels[m], Real):
            raise ValueError(f"{name}[{m!r}] = {levels[m]!r} is not a number")
        v = float(levels[m])
        bad_low = v <= low if low_open else v < low
        if not math.isfinite(v) or bad_low or (high is not None and v > high):
            rng = f"{'(' if low_open else '['}{low}, {high if high is not None else 'inf'}{']' if high is not None else ')'}"
            raise ValueError(f"{name}[{m!r}] = {v!r} is out of range; expected a value in {rng}")
        out[m] = v
    return out


def stim_at(t, onsets: np.ndarray, stim0: np.ndarray) -> np.ndarray:
    """STIM of each muscle at time t."""
    return np.where(t >= onsets, 1.0, stim0)


def stim_step_average(t0: float, dt: float, onsets: np.ndarray, stim0: np.ndarray) -> np.ndarray:
    """Mean STIM over [t0, t0 + dt]: a switch inside a step enters with its exact share of the step.

    Hatze's gamma' = m (STIM - gamma) is linear in STIM, so the step mean keeps the switch time
    exact to first order instead of rounding it to the step grid.
    """
    frac = np.clip((t0 + dt - onsets) / dt, 0.0, 1.0)
    return stim0 + (1.0 - stim0) * frac
