"""Published parameter sets (data only), each value with its source.

Sources are named as in ``docs/provenance.md``:

* ``VSB §n`` -- section n of the Van Soest & Bobbert parameter document
  (docs/sources.md, "VSB §n"), which cites the public code/data files
  [JW17], [KL], [KLH], [WSJ] of that group.
* ``thesis ch. X Eq./Tab. n`` -- Seyfarth (2000).

All values are SI (m, kg, s, N, rad).  Angles follow VSB §1: absolute segment
angles counter-clockwise from +x, joint angles are differences of absolute
angles (toe = phi1, ankle = phi2 - phi1, knee = phi3 - phi2, hip = phi4 - phi3).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import MappingProxyType

GRAVITY = 9.81  # m/s^2, VSB §1

MUSCLES = ("SOL", "GAS", "VAS", "RF", "GLM", "HAM")
JOINTS = ("toe", "ankle", "knee", "hip")
SEGMENTS = ("foot", "shank", "thigh", "hat")


@dataclass(frozen=True)
class SegmentSet:
    """Planar 4-segment chain (VSB §2). ``com`` is measured from the segment's end nearer the toe."""

    name: str
    length: tuple[float, float, float, float]
    com: tuple[float, float, float, float]
    mass: tuple[float, float, float, float]
    inertia: tuple[float, float, float, float]  # about the segment COM
    source: str

    @property
    def total_mass(self) -> float:
        return float(sum(self.mass))


SEGMENT_SETS = MappingProxyType({
    1: SegmentSet(
        name="set 1 (VSB original segpar.dat)",
        length=(0.165, 0.458044, 0.48505807, 0.5),
        com=(0.12, 0.25971095, 0.27502793, 0.29216754),
        mass=(2.4675672, 7.0736927, 16.943962, 55.76702),
        inertia=(0.02, 0.135978, 0.418042, 3.90151),
        source="VSB §2a ([JW17] segpar.dat = [KL] segpar.mat; HAT length 0.5 as in [KL], drawing only)",
    ),
    2: SegmentSet(
        name="set 2 (Wong et al. 2016)",
        length=(0.165, 0.4449, 0.4451, 0.5),
        com=(0.12, 0.2523, 0.2524, 0.292168),
        mass=(2.46767, 7.07369, 16.944, 55.767),
        inertia=(0.02, 0.135978, 0.418042, 3.90151),
        source="VSB §2b ([JW17] paramsOverwrite2017.m, [WSJ] header)",
    ),
})

# Initial postures: joint angles (toe, ankle, knee, hip) in rad.  VSB §2d.
POSTURES = MappingProxyType({
    "A": (2.28376, 0.83685 - 2.28376, 2.59113 - 0.83685, 0.731983 - 2.59113),
    "B": (2.5277, -1.6982, 1.7090, -1.7881),
})
POSTURE_SOURCES = MappingProxyType({
    "A": "VSB §2d posture A ([JW17] segpar.dat row 11; [KL] state.mat t=0), absolute angles 2.28376, 0.83685, 2.59113, 0.731983",
    "B": "VSB §2d posture B ([JW17]/[WSJ], Bobbert 2006 grid)",
})

# MTC length = sum_j a0 + a1*theta_j + a2*theta_j^2 (VSB §3, [JW17] muspar.dat rows 20-31).
# Only non-zero joints are listed; the toe has no coefficients.
MTC_GEOMETRY = MappingProxyType({
    "SOL": {"ankle": (0.22958272, -0.062719541, -0.0081202)},
    "GAS": {"ankle": (0.35059272, -0.062719541, -0.0081202),
            "knee": (0.043828152, -0.018551168, 0.0014643)},
    "VAS": {"knee": (0.21305311, 0.042, 0.0)},
    "RF": {"knee": (0.30805311, 0.042, 0.0), "hip": (0.10995574, 0.035, 0.0)},
    "GLM": {"hip": (0.25522126, -0.062, 0.0)},
    "HAM": {"knee": (0.081681409, -0.026, 0.0), "hip": (0.32809737, -0.077, 0.0)},
})

