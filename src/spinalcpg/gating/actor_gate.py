"""An actor behind the competence gate, as a ``motor`` function for ``run_rollout``.

:class:`ActorGate` holds the actor's competence and the CPG weight and blends
one actor command with the CPG's; the Gymnasium environments use it directly.
:class:`GatedMotor` adds the actor itself: ``motor(state, cpg_command) ->
command`` for :func:`spinalcpg.sim.rollout.run_rollout`, with a
``cpg_weight`` attribute the rollout records.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spinalcpg.actors.base import Actor, ActorObservation, forward_speed
from spinalcpg.bodies.base import BodyState, MujocoBody
from spinalcpg.bodies.falls import is_fallen
from spinalcpg.brainstem.heading import HeadingController
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.gating.competence import CompetenceEstimator, RateLimitedGate, walking_reward
from spinalcpg.sim.rollout import run_rollout

#: Fraction of the CPG-only speed that the competence estimator asks of the actor.
TARGET_SPEED_FRACTION = 0.8
#: Length of the CPG-only rollout that measures the robot's CPG speed (s).
CALIBRATION_SECONDS = 10.0


def cpg_only_speed(body: MujocoBody, cpg: SpinalCPG, seed: int = 0, perturbation: float = 0.5,
                   seconds: float = CALIBRATION_SECONDS) -> float:
    """The robot's CPG-only speed (m/s): the mean over ``seconds`` of the trunk's velocity along
    its start heading (about the measure the competence windows use), from a rollout with the
    heading held by :class:`~spinalcpg.brainstem.heading.HeadingController`; resets body and CPG.

    Raises:
        ValueError: if the CPG alone does not walk forward (speed <= 0).
    """
    trace = run_rollout(body, cpg, seconds, seed, perturbation=perturbation, record=True,
                        descending=HeadingController()).trace
    speed = float(np.mean(trace.forward_speed * np.cos(trace.yaw - trace.yaw[0])))
    if not speed > 0.0:
        raise ValueError(f"the CPG alone does not walk forward on {body.name} (speed {speed:.3f} m/s)")
    return speed


def check_command(command, n: int, name: str = "actor command") -> np.ndarray:
    """``command`` as a float array of shape exactly (n,), clipped to [-1, 1]; ValueError naming
    ``name`` if it has another shape (no reshaping: (n, 1) or (1, n) are refused), is not
    numeric or not finite."""
    try:
        out = np.asarray(command, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be {n} numbers, got {type(command).__name__}") from None
    if out.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got {out.shape}")
    if not np.all(np.isfinite(out)):
        raise ValueError(f"{name} must be finite, got {out}")
    return np.minimum(np.maximum(out, -1.0), 1.0)


@dataclass(frozen=True)
class WindowRecord:
    """One evidence window of a learning run (see :mod:`spinalcpg.gating.competence`)."""

    step: int
    time_s: float
    competence: float
    cpg_weight: float
    agreement: float
    speed_mps: float
    evidence: float
    falls: int


class ActorGate:
    """Competence, the rate-limited CPG weight, and the blend, for one actor.

    Args:
        estimator: the competence estimator (its control_dt is the step's dt).
        gate: the rate-limited gate; ``RateLimitedGate()`` when None.
    """

    def __init__(self, estimator: CompetenceEstimator, gate: RateLimitedGate | None = None):
        self.estimator = estimator
        self.gate = gate if gate is not None else RateLimitedGate()
        self.history: list[WindowRecord] = []
        self.steps = 0
        self.falls = 0

    @property
    def cpg_weight(self) -> float:
        return self.gate.weight

    @property
    def competence(self) -> float:
        return self.estimator.competence

    def reset(self) -> None:
        """A new actor's life: competence 0, the gate's starting weight, no history."""
        self.estimator.reset()
        self.gate.reset()
        self.history.clear()
        self.steps = 0
        self.falls = 0

    def fall(self) -> None:
        """Register a fall at once (e.g. when an episode ends with one)."""
        self.estimator.fall()
        self.falls += 1

    def step(self, state: BodyState, speed: float, cpg_command: np.ndarray, actor_command: np.ndarray,
             fell: bool) -> np.ndarray:
        """Blend at the current weight, then update competence and weight; returns the motor command.

        Args:
            state: the state the actor saw (the outcome of the previous command).
            speed: its trunk velocity along the episode's start heading (m/s).
            cpg_command: the CPG's command this step.
            actor_command: the actor's (checked) command this step.
            fell: whether a fall happened since the previous step.
        """
        motor = self.gate.blend(cpg_command, actor_command)
        est = self.estimator
        windows = est.windows
        if fell:
            self.fall()
        est.update(actor_command, motor, speed, state.up_z)
        self.gate.step(est.competence, est.control_dt)
        self.steps += 1
        if est.windows != windows:
            agreement, _, _, evidence, mean_speed = est.last_window
            self.history.append(WindowRecord(self.steps, self.steps * est.control_dt, est.competence,
                                             self.gate.weight, agreement, mean_speed, evidence, self.falls))
        return motor


class GatedMotor:
    """``motor(state, cpg_command)``: an actor blended with the CPG by an :class:`ActorGate`.

    Falls are read from the states it is given: the shared fall definition
    (:func:`spinalcpg.bodies.falls.is_fallen`), or a reset of the body
    (simulated time going back), which ``run_rollout(..., auto_reset=True)``
    does right after a fall. Call :meth:`new_episode` before each rollout so
    that its own reset is not taken for a fall.

    Args:
        actor: the actor.
        cpg: the CPG the rollout steps (its phases are read).
        body: the body (standing height, control period).
        gate: the actor's competence and gate.
        learn: whether to call ``actor.learn`` (default True).
    """

    def __init__(self, actor: Actor, cpg: SpinalCPG, body: MujocoBody, gate: ActorGate, learn: bool = True):
        if actor.n_commands != body.n_commands:
            raise ValueError(f"actor makes {actor.n_commands} commands but {body.name} takes {body.n_commands}")
        self.actor, self.cpg, self.gate = actor, cpg, gate
        self.standing_height = body.standing_height
        self.learn = learn and actor.learns
        self.target_speed = gate.estimator.target_speed_mps
        self.new_episode()

    @property
    def cpg_weight(self) -> float:
        return self.gate.cpg_weight

    def new_episode(self, rng: np.random.Generator | None = None) -> None:
        """Before a rollout: its reset is not a fall; the next state's heading is forward."""
        self._last_time = None
        self._fallen = False
        self._start_yaw = None
        self.actor.reset(rng)

    def __call__(self, state: BodyState, cpg_command: np.ndarray) -> np.ndarray:
        fallen = is_fallen(state, self.standing_height)
        was_reset = self._last_time is not None and state.time < self._last_time
        fell = (fallen and not self._fallen) or was_reset
        if was_reset:
            self.actor.reset()
        if was_reset or self._start_yaw is None:
            self._start_yaw = state.yaw
        self._fallen, self._last_time = fallen, state.time
        obs = ActorObservation(state, self.cpg.phases, cpg_command, self.gate.cpg_weight, self.standing_height,
                               self._start_yaw)
        action = check_command(self.actor.act(obs), self.actor.n_commands)
        speed = forward_speed(state, self._start_yaw)
        motor = self.gate.step(state, speed, cpg_command, action, fell)
        if self.learn:
            self.actor.learn(walking_reward(speed, state.up_z, self.target_speed), motor)
        return motor
