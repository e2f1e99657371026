"""Thesis ch. II spring-mass family: physics checks, MuJoCo vs scipy, sweep, fit."""
import numpy as np
import pytest

from leglab.analytic import springmass as sm
from leglab.jumpers import twomass as twomass_mujoco
from leglab.physics import params


def test_simple_model_conserves_energy():
    r = sm.simulate("simple", k=15e3, alpha0_deg=61.0, v0=8.2)
    m, g = 75.0, params.GRAVITY
    spring = 0.5 * 15e3 * (r.rest_length - r.leg_length) ** 2
    e = 0.5 * m * (r.com_velocity ** 2).sum(1) + m * g * r.com[:, 1] + spring
    assert (e.max() - e.min()) / e[0] < 1e-8
    assert r.max_leg_shortening > 0 and r.contact_time > 0.05
    assert r.takeoff_velocity[0] < 8.2  # the leg brakes horizontally while redirecting the body


def test_grf_points_along_the_leg_for_the_point_models():
    for model in ("simple", "lengthening"):
        r = sm.simulate(model)
        cross = r.grf[:, 0] * r.com[:, 1] - r.grf[:, 1] * r.com[:, 0]
        assert np.max(np.abs(cross)) < 1e-9 * np.max(np.abs(r.grf))
        assert np.all(r.grf[:, 1] >= -1e-6)


def test_lengthening_adds_energy():
    a, b = sm.simulate("simple"), sm.simulate("lengthening")
    assert np.hypot(*b.takeoff_velocity) > np.hypot(*a.takeoff_velocity)
    assert b.contact_time > a.contact_time  # "longer contact times" (ch. II)


def test_distance_matches_ballistic_flight():
    r = sm.simulate("lengthening")
    t = np.linspace(0, 2, 400001)
    x = r.takeoff_com[0] + r.takeoff_velocity[0] * t
    y = r.takeoff_com[1] + r.takeoff_velocity[1] * t - 0.5 * params.GRAVITY * t * t
    assert x[np.argmax(y < 0)] == pytest.approx(r.distance, abs=1e-4)


def test_twomass_tab1_grf_has_passive_and_active_peak():
    r = sm.simulate("twomass")
    assert 4000 < r.passive_peak < 10000 and r.passive_peak_time < 0.04
    assert 2500 < r.active_peak < 4500 and r.active_peak_time > 0.04
    assert 0.15 < r.passive_momentum_share < 0.4  # thesis: ~25 %
    m = 75.0
    imp = np.trapezoid(r.grf - [0.0, m * params.GRAVITY], r.t, axis=0)
    v_td = (np.array([8.2, 0.0]) / (1 + 0.269) + 0.269 / 1.269 * 5.31 * np.array([np.cos(np.radians(32.7)),
                                                                                  -np.sin(np.radians(32.7))]))
    assert np.allclose(imp, m * (r.takeoff_velocity - v_td), atol=0.005 * m)  # momentum balance


def test_mujoco_twomass_agrees_with_scipy():
    ref = sm.simulate("twomass")
    mj = twomass_mujoco.simulate()
    assert mj.passive_peak == pytest.approx(ref.passive_peak, rel=0.01)  # issue: 1 %
    assert mj.active_peak == pytest.approx(ref.active_peak, rel=0.01)
    assert mj.distance == pytest.approx(ref.distance, abs=0.01)  # issue: 1 cm
    assert mj.distance == pytest.approx(ref.distance, abs=1e-3)  # measured: 0.12 mm
    assert mj.contact_time == pytest.approx(ref.contact_time, abs=1e-4)


def test_sweep_marks_optimum_and_writes_outputs(tmp_path):
    s = sm.sweep("simple", alpha0_deg=np.linspace(40, 70, 7), k=np.linspace(8e3, 30e3, 5))
    i, j = np.unravel_index(np.nanargmax(s.distance), s.distance.shape)
    assert s.optimum["distance"] == s.distance[i, j]
    assert s.distance.shape == (5, 7) and np.all(s.max_leg_shortening > 0)
    from leglab.outputs.figures import sweep_figure
    assert sweep_figure(s, tmp_path / "s.png") == str(tmp_path / "s.png")
    assert (tmp_path / "s.png").stat().st_size > 10_000
    assert np.array_equal(np.load(s.save(tmp_path / "s.npz"))["distance"], s.distance, equal_nan=True)


def test_sweep_is_identical_with_an_executor():
    from concurrent.futures import ThreadPoolExecutor
    kw = dict(alpha0_deg=np.linspace(50, 70, 3), k=np.linspace(1e4, 2e4, 2))
    with ThreadPoolExecutor(2) as ex:
        a = sm.sweep("lengthening", executor=ex, **kw)
    b = sm.sweep("lengthening", **kw)
    assert np.array_equal(a.distance, b.distance)


def test_fit_recovers_known_parameters_from_noisy_grf():
    rng = np.random.default_rng(0)
    truth = dict(k=16e3, eps=3.0e-3, mu=0.3, lam=0.27, log10_d=7.3, v2=5.0, alpha_v2_deg=30.0)
    tm = sm.TwoMass(mu=0.3, lam=0.27, log10_d=7.3, v2=5.0, alpha_v2_deg=30.0)
    true = sm.simulate("twomass", k=16e3, eps=3.0e-3, twomass=tm)
    t = true.t[::3]
    fx = true.grf[::3, 0] + rng.normal(0, 30, t.size)
    fy = true.grf[::3, 1] + rng.normal(0, 30, t.size)
    f = sm.fit(t, fx, fy, mass=75.0, v0=8.2, alpha0_deg=61.0)
    assert f.converged and f.rms_residual_N < 35.0  # at the noise level (30 N)
    for name, value in truth.items():
        assert f.parameters[name] == pytest.approx(value, rel=0.03), name


def test_read_force_csv(tmp_path):
    p = tmp_path / "f.csv"
    p.write_text("t,Fx,Fy\n" + "\n".join(f"{i * 0.001},{-i},{10 * i}" for i in range(20)))
    t, fx, fy = sm.read_force_csv(p)
    assert t.size == 20 and fy[3] == 30.0
    p.write_text("t,Fx\n0,1\n")
    with pytest.raises(ValueError, match="missing column"):
        sm.read_force_csv(p)
    p.write_text("t,Fx,Fy\n" + "\n".join(f"{i},{i}" for i in range(20)))
    with pytest.raises(ValueError, match="line 2"):
        sm.read_force_csv(p)


@pytest.mark.parametrize("kwargs,match", [
    (dict(k=-1.0), "k = "), (dict(mass=0.0), "mass"), (dict(alpha0_deg=95.0), "alpha0_deg"),
    (dict(model="three"), "model"), (dict(model="twomass", twomass=sm.TwoMass(lam=1.5)), "lam"),
])
def test_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        sm.simulate(**kwargs)


def test_fit_rejects_bad_data():
    with pytest.raises(ValueError, match="equal lengths"):
        sm.fit(np.arange(20.0), np.zeros(19), np.zeros(20), mass=75, v0=8, alpha0_deg=60)
    with pytest.raises(ValueError, match="increasing"):
        sm.fit(np.zeros(20), np.zeros(20), np.zeros(20), mass=75, v0=8, alpha0_deg=60)
