"""How much the long jumper's conclusions depend on its touch-down state (issue: touch-down sensitivity).

The touch-down kinematics are inputs the thesis took from measurements it does not print in full
(ch. V Methods); this module varies each touch-down angle by +-``angle_step`` degrees and each angular
velocity (or, in the least-kinetic-energy mode, the foot speed) by +-``rate_fraction``, re-optimises the
onsets where asked, and reports the headline numbers of ch. V for each case.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from leglab import analysis
from leglab.jumpers import longjump
from leglab.optimization import longjump as longjump_opt
from leglab.physics import params
from leglab.util.errors import InfeasibleTouchdown
from leglab.util.validate import ArgumentError

ANGLE_FIELDS = ("alpha0_deg", "knee_deg", "trunk_deg")
RATE_FIELDS = {"segments": ("omega_foot", "omega_shank", "omega_thigh", "omega_trunk"),
               "least_kinetic_energy": ("foot_speed",)}


def jump_metrics(result) -> dict:
    """Distance, contact time, k_ACT, STV, passive peak, heel load and joint flexion of one jump (SI units)."""
    s = analysis.summary(result)
    heel = analysis.heel_load_intervals(result)
    mask, _ = analysis.contact_phase(result)
    return dict(distance_m=result.distance, contact_time_s=result.contact_time, k_act_N_per_m=s["k_act_N_per_m"],
                stv=s["stv"], passive_peak_N=s["passive_peak_N"], passive_peak_time_s=s["passive_peak_time_s"],
                active_peak_N=s["active_peak_N"], heel_load_intervals_s=heel,
                heel_moment_min_Nm=float(np.min(result.ball_torque[mask])),
                knee_flexion_deg=s["knee_flexion_deg"], ankle_flexion_deg=s["ankle_flexion_deg"])


def cases(touchdown: params.TouchDown, angle_step: float = 5.0, rate_fraction: float = 0.5) -> list:
    """[(label, TouchDown)]: the base state, then each angle +-angle_step deg and each rate x (1 +- rate_fraction)."""
    out = [("touch-down as given", touchdown)]
    for f in ANGLE_FIELDS:
        for sign in (-1, 1):
            out.append((f"{f} {sign * angle_step:+g}", replace(touchdown, **{f: getattr(touchdown, f) + sign * angle_step})))
    for f in RATE_FIELDS[touchdown.velocities]:
        for sign in (-1, 1):
            k = 1 + sign * rate_fraction
            out.append((f"{f} x{k:g}", replace(touchdown, **{f: getattr(touchdown, f) * k})))
    return out


def sensitivity(touchdown: params.TouchDown | None = None, *, onsets: dict | None = None, reoptimize: bool = True,
                max_evaluations: int = 3000, n_starts: int = 2, seed: int = 0, angle_step: float = 5.0,
                rate_fraction: float = 0.5, heel: dict | None = None, wobbling: bool = False, progress: bool = False,
                only=None) -> list:
    """Rows {case, onsets, metrics} of the touch-down sensitivity table.

    Without ``reoptimize`` every case jumps with ``onsets`` (default: the stored optimum); with it the global search
    (:func:`leglab.optimization.longjump.optimize`, ``n_starts`` starts, ``max_evaluations`` simulations on the
    planar twin) re-optimises the onsets for that touch-down state.  ``only`` restricts the
    table to the labels it names (e.g. for a test).  A case whose posture is infeasible or whose jump fails
    gets ``metrics = None`` and an ``error``.
    """
    td = touchdown or params.TOUCHDOWN
    base = onsets or longjump.stored_optimum(wobbling)
    rows = []
    for label, case in cases(td, angle_step, rate_fraction):
        if only is not None and label not in only:
            continue
        row = {"case": label, "touchdown": case.__dict__}
        try:
            jumper = longjump.LongJumper(wobbling=wobbling, touchdown=longjump.make_touchdown(case), heel=heel)
            best = base
            if reoptimize:
                # the global search in the scaled variables: each preactivation bounded by this state's own
                # feasibility limit (raw onsets near the q -> 1 cliff left CMA-ES with no feasible sample)
                best = longjump_opt.optimize(jumper, method="global", starts=n_starts, budget=max_evaluations,
                                             seed=seed, progress=progress).best
            r = longjump.simulate(best, jumper)
            if r.distance is None:
                raise RuntimeError("no take-off within 0.4 s")
            row.update(onsets=best, metrics=jump_metrics(r))
        except (ArgumentError, InfeasibleTouchdown, RuntimeError) as exc:  # SimulationDiverged is a RuntimeError
            row.update(onsets=None, metrics=None, error=str(exc))
        rows.append(row)
    return rows


def markdown_table(rows) -> str:
    """The rows as a Markdown table (distance, t_C, k_ACT, STV, passive peak, heel load, knee/ankle flexion)."""
    head = ("| case | distance (m) | t_C (ms) | k_ACT (kN/m) | STV (%) | passive peak (kN at ms) | heel loaded (ms), "
            "min M01 (N m) | knee / ankle flexion (deg) |\n|---|---|---|---|---|---|---|---|")
    lines = [head]
    for r in rows:
        m = r["metrics"]
        if m is None:
            lines.append(f"| {r['case']} | failed: {r.get('error', '')} | | | | | | |")
            continue
        pp = "none" if m["passive_peak_N"] is None else f"{m['passive_peak_N'] / 1e3:.2f} at {m['passive_peak_time_s'] * 1e3:.1f}"
        heel = ", ".join(f"{a * 1e3:.1f}-{b * 1e3:.1f}" for a, b in m["heel_load_intervals_s"]) or "never"
        k = "–" if m["k_act_N_per_m"] is None else f"{m['k_act_N_per_m'] / 1e3:.1f}"
        stv = "–" if m["stv"] is None else f"{m['stv'] * 100:.1f}"
        lines.append(f"| {r['case']} | {m['distance_m']:.3f} | {m['contact_time_s'] * 1e3:.1f} | {k} | {stv} | {pp} | "
                     f"{heel}, {m['heel_moment_min_Nm']:.0f} | {m['knee_flexion_deg']:.1f} / {m['ankle_flexion_deg']:.1f} |")
    return "\n".join(lines)
