"""Actors that bound what the competence gate must do.

* :class:`ZeroActor` proposes nothing (all zeros): it must never earn competence.
* :class:`RandomActor` proposes uniform noise: it must never earn competence.
* :class:`CPGCopyActor` proposes the CPG's own command, a command known to walk:
  it must earn full competence (the gate's floor) without falls.
"""

from __future__ import annotations

import numpy as np

from spinalcpg.actors.base import Actor, ActorObservation


class ZeroActor(Actor):
    """Always the zero command."""

    def act(self, obs: ActorObservation) -> np.ndarray:
        return np.zeros(self.n_commands)


class RandomActor(Actor):
    """Independent uniform commands in ``[-scale, scale]`` every step.

    Args:
        n_commands: command length, >= 1.
        scale: half-width of the uniform distribution [-, (0, 1]]; default 1.0.
        seed: seed of its generator (reseeded by :meth:`reset` when given an rng); default 0.
    """

    def __init__(self, n_commands: int, scale: float = 1.0, seed: int = 0):
        super().__init__(n_commands)
        if not (np.isfinite(scale) and 0.0 < scale <= 1.0):
            raise ValueError(f"scale must be in (0, 1], got {scale!r}")
        self.scale = float(scale)
        self.rng = np.random.default_rng(seed)

    def reset(self, rng: np.random.Generator | None = None) -> None:
        if rng is not None:
            self.rng = np.random.default_rng(rng.integers(2**63))

    def act(self, obs: ActorObservation) -> np.ndarray:
        return self.rng.uniform(-self.scale, self.scale, self.n_commands)


class CPGCopyActor(Actor):
    """Proposes exactly the CPG's command."""

    def act(self, obs: ActorObservation) -> np.ndarray:
        return np.array(obs.cpg_command, dtype=float)
