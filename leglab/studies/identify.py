"""Identify what the thesis leaves open in its long jumper from what it reports (issue 20, item 2).

The thesis states its optimal stimulation completely (:data:`leglab.physics.params.THESIS_OPTIMUM_ONSETS`) and
reports its outcomes (ch. V Results).  Forward-simulating that stimulation in the thesis's model as its Methods
describe it -- heel fixation (phi_1 fixed while M01 < 0), the ball law of Eq. 1 (with deviation D1, see
docs/provenance.md), Tab. 1 muscles -- leaves unknowns the thesis does not print: the segment angular velocities
at touch-down (only the COM and the ball velocity are given), the foot's touch-down orientation ("almost flat",
ch. III Discussion) and, as a second fit, the series-elastic compliance (aponeurosis, ch. V Discussion).

:func:`identify` fits them by weighted least squares: each residual is (model - thesis) / precision, the precision
being what the thesis's own wording allows (:data:`TARGETS`; "4-8 kN" is 6 +- 2 kN, "~115 ms" is +- 15 ms, ...).
The thesis's measured ball velocity enters as two more residuals.  Held-out results (:data:`HELD_OUT`) are not
fitted and are reported afterwards as the identified model's test.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from leglab.jumpers import longjump
from leglab.physics import params
from leglab.util.errors import InfeasibleTouchdown, SimulationDiverged
from leglab.util.validate import ArgumentError, keys, number

#: fitted outcomes of the thesis's optimum (ch. V Results): key, thesis value, precision (the residual's unit), source
TARGETS = (
    ("distance_m", 5.72, 0.15, "ch. V Results: JD 5.72 m (+- 0.15 m: the issue's tolerance)"),
    ("contact_time_s", 0.115, 0.015, "ch. V Results: contact ~115 ms"),
    ("passive_peak_N", 6000.0, 2000.0, "ch. V Results: passive peak 4-8 kN"),
    ("passive_peak_time_s", 0.040, 0.005, "ch. V Results: within the first 30-40 ms (one-sided: only a later "
     "peak counts)"),
    ("active_peak_N", 3500.0, 1000.0, "ch. V Results: active peak 2.5-4.5 kN"),
    ("active_peak_rel", 0.5, 0.1, "ch. V Results: at about half the contact time"),
    ("k_act_N_per_m", 17800.0, 3560.0, "ch. V Results: k_ACT 17.8 kN/m (+- 20 %)"),
    ("stv", 0.154, 0.05, "ch. V Results: STV 15.4 % (+- 5 points)"),
    ("knee_flexion_deg", 25.0, 5.0, "ch. V Results: knee flexion 25 deg"),
    ("ankle_flexion_deg", 30.0, 5.0, "ch. V Results: ankle flexion 30 deg"),
)
#: Fig. 6's timings, targets since issue 30 (before, scorecard claims only): the cause-isolation study
#: (leglab.studies.mechanics, docs/mechanics.md) shows they carry information on the touch-down rates (omega_shank x 0.5
#: delays RF's fibre extension from 0.4 to 35 ms) and that no touch-down fibre state moves them
FIG6_TARGETS = (
    ("SOL_ce_onset_s", 0.025, 0.005, "ch. V Fig. 6: SOL fibre extension delayed by about 20-30 ms"),
    ("VAS_ce_onset_s", 0.025, 0.005, "ch. V Fig. 6: VAS fibre extension delayed by about 20-30 ms"),
    ("RF_ce_onset_s", 0.025, 0.005, "ch. V Fig. 6: RF fibre extension delayed by about 20-30 ms"),
)
#: leglab 0.3's targets (issue 20), kept to reproduce its identification (``identify(targets=LEGLAB_0_3_TARGETS)``)
LEGLAB_0_3_TARGETS = TARGETS
TARGETS = TARGETS + FIG6_TARGETS
#: the thesis's measured ball velocity at touch-down (ch. II Tab. 1: 3.96 m/s at 30.05 deg downward); precision
#: 0.3 m/s per component (a video estimate; leglab's choice, docs/provenance.md)
BALL_VELOCITY = (3.96 * math.cos(math.radians(30.05)), -3.96 * math.sin(math.radians(30.05)))
BALL_VELOCITY_PRECISION = 0.3
#: ch. V results kept out of the fit, reported as the identified model's test
HELD_OUT = (
    ("sol_peak_rel", 0.47, "ch. V Discussion: SOL force peak at 0.47 t_C"),
    ("vas_peak_rel", 0.43, "ch. V Discussion: VAS force peak at 0.43 t_C"),
    ("sol_peak_fmax", 1.3, "ch. V Results: SOL peak 1.3 F_MAX"),
    ("vas_peak_fmax", 1.2, "ch. V Results: VAS peak 1.2 F_MAX"),
    ("rc_active_min", 0.4, "ch. V Results: R_C 0.4-0.8 during the active phase (lower end)"),
    ("rc_active_max", 0.8, "ch. V Results: R_C 0.4-0.8 during the active phase (upper end)"),
)
#: targets the thesis states as an upper limit: a value below counts as met (residual 0)
ONE_SIDED = ("passive_peak_time_s",)
#: a residual where the model has no such quantity (no active peak, no take-off): this many precisions off
MISSING = 4.0


@dataclass(frozen=True)
class Unknown:
    """One quantity the thesis does not print: its default, the search range and where the range comes from."""

    name: str
    default: float
    lo: float
    hi: float
    source: str


_FLAT = 180.0 - params.SOLE_ANGLE_DEG  # phi_1 of a flat foot, heel on the ground (deg)
#: the touch-down unknowns (absolute segment rates, rad/s, counter-clockwise positive; foot orientation, deg)
UNKNOWNS = (
    Unknown("omega_foot", params.TOUCHDOWN.omega_foot, 0.0, 20.0,
            "heel side falling onto the ground; 0 (no rotation) to 20 rad/s"),
    Unknown("omega_shank", params.TOUCHDOWN.omega_shank, -15.0, 0.0, "forward rotation over the ball, 0-15 rad/s"),
    Unknown("omega_thigh", params.TOUCHDOWN.omega_thigh, -12.0, 2.0,
            "backward sweep ('active landing', Koh & Hay 1990), up to 12 rad/s"),
    Unknown("omega_trunk", params.TOUCHDOWN.omega_trunk, -8.0, 2.0, "HATL rotation, -8 to 2 rad/s"),
    Unknown("foot_deg", params.TOUCHDOWN.foot_deg, _FLAT - 8.0, _FLAT + 2.0,
            "'almost flat' (ch. III Discussion): flat is 154.2 deg (heel on the ground); -8/+2 deg"),
)
#: the second fit's extra unknown: the SE strain factor (1 = Tab. 1's tendon only; 2.30 = with aponeurosis)
SE_UNKNOWN = Unknown("se_compliance", 1.0, 1.0, params.APONEUROSIS_COMPLIANCE,
                     "1 (Tab. 1 tendon) to 2.30 (ch. IV's VAS series elasticity with aponeurosis)")
#: the thesis's Methods: heel fixation
HEEL = {"mode": "fixation"}


def outcomes(result) -> dict:
    """The fitted and held-out quantities of one jump (None where the jump has no such quantity)."""
    from leglab import analysis
    s = analysis.summary(result)
    tc = result.contact_time
    mp = s["muscle_peaks"]
    rc = s.get("rc_active_range")
    out = {k: s.get(k) for k, *_ in TARGETS}
    out["distance_m"] = result.distance
    out["active_peak_rel"] = None if s["active_peak_time_s"] is None or not tc else s["active_peak_time_s"] / tc
    f_sol, f_vas = params.THESIS_MUSCLE_TABLE["SOL"][0], params.THESIS_MUSCLE_TABLE["VAS"][0]
    out |= {"sol_peak_rel": mp["SOL"]["time_rel"], "vas_peak_rel": mp["VAS"]["time_rel"],
            "sol_peak_fmax": mp["SOL"]["force_N"] / f_sol, "vas_peak_fmax": mp["VAS"]["force_N"] / f_vas,
            "rc_active_min": None if rc is None else rc[0], "rc_active_max": None if rc is None else rc[1]}
    out |= {f"{m}_ce_onset_s": t for m, t in analysis.ce_extension_onsets(result).items() if m in ("SOL", "VAS", "RF")}
    return out


def touchdown_of(values: Mapping[str, float]) -> params.TouchDown:
    """The touch-down state with the touch-down unknowns set (the rest as :data:`leglab.physics.params.TOUCHDOWN`)."""
    return longjump.make_touchdown(**{u.name: float(values[u.name]) for u in UNKNOWNS if u.name in values})


def ball_velocity(td: params.TouchDown) -> np.ndarray:
    """The ball's velocity at touch-down that the segment rates imply (m/s)."""
    v_ball, _ = longjump.touchdown_velocities(td, longjump.touchdown_posture(td))
    return np.asarray(v_ball, float)


