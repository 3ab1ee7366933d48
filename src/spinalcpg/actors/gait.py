"""A second CPG, running another configuration, as the actor: an actor that walks its own way.

:class:`GaitActor` steps its own :class:`~spinalcpg.cpg.network.SpinalCPG` (e.g. the
evolved Go2 trot, 4.4 Hz, while the gate's CPG runs the hand-tuned trot, 3.5 Hz),
steered by its own ``steer(state) -> Drive`` (a heading controller the caller gives
it: this layer does not know the brainstem).

With ``lag`` (cycles, in [0, 1)) its rhythm is entrained to the rhythm the actor
observes, the gate CPG's front-left phase (``obs.phases[0]``, which every actor sees),
``lag`` of a cycle behind: each step a phase shift, the same for all four legs, puts its
front-left leg there, so it keeps its own waveforms and leg offsets at the observed
frequency. With ``lag=None`` it runs free. Measured on the Go2 (hand-tuned trot CPG, the
evolved trot as the actor, fixed blend weights, 10 s, seed 0):

* free, the two rhythms beat at their frequency difference (0.9 Hz): every blend from
  CPG weight 0.3 to 0.6 walked at 0.50-1.38 m/s, slower than either alone (1.64 and
  2.4 m/s), and handing control back mid-beat threw the trunk (falls after a probe);
* entrained in step (``lag=0``) it walks 1.60-1.94 m/s from weight 0.3 to 0.8 but falls
  below 0.3, and it agrees with the CPG's command enough for the agreement rule to hand
  it control too (w 0.53 after 20k steps);
* a quarter cycle behind (``lag=0.25``, what ``spinalcpg learn --actor gait:FILE`` runs):
  2.22 m/s at weight 0.1, 0.96-1.08 m/s from 0.3 to 0.6 (the blend of two trots a
  quarter cycle apart is a trot of smaller strides), no fall down to 0.1; its command is
  uncorrelated with the CPG's (a quarter cycle apart), so the agreement rule scores it 0.

It never
learns; it copies nothing: the agreement rule scores it about 0.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from spinalcpg.actors.base import Actor, ActorObservation
from spinalcpg.bodies.base import BodyState
from spinalcpg.conventions import TWO_PI, wrap_angle
from spinalcpg.cpg.drive import Drive, Feedback
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.params import check_number


class GaitActor(Actor):
    """The command of a CPG of its own (see the module docstring).

    Args:
        cpg: the actor's CPG (reset with every episode).
        control_dt: the body's control period (s), > 0.
        tendons: whether the body takes tendon commands (``compute_tendon``).
        command_scale: per-command factor, shape (n,), finite and in [0, 10]; None for ones.
        steer: ``steer(state) -> Drive`` each step, with an optional ``reset()``; None for a
            fixed ``Drive()``.
        lag: entrain its rhythm this fraction of a cycle behind the observed front-left phase
            [cycles, [0, 1)], or None to run free (default).
    """

    def __init__(self, cpg: SpinalCPG, control_dt: float, tendons: bool = False,
                 command_scale: np.ndarray | None = None,
                 steer: Callable[[BodyState], Drive] | None = None, lag: float | None = None) -> None:
        super().__init__(cpg.n_actuators)
        if not (np.isfinite(control_dt) and control_dt > 0):
            raise ValueError(f"control_dt must be a finite number > 0 (s), got {control_dt!r}")
        scale = np.ones(self.n_commands) if command_scale is None else np.asarray(command_scale, dtype=float)
        if scale.shape != (self.n_commands,) or not np.all(np.isfinite(scale)) or np.any(scale < 0) or np.any(
                scale > 10):
            raise ValueError(f"command_scale must be {self.n_commands} numbers in [0, 10], got {command_scale!r}")
        self.cpg, self.control_dt, self.tendons, self.command_scale, self.steer = (
            cpg, float(control_dt), bool(tendons), scale, steer)
        if lag is not None:
            check_number("lag", lag, 0.0, 1.0)
            if lag == 1.0:
                raise ValueError(f"lag must be in [0, 1) cycles, got {lag!r}")
        self.lag = None if lag is None else float(lag)
        self.reset()

    def reset(self, rng: np.random.Generator | None = None) -> None:
        """The episode starts again: the CPG at its initial phases, the steering afresh."""
        self.cpg.reset()
        reset = getattr(self.steer, "reset", None)
        if reset is not None:
            reset()

    def act(self, obs: ActorObservation) -> np.ndarray:
        drive = Drive() if self.steer is None else self.steer(obs.state)
        feedback = None
        if self.lag is not None:  # the shift that lands its front-left phase, after its own advance, on the target
            advance = TWO_PI * self.cpg.config.frequency * drive.freq_scale * self.control_dt
            shift = float(wrap_angle(obs.phases[0] - TWO_PI * self.lag - self.cpg.phases[0] - advance))
            feedback = Feedback(phase_shift=np.full(4, shift))
        command = self.cpg.step(self.control_dt, drive, feedback, self.tendons)
        return np.clip(command * self.command_scale, -1.0, 1.0)
