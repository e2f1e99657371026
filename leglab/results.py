"""The result types: one dataclass per model family, every field named, typed and in SI units.

Arrays share the time axis ``t`` (s).  ``grf`` is the ground reaction force on the body (Fx, Fy) in N, ``com`` /
``com_velocity`` the whole-body COM (x, y) in m and m/s with y up, ``joint_angles`` in rad (columns
``joint_names``).  Per-muscle traces are dicts muscle -> array: ``stim``, ``q`` (active state), ``lce`` and ``lse``
(m), ``fse`` (N).  Take-off values are None where the model did not take off.  ``scalars`` lists a family's scalar
outcomes (the fields named in its ``SCALARS``) as a dict, for tables and JSON.

Outputs of a result (video, figures, OpenSim files) live in :mod:`leglab.outputs`; analysis in
:mod:`leglab.analysis`.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import ClassVar, Protocol

import numpy as np

from leglab.util.io import atomic_path


def jsonable(x):
    """``x`` with numpy arrays and scalars turned into lists and floats (NaN and infinity into None)."""
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    if isinstance(x, (np.floating, float)):
        return float(x) if np.isfinite(x) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def _dict():
    return field(default_factory=dict)


@dataclass
class SimulationResult:
    """Time series of one simulation (the fields every model fills); families add their outcomes."""

    model: str
    t: np.ndarray
    grf: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    joint_names: tuple = ()
    joint_angles: np.ndarray | None = None
    joint_torques: np.ndarray | None = None
    muscles: tuple = ()
    stim: dict = _dict()
    q: dict = _dict()
    lce: dict = _dict()
    lse: dict = _dict()
    fse: dict = _dict()
    inputs: dict = _dict()

    #: names of the family's scalar outcome fields
    SCALARS: ClassVar[tuple] = ()

    @property
    def scalars(self) -> dict:
        """The scalar outcomes (fields in ``SCALARS``) as a new dict."""
        return {name: getattr(self, name) for name in self.SCALARS}

    def peak(self, component: int = 1, t_max: float | None = None) -> tuple[float, float]:
        """Maximum of a GRF component.

        Args:
            component: 0 for Fx, 1 for Fy.
            t_max: only samples up to this time (s) count; None for all.

        Returns:
            (value in N, time in s).
        """
        mask = np.ones_like(self.t, bool) if t_max is None else self.t <= t_max
        idx = int(np.argmax(np.where(mask, self.grf[:, component], -np.inf)))
        return float(self.grf[idx, component]), float(self.t[idx])

    def to_dict(self) -> dict:
        """JSON-safe summary: model, inputs, the scalar outcomes, peak vertical GRF and peak muscle forces."""
        fy, tfy = self.peak(1)
        # the squat jumper's scalars hold the same peak without units in the name: one key, with units
        scalars = {k: v for k, v in self.scalars.items() if k not in ("peak_grf_y", "peak_grf_y_time")}
        out = {
            "model": self.model,
            "inputs": self.inputs,
            **scalars,
            "peak_grf_y_N": fy,
            "peak_grf_y_time_s": tfy,
            "peak_fse_N": {m: float(np.max(v)) for m, v in self.fse.items()},
        }
        return jsonable(out)

    def save(self, path) -> None:
        """Write every array and the :meth:`to_dict` summary (key ``summary``, a JSON string) to one ``.npz``,
        atomically.

        Args:
            path: the ``.npz`` file to write.
        """
        arrays = {"t": self.t, "grf": self.grf, "com": self.com, "com_velocity": self.com_velocity}
        if self.joint_angles is not None:
            arrays["joint_angles"] = self.joint_angles
        for key in ("stim", "q", "lce", "lse", "fse"):
            for m, v in getattr(self, key).items():
                arrays[f"{key}_{m}"] = v
        arrays["summary"] = np.array(json.dumps(self.to_dict(), sort_keys=True))
        with atomic_path(path, suffix=".npz") as tmp:
            with open(tmp, "wb") as fh:
                np.savez(fh, **arrays)


@dataclass
class MuscleJumpResult(SimulationResult):
    """A jump of a MuJoCo model with leglab's Hill MTCs (VSB §4-5): per-muscle MTC length ``l_mtc`` (m),
    stimulation-side activation ``gamma`` and PE force ``f_pe`` (N); the raw ``qpos`` (for replay), the
    ``timestep`` (s) and the ``body_weight`` (N)."""

    l_mtc: dict = _dict()
    gamma: dict = _dict()
    f_pe: dict = _dict()
    qpos: np.ndarray | None = None
    timestep: float | None = None
    body_weight: float | None = None
    #: the rigid skeleton's coordinates, as named in the MJCF and the OpenSim model (root x, root z, root rotation,
    #: then the joints), and per sample their values (m / rad; the root translation is the root body's world
    #: position), speeds, accelerations (MuJoCo's qacc) and the generalised forces leglab applies on them besides
    #: gravity and inertia (N / N m): muscles, passive laws (contacts, MTC quadratic terms) and constraints (limits)
    coordinates: tuple = ()
    coordinate_values: np.ndarray | None = None
    coordinate_speeds: np.ndarray | None = None
    coordinate_accelerations: np.ndarray | None = None
    generalized_forces: np.ndarray | None = None


@dataclass
class SquatJumpResult(MuscleJumpResult):
    """The VSB squat jump: take-off time (s), COM (m) and COM velocity (m/s) at take-off, apex height (m, VSB §8),
    peak vertical GRF (N) and its time (s), and the joints whose range limit was reached before take-off."""

    takeoff_time: float | None = None
    takeoff_com: np.ndarray | None = None
    takeoff_velocity: np.ndarray | None = None
    apex_height: float | None = None
    peak_grf_y: float | None = None
    peak_grf_y_time: float | None = None
    limit_active_in_stance: list = field(default_factory=list)

    SCALARS: ClassVar[tuple] = ("takeoff_time", "takeoff_com", "takeoff_velocity", "apex_height", "peak_grf_y",
                                "peak_grf_y_time", "body_weight", "timestep", "limit_active_in_stance")


@dataclass
class LongJumpResult(MuscleJumpResult):
    """The ch. V long-jump take-off.

    Outcomes: contact time (s), COM velocity (m/s), COM and ball position (m) at take-off, the jump distance from
    the ball (m, ch. IV Eq. A10), take-off angle (deg) and speed (m/s), the preactivation N_PREACT per muscle and
    the active state q at touch-down.  Traces: ball position (m) and velocity (m/s), the torque of the ground on
    the foot about the ball M01 (N m; negative while the heel carries load: the heel pad's moment plus the heel
    fixation's constraint torque), the heel pad's share alone (``heel_pad_moment``, N m; 0 with the fixation) and the
    joint angular velocities (rad/s).
    """

    contact_time: float | None = None
    takeoff_velocity: np.ndarray | None = None
    takeoff_com: np.ndarray | None = None
    takeoff_ball: np.ndarray | None = None
    distance: float | None = None
    takeoff_angle_deg: float | None = None
    takeoff_speed: float | None = None
    preactivation: dict = _dict()
    q_touchdown: dict = _dict()
    ball: np.ndarray | None = None
    ball_velocity: np.ndarray | None = None
    ball_torque: np.ndarray | None = None
    heel_pad_moment: np.ndarray | None = None
    joint_velocities: np.ndarray | None = None

    SCALARS: ClassVar[tuple] = ("contact_time", "takeoff_velocity", "takeoff_com", "takeoff_ball", "distance",
                                "takeoff_angle_deg", "takeoff_speed", "timestep", "preactivation", "q_touchdown",
                                "body_weight")


@dataclass
class SpringMassResult(SimulationResult):
    """A ch. II spring-mass contact (simple, with leg lengthening, or the two-mass model).

    Outcomes: contact time (s), distance (m, ch. IV Eq. A10), take-off angle (deg), COM velocity (m/s) and
    position (m) at take-off, largest leg shortening against the rest length (m), peak leg force (N); for the
    two-mass model also the passive and active vertical GRF peaks (N, s) and the impulse share before the
    minimum between them.  Traces: leg length and rest length (m); two-mass: positions of m1 and m2 (m), the
    coupling coordinates dq, ds (m) and the leg length r1 (m).
    """

    contact_time: float | None = None
    distance: float | None = None
    takeoff_angle_deg: float | None = None
    takeoff_velocity: np.ndarray | None = None
    takeoff_com: np.ndarray | None = None
    max_leg_shortening: float | None = None
    peak_force: float | None = None
    passive_peak: float | None = None
    passive_peak_time: float | None = None
    active_peak: float | None = None
    active_peak_time: float | None = None
    passive_momentum_share: float | None = None
    leg_length: np.ndarray | None = None
    rest_length: np.ndarray | None = None
    m1: np.ndarray | None = None
    m2: np.ndarray | None = None
    dq: np.ndarray | None = None
    ds: np.ndarray | None = None
    r1: np.ndarray | None = None

    SCALARS: ClassVar[tuple] = ("contact_time", "distance", "takeoff_angle_deg", "takeoff_velocity", "takeoff_com",
                                "max_leg_shortening", "peak_force", "passive_peak", "passive_peak_time",
                                "active_peak", "active_peak_time", "passive_momentum_share")


@dataclass
class TwoSegResult(SimulationResult):
    """The ch. IV two-segment leg with one knee extensor.

    Outcomes: contact time (s), whether the knee reached the singular straight position, the muscle's F_MAX (N)
    and v_MAX (m/s), distance (m, Eq. A10), take-off angle (deg) and velocity (m/s), energy lost (J) and kept
    (ratio), the first (impact) peak of the leg force within 20 ms (N, s) and the peak leg force (N).  Traces: leg
    length, MTC length (m); PE, CE and leg forces (N); CE velocity (m/s); CE and SE strain; mechanical energy (J).
    """

    contact_time: float | None = None
    singular_knee: bool = False
    f_max: float | None = None
    v_max: float | None = None
    distance: float | None = None
    takeoff_angle_deg: float | None = None
    takeoff_velocity: np.ndarray | None = None
    energy_lost: float | None = None
    energy_ratio: float | None = None
    first_peak: float | None = None
    first_peak_time: float | None = None
    peak_force: float | None = None
    leg_length: np.ndarray | None = None
    l_mtc: np.ndarray | None = None
    f_pe: np.ndarray | None = None
    f_ce: np.ndarray | None = None
    f_g: np.ndarray | None = None
    v_ce: np.ndarray | None = None
    ce_strain: np.ndarray | None = None
    se_strain: np.ndarray | None = None
    energy: np.ndarray | None = None

    SCALARS: ClassVar[tuple] = ("contact_time", "singular_knee", "f_max", "v_max", "distance", "takeoff_angle_deg",
                                "takeoff_velocity", "energy_lost", "energy_ratio", "first_peak", "first_peak_time",
                                "peak_force")


@dataclass
class HopResult(SimulationResult):
    """A ch. III three-segment spring-leg contact: contact time (s), take-off velocity (m/s), largest leg
    shortening (m), peak leg force (N); trace: mechanical energy including the springs (J)."""

    contact_time: float | None = None
    takeoff_velocity: np.ndarray | None = None
    max_leg_shortening: float | None = None
    peak_force: float | None = None
    energy: np.ndarray | None = None

    SCALARS: ClassVar[tuple] = ("contact_time", "takeoff_velocity", "max_leg_shortening", "peak_force")


@dataclass
class SweepResult:
    """An angle-of-attack x stiffness sweep of a ch. II model (Fig. 5 A-I).

    Grids have shape (len(k), len(alpha0_deg)): jump ``distance`` (m; NaN without take-off), ``max_leg_shortening``
    (m) and ``max_active_force`` (N; the two-mass model's active peak, the others' peak force).  ``optimum``:
    {k (N/m), alpha0_deg, distance (m)} of the grid's best jump; ``minimal_stiffness`` the smallest k (N/m) whose
    best jump reaches 99 % of the optimum; ``best_alpha_per_k`` the best angle (deg) in each row.
    """

    model: str
    alpha0_deg: np.ndarray
    k: np.ndarray
    distance: np.ndarray
    max_leg_shortening: np.ndarray
    max_active_force: np.ndarray
    optimum: dict
    minimal_stiffness: float
    best_alpha_per_k: np.ndarray

    def edges(self, i: int | None = None, j: int | None = None) -> str:
        """Where grid point (row ``i`` of k, column ``j`` of alpha0_deg) lies on the grid's edge, as text ("" if
        inside); None for ``i`` and ``j``: the optimum's point.  A value taken at an edge depends on where the grid
        stops, so the scorecard shows it as not comparable."""
        if i is None and j is None:
            i, j = np.unravel_index(np.nanargmax(self.distance), self.distance.shape)
        out = []
        if i is not None and self.k.size > 1 and i in (0, self.k.size - 1):
            out.append(f"k = {self.k[i] / 1e3:g} kN/m ({'softest' if i == 0 else 'stiffest'} on the grid)")
        if j is not None and self.alpha0_deg.size > 1 and j in (0, self.alpha0_deg.size - 1):
            out.append(f"α0 = {self.alpha0_deg[j]:g}° ({'flattest' if j == 0 else 'steepest'} on the grid)")
        return ", ".join(out)

    def row_best_edge(self, i: int) -> str:
        """:meth:`edges` of the best angle of attack in row ``i`` (its stiffness k[i])."""
        return self.edges(j=int(np.nanargmax(self.distance[i])))

    def save(self, path) -> str:
        """Write the grids to one ``.npz``, atomically.  Returns the path as text."""
        arrays = {k: v for k, v in self.__dict__.items() if isinstance(v, np.ndarray)}
        with atomic_path(path, suffix=".npz") as tmp, open(tmp, "wb") as fh:
            np.savez(fh, **arrays)
        return str(path)


@dataclass
class FitResult:
    """A least-squares fit of the two-mass model to a measured GRF (ch. II Numerical methods): the fitted
    ``parameters`` by name, the RMS residual (N), whether the optimiser converged, its message and the number of
    residual evaluations."""

    parameters: dict
    rms_residual_N: float
    converged: bool
    message: str
    n_evaluations: int

    def to_dict(self) -> dict:
        """The fields as a JSON-safe dict."""
        return jsonable(dict(self.__dict__))


#: an :class:`Outcome`'s status: the jump took off, stayed in contact until t_max, diverged, or had no touch-down
#: muscle state for its stimulation (:class:`~leglab.util.errors.InfeasibleTouchdown`)
TOOK_OFF, NO_TAKEOFF, DIVERGED, INFEASIBLE = "took off", "no take-off", "diverged", "infeasible touch-down"
STATUSES = (TOOK_OFF, NO_TAKEOFF, DIVERGED, INFEASIBLE)


@dataclass(frozen=True)
class Outcome:
    """What one stimulation of a jumper led to, in every engine (the batch evaluations' one result type).

    Fields: ``status`` one of :data:`STATUSES`; ``distance`` the jump distance (m, ch. IV Eq. A10), only for a jump
    that took off forwards (None otherwise, also for a take-off backwards); ``contact_time`` (s), only where it
    took off.
    """

    status: str
    distance: float | None = None
    contact_time: float | None = None

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"Outcome status = {self.status!r} is unknown; expected one of {list(STATUSES)}")
        if self.status != TOOK_OFF and (self.distance is not None or self.contact_time is not None):
            raise ValueError(f"an Outcome with status {self.status!r} has no distance or contact time")


class BatchEngine(Protocol):
    """The one engine interface of batch evaluation: a jumper, and the outcomes of many onset sets.

    Implemented by the MuJoCo batch (:class:`leglab.jumpers.longjump.batch.MujocoBatch`) and the planar twin
    (:class:`leglab.twins.planar.PlanarTwin`); searches see only this (:mod:`leglab.optimization.engines`).  A new
    engine (e.g. a batched GPU one) plugs in by implementing it and registering its class there.
    """

    jumper: object

    def outcomes(self, onset_rows: np.ndarray, nthread: int | None = None) -> list:
        """One :class:`Outcome` per row of ``onset_rows`` ((n, 6) s, order of ``leglab.physics.params.MUSCLES``)."""
        ...

    def record(self, onsets: dict) -> object:
        """One jump with every sample recorded: a result with ``t``, ``grf``, ``contact_time`` and ``distance``
        (raises ``InfeasibleTouchdown`` or ``SimulationDiverged``)."""
        ...