def residuals(values: Mapping[str, float], onsets: Mapping[str, float] | None = None,
              targets: Sequence[tuple] = TARGETS) -> tuple:
    """Scaled residuals (model - thesis) / precision of one parameter set, and the outcomes (``targets``:
    :data:`TARGETS`, or with :data:`FIG6_TARGETS` appended).

    Returns:
        (residual vector in the order of :data:`TARGETS` then the two ball-velocity components, outcomes dict
        or None where the jump failed).
    """
    onsets = dict(params.THESIS_OPTIMUM_ONSETS) if onsets is None else onsets
    n = len(targets) + 2
    try:  # a candidate outside the feasible touch-down region (its ranges, a posture that exists)
        td = touchdown_of(values)
        longjump.touchdown_posture(td)
        jumper = longjump.LongJumper(touchdown=td, heel=HEEL, se_compliance=float(values.get("se_compliance", 1.0)))
    except ArgumentError:
        return np.full(n, 3 * MISSING), None
    try:
        r = longjump.simulate(onsets, jumper)
    except (InfeasibleTouchdown, SimulationDiverged):
        return np.full(n, 3 * MISSING), None
    if r.distance is None:
        return np.full(n, 3 * MISSING), None
    out = outcomes(r)
    res = [MISSING if out[k] is None else (max(out[k] - v, 0.0) if k in ONE_SIDED else out[k] - v) / p
           for k, v, p, _ in targets]
    res += list((ball_velocity(td) - np.array(BALL_VELOCITY)) / BALL_VELOCITY_PRECISION)
    return np.array(res, float), out


