"""Cause isolation for the ch. IV misses (issue 31): every missed ch. IV number recomputed with one ingredient changed.

The ingredients are the model's only calibrated constant (the patella moment arm r, calibrated to the printed 6.3 m,
whose band [6.25, 6.35] m gives two more calibrations), leglab's one free choice in the muscle (the PE slack length,
1.4 ℓ_f; r recalibrated with each), the readings the text allows (tendon "compliance" as a scaled strain, leglab's,
or as a scaled tangent modulus c3 of Appendix 2 with ε_c fixed; the Fig. 2 case's v0y = −0.4 m/s against the studies'
v0y = 0; the sensitivities' reference at the Fig. 2 angle of attack or at each case's own best angle) and the
integration tolerance.  :func:`ch4_causes` returns, per miss, the thesis's band, leglab's value and the value under
each ingredient, and which ingredients move the value into the band.  ``scripts/cause_study.py`` writes
docs/causes.md and docs/causes.json; docs/discussion.md reads them.
"""
from __future__ import annotations

import math

import numpy as np

#: the printed 6.3 m of ch. IV Fig. 2 and its band (half a unit of the last digit)
CALIBRATION = (6.25, 6.30, 6.35)
#: angle grids (deg) of the optimum searches, 1° apart, reaching the ranges the text names (α0 < 90°)
GRID_RL = np.arange(50.0, 80.1, 1.0)
GRID_STEEP = np.arange(55.0, 88.1, 1.0)
GRID_SPEED = np.arange(55.0, 80.1, 1.0)
SPEEDS_LOSS = (6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0)


def variants() -> dict:
    """Name -> (overrides of the Fig. 2 case, options) for each ingredient; r is recalibrated to 6.3 m where the
    ingredient changes the Fig. 2 case (the calibration belongs to the model)."""
    from leglab.analytic import twoseg as tw
    out = {"leglab (r for 6.30 m, PE slack 1.4 ℓ_f, tendon strain scaled)": ({}, {})}
    for target in (CALIBRATION[0], CALIBRATION[2]):
        out[f"r calibrated to {target:.2f} m"] = ({"moment_arm": tw.calibrate_moment_arm(target)}, {})
    for slack in (1.2, 1.6):
        out[f"PE slack {slack} ℓ_f (r recalibrated)"] = (
            {"pe_slack": slack, "moment_arm": tw.calibrate_moment_arm(6.3, pe_slack=slack)}, {})
    out["tendon compliance as the tangent modulus c3 (ε_c fixed)"] = ({}, {"modulus": True})
    out["Fig. 2 case with v0y = 0 (r recalibrated)"] = ({"v0y": 0.0, "moment_arm": tw.calibrate_moment_arm(6.3, v0y=0.0)},
                                                      {})
    out["integration rtol 1e-6 (leglab: 1e-8 to 1e-10)"] = ({}, {"rtol": 1e-6})
    out["sensitivities at each case's own best angle"] = ({}, {"reoptimise": True})
    return out


def _simulate(fx: dict, opt: dict, **kw):
    """One two-segment jump with the variant's overrides ``fx`` and options ``opt`` (``modulus``: tendon compliance
    as 1 / c3; ``rtol``)."""
    from leglab.analytic import twoseg as tw
    p = dict(fx, **kw)
    rtol = opt.get("rtol", 1e-8)
    if opt.get("modulus"):
        p["compliance_reading"] = "modulus"
    return tw.simulate(rtol=rtol, atol=rtol * 1e-2, **p)


def _best(fx, opt, alphas, **kw):
    """(best angle, its distance, its result) over ``alphas``; Nones without a take-off."""
    runs = [(float(a), _simulate(fx, opt, alpha0_deg=float(a), **kw)) for a in alphas]
    runs = [(a, r) for a, r in runs if r.distance is not None]
    if not runs:
        return None, None, None
    a, r = max(runs, key=lambda ar: ar[1].distance)
    return a, float(r.distance), r


