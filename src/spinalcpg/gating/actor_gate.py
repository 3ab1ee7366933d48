"""An actor behind the competence gate: the acting stage of the control loop.

:class:`ActorGate` holds the actor's competence by the agreement rule
(:mod:`spinalcpg.gating.competence`) and the CPG weight, and blends one actor
command with the CPG's; :class:`~spinalcpg.gating.probe.ProbeGate` does the same
with competence earned in guarded probes. Both have ``step``, ``follow`` (after a step:
the probe gate shifts the CPG's rhythm toward the command sent, :mod:`spinalcpg.gating.follow`;
the agreement rule does nothing), ``restart`` (the body was reset), ``fall``, ``reset`` (a new
actor's life), ``info``, ``cpg_weight`` (the gate's w), ``blend_weight`` (the CPG's weight in
this step's blend) and ``history``; the Gymnasium environments use them directly.
:class:`GatedMotor` adds the actor itself: ``motor(state, cpg_command) ->
command`` for :func:`spinalcpg.sim.rollout.run_rollout`, with a
``cpg_weight`` attribute the rollout records.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spinalcpg.actors.base import Actor, ActorObservation
from spinalcpg.bodies.base import BodyState, MujocoBody, forward_speed
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.gating.competence import CompetenceEstimator, RateLimitedGate, walking_reward

#: Fraction of the CPG-only speed that the competence estimator asks of the actor.
TARGET_SPEED_FRACTION = 0.8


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
    """One 1 s window of a learning run (see :mod:`spinalcpg.gating.competence`).

    ``cpg_weight`` is the gate's w at the window's end, ``blend_min`` the lowest CPG weight
    blended in the window (below w in a probe); ``evidence`` the agreement rule's window
    evidence, or the last probe's score; ``falls``, ``probes`` and ``trips`` count from the
    actor's life's start (the agreement rule makes no probes).
    """

    step: int
    time_s: float
    competence: float
    cpg_weight: float
    agreement: float
    speed_mps: float
    evidence: float
    falls: int
    blend_min: float
    probes: int = 0
    trips: int = 0


class ActorGate:
    """Competence by the agreement rule, the rate-limited CPG weight, and the blend, for one actor.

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
    def blend_weight(self) -> float:
        """The CPG's weight in the blend: always w (this rule makes no probes)."""
        return self.gate.weight

    @property
    def competence(self) -> float:
        return self.estimator.competence

    @property
    def target_speed_mps(self) -> float:
        return self.estimator.target_speed_mps

    def restart(self) -> None:
        """The body was reset: nothing to do (competence and w carry over)."""

    def follow(self, cpg: SpinalCPG, cpg_command: np.ndarray, motor_command: np.ndarray) -> float:
        """Nothing: this rule leaves the CPG's rhythm alone (returns 0 rad)."""
        return 0.0

    def info(self) -> dict:
        """The gate's state, for the Gymnasium environments' ``info``."""
        return {"gate": "agreement", "competence": self.competence, "cpg_weight": self.cpg_weight,
                "blend_weight": self.blend_weight, "probe": None}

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

    def step(self, state: BodyState, speed: float, cpg_command: np.ndarray, actor_command: np.ndarray) -> np.ndarray:
        """Blend at the current weight, then update competence and weight; returns the motor command.

        Args:
            state: the state the actor saw (the outcome of the previous command).
            speed: its trunk velocity along the episode's start heading (m/s).
            cpg_command: the CPG's command this step.
            actor_command: the actor's (checked) command this step.
        """
        motor = self.gate.blend(cpg_command, actor_command)
        est = self.estimator
        windows = est.windows
        est.update(actor_command, motor, speed, state.up_z)
        self.gate.step(est.competence, est.control_dt)
        self.steps += 1
        if est.windows != windows:
            agreement, _, _, evidence, mean_speed = est.last_window
            self.history.append(WindowRecord(self.steps, self.steps * est.control_dt, est.competence,
                                             self.gate.weight, agreement, mean_speed, evidence, self.falls,
                                             self.gate.weight))
        return motor


