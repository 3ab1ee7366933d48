"""The stumble (flexor) reflex: a swing foot that meets resistance early lifts higher and lengthens its swing.

Biology: a touch on the dorsum of the foot during swing flexes the knee and
lifts the foot over the obstacle (the stumbling corrective reaction, Forssberg
1979); Tekken's flexor reflex (Kimura et al. 2007) and flygym's stumble
correction do the same on robots.

Rule, per leg: when its foot touches the ground while the leg's phase is in
swing, more than ``liftoff_window`` after the stance's end (a foot still
leaving the ground is not blocked) and more than ``touchdown_window`` before
the next stance (a touchdown that early is the ground, not an obstacle), the
reflex fires for ``duration_s``::

    length += lift x (1 - t / duration_s)       (+ shortens: the foot rises)
    delta_phase = -slow x dt                      (rad; the swing lasts longer)

``t`` the time since it fired. It can fire again once it has run out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spinalcpg.params import check_fields, param
from spinalcpg.reflexes.base import Reflex, Walker


@dataclass(frozen=True)
class StumbleGains:
    """Gains of the stumble reflex.

    Attributes:
        lift: extra leg shortening when it fires [-, [0, 1]]; default 0.4.
        duration_s: how long one response lasts [s, (0, 1]]; default 0.15.
        slow: phase slowing while it lasts [rad/s, [0, 30]]; default 6.
        touchdown_window: phase before the stance start in which a contact is a
            touchdown, not a stumble [rad, [0, 3]]; default 0.6.
        liftoff_window: phase after the stance end in which a contact is the foot
            still leaving the ground [rad, [0, 3]]; default 0.8.
    """

    lift: float = param(0.4, "-", 0.0, 1.0, "extra leg shortening")
    duration_s: float = param(0.15, "s", 0.0, 1.0, "response duration", open_low=True)
    slow: float = param(6.0, "rad/s", 0.0, 30.0, "phase slowing")
    touchdown_window: float = param(0.6, "rad", 0.0, 3.0, "touchdown window")
    liftoff_window: float = param(0.8, "rad", 0.0, 3.0, "liftoff window")

    def __post_init__(self) -> None:
        check_fields(self)


class Stumble(Reflex):
    """Flexor reflex on swing-phase contact (see the module doc)."""

    name = "stumble"

    def __init__(self, walker: Walker, gains: StumbleGains = StumbleGains()) -> None:  # noqa: B008 -- frozen
        self.walker, self.gains = walker, gains
        self._length = walker.slot(walker.length_slot)
        self.reset()

    def reset(self) -> None:
        #: time left of each leg's response (s); 0 when idle
        self.left_s = np.zeros(4)
        self.fired = 0

    def phase_shift(self, signals) -> np.ndarray | None:
        w, g = self.walker, self.gains
        contact = signals.state.foot_contacts
        if contact.any():
            theta = w.stance_phase(w.cpg.phases)
            # mid-swing: past the liftoff window after the stance's end, before the touchdown window
            swinging = (theta > w.stance_half_width + g.liftoff_window) | (
                theta < -w.stance_half_width - g.touchdown_window)
            new = contact & swinging & (self.left_s <= 0.0)
            if new.any():
                self.left_s[new] = g.duration_s
                self.fired += int(new.sum())
        if not (self.left_s > 0.0).any():
            return None
        return np.where(self.left_s > 0.0, -g.slow * w.dt, 0.0)

    def __call__(self, signals) -> None:
        active = self.left_s > 0.0
        if not active.any():
            return
        g = self.gains
        command = signals.command.copy()
        command[self._length] += np.where(active, g.lift * self.left_s / g.duration_s, 0.0)
        signals.command = command
        self.left_s = np.maximum(self.left_s - self.walker.dt, 0.0)
