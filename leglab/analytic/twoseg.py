"""Thesis ch. IV: massless two-segment leg with one Hill-type knee extensor (long-jump take-off).

Point mass m at the hip; two segments of length l; knee extensor MTC with constant patella moment arm r,
fully active from touch-down (ch. IV Methods).  Muscle law: ch. IV Appendix 1-2 in :mod:`leglab.physics.muscle`
(``ce_force_ch4``, ``stress_strain``); geometry Eqs. A5-A9; distance Eq. A10 from the foot.

Knee angle phi: inner angle (180 deg = straight); leg length 2 l sin(phi/2); GRF moment arm about the knee
d = l cos(phi/2) (-> 0 at full extension: a fully stretched knee with MTC force > 0 is singular; the
integration stops there and the result says so).  MTC length l_MTC(phi) = l_MTC + r (phi0 - phi): at
touch-down the tendon is at slack length and the fibres at their rest length (choices, docs/provenance.md).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, replace

import numpy as np
from scipy.integrate import solve_ivp

from leglab.physics import knee_extensor as ke
from leglab.physics import muscle as mus
from leglab.physics.ballistics import forward_distance
from leglab.physics.params import GRAVITY
from leglab.results import TwoSegResult
from leglab.util.validate import choice, number

DEFAULT_MOMENT_ARM = 0.0421  # m; calibrated to the Fig. 2 example (6.3 m), scripts/twoseg_studies.py


@dataclass(frozen=True)
class TwoSegLeg:
    """Model and muscle-design variables (defaults: ch. IV Fig. 2)."""

    moment_arm: float = DEFAULT_MOMENT_ARM
    alpha0_deg: float = 60.0
    knee0_deg: float = 170.0
    v0x: float = 9.0
    v0y: float = -0.4
    mass: float = 80.0
    segment_length: float = 0.6
    m_mtc: float = 4.0
    l_mtc: float = 0.5
    sigma_max: float = 300e3
    area_ratio: float = 100.0        # R_A = A_f / A_t
    fibre_ratio: float = 0.16        # R_l = l_f / l_MTC
    density: float = 1100.0          # kg/m^3
    pe_area_fraction: float = 0.01   # A_PE = 0.01 A_f
    pe_slack: float = 1.4            # PE slack length / l_f (choice, docs/provenance.md: with 1.0 the PE,
                                     # as stiff as 5 tendons, blocks CE lengthening and the Fig. 2 case is lost)
    curvature_g: float = 5.0         # G of Eq. A1
    strain_rate_max: float = 14.0    # v_max = 14 l_f / s
    n_ecc: float = 1.8               # N_ECC = F_ECC / F_MAX (Eq. A2)
    tendon_compliance: float = 1.0   # factor on the SE compliance (1 = Appendix 2 values)
    # how the factor acts: "strain" scales the SE's strain at every stress (the compliance dε/dσ x factor everywhere,
    # ε_c too); "modulus" divides the tangent modulus c3 (c1 follows, ε_c fixed: Appendix 2's given variables).
    # Both readings are in docs/causes.md; "strain" doubles the compliance at every stress (choice, provenance)
    compliance_reading: str = "strain"
    exponent_c2: float = 1.75        # Appendix 2
    modulus_c3: float = 1.5e9        # Pa, Appendix 2
    eps_c_se: float = 0.035
    eps_c_pe: float = 0.1
    # force-length extension of ch. IV Fig. 7 (x): optimal CE length l_opt = fl_opt_ratio * l_f; 0 = none (ch. IV's
    # muscle).  Its shape is the VSB parabola with fl_width (VSB §5A; the thesis gives none: choice)
    fl_opt_ratio: float = 0.0
    fl_width: float = 0.56

    def __post_init__(self):
        pos = ("moment_arm", "mass", "segment_length", "m_mtc", "l_mtc", "sigma_max", "density", "curvature_g",
               "strain_rate_max", "tendon_compliance", "exponent_c2", "modulus_c3", "eps_c_se", "eps_c_pe", "pe_slack")
        # physical upper bounds keep the integrator in its domain (a 46 km moment arm made LSODA fail at t = 0)
        upper = {"moment_arm": 0.2, "mass": 1000.0, "segment_length": 2.0, "m_mtc": 100.0, "l_mtc": 2.0}
        number("mass", self.mass, 1.0, 1000.0)  # kg: below 1 kg the integration crawls
        for name in pos:
            number(name, getattr(self, name), 0.0, upper.get(name), lo_open=True)
        number("alpha0_deg", self.alpha0_deg, 1.0, 90.0, hi_open=True)
        # below 30 deg: no leg to land on
        number("knee0_deg", self.knee0_deg, 30.0, 180.0, hi_open=True,
               note=" (180 = fully stretched, where the GRF moment arm vanishes)")
        number("v0x", self.v0x, 0.0, 50.0, lo_open=True)  # a forward run-up
        number("v0y", self.v0y, -20.0, 20.0)
        number("fibre_ratio", self.fibre_ratio, 0.0, 1.0, lo_open=True, hi_open=True)
        number("area_ratio", self.area_ratio, 1.0, None, lo_open=True)
        number("n_ecc", self.n_ecc, 1.0, None, lo_open=True)
        number("pe_area_fraction", self.pe_area_fraction, 0.0, 1.0)
        if self.fl_opt_ratio != 0.0:
            number("fl_opt_ratio", self.fl_opt_ratio, 0.5, 3.0)  # l_opt / l_f; 0 switches the force-length off
        number("fl_width", self.fl_width, 0.1, 2.0)
        choice("compliance_reading", self.compliance_reading, ("strain", "modulus"))

    # Appendix 4 and Eq. A3
    @property
    def fibre_length(self):
        return self.fibre_ratio * self.l_mtc

    @property
    def tendon_length(self):
        return self.l_mtc - self.fibre_length

    @property
    def tendon_area(self):
        """A_t (Eq. A9)."""
        return self.m_mtc / (self.l_mtc * self.density) / (self.fibre_ratio * (self.area_ratio - 1.0) + 1.0)

    @property
    def fibre_area(self):
        return self.area_ratio * self.tendon_area

    @property
    def f_max(self):
        """F_MAX = sigma_MAX A_CE with A_CE = (1 - PE fraction) A_f (Eq. A3)."""
        return self.sigma_max * (1.0 - self.pe_area_fraction) * self.fibre_area

    @property
    def v_max(self):
        return self.strain_rate_max * self.fibre_length


class _Leg:
    def __init__(self, p: TwoSegLeg):
        self.p = p
        self.l = p.segment_length
        self.phi0 = math.radians(p.knee0_deg)
        self.l_f, self.l_t = p.fibre_length, p.tendon_length
        self.a_t, self.a_pe = p.tendon_area, p.pe_area_fraction * p.fibre_area
        self.f_max, self.v_max = p.f_max, p.v_max

    def knee(self, length):
        return 2.0 * math.asin(min(length / (2.0 * self.l), 1.0))

    def forces(self, phi, l_ce):
        p = self.p
        l_mtc = p.l_mtc + p.moment_arm * (self.phi0 - phi)
        eps_se = (l_mtc - l_ce - self.l_t) / self.l_t
        if p.compliance_reading == "modulus":
            f_se = ke.k_stress_strain(eps_se, p.exponent_c2, p.modulus_c3 / p.tendon_compliance, p.eps_c_se) * self.a_t
        else:
            f_se = ke.k_stress_strain(eps_se / p.tendon_compliance, p.exponent_c2, p.modulus_c3, p.eps_c_se) * self.a_t
        l_pe0 = p.pe_slack * self.l_f
        f_pe = ke.k_stress_strain((l_ce - l_pe0) / l_pe0, p.exponent_c2, p.modulus_c3, p.eps_c_pe) * self.a_pe
        return l_mtc, f_se, f_pe

    def rhs(self, t, s):
        x, y, vx, vy, l_ce = s
        length = math.hypot(x, y)
        phi = self.knee(length)
        _, f_se, f_pe = self.forces(phi, l_ce)
        f_iso = self.f_max
        if self.p.fl_opt_ratio > 0.0:  # isometric force at this CE length (ch. IV Fig. 7 extension)
            f_iso *= mus.k_force_length(l_ce / (self.p.fl_opt_ratio * self.l_f), self.p.fl_width)
        v_ce = ke.k_ce_velocity_ch4((f_se - f_pe) / f_iso, self.v_max, self.p.curvature_g, self.p.n_ecc)
        d = self.l * math.cos(phi / 2.0)
        f_g = self.p.moment_arm * f_se / d if d > 0 else math.inf  # Eq. A5
        ax = f_g * x / length / self.p.mass
        ay = f_g * y / length / self.p.mass - GRAVITY  # Eqs. A6, A7 (force along the leg)
        return [vx, vy, ax, ay, v_ce]


def simulate(params: TwoSegLeg | None = None, *, rtol: float = 1e-10, atol: float = 1e-12, n_samples: int = 800,
             **overrides: object) -> TwoSegResult:
    """One take-off of the ch. IV two-segment leg with one Hill-type knee extensor (scipy LSODA).

    Args:
        params: the leg; None for :class:`TwoSegLeg`'s defaults (the Fig. 2 case).
        rtol, atol: integrator tolerances.
        n_samples: samples of the returned traces.
        **overrides: fields of :class:`TwoSegLeg` (moment_arm, alpha0_deg, knee0_deg, v0x, v0y, mass, ...).

    Returns:
        A :class:`~leglab.results.TwoSegResult` (distance by ch. IV Eq. A10, energies, forces, strains).
    """
    p = replace(params or TwoSegLeg(), **overrides)
    leg = _Leg(p)
    a0 = math.radians(p.alpha0_deg)
    length0 = 2 * leg.l * math.sin(leg.phi0 / 2)
    s0 = [-length0 * math.cos(a0), length0 * math.sin(a0), p.v0x, p.v0y, leg.l_f]

    def slack(t, s):  # take-off: the tendon is slack again, GRF = 0
        phi = leg.knee(math.hypot(s[0], s[1]))
        return leg.forces(phi, s[4])[1] - 1e-9 if t > 1e-4 else 1.0
    slack.terminal, slack.direction = True, -1

    def stretched(t, s):  # singular: fully stretched knee
        return math.radians(179.9) - leg.knee(math.hypot(s[0], s[1]))
    stretched.terminal = True

    sol = solve_ivp(leg.rhs, (0.0, 0.5), s0, method="LSODA", rtol=rtol, atol=atol, events=(slack, stretched),
                    dense_output=True)
    if not sol.success:
        raise RuntimeError(f"two-segment integration failed at t = {sol.t[-1]:.4f} s: {sol.message}")
    singular = sol.t_events[1].size > 0
    took_off = sol.t_events[0].size > 0
    t = np.linspace(0.0, sol.t[-1], n_samples)
    S = sol.sol(t)
    rows = []
    for k in range(t.size):
        x, y, vx, vy, l_ce = S[:, k]
        length = math.hypot(x, y)
        phi = leg.knee(length)
        l_mtc, f_se, f_pe = leg.forces(phi, l_ce)
        d = leg.l * math.cos(phi / 2)
        f_g = p.moment_arm * f_se / d
        v_ce = leg.rhs(t[k], S[:, k])[4]
        rows.append((length, phi, l_mtc, l_ce, f_se, f_pe, f_g, v_ce, f_g * x / length, f_g * y / length))
    rows = np.array(rows)
    com, vel = S[:2].T, S[2:4].T
    grf = rows[:, 8:10]
    energy = 0.5 * p.mass * (vel ** 2).sum(1) + p.mass * GRAVITY * com[:, 1]
    scalars = dict(contact_time=float(t[-1]) if took_off else None, singular_knee=bool(singular),
                   f_max=p.f_max, v_max=p.v_max)
    if took_off:
        c, v = com[-1], vel[-1]
        scalars.update(distance=forward_distance(c[0], c[1], v[0], v[1], GRAVITY),  # Eq. A10; None: no forward jump
                       takeoff_angle_deg=math.degrees(math.atan2(v[1], v[0])), takeoff_velocity=v,
                       energy_lost=float(energy[0] - energy[-1]),
                       energy_ratio=float(energy[-1] / energy[0]))
    else:
        scalars.update(distance=None, takeoff_angle_deg=None, takeoff_velocity=None, energy_lost=None)
    early = t <= 0.02
    scalars["first_peak"] = float(np.max(rows[early, 6])) if early.any() else None
    scalars["first_peak_time"] = float(t[early][np.argmax(rows[early, 6])]) if early.any() else None
    scalars["peak_force"] = float(np.max(rows[:, 6]))
    l_f, l_t = leg.l_f, leg.l_t
    lse = rows[:, 2] - rows[:, 3]
    return TwoSegResult(
        model="twoseg", t=t, grf=grf, com=com, com_velocity=vel, joint_names=("knee",), joint_angles=rows[:, 1:2],
        lce={"knee_extensor": rows[:, 3]}, lse={"knee_extensor": lse}, fse={"knee_extensor": rows[:, 4]},
        muscles=("knee_extensor",), inputs=asdict(p), leg_length=rows[:, 0], l_mtc=rows[:, 2], f_pe=rows[:, 5],
        f_ce=rows[:, 4] - rows[:, 5], f_g=rows[:, 6], v_ce=rows[:, 7], ce_strain=(rows[:, 3] - l_f) / l_f,
        se_strain=(lse - l_t) / l_t, energy=energy, **scalars)


def work_loops(result: TwoSegResult) -> dict:
    """Work of the MTC, CE, SE, PE and of the leg over the stance, and their power traces (ch. IV Figs. 3, 4).

    Args:
        result: a two-segment take-off.

    Returns:
        {"work": name -> J (positive = done on the element), "absorbed": name -> J of positive power,
        "power": name -> W trace on ``result.t``}.
    """
    t = result.t
    f_se, f_pe, f_ce = result.fse["knee_extensor"], result.f_pe, result.f_ce
    l_mtc, l_ce, l_se = result.l_mtc, result.lce["knee_extensor"], result.lse["knee_extensor"]
    power = {"MTC": f_se * np.gradient(l_mtc, t), "CE": f_ce * np.gradient(l_ce, t), "SE": f_se * np.gradient(l_se, t),
             "PE": f_pe * np.gradient(l_ce, t), "leg": -result.f_g * np.gradient(result.leg_length, t)}
    work = {k: float(np.trapezoid(v, t)) for k, v in power.items()}
    neg = {k: float(np.trapezoid(np.maximum(v, 0), t)) for k, v in power.items()}
    return dict(work=work, absorbed=neg, power=power)


def calibrate_moment_arm(target_distance=6.3, bounds=(0.03, 0.08), **overrides) -> float:
    """Patella moment arm r (m) for which the Fig. 2 case jumps ``target_distance`` (the thesis does not give r)."""
    from scipy.optimize import brentq

    def f(r):
        d = simulate(moment_arm=r, rtol=1e-8, atol=1e-10, **overrides).distance
        return (d if d is not None else 0.0) - target_distance
    return float(brentq(f, *bounds, xtol=1e-6))


#: the muscle designs of ch. IV Fig. 6: (field, values, axis label)
FIG6_DESIGNS = (("m_mtc", (2.0, 3.0, 4.0, 6.0, 8.0), "m_MTC (kg)"),
                ("area_ratio", (30.0, 60.0, 100.0, 140.0), "R_A"),
                ("fibre_ratio", (0.05, 0.1, 0.16, 0.25), "R_l"))


def speed_angle_grid(alphas: Sequence[float], speeds: Sequence[float]) -> np.ndarray:
    """Ch. IV Fig. 5's study: distance (m), take-off / touch-down energy (%) and take-off angle (deg) of the Fig. 2
    leg over angle of attack x approach speed, v0y = 0.

    Args:
        alphas: angles of attack (deg).
        speeds: approach speeds (m/s).

    Returns:
        (3, len(speeds), len(alphas)); NaN where the leg does not take off.
    """
    grid = np.full((3, len(speeds), len(alphas)), np.nan)
    for i, v in enumerate(speeds):
        for j, a in enumerate(alphas):
            r = simulate(alpha0_deg=a, v0x=v, v0y=0.0, rtol=1e-8, atol=1e-10)
            if r.distance is not None:
                grid[:, i, j] = (r.distance, 100 * r.energy_ratio, r.takeoff_angle_deg)
    return grid


def design_angle_grids(alphas: Sequence[float], designs: Sequence[tuple] = FIG6_DESIGNS) -> dict:
    """Ch. IV Fig. 6's study: distance (m) over angle of attack (deg) x one muscle design parameter at a time.

    Args:
        alphas: angles of attack (deg).
        designs: (field of :class:`TwoSegLeg`, values, axis label) triples.

    Returns:
        {field: (values, label, distances (len(values), len(alphas)); NaN without take-off)}.
    """
    out = {}
    for name, values, label in designs:
        values = np.asarray(values, float)
        g = np.array([[simulate(alpha0_deg=a, v0y=0.0, rtol=1e-8, atol=1e-10, **{name: v}).distance or np.nan
                       for a in alphas] for v in values])
        out[name] = (values, label, g)
    return out
