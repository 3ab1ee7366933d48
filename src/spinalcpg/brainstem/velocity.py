"""Velocity command: a forward speed and a yaw rate turned into the CPG's drive.

:class:`VelocityController` is a ``descending`` function (``state -> Drive``) for
:func:`spinalcpg.sim.rollout.run_rollout` and the control loop. Feed-forward, the
config's calibrated :class:`~spinalcpg.brainstem.velocity_map.VelocityMap` gives the
frequency and amplitude scales of the commanded speed and the steering of the
commanded yaw rate at that speed. A small feedback corrects both from what the robot
senses: the IMU's yaw rate and the trunk's forward speed (its velocity along the
IMU's heading, as the actors read it), each low-pass filtered over about one stride
(the trot's speed and yaw wobble at the stride frequency):

    v_ff   = v_cmd + kp_speed (v_cmd - v) + ki_speed integral(v_cmd - v)        (m/s)
    w_ff   = w_cmd + kp_yaw (w_cmd - w) + ki_yaw integral(w_cmd - w)             (deg/s)
    (freq_scale, amp_scale) = map.drive_for(v_ff);  steering = map.steering_for(w_ff, v_ff)

The yaw integral is the heading error against the commanded turn (deg), so a yaw
rate of 0 holds the heading. Both integrals are clamped and frozen while their
output saturates (anti-wind-up). Signs: yaw rates are + counter-clockwise
(:data:`spinalcpg.conventions.YAW_RATE_SIGN`), steering + turns right.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from spinalcpg.bodies.base import BodyState, forward_speed
from spinalcpg.brainstem.velocity_map import VelocityMap
from spinalcpg.cpg.drive import Drive
from spinalcpg.params import check_fields, check_number, param

#: Largest commanded forward speed (m/s); a map clips to its own top speed.
MAX_SPEED_MPS = 10.0
#: Largest commanded |yaw rate| (deg/s); a map clips to what it reaches.
MAX_YAW_RATE_DPS = 360.0


def check_velocity_command(speed_mps: object, yaw_rate_dps: object) -> tuple[float, float]:
    """``(speed_mps, yaw_rate_dps)`` as floats; ValueError naming the field and value unless
    speed is in [0, :data:`MAX_SPEED_MPS`] m/s and the yaw rate in +-:data:`MAX_YAW_RATE_DPS` deg/s."""
    check_number("speed_mps", speed_mps, 0.0, MAX_SPEED_MPS, unit="m/s")
    check_number("yaw_rate_dps", yaw_rate_dps, -MAX_YAW_RATE_DPS, MAX_YAW_RATE_DPS, unit="deg/s")
    return float(speed_mps), float(yaw_rate_dps)


@dataclass(frozen=True)
class VelocityGains:
    """Feedback gains of :class:`VelocityController` (tuned on the Go2 trot, ``benchmarks/bench_velocity.py``).

    Attributes:
        kp_speed: speed correction per m/s of speed error [-, [0, 5]]; default 0.3.
        ki_speed: per m of integrated speed error [1/s, [0, 5]]; default 0.5.
        kp_yaw: yaw-rate correction per deg/s of yaw-rate error [-, [0, 5]]; default 0.2.
        ki_yaw: per degree of heading error against the commanded turn [1/s, [0, 10]]; default 1.0.
        filter_s: time constant of the low-pass filter on the sensed speed and yaw rate
            [s, (0, 5]]; default 0.3.
        max_speed_correction: largest |speed correction| as a fraction of the map's top speed
            [-, [0, 1]]; default 0.7 (a hard turn shortens the stride, so a turn at 1 m/s is walked
            at the drive of a faster walk: the Go2 trot's +-90 deg/s at 1 m/s needs it; with 0.3 it
            reached +-51 deg/s).
        max_yaw_correction_dps: largest |yaw-rate correction| [deg/s, [0, 360]]; default 45.
    """

    kp_speed: float = param(0.3, "-", 0.0, 5.0, "speed correction per m/s of error")
    ki_speed: float = param(0.5, "1/s", 0.0, 5.0, "speed correction per m of integrated error")
    kp_yaw: float = param(0.2, "-", 0.0, 5.0, "yaw-rate correction per deg/s of error")
    ki_yaw: float = param(1.0, "1/s", 0.0, 10.0, "yaw-rate correction per deg of heading error")
    filter_s: float = param(0.3, "s", 0.0, 5.0, "low-pass time constant of the senses", open_low=True)
    max_speed_correction: float = param(0.7, "-", 0.0, 1.0, "largest speed correction / top speed")
    max_yaw_correction_dps: float = param(45.0, "deg/s", 0.0, 360.0, "largest yaw-rate correction")

    def __post_init__(self) -> None:
        check_fields(self)


#: Feed-forward only: the map's drive, no correction.
OPEN_LOOP = VelocityGains(kp_speed=0.0, ki_speed=0.0, kp_yaw=0.0, ki_yaw=0.0)


class VelocityController:
    """Walk at ``speed_mps`` and turn at ``yaw_rate_dps`` (a ``descending`` function).

    Args:
        velocity_map: the config's :class:`~spinalcpg.brainstem.velocity_map.VelocityMap`.
        speed_mps: forward speed [m/s, [0, 10]]; beyond the map's top speed it walks at that.
        yaw_rate_dps: yaw rate [deg/s, [-360, 360]], + counter-clockwise (left); beyond what the
            map reaches it turns as fast as it can.
        gains: :class:`VelocityGains` (:data:`OPEN_LOOP` for the map alone).

    After a call, :attr:`speed_mps_sensed` and :attr:`yaw_rate_dps_sensed` hold the filtered senses.
    """

    def __init__(self, velocity_map: VelocityMap, speed_mps: float, yaw_rate_dps: float = 0.0,
                 gains: VelocityGains | None = None) -> None:
        if not isinstance(velocity_map, VelocityMap):
            raise ValueError(f"velocity_map must be a VelocityMap, got {type(velocity_map).__name__}")
        if gains is not None and not isinstance(gains, VelocityGains):
            raise ValueError(f"gains must be a VelocityGains, got {type(gains).__name__}")
        self.map = velocity_map
        self.gains = gains or VelocityGains()
        self.set_command(speed_mps, yaw_rate_dps)
        self.reset()

    def set_command(self, speed_mps: float, yaw_rate_dps: float = 0.0) -> None:
        """A new command (checked as :func:`check_velocity_command`); the feedback carries on."""
        self.speed_mps, self.yaw_rate_dps = check_velocity_command(speed_mps, yaw_rate_dps)

    def reset(self) -> None:
        """Forget the filters, the integrals and the time."""
        self.speed_mps_sensed = 0.0
        self.yaw_rate_dps_sensed = 0.0
        self._speed_integral = 0.0
        self._yaw_integral = 0.0
        self._last_time: float | None = None

    def __call__(self, state: BodyState) -> Drive:
        g = self.gains
        dt = 0.0 if self._last_time is None else max(state.time - self._last_time, 0.0)
        self._last_time = state.time
        forward = forward_speed(state, state.yaw)
        yaw_rate = math.degrees(state.yaw_rate)
        alpha = 1.0 - math.exp(-dt / g.filter_s)
        if math.isfinite(forward) and math.isfinite(yaw_rate):  # a non-finite sense is skipped, never passed on
            self.speed_mps_sensed += alpha * (forward - self.speed_mps_sensed)
            self.yaw_rate_dps_sensed += alpha * (yaw_rate - self.yaw_rate_dps_sensed)

        top = self.map.top_speed_mps
        speed_error = self.speed_mps - self.speed_mps_sensed
        limit = g.max_speed_correction * top
        self._speed_integral = _integrate(self._speed_integral, speed_error * dt, g.ki_speed, limit,
                                          g.kp_speed * speed_error, self.speed_mps, (0.0, top))
        speed = self.speed_mps + _clip(g.kp_speed * speed_error + g.ki_speed * self._speed_integral, limit)
        if self.speed_mps == 0.0:
            speed = 0.0  # stand: no correction walks a standing robot
        yaw_error = self.yaw_rate_dps - self.yaw_rate_dps_sensed
        low, high = self.map.yaw_range_dps(speed)
        self._yaw_integral = _integrate(self._yaw_integral, yaw_error * dt, g.ki_yaw, g.max_yaw_correction_dps,
                                        g.kp_yaw * yaw_error, self.yaw_rate_dps, (low, high))
        yaw = self.yaw_rate_dps + _clip(g.kp_yaw * yaw_error + g.ki_yaw * self._yaw_integral,
                                        g.max_yaw_correction_dps)
        freq_scale, amp_scale = self.map.drive_for(speed)
        return Drive(steering=self.map.steering_for(yaw, speed), amp_scale=amp_scale, freq_scale=freq_scale)


def _clip(value: float, limit: float) -> float:
    return min(max(value, -limit), limit)


def _integrate(integral: float, step: float, ki: float, limit: float, proportional: float, command: float,
               reachable: tuple[float, float]) -> float:
    """The integral after ``step``, clamped to ``limit / ki``, frozen where the output saturates
    the ``reachable`` range and the step would push it further out."""
    if ki == 0.0:
        return 0.0
    candidate = integral + step
    output = command + proportional + ki * candidate
    saturated = (output > reachable[1] and step > 0) or (output < reachable[0] and step < 0)
    return integral if saturated else _clip(candidate, limit / ki)
