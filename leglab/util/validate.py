"""Argument checks shared by every model, task and the command line: one message style for every bad value.

Every check names the argument, shows the value and states the valid range or the allowed names.  A bad value raises
:class:`ArgumentError`, which is both a ``ValueError`` and a ``TypeError`` (a value of the wrong type -- a boolean or a
string where a number belongs -- is caught either way).
"""
from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from numbers import Integral, Real


class ArgumentError(ValueError, TypeError):
    """A bad argument: out of range, of the wrong type, or not one of the allowed names."""


def _range(lo, hi, lo_open, hi_open) -> str:
    left = "(" if lo_open or lo is None else "["
    right = ")" if hi_open or hi is None else "]"
    return f"{left}{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}{right}"


def number(name: str, value: object, lo: float | None = None, hi: float | None = None, *, lo_open: bool = False,
           hi_open: bool = False, integer: bool = False, finite: bool = True, note: str = "") -> float | int:
    """Check a number against a range.

    Args:
        name: the argument's name as the user wrote it (with its unit, e.g. ``"timestep (s)"``).
        value: the value to check; booleans and strings are not numbers.
        lo, hi: the bounds (None: unbounded); closed unless ``lo_open`` / ``hi_open``.
        integer: require an integer (returned as int).
        finite: reject infinity (NaN is always rejected).
        note: text appended to the expected range (what the bound means).

    Returns:
        ``value`` as a float (an int with ``integer``).

    Raises:
        ArgumentError: naming ``name``, the value and the range.
    """
    kind = "an integer" if integer else "a number"
    expected = f"expected {kind} in {_range(lo, hi, lo_open, hi_open)}{note}"
    if isinstance(value, bool) or not isinstance(value, Integral if integer else Real):
        raise ArgumentError(f"{name} = {value!r} is not {kind}; {expected}")
    v = int(value) if integer else float(value)
    if math.isnan(v) or (finite and math.isinf(v)) or (lo is not None and (v <= lo if lo_open else v < lo)) or \
            (hi is not None and (v >= hi if hi_open else v > hi)):
        raise ArgumentError(f"{name} = {value!r} is out of range; {expected}")
    return v


def flag(name: str, value: object) -> bool:
    """``value`` if it is a bool (``"no"`` is not False), else raise :class:`ArgumentError`."""
    if not isinstance(value, bool):
        raise ArgumentError(f"{name} = {value!r} is not a boolean; expected True or False")
    return value


def choice(name: str, value: object, options: Iterable) -> object:
    """``value`` if it is one of ``options`` (a registry's names), else raise :class:`ArgumentError` naming them."""
    options = list(options)
    try:
        known = value in options and not isinstance(value, bool)
    except TypeError:  # unhashable values are not names
        known = False
    if not known:
        raise ArgumentError(f"{name} = {value!r} is unknown; expected one of {options}")
    return value


def keys(name: str, value: object, allowed: Iterable, *, required: bool = True, what: str = "value", key: str = "key") -> dict:
    """Check a mapping's keys.

    Args:
        name: the argument's name.
        value: the mapping to check.
        allowed: the keys it may have (in the order messages list them).
        required: every allowed key must be present.
        what: what the mapping's values are (e.g. ``"switch time"``).
        key: what the mapping's keys are (e.g. ``"muscle name"``).

    Returns:
        The mapping as a plain dict.

    Raises:
        ArgumentError: for a non-mapping, an unknown key or (with ``required``) a missing one.
    """
    allowed = list(allowed)
    if not isinstance(value, Mapping):
        raise ArgumentError(f"{name} must be a mapping of names to {what}s; got {type(value).__name__}")
    unknown = sorted(set(value) - set(allowed), key=str)
    if unknown:
        raise ArgumentError(f"{name}: unknown {key}(s) {unknown}; allowed: {allowed}")
    missing = [k for k in allowed if k not in value]
    if required and missing:
        raise ArgumentError(f"{name}: missing {what}(s) for {missing}; every one of {allowed} is required")
    return dict(value)


def overrides(name: str, defaults: Mapping, changes: Mapping | None) -> dict:
    """``defaults`` updated with ``changes`` (None for none), whose keys must all be known.

    Raises:
        ArgumentError: ``"<name> key 'x' is unknown"`` for a key not in ``defaults``.
    """
    if changes is not None and not isinstance(changes, Mapping):
        raise ArgumentError(f"{name} = {changes!r} must be a mapping of parameter names to values")
    out = dict(defaults)
    for key, v in (changes or {}).items():
        if key not in out:
            raise ArgumentError(f"{name} key {key!r} is unknown; expected some of {sorted(out)}")
        out[key] = v
    return out
