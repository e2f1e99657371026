"""Cause isolation of the long jumper's open choices (issue 30): leglab.studies.mechanics on the default jumper, and the
thesis's stimulation scored against every ch. V statement before (leglab 0.3's touch-down) and after (the default).

Writes docs/mechanics.json (every value) and docs/mechanics.md (the generated tables docs/discussion.md discusses).
Usage: python scripts/mechanics_study.py [--out-json docs/mechanics.json] [--out-md docs/mechanics.md]  (~20 s)
"""
import argparse
import json
import time

import mujoco

from leglab.jumpers import longjump as lj
from leglab.physics import params
from leglab.studies import mechanics as me
from leglab.studies.chapters import ch5
from leglab.studies.scoring import band_text
from leglab.util import io

KEYS = (("distance_m", "distance (m)"), ("contact_time_ms", "t_C (ms)"), ("passive_peak_kN", "passive peak (kN)"),
        ("passive_peak_ms", "at (ms)"), ("active_peak_kN", "active peak (kN)"),
        ("active_peak_rise_percent", "rise above the trough (%)"), ("k_act_kN_per_m", "k_ACT (kN/m)"),
        ("stv_percent", "STV (%)"), ("knee_flexion_deg", "knee (°)"), ("ankle_flexion_deg", "ankle (°)"),
        ("rc_max_10_30", "R_C max 10–30 ms"), ("rc_min_40_100", "R_C min 40–100 ms"),
        ("rc_max_40_100", "R_C max 40–100 ms"), ("rc_min_active", "R_C min 0.3–0.9 t_C"),
        ("SOL_peak_fmax", "SOL peak (F_MAX)"), ("VAS_peak_fmax", "VAS peak (F_MAX)"), ("SOL_peak_rel", "SOL at (t_C)"),
        ("VAS_peak_rel", "VAS at (t_C)"), ("GLM_peak_ms", "GLM peak at (ms)"), ("RF_peak_ms", "RF peak at (ms)"),
        ("SOL_ce_onset_ms", "SOL CE extends from (ms)"), ("VAS_ce_onset_ms", "VAS CE extends from (ms)"),
        ("RF_ce_onset_ms", "RF CE extends from (ms)"), ("VAS_ce_delay_ms", "VAS CE max after SE max (ms)"),
        ("q_VAS_0", "VAS q(0)"), ("m01_share_percent", "Fig. 4: M01 share (%)"))


def fmt(v):
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.3g}" if abs(v) < 100 else f"{v:.0f}"
    return str(v)


def cases_table(models) -> list:
    head = "| outcome | " + " | ".join(f"{c['choice']}: {c['reading']}" for c in models) + " |"
    lines = [head, "|---" * (len(models) + 1) + "|"]
    for key, label in KEYS:
        lines.append(f"| {label} | " + " | ".join("failed" if "failed" in c else fmt(c["outcomes"][key])
                                                 for c in models) + " |")
    lines.append("| heel loaded (ms) | " + " | ".join(
        "failed" if "failed" in c else ", ".join(f"{a:.1f}–{b:.1f}" for a, b in c["outcomes"]["heel_load_intervals_ms"])
        or "never" for c in models) + " |")
    lines.append("| Fig. 4 'no muscle' share, qacc / np.gradient (%) | " + " | ".join(
        "failed" if "failed" in c else "{} / {}".format(fmt(c["outcomes"]["fig4_share_percent"]["qacc"]),
                                                         fmt(c["outcomes"]["fig4_share_percent"]["gradient"]))
        for c in models) + " |")
    return lines


def claims_table(before, after) -> list:
    lines = ["| statement | thesis | band | before (leglab 0.3 touch-down) | after (default) |", "|---|---|---|---|---|"]
    for b, a in zip(before, after):
        lines.append(f"| {a['claim']}{' (fitted)' if a['kind'] == 'fitted' else ''} | {a['thesis']} | "
                     f"{band_text(a) if 'parts' not in a else 'every part'} | {fmt(b['value'])} ({b['verdict']}) | "
                     f"{fmt(a['value'])} ({a['verdict']}) |")
        for pb, pa in zip(b.get("parts", ()), a.get("parts", ())):
            lines.append(f"| ↳ {pa['claim']} | {pa['thesis']} | {band_text(pa)} | {fmt(pb['value'])} ({pb['verdict']}) "
                         f"| {fmt(pa['value'])} ({pa['verdict']}) |")
    return lines


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out-json", default="docs/mechanics.json")
    ap.add_argument("--out-md", default="docs/mechanics.md")
    args = ap.parse_args()
    t0 = time.time()
    s = me.study()
    thesis = dict(params.THESIS_OPTIMUM_ONSETS)
    runs = {"before": lj.simulate(thesis, lj.LongJumper(touchdown=params.TOUCHDOWN_LEGLAB_0_3)),
            "after": lj.simulate(thesis, lj.LongJumper())}
    claims = {k: [c.to_dict() for c in ch5.jump_claims(r) + ch5.discussion_claims(r)
                  + ch5.sensitivity_claims(ch5.vas_sensitivity(r))] for k, r in runs.items()}
    models = [{k: v for k, v in c.items() if k != "result"} for c in s["models"]]
    doc = {"mujoco": mujoco.__version__, "definitions": s["definitions"], "models": models, "fibres": s["fibres"],
           "claims": claims, "counts": {k: {v: sum(c["verdict"] == v and c["kind"] == "thesis" for c in cl) for v in
                                            ("reproduced", "close", "not reproduced", "not comparable")}
                                        for k, cl in claims.items()},
           "wall_time_s": round(time.time() - t0, 1)}
    io.write_json(args.out_json, json.loads(json.dumps(doc, default=float)))
    f = s["fibres"]
    md = ["# Cause isolation of the long jumper's open choices (generated)", "",
          f"`python scripts/mechanics_study.py` (mujoco {mujoco.__version__}); discussed in docs/discussion.md. "
          "Every case drives the thesis's stimulation and changes one thing.", "",
          "## Definitions (the default jump, one reading changed)", "",
          "| choice | reading | k_ACT (kN/m) | STV (%) |", "|---|---|---|---|"]
    md += [f"| {d['choice']} | {d['reading']} | {d['k_act_N_per_m'] / 1e3:.2f} | {100 * d['stv']:.1f} |"
           for d in s["definitions"]]
    md += ["", "## Touch-down fibre state", "",
           f"VAS's active state at touch-down: {f['q_VAS_steady']:.3f} with steady fibres (v_CE = v_MTC), "
           f"{f['q_VAS_isometric']:.3f} with isometric ones; the thesis's q(0) = 0.31 needs v_CE = "
           f"{f['v_ce_scale_for_thesis_q']:.2f} v_MTC.  Isometric fibres would need q = "
           + ", ".join(f"{m} {q:.3f}" for m, q in f["isometric_needs_q"].items()) + " (q < 1 is feasible).", "",
           "## Modelling choices (one jump each)", ""]
    md += cases_table(models)
    md += ["", "## The thesis's stimulation against every scored ch. V statement", "",
           "Counted statements (fitted values and self-checks apart) before: "
           + ", ".join(f"{k} {v}" for k, v in doc["counts"]["before"].items()) + "; after: "
           + ", ".join(f"{k} {v}" for k, v in doc["counts"]["after"].items()) + ".", ""]
    md += claims_table(claims["before"], claims["after"])
    io.write_text(args.out_md, "\n".join(md) + "\n")
    print("\n".join(md))
    print("wrote", args.out_json, args.out_md, f"in {time.time() - t0:.0f} s")


if __name__ == "__main__":
    main()
