"""The ch. V long jumper as MuJoCo-free inputs: names, steps, soft masses, contact laws, touch-down state, onsets.

Everything here is derived from :mod:`leglab.physics.params` by the thesis's (and VSB's) equations, without MuJoCo:
the MJCF model (:mod:`leglab.jumpers.longjump`) and its independent check, the planar twin
(:mod:`leglab.twins.planar`), both build themselves from these inputs and nothing else of each other.
"""
from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq

from leglab.physics import params
from leglab.physics.chain import Chain
from leglab.physics.optima import (  # noqa: F401  (re-exported: the stored optima are long-jumper inputs)
    DATA,
    OPTIMUM_FILE,
    OPTIMUM_FILE_WOBBLING,
    OPTIMUM_KINDS,
    optimum_file,
    stored_optimum,
)
from leglab.physics.stimulation import check_longjump_onsets  # noqa: F401  (re-exported with the jumper)
from leglab.util import validate
from leglab.util.validate import choice, flag, number

MUSCLES = params.MUSCLES
BODIES = ("foot", "shank", "thigh", "hatl")
JOINTS = ("ball", "ankle", "knee", "hip")
#: the rigid skeleton's coordinates: the ball's world position (x, z: MJCF names, z up), the foot angle, the joints
COORDINATES = ("ball_x", "ball_z") + JOINTS
DEFAULT_VARIANT = "vansoest1993"
DEFAULT_TIMESTEP = 2e-4  # s, RK4; chosen by measured convergence (docs/accuracy.md)
STABLE_TIMESTEP = 4e-4   # s; above it the default jump's distance is off by 0.25 m at 0.5 ms (docs/provenance.md)


def check_timestep(timestep: float | None) -> float:
    """The RK4 step (s): None for :data:`DEFAULT_TIMESTEP`, else in (0, 0.001]; above :data:`STABLE_TIMESTEP` a
    RuntimeWarning says the results may be wrong (measured: 0.4 ms is within 0.14 mm, 0.5 ms off by 0.25 m)."""
    dt = DEFAULT_TIMESTEP if timestep is None else number("timestep (s)", timestep, 0.0, 1e-3, lo_open=True)
    if dt > STABLE_TIMESTEP:
        warnings.warn(f"timestep = {dt} s is near RK4's stability limit for the long jumper (measured: 0.4 ms is "
                      f"within 0.14 mm, 0.5 ms off by 0.25 m; docs/provenance.md); results may be wrong",
                      RuntimeWarning, stacklevel=3)
    return float(dt)


def muscle_constants(variant: str = DEFAULT_VARIANT, se_compliance: float = 1.0) -> params.MuscleConstants:
    """One variant's muscle constants (VSB §6) with every MTC's SE strain at F_MAX scaled by ``se_compliance``.

    ``se_compliance`` scales the SE strain at F_MAX of every MTC (VSB §4b: 4 %); values above 1 add the
    compliance of the aponeurosis, which the thesis names as a cause of its high STV (ch. V Discussion;
    :data:`leglab.physics.params.APONEUROSIS_COMPLIANCE` is ch. IV's VAS series elasticity relative to Tab. 1's).
    """
    choice("variant", variant, params.VARIANTS)
    number("se_compliance", se_compliance, 0.25, 5.0)
    const = params.VARIANTS[variant]
    if se_compliance != 1.0:
        const = replace(const, se_strain=const.se_strain * se_compliance)
    return const


