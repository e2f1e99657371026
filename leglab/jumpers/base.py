"""The one shape of every MuJoCo jump model: setup -> reset -> run (recorded or fast) -> result.

A model module defines a frozen setup dataclass (validated inputs, ``onsets`` among them) and a :class:`JumpRun`
subclass that builds its MuJoCo model, puts the data in its start state (:meth:`JumpRun.reset`) and steps it
under leglab's callbacks (:meth:`JumpRun.run`).  The onsets live in one place, the setup; :meth:`JumpRun.set_onsets`
is the only way to change them, so optimisers, tasks and batch evaluators drive a run through this public API.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import mujoco
import numpy as np

from leglab.physics import takeoff
from leglab.physics.params import MUSCLES
from leglab.results import SimulationResult
from leglab.sim import engine


@dataclass(frozen=True)
class RunSetup:
    """Validated inputs of one jump; ``onsets`` maps each muscle to its switch time (s)."""

    onsets: dict

    def as_dict(self) -> dict:
        """The inputs as plain values (for results and JSON)."""
        raise NotImplementedError


class JumpRun:
    """MuJoCo model and data of one jump model, stepped under leglab's callbacks.

    The constructor builds (or takes) the model and puts the data in the start state of ``setup``.
    """

    def __init__(self, setup: RunSetup, timestep: float | None = None, model: mujoco.MjModel | None = None,
                 data: mujoco.MjData | None = None, backend: str | None = None):
        """Build (or take) the model and put the data in the start state of ``setup``.

        Args:
            setup: the validated inputs (the model's setup dataclass).
            timestep: integration step (s); None for the model's default.  Ignored when ``model`` is given.
            model: an already compiled model of this kind (e.g. a dm_control task's), instead of building one.
            data: the ``MjData`` to drive (a task's physics data); default a new one for ``model``.
            backend: the callbacks, ``"native"`` or ``"python"`` (:data:`leglab.sim.engine.BACKENDS`); None for
                ``LEGLAB_BACKEND``, else native.  Held by this run (:attr:`backend`).
        """
        self.backend = engine.resolve_backend(backend)
        self._setup = setup
        self._onsets = self._onset_array(setup.onsets)
        self.model = model if model is not None else self.build(setup, timestep)
        self.data = data if data is not None else mujoco.MjData(self.model)
        self.act_ids = np.array([mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in MUSCLES])
        self.root = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "foot")
        self.bind()
        self.reset()
        self.begin()

    # -- what a model defines ------------------------------------------------------------------------------
    @classmethod
    def build(cls, setup: RunSetup, timestep: float | None) -> mujoco.MjModel:
        """Compile the model for ``setup``."""
        raise NotImplementedError

    @classmethod
    def check_onsets(cls, onsets) -> dict:
        """``onsets`` validated for this model (raises ValueError naming the muscle, value and range)."""
        raise NotImplementedError

    def bind(self) -> None:
        """Look up the model's addresses (joints, equality constraints) once, after the model exists."""

    def reset(self) -> None:
        """Put the data in the start state of the current setup (onsets included)."""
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
    def setup(self) -> RunSetup:
        """The inputs of this run (frozen; change the onsets with :meth:`set_onsets`)."""
        return self._setup

    @property
    def onsets(self) -> np.ndarray:
        """The setup's onsets (s) as an array in :data:`MUSCLES` order (read-only)."""
        return self._onsets

    def set_onsets(self, onsets: dict, *, checked: bool = False) -> None:
        """Replace the onsets (validated unless ``checked``); call :meth:`reset` before the next run.

        Args:
            onsets: muscle -> switch time (s) for all six muscles.
            checked: the caller has validated ``onsets`` with :meth:`check_onsets` already.
        """
        onsets = dict(onsets) if checked else self.check_onsets(onsets)
        self._setup = replace(self._setup, onsets=onsets)
        self._onsets = self._onset_array(onsets)

    @staticmethod
    def _onset_array(onsets: dict) -> np.ndarray:
        a = np.array([onsets[n] for n in MUSCLES], float)
        a.flags.writeable = False
        return a

    @property
    def body_weight(self) -> float:
        """The model's weight (N)."""
        return float(-self.model.opt.gravity[2] * mujoco.mj_getTotalmass(self.model))
