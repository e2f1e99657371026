"""MyoSuite's elbow with leglab's compliant-tendon MTCs beside MuJoCo's own muscles (issue 34).

Writes docs/myosuite_elbow.json (every value), docs/myosuite_elbow.md (the tables) and docs/myosuite_elbow.png (the
isometric moment-angle curves).  Needs MyoSuite's models: pip install --no-deps --require-hashes -r
requirements-models.lock.  Usage: python scripts/myosuite_study.py  (~1 min on 2 cores)
"""
import argparse
import time

import mujoco
import numpy as np

from leglab import muscles
from leglab.muscles import myosuite
from leglab.muscles import validation as val
from leglab.util import io

JOINT = "r_elbow_flex"


def moments_table(conv, rigid, elbow, angles):
    moments = val.isometric_moments(conv, elbow, JOINT, angles, settle=1.0)
    stiff = val.isometric_moments(rigid, rigid.model, JOINT, angles, settle=1.0)
    rows = {}
    for name, (ours, theirs) in moments.items():
        hard = stiff[name][0]
        k, j = int(np.argmax(np.abs(ours))), int(np.argmax(np.abs(theirs)))
        p = conv.parameters[name]
        rows[name] = {"leglab_Nm": ours.tolist(), "mujoco_Nm": theirs.tolist(),
                      "peak_leglab_Nm": float(ours[k]), "peak_angle_leglab_deg": float(np.degrees(angles[k])),
                      "peak_mujoco_Nm": float(theirs[j]), "peak_angle_mujoco_deg": float(np.degrees(angles[j])),
                      "rms_difference_of_mujoco_peak": float(np.sqrt(np.mean((ours - theirs) ** 2)) / abs(theirs[j])),
                      "rigid_Nm": hard.tolist(),
                      # the two causes apart: the VSB laws with a rigid tendon against MuJoCo's, then the SE alone
                      "rms_laws_of_mujoco_peak": float(np.sqrt(np.mean((hard - theirs) ** 2)) / abs(theirs[j])),
                      "rms_tendon_of_mujoco_peak": float(np.sqrt(np.mean((ours - hard) ** 2)) / abs(theirs[j])),
                      "se_stretch_at_fmax_over_lopt": 0.04 * p[2] / p[1]}
    return rows


def delays(conv, elbow, rate=-2.0):
    out = {}
    for name in conv.parameters:
        i = conv.model.actuator(name).id
        ctrl = np.zeros(conv.model.nu)
        ctrl[i] = 1.0
        sign = 1.0 if name.startswith(("BIC", "BRA")) else -1.0   # lengthen each muscle: flexors by extending
        a = np.radians(80.0)
        ours = val.prescribed(conv.model, JOINT, a, ctrl, 0.7, rate=sign * rate, hold=0.6)
        theirs = val.prescribed(elbow, JOINT, a, ctrl, 0.7, rate=sign * rate, hold=0.6)
        out[name] = {"leglab_ms": 1e3 * val.force_delay(ours, i, 0.6), "mujoco_ms": 1e3 * val.force_delay(theirs, i, 0.6),
                     "energy": val.energy_balance(conv, ours, name)}
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/myosuite_elbow")
    args = ap.parse_args()
    t0 = time.perf_counter()
    elbow = mujoco.MjModel.from_xml_path(str(myosuite.path()))
    conv = muscles.compliant(myosuite.path())
    angles = np.radians(np.linspace(0.0, 130.0, 27))
    rigid = muscles.compliant(myosuite.path(), tendon="rigid")
    rows = moments_table(conv, rigid, elbow, angles)
    dl = delays(conv, elbow)
    speed = val.step_costs({"converted_native_us": conv.model, "mujoco_us": elbow}, 0.5)
    speed["converted_python_us"] = val.step_costs({"m": conv.model}, 0.5, steps=500, repeats=2, backend="python")["m"]
    speed["ratio_native"] = speed["converted_native_us"] / speed["mujoco_us"]
    legs = myosuite.legs_spec()
    names = [n for n in muscles.muscle_actuators(legs) if not n.startswith("glmax3")]
    legs_conv = muscles.compliant(legs, muscles=names, timestep=5e-4).model
    legs_orig = myosuite.legs_model(timestep=5e-4)
    speed.update({f"legs_{k}": v for k, v in val.step_costs({"converted_native_us": legs_conv, "mujoco_us": legs_orig}, 0.3,
                                                         steps=1000, repeats=5).items()})
    speed["legs_ratio_native"] = speed["legs_converted_native_us"] / speed["legs_mujoco_us"]
    doc = {"model": myosuite.ELBOW, "mujoco": mujoco.__version__, "timestep_s": elbow.opt.timestep,
           "integrator": int(elbow.opt.integrator), "angles_deg": np.degrees(angles).tolist(),
           "parameters": {k: dict(zip(("f_max_N", "l_opt_m", "l_se0_m"), v)) for k, v in conv.parameters.items()},
           "moments": rows, "stretch_delay": dl, "speed": speed}
    doc["seconds"] = time.perf_counter() - t0
    io.write_json(args.out + ".json", doc)
    from leglab.outputs.figures.muscles import moment_angle_figure
    moment_angle_figure(np.degrees(angles), {k: (r["leglab_Nm"], r["mujoco_Nm"]) for k, r in rows.items()},
                        args.out + ".png", title="MyoSuite elbow: each muscle alone at full excitation, elbow held")
    io.write_text(args.out + ".md", markdown(doc))
    print(f"wrote {args.out}.json/.md/.png in {doc['seconds']:.0f} s; speed ratio {speed['ratio_native']:.2f}")


