"""Executors: results are identical whichever runs them (serial, process pool, Dask LocalCluster)."""
import logging
import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

from leglab.analytic import springmass
from leglab.jumpers import longjump
from leglab.optimization import longjump as longjump_opt
from leglab.util.parallel import executor_context, pmap

GRID = dict(alpha0_deg=np.linspace(45, 70, 4), k=np.linspace(1e4, 3e4, 3))


def test_executor_context_choices():
    with executor_context("serial") as ex:
        assert ex is None
    with executor_context("process", max_workers=2) as ex:
        assert pmap(abs, [-1, -2, 3], ex) == [1, 2, 3]
    with pytest.raises(ValueError, match="executor"):
        with executor_context("gpu"):
            pass


def test_cma_is_immune_to_other_use_of_numpys_global_rng():
    """CMA-ES samples from its own stream: draws elsewhere in the process (here inside the objective, as a
    noisy objective or another library's thread would) change nothing, and the caller's RNG is left alone."""
    from leglab.optimization.search import maximize

    def bowl(x):
        return -float(np.sum((np.asarray(x) - 0.3) ** 2))

    def bowl_drawing(x):
        np.random.rand()
        return bowl(x)

    np.random.seed(7)
    state = np.random.get_state()[1].copy()
    a = maximize(bowl, np.zeros(4), method="cma", max_evaluations=60, initial_step=0.1, progress=False, seed=0)
    assert np.array_equal(np.random.get_state()[1], state)
    b = maximize(bowl_drawing, np.zeros(4), method="cma", max_evaluations=60, initial_step=0.1, progress=False, seed=0)
    c = maximize(bowl, np.zeros(4), method="cma", max_evaluations=60, initial_step=0.1, progress=False, seed=1)
    assert a.value == b.value and np.array_equal(a.x, b.x)
    assert a.value != c.value  # the seed does select the stream
    assert a.value < 0 and a.value > -0.36  # improved on the start point x = 0 (value -0.36)


@pytest.mark.slow
def test_sweep_and_cma_identical_on_a_process_pool():
    serial = springmass.sweep("simple", executor="serial", **GRID)
    with ProcessPoolExecutor(2) as pool:
        pooled = springmass.sweep("simple", executor=pool, **GRID)
        a = longjump_opt.optimize(method="cma", engine="mujoco", budget=24, progress=False, executor=pool)
    b = longjump_opt.optimize(method="cma", engine="mujoco", budget=24, progress=False, executor="serial")
    assert np.array_equal(serial.distance, pooled.distance)
    assert a.value == b.value and a.best == b.best


@pytest.mark.slow
def test_dask_local_cluster_gives_identical_results():
    distributed = pytest.importorskip("distributed")
    longjump_opt.DistanceObjective()(np.zeros(6))  # warm numba's on-disk cache before workers load it
    serial = springmass.sweep("lengthening", executor="serial", **GRID)
    cma_serial = longjump_opt.optimize(method="cma", engine="mujoco", budget=24, progress=False, executor="serial")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=logging.ERROR) as cluster, distributed.Client(cluster) as client:
        ex = client.get_executor()
        dask_sweep = springmass.sweep("lengthening", executor=ex, **GRID)
        cma_dask = longjump_opt.optimize(method="cma", engine="mujoco", budget=24, progress=False, executor=ex)
    assert np.array_equal(serial.distance, dask_sweep.distance)
    assert cma_dask.value == cma_serial.value and cma_dask.best == cma_serial.best


@pytest.mark.slow
def test_batched_rollout_gives_the_same_distances_and_optimum():
    base = np.array([longjump.stored_optimum()[m] for m in longjump.MUSCLES])
    rng = np.random.default_rng(1)
    xs = [np.where(base < 0, np.maximum(base + d, base), base + d) for d in rng.normal(0, 0.03, (6, 6))]
    xs.append(base - 0.3)  # infeasible preactivation: no jump
    objective = longjump_opt.DistanceObjective()
    assert objective.batch(xs, nthread=2) == [objective(x) for x in xs]
    assert objective.batch(xs[-1:], nthread=2) == [-1.0]
    a = longjump_opt.optimize(method="cma", engine="mujoco", budget=24, progress=False, executor="rollout")
    b = longjump_opt.optimize(method="cma", engine="mujoco", budget=24, progress=False, executor="serial")
    assert a.value == b.value and a.best == b.best