# Muscle-specific values for BOTH legs (VSB §4a, [JW17] muspar.dat rows 8, 9, 16).
MUSCLE_TABLE = MappingProxyType({
    #        F_max (N), l_CE,opt (m), l_SE,0 (m)
    "SOL": (8000.0, 0.055, 0.235597),
    "GAS": (4000.0, 0.055, 0.376083),
    "VAS": (9000.0, 0.093, 0.16),
    "RF": (3000.0, 0.081, 0.34),
    "GLM": (5000.0, 0.200, 0.15),
    "HAM": (4000.0, 0.104, 0.37),
})


@dataclass(frozen=True)
class MuscleConstants:
    """Constants shared by all MTCs of one published variant (VSB §4b, §5, §6)."""

    name: str
    fv_version: int          # 1993 (VSB §5B) or 2003 (VSB §5C)
    width: float = 0.56      # half-width of the parabolic force-length curve (l_opt)
    a_rel: float = 0.41
    b_rel: float = 5.2       # 1/s
    f_asym: float = 1.5
    slopfac: float = 2.0
    s_lin: float = 200.0     # 1993 only; the 2003 law derives it (VSB §5C)
    vfactmin: float = 0.1    # 2003 only
    q_crit: float = 0.3      # 1993: v_f = min(1, q/q_crit); 2003: b' parabola
    se_strain: float = 0.04  # SE strain at F_max
    pe_slack: float = 1.5    # PE slack length (l_opt)
    pe_stress: float = 0.5   # F_PE/F_max at l_CE = (1 + width) l_opt
    hatze_m: float = 11.25   # 1/s
    hatze_c: float = 1.373e-4  # mol/L
    rho0: float = 66200.0    # L/mol
    nu: float = 2.0
    hatze_k: float = 2.9
    q0: float = 0.005
    source: str = ""

    @property
    def rho0c(self) -> float:
        return self.rho0 * self.hatze_c


VARIANTS = MappingProxyType({
    "vansoest1993": MuscleConstants(
        name="vansoest1993", fv_version=1993, pe_slack=1.4, rho0=52700.0, nu=3.0,
        source="VSB §6 row 'file muspar.dat (MFB/KvS)', FV §5B; inferred 1993-paper values (VSB §10.1)"),
    "casius2013": MuscleConstants(
        name="casius2013", fv_version=2003, pe_slack=1.5, rho0=66200.0, nu=2.0,
        source="VSB §6 row 'Casius 2013 (RLC201306)', FV §5C ([KLH] lcereldotnew_v2)"),
    "wong2016": MuscleConstants(
        name="wong2016", fv_version=2003, pe_slack=1.5, rho0=66200.0, nu=3.0,
        source="VSB §6 row 'Wong et al. 2016' (nu, rho0 inferred from the equilibrium); FV version not "
               "public -- leglab uses §5C (choice, docs/provenance.md)"),
})


@dataclass(frozen=True)
class ReferenceInputs:
    """Published initial state and stimulation of a squat jump (VSB §9)."""

    variant: str
    segments: int
    posture: str
    stim0: dict = field(default_factory=dict)
    lce0_rel: dict = field(default_factory=dict)
    onsets: dict = field(default_factory=dict)
    source: str = ""


