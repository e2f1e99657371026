"""The API reference builds from the docstrings without a warning and documents the public API."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.slow
def test_api_reference_builds(tmp_path):
    pytest.importorskip("pdoc")
    res = subprocess.run([sys.executable, str(ROOT / "scripts" / "build_api_docs.py"), "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=300, env={**os.environ, "MUJOCO_GL": "egl"})
    assert res.returncode == 0, res.stderr[-2000:]
    pages = {p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*.html")}
    for module in ("jumpers/longjump", "jumpers/squatjump", "jumpers/base", "twins/planar", "physics/muscle",
                   "physics/contact", "physics/ballistics", "outputs/export", "outputs/render", "analysis",
                   "analytic/springmass", "analytic/threeseg", "analytic/twoseg", "optimization/longjump", "results",
                   "tasks", "cli"):
        assert f"leglab/{module}.html" in pages, module
    longjump = (tmp_path / "leglab" / "jumpers" / "longjump.html").read_text()
    for name in ("simulate", "LongJumpRun", "LongJumper", "build_model"):
        assert f'id="{name}"' in longjump
    search = (tmp_path / "leglab" / "optimization" / "longjump.html").read_text()
    for name in ("optimize", "optimum_bounds"):
        assert f'id="{name}"' in search
    objectives = (tmp_path / "leglab" / "optimization" / "objectives.html").read_text()
    assert 'id="DistanceObjective"' in objectives and 'id="score"' in objectives
    assert 'id="PlanarTwin"' in (tmp_path / "leglab" / "twins" / "planar.html").read_text()
    assert 'id="LongJumpResult"' in (tmp_path / "leglab" / "results.html").read_text()
