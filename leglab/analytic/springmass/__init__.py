"""Thesis ch. II: spring-mass models of the long-jump take-off, in two modules: :mod:`~leglab.analytic.springmass.model`
(the simple, lengthening and two-mass models, scipy integration) and :mod:`~leglab.analytic.springmass.studies` (the
Fig. 5 sweep, the GRF fit).  Their public names are importable from here.
"""
from leglab.analytic.springmass.model import (
    MODELS,
    REF,
    TwoMass,
    check_inputs,
    passive_momentum_share,
    reference_lengthening,
    rest_length,
    simulate,
    takeoff_scalars,
    validate_inputs,
)
from leglab.analytic.springmass.studies import (
    FIT_PARAMETERS,
    best_angle,
    fit,
    read_force_csv,
    stiffness_scan,
    sweep,
)

__all__ = [
    "FIT_PARAMETERS", "MODELS", "REF", "TwoMass", "best_angle", "check_inputs", "fit", "passive_momentum_share",
    "read_force_csv", "reference_lengthening", "rest_length", "simulate", "stiffness_scan", "sweep",
    "takeoff_scalars", "validate_inputs",
]
