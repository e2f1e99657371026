"""Where the planar twin's time goes (issue 33, item 1: the measured roofline): one jump, one RK4 step, one
right-hand side, and each part of the right-hand side timed alone at a mid-stance state of the stored optimum, for
the one-jump loop and for the population kernel (per lane, ``LANES`` lanes at once).

Usage: python benchmarks/twin_roofline.py [--json]   (~60 s; an idle machine gives the clean figures)
"""
import argparse
import json
import time

import numpy as np
from numba import njit

from leglab.jumpers import longjump
from leglab.physics import muscle as mus
from leglab.physics import params
from leglab.twins import planar
from leglab.twins.planar import integration as ig
from leglab.twins.planar import population as pop
from leglab.twins.planar.kinematics import cholesky_solve, dynamics


@njit(cache=False)
def _loop_rhs(n, x, stim, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g):
    s = 0.0
    for _ in range(n):
        s += ig.derivative(x, stim, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g)[0]
    return s


@njit(cache=False)
def _loop_dynamics(n, q, v, seg, soft, g, M, f, wk):
    s = 0.0
    for _ in range(n):
        dynamics(q, v, seg, soft, g, M, f, wk)
        s += f[0]
    return s


@njit(cache=False)
def _loop_muscles(n, q, act, stim, P, A1, A2):
    s = 0.0
    for _ in range(n):
        for i in range(ig.NMUS):
            dg, dl, fse = mus.mtc_derivatives(P[i], ig._mtc_length(i, q, P, A1, A2), act[2 * i], act[2 * i + 1], stim[i])
            s += dl
    return s


@njit(cache=False)
def _loop_contact(n, q, v, act, ball, heel):
    s = 0.0
    for _ in range(n):
        fx, fy, rate, fh, xh = ig.contact_forces(q, v, act, ball, heel)
        s += fy
    return s


@njit(cache=False)
def _loop_solve(n, M, f, qacc, L):
    s = 0.0
    for _ in range(n):
        cholesky_solve(M, f, qacc, L)
        s += qacc[0]
    return s


@njit(cache=False)
def _loop_lane_step(n, x, stim, h, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, wk, lanes):
    xs = np.empty_like(x)
    y = np.empty_like(x)
    for _ in range(n):
        y[:] = x
        pop.step(y, xs, stim, h, seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g, wk, lanes)
    return y[0, 0]


@njit(cache=False)
def _loop_lane_dynamics(n, q, v, seg, soft, g, wk, lanes):
    M, f, wd, tmp = wk[0], wk[1], wk[3], wk[4]
    for _ in range(n):
        pop.dynamics(q, v, seg, soft, g, M, f, wd, tmp, lanes)
    return f[0, 0]


@njit(cache=False)
def _loop_lane_solve(n, wk, lanes):
    M, f, L, s, F = wk[0], wk[1], wk[2], wk[5], wk[7]
    for _ in range(n):
        pop.cholesky_solve(M, f, F[0, :f.shape[0]], L, s, lanes)
    return F[0, 0, 0]


@njit(cache=False)
def _loop_lane_muscles(n, q, act, stim, P, A1, A2, lanes):
    s = 0.0
    for _ in range(n):
        for i in range(ig.NMUS):
            p = P[i]
            for la in range(lanes):
                lm = ig.mtc_length(i, P, A1, A2, q[2, la], q[3, la], q[4, la], q[5, la])
                s += mus.mtc_derivatives(p, lm, act[2 * i, la], act[2 * i + 1, la], stim[la, i])[1]
    return s


@njit(cache=False)
def _loop_lane_limits(n, q, v, wk, lim, limprm, invw, lanes):
    L, f, lw, F = wk[2], wk[1], wk[6], wk[7]
    for _ in range(n):
        pop._limits(q, v, L, F[0, :q.shape[0]], f, lim, limprm, invw, lw, lanes)
    return F[0, 0, 0]


def per_call(fn, n, *args):
    fn(10, *args)   # compile
    best = np.inf
    for _ in range(5):
        t = time.perf_counter()
        fn(n, *args)
        best = min(best, time.perf_counter() - t)
    return best / n * 1e9   # ns


def _jumps(tw, rows, kernel, nthread=1):
    """Seconds per jump of ``rows`` on one thread: the one-jump loop or the population kernel."""
    x0s, _ = tw.initial_states(rows)
    n = rows.shape[0]
    d, t, st = np.empty(n), np.empty(n), np.empty(n, np.int64)
    run = ((lambda: ig.batch(x0s, rows, tw.timestep, tw.n_max, *tw._args(), d, st, t)) if kernel == "loop" else
           (lambda: pop.batch(x0s, rows, tw.timestep, tw.n_max, *tw._args(), d, st, t, pop.LANES)))
    run()
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        run()
        best = min(best, time.perf_counter() - t0)
    return best / n