REFERENCE_INPUTS = MappingProxyType({
    "casius2013": ReferenceInputs(
        variant="casius2013", segments=1, posture="A",
        stim0=dict(zip(MUSCLES, (0.05430, 0.01356, 0.08000, 0.01782, 0.07516, 0.01257))),
        lce0_rel=dict(zip(MUSCLES, (1.14463, 1.12130, 1.31995, 1.03871, 1.08418, 1.29790))),
        onsets=dict(SOL=0.0567, GAS=0.0706, VAS=0.0, RF=0.0342, GLM=0.0252, HAM=0.0084),
        source="VSB §9 Casius/Van Soest reference squat jump ([KL] state.mat)"),
    "wong2016": ReferenceInputs(
        variant="wong2016", segments=2, posture="B",
        stim0=dict(zip(MUSCLES, (0.0535, 0.0708, 0.0560, 0.1361, 0.0777, 0.0612))),
        lce0_rel=dict(zip(MUSCLES, (1.3221, 1.1863, 1.3089, 0.9472, 1.0635, 1.2064))),
        onsets=dict(zip(MUSCLES, (0.0860, 0.0678, 0.0607, 0.1102, 0.0697, 0.0606))),
        source="VSB §9 Wong et al. 2016 baseline ([WSJ] baselinePOS3.txt)"),
})

# Passive force of the biarticular MTCs in the static start (VSB §7, [KL] holds them at 100 N).
STATIC_BIARTICULAR_FORCE = 100.0

# ---- thesis ch. V: one-legged long jumper -------------------------------------------------------
# One leg of VSB segment set 1 (VSB §2c: foot/shank/thigh masses and inertias halved); HATL = HAT
# plus the swing leg: mass 55.767 + (2.4676 + 7.0737 + 16.944)/2 = 69.010 kg (VSB §2c,
# [JW17] paramsJDWOneLeg.m).  Thesis ch. V: "the trunk moment of inertia was scaled by taking the
# masses of the remaining body segments into account" -> J_HATL = J_HAT * m_HATL / m_HAT.  The HATL
# COM stays at the HAT's distance from the hip (the Bobbert 2006 port keeps it; not documented).
_S1 = SEGMENT_SETS[1]
_M_HATL = _S1.mass[3] + 0.5 * sum(_S1.mass[:3])
ONE_LEG_SEGMENTS = SegmentSet(
    name="one leg of set 1 + HATL",
    length=_S1.length,
    com=_S1.com,
    mass=(0.5 * _S1.mass[0], 0.5 * _S1.mass[1], 0.5 * _S1.mass[2], _M_HATL),
    inertia=(0.5 * _S1.inertia[0], 0.5 * _S1.inertia[1], 0.5 * _S1.inertia[2], _S1.inertia[3] * _M_HATL / _S1.mass[3]),
    source="VSB §2c (one leg = half of set 1; HATL mass 69.010 kg); HATL inertia scaled by mass (thesis ch. V)",
)

# Thesis ch. V Tab. 1 (one-leg values; F_MAX = 0.65 x the two-leg VSB values).
THESIS_MUSCLE_TABLE = MappingProxyType({
    "SOL": (5200.0, 0.055, 0.2356),
    "GAS": (2600.0, 0.055, 0.376),
    "VAS": (5850.0, 0.093, 0.16),
    "RF": (1950.0, 0.081, 0.34),
    "GLM": (3250.0, 0.200, 0.15),
    "HAM": (2600.0, 0.104, 0.37),
})

# Ball contact, thesis ch. V Eq. 1a,b.
# The thesis prints F_X = -d_X dx |dy|^3 with no damping; with it the ball slides 0.36 m and contact
# ends after 40 ms.  leglab uses F_X = -d_X (dx + x_tau v_X) |dy| (docs/provenance.md, deviation D1), optionally
# bounded by a friction cone |F_X| <= mu F_Y ("mu": inf means unbounded).
FRICTION_SPIKES = 0.8  # spiked shoe on a synthetic track (docs/provenance.md, "friction-limited ball")
BALL_CONTACT = MappingProxyType({"d_x": 5e6, "d_y": 1e7, "exponent": 3.0, "v_unit": 1.0, "x_exponent": 1.0,
                                 "x_tau": 0.004, "mu": FRICTION_SPIKES})
