"""Thesis ch. II studies: Fig. 5 sweeps (minimal stiffness, optimal angle of attack at v0 = 8.2 m/s) and the
two-mass GRF with the Tab. 1 mean parameters.  Usage: python scripts/springmass_studies.py [--out out/springmass]
[--twomass-grid 12]   (the two-mass sweep takes ~0.2 s per point; --workers N runs it in a process pool)
"""
import argparse
import json
import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from leglab.analytic import springmass as sm
from leglab.outputs import figures


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="out/springmass")
    ap.add_argument("--twomass-grid", type=int, default=12)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    out = {}
    for model, n in (("simple", 71), ("lengthening", 71), ("twomass", args.twomass_grid)):
        alphas = np.linspace(30, 85, n)
        ks = np.linspace(4e3, 40e3, n)
        ex = ProcessPoolExecutor(args.workers) if model == "twomass" and args.workers > 1 else None
        s = sm.sweep(model, alpha0_deg=alphas, k=ks, v0=8.2, executor=ex, progress=True)
        if ex:
            ex.shutdown()
        s.save(os.path.join(args.out, f"fig5_{model}.npz"))
        figures.sweep_figure(s, os.path.join(args.out, f"fig5_{model}.png"))
        best = np.nanmax(s.distance, axis=1)
        out[model] = dict(optimum=s.optimum, minimal_stiffness_99=s.minimal_stiffness,
                          minimal_stiffness_95=float(ks[np.argmax(best >= 0.95 * s.optimum["distance"])]),
                          best_distance_per_k={f"{k / 1e3:.1f} kN/m": (float(b), float(a)) for k, b, a in
                                               zip(ks[::max(1, n // 12)], best[::max(1, n // 12)],
                                                   s.best_alpha_per_k[::max(1, n // 12)])})
    r = sm.simulate("twomass")
    out["twomass_tab1"] = dict(passive_peak_N=r.passive_peak, passive_peak_time_s=r.passive_peak_time,
                               active_peak_N=r.active_peak, active_peak_time_s=r.active_peak_time,
                               passive_momentum_share=r.passive_momentum_share, contact_time_s=r.contact_time,
                               distance_m=r.distance, takeoff_angle_deg=r.takeoff_angle_deg)
    with open(os.path.join(args.out, "springmass_studies.json"), "w") as fh:
        json.dump(out, fh, indent=1)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
