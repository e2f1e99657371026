"""Progress of long work: a bar on a terminal, a few plain lines in a log (issue 29, item 10)."""
import io
import subprocess
import sys

from leglab.util import progress


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_a_log_gets_a_line_at_the_start_at_most_one_per_interval_and_one_at_the_end(monkeypatch):
    clock = iter(range(0, 10_000, 1))   # one second per call of the clock
    monkeypatch.setattr(progress.time, "monotonic", lambda: float(next(clock)))
    log = io.StringIO()
    bar = progress.bar(total=1500, desc="search", unit="sim", file=log)
    assert isinstance(bar, progress.LogProgress)
    for _ in range(1500):
        bar.update()
    bar.close()
    bar.close()  # once only
    lines = log.getvalue().splitlines()
    # 1500 updates over ~1500 s: the start, one line per 10 s, the end -- not one per update
    assert lines[0].startswith("search: 0/1500 sim (") and lines[-1].startswith("search: 1500/1500 sim")
    elapsed = [int(ln.split("(")[1].split(" s")[0]) for ln in lines]
    assert all(b - a >= 10 for a, b in zip(elapsed[1:-2], elapsed[2:-1]))  # never two lines within 10 s
    assert len(lines) < 1500 // 8


def test_a_terminal_gets_tqdm_and_disabled_progress_writes_nothing():
    from tqdm import tqdm
    tty = _Tty()
    with progress.bar(total=3, desc="x", file=tty) as b:
        b.update(3)
    assert isinstance(b, tqdm)
    quiet = io.StringIO()
    b = progress.bar(range(3), desc="x", file=quiet, enabled=False)
    assert list(b) == [0, 1, 2] and quiet.getvalue() == ""


def test_a_non_terminal_optimize_log_stays_under_20_lines_of_progress(tmp_path):
    """The issue's case: ``leglab optimize`` with stderr to a file wrote every tqdm update (hundreds of kB)."""
    res = subprocess.run([sys.executable, "-m", "leglab", "optimize", "--method", "cma", "--max-evaluations", "300",
                          "--out", str(tmp_path / "o.json")], capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    progress_lines = [ln for ln in res.stderr.splitlines() if ln.startswith("long jump onsets")]
    assert 2 <= len(progress_lines) < 20, res.stderr
    assert progress_lines[-1].startswith("long jump onsets (cma, planar): 300/300 sim")
    assert "\r" not in res.stderr
