"""leglab's stored optima of the ch. V long jumper (package data written by ``leglab optimize``): where they live and
how they are read (with the long jumper's onset check)."""
from __future__ import annotations

from pathlib import Path

from leglab.physics.stimulation import check_longjump_onsets, read_onset_file
from leglab.util.validate import choice

DATA = Path(__file__).resolve().parents[1] / "data"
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
    return read_onset_file(optimum_file(wobbling, kind), check_longjump_onsets)