def markdown(doc):
    md = ["# MyoSuite's elbow with leglab's compliant-tendon muscle (issue 34)", "",
          "Generated by `python scripts/myosuite_study.py` (values in docs/myosuite_elbow.json, curves in "
          "docs/myosuite_elbow.png).  `leglab.muscles.compliant` converts the six `<muscle>` actuators of "
          f"MyoSuite's `{doc['model']}` (myo-sim 0.2.4, MuJoCo {doc['mujoco']}; its own timestep "
          f"{doc['timestep_s'] * 1e3:g} ms and Euler integrator for both models) by the rule of docs/provenance.md: "
          "F_MAX = F0, l_CE,OPT = L0, L_SE,0 = LT from MuJoCo's lengthrange and range, VSB constants (casius2013), "
          "SE strain 0.04 at F_MAX.", "",
          "## Isometric moment at full excitation, each muscle alone, elbow held", "",
          "| muscle | F_MAX (N) | l_opt (cm) | L_SE,0 (cm) | SE stretch at F_MAX / l_opt | peak leglab (N m at deg) | "
          "peak MuJoCo (N m at deg) | RMS difference / MuJoCo peak | of it: laws (rigid VSB vs MuJoCo) | of it: "
          "tendon (SE vs rigid VSB) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in doc["moments"].items():
        p = doc["parameters"][name]
        md.append(f"| {name} | {p['f_max_N']:.0f} | {p['l_opt_m'] * 100:.2f} | {p['l_se0_m'] * 100:.2f} | "
                  f"{r['se_stretch_at_fmax_over_lopt'] * 100:.1f} % | {r['peak_leglab_Nm']:.2f} at "
                  f"{r['peak_angle_leglab_deg']:.0f} | {r['peak_mujoco_Nm']:.2f} at {r['peak_angle_mujoco_deg']:.0f} | "
                  f"{r['rms_difference_of_mujoco_peak'] * 100:.1f} % | {r['rms_laws_of_mujoco_peak'] * 100:.1f} % | "
                  f"{r['rms_tendon_of_mujoco_peak'] * 100:.1f} % |")
    md += ["", "The last two columns split the difference by running the same VSB laws with `tendon=\"rigid\"` "
           "(l_CE = l_MTC − L_SE,0): the rigid VSB muscle against MuJoCo's isolates the laws, the compliant against the "
           "rigid VSB muscle the tendon (RMS differences do not add; each is measured).", "",
           "Why they differ: (1) the force-length curves: VSB's parabola of half-width 0.56 l_opt (zero below "
           "0.44 and above 1.56 l_opt) against MuJoCo's piecewise quadratic between `lmin` and `lmax` (MyoSuite: "
           "about 0.42 and 1.9 of L0), so on the curve's flanks the two part; (2) the PE: VSB's quadratic from 1.5 "
           "l_opt (0.5 F_MAX at 1.56) against MuJoCo's `fpmax` from L0; (3) the tendon: at F_MAX the SE stretches "
           "by the column above, which shortens leglab's fibre by as much and moves its working point down the "
           "curve, where MuJoCo's rigid tendon keeps it; (4) Hatze's active state q < 1 at full stimulation "
           "depends on l_CE (VSB §6), MuJoCo's activation reaches 1.", "",
           "## Stretch at full excitation: the SE's delay of force", "",
           "At 80°, after 0.6 s of full excitation, the elbow turns at 2 rad/s so that the muscle lengthens; "
           "the delay is the time until the force has made half of its change over the next 20 ms (a rigid "
           "tendon's force-velocity jump comes at the onset: 0 ms).  The energy columns are leglab's bookkeeping "
           "over the whole run: work done on the MTC = CE + PE work + the SE's change of stored energy.", "",
           "| muscle | delay leglab (ms) | delay MuJoCo (ms) | work on MTC (J) | fibre work (J) | ΔE_SE (J) | "
           "residual (J) |", "|---|---|---|---|---|---|---|"]
    for name, r in doc["stretch_delay"].items():
        e = r["energy"]
        md.append(f"| {name} | {r['leglab_ms']:.0f} | {r['mujoco_ms']:.0f} | {e['work_on_mtc_J']:.3f} | "
                  f"{e['fibre_work_J']:.3f} | {e['se_energy_change_J']:.3f} | {e['residual_J']:.1e} |")
    s = doc["speed"]
    md += ["", "## Speed", "",
           "µs per `mj_step` on the same steps (constant excitation 0.5, median of 5 × 4000 steps, the models "
           f"interleaved, this 2-core "
           f"machine): converted, native callbacks {s['converted_native_us']:.1f}; converted, Python callbacks "
           f"{s['converted_python_us']:.0f}; MuJoCo's own muscles {s['mujoco_us']:.1f}: ratio "
           f"**{s['ratio_native']:.2f}×** (target ≤ 1.5×).  MyoSuite's legs (78 of 80 muscles converted, both "
           f"at 0.5 ms, excitation 0.3, 5 × 1000 steps): converted {s['legs_converted_native_us']:.0f}, MuJoCo's "
           f"{s['legs_mujoco_us']:.0f}: **{s['legs_ratio_native']:.2f}×**.  The legs need the shorter step: at "
           "MyoSuite's 2 ms the short, stiff SEs of glmin1-3 diverge (tests/test_muscles.py), and glmax3's own "
           "lengthrange and range give it a negative rigid tendon length (LT = -0.26 m), so it stays MuJoCo's.", ""]
    return "\n".join(md)


if __name__ == "__main__":
    main()
