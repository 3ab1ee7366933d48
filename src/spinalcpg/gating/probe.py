"""Competence earned by walking: the gate lends the actor control in guarded probes.

The agreement rule (:mod:`spinalcpg.gating.competence`) scores how well the
actor's command predicts the command sent, which is still mostly the CPG's: it
can only reward an actor that copies the CPG. The specification measures
competence by "sustained forward velocity without falls", a property of the
actor only while the actor is in control. :class:`ProbeGate` therefore lends it
control, briefly and under guard, and scores what happens.

**Probes.** Every ``interval_s`` seconds at the gate's weight ``w`` the gate
lowers the blend weight of the CPG from ``w`` to the probe weight

    w_probe = max(min_weight, w - depth),   depth = depth_start + (depth_end - depth_start) x boldness

in ``ramp_s``, holds it for ``hold_s = hold_start_s + (hold_end_s - hold_start_s) x competence``
and ramps back in ``ramp_s``. Probes grow longer as competence grows and deeper as they
stay safe: ``boldness`` (0 for a new actor) gains ``bold_step`` with every probe that ends
without a tilt, sink or spin trip, whatever it scored, and loses ``bold_cost`` with every such
trip. Depth cannot follow competence alone: an actor that walks well only while it holds most
of the control would score nothing in shallow probes and never be probed deeper (the probe
gate's test plant has one). Probes are bounded by ``min_weight`` <= ``w_probe`` <= ``w`` and
``2 ramp_s + hold_end_s`` seconds. With the defaults the first probe goes from
0.9 to 0.5 for 1 s, each safe one 0.05 deeper, the third to ``min_weight`` 0.4, the gate's floor:
a probe tests no weight the gate would hand over; at the floor a probe scores the actor
at the weight it holds, for 3 s at competence 1.

**The guard** (:mod:`spinalcpg.gating.guard`) watches every state while the actor
holds part of the control: tilt, sink and spin in probes and between them, slow while
a probe ramps in and holds. A tilt, sink or spin trip sets the blend weight to 1, the
CPG alone, from the same control step, holds it ``recovery_s`` and ramps back to ``w``
in ``ramp_s``. A slow trip is no danger: the probe ends at once and its blend weight
ramps back up to ``w`` from the next step, in ``ramp_s`` (a jump to the CPG alone from
an actor out of step with it is what threw the trunk: on the Go2 the evolved trot held a
quarter cycle behind the hand-tuned one, before the follower below, fell 0.7 s after such a
jump, 3-4 times in 50k steps). A trip ramping in or holding fails the probe (score 0); one between probes
scores 0 too; one while the probe ramps out (already scored) only hands control back.

**The follower** (:mod:`spinalcpg.gating.follow`): after every step the gate shifts the CPG's
phases toward the rhythm of the command sent, in proportion to the control the actor holds
(``follow_gain``), so an actor with a rhythm of its own (a faster gait) walks in step with the
CPG in a probe, and control comes back to a CPG already in step with the legs.

**Competence** is the actor's score in its probes, against the CPG's own
forward speed on the same robot, seed and heading control (``reference_speed_mps``,
:func:`~spinalcpg.sim.calibration.cpg_only_speed`); :meth:`ProbeGate.set_reference_speed`
replaces it for each episode with the CPG's speed from that episode's start (what
:func:`~spinalcpg.learning.run.run_learning` does: a start can leave the CPG itself walking
slower, e.g. the Go2's default trot at 1.7-1.9 m/s instead of 2.55 from 3 of seeds 0-11, its
``sway`` reflex latched, and against one reference for all its probes there scored a copy of the
CPG 0.6). A probe's score, over its hold
after the first ``settle_s``, is

    q = clip((v / v_cpg - speed_zero) / (speed_full - speed_zero), 0, 1) x mean upright_score(up_z)

(0 for a probe the guard ended); ``competence += competence_rate x (q - competence)``
per probe, and per guard trip between probes with ``q = 0``. A fall costs ``fall_cost``
at once. ``w`` follows ``CompetenceGate.weight(competence)`` through the same
:class:`~spinalcpg.gating.competence.RateLimitedGate` as the agreement rule. A zero
actor's probes leave the CPG a fraction of its amplitude, which walks at about half
its speed or less (hand-tuned Go2 trot: 0.91 m/s of 1.64 at blend weight 0.6, 0.37 at
0.4) and trips "slow" or scores 0: it earns nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spinalcpg.bodies.base import BodyState
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.gating.actor_gate import TARGET_SPEED_FRACTION, WindowRecord
from spinalcpg.gating.competence import CompetenceEstimator, RateLimitedGate, upright_score
from spinalcpg.gating.follow import RhythmFollower
from spinalcpg.gating.guard import GuardThresholds, ProbeGuard
from spinalcpg.params import check_fields, param

#: The probe's phases: at w, ramping in, holding (scored), ramping out, CPG alone after a trip.
PHASES: tuple[str, ...] = ("wait", "in", "hold", "out", "recover")
#: The phases in which the actor holds a probe's share of the control.
PROBING: tuple[str, ...] = ("in", "hold", "out")


@dataclass(frozen=True)
class ProbeConfig:
    """How the gate probes (see the module docstring).

    Attributes:
        interval_s: time at the gate's w before each probe (after a probe, a reset or a
            recovery) [s, [0.1, 1e4]]; default 4.0.
        hold_start_s: a probe's hold at competence 0 [s, (0, 60]]; default 1.0.
        hold_end_s: a probe's hold at competence 1 [s, [hold_start_s, 60]]; default 3.0.
        ramp_s: ramp from w to the probe weight and back, and from the CPG alone back to w after a
            recovery [s, [0, 5]]; default 1.0 (an actor a quarter cycle out of step, ramped back in
            0.2 s, threw the Go2's trunk past the guard; the random actor, ramped in 0.3 s to 0.3, tilted
            past it and fell in the recovery, seed 3).
        settle_s: start of the hold that is not scored [s, [0, hold_start_s)]; default 0.3.
        depth_start: how far below w a probe goes at boldness 0 [-, (0, 1]]; default 0.4.
        depth_end: the same at boldness 1 [-, [depth_start, 1]]; default 0.6 (from w 0.9 past
            min_weight, which bounds it).
        min_weight: the lowest blend weight of the CPG in a probe [-, [0, 1]]; default 0.4, the
            floor of the default :class:`~spinalcpg.gating.gate.CompetenceGate` (deeper probes score
            a share of control the gate never hands over: the spiking actor walks at 92 % of the
            CPG's speed at 0.4-0.45 and 78 % at 0.3, and probes at 0.3 held its w at 0.57-0.65;
            an actor a quarter cycle out of step with the CPG, before the follower, fell after
            probes at 0.1 and 0.2 on the Go2, in the ramps back).
        bold_step: boldness gained per probe ended without a tilt, sink or spin trip [-, [0, 1]];
            default 0.25.
        bold_cost: boldness lost per tilt, sink or spin trip, in a probe or between them [-, [0, 1]];
            default 0.5.
        recovery_s: CPG alone after a guard trip [s, [0, 60]]; default 1.0.
        competence_rate: share of a probe's score taken into competence [-, (0, 1]]; default 0.25.
        fall_cost: competence lost per fall [-, [0, 1]]; default 0.3.
        speed_zero: speed / CPG speed that scores 0 [-, [0, 1)]; default 0.6.
        speed_full: speed / CPG speed that scores fully [-, (speed_zero, 2]]; default 0.9 (the
            share of the CPG's speed asked of an actor that takes over, issue #14).
        follow_gain: how fast the CPG follows the rhythm of the command sent
            (:mod:`spinalcpg.gating.follow`) [1/s, [0, 1000]]; default 80 (0: off; on the Go2's
            hand-tuned trot, 3.5 Hz, the evolved trot as the actor, 4.4 Hz, locks from blend weight
            0.8 down, the robust trot, 5.0 Hz, from 0.7, and neither at 0.9; at 40 they lock only
            from 0.7 and 0.4, and the robust and careful trots were not handed control:
            ``bench_probe_gate.py --blend-sweep``).
        follow_tau_s: time constant of the follower's detector [s, (0, 10]]; default 0.2 (about
            a stride of the Go2 trots; instantaneous, tau 0, the lock came and went).
    """

    interval_s: float = param(4.0, "s", 0.1, 1e4, "time at w between probes")
    hold_start_s: float = param(1.0, "s", 0.0, 60.0, "probe hold at competence 0", open_low=True)
    hold_end_s: float = param(3.0, "s", 0.0, 60.0, "probe hold at competence 1", open_low=True)
    ramp_s: float = param(1.0, "s", 0.0, 5.0, "ramp into and out of a probe")
    settle_s: float = param(0.3, "s", 0.0, 60.0, "unscored start of the hold")
    depth_start: float = param(0.4, "-", 0.0, 1.0, "probe depth below w at boldness 0", open_low=True)
    depth_end: float = param(0.6, "-", 0.0, 1.0, "probe depth below w at boldness 1", open_low=True)
    min_weight: float = param(0.4, "-", 0.0, 1.0, "lowest CPG weight in a probe")
    bold_step: float = param(0.25, "-", 0.0, 1.0, "boldness gained per probe without a danger trip")
    bold_cost: float = param(0.5, "-", 0.0, 1.0, "boldness lost per tilt, sink or spin trip")
    recovery_s: float = param(1.0, "s", 0.0, 60.0, "CPG alone after a trip")
    competence_rate: float = param(0.25, "-", 0.0, 1.0, "share of a probe's score taken", open_low=True)
    fall_cost: float = param(0.3, "-", 0.0, 1.0, "competence lost per fall")
    speed_zero: float = param(0.6, "-", 0.0, 1.0, "speed fraction scoring 0")
    speed_full: float = param(0.9, "-", 0.0, 2.0, "speed fraction scoring 1", open_low=True)
    follow_gain: float = param(80.0, "1/s", 0.0, 1000.0, "how fast the CPG follows the command sent")
    follow_tau_s: float = param(0.2, "s", 0.0, 10.0, "follower's detector time constant", open_low=True)

    def __post_init__(self) -> None:
        check_fields(self)
        for name, value, low in (("hold_end_s", self.hold_end_s, self.hold_start_s),
                                 ("depth_end", self.depth_end, self.depth_start),
                                 ("speed_full", self.speed_full, self.speed_zero)):
            if value < low or (name == "speed_full" and value == low):
                raise ValueError(f"{name} must be {'>' if name == 'speed_full' else '>='} {low}, got {value!r}")
        if not self.settle_s < self.hold_start_s:
            raise ValueError(f"settle_s must be < hold_start_s {self.hold_start_s}, got {self.settle_s!r}")
        if self.speed_zero >= 1.0:
            raise ValueError(f"speed_zero must be < 1, got {self.speed_zero!r}")

    def depth(self, boldness: float) -> float:
        return self.depth_start + (self.depth_end - self.depth_start) * boldness

    def hold_s(self, competence: float) -> float:
        return self.hold_start_s + (self.hold_end_s - self.hold_start_s) * competence

    def score(self, speed_fraction: float, upright: float) -> float:
        """A probe's score from its mean speed / CPG speed and its mean upright score."""
        speed = (speed_fraction - self.speed_zero) / (self.speed_full - self.speed_zero)
        return min(1.0, max(0.0, speed)) * upright


