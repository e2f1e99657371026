"""``leglab reproduce``: the thesis's tables and figures beside leglab's, with a scorecard.

Each section (one module of :mod:`leglab.studies.chapters` per chapter) runs the model studies of its chapter, draws
its figures and scores its claims by the one band rule of :mod:`leglab.studies.scoring`.  Claims are of four kinds:
thesis claims (counted), foundation checks (the muscle model against its published reference), self-checks (leglab
against itself) and calibrated values (fitted to the thesis; shown, never counted).  Thesis statements that are not
scored are listed with the reason (:mod:`leglab.studies.unscored`).  The report (``index.md``, ``index.html``,
``scorecard.md``, ``scorecard.json``, the PNGs) is built in a temporary folder and moved into place at the end, so an
interrupted run leaves the previous report intact.

Thesis values are transcribed from the thesis (chapter and figure/table named with each claim); leglab values are
computed here, none copied.  ``quick`` uses coarse grids (the test suite runs it); claims whose value depends on a
grid say so, and the quick report marks them.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import time
from collections.abc import Sequence
from pathlib import Path

from leglab.results import jsonable
from leglab.studies import quotes, report, scoring
from leglab.studies.chapters import ch2, ch3, ch4, ch5, vsb
from leglab.studies.chapters.section import Section
from leglab.studies.unscored import NOT_SCORED
from leglab.util.progress import bar as progress_bar

SECTIONS = ("vsb", "ch2", "ch3", "ch4", "ch5")
TITLES = {"vsb": "Van Soest & Bobbert squat jump (the muscle model's foundation)",
          "ch2": "Chapter II: spring-mass models", "ch3": "Chapter III: three-segment spring leg",
          "ch4": "Chapter IV: two-segment leg with one Hill-type knee extensor",
          "ch5": "Chapter V: the long jumper in MuJoCo"}
RUNNERS = {"vsb": vsb.run, "ch2": ch2.run, "ch3": ch3.run, "ch4": ch4.run, "ch5": ch5.run}


def check_sections(only) -> list:
    """The sections to run (all if ``only`` is empty), or ValueError naming the unknown one."""
    if not only:
        return list(SECTIONS)
    for s in only:
        if s not in SECTIONS:
            raise ValueError(f"--only {s!r} is unknown; expected some of {list(SECTIONS)}")
    return [s for s in SECTIONS if s in only]


#: written into every report folder: the files leglab wrote there (only such a folder is replaced without --force)
MARKER = ".leglab-report.json"


def _manifest(folder: Path) -> set | None:
    """The files a leglab report says it wrote, or None if ``folder`` is not a leglab report."""
    try:
        data = json.loads((folder / MARKER).read_text())
        return set(data["files"]) | {MARKER}
    except (OSError, ValueError, KeyError, TypeError):
        return None


def check_folder(out, force: bool = False) -> Path:
    """``out`` as a Path if a report can be written there, else ValueError naming the reason.

    A new name in a writable folder, or a previous leglab report holding only the files it wrote, is accepted.  A
    folder with anything else in it is replaced only with ``force``.  The current folder, one above it, a filesystem
    root and the home folder are refused always (the report replaces the whole folder).
    """
    from leglab.util.io import check_writable
    given = str(out)
    out = Path(out).expanduser()
    if out.is_symlink():   # the report goes where the link points (replacing the folder would move the link)
        target = Path(os.path.realpath(out))
        if not target.parent.is_dir():
            raise ValueError(f"--out {given!r} is a symbolic link to {str(target)!r}, whose folder does not exist "
                             "(a dangling link)")
        out = target
    if not out.name or out.name in (".", ".."):
        raise ValueError(f"--out {given!r} names no folder of its own; give a new folder name such as report/")
    resolved = out.resolve()
    cwd, home = Path.cwd().resolve(), Path.home().resolve()
    if resolved == cwd or resolved in cwd.parents or resolved == home or resolved == Path(resolved.anchor):
        raise ValueError(f"--out {given!r} is the current folder, a folder above it or the home folder, which the "
                         "report would replace; give a new folder name such as report/")
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {given!r} exists and is not a folder")
    check_writable(out.parent / ".leglab-report-check")  # the report is built beside it, then moved into place
    if out.is_dir():
        if not os.access(out, os.W_OK):
            raise ValueError(f"--out {given!r} is not writable")
        present = {str(f.relative_to(out)) for f in out.rglob("*") if f.is_file() or f.is_symlink()}
        written = _manifest(out)
        foreign = sorted(present - written) if written is not None else sorted(present)
        if foreign and not force:
            what = "is not a leglab report" if written is None else "holds files leglab did not write"
            raise ValueError(f"--out {given!r} {what} ({len(foreign)} file(s), e.g. {foreign[0]!r}); the report "
                             "replaces the whole folder: choose another folder, or pass --force to replace it")
    return out


def run(out: str | os.PathLike, only: Sequence[str] = (), quick: bool = False, progress: bool = True,
        force: bool = False) -> dict:
    """Run the sections and write the report to ``out`` (built beside it, moved into place when complete).

    Args:
        out: the report folder.
        only: sections to run (:data:`SECTIONS`); empty for all.
        quick: coarse grids (about a minute).
        progress: show a progress bar.
        force: replace ``out`` even if it holds files leglab did not write (:func:`check_folder`).

    Returns:
        The scorecard (as written to ``scorecard.json``).
    """
    sections = check_sections(only)
    out = check_folder(out, force)
    from leglab.util.io import new_folder
    tmp = new_folder(out.parent, f".{out.name}.{os.getpid()}.")   # beside it, relative as given (a deep cwd)
    try:
        results = []
        bar = progress_bar(sections, desc="reproduce", unit="section", enabled=progress)
        for key in bar:
            bar.set_postfix(section=key)
            sec = Section(key)
            t0 = time.perf_counter()
            RUNNERS[key](tmp, quick, sec)
            quotes.attach(key, sec.claims)
            sec.seconds = time.perf_counter() - t0
            results.append(sec)
        bar.close()
        card = scorecard(results, quick)
        (tmp / "scorecard.json").write_text(json.dumps(card, indent=1, ensure_ascii=False) + "\n")
        (tmp / "index.md").write_text(report.index_markdown(card))
        (tmp / "scorecard.md").write_text(report.scorecard_markdown(card))
        (tmp / "index.html").write_text(report.index_html(card))
        files = sorted(str(f.relative_to(tmp)) for f in tmp.rglob("*") if f.is_file())
        (tmp / MARKER).write_text(json.dumps({"leglab": card["version"], "date": card["date"], "files": files},
                                             indent=1) + "\n")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)   # mkdtemp makes the folder private; a report folder follows the umask
        _replace(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return card


def _replace(new: Path, out: Path) -> None:
    """Move the finished report into place; the previous one is removed only after the new one is there."""
    old = None
    if out.exists():
        old = out.with_name(f".{out.name}.old.{os.getpid()}")
        os.replace(out, old)
    os.replace(new, out)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def revision() -> str:
    """The git revision of the leglab source tree ("+dirty" with uncommitted changes), or "unknown" (installed)."""
    here = Path(__file__).resolve().parent
    try:
        rev = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=here, capture_output=True, text=True,
                             timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=here,
                               capture_output=True, text=True, timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return rev + ("+dirty" if dirty else "") if rev else "unknown"


def scorecard(results: Sequence[Section], quick: bool) -> dict:
    """The scorecard dict (``scorecard.json``) of the run sections: counts of thesis claims per section and in
    total, the other kinds' counts, every claim, figure and table, the not-scored list, mode, date, version and
    git revision."""
    from leglab.util.meta import package_version
    counts = {v: 0 for v in scoring.VERDICTS}
    other = {k: {v: 0 for v in scoring.VERDICTS} for k in scoring.KINDS if k != "thesis"}
    sections = {}
    for sec in results:
        sc = scoring.count(sec.claims)
        for v in counts:
            counts[v] += sc[v]
        for k in other:
            for v, n in scoring.count(sec.claims, k).items():
                other[k][v] += n
        sections[sec.key] = {"title": TITLES[sec.key], "seconds": sec.seconds, "counts": sc,
                             "claims": [jsonable(c.to_dict()) for c in sec.claims],
                             "figures": [list(f) for f in sec.figures],
                             "tables": [[title, list(header), [list(r) for r in rows]]
                                        for title, header, rows in sec.tables]}
    run_keys = [sec.key for sec in results]
    return {"quick": quick, "counts": counts, "other_counts": other, "sections": sections,
            "date": time.strftime("%Y-%m-%d %H:%M"), "version": package_version(), "revision": revision(),
            "rule": scoring.RULE,
            "not_scored": [dict(section=k, where=w, statement=st, reason=r) for k, w, st, r in NOT_SCORED
                           if k in run_keys]}
