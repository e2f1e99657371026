"""Bang-bang muscle stimulation: each MTC holds STIM0 until its switch time, then STIM = 1 (VSB §7).

Also the input checks shared by every model that takes switch times.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from leglab.physics import params
from leglab.util.validate import keys, number


def check_onsets(onsets: Mapping[str, float], muscles: Sequence[str], *, allow_negative: bool = False,
                 name: str = "onsets") -> dict:
    """Validate a complete mapping muscle -> switch time (s).

    Args:
        onsets: muscle -> switch time (s) for every muscle in ``muscles``.
        muscles: the model's muscle names.
        allow_negative: accept negative values (the long jumper's preactivation levels).
        name: the argument's name in messages.

    Returns:
        A plain dict of floats in ``muscles`` order.

    Raises:
        ArgumentError: naming the muscle, the value and the valid range.
    """
    onsets = keys(name, onsets, muscles, what="switch time", key="muscle name")
    lo = None if allow_negative else 0.0
    note = "" if allow_negative else " s (a switch time is not negative)"
    return {m: number(f"{name}[{m!r}]", onsets[m], lo, None, note=note) for m in muscles}


def check_levels(levels: Mapping[str, float], muscles: Sequence[str], name: str, *, low: float,
                 high: float | None, low_open: bool = False) -> dict:
    """Validate a complete mapping muscle -> value within [low, high] (or (low, high] with ``low_open``).

    Args:
        levels: muscle -> value for every muscle in ``muscles``.
        muscles: the model's muscle names.
        name: the argument's name in messages.
        low, high: the range (``high`` None: unbounded).
        low_open: exclude ``low``.

    Returns:
        A plain dict of floats in ``muscles`` order.

    Raises:
        ArgumentError: naming the muscle, the value and the valid range.
    """
    levels = keys(name, levels, muscles, what="value", key="muscle name")
    return {m: number(f"{name}[{m!r}]", levels[m], low, high, lo_open=low_open) for m in muscles}


def stim_at(t, onsets: np.ndarray, stim0: np.ndarray) -> np.ndarray:
    """STIM of each muscle at time t."""
    return np.where(t >= onsets, 1.0, stim0)


def stim_step_average(t0: float, dt: float, onsets: np.ndarray, stim0: np.ndarray) -> np.ndarray:
    """Mean STIM over [t0, t0 + dt]: a switch inside a step enters with its exact share of the step.

    Hatze's gamma' = m (STIM - gamma) is linear in STIM, so the step mean keeps the switch time
    exact to first order instead of rounding it to the step grid.
    """
    with np.errstate(over="ignore"):   # a far-off onset overflows to +-inf, which the clip maps to 0 or 1
        frac = np.clip((t0 + dt - onsets) / dt, 0.0, 1.0)
    return stim0 + (1.0 - stim0) * frac


def read_onset_file(path, check=None) -> dict:
    """Onsets from a JSON onset file (``{"onsets": {...}, ...}`` as ``leglab optimize`` writes, or a plain
    {muscle: value} object): the one reader of the format.

    Args:
        path: the JSON file.
        check: the model's onset validator (muscle -> value dict in, validated dict out); None for
            :func:`check_onsets` over the six muscles (switch times >= 0).

    Returns:
        muscle -> onset (s), validated.

    Raises:
        ValueError: the file is missing, unreadable or not JSON, or its onsets are invalid (naming the file).
    """
    import json

    from leglab.util.io import read_text
    if check is None:
        check = lambda o: check_onsets(o, params.MUSCLES)
    text = read_text(path, "onset file")
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"onset file {str(path)!r} is not valid JSON: {exc}") from None
    except ValueError as exc:   # e.g. an integer of more digits than Python converts (a 5 MB number)
        raise ValueError(f"onset file {str(path)!r} holds a value that cannot be read as a number: "
                         f"{str(exc).split(';')[0]}") from None
    onsets = obj.get("onsets", obj) if isinstance(obj, dict) else obj
    try:
        return check(onsets)
    except ValueError as exc:
        raise ValueError(f"onset file {str(path)!r}: {exc}") from None


def check_longjump_onsets(onsets: Mapping[str, float]) -> dict:
    """Validate the long jumper's onsets: values >= 0 are switch times (s, STIM 0 -> 1), values in [-1, 0)
    preactivation levels N_PREACT = -onset (F_TD / F_MAX, ch. V).

    Args:
        onsets: muscle -> onset for all six muscles.

    Returns:
        A plain dict of floats in muscle order.

    Raises:
        ArgumentError: naming the muscle and its value.
    """
    out = check_onsets(onsets, params.MUSCLES, allow_negative=True)
    for m, v in out.items():
        number(f"onsets[{m!r}]", v, -1.0, None, note=" (a preactivation level N_PREACT = -onset is at most 1)")
    return out
