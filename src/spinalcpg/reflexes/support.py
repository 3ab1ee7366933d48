"""Load and slope adaptation: stance push and posture when the trunk is loaded or the ground tilts.

Biology: load receptors (Golgi tendon organs) reinforce the extensors of a
loaded stance leg (positive force feedback, Prochazka et al. 1997); on a slope
animals lean into it and push harder in stance (Carlson-Kuhta et al. 1998).

Sensed, low-passed with time constant ``tau_s``: the load ratio ``rho`` (the
sum of the foot forces over the robot's own weight: 1 standing, 2 with a
payload as heavy as the robot) and the pitch ``p`` (rad, + nose down: a
sustained negative pitch is an uphill). Each step::

    length_i += -load_gain x clip(rho - 1, 0, 1)          (every leg longer under load)
    swing_i  += -lean_gain x p                            (uphill: feet rearward, the trunk leans in)
    swing_i  += climb_lean_gain x max(-p - climb_pitch_rad, 0)   (a steep climb: leaning in further)
    swing command of a leg in stance x (1 + push_gain x max(-p, 0))   (uphill: a longer stance push)

The climb lean (``climb_lean_gain`` beyond ``climb_pitch_rad``) acts only on a steep climb, with the
climb cadence of :mod:`~spinalcpg.brainstem.caution`: on the Go2's 15 deg climb (seeds 0-9, 20 s, the
careful trot with the cadence) ``lean_gain`` 0.5 / 1.0 / 1.5 / 2.0 everywhere climbed at 1.20 / 1.36 /
1.39 / 1.34 m/s, but 1.0 and 1.5 everywhere cost the boxes with a 40 ms delay (6 and 9 of 10, against
10) and speed on the boxes (0.18 and 0.31 m/s against 0.48), whose low-passed pitch stays within
-0.11 .. +0.07 rad; beyond 0.12 rad, 1.7 (as much lean as 1.5 at the climb's -0.30 rad) climbs at 1.39
and leaves every other row of the table as it was. (A harder push, ``push_gain`` 3, climbed slower: 1.08.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from spinalcpg.params import check_fields, param
from spinalcpg.reflexes.base import Reflex, Walker


@dataclass(frozen=True)
class SupportGains:
    """Gains of the load and slope adaptation.

    Attributes:
        tau_s: low-pass time constant of load and pitch [s, (0, 10]]; default 0.5.
        load_gain: leg lengthening per unit of excess load [-, [0, 1]]; default 0.2.
        lean_gain: swing offset per rad of sustained pitch [1/rad, [0, 3]]; default 0.5.
        push_gain: stance-push increase per rad of uphill pitch [1/rad, [0, 5]]; default 1.5.
        climb_pitch_rad: uphill pitch beyond which the climb lean acts [rad, [0, 1.5]]; default 0.12.
        climb_lean_gain: further swing offset per rad of uphill pitch beyond ``climb_pitch_rad``
            [1/rad, [0, 5]]; default 1.7.
    """

    tau_s: float = param(0.5, "s", 0.0, 10.0, "low-pass time constant", open_low=True)
    load_gain: float = param(0.2, "-", 0.0, 1.0, "leg lengthening per unit excess load")
    lean_gain: float = param(0.5, "1/rad", 0.0, 3.0, "swing offset per rad of pitch")
    push_gain: float = param(1.5, "1/rad", 0.0, 5.0, "stance push per rad of uphill pitch")
    climb_pitch_rad: float = param(0.12, "rad", 0.0, 1.5, "uphill pitch beyond which the climb lean acts")
    climb_lean_gain: float = param(1.7, "1/rad", 0.0, 5.0, "further lean per rad of uphill pitch beyond it")

    def __post_init__(self) -> None:
        check_fields(self)


class Support(Reflex):
    """Load and slope adaptation (see the module doc)."""

    name = "support"

    def __init__(self, walker: Walker, gains: SupportGains = SupportGains()) -> None:  # noqa: B008 -- frozen
        self.walker, self.gains = walker, gains
        self._alpha = 1.0 - math.exp(-walker.dt / gains.tau_s)
        self._length = walker.slot_slice(walker.length_slot)  # views, not gathers: a third of the call's time
        self._swing = walker.slot_slice(walker.swing_slot)
        self.reset()

    def reset(self) -> None:
        self.load_ratio = 1.0
        self.pitch = 0.0

    def __call__(self, signals) -> None:
        w, g, s = self.walker, self.gains, signals.state
        a = self._alpha
        self.load_ratio += a * (float(s.foot_forces.sum()) / w.weight_n - self.load_ratio)
        self.pitch += a * (s.pitch - self.pitch)
        command = signals.command.copy()
        command[self._length] -= g.load_gain * min(max(self.load_ratio - 1.0, 0.0), 1.0)
        swing = command[self._swing]  # a view into command
        uphill = max(-self.pitch, 0.0)
        if uphill > 0.0:
            push = 1.0 + g.push_gain * uphill
            for leg, in_stance in enumerate(w.in_stance(w.cpg.phases)):
                if in_stance:
                    swing[leg] *= push
        swing -= g.lean_gain * self.pitch - g.climb_lean_gain * max(uphill - g.climb_pitch_rad, 0.0)
        signals.command = command
