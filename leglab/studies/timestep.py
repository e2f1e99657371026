"""Which RK4 time step the long jumper needs: a convergence study over a fixed onset set and a stiffness analysis.

* :func:`onset_set`: a fixed, seeded set of onset sets (the stored optimum, the thesis's optimum and random
  feasible sets chosen to include jumps that load the heel pad hard and jumps that reach a joint's range limit,
  where the stiffest laws act).
* :func:`convergence`: every set's distance at each time step of a grid against a reference at dt / 8.
* :func:`stiffness`: eigenvalues of the linearised dynamics (:meth:`leglab.twins.planar.PlanarTwin.jacobian`) along a
  jump; RK4 is stable for a real eigenvalue lambda < 0 while |lambda| dt < 2.785.

Both run on the planar twin, which agrees with the MuJoCo model to ~1e-13 m (tests/test_planar.py); the
chosen step is checked in MuJoCo by ``scripts/timestep_study.py``.
"""
from __future__ import annotations

import math

import numpy as np

from leglab.jumpers import longjump as lj
from leglab.physics import params
from leglab.twins import planar
from leglab.util.errors import InfeasibleTouchdown

#: time steps (s) of the convergence grid
DT_GRID = (1e-4, 1.25e-4, 1.6e-4, 2e-4, 2.5e-4, 3.2e-4, 4e-4)
#: the accuracy a time step must keep on every jump of the set (m), issue "speed" / docs/accuracy.md
TOLERANCE = 1e-3
RK4_REAL_LIMIT = 2.785  # |lambda| dt at RK4's stability boundary on the negative real axis
HEEL_HARD = 2000.0      # N: a jump "loads the heel pad hard" above this heel force
GRAZING_N = 50.0        # N: a GRF dip below this before take-off is a grazing contact (left out of the set)
N_HEEL, N_LIMIT, N_OTHER = 8, 6, 6


def _random_onsets(rng, limits) -> dict:
    return {m: (-rng.uniform(0.0, 0.999 * limits[m]) if rng.random() < 0.4 else rng.uniform(0.0, 0.12))
            for m in lj.MUSCLES}


def classify(twin: planar.PlanarTwin, onsets: dict, fixation: bool = False) -> dict:
    """Peak heel-pad force (N), whether a joint left its range, and the distance of one jump on the twin.

    With ``fixation`` the ball joint's limit is the heel's fixation, reached by every jump: it is not counted."""
    r = twin.simulate(onsets)
    q = r.states[:, :twin.nv]
    heel = twin.heel_forces(r.states)  # the heel pad's force, by the kernel the jump used
    outside = [lj.JOINTS[j] for j in range(1 if fixation else 0, 4) if np.any(q[:, 2 + j] < twin.lim[j, 0]) or
               np.any(q[:, 2 + j] > twin.lim[j, 1])]
    fy = r.grf[:, 1]
    after = r.t > lj.MIN_CONTACT
    dips = np.flatnonzero((fy[1:-1] < fy[:-2]) & (fy[1:-1] <= fy[2:]) & after[1:-1]) + 1
    grazing = bool(dips.size and fy[dips].min() < GRAZING_N)
    return {"heel_peak_N": float(max(heel.max(), 0.0)), "limits": outside, "distance": r.distance,
            "grazing": grazing}


def study_jumper() -> tuple:
    """(jumper, its optimum): the model the time-step study was designed on and measured with, leglab 0.2's default
    (heel pad, flat foot, derived touch-down rates) at its stored optimum.  leglab 0.3's fixation default is studied
    by passing it to :func:`onset_set` and :func:`convergence` (``scripts/timestep_study.py --model default``)."""
    return (lj.LongJumper(heel={"mode": "pad"}, touchdown=params.TOUCHDOWN_LEGLAB_0_2),
            dict(params.LEGLAB_0_2_OPTIMUM_ONSETS))


