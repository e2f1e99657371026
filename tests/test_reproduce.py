"""`leglab reproduce --quick`: the report, its figures and scorecard; bad input; an interrupted run."""
import json
import math
import os
from pathlib import Path

import pytest

from leglab import cli
from leglab.jumpers import longjump
from leglab.studies import report as report_module
from leglab.studies import reproduce, scoring

pytestmark = pytest.mark.slow  # one report of every figure (~30 s) serves all its tests


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "report"
    assert cli.main(["reproduce", "--quick", "--out", str(out), "--json"]) == 0
    return out


@pytest.mark.xdist_group("report")   # one worker builds the module's report once
def test_quick_report_has_every_figure_and_a_consistent_scorecard(report):
    card = json.loads((report / "scorecard.json").read_text())
    assert set(card["sections"]) == set(reproduce.SECTIONS)
    claims = [c for s in card["sections"].values() for c in s["claims"]]
    thesis = [c for c in claims if c["kind"] == "thesis"]
    assert sum(card["counts"].values()) == len(thesis) > 120   # only thesis statements are counted
    assert all(c["kind"] == "foundation" for c in card["sections"]["vsb"]["claims"])
    from leglab.studies.unscored import NOT_SCORED
    assert [tuple(r.values()) for r in card["not_scored"]] == list(NOT_SCORED) and all(r[3] for r in NOT_SCORED)
    for key, sec in card["sections"].items():
        assert sum(sec["counts"].values()) == sum(c["kind"] == "thesis" for c in sec["claims"])
        names = [c["claim"] for c in sec["claims"]]
        assert len(set(names)) == len(names), f"{key}: two claims share a name (quick/full are compared by name)"
        figures = {f for f, _ in sec["figures"]}
        for f in figures:
            assert (report / f).stat().st_size > 5000, f
        for c in sec["claims"]:
            if c.get("parts"):   # a composite statement: the combined verdict of its parts, each checked as a claim
                assert c["verdict"] == scoring.combined(p["verdict"] for p in c["parts"]), c["claim"]
            for p in c.get("parts") or [c]:
                if p["edge"] or p["construction"]:   # a grid edge or a truth by construction: no verdict, a reason
                    assert p["verdict"] == "not comparable" and p["reason"], p["claim"]
                    continue
                assert p["verdict"] == scoring.verdict(p["value"], -math.inf if p["lo"] is None else p["lo"],
                                                       math.inf if p["hi"] is None else p["hi"]) or p["value"] is None
            assert c["source"] and (not c["figure"] or c["figure"] in figures), c["claim"]
            if c["kind"] == "thesis" and c["verdict"] in ("not reproduced", "close"):
                assert c["reason"], f"{key}: {c['claim']} misses without a reason"
    md = (report / "index.md").read_text()
    assert "**quick (coarse grids)**" in md and "![" in md and "](#ch3)" in md
    page = (report / "index.html").read_text()
    assert "<pre>" not in page and "<table>" in page and "href='#ch5'" in page and "id='not-scored'" in page
    assert "quick (coarse grids)" in page and card["version"] in page and card["revision"] in page
    assert (report / "scorecard.md").read_text().startswith("# Scorecard")
    by_name = {c["claim"]: c for c in claims}
    assert by_name["Tab. 2: φ0,Crit for ν = 2.0"]["verdict"] == "reproduced"
    # the distance is a target of the touch-down identification: a fitted value, the thesis's stimulation's (fitted to
    # the 5.72 m to 1e-6 rad/s rounding), with leglab's stored optimum beside it in the reason
    jd = by_name["jump distance"]
    ident = json.loads((Path(__file__).resolve().parents[1] / "docs" / "identification.json").read_text())
    assert jd["kind"] == "fitted" and "residual" in jd["reason"]
    assert jd["value"] == pytest.approx(ident["touchdown"]["outcomes"]["distance_m"], abs=1e-7)
    assert f"{json.loads(longjump.optimum_file().read_text())['distance_m']:.4g}" in jd["reason"]
    assert by_name["Fig. 2 case: jump distance"]["kind"] == "fitted"   # calibrated: shown, never counted
    assert by_name["Fig. 2 case: jump distance"]["reason"]                 # its caveat is kept


FULL_SCORECARD = Path(__file__).resolve().parents[1] / "docs" / "scorecard.json"


@pytest.mark.xdist_group("report")   # one worker builds the module's report once
def test_every_counted_claim_quotes_its_own_thesis_words(report):
    """Each counted statement stores the thesis's words it scores, with every stated number in them; no two claims
    score one statement (with the thesis beside the checkout: the words are the thesis's and do not overlap); every
    stored quote belongs to a claim of the report."""
    from leglab.studies import quotes
    card = json.loads((report / "scorecard.json").read_text())
    claims = [c for s in card["sections"].values() for c in s["claims"]]
    assert not quotes.problems(claims, quotes.thesis_text())
    texts = [quotes.normalise(c["quote"]) for c in claims if c["kind"] == "thesis"]
    assert len(set(texts)) == len(texts)
    for key, table in quotes.QUOTES.items():
        names = {c["claim"] for c in card["sections"][key]["claims"]}
        assert set(table) <= names, f"{key}: quotes of claims that no longer exist: {sorted(set(table) - names)[:3]}"


