"""Thesis ch. III: the three-segment spring leg (foot, shank, thigh with rotational springs), in three modules:
:mod:`~leglab.analytic.threeseg.statics` (geometry, torque equilibrium, shortening paths),
:mod:`~leglab.analytic.threeseg.bifurcations` (the appendix's closed forms, the working range) and
:mod:`~leglab.analytic.threeseg.hop` (the three-segment spring-mass hop, Eq. 1).  Their public names are importable
from here.
"""
from leglab.analytic.threeseg.bifurcations import (
    asymmetric_working_range,
    bifurcation_extremes,
    critical_nominal_angle,
    lambda2_crit,
    maximal_working_range,
    nominal_angle_at_bifurcation,
    solve_bifurcation,
    symmetric_bifurcation,
    symmetric_leg_length,
    symmetric_working_range,
    working_range_map,
)
from leglab.analytic.threeseg.hop import HopSetup, simulate
from leglab.analytic.threeseg.statics import (
    EQUAL,
    HUMAN,
    LegDesign,
    ShorteningPath,
    Springs,
    general_equilibrium,
    h_zero_lines,
    joint_distances,
    knee_critical_angle,
    leg_force,
    leg_force_from_torques,
    leg_length,
    q_function,
    q_gradient,
    segment_vectors,
    shortening_path,
    solve_configuration,
)

__all__ = [
    "EQUAL", "HUMAN", "HopSetup", "LegDesign", "ShorteningPath", "Springs", "asymmetric_working_range",
    "bifurcation_extremes", "critical_nominal_angle", "general_equilibrium", "h_zero_lines", "joint_distances",
    "knee_critical_angle", "lambda2_crit", "leg_force", "leg_force_from_torques", "leg_length",
    "maximal_working_range", "nominal_angle_at_bifurcation", "q_function", "q_gradient", "segment_vectors",
    "shortening_path", "simulate", "solve_bifurcation", "solve_configuration", "symmetric_bifurcation",
    "symmetric_leg_length", "symmetric_working_range", "working_range_map",
]
