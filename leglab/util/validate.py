"""Argument checks shared by the models and the command line: one message style for every bad value.

Every check names the argument, shows the value and states the valid range, and raises ``TypeError`` for a
value of the wrong type (booleans and strings are not numbers) and ``ValueError`` for one out of range.
"""
from __future__ import annotations

import math
from numbers import Integral, Real


def _range(lo, hi, lo_open, hi_open) -> str:
    left = "(" if lo_open or lo is None else "["
    right = ")" if hi_open or hi is None else "]"
    return f"{left}{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}{right}"


def number(name: str, value, lo=None, hi=None, *, lo_open: bool = False, hi_open: bool = False,
           integer: bool = False) -> float | int:
    """``value`` as a float (or int with ``integer``) if it is a finite number within the range, else raise."""
    kind = "an integer" if integer else "a number"
    ok_type = isinstance(value, Integral if integer else Real) and not isinstance(value, bool)
    if not ok_type:
        raise TypeError(f"{name} = {value!r} is not {kind}; expected {kind} in {_range(lo, hi, lo_open, hi_open)}")
    v = int(value) if integer else float(value)
    if not math.isfinite(v) or (lo is not None and (v <= lo if lo_open else v < lo)) or \
            (hi is not None and (v >= hi if hi_open else v > hi)):
        raise ValueError(f"{name} = {value!r} is out of range; expected {kind} in {_range(lo, hi, lo_open, hi_open)}")
    return v


def flag(name: str, value) -> bool:
    """``value`` if it is a bool, else raise (``"no"`` is not False)."""
    if not isinstance(value, bool):
        raise TypeError(f"{name} = {value!r} is not a boolean; expected True or False")
    return value


def choice(name: str, value, options) -> str:
    """``value`` if it is one of ``options``, else raise naming them."""
    options = list(options)
    try:
        known = value in options and not isinstance(value, bool)
    except TypeError:  # unhashable values are not names
        known = False
    if not known:
        raise ValueError(f"{name} = {value!r} is unknown; expected one of {options}")
    return value
