"""leglab's compliant-tendon MTC in a MuJoCo model that is not leglab's (issue 34): MyoSuite's elbow converted.

Skipped, with the reason, where MyoSuite's models are not installed (CI installs them: requirements-models.lock)."""
import importlib.metadata
import re
from dataclasses import replace
from pathlib import Path

import mujoco
import numpy as np
import pytest
from scipy.optimize import brentq

from leglab import cli, muscles
from leglab.muscles import myosuite
from leglab.muscles import validation as val
from leglab.physics import muscle as mus
from leglab.physics import params
from leglab.sim import engine
from leglab.util.validate import ArgumentError

pytestmark = pytest.mark.skipif(not myosuite.available(), reason=f"MyoSuite's models not installed: {myosuite.INSTALL}")
JOINT = "r_elbow_flex"
ANGLES = np.radians([15.0, 60.0, 105.0])


@pytest.fixture(scope="module")
def elbow():
    return mujoco.MjModel.from_xml_path(str(myosuite.path()))


@pytest.fixture(scope="module")
def converted():
    return muscles.compliant(myosuite.path())


def test_mujoco_is_the_locked_version_beside_myo_sim():
    """myo-sim declares mujoco<4: installed with its dependencies it would have replaced leglab's MuJoCo."""
    lock = (Path(__file__).resolve().parents[1] / "requirements.lock").read_text()
    pinned = re.search(r"^mujoco==(\S+)$", lock, re.M)[1]
    assert importlib.metadata.version("mujoco") == mujoco.__version__ == pinned


def test_the_rule_puts_the_fibre_optimum_where_mujoco_s_force_length_peaks(elbow, converted):
    """F_MAX = F0, l_opt = L0, L_SE,0 = LT: at zero force leglab's fibre is MuJoCo's, so MuJoCo's own force-length
    gain (mju_muscleGain) peaks at the MTC length L_SE,0 + l_opt and is F0 there."""
    assert list(converted.parameters) == ["TRIlong", "TRIlat", "TRImed", "BIClong", "BICshort", "BRA"]
    for name, (f_max, l_opt, l_se0) in converted.parameters.items():
        i = elbow.actuator(name).id
        lr = elbow.actuator_lengthrange[i]
        grid = np.linspace(lr[0] - 0.5 * l_opt, lr[1] + 0.5 * l_opt, 20001)
        gain = np.array([-mujoco.mju_muscleGain(x, 0.0, lr, elbow.actuator_acc0[i], elbow.actuator_gainprm[i, :9])
                         for x in grid])
        assert grid[np.argmax(gain)] == pytest.approx(l_se0 + l_opt, abs=2 * (grid[1] - grid[0]))
        assert gain.max() == pytest.approx(f_max, rel=1e-6)   # the grid's nearest point to the peak
        p = converted.model.actuator_user[converted.model.actuator(name).id]
        assert (p[mus.P_FMAX], p[mus.P_LOPT], p[mus.P_LSE0], p[mus.P_SE_STRAIN]) == (f_max, l_opt, l_se0, 0.04)


@pytest.mark.parametrize("excitation", ["constant", "ramp"])
def test_the_converted_elbow_settles_and_steps_alike_on_both_backends(converted, excitation):
    m = converted.model
    runs = []
    for backend in ("native", "python"):
        d = mujoco.MjData(m)
        muscles.rest(m, d)
        with engine.hill_callbacks(backend):
            for k in range(1500):   # 1 s at rest, then 2 s of excitation
                level = 0.0 if k < 500 else 0.5 if excitation == "constant" else min((k - 500) / 1000, 1.0)
                d.ctrl[:] = level
                mujoco.mj_step(m, d)
                engine.check_state(m, d)
        runs.append(np.concatenate([d.qpos, d.qvel, d.act]))
    assert np.all(np.isfinite(runs[0]))
    assert np.array_equal(runs[0], runs[1])   # one law, two callback paths: the same bits


