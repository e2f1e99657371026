"""Planar open chain of rigid segments pinned at its base (the toe), written out by hand.

This is leglab's independent (non-MuJoCo) description of the VSB skeleton (VSB §1, §2, §8): the
Lagrange equations in absolute segment angles phi, M(phi) phi'' + C(phi, phi') = Q, with the joint
torques T_j mapped by Q_k = T_k - T_{k+1} (VSB §1).  Used by the static equilibrium and by the
scipy reference integration (``leglab.twins.squatjump_ode``) that checks the MuJoCo model.
"""
from __future__ import annotations

import numpy as np

from leglab.physics.params import GRAVITY, SegmentSet


class Chain:
    """Segment set as arrays, with kinematics and dynamics in absolute angles."""

    def __init__(self, seg: SegmentSet, gravity: float = GRAVITY):
        self.length = np.asarray(seg.length, float)
        self.com = np.asarray(seg.com, float)
        self.mass = np.asarray(seg.mass, float)
        self.inertia = np.asarray(seg.inertia, float)
        self.g = gravity
        n = self.n = len(self.mass)
        # c[i, k]: lever of segment angle k on COM of segment i (L_k for k < i, d_i for k = i)
        c = np.zeros((n, n))
        for i in range(n):
            c[i, :i] = self.length[:i]
            c[i, i] = self.com[i]
        self.c = c
        self.a = np.einsum("i,ik,il->kl", self.mass, c, c)  # sum_i m_i c_ik c_il

    @property
    def total_mass(self) -> float:
        return float(self.mass.sum())

    @staticmethod
    def absolute(theta):
        """Absolute segment angles from joint angles (VSB §1)."""
        return np.cumsum(theta, axis=-1)

    def joint_positions(self, phi):
        """Toe, ankle, knee, hip and segment-end positions (n+1, 2) relative to the toe."""
        steps = self.length[:, None] * np.stack([np.cos(phi), np.sin(phi)], axis=1)
        return np.vstack([np.zeros(2), np.cumsum(steps, axis=0)])

    def com_position(self, phi):
        cos, sin = np.cos(phi), np.sin(phi)
        x = self.c @ cos
        y = self.c @ sin
        return np.array([self.mass @ x, self.mass @ y]) / self.total_mass

    def com_velocity(self, phi, dphi):
        vx = self.c @ (-np.sin(phi) * dphi)
        vy = self.c @ (np.cos(phi) * dphi)
        return np.array([self.mass @ vx, self.mass @ vy]) / self.total_mass

    def mass_matrix(self, phi):
        return self.a * np.cos(phi[:, None] - phi[None, :]) + np.diag(self.inertia)

    def velocity_terms(self, phi, dphi):
        """C_k = -sum_l A_kl sin(phi_l - phi_k) dphi_l^2."""
        return -(self.a * np.sin(phi[None, :] - phi[:, None])) @ (dphi * dphi)

    def gravity_forces(self, phi):
        """Generalised gravity forces on the absolute angles."""
        return -self.g * (self.mass @ self.c) * np.cos(phi)

    def joint_gravity_torques(self, theta):
        """Gravity generalised forces on the joint angles theta_j (= sum_{k >= j} Q_phi_k)."""
        q = self.gravity_forces(self.absolute(theta))
        return np.cumsum(q[::-1])[::-1]

    @staticmethod
    def absolute_forces(joint_torques):
        """Q_k = T_k - T_{k+1} (VSB §1)."""
        t = np.asarray(joint_torques, float)
        return t - np.append(t[1:], 0.0)

    def base_coupling(self, phi):
        """B (n, 2): generalised force on phi per unit base acceleration, B_k = sum_i m_i dp_i/dphi_k."""
        s = self.mass @ self.c
        return np.column_stack([-s * np.sin(phi), s * np.cos(phi)])

    def accelerations(self, phi, dphi, joint_torques, base_acc=(0.0, 0.0), gravity=True):
        """phi'' of the chain whose base (toe / ball) accelerates with ``base_acc`` (default pinned)."""
        q = self.absolute_forces(joint_torques) - self.velocity_terms(phi, dphi)
        if gravity:
            q = q + self.gravity_forces(phi)
        q = q - self.base_coupling(phi) @ np.asarray(base_acc, float)
        return np.linalg.solve(self.mass_matrix(phi), q)

    def base_reaction(self, phi, dphi, ddphi, base_acc=(0.0, 0.0), gravity=True):
        """Force (x, y) of the ground on the base: sum_i m_i a_i - M g."""
        cos, sin = np.cos(phi), np.sin(phi)
        ax = self.c @ (-sin * ddphi - cos * dphi ** 2)
        ay = self.c @ (cos * ddphi - sin * dphi ** 2)
        f = np.array([self.mass @ ax, self.mass @ ay]) + self.total_mass * np.asarray(base_acc, float)
        if gravity:
            f[1] += self.total_mass * self.g
        return f
