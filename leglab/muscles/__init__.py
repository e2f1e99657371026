"""leglab's compliant-tendon Hill muscle in any MuJoCo model: convert the ``<muscle>`` actuators of an MJCF
(e.g. MyoSuite's) into Van Soest & Bobbert MTCs with a series-elastic tendon (:mod:`~leglab.muscles.convert`), and
give them their resting fibre state (:func:`~leglab.muscles.convert.rest`)."""
from leglab.muscles.convert import Conversion, compliant, load, muscle_actuators, rest, write

__all__ = ["Conversion", "compliant", "load", "muscle_actuators", "rest", "write"]
