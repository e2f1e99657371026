"""Contact and soft-tissue force laws shared by every model that needs them (thesis ch. II, ch. V).

* Ball of the foot (thesis ch. V Eq. 1a,b): F_Y = -d_Y (sgn(dy) + v_Y) |dy|^3 for dy < 0,
  F_X = -d_X dx |dy|^3 while F_Y > 0; v_Y is the vertical ball velocity divided by 1 m/s.
  leglab's horizontal law (deviation D1) is a spring-damper from an anchor on the ground, bounded by a
  friction cone |F_X| <= mu F_Y; while the bound holds the ball slips and the anchor follows it
  (an elasto-plastic friction law; the anchor is a state of the model, docs/provenance.md).
* Heel pad (leglab; the thesis's heel is a fixation of the foot angle, ch. V Methods): a nonlinear,
  damped compression law of the Eq. 1a form, F_H = d_H (1 + v_H / v_unit) delta^n for delta > 0
  (thesis ch. III: "deformations of about 1 cm ... highly nonlinear force-displacement characteristic
  of the human heel pad", Denoth 1986).
* Visco-elastic coupling of a wobbling mass (thesis ch. II Eqs. 6, 9):
  F = -(c sgn(d) + d' v) |d|^nu, the same law in every direction (ch. II: c_q = c_s, d_q = d_s).

Scalar numba kernels; every argument in SI units.
"""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def _sgn(x):
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0


@njit(cache=True)
def ball_contact_force(dx, vx, dy, vy, d_x, d_y, exponent, v_unit, x_exponent, x_tau):
    """(F_X, F_Y) in N on the foot at the ball; dx, dy from the touch-down point, dy < 0 below ground.

    F_X = -d_X (dx + x_tau v_X) |dy|^x_exponent.  The thesis prints x_exponent = 3 and no damping
    (x_tau = 0); docs/provenance.md (deviation D1) explains why leglab defaults to 1 and 4 ms.

    The law as printed pulls (F_Y < 0) when the ball rises faster than v_unit while still below
    ground; contact cannot pull, so F_Y is floored at 0 there and F_X vanishes with it.
    """
    if dy >= 0.0:
        return 0.0, 0.0
    depth = abs(dy) ** exponent
    fy = -d_y * (_sgn(dy) + vy / v_unit) * depth
    if fy <= 0.0:
        return 0.0, 0.0
    return -d_x * (dx + x_tau * vx) * abs(dy) ** x_exponent, fy


#: relaxation time (s) of the slipping tangential spring when the law has no damping (x_tau = 0)
SLIP_TAU_MIN = 1e-3


@njit(cache=True)
def ball_friction_force(fx_trial, fy, dx, anchor, vx, dy, d_x, x_exponent, x_tau, mu):
    """(F_X, anchor rate) of the friction-limited ball: the spring-damper force ``fx_trial`` of
    :func:`ball_contact_force` (measured from the ``anchor``) bounded by |F_X| <= mu F_Y (mu < 0: unbounded).

    Sticking (|fx_trial| <= mu F_Y): F_X = fx_trial and the anchor rests.  Slipping: F_X = +-mu F_Y and the
    spring's elastic stretch s = dx - anchor relaxes so that -k (s + tau s') = F_X, k = d_X |dy|^x_exponent:
    s' = (-F_X / k - s) / tau, anchor' = v_X - s'.  At the switch s' = v_X, so the anchor rate is continuous.
    """
    if mu < 0.0 or fy <= 0.0:
        return fx_trial, 0.0
    cap = mu * fy
    if -cap <= fx_trial <= cap:
        return fx_trial, 0.0
    fx = cap if fx_trial > 0.0 else -cap
    k = d_x * abs(dy) ** x_exponent
    tau = x_tau if x_tau > SLIP_TAU_MIN else SLIP_TAU_MIN
    s_dot = (-fx / k - (dx - anchor)) / tau
    return fx, vx - s_dot


@njit(cache=True)
def heel_pad_force(depth, rate, d_h, exponent, v_unit):
    """Upward force (N) of the heel pad compressed by ``depth`` (m, > 0) at ``rate`` (m/s, > 0 compressing).

    F_H = d_H (1 + rate / v_unit) depth^n, the form of thesis ch. V Eq. 1a; zero for depth <= 0 and floored
    at 0 (a pad cannot pull), so the force is continuous through loading and release.
    """
    if depth <= 0.0:
        return 0.0
    f = d_h * (1.0 + rate / v_unit) * depth ** exponent
    return f if f > 0.0 else 0.0


@njit(cache=True)
def coupling_force(delta, rate, c, d, nu):
    """Nonlinear visco-elastic coupling force (N) for displacement ``delta`` (m) and its rate (m/s)."""
    return -(c * _sgn(delta) + d * rate) * abs(delta) ** nu


def coupling_energy(delta, c, nu):
    """Elastic energy (J) of the coupling's spring part, c |delta|^(nu+1) / (nu + 1)."""
    return c * abs(delta) ** (nu + 1) / (nu + 1)


__all__ = ["ball_contact_force", "ball_friction_force", "heel_pad_force", "coupling_force", "coupling_energy", "math"]
