"""Plain scipy integration of the squat jump, independent of MuJoCo (the check on the MJCF model).

Skeleton: :class:`leglab.physics.chain.Chain` (hand-written Lagrange equations, exact toe hinge).
Transmission: the VSB polynomials of :mod:`leglab.physics.mtc_geometry`.  Muscle law: :mod:`leglab.physics.muscle`.
Switch times are integration boundaries and take-off is an event (vertical toe reaction = 0), so
neither is rounded to a time grid.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from leglab.physics import mtc_geometry as geo
from leglab.physics import muscle as mus
from leglab.physics import params
from leglab.physics.ballistics import apex_height
from leglab.physics.chain import Chain


@dataclass
class ReferenceJump:
    takeoff_time: float | None
    takeoff_com: np.ndarray | None
    takeoff_velocity: np.ndarray | None
    apex_height: float | None
    t: np.ndarray
    com: np.ndarray
    grf: np.ndarray
    n_rhs: int


class SquatJumpODE:
    """State y = [phi (4), phi' (4), gamma (6), l_CE (6, m)] of the squat jumper in stance."""

    def __init__(self, variant="casius2013", segments=1, muscles=params.MUSCLES):
        self.chain = Chain(params.SEGMENT_SETS[segments])
        self.muscles = muscles
        const = params.VARIANTS[variant]
        self.coeffs = geo.coefficient_arrays(params.MTC_GEOMETRY, muscles)
        self.p = [mus.parameter_vector(*params.MUSCLE_TABLE[m], const) for m in muscles]
        self.n_rhs = 0

    def initial_state(self, posture, stim0, lce0_rel):
        theta = np.asarray(params.POSTURES[posture], float)
        gam = np.array([stim0[m] for m in self.muscles])
        lce = np.array([lce0_rel[m] * p[mus.P_LOPT] for m, p in zip(self.muscles, self.p)])
        return np.concatenate([self.chain.absolute(theta), np.zeros(4), gam, lce])

    def _muscles(self, y, stim):
        phi = y[:4]
        theta = np.diff(phi, prepend=0.0)
        l_mtc = geo.lengths(self.coeffs, theta)
        n = len(self.muscles)
        dgam, dlce, fse = np.empty(n), np.empty(n), np.empty(n)
        for k, p in enumerate(self.p):
            dgam[k], dlce[k], fse[k] = mus.mtc_derivatives(p, l_mtc[k], y[8 + k], y[8 + n + k], stim[k])
        return theta, dgam, dlce, fse

    def rhs(self, t, y, stim):
        self.n_rhs += 1
        phi, dphi = y[:4], y[4:8]
        theta, dgam, dlce, fse = self._muscles(y, stim)
        torques = geo.joint_torques(self.coeffs, theta, fse)
        torques[0] = 0.0  # the toe is a free hinge
        ddphi = self.chain.accelerations(phi, dphi, torques)
        return np.concatenate([dphi, ddphi, dgam, dlce])

    def reaction(self, t, y, stim):
        phi, dphi = y[:4], y[4:8]
        ddphi = self.rhs(t, y, stim)[4:8]
        return self.chain.base_reaction(phi, dphi, ddphi)


def simulate_reference(onsets, *, variant="casius2013", segments=1, posture="A", stim0, lce0, t_end=0.6,
                       rtol=1e-10, atol=1e-12, method="DOP853", max_step=np.inf) -> ReferenceJump:
    """Integrate the stance phase with ``solve_ivp`` until the vertical toe reaction reaches zero."""
    ode = SquatJumpODE(variant, segments)
    y = ode.initial_state(posture, stim0, lce0)
    on = np.array([onsets[m] for m in ode.muscles])
    s0 = np.array([stim0[m] for m in ode.muscles])
    bounds = sorted({0.0, t_end, *[float(x) for x in on if 0.0 < x < t_end]})
    ts, coms, grfs = [], [], []
    t0 = 0.0
    takeoff = None
    for t1 in bounds[1:]:
        stim = np.where(t0 >= on, 1.0, s0)

        def event(t, yy, stim=stim):
            return ode.reaction(t, yy, stim)[1]
        event.terminal, event.direction = True, -1
        sol = solve_ivp(ode.rhs, (t0, t1), y, method=method, rtol=rtol, atol=atol, args=(stim,),
                        events=event, dense_output=False, max_step=max_step)
        if not sol.success:
            raise RuntimeError(f"reference integration failed at t = {sol.t[-1]:.6f} s: {sol.message}")
        for k in range(sol.t.size):
            ts.append(sol.t[k])
            coms.append(ode.chain.com_position(sol.y[:4, k]))
            grfs.append(ode.reaction(sol.t[k], sol.y[:, k], stim))
        if sol.t_events[0].size:
            yt = sol.y_events[0][0]
            t_to = float(sol.t_events[0][0])
            com = ode.chain.com_position(yt[:4])
            vel = ode.chain.com_velocity(yt[:4], yt[4:8])
            takeoff = (t_to, com, vel)
            break
        y, t0 = sol.y[:, -1], t1
    g = ode.chain.g
    if takeoff is None:
        return ReferenceJump(None, None, None, None, np.array(ts), np.array(coms), np.array(grfs), ode.n_rhs)
    t_to, com, vel = takeoff
    return ReferenceJump(t_to, com, vel, float(apex_height(com[1], vel[1], g)),
                         np.array(ts), np.array(coms), np.array(grfs), ode.n_rhs)
