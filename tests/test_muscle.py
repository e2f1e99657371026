"""Defining properties of the Van Soest & Bobbert MTC law (VSB §5, §6), for both force-velocity versions."""
import numpy as np
import pytest

from leglab.physics import muscle as mus
from leglab.physics import params

VARIANTS = [params.VARIANTS[v] for v in ("vansoest1993", "casius2013")]
IDS = ["1993", "2003"]


@pytest.mark.parametrize("c", VARIANTS, ids=IDS)
def test_isometric_force_at_optimum_is_fmax(c):
    assert mus.ce_force(0.0, 1.0, 1.0, c) == pytest.approx(1.0, abs=1e-14)
    assert mus.ce_velocity(1.0, 1.0, 1.0, c) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("c", VARIANTS, ids=IDS)
@pytest.mark.parametrize("l_rel", [0.7, 1.0, 1.2])
def test_concentric_force_vanishes_at_vmax(c, l_rel):
    vmax = mus.max_shortening_velocity(1.0, l_rel, c)
    assert mus.ce_force(-vmax, 1.0, l_rel, c) == pytest.approx(0.0, abs=1e-12)
    assert mus.ce_force(-0.99 * vmax, 1.0, l_rel, c) > 0.0
    if l_rel <= 1.0:  # v_max = b_rel/a_rel = 12.68 l_opt/s at full activation (VSB §4a)
        assert vmax == pytest.approx(c.b_rel / c.a_rel * mus.force_length(l_rel, c.width))


def test_eccentric_asymptote_2003():
    c = params.VARIANTS["casius2013"]
    for q, l_rel in [(1.0, 1.0), (0.6, 0.9)]:
        f_iso = q * mus.force_length(l_rel, c.width)
        v = np.array([1e2, 1e3, 1e4])
        s_lin = c.vfactmin * c.b_rel / (c.slopfac * c.q0 * mus.force_length(1 + 0.95 * c.width, c.width) * (1 + c.a_rel))
        assert s_lin == pytest.approx(378.25, rel=1e-3)  # VSB §5C
        excess = mus.ce_force(v, q, l_rel, c) - v / s_lin - c.f_asym * f_iso
        assert np.all(np.abs(excess) < np.array([0.1, 0.01, 0.001]) * f_iso)  # -> f_asym q f_L + v/s_lin
        assert np.all(np.diff(mus.ce_force(np.linspace(0, 50, 200), q, l_rel, c)) > 0)


def test_eccentric_asymptote_1993_and_linear_branch():
    c = params.VARIANTS["vansoest1993"]
    v = np.linspace(1e-3, 10, 500)
    f = mus.ce_force(v, 1.0, 1.0, c)
    assert np.all(f < c.f_asym) and f[-1] > 1.45  # approaches f_asym F_MAX
    far = mus.ce_force(np.array([100.0, 200.0]), 1.0, 1.0, c)
    assert far[1] - far[0] == pytest.approx(100.0 / c.s_lin, rel=1e-9)  # linear branch slope 1/s_lin
    assert far[0] > c.f_asym  # force can exceed f_asym slightly at very high stretch velocity (VSB §5B)


@pytest.mark.parametrize("c", VARIANTS, ids=IDS)
@pytest.mark.parametrize("q,l_rel", [(1.0, 1.0), (0.5, 0.8), (0.9, 1.3)])
def test_isometric_slope_ratio_is_slopfac(c, q, l_rel):
    h = 1e-7
    f0 = mus.ce_force(0.0, q, l_rel, c)
    conc = (f0 - mus.ce_force(-h, q, l_rel, c)) / h
    ecc = (mus.ce_force(h, q, l_rel, c) - f0) / h
    assert ecc / conc == pytest.approx(c.slopfac, rel=1e-4)


def test_series_and_parallel_elastic_elements():
    c = params.VARIANTS["casius2013"]
    for _name, (f_max, l_opt, l_se0) in params.MUSCLE_TABLE.items():
        assert mus.se_force(1.04 * l_se0, f_max, l_se0, 0.04) == pytest.approx(f_max, rel=1e-12)
        assert mus.se_force(l_se0, f_max, l_se0, 0.04) == 0.0
        assert mus.se_force(0.9 * l_se0, f_max, l_se0, 0.04) == 0.0
        for slack in (1.4, 1.5):
            fpe = mus.pe_force(1 + c.width, l_opt, f_max, c.width, slack, 0.5)
            assert fpe == pytest.approx(0.5 * f_max, rel=1e-12)
            assert mus.pe_force(slack, l_opt, f_max, c.width, slack, 0.5) == 0.0


def test_pe_stiffness_matches_table():
    # VSB §4a lists k_PE for PE slack 1.4: SOL 5.17e7 N/m^2
    f_max, l_opt, _ = params.MUSCLE_TABLE["SOL"]
    k = mus.pe_force(1.5, l_opt, f_max, 0.56, 1.4, 0.5) / ((0.1 * l_opt) ** 2)
    assert k == pytest.approx(5.17e7, rel=2e-3)


@pytest.mark.parametrize("variant,q_max", [("vansoest1993", 0.9974), ("casius2013", 0.9881), ("wong2016", 0.9987)])
def test_active_state_range(variant, q_max):
    c = params.VARIANTS[variant]
    assert mus.active_state(0.0, 1.0, c) == pytest.approx(c.q0)
    assert mus.active_state(1.0, 1.0, c) == pytest.approx(q_max, abs=1.5e-4)  # VSB §6 table (4 digits)
    g = np.linspace(0, 1, 101)
    assert np.all(np.diff(mus.active_state(g, 1.0, c)) > 0)


def test_gamma_inverts_active_state():
    c = params.VARIANTS["casius2013"]
    g = np.linspace(0.001, 1.0, 50)
    for l_rel in (0.6, 1.0, 1.4):
        q = mus.active_state(g, l_rel, c)
        assert np.allclose(mus.gamma_from_active_state(q, l_rel, c), g, rtol=1e-10)


@pytest.mark.parametrize("c", VARIANTS + [params.VARIANTS["wong2016"]], ids=IDS + ["wong"])
def test_inversion_is_exact_over_the_whole_range(c):
    rng = np.random.default_rng(1)
    for q in (c.q0, 0.02, 0.1, 0.29, 0.31, 0.7, 1.0):
        for l_rel in (0.5, 0.9, 1.0, 1.2, 1.5):
            vmax = mus.max_shortening_velocity(q, l_rel, c)
            v = np.concatenate([-vmax * rng.uniform(0, 1, 40), rng.uniform(0, 1, 20), 10 ** rng.uniform(0, 3, 20)])
            f = mus.ce_force(v, q, l_rel, c)
            back = mus.ce_velocity(f, q, l_rel, c)
            assert np.allclose(back, v, rtol=1e-8, atol=1e-9 * max(vmax, 1.0)), (q, l_rel)


def test_bad_input_names_parameter():
    c = params.VARIANTS["casius2013"]
    with pytest.raises(ValueError, match="l_rel"):
        mus.ce_velocity(0.5, 1.0, -1.0, c)
    with pytest.raises(ValueError, match="q"):
        mus.ce_force(0.0, 1.5, 1.0, c)
    with pytest.raises(ValueError, match="f "):
        mus.ce_velocity(-0.1, 1.0, 1.0, c)
    with pytest.raises(ValueError, match="gamma"):
        mus.active_state(np.nan, 1.0, c)
    with pytest.raises(ValueError, match="f_max"):
        mus.parameter_vector(-1.0, 0.1, 0.2, c)
