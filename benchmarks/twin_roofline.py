"""Where the planar twin's time goes (issue 33, item 1: the measured roofline): one jump, one RK4 step, one
right-hand side, and each part of the right-hand side timed alone at a mid-stance state of the stored optimum.

Usage: python benchmarks/twin_roofline.py [--json]   (~30 s; an idle machine gives the clean figures)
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


def per_call(fn, n, *args):
    fn(10, *args)   # compile
    best = np.inf
    for _ in range(5):
        t = time.perf_counter()
        fn(n, *args)
        best = min(best, time.perf_counter() - t)
    return best / n * 1e9   # ns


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
    tw.outcomes(rows[:4], nthread=1)
    t = time.perf_counter()
    tw.outcomes(rows, nthread=1)
    one = (time.perf_counter() - t) / rows.shape[0]
    t = time.perf_counter()
    tw.outcomes(rows, nthread=2)
    two = rows.shape[0] / (time.perf_counter() - t)
    x = np.ascontiguousarray(r.states[len(r.t) // 2])
    nv = tw.nv
    q, v, act = x[:nv].copy(), x[nv:2 * nv].copy(), x[2 * nv:].copy()
    stim = np.ones(ig.NMUS)
    a = tw._args()
    M, f, L, qacc = np.empty((nv, nv)), np.empty(nv), np.empty((nv, nv)), np.empty(nv)
    wk = np.empty((planar.NB + tw.soft.shape[0], 16))
    dynamics(q, v, tw.seg, tw.soft, tw.g, M, f, wk)
    out = {"steps_per_jump": steps, "us_per_jump_1_thread": one * 1e6, "jumps_per_s_2_threads": two,
           "ns_per_rk4_step": one / steps * 1e9,
           "ns_rhs_alone": per_call(_loop_rhs, 20000, x, stim, *a),
           "ns_dynamics": per_call(_loop_dynamics, 20000, q, v, tw.seg, tw.soft, tw.g, M, f, wk),
           "ns_six_muscles": per_call(_loop_muscles, 20000, q, act, stim, tw.P, tw.A1, tw.A2),
           "ns_contact": per_call(_loop_contact, 20000, q, v, act, tw.ball, tw.heel),
           "ns_cholesky_solve": per_call(_loop_solve, 20000, M, f, qacc, L)}
    out["ns_rhs_in_a_step"] = out["ns_per_rk4_step"] / 4
    # the heel pad instead of the fixation (a joint limit, solved in every stage while the heel is down)
    pad = planar.twin(longjump.LongJumper(heel={"mode": "pad"}))
    steps_pad = len(pad.simulate(onsets).t) - 1
    pad.outcomes(rows[:4], nthread=1)
    t = time.perf_counter()
    pad.outcomes(rows, nthread=1)
    out["ns_per_rk4_step_heel_pad"] = (time.perf_counter() - t) / rows.shape[0] / steps_pad * 1e9
    out["target_ns_per_step_per_core"] = 2 / 5000 / steps * 1e9
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        for k, val in out.items():
            print(f"{k:32s} {val:12.1f}")


if __name__ == "__main__":
    main()
