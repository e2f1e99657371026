"""Fuzz suite (hypothesis): every public entry point either returns a valid result with finite values or raises
a ValueError/TypeError whose message names the argument (a diverging simulation may instead stop with
SimulationDiverged, which names the time and the state variable).  One bad argument at a time, so the expected
name is known; values of the wrong type, out of range, NaN/inf, huge and empty."""
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from leglab import cli
from leglab.analytic import springmass, threeseg, twoseg
from leglab.jumpers import longjump, squatjump
from leglab.sim import engine

BAD = st.one_of(st.none(), st.booleans(), st.text(max_size=5), st.just(""), st.just([]), st.just({}),
                st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**12, 10**12),
                st.sampled_from([float("nan"), float("inf"), -float("inf"), 1e300, -1e300, 0, -1]))
# derandomize: the same examples in every run (CI must be deterministic); database=None: no state between runs
FAST = settings(max_examples=30, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow])
SLOW = settings(max_examples=12, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow])


def _finite(x):
    if x is None or isinstance(x, (bool, str)):
        return True
    if isinstance(x, dict):
        return all(_finite(v) for v in x.values())
    return bool(np.all(np.isfinite(np.asarray(x, float))))


def _check(call, name, *also):
    """Run ``call``; an error must name ``name`` (or one of ``also``: e.g. a valid touch-down state that makes the
    stored preactivation infeasible is reported as "touch-down posture and preactivation of ...")."""
    try:
        out = call()
    except (ValueError, TypeError) as exc:
        assert any(n in str(exc) for n in (name, *also)), f"{type(exc).__name__} does not name {name!r}: {exc}"
        return None
    except engine.SimulationDiverged as exc:
        assert "diverged at t =" in str(exc)
        return None
    return out


@FAST
@given(name=st.sampled_from(["k", "alpha0_deg", "v0", "v0y", "mass", "leg_length", "eps"]), value=BAD,
       model=st.sampled_from(springmass.MODELS))
def test_springmass_simulate(name, value, model):
    r = _check(lambda: springmass.simulate(model, **{name: value}), name)
    if r is not None:
        # a flat angle of attack can land behind the take-off point: finite, not necessarily positive
        assert _finite(r.grf) and (r.distance is None or math.isfinite(r.distance))


@FAST
@given(name=st.sampled_from(["moment_arm", "alpha0_deg", "knee0_deg", "v0x", "v0y", "mass"]), value=BAD)
def test_twoseg_simulate(name, value):
    r = _check(lambda: twoseg.simulate(**{name: value}), name)
    if r is not None:
        assert _finite(r.grf) and (r.distance is None or math.isfinite(r.distance))


@FAST
@given(value=BAD, which=st.sampled_from(["ratio", "nu"]))
def test_threeseg_tables(value, which):
    if which == "ratio":
        out = _check(lambda: threeseg.knee_critical_angle(value), "lambda2_over_lambda1")
    else:
        out = _check(lambda: threeseg.critical_nominal_angle(value), "nu")
    if out is not None:
        assert _finite(list(out))


@FAST
@given(parts=st.tuples(BAD, BAD, BAD))
def test_threeseg_design(parts):
    out = _check(lambda: threeseg.LegDesign.from_ratio(*parts), "ratio")
    if out is not None:
        assert _finite(out.lengths) and abs(out.lengths.sum() - 1) < 1e-9


ONSETS = dict(SOL=0.0567, GAS=0.0706, VAS=0.0, RF=0.0342, GLM=0.0252, HAM=0.0084)


@SLOW
@given(field=st.sampled_from(["onset", "t_end", "variant", "segments", "posture"]), value=BAD,
       muscle=st.sampled_from(sorted(ONSETS)))
