"""OpenSim round trip (issue 24): leglab's skeletons load in OpenSim, play leglab's motion, put the COM where leglab
does, and OpenSim's inverse dynamics of leglab's motion and GRF gives back the joint moments leglab applied -- a check
of the MuJoCo model's dynamics by a second, independent engine (Simbody).

opensim is in the ``dev`` extra that CI installs (``.ci/run`` fails if it does not import).
"""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from leglab.jumpers import longjump, squatjump
from leglab.outputs import opensim as lo
from leglab.physics import params

osim = pytest.importorskip("opensim")
ROOT = Path(__file__).resolve().parent.parent

#: the jumps checked: the default long jumper (heel fixation), leglab 0.2's heel pad (a ground torque about the
#: ball), a long jump with flight, and the VSB squat jump
JUMPS = {
    "longjump": lambda: longjump.simulate(),
    "longjump_pad": lambda: longjump.simulate(dict(params.LEGLAB_0_2_OPTIMUM_ONSETS), heel={"mode": "pad"},
                                              touchdown=params.TOUCHDOWN_LEGLAB_0_2),
    "longjump_flight": lambda: longjump.simulate(flight=0.05),
    "squatjump": lambda: squatjump.simulate(**squatjump.reference_inputs("casius2013"), stop_at_takeoff=True),
}


@pytest.fixture(scope="module", params=sorted(JUMPS))
def played(request, tmp_path_factory):
    """(result, model with the GRF as external loads, states trajectory, coordinate order) of one jump."""
    result = JUMPS[request.param]()
    out = lo.write_jump(result, tmp_path_factory.mktemp(request.param))
    model = osim.Model(out["model"])
    loads = osim.ExternalLoads(out["external_loads"], True)
    grf = osim.Storage(out["grf"])
    for i in range(loads.getSize()):
        force = loads.get(i).clone()
        force.setDataSource(grf)
        model.addForce(force)
    model.initSystem()
    traj = osim.StatesTrajectory.createFromStatesTable(model, osim.TimeSeriesTable(out["states"]))
    cs = model.getCoordinateSet()
    names = [cs.get(i).getName() for i in range(cs.getSize())]
    return result, model, traj, names, out