def _one_jump_parts(tw, r):
    x = np.ascontiguousarray(r.states[len(r.t) // 2])
    nv = tw.nv
    q, v, act = x[:nv].copy(), x[nv:2 * nv].copy(), x[2 * nv:].copy()
    stim = np.ones(ig.NMUS)
    a = tw._args()
    M, f, L, qacc = np.empty((nv, nv)), np.empty(nv), np.empty((nv, nv)), np.empty(nv)
    wk = np.empty((planar.NB + tw.soft.shape[0], 16))
    dynamics(q, v, tw.seg, tw.soft, tw.g, M, f, wk)
    return {"ns_rhs_alone": per_call(_loop_rhs, 20000, x, stim, *a),
            "ns_dynamics": per_call(_loop_dynamics, 20000, q, v, tw.seg, tw.soft, tw.g, M, f, wk),
            "ns_six_muscles": per_call(_loop_muscles, 20000, q, act, stim, tw.P, tw.A1, tw.A2),
            "ns_contact": per_call(_loop_contact, 20000, q, v, act, tw.ball, tw.heel),
            "ns_cholesky_solve": per_call(_loop_solve, 20000, M, f, qacc, L)}


def _lane_parts(tw, r):
    """Per lane, ``LANES`` lanes at one mid-stance state of the stored optimum (and at one with the heel limit)."""
    lanes = pop.LANES
    a = tw._args()
    seg, soft, P, A1, A2, ball, heel, lim, limprm, invw, g = a
    limited = [i for i, s in enumerate(r.states) if np.any((s[2:6] < lim[:, 0]) | (s[2:6] > lim[:, 1]))]
    free = [i for i in range(len(r.t)) if i not in limited]
    out = {}
    for label, k in (("", free[len(free) // 2]), ("_heel_limit", limited[len(limited) // 2])):
        x = np.ascontiguousarray(np.repeat(r.states[k][:, None], lanes, axis=1))
        nv = tw.nv
        q, v, act = x[:nv], x[nv:2 * nv], x[2 * nv:]
        stim = np.ones((lanes, ig.NMUS))
        wk = pop._workspace(x.shape[0], soft.shape[0], lanes)
        pop.dynamics(q, v, seg, soft, g, wk[0], wk[1], wk[3], wk[4], lanes)
        pop.cholesky_solve(wk[0], wk[1], wk[7][0, :nv], wk[2], wk[5], lanes)
        out[f"lane_ns_per_rk4_step{label}"] = per_call(_loop_lane_step, 2000, x, stim, tw.timestep, *a, wk,
                                                       lanes) / lanes
        if label:
            out["lane_ns_limit_solve"] = per_call(_loop_lane_limits, 4000, q, v, wk, lim, limprm, invw, lanes) / lanes
            continue
        out["lane_ns_dynamics"] = per_call(_loop_lane_dynamics, 4000, q, v, seg, soft, g, wk, lanes) / lanes
        out["lane_ns_six_muscles"] = per_call(_loop_lane_muscles, 4000, q, act, stim, P, A1, A2, lanes) / lanes
        out["lane_ns_cholesky_solve"] = per_call(_loop_lane_solve, 4000, wk, lanes) / lanes
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    tw = planar.twin()
    onsets = longjump.stored_optimum()
    r = tw.simulate(onsets)
    steps = len(r.t) - 1
    row = np.array([[onsets[m] for m in params.MUSCLES]])
    rows = np.repeat(row, 400, axis=0) + np.random.default_rng(0).normal(0, 1e-4, (400, 6)) * (row > 0)
    one = _jumps(tw, rows, "loop")
    lanes = _jumps(tw, rows, "population")
    tw.outcomes(rows[:64], nthread=2)
    t = time.perf_counter()
    tw.outcomes(rows, nthread=2)
    two = rows.shape[0] / (time.perf_counter() - t)
    out = {"steps_per_jump": steps, "lanes": pop.LANES,
           "us_per_jump_1_thread_one_jump_loop": one * 1e6, "us_per_jump_1_thread_population": lanes * 1e6,
           "jumps_per_s_2_threads_population": two,
           "ns_per_rk4_step_one_jump_loop": one / steps * 1e9, "ns_per_rk4_step_population": lanes / steps * 1e9,
           **_one_jump_parts(tw, r), **_lane_parts(tw, r)}
    out["ns_rhs_in_a_step"] = out["ns_per_rk4_step_one_jump_loop"] / 4
    # the heel pad instead of the fixation (a joint limit, solved in every stage while the heel is down)
    pad = planar.twin(longjump.LongJumper(heel={"mode": "pad"}))
    steps_pad = len(pad.simulate(onsets).t) - 1
    out["ns_per_rk4_step_heel_pad_one_jump_loop"] = _jumps(pad, rows, "loop") / steps_pad * 1e9
    out["ns_per_rk4_step_heel_pad_population"] = _jumps(pad, rows, "population") / steps_pad * 1e9
    out["target_ns_per_step_per_core"] = 2 / 5000 / steps * 1e9
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        for k, val in out.items():
            print(f"{k:40s} {val:12.1f}")


if __name__ == "__main__":
    main()
