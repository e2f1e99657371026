"""The public API the README names: every function has Args/Returns in its docstring and type hints (the issue's
'done when'), so the API reference documents it."""
import importlib
import inspect
import json

import numpy as np
import pytest

PUBLIC_API = {
    "leglab.jumpers.squatjump": ["simulate", "reference_inputs", "build_model", "static_equilibrium",
                                 "SquatJumper.make", "reference"],
    "leglab.jumpers.base": ["JumpRun.__init__", "JumpRun.set_onsets", "JumpRun.reset", "JumpRun.run", "JumpRun.step"],
    "leglab.jumpers.longjump": ["simulate", "build_model", "make_touchdown", "preactivation_limits", "stored_optimum",
                                "load_onsets", "save_onsets", "LongJumpRun.takeoff", "LongJumpRun.distance",
                                "LongJumpRun.run", "check_longjump_onsets"],
    "leglab.physics.longjumper": ["check_onset_rows", "LongJumper.with_", "make_touchdown"],
    "leglab.jumpers.longjump.batch": ["MujocoBatch.outcomes", "MujocoBatch.record", "MujocoBatch.__init__"],
    "leglab.optimization.engines": ["make"],
    "leglab.jumpers.twomass": ["simulate", "build_model"],
    "leglab.optimization.longjump": ["optimize", "optimum_bounds", "global_budget"],
    "leglab.optimization.objectives": ["DistanceObjective.__init__", "DistanceObjective.__call__",
                                       "DistanceObjective.batch", "onsets_from_search"],
    "leglab.optimization.squatjump": ["optimize"],
    "leglab.optimization.search": ["maximize", "on_bounds"],
    "leglab.analytic.springmass": ["simulate", "sweep", "fit", "read_force_csv"],
    "leglab.analytic.twoseg": ["simulate", "work_loops", "speed_angle_grid", "design_angle_grids"],
    "leglab.analytic.threeseg": ["knee_critical_angle", "critical_nominal_angle", "asymmetric_working_range",
                                 "symmetric_bifurcation", "simulate"],
    "leglab.twins.planar": ["simulate", "twin", "PlanarTwin.__init__", "PlanarTwin.outcomes"],
    "leglab.analysis": ["summary", "heel_load_intervals", "contact_phase"],
    "leglab.physics.grf": ["grf_peaks"],
    "leglab.physics.ballistics": ["jump_distance", "apex_height", "forward_distance"],
    "leglab.physics.takeoff": ["took_off", "crossing_weight", "crossing", "first_takeoff", "TakeoffDetector.push"],
    "leglab.physics.stimulation": ["check_onsets", "check_levels"],
    "leglab.studies.reproduce": ["run"],
    "leglab.outputs.render": ["render_video", "render_frames", "iter_frames"],
    "leglab.outputs.export": ["write_storage", "write_csv", "read_storage"],
    "leglab.outputs.figures": ["sweep_figure", "twoseg_fig5", "twoseg_fig6", "grf_figure"],
    "leglab.tasks": ["load"],
    "leglab.sim.engine": ["hill_callbacks"],
    "leglab.sim.mjcf": ["load"],
    "leglab.util.validate": ["number", "keys"],
    "leglab.util.parallel": ["pmap"],
    "leglab.cli": ["build_parser", "main"],
}
CASES = [(mod, name) for mod, names in PUBLIC_API.items() for name in names]


def _resolve(mod, name):
    obj = importlib.import_module(mod)
    for part in name.split("."):
        obj = getattr(obj, part)
    return getattr(obj, "py_func", obj)  # numba dispatchers: the Python function


@pytest.mark.parametrize("mod,name", CASES, ids=[f"{m}.{n}" for m, n in CASES])
def test_documented_and_typed(mod, name):
    fn = _resolve(mod, name)
    doc = inspect.getdoc(fn) or ""
    sig = inspect.signature(fn)
    params = [p for p in sig.parameters.values() if p.name not in ("self", "cls")]
    problems = []
    if params and "Args:" not in doc:
        problems.append("no Args: section")
    returns_none = sig.return_annotation in (None, "None") or name.endswith("__init__")
    if not returns_none and not any(k in doc for k in ("Returns:", "Yields:")):
        problems.append("no Returns: section")
    unannotated = [p.name for p in params if p.annotation is inspect.Parameter.empty]
    if unannotated:
        problems.append(f"parameters without type hints: {unannotated}")
    if sig.return_annotation is inspect.Signature.empty and not name.endswith("__init__"):
        problems.append("no return type hint")
    documented = doc.split("Args:", 1)[1] if "Args:" in doc else ""
    missing = [p.name for p in params if p.name not in documented]
    if "Args:" in doc and missing:
        problems.append(f"parameters not described under Args: {missing}")
    assert not problems, f"{mod}.{name}: " + "; ".join(problems)


def test_the_checker_catches_an_undocumented_function():
    def f(x, y: int = 1):
        """Nothing about the arguments."""
        return x
    sig = inspect.signature(f)
    assert "Args:" not in inspect.getdoc(f) and sig.parameters["x"].annotation is inspect.Parameter.empty


def test_the_front_door_loads_each_model_and_names_the_rest():
    import leglab
    from leglab.jumpers import longjump
    r = leglab.load("longjump").run()
    assert r.distance == pytest.approx(json.loads(longjump.optimum_file().read_text())["distance_m"], abs=1e-9)
    assert leglab.load("squatjump", t_end=0.35).run(stop_at_takeoff=True).takeoff_time == pytest.approx(0.2867, abs=1e-4)
    with pytest.raises(ValueError, match="'bogus' is unknown; expected one of"):
        leglab.load("bogus")
    with pytest.raises(ValueError, match="option 'colour' is unknown"):
        leglab.load("longjump", colour=1)
    for name in ("leglab.tasks.load", "leglab/LongJump-v0", "leglab/SquatJump-v0", "load"):
        assert name in leglab.__doc__
    assert not {"version", "PackageNotFoundError"} & set(dir(leglab))   # leaked before (issue 24)


@pytest.mark.parametrize("option,value,match", [
    ("onsets", np.zeros(6), "onsets must be a mapping"),          # numpy's "truth value is ambiguous" before
    ("onsets", {}, "missing switch time"),                        # not the stored optimum without a word
    ("wobbling", "no", "wobbling = 'no' is not a boolean"),
    ("t_max", float("nan"), "t_max"), ("flight", -1.0, "flight"),
    ("touchdown", {"v0x": 9.0}, "is not a TouchDown"),
])
def test_the_front_door_names_a_bad_option_before_any_work(option, value, match):
    """Issue 35, classes 2 and 3: every bad value of leglab.load is one ArgumentError naming the option."""
    import leglab
    from leglab.util.validate import ArgumentError
    with pytest.raises(ArgumentError, match=match):
        leglab.load("longjump", **{option: value})
