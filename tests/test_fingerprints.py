"""Bit fingerprints of every simulation path (scripts/fingerprints.py): refactors must not change a bit.

The stored file holds for the versions it names (the lock's mujoco, numpy, numba, scipy, dm-control); elsewhere the
test skips, saying which version differs.  Regenerate after a deliberate change of results, and say why in the
commit: ``python scripts/fingerprints.py --out tests/data/fingerprints.json``.
"""
import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
STORED = ROOT / "tests" / "data" / "fingerprints.json"


def _script():
    spec = importlib.util.spec_from_file_location("fingerprints", ROOT / "scripts" / "fingerprints.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.slow
def test_every_simulation_path_gives_the_stored_bits():
    fp = _script()
    stored = json.loads(STORED.read_text())
    now = fp.versions()
    other = {k: (v, now.get(k)) for k, v in stored["versions"].items() if now.get(k) != v}
    if other:
        pytest.skip(f"the stored bits hold for other versions: {other}")
    diffs = fp._diff(stored, {"versions": now, **fp.fingerprints()})
    assert diffs == [], "\n".join(diffs)


def test_the_comparison_names_what_differs():
    fp = _script()
    assert fp._diff({"a": {"b": "0x1p+0"}}, {"a": {"b": "0x1.8p+0"}}) == ["/a/b: stored 0x1p+0 != now 0x1.8p+0"]
    assert fp._diff({"a": 1}, {"a": 1, "c": 2}) == ["/c: only in new"]
