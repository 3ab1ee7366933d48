"""Heading control: a PID on the yaw error whose output is the CPG's steering.

Signs. Yaw is counter-clockwise positive and steering + turns *right*
(clockwise, a negative yaw rate; see :mod:`spinalcpg.conventions`). A positive
yaw error ``e = wrap(setpoint - yaw)`` means the target heading lies to the
left, which needs a *negative* steering, so

    steering = -clip(kp e + ki integral(e) + kd (r - yaw rate) + kff r, +-max_steering)

where ``r`` is the setpoint's rate (rad/s): the feed-forward ``kff r`` asks for
the turn the setpoint ramp needs before any error builds up.

The turn-rate limit acts on the setpoint: a new target heading is not handed to
the PID at once; the setpoint slews toward it at no more than
``max_turn_rate_dps``, so a large commanded turn becomes a ramp the loop can
follow (no large error, no saturated wind-up, a bounded yaw rate). The integral
is clamped and frozen while the output saturates (anti-wind-up).

:class:`HeadingController` is a ``descending`` function for
:func:`spinalcpg.sim.rollout.run_rollout` (``state -> Drive``). It
measures time from the state, so it needs no ``dt``; the control loop calls
its :meth:`~HeadingController.reset` at every reset of the body.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from spinalcpg.bodies.base import BodyState
from spinalcpg.conventions import wrap_angle
from spinalcpg.cpg.drive import Drive
from spinalcpg.cpg.network import AMP_SCALE_RANGE, FREQ_SCALE_RANGE
from spinalcpg.params import check_fields, param


@dataclass(frozen=True)
class HeadingGains:
    """Gains and limits of the heading PID (tuned on the Go2 trot; see ``benchmarks/bench_steering.py``).

    Attributes:
        kp: steering per radian of yaw error [1/rad, [0, 20]]; default 1.5.
        ki: steering per radian-second of integrated error [1/(rad s), [0, 20]]; default 0.25.
        kd: steering per rad/s of yaw-rate error [s/rad, [0, 5]]; default 0.05 (the trot's yaw rate
            wobbles at the stride frequency, so little derivative action).
        kff: steering per rad/s of setpoint rate (feed-forward; about 1 / the robot's
            yaw rate per unit steering) [s/rad, [0, 5]]; default 0.6.
        max_steering: largest |steering| the controller outputs [-, (0, 1]]; default 1.0.
        max_turn_rate_dps: fastest the setpoint moves toward a new target [deg/s, (0, 720]];
            default 50 (below the evolved Go2 trot's 80 to 90 deg/s at full steering: faster ramps
            make it spin out, slower ones lag).
        integral_limit: largest |ki x integral| contribution [-, [0, 1]]; default 0.3.
    """

    kp: float = param(1.5, "1/rad", 0.0, 20.0, "steering per rad of yaw error")
    ki: float = param(0.25, "1/(rad s)", 0.0, 20.0, "steering per rad s of integrated error")
    kd: float = param(0.05, "s/rad", 0.0, 5.0, "steering per rad/s of yaw-rate error")
    kff: float = param(0.6, "s/rad", 0.0, 5.0, "steering per rad/s of setpoint rate")
    max_steering: float = param(1.0, "-", 0.0, 1.0, "largest |steering|", open_low=True)
    max_turn_rate_dps: float = param(50.0, "deg/s", 0.0, 720.0, "fastest setpoint motion", open_low=True)
    integral_limit: float = param(0.3, "-", 0.0, 1.0, "largest integral contribution")

    def __post_init__(self) -> None:
        check_fields(self)


#: The default gains (a module-level instance, shared: the dataclass is frozen).
DEFAULT_GAINS = HeadingGains()


class HeadingController:
    """Hold or turn to a heading by steering the CPG (a ``descending`` function).

    Args:
        target_yaw: heading to hold (rad, CCW+); None holds the heading of the
            first state it sees (the heading at reset).
        gains: :class:`HeadingGains`.
        amp_scale: amplitude scale passed through to the CPG [0, 2]; default 1.
        freq_scale: frequency scale passed through to the CPG [0, 3]; default 1.

    Call it with a :class:`~spinalcpg.bodies.base.BodyState`; it returns a
    :class:`~spinalcpg.sim.rollout.Drive`. Read :attr:`setpoint`
    (the rate-limited heading now, rad) and :attr:`error` (rad) after a call.
    """

    def __init__(self, target_yaw: float | None = None, gains: HeadingGains = DEFAULT_GAINS,
                 amp_scale: float = 1.0, freq_scale: float = 1.0) -> None:
        if not isinstance(gains, HeadingGains):
            raise ValueError(f"gains must be a HeadingGains, got {type(gains).__name__}")
        for name, value, (low, high) in (("amp_scale", amp_scale, AMP_SCALE_RANGE),
                                         ("freq_scale", freq_scale, FREQ_SCALE_RANGE)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and low <= value <= high):
                raise ValueError(f"{name} must be a number in [{low:g}, {high:g}], got {value!r}")
        self.gains = gains
        self.amp_scale = float(amp_scale)
        self.freq_scale = float(freq_scale)
        self._initial_target = None if target_yaw is None else _check_yaw(target_yaw)
        self.reset()

    def reset(self) -> None:
        """Forget the integral, the setpoint and the time (the next state starts afresh)."""
        self.target: float | None = self._initial_target
        self.setpoint: float | None = None
        self.error = 0.0
        self._integral = 0.0
        self._last_time: float | None = None

    def set_target(self, yaw: float) -> None:
        """Turn to heading ``yaw`` (rad); the setpoint slews to it at the turn-rate limit."""
        self.target = _check_yaw(yaw)

    def steering(self, state: BodyState) -> float:
        """The steering in [-max_steering, max_steering] for ``state`` (+ turns right)."""
        g = self.gains
        if self.target is None:
            self.target = state.yaw
        if self.setpoint is None:
            self.setpoint = state.yaw  # a commanded turn starts from where the robot points
        dt = 0.0 if self._last_time is None else state.time - self._last_time
        self._last_time = state.time
        max_step = math.radians(g.max_turn_rate_dps) * dt
        step = float(np.clip(wrap_angle(self.target - self.setpoint), -max_step, max_step))
        self.setpoint = float(wrap_angle(self.setpoint + step))
        setpoint_rate = step / dt if dt > 0.0 else 0.0
        self.error = float(wrap_angle(self.setpoint - state.yaw))
        left = g.kp * self.error + g.kd * (setpoint_rate - state.yaw_rate) + g.kff * setpoint_rate
        if g.ki > 0.0:
            candidate = self._integral + self.error * dt
            limit = g.integral_limit / g.ki
            unsaturated = abs(left + g.ki * candidate) < g.max_steering
            if unsaturated or abs(candidate) < abs(self._integral):
                self._integral = float(np.clip(candidate, -limit, limit))
            left += g.ki * self._integral
        return -float(np.clip(left, -g.max_steering, g.max_steering))

    def __call__(self, state: BodyState) -> Drive:
        return Drive(steering=self.steering(state), amp_scale=self.amp_scale, freq_scale=self.freq_scale)


def _check_yaw(yaw: float) -> float:
    if isinstance(yaw, bool) or not isinstance(yaw, (int, float, np.floating)) or not math.isfinite(yaw):
        raise ValueError(f"target_yaw must be a finite number of radians, got {yaw!r}")
    return float(wrap_angle(yaw))


def steady_turn(trace, settle_s: float = 2.0) -> tuple[float, float]:
    """The steady turn of a recorded rollout: ``(yaw rate in deg/s, forward speed in m/s)``.

    The yaw rate is the slope of a least-squares line through the unwrapped
    heading, and the speed the mean trunk speed along the heading, both over the
    steps after ``settle_s`` seconds (s, >= 0; default 2). Using the heading's
    slope, not the mean of the instantaneous yaw rate, averages out the stride's
    own yaw wobble.

    Raises:
        ValueError: if ``trace`` is None or fewer than 10 steps follow ``settle_s``.
    """
    if trace is None:
        raise ValueError("trace is None: run the rollout with record=True")
    keep = trace.time_s > settle_s
    if keep.sum() < 10:
        raise ValueError(f"settle_s={settle_s!r} s leaves fewer than 10 recorded steps")
    t = trace.time_s[keep]
    rate = np.polyfit(t - t[0], np.unwrap(trace.yaw[keep]), 1)[0]
    return float(np.degrees(rate)), float(trace.forward_speed[keep].mean())


def mean_heading_change(trace, window_s: float) -> float:
    """Heading at the end minus heading at the start (deg, CCW+), the end averaged over ``window_s``.

    A trotting robot's heading wobbles by a few degrees each stride; the mean over
    the last ``window_s`` seconds (a whole number of strides, s, > 0) is its drift.
    """
    if trace is None:
        raise ValueError("trace is None: run the rollout with record=True")
    if not (math.isfinite(window_s) and window_s > 0.0):
        raise ValueError(f"window_s must be a finite number > 0 (s), got {window_s!r}")
    unwrapped = np.unwrap(trace.yaw)
    last = trace.time_s >= trace.time_s[-1] - window_s
    return float(np.degrees(unwrapped[last].mean() - unwrapped[0]))
