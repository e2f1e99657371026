"""The one result object that every leglab model returns."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from leglab.util.io import atomic_path


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, (np.floating, float)):
        return float(x) if np.isfinite(x) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    return x


@dataclass
class SimulationResult:
    """Time series of one simulation plus its scalar outcomes.

    Arrays share the time axis ``t`` (s).  ``grf`` is the ground reaction force on the body (Fx, Fy) in N,
    ``com`` / ``com_velocity`` the whole-body COM (x, y) in m and m/s with y up, ``joint_angles`` in rad
    (columns ``joint_names``).  Per-muscle traces are dicts name -> array: ``stim``, ``q`` (active
    state), ``lce`` and ``lse`` (m), ``fse`` (N).  Scalar outcomes (``takeoff_time``, ``apex_height``,
    ...) live in ``scalars``, model-specific traces (e.g. the long jumper's ``ball`` position) in ``extra``;
    both are also readable as attributes.
    """

    model: str
    t: np.ndarray
    grf: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    joint_names: tuple = ()
    joint_angles: np.ndarray | None = None
    joint_torques: np.ndarray | None = None
    muscles: tuple = ()
    stim: dict = field(default_factory=dict)
    q: dict = field(default_factory=dict)
    lce: dict = field(default_factory=dict)
    lse: dict = field(default_factory=dict)
    fse: dict = field(default_factory=dict)
    scalars: dict = field(default_factory=dict)
    inputs: dict = field(default_factory=dict)
    extra: dict = field(default_factory=dict)

    def __getattr__(self, name):
        for store in ("scalars", "extra"):
            values = self.__dict__.get(store, {})
            if name in values:
                return values[name]
        raise AttributeError(f"{type(self).__name__!s} has no attribute {name!r}")

    def peak(self, component: int = 1, t_max: float | None = None):
        """(value, time) of the maximum GRF component (0 = Fx, 1 = Fy), optionally up to ``t_max``."""
        mask = np.ones_like(self.t, bool) if t_max is None else self.t <= t_max
        idx = int(np.argmax(np.where(mask, self.grf[:, component], -np.inf)))
        return float(self.grf[idx, component]), float(self.t[idx])

    def to_dict(self) -> dict:
        """JSON-safe summary: inputs, scalar outcomes, peak GRF and peak muscle forces."""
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
        return _jsonable(out)

    def to_sto(self, path, kind: str = "states"):
        """Write an OpenSim Storage file (``kind="motion"``: the coordinates alone, for a ``.mot``); see
        :mod:`leglab.outputs.export` for the columns.  Returns the path."""
        from leglab.outputs.export import write_storage
        return write_storage(self, path, kind)

    def to_csv(self, path):
        """Write the Storage table as CSV (angles in rad).  Returns the path."""
        from leglab.outputs.export import write_csv
        return write_csv(self, path)

    def save(self, path) -> None:
        """All arrays and the summary in one ``.npz`` (written atomically)."""
        arrays = {"t": self.t, "grf": self.grf, "com": self.com, "com_velocity": self.com_velocity}
        if self.joint_angles is not None:
            arrays["joint_angles"] = self.joint_angles
        for key in ("stim", "q", "lce", "lse", "fse"):
            for m, v in getattr(self, key).items():
                arrays[f"{key}_{m}"] = v
        with atomic_path(path, suffix=".npz") as tmp:
            with open(tmp, "wb") as fh:
                np.savez(fh, **arrays)
