"""leglab's stored long-jump optima and the onset file format (written by ``leglab optimize``)."""
from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from leglab.jumpers.longjump.model import MODEL
from leglab.physics.longjumper import (  # noqa: F401  (re-exported: the stored optima are long-jumper inputs)
    DATA,
    OPTIMUM_FILE,
    OPTIMUM_FILE_WOBBLING,
    OPTIMUM_KINDS,
    check_longjump_onsets,
    optimum_file,
    stored_optimum,
)
from leglab.physics.stimulation import read_onset_file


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
