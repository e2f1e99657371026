"""The one shape of every MuJoCo jump model: definition + stimulation -> reset -> run (recorded or fast) -> result.

A model module defines a frozen definition dataclass (the jumper: validated inputs with its ``timestep``, no
stimulation) and a :class:`JumpRun` subclass that builds its MuJoCo model from it, puts the data in its start state
for the current onsets (:meth:`JumpRun.reset`) and steps it under leglab's callbacks (:meth:`JumpRun.run`).  The
onsets are a separate value; :meth:`JumpRun.set_onsets` is the only way to change them, so optimisers, tasks and
batch evaluators drive a run through this public API.  A run made without onsets has its model and data but no start
state: what needs only the model (the touch-down state, batch evaluation) needs no invented stimulation.
"""
from __future__ import annotations

from collections.abc import Mapping

import mujoco
import numpy as np

from leglab.physics import takeoff
from leglab.physics.params import MUSCLES
from leglab.results import SimulationResult
from leglab.sim import engine
from leglab.util.validate import ArgumentError


class JumpRun:
    """MuJoCo model and data of one jumper, stepped under leglab's callbacks.

    The constructor builds (or takes) the model of ``jumper`` and, given ``onsets``, puts the data in their start
    state.
    """

    #: the frozen definition class this run is built from (each model sets its own)
    DEFINITION: type = object

    def __init__(self, jumper: object, onsets: Mapping[str, float] | None = None, *,
                 model: mujoco.MjModel | None = None, data: mujoco.MjData | None = None, backend: str | None = None):
        """Build (or take) the model of ``jumper`` and, given ``onsets``, put the data in their start state.

        Args:
            jumper: the model's definition (an instance of :attr:`DEFINITION`; its ``timestep`` sets the model's).
            onsets: the stimulation (muscle -> s, checked by :meth:`check_onsets`); None for none yet
                (:meth:`set_onsets` before :meth:`reset`).
            model: an already compiled model of this jumper (e.g. a dm_control task's), instead of building one.
            data: the ``MjData`` to drive (a task's physics data); default a new one for ``model``.
            backend: the callbacks, ``"native"`` or ``"python"`` (:data:`leglab.sim.engine.BACKENDS`); None for
                ``LEGLAB_BACKEND``, else native.  Held by this run (:attr:`backend`).
        """
        if not isinstance(jumper, self.DEFINITION):
            raise ArgumentError(f"{type(self).__name__}: jumper = {jumper!r} is not a {self.DEFINITION.__name__}")
        self.backend = engine.resolve_backend(backend)
        self._jumper = jumper
        self._onset_map, self._onsets = None, None
        self.model = model if model is not None else self.build(jumper)
        self.data = data if data is not None else mujoco.MjData(self.model)
        self.act_ids = np.array([mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in MUSCLES])
        self.root = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "foot")
        self.bind()
        if onsets is not None:
            self.set_onsets(onsets)
            self.reset()
            self.begin()

    # -- what a model defines ------------------------------------------------------------------------------
    @classmethod
    def build(cls, jumper) -> mujoco.MjModel:
        """Compile the model of ``jumper``."""
        raise NotImplementedError

    @classmethod
    def check_onsets(cls, onsets) -> dict:
        """``onsets`` validated for this model (raises ValueError naming the muscle, value and range)."""
        raise NotImplementedError

    def bind(self) -> None:
        """Look up the model's addresses (joints, equality constraints) once, after the model exists."""

    def reset(self) -> None:
        """Put the data in the start state of the jumper with the current onsets."""
        raise NotImplementedError

    def run(self, fast: bool = False) -> SimulationResult:
        """Simulate from the current state (call :meth:`reset` first to start again).

        Args:
            fast: step in C until just before take-off and record only the last steps (the same take-off values).

        Returns:
            The model family's result.
        """
        raise NotImplementedError

    def takeoff_sample(self, t: float) -> tuple:
        """(F_Y (N), values) of the current forward state at time ``t``: the force take-off is found from and the
        values reported at take-off (t, COM, COM velocity, ...), as the recorded run reports them."""
        raise NotImplementedError

    def on_takeoff(self) -> None:
        """What the model changes at take-off (e.g. release a held contact); nothing by default."""

    #: s; take-off is looked for after this (:mod:`leglab.physics.takeoff`)
    MIN_CONTACT = takeoff.MIN_CONTACT

    # -- stepping one sample at a time (tasks) ---------------------------------------------------------------
    def begin(self) -> None:
        """Start stepping the current (reset) state with :meth:`step`: sample 0 and a fresh take-off detector (the
        constructor calls it; call it again after :meth:`reset`)."""
        self.sample = 0
        self.detector = takeoff.TakeoffDetector(self.MIN_CONTACT)

    def step(self, ctrl: np.ndarray) -> bool:
        """One step as the recorded run takes it: forward at t = sample x timestep with ``ctrl``, the sample fed to
        the take-off rule (:class:`~leglab.physics.takeoff.TakeoffDetector`), then one integration step.  Callers
        hold :meth:`callbacks`.

        Args:
            ctrl: (nu,) controls of this step (the STIM of each muscle actuator).

        Returns:
            True once take-off has been found (its values: :attr:`takeoff_state`).
        """
        m, d = self.model, self.data
        t = self.sample * m.opt.timestep
        engine.forward_at(m, d, t, ctrl)
        if not self.detector.done:
            fy, values = self.takeoff_sample(t)
            if self.detector.push(t, fy, *values):
                self.on_takeoff()
        engine.advance(m, d)
        self.sample += 1
        return self.detector.done

    def crossing_from_states(self, states: np.ndarray, k: int, controls: np.ndarray,
                             spec: int = engine.STATE_SPEC) -> tuple:
        """The take-off values (:meth:`takeoff_sample`'s) at the crossing, sample k being the first with F_Y <= 0 and
        ``states`` (2, n) the states (in ``spec``, ``mj_getState``'s) of samples k - 2 and k - 1: one forward pass on
        each, then :func:`leglab.physics.takeoff.crossing`, as the recorded run.  Callers hold :meth:`callbacks`."""
        m, d = self.model, self.data
        dt = m.opt.timestep
        fys, samples = [], []
        for state, j in zip(states, (k - 2, k - 1)):
            mujoco.mj_setState(m, d, state, spec)
            engine.forward_at(m, d, j * dt, controls[j])
            fy, values = self.takeoff_sample(j * dt)
            fys.append(fy)
            samples.append(values)
        return takeoff.crossing(fys[0], fys[1], samples[0], samples[1])

    def settle(self, ctrl: np.ndarray) -> None:
        """Forward at the current sample (derived quantities for observations) without stepping."""
        engine.forward_at(self.model, self.data, self.sample * self.model.opt.timestep, ctrl)

    @property
    def takeoff_state(self) -> tuple | None:
        """The take-off values found by :meth:`step` (see :meth:`takeoff_sample`); None while in contact."""
        return self.detector.state

    def callbacks(self):
        """:func:`~leglab.sim.engine.hill_callbacks` of this run's backend (a context manager)."""
        return engine.hill_callbacks(self.backend)

    # -- shared ---------------------------------------------------------------------------------------------
    @property
    def jumper(self):
        """The definition this run's model was built from (frozen)."""
        return self._jumper

    @property
    def onsets(self) -> np.ndarray:
        """The onsets (s) as an array in :data:`MUSCLES` order (read-only)."""
        self.require_onsets()
        return self._onsets

    @property
    def onset_map(self) -> dict:
        """The onsets as checked: muscle -> s (a copy)."""
        self.require_onsets()
        return dict(self._onset_map)

    def require_onsets(self) -> None:
        """Raise ArgumentError if this run has no onsets yet (a start state needs them)."""
        if self._onsets is None:
            raise ArgumentError(f"{type(self).__name__} has no onsets: pass them to the run or call set_onsets()")

    def set_onsets(self, onsets: Mapping[str, float], *, checked: bool = False) -> None:
        """Replace the onsets (validated unless ``checked``); call :meth:`reset` before the next run.

        Args:
            onsets: muscle -> switch time (s) for all six muscles.
            checked: the caller has validated ``onsets`` with :meth:`check_onsets` already.
        """
        onsets = dict(onsets) if checked else self.check_onsets(onsets)
        self._onset_map = onsets
        self._onsets = self._onset_array(onsets)

    def inputs(self) -> dict:
        """The jumper and its onsets as plain values (a result's ``inputs``)."""
        return self.jumper.as_dict(self.onset_map)

    @staticmethod
    def _onset_array(onsets: dict) -> np.ndarray:
        a = np.array([onsets[n] for n in MUSCLES], float)
        a.flags.writeable = False
        return a

    @property
    def body_weight(self) -> float:
        """The model's weight (N)."""
        return float(-self.model.opt.gravity[2] * mujoco.mj_getTotalmass(self.model))
