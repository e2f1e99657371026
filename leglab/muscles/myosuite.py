"""MyoSuite's MJCF models (the ``myo-sim`` package, installed without its dependencies: requirements-models.lock)."""
from __future__ import annotations

from pathlib import Path

#: MyoSuite's elbow: one DoF, six muscles (``myo_sim/models/legacy/elbow``)
ELBOW = "legacy/elbow/myoelbow_1dof6muscles.xml"
INSTALL = "pip install --no-deps --require-hashes -r requirements-models.lock"


def root() -> Path:
    """The folder of MyoSuite's models; ImportError saying how to install them when myo-sim is missing."""
    try:
        import myo_sim
    except ImportError:
        raise ImportError(f"MyoSuite's models (myo-sim) are not installed; {INSTALL} (without --no-deps pip would "
                          "replace leglab's MuJoCo 4 by MuJoCo 3)") from None
    return Path(myo_sim.__file__).resolve().parent / "models"


def available() -> bool:
    try:
        root()
        return True
    except ImportError:
        return False


def path(relative: str = ELBOW) -> Path:
    """A MyoSuite model file by its path under ``myo_sim/models``."""
    p = root() / relative
    if not p.is_file():
        raise FileNotFoundError(f"MyoSuite has no model {relative!r} (looked in {root()})")
    return p


def legs_spec():
    """MyoSuite's legs (80 muscles, Rajagopal et al. 2016), composed by myo-sim's own builder (an MjSpec)."""
    import warnings
    root()
    from myo_sim.build import compose
    with warnings.catch_warnings():   # its composition warns about attaching with an empty prefix
        warnings.simplefilter("ignore")
        return compose.build_spec("myolegs")


def legs_model(timestep: float | None = None):
    """MyoSuite's legs as MuJoCo compiles them (their own muscles), at ``timestep`` (s; None: theirs, 2 ms)."""
    import warnings
    spec = legs_spec()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = spec.compile()
    if timestep is not None:
        model.opt.timestep = timestep
    return model
