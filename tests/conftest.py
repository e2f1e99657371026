import os

os.environ.setdefault("MUJOCO_GL", "egl")

import pytest

from leglab.physics import params
from leglab.sim import engine


@pytest.fixture(autouse=True)
def no_callbacks_leak():
    """Every test must leave MuJoCo's global callbacks empty."""
    assert not engine.installed(), "a MuJoCo callback was installed before the test"
    yield
    assert not engine.installed(), "the test left a MuJoCo callback installed"


#: leglab 0.2's stored optimum (heel pad, flat foot, leglab 0.2's touch-down rates), for the tests of that configuration
LEGLAB_0_2_OPTIMUM = dict(params.LEGLAB_0_2_OPTIMUM_ONSETS)

DIVERGED_MESSAGE = r"simulation diverged at t = (\d+\.\d{6}) s: (.+) = (nan|-?inf)"


def assert_names_a_non_finite_state(exc, model):
    """A divergence report is well formed and names a real state that is non-finite at the reported time.

    Which of several states that turn NaN in the same step is named first depends on MuJoCo's release (4.0.1:
    ``qvel of joint ball_x``; 4.1.0: ``act[9] (l_CE of GLM)``), so only the report's form and truth are checked.
    """
    import re

    import numpy as np
    found = re.fullmatch(DIVERGED_MESSAGE, str(exc))
    assert found, str(exc)
    assert float(found[1]) == round(exc.time, 6)
    label, idx = exc.variable
    assert found[2] == engine.state_name(model, label, idx)
    assert not np.isfinite(exc.state[label][idx]) and not np.isfinite(exc.value)
    assert exc.state["qpos"].shape == (model.nq,) and exc.state["qvel"].shape == (model.nv,)
    return exc.time


@pytest.fixture
def deep_cwd(tmp_path, monkeypatch):
    """A working directory whose absolute name is longer than PATH_MAX (names relative to it still work)."""
    import shutil
    monkeypatch.chdir(tmp_path)
    depth = 0
    while depth * 201 < os.pathconf(".", "PC_PATH_MAX") + 400:
        os.mkdir("d" * 200)
        os.chdir("d" * 200)
        depth += 1
    assert len(os.path.join(str(tmp_path), *["d" * 200] * depth)) > os.pathconf(".", "PC_PATH_MAX")
    yield
    os.chdir(tmp_path)
    shutil.rmtree("d" * 200)
