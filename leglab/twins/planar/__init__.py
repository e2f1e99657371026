"""A compiled planar twin of the thesis ch. V long jumper: its independent check and a fast optimiser.

The equations of motion are written without MuJoCo (:mod:`~leglab.twins.planar.kinematics`); joint limits are
MuJoCo's soft constraints (:mod:`~leglab.twins.planar.limits`), so limit-bound jumps compare too; forces, RK4 and
the jump loop are :mod:`~leglab.twins.planar.integration`; :mod:`~leglab.twins.planar.population` steps many jumps
together (the jump as the inner, lane dimension, the same bits); :mod:`~leglab.twins.planar.twin` builds the arrays from
the long jumper's MuJoCo-free inputs (:mod:`leglab.physics.longjumper`) and runs one or many jumps.  Take-off and
distance follow :mod:`leglab.physics.takeoff` and ch. IV Eq. A10, as the MuJoCo runs.
"""
from leglab.twins.planar.integration import DIVERGED, NACT, NMUS, NO_TAKEOFF, TOOK_OFF
from leglab.twins.planar.kinematics import NB, com_state, dynamics, mass_matrix_and_bias
from leglab.twins.planar.twin import PlanarResult, PlanarTwin, simulate, twin

__all__ = ["DIVERGED", "NACT", "NB", "NMUS", "NO_TAKEOFF", "TOOK_OFF", "PlanarResult", "PlanarTwin", "com_state",
           "dynamics", "mass_matrix_and_bias", "simulate", "twin"]
