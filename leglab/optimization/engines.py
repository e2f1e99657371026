"""The batch engines of the long jumper by name: the one place a search learns which engines exist.

Every engine implements :class:`~leglab.results.BatchEngine` (``jumper``, ``outcomes(onset_rows, nthread)`` and
``record(onsets)`` -- a recorded jump with ``t``, ``grf``, ``contact_time`` and ``distance``); a new one plugs in by
adding its class to :data:`ENGINES` (or by passing an instance wherever an engine name is taken).
"""
from __future__ import annotations

from leglab.jumpers.longjump.batch import MujocoBatch
from leglab.jumpers.longjump.warp_batch import WarpBatch
from leglab.physics.longjumper import LongJumper
from leglab.twins.planar import PlanarTwin
from leglab.util.validate import ArgumentError, choice

#: engine name -> class: ``"mujoco"`` the MJCF model (threaded rollout), ``"planar"`` the compiled planar twin,
#: ``"warp"`` the MJCF model on MuJoCo Warp (one world per onset set, float32; needs the ``warp`` extra)
ENGINES = {"mujoco": MujocoBatch, "planar": PlanarTwin, "warp": WarpBatch}
#: the engine every optimum is re-simulated in (the package's reference: MuJoCo itself)
REFERENCE = "mujoco"


def make(engine: str | object, jumper: LongJumper) -> object:
    """The engine of a jumper.

    Args:
        engine: a name of :data:`ENGINES`, or an engine object (which must be of this jumper).
        jumper: the long jumper.

    Returns:
        A :class:`~leglab.results.BatchEngine`.
    """
    if isinstance(engine, str):
        return ENGINES[choice("engine", engine, ENGINES)](jumper)
    if not (hasattr(engine, "outcomes") and getattr(engine, "jumper", None) == jumper):
        raise ArgumentError(f"engine = {engine!r}: expected one of {list(ENGINES)} or a BatchEngine of this jumper")
    return engine


def name_of(engine: object) -> str:
    """The registered name of an engine object (its class name if it is not registered)."""
    return next((k for k, cls in ENGINES.items() if type(engine) is cls), type(engine).__name__)
