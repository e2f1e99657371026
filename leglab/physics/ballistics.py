"""Take-off and flight: the formulas every jump model shares, in one place.

Compiled (numba) so that the planar twin's jump loop uses the very same code as the Python models; called from
Python they return the same bits as plain Python arithmetic (IEEE double, no fast-math).
"""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def jump_distance(x_e: float, y_e: float, vx: float, vy: float, g: float) -> float:
    """Ballistic jump distance from the take-off point (thesis ch. IV Eq. A10).

    Args:
        x_e: horizontal COM position relative to the take-off point (m).
        y_e: COM height at take-off (m), landing at height 0.
        vx, vy: COM velocity at take-off (m/s), y up.
        g: gravitational acceleration (m/s², positive).

    Returns:
        The horizontal distance (m) from the take-off point to where the COM reaches height 0.
    """
    return vx / g * (vy + math.sqrt(vy * vy + 2.0 * g * y_e)) + x_e


def forward_distance(x_e: float, y_e: float, vx: float, vy: float, g: float) -> float | None:
    """The jump distance of a forward jump.

    Args:
        x_e, y_e, vx, vy, g: as :func:`jump_distance`.

    Returns:
        The distance (m) of :func:`jump_distance`, or None where there is no forward jump: the COM leaves backwards
        (v_x <= 0) or lands behind the take-off point (a negative distance is not a jump).
    """
    d = float(jump_distance(x_e, y_e, vx, vy, g))
    return d if vx > 0.0 and d >= 0.0 and math.isfinite(d) else None


def no_forward_jump(vx: float, vy: float) -> str:
    """The outcome text of a take-off without a forward jump (take-off velocity angle in degrees)."""
    return f"no forward jump: the COM leaves at {math.degrees(math.atan2(vy, vx)):.1f}° to the horizontal"


@njit(cache=True)
def apex_height(y: float, vy: float, g: float) -> float:
    """Apex height of the COM after take-off, y + max(v_y, 0)^2 / (2 g) (VSB §8, squat jump objective).

    Args:
        y: COM height at take-off (m).
        vy: vertical COM velocity at take-off (m/s); a falling COM keeps its height.
        g: gravitational acceleration (m/s², positive).

    Returns:
        The apex height (m).
    """
    return y + max(vy, 0.0) ** 2 / (2 * g)
