"""`leglab reproduce --quick`: the report, its figures and scorecard; bad input; an interrupted run."""
import json
import os

import pytest

from leglab import cli
from leglab.jumpers import longjump
from leglab.studies import reproduce

pytestmark = pytest.mark.slow  # one report of every figure (~30 s) serves all its tests


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "report"
    assert cli.main(["reproduce", "--quick", "--out", str(out), "--json"]) == 0
    return out


def test_quick_report_has_every_figure_and_a_consistent_scorecard(report):
    card = json.loads((report / "scorecard.json").read_text())
    assert set(card["sections"]) == set(reproduce.SECTIONS)
    n = sum(len(s["claims"]) for s in card["sections"].values())
    assert sum(card["counts"].values()) == n > 40
    for sec in card["sections"].values():
        for f in sec["figures"]:
            assert (report / f).stat().st_size > 5000, f
        for c in sec["claims"]:
            assert c["verdict"] in reproduce.VERDICTS
            if c["verdict"] in ("not reproduced", "close") and sec["title"].startswith("Chapter V"):
                assert c["reason"], c["claim"]   # every long-jump miss carries its documented reason
    md = (report / "index.md").read_text()
    assert f"{card['counts']['reproduced']} reproduced" in md and "![" in md
    assert "<table>" in (report / "index.html").read_text()
    assert (report / "scorecard.md").read_text().startswith("# Scorecard")
    claims = {c["claim"]: c for s in card["sections"].values() for c in s["claims"]}
    assert claims["Tab. 2: φ0,Crit for ν = 2"]["verdict"] == "reproduced"
    jd = claims["jump distance"]  # the default model's stored global optimum, scored against the thesis's 5.72 m
    assert jd["value"] == pytest.approx(json.loads(longjump.optimum_file().read_text())["distance_m"], abs=1e-9)
    assert jd["verdict"] == reproduce.verdict(jd["value"], jd["lo"], jd["hi"])
    for name in ("passive peak", "active peak"):  # the default jump's peaks (kN), each scored by its band
        c = claims[name]
        assert c["value"] is not None and c["verdict"] == reproduce.verdict(c["value"], c["lo"], c["hi"])
    assert claims["passive peak"]["verdict"] != "reproduced"  # 9.5 kN at the q -> 1 bound (docs/discussion.md)


def test_verdict_rule():
    assert reproduce.verdict(5.0, 4.0, 6.0) == "reproduced"
    assert reproduce.verdict(6.9, 4.0, 6.0) == "close"
    assert reproduce.verdict(7.1, 4.0, 6.0) == "not reproduced"
    assert reproduce.verdict(None, 4.0, 6.0) == "not comparable"


def test_bad_sections_and_folders_fail_before_any_work(tmp_path, capsys):
    assert cli.main(["reproduce", "--only", "ch9", "--out", str(tmp_path / "r")]) == 2
    assert "--only 'ch9' is unknown" in capsys.readouterr().err
    (tmp_path / "file").write_text("x")
    assert cli.main(["reproduce", "--out", str(tmp_path / "file")]) == 2
    assert "is not a folder" in capsys.readouterr().err
    assert cli.main(["reproduce", "--out", str(tmp_path / "missing" / "r")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert sorted(os.listdir(tmp_path)) == ["file"]


def test_an_interrupted_report_leaves_the_previous_one(tmp_path, monkeypatch):
    out = tmp_path / "report"
    out.mkdir()
    (out / "index.md").write_text("previous report\n")

    def boom(*a):
        raise KeyboardInterrupt
    monkeypatch.setitem(reproduce.RUNNERS, "ch2", boom)
    with pytest.raises(KeyboardInterrupt):
        reproduce.run(out, ["vsb", "ch2"], quick=True, progress=False)
    assert (out / "index.md").read_text() == "previous report\n"
    assert sorted(os.listdir(tmp_path)) == ["report"]   # the half-built report is gone