def test_squatjump_simulate(field, value, muscle):
    if field == "onset":
        r = _check(lambda: squatjump.simulate({**ONSETS, muscle: value}, t_end=0.4), "onsets")
    else:
        kw = {"t_end": 0.4, field: value}
        r = _check(lambda: squatjump.simulate(ONSETS, **kw), field)
    if r is not None:
        assert _finite(r.grf) and _finite(r.scalars.get("takeoff_time"))


LJ_FIELDS = ["timestep", "flight", "wobbling", "variant", "alpha0_deg", "knee_deg", "trunk_deg", "v0x", "v0y", "omega_foot",
             "omega_thigh", "velocities", "fibres", "se_compliance", "onset"]


@SLOW
@given(field=st.sampled_from(LJ_FIELDS), value=BAD, muscle=st.sampled_from(sorted(ONSETS)))
def test_longjump_simulate(field, value, muscle):
    if field == "onset":
        r = _check(lambda: longjump.simulate({**longjump.stored_optimum(), muscle: value}), "onsets")
    else:
        r = _check(lambda: longjump.simulate(**{field: value}), field, "touch-down posture")
    if r is not None:
        assert _finite(r.grf) and (r.distance is None or math.isfinite(r.distance))


@SLOW
@given(key=st.sampled_from(["d_x", "d_y", "mu", "x_tau", "friction"]), value=BAD)
def test_longjump_contact_laws(key, value):
    """A bad value is refused naming the law; one that is accepted is kept as given (nothing silently clipped or
    replaced) and lies in the law's range (ball: >= 0, inf allowed only for mu; heel: > 0)."""
    law = _check(lambda: longjump.ball_contact_law({key: value}), "ball_law")
    if law is not None:
        assert law[key] == value and value >= 0.0 and (math.isfinite(value) or key == "mu")
    heel_key = key.replace("d_x", "d").replace("d_y", "lever")
    heel = _check(lambda: longjump.heel_law({"mode": "pad", heel_key: value}), "heel")
    if heel is not None:
        assert heel[heel_key] == value and 0.0 < value < math.inf


@FAST
@given(action=st.one_of(st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=8),
                        st.just([]), st.text(max_size=3)))
def test_task_step(action, longjump_env):
    env = longjump_env
    env.reset()
    try:
        ts = env.step(np.asarray(action, dtype=float) if not isinstance(action, str) else action)
    except (ValueError, TypeError) as exc:
        assert "action" in str(exc) or "could not convert" in str(exc)
        return
    assert math.isfinite(ts.reward or 0.0) and all(np.all(np.isfinite(v)) for v in ts.observation.values())


@pytest.fixture(scope="module")
def longjump_env():
    from leglab import tasks
    return tasks.load("longjump", "max_distance")


@FAST
@given(domain=st.one_of(st.text(max_size=8), st.sampled_from(["longjump", "squatjump"])),
       task=st.one_of(st.text(max_size=8), st.sampled_from(["max_distance", "max_height"])))
def test_tasks_load_names(domain, task):
    from leglab import tasks
    if (domain, task) in tasks.ALL_TASKS:
        return
    with pytest.raises(ValueError, match="domain|task"):
        tasks.load(domain, task)


ARGS = st.lists(st.one_of(st.sampled_from(["jump", "squatjump", "threeseg", "sweep", "springmass", "twoseg", "fit",
                                           "optimize", "--speed", "--fps", "--n", "--t-end", "--design", "--step",
                                           "--v0", "--k", "--json", "tables", "simple", "--max-evaluations"]),
                          st.text(max_size=6), st.floats(allow_nan=True).map(str), st.integers().map(str)),
                max_size=6)


@settings(max_examples=200, deadline=None, derandomize=True, database=None)
@given(argv=ARGS)
def test_cli_parser(argv):
    """The parser accepts or raises UsageError (one line), never anything else."""
    try:
        args = cli.build_parser().parse_args(argv)
    except cli.UsageError as exc:
        assert "\n" not in str(exc).strip()
        return
    except SystemExit as exc:  # --help / -h
        assert exc.code == 0
        return
    assert callable(args.func)
