"""Preallocated time-series recording shared by the MuJoCo models."""
from __future__ import annotations

import numpy as np

from leglab.physics.params import MUSCLES
from leglab.physics.takeoff import crossing
from leglab.results import MuscleJumpResult
from leglab.sim import engine


class Recorder:
    """Named channels of fixed shape, appended once per sample."""

    def __init__(self, capacity: int):
        self.capacity = capacity
        self.n = 0
        self._data: dict[str, np.ndarray] = {}

    def add(self, **channels) -> None:
        k = self.n
        if k >= self.capacity:
            raise IndexError("recorder is full")
        for name, value in channels.items():
            arr = self._data.get(name)
            if arr is None:
                value = np.asarray(value, float)
                arr = self._data[name] = np.full((self.capacity,) + value.shape, np.nan)
            arr[k] = value
        self.n += 1

    @classmethod
    def from_arrays(cls, **channels) -> Recorder:
        """A full recorder holding ``channels`` (arrays sharing their first axis)."""
        n = len(next(iter(channels.values())))
        rec = cls(n)
        rec._data = {k: np.asarray(v, float) for k, v in channels.items()}
        rec.n = n
        return rec

    def __getitem__(self, name) -> np.ndarray:
        return self._data[name][: self.n]

    def zero_crossing(self, channel: str, component: int, *names):
        """Values of ``names`` at take-off, the last sample being the first with ``channel[:, component] <= 0``
        (:func:`leglab.physics.takeoff.crossing`: extrapolated from the two samples before it; the last sample's
        values when fewer precede it)."""
        k = self.n - 2  # last sample with a positive value
        if k < 1:
            return tuple(self[nm][-1] for nm in names)
        f = self._data[channel]
        return crossing(f[k - 1, component], f[k, component], tuple(self._data[nm][k - 1] for nm in names),
                        tuple(self._data[nm][k] for nm in names))


def mtc_result(cls: type[MuscleJumpResult], model_name: str, rec: Recorder, inputs: dict, joints,
               **fields) -> MuscleJumpResult:
    """A ``cls`` result from a recorder with the channels of a Hill-MTC model; ``fields``: the family's outcomes."""
    mtc = rec["mtc"]
    trace = lambda row: {m: mtc[:, row, i].copy() for i, m in enumerate(MUSCLES)}
    stim = rec["stim"]
    return cls(
        model=model_name, t=rec["t"].copy(), grf=rec["grf"].copy(), com=rec["com"].copy(),
        com_velocity=rec["com_velocity"].copy(), joint_names=tuple(joints), joint_angles=rec["joint_angles"].copy(),
        muscles=MUSCLES, stim={m: stim[:, i].copy() for i, m in enumerate(MUSCLES)},
        q=trace(engine.MTC_Q), lce=trace(engine.MTC_LCE),
        lse={m: mtc[:, engine.MTC_LENGTH, i] - mtc[:, engine.MTC_LCE, i] for i, m in enumerate(MUSCLES)},
        fse=trace(engine.MTC_FSE), inputs=inputs, l_mtc=trace(engine.MTC_LENGTH), gamma=trace(engine.MTC_GAMMA),
        f_pe=trace(engine.MTC_FPE), qpos=rec["qpos"].copy(), **fields)