def wobbling_masses(fraction: float = params.WOBBLING["fraction"]):
    """Soft-tissue masses of shank and thigh and their coupling constants (thesis ch. II Eqs. 6, 9).

    Ch. II's d (Tab. 1) belongs to the lumped distal mass m2 = mu/(1+mu) * 75 kg; each segment's soft
    mass gets c and d scaled by m_i / m2 so its coupling has the same acceleration response.
    """
    number("wobble fraction", fraction, 0.0, 1.0, lo_open=True, hi_open=True)
    w = params.WOBBLING
    m2 = w["mu"] / (1.0 + w["mu"]) * w["body_mass"]
    d_ref = 10.0 ** w["log10_d"]
    seg = params.ONE_LEG_SEGMENTS
    out = {}
    for k, name in ((1, "shank"), (2, "thigh")):
        m = fraction * seg.mass[k]
        d = d_ref * m / m2
        out[name] = {"mass": m, "c": d * w["c_over_d"], "d": d, "nu": w["nu"], "com": seg.com[k],
                     "inertia": fraction * seg.inertia[k], "length": seg.length[k]}
    return out


def ball_contact_law(overrides: dict | None = None) -> dict:
    """The ball-contact law (:data:`leglab.physics.params.BALL_CONTACT`) with ``overrides`` applied and checked."""
    law = validate.overrides("ball_law", params.BALL_CONTACT, overrides)
    for key, v in law.items():
        if key == "mu":
            number("ball_law['mu']", v, 0.0, None, finite=False, note=" (inf: no friction cone)")
        else:
            number(f"ball_law[{key!r}]", v, 0.0, None, lo_open=key in ("d_y", "v_unit", "exponent"))
    return law


def heel_law(overrides: dict | None = None) -> dict:
    """The heel law (:data:`leglab.physics.params.HEEL_PAD`) with ``overrides`` applied and checked."""
    law = validate.overrides("heel", params.HEEL_PAD, overrides)
    choice("heel mode", law["mode"], params.HEEL_MODES)
    ranges = {"d": (0.0, 1e13), "exponent": (1.0, 5.0), "v_unit": (1e-3, 100.0), "lever": (0.05, 0.3)}
    for key, (lo, hi) in ranges.items():
        number(f"heel {key}", law[key], lo, hi, lo_open=True)
    return law


def touchdown_posture(td: params.TouchDown = params.TOUCHDOWN, segments: params.SegmentSet | None = None):
    """Joint angles (ball, ankle, knee, hip) in rad for the touch-down state.

    Foot angle, inner knee angle and trunk orientation are given; the ankle angle is solved so that the
    leg (ball -> COM) makes the angle of attack ``alpha0_deg`` with the ground, COM behind the ball.
    """
    check_touchdown(td)
    chain = Chain(segments or params.ONE_LEG_SEGMENTS)
    phi1 = math.radians(td.foot_deg)
    knee = math.radians(180.0 - td.knee_deg)

    def phi(ankle):
        p = np.cumsum([phi1, ankle, knee, 0.0])
        p[3] = math.radians(td.trunk_deg)
        return p

    def angle(ankle):
        c = chain.com_position(phi(ankle))
        return math.degrees(math.atan2(c[1], -c[0])) - td.alpha0_deg

    lo, hi = -2.2, -0.1  # the ankle's range
    if angle(lo) * angle(hi) > 0:
        raise validate.ArgumentError(f"no ankle angle in [{lo}, {hi}] rad gives alpha0_deg = {td.alpha0_deg} with knee_deg = "
                         f"{td.knee_deg}, foot_deg = {td.foot_deg}, trunk_deg = {td.trunk_deg}")
    p = phi(brentq(angle, lo, hi, xtol=1e-14))
    pts = chain.joint_positions(p)
    if np.any(pts[1:, 1] < 0.0):
        raise validate.ArgumentError(f"touch-down posture starts under the ground: joint heights {np.round(pts[:, 1], 3)} m")
    return np.diff(p, prepend=0.0)


