"""The package's shape: no import cycle (imports inside functions included), layers import downwards only,
and importing leglab changes nothing outside it."""
import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "leglab"

#: layers from the bottom; a module may import its own layer and those below it, never one above.
#: ``tasks`` and ``cli`` sit on top (they use everything); ``results`` is the shared result types.
LAYERS = [
    {"leglab.util"},
    {"leglab.physics"},
    {"leglab.results", "leglab.sim"},
    {"leglab.jumpers", "leglab.analytic", "leglab.twins", "leglab.muscles"},
    {"leglab.optimization", "leglab.analysis"},
    {"leglab.studies", "leglab.outputs"},
    {"leglab.tasks", "leglab.cli", "leglab.__main__", "leglab"},
]


def _modules() -> dict:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


def _imports(name: str, path: Path, modules: dict) -> set:
    """leglab modules that ``name`` imports anywhere in its source (module level or inside functions)."""
    is_pkg = path.name == "__init__.py"
    package = name if is_pkg else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                pkg = package.split(".")
                pkg = pkg[: len(pkg) - (node.level - 1)]
                base = ".".join(pkg) + (f".{base}" if base else "")
            for alias in node.names:
                found.add(f"{base}.{alias.name}" if f"{base}.{alias.name}" in modules else base)
    return {m for m in found if m in modules and m != name}


@pytest.fixture(scope="module")
def graph():
    modules = _modules()
    return {name: _imports(name, path, modules) for name, path in modules.items()}


def _cycles(graph):
    """Strongly connected components with more than one module (Tarjan)."""
    state = {"index": {}, "low": {}, "stack": [], "on": set(), "out": []}
    for v in sorted(graph):
        if v not in state["index"]:
            _visit(graph, v, state)
    return state["out"]


def _visit(graph, v, st):
    index, low, stack, on = st["index"], st["low"], st["stack"], st["on"]
    index[v] = low[v] = len(index)
    stack.append(v)
    on.add(v)
    for w in graph[v]:
        if w not in index:
            _visit(graph, w, st)
            low[v] = min(low[v], low[w])
        elif w in on:
            low[v] = min(low[v], index[w])
    if low[v] == index[v]:
        comp = []
        while True:
            w = stack.pop()
            on.discard(w)
            comp.append(w)
            if w == v:
                break
        if len(comp) > 1:
            st["out"].append(sorted(comp))


def test_no_import_cycle(graph):
    assert _cycles(graph) == []


def test_the_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def _layer(module):
    for i, layer in enumerate(LAYERS):
        if any(module == p or module.startswith(p + ".") for p in layer if p != "leglab") or module in layer:
            return i
    raise AssertionError(f"{module} is in no layer; add its subpackage to LAYERS")


def test_layers_import_downwards_only(graph):
    upward = sorted(f"{a} -> {b}" for a, deps in graph.items() for b in deps if _layer(b) > _layer(a))
    assert upward == []


def _subpackage(module: str) -> str:
    return ".".join(module.split(".")[:2])


def _two_way(graph) -> list:
    """Pairs of subpackages (or top-level modules) that import each other, anywhere in their sources."""
    edges = {(_subpackage(a), _subpackage(b)) for a, deps in graph.items() for b in deps
             if _subpackage(a) != _subpackage(b)}
    return sorted(f"{a} <-> {b}" for a, b in edges if (b, a) in edges and a < b)


def test_no_two_subpackages_import_each_other(graph):
    """Issue 23: jumpers <-> twins and studies <-> outputs imported each other; the layer test allows imports within a
    layer, so this one checks every pair, same layer included."""
    assert _two_way(graph) == []


def test_the_two_way_finder_finds_a_pair():
    assert _two_way({"leglab.a.x": {"leglab.b.y"}, "leglab.b.y": {"leglab.a.z"}, "leglab.a.z": set()}) == [
        "leglab.a <-> leglab.b"]


def _reachable(graph, start: str) -> set:
    seen, todo = set(), [start]
    while todo:
        for n in graph[todo.pop()]:
            if n not in seen:
                seen.add(n)
                todo.append(n)
    return seen


def test_the_planar_twin_is_independent_of_the_model_it_checks(graph):
    """The twin builds itself from physics (params, the MuJoCo-free long-jumper definition, the force laws) and its
    own equations, and returns the shared outcome type (leglab.results, which imports no MuJoCo): nothing it imports,
    directly or through others, is the MuJoCo model, the MuJoCo engine or MuJoCo."""
    twin = {n for n in graph if n.startswith("leglab.twins.planar")}
    reach = set().union(*(_reachable(graph, n) for n in twin))
    allowed = ("leglab.physics", "leglab.util", "leglab.twins.planar", "leglab.results")
    assert sorted(n for n in reach if not n.startswith(allowed)) == []
    code = ("import sys, leglab.twins.planar; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('mujoco', 'dm_control') "
            "or m.startswith(('leglab.jumpers', 'leglab.sim'))))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.strip().splitlines()[-1] == "[]"


def _changed_env(skip: tuple, env: dict) -> list:
    """Environment variables that importing every leglab module (but those starting with ``skip``) changes."""
    names = sorted(n for n in _modules() if not n.endswith("__main__") and not n.startswith(skip))
    code = ("import os, importlib; before = dict(os.environ); "
            f"[importlib.import_module(n) for n in {names!r}]; "
            "print(sorted(k for k in set(before) | set(os.environ) if before.get(k) != os.environ.get(k)))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    return ast.literal_eval(res.stdout.strip().splitlines()[-1])


HEADLESS = {k: v for k, v in os.environ.items()
            if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "LEGLAB_BACKEND", "DISPLAY", "WAYLAND_DISPLAY")}


@pytest.mark.slow
def test_importing_leglab_changes_no_environment_variable():
    """Models, glue, studies, outputs and the CLI module change nothing on import (the CLI sets MUJOCO_GL in main)."""
    assert _changed_env(("leglab.tasks",), HEADLESS) == []


@pytest.mark.slow
def test_tasks_choose_egl_only_where_dm_control_could_not_render():
    """dm_control fixes its GL backend at import: without a display and without MUJOCO_GL, leglab.tasks picks EGL
    (and EGL sets PYOPENGL_PLATFORM); with either given, importing it changes nothing."""
    gym = ("leglab.tasks.gym", "leglab.tasks.warp_vector")  # Gymnasium's own import sets PYGAME_HIDE_SUPPORT_PROMPT
    changed = _changed_env(gym, HEADLESS)
    assert "MUJOCO_GL" in changed and set(changed) <= {"MUJOCO_GL", "PYOPENGL_PLATFORM"}
    assert _changed_env(gym, {**HEADLESS, "MUJOCO_GL": "egl", "PYOPENGL_PLATFORM": "egl"}) == []


def test_version_comes_from_the_package_metadata():
    import importlib.metadata

    import leglab
    assert leglab.__version__ == importlib.metadata.version("leglab")


def test_every_subpackage_is_installed():
    """pyproject lists the packages explicitly (models/ is mapped in from the top level): a new subpackage that is
    not listed would be missing from a wheel while every test in a checkout passes."""
    import tomllib
    listed = set(tomllib.loads((PACKAGE.parent / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(PACKAGE.parent).parts) for p in PACKAGE.rglob("__init__.py")}
    assert found - listed == set()
