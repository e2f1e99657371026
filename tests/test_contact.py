"""Ball contact (thesis ch. V Eq. 1) and visco-elastic coupling (ch. II Eqs. 6, 9) force laws."""
import pytest

from leglab.physics import contact, params

BC = params.BALL_CONTACT
ARGS = (BC["d_x"], BC["d_y"], BC["exponent"], BC["v_unit"], BC["x_exponent"], BC["x_tau"])


def test_friction_cone_sticks_then_slips_with_a_following_anchor():
    """ball_friction_force: inside the cone the force is the spring's and the anchor rests; beyond it the force
    is +-mu F_Y and the anchor moves so that the elastic stretch relaxes towards the bound."""
    k_args = (BC["d_x"], BC["x_exponent"], BC["x_tau"])
    dy, fy = -0.05, 2000.0
    assert contact.ball_friction_force(-500.0, fy, 0.002, 0.0, 0.1, dy, *k_args, 0.8) == (-500.0, 0.0)
    fx, rate = contact.ball_friction_force(-3000.0, fy, 0.012, 0.0, 1.0, dy, *k_args, 0.8)
    assert fx == pytest.approx(-1600.0)  # mu F_Y
    k = BC["d_x"] * abs(dy) ** BC["x_exponent"]
    s_dot = (1600.0 / k - 0.012) / BC["x_tau"]  # -k (s + tau s') = F_X
    assert rate == pytest.approx(1.0 - s_dot)
    assert contact.ball_friction_force(-3000.0, fy, 0.012, 0.0, 1.0, dy, *k_args, -1.0) == (-3000.0, 0.0)  # no cone
    assert contact.ball_friction_force(0.0, 0.0, 0.012, 0.0, 1.0, 0.01, *k_args, 0.8) == (0.0, 0.0)  # no contact


def test_no_force_above_ground():
    assert contact.ball_contact_force(0.01, 1.0, 0.001, -1.0, *ARGS) == (0.0, 0.0)
    assert contact.ball_contact_force(0.01, 1.0, 0.0, -1.0, *ARGS) == (0.0, 0.0)


def test_vertical_law_values():
    # static: F_Y = d_Y |dy|^3 ; 7.37 cm carries 4 kN (thesis: predicted foot displacement ~7 cm)
    fx, fy = contact.ball_contact_force(0.0, 0.0, -0.0737, 0.0, *ARGS)
    assert fy == pytest.approx(1e7 * 0.0737 ** 3, rel=1e-12) and fy == pytest.approx(4003, rel=1e-3)
    # moving down at 1 m/s doubles the force: -(sgn(dy) + v_Y) = 1 + 1
    assert contact.ball_contact_force(0.0, 0.0, -0.05, -1.0, *ARGS)[1] == pytest.approx(2 * 1e7 * 0.05 ** 3)


def test_contact_does_not_pull():
    # rising faster than 1 m/s: the printed law would pull; leglab floors F_Y at 0 and drops F_X with it
    assert contact.ball_contact_force(0.02, 0.0, -0.01, 1.5, *ARGS) == (0.0, 0.0)


def test_horizontal_law_opposes_displacement_and_velocity():
    fx, fy = contact.ball_contact_force(0.01, 0.0, -0.05, 0.0, *ARGS)
    assert fx == pytest.approx(-5e6 * 0.01 * 0.05) and fy > 0
    assert contact.ball_contact_force(0.0, 2.0, -0.05, 0.0, *ARGS)[0] == pytest.approx(-5e6 * 0.004 * 2.0 * 0.05)
    printed = (BC["d_x"], BC["d_y"], 3.0, 1.0, 3.0, 0.0)
    assert contact.ball_contact_force(0.01, 5.0, -0.05, 0.0, *printed)[0] == pytest.approx(-5e6 * 0.01 * 0.05 ** 3)


def test_coupling_law():
    c, d, nu = 2e7, 3e7, 3.0
    assert contact.coupling_force(0.02, 0.0, c, d, nu) == pytest.approx(-c * 0.02 ** 3)
    assert contact.coupling_force(-0.02, 0.0, c, d, nu) == pytest.approx(c * 0.02 ** 3)  # restoring both ways
    assert contact.coupling_force(0.0, 5.0, c, d, nu) == 0.0  # force grows gradually from zero displacement
    assert contact.coupling_force(0.01, 1.0, c, d, nu) == pytest.approx(-(c + d) * 1e-6)
    # dissipative: damping force opposes the rate
    assert contact.coupling_force(0.01, 1.0, 0.0, d, nu) < 0 < contact.coupling_force(0.01, -1.0, 0.0, d, nu)


HP = params.HEEL_PAD


def test_heel_pad_law_values_and_continuity():
    d, n, vu = HP["d"], HP["exponent"], HP["v_unit"]
    assert contact.heel_pad_force(0.0, 2.0, d, n, vu) == 0.0 and contact.heel_pad_force(-0.01, 2.0, d, n, vu) == 0.0
    # static: d delta^n; 1 cm carries 2 kN (thesis ch. III: heel pad deformations of about 1 cm)
    assert contact.heel_pad_force(0.01, 0.0, d, n, vu) == pytest.approx(d * 1e-6, rel=1e-12)
    assert contact.heel_pad_force(0.01, 0.0, d, n, vu) == pytest.approx(2000.0)
    # compressing at v_unit doubles it (the damping of ch. V Eq. 1a); releasing faster than v_unit: no pull
    assert contact.heel_pad_force(0.01, vu, d, n, vu) == pytest.approx(2 * d * 1e-6)
    assert contact.heel_pad_force(0.01, -1.5 * vu, d, n, vu) == 0.0
    # continuous at the boundary: the force vanishes with the deformation, at any rate
    assert contact.heel_pad_force(1e-5, 3.0, d, n, vu) < 1e-3