def misses(fx: dict, opt: dict) -> dict:
    """Every missed ch. IV value (the scorecard's definitions, leglab.studies.chapters.ch4) under one variant."""
    from leglab.studies.chapters.ch4 import SENSITIVITY, THICK_TENDONS
    out = {}
    if opt.get("reoptimise"):
        a0, d0, _ = _best(fx, opt, GRID_SPEED)
    else:
        a0, d0 = None, _simulate(fx, opt).distance
    for label, kw, stated in SENSITIVITY:
        d = _best(fx, opt, GRID_SPEED, **kw)[1] if a0 is not None else _simulate(fx, opt, **kw).distance
        change = None if d is None or d0 is None else 100 * (d / d0 - 1)
        out[f"distance change, {label} (%)"] = None if change is None else (
            abs(change) if stated.form == "inequality" else change)
    base = _simulate(fx, opt)
    ref = _best(fx, opt, GRID_SPEED)[2] if opt.get("reoptimise") else base
    for knee in (160.0, 150.0):
        r = _best(fx, opt, GRID_SPEED, knee0_deg=knee)[2] if opt.get("reoptimise") else _simulate(fx, opt,
                                                                                                   knee0_deg=knee)
        ok = r is not None and ref is not None and r.distance is not None and ref.distance is not None
        out[f"φ0 = {knee:g}°: distance change (cm)"] = 100 * (r.distance - ref.distance) if ok else None
        out[f"φ0 = {knee:g}°: take-off angle change (°)"] = r.takeoff_angle_deg - ref.takeoff_angle_deg if ok else None
        out[f"φ0 = {knee:g}°: energy change (% points)"] = 100 * (r.energy_ratio - ref.energy_ratio) if ok else None
    for rl in (0.01, 0.15):
        out[f"R_ℓ = {100 * rl:g} %: best distance (m)"] = _best(fx, opt, GRID_RL, v0y=0.0, fibre_ratio=rl)[1]
    thick = [_best(fx, opt, GRID_STEEP, v0y=0.0, area_ratio=ra)[0] for ra in THICK_TENDONS]
    out["R_A = 10, 20, 25: smallest best angle (°)"] = None if None in thick else min(thick)
    out["4 m/s: best angle (°)"] = _best(fx, opt, GRID_STEEP, v0y=0.0, v0x=4.0)[0]
    out["5 m/s: best angle (°)"] = _best(fx, opt, GRID_STEEP, v0y=0.0, v0x=5.0)[0]
    gains = []
    for v in SPEEDS_LOSS:
        r = _best(fx, opt, GRID_SPEED, v0y=0.0, v0x=v)[2]
        gains.append(None if r is None else 100 * (r.energy_ratio - 1))
    out["6–12 m/s: largest energy change at the optimum (%)"] = None if None in gains else max(gains)
    v = base.v_ce
    lengthening = np.flatnonzero(v > 0)
    out["Fig. 2B: fibres start lengthening (ms)"] = float(base.t[lengthening[0]] * 1e3) if lengthening.size else None
    return out


#: the thesis's band of each miss (leglab.studies.scoring's rule applied to the statement's words)
def bands() -> dict:
    from leglab.studies.chapters.ch4 import KNEE_ANGLE, SENSITIVITY
    from leglab.studies.scoring import about, above, below, printed
    out = {}
    for label, _, stated in SENSITIVITY:
        out[f"distance change, {label} (%)"] = stated
    for knee, (dd, da, de) in KNEE_ANGLE.items():
        out[f"φ0 = {knee:g}°: distance change (cm)"] = printed(dd)
        out[f"φ0 = {knee:g}°: take-off angle change (°)"] = printed(da)
        out[f"φ0 = {knee:g}°: energy change (% points)"] = printed(de)
    out["R_ℓ = 1 %: best distance (m)"] = above(9.0, "more than 9 m")
    out["R_ℓ = 15 %: best distance (m)"] = printed("6.7")
    out["R_A = 10, 20, 25: smallest best angle (°)"] = above(70.0, "more than 70°")
    out["4 m/s: best angle (°)"] = above(70.0, "steeper than 70°")
    out["5 m/s: best angle (°)"] = above(70.0, "steeper than 70°")
    out["6–12 m/s: largest energy change at the optimum (%)"] = below(0.0, "a net loss of energy")
    out["Fig. 2B: fibres start lengthening (ms)"] = about(10.0, "approximately 10 ms")
    return out


def _run(item):
    name, (fx, opt) = item
    return name, misses(fx, opt)


def ch4_causes(workers: int | None = None) -> dict:
    """{"variants": [names], "rows": [{miss, band, lo, hi, values: {variant: value}, inside: [variants in band]}]}:
    the ch. IV cause-isolation table (about 2 minutes on 2 cores)."""
    from leglab.studies.scoring import verdict
    from leglab.util.parallel import executor_context, pmap
    vs = variants()
    with executor_context("process", workers) as pool:
        results = dict(pmap(_run, list(vs.items()), pool))
    rows = []
    for miss, stated in bands().items():
        values = {name: results[name][miss] for name in vs}
        inside = [n for n, x in values.items() if x is not None and verdict(x, stated.lo, stated.hi) == "reproduced"]
        finite = (lambda x: x if math.isfinite(x) else None)
        rows.append({"miss": miss, "band": stated.text, "lo": finite(stated.lo), "hi": finite(stated.hi),
                     "values": values, "inside": inside})
    return {"variants": list(vs), "rows": rows}
