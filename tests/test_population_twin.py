"""The planar twin's population kernel (leglab.twins.planar.population) against its one-jump loop, bit for bit.

The kernel steps many jumps together with the jump as the inner (lane) dimension; each lane keeps the one-jump
loop's order of operations, so every status, distance and contact time must be the same bits as
:func:`leglab.twins.planar.integration.batch` (which the fingerprints and the MuJoCo comparisons pin).
"""
import math

import numpy as np
import pytest
from conftest import LEGLAB_0_2_OPTIMUM

from leglab.jumpers import longjump
from leglab.jumpers.longjump import MUSCLES
from leglab.physics import params
from leglab.results import DIVERGED, INFEASIBLE, NO_TAKEOFF, TOOK_OFF
from leglab.twins import planar
from leglab.twins.planar import integration as ig
from leglab.twins.planar import population as pop
from leglab.twins.planar.twin import MIN_LANES

#: the fingerprint sets of scripts/fingerprints.py (the stored optimum is added per jumper)
FINGERPRINT_SETS = [dict(params.THESIS_OPTIMUM_ONSETS),
                    {"SOL": 0.02, "GAS": 0.03, "VAS": 0.0, "RF": 0.05, "GLM": 0.01, "HAM": 0.2}]


def _random_feasible(twin, n, seed):
    """``n`` onset rows the touch-down accepts: each onset in [0, 0.12] s, or with probability 0.4 a
    preactivation up to 0.99 of its limit (benchmarks/run_all.py's draw), redrawn where infeasible."""
    rng = np.random.default_rng(seed)
    limits = longjump.preactivation_limits(twin.jumper)
    out = []
    while len(out) < n:
        row = np.array([-rng.uniform(0, 0.99 * limits[k]) if rng.random() < 0.4 else rng.uniform(0, 0.12)
                        for k in MUSCLES])
        if not math.isnan(twin.initial_states(row[None])[0][0, 0]):
            out.append(row)
    return np.array(out)


def _both(twin, rows, lanes):
    """(scalar, population) results (distance, contact time, status) of the same rows."""
    x0s, _ = twin.initial_states(rows)
    res = []
    for kernel in ("scalar", "population"):
        n = rows.shape[0]
        d, t, s = np.empty(n), np.empty(n), np.empty(n, np.int64)
        if kernel == "scalar":
            ig.batch(x0s, rows, twin.timestep, twin.n_max, *twin._args(), d, s, t)
        else:
            pop.batch(x0s, rows, twin.timestep, twin.n_max, *twin._args(), d, s, t, lanes)
        res.append((d, t, s))
    return res


def _assert_same_bits(scalar, population):
    for a, b, what in zip(scalar, population, ("distance", "contact time", "status")):
        assert a.tobytes() == b.tobytes(), f"{what}: {np.flatnonzero(~((a == b) | (np.isnan(a) & np.isnan(b))))}"


def _setups():
    return {
        "rigid": (longjump.LongJumper(), 200),
        "wobbling": (longjump.LongJumper(wobbling=True), 40),
        "pad": (longjump.LongJumper(heel={"mode": "pad"}, touchdown=params.TOUCHDOWN_LEGLAB_0_2), 40),
        "vansoest1993": (longjump.LongJumper(variant="vansoest1993"), 40),
    }


@pytest.mark.parametrize("name", list(_setups()))
def test_the_population_kernel_gives_the_one_jump_loops_bits(name):
    jumper, n_random = _setups()[name]
    twin = planar.PlanarTwin(jumper)
    opt = longjump.stored_optimum(jumper.wobbling) if name != "pad" else LEGLAB_0_2_OPTIMUM
    named = [opt] + FINGERPRINT_SETS
    rows = np.vstack([np.array([[o[m] for m in MUSCLES] for o in named]), _random_feasible(twin, n_random, 11)])
    rows = np.vstack([rows, [-0.99] * 6])          # an infeasible row in the middle of the queue
    rows = np.vstack([rows, rows[:3] + 1e-4])
    scalar, population = _both(twin, rows, pop.LANES)
    _assert_same_bits(scalar, population)
    status = scalar[2]
    assert status[len(named) + n_random] == ig.INFEASIBLE
    assert np.sum(status == ig.TOOK_OFF) >= len(named) + n_random - 2, np.bincount(status)


