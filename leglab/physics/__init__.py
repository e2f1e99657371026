"""The force laws and the published parameters, each citing its source: the Van Soest & Bobbert MTC
(``muscle``), contact laws (``contact``), MTC geometry, stimulation, the touch-down fibre state (``fibres``),
take-off and flight (``ballistics``), GRF peaks (``grf``), and every number (``params``).  A new law goes here.
"""
