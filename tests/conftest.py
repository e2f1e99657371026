import os

os.environ.setdefault("MUJOCO_GL", "egl")

import pytest

from leglab.sim import engine


@pytest.fixture(autouse=True)
def no_callbacks_leak():
    """Every test must leave MuJoCo's global callbacks empty."""
    assert not engine.installed(), "a MuJoCo callback was installed before the test"
    yield
    assert not engine.installed(), "the test left a MuJoCo callback installed"