@pytest.mark.parametrize("method,budget", [("cma", 3), ("cma", 20), ("nelder-mead", 5), ("nelder-mead", 13)])
def test_optimiser_never_exceeds_its_budget(method, budget):
    from leglab.optimization.search import maximize
    calls = []

    def f(x):
        calls.append(1)
        return -float(np.sum((np.asarray(x) - 0.3) ** 2))
    res = maximize(f, np.zeros(6), method=method, max_evaluations=budget, initial_step=0.1, progress=False)
    assert len(calls) == res.n_evaluations <= budget
    assert res.n_evaluations == budget  # this bowl never converges that fast: the whole budget is used


class _MapOnly:
    """An executor whose map takes no chunksize (like Dask's ClientExecutor); counts calls."""

    def __init__(self):
        self.calls = 0

    def map(self, fn, items):
        self.calls += 1
        return map(fn, items)


def _fails_on_three(x):
    if x == 3:
        raise TypeError("a bug inside the user's function")
    return x * 2


def test_an_error_inside_the_function_propagates_and_nothing_is_rerun():
    """A TypeError raised by the mapped function used to be taken for 'this executor has no chunksize' and the
    whole batch was run again serially; now it propagates from every executor kind, and the batch runs once."""
    from concurrent.futures import ThreadPoolExecutor
    ex = _MapOnly()
    assert pmap(_fails_on_three, [1, 2], ex) == [2, 4] and ex.calls == 1
    with pytest.raises(TypeError, match="user's function"):
        pmap(_fails_on_three, [1, 2, 3], ex)
    assert ex.calls == 2
    with ThreadPoolExecutor(2) as pool, pytest.raises(TypeError, match="user's function"):
        pmap(_fails_on_three, [1, 2, 3, 4], pool, chunksize=2)
    with pytest.raises(TypeError, match="user's function"):
        pmap(_fails_on_three, [3], None)


@pytest.mark.slow
def test_one_onset_set_gives_the_same_bits_on_serial_thread_and_process_executors():
    """Issue 22: with a thread pool the objective once shared one MjData (three of eight calls returned -1)."""
    from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

    from leglab.jumpers import longjump
    from leglab.optimization.longjump import MUSCLES, DistanceObjective
    onsets = longjump.stored_optimum()
    x = np.array([onsets[m] for m in MUSCLES])
    obj = DistanceObjective()
    serial = [obj(x) for _ in range(2)]
    with ThreadPoolExecutor(4) as ex:
        threads = list(ex.map(obj, [x] * 8))
    with ProcessPoolExecutor(2) as ex:
        processes = list(ex.map(obj, [x] * 2))
    assert serial[0] > 5.0 and set(serial + threads + processes) == {serial[0]}


_ORPHAN_PARENT = """
import os, sys, time
from leglab.util.parallel import executor_context
def slow(_):
    time.sleep(60)
    return os.getpid()
with executor_context("process", 2) as ex:
    futures = [ex.submit(slow, i) for i in range(2)]
    time.sleep(3)   # the workers have started
    print(" ".join(str(p) for p in ex._processes), flush=True)
    time.sleep(60)
"""


def test_pool_workers_die_with_a_killed_parent(tmp_path):
    """Issue 35, class 4: a parent killed by SIGKILL cannot shut its pool down; its workers must not run on."""
    import signal
    import subprocess
    import sys
    import time
    parent = subprocess.Popen([sys.executable, "-c", _ORPHAN_PARENT], stdout=subprocess.PIPE, text=True)
    workers = []
    try:
        workers = [int(p) for p in parent.stdout.readline().split()]
        assert len(workers) == 2
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait(timeout=10)
        deadline = time.monotonic() + 10.0
        alive = workers
        while alive and time.monotonic() < deadline:
            time.sleep(0.2)
            alive = [p for p in workers if _running(p)]
        assert not alive, f"pool workers {alive} outlived their killed parent"
    finally:
        if parent.poll() is None:
            parent.kill()
        for p in workers:   # a failing run must not leave its orphans behind
            if _running(p):
                os.kill(p, signal.SIGKILL)


def _running(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:   # a zombie (reaped later by init) counts as gone
            return fh.read().split()[2] != "Z"
    except OSError:
        return False
