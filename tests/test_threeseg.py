"""Thesis ch. III: closed forms (Tab. 1, Tab. 2) against numerics, symmetry, energy conservation."""
import math

import numpy as np
import pytest

from leglab.analytic import threeseg as ts

TAB1 = [(1.0, 90.0, 0.0), (1.25, 126.9, 36.9), (1.5, 138.2, 48.1), (2.0, 150.0, 58.8), (2.5, 156.4, 65.1),
        (3.0, 160.5, 70.1), (10.0, 174.3, 81.2)]
TAB2 = [(0.5, 0.483, 36.7, 100.8), (1.0, 0.464, 54.7, 135.8), (1.5, 0.442, 71.6, 157.5), (2.0, 0.414, 90.0, 171.0),
        (2.5, 0.380, 114.1, 178.2)]


@pytest.mark.parametrize("k,phi23,phi12", TAB1)
def test_tab1_knee_critical_angle(k, phi23, phi12):
    crit, ref = ts.knee_critical_angle(k)
    assert crit == pytest.approx(phi23, abs=0.05)
    # phi12,Ref sits on a very flat minimum; the thesis values (up to 3.1 deg off at k = 10) all lie where
    # the h3 = 0 line is within 0.05 deg of its minimum
    line = lambda p12: math.degrees(math.atan2(math.sin(math.radians(p12)), math.cos(math.radians(p12)) - k))
    assert line(phi12) - crit < 0.05 if k > 1 else ref == pytest.approx(phi12, abs=0.05)
    # and the closed form is the true minimum of Eq. 12b
    grid = np.linspace(1e-3, 180, 360001)
    vals = np.degrees(np.arctan2(np.sin(np.radians(grid)), np.cos(np.radians(grid)) - k))
    assert vals.min() == pytest.approx(crit, abs=1e-3) and grid[np.argmin(vals)] == pytest.approx(ref, abs=1e-2)


@pytest.mark.parametrize("nu,l2,phib,phi0", TAB2)
def test_tab2_closed_forms(nu, l2, phib, phi0):
    l2c, pb, p0 = ts.critical_nominal_angle(nu)
    assert l2c == pytest.approx(l2, abs=5e-4)
    assert pb == pytest.approx(phib, abs=0.05)
    assert p0 == pytest.approx(phi0, abs=0.05)
    a, b, _ = ts.bifurcation_extremes(l2c, nu)
    assert b == pytest.approx(0.0, abs=1e-12)  # Eq. A13 is the vanishing square root of Eq. A12


@pytest.mark.parametrize("l2,nu", [(0.47, 1.5), (0.42, 2.0)])
def test_extremes_are_stationary_points_of_a10(l2, nu):
    """Where Eq. A12 has real roots (B >= 0), both extremes exist and are stationary points of Eq. A10."""
    _, b, ext = ts.bifurcation_extremes(l2, nu)
    assert b >= 0 and all(pb is not None for pb in ext)
    for pb in ext:
        h = 1e-4
        d = (ts.nominal_angle_at_bifurcation(pb + h, l2, nu) - ts.nominal_angle_at_bifurcation(pb - h, l2, nu)) / (2 * h)
        assert abs(d) < 1e-6


def test_no_extremes_where_a12_has_no_real_root():
    """B < 0 in Eq. A12 (e.g. lambda2 = 0.45, nu = 1): no extreme of the bifurcation angle."""
    _, b, ext = ts.bifurcation_extremes(0.45, 1.0)
    assert b < 0 and ext == [None, None]


@pytest.mark.parametrize("phi0,nu", [(150, 2.0), (150, 1.0), (120, 1.0), (100, 1.5)])
def test_symmetric_loading_stays_symmetric_until_the_closed_form_bifurcation(phi0, nu):
    d = ts.HUMAN
    path = ts.shortening_path(d, ts.Springs.symmetric(d, phi0, nu=nu), step=0.001)
    assert path.ended_at_bifurcation
    assert np.max(np.abs(path.phi12 - path.phi23)) < 1e-9  # exactly symmetric (phi12 = phi23)
    assert math.degrees(path.phi12[-1]) == pytest.approx(ts.symmetric_bifurcation(phi0, d.lambda2, nu), abs=0.01)
    assert np.all(np.diff(path.force) >= -1e-9)  # the leg force grows while shortening


@pytest.mark.parametrize("phi0,nu", [(150, 2.0), (130, 1.0), (110, 1.5)])
def test_numeric_bifurcation_solver_matches_closed_form_on_the_symmetric_axis(phi0, nu):
    d = ts.HUMAN
    res = ts.asymmetric_working_range(d, phi0, phi0, nu)
    pb = ts.symmetric_bifurcation(phi0, d.lambda2, nu)
    assert res["phi12_b_deg"] == pytest.approx(pb, abs=1e-6) and res["phi23_b_deg"] == pytest.approx(pb, abs=1e-6)
    assert res["r_c"] == pytest.approx(d.r_lambda, rel=1e-8)  # stiffness equilibrium (Eq. 11)
    assert res["dlambda"] == pytest.approx(ts.symmetric_working_range(phi0, d.lambda2, nu)[1], abs=1e-9)


