"""MTC length-angle relations as polynomials in the joint angles (VSB §3), in numpy.

``l_MTC = sum_j a0_j + a1_j theta_j + a2_j theta_j^2`` and the moment arm ``r_j = a1_j + 2 a2_j theta_j``.
The MuJoCo models realise the same relation with fixed tendons plus the quadratic correction in
``leglab.sim.engine``; this module is the direct form used by the static equilibrium and the reference ODE.
"""
from __future__ import annotations

import numpy as np

from leglab.physics.params import JOINTS


def coefficient_arrays(geometry: dict, muscles) -> np.ndarray:
    """(3, n_muscles, n_joints) array of a0, a1, a2."""
    out = np.zeros((3, len(muscles), len(JOINTS)))
    for i, name in enumerate(muscles):
        for joint, coeffs in geometry[name].items():
            out[:, i, JOINTS.index(joint)] = coeffs
    return out


def lengths(coeffs: np.ndarray, theta) -> np.ndarray:
    a0, a1, a2 = coeffs
    th = np.asarray(theta, float)
    return (a0 + a1 * th + a2 * th * th).sum(axis=-1)


def moment_arms(coeffs: np.ndarray, theta) -> np.ndarray:
    """r_mj = d l_m / d theta_j, shape (n_muscles, n_joints)."""
    _, a1, a2 = coeffs
    return a1 + 2.0 * a2 * np.asarray(theta, float)


def joint_torques(coeffs: np.ndarray, theta, f_se) -> np.ndarray:
    """T_j = -sum_m F_SE,m r_mj (virtual work, VSB §1)."""
    return -(np.asarray(f_se, float) @ moment_arms(coeffs, theta))
