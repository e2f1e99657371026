"""Thesis ch. IV two-segment leg: muscle law, design relations, Fig. 2 case, energy bookkeeping."""
import numpy as np
import pytest

from leglab.analytic import twoseg as tw
from leglab.physics import knee_extensor as ke
from leglab.physics import muscle as mus
from leglab.physics.params import GRAVITY


def test_ch4_force_velocity_law():
    vmax, g = 1.12, 5.0
    assert ke.ce_force_ch4(0.0, vmax, g, 1.8) == pytest.approx(1.0)
    assert ke.ce_force_ch4(-vmax, vmax, g, 1.8) == pytest.approx(0.0)
    assert ke.ce_force_ch4(1e6, vmax, g, 1.8) == pytest.approx(1.8 + 0.8 / (7.56 * 5), rel=1e-6)  # N_ECC ~ 1.8
    v = np.concatenate([np.linspace(-vmax, 0, 50), np.linspace(1e-6, 3, 50)])
    f = ke.ce_force_ch4(v, vmax, g, 1.8)
    assert np.all(np.diff(f) > 0)
    assert np.allclose(ke.ce_velocity_ch4(f, vmax, g, 1.8), v, atol=1e-12)


def test_ch4_stress_strain_is_continuous_with_given_modulus():
    c2, c3, ec = 1.75, 1.5e9, 0.035
    s = ke.stress_strain(np.array([ec - 1e-9, ec + 1e-9]), c2, c3, ec)
    assert s[1] - s[0] == pytest.approx(c3 * 2e-9, rel=1e-3)  # continuous value and slope c3 at eps_c
    assert ke.stress_strain(-0.01, c2, c3, ec) == 0.0
    e = np.linspace(0.001, ec, 20)
    ratio = ke.stress_strain(2 * e[:5], c2, c3, ec) / ke.stress_strain(e[:5], c2, c3, ec)
    assert np.allclose(ratio, 2 ** c2)  # power law below eps_c


def test_design_relations():
    p = tw.TwoSegLeg()
    assert p.fibre_length == pytest.approx(0.08)
    vol = p.fibre_area * p.fibre_length + p.tendon_area * p.tendon_length
    assert p.density * vol == pytest.approx(p.m_mtc, rel=1e-12)  # Eq. A8
    assert p.f_max == pytest.approx(12.8e3, rel=0.01)  # "F_MAX of approximately 13 kN"
    assert p.v_max == pytest.approx(14 * 0.08)


def test_fig2_case():
    r = tw.simulate()
    assert r.distance == pytest.approx(6.3, abs=0.01)  # the moment arm was calibrated to this: a regression check only
    assert r.takeoff_angle_deg == pytest.approx(14.0, abs=1.5)  # thesis ~14 deg
    assert 4000 < r.first_peak < 6000  # thesis ~5 kN in the first 20 ms
    assert 230 < r.energy_lost < 340  # thesis ~280 J
    assert not r.singular_knee


def test_energy_bookkeeping():
    r = tw.simulate()
    w = tw.work_loops(r)["work"]
    assert w["leg"] == pytest.approx(r.energy_lost, rel=2e-3)  # energy lost by the mass = work absorbed by the leg
    assert w["MTC"] == pytest.approx(w["CE"] + w["SE"], rel=1e-3, abs=0.5)
    assert abs(w["SE"]) < 1.0  # the tendon returns what it stores (slack at touch-down and take-off)


def test_moment_arm_dependence_is_monotonic():
    d = [tw.simulate(moment_arm=r).distance for r in (0.035, 0.042, 0.05)]
    assert d[0] < d[1] < d[2]


def test_singular_stretched_knee_is_reported():
    """Nearly straight and pushed straight: d -> 0 with F_MTC > 0; the run stops and says so."""
    r = tw.simulate(knee0_deg=179.0, alpha0_deg=80.0, v0x=2.0, v0y=-0.2)
    assert r.singular_knee and r.contact_time is None and r.distance is None
    assert np.degrees(r.joint_angles[-1, 0]) == pytest.approx(179.9, abs=0.01)


@pytest.mark.parametrize("kwargs,match", [
    (dict(moment_arm=0.0), "moment_arm"), (dict(knee0_deg=180.0), "knee0_deg"), (dict(mass=-80.0), "mass"),
    (dict(fibre_ratio=1.2), "fibre_ratio"), (dict(n_ecc=0.9), "n_ecc"),
])
def test_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        tw.simulate(**kwargs)


def test_force_length_extension_of_fig7():
    """ch. IV Fig. 7 (x): an extensor force-length relation (l_opt = 1.4 l_f) lowers the isometric force the fibres
    start at (f_L(1/1.4) = 0.74 with the VSB width 0.56), so the jump is shorter; off (0) it is ch. IV's muscle."""
    base = tw.simulate()
    off = tw.simulate(fl_opt_ratio=0.0)
    assert off.distance == base.distance
    fl = tw.simulate(fl_opt_ratio=1.4)
    assert fl.distance < base.distance - 0.3
    assert float(mus.force_length(1 / 1.4, 0.56)) == pytest.approx(1 - ((1 / 1.4 - 1) / 0.56) ** 2)
    with pytest.raises(ValueError, match=r"fl_opt_ratio = 0.2 is out of range"):
        tw.simulate(fl_opt_ratio=0.2)


@pytest.mark.parametrize("moment_arm", [0.035, 0.05])
def test_distance_is_the_ballistic_flight_of_the_takeoff_state(moment_arm):
    """Independent of the calibration and of Eq. A10's code: fly the COM from the recorded take-off state (last
    sample) on a parabola to height 0, the root of y + vy t - g t^2 / 2 found by numpy, and measure x there."""
    r = tw.simulate(moment_arm=moment_arm)
    (x, y), (vx, vy) = r.com[-1], r.com_velocity[-1]
    t_land = max(np.roots([-0.5 * GRAVITY, vy, y]).real)
    assert r.distance == pytest.approx(x + vx * t_land, abs=1e-9)
    # and the take-off itself: the leg force has returned to zero and the leg is back at its touch-down length
    assert abs(r.f_g[-1]) < 1e-6 * r.peak_force
    assert r.leg_length[-1] == pytest.approx(r.leg_length[0], rel=0.02)