def _static_force(p, l_mtc):
    """F_SE at full stimulation and rest (gamma = 1, v_CE = 0), solved here from the VSB laws (independent of the
    callbacks and of leglab's fibre solver): F_SE(l_MTC - l_CE) = F_MAX q(l_CE) f_L(l_CE) + F_PE(l_CE)."""
    const = replace(params.VARIANTS["casius2013"], se_strain=p[mus.P_SE_STRAIN])
    f_max, l_opt, l_se0 = p[mus.P_FMAX], p[mus.P_LOPT], p[mus.P_LSE0]

    def balance(l_ce):
        rel = l_ce / l_opt
        ce = f_max * mus.active_state(1.0, rel, const) * mus.force_length(rel, const.width)
        pe = mus.pe_force(rel, l_opt, f_max, const.width, const.pe_slack, const.pe_stress)
        return mus.se_force(l_mtc - l_ce, f_max, l_se0, const.se_strain) - ce - pe
    l_ce = brentq(balance, 1e-3 * l_opt, l_mtc - l_se0, xtol=1e-15)
    return mus.se_force(l_mtc - l_ce, f_max, l_se0, const.se_strain)


def test_isometric_moment_angle_curves_beside_mujoco_s_muscle(elbow, converted):
    """Each muscle alone at full excitation, the elbow held: leglab's moment is the static VSB balance solved here
    (to 1e-4), and MuJoCo's rigid-tendon muscle gives the same sign and a peak within 15 % (the force-length shapes
    and the tendon's stretch differ: docs/myosuite_elbow.md)."""
    moments = val.isometric_moments(converted, elbow, JOINT, ANGLES, settle=1.0)
    m = converted.model
    for name, (ours, theirs) in moments.items():
        i = m.actuator(name).id
        for a, tau in zip(ANGLES, ours):
            d = mujoco.MjData(m)
            d.qpos[m.joint(JOINT).qposadr[0]] = a
            mujoco.mj_fwdPosition(m, d)
            expect = -_static_force(m.actuator_user[i], d.actuator_length[i]) * val.moment_arms(m, JOINT, a)[i]
            assert tau == pytest.approx(expect, rel=1e-4), (name, a)
        assert np.all(np.sign(ours) == np.sign(theirs)), name
        assert np.max(np.abs(ours)) == pytest.approx(np.max(np.abs(theirs)), rel=0.15), name


def test_the_se_delays_the_force_of_a_stretch_that_the_rigid_tendon_passes_at_once(elbow, converted):
    """BRA fully excited at 80 deg, then the elbow extends at 2 rad/s: MuJoCo's force jumps with the stretch (its
    force-velocity law sees the MTC's velocity), leglab's rises as the SE takes up the stretch."""
    i = converted.model.actuator("BRA").id
    ctrl = np.zeros(converted.model.nu)
    ctrl[i] = 1.0
    ours = val.prescribed(converted.model, JOINT, np.radians(80.0), ctrl, 0.7, rate=-2.0, hold=0.6)
    theirs = val.prescribed(elbow, JOINT, np.radians(80.0), ctrl, 0.7, rate=-2.0, hold=0.6)
    k = int(np.searchsorted(ours.t, 0.6 - 1e-12))
    assert abs(ours.force[k, i] - ours.force[k - 1, i]) < 0.01   # N: the stretch has not reached the CE yet
    assert -theirs.force[k, i] > -theirs.force[k - 1, i] + 20.0
    dt = elbow.opt.timestep
    assert val.force_delay(theirs, i, 0.6) == 0.0
    assert val.force_delay(ours, i, 0.6) >= 2 * dt


@pytest.mark.parametrize("rate", [0.0, -2.0, 3.0])
def test_work_on_the_mtc_is_fibre_work_plus_se_energy(converted, rate):
    i = converted.model.actuator("BRA").id
    ctrl = np.zeros(converted.model.nu)
    ctrl[i] = 1.0
    tr = val.prescribed(converted.model, JOINT, np.radians(80.0), ctrl, 0.7, rate=rate, hold=0.6)
    e = val.energy_balance(converted, tr, "BRA")
    scale = max(abs(e["work_on_mtc_J"]), abs(e["fibre_work_J"]), abs(e["se_energy_change_J"]))
    assert scale > 0.1 and abs(e["residual_J"]) < 0.01 * scale, e


def test_mujoco_s_own_muscles_step_untouched_while_leglab_s_callbacks_are_installed(elbow):
    import contextlib

    def run(inside):
        d = mujoco.MjData(elbow)
        with engine.hill_callbacks() if inside else contextlib.nullcontext():
            for _ in range(300):
                d.ctrl[:] = 0.7
                mujoco.mj_step(elbow, d)
        return np.concatenate([d.qpos, d.qvel, d.act])
    assert np.array_equal(run(True), run(False))


