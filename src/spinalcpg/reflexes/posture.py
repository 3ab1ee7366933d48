"""The vestibulospinal posture reflex: trunk roll and pitch (and their rates) corrected through leg length, abduction.

Biology: the vestibular organs and neck receptors drive the limb extensors of
the side and end that sink (vestibulospinal reflexes; Tekken's "vestibulospinal
reflex", Kimura, Fukuoka & Cohen 2007, lengthens the legs on the lower side).

Formula, from the IMU's roll and pitch (rad) and their rates (rad/s), each step::

    r = roll_gain x dead(roll - roll_ref) + rate_gain x roll_rate    (roll +: right side down)
    p = pitch_gain x dead(pitch - pitch_ref) + rate_gain x pitch_rate (pitch +: nose down)
    dead(a) = a - clip(a, -deadband, +deadband)          (the gait's own sway is left alone)
    length_i += side_i x r - fore_aft_i x p               (command units; + shortens)
    abd_i    += -side_i x abd_gain x r                    (+ away from the midline)

with ``side`` +1 on the left legs, -1 on the right, ``fore_aft`` +1 front, -1
rear: the legs of the sinking side and end lengthen, the others shorten, and
the feet step toward the side the trunk falls to. The references are 0 (level
against gravity) unless ``adapt_s`` > 0: then they follow the attitude through a
first-order low-pass of time constant ``adapt_s`` (``ref += (attitude - ref) dt /
adapt_s``), so the reflex answers a tilt but not a lasting one (the vestibular
system adapts to a held tilt; on a hill the trunk's pitch is the ground's).
Without it the law levels the trunk on a slope (front legs shorter uphill,
longer downhill).

Descending modulation: a turn's lean is wanted, not a disturbance, so the
corrections are scaled by ``1 - steering_relief x |steering|`` (the drive's
steering; reflex gains are set by descending commands in animals too, e.g.
Prochazka 1989). Measured on the evolved Go2 trot: without the relief the reflex
tips the robot over in hard turns (steering +-1); with its turning gains of 2026-12-24 (a sweep
that turns +-120 deg/s) even at 0.75 of its strength it tipped 6 of 20 held turns at steering +-0.25
(seeds 0-9 x 20 s), so the default relief, 4, turns it off from ``|steering|`` 0.25, as the sway
reflex: 0 falls and no non-foot contact at every held steering. A climb, sensed as a sustained nose-up pitch, turns
it down too (:class:`~spinalcpg.reflexes.base.HillRelief`, off at ``hill_off_rad``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spinalcpg.conventions import LEG_FORE_AFT, LEG_SIDE
from spinalcpg.params import check_fields, param
from spinalcpg.reflexes.base import HillRelief, Reflex, Walker


@dataclass(frozen=True)
class PostureGains:
    """Gains of the posture reflex (command units per radian, or per rad/s).

    Attributes:
        roll_gain: leg-length change per rad of roll [1/rad, [0, 5]]; default 1.0.
        pitch_gain: leg-length change per rad of pitch [1/rad, [0, 5]]; default 1.0.
        rate_gain: the same per rad/s of roll or pitch rate [s/rad, [0, 0.5]]; default 0.02.
        deadband: roll and pitch below this are the gait's own sway, not corrected
            [rad, [0, 0.5]]; default 0.05.
        abd_gain: abduction per unit of the roll correction [-, [0, 3]]; default 0.5.
        limit: largest correction of any one command [-, [0, 1]]; default 0.4.
        steering_relief: how much the drive's steering turns the reflex down [-, [0, 10]]; default 4
            (off from ``|steering|`` 0.25; see the module doc).
        adapt_s: time constant of the attitude reference [s, [0, 30]]; default 0 (level against
            gravity, no adaptation).
        hill_off_rad: sustained nose-up pitch (a climb) at which the reflex is off [rad, [0, 1.5]];
            default 0.15 (8.6 deg; whole below half of it; 0: never turned down by a climb).
    """

    roll_gain: float = param(1.0, "1/rad", 0.0, 5.0, "leg length per rad of roll")
    pitch_gain: float = param(1.0, "1/rad", 0.0, 5.0, "leg length per rad of pitch")
    rate_gain: float = param(0.02, "s/rad", 0.0, 0.5, "leg length per rad/s")
    deadband: float = param(0.05, "rad", 0.0, 0.5, "sway left alone")
    abd_gain: float = param(0.5, "-", 0.0, 3.0, "abduction per unit roll correction")
    limit: float = param(0.4, "-", 0.0, 1.0, "largest correction")
    steering_relief: float = param(4.0, "-", 0.0, 10.0, "reflex turned down per unit |steering|")
    adapt_s: float = param(0.0, "s", 0.0, 30.0, "time constant of the attitude reference (0: none)")
    hill_off_rad: float = param(0.15, "rad", 0.0, 1.5, "sustained nose-up pitch that turns it off (0: never)")

    def __post_init__(self) -> None:
        check_fields(self)


class Posture(Reflex):
    """Vestibulospinal posture reflex (see the module doc)."""

    name = "posture"

    def __init__(self, walker: Walker, gains: PostureGains = PostureGains()) -> None:  # noqa: B008 -- frozen
        self.gains = gains
        n = walker.n_commands
        # delta = roll_term x roll_map + pitch_term x pitch_map
        self._roll_map = np.zeros(n)
        self._pitch_map = np.zeros(n)
        self._roll_map[walker.slot(walker.length_slot)] = LEG_SIDE
        self._pitch_map[walker.slot(walker.length_slot)] = -LEG_FORE_AFT
        if walker.abd_slot is not None:
            self._roll_map[walker.slot(walker.abd_slot)] = -LEG_SIDE * gains.abd_gain
        self._maps = np.stack((self._roll_map, self._pitch_map))
        self._terms, self._delta = np.zeros(2), np.zeros(n)  # (r, p) and the correction, written each step
        # the largest |delta| per unit |r| and |p|: below the limit no clip is needed (the common case)
        self._roll_peak, self._pitch_peak = float(np.abs(self._roll_map).max()), float(np.abs(self._pitch_map).max())
        self._follow = min(walker.dt / gains.adapt_s, 1.0) if gains.adapt_s > 0.0 else 0.0
        self._roll_ref = self._pitch_ref = 0.0
        self._hill = HillRelief(walker.dt, gains.hill_off_rad)

    def reset(self) -> None:
        self._roll_ref = self._pitch_ref = 0.0
        self._hill.reset()

    def __call__(self, signals) -> None:
        g, s = self.gains, signals.state
        if self._follow:
            self._roll_ref += (s.roll - self._roll_ref) * self._follow
            self._pitch_ref += (s.pitch - self._pitch_ref) * self._follow
        # comparisons rather than abs, min and max calls (the same numbers, every step: 2 us less)
        steering = signals.drive.steering
        steering = steering if steering >= 0.0 else -steering
        scale = (1.0 - g.steering_relief * (steering if steering < 1.0 else 1.0)) * self._hill(s.pitch)
        if scale <= 0.0:
            return
        roll_rate, pitch_rate, _ = s.angular_velocity.tolist()
        db = g.deadband
        roll, pitch = s.roll - self._roll_ref, s.pitch - self._pitch_ref
        roll = roll - db if roll > db else (roll + db if roll < -db else 0.0)  # dead(roll)
        pitch = pitch - db if pitch > db else (pitch + db if pitch < -db else 0.0)
        r = scale * (g.roll_gain * roll + g.rate_gain * roll_rate)
        p = scale * (g.pitch_gain * pitch + g.rate_gain * pitch_rate)
        terms = self._terms
        terms[0], terms[1] = r, p
        delta = np.dot(terms, self._maps, out=self._delta)
        if (r if r >= 0.0 else -r) * self._roll_peak + (p if p >= 0.0 else -p) * self._pitch_peak > g.limit:
            np.maximum(np.minimum(delta, g.limit, out=delta), -g.limit, out=delta)
        signals.command = signals.command + delta