def onset_set(seed: int = 0, candidates: int = 400, jumper: lj.LongJumper | None = None,
              optimum: dict | None = None) -> list:
    """[(label, onsets)]: the stored and thesis optima, then random feasible sets (seeded) with :data:`N_HEEL` that
    load the heel pad above :data:`HEEL_HARD`, :data:`N_LIMIT` that reach a joint's range limit (MuJoCo's soft
    constraint acts) and :data:`N_OTHER` others (22 sets).  Candidates whose GRF dips below :data:`GRAZING_N`
    before take-off are left out: the foot nearly leaves and lands again, so the take-off time jumps between the
    dip and the later take-off with any parameter, the time step included (their indices:
    ``onset_set.grazing``).  ``jumper`` and ``optimum``: the model and its optimum (default :func:`study_jumper`);
    with the heel fixation there is no heel-pad class, its sets go to "other"."""
    if jumper is None:
        jumper, optimum = study_jumper()
    fixation = jumper.heel.mode == "fixation"
    twin = planar.PlanarTwin(jumper)
    limits = lj.preactivation_limits(jumper)
    rng = np.random.default_rng(seed)
    out = [("stored optimum", dict(optimum)), ("thesis optimum", dict(params.THESIS_OPTIMUM_ONSETS))]
    want = {"heel": 0 if fixation else N_HEEL, "limit": N_LIMIT, "other": N_OTHER + (N_HEEL if fixation else 0)}
    skipped = []
    for k in range(candidates):
        if not any(want.values()):
            break
        onsets = _random_onsets(rng, limits)
        try:
            c = classify(twin, onsets, fixation)
        except InfeasibleTouchdown:
            continue
        if c["distance"] is None:
            continue
        if c["grazing"]:  # the foot nearly leaves and lands again: take-off jumps with any parameter, dt too
            skipped.append(k)
            continue
        kind = "limit" if c["limits"] else "heel" if c["heel_peak_N"] > HEEL_HARD else "other"
        if want[kind]:
            want[kind] -= 1
            what = f"{kind}: {', '.join(c['limits'])}" if kind == "limit" else kind
            out.append((f"random {k} ({what})", onsets))
    onset_set.grazing = skipped  # candidates left out as grazing (reported by scripts/timestep_study.py)
    return out


def _distances(twin: planar.PlanarTwin, rows) -> np.ndarray:
    """The distances of onset rows on the twin, NaN for a jump without one (for the error arrays)."""
    return np.array([np.nan if o.distance is None else o.distance for o in twin.outcomes(rows, 2)])


def convergence(sets, dts=DT_GRID, ref_factor: int = 8, jumper: lj.LongJumper | None = None) -> dict:
    """Distances of every onset set at each dt and at dt_min / ``ref_factor`` (the reference), on the twin.

    Returns {"dts", "reference_dt", "labels", "distances" (n_sets, n_dt), "reference" (n_sets), "error" (n_sets,
    n_dt) m, "max_error" (n_dt) m}.
    """
    base = jumper or study_jumper()[0]
    rows = np.array([[o[m] for m in lj.MUSCLES] for _, o in sets])
    ref_dt = min(dts) / ref_factor
    ref = _distances(planar.PlanarTwin(base.with_(timestep=ref_dt)), rows)
    ds = np.column_stack([_distances(planar.PlanarTwin(base.with_(timestep=dt)), rows) for dt in dts])
    err = np.abs(ds - ref[:, None])
    return {"dts": list(dts), "reference_dt": ref_dt, "labels": [lab for lab, _ in sets], "distances": ds,
            "reference": ref, "error": err, "max_error": err.max(axis=0)}


def largest_step(conv: dict, tol: float = TOLERANCE) -> float:
    """The largest dt of the grid whose error stays within ``tol`` on every set, and on every smaller dt too."""
    best = None
    for dt, e in sorted(zip(conv["dts"], conv["max_error"])):
        if not (math.isfinite(e) and e <= tol):
            break
        best = dt
    return best


def stiffness(onsets: dict, every: int = 5, jumper: lj.LongJumper | None = None) -> dict:
    """Most negative real part of the eigenvalues of the linearised dynamics every ``every`` samples of a jump.

    Returns {"t", "lambda_min" (1/s), "dominant" (the state component with the largest weight in that mode),
    "dt_limit" (RK4's real-axis bound 2.785 / |lambda| in s)}.
    """
    twin = planar.PlanarTwin(jumper or lj.LongJumper())
    r = twin.simulate(onsets)
    names = twin.state_names()
    onset = np.array([onsets[m] for m in lj.MUSCLES])
    out = {"t": [], "lambda_min": [], "dominant": [], "dt_limit": []}
    for k in range(0, len(r.t), every):
        t = r.t[k]
        stim = np.where(onset < 0, 1.0, np.clip((t + r.timestep - onset) / r.timestep, 0.0, 1.0))
        J = twin.jacobian(r.states[k], stim)
        w, v = np.linalg.eig(J)
        i = int(np.argmin(w.real))
        out["t"].append(float(t))
        out["lambda_min"].append(float(w.real[i]))
        out["dominant"].append(names[int(np.argmax(np.abs(v[:, i])))])
        out["dt_limit"].append(RK4_REAL_LIMIT / abs(w.real[i]) if w.real[i] < 0 else math.inf)
    return out
