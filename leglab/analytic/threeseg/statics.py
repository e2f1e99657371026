"""Thesis ch. III: the statics of the three-segment spring leg (foot, shank, thigh with rotational springs).

Inner joint angles: ankle phi12 = phi2 + pi - phi1, knee phi23 = phi2 + pi - phi3 (ch. III Fig. 1); all
angles in rad inside, degrees only where a name says ``_deg``.  Segment design (lambda1, lambda2, lambda3)
are lengths relative to the maximal leg length (sum 1).

* geometry: leg length (Eq. 3), joint distances h1, h3 to the leg axis, h = 0 lines (Eq. 12a,b)
* torques: M12 = c12 (phi12_0 - phi12)^nu, M23 = -c23 (phi23_0 - phi23)^nu (Eq. 8a,b), optional biarticular
  spring M13 = c13 dphi13 (Fig. 2D) and external ball torque M01
* equilibrium: Q function (Eq. 6), leg force (Eq. 7), shortening paths from the nominal configuration
* the bifurcation gradient (Eq. A8)

The bifurcations' closed forms and the working range are :mod:`leglab.analytic.threeseg.bifurcations`; the hop
(forward dynamics, Eq. 1) is :mod:`leglab.analytic.threeseg.hop`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, fsolve

from leglab.util.validate import number


# ---- designs and springs ------------------------------------------------------------------------
@dataclass(frozen=True)
class LegDesign:
    """Relative segment lengths (foot, shank, thigh); must be positive and sum to 1."""

    lambda1: float = 0.2
    lambda2: float = 0.4
    lambda3: float = 0.4

    def __post_init__(self):
        lams = (self.lambda1, self.lambda2, self.lambda3)
        for name, v in zip(("lambda1", "lambda2", "lambda3"), lams):
            number(name, v, 0.0, 1.0, lo_open=True, note=" (a segment's fraction of the leg length)")
        if abs(sum(lams) - 1.0) > 1e-9:
            raise ValueError(f"segment fractions sum to {sum(lams)!r}; expected lambda1 + lambda2 + lambda3 = 1")

    @classmethod
    def from_ratio(cls, foot, shank, thigh):
        """Design from segment length ratios foot:shank:thigh (each a finite number > 0, e.g. 2:5:5)."""
        foot, shank, thigh = (number(f"{n} ratio", v, 0.0, 1e6, lo_open=True)
                              for n, v in (("foot", foot), ("shank", shank), ("thigh", thigh)))
        s = foot + shank + thigh
        return cls(foot / s, shank / s, thigh / s)

    @property
    def lengths(self):
        return np.array([self.lambda1, self.lambda2, self.lambda3])

    @property
    def r_lambda(self):
        return self.lambda1 / self.lambda3


HUMAN = LegDesign.from_ratio(2, 5, 5)   # ch. III: human-like 2:5:5
EQUAL = LegDesign.from_ratio(1, 1, 1)


@dataclass(frozen=True)
class Springs:
    """Rotational springs (Eq. 8a,b): nominal angles (rad), stiffness ratio R_C = c12/c23, exponent nu.

    ``c23`` is the knee stiffness in N m/rad^nu, one convention everywhere: the statics use the unit springs
    (c23 = 1, the default: torques, forces and energies per unit c23, as ch. III plots them), the hop the leg's
    real stiffness (:class:`leglab.analytic.threeseg.hop.HopSetup`).  ``c13`` (relative to c23) adds the
    biarticular spring M13 = c13 dphi13, dphi13 = dphi12 - dphi23 (Fig. 2D: extends the ankle, flexes the knee);
    ``m01`` is a constant external torque at the ball.
    """

    phi12_0: float
    phi23_0: float
    r_c: float = 0.4
    nu: float = 1.0
    c13: float = 0.0
    m01: float = 0.0
    c23: float = 1.0

    def __post_init__(self):
        for name, v in (("phi12_0 (rad)", self.phi12_0), ("phi23_0 (rad)", self.phi23_0)):
            number(name, v, 0.0, math.pi, lo_open=True, hi_open=True, note=" (0 to 180 deg)")
        number("nu (torque exponent)", self.nu, 0.0, None, lo_open=True)
        number("r_c (stiffness ratio)", self.r_c, 0.0, None, lo_open=True)
        number("c13", self.c13, 0.0, None)
        number("c23 (N m/rad^nu)", self.c23, 0.0, None, lo_open=True)

    @classmethod
    def symmetric(cls, design: LegDesign, phi0_deg: float, nu: float = 1.0, **kw):
        """Equal nominal angles with the stiffness equilibrium R_C = R_lambda (Eqs. 10, 11)."""
        p = math.radians(phi0_deg)
        return cls(p, p, design.r_lambda, nu, **kw)

    @property
    def c12(self):
        return self.r_c * self.c23

    def torques(self, phi12, phi23):
        """(M12, M23) (Eq. 8a,b, plus the biarticular spring); flexion beyond nominal only (phi < phi0)."""
        d12 = np.maximum(self.phi12_0 - np.asarray(phi12, float), 0.0)
        d23 = np.maximum(self.phi23_0 - np.asarray(phi23, float), 0.0)
        m12 = self.c12 * d12 ** self.nu
        m23 = -self.c23 * d23 ** self.nu
        if self.c13:
            m13 = self.c13 * self.c23 * ((self.phi12_0 - phi12) - (self.phi23_0 - phi23))
            m12, m23 = m12 + m13, m23 + m13
        return m12, m23

    def torque_derivatives(self, phi12, phi23):
        """(dM12/dphi12, dM23/dphi23)."""
        d12 = np.maximum(self.phi12_0 - np.asarray(phi12, float), 0.0)
        d23 = np.maximum(self.phi23_0 - np.asarray(phi23, float), 0.0)
        g12 = -self.nu * self.c12 * d12 ** (self.nu - 1) if self.nu != 1 else -self.c12 * np.ones_like(d12)
        g23 = self.nu * self.c23 * d23 ** (self.nu - 1) if self.nu != 1 else self.c23 * np.ones_like(d23)
        if self.c13:
            g12, g23 = g12 - self.c13 * self.c23, g23 + self.c13 * self.c23
        return g12, g23

    def energy(self, phi12, phi23):
        """Elastic energy of the springs (J per unit c23)."""
        d12 = np.maximum(self.phi12_0 - np.asarray(phi12, float), 0.0)
        d23 = np.maximum(self.phi23_0 - np.asarray(phi23, float), 0.0)
        e = self.c12 * d12 ** (self.nu + 1) / (self.nu + 1) + self.c23 * d23 ** (self.nu + 1) / (self.nu + 1)
        if self.c13:
            e = e + 0.5 * self.c13 * self.c23 * ((self.phi12_0 - phi12) - (self.phi23_0 - phi23)) ** 2
        return e


# ---- geometry -----------------------------------------------------------------------------------
def leg_length(design: LegDesign, phi12, phi23):
    """Relative leg length r / l_max (Eq. 3)."""
    l1, l2, l3 = design.lengths
    p12, p23 = np.asarray(phi12, float), np.asarray(phi23, float)
    return np.sqrt(l1 ** 2 + l2 ** 2 + l3 ** 2 - 2 * l1 * l2 * np.cos(p12) - 2 * l2 * l3 * np.cos(p23)
                   + 2 * l1 * l3 * np.cos(p12 - p23))


def segment_vectors(design: LegDesign, phi12, phi23, phi2=0.0):
    """Vectors of foot, shank, thigh (3, 2) from the ball upwards for inner angles phi12, phi23."""
    l1, l2, l3 = design.lengths
    phi1 = phi2 + math.pi - phi12
    phi3 = phi2 + math.pi - phi23
    return np.array([[l * math.cos(p), l * math.sin(p)] for l, p in ((l1, phi1), (l2, phi2), (l3, phi3))])


def _cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def joint_distances(design: LegDesign, phi12, phi23):
    """(h1, h3): signed distances of ankle and knee to the leg axis, h_i = (l_i x r_hat)_z (Eqs. 4a,b)."""
    v = segment_vectors(design, phi12, phi23)
    r = v.sum(axis=0)
    rh = r / np.hypot(*r)
    return _cross(v[0], rh), _cross(v[2], rh)


def h_zero_lines(design: LegDesign, phi12):
    """phi23 on the h1 = 0 (Eq. 12a, solved for phi23) and h3 = 0 (Eq. 12b) lines for given phi12 (rad)."""
    p12 = np.asarray(phi12, float)
    k3 = design.lambda2 / design.lambda3
    k1 = design.lambda2 / design.lambda1
    # Eq. 12b: tan phi23 = sin phi12 / (cos phi12 - lambda2/lambda1)
    h3 = np.arctan2(np.sin(p12), np.cos(p12) - k1) % (2 * np.pi)
    # Eq. 12a: tan phi12 = sin phi23 / (cos phi23 - lambda2/lambda3): the same curve with roles swapped
    h1 = np.full_like(p12, np.nan)
    with np.errstate(invalid="ignore"):
        for i, a in enumerate(np.atleast_1d(p12)):
            f = lambda p23: math.sin(p23) * math.cos(a) - math.sin(a) * (math.cos(p23) - k3)
            grid = np.linspace(1e-6, math.pi - 1e-6, 721)
            vals = np.array([f(g) for g in grid])
            idx = np.flatnonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)
            if idx.size:
                np.atleast_1d(h1)[i] = brentq(f, grid[idx[0]], grid[idx[0] + 1])
    return h1, h3


def knee_critical_angle(lambda2_over_lambda1: float) -> tuple[float, float]:
    """The minimum of the h3 = 0 line (ch. III Tab. 1).

    From Eq. 12b the line is the angle of a unit circle around (-k, 0) seen from the origin, k = lambda2/lambda1;
    its minimum is the tangent: phi23_Crit = 180 deg - asin(1/k), at cos phi12_Ref = 1/k (k >= 1).

    Args:
        lambda2_over_lambda1: shank over foot length, >= 1.

    Returns:
        (phi23_Crit, phi12_Ref) in degrees.
    """
    k = number("lambda2_over_lambda1", lambda2_over_lambda1, 1.0, None,
               note=" (the h3 = 0 line has a minimum in (0, 180) deg only for lambda2/lambda1 >= 1)")
    return 180.0 - math.degrees(math.asin(1.0 / k)), math.degrees(math.acos(1.0 / k))


# ---- equilibrium --------------------------------------------------------------------------------
def q_function(design: LegDesign, springs: Springs, phi12, phi23):
    """Q(phi12, phi23) of Eq. 6 (torque equilibrium with M01 = 0 is Q = 0)."""
    l1, l2, l3 = design.lengths
    m12, m23 = springs.torques(phi12, phi23)
    return m12 / l1 * np.sin(phi23) + (m12 - m23) / l2 * np.sin(phi12 - phi23) + m23 / l3 * np.sin(phi12)


def q_gradient(design: LegDesign, springs: Springs, phi12, phi23):
    """(dQ/dphi12, dQ/dphi23) of the normalised Q (Eq. A8a,b; Q~ = lambda1 lambda3 Q)."""
    l1, l2, l3 = design.lengths
    m12, m23 = springs.torques(phi12, phi23)
    g12, g23 = springs.torque_derivatives(phi12, phi23)
    if springs.c13:  # the biarticular spring makes M23 depend on phi12 and M12 on phi23
        c = springs.c13 * springs.c23
        dm23_12, dm12_23 = -c, c
    else:
        dm23_12 = dm12_23 = 0.0
    s, co = np.sin, np.cos
    d = phi12 - phi23
    dq12 = (l1 * co(phi12) * m23 + l3 * s(phi23) * g12 + l1 * l3 / l2 * (g12 * s(d) + (m12 - m23) * co(d))
            + l1 * s(phi12) * dm23_12 - l1 * l3 / l2 * dm23_12 * s(d))
    dq23 = (l3 * co(phi23) * m12 + l1 * s(phi12) * g23 - l1 * l3 / l2 * (g23 * s(d) + (m12 - m23) * co(d))
            + l3 * s(phi23) * dm12_23 + l1 * l3 / l2 * dm12_23 * s(d))
    return dq12, dq23


def leg_force(design: LegDesign, springs: Springs, phi12, phi23):
    """Leg force F_leg (along the leg, positive = compression) from Eq. 7 (per unit c23 / l_max).

    The thesis prints the denominator's middle term as -2 l2 cos(phi12) sin(phi23); deriving Eq. 7 from
    Eqs. 4a,b (with r h1 = l1 (l3 sin(phi12-phi23) - l2 sin phi12), r h3 = -l3 (l1 sin(phi12-phi23) + l2 sin phi23))
    gives +2 l2 sin(phi12) sin(phi23); leglab uses the derived term (docs/provenance.md, deviation D2).
    """
    l1, l2, l3 = design.lengths
    m12, m23 = springs.torques(phi12, phi23)
    p12, p23 = phi12, phi23
    num = leg_length(design, p12, p23) * (m12 / l1 * np.sin(p23) + (m12 + m23) / l2 * np.sin(p12 - p23)
                                          - m23 / l3 * np.sin(p12))
    den = (l1 * (np.cos(p23) - np.cos(2 * p12 - p23)) + 2 * l2 * np.sin(p12) * np.sin(p23)
           + l3 * (np.cos(p12) - np.cos(p12 - 2 * p23)) - 2 * l1 * l3 / l2 * np.sin(p12 - p23) ** 2)
    with np.errstate(divide="ignore", invalid="ignore"):   # NaN / inf at singular configurations: callers check
        return num / den


def leg_force_from_torques(design: LegDesign, springs: Springs, phi12, phi23):
    """F_leg = -M12 / h1 (Eq. 4a), or M23 / h3 (Eq. 4b) where h1 is small; sign as :func:`leg_force`."""
    h1, h3 = joint_distances(design, phi12, phi23)
    m12, m23 = springs.torques(phi12, phi23)
    return -m12 / h1 if abs(h1) > abs(h3) else m23 / h3


def general_equilibrium(design: LegDesign, springs: Springs, phi12, phi23):
    """Leg force vector and residual of the static torque equilibrium with a ball torque M01 (Eq. 2a-c).

    The three torque equations are linear in F; F is their least-squares solution (two of them are
    degenerate on the symmetric axis, where foot and thigh are parallel).  Returns (F in the frame of
    :func:`segment_vectors`, residuals of Eqs. 2a-c); the residuals vanish at an equilibrium.
    """
    v = segment_vectors(design, phi12, phi23)
    m12, m23 = springs.torques(phi12, phi23)
    a = np.array([[-vi[1], vi[0]] for vi in v])  # (l x F)_z = l_x F_y - l_y F_x
    rhs = np.array([springs.m01 - m12, m12 - m23, m23])
    f = np.linalg.lstsq(a, rhs, rcond=None)[0]
    return f, rhs - a @ f


def solve_configuration(design: LegDesign, springs: Springs, length, guess):
    """(phi12, phi23) with Q = 0 and leg length ``length`` near ``guess``; None if Newton fails."""
    def eqs(x):
        return [q_function(design, springs, x[0], x[1]), leg_length(design, x[0], x[1]) - length]
    x, info, _, _ = fsolve(eqs, guess, full_output=True, xtol=1e-12)
    if not np.all(np.isfinite(x)) or np.max(np.abs(info["fvec"])) > 1e-10:
        return None  # judged by the residual: fsolve's flag also complains when it cannot improve further
    return x


@dataclass
class ShorteningPath:
    """Equilibrium configurations (Q = 0) from the nominal configuration towards shorter legs."""

    length: np.ndarray
    phi12: np.ndarray
    phi23: np.ndarray
    force: np.ndarray
    ended_at_bifurcation: bool
    note: str = ""


def shortening_path(design: LegDesign, springs: Springs, *, step=0.002, min_length=0.05,
                    max_steps=2000) -> ShorteningPath:
    """Trace Q = 0 from (phi12_0, phi23_0) by continuation in leg length (first step along the local slope).

    Stops at a bifurcation (grad Q reverses between two steps, i.e. passes through zero: the saddle of
    Appendix 4), when a joint crosses its nominal angle or full flexion, or at ``min_length``.
    """
    p = np.array([springs.phi12_0, springs.phi23_0])
    lam0 = float(leg_length(design, *p))
    # direction of first flexion: solve the linearised equilibrium for a small flexion along the Q = 0 curve
    eps = 1e-4
    best = None
    for ratio in np.linspace(0.02, 50.0, 400):
        t = np.array([ratio, 1.0]) / math.hypot(ratio, 1.0)
        q = q_function(design, springs, *(p - eps * t))
        if best is None or abs(q) < best[0]:
            best = (abs(q), t)
    path_l, path_12, path_23, path_f = [lam0], [p[0]], [p[1]], [0.0]
    x = p - eps * best[1]
    g0 = None
    note, bif = "reached min_length", False
    lam = float(leg_length(design, *x))
    for _ in range(max_steps):
        lam -= step
        if lam < min_length:
            break
        guess = x + (x - np.array([path_12[-1], path_23[-1]])) if len(path_12) > 1 else x
        y = solve_configuration(design, springs, lam, guess)
        if y is None:
            note, bif = "continuation failed (bifurcation or fold)", True
            break
        if y[0] >= springs.phi12_0 or y[1] >= springs.phi23_0 or y[0] <= 0 or y[1] <= 0:
            note = "a joint left its flexion range"
            break
        grad = np.array(q_gradient(design, springs, *y))
        if g0 is not None and float(grad @ g0) < 0.0:
            # grad Q reversed between two steps: the path crossed the saddle (bifurcation); interpolate it
            w = np.linalg.norm(g0) / (np.linalg.norm(g0) + np.linalg.norm(grad))
            xb = x + w * (y - x)
            lam_b = float(leg_length(design, *xb))
            path_l.append(lam_b), path_12.append(xb[0]), path_23.append(xb[1])
            path_f.append(float(leg_force(design, springs, *xb)))
            note, bif = "bifurcation (grad Q = 0)", True
            break
        g0 = grad
        if abs(y[0] - x[0]) + abs(y[1] - x[1]) > 0.3:
            note, bif = "jumped to another branch (bifurcation passed)", True
            break
        path_l.append(lam), path_12.append(y[0]), path_23.append(y[1])
        path_f.append(float(leg_force(design, springs, *y)))
        x = y
    return ShorteningPath(np.array(path_l), np.array(path_12), np.array(path_23), np.array(path_f), bif, note)
