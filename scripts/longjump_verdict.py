"""The verdict on the thesis's optimum in leglab's default (identified) long jumper (issue 20, item 4).

(a) the thesis's procedure: Nelder-Mead with fmins' defaults from the thesis's onsets (the stored
    ``thesis_procedure`` optimum): how far it moves, what it gains;
(b) the global search (the stored ``global`` optimum): where it sits, which preactivations are on their bound;
(c) a constraint the thesis's data support: the passive GRF peak at most the measured 8 kN (ch. V Fig. 2).

Usage: python scripts/longjump_verdict.py [--starts 4] [--evaluations 12000] [--out docs/verdict.json]
"""
import argparse
import json
import time

from leglab import analysis
from leglab.jumpers import longjump
from leglab.optimization import longjump as longjump_opt
from leglab.physics import params
from leglab.util import io


def describe(onsets, wobbling=False):
    r = longjump.simulate(onsets, wobbling=wobbling)
    s = analysis.summary(r)
    keys = ("passive_peak_N", "passive_peak_time_s", "active_peak_N", "active_peak_time_s", "k_act_N_per_m", "stv",
            "knee_flexion_deg", "ankle_flexion_deg")
    return {"distance_m": r.distance, "contact_time_s": r.contact_time, **{k: s[k] for k in keys},
            "preactivation": r.preactivation, "onsets": dict(onsets)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--starts", type=int, default=4)
    ap.add_argument("--evaluations", type=int, default=12_000)
    ap.add_argument("--out", default="docs/verdict.json")
    args = ap.parse_args()
    t0 = time.time()
    thesis = dict(params.THESIS_OPTIMUM_ONSETS)
    out = {"thesis_onsets": describe(thesis),
           "thesis_procedure": describe(longjump.stored_optimum(kind="thesis_procedure")),
           "global": describe(longjump.stored_optimum(kind="global"))}
    info = json.loads(longjump.optimum_file(kind="thesis_procedure").read_text())
    out["thesis_procedure"]["n_evaluations"] = info["n_evaluations"]
    res = longjump_opt.optimize(method="global", starts=args.starts, budget=args.evaluations,
                                passive_peak_max=longjump_opt.MEASURED_PASSIVE_PEAK_MAX, progress=True)
    out["passive_peak_at_most_8kN"] = {**describe(res.best), "agreeing_starts": res.agreeing,
                                       "start_values": [v for v, _ in res.starts], "message": res.message,
                                       "on_bound": res.on_bound}
    out["wall_time_s"] = round(time.time() - t0, 1)
    for k, v in out.items():
        if isinstance(v, dict):
            print(k, {a: (round(b, 4) if isinstance(b, float) else b) for a, b in v.items() if a != "onsets"})
    io.write_json(args.out, json.loads(json.dumps(out, default=float)))
    print("wrote", args.out)


if __name__ == "__main__":
    main()
