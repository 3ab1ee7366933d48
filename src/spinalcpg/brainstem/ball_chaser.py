"""Walk to a ball: steer toward it with the heading controller, brake as it looms.

Each control step the chaser (a ``descending`` function, ``state -> Drive``)

1. reads the ball's centre and measures the *ball distance* ``d``: the
   horizontal distance from the trunk's centre to the ball's nearest side, i.e.
   to its centre less its radius (m);
2. points the heading controller at the ball's bearing (steering; + turns right);
3. sets ``amp_scale = proximity_brake(max(0, d - stop_distance_m), ...)`` with
   the :class:`BallBrake` parameters, or the brake's floor once arrived (1.0
   throughout with ``brake=None``);
4. slows for a hard turn: until arrived, ``amp_scale <= 1 - turn_slowdown x |steering|``
   (with or without the brake). Animals slow before a tight turn (hunting cheetahs
   decelerate into their turns, Wilson et al., Nature 498:185, 2013). Measured on the
   Go2 trot with its turning gains of 2026-12-24 (``bench_steering.py``'s ball table, 20
   placements from each placement seed): without it 13 / 20 balls of seed 0 were reached
   (7 falls in about-turns at full speed); with 0.1 / 0.2 / 0.3, 18 / 17 / 20, and 0.3 fell on
   2, 1 and 1 balls of placement seeds 1-3; with 0.5, 20 / 20 on each of seeds 0-7 (0 falls;
   chosen on seeds 0-3), slowest reach 9.2 s (7.9 with the earlier, weaker-turning gains).

The brake's distance is measured from ``stop_distance_m`` rather than from 0,
and the chaser stands once it has arrived. Both follow from the Go2 (0.1 m
ball): its head touches the ball at a ball distance of about 0.29 m (the trunk
centre 0.39 m from the ball's centre), and its trot makes no headway below an
amplitude scale of about 0.25. So with the defaults the scale runs from 1.0 at
1.75 m down to 0.3 (a 0.14 m/s creep) at 0.25 m, the spec's law
``max(0.1, 0.3 + 0.7 x gap / radius)`` on the gap beyond the stop distance; at
``arrive_m`` (0.33 m, before the head meets the ball) the chaser has arrived
and holds the brake's floor (0.1: stepping on the spot) until the ball is more
than ``resume_m`` (0.6 m) away. Near the ball (``d < hold_bearing_m``) the
bearing is held, as it swings wildly there.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from spinalcpg.bodies.base import BodyState
from spinalcpg.brainstem.brake import proximity_brake
from spinalcpg.brainstem.heading import DEFAULT_GAINS, HeadingController, HeadingGains
from spinalcpg.cpg.drive import Drive
from spinalcpg.params import check_fields, check_number, param


@dataclass(frozen=True)
class BallBrake:
    """Parameters of the proximity brake as the ball chaser uses it (see :func:`proximity_brake`).

    Attributes:
        stop_distance_m: ball distance (trunk centre to the ball's side) at which the
            brake's distance is 0 [m, [0, 2]]; default 0.25.
        radius_m: brake radius, measured from ``stop_distance_m`` [m, (0, 5]]; default 1.5.
        floor: lowest amplitude scale, held after arriving [-, [0, 1]]; default 0.1 (the spec's floor).
        intercept: amplitude scale at the stop distance [-, [0, 1]]; default 0.3 (the spec's).
        slope: rise of the scale over one radius [-, [0, 2]]; default 0.7 (the spec's; 1.0 at the radius).
        arrive_m: ball distance at which the chaser has arrived and stands [m, [0, 2]]; default 0.33.
        resume_m: ball distance beyond which an arrived chaser walks again [m, >= arrive_m, <= 5];
            default 0.6.
    """

    stop_distance_m: float = param(0.25, "m", 0.0, 2.0, "distance where the brake's distance is 0")
    radius_m: float = param(1.5, "m", 0.0, 5.0, "brake radius", open_low=True)
    floor: float = param(0.1, "-", 0.0, 1.0, "lowest amplitude scale")
    intercept: float = param(0.3, "-", 0.0, 1.0, "amplitude scale at the stop distance")
    slope: float = param(0.7, "-", 0.0, 2.0, "rise of the scale over one radius")
    arrive_m: float = param(0.33, "m", 0.0, 2.0, "arrival distance")
    resume_m: float = param(0.6, "m", 0.0, 5.0, "distance to walk again")

    def __post_init__(self) -> None:
        check_fields(self)
        if self.resume_m < self.arrive_m:
            raise ValueError(f"resume_m must be >= arrive_m ({self.arrive_m}), got {self.resume_m!r}")

    def amp_scale(self, ball_distance_m: float) -> float:
        """``amp_scale`` for a ball ``ball_distance_m`` (m, trunk centre to the ball's side) away."""
        return proximity_brake(max(0.0, ball_distance_m - self.stop_distance_m), self.radius_m,
                               self.floor, self.intercept, self.slope)


#: The default brake (a module-level instance, shared: the dataclass is frozen).
DEFAULT_BRAKE = BallBrake()
#: Below this ball distance the chaser keeps its last bearing (m).
HOLD_BEARING_M = 0.3
#: Amplitude scale given up per unit |steering| while the chaser walks to the ball (-).
TURN_SLOWDOWN = 0.5


class BallChaser:
    """Turn to a ball, walk to it and brake (a ``descending`` function).

    Args:
        ball_position: returns the ball's centre ``(x, y, ...)`` now (m, world),
            e.g. :meth:`spinalcpg.scenes.builder.BallScene.ball_position`.
        ball_radius_m: the ball's radius (m), >= 0.
        gains: heading PID gains (:class:`HeadingGains`).
        brake: :class:`BallBrake`, or None to walk at full amplitude (``--no-brake``).
        hold_bearing_m: keep the last bearing below this ball distance [m, >= 0]; default 0.3.
        turn_slowdown: amplitude scale given up per unit |steering| on the way to the ball
            [-, [0, 1]]; default 0.5 (see the module doc; 0 walks turns at full amplitude).

    After each call :attr:`distance_m` is the ball distance it acted on.
    """

    def __init__(self, ball_position: Callable[[], np.ndarray], ball_radius_m: float,
                 gains: HeadingGains = DEFAULT_GAINS,
                 brake: BallBrake | None = DEFAULT_BRAKE, hold_bearing_m: float = HOLD_BEARING_M,
                 turn_slowdown: float = TURN_SLOWDOWN) -> None:
        if brake is not None and not isinstance(brake, BallBrake):
            raise ValueError(f"brake must be a BallBrake or None, got {type(brake).__name__}")
        for name, value in (("ball_radius_m", ball_radius_m), ("hold_bearing_m", hold_bearing_m)):
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be a finite number >= 0 (m), got {value!r}")
        check_number("turn_slowdown", turn_slowdown, 0.0, 1.0)
        self.ball_radius_m = float(ball_radius_m)
        self.ball_position = ball_position
        self.brake = brake
        self.hold_bearing_m = hold_bearing_m
        self.turn_slowdown = float(turn_slowdown)
        self.heading = HeadingController(gains=gains)
        self.reset()

    def reset(self) -> None:
        """A new run (the control loop calls it at every reset): not arrived, the heading afresh."""
        #: Whether the chaser has arrived at the ball (and stands).
        self.arrived = False
        self.distance_m = math.inf
        self.heading.reset()

    def __call__(self, state: BodyState) -> Drive:
        ball = np.asarray(self.ball_position(), dtype=float)
        dx, dy = ball[0] - state.position[0], ball[1] - state.position[1]
        self.distance_m = math.hypot(dx, dy) - self.ball_radius_m
        if self.distance_m >= self.hold_bearing_m or self.heading.target is None:
            self.heading.set_target(math.atan2(dy, dx))
        steering = self.heading.steering(state)
        turning = 1.0 - self.turn_slowdown * abs(steering)
        if self.brake is None:
            return Drive(steering=steering, amp_scale=turning)
        b = self.brake
        if self.arrived and self.distance_m > b.resume_m:
            self.arrived = False
        elif not self.arrived and self.distance_m < b.arrive_m:
            self.arrived = True
        amp = b.floor if self.arrived else min(b.amp_scale(self.distance_m), turning)
        return Drive(steering=steering, amp_scale=amp)