def touchdown_velocities(td: params.TouchDown, theta, segments: params.SegmentSet | None = None):
    """Ball velocity and joint angular velocities at touch-down.

    ``td.velocities == "segments"`` (default): the absolute segment angular velocities ``td.omega_*`` are
    given (docs/provenance.md: derived from the thesis's measured velocities) and the ball moves so that the
    whole-body COM has the velocity (v0x, v0y).
    ``"least_kinetic_energy"`` (leglab 0.1): the ball moves with the measured foot velocity (``foot_speed``
    at ``foot_dir_deg`` downward, thesis ch. II Tab. 1), the foot does not rotate, and the shank, thigh and
    HATL angular velocities are those of least kinetic energy of the motion relative to the ball,
    min 1/2 phi'^T M(phi) phi', that give the COM velocity (v0x, v0y).
    Returns ((v_ball_x, v_ball_y), joint angular velocities (ball, ankle, knee, hip)).
    """
    chain = Chain(segments or params.ONE_LEG_SEGMENTS)
    phi = np.cumsum(theta)
    jac = np.column_stack([chain.com_velocity(phi, e) for e in np.eye(4)])  # COM velocity per phi'_k
    v_com = np.array([td.v0x, td.v0y])
    if td.velocities == "segments":
        dphi = np.array([td.omega_foot, td.omega_shank, td.omega_thigh, td.omega_trunk])
        return v_com - jac @ dphi, np.diff(dphi, prepend=0.0)
    a = math.radians(td.foot_dir_deg)
    v_ball = np.array([td.foot_speed * math.cos(a), -td.foot_speed * math.sin(a)])
    rel = v_com - v_ball
    free = slice(1, 4)  # phi'_1 = 0: the foot does not rotate at touch-down
    jf = jac[:, free]
    m_inv_jt = np.linalg.solve(chain.mass_matrix(phi)[free, free], jf.T)
    dphi = np.zeros(4)
    dphi[free] = m_inv_jt @ np.linalg.solve(jf @ m_inv_jt, rel)
    return v_ball, np.diff(dphi, prepend=0.0)


def check_touchdown(td: params.TouchDown) -> None:
    """Raise ArgumentError naming the first touch-down field outside its range (SI / degrees at the interface)."""
    checks = (("v0x", td.v0x, 0.0, 15.0), ("v0y", td.v0y, -3.0, 3.0), ("alpha0_deg", td.alpha0_deg, 30.0, 90.0),
              ("knee_deg", td.knee_deg, 90.0, 180.0), ("foot_deg", td.foot_deg, 90.0, 180.0),
              ("trunk_deg", td.trunk_deg, 45.0, 135.0), ("foot_speed", td.foot_speed, 0.0, 15.0),
              ("foot_dir_deg", td.foot_dir_deg, -30.0, 90.0), ("omega_foot", td.omega_foot, -40.0, 40.0),
              ("omega_shank", td.omega_shank, -40.0, 40.0), ("omega_thigh", td.omega_thigh, -40.0, 40.0),
              ("omega_trunk", td.omega_trunk, -40.0, 40.0))
    for name, v, lo, hi in checks:
        unit = " (rad/s)" if name.startswith("omega") else " (deg)" if name.endswith("_deg") else ""
        note = " (180 is full knee extension: larger is beyond full knee extension)" if name == "knee_deg" else ""
        number(f"touch-down {name}{unit}", v, lo, hi, note=note)
    choice("touch-down fibres", td.fibres, params.FIBRE_STATES)
    choice("touch-down velocities", td.velocities, params.TOUCHDOWN_VELOCITY_MODES)


def check_onset_rows(onset_rows: object) -> np.ndarray:
    """Many onset sets as rows (n, 6) in :data:`MUSCLES` order, checked as :func:`check_longjump_onsets` checks one.

    Args:
        onset_rows: (n, 6) onsets (s; negative = N_PREACT), or one row (6,).

    Returns:
        A C-contiguous float array (n, 6).

    Raises:
        ArgumentError: naming the first bad row, muscle and value.
    """
    try:
        rows = np.ascontiguousarray(onset_rows, float)
    except (TypeError, ValueError) as exc:
        raise validate.ArgumentError(f"onset_rows must be numbers, (n, {len(MUSCLES)}) in the order {MUSCLES}: {exc}") \
            from None
    if rows.ndim == 1 and rows.size == len(MUSCLES):
        rows = rows[None, :]
    if rows.ndim != 2 or rows.shape[1] != len(MUSCLES):
        raise validate.ArgumentError(f"onset_rows has shape {rows.shape}; expected (n, {len(MUSCLES)}), columns {MUSCLES}")
    bad = np.argwhere(~(np.isfinite(rows) & (rows >= -1.0)))
    if bad.size:
        i, j = bad[0]
        number(f"onset_rows[{i}] {MUSCLES[j]}", float(rows[i, j]), -1.0, None,
               note=" (a preactivation level N_PREACT = -onset is at most 1)")
    return rows


