"""The control loop: an ordered list of stages between the senses and the body.

One control step of a :class:`ControlLoop`::

    state --> [brainstem] --> [sensory feedback] --> [CPG] --> [reflexes] --> [gate / actor] --> body
              Drive            Feedback               cpg_command  command      command

Every stage is a callable ``stage(signals)`` that reads and writes the one
:class:`Signals` record of the loop, with a ``reset()`` that the loop calls on
every reset of the body (a fresh rollout, an episode of the Gymnasium
environment, the restart after a fall), so no stage guesses resets from the
clock. A stage may also define ``on_fall()``, which the loop calls when the
rollout sees the robot fall.

A stage sees what a real robot senses (``signals.state``: joint angles and
velocities, trunk attitude and rates, foot contacts and forces, time); only
task stages (a ball chaser) read world positions.

Stages marked ``acts = True`` (the gate blending an actor's command) run in
:meth:`ControlLoop.act`, the others in :meth:`ControlLoop.plan`: a rollout calls
:meth:`~ControlLoop.step` (``plan`` then ``act``); the Gymnasium environment
calls ``plan`` to make its observation and ``act`` once the agent has chosen its
action, so both step through the same code.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from spinalcpg.bodies.base import BodyState, MujocoBody
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.drive import Drive, Feedback, reset_descending
from spinalcpg.cpg.gaits import GAIT_TRANSITION_S, gait_name
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.params import check_number
from spinalcpg.reflexes import Reflex, SensoryDelay, SensoryFeedback

#: ``descending(state) -> Drive``: a brainstem controller (heading hold, ball chaser).
DescendingFn = Callable[[BodyState], Drive]
#: ``motor(state, cpg_command) -> command``: e.g. an actor blended in by a gate.
MotorFn = Callable[[BodyState, np.ndarray], np.ndarray]
#: ``stage(signals)``, with ``reset()`` (and optionally ``on_fall()`` and ``acts``).
Stage = Callable[["Signals"], None]


@dataclass
class Signals:
    """What flows through one control step (one mutable record per loop).

    Attributes:
        state: the sensory state after the last body step (:class:`BodyState`).
        drive: the descending drive of this step (set by the brainstem stage).
        feedback: sensory feedback into the CPG this step, or None (no feedback).
        cpg_command: the CPG's command this step, values in [-1, 1].
        command: the command sent to the body (the CPG's, corrected by reflexes,
            blended with an actor's by the gate).
        command_limit: the largest ``|command|`` the body takes this step (1: the gait's
            reach; a motor program that needs the joints' whole range, the righting
            reflex, raises it; see :meth:`~spinalcpg.bodies.base.MujocoBody.step`).
    """

    state: BodyState
    drive: Drive
    feedback: Feedback | None
    cpg_command: np.ndarray
    command: np.ndarray
    command_limit: float = 1.0


class BrainstemStage:
    """Sets ``signals.drive``: a fixed :class:`Drive`, or ``descending(state)`` each step.

    Its ``reset()`` calls ``descending.reset()`` where the controller has one.
    """

    def __init__(self, descending: Drive | DescendingFn = Drive()) -> None:  # noqa: B008 -- frozen
        self.descending = descending
        self._fixed = descending if isinstance(descending, Drive) else None

    def reset(self) -> None:
        reset_descending(self.descending)

    def __call__(self, signals: Signals) -> None:
        signals.drive = self._fixed if self._fixed is not None else self.descending(signals.state)


class CPGStage:
    """Steps the CPG with the body's control period: ``signals.cpg_command`` and ``signals.command``.

    When the drive names a gait (``Drive.gait``) other than the one the CPG walks, the CPG
    morphs into that gait's config of ``gaits`` over ``transition_s``
    (:meth:`~spinalcpg.cpg.network.SpinalCPG.set_config`).

    Args:
        cpg: the CPG (reset with the loop; it starts in its own config's gait).
        dt: the control period (s), the body's.
        tendons: whether the body takes tendon commands (``compute_tendon``).
        gaits: the gait repertoire, gait name -> config (the robot's shipped configs,
            :func:`spinalcpg.presets.gait_repertoire`); None: the drive may not name a gait.
        transition_s: duration of a gait change (s, >= 0); default
            :data:`~spinalcpg.cpg.gaits.GAIT_TRANSITION_S`.
        entry_s: gait name -> the duration of a change into that gait instead (s, >= 0), e.g.
            terrain caution's quick entry into its careful gait
            (:data:`~spinalcpg.brainstem.caution.CAREFUL_ENTRY_S`); None: none.

    Attributes:
        gait: the gait walked (or morphed into) now, by name; None if the CPG's offsets
            are no named gait.
    """

    def __init__(self, cpg: SpinalCPG, dt: float, tendons: bool,
                 gaits: Mapping[str, SpinalCPGConfig] | None = None,
                 transition_s: float = GAIT_TRANSITION_S, entry_s: Mapping[str, float] | None = None) -> None:
        check_number("transition_s", transition_s, 0.0, math.inf, unit="s")
        for gait, seconds in (entry_s or {}).items():
            check_number(f"entry_s[{gait!r}]", seconds, 0.0, math.inf, unit="s")
        self.cpg, self.dt, self.tendons = cpg, dt, tendons
        self.gaits = dict(gaits or {})
        self.transition_s = float(transition_s)
        self.entry_s = {gait: float(seconds) for gait, seconds in (entry_s or {}).items()}
        self.gait = gait_name(cpg.config.phase_offsets)

    def reset(self) -> None:
        self.cpg.reset()
        self.gait = gait_name(self.cpg.config.phase_offsets)

    def __call__(self, signals: Signals) -> None:
        wanted = signals.drive.gait
        if wanted is not None and wanted != self.gait:
            if wanted not in self.gaits:
                raise ValueError(f"drive.gait must be one of the repertoire {sorted(self.gaits)}, got {wanted!r}")
            self.cpg.set_config(self.gaits[wanted], self.entry_s.get(wanted, self.transition_s))
            self.gait = wanted
        command = self.cpg.step(self.dt, signals.drive, signals.feedback, self.tendons)
        signals.cpg_command = signals.command = command


class MotorStage:
    """``signals.command = motor(state, cpg_command)``: an actor blended in by a gate.

    Its ``reset()`` and ``on_fall()`` call the motor's own where it has them.
    """

    acts = True

    def __init__(self, motor: MotorFn) -> None:
        self.motor = motor

    def reset(self) -> None:
        reset = getattr(self.motor, "reset", None)
        if reset is not None:
            reset()

    def on_fall(self) -> None:
        on_fall = getattr(self.motor, "on_fall", None)
        if on_fall is not None:
            on_fall()

    def __call__(self, signals: Signals) -> None:
        signals.command = self.motor(signals.state, signals.command)


class ControlLoop:
    """A body and the ordered stages that command it (see the module docstring).

    Args:
        body: the body adapter.
        stages: the stages, in order; each a ``stage(signals)`` with ``reset()``.

    Raises:
        ValueError: if a stage lacks ``reset``.
    """

    def __init__(self, body: MujocoBody, stages: Sequence[Stage]) -> None:
        for stage in stages:
            if not callable(getattr(stage, "reset", None)):
                raise ValueError(f"stage {stage!r} has no reset() method")
        self.body = body
        self.stages = tuple(stages)
        self._planning = tuple(s for s in self.stages if not getattr(s, "acts", False))
        self._acting = tuple(s for s in self.stages if getattr(s, "acts", False))
        zero = np.zeros(body.n_commands)
        self.signals = Signals(body.state(), Drive(), None, zero, zero)

    def reset(self, rng: np.random.Generator | None = None, perturbation: float = 0.0,
              start: str = "upright") -> BodyState:
        """Reset the body (see ``MujocoBody.reset``) and every stage; returns the state."""
        state = self.body.reset(rng, perturbation, start)
        self.signals = Signals(state, Drive(), None, self.signals.cpg_command, self.signals.command)
        for stage in self.stages:
            stage.reset()
        return state

    def fell(self) -> None:
        """Tell the stages that the robot fell (``on_fall()`` where a stage has it)."""
        for stage in self.stages:
            on_fall = getattr(stage, "on_fall", None)
            if on_fall is not None:
                on_fall()

    def plan(self) -> Signals:
        """Run the stages up to the actuation point (brainstem, feedback, CPG, reflexes)."""
        signals = self.signals
        signals.feedback, signals.command_limit = None, 1.0
        for stage in self._planning:
            stage(signals)
        return signals

    def act(self) -> BodyState:
        """Run the acting stages (the gate), step the body one control period, read its state."""
        signals = self.signals
        for stage in self._acting:
            stage(signals)
        self.body.step(signals.command, signals.command_limit)
        signals.state = state = self.body.state()
        return state

    def step(self) -> BodyState:
        """One control step: :meth:`plan`, then :meth:`act`; returns the new state."""
        self.plan()
        return self.act()


def standard_stages(body: MujocoBody, cpg: SpinalCPG, descending: Drive | DescendingFn = Drive(),  # noqa: B008
                    reflexes: Sequence[Stage] = (), motor: MotorFn | None = None,
                    feedback_delay_s: float = 0.0,
                    gaits: Mapping[str, SpinalCPGConfig] | None = None,
                    gait_entry_s: Mapping[str, float] | None = None) -> list[Stage]:
    """The usual stage list: [sensory delay], brainstem, sensory feedback, CPG, ``reflexes``, the gate's motor.

    Reflexes (:class:`spinalcpg.reflexes.Reflex`) that feed the oscillators
    (``phase_shift``) are summed by one :class:`~spinalcpg.reflexes.SensoryFeedback`
    stage before the CPG; every reflex then runs after the CPG, in the given order
    (its command correction). Any other stage in ``reflexes`` runs after the CPG.
    With ``feedback_delay_s`` > 0 a :class:`~spinalcpg.reflexes.SensoryDelay` comes first.
    ``gaits``, ``gait_entry_s``: the CPG stage's gait repertoire and its quicker entries (see :class:`CPGStage`).
    """
    check_layout(body, cpg)
    feeding = [r for r in reflexes if isinstance(r, Reflex) and r.feeds]
    stages: list[Stage] = [SensoryDelay(feedback_delay_s, body.control_dt)] if feedback_delay_s > 0 else []
    stages.append(BrainstemStage(descending))
    if feeding:
        stages.append(SensoryFeedback(feeding))
    stages.append(CPGStage(cpg, body.control_dt, body.layout == "tendons", gaits, entry_s=gait_entry_s))
    stages.extend(reflexes)
    if motor is not None:
        stages.append(MotorStage(motor))
    return stages


def check_layout(body: MujocoBody, cpg: SpinalCPG) -> None:
    """Raise ValueError unless ``cpg`` produces commands of the body's layout."""
    if cpg.n_actuators != body.n_commands:
        raise ValueError(
            f"the CPG makes {cpg.n_actuators} commands but {body.name} takes {body.n_commands}"
        )
    if body.layout == "joints" and cpg.joints_per_leg != body.joints_per_leg:
        raise ValueError(
            f"{body.name} has {body.joints_per_leg} joints per leg, the CPG {cpg.joints_per_leg}"
        )
