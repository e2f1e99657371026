"""leglab's headline numbers beside the thesis's (for docs/discussion.md and the issue notes).

Usage: python scripts/thesis_results.py [--out results.json]
"""
import argparse
import json

import numpy as np

from leglab import analysis
from leglab.analytic import threeseg as ts
from leglab.jumpers import longjump, squatjump
from leglab.optimization import squatjump as squatjump_opt
from leglab.physics import params
from leglab.physics.chain import Chain
from leglab.twins import squatjump_ode as reference


def squat():
    out = {}
    for name in ("casius2013", "wong2016"):
        kw = squatjump.reference_inputs(name)
        r = squatjump.simulate(**kw)
        ode = reference.simulate_reference(**kw)
        out[name] = dict(takeoff_time_s=r.takeoff_time, takeoff_com_y_m=r.takeoff_com[1],
                         takeoff_vy_m_s=r.takeoff_velocity[1], apex_height_m=r.apex_height,
                         peak_grf_y_N=r.peak_grf_y, peak_grf_y_time_s=r.peak_grf_y_time, initial_grf_y_N=r.grf[0, 1],
                         scipy_takeoff_time_s=ode.takeoff_time, scipy_apex_m=ode.apex_height)
    res = squatjump_opt.optimize(budget=300, progress=False)
    best, apex = res.best, res.value
    out["optimised"] = dict(apex_height_m=apex, onsets=best, evaluations=res.n_evaluations)
    return out


def longjump_numbers(wobbling):
    r = longjump.simulate(wobbling=wobbling)
    s = analysis.summary(r)
    stance = r.t <= r.contact_time
    out = dict(distance_m=r.distance, takeoff_angle_deg=r.takeoff_angle_deg,
               takeoff_speed_m_s=r.takeoff_speed, preactivation=r.preactivation, **s,
               foot_vertical_displacement_m=float(-np.min(r.ball[stance, 1])),
               heel_loaded=bool(np.any(r.ball_torque[stance] < -10)))
    if not wobbling:
        t, fm, fp = analysis.force_decomposition(r, Chain(params.ONE_LEG_SEGMENTS))
        k = int(np.argmax(r.grf[:t.size, 1] * (t < 0.03)))
        out["fig4_at_passive_peak"] = dict(time_s=float(t[k]), total_N=float(r.grf[k, 1]), muscle_N=float(fm[k]),
                                           no_muscle_N=float(fp[k]))
    return out


def threeseg_numbers():
    out = {"tab1": {k: ts.knee_critical_angle(k) for k in (1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 10.0)},
           "tab2": {nu: ts.critical_nominal_angle(nu) for nu in (0.5, 1.0, 1.5, 2.0, 2.5)}}
    g = np.arange(90.0, 176.0, 2.5)
    maps = ts.working_range_map(ts.HUMAN, 2.0, g, g)
    i, j = np.unravel_index(np.nanargmax(maps["dlambda"]), maps["dlambda"].shape)
    out["fig11b_optimum"] = dict(phi12_0_deg=float(g[j]), phi23_0_deg=float(g[i]), dlambda=float(maps["dlambda"][i, j]),
                                 r_c=float(maps["r_c"][i, j]))
    out["fig11b_at_120_160"] = ts.asymmetric_working_range(ts.HUMAN, 120.0, 160.0, 2.0)
    out["fig9"] = {}
    for nu in (1.0, 1.5, 2.0, 3.0):
        rows = []
        for l2 in (0.25, 0.3, 0.35, 0.4, 0.42, 0.45, 0.48):
            pa, da = ts.maximal_working_range(l2, nu, "angular")
            pt, dt = ts.maximal_working_range(l2, nu, "translational")
            rows.append(dict(lambda2=l2, phi0_max_angular_deg=pa, dphi_max_deg=da, phi0_max_translational_deg=pt,
                             dlambda_max=dt))
        out["fig9"][str(nu)] = rows
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="results.json")
    args = ap.parse_args()
    out = dict(squatjump=squat(), longjump_rigid=longjump_numbers(False), longjump_wobbling=longjump_numbers(True),
               threeseg=threeseg_numbers())
    text = json.dumps(out, indent=1, default=lambda o: o.tolist() if hasattr(o, "tolist") else float(o))
    with open(args.out, "w") as fh:
        fh.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