def test_the_shipped_models_are_what_the_script_builds():
    res = subprocess.run([sys.executable, str(ROOT / "scripts" / "build_osim_models.py"), "--check"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]


@pytest.mark.parametrize("name", sorted(lo.SKELETONS))
def test_the_skeleton_has_leglabs_segments_names_and_ranges(name):
    import mujoco
    model = osim.Model(str(lo.model_path(name)))
    model.initSystem()
    sk = lo.SKELETONS[name]
    bodies = model.getBodySet()
    for k, body in enumerate(sk["bodies"]):
        b = bodies.get(body)
        assert b.getMass() == sk["segments"].mass[k]
        assert b.getMassCenter().get(0) == sk["segments"].com[k]
        assert b.getInertia().getMoments().get(2) == sk["segments"].inertia[k]
    cs = model.getCoordinateSet()
    assert sorted(cs.get(i).getName() for i in range(cs.getSize())) == sorted(lo.coordinates(name))
    mj = (longjump if name == "longjump" else squatjump).build_model()
    assert model.getTotalMass(model.initSystem()) == pytest.approx(mujoco.mj_getTotalmass(mj), rel=1e-12)
    for coord, (lo_, hi) in lo.joint_ranges(name).items():
        c = cs.get(coord)
        assert (c.getRangeMin(), c.getRangeMax()) == (lo_, hi)


def test_the_states_play_and_the_com_is_leglabs(played):
    """Every sample becomes an OpenSim state (radians, state-variable paths); OpenSim's COM is leglab's to 1e-12 m
    (the issue asked for 1e-6 m; measured 7e-16 to 9e-16 m)."""
    result, model, traj, names, _ = played
    assert traj.getSize() == len(result.t)
    err = 0.0
    for k in range(traj.getSize()):
        state = traj.get(k)
        model.realizePosition(state)
        c = model.calcMassCenterPosition(state)
        err = max(err, abs(c.get(0) - result.com[k, 0]), abs(c.get(1) - result.com[k, 1]))
    assert err <= 1e-12


def _inverse_dynamics(result, model, traj, names, scale=1.0):
    order = [result.coordinates.index(n) for n in names]
    solver = osim.InverseDynamicsSolver(model)
    tau = np.empty((traj.getSize(), len(names)))
    for k in range(traj.getSize()):
        udot = osim.Vector(len(names), 0.0)
        for i, j in enumerate(order):
            udot.set(i, scale * float(result.coordinate_accelerations[k, j]))
        out = solver.solve(traj.get(k), udot)
        tau[k] = [out.get(i) for i in range(out.size())]
    return tau, lo.joint_moments(result)[:, order]


def test_the_dynamics_check_fails_on_a_wrong_input(played):
    """The check can fail: accelerations 0.1 % off move some joint's moment far beyond the bound."""
    result, model, traj, names, _ = played
    tau, ref = _inverse_dynamics(result, model, traj, names, scale=1.001)
    worst = max(float(np.max(np.abs(tau[:, i] - ref[:, i]))) / max(float(np.max(np.abs(ref[:, i]))), 1.0)
                for i in range(len(names)))
    assert worst > 1e-5


def test_inverse_dynamics_gives_back_leglabs_joint_moments(played):
    """OpenSim's inverse dynamics (Simbody: M(q), bias, gravity, the GRF file as ExternalLoads) at leglab's q, u and
    u' returns the moments leglab applied (muscles with their quadratic terms, joint limits, the heel fixation) within
    1e-8 of their peak on every joint (the issue asked for 1 %; measured 1e-14 to 6e-12), and on the root
    translations a residual below 1e-8 of the peak GRF (measured below 1.1e-9 N)."""
    result, model, traj, names, _ = played
    tau, ref = _inverse_dynamics(result, model, traj, names)
    peak_grf = float(np.max(np.abs(result.grf)))
    for i, name in enumerate(names):
        err = float(np.max(np.abs(tau[:, i] - ref[:, i])))
        if name in result.coordinates[:2]:
            assert err <= 1e-8 * peak_grf, (name, err)
        else:
            peak = float(np.max(np.abs(ref[:, i])))
            assert peak > 0.0 or name in ("ball", "toe"), name
            assert err <= 1e-8 * max(peak, 1.0), (name, err, peak)


def test_the_coordinates_and_loads_files_are_opensims(played):
    """The .mot is OpenSim's motion (degrees, the model's coordinate names); the GRF file has force, point and
    torque in 3-D; the ExternalLoads XML names it and applies it to the foot."""
    result, model, traj, names, out = played
    mot = osim.TimeSeriesTable(out["coordinates"])
    assert mot.getTableMetaDataAsString("inDegrees") == "yes"
    assert sorted(mot.getColumnLabels()) == sorted(names)
    k = len(result.t) // 2
    col = list(mot.getColumnLabels()).index(names[-1])
    assert mot.getRowAtIndex(k)[col] == pytest.approx(np.degrees(result.coordinate_values[k, -1]), abs=1e-9)
    grf = osim.TimeSeriesTable(out["grf"])
    assert list(grf.getColumnLabels()) == list(lo.GRF_COLUMNS)
    loads = osim.ExternalLoads(out["external_loads"], True)
    force = loads.get(0)
    assert force.get_applied_to_body() == "foot" and force.get_data_source_name() == Path(out["grf"]).name


def test_the_cli_writes_a_folder_opensim_reads(tmp_path, capsys):
    from leglab import cli
    folder = tmp_path / "osim"
    assert cli.main(["squatjump", "--t-end", "0.35", "--opensim", str(folder), "--json"]) == 0
    files = {p.name for p in folder.iterdir()}
    assert files == {"squatjump.osim", "states.sto", "coordinates.mot", "grf.mot", "grf.xml"}
    model = osim.Model(str(folder / "squatjump.osim"))
    model.initSystem()
    traj = osim.StatesTrajectory.createFromStatesTable(model, osim.TimeSeriesTable(str(folder / "states.sto")))
    assert traj.getSize() > 100
    (tmp_path / "file").write_text("x")
    assert cli.main(["squatjump", "--opensim", str(tmp_path / "file")]) == 2
    assert "is a file; give a folder" in capsys.readouterr().err


@pytest.mark.parametrize("command", [["jump", "--no-video"], ["squatjump", "--t-end", "0.35"]])
def test_the_sto_option_writes_states_opensim_loads(tmp_path, command):
    """``--sto`` is OpenSim's states (issue 29, item 8: the degree table under joint names raised in
    StatesTrajectory); every sample comes back as the jump's coordinate values and speeds."""
    from leglab import cli
    sto = tmp_path / "run.sto"
    assert cli.main([*command, "--sto", str(sto), "--json"]) == 0
    name = command[0].replace("jump", "longjump") if command[0] == "jump" else "squatjump"
    model = osim.Model(str(lo.model_path(name)))
    model.initSystem()
    traj = osim.StatesTrajectory.createFromStatesTable(model, osim.TimeSeriesTable(str(sto)))
    table = osim.TimeSeriesTable(str(sto))
    first = table.getDependentColumnAtIndex(0).to_numpy()
    assert traj.getSize() == table.getNumRows() > 100 and np.all(np.isfinite(first))
    assert table.getColumnLabels()[0].startswith("/jointset/") and "inDegrees=no" in sto.read_text()[:400]


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="no OpenSim skeleton"):
        lo.coordinates("twomass")
    r = longjump.simulate()
    with pytest.raises(ValueError, match="must end in .xml"):
        lo.write_external_loads("loads.txt", "grf.mot")
    with pytest.raises(ValueError, match=r"must end in \.sto"):
        lo.write_states(r, "states.mot")