class _Cost:
    """-(sum of squared scaled residuals) of a point in box-width units (for the maximiser); picklable."""

    def __init__(self, unknowns, onsets, targets=TARGETS):
        self.unknowns, self.onsets, self.targets = unknowns, onsets, targets

    def values(self, y):
        y = np.clip(np.asarray(y, float), 0.0, 1.0)
        return {u.name: u.lo + (u.hi - u.lo) * v for u, v in zip(self.unknowns, y)}

    def __call__(self, y):
        return -float(np.sum(residuals(self.values(y), self.onsets, self.targets)[0] ** 2))


@dataclass
class Identification:
    """The fitted unknowns, residuals per target, held-out results and sensitivities of one identification."""

    values: dict
    cost: float
    residuals: dict
    outcomes: dict
    held_out: dict
    sensitivity: dict
    converged: bool
    message: str
    n_evaluations: int
    unknowns: list = field(default_factory=list)

    def position_in_range(self) -> dict:
        """Where each fitted value sits in its range: 0 = lower end, 1 = upper end."""
        return {u.name: (self.values[u.name] - u.lo) / (u.hi - u.lo) for u in self.unknowns}


def identify(*, se: bool = False, onsets: Mapping[str, float] | None = None, max_evaluations: int = 1500,
             seed: int = 0, n_starts: int = 2, progress: bool = True, start: Mapping[str, float] | None = None,
             bounds: Mapping[str, Sequence[float]] | None = None,
             targets: Sequence[tuple] | None = None) -> Identification:
    """Fit the touch-down unknowns (and with ``se`` the SE compliance) so that the thesis's stimulation reproduces
    the thesis's outcomes: CMA-ES starts + Nelder-Mead polish on the summed squared scaled residuals.

    Args:
        se: also fit the SE compliance (the second fit).
        onsets: the stimulation; None for the thesis's (:data:`leglab.physics.params.THESIS_OPTIMUM_ONSETS`).
        max_evaluations: simulations in all (split between the starts; 4/5 CMA-ES, 1/5 polish).
        seed: base seed of the starts.
        n_starts: independent starts.
        progress: show a progress bar.
        start: a first start point (unknown -> value); None for the defaults.
        bounds: unknown -> (lo, hi) replacing :data:`UNKNOWNS`' ranges.
        targets: the fitted outcomes; None for :data:`TARGETS` (leglab 0.3's: :data:`LEGLAB_0_3_TARGETS`).

    Returns:
        An :class:`Identification`; ``converged`` is False (with the residuals beyond one precision in
        ``message``) when any target is outside its precision.
    """
    from leglab.optimization.longjump import MIN_PER_START
    from leglab.optimization.search import multistart
    unknowns = list(UNKNOWNS) + ([SE_UNKNOWN] if se else [])
    names = [u.name for u in unknowns]
    if bounds:
        bounds = keys("bounds", bounds, names, what="range", key="unknown", required=False)
        new = []
        for u in unknowns:
            if u.name in bounds:
                lo, hi = (number(f"bounds[{u.name!r}]", b) for b in bounds[u.name])
                if not lo < hi:
                    raise ValueError(f"bounds[{u.name!r}] = {[lo, hi]}: need lo < hi")
                u = replace(u, lo=lo, hi=hi)
            new.append(u)
        unknowns = new
    n_starts = number("n_starts", n_starts, 1, 100, integer=True)
    max_evaluations = number("max_evaluations", max_evaluations, MIN_PER_START * n_starts, None, integer=True)
    targets = TARGETS if targets is None else tuple(targets)
    cost = _Cost(unknowns, dict(params.THESIS_OPTIMUM_ONSETS) if onsets is None else dict(onsets), targets)
    first = start or {u.name: u.default for u in unknowns}
    y0 = np.array([(min(max(first.get(u.name, u.default), u.lo), u.hi) - u.lo) / (u.hi - u.lo) for u in unknowns])
    rng = np.random.default_rng(seed)
    starts = [y0] + [rng.random(len(unknowns)) for _ in range(n_starts - 1)]
    per = max_evaluations // n_starts
    res = multistart(cost, np.zeros(len(unknowns)), np.ones(len(unknowns)), evaluations_per_start=per - per // 5,
                     polish_evaluations=per // 5, sigma0=0.15, seed=seed, progress=progress,
                     desc="identify the long jumper", starts=starts)
    values = cost.values(res.x)
    r, out = residuals(values, cost.onsets, targets)
    labels = [k for k, *_ in targets] + ["ball_vx", "ball_vy"]
    sens = sensitivity(cost, res.x, labels)
    converged = bool(np.all(np.abs(r) <= 1.0))
    msg = ("every target within its precision" if converged else
           "not every target within its precision; last scaled residuals: "
           + ", ".join(f"{k} {v:+.2f}" for k, v in zip(labels, r) if abs(v) > 1.0))
    held = {k: {"model": None if out is None else out.get(k), "thesis": v, "source": src} for k, v, src in HELD_OUT}
    return Identification(values, float(np.sum(r ** 2)), dict(zip(labels, r.tolist())), out or {}, held, sens,
                          converged, msg, res.n_evaluations, unknowns)


