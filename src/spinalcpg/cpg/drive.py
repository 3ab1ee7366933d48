"""What the CPG is given each control step: the descending drive (brainstem) and sensory feedback."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Drive:
    """The descending (brainstem) drive of the CPG for one control step.

    Attributes:
        steering: [-1, 1], + turns right.
        amp_scale: amplitude multiplier [0, 2] (the proximity brake sets it).
        freq_scale: frequency multiplier [0, 3].
        arousal: [0, 1]; 0.5 is neutral.
        gait: the gait to walk in, a name of the loop's gait repertoire
            (:class:`~spinalcpg.sim.loop.CPGStage`); a change morphs the CPG into that
            gait's config (:meth:`~spinalcpg.cpg.network.BatchedSpinalCPG.set_config`).
            None (default) keeps the current one.
    """

    steering: float = 0.0
    amp_scale: float = 1.0
    freq_scale: float = 1.0
    arousal: float = 0.5
    gait: str | None = None


def descending_drive(descending, state) -> Drive:
    """This step's drive of ``descending``: a fixed :class:`Drive` itself, or ``descending(state)``
    (a brainstem controller, a function of the sensed state)."""
    return descending if isinstance(descending, Drive) else descending(state)


def reset_descending(descending) -> None:
    """Call ``descending.reset()`` where it is a controller that has one (a fixed :class:`Drive` has no state)."""
    reset = getattr(descending, "reset", None)
    if reset is not None and not isinstance(descending, Drive):
        reset()


@dataclass(frozen=True)
class Feedback:
    """Sensory feedback into the oscillators for one control step (from the reflex stages).

    Attributes:
        phase_shift: per leg (FL, FR, RL, RR) a phase change added to the
            oscillator this step (rad; + advances the leg), shape ``(4,)`` or
            ``(N, 4)`` for a batch; None for none. Phase resetting at touchdown
            and load (Tegotae) feedback write it; see :mod:`spinalcpg.reflexes`.
    """

    phase_shift: np.ndarray | None = None
