"""Each ch. V definition as the thesis writes it, tested so that the other readings the text could be given fail
(issue 30, item 2; the readings and their effects: leglab.studies.mechanics, docs/discussion.md)."""
from types import SimpleNamespace

import numpy as np
import pytest

from leglab import analysis
from leglab.jumpers import longjump
from leglab.physics import params
from leglab.physics.chain import Chain
from leglab.physics.grf import ACTIVE_PEAK_MIN_RISE, grf_peaks
from leglab.studies import mechanics
from leglab.util.errors import InfeasibleTouchdown

T_C = 0.12


def _stance(n=601, k=20e3, psi_swing=0.4):
    """A synthetic stance whose leg is an ideal spring of stiffness k under the text's reading: the ball (r_B) sinks,
    l0 runs linearly from l(TD) to l(TO), and |F| = k (l0 - l) with F pointing away from the leg axis."""
    t = np.linspace(0.0, T_C, n)
    s = np.sin(np.pi * t / T_C)
    l0 = 1.0 + 0.1 * t / T_C                       # rest length: 1.0 m at touch-down, 1.1 m at take-off
    short = 0.08 * s                               # leg shortening, 0 at both ends
    length = l0 - short
    theta = np.radians(60.0) + 0.8 * t / T_C       # leg angle sweeping forward
    ball = np.column_stack([0.01 * t / T_C, -0.06 * s])   # the ball sinks 6 cm and slides 1 cm
    com = ball + length[:, None] * np.column_stack([-np.cos(theta), np.sin(theta)])
    psi = theta + 0.35 + psi_swing * (t / T_C - 0.5)  # the force is not along the leg
    grf = (k * short)[:, None] * np.column_stack([np.cos(np.pi - psi), np.sin(psi)])
    return SimpleNamespace(t=t, com=com, ball=ball, grf=grf, contact_time=T_C)


def test_leg_stiffness_is_the_amount_of_the_grf_over_the_shortening_to_the_sunken_ball():
    """Eq. 2 with l = |COM - r_B| (the ball of Eq. 1, which sinks by Delta y), F_G = |F|, l0 linear in time: a
    spring of 20 kN/m reads 20 kN/m with STV 0; every other reading reads something else."""
    r = _stance()
    k_act, stv = analysis.active_stiffness(r)
    assert k_act == pytest.approx(20e3, rel=1e-9) and stv < 1e-9
    assert (k_act, stv) == pytest.approx(mechanics.k_act_reading(r), rel=1e-12)
    for kw in ({"length_to": "ground"}, {"force": "vertical"}, {"force": "axial"}, {"rest": "touchdown"}):
        k_other, stv_other = mechanics.k_act_reading(r, **kw)
        assert abs(k_other / 20e3 - 1.0) > 0.02 or stv_other > 0.02, kw


def test_joint_stiffness_uses_nominal_angles_linear_in_time():
    """Eq. 4 with phi0(t) linear from the touch-down to the take-off angle ("linear changes of the nominal positions
    with respect to time"): a joint spring of constant c reads c; a constant phi0 = phi(TD) would not."""
    t = np.linspace(0.0, T_C, 401)
    s = np.sin(np.pi * t / T_C)
    phi0 = np.column_stack([np.radians(110 + 10 * t / T_C), np.radians(160 + 15 * t / T_C), np.full_like(t, np.pi)])
    phi = phi0 - np.column_stack([0.5 * s, 0.4 * s, 0.1 * s])
    c = np.array([300.0, 700.0, 500.0])
    torque = c * (phi0 - phi)
    theta = np.column_stack([np.zeros_like(t), phi[:, 0] - np.pi, np.pi - phi[:, 1], phi[:, 2] - np.pi])
    tq = np.column_stack([np.zeros_like(t), torque[:, 0], -torque[:, 1], torque[:, 2]])
    r = SimpleNamespace(t=t, joint_angles=theta, joint_torques=tq, contact_time=T_C)
    _, cij = analysis.joint_stiffness(r)
    inner = (t > 0.05 * T_C) & (t < 0.95 * T_C)
    assert np.allclose(cij[inner, :2], c[:2], rtol=1e-9)
    _, rc = analysis.stiffness_ratio(r)
    assert np.allclose(rc[inner], c[0] / c[1], rtol=1e-9)
    constant_phi0 = (phi[0, :2] - phi[:, :2])
    with np.errstate(divide="ignore", invalid="ignore"):
        assert not np.allclose((torque[:, :2] / -constant_phi0)[inner], c[:2], rtol=0.05)


