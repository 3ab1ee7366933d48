"""The righting reflex: on its side or back the robot runs a roll-over program, then the gait resumes.

Biology: righting reactions are brainstem/spinal programs released by the
vestibular organs when the body is not upright (Magnus 1926): the limbs of the
lower side push against the ground and those of the upper side fold over, so
the trunk rolls back onto its feet. Each species has its own program (a cat
twists, a beetle rocks); so here each robot has its own, found by search
(:mod:`spinalcpg.evolution.righting`) and kept in its registry entry
(:attr:`~spinalcpg.bodies.registry.Robot.righting`).

Program: it starts when the trunk's up axis has a world-z component below
``on_up_z`` (fallen: on its side or back) and stops when it is above
``off_up_z``. Outside the program, a trunk tilted below ``stand_up_z`` (up-axis z; 0.8, about
37 degrees, by default) first finds its feet: the legs hold the standing pose (command 0) instead
of stepping, and the gait resumes above it. A robot dropped at a tilt onto two feet is otherwise
tipped over by its own stepping: with the stand, 34 of 50 random starts of the dm quadruped were
righted (its program before the last refinement), 31 without; of the Ant 16 and 12; of the Go2 50
and 50 (seeds 0-49); the trotting robots' trunks stay above 0.96 under 1.5 m/s kicks. After a stand
or the program the gait's command comes back in over ``resume_s`` (0.5 s) rather than at once: a dm
quadruped that had found its feet was tipped over by its gait's first steps (random starts 39 -> 41
of 50 on seeds 0-49, 38 -> 38 on 2000-2049; the Go2 50/50 and the Ant 16/50 either way). A stand that
has not levelled the trunk within ``stand_max_s`` (1 s) starts the program: the Go2 can come to rest nose
down on its front feet in the standing pose (up-axis z 0.64, pitch 0.87 rad, roll 0; its random starts
on seeds 2000-2049 47 -> 49 of 50). The roll
direction is fixed when the program starts, by the sign of the
IMU's roll (the lower side is the one the trunk lies on; on its back either
side will do). While it runs, the CPG's command is replaced by a pose that
follows the trunk's attitude, with a rocking on top (period ``period_s``)::

    w = clip((up_z + 1) / (on_up_z + 1), 0, 1)          (0 on its back, 1 on its side)
    command = (1 - w) back + w side + sin(2 pi t / period_s) rock + cos(2 pi t / period_s) rock_cos

per slot, for the legs of the lower side and of the upper side. A pose gives,
in command units, the abduction (``abd``, + feet away from the midline), the
swing (hip, + foot rearward) and the length (+ shorter leg) of the front and rear legs
of the lower and of the upper side; ``rock`` and ``rock_cos`` together give each slot's
rocking its own amplitude and phase (a slot leads another by a quarter period when one rocks
with ``rock`` and the other with ``rock_cos``). Commands may reach ``reach`` (>= 1), beyond the
gait's [-1, 1]: a roll-over needs the joints' whole range (the Go2 swings its
thighs round over its back), and MuJoCo clamps each target to its joint's
range. On a robot without an abduction channel the abduction values are not
used. Inputs: the IMU's up-axis z and roll, only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np

from spinalcpg.bodies.base import MAX_COMMAND_LIMIT
from spinalcpg.bodies.registry import get_robot
from spinalcpg.conventions import LEG_FORE_AFT, LEG_SIDE
from spinalcpg.params import check_fields, param
from spinalcpg.reflexes.base import Reflex, Walker

#: The largest reach a program may ask for (command units): the body's largest command limit.
MAX_REACH: float = MAX_COMMAND_LIMIT


@dataclass(frozen=True)
class RightingPose:
    """One pose of the program, in command units (each in [-MAX_REACH, MAX_REACH], used up to ``reach``).

    Attributes:
        abd_lower, abd_upper: abduction of the lower-side / upper-side front legs (+ feet away from the midline).
        swing_lower, swing_upper: the front hips' swing (+ foot rearward).
        length_lower, length_upper: the front legs' length (+ shorter: the knee flexes).
        abd_lower_rear .. length_upper_rear: the same for the rear legs.
    """

    abd_lower: float = param(0.0, "-", -MAX_REACH, MAX_REACH, "abduction, lower-side front leg")
    abd_upper: float = param(0.0, "-", -MAX_REACH, MAX_REACH, "abduction, upper-side front leg")
    swing_lower: float = param(0.0, "-", -MAX_REACH, MAX_REACH, "swing, lower-side front leg")
    swing_upper: float = param(0.0, "-", -MAX_REACH, MAX_REACH, "swing, upper-side front leg")
    length_lower: float = param(0.0, "-", -MAX_REACH, MAX_REACH, "length, lower-side front leg")
    length_upper: float = param(0.0, "-", -MAX_REACH, MAX_REACH, "length, upper-side front leg")
    abd_lower_rear: float = param(0.0, "-", -MAX_REACH, MAX_REACH, "abduction, lower-side rear leg")
    abd_upper_rear: float = param(0.0, "-", -MAX_REACH, MAX_REACH, "abduction, upper-side rear leg")
    swing_lower_rear: float = param(0.0, "-", -MAX_REACH, MAX_REACH, "swing, lower-side rear leg")
    swing_upper_rear: float = param(0.0, "-", -MAX_REACH, MAX_REACH, "swing, upper-side rear leg")
    length_lower_rear: float = param(0.0, "-", -MAX_REACH, MAX_REACH, "length, lower-side rear leg")
    length_upper_rear: float = param(0.0, "-", -MAX_REACH, MAX_REACH, "length, upper-side rear leg")

    def __post_init__(self) -> None:
        check_fields(self)

    @classmethod
    def from_values(cls, values) -> RightingPose:
        """A pose from twelve numbers in field order, or from six (front and rear legs alike); ValueError
        naming the count otherwise."""
        values = tuple(values)
        n = len(fields(cls))
        if len(values) == n // 2:
            values = values + values
        if len(values) != n:
            raise ValueError(f"a righting pose takes {n} numbers (or {n // 2}, front and rear alike), "
                             f"got {len(values)}: {values!r}")
        return cls(*values)

    def values(self) -> tuple[float, ...]:
        """The twelve numbers, in field order."""
        return tuple(getattr(self, f.name) for f in fields(self))


#: The program's poses, in the order of the registry's numbers (:meth:`RightingGains.for_robot`).
POSES: tuple[str, ...] = ("back", "side", "rock", "rock_cos")
#: Numbers per pose in a program, and in one written before the rear legs and ``rock_cos`` had their own
#: (:meth:`RightingGains.from_program`).
_POSE_SIZE, _LEGACY_POSE_SIZE, _LEGACY_POSES = 12, 6, 3


@dataclass(frozen=True)
class RightingGains:
    """Thresholds, timing and poses of the righting program (see the module doc).

    Attributes:
        on_up_z: start below this up-axis z [-, [-1, 1]]; default 0.3 (the fall threshold).
        off_up_z: stop above this up-axis z [-, [-1, 1]], > on_up_z; default 0.8.
        stand_up_z: outside the program, below this up-axis z the legs hold the standing pose
            [-, [-1, 1]], >= on_up_z; default 0.8 (``on_up_z`` turns the stand off).
        resume_s: after the program or a stand, the gait's command comes back in from the standing
            pose over this long [s, [0, 5]]; default 0.5 (0: at once).
        stand_max_s: a stand that has not levelled the trunk after this long starts the program [s, (0, 60]];
            default 1 (the Go2 can rest nose down on its front feet at up-axis z 0.64 in the standing pose).
        period_s: the rocking's period [s, (0, 5]]; default 0.8.
        reach: the largest ``|command|`` the program sends [-, [1, MAX_REACH]]; default 1.
        back, side: the poses on its back and on its side (:class:`RightingPose`); defaults:
            the lower legs long and wide, the upper ones folded over the body (0.5 each), front and rear alike.
        rock: the rocking's amplitude per slot; default 0.5 on the lengths (lower -, upper +), front and rear.
        rock_cos: the rocking's quadrature part (amplitude per slot of the cosine); default 0.
    """

    on_up_z: float = param(0.3, "-", -1.0, 1.0, "start below this up-axis z")
    off_up_z: float = param(0.8, "-", -1.0, 1.0, "stop above this up-axis z")
    stand_up_z: float = param(0.8, "-", -1.0, 1.0, "hold the standing pose below this up-axis z")
    resume_s: float = param(0.5, "s", 0.0, 5.0, "time the gait takes to come back after a stand or the program")
    stand_max_s: float = param(1.0, "s", 0.0, 60.0, "longest stand before the program starts", open_low=True)
    period_s: float = param(0.8, "s", 0.0, 5.0, "period of the rocking", open_low=True)
    reach: float = param(1.0, "-", 1.0, MAX_REACH, "largest |command| sent")
    back: RightingPose = field(default_factory=lambda: RightingPose.from_values((0.5, -0.5, 0.0, 0.0, -0.5, 0.5)))
    side: RightingPose = field(default_factory=lambda: RightingPose.from_values((0.5, -0.5, 0.0, 0.0, -0.5, 0.5)))
    rock: RightingPose = field(default_factory=lambda: RightingPose.from_values((0.0, 0.0, 0.0, 0.0, -0.5, 0.5)))
    rock_cos: RightingPose = field(default_factory=RightingPose)

    def __post_init__(self) -> None:
        check_fields(self)
        if self.off_up_z <= self.on_up_z:
            raise ValueError(f"off_up_z must be > on_up_z ({self.on_up_z}), got {self.off_up_z!r}")
        if self.stand_up_z < self.on_up_z:
            raise ValueError(f"stand_up_z must be >= on_up_z ({self.on_up_z}), got {self.stand_up_z!r}")
        for name in POSES:
            if not isinstance(getattr(self, name), RightingPose):
                raise ValueError(f"{name} must be a RightingPose, got {getattr(self, name)!r}")

    @classmethod
    def from_program(cls, program) -> RightingGains:
        """The gains of a program as plain numbers: ``(reach, period_s, back x 12, side x 12, rock x 12,
        rock_cos x 12)`` (50 numbers), or a program of the older form (20 numbers: ``back``, ``side``
        and ``rock`` of 6 each, front and rear legs alike, no ``rock_cos``)."""
        program = tuple(float(v) for v in program)
        forms = {2 + _POSE_SIZE * len(POSES): (_POSE_SIZE, len(POSES)),
                 2 + _LEGACY_POSE_SIZE * _LEGACY_POSES: (_LEGACY_POSE_SIZE, _LEGACY_POSES)}
        if len(program) not in forms:
            raise ValueError(f"a righting program takes {max(forms)} numbers (reach, period_s, then "
                             f"{_POSE_SIZE} per pose {', '.join(POSES)}) or {min(forms)} (the older form), "
                             f"got {len(program)}")
        size, n_poses = forms[len(program)]
        reach, period_s, *rest = program
        poses = {name: RightingPose.from_values(rest[size * k: size * (k + 1)])
                 for k, name in enumerate(POSES[:n_poses])}
        return cls(period_s=period_s, reach=reach, **poses)

    def program(self) -> tuple[float, ...]:
        """The inverse of :meth:`from_program`."""
        return (self.reach, self.period_s, *(v for name in POSES for v in getattr(self, name).values()))

    @classmethod
    def for_robot(cls, robot: str) -> RightingGains:
        """The program of ``robot``'s registry entry (:attr:`~spinalcpg.bodies.registry.Robot.righting`),
        or the defaults where it has none."""
        program = get_robot(robot).righting
        return cls.from_program(program) if program else cls()


class Righting(Reflex):
    """Roll-over program when the trunk is on its side or back (see the module doc).

    Args:
        walker: the walker facts.
        gains: the program; None for the robot's own (:meth:`RightingGains.for_robot`).
    """

    name = "righting"

    def __init__(self, walker: Walker, gains: RightingGains | None = None) -> None:
        self.walker = walker
        self.gains = RightingGains.for_robot(walker.robot) if gains is None else gains
        slots = [walker.abd_slot, walker.swing_slot, walker.length_slot]
        # (command indices, the slot's first pose field) per slot the body has: abd 0, swing 2, length 4
        self._slots = [(walker.slot(slot), 2 * k) for k, slot in enumerate(slots) if slot is not None]
        self._rear = np.where(LEG_FORE_AFT < 0.0, _POSE_SIZE // 2, 0)  # the rear legs' fields: the pose's second half
        self._back, self._side, self._rock, self._rock_cos = (
            np.array(getattr(self.gains, name).values()) for name in POSES)
        self.reset()

    def reset(self) -> None:
        self.active = False
        self.elapsed_s = 0.0
        self.resume = 1.0  # the gait's share of the command: 0 while standing or righting, back to 1 in resume_s
        self.stand_s = 0.0  # how long the trunk has stood tilted (a stand that does not level it ends in the program)
        self._field = self._rear + 1  # per leg, its field's offset from the slot's first (upper side until it starts)

    def __call__(self, signals) -> None:
        g, s = self.gains, signals.state
        if self.active and s.up_z > g.off_up_z:
            self.active = False
        if not self.active:
            stuck = self.stand_s > g.stand_max_s
            if s.up_z >= g.on_up_z and not stuck:
                if s.up_z < g.stand_up_z:  # tilted: find the feet before stepping
                    self.resume = 0.0
                    self.stand_s += self.walker.dt
                    signals.command = np.zeros(self.walker.n_commands)
                    return
                self.stand_s = 0.0
                if self.resume < 1.0:  # the gait comes back in from the standing pose
                    self.resume = min(1.0, self.resume + self.walker.dt / g.resume_s) if g.resume_s > 0.0 else 1.0
                    signals.command = signals.command * self.resume
                return
            self.active, self.elapsed_s, self.stand_s = True, 0.0, 0.0
            lower = LEG_SIDE == (-1.0 if s.roll >= 0.0 else 1.0)  # roll + : right side (side -1) down
            self._field = self._rear + np.where(lower, 0, 1)
        self.resume = 0.0
        w = min(max((s.up_z + 1.0) / (g.on_up_z + 1.0), 0.0), 1.0)
        pose = self._back + w * (self._side - self._back)
        angle = 2.0 * math.pi * self.elapsed_s / g.period_s
        pose += math.sin(angle) * self._rock + math.cos(angle) * self._rock_cos
        command = np.zeros(self.walker.n_commands)
        for indices, k in self._slots:
            command[indices] = pose[k + self._field]
        signals.command = command
        signals.command_limit = g.reach
        self.elapsed_s += self.walker.dt
