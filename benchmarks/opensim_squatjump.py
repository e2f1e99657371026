"""The OpenSim 4.6 squat jumper of docs/sources.md, OpenSim comparison (same segments, six Millard2012 muscles with
elastic tendons, 2-3 point paths, VSB joint limits, the Casius switch times), for leglab's benchmarks.

Needs ``pip install opensim`` (4.6); not a leglab dependency.
"""
from __future__ import annotations

import math
import time

import numpy as np

from leglab.physics import params

PATHS = {  # body: (x, y) in the segment frame, fitted to the VSB §3 length polynomials
    "SOL": [("shank", 0.2702, -0.0196), ("foot", 0.2063, 0.0316)],
    "GAS": [("thigh", 0.0122, 0.0144), ("shank", 0.0492, 0.0000), ("foot", 0.2100, -0.0199)],
    "VAS": [("thigh", 0.1163, 0.1398), ("thigh", -0.0486, 0.0089), ("shank", 0.4094, 0.0089)],
    "RF": [("hat", 0.0248, -0.0548), ("thigh", 0.3277, 0.0000), ("shank", 0.5068, 0.0111)],
    "GLM": [("hat", -0.1762, 0.2087), ("hat", -0.0691, -0.0234), ("thigh", 0.4148, -0.0199)],
    "HAM": [("hat", -0.0904, -0.0008), ("thigh", 0.3947, 0.0037), ("shank", 0.4373, 0.0235)],
}
LIMITS = {"toe": (0.0, 2.7, 3000.0, 0.0), "ankle": (-2.2, -0.1, 100.0, 20.0), "knee": (0.2, 2.7, 1000.0, 40.0),
          "hip": (-3.0, -0.1, 1000.0, 40.0)}


def build(onsets=None):
    import opensim as osim
    # OpenSim writes opensim.log into the working directory by default; keep the log out of the checkout
    osim.Logger.removeFileSink()
    seg = params.SEGMENT_SETS[1]
    model = osim.Model()
    model.setGravity(osim.Vec3(0, -params.GRAVITY, 0))
    bodies = {}
    for k, name in enumerate(params.SEGMENTS):
        b = osim.Body(name, seg.mass[k], osim.Vec3(seg.com[k], 0, 0), osim.Inertia(*([seg.inertia[k]] * 3)))
        model.addBody(b)
        bodies[name] = b
    parent = model.getGround()
    offset = 0.0
    theta = params.POSTURES["A"]
    for k, (jname, bname) in enumerate(zip(params.JOINTS, params.SEGMENTS)):
        j = osim.PinJoint(jname, parent, osim.Vec3(offset, 0, 0), osim.Vec3(0), bodies[bname], osim.Vec3(0),
                          osim.Vec3(0))
        c = j.updCoordinate()
        c.setName(jname)
        c.setRangeMin(-2 * math.pi), c.setRangeMax(2 * math.pi)
        c.setDefaultValue(theta[k])
        model.addJoint(j)
        parent, offset = bodies[bname], seg.length[k]
    onsets = onsets or params.REFERENCE_INPUTS["casius2013"].onsets
    ctrl = osim.PrescribedController()
    for name in params.MUSCLES:
        f_max, l_opt, l_slack = params.MUSCLE_TABLE[name]
        m = osim.Millard2012EquilibriumMuscle(name, f_max, l_opt, l_slack, 0.0)
        m.set_ignore_tendon_compliance(False)
        m.set_max_contraction_velocity(params.VARIANTS["casius2013"].b_rel / params.VARIANTS["casius2013"].a_rel)
        m.set_default_activation(0.05)
        m.upd_TendonForceLengthCurve().set_strain_at_one_norm_force(0.04)
        for i, (body, x, y) in enumerate(PATHS[name]):
            m.addNewPathPoint(f"{name}_p{i}", bodies[body], osim.Vec3(x, y, 0))
        model.addForce(m)
        ctrl.addActuator(m)
        t_on = onsets[name]
        ctrl.prescribeControlForActuator(name, osim.StepFunction(t_on, t_on + 0.002, 0.05, 1.0))
    model.addController(ctrl)
    for jname, (lo, hi, k, b) in LIMITS.items():
        per_deg = math.pi / 180.0
        model.addForce(osim.CoordinateLimitForce(jname, math.degrees(hi), k * per_deg, math.degrees(lo), k * per_deg,
                                                 b * per_deg, 1.0))
    return model


def run(accuracy=1e-3, t_end=0.3, sample=None):
    """(wall time of Manager.integrate in s, COM (x, y) at t_end, samples [(t, com_y)] if ``sample``)."""
    import opensim as osim
    model = build()
    state = model.initSystem()
    model.equilibrateMuscles(state)
    mgr = osim.Manager(model)
    mgr.setIntegratorMethod(osim.Manager.IntegratorMethod_RungeKuttaMerson)
    mgr.setIntegratorAccuracy(accuracy)
    s = osim.State(state)
    s.setTime(0)
    mgr.initialize(s)
    samples = []
    t0 = time.perf_counter()
    if sample:
        for t in np.arange(sample, t_end + 1e-12, sample):
            st = mgr.integrate(float(t))
            model.realizePosition(st)
            samples.append((float(t), model.calcMassCenterPosition(st).get(1)))
        final = st
    else:
        final = mgr.integrate(t_end)
    wall = time.perf_counter() - t0
    model.realizeVelocity(final)
    com = model.calcMassCenterPosition(final)
    return wall, (com.get(0), com.get(1)), samples
