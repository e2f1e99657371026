"""Stimulation search: Nelder-Mead and CMA-ES (``search``), the long jumper's objective, batch evaluation and
optimiser (``longjump``), the squat jumper's optimiser (``squatjump``).
"""