def _bump(rise):
    """A passive peak of 6 kN at 20 ms, a trough of 2.5 kN, then a second hump ``rise`` above the trough."""
    t = np.linspace(0.0, T_C, 601)
    passive = 6000.0 * np.exp(-0.5 * ((t - 0.020) / 0.006) ** 2)
    plateau = 2500.0 * np.clip(t / 0.03, 0, 1) * np.clip((T_C - t) / 0.05, 0, 1)
    active = rise * 2500.0 * np.exp(-0.5 * ((t - 0.055) / 0.010) ** 2)
    return t, passive + plateau + active


@pytest.mark.parametrize("rise, is_peak", [(0.03, False), (0.08, False), (0.2, True), (0.5, True)])
def test_the_active_peak_is_a_peak_only_if_it_rises_clearly_above_the_minimum_before_it(rise, is_peak):
    """A local maximum after the trough counts as the active peak only with a rise of ACTIVE_PEAK_MIN_RISE of its
    value ("clearly separated"); the rise is reported either way (the any-local-maximum reading would count 3 %)."""
    t, fy = _bump(rise)
    passive, active = grf_peaks(t, fy, T_C, passive_until=0.04)
    assert passive.value == pytest.approx(fy[np.argmin(abs(t - 0.020))], rel=0.01)
    assert active.rise is not None and (active.rise >= ACTIVE_PEAK_MIN_RISE) == is_peak
    assert (active.value is not None) == is_peak
    if is_peak:
        assert 0.045 < active.time < 0.065


def test_heel_load_is_reported_as_intervals():
    """A heel that is loaded, lifts and strikes again has two intervals, not one [first, last] that hides the gap."""
    t = np.arange(0, 0.1001, 0.001)
    m01 = np.zeros_like(t)
    m01[(t > 0.0005) & (t < 0.0035)] = -50.0
    m01[(t > 0.0155) & (t < 0.0295)] = -400.0
    r = SimpleNamespace(t=t, ball_torque=m01, contact_time=0.1)
    assert np.allclose(analysis.heel_load_intervals(r), [[0.001, 0.003], [0.016, 0.029]])
    assert analysis.heel_load_intervals(SimpleNamespace(t=t, ball_torque=0 * t, contact_time=0.1)) == []


def test_fibre_extension_onset_is_net_extension_not_the_first_lengthening():
    """Fig. 6's delay of the fibres' extension: fibres that shorten first (as the text says of VAS) extend when they
    pass their touch-down length again, not when they start to lengthen."""
    t = np.arange(0, 0.1001, 0.0002)
    lce = 0.08 - 0.002 * np.sin(np.pi * t / 0.04) * (t < 0.04) + 0.01 * np.clip(t - 0.04, 0, None) / 0.06
    r = SimpleNamespace(t=t, lce={"VAS": lce}, contact_time=0.1)
    onset = analysis.ce_extension_onsets(r)["VAS"]
    assert 0.040 <= onset <= 0.0412
    assert np.flatnonzero(np.diff(lce) > 0)[0] * 0.0002 < 0.025  # the lengthening reading would say ~20 ms


@pytest.fixture(scope="module")
def thesis_jump():
    return longjump.simulate(dict(params.THESIS_OPTIMUM_ONSETS), longjump.LongJumper())


