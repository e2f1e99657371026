"""OpenSim Storage / motion and CSV export: written, read back (OpenSim's reader when installed, else leglab's
parser of the format), columns and values checked against the result."""
import json
import os
from pathlib import Path

import numpy as np
import pytest

from leglab import cli
from leglab.jumpers import longjump, squatjump
from leglab.outputs import export


@pytest.fixture(scope="module")
def jump():
    return longjump.simulate()


def _check_states(result, header, labels, data, degrees=True):
    assert header["version"] == "1" and header["inDegrees"] == ("yes" if degrees else "no")
    assert int(header["nRows"]) == len(result.t) and int(header["nColumns"]) == len(labels)
    assert labels[0] == "time" and np.array_equal(data[:, 0], result.t)
    for j, name in enumerate(result.joint_names):
        col = data[:, labels.index(name)]
        assert np.allclose(col, np.degrees(result.joint_angles[:, j]) if degrees else result.joint_angles[:, j],
                           rtol=1e-15, atol=1e-12)
    for m in result.muscles:
        assert np.array_equal(data[:, labels.index(f"{m}/tendon_force")], result.fse[m])
        assert np.array_equal(data[:, labels.index(f"{m}/fiber_length")], result.lce[m])
        assert np.array_equal(data[:, labels.index(f"{m}/activation")], result.q[m])
        assert np.array_equal(data[:, labels.index(f"{m}/excitation")], result.stim[m])
    assert np.array_equal(data[:, labels.index("ground_force_vy")], result.grf[:, 1])
    assert np.array_equal(data[:, labels.index("com_y")], result.com[:, 1])


@pytest.mark.slow
def test_long_jump_storage_motion_and_csv_read_back(jump, tmp_path):
    sto = export.write_storage(jump, tmp_path / "jump.sto")
    header, labels, data = export.read_storage(sto)
    _check_states(jump, header, labels, data)
    assert labels[1:7] == ["ball", "ankle", "knee", "hip", "ball_tx", "ball_ty"]
    assert np.array_equal(data[:, labels.index("ball_tx")], jump.ball[:, 0])
    # the knee column is the joint angle, 180 deg minus the thesis's inner knee angle at touch-down
    assert data[0, labels.index("knee")] == pytest.approx(180.0 - jump.inputs["touchdown"]["knee_deg"], abs=1e-9)
    mot = export.write_storage(jump, tmp_path / "jump.mot", "motion")
    h2, l2, d2 = export.read_storage(mot)
    # the motion is the OpenSim model's coordinates (issue 24): root position, foot angle, joints, angles in deg
    assert l2 == ["time", "ball_x", "ball_z", "ball", "ankle", "knee", "hip"] and h2["inDegrees"] == "yes"
    for name in ("ball", "ankle", "knee", "hip"):
        assert np.array_equal(d2[:, l2.index(name)], data[:, labels.index(name)])
    assert np.array_equal(d2[:, 1], data[:, labels.index("ball_tx")])
    assert np.array_equal(d2[:, 2], data[:, labels.index("ball_ty")])
    csv = export.write_csv(jump, tmp_path / "jump.csv")
    lines = csv.read_text().splitlines()
    assert lines[0].split(",") == labels
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert table.shape == data.shape
    assert np.allclose(table[:, 2], jump.joint_angles[:, 1], rtol=0, atol=0)  # CSV keeps rad
    assert sorted(os.listdir(tmp_path)) == ["jump.csv", "jump.mot", "jump.sto"]  # no temporaries left


def test_squat_jump_storage(tmp_path):
    r = squatjump.simulate(**squatjump.reference_inputs("casius2013"), t_end=0.3)
    header, labels, data = export.read_storage(export.write_storage(r, tmp_path / "squat.sto"))
    _check_states(r, header, labels, data)
    assert "ball_tx" not in labels


def test_opensim_reads_the_file(jump, tmp_path):
    osim = pytest.importorskip("opensim")
    path = export.write_storage(jump, tmp_path / "jump.sto")
    table = osim.TimeSeriesTable(str(path))
    assert table.getNumRows() == len(jump.t)
    assert list(table.getColumnLabels())[:4] == ["ball", "ankle", "knee", "hip"]


