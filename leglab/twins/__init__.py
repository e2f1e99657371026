"""The MuJoCo models written again without MuJoCo: the scipy chain and squat-jump ODE, the long jumper's
compiled planar twin.  Independent checks, and the fast search.
"""
