"""Analyses of results (``analysis``) and the thesis studies: time step, touch-down sensitivity, ``reproduce``.
"""
