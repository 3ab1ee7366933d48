"""The probe guard: hands control back to the CPG the control step the trunk leaves safe bounds.

While an actor holds part of the control (the blend weight of the CPG below 1),
:class:`ProbeGuard` checks every state the robot senses and reports a *trip*
(a reason string) when one of these is crossed:

* ``tilt``: ``|roll|`` or ``|pitch|`` (IMU attitude) above ``max_tilt_rad``;
* ``sink``: trunk height above the ground below ``min_height_fraction`` x standing height;
* ``spin``: the trunk's roll-pitch rate (gyroscope, the norm of the two) above
  ``max_tilt_rate_rps`` while the mean of this step's and the last step's readings is above
  half of it (the trunk still turning the same way), or ``|yaw rate|`` above ``max_yaw_rate_rps``;
* ``slow`` (in a probe only, see ``check``: speed is what a probe measures, not a danger): the forward
  speed, smoothed with time constant ``speed_tau_s``, below ``min_speed_fraction`` x the
  reference speed (the CPG's own), once ``speed_grace_s`` have passed since the guard was
  armed (a probe's start: the robot needs time to change speed).

On a tilt, sink or spin trip the gate (:mod:`spinalcpg.gating.probe`) blends at
CPG weight 1 from the step the trip is reported on, so the command sent after the
tripping state is the CPG's alone; on a slow trip it ends the probe and its CPG
weight rises from that step, ramped back to the gate's w (see there why).

All thresholds are well outside the Go2 trot's own excursions
(hand-tuned trot, 10 s, seed 0: ``|roll|``, ``|pitch|`` <= 0.09 rad, roll-pitch
rates <= 2.2 rad/s, ``|yaw rate|`` <= 1.0 rad/s, height >= 0.90 x standing) and
well inside a fall (:mod:`spinalcpg.bodies.falls`: up_z < 0.3, about 1.27 rad of
tilt, or height < 0.45 x standing). The two-step mean is what keeps ``spin``
outside the walk of the evolved default trot with the default reflexes: once the
``sway`` reflex is on, its loop makes the roll rate alternate in sign at the control
rate (:mod:`spinalcpg.reflexes.sway`), and the gyroscope's reading alone reaches
6.1 rad/s from 6 of seeds 0-19 (20 s, heading held; 1.8 without reflexes), where the
two-step mean stays at or below 2.1 rad/s; on the reading alone that walk, with a copy
of the CPG as the actor, tripped ``spin`` once or twice in each of 10 runs of 20k steps
(seeds 0-9), and none with the mean.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from spinalcpg.bodies.base import BodyState
from spinalcpg.bodies.falls import FALL_HEIGHT_FRACTION
from spinalcpg.params import check_fields, check_number, param

#: The trip reasons :meth:`ProbeGuard.check` reports.
TRIPS: tuple[str, ...] = ("tilt", "sink", "spin", "slow")


@dataclass(frozen=True)
class GuardThresholds:
    """Where the guard trips (see the module docstring).

    Attributes:
        max_tilt_rad: largest |roll| or |pitch| [rad, (0, 1.2]]; default 0.3 (17 deg).
        min_height_fraction: lowest trunk height / standing height
            [-, [FALL_HEIGHT_FRACTION = 0.45, 1]]; default 0.8.
        max_tilt_rate_rps: largest norm of the roll and pitch rates [rad/s, (0, 50]]; default 6.0 (a trip
            needs the mean of two steps' readings above half of it too: see the module docstring).
        max_yaw_rate_rps: largest |yaw rate| [rad/s, (0, 50]]; default 3.0.
        min_speed_fraction: lowest smoothed forward speed / reference speed [-, [0, 1]]; default 0.5.
        speed_tau_s: time constant of the speed smoothing [s, (0, 10]]; default 0.3.
        speed_grace_s: time after arming before the speed is checked [s, [0, 60]]; default 1.0.
    """

    max_tilt_rad: float = param(0.3, "rad", 0.0, 1.2, "largest |roll| or |pitch|", open_low=True)
    min_height_fraction: float = param(0.8, "-", FALL_HEIGHT_FRACTION, 1.0, "lowest height / standing height")
    max_tilt_rate_rps: float = param(6.0, "rad/s", 0.0, 50.0, "largest roll-pitch rate", open_low=True)
    max_yaw_rate_rps: float = param(3.0, "rad/s", 0.0, 50.0, "largest |yaw rate|", open_low=True)
    min_speed_fraction: float = param(0.5, "-", 0.0, 1.0, "lowest smoothed speed / reference speed")
    speed_tau_s: float = param(0.3, "s", 0.0, 10.0, "speed smoothing time constant", open_low=True)
    speed_grace_s: float = param(1.0, "s", 0.0, 60.0, "time before the speed is checked")

    def __post_init__(self) -> None:
        check_fields(self)


class ProbeGuard:
    """Checks each sensed state against :class:`GuardThresholds`.

    Args:
        thresholds: where it trips.
        standing_height: the body's standing trunk height (m), > 0.
        reference_speed_mps: the CPG's own forward speed (m/s), > 0.
        control_dt: control period (s), > 0.
    """

    def __init__(self, thresholds: GuardThresholds, standing_height: float, reference_speed_mps: float,
                 control_dt: float) -> None:
        if not isinstance(thresholds, GuardThresholds):
            raise ValueError(f"thresholds must be GuardThresholds, got {type(thresholds).__name__}")
        check_number("standing_height", standing_height, 0.0, 100.0, open_low=True, unit="m")
        check_number("control_dt", control_dt, 0.0, 1.0, open_low=True, unit="s")
        self.thresholds = thresholds
        self.min_height = thresholds.min_height_fraction * float(standing_height)
        self.set_reference_speed(reference_speed_mps)
        self.control_dt = float(control_dt)
        self._k_speed = 1.0 - math.exp(-control_dt / thresholds.speed_tau_s)
        self.reset()

    def set_reference_speed(self, reference_speed_mps: float) -> None:
        """The CPG's own forward speed (m/s, > 0) that ``slow`` is measured against, from now on."""
        check_number("reference_speed_mps", reference_speed_mps, 0.0, 1e3, open_low=True, unit="m/s")
        self.min_speed = self.thresholds.min_speed_fraction * float(reference_speed_mps)

    def reset(self) -> None:
        """Forget the smoothed speed (the body was reset); arms the guard."""
        self.speed = None
        self._tilt_rates: tuple[float, float] | None = None  # the last step's roll and pitch rates (rad/s)
        self.arm()

    def arm(self) -> None:
        """Restart the speed's grace period (a probe starts)."""
        self._since_armed = 0.0

    def check(self, state: BodyState, speed_mps: float, probing: bool = True) -> str | None:
        """The trip reason for ``state`` and its forward ``speed_mps`` (m/s), or None; call once a step
        (``probing``: whether to check ``slow``, which the gate does while a probe ramps in and holds)."""
        t = self.thresholds
        self.speed = speed_mps if self.speed is None else self.speed + self._k_speed * (speed_mps - self.speed)
        self._since_armed += self.control_dt
        wx, wy, _ = state.angular_velocity
        wx_last, wy_last = self._tilt_rates or (wx, wy)
        self._tilt_rates = (wx, wy)
        if abs(state.roll) > t.max_tilt_rad or abs(state.pitch) > t.max_tilt_rad:
            return "tilt"
        if state.height < self.min_height:
            return "sink"
        if ((math.hypot(wx, wy) > t.max_tilt_rate_rps
             and math.hypot(wx + wx_last, wy + wy_last) > t.max_tilt_rate_rps)
                or abs(state.yaw_rate) > t.max_yaw_rate_rps):
            return "spin"
        if probing and self._since_armed >= t.speed_grace_s and self.speed < self.min_speed:
            return "slow"
        return None
