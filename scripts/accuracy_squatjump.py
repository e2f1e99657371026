"""Choose the squat jumper's time step by measured accuracy: MuJoCo (RK4, Euler) vs the scipy reference.

Usage: python scripts/accuracy_squatjump.py   (prints a markdown table; results in docs/accuracy.md)
"""
import time

import mujoco

from leglab.jumpers import squatjump
from leglab.twins import squatjump_ode as reference


def main():
    for name in ("casius2013", "wong2016"):
        kw = squatjump.reference_inputs(name)
        t0 = time.perf_counter()
        ref = reference.simulate_reference(**kw, rtol=1e-11, atol=1e-13)
        t_ref = time.perf_counter() - t0
        print(f"\n{name}: scipy DOP853 rtol 1e-11: take-off {ref.takeoff_time:.6f} s, apex {ref.apex_height:.6f} m "
              f"({t_ref:.2f} s wall, {ref.n_rhs} RHS)")
        print("| integrator | dt (ms) | take-off error (µs) | apex error (µm) | COM y at TO error (µm) | v_y error (mm/s) "
              "| wall (ms) |")
        print("|---|---|---|---|---|---|---|")
        for integ, dts in (("RK4", (2e-3, 1e-3, 5e-4, 2e-4, 1e-4)), ("Euler", (2e-4, 1e-4, 5e-5))):
            for dt in dts:
                onsets = kw["onsets"]
                jumper = squatjump.SquatJumper.make(**{k: v for k, v in kw.items() if k != "onsets"}, timestep=dt)
                run = squatjump.SquatJumpRun(jumper, onsets)
                run.model.opt.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{integ.upper()}")
                t0 = time.perf_counter()
                try:
                    r = run.run(stop_at_takeoff=True)
                except Exception as exc:
                    print(f"| {integ} | {dt * 1e3:g} | failed: {exc} |")
                    continue
                w = time.perf_counter() - t0
                print(f"| {integ} | {dt * 1e3:g} | {(r.takeoff_time - ref.takeoff_time) * 1e6:+.1f} | "
                      f"{(r.apex_height - ref.apex_height) * 1e6:+.1f} | "
                      f"{(r.takeoff_com[1] - ref.takeoff_com[1]) * 1e6:+.1f} | "
                      f"{(r.takeoff_velocity[1] - ref.takeoff_velocity[1]) * 1e3:+.3f} | {w * 1e3:.0f} |")


if __name__ == "__main__":
    main()
