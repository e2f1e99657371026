"""The MuJoCo models on one run base (``base.JumpRun``): the VSB squat jumper, the ch. V long jumper, the ch. II
two-mass model.  A new MuJoCo model goes here (its MJCF in ``models/``).
"""