def test_lanes_take_the_next_jump_and_close_ranks_as_jumps_end():
    # three lanes for 23 jumps of very different contact times: lanes refill, then the last ones move down
    twin = planar.PlanarTwin(longjump.LongJumper())
    rows = _random_feasible(twin, 20, 5)
    rows = np.vstack([rows[:7], [-0.99] * 6, rows[7:], [-0.99] * 6, [-0.99] * 6])
    for lanes in (1, 3, 64):
        scalar, population = _both(twin, rows, lanes)
        _assert_same_bits(scalar, population)
    assert np.ptp(scalar[1][np.isfinite(scalar[1])]) > 0.02   # the jumps end many steps apart


def test_a_lane_that_moves_down_keeps_its_own_history():
    # two nearly equal jumps take off at the same sample: the first lane ends, the second moves into it and takes
    # off at once, its crossing extrapolated from the two samples it keeps (not the lane's former jump's)
    twin = planar.PlanarTwin(longjump.LongJumper())
    opt = np.array([longjump.stored_optimum()[m] for m in MUSCLES])
    rows = np.vstack([opt, opt + 1e-6 * (opt > 0)])
    info = np.zeros((2, ig.INFO_SIZE))
    x0s, _ = twin.initial_states(rows)
    for i in range(2):
        ig.jump(x0s[i], rows[i], twin.timestep, twin.n_max, *twin._args(), np.empty((0, 8 + twin.nx)), info[i])
    assert info[0, ig.INFO_SAMPLES] == info[1, ig.INFO_SAMPLES] and info[0, ig.INFO_T] != info[1, ig.INFO_T]
    scalar, population = _both(twin, rows, 2)
    _assert_same_bits(scalar, population)


def test_a_population_with_diverging_and_unfinished_jumps_keeps_each_status():
    with pytest.warns(RuntimeWarning, match="stability limit"):
        diverging = longjump.LongJumper(ball_law={"v_unit": 1e-4}, heel={"mode": "pad"},
                                        touchdown=params.TOUCHDOWN_LEGLAB_0_2, timestep=9e-4)
    twin = planar.PlanarTwin(diverging)
    rows = np.repeat(np.array([[LEGLAB_0_2_OPTIMUM[m] for m in MUSCLES]]), 5, axis=0)
    rows[1:, 0] += np.linspace(1e-3, 4e-3, 4)
    scalar, population = _both(twin, rows, 4)
    _assert_same_bits(scalar, population)
    assert set(scalar[2]) == {ig.DIVERGED}
    short = planar.PlanarTwin(longjump.LongJumper(t_max=0.03))     # ends before any take-off
    rows = _random_feasible(short, 6, 2)
    scalar, population = _both(short, rows, 4)
    _assert_same_bits(scalar, population)
    assert set(scalar[2]) == {ig.NO_TAKEOFF}


def test_outcomes_use_the_population_kernel_and_keep_the_statuses(monkeypatch):
    twin = planar.PlanarTwin(longjump.LongJumper())
    rows = np.vstack([_random_feasible(twin, 9, 3), [-0.99] * 6])
    calls = []
    kernel = pop.batch

    def counted(x0s, *args):
        calls.append(x0s.shape[0])
        return kernel(x0s, *args)
    monkeypatch.setattr(pop, "batch", counted)
    one = twin.outcomes(rows, 1)                     # 10 rows: the population kernel
    two = twin.outcomes(rows, 2)                     # 5 rows per thread: the population kernel
    singles = [twin.outcomes(r[None], 1)[0] for r in rows]   # one row each: the one-jump loop
    assert sorted(calls) == [5, 5, 10] and MIN_LANES <= 5
    assert one == two == singles
    assert [o.status for o in one].count(INFEASIBLE) == 1 and {o.status for o in one} == {TOOK_OFF, INFEASIBLE}
    assert {DIVERGED, NO_TAKEOFF}.isdisjoint(o.status for o in one)