def make_touchdown(touchdown: params.TouchDown | None = None, **overrides: object) -> params.TouchDown:
    """A touch-down state with some fields changed, checked.

    Args:
        touchdown: the state to start from; None for :data:`leglab.physics.params.TOUCHDOWN`.
        **overrides: fields of :class:`~leglab.physics.params.TouchDown` (v0x, v0y, alpha0_deg, knee_deg,
            foot_deg, trunk_deg, omega_*, velocities, fibres).

    Returns:
        The new touch-down state.
    """
    td = touchdown or params.TOUCHDOWN
    unknown = sorted(set(overrides) - set(td.__dataclass_fields__))
    if unknown:
        raise validate.ArgumentError(f"unknown touch-down override(s) {unknown}; allowed: {sorted(td.__dataclass_fields__)}")
    td = replace(td, **overrides)
    check_touchdown(td)
    return td


# ---- the definition: one jumper apart from its stimulation ----------------------------------------------
class _Law:
    """A contact law's constants as a frozen dataclass: checked when made by the law's one check (``CHECK``, the
    function that also takes override mappings), made from overrides by :meth:`of`, plain values by :meth:`as_dict`."""

    CHECK = staticmethod(lambda overrides: overrides)

    def __post_init__(self):
        type(self).CHECK(self.as_dict())

    @classmethod
    def of(cls, law):
        """A law as given, or the default with the overrides of a mapping (None: the default)."""
        return law if isinstance(law, cls) else cls(**cls.CHECK(law))

    def as_dict(self) -> dict:
        return {f: getattr(self, f) for f in self.__dataclass_fields__}


@dataclass(frozen=True)
class BallLaw(_Law):
    """The ball contact's constants (thesis ch. V Eq. 1a,b with leglab's damped, friction-limited horizontal law;
    defaults :data:`leglab.physics.params.BALL_CONTACT`, docs/provenance.md D1).  Checked when made."""

    CHECK = staticmethod(ball_contact_law)

    d_x: float = params.BALL_CONTACT["d_x"]
    d_y: float = params.BALL_CONTACT["d_y"]
    exponent: float = params.BALL_CONTACT["exponent"]
    v_unit: float = params.BALL_CONTACT["v_unit"]
    x_exponent: float = params.BALL_CONTACT["x_exponent"]
    x_tau: float = params.BALL_CONTACT["x_tau"]
    mu: float = params.BALL_CONTACT["mu"]


@dataclass(frozen=True)
class HeelLaw(_Law):
    """The heel: ``mode`` "fixation" (the thesis's unilateral limit on the foot angle, ch. V Methods) or "pad"
    (leglab 0.2's compliant heel pad), and the pad's constants (defaults :data:`leglab.physics.params.HEEL_PAD`).
    Checked when made."""

    CHECK = staticmethod(heel_law)

    mode: str = params.HEEL_PAD["mode"]
    d: float = params.HEEL_PAD["d"]
    exponent: float = params.HEEL_PAD["exponent"]
    v_unit: float = params.HEEL_PAD["v_unit"]
    lever: float = params.HEEL_PAD["lever"]


