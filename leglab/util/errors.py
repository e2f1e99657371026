"""Errors shared by leglab's engines (MuJoCo and the MuJoCo-free twins), defined once without MuJoCo."""
from __future__ import annotations


class SimulationDiverged(RuntimeError):
    """A state became NaN, infinite or left its physical range.

    Besides the message (time and variable), where the engine found a non-finite state: ``time`` (s), ``variable``
    (``(array name, index)``, e.g. ``("qvel", 3)``), ``value`` and ``state`` (copies of ``qpos``, ``qvel``, ``act``
    at that time), so a caller can check what was reported without parsing the text.  Several states usually turn
    NaN in the same step; which one is named first follows the check order and may change with MuJoCo's release.
    """

    def __init__(self, message: str, *, time: float | None = None, variable: tuple | None = None,
                 value: float | None = None, state: dict | None = None):
        super().__init__(message)
        self.time, self.variable, self.value, self.state = time, variable, value, state


class InfeasibleTouchdown(ValueError):
    """No touch-down muscle state exists for this stimulation: a preactivation needs an active state outside
    [q0, 1), or no CE length balances an MTC's force (the message names the MTC, its onset and why).

    Raised by the fibre state (:func:`leglab.physics.fibres.touchdown_fibres`) for a well-formed but infeasible
    stimulation, so a search can score it as an outcome; a bad argument raises ``ArgumentError`` instead.
    ``muscle`` is the MTC's name.
    """

    def __init__(self, message: str, *, muscle: str | None = None):
        super().__init__(message)
        self.muscle = muscle
