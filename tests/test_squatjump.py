"""The squat jumper against an independent scipy integration and the published reference trajectory."""
import json

import numpy as np
import pytest

from leglab.jumpers import squatjump
from leglab.optimization import squatjump as squatjump_opt
from leglab.physics import params
from leglab.sim import engine
from leglab.twins import squatjump_ode as reference

REF = squatjump.reference_inputs("casius2013")
WONG = squatjump.reference_inputs("wong2016")


@pytest.fixture(scope="module")
def casius():
    return squatjump.simulate(**REF)


@pytest.fixture(scope="module")
def casius_ode():
    return reference.simulate_reference(**REF)


def test_mujoco_agrees_with_scipy_reference(casius, casius_ode):
    r, R = casius, casius_ode
    assert abs(r.takeoff_time - R.takeoff_time) < 1e-3  # issue requirement: 1 ms
    assert abs(r.apex_height - R.apex_height) < 1e-3    # issue requirement: 1 mm
    # measured: 6 us and 11 um at the default dt = 0.5 ms (docs/accuracy.md); keep that margin
    assert abs(r.takeoff_time - R.takeoff_time) < 5e-5
    assert abs(r.apex_height - R.apex_height) < 5e-5
    assert np.allclose(r.takeoff_velocity, R.takeoff_velocity, atol=2e-3)
    assert np.allclose(r.takeoff_com, R.takeoff_com, atol=3e-4)


def test_grf_trace_agrees_with_scipy_reference(casius, casius_ode):
    r, R = casius, casius_ode
    fy = np.interp(R.t, r.t, r.grf[:, 1])
    stance = R.t < R.takeoff_time - 2e-3
    assert np.max(np.abs(fy[stance] - R.grf[stance, 1])) < 5.0  # N, on a 2.2 kN peak
    assert r.peak_grf_y == pytest.approx(R.grf[:, 1].max(), rel=2e-3)


def test_wong_baseline_agrees_with_scipy_reference():
    r = squatjump.simulate(**WONG, stop_at_takeoff=True)
    R = reference.simulate_reference(**WONG)
    assert abs(r.takeoff_time - R.takeoff_time) < 1e-4
    assert abs(r.apex_height - R.apex_height) < 1e-4


def test_published_reference_trajectory(casius):
    """VSB §9 (reference outcomes, docs/sources.md): take-off 0.287 s, COM 1.138 m,
    v_y 2.585 m/s, apex 1.479 m, initial Fy 800 N, peak Fy 2173 N at 0.089 s."""
    r = casius
    assert r.takeoff_time == pytest.approx(0.287, abs=1.5e-3)
    assert r.takeoff_com[1] == pytest.approx(1.138, abs=2e-3)
    assert r.takeoff_velocity[1] == pytest.approx(2.585, rel=5e-3)
    assert r.apex_height == pytest.approx(1.479, abs=2e-3)
    assert r.grf[0, 1] == pytest.approx(800.0, rel=5e-3)
    assert r.peak_grf_y == pytest.approx(2173.0, rel=3e-3)
    assert r.peak_grf_y_time == pytest.approx(0.089, abs=2e-3)
    assert r.limit_active_in_stance == []


def test_static_equilibrium_reproduces_published_state():
    """With GAS, RF, HAM at 100 N the static start equals the [KL] state of VSB §9."""
    stim0, lce0 = squatjump.static_equilibrium("casius2013", 1, "A")
    ref = params.REFERENCE_INPUTS["casius2013"]
    for m in params.MUSCLES:
        assert lce0[m] == pytest.approx(ref.lce0_rel[m], abs=2e-5), m
        assert stim0[m] == pytest.approx(ref.stim0[m], rel=3e-3, abs=3e-5), m


def test_static_start_holds_body_weight():
    r = squatjump.simulate(REF["onsets"], t_end=0.002)
    bw = r.body_weight
    assert bw == pytest.approx(params.SEGMENT_SETS[1].total_mass * params.GRAVITY, rel=1e-9)
    assert r.grf[0, 1] == pytest.approx(bw, rel=0.02)  # only the toe moment is unbalanced (COM 2 mm behind)


def test_impulse_momentum(casius):
    """Impulse of (Fy - BW) over stance equals M v_y at take-off."""
    r = casius
    stance = r.t <= r.takeoff_time
    impulse = np.trapezoid(r.grf[stance, 1] - r.body_weight, r.t[stance])
    m = params.SEGMENT_SETS[1].total_mass
    assert impulse == pytest.approx(m * r.takeoff_velocity[1], rel=5e-3)


def test_flight_is_ballistic(casius):
    r = casius
    fl = r.t > r.takeoff_time + 0.01
    assert np.all(r.grf[fl] == 0)
    assert np.max(r.com[:, 1]) == pytest.approx(r.apex_height, abs=2e-3)


def test_deterministic():
    a = squatjump.simulate(**REF, t_end=0.2)
    b = squatjump.simulate(**REF, t_end=0.2)
    for key in ("t", "grf", "com", "com_velocity", "joint_angles"):
        assert np.array_equal(getattr(a, key), getattr(b, key))
    assert a.to_dict() == b.to_dict()


def test_result_summary_is_json(casius, tmp_path):
    d = casius.to_dict()
    text = json.dumps(d)
    assert d["apex_height"] == casius.apex_height and "peak_fse_N" in d
    assert json.loads(text)["inputs"]["variant"] == "casius2013"
    casius.save(tmp_path / "jump.npz")
    data = np.load(tmp_path / "jump.npz")
    assert np.array_equal(data["grf"], casius.grf)


