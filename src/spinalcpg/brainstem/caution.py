"""Terrain caution: on ground that shakes or tilts the trunk, walk in a careful gait until it is calm again.

Biology: animals change gait with the ground, not with speed alone: on rough,
slippery or steep ground they shorten and slow their stride and keep more feet
down (cats on a slope, Carlson-Kuhta et al. 1998; horses choose gaits by terrain as
well as speed). The cue is the vestibular system's: how hard the trunk is shaken
(the semicircular canals) and how far it tilts (the otoliths), both read here from
the IMU, and how many feet bear the body (the support cue below, from the foot contacts);
never from a map of the terrain.

Sensed each control step, low-passed with time constant ``tau_s``::

    shake = sqrt(lowpass(roll_rate^2 + pitch_rate^2))    (rad/s, the trunk's RMS rocking)
    tilt  = lowpass(sqrt(roll^2 + pitch^2))             (rad, away from level)

A walk starts in the careful gait: the fast one falls within a second or two on the
ground that it cannot walk (it cannot be caught by the time the trunk shakes). The
drive goes over to the fast gait (the one the wrapped drive names, or the walker's
own) once the ground has been calm for ``calm_s`` seconds: ``shake < release x
shake_rps`` and ``tilt < release x tilt_rad``. From ``settle_s`` after the reset on (a
start's own wobble is no terrain), the careful gait returns as soon as ``shake >
shake_rps`` or ``tilt > tilt_rad``, and each return multiplies the calm needed before
the next try by ``backoff`` (ground that threw the fast gait once, slippery or sticky
ground that is as calm as flat ground under the careful gait, is not tried again soon).
A turn rocks and leans the trunk by itself (the Go2's trot at steering 0.5 shakes at
1.6-2.0 rad/s, the careful one at 1.2), so both thresholds are raised by the drive's
steering, ``x (1 + steering_relief x |steering|)``, as the posture reflex is turned down.
The CPG morphs between the two as between any gaits
(:meth:`~spinalcpg.cpg.network.BatchedSpinalCPG.set_config`), into the careful one in
:data:`CAREFUL_ENTRY_S`; while the careful gait is named, the :data:`CARE_REFLEXES` act too
(:func:`spinalcpg.sim.conditions.run_walk` adds them, gated by the gait:
:class:`~spinalcpg.reflexes.base.GaitGated`).

**Support cue.** Load receptors in the legs tell the spinal and brainstem circuits how much each limb
bears (Duysens, Clarac & Cruse, "Load-regulating mechanisms in gait and posture", Physiol Rev 2000).
Each step the count of feet in contact (the foot contact sensors) is low-passed with ``support_tau_s``;
while the fast gait is walked (after ``settle_s``), a count below ``support_feet`` brings the careful gait
back as the IMU's cues do (with the same ``backoff``). On ice the IMU is calm under the careful gait, the fast
trot is tried and slips: measured on the Go2 (seeds 0-9, 20 s, the fast trot's lowest 0.5 s count after its
first 0.5 s): 0.98-1.29 feet on friction 0.3 (its feet skate: none loaded 37 % of the time, against 19 % on
flat ground), 1.63 on flat ground, 1.65-1.78 in turns at steering +-0.5; the default 1.45 lies between.

**Descent brake.** On a descent the stride is slowed: while the low-passed pitch (same
``tau_s``) is nose down by more than ``descent_pitch_rad`` (0.12 rad, 6.9 deg) the drive's
frequency is multiplied by ``descent_cadence`` (0.85), in either gait. Measured on the Go2's 15 deg
descent (seeds 0-39, 20 s): 38 of 40 runs without a fall before, 40 with it (the careful trot went down
at 1.8 m/s and tumbled), at 1.11 and 1.28 m/s on seeds 0-19 and 20-39 (1.26 and 1.40 before); a stride
longer by 10 % instead did as well (40 of 40, 1.39 and 1.56 m/s). No other condition of the robustness
table moves the trigger (seeds 0-9: the same survivals and speeds on flat ground, boxes, rough ground,
kicks, friction, the climb and the payload).

**Climb cadence.** On a climb the stride is quickened: while the low-passed pitch is nose up by more
than ``climb_pitch_rad`` (0.12 rad) the drive's frequency is multiplied by ``climb_cadence`` (1.4), in
either gait (the :mod:`~spinalcpg.reflexes.support` reflex of the careful gait leans the trunk further
into the hill at the same pitch). Measured on the Go2's 15 deg climb (default reflexes, seeds 0-9, 20 s;
the careful trot walks it, and the robot's low-passed pitch there is about -0.30 rad): 0.72 m/s without;
cadence 1.2 / 1.35 / 1.4 / 1.5 / 1.65 alone 0.90 / 1.19 / 1.20 / 1.14 / 1.09 m/s (a larger amplitude
instead, x 1.15 or 1.3, fell in 5 and 7 of 10); with the climb lean 1.39 m/s (seeds 10-19, after the
choice: 1.38 against 0.73), 55 % of the flat speed.

Measured on the Go2 (seeds 0-7, 20 s): on flat ground the default trot (2.56 m/s) and the
careful one both rock the trunk at 0.67 rad/s RMS, tilt under 1.5 deg; on boxes,
rough ground, slopes of 15 deg and friction 0.3 or 1.5 the fast trot passes 3.5 rad/s
and 5 deg and falls within 1 to 2 s of the start, while the careful trot shakes at 4.6
rad/s on rough ground and 0.84 on friction 1.5 (and, the one cue the IMU misses, 0.67 on
friction 0.3).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

from spinalcpg.bodies.base import BodyState
from spinalcpg.conventions import N_LEGS
from spinalcpg.cpg.drive import Drive, descending_drive, reset_descending
from spinalcpg.params import check_fields, check_number, param

#: The repertoire key of the careful gait (:class:`~spinalcpg.sim.loop.CPGStage`).
CAREFUL_GAIT = "careful"
#: Duration of the morph into the careful gait (s), quicker than a gait change's 0.8 s: the fast
#: gait slipping on friction 0.3 fell in the morph (Go2, seeds 0-19 x 20 s: 0.8 s 3/20 survived,
#: 0.3 s 0/10, 0.15 s 16/20, 0.1 s 4/10); the morph back to the fast gait takes the usual time.
CAREFUL_ENTRY_S: float = 0.15
#: Reflexes (:mod:`spinalcpg.reflexes` names) on while the careful gait is walked, besides the walk's own,
#: as reflex gains are raised in cautious walking: load and slope adaptation (``support``). Measured on the
#: Go2, seeds 0-19 x 20 s, caution on, friction 0.3 / a 15 deg descent: none 16 / 19 of 20, ``support`` 19 / 19,
#: ``stumble`` 20 / 13, ``stumble`` and ``support`` 20 / 19 (seeds 0-9 table: also random starts 50/50, but the
#: 15 deg climb 10 -> 9 of 10 at 0.72 -> 0.01 m/s and friction 1.5 at 1.58 -> 0.36 m/s: survival bought by
#: stalling), all three with ``load`` 20 / 18, ``load`` alone 11 of 20 on the ice (README, *Terrain caution*).
CARE_REFLEXES: tuple[str, ...] = ("support",)


@dataclass(frozen=True)
class CautionGains:
    """When terrain caution changes gait.

    Attributes:
        shake_rps: RMS roll and pitch rate that calls for care [rad/s, (0, 20]]; default 1.5.
        tilt_rad: trunk tilt that calls for care [rad, (0, 1.5]]; default 0.1 (5.7 deg).
        tau_s: low-pass time constant of both [s, (0, 5]]; default 0.25.
        calm_s: how long both must stay low before the first try of the fast gait [s, [0, 60]]; default 2
            (the fast trot then walks from about 3.5 s on flat ground).
        release: fraction of the thresholds below which the ground counts as calm [-, (0, 1]]; default 0.52
            (0.78 rad/s, 3 deg: the careful trot on flat ground, not on friction 1.5).
        backoff: factor on the calm needed after each return to care [-, [1, 100]]; default 4.
        settle_s: time after a reset before the cue calls for care [s, [0, 10]]; default 0.3.
        steering_relief: thresholds x (1 + steering_relief |steering|) while the drive turns [-, [0, 10]];
            default 1.5.
        descent_pitch_rad: low-passed nose-down pitch above which the descent brake acts [rad, (0, 1.5]];
            default 0.12.
        descent_cadence: the drive's frequency factor on a descent [-, (0, 1]]; default 0.85 (1: no brake).
        climb_pitch_rad: low-passed nose-up pitch above which the climb cadence acts [rad, (0, 1.5]];
            default 0.12.
        climb_cadence: the drive's frequency factor on a climb [-, [1, 3]]; default 1.4 (1: none).
        support_feet: low-passed count of feet in contact below which the fast gait is given up [feet, [0, 4]];
            default 1.45 (0: no support cue).
        support_tau_s: the count's low-pass time constant [s, (0, 5]]; default 0.5.
    """

    shake_rps: float = param(1.5, "rad/s", 0.0, 20.0, "RMS trunk rate that calls for care", open_low=True)
    tilt_rad: float = param(0.1, "rad", 0.0, 1.5, "trunk tilt that calls for care", open_low=True)
    tau_s: float = param(0.25, "s", 0.0, 5.0, "low-pass time constant", open_low=True)
    calm_s: float = param(2.0, "s", 0.0, 60.0, "calm time before the first try of the fast gait")
    release: float = param(0.52, "-", 0.0, 1.0, "fraction of the thresholds that counts as calm", open_low=True)
    backoff: float = param(4.0, "-", 1.0, 100.0, "factor on the calm time after each return to care")
    settle_s: float = param(0.3, "s", 0.0, 10.0, "time after a reset before the cue calls for care")
    steering_relief: float = param(1.5, "-", 0.0, 10.0, "thresholds raised per unit |steering|")
    descent_pitch_rad: float = param(0.12, "rad", 0.0, 1.5, "nose-down pitch of a descent", open_low=True)
    descent_cadence: float = param(0.85, "-", 0.0, 1.0, "frequency factor on a descent", open_low=True)
    climb_pitch_rad: float = param(0.12, "rad", 0.0, 1.5, "nose-up pitch of a climb", open_low=True)
    climb_cadence: float = param(1.4, "-", 1.0, 3.0, "frequency factor on a climb")
    support_feet: float = param(1.45, "feet", 0.0, 4.0, "loaded feet below which the fast gait is given up")
    support_tau_s: float = param(0.5, "s", 0.0, 5.0, "low-pass time constant of the loaded feet", open_low=True)

    def __post_init__(self) -> None:
        check_fields(self)


class TerrainCaution:
    """A descending drive that names :data:`CAREFUL_GAIT` while the ground shakes or tilts the trunk.

    Args:
        home_gait: the gait to go back to when the drive it wraps names none (the walker's
            own, e.g. ``"trot"``; a name of the loop's gait repertoire).
        dt: the control period (s, > 0).
        descending: the drive it wraps: a fixed :class:`Drive` or a ``descending(state)`` function
            (heading hold, velocity command, ``--gait auto``); its ``reset()`` is called with this one's.
        gains: :class:`CautionGains`.

    Attributes:
        careful: whether the careful gait is named now (True after a reset).
        shake: the low-passed RMS trunk rate (rad/s).
        tilt: the low-passed trunk tilt (rad).
        pitch: the low-passed pitch (rad, + nose down); above ``descent_pitch_rad`` the descent brake acts.
        support: the low-passed count of feet in contact (0..4; 4 after a reset, the robot standing).
        calm_needed_s: the calm time the next try of the fast gait waits for (s).
    """

    def __init__(self, home_gait: str, dt: float, descending: Drive | Callable[[BodyState], Drive] = Drive(),  # noqa: B008
                 gains: CautionGains = CautionGains()) -> None:  # noqa: B008 -- frozen
        if not isinstance(home_gait, str) or not home_gait:
            raise ValueError(f"home_gait must be a gait name, got {home_gait!r}")
        check_number("dt", dt, 0.0, math.inf, unit="s", open_low=True)
        self.home_gait, self.descending, self.gains = home_gait, descending, gains
        self._follow = 1.0 - math.exp(-dt / gains.tau_s)
        self._support_follow = 1.0 - math.exp(-dt / gains.support_tau_s)
        self._dt = float(dt)
        self.reset()

    def reset(self) -> None:
        self.careful, self.shake, self.tilt, self.pitch, self.support = True, 0.0, 0.0, 0.0, float(N_LEGS)
        self._rate_sq, self._calm_for, self.calm_needed_s = 0.0, 0.0, self.gains.calm_s
        reset_descending(self.descending)

    def __call__(self, state: BodyState) -> Drive:
        drive = descending_drive(self.descending, state)
        g, k = self.gains, self._follow
        roll_rate, pitch_rate, _ = state.angular_velocity.tolist()
        self._rate_sq += (roll_rate * roll_rate + pitch_rate * pitch_rate - self._rate_sq) * k
        self.tilt += (math.hypot(state.roll, state.pitch) - self.tilt) * k
        self.pitch += (state.pitch - self.pitch) * k
        self.shake = math.sqrt(self._rate_sq)
        self.support += (sum(state.foot_contacts.tolist()) - self.support) * self._support_follow
        relief = 1.0 + g.steering_relief * min(abs(drive.steering), 1.0)
        shake, tilt = self.shake / relief, self.tilt / relief
        if not self.careful:
            if state.time >= g.settle_s and (shake > g.shake_rps or tilt > g.tilt_rad
                                             or self.support < g.support_feet):
                self.careful, self._calm_for = True, 0.0
                self.calm_needed_s *= g.backoff
        elif shake < g.release * g.shake_rps and tilt < g.release * g.tilt_rad:
            self._calm_for += self._dt
            self.careful = self._calm_for < self.calm_needed_s
        else:
            self._calm_for = 0.0
        gait = CAREFUL_GAIT if self.careful else (drive.gait or self.home_gait)
        if self.pitch > g.descent_pitch_rad:  # a descent: a slower stride
            return dataclasses.replace(drive, gait=gait, freq_scale=drive.freq_scale * g.descent_cadence)
        if self.pitch < -g.climb_pitch_rad:  # a climb: a quicker one
            return dataclasses.replace(drive, gait=gait, freq_scale=drive.freq_scale * g.climb_cadence)
        return drive if gait == drive.gait else dataclasses.replace(drive, gait=gait)
