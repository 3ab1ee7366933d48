"""The sway reflex: a sideways push, sensed as a fast roll, answered through the hips and the leg lengths.

Biology: the semicircular canals sense the head's angular velocity and drive
fast vestibulospinal reflexes in the limbs, beside the otoliths' responses to a
held tilt (Wilson & Peterson, "Peripheral and central substrates of
vestibulospinal reflexes", Physiol Rev 1978); cats whose support is shifted
sideways answer with directionally tuned activity of the limbs' abductors,
adductors and extensors (Macpherson, "Strategies that simplify the control of
quadrupedal stance", J Neurophysiol 1988). The :mod:`~spinalcpg.reflexes.posture`
reflex answers the tilt; this one answers a push, at once and strongly.

Senses: the IMU's roll rate ``w`` (rad/s, + while the right side goes down), the
foot contacts, the abduction joints' velocities ``qd_i`` (rad/s) and the CPG's
phases. Leg odometry estimates the trunk's lateral velocity (m/s, + left): a
stance foot stands still, so the trunk moves sideways at minus its foot's
velocity relative to it, which for a leg of height ``h`` (the standing height, m)
hanging from an abduction hinge along the trunk's roll axis is ``h x (qd_i + w)``::

    v = -h x (mean over the legs in contact of axis_i x qd_i  +  w)

(``axis_i``: the hinge's component along the roll axis, :attr:`Walker.abd_roll_axis`;
with no foot down ``v`` keeps its last value).

It switches on when ``|w|`` reaches ``trigger`` (a push: the gait's own roll
stays below it) and stays on for ``hold_s`` after the last such step. While on,
each step, on every leg ``i`` (``side_i`` +1 left, -1 right; ``clip`` to
``+-limit``)::

    abd_i    += side_i x clip(abd_gain x w)                            (+ away from the midline)
    length_i += side_i x clip(stance_gain x w)                         in stance (+ shortens)
    length_i += side_i x clip(swing_gain x w + lift_gain x v)          in swing

While the trunk rolls to the left (``w`` < 0, after a push to the left) every
foot is moved to the right of the trunk: a stance foot cannot move, so its hip
rolls the trunk back (ab/adduction against the roll); the stance legs of the
sinking side extend and those of the rising side shorten; and the swing feet
of the side the trunk moves toward are lifted (``v`` > 0 shortens the left swing
legs), so they do not catch the ground early. Descending modulation, as in the
posture reflex: every correction is scaled by ``1 - steering_relief x |steering|``
(none from ``|steering|`` 0.25 at the default), as a turn rolls the trunk too; by the drive's amplitude
scale below 1 (``min(amp_scale, 1)``: a brake toward a halt turns it down with the stepping, off at a
stand; the reflex acts through the stance and swing of the gait, and at full strength its rocking walked
the Go2, braked to 0.1 by a ball, onto the ball at 1.8 m/s: 2 falls in the 20-placement ball table, 0
with the relief); and by a climb, sensed
as a sustained nose-up pitch (:class:`~spinalcpg.reflexes.base.HillRelief`: on a climb the trot rocks past
the trigger, and the reflex, once on, keeps the Go2 from climbing). Measured on the Go2 (README,
"Reflexes"): without it a 1.5 m/s kick lands the diagonal pair sideways, sets the
trunk rolling at 3 rad/s toward the kick, and the swing foot of that side hits
the ground: the robot vaults over it, side and nose down, within 0.4 s.

Gains were tuned (CMA-ES, seeds 0-4 and 9 of the default Go2 trot and 0-1 of the
robust one under 1.5 m/s kicks, then checked on seeds 10-19). Once on, the Go2's
trot changes into a slower one that shakes the trunk in roll (about 4 rad/s) and so keeps
the reflex on: a push leaves the robot walking guarded (1.67 m/s, cost of transport 4.4,
instead of 2.56 and 0.88 on the default trot). The shaking is the reflex's own loop
chattering at the control rate (``python benchmarks/bench_sway_chatter.py``, 2026-12-24, the Go2's
default walk, seeds 0-9 x 20 s): under kicks the roll rate changes sign at 0.87 of the control
steps (100 Hz; 0.09 on flat ground, where the reflex never acts) and on 0.85 of them the abduction
correction lies beyond anything posture commands (on seed 0 at the reflex's limit, +-1, with
alternating sign); among 6 cm boxes 0.95 and 0.93. Its roll-rate loop runs above its stability
limit, as a sliding-mode controller does, and the chatter is what holds the trunk: all four gains
at 0.25 of these chatter as much and keep every kick (10/10); at 0.15 or 0.1 the loop is quiet
under kicks (0.09 sign changes) and the robot falls to each (0/10). The hip motors of a real
robot may not follow it; a quiet push reflex that still catches the kicks is not found yet.

A roll-over is no push: once the robot is down (up-axis z below ``fallen_up_z``) the reflex is off
until it has stood upright (above ``upright_up_z``) for ``upright_settle_s``; a tilt short of a fall
is answered as before. Measured on the Go2's random starts (sixth
2026-12-18 session): the last roll of the righting program, at 4-5 rad/s, switched it on, and its own
rocking (about 4.4 rad/s, every foot down) then kept it on and the trunk shaking for the rest of the
run, so terrain caution never found the ground calm (20 s from seeds 0-2: the careful trot throughout,
0.9-1.1 m/s); with the settle time the fast trot takes over at 5.4-5.6 s (dm_control's ``run`` reward of
the Go2's random-start episodes 591 -> 661 of 1000, seeds 0-9, ``benchmarks/bench_judges.py``). The random
starts righted: 49 -> 48, 49 -> 49, 48 -> 48 of 50 (seeds 0-49, 2000-2049, 3000-3049; seed 18 upright at
1.25 s fell again at 2 s); 0.5 s of settling left the rocking latched. Turned off below 0.8 instead
of only after a fall, it cost two runs of the fast trot on friction 1.5 (a deep stumble is a push).

It needs hips that ab/adduct about the roll axis (the Go2's): on a robot without
them (Gymnasium's Ant: no abduction; dm_control's quadruped: a yaw hinge) it does
nothing. (Measured: there the lengths alone, triggered by those gaits' own roll
rates above 1.4 rad/s, slowed the dm quadruped's flat trot from 2.74 to 1.25 m/s.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spinalcpg.bodies.falls import FALL_UP_Z, UPRIGHT_UP_Z
from spinalcpg.conventions import LEG_SIDE
from spinalcpg.params import check_fields, param
from spinalcpg.reflexes.base import HillRelief, Reflex, Walker


@dataclass(frozen=True)
class SwayGains:
    """Trigger, hold and gains of the sway reflex (command units per rad/s of roll rate, or per m/s).

    Attributes:
        trigger: the roll rate that switches it on [rad/s, (0, 10]]; default 1.4 (the evolved
            Go2 trot's own roll rate stays below 1.3 rad/s on flat ground: there it never switches on).
        hold_s: how long it stays on after the last step at or above the trigger [s, [0, 10]]; default 1.
        abd_gain: abduction per rad/s of roll rate, every leg [s/rad, [0, 3]]; default 1.2.
        stance_gain: leg-length change per rad/s of roll rate, stance legs [s/rad, [0, 3]]; default 1.9.
        swing_gain: the same, swing legs [s/rad, [0, 3]]; default 0.35.
        lift_gain: swing leg-length change per m/s of lateral velocity [s/m, [0, 5]]; default 1.5.
        limit: largest correction of any one command [-, [0, 1]]; default 1.
        steering_relief: how much the drive's steering turns the reflex down [-, [0, 10]]; default 4
            (off from ``|steering|`` 0.25: a turn's roll is wanted, and the reflex would straighten it).
        hill_off_rad: sustained nose-up pitch (a climb) at which the reflex is off [rad, [0, 1.5]];
            default 0.15 (8.6 deg; whole below half of it; 0: never turned down by a climb).
        fallen_up_z: below this up-axis z the robot is down (on its side or back) and the reflex off until
            it has stood upright again for ``upright_settle_s`` [-, [-1, 1]]; default 0.3 (the fall threshold,
            :data:`~spinalcpg.bodies.falls.FALL_UP_Z`).
        upright_up_z: the up-axis z above which it stands upright again [-, [-1, 1]], > ``fallen_up_z``;
            default 0.8 (:data:`~spinalcpg.bodies.falls.UPRIGHT_UP_Z`).
        upright_settle_s: how long upright after being down before it answers a roll [s, [0, 10]]; default 1
            (0.5 was too short: see the module doc).
    """

    trigger: float = param(1.4, "rad/s", 0.0, 10.0, "roll rate that switches it on", open_low=True)
    hold_s: float = param(1.0, "s", 0.0, 10.0, "time on after the last trigger")
    abd_gain: float = param(1.2, "s/rad", 0.0, 3.0, "abduction per rad/s of roll rate")
    stance_gain: float = param(1.9, "s/rad", 0.0, 3.0, "stance leg length per rad/s of roll rate")
    swing_gain: float = param(0.35, "s/rad", 0.0, 3.0, "swing leg length per rad/s of roll rate")
    lift_gain: float = param(1.5, "s/m", 0.0, 5.0, "swing leg length per m/s of lateral velocity")
    limit: float = param(1.0, "-", 0.0, 1.0, "largest correction")
    steering_relief: float = param(4.0, "-", 0.0, 10.0, "reflex turned down per unit |steering|")
    hill_off_rad: float = param(0.15, "rad", 0.0, 1.5, "sustained nose-up pitch that turns it off (0: never)")
    fallen_up_z: float = param(FALL_UP_Z, "-", -1.0, 1.0, "up-axis z below which the robot is down")
    upright_up_z: float = param(UPRIGHT_UP_Z, "-", -1.0, 1.0, "up-axis z above which it stands upright again")
    upright_settle_s: float = param(1.0, "s", 0.0, 10.0, "time upright after being down before it answers")

    def __post_init__(self) -> None:
        check_fields(self)
        if self.upright_up_z <= self.fallen_up_z:
            raise ValueError(f"upright_up_z must be > fallen_up_z ({self.fallen_up_z}), got {self.upright_up_z!r}")


class Sway(Reflex):
    """Push recovery from the roll rate and leg odometry (see the module doc)."""

    name = "sway"

    def __init__(self, walker: Walker, gains: SwayGains = SwayGains()) -> None:  # noqa: B008 -- frozen
        self.walker, self.gains = walker, gains
        axis = walker.abd_roll_axis
        self._active = axis is not None and walker.abd_slot is not None
        self._abd = walker.slot(walker.abd_slot).tolist() if self._active else []
        self._axis = [float(a) for a in axis] if self._active else []
        self._length = walker.slot(walker.length_slot).tolist()
        self._side = LEG_SIDE.tolist()
        self._zeros = [0.0] * walker.n_commands
        self._hill = HillRelief(walker.dt, gains.hill_off_rad)
        self.reset()

    def reset(self) -> None:
        self._hill.reset()
        self.on_s = 0.0  # time left on (s)
        self.down = False  # whether it was down and has not yet stood upright for the settle time
        self.upright_s = 0.0  # while down: how long it has stood upright again (s)
        self.lateral_velocity = 0.0  # the odometry's last estimate (m/s, + left)

    def _odometry(self, state, w: float) -> float:
        """The trunk's lateral velocity (m/s, + left) from the legs in contact (see the module doc)."""
        contacts = state.foot_contacts.tolist()
        n = sum(contacts)
        if not n:
            return self.lateral_velocity
        qd = state.joint_velocities.tolist()
        rate = sum(a * qd[i] for a, i, c in zip(self._axis, self._abd, contacts, strict=True) if c) / n
        return -self.walker.height_m * (rate + w)

    def __call__(self, signals) -> None:
        if not self._active:
            return
        g, s = self.gains, signals.state
        hill = self._hill(s.pitch)  # its filter follows the pitch every step
        if s.up_z < g.fallen_up_z:
            self.down = True
        if self.down:  # down, or righted only just: a roll-over is no push
            self.upright_s = self.upright_s + self.walker.dt if s.up_z >= g.upright_up_z else 0.0
            self.down = self.upright_s < g.upright_settle_s
            self.on_s = 0.0
            return
        w = float(s.angular_velocity[0])
        triggered = abs(w) >= g.trigger
        if not triggered and self.on_s <= 0.0:  # off (every step on flat ground): nothing more to do
            return
        drive = signals.drive
        scale = (1.0 - g.steering_relief * min(abs(drive.steering), 1.0)) * hill * min(drive.amp_scale, 1.0)
        if scale <= 0.0:
            self.on_s = 0.0
            return
        if triggered:
            self.on_s = g.hold_s
        self.on_s -= self.walker.dt
        v = self.lateral_velocity = self._odometry(s, w)
        lim = g.limit
        abd = scale * min(max(g.abd_gain * w, -lim), lim)
        stance = scale * min(max(g.stance_gain * w, -lim), lim)
        swing = scale * min(max(g.swing_gain * w + g.lift_gain * v, -lim), lim)
        delta = self._zeros.copy()  # in Python floats: a dozen numpy calls on 4 legs cost 4x more
        for side, i_abd, i_length, in_stance in zip(self._side, self._abd, self._length,
                                                    self.walker.in_stance(self.walker.cpg.phases), strict=True):
            delta[i_abd] = side * abd
            delta[i_length] = side * (stance if in_stance else swing)
        signals.command = signals.command + np.array(delta)
