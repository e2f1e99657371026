"""Every number the model commands print is finite and physically possible, or the run is refused (issue 22).

Property-based over each option of ``leglab springmass``, ``twoseg`` and ``threeseg hop``: values across (and
beyond) the accepted ranges, one option at a time.  A printed distance is never negative (a backward take-off is
"no forward jump"), a take-off velocity needs a take-off, and speeds stay below 1000 m/s."""
import json
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from leglab import cli

SETTINGS = settings(max_examples=15, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
VALUES = st.one_of(st.floats(-1e6, 1e6, allow_nan=False), st.sampled_from([1e-9, 1e-3, 0.5, 1.0, 89.9, 179.9, 1e9,
                                                                            1e300, -1e300]))
COMMANDS = {("springmass", "simple"): ("--k", "--alpha0", "--v0", "--v0y", "--mass", "--leg-length", "--eps"),
            ("springmass", "lengthening"): ("--alpha0", "--eps", "--v0"),
            ("springmass", "twomass"): ("--k", "--alpha0", "--v0", "--v0y", "--mass"),
            ("twoseg",): ("--moment-arm", "--alpha0", "--knee0", "--v0x", "--v0y", "--mass"),
            ("threeseg", "hop"): ("--nu", "--phi0", "--vx", "--vy", "--alpha0", "--c23", "--mass")}
CASES = [(cmd, opt) for cmd, opts in COMMANDS.items() for opt in opts]


def _numbers(x):
    if isinstance(x, dict):
        for v in x.values():
            yield from _numbers(v)
    elif isinstance(x, list):
        for v in x:
            yield from _numbers(v)
    elif isinstance(x, (int, float)) and not isinstance(x, bool):
        yield float(x)


def check_physical(out: dict) -> None:
    """The physical-possibility rules of a printed stance."""
    assert all(math.isfinite(v) for v in _numbers(out)), out
    contact = out.get("contact_time", out.get("contact_time_s"))
    if out.get("distance") is not None:
        assert out["distance"] >= 0 and contact is not None, out
    if contact is None:
        assert out.get("distance") is None and out.get("takeoff_velocity") is None, out
        assert out["outcome"].startswith(("no take-off", "knee fully stretched")), out
    elif out.get("distance") is None and "outcome" in out and "takeoff_angle_deg" in out:
        assert out["outcome"].startswith(("no forward jump", "knee fully stretched")), out
    v = out.get("takeoff_velocity")
    if v is not None:
        assert math.hypot(*v) < 1e3, out


@pytest.mark.slow
@pytest.mark.parametrize("cmd,option", CASES, ids=[" ".join(c) + " " + o for c, o in CASES])
@SETTINGS
@given(value=VALUES)
def test_printed_numbers_are_physical_or_the_run_is_refused(cmd, option, value, capsys):
    rc = cli.main([*cmd, option, repr(value), "--json"])
    captured = capsys.readouterr()
    if rc == 0:
        check_physical(json.loads(captured.out))
    else:
        assert rc in (1, 2), rc
        line = captured.err.strip().splitlines()[-1]
        assert line.startswith("leglab: error:") and "Traceback" not in captured.err, captured.err
        if rc == 2:
            assert option in captured.err, captured.err


@pytest.mark.parametrize("argv,expect", [
    (["threeseg", "hop", "--c23", "1e300"], "diverged"),
    (["twoseg", "--alpha0", "1"], "no forward jump"),
    (["springmass", "twomass", "--alpha0", "0.01"], "no forward jump"),
    (["threeseg", "hop", "--vx", "0", "--vy", "0"], "no take-off"),
])
def test_the_corpus_examples(argv, expect, capsys):
    rc = cli.main([*argv, "--json"])
    captured = capsys.readouterr()
    if rc == 0:
        out = json.loads(captured.out)
        check_physical(out)
        assert out["outcome"].startswith(expect) and out.get("distance") is None
    else:
        assert rc == 1 and expect in captured.err