@pytest.mark.parametrize("kwargs,match", [
    ({"muscles": ["XX"]}, "muscles: 'XX' is not a MuJoCo muscle actuator"),
    ({"se_strain": 0.0}, "se_strain = 0.0"),
    ({"se_strain": float("nan")}, "se_strain"),
    ({"variant": "x"}, "variant"),
    ({"overrides": {"BRA": {"lopt": 0.1}}}, r"overrides\['BRA'\]: \['lopt'\] unknown"),
    ({"overrides": {"BRA": {"l_opt": -0.1}}}, "muscle 'BRA': l_opt = -0.1"),
    ({"muscles": ["BRA"], "overrides": {"TRIlong": {"l_opt": 0.1}}}, "overrides: 'TRIlong' is not a converted"),
])
def test_bad_conversions_name_the_option(kwargs, match):
    with pytest.raises(ArgumentError, match=match):
        muscles.compliant(myosuite.path(), **kwargs)


def test_overrides_and_a_partial_conversion(elbow):
    c = muscles.compliant(myosuite.path(), muscles=["BRA"], overrides={"BRA": {"l_se0": 0.06}})
    assert list(c.parameters) == ["BRA"] and c.parameters["BRA"][2] == 0.06
    m = c.model
    assert m.actuator_dyntype[m.actuator("BRA").id] == mujoco.mjtDyn.mjDYN_USER
    assert m.actuator_gaintype[m.actuator("BIClong").id] == mujoco.mjtGain.mjGAIN_MUSCLE   # left MuJoCo's
    d = mujoco.MjData(m)
    muscles.rest(m, d)
    with engine.hill_callbacks():
        for _ in range(200):
            d.ctrl[:] = 1.0
            mujoco.mj_step(m, d)
    assert np.all(np.isfinite(d.act)) and d.actuator_force[m.actuator("BRA").id] < 0.0


def test_convert_writes_an_mjcf_that_loads_from_anywhere(tmp_path, converted, capsys, monkeypatch):
    out = tmp_path / "sub" / "elbow.xml"
    out.parent.mkdir()
    assert cli.main(["convert", str(myosuite.path()), "--out", str(out), "--json"]) == 0
    assert '"BRA"' in capsys.readouterr().out
    monkeypatch.chdir(tmp_path)
    m = muscles.load(out)
    # MuJoCo's XML writer keeps 6 significant digits; the layout is derived from the compiled model
    np.testing.assert_allclose(m.actuator_user, converted.model.actuator_user, rtol=1e-5)
    assert np.array_equal(m.numeric_data, converted.model.numeric_data)
    assert cli.main(["convert", str(myosuite.path()), "--out", str(tmp_path / "e.txt")]) == 2


@pytest.fixture(scope="module")
def legs():
    return myosuite.legs_spec()


#: MyoSuite's own lengthrange and range give these two a negative rigid tendon length (LT = -0.26 m), which no SE
#: slack length can be: they stay MuJoCo's muscles (docs/provenance.md)
LEGS_LEFT_OUT = ("glmax3_r", "glmax3_l")


def test_the_legs_glmax3_has_no_tendon_by_mujoco_s_definition(legs):
    with pytest.raises(ArgumentError, match=r"muscle 'glmax3_r': l_se0 = -0\.25"):
        muscles.compliant(legs)


@pytest.mark.slow
@pytest.mark.parametrize("excitation", ["constant", "ramp"])
def test_the_converted_legs_settle_and_step(legs, excitation):
    """78 of the 80 muscles converted, at 0.5 ms (MyoSuite's 2 ms is too long for the stiff short SEs: next test)."""
    names = [n for n in muscles.muscle_actuators(legs) if n not in LEGS_LEFT_OUT]
    c = muscles.compliant(legs, muscles=names, timestep=5e-4)
    m = c.model
    assert len(c.parameters) == 78 and m.nu == 80
    d = mujoco.MjData(m)
    muscles.rest(m, d)
    with engine.hill_callbacks():
        for k in range(2000):   # 0.25 s at rest, then 0.75 s of excitation
            level = 0.0 if k < 500 else 0.3 if excitation == "constant" else min((k - 500) / 1500, 1.0)
            d.ctrl[:] = level
            mujoco.mj_step(m, d)
            engine.check_state(m, d)
    assert np.all(np.isfinite(np.concatenate([d.qpos, d.qvel, d.act])))
    assert np.all(d.actuator_force[[m.actuator(n).id for n in names]] <= 0.0)   # muscles pull