BALL_CONTACT_AS_PRINTED = MappingProxyType({**BALL_CONTACT, "x_exponent": 3.0, "x_tau": 0.0, "mu": math.inf})
BALL_CONTACT_UNBOUNDED = MappingProxyType({**BALL_CONTACT, "mu": math.inf})  # leglab 0.1: no friction cone

# Angle between the toe-ankle line and the sole (VSB §3, Grieve regression offset): the foot is
# flat, heel on the ground, at phi_1 = 180 deg - 25.784 deg.
SOLE_ANGLE_DEG = 25.784

# Heel (docs/provenance.md "heel pad").  ``mode``: "fixation" (default): the thesis's constraint (ch. V Methods:
# phi_1 fixed while M01 < 0, a MuJoCo joint limit at the touch-down foot angle); or "pad" (leglab 0.2's default):
# a compliant heel pad, an upward force F_H = d_H (1 + v_H / v_unit) delta^n at a heel point ``lever`` behind the
# ball on the sole (the form of ch. V Eq. 1a), its moment about the ball M01 = x_H F_H.
HEEL_PAD = MappingProxyType({
    "mode": "fixation",
    "d": 2.0e9,        # N/m^3: 2 kN at 1 cm static deformation (thesis ch. III: ~1 cm, Denoth 1986)
    "exponent": 3.0,   # as the ball law ch. V Eq. 1a ("highly nonlinear", thesis ch. III)
    "v_unit": 2.3,     # m/s: 40 % energy loss in a 1 m/s impact, mid of the heel pad's 33-48 % (Ker 1996)
    "lever": 0.20,     # m, ball to heel contact point along the sole (choice, docs/provenance.md)
})
HEEL_MODES = ("pad", "fixation")

TOUCHDOWN_VELOCITY_MODES = ("segments", "least_kinetic_energy")

# SE compliance with the aponeurosis (an option, thesis ch. V Discussion): ch. IV's VAS series elasticity
# stretches 0.42 m x 3.5 % = 14.7 mm at F_MAX (ch. IV Appendix 2, incl. aponeurosis), Tab. 1's tendon-only
# SE 0.16 m x 4 % = 6.4 mm: a factor 2.30 on the SE strain at F_MAX (longjump.muscle_set(se_compliance=...)).
APONEUROSIS_COMPLIANCE = 0.42 * 0.035 / (0.16 * 0.04)
FIBRE_STATES = ("isometric", "steady")  # CE velocity at touch-down: 0, or the MTC's (longjump.initial_muscle_state)


