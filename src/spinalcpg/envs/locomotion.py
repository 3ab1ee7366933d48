"""``SpinalCPGEnv``: a Gymnasium environment in which the agent is the actor behind the competence gate.

## Description
A quadruped (the menagerie Unitree Go2 or the dm_control quadruped) walks with
the package's spinal CPG. The agent's action is the *actor's* command, of the
CPG's layout; inside the environment the CPG steps, the heading is held by the
brainstem (:class:`~spinalcpg.brainstem.heading.HeadingController` steers the
CPG), and the competence gate blends ``motor = CPG x w + action x (1 - w)``.
The CPG weight ``w`` starts at 0.9 and falls (rate-limited) as the *actor's*
competence rises: an agent that does nothing or acts at random keeps w at 0.9;
one whose commands walk on their own is handed up to 60 % of the control. With
``gate="probe"`` (default, :mod:`spinalcpg.gating.probe`) competence is earned
in guarded probes, a few seconds in which the gate lowers the CPG's weight
below w and a guard hands control back to the CPG the step the trunk tilts,
sinks, spins or slows; with ``gate="agreement"`` (:mod:`spinalcpg.gating.competence`)
by the action's agreement with the command sent.

## Action Space
``Box(-1, 1, (12,), float32)``: per leg (FL, FR, RL, RR) ``[abd, hip, knee]``
(Go2) or ``[yaw, lift, extend]`` (dm quadruped), the package's command
conventions (:mod:`spinalcpg.conventions`). Non-finite actions raise ValueError.

## Observation Space
``Box(-inf, inf, (56,), float32)``, :meth:`ActorObservation.vector
<spinalcpg.actors.base.ActorObservation.vector>`: joint positions (12, rad),
joint velocities / 10 (12), trunk up_z, height / standing height, forward,
lateral and vertical speed / 2 (heading frame), yaw rate (rad/s), heading minus
the start heading (rad), cos and sin of the four CPG phases (8), the CPG's
command this step (12), the CPG weight w, foot contacts (4).

## Rewards
``reward = v / v_target + upright_weight x upright_score(up_z)`` per step, minus
``fall_penalty`` on the step that falls (:func:`~spinalcpg.gating.competence.walking_reward`):
``v`` is the trunk velocity along the episode's start heading (m/s), ``v_target``
the ``target_speed_mps``, ``upright_score`` 1 at up_z >= 0.9 and 0 at the fall
threshold 0.3.

## Starting State
The robot's standing pose with the start perturbation (``perturbation``, see
``MujocoBody.reset``) drawn from the environment's seeded generator; the CPG at
its initial phases. A reset *with a seed* (or ``options={"reset_competence": True}``)
also starts a new actor life (competence 0, w 0.9); a reset without one keeps the
competence earned so far, so w carries over episodes.

A velocity command for the episode: ``options={"speed_mps": V, "yaw_rate_dps": W}``
(m/s in [0, 10]; deg/s in [-360, 360], + counter-clockwise; W defaults to 0): the
brainstem then drives the CPG through the config's calibrated velocity map
(:class:`~spinalcpg.brainstem.velocity.VelocityController`) instead of holding the
heading. A reset without ``speed_mps`` goes back to holding the heading. A bad value
raises ValueError naming the field; a config without a velocity map refuses the option.

## Episode End
Terminated when the robot falls (:func:`spinalcpg.bodies.falls.is_fallen`:
trunk below 0.45 x standing height or up_z < 0.3); the fall also costs
competence. Truncated after ``max_episode_steps`` (registered: 1000 control
steps, 10 s at every robot's default 100 Hz control).

## Arguments
* ``robot``: ``"go2"``, ``"dm-quadruped"`` or ``"ant"``; default ``"go2"``.
* ``target_speed_mps``: speed that earns reward 1 and full competence credit
  (m/s, > 0); default None = 0.8 x the robot's CPG-only speed, measured at
  construction by a 10 s rollout (seed 0).
* ``perturbation``: start perturbation, in [0, 1]; default 0.5.
* ``upright_weight``: reward weight of uprightness (>= 0); default 0.5.
* ``fall_penalty``: reward subtracted on a fall (>= 0); default 10.
* ``gait``, ``config_path``: the CPG configuration (see ``spinalcpg walk``);
  default the shipped trot.
* ``reflexes``: extra stages of the control loop (:mod:`spinalcpg.reflexes`),
  placed around the CPG as in rollouts; default none.
* ``gate``: the competence rule, ``"probe"`` (default) or ``"agreement"``.

## Info
``competence``, ``cpg_weight`` (the gate's w), ``blend_weight`` (the CPG's weight in the
step's blend: w, lower in a probe, 1 after a guard trip), ``gate`` (the rule's name),
``probe`` (None for the agreement rule; else a dict: ``phase`` (``wait``, ``in``, ``hold``,
``out``, ``recover``), ``boldness`` (0..1, how deep the next probe goes), ``weight`` (the
probe's CPG weight, None outside a probe), ``probes``,
``failed``, ``trips``, ``last_trip`` (``tilt``, ``sink``, ``spin``, ``slow`` or None),
``last_score``, ``probe_falls``), ``forward_speed_mps``, ``falls`` (this actor
life), ``motor_command`` (the blended command sent to the body), ``cpg_command`` (the CPG's
command of the next step, which the observation holds too). The observation's CPG weight
is ``blend_weight``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from spinalcpg.actors.base import ActorObservation, observation_size
from spinalcpg.bodies.base import BodyState, forward_speed
from spinalcpg.bodies.falls import is_fallen
from spinalcpg.brainstem.heading import HeadingController
from spinalcpg.brainstem.velocity import VelocityController, check_velocity_command
from spinalcpg.cpg.drive import Drive
from spinalcpg.gating.actor_gate import TARGET_SPEED_FRACTION, ActionGate, check_command
from spinalcpg.gating.competence import CompetenceEstimator, walking_reward
from spinalcpg.gating.rules import GATES, make_gate
from spinalcpg.presets import build, velocity_map
from spinalcpg.sim.calibration import cpg_only_speed
from spinalcpg.sim.loop import ControlLoop, Stage, standard_stages

#: Reward subtracted on the step that falls (default).
FALL_PENALTY = 10.0
#: Reward weight of uprightness (default).
UPRIGHT_WEIGHT = 0.5


def _non_negative(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)) or not (
        math.isfinite(value) and value >= 0
    ):
        raise ValueError(f"{name} must be a finite number >= 0, got {value!r}")
    return float(value)


class _Brainstem:
    """The environment's descending drive: the heading held, or an episode's velocity command."""

    def __init__(self) -> None:
        self.heading = HeadingController()
        self.velocity: VelocityController | None = None

    def reset(self) -> None:
        self.heading.reset()
        if self.velocity is not None:
            self.velocity.reset()

    def __call__(self, state: BodyState) -> Drive:
        return (self.velocity or self.heading)(state)


class SpinalCPGEnv(gym.Env):
    """See the module docstring (Gymnasium v5 style)."""

    metadata = {"render_modes": []}

    def __init__(self, robot: str = "go2", target_speed_mps: float | None = None, perturbation: float = 0.5,
                 upright_weight: float = UPRIGHT_WEIGHT, fall_penalty: float = FALL_PENALTY,
                 gait: str | None = None, config_path: str | None = None, reflexes: Sequence[Stage] = (),
                 gate: str = "probe"):
        self.body, self.cpg, _ = build(robot, gait, config_path)
        self._config_options = (robot, gait, config_path)
        if not (isinstance(perturbation, (int, float)) and 0.0 <= perturbation <= 1.0):
            raise ValueError(f"perturbation must be in [0, 1], got {perturbation!r}")
        self.perturbation = float(perturbation)
        self.upright_weight = _non_negative("upright_weight", upright_weight)
        self.fall_penalty = _non_negative("fall_penalty", fall_penalty)
        if gate not in GATES:  # before the CPG-only run below
            raise ValueError(f"gate must be one of {list(GATES)}, got {gate!r}")
        if target_speed_mps is None:
            reference_speed_mps = cpg_only_speed(self.body, self.cpg, 0, self.perturbation)
        else:
            CompetenceEstimator(target_speed_mps, self.body.control_dt)  # refuses a bad target_speed_mps, naming it
            reference_speed_mps = target_speed_mps / TARGET_SPEED_FRACTION
        self.gate = make_gate(gate, reference_speed_mps, self.body)
        self.target_speed_mps = self.gate.target_speed_mps
        self._action_gate = ActionGate(self.gate, self.cpg)
        self._brainstem = _Brainstem()
        stages = standard_stages(self.body, self.cpg, self._brainstem, reflexes)
        self.loop = ControlLoop(self.body, [*stages, self._action_gate])
        n = self.body.n_commands
        self.action_space = spaces.Box(-1.0, 1.0, (n,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (observation_size(n),), dtype=np.float32)

    def _observe(self) -> np.ndarray:
        """Plan the next step (brainstem, CPG, reflexes) and return what the agent sees of it."""
        self.loop.plan()
        return self.actor_observation().vector()

    def actor_observation(self) -> ActorObservation:
        """The step planned now as an actor (:mod:`spinalcpg.actors`) sees it: the observation vector's
        fields, unflattened (the sensory state, the CPG's phases and command, the blend weight), so an
        :class:`~spinalcpg.actors.base.Actor` can be the agent."""
        signals = self.loop.signals
        return ActorObservation(signals.state, self.cpg.phases, signals.cpg_command, self.gate.blend_weight,
                                self.body.standing_height, self._start_yaw)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        options = options or {}
        self._brainstem.velocity = self._velocity_command(options)
        if seed is not None or options.get("reset_competence", False):
            self.gate.reset()
        state = self.loop.reset(self.np_random, self.perturbation)
        self._start_yaw = state.yaw
        obs = self._observe()
        return obs, self._info(forward_speed(state, self._start_yaw), self.loop.signals.cpg_command)

    def _velocity_command(self, options: dict) -> VelocityController | None:
        """The episode's :class:`VelocityController` from reset ``options``, or None (hold the heading)."""
        if "speed_mps" not in options:
            if "yaw_rate_dps" in options:
                raise ValueError(f"yaw_rate_dps ({options['yaw_rate_dps']!r}) needs a speed_mps option")
            return None
        speed, yaw_rate = check_velocity_command(options["speed_mps"], options.get("yaw_rate_dps", 0.0))
        if not hasattr(self, "_velocity_map"):
            self._velocity_map = velocity_map(*self._config_options)
        return VelocityController(self._velocity_map, speed, yaw_rate)

    def step(self, action):
        self._action_gate.action = check_command(action, self.body.n_commands, "action")
        state = self.loop.act()
        fallen = is_fallen(state, self.body.standing_height)
        speed = forward_speed(state, self._start_yaw)
        reward = walking_reward(speed, state.up_z, self.target_speed_mps, self.upright_weight)
        if fallen:
            self.loop.fell()
            reward -= self.fall_penalty
        motor = self._action_gate.motor
        obs = self._observe()
        return obs, float(reward), bool(fallen), False, self._info(speed, motor)

    def _info(self, speed: float, motor: np.ndarray) -> dict:
        return {**self.gate.info(), "forward_speed_mps": speed, "falls": self.gate.falls,
                "motor_command": np.asarray(motor), "cpg_command": self.loop.signals.cpg_command.copy()}
