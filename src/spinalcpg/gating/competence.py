"""Competence that belongs to the actor, and the rate-limited gate it drives.

The reference project raised "actor competence" from the trunk's forward speed
and uprightness alone, so the CPG's own walking handed control to an actor that
might have learned nothing. Here competence needs evidence that the *actor's own
command* would walk.

Evidence, per window of ``window_s`` seconds (:class:`CompetenceEstimator`)::

    q = agreement x speed_score x upright_score        (0 for a window with a fall)

* ``agreement``: how much of the command that was executed in the window the
  actor's command alone explains, the coefficient of determination

      R^2 = 1 - sum (m - a)^2 / sum (m - mean_window(m))^2,   clipped to [0, 1]

  over all joints and steps, with ``a`` the actor's command and ``m`` the motor
  command actually sent to the body. A zero or constant actor scores 0, a random
  actor scores 0 (its error exceeds the command's own variance), a copy of the
  walking command scores 1. Because ``m - a = w (cpg - a)``, the residual shrinks
  as the gate lends the actor more control *and the robot keeps walking*: at
  a low CPG weight the walking command is mostly the actor's own.
* ``speed_score = clip(mean forward speed / target_speed, 0, 1)``: the executed
  command made the robot walk at least ``target_speed`` (m/s).
* ``upright_score``: the window's mean of ``clip((up_z - FALL_UP_Z) /
  (upright_full - FALL_UP_Z), 0, 1)``.

Competence is an exponential average of the evidence, with time constant
``time_constant_s``: ``c += (window_s / time_constant_s) (q - c)``. A fall
costs ``fall_cost`` at once (``c = max(0, c - fall_cost)``) and zeroes that
window's evidence.

The CPG weight (:class:`RateLimitedGate`) follows
``CompetenceGate.weight(competence)`` but never jumps: it falls at most
``max_fall_per_s`` and rises at most ``max_rise_per_s`` per second of simulated
time (control returns to the CPG faster than it leaves it).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from spinalcpg.bodies.falls import FALL_UP_Z
from spinalcpg.gating.gate import CompetenceGate
from spinalcpg.params import check_fields, param

#: Uprightness (trunk up-axis z) that scores fully (-).
UPRIGHT_FULL = 0.9
#: Total variance (sum over joints and steps) below which a window's command is
#: "not moving" and no agreement can be measured.
MIN_COMMAND_VARIANCE = 1e-6


def upright_score(up_z: float, upright_full: float = UPRIGHT_FULL) -> float:
    """0 at the fall threshold ``FALL_UP_Z`` (or below), 1 at ``upright_full`` (or above)."""
    return min(1.0, max(0.0, (up_z - FALL_UP_Z) / (upright_full - FALL_UP_Z)))


def walking_reward(forward_speed_mps: float, up_z: float, target_speed_mps: float,
                   upright_weight: float = 0.5) -> float:
    """Reward of one control step: ``forward_speed / target_speed + upright_weight x upright_score``.

    About 1.5 when walking upright at the target speed, 0 standing tilted at the
    fall threshold, negative walking backward. Used by the Gymnasium
    environments and as the spiking actor's dopamine.
    """
    return forward_speed_mps / target_speed_mps + upright_weight * upright_score(up_z)


@dataclass
class CompetenceEstimator:
    """The actor's competence, 0..1, from windows of evidence (see the module docstring).

    Args:
        target_speed_mps: forward speed that scores fully (m/s), > 0; no default
            (the learning tools use 0.8 x the CPG-only speed of the robot).
        control_dt: control period (s), > 0.
        window_s: evidence window (s), default 1.0, >= control_dt.
        time_constant_s: averaging time constant of competence (s), default 20, >= window_s.
        fall_cost: competence lost per fall, default 0.3, in [0, 1].
        upright_full: up_z that scores fully, default 0.9, in (FALL_UP_Z, 1].

    Raises:
        ValueError: naming the argument for a value out of range.
    """

    target_speed_mps: float = param(None, "m/s", 0.0, 1e3, "speed earning full credit", open_low=True)
    control_dt: float = param(None, "s", 0.0, 1.0, "control period", open_low=True)
    window_s: float = param(1.0, "s", 0.0, 1e4, "evidence window", open_low=True)
    time_constant_s: float = param(20.0, "s", 0.0, 1e6, "competence time constant", open_low=True)
    fall_cost: float = param(0.3, "-", 0.0, 1.0, "competence lost per fall")
    upright_full: float = param(UPRIGHT_FULL, "-", FALL_UP_Z, 1.0, "up_z of full upright credit", open_low=True)
    competence: float = field(default=0.0, init=False)
    #: last window's (agreement, speed_score, upright_score, evidence, mean forward speed m/s)
    last_window: tuple[float, float, float, float, float] = field(default=(0.0,) * 5, init=False)
    #: windows closed since the last reset
    windows: int = field(default=0, init=False)

    def __post_init__(self) -> None:
        check_fields(self)
        if self.window_s < self.control_dt:
            raise ValueError(f"window_s must be >= control_dt {self.control_dt}, got {self.window_s!r}")
        if self.time_constant_s < self.window_s:
            raise ValueError(f"time_constant_s must be >= window_s {self.window_s}, got {self.time_constant_s!r}")
        self._steps_per_window = max(1, int(round(self.window_s / self.control_dt)))
        self.reset()

    def reset(self) -> None:
        """Competence 0 and an empty window (a new actor's life)."""
        self.competence = 0.0
        self.last_window = (0.0,) * 5
        self.windows = 0
        self._clear_window()

    def _clear_window(self) -> None:
        self._n = 0
        self._residual = 0.0
        self._sum_m = None
        self._sum_m2 = 0.0
        self._speed = 0.0
        self._upright = 0.0
        self._fell = False

    def update(self, actor_command: np.ndarray, motor_command: np.ndarray, forward_speed_mps: float,
               up_z: float, fell: bool = False) -> float:
        """Add one control step; at a window's end, fold its evidence in. Returns the competence.

        Args:
            actor_command: what the actor proposed this step (n,).
            motor_command: what was sent to the body this step (n,).
            forward_speed_mps: trunk speed along its heading observed after the
                previous step (m/s).
            up_z: trunk up-axis z observed with it.
            fell: whether a fall happened since the previous update.
        """
        if fell:
            self.fall()
        diff = motor_command - actor_command
        self._residual += float(diff @ diff)
        self._sum_m = motor_command.copy() if self._sum_m is None else self._sum_m + motor_command
        self._sum_m2 += float(motor_command @ motor_command)
        self._speed += forward_speed_mps
        self._upright += upright_score(up_z, self.upright_full)
        self._n += 1
        if self._n >= self._steps_per_window:
            self._close_window()
        return self.competence

    def fall(self) -> None:
        """A fall: lose ``fall_cost`` now, and the current window earns nothing."""
        self.competence = max(0.0, self.competence - self.fall_cost)
        self._fell = True

    def _close_window(self) -> None:
        n = self._n
        variance = self._sum_m2 - float(self._sum_m @ self._sum_m) / n
        agreement = 0.0 if variance < MIN_COMMAND_VARIANCE else min(1.0, max(0.0, 1.0 - self._residual / variance))
        speed = self._speed / n
        speed_score = min(1.0, max(0.0, speed / self.target_speed_mps))
        upright = self._upright / n
        evidence = 0.0 if self._fell else agreement * speed_score * upright
        self.competence += (self.window_s / self.time_constant_s) * (evidence - self.competence)
        self.competence = min(1.0, max(0.0, self.competence))
        self.last_window = (agreement, speed_score, upright, evidence, speed)
        self.windows += 1
        self._clear_window()


@dataclass
class RateLimitedGate:
    """A :class:`CompetenceGate` whose CPG weight never jumps.

    Args:
        gate: the competence -> weight mapping (default ``CompetenceGate()``:
            0.9 - 0.5 c, floor 0.4).
        max_fall_per_s: largest decrease of the CPG weight per second (1/s),
            default 0.01 (0.9 -> 0.4 in at least 50 s), > 0.
        max_rise_per_s: largest increase per second (1/s), default 0.05, > 0.

    ``weight`` starts at ``gate.w_start``.
    """

    gate: CompetenceGate = field(default_factory=CompetenceGate)
    max_fall_per_s: float = param(0.01, "1/s", 0.0, 1e3, "fastest fall of the weight", open_low=True)
    max_rise_per_s: float = param(0.05, "1/s", 0.0, 1e3, "fastest rise of the weight", open_low=True)
    weight: float = field(default=0.0, init=False)

    def __post_init__(self) -> None:
        if not isinstance(self.gate, CompetenceGate):
            raise ValueError(f"gate must be a CompetenceGate, got {type(self.gate).__name__}")
        check_fields(self)
        self.reset()

    def reset(self) -> None:
        """Back to the gate's starting weight."""
        self.weight = self.gate.w_start

    def step(self, competence: float, dt: float) -> float:
        """Move the weight toward ``gate.weight(competence)`` for ``dt`` seconds; return it."""
        target = self.gate.weight(competence)
        delta = target - self.weight
        self.weight += max(-self.max_fall_per_s * dt, min(self.max_rise_per_s * dt, delta))
        return self.weight

    def blend(self, cpg_command: np.ndarray, actor_command: np.ndarray) -> np.ndarray:
        """``cpg x w + actor x (1 - w)`` at the current weight (see ``CompetenceGate.blend``)."""
        return self.gate.blend(cpg_command, actor_command, self.weight)
