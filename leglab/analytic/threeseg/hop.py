"""Thesis ch. III: the hop of the three-segment spring-mass model (Eq. 1, Appendix 3): a point mass on the massless
three-segment leg, the static torque equilibrium solved at every RK4 step."""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from leglab.analytic.threeseg.statics import HUMAN, LegDesign, Springs, leg_force, leg_length, solve_configuration
from leglab.physics.params import GRAVITY
from leglab.results import HopResult
from leglab.util.validate import number


@dataclass(frozen=True)
class HopSetup:
    """One hop: the leg's ``design`` and ``springs`` (their ``c23`` the knee stiffness, N m/rad^nu), ``leg_max`` (m),
    ``mass`` (kg), the touch-down velocity ``v0`` (m/s) and the leg's angle to the ground ``alpha0_deg``.
    Checked when made."""

    design: LegDesign = HUMAN
    springs: Springs = Springs.symmetric(HUMAN, 150.0, nu=2.0, c23=2000.0)
    leg_max: float = 1.0
    mass: float = 80.0
    v0: tuple = (0.0, -1.0)
    alpha0_deg: float = 90.0

    def __post_init__(self):
        for name, v in (("mass (kg)", self.mass), ("leg_max (m)", self.leg_max)):
            number(name, v, 0.0, None, lo_open=True)
        number("alpha0_deg", self.alpha0_deg, 0.0, 90.0, lo_open=True)
        object.__setattr__(self, "v0", tuple(float(v) for v in self.v0))

    @property
    def c23(self) -> float:
        """The knee stiffness (N m/rad^nu): the springs' own."""
        return self.springs.c23


def _rk4_point_mass(acc, pos, vel, dt):
    """One classic RK4 step of (position, velocity) under the acceleration ``acc(p, v)``."""
    k1v = acc(pos, vel)
    k1x = vel
    k2v = acc(pos + 0.5 * dt * k1x, vel + 0.5 * dt * k1v)
    k2x = vel + 0.5 * dt * k1v
    k3v = acc(pos + 0.5 * dt * k2x, vel + 0.5 * dt * k2v)
    k3x = vel + 0.5 * dt * k2v
    k4v = acc(pos + dt * k3x, vel + dt * k3v)
    k4x = vel + dt * k3v
    return (pos + dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x), vel + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v))


def _hop_energy(s, springs, ps, vs, cf, dt):
    """Kinetic + potential + spring energy (J) per sample; RuntimeError if it drifts by more than 1 % (the leg is
    conservative: RK4 at a sane dt drifts ~1e-14) or becomes non-finite."""
    with np.errstate(over="ignore", invalid="ignore"):
        energy = (0.5 * s.mass * (vs ** 2).sum(1) + s.mass * GRAVITY * ps[:, 1]
                  + s.c23 * springs.energy(cf[:, 0], cf[:, 1]))
        drift = float(np.max(np.abs(energy - energy[0])) / max(abs(energy[0]), 1e-12))
    if not math.isfinite(drift) or drift > 0.01:
        raise RuntimeError(("the hop diverged: its energy became non-finite" if not math.isfinite(drift) else
                            f"the hop diverged: its energy changed by {100 * drift:.3g} % (the leg is conservative)")
                           + " "
                           f"with c23 = {s.c23:g} N m/rad, mass = {s.mass:g} kg and dt = {dt:g} s; lower c23 or dt")
    return energy


def simulate(setup: HopSetup | None = None, *, dt: float = 1e-4, t_max: float = 1.0) -> HopResult:
    """A point mass on the massless three-segment leg: m r'' = F_leg + m g with the static torque equilibrium
    solved at every step (Eq. 1, Eqs. A7b-e, M01 = 0); RK4 at fixed ``dt``; contact ends when F_leg = 0.

    Args:
        setup: design, springs, mass, touch-down velocity and angle; None for :class:`HopSetup`'s defaults.
        dt: RK4 step (s).
        t_max: longest contact simulated (s).

    Returns:
        A :class:`~leglab.results.HopResult`.
    """
    s = HopSetup() if setup is None else setup
    springs = replace(s.springs, c23=1.0)  # the unit springs of the statics, scaled by the knee stiffness below
    lam0 = float(leg_length(s.design, springs.phi12_0, springs.phi23_0))
    a0 = math.radians(s.alpha0_deg)
    pos = np.array([-lam0 * s.leg_max * math.cos(a0), lam0 * s.leg_max * math.sin(a0)])
    vel = np.asarray(s.v0, float)
    config = np.array([springs.phi12_0, springs.phi23_0])
    scale = s.c23 / s.leg_max  # forces from the unit-c23, unit-length model

    def force(p, guess):
        r = math.hypot(*p)
        lam = r / s.leg_max
        if lam >= lam0:
            return np.zeros(2), guess, 0.0
        y = solve_configuration(s.design, springs, lam, guess)
        if y is None:
            raise RuntimeError(f"no torque equilibrium at leg length {lam:.4f} l_max (bifurcation passed); the "
                               f"zigzag configuration was lost (nominal angles {math.degrees(springs.phi12_0):.1f}° / "
                               f"{math.degrees(springs.phi23_0):.1f}°, ν = {springs.nu:g})")
        f = float(leg_force(s.design, springs, *y)) * scale
        if not math.isfinite(f):
            raise RuntimeError(f"the leg force is undefined at leg length {lam:.4f} l_max (a singular joint "
                               f"configuration, φ12 = {math.degrees(y[0]):.1f}°, φ23 = {math.degrees(y[1]):.1f}°) "
                               f"from nominal angles {math.degrees(springs.phi12_0):.1f}° / "
                               f"{math.degrees(springs.phi23_0):.1f}°")
        return f * p / r, y, f

    ts, ps, vs, fs, cf = [0.0], [pos.copy()], [vel.copy()], [np.zeros(2)], [config.copy()]
    t = 0.0
    contact = True
    first = True
    def acc(p, v):
        nonlocal config
        f, _, _ = force(p, config)
        return f / s.mass + np.array([0.0, -GRAVITY])
    while t < t_max:
        pos, vel = _rk4_point_mass(acc, pos, vel, dt)
        t += dt
        f, config, fmag = force(pos, config)
        if not (np.all(np.isfinite(pos)) and np.all(np.isfinite(vel)) and math.isfinite(fmag)):
            raise RuntimeError(f"the hop diverged at t = {t:.4g} s (non-finite state): c23 = {s.c23:g} N m/rad is too "
                               f"stiff for dt = {dt:g} s with mass = {s.mass:g} kg; lower c23 or dt")
        ts.append(t), ps.append(pos.copy()), vs.append(vel.copy()), fs.append(f), cf.append(config.copy())
        if not first and fmag <= 0.0:
            contact = False
            break
        first = False
    ts, ps, vs, fs, cf = map(np.array, (ts, ps, vs, fs, cf))
    energy = _hop_energy(s, springs, ps, vs, cf, dt)
    return HopResult(
        model="threeseg", t=ts, grf=fs, com=ps, com_velocity=vs, joint_names=("ankle", "knee"), joint_angles=cf,
        contact_time=float(ts[-1]) if not contact else None, takeoff_velocity=vs[-1] if not contact else None,
        max_leg_shortening=float(lam0 * s.leg_max - np.min(np.hypot(*ps.T))), peak_force=float(np.max(np.hypot(*fs.T))),
        inputs=dict(design=s.design.__dict__, springs=springs.__dict__, mass=s.mass, c23=s.c23, v0=list(s.v0),
                    alpha0_deg=s.alpha0_deg), energy=energy)
