"""leglab's stored long-jump optima and the onset file format (written by ``leglab optimize``)."""
from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path

from leglab.jumpers.longjump.model import MODEL
from leglab.jumpers.longjump.touchdown import check_longjump_onsets

OPTIMUM_FILE = Path(__file__).resolve().parents[2] / "data" / "longjump_optimum.json"
OPTIMUM_FILE_WOBBLING = Path(__file__).resolve().parents[2] / "data" / "longjump_optimum_wobbling.json"


def optimum_file(wobbling: bool = False) -> Path:
    """Where leglab's stored optimum of the rigid (or wobbling-mass) long jumper lives.

    Args:
        wobbling: the wobbling-mass model's optimum.

    Returns:
        The JSON file inside the package.
    """
    return OPTIMUM_FILE_WOBBLING if wobbling else OPTIMUM_FILE


def stored_optimum(wobbling: bool = False) -> dict:
    """leglab's optimised onsets of the rigid or wobbling-mass model, shipped with the package
    (``scripts/optimize_longjump.py`` made them; ``leglab optimize`` writes this format).

    Args:
        wobbling: the wobbling-mass model's optimum.

    Returns:
        muscle -> onset (s; negative = preactivation level).
    """
    return load_onsets(optimum_file(wobbling))


def load_onsets(path: str | os.PathLike) -> dict:
    """Read onsets from a JSON file written by :func:`save_onsets` (or a plain {muscle: value} object).

    Args:
        path: the JSON file.

    Returns:
        muscle -> onset (s), validated (:func:`check_longjump_onsets`).
    """
    from leglab.util.io import read_text
    path = Path(path)
    try:
        obj = json.loads(read_text(path, "onset file"))
    except json.JSONDecodeError as exc:
        raise ValueError(f"onset file {str(path)!r} is not valid JSON: {exc}") from None
    onsets = obj.get("onsets", obj) if isinstance(obj, dict) else obj
    try:
        return check_longjump_onsets(onsets)
    except ValueError as exc:
        raise ValueError(f"onset file {str(path)!r}: {exc}") from None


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
