"""dm_control-suite-style tasks for leglab's jumpers.

Each domain is a module with a ``SUITE`` of tasks registered by decorator (``longjump``: ``max_distance``;
``squatjump``: ``max_height``).  ``load(domain, task)`` returns a ``dm_control.rl.control.Environment``.
Gymnasium ids are registered by importing :mod:`leglab.tasks.gym`.

Rendering: dm_control chooses its OpenGL backend when it is first imported, from ``MUJOCO_GL``.  Importing this
package sets ``MUJOCO_GL=egl`` where neither it nor a display (``DISPLAY``, ``WAYLAND_DISPLAY``) is set -- the only
environment change any leglab import makes, and only where dm_control's default could not render.
"""
from __future__ import annotations

import inspect
import os

if not any(os.environ.get(k) for k in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY")):
    # dm_control fixes its OpenGL backend when it is first imported, and would take GLFW, which cannot open a
    # window without a display: on such a machine (only there) default to headless EGL
    os.environ["MUJOCO_GL"] = "egl"

from dm_control.rl import control

from leglab.tasks import longjump, squatjump

_DOMAINS = {name: module for name, module in (("longjump", longjump), ("squatjump", squatjump))
            if hasattr(module, "SUITE")}

ALL_TASKS = tuple((domain, task) for domain, module in _DOMAINS.items() for task in module.SUITE)


def load(domain: str, task: str, task_kwargs: dict | None = None,
         environment_kwargs: dict | None = None) -> control.Environment:
    """A dm_control environment of a leglab task.

    Args:
        domain: ``"longjump"`` or ``"squatjump"`` (see :data:`ALL_TASKS`).
        task: the task in the domain's ``SUITE`` (``"max_distance"``, ``"max_height"``).
        task_kwargs: keyword arguments of the task's factory (e.g. ``preactivation``, ``wobbling``).
        environment_kwargs: keyword arguments of ``control.Environment``.

    Returns:
        The environment.
    """
    if domain not in _DOMAINS:
        raise ValueError(f"domain = {domain!r} is unknown; expected one of {sorted(_DOMAINS)}")
    suite = _DOMAINS[domain].SUITE
    if task not in suite:
        raise ValueError(f"task = {task!r} is unknown in domain {domain!r}; expected one of {sorted(suite)}")
    kwargs = dict(task_kwargs or {})
    if environment_kwargs is not None:
        kwargs["environment_kwargs"] = environment_kwargs
    factory = suite[task]
    allowed = set(inspect.signature(factory).parameters)
    unknown = sorted(set(kwargs) - allowed)
    if unknown:
        raise ValueError(f"task_kwargs {unknown} are not accepted by {domain}/{task}; allowed {sorted(allowed)}")
    return factory(**kwargs)
