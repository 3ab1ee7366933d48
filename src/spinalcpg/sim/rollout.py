"""Run a body with a CPG (and optionally descending control and an actor) and measure it.

One control step of :func:`run_rollout`:

1. read the body's state;
2. ask ``descending`` (brainstem: heading control, a ball chaser, ...) for the
   CPG's modulation: steering, amp_scale, freq_scale, arousal;
3. step the CPG with ``dt = body.control_dt`` (one definition of time);
4. pass its command through ``motor`` (an actor blended in by a gate) if given;
5. step the body for one control period.

A seed fixes everything: the start perturbation is drawn from
``numpy.random.default_rng(seed)`` and MuJoCo is deterministic, so the same
seed gives the same numbers.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from spinalcpg.bodies.base import BodyState, MujocoBody
from spinalcpg.bodies.falls import is_fallen
from spinalcpg.cpg.drive import Drive
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.sim.metrics import RolloutResult, SegmentTracker

#: ``descending(state) -> Drive``, called once per control step.
DescendingFn = Callable[[BodyState], Drive]
#: ``motor(state, cpg_command) -> command``, e.g. an actor blended in by a gate.
MotorFn = Callable[[BodyState, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Trace:
    """Per-control-step recordings of a rollout (T steps).

    Attributes:
        time_s: (T,) simulated time (s).
        position: (T, 3) trunk position (m, world).
        yaw: (T,) heading (rad).
        forward_speed: (T,) trunk velocity along the current heading (m/s).
        foot_contacts: (T, 4) bool, legs FL, FR, RL, RR.
        phases: (T, 4) CPG phases (rad).
        cpg_commands: (T, n) CPG output.
        commands: (T, n) command sent to the body (after ``motor``).
        steering: (T,) steering input.
        amp_scale: (T,) amplitude scale input.
        cpg_weight: (T,) gate weight of the CPG, NaN without a gate.
    """

    time_s: np.ndarray
    position: np.ndarray
    yaw: np.ndarray
    forward_speed: np.ndarray
    foot_contacts: np.ndarray
    phases: np.ndarray
    cpg_commands: np.ndarray
    commands: np.ndarray
    steering: np.ndarray
    amp_scale: np.ndarray
    cpg_weight: np.ndarray


def run_rollout(
    body: MujocoBody,
    cpg: SpinalCPG,
    seconds: float,
    seed: int = 0,
    *,
    descending: Drive | DescendingFn = Drive(),  # noqa: B008 -- frozen, shared safely
    motor: MotorFn | None = None,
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
    check_layout(body, cpg)
    rng = np.random.default_rng(seed)
    n_steps = int(round(seconds / body.control_dt))
    if n_steps < 1:
        raise ValueError(f"seconds must be at least one control period ({body.control_dt:g} s), got {seconds!r}")
    fixed = descending if isinstance(descending, Drive) else None
    step_cpg = cpg.compute_tendon if body.layout == "tendons" else cpg.compute
    recorder = _Recorder(n_steps, body.n_commands) if record else None

    state = body.reset(rng, perturbation)
    cpg.reset()
    tracker = SegmentTracker()
    tracker.start_segment(state.position, state.yaw)
    fallen = False
    energy_j = 0.0  # work of earlier segments (a reset zeroes the body's counter)
    bar = _progress_bar(n_steps, body.name) if progress else None
    wall0 = time.perf_counter()
    for k in range(n_steps):
        mod = fixed if fixed is not None else descending(state)
        cpg_command = step_cpg(body.control_dt, mod.arousal, mod.freq_scale, mod.amp_scale, mod.steering)
        command = cpg_command if motor is None else motor(state, cpg_command)
        body.step(command)
        if on_step is not None:
            on_step(body)
        state = body.state()
        tracker.step(state.position, state.yaw, state.foot_contacts)
        if recorder is not None:
            recorder.add(k, state, cpg.phases, cpg_command, command, mod, getattr(motor, "cpg_weight", np.nan))
        now_fallen = is_fallen(state, body.standing_height)
        if now_fallen and not fallen:
            tracker.fell(state.time)
            if stop_on_fall:
                break
            if auto_reset:
                tracker.end_segment(state.position)
                energy_j += body.energy_j
                state = body.reset(rng, perturbation)
                cpg.reset()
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


def _progress_bar(total: int, name: str):
    from spinalcpg.progress import progress_bar

    return progress_bar(total=total, desc=f"{name} rollout", unit="step")


class _Recorder:
    def __init__(self, n: int, n_commands: int) -> None:
        self.time_s = np.zeros(n)
        self.position = np.zeros((n, 3))
        self.yaw = np.zeros(n)
        self.forward_speed = np.zeros(n)
        self.foot_contacts = np.zeros((n, 4), dtype=bool)
        self.phases = np.zeros((n, 4))
        self.cpg_commands = np.zeros((n, n_commands))
        self.commands = np.zeros((n, n_commands))
        self.steering = np.zeros(n)
        self.amp_scale = np.zeros(n)
        self.cpg_weight = np.full(n, np.nan)

    def add(self, k, state: BodyState, phases, cpg_command, command, mod: Drive, weight) -> None:
        self.time_s[k] = state.time
        self.position[k] = state.position
        self.yaw[k] = state.yaw
        self.forward_speed[k] = (
            state.linear_velocity[0] * np.cos(state.yaw) + state.linear_velocity[1] * np.sin(state.yaw)
        )
        self.foot_contacts[k] = state.foot_contacts
        self.phases[k] = phases
        self.cpg_commands[k] = cpg_command
        self.commands[k] = command
        self.steering[k] = mod.steering
        self.amp_scale[k] = mod.amp_scale
        self.cpg_weight[k] = weight

    def trace(self, n: int) -> Trace:
        return Trace(**{name: getattr(self, name)[:n] for name in Trace.__dataclass_fields__})
