"""The thesis ch. V long jumper in MuJoCo: touch-down to take-off, optimised stimulation, jump distance.

Model (thesis ch. V Methods): stance foot, shank, thigh and one HATL segment; six Hill MTCs with the
one-leg parameters of ch. V Tab. 1 and the VSB length-angle relations; the ball of the foot on the
ground through the nonlinear force laws of ch. V Eq. 1a,b; heel contact as a unilateral limit on the
foot rotation (phi_1 fixed while the ball torque M01 is negative, released when it turns positive).
``wobbling=True`` adds soft-tissue masses to shank and thigh, coupled by the visco-elastic law of
ch. II Eqs. 6, 9 (leglab's extension, ch. V Discussion).

Stimulation (ch. V "Optimisation of STIM(t)"): one switch time per muscle, STIM 0 -> 1; a negative
value -N means the muscle is preactivated at touch-down with force N F_MAX (N_PREACT = F_TD / F_MAX)
and STIM = 1 throughout.  Distance: ch. IV Eq. A10 from the ball position at take-off.

The package in four modules along the model's pipeline: :mod:`~leglab.jumpers.longjump.model` (constants, muscle
set, contact laws, ``build_model``), :mod:`~leglab.jumpers.longjump.touchdown` (the touch-down state and the
onset-dependent muscle state), :mod:`~leglab.jumpers.longjump.onsets` (stored optima, onset files) and
:mod:`~leglab.jumpers.longjump.run` (``LongJumpRun``, ``simulate``, ``preactivation_limits``) and
:mod:`~leglab.jumpers.longjump.batch` (many jumps at once: the MuJoCo engine of the batch interface).  The jumper is
one frozen value, :class:`~leglab.physics.longjumper.LongJumper`, its stimulation (onsets) another.  Their public
names are importable from here.  The search over onsets is :mod:`leglab.optimization.longjump`.
"""
from leglab.jumpers.longjump.model import (
    BODIES,
    DEFAULT_TIMESTEP,
    DEFAULT_VARIANT,
    JOINTS,
    MODEL,
    MUSCLES,
    STABLE_TIMESTEP,
    ball_contact_law,
    ball_force,
    build_model,
    grf,
    heel_law,
    heel_moment,
    muscle_set,
    wobbling_masses,
)
from leglab.jumpers.longjump.onsets import (
    OPTIMUM_FILE,
    OPTIMUM_FILE_WOBBLING,
    OPTIMUM_KINDS,
    load_onsets,
    optimum_file,
    save_onsets,
    stored_optimum,
)
from leglab.jumpers.longjump.run import LongJumpRun, preactivation_limits, simulate
from leglab.jumpers.longjump.touchdown import (
    check_longjump_onsets,
    initial_muscle_state,
    make_touchdown,
    mtc_velocities,
    touchdown_posture,
    touchdown_velocities,
)
from leglab.physics.longjumper import BallLaw, HeelLaw, LongJumper
from leglab.physics.takeoff import MIN_CONTACT

__all__ = [
    "BODIES", "DEFAULT_TIMESTEP", "DEFAULT_VARIANT", "JOINTS", "MIN_CONTACT", "MODEL", "MUSCLES", "OPTIMUM_FILE",
    "OPTIMUM_FILE_WOBBLING", "OPTIMUM_KINDS", "STABLE_TIMESTEP", "BallLaw", "HeelLaw", "LongJumpRun", "LongJumper",
    "ball_contact_law", "ball_force", "build_model", "check_longjump_onsets", "grf", "heel_law", "heel_moment",
    "initial_muscle_state", "load_onsets", "make_touchdown", "mtc_velocities", "muscle_set", "optimum_file",
    "preactivation_limits", "save_onsets", "simulate", "stored_optimum", "touchdown_posture", "touchdown_velocities",
    "wobbling_masses",
]