def test_muscle_traces_are_consistent(casius):
    r = casius
    for m in params.MUSCLES:
        assert np.all(r.fse[m] >= 0)
        assert np.all((r.q[m] >= params.VARIANTS["casius2013"].q0 - 1e-12) & (r.q[m] < 1))
        assert np.all(r.lse[m] + r.lce[m] > 0)
        assert r.stim[m][0] == pytest.approx(1.0 if REF["onsets"][m] <= 0 else REF["stim0"][m])
        assert r.stim[m][-1] == 1.0


@pytest.mark.parametrize("kwargs,match", [
    (dict(onsets={**REF["onsets"], "XYZ": 0.1}), "unknown muscle"),
    (dict(onsets={k: v for k, v in REF["onsets"].items() if k != "SOL"}), "missing switch time"),
    (dict(onsets={**REF["onsets"], "VAS": float("nan")}), r"onsets\['VAS'\]"),
    (dict(onsets={**REF["onsets"], "GAS": -0.1}), "negative"),
    (dict(onsets=REF["onsets"], variant="hill1938"), "variant"),
    (dict(onsets=REF["onsets"], segments=3), "segments"),
    (dict(onsets=REF["onsets"], posture="C"), "posture"),
    (dict(onsets=REF["onsets"], stim0={**REF["stim0"], "SOL": 1.5}, lce0=REF["lce0"]), r"stim0\['SOL'\]"),
    (dict(onsets=REF["onsets"], stim0=REF["stim0"], lce0={**REF["lce0"], "RF": -0.2}), r"lce0\['RF'\]"),
    (dict(onsets=REF["onsets"], t_end=-1.0), "t_end"),
    (dict(onsets=REF["onsets"], timestep=0.1), "timestep"),
    (dict(onsets=[0.1] * 6), "mapping"),
])
def test_bad_input_raises_clear_error(kwargs, match):
    with pytest.raises(ValueError, match=match):
        squatjump.simulate(**kwargs)


def test_divergence_stops_with_message():
    lce0 = {**REF["lce0"], "SOL": 0.05}  # SE stretched far beyond its range
    with pytest.raises(engine.SimulationDiverged, match=r"t = 0\.000\d+ s: .*(SOL|l_CE|gamma|qvel|qpos)"):
        squatjump.simulate(REF["onsets"], stim0=REF["stim0"], lce0=lce0, t_end=0.1)


def test_optimizer_improves_or_keeps_apex():
    onsets0 = {**REF["onsets"], "VAS": 0.05, "GLM": 0.06}
    base = squatjump.simulate(onsets0, stim0=REF["stim0"], lce0=REF["lce0"], stop_at_takeoff=True).apex_height
    jumper = squatjump.SquatJumper.make(stim0=REF["stim0"], lce0=REF["lce0"])
    res = squatjump_opt.optimize(jumper, onsets0, budget=25, progress=False)
    best, apex = res.best, res.value
    assert res.n_evaluations == 25 and apex >= base
    again = squatjump.simulate(best, stim0=REF["stim0"], lce0=REF["lce0"], stop_at_takeoff=True).apex_height
    assert again == pytest.approx(apex, abs=1e-12)


def test_fast_path_gives_identical_takeoff(casius):
    run = squatjump.SquatJumpRun(*squatjump.reference("casius2013", stim0=REF["stim0"], lce0=REF["lce0"]))
    fast = run.run(stop_at_takeoff=True, fast=True)
    assert fast.takeoff_time == casius.takeoff_time and fast.apex_height == casius.apex_height
    assert fast.t[0] > 0.1  # it recorded only the last steps


#: onsets near the reference (one of 10 in 60 random perturbations, sd 80 ms, that show it): at 0.279 s the toe
#: rises 8 µm past its ground limit's margin for one sample, the limit force drops from 943 N to 0 and the toe lands
#: again; the recorded run takes off there (apex 1.209 m), the fast path, which tests the toe only at the ends of
#: 8-step chunks, at 0.3365 s (apex 1.285 m).  VSB §8's toe is a bilateral hinge whose reaction crosses zero, which
#: the unilateral limit with a margin does not reproduce; which take-off is meant is open (docs/provenance.md).
TOE_CHATTER_ONSETS = {"SOL": 0.0665, "GAS": 0.1201, "VAS": 0.0284, "RF": 0.0602, "GLM": 0.0020, "HAM": 0.0036}


@pytest.mark.xfail(strict=True, reason="known: a one-sample toe release is the recorded run's take-off, not the fast "
                                       "path's (open; see TOE_CHATTER_ONSETS)")
def test_the_fast_path_takes_off_where_the_recorded_run_does_after_a_one_sample_toe_release():
    run = squatjump.SquatJumpRun(squatjump.SquatJumper.make(), TOE_CHATTER_ONSETS)
    run.reset()
    recorded = run.run(stop_at_takeoff=True)
    assert recorded.takeoff_time == pytest.approx(0.279, abs=1e-9)     # the case is present
    run.reset()
    fast = run.run(stop_at_takeoff=True, fast=True)
    assert (fast.takeoff_time, fast.apex_height) == (recorded.takeoff_time, recorded.apex_height)
