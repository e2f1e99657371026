"""Thesis ch. IV studies with the two-segment leg: Fig. 2 case, moment-arm dependence, Figs. 5-7, sensitivity table.

Usage: python scripts/twoseg_studies.py [--out out/twoseg]   (prints the numbers; writes PNGs)
"""
import argparse
import json
import os

import numpy as np

from leglab.analytic import twoseg as tw


def best_alpha(alphas, **kw):
    d = [tw.simulate(alpha0_deg=a, v0y=0.0, rtol=1e-8, atol=1e-10, **kw).distance or np.nan for a in alphas]
    k = int(np.nanargmax(d))
    return float(alphas[k]), float(d[k])


def figures(outdir, out):
    """Fig. 5 (distance, energy ratio, take-off angle over angle of attack x speed), Fig. 6 (distance over
    angle of attack x muscle design), Fig. 7 (optimal angle of attack against speed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from leglab.outputs import figures as lf
    files = {"fig5": os.path.join(outdir, "fig5.png"), "fig6": os.path.join(outdir, "fig6.png")}
    alphas, speeds = np.arange(55.0, 81.0, 2.5), np.arange(5.0, 12.1, 1.0)
    lf.twoseg_fig5(files["fig5"], tw.speed_angle_grid(alphas, speeds), alphas, speeds)
    lf.twoseg_fig6(files["fig6"], tw.design_angle_grids(alphas), alphas)
    fig, ax = plt.subplots(figsize=(5, 4), dpi=110)
    rows = out["optimal_alpha_vs_speed"]
    ax.plot([r["v0"] for r in rows], [r["alpha_opt_deg"] for r in rows], "o-", label="two-segment leg")
    ax.set_xlabel("approach speed (m/s)"), ax.set_ylabel("optimal angle of attack (deg)"), ax.set_ylim(50, 80)
    ax.legend(), ax.set_title("ch. IV Fig. 7")
    fig.tight_layout()
    files["fig7"] = os.path.join(outdir, "fig7.png")
    fig.savefig(files["fig7"])
    plt.close(fig)
    return files


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="out/twoseg")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    out = {}
    r = tw.calibrate_moment_arm()
    res = tw.simulate(moment_arm=r)
    out["fig2"] = dict(moment_arm_m=r, distance_m=res.distance, takeoff_angle_deg=res.takeoff_angle_deg,
                       first_peak_N=res.first_peak, first_peak_time_s=res.first_peak_time, energy_lost_J=res.energy_lost,
                       contact_time_s=res.contact_time, work_J=tw.work_loops(res)["work"])
    lit = tw.simulate(moment_arm=r, pe_slack=1.0)
    out["fig2_pe_slack_1.0"] = dict(distance_m=lit.distance, takeoff_angle_deg=lit.takeoff_angle_deg,
                                    energy_lost_J=lit.energy_lost, first_peak_N=lit.first_peak)
    out["moment_arm"] = []
    for rr in (0.035, 0.0385, r, 0.046, 0.05):
        x = tw.simulate(moment_arm=rr)
        out["moment_arm"].append(dict(r_m=rr, distance_m=x.distance, takeoff_angle_deg=x.takeoff_angle_deg,
                                      first_peak_N=x.first_peak, energy_lost_J=x.energy_lost))
    alphas = np.arange(54.0, 80.1, 1.0)
    out["optimal_alpha_vs_speed"] = [dict(v0=v, alpha_opt_deg=a, distance_m=d)
                                     for v in (6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0)
                                     for a, d in [best_alpha(alphas, v0x=v)]]
    out["fig6"] = {}
    for name, values in (("m_mtc", (2.0, 4.0, 8.0)), ("area_ratio", (30.0, 100.0, 140.0)),
                         ("fibre_ratio", (0.05, 0.10, 0.16, 0.25))):
        out["fig6"][name] = [dict(value=v, alpha_opt_deg=a, distance_m=d)
                             for v in values for a, d in [best_alpha(alphas, **{name: v})]]
    base = tw.simulate(v0y=-0.4).distance
    sens = {}
    for label, kw in (("m_mtc x0.5", dict(m_mtc=2.0)), ("m_mtc x2", dict(m_mtc=8.0)),
                      ("sigma_max x0.5", dict(sigma_max=150e3)), ("sigma_max x2", dict(sigma_max=600e3)),
                      ("N_ECC 1.4", dict(n_ecc=1.4)), ("N_ECC 2.2", dict(n_ecc=2.2)),
                      ("v_max x0.5", dict(strain_rate_max=7.0)), ("v_max x2", dict(strain_rate_max=28.0)),
                      ("tendon compliance x0.5", dict(tendon_compliance=0.5)),
                      ("tendon compliance x2", dict(tendon_compliance=2.0))):
        d = tw.simulate(**kw).distance
        sens[label] = dict(distance_m=d, change_percent=100.0 * (d - base) / base)
    out["sensitivity"] = dict(base_distance_m=base, **sens)
    out["figures"] = figures(args.out, out)
    with open(os.path.join(args.out, "twoseg_studies.json"), "w") as fh:
        json.dump(out, fh, indent=1)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
