"""The righting reflex: on its side or back the robot runs a roll-over program, then the gait resumes.

Biology: righting reactions are brainstem/spinal programs released by the
vestibular organs when the body is not upright (Magnus 1926): the limbs of the
lower side push against the ground and those of the upper side fold over, so
the trunk rolls back onto its feet.

Program: it starts when the trunk's up axis has a world-z component below
``on_up_z`` and stops when it is above ``off_up_z``. The roll direction is
fixed when it starts, by the sign of the IMU's roll (the lower side is the one
the trunk lies on). While it runs, the CPG's command is replaced by pulses of
``period_s`` seconds, ``push = 0.5 - 0.5 cos(2 pi t / period_s)`` (0 -> 1 -> 0)::

    lower legs:  length = -push (extend),  abd = +push (feet away from the body)
    upper legs:  length = +push (fold),    abd = -push (feet over the body)
    swing (hip): 0

On a robot without an abduction channel only the lengths push.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from spinalcpg.conventions import LEG_SIDE
from spinalcpg.params import check_fields, param
from spinalcpg.reflexes.base import Reflex, Walker


@dataclass(frozen=True)
class RightingGains:
    """Thresholds and timing of the righting program.

    Attributes:
        on_up_z: start below this up-axis z [-, [-1, 1]]; default 0.3 (the fall threshold).
        off_up_z: stop above this up-axis z [-, [-1, 1]], > on_up_z; default 0.8.
        period_s: one push [s, (0, 5]]; default 0.8.
        strength: the push's amplitude [-, [0, 1]]; default 1.
    """

    on_up_z: float = param(0.3, "-", -1.0, 1.0, "start below this up-axis z")
    off_up_z: float = param(0.8, "-", -1.0, 1.0, "stop above this up-axis z")
    period_s: float = param(0.8, "s", 0.0, 5.0, "one push", open_low=True)
    strength: float = param(1.0, "-", 0.0, 1.0, "push amplitude")

    def __post_init__(self) -> None:
        check_fields(self)
        if self.off_up_z <= self.on_up_z:
            raise ValueError(f"off_up_z must be > on_up_z ({self.on_up_z}), got {self.off_up_z!r}")


class Righting(Reflex):
    """Roll-over program when the trunk is on its side or back (see the module doc)."""

    name = "righting"

    def __init__(self, walker: Walker, gains: RightingGains = RightingGains()) -> None:  # noqa: B008 -- frozen
        self.walker, self.gains = walker, gains
        self._length = walker.slot(walker.length_slot)
        self._abd = None if walker.abd_slot is None else walker.slot(walker.abd_slot)
        self.reset()

    def reset(self) -> None:
        self.active = False
        self.elapsed_s = 0.0
        self._lower_side = 0.0

    def __call__(self, signals) -> None:
        g, s = self.gains, signals.state
        if not self.active:
            if s.up_z >= g.on_up_z:
                return
            self.active, self.elapsed_s = True, 0.0
            self._lower_side = -1.0 if s.roll >= 0.0 else 1.0  # roll + : right side (side -1) down
        elif s.up_z > g.off_up_z:
            self.active = False
            return
        push = g.strength * (0.5 - 0.5 * math.cos(2.0 * math.pi * self.elapsed_s / g.period_s))
        lower = LEG_SIDE == self._lower_side
        command = np.zeros(self.walker.n_commands)
        command[self._length] = np.where(lower, -push, push)
        if self._abd is not None:
            command[self._abd] = np.where(lower, push, -push)
        signals.command = command
        self.elapsed_s += self.walker.dt
