"""How well an actor learns the CPG's command while the CPG walks: the imitation measure.

The CPG holds all the control (the actor acts on nothing) and the actor learns from the
efference copy of the command sent, as behind the gate, with no reward (a reward-modulated term
stays idle); the heading is held by the brainstem, the reflexes named are in the loop, the robot
starts unperturbed and a fall resets it. The score of a window of steps is
the R^2 of the actor's command against the command sent, over all commands:

    R^2 = 1 - sum (a - m)^2 / sum (m - mean(m))^2

(1: a perfect copy; 0: no better than the command's mean; it can be negative). It is what the
agreement rule (:mod:`spinalcpg.gating.competence`) scores per second, measured here without the
gate's blend in the way. ``benchmarks/bench_handover.py --imitation`` prints it.
"""

from __future__ import annotations

import numpy as np

from spinalcpg.actors.base import Actor, ActorObservation
from spinalcpg.bodies.base import MujocoBody
from spinalcpg.brainstem.heading import HeadingController
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.reflexes import make_reflexes
from spinalcpg.sim.rollout import run_rollout


def r_squared(actor_commands: np.ndarray, commands: np.ndarray, axis=None):
    """The R^2 of ``actor_commands`` against ``commands`` ((steps, n) each): over all commands
    (``axis=None``), or per command (``axis=0``)."""
    residual = ((actor_commands - commands) ** 2).sum(axis=axis)
    spread = ((commands - commands.mean(axis=0)) ** 2).sum(axis=axis)
    return 1.0 - residual / spread


def imitation_run(actor: Actor, body: MujocoBody, cpg: SpinalCPG, steps: int, seed: int = 0,
                  reflexes="none") -> tuple[np.ndarray, np.ndarray]:
    """``steps`` control steps of ``cpg`` walking ``body`` with ``actor`` learning from it (see the module doc).

    Args:
        actor: the actor (learns in place), for the body's command length and control period.
        body, cpg: the robot and its CPG (e.g. :func:`spinalcpg.presets.build`).
        steps: control steps, >= 1.
        seed: the rollout's seed.
        reflexes: the reflexes in the loop, as ``spinalcpg walk --reflexes`` takes them.

    Returns:
        ``(actor_commands, commands)``, each (steps, n_commands): the actor's proposal and the command
        sent, step by step.
    """
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 1:
        raise ValueError(f"steps must be an integer >= 1, got {steps!r}")
    if actor.n_commands != body.n_commands:
        raise ValueError(f"actor makes {actor.n_commands} commands but {body.name} takes {body.n_commands}")
    pairs: list[tuple[np.ndarray, np.ndarray]] = []

    class Learner:
        """The motor stage: the actor acts and learns; the command goes to the body unchanged."""

        def reset(self) -> None:
            self.start_yaw = None
            actor.reset()

        def __call__(self, state, command):
            if self.start_yaw is None:
                self.start_yaw = state.yaw
            obs = ActorObservation(state, cpg.phases, command, 1.0, body.standing_height, self.start_yaw)
            pairs.append((np.array(actor.act(obs), dtype=float), command.copy()))
            actor.learn(0.0, command)
            return command

    run_rollout(body, cpg, int(steps) * body.control_dt, seed, motor=Learner(), descending=HeadingController(),
                reflexes=make_reflexes(reflexes, body, cpg), auto_reset=True)
    actor_commands, commands = (np.array(x) for x in zip(*pairs, strict=True))
    return actor_commands, commands