def sensitivity(cost: _Cost, y: np.ndarray, labels: Sequence[str], step: float = 0.01) -> dict:
    """Finite differences of the scaled residuals over each unknown's range (``step`` of the range each side).

    A side whose jump fails (no take-off, an infeasible preactivation) is dropped and the difference taken
    one-sided from the fitted point; an unknown with both sides failing has no column.

    Returns:
        ``{"jacobian": {unknown: {residual: d r / d (unknown / range)}}, "singular_values": [...],
        "pinned": {unknown: column norm}, "one_sided": [...], "failed": [...]}`` -- a small column norm means the
        targets hardly pin that unknown down.
    """
    r0, _ = residuals(cost.values(y), cost.onsets, cost.targets)
    jac, one_sided, failed = {}, [], []
    for i, u in enumerate(cost.unknowns):
        pts = []
        for sgn in (1.0, -1.0):
            z = y.copy()
            z[i] = min(1.0, max(0.0, y[i] + sgn * step))
            r, out = residuals(cost.values(z), cost.onsets, cost.targets)
            if out is not None and z[i] != y[i]:
                pts.append((z[i], r))
        if len(pts) == 2:
            jac[u.name] = (pts[0][1] - pts[1][1]) / (pts[0][0] - pts[1][0])
        elif len(pts) == 1:
            jac[u.name] = (pts[0][1] - r0) / (pts[0][0] - y[i])
            one_sided.append(u.name)
        else:
            failed.append(u.name)
    names = [u.name for u in cost.unknowns if u.name in jac]
    mat = np.column_stack([jac[k] for k in names]) if names else np.zeros((len(labels), 0))
    return {"jacobian": {k: dict(zip(labels, jac[k].tolist())) for k in names},
            "singular_values": np.linalg.svd(mat, compute_uv=False).tolist() if names else [],
            "pinned": {k: float(np.linalg.norm(jac[k])) for k in names}, "one_sided": one_sided, "failed": failed}
