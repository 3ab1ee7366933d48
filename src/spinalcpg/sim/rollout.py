"""Run a body through the control loop for a while and measure it.

:func:`run_rollout` builds the loop (:mod:`spinalcpg.sim.loop`: brainstem ->
sensory feedback -> CPG -> reflexes -> gate/actor -> body), resets it, and
steps it for whole control periods, tracking the metrics
(:mod:`spinalcpg.sim.metrics`) and falls (:mod:`spinalcpg.bodies.falls`).

A seed fixes everything: the start perturbation is drawn from
``numpy.random.default_rng(seed)`` and MuJoCo is deterministic, so the same
seed gives the same numbers.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from spinalcpg.bodies.base import BodyState, MujocoBody, forward_speed
from spinalcpg.bodies.falls import is_fallen
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.drive import Drive
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.sim.loop import ControlLoop, DescendingFn, MotorFn, Signals, Stage, check_layout, standard_stages
from spinalcpg.sim.metrics import RolloutResult, SegmentTracker


@dataclass(frozen=True)
class Trace:
    """Per-control-step recordings of a rollout (T steps).

    Attributes:
        time_s: (T,) simulated time (s).
        position: (T, 3) trunk position (m, world).
        yaw: (T,) heading (rad).
        forward_speed: (T,) trunk velocity along the current heading (m/s).
        up_z: (T,) z component of the trunk's up axis.
        foot_contacts: (T, 4) bool, legs FL, FR, RL, RR.
        phases: (T, 4) CPG phases (rad).
        cpg_commands: (T, n) CPG output.
        commands: (T, n) command sent to the body (after ``motor``).
        steering: (T,) steering input.
        amp_scale: (T,) amplitude scale input.
        cpg_weight: (T,) gate weight of the CPG, NaN without a gate.
        gait: (T,) object: the gait the drive named (``Drive.gait``), None where it named none.
    """

    time_s: np.ndarray
    position: np.ndarray
    yaw: np.ndarray
    forward_speed: np.ndarray
    up_z: np.ndarray
    foot_contacts: np.ndarray
    phases: np.ndarray
    cpg_commands: np.ndarray
    commands: np.ndarray
    steering: np.ndarray
    amp_scale: np.ndarray
    cpg_weight: np.ndarray
    gait: np.ndarray

    def gait_changes(self) -> list[tuple[float, str]]:
        """``(time s, gait)`` where the drive first named each stretch's gait (steps that name none are
        skipped; empty if it named none)."""
        changes: list[tuple[float, str]] = []
        for t, g in zip(self.time_s.tolist(), self.gait.tolist(), strict=True):
            if g is not None and (not changes or g != changes[-1][1]):
                changes.append((t, g))
        return changes

    def gait_sequence(self) -> list[str]:
        """The gaits the drive named, in order, each once per stretch (empty if it named none)."""
        return [g for _, g in self.gait_changes()]


def run_rollout(
    body: MujocoBody,
    cpg: SpinalCPG,
    seconds: float,
    seed: int = 0,
    *,
    descending: Drive | DescendingFn = Drive(),  # noqa: B008 -- frozen, shared safely
    motor: MotorFn | None = None,
    reflexes: Sequence[Stage] = (),
    stages: Sequence[Stage] | None = None,
    disturbances: Sequence[Callable[[MujocoBody], None]] = (),
    start: str = "upright",
    feedback_delay_s: float = 0.0,
    gaits: Mapping[str, SpinalCPGConfig] | None = None,
    gait_entry_s: Mapping[str, float] | None = None,
    perturbation: float = 0.0,
    auto_reset: bool = False,
    stop_on_fall: bool = False,
    record: bool = False,
    progress: bool = False,
    dt: float | None = None,
    on_step: Callable[[MujocoBody], None] | None = None,
) -> RolloutResult:
    """Run ``body`` driven by ``cpg`` for ``seconds`` of simulated time.

    Args:
        body: a body adapter (reset here).
        cpg: the CPG (reset here); its layout must match the body's.
        seconds: simulated duration (s), at least one control period; rounded to whole
            control steps (``result.duration_s`` is the time that ran).
        seed: seeds the start perturbation (and any later reset's).
        descending: fixed modulation, or a function of the state giving it each step.
        motor: optional ``(state, cpg_command) -> command`` (an actor and gate);
            if it has a ``cpg_weight`` attribute it is recorded in the trace.
        reflexes: reflex stages (:mod:`spinalcpg.reflexes`), placed around the CPG
            by :func:`~spinalcpg.sim.loop.standard_stages`.
        stages: the whole stage list instead (then ``descending``, ``reflexes`` and
            ``motor`` are not used; ``motor`` still names the weight to record).
        disturbances: what the world does, each ``disturbance(body)`` with ``reset()``,
            called after every control step (e.g. :class:`~spinalcpg.sim.disturbances.LateralKicks`).
        start: ``"upright"``, ``"random"`` or ``"back"`` (orientation; see ``MujocoBody.reset``).
        feedback_delay_s: sensory delay of every stage (s, [0, 1]; :class:`~spinalcpg.reflexes.SensoryDelay`).
        gaits: the gait repertoire a drive's ``gait`` chooses from (gait -> config;
            :class:`~spinalcpg.sim.loop.CPGStage`), or None.
        gait_entry_s: gait -> duration of a change into it (s), where not the usual
            (:class:`~spinalcpg.sim.loop.CPGStage`'s ``entry_s``), or None.
        perturbation: start perturbation scale 0..1 (see ``MujocoBody.reset``).
        auto_reset: after a fall, reset the robot and the CPG and go on.
        stop_on_fall: end the rollout at the first fall (the duration stays
            ``seconds`` so the mean speed penalises the fall).
        record: keep a :class:`Trace` in ``result.trace``.
        progress: show a progress bar (steps/s and ETA).
        dt: if given, must equal ``body.control_dt``: the CPG always steps with
            the body's control period, and a mismatch is an error, not a drift.
        on_step: optional ``on_step(body)``, called after every control step (e.g. a
            :class:`spinalcpg.viz.video.VideoRecorder` rendering frames); it must not
            change the simulation.

    Raises:
        ValueError: bad ``seconds`` or ``seed``, a ``dt`` mismatch, or a CPG whose
            layout does not fit the body.
    """
    if not (np.isfinite(seconds) and seconds > 0):
        raise ValueError(f"seconds must be a finite number > 0, got {seconds!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    if dt is not None and abs(dt - body.control_dt) > 1e-12:
        raise ValueError(
            f"dt {dt!r} s does not match the body's control period {body.control_dt!r} s"
        )
    if stages is None:
        stages = standard_stages(body, cpg, descending, reflexes, motor, feedback_delay_s, gaits,
                                 gait_entry_s)  # checks the layout
    else:
        check_layout(body, cpg)
    loop = ControlLoop(body, stages)
    rng = np.random.default_rng(seed)
    n_steps = int(round(seconds / body.control_dt))
    if n_steps < 1:
        raise ValueError(f"seconds must be at least one control period ({body.control_dt:g} s), got {seconds!r}")
    recorder = _Recorder(n_steps, body.n_commands) if record else None
    weight_of = getattr(motor, "cpg_weight", None) is not None

    state = loop.reset(rng, perturbation, start)
    for disturbance in disturbances:
        disturbance.reset()
    tracker = SegmentTracker()
    tracker.start_segment(state.position, state.yaw)
    fallen = False
    energy_j = 0.0  # work of earlier segments (a reset zeroes the body's counter)
    bar = _progress_bar(n_steps, body.name) if progress else None
    wall0 = time.perf_counter()
    for k in range(n_steps):
        signals = loop.plan()
        state = loop.act()
        if disturbances:
            for disturbance in disturbances:
                disturbance(body)
        if on_step is not None:
            on_step(body)
        tracker.step(state.position, state.yaw, state.foot_contacts)
        if recorder is not None:
            recorder.add(k, state, cpg.phases, signals, motor.cpg_weight if weight_of else np.nan)
        now_fallen = is_fallen(state, body.standing_height)
        if now_fallen and not fallen:
            tracker.fell(state.time)
            loop.fell()
            if stop_on_fall:
                break
            if auto_reset:
                tracker.end_segment(state.position)
                energy_j += body.energy_j
                state = loop.reset(rng, perturbation, start)
                for disturbance in disturbances:
                    disturbance.reset()
                tracker.start_segment(state.position, state.yaw)
                now_fallen = False
        fallen = now_fallen
        if bar is not None and k % 200 == 0:
            bar.update(min(200, n_steps - k))
    wall = time.perf_counter() - wall0
    if bar is not None:
        bar.close()
    tracker.end_segment(state.position)
    trace = recorder.trace(tracker.steps) if recorder is not None else None
    return tracker.result(
        body.name, int(seed), n_steps * body.control_dt, energy_j + body.energy_j, body.mass,
        tracker.steps * body.n_substeps, wall, trace,
    )


def _progress_bar(total: int, name: str):
    from spinalcpg.progress import progress_bar

    return progress_bar(total=total, desc=f"{name} rollout", unit="step")


class _Recorder:
    def __init__(self, n: int, n_commands: int) -> None:
        self.time_s = np.zeros(n)
        self.position = np.zeros((n, 3))
        self.yaw = np.zeros(n)
        self.forward_speed = np.zeros(n)
        self.up_z = np.zeros(n)
        self.foot_contacts = np.zeros((n, 4), dtype=bool)
        self.phases = np.zeros((n, 4))
        self.cpg_commands = np.zeros((n, n_commands))
        self.commands = np.zeros((n, n_commands))
        self.steering = np.zeros(n)
        self.amp_scale = np.zeros(n)
        self.cpg_weight = np.full(n, np.nan)
        self.gait = np.full(n, None, dtype=object)

    def add(self, k, state: BodyState, phases, signals: Signals, weight) -> None:
        self.time_s[k] = state.time
        self.position[k] = state.position
        self.yaw[k] = state.yaw
        self.forward_speed[k] = forward_speed(state, state.yaw)
        self.up_z[k] = state.up_z
        self.foot_contacts[k] = state.foot_contacts
        self.phases[k] = phases
        self.cpg_commands[k] = signals.cpg_command
        self.commands[k] = signals.command
        self.steering[k] = signals.drive.steering
        self.amp_scale[k] = signals.drive.amp_scale
        self.cpg_weight[k] = weight
        self.gait[k] = signals.drive.gait

    def trace(self, n: int) -> Trace:
        return Trace(**{name: getattr(self, name)[:n] for name in Trace.__dataclass_fields__})