@dataclass(frozen=True)
class TouchDown:
    """Touch-down state of the long jump (thesis ch. V Results, ch. IV Fig. 2: the 6.9 m jump).

    ``velocities="segments"`` (default): the four segment angular velocities ``omega_*`` (absolute, rad/s,
    counter-clockwise positive; x forward, y up) are given and the ball velocity follows from the COM
    velocity (v0x, v0y); the ``omega_*`` defaults reproduce the thesis's measured foot velocity and its
    fitted distal-mass velocity (ch. II Tab. 1).  ``"least_kinetic_energy"`` (leglab 0.1): the ball moves with
    ``foot_speed`` at ``foot_dir_deg`` and the shank, thigh and HATL rates are those of least kinetic energy,
    foot not rotating.  ``fibres``: how the muscle fibres move at touch-down (``"steady"``: with the MTC;
    ``"isometric"``: not at all, leglab 0.1).
    Sources of every value: docs/provenance.md.
    """

    v0x: float = 9.0              # m/s, approach speed (ch. IV Fig. 2: 9 m/s for the 6.9 m jump)
    v0y: float = -0.4             # m/s, small downward velocity (ch. IV Fig. 2)
    alpha0_deg: float = 61.0      # angle of attack, leg (ball -> COM) to the ground (ch. V Results)
    knee_deg: float = 160.0       # inner knee angle (ch. V Results)
    # phi_1: "almost flat" (ch. III Discussion), identified: 4.8 deg from flat (flat = 180 - SOLE_ANGLE_DEG)
    foot_deg: float = 149.453436
    trunk_deg: float = 90.0       # HATL orientation phi_4 (upright; choice, docs/provenance.md)
    foot_speed: float = 3.96      # m/s, ball velocity at touch-down: ch. II Tab. 1, video of the foot
    foot_dir_deg: float = 30.05   # deg below horizontal, ch. II Tab. 1
    # segment angular velocities (rad/s), identified so that the thesis's published stimulation reproduces its
    # reported outcomes, Fig. 6's fibre timings included since issue 30, with the ball velocity it measured
    # (scripts/identify_longjump.py, docs/identification.json, docs/provenance.md "touch-down angular velocities");
    # values rounded to 1e-6 (at 1e-3 VAS's fibre-extension onset, a threshold crossing, moves from 17.6 to 2.8 ms);
    # leglab 0.3's identification is TOUCHDOWN_LEGLAB_0_3
    omega_foot: float = 13.426267  # heel side falling (ball-first, then heel: Hatze 1981a)
    omega_shank: float = -9.792673 # forward rotation over the ball
    omega_thigh: float = -7.214894 # backward sweep of the thigh ("active landing", Koh & Hay 1990)
    omega_trunk: float = 0.159242  # HATL (trunk, arms, swing leg)
    velocities: str = "segments"
    fibres: str = "steady"        # CE velocity at touch-down = MTC velocity (choice, docs/provenance.md)


TOUCHDOWN = TouchDown()
#: the second identification (touch-down and SE compliance, scripts/identify_longjump.py fit 2, docs/identification.json
#: "touchdown_and_se"): an option, not the default, because Tab. 1 prints the SE; use with ``se_compliance=SE_FIT2``
TOUCHDOWN_FIT2 = TouchDown(foot_deg=151.977197, omega_foot=15.689, omega_shank=-10.18927, omega_thigh=-8.096806,
                           omega_trunk=0.938957)
SE_FIT2 = 2.027865
#: leglab 0.3's identified touch-down (issue 20; docs/identification.json before issue 30): the default before the
#: re-identification with Fig. 6's timings as targets and the active peak as a clear peak (identify.LEGLAB_0_3_TARGETS)
TOUCHDOWN_LEGLAB_0_3 = TouchDown(foot_deg=149.727, omega_foot=10.517, omega_shank=-13.324, omega_thigh=-2.891,
                                 omega_trunk=-0.774)
#: leglab 0.2's touch-down: segment rates derived from the thesis's foot and distal-mass velocities, foot flat
TOUCHDOWN_LEGLAB_0_2 = TouchDown(foot_deg=180.0 - SOLE_ANGLE_DEG, omega_foot=10.52, omega_shank=-7.39,
                                 omega_thigh=-6.99, omega_trunk=-3.89)
#: leglab 0.1's touch-down (with HEEL_PAD mode "fixation" and BALL_CONTACT_UNBOUNDED: the 0.1 long jumper)
TOUCHDOWN_LEGLAB_0_1 = TouchDown(velocities="least_kinetic_energy", fibres="isometric", foot_deg=180.0 - SOLE_ANGLE_DEG)

#: leglab 0.2's stored optimum of its default (heel pad, TOUCHDOWN_LEGLAB_0_2; 5.920353762866406 m): the jump the
#: time-step study (leglab.studies.timestep) and the tests of that configuration start from
LEGLAB_0_2_OPTIMUM_ONSETS = MappingProxyType({
    "SOL": -0.5493410982157043, "GAS": -0.30232476228717386, "VAS": -0.712955667214058, "RF": 0.4737055447758288,
    "GLM": -0.5742659377302419, "HAM": 0.89996255048416})