@pytest.mark.xdist_group("report")   # one worker builds the module's report once
def test_quick_agrees_with_the_full_report_or_marks_the_claim(report):
    """docs/scorecard.json is the full run (docs/results.md is its Markdown): the quick report has the same claims,
    and every verdict that differs belongs to a claim marked as grid-dependent."""
    quick = json.loads((report / "scorecard.json").read_text())
    full = json.loads(FULL_SCORECARD.read_text())
    assert not full["quick"] and quick["quick"]
    for key in reproduce.SECTIONS:
        q = {c["claim"]: c for c in quick["sections"][key]["claims"]}
        f = {c["claim"]: c for c in full["sections"][key]["claims"]}
        assert q.keys() == f.keys(), f"{key}: regenerate docs/results.md and docs/scorecard.json from a full run"
        for name, c in f.items():
            if c["verdict"] != q[name]["verdict"]:
                assert q[name]["grid"], f"{key}: '{name}' is {q[name]['verdict']} (quick) / {c['verdict']} (full)"
    marked = [c for s in quick["sections"].values() for c in s["claims"] if c["grid"]]
    assert len(marked) > 20 and report_module.GRID_MARK in (report / "scorecard.md").read_text()
    assert (Path(__file__).resolve().parents[1] / "docs" / "results.md").read_text() == \
        report_module.scorecard_markdown(full), "docs/results.md is not docs/scorecard.json's Markdown"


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
    (out / reproduce.MARKER).write_text(json.dumps({"files": ["index.md"]}))   # a leglab report: replaceable

    def boom(*a):
        raise KeyboardInterrupt
    monkeypatch.setitem(reproduce.RUNNERS, "ch2", boom)
    with pytest.raises(KeyboardInterrupt):
        reproduce.run(out, ["vsb", "ch2"], quick=True, progress=False)
    assert (out / "index.md").read_text() == "previous report\n"
    assert sorted(os.listdir(tmp_path)) == ["report"]   # the half-built report is gone


def test_a_folder_leglab_did_not_write_is_refused_before_any_work(tmp_path, monkeypatch, capsys):
    """Issue 22: `reproduce --out mydata` deleted the user's file.  Now it refuses (exit 2) unless --force."""
    def never(*a):
        raise AssertionError("a section ran")
    for key in reproduce.SECTIONS:
        monkeypatch.setitem(reproduce.RUNNERS, key, never)
    mine = tmp_path / "mydata"
    mine.mkdir()
    (mine / "notes.txt").write_text("my own\n")
    assert cli.main(["reproduce", "--quick", "--out", str(mine)]) == 2
    err = capsys.readouterr().err
    assert "is not a leglab report" in err and "notes.txt" in err and "--force" in err
    assert (mine / "notes.txt").read_text() == "my own\n"
    # a leglab report with a file the user added is refused too
    (mine / reproduce.MARKER).write_text(json.dumps({"files": ["index.md"]}))
    (mine / "index.md").write_text("report\n")
    assert cli.main(["reproduce", "--quick", "--out", str(mine)]) == 2
    assert "holds files leglab did not write" in capsys.readouterr().err
    monkeypatch.chdir(tmp_path)
    for odd in (".", "..", str(tmp_path), "/", "~"):
        assert cli.main(["reproduce", "--quick", "--out", odd]) == 2, odd
        assert "--out" in capsys.readouterr().err
    assert (mine / "notes.txt").exists()


def test_force_replaces_a_foreign_folder_and_the_report_lists_its_files(tmp_path):
    mine = tmp_path / "mydata"
    mine.mkdir()
    (mine / "notes.txt").write_text("my own\n")
    with pytest.raises(ValueError, match="not a leglab report"):
        reproduce.check_folder(mine)
    assert reproduce.check_folder(mine, force=True) == mine
    reproduce.run(mine, ["vsb"], quick=True, progress=False, force=True)
    assert not (mine / "notes.txt").exists()
    manifest = json.loads((mine / reproduce.MARKER).read_text())
    assert set(manifest["files"]) == {str(f.relative_to(mine)) for f in mine.rglob("*") if f.is_file()} - {
        reproduce.MARKER}
    assert reproduce.check_folder(mine) == mine   # its own report is replaced without --force


def test_a_report_through_a_symbolic_link_lands_in_its_target_with_the_umask_s_mode(tmp_path):
    """Issue 35, class 1: the report replaced the link by a folder (the linked target kept the old report), a
    dangling link lost the finished report, and the folder was created 0700."""
    target = tmp_path / "reports" / "r"
    target.parent.mkdir()
    link = tmp_path / "latest"
    link.symlink_to(target, target_is_directory=True)
    old = os.umask(0o022)
    try:
        reproduce.run(link, ["vsb"], quick=True, progress=False)
    finally:
        os.umask(old)
    assert link.is_symlink() and (target / "scorecard.json").is_file()
    assert (target.stat().st_mode & 0o777) == 0o755
    dangling = tmp_path / "dangling"
    dangling.symlink_to(tmp_path / "missing" / "r", target_is_directory=True)
    with pytest.raises(ValueError, match="dangling link"):
        reproduce.run(dangling, ["vsb"], quick=True, progress=False)


def test_a_report_in_a_working_directory_deeper_than_path_max(deep_cwd):
    """Issue 35, class 4: a working directory deeper than PATH_MAX failed after the run (a temporary name built as an
    absolute path); the report's folder, its staging and its replacement all work relative to it."""
    out = reproduce.check_folder("rep")
    reproduce.run(out, ["vsb"], quick=True, progress=False)
    reproduce.run(out, ["vsb"], quick=True, progress=False)   # replaces its own report
    assert json.loads((Path("rep") / "scorecard.json").read_text())["sections"]
    assert sorted(os.listdir(".")) == ["rep"]   # no staging folder left