class GatedMotor:
    """``motor(state, cpg_command)``: an actor blended with the CPG by an :class:`ActorGate`.

    A stage of the control loop (:class:`~spinalcpg.sim.loop.MotorStage`): the loop
    calls :meth:`reset` at every reset of the body (the actor's episode starts
    again, the next state's heading is forward) and :meth:`on_fall` when the
    robot falls (the fall costs competence).

    Args:
        actor: the actor.
        cpg: the CPG the rollout steps (its phases are read).
        body: the body (standing height, control period).
        gate: the actor's competence and gate (an :class:`ActorGate` or a
            :class:`~spinalcpg.gating.probe.ProbeGate`).
        learn: whether to call ``actor.learn`` (default True).
    """

    def __init__(self, actor: Actor, cpg: SpinalCPG, body: MujocoBody, gate, learn: bool = True):
        if actor.n_commands != body.n_commands:
            raise ValueError(f"actor makes {actor.n_commands} commands but {body.name} takes {body.n_commands}")
        self.actor, self.cpg, self.gate = actor, cpg, gate
        self.standing_height = body.standing_height
        self.learn = learn and actor.learns
        self.target_speed = gate.target_speed_mps
        self.reset()

    @property
    def cpg_weight(self) -> float:
        """The CPG's weight in the last blend (w, or lower in a probe): what a rollout's trace records."""
        return self.gate.blend_weight

    def new_episode(self, rng: np.random.Generator | None = None) -> None:
        """Before a rollout: the actor's episode starts with a fresh random generator from ``rng``."""
        self.actor.reset(rng)
        self.reset()

    def reset(self) -> None:
        """The body was reset: the actor's episode starts again; the next state's heading is forward."""
        self._start_yaw = None
        self.actor.reset()
        self.gate.restart()

    def on_fall(self) -> None:
        """The robot fell: the gate registers it (competence pays for it)."""
        self.gate.fall()

    def __call__(self, state: BodyState, cpg_command: np.ndarray) -> np.ndarray:
        if self._start_yaw is None:
            self._start_yaw = state.yaw
        obs = ActorObservation(state, self.cpg.phases, cpg_command, self.gate.blend_weight, self.standing_height,
                               self._start_yaw)
        action = check_command(self.actor.act(obs), self.actor.n_commands)
        speed = forward_speed(state, self._start_yaw)
        motor = self.gate.step(state, speed, cpg_command, action)
        self.gate.follow(self.cpg, cpg_command, motor)
        if self.learn:
            self.actor.learn(walking_reward(speed, state.up_z, self.target_speed), motor)
        return motor


class ActionGate:
    """The gate as the loop's acting stage, for an action chosen outside the loop (a Gymnasium agent).

    Set :attr:`action` (checked, shape ``(n_commands,)``) before
    :meth:`~spinalcpg.sim.loop.ControlLoop.act`; the stage blends it with the
    CPG's command as the reflexes corrected it (``signals.command``, what
    :class:`GatedMotor` blends in a rollout) at the gate's weight, updates competence,
    lets the gate's follower compare the blend with that same command, and leaves the blend in :attr:`motor`.

    Args:
        gate: the actor's competence and gate (an :class:`ActorGate` or a ``ProbeGate``).
        cpg: the loop's CPG, whose rhythm the gate may shift toward the command sent
            (``gate.follow``).
    """

    acts = True

    def __init__(self, gate, cpg: SpinalCPG) -> None:
        self.gate, self.cpg = gate, cpg
        self.reset()

    def reset(self) -> None:
        """The body was reset: speed is measured along the next state's heading."""
        self.gate.restart()
        self.start_yaw: float | None = None
        self.action: np.ndarray | None = None
        self.motor: np.ndarray | None = None

    def on_fall(self) -> None:
        self.gate.fall()

    def __call__(self, signals) -> None:
        if self.action is None:
            raise ValueError("ActionGate.action must be set before the loop acts")
        state = signals.state
        if self.start_yaw is None:
            self.start_yaw = state.yaw
        speed = forward_speed(state, self.start_yaw)
        # the CPG's command as the reflexes corrected it, as GatedMotor blends and follows it in a rollout
        command = signals.command
        signals.command = self.motor = self.gate.step(state, speed, command, self.action)
        self.gate.follow(self.cpg, command, self.motor)
