"""leglab's stored long-jump optima and the onset file format (written by ``leglab optimize``)."""
from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from leglab.jumpers.longjump.model import MODEL
from leglab.jumpers.longjump.touchdown import check_longjump_onsets
from leglab.physics.stimulation import read_onset_file

DATA = Path(__file__).resolve().parents[2] / "data"
OPTIMUM_FILE = DATA / "longjump_optimum.json"
OPTIMUM_FILE_WOBBLING = DATA / "longjump_optimum_wobbling.json"
#: the stored optima: ``"global"`` -- the best of many independent global searches (the default everywhere);
#: ``"thesis_procedure"`` -- Nelder-Mead with MATLAB fmins' defaults from the thesis's reported onsets, as ch. V ran it
OPTIMUM_KINDS = ("global", "thesis_procedure")


def optimum_file(wobbling: bool = False, kind: str = "global") -> Path:
    """Where leglab's stored optimum of the rigid (or wobbling-mass) long jumper lives.

    Args:
        wobbling: the wobbling-mass model's optimum.
        kind: one of :data:`OPTIMUM_KINDS`.

    Returns:
        The JSON file inside the package.
    """
    from leglab.util.validate import choice
    kind = choice("kind", kind, OPTIMUM_KINDS)
    if kind == "global":
        return OPTIMUM_FILE_WOBBLING if wobbling else OPTIMUM_FILE
    return DATA / f"longjump_thesis_procedure{'_wobbling' if wobbling else ''}.json"


def stored_optimum(wobbling: bool = False, kind: str = "global") -> dict:
    """leglab's optimised onsets of the rigid or wobbling-mass model, shipped with the package
    (``scripts/optimize_longjump.py`` made them; ``leglab optimize`` writes this format).

    Args:
        wobbling: the wobbling-mass model's optimum.
        kind: ``"global"`` (the best of independent global searches, several agreeing within 1 mm) or
            ``"thesis_procedure"`` (Nelder-Mead with fmins' defaults from the thesis's onsets); see
            :data:`OPTIMUM_KINDS`.

    Returns:
        muscle -> onset (s; negative = preactivation level).
    """
    return load_onsets(optimum_file(wobbling, kind))


def load_onsets(path: str | os.PathLike) -> dict:
    """Read onsets from a JSON file written by :func:`save_onsets` (or a plain {muscle: value} object).

    Args:
        path: the JSON file.

    Returns:
        muscle -> onset (s), validated (:func:`check_longjump_onsets`).
    """
    return read_onset_file(path, check_longjump_onsets)


def save_onsets(path: str | os.PathLike, onsets: Mapping[str, float], **info: object) -> Path:
    """Write onsets as JSON, atomically, with any further ``info`` (distance, method, ...).

    Args:
        path: the JSON file.
        onsets: muscle -> onset (s; negative = preactivation level).
        **info: further JSON-serialisable fields.

    Returns:
        The path written.
    """
    from leglab.util.io import write_json
    return write_json(path, {"model": MODEL, "onsets": check_longjump_onsets(onsets), **info})