def test_fig11b_optimum():
    """Thesis: for nu = 2 and 2:5:5 the working range is largest near phi12 = 120, phi23 = 160 deg, R_C = 0.8."""
    res = ts.asymmetric_working_range(ts.HUMAN, 120.0, 160.0, 2.0)
    assert res["r_c"] == pytest.approx(0.8, abs=0.05)
    assert res["dlambda"] > 0.6
    sym = ts.asymmetric_working_range(ts.HUMAN, 140.0, 140.0, 2.0)
    assert res["dlambda"] > sym["dlambda"]  # better beside the symmetric axis


def test_equilibrium_forms_agree():
    d = ts.HUMAN
    rng = np.random.default_rng(2)
    s = ts.Springs(math.radians(140), math.radians(160), 0.8, 2.0)
    solved = 0
    for _ in range(20):
        lam = rng.uniform(0.5, 0.9)
        x = ts.solve_configuration(d, s, lam, [math.radians(110), math.radians(130)])
        if x is None:
            continue
        solved += 1
        h1, h3 = ts.joint_distances(d, *x)
        m12, m23 = s.torques(*x)
        assert m12 * h3 + m23 * h1 == pytest.approx(0.0, abs=1e-12)  # Eq. 5
        assert ts.leg_force(d, s, *x) == pytest.approx(ts.leg_force_from_torques(d, s, *x), rel=1e-9)  # Eq. 7 vs 4a,b
        f, res = ts.general_equilibrium(d, s, *x)
        assert np.max(np.abs(res)) < 1e-12  # Eq. 2a-c with M01 = 0
        r = ts.segment_vectors(d, *x).sum(0)
        assert np.hypot(*f) == pytest.approx(ts.leg_force(d, s, *x), rel=1e-9) and abs(r[0] * f[1] - r[1] * f[0]) < 1e-12
    assert solved >= 15  # the check ran on most of the lengths drawn, not on none


def test_leg_force_is_minus_energy_gradient_along_the_path():
    """Virtual work: F_leg = -dU/dr along the equilibrium path (also with the biarticular spring)."""
    d = ts.HUMAN
    for s in (ts.Springs.symmetric(d, 150, nu=2.0), ts.Springs(math.radians(140), math.radians(155), 0.6, 1.5, c13=0.05)):
        p = ts.shortening_path(d, s, step=0.001)
        e = s.energy(p.phi12, p.phi23)
        f_vw = -np.gradient(e, p.length)
        sel = slice(10, -5)  # away from the one-sided differences at the ends
        assert np.allclose(f_vw[sel], p.force[sel], rtol=2e-3, atol=1e-4)


def test_hop_conserves_energy():
    r = ts.simulate(ts.HopSetup(v0=(2.0, -1.0), alpha0_deg=75.0), dt=2e-4)
    e = r.energy
    assert (e.max() - e.min()) / e[0] < 1e-7
    assert r.contact_time is not None and r.peak_force > 0


@pytest.mark.slow
def test_vertical_hop_is_symmetric():
    r = ts.simulate(ts.HopSetup(v0=(0.0, -1.0), alpha0_deg=90.0), dt=1e-4)
    assert r.takeoff_velocity[1] == pytest.approx(1.0, abs=1e-3)
    assert abs(r.takeoff_velocity[0]) < 1e-9


@pytest.mark.parametrize("make,match", [
    (lambda: ts.LegDesign(0.2, 0.4, 0.5), "sum to"),
    (lambda: ts.LegDesign(-0.2, 0.7, 0.5), "lambda1"),
    (lambda: ts.Springs(math.radians(190), 2.0), "phi12_0"),
    (lambda: ts.Springs(2.0, 2.0, nu=0.0), "nu"),
    (lambda: ts.lambda2_crit(4.0), "nu"),
    (lambda: ts.knee_critical_angle(0.5), "lambda2_over_lambda1"),
    (lambda: ts.symmetric_bifurcation(200.0, 0.4, 1.0), "phi0_deg"),
])
def test_bad_input(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_no_equilibrium_is_reported_not_nan():
    d = ts.HUMAN
    s = ts.Springs.symmetric(d, 150, nu=2.0)
    assert ts.solve_configuration(d, s, 1.5, [2.0, 2.0]) is None  # longer than the leg: no solution
    with pytest.raises(RuntimeError, match="no torque equilibrium"):  # a hop that bends past the bifurcation
        ts.simulate(ts.HopSetup(springs=ts.Springs.symmetric(d, 150, nu=1.0, c23=200.0), v0=(0.0, -6.0)))
