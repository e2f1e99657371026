"""The API reference builds from the docstrings without a warning and documents the public API."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def test_api_reference_builds(tmp_path):
    pytest.importorskip("pdoc")
    res = subprocess.run([sys.executable, str(ROOT / "scripts" / "build_api_docs.py"), "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=300, env={**os.environ, "MUJOCO_GL": "egl"})
    assert res.returncode == 0, res.stderr[-2000:]
    pages = {p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*.html")}
    for module in ("longjump", "planar", "squatjump", "muscle", "contact", "export", "render", "analysis",
                   "springmass", "threeseg", "twoseg", "tasks"):
        assert f"leglab/{module}.html" in pages
    longjump = (tmp_path / "leglab" / "longjump.html").read_text()
    for name in ("simulate", "optimize", "batch_distances", "LongJumpRun", "DistanceObjective"):
        assert f'id="{name}"' in longjump
    assert 'id="PlanarTwin"' in (tmp_path / "leglab" / "planar.html").read_text()