def test_reader_rejects_a_table_that_contradicts_its_header(jump, tmp_path):
    path = export.write_storage(jump, tmp_path / "jump.sto", "motion")
    text = path.read_text().replace(f"nRows={len(jump.t)}", f"nRows={len(jump.t) + 1}")
    path.write_text(text)
    with pytest.raises(ValueError, match=r"header nRows=\d+ but the table has \d+"):
        export.read_storage(path)
    (tmp_path / "bad.sto").write_text("no header\n1 2\n")
    with pytest.raises(ValueError, match="has no 'endheader' line"):
        export.read_storage(tmp_path / "bad.sto")


def test_bad_suffix_and_kind(jump, tmp_path):
    with pytest.raises(ValueError, match=r"must end in \.sto or \.mot"):
        export.write_storage(jump, tmp_path / "x.txt")
    with pytest.raises(ValueError, match=r"kind = 'forces' is unknown"):
        export.write_storage(jump, tmp_path / "x.sto", kind="forces")
    with pytest.raises(ValueError, match=r"kind = 'states' is unknown.*leglab.outputs.opensim.write_states"):
        export.write_storage(jump, tmp_path / "x.sto", kind="states")
    assert os.listdir(tmp_path) == []


@pytest.mark.slow
def test_cli_writes_tables(tmp_path, capsys):
    sto, mot, csv = tmp_path / "j.sto", tmp_path / "j.mot", tmp_path / "j.csv"
    assert cli.main(["jump", "--no-video", "--sto", str(sto), "--mot", str(mot), "--csv", str(csv), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["sto"] == str(sto) and out["mot"] == str(mot) and out["csv"] == str(csv)
    header, labels, data = export.read_storage(sto)
    assert int(header["nRows"]) == data.shape[0] > 100
    assert labels[1] == "/jointset/root/ball_x/value" and header["inDegrees"] == "no"  # OpenSim's states
    assert cli.main(["jump", "--no-video", "--sto", str(tmp_path / "j.txt")]) == 2
    assert "--sto" in capsys.readouterr().err


def test_the_opensim_set_is_replaced_whole_or_not_at_all(tmp_path, monkeypatch):
    """Issue 35, class 1: the set was written file by file, so an interruption or a full disk in the middle left a new
    grf.mot beside the earlier jump's states.  Every file is staged first and moved in as a set."""
    from leglab.jumpers import longjump
    from leglab.outputs import opensim
    first = longjump.simulate()
    folder = tmp_path / "osim"
    paths = opensim.write_jump(first, folder)
    (folder / "notes.txt").write_text("the user's own file")
    before = {k: Path(p).read_bytes() for k, p in paths.items()}
    second = longjump.simulate(flight=0.05)

    def full_disk(*args, **kwargs):
        raise OSError(28, "No space left on device")
    for stage in ("write_grf", "write_external_loads", "write_motion"):   # a failure at any stage of the new set
        with monkeypatch.context() as m:
            m.setattr(opensim, stage, full_disk)
            with pytest.raises(OSError, match="No space left"):
                opensim.write_jump(second, folder)
        assert {k: Path(p).read_bytes() for k, p in paths.items()} == before, stage
        assert sorted(f.name for f in folder.iterdir()) == sorted([*(Path(p).name for p in paths.values()),
                                                                   "notes.txt"])   # no staging folder left
    opensim.write_jump(second, folder)
    assert Path(paths["states"]).read_bytes() != before["states"] and (folder / "notes.txt").exists()


def test_an_output_through_a_symbolic_link_writes_the_target_and_a_dangling_link_is_refused(tmp_path):
    """Issue 35, class 1: an atomic write replaced the link itself with a file; a dangling link lost the output."""
    from leglab.util import io
    target = tmp_path / "real" / "onsets.json"
    target.parent.mkdir()
    link = tmp_path / "link.json"
    link.symlink_to(target)
    io.write_json(link, {"a": 1})
    assert link.is_symlink() and json.loads(target.read_text()) == {"a": 1}
    dangling = tmp_path / "dangling.json"
    dangling.symlink_to(tmp_path / "missing" / "x.json")
    with pytest.raises(ValueError, match="dangling link"):
        io.check_writable(dangling)
    assert dangling.is_symlink() and not (tmp_path / "missing").exists()


def test_a_relative_output_in_a_working_directory_deeper_than_path_max(deep_cwd):
    """Issue 35, class 4: the temporary name was built as an absolute path, which fails (ENAMETOOLONG) in a working
    directory deeper than PATH_MAX although the relative target is fine."""
    from leglab.util import io
    io.write_json("out.json", {"deep": True})
    with open("out.json") as fh:
        assert json.load(fh) == {"deep": True}
