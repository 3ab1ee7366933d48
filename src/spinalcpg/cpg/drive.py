"""What the CPG is given each control step: the descending drive (brainstem) and sensory feedback."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Drive:
    """The descending (brainstem) drive of the CPG for one control step.

    Attributes:
        steering: [-1, 1], + turns right.
        amp_scale: amplitude multiplier [0, 2] (the proximity brake sets it).
        freq_scale: frequency multiplier [0, 3].
        arousal: [0, 1]; 0.5 is neutral.
    """

    steering: float = 0.0
    amp_scale: float = 1.0
    freq_scale: float = 1.0
    arousal: float = 0.5