def _steps(seconds: float, dt: float) -> int:
    return int(round(seconds / dt))


class ProbeGate:
    """Competence from guarded probes, the rate-limited weight w, and the blend (see the module docstring).

    The same interface as :class:`~spinalcpg.gating.actor_gate.ActorGate`: ``step`` blends one
    command and updates everything; ``restart`` after every reset of the body.

    Args:
        reference_speed_mps: the CPG's own forward speed on this robot (m/s), > 0.
        control_dt: control period (s), > 0.
        standing_height: the body's standing trunk height (m), > 0.
        config: how to probe.
        thresholds: where the guard trips.
        gate: the rate-limited gate; ``RateLimitedGate()`` when None.

    Attributes:
        cpg_weight: w, the gate's weight between probes.
        blend_weight: the CPG's weight in the blend this step (w, lower in a probe, 1 after a trip).
        phase: one of :data:`PHASES`.
        probes, failed, trips, probe_falls: probes begun, probes the guard failed (ramping in or
            holding), guard trips (all), falls during a probe or the recovery from a trip in one.
        last_trip: the last trip's reason (:data:`~spinalcpg.gating.guard.TRIPS`), or None.
        last_score: the last probe's score (0 for a failed one).
        boldness: 0..1, how deep the next probe goes (see the module docstring).
    """

    def __init__(self, reference_speed_mps: float, control_dt: float, standing_height: float,
                 config: ProbeConfig = ProbeConfig(), thresholds: GuardThresholds = GuardThresholds(),  # noqa: B008
                 gate: RateLimitedGate | None = None) -> None:
        if not isinstance(config, ProbeConfig):
            raise ValueError(f"config must be a ProbeConfig, got {type(config).__name__}")
        self.config = config
        self.guard = ProbeGuard(thresholds, standing_height, reference_speed_mps, control_dt)
        self.gate = gate if gate is not None else RateLimitedGate()
        # the agreement rule's estimator, run alongside for the per-second curve (agreement, speed)
        self.windows = CompetenceEstimator(TARGET_SPEED_FRACTION * reference_speed_mps, control_dt)
        self.reference_speed_mps = float(reference_speed_mps)
        self.control_dt = float(control_dt)
        self._ramp = _steps(config.ramp_s, control_dt)
        self._settle = _steps(config.settle_s, control_dt)
        self._recovery = _steps(config.recovery_s, control_dt)
        self.follower = RhythmFollower(control_dt, config.follow_gain, config.follow_tau_s)
        self.history: list[WindowRecord] = []
        self.reset()

    @property
    def cpg_weight(self) -> float:
        return self.gate.weight

    def set_reference_speed(self, reference_speed_mps: float) -> None:
        """The CPG's own forward speed (m/s, > 0) the probes are scored against and the slow guard
        trips below a fraction of, from now on (e.g. the CPG alone from the coming episode's start)."""
        self.guard.set_reference_speed(reference_speed_mps)
        self.reference_speed_mps = float(reference_speed_mps)

    @property
    def target_speed_mps(self) -> float:
        return self.windows.target_speed_mps

    def reset(self) -> None:
        """A new actor's life: competence 0, the gate's starting weight, no probes, no history."""
        self.competence = 0.0
        self.boldness = 0.0
        self.gate.reset()
        self.windows.reset()
        self.history.clear()
        self.steps = self.falls = self.probes = self.failed = self.trips = self.probe_falls = 0
        self.last_trip: str | None = None
        self.last_score = 0.0
        self.probe_weight = self.gate.weight
        self._from_probe = False
        self._window_min = 1.0
        self.restart()

    def restart(self) -> None:
        """The body was reset: the guard re-arms, the follower forgets, the next probe waits ``interval_s``."""
        self.guard.reset()
        self.follower.reset()
        self._enter("wait")
        self.blend_weight = self.gate.weight

    def _enter(self, phase: str) -> None:
        self.phase = phase
        self._k = 0
        if phase == "wait":
            self._length = _steps(self.config.interval_s, self.control_dt)

    def _fold(self, score: float) -> None:
        self.competence = min(1.0, max(0.0, self.competence + self.config.competence_rate * (score - self.competence)))

    def fall(self) -> None:
        """Register a fall at once: competence pays ``fall_cost``; a fall in a probe or its recovery is counted."""
        self.falls += 1
        if self.phase in PROBING or (self.phase == "recover" and self._from_probe):
            self.probe_falls += 1
        self.competence = max(0.0, self.competence - self.config.fall_cost)
        self.windows.fall()

    def _trip(self, reason: str) -> None:
        self.trips += 1
        self.last_trip = reason
        self._from_probe = self.phase in PROBING
        if self.phase in ("in", "hold"):
            self.failed += 1
            self.last_score = 0.0
        if self.phase != "out":  # a probe ramping out was scored at its hold's end
            self._fold(0.0)
        if reason == "slow":  # no danger: the probe ends and ramps back from where it is
            self._embolden()
            self.probe_weight = self.blend_weight
            self._enter("out")
        else:
            self.boldness = max(0.0, self.boldness - self.config.bold_cost)
            self._enter("recover")

    def _embolden(self) -> None:
        """A probe ended without danger: the next goes deeper."""
        self.boldness = min(1.0, self.boldness + self.config.bold_step)

    def _start_probe(self) -> None:
        c, w = self.competence, self.gate.weight
        self.probes += 1
        self.probe_weight = min(w, max(self.config.min_weight, w - self.config.depth(self.boldness)))
        self._hold = max(self._settle + 1, _steps(self.config.hold_s(c), self.control_dt))
        self._speed_sum = self._upright_sum = 0.0
        self._scored = 0
        self.guard.arm()
        self._enter("in")

    def _weight_now(self) -> float:
        """The blend weight of this step, and the phase advanced by one step."""
        w, k, ramp = self.gate.weight, self._k, self._ramp
        self._k += 1
        if self.phase == "wait":
            if k + 1 >= self._length:
                self._start_probe()
            return w
        if self.phase == "in":
            if k + 1 >= ramp:
                self._enter("hold")
            return self.probe_weight if ramp == 0 else w + (self.probe_weight - w) * (k + 1) / ramp
        if self.phase == "hold":
            if k + 1 >= self._hold:
                self._end_probe()
            return self.probe_weight
        if self.phase == "out":
            if k + 1 >= ramp:
                self._enter("wait")
            return w if ramp == 0 else self.probe_weight + (w - self.probe_weight) * (k + 1) / ramp
        recovery = self._recovery  # "recover"
        if k < recovery:
            return 1.0
        if k + 1 >= recovery + ramp:
            self.guard.arm()
            self._enter("wait")
            return w
        return 1.0 + (w - 1.0) * (k + 1 - recovery) / ramp

    def _end_probe(self) -> None:
        n = max(self._scored, 1)
        self.last_score = self.config.score(self._speed_sum / n / self.reference_speed_mps, self._upright_sum / n)
        self._fold(self.last_score)
        self._embolden()
        self._enter("out")

    def step(self, state: BodyState, speed: float, cpg_command: np.ndarray, actor_command: np.ndarray) -> np.ndarray:
        """Guard, blend, score, update competence and w; returns the motor command.

        Args:
            state: the state the actor saw (the outcome of the previous command).
            speed: its trunk velocity along the episode's start heading (m/s).
            cpg_command: the CPG's command this step.
            actor_command: the actor's (checked) command this step.
        """
        trip = self.guard.check(state, speed, self.phase in ("in", "hold"))
        if trip is not None and self.phase != "recover" and self.blend_weight < 1.0:
            self._trip(trip)
        if self.phase == "hold" and self._k >= self._settle:  # score the state the probe's weight made
            self._speed_sum += speed
            self._upright_sum += upright_score(state.up_z)
            self._scored += 1
        self.blend_weight = self._weight_now()
        motor = self.gate.gate.blend(cpg_command, actor_command, self.blend_weight)
        self.gate.step(self.competence, self.control_dt)
        self.steps += 1
        self._window_min = min(self._window_min, self.blend_weight)
        windows = self.windows.windows
        self.windows.update(actor_command, motor, speed, state.up_z)
        if self.windows.windows != windows:
            agreement, _, _, _, mean_speed = self.windows.last_window
            self.history.append(WindowRecord(
                self.steps, self.steps * self.control_dt, self.competence, self.gate.weight, agreement, mean_speed,
                self.last_score, self.falls, self._window_min, self.probes, self.trips))
            self._window_min = 1.0
        return motor

    def follow(self, cpg: SpinalCPG, cpg_command: np.ndarray, motor_command: np.ndarray) -> float:
        """After :meth:`step`: shift ``cpg``'s phases toward the rhythm of the command sent
        (:class:`~spinalcpg.gating.follow.RhythmFollower`); returns the shift (rad)."""
        return self.follower(cpg, cpg_command, motor_command)

    def info(self) -> dict:
        """The gate's state, for the Gymnasium environments' ``info``."""
        return {"gate": "probe", "competence": self.competence, "cpg_weight": self.cpg_weight,
                "blend_weight": self.blend_weight,
                "probe": {"phase": self.phase, "boldness": self.boldness,
                          "weight": self.probe_weight if self.phase in PROBING else None, "probes": self.probes,
                          "failed": self.failed, "trips": self.trips,
                          "last_trip": self.last_trip, "last_score": self.last_score,
                          "probe_falls": self.probe_falls, "follow_shift": self.follower.last_shift}}