@pytest.mark.slow
def test_the_legs_at_mujoco_s_step_stop_with_the_fibre_that_diverged(legs):
    from leglab.util.errors import SimulationDiverged
    names = [n for n in muscles.muscle_actuators(legs) if n not in LEGS_LEFT_OUT]
    m = muscles.compliant(legs, muscles=names).model
    assert m.opt.timestep == 0.002
    d = mujoco.MjData(m)
    muscles.rest(m, d)
    with pytest.raises(SimulationDiverged, match=r"CE length of glmin\d_[lr] = "), engine.hill_callbacks():
        for k in range(1000):
            d.ctrl[:] = 0.0 if k < 250 else 0.3
            mujoco.mj_step(m, d)
            engine.check_state(m, d)


@pytest.fixture(scope="module")
def rigid():
    return muscles.compliant(myosuite.path(), tendon="rigid")


def test_the_rigid_tendon_reproduces_the_ce_only_force_length_curve(rigid):
    """tendon="rigid": l_CE = l_MTC - L_SE,0, so the isometric force at full excitation is the CE and PE laws alone,
    F_MAX q(1, l_rel) f_L(l_rel) + F_PE(l_rel), evaluated here from the VSB functions (to 1e-4: gamma after 1 s)."""
    m = rigid.model
    const = params.VARIANTS["casius2013"]
    moments = val.isometric_moments(rigid, m, JOINT, ANGLES, settle=1.0)
    for name, (ours, _) in moments.items():
        i = m.actuator(name).id
        f_max, l_opt, l_se0 = rigid.parameters[name]
        for a, tau in zip(ANGLES, ours):
            d = mujoco.MjData(m)
            d.qpos[m.joint(JOINT).qposadr[0]] = a
            mujoco.mj_fwdPosition(m, d)
            rel = (d.actuator_length[i] - l_se0) / l_opt
            force = (f_max * mus.active_state(1.0, rel, const) * mus.force_length(rel, const.width)
                     + mus.pe_force(rel, l_opt, f_max, const.width, const.pe_slack, const.pe_stress))
            assert tau == pytest.approx(-force * val.moment_arms(m, JOINT, a)[i], rel=1e-4), (name, a)


def test_the_rigid_tendon_passes_a_stretch_at_once(rigid, converted):
    i = rigid.model.actuator("BRA").id
    ctrl = np.zeros(rigid.model.nu)
    ctrl[i] = 1.0
    tr = val.prescribed(rigid.model, JOINT, np.radians(80.0), ctrl, 0.7, rate=-2.0, hold=0.6)
    assert val.force_delay(tr, i, 0.6) == 0.0
    assert rigid.se_strain == 0.0 and rigid.parameters == converted.parameters
    with pytest.raises(ArgumentError, match="tendon"):
        muscles.compliant(myosuite.path(), tendon="stiff")


def test_a_dm_control_physics_steps_the_converted_model_as_the_bare_loop(converted):
    from leglab.tasks.converted import CompliantPhysics
    physics = CompliantPhysics.from_converted(converted)
    physics.rest()
    m = converted.model
    d = mujoco.MjData(m)
    muscles.rest(m, d)
    for k in range(40):
        ctrl = np.full(m.nu, 0.3 + 0.01 * k)
        physics.set_control(ctrl)
        physics.step(5)
        d.ctrl[:] = ctrl
        with engine.hill_callbacks():
            mujoco.mj_step(m, d, 5)
    assert np.array_equal(physics.data.qpos, d.qpos) and np.array_equal(physics.data.act, d.act)
    assert not engine.installed()


def test_convert_takes_overrides_from_a_file_and_names_a_bad_one(tmp_path, capsys):
    good = tmp_path / "o.json"
    good.write_text('{"BRA": {"l_se0": 0.06, "f_max": 1000}}')
    out = tmp_path / "e.xml"
    assert cli.main(["convert", str(myosuite.path()), "--out", str(out), "--overrides", str(good), "--json"]) == 0
    m = muscles.load(out)
    p = m.actuator_user[m.actuator("BRA").id]
    assert p[mus.P_LSE0] == pytest.approx(0.06, rel=1e-6) and p[mus.P_FMAX] == pytest.approx(1000.0, rel=1e-6)
    for text, message in (('{"BRA": {"l_se0": "x"}}', "BRA.l_se0 = 'x' is not a number"), ("[1]", "must hold"),
                          ("{", "is not JSON"), ('{"XX": {"l_se0": 0.1}}', "overrides: 'XX' is not a converted")):
        good.write_text(text)
        assert cli.main(["convert", str(myosuite.path()), "--out", str(out), "--overrides", str(good)]) == 2
        assert message in capsys.readouterr().err