def test_fig4_uses_mujocos_own_ball_acceleration(thesis_jump):
    """Fig. 4's inverse dynamics with MuJoCo's qacc of the ball and every recorded generalised force gives back the
    recorded GRF to 1e-6 N over the whole stance; the numerical derivative of the ball velocity (the old reading)
    misses it by kN at the impact."""
    r = thesis_jump
    mask, _ = analysis.contact_phase(r)
    chain = Chain(params.ONE_LEG_SEGMENTS)
    grad = np.gradient(r.ball_velocity[mask], r.t[mask], axis=0)
    err_qacc, err_grad = 0.0, 0.0
    for k in range(int(mask.sum())):
        phi, dphi = np.cumsum(r.joint_angles[mask][k]), np.cumsum(r.joint_velocities[mask][k])
        tq = r.generalized_forces[mask][k, 2:]
        for acc, slot in ((r.coordinate_accelerations[mask][k, :2], 0), (grad[k], 1)):
            f = chain.base_reaction(phi, dphi, chain.accelerations(phi, dphi, tq, base_acc=acc), base_acc=acc)
            e = float(np.max(np.abs(f - r.grf[mask][k])))
            err_qacc, err_grad = (max(err_qacc, e), err_grad) if slot == 0 else (err_qacc, max(err_grad, e))
    assert err_qacc < 1e-6 and err_grad > 100.0
    # force_decomposition's 'no muscle' curve is the M01 + qacc one
    td, _, f_no_muscle = analysis.force_decomposition(r, chain)
    k = len(td) // 5
    phi, dphi = np.cumsum(r.joint_angles[mask][k]), np.cumsum(r.joint_velocities[mask][k])
    acc = r.coordinate_accelerations[mask][k, :2]
    tp = np.array([r.ball_torque[mask][k], 0.0, 0.0, 0.0])
    expect = chain.base_reaction(phi, dphi, chain.accelerations(phi, dphi, tp, base_acc=acc), base_acc=acc)[1]
    assert f_no_muscle[k] == pytest.approx(expect, rel=1e-12)


def test_the_heel_intervals_of_the_default_are_disjoint_and_in_contact(thesis_jump):
    iv = analysis.heel_load_intervals(thesis_jump)
    flat = [x for pair in iv for x in pair]
    assert iv and flat == sorted(flat) and all(a <= b for a, b in iv) and flat[-1] <= thesis_jump.contact_time


def test_the_touchdown_fibre_readings_measured_against_the_thesis_q0(thesis_jump):
    """The study's touch-down fibre measurements (leglab.studies.mechanics): its q(0) of VAS for steady fibres is the
    engine's (two implementations), isometric fibres need SOL q > 1 for the thesis's N_PREACT 0.23 (so the thesis's
    stimulation is infeasible with them), and the thesis's q(0) = 0.31 needs fibres lengthening faster than the MTC."""
    jumper = longjump.LongJumper()
    assert mechanics.touchdown_q(jumper, 1.0) == pytest.approx(thesis_jump.q_touchdown["VAS"], rel=1e-12)
    needs = mechanics.isometric_needs(jumper)
    assert needs["SOL"] > 1.0 and 0.0 < needs["VAS"] < 1.0
    with pytest.raises(InfeasibleTouchdown, match="SOL"):
        longjump.simulate(dict(params.THESIS_OPTIMUM_ONSETS), jumper.with_(fibres="isometric"))
    beta = mechanics.v_ce_scale_for_thesis_q(jumper)
    assert beta > 1.0 and mechanics.touchdown_q(jumper, beta) == pytest.approx(mechanics.THESIS_Q_VAS_0, abs=1e-9)
    q_iso = mechanics.touchdown_q(jumper, 0.0)
    assert q_iso > thesis_jump.q_touchdown["VAS"] > mechanics.THESIS_Q_VAS_0  # steady is the nearer of the two readings


def test_the_one_way_heel_never_fixes_the_foot_again():
    """The latched reading of the heel (fixed until its first release, then free for good) is what the study runs:
    after the release the foot rotates past the fixation angle, which the unilateral limit never allows."""
    jumper = longjump.LongJumper()
    limit = np.radians(jumper.touchdown.foot_deg)
    r = mechanics.heel_release_latched(jumper)
    first = analysis.heel_load_intervals(r)[0]
    assert first[1] < 0.005
    foot = r.joint_angles[:, 0]
    assert foot.max() > limit + np.radians(1.0)
    held = longjump.simulate(dict(params.THESIS_OPTIMUM_ONSETS), jumper)
    assert held.joint_angles[:, 0].max() <= limit + np.radians(0.5)  # the default's limit holds (soft: < 0.5 deg)


def test_the_stored_study_is_of_this_model(thesis_jump):
    """docs/mechanics.json (scripts/mechanics_study.py) is the study of the current default: its reference case is
    this jump, to the last digits (regenerate it when the model changes)."""
    import json
    from pathlib import Path
    doc = json.loads((Path(__file__).resolve().parents[1] / "docs" / "mechanics.json").read_text())
    ref = doc["models"][0]
    assert ref["choice"] == "reference"
    assert ref["outcomes"]["distance_m"] == pytest.approx(thesis_jump.distance, abs=1e-9)
    assert ref["outcomes"]["k_act_kN_per_m"] == pytest.approx(analysis.active_stiffness(thesis_jump)[0] / 1e3, rel=1e-9)
