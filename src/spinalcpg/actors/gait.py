"""A second CPG, running another configuration, as the actor: an actor that walks its own way.

:class:`GaitActor` steps its own :class:`~spinalcpg.cpg.network.SpinalCPG` (e.g. the
evolved Go2 trot, 4.4 Hz, while the gate's CPG runs the hand-tuned trot, 3.5 Hz),
steered by its own ``steer(state) -> Drive`` (a heading controller the caller gives
it: this layer does not know the brainstem). Its rhythm is its own: it never looks at
the gate's CPG, so behind a gate that holds w at 0.9 its command beats against the
CPG's at the difference of their frequencies, and the agreement rule scores it about 0.
What the body walks at lower blend weights depends on whether the gate's CPG follows
the rhythm it is sent (:mod:`spinalcpg.gating.follow`; the probe gate's does).
It never learns; it copies nothing.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from spinalcpg.actors.base import Actor, ActorObservation
from spinalcpg.bodies.base import BodyState
from spinalcpg.cpg.drive import Drive
from spinalcpg.cpg.network import SpinalCPG


class GaitActor(Actor):
    """The command of a CPG of its own (see the module docstring).

    Args:
        cpg: the actor's CPG (reset with every episode).
        control_dt: the body's control period (s), > 0.
        tendons: whether the body takes tendon commands (``compute_tendon``).
        command_scale: per-command factor, shape (n,), finite and in [0, 10]; None for ones.
        steer: ``steer(state) -> Drive`` each step, with an optional ``reset()``; None for a
            fixed ``Drive()``.
    """

    def __init__(self, cpg: SpinalCPG, control_dt: float, tendons: bool = False,
                 command_scale: np.ndarray | None = None,
                 steer: Callable[[BodyState], Drive] | None = None) -> None:
        super().__init__(cpg.n_actuators)
        if not (np.isfinite(control_dt) and control_dt > 0):
            raise ValueError(f"control_dt must be a finite number > 0 (s), got {control_dt!r}")
        scale = np.ones(self.n_commands) if command_scale is None else np.asarray(command_scale, dtype=float)
        if scale.shape != (self.n_commands,) or not np.all(np.isfinite(scale)) or np.any(scale < 0) or np.any(
                scale > 10):
            raise ValueError(f"command_scale must be {self.n_commands} numbers in [0, 10], got {command_scale!r}")
        self.cpg, self.control_dt, self.tendons, self.command_scale, self.steer = (
            cpg, float(control_dt), bool(tendons), scale, steer)
        self.reset()

    def reset(self, rng: np.random.Generator | None = None) -> None:
        """The episode starts again: the CPG at its initial phases, the steering afresh."""
        self.cpg.reset()
        reset = getattr(self.steer, "reset", None)
        if reset is not None:
            reset()

    def act(self, obs: ActorObservation) -> np.ndarray:
        drive = Drive() if self.steer is None else self.steer(obs.state)
        command = self.cpg.step(self.control_dt, drive, None, self.tendons)
        return np.clip(command * self.command_scale, -1.0, 1.0)