@dataclass(frozen=True)
class LongJumper:
    """One ch. V long jumper and its touch-down, apart from its stimulation: the value both engines (the MJCF model,
    :func:`leglab.jumpers.longjump.build_model`, and the planar twin) are built from.  Frozen and checked when made.

    Fields: ``wobbling`` the soft-tissue model; ``variant`` the VSB §6 muscle variant; ``touchdown`` the touch-down
    state (:class:`~leglab.physics.params.TouchDown`); ``wobble_fraction`` the wobbling share of the shank and thigh
    masses; ``ball_law`` and ``heel`` the contact laws (:class:`BallLaw`, :class:`HeelLaw`; a mapping is taken as
    overrides of the default); ``se_compliance`` the SE strain scale (:func:`muscle_constants`); ``timestep`` the
    RK4 step (s; None for :data:`DEFAULT_TIMESTEP`, :func:`check_timestep`); ``t_max`` the longest contact
    simulated (s); ``flight`` the time simulated after take-off (s, for videos).  The stimulation (onsets) is a
    separate value (:func:`check_longjump_onsets`).
    """

    wobbling: bool = False
    variant: str = DEFAULT_VARIANT
    touchdown: params.TouchDown = params.TOUCHDOWN
    wobble_fraction: float = params.WOBBLING["fraction"]
    ball_law: BallLaw = BallLaw()
    heel: HeelLaw = HeelLaw()
    se_compliance: float = 1.0
    timestep: float = DEFAULT_TIMESTEP
    t_max: float = 0.4
    flight: float = 0.0

    def __post_init__(self):
        flag("wobbling", self.wobbling)
        choice("variant", self.variant, params.VARIANTS)
        if not isinstance(self.touchdown, params.TouchDown):
            raise validate.ArgumentError(f"touchdown = {self.touchdown!r} is not a TouchDown "
                                         f"(leglab.physics.params.TouchDown; make_touchdown() builds one)")
        check_touchdown(self.touchdown)
        number("wobble_fraction", self.wobble_fraction, 0.0, 1.0, lo_open=True, hi_open=True)
        number("se_compliance", self.se_compliance, 0.25, 5.0)
        number("t_max (s)", self.t_max, 0.0, 2.0, lo_open=True)
        number("flight (s)", self.flight, 0.0, 2.0)
        set_ = object.__setattr__  # frozen: the checked, resolved values are stored once, here
        set_(self, "ball_law", BallLaw.of(self.ball_law))
        set_(self, "heel", HeelLaw.of(self.heel))
        set_(self, "timestep", check_timestep(self.timestep))
        if self.heel.mode == "pad" and self.touchdown.foot_deg > 180.0 - params.SOLE_ANGLE_DEG + 1e-9:
            raise validate.ArgumentError(
                f"touch-down foot_deg = {self.touchdown.foot_deg!r} starts the heel pad compressed (heel below the "
                f"ball's level); with heel mode 'pad' expected foot_deg <= {180.0 - params.SOLE_ANGLE_DEG}")

    def with_(self, **changes: object) -> LongJumper:
        """This jumper with some fields changed, checked again.

        Args:
            **changes: its own fields and those of its :class:`~leglab.physics.params.TouchDown` (``v0x``,
                ``alpha0_deg``, ``knee_deg`` ..., :func:`make_touchdown`).

        Returns:
            The new jumper (this one without changes).
        """
        own = {k: changes.pop(k) for k in list(changes) if k in self.__dataclass_fields__}
        if changes:
            own["touchdown"] = make_touchdown(own.get("touchdown", self.touchdown), **changes)
        return replace(self, **own) if own else self

    def as_dict(self, onsets: Mapping[str, float]) -> dict:
        """The jumper and its stimulation as plain values (a result's ``inputs``, JSON)."""
        return dict(onsets=dict(onsets), wobbling=self.wobbling, variant=self.variant,
                    touchdown=self.touchdown.__dict__, wobble_fraction=self.wobble_fraction if self.wobbling else None,
                    ball_law=self.ball_law.as_dict(), heel=self.heel.as_dict(), se_compliance=self.se_compliance)
