"""dm_control-suite-style tasks for leglab's jumpers.

Each domain is a module with a ``SUITE`` of tasks registered by decorator (``longjump``: ``max_distance``;
``squatjump``: ``max_height``).  ``load(domain, task)`` returns a ``dm_control.rl.control.Environment``.
Gymnasium ids are registered by importing :mod:`leglab.tasks.gym`.
"""
from __future__ import annotations

import inspect
import os

# dm_control picks its rendering backend when it is first imported: headless EGL unless the user chose one
os.environ.setdefault("MUJOCO_GL", "egl")

from leglab.tasks import longjump, squatjump  # noqa: E402

_DOMAINS = {name: module for name, module in (("longjump", longjump), ("squatjump", squatjump))
            if hasattr(module, "SUITE")}

ALL_TASKS = tuple((domain, task) for domain, module in _DOMAINS.items() for task in module.SUITE)


def load(domain: str, task: str, task_kwargs=None, environment_kwargs=None):
    """Environment for ``domain``/``task`` (see ``ALL_TASKS``)."""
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
