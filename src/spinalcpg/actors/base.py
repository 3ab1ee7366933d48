"""The actor interface: what the competence gate blends with the CPG.

An actor sees an :class:`ActorObservation` (proprioception, trunk state, the
CPG's phases and its current command) and returns a command of the CPG's layout
(values in [-1, 1]); it may learn from a reward and from the motor command it
was blended into. Any policy fits in a few lines, e.g. a Stable-Baselines3 model::

    class PolicyActor(Actor):
        def __init__(self, model, n_commands):
            super().__init__(n_commands)
            self.model = model

        def act(self, obs):
            return self.model.predict(obs.vector(), deterministic=True)[0]

``obs.vector()`` is the observation of the Gymnasium environments
(:mod:`spinalcpg.envs`), so a policy trained there runs here unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spinalcpg.bodies.base import BodyState
from spinalcpg.conventions import wrap_angle

#: Joint velocities are divided by this in the observation vector (rad/s).
JOINT_VELOCITY_SCALE = 10.0
#: Trunk height is divided by the standing height; speeds by this (m/s).
SPEED_SCALE = 2.0


@dataclass(frozen=True)
class ActorObservation:
    """What an actor sees at one control step.

    Attributes:
        state: the body's state (proprioception: ``joint_positions`` (rad),
            ``joint_velocities`` (rad/s); trunk: ``up_z``, ``height`` (m),
            ``linear_velocity`` (m/s), ``yaw_rate`` (rad/s); ``foot_contacts``).
        phases: the CPG's leg phases (rad, FL, FR, RL, RR), shape (4,).
        cpg_command: the CPG's command this step, shape (n,), in [-1, 1].
        cpg_weight: the gate's current CPG weight, in [0, 1].
        standing_height: the body's standing trunk height (m), to normalise ``height``.
        start_yaw: the heading at the episode's reset (rad): "forward".
    """

    state: BodyState
    phases: np.ndarray
    cpg_command: np.ndarray
    cpg_weight: float
    standing_height: float
    start_yaw: float

    def vector(self) -> np.ndarray:
        """The flat float32 observation of the Gymnasium environments.

        Layout (length ``3 n + 20`` for ``n`` commands; 56 for the Go2 and the dm quadruped):
        joint positions (n, rad), joint velocities / 10 (n), up_z, height /
        standing height, forward speed / 2, lateral speed / 2, vertical speed / 2
        (trunk heading frame), yaw rate (rad/s), heading minus the start heading (rad,
        wrapped), cos and sin of the four phases (8),
        the CPG command (n), the CPG weight, and the four foot contacts (0/1).
        """
        s = self.state
        c, si = np.cos(s.yaw), np.sin(s.yaw)
        v = s.linear_velocity
        trunk = np.array([
            s.up_z, s.height / self.standing_height,
            (v[0] * c + v[1] * si) / SPEED_SCALE, (-v[0] * si + v[1] * c) / SPEED_SCALE, v[2] / SPEED_SCALE,
            s.yaw_rate, float(wrap_angle(s.yaw - self.start_yaw)),
        ])
        return np.concatenate([
            s.joint_positions, s.joint_velocities / JOINT_VELOCITY_SCALE, trunk,
            np.cos(self.phases), np.sin(self.phases), self.cpg_command, [self.cpg_weight],
            s.foot_contacts.astype(float),
        ]).astype(np.float32)


def observation_size(n_commands: int) -> int:
    """Length of :meth:`ActorObservation.vector` for ``n_commands`` commands."""
    return 3 * n_commands + 20


class Actor:
    """Base class of actors: override :meth:`act`; :meth:`learn` and :meth:`reset` are optional.

    Args:
        n_commands: length of the command (the CPG's, 12 for both robots), >= 1.
    """

    #: Whether :meth:`learn` does anything (tools skip computing rewards otherwise).
    learns: bool = False

    def __init__(self, n_commands: int):
        if isinstance(n_commands, bool) or not isinstance(n_commands, (int, np.integer)) or n_commands < 1:
            raise ValueError(f"n_commands must be an integer >= 1, got {n_commands!r}")
        self.n_commands = int(n_commands)

    def reset(self, rng: np.random.Generator | None = None) -> None:
        """Start of an episode (the body was reset); learned state is kept."""

    def act(self, obs: ActorObservation) -> np.ndarray:
        """The actor's command for ``obs``: shape ``(n_commands,)``, finite, in [-1, 1]."""
        raise NotImplementedError

    def learn(self, reward: float, motor_command: np.ndarray) -> None:
        """Called after each :meth:`act` with the reward of the state that act saw (the
        outcome of the earlier commands) and ``motor_command``, what was executed of
        this act's command after the gate's blend (an efference copy)."""