# Optimal stimulation reported in thesis ch. V Results: preactivation VAS 32 %, SOL 23 %, GLM 12.5 %,
# RF 7.1 % (negative onset = preactivation level); GAS and HAM off during the whole stance.
THESIS_OPTIMUM_ONSETS = MappingProxyType({"SOL": -0.23, "GAS": 1.0, "VAS": -0.32, "RF": -0.071,
                                          "GLM": -0.125, "HAM": 1.0})

# Wobbling mass (leglab extension, thesis ch. II Eqs. 6, 9 and Tab. 1).
# ---- ch. II: the spring-mass models (thesis ch. II) --------------------------------------------------------
#: the reference jump, the spring-mass models' defaults: m (kg), r0 (m) and v0 (m/s) from the Fig. 5 caption ("mean
#: values for the analysed jumps"), the leg stiffness k (N/m) and lengthening eps (m/deg) the Tab. 1 model means;
#: the angle of attack (deg) is ch. V Results' 61 degrees (ch. II gives no mean angle: a choice, docs/provenance.md)
CH2_REFERENCE = MappingProxyType({"k": 14.6e3, "eps": 3.36e-3, "alpha0_deg": 61.0, "v0": 8.2, "mass": 75.0,
                                  "leg_length": 1.19})
#: ch. II Tab. 1, the measured leg stiffness of the 30 jumps: mean, SD (N/m)
CH2_TAB1_MEASURED_K = (16.2e3, 3.80e3)
#: ch. II Tab. 1, the two-mass model's means: lam = r2 / r1, mu = m2 / m1, log10 of the coupling constant d, the
#: swing mass's initial speed v2 (m/s) and direction alpha_v2 (deg below horizontal)
CH2_TAB1_TWOMASS = MappingProxyType({"lam": 0.252, "mu": 0.269, "log10_d": 7.45, "v2": 5.31, "alpha_v2_deg": 32.7})
#: ch. II Tab. 1, the SDs of the two-mass model's lam and mu over the 30 fits
CH2_TAB1_TWOMASS_SD = MappingProxyType({"lam": 0.049, "mu": 0.064})

# ---- ch. III: the three-segment spring leg, its tables as printed (strings: the printed digits are the claim) ----
#: ch. III Tab. 1: lambda2 / lambda1 -> (phi23,Crit, phi12,Ref) in degrees
CH3_TAB1 = MappingProxyType({"1.0": ("90", "0"), "1.25": ("126.9", "36.9"), "1.5": ("138.2", "48.1"),
                             "2.0": ("150.0", "58.8"), "2.5": ("156.4", "65.1"), "3.0": ("160.5", "70.1"),
                             "10": ("174.3", "81.2")})
#: ch. III Tab. 2: nu -> (lambda2,Crit, phiB,Crit deg, phi0,Crit deg)
CH3_TAB2 = MappingProxyType({"0.5": ("0.483", "36.7", "100.8"), "1.0": ("0.464", "54.7", "135.8"),
                             "1.5": ("0.442", "71.6", "157.5"), "2.0": ("0.414", "90.0", "171.0"),
                             "2.5": ("0.380", "114.1", "178.2")})

WOBBLING = MappingProxyType({
    "fraction": 0.7,          # soft share of shank and thigh mass (choice, docs/provenance.md)
    "log10_d": CH2_TAB1_TWOMASS["log10_d"],  # ch. II Tab. 1 model value, for the lumped distal mass m2
    "nu": 3.0,                # ch. II: 2.5-4.5; 3 as in ch. V Eq. 1
    "c_over_d": 1.0,          # m/s: c = d * 1 m/s, the form of ch. V Eq. 1 (ch. II gives no c)
    "mu": CH2_TAB1_TWOMASS["mu"],            # ch. II Tab. 1: m2 / m1
    "body_mass": CH2_REFERENCE["mass"],      # ch. II: m = 75 kg, to size m2 = mu / (1 + mu) m
})
