"""What a rollout measured: ``RolloutResult`` and the per-segment bookkeeping behind it.

Definitions (positions are the trunk's, projected on the floor; the *frame* of a
segment is the robot's heading and position at the segment's start):

* ``distance_m``: net forward distance, along the initial heading (m).
* ``max_distance_m``: largest straight-line distance of the trunk from the start
  at any time (m): the reference project's "distance".
* ``path_length_m``: length of the trunk's floor path, sampled every control step (m).
* ``mean_forward_speed_mps``: ``distance_m / duration_s``.
* ``lateral_drift_m``: absolute sideways offset from the initial heading line at the end (m).
* ``heading_change_deg``: final heading minus initial heading, unwrapped (deg, + = left).
* ``falls``: entries into the fallen state (:mod:`spinalcpg.bodies.falls`);
  ``time_to_first_fall_s``: when the first began, None without a fall.
* ``cost_of_transport``: mechanical, ``sum |tau qdot| dt / (m g path_length)``
  over all actuators and physics steps (-); None if the robot did not move.
* ``duty_factor``: per leg (FL, FR, RL, RR), the fraction of control steps with
  the foot on the floor.
* ``steps_per_second``: physics steps per wall-clock second of the rollout loop.

With auto-reset, each fall ends a segment; additive figures (distance, path,
drift, heading change) are summed over segments.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from spinalcpg.conventions import GRAVITY_MPS2, LEGS, wrap_angle


@dataclass(frozen=True)
class RolloutResult:
    """Metrics of one rollout (see the module docstring for each definition)."""

    robot: str
    seed: int
    duration_s: float
    distance_m: float
    max_distance_m: float
    path_length_m: float
    mean_forward_speed_mps: float
    lateral_drift_m: float
    heading_change_deg: float
    falls: int
    time_to_first_fall_s: float | None
    cost_of_transport: float | None
    duty_factor: dict[str, float]
    steps_per_second: float
    control_steps: int
    energy_j: float
    trace: object | None = field(default=None, compare=False, repr=False)

    def to_dict(self) -> dict:
        """The metrics as a JSON-ready dict (without the trace)."""
        out = asdict(self)
        out.pop("trace")
        return out


class SegmentTracker:
    """Accumulates one rollout's metrics, control step by control step."""

    def __init__(self) -> None:
        self.distance = 0.0
        self.path = 0.0
        self.lateral = 0.0
        self.heading = 0.0
        self.max_distance = 0.0
        self.contact_steps = np.zeros(len(LEGS))
        self.steps = 0
        self.falls = 0
        self.first_fall_s: float | None = None

    def start_segment(self, position: np.ndarray, yaw: float) -> None:
        """Begin a segment (at reset) at trunk ``position`` (m) and heading ``yaw`` (rad)."""
        self._origin = position[:2].copy()
        if self.steps == 0:
            self._start = (float(position[0]), float(position[1]))
        self._yaw0 = yaw
        self._last_yaw = yaw
        self._unwrapped = 0.0
        self._last_xy = (float(position[0]), float(position[1]))
        c, s = np.cos(yaw), np.sin(yaw)
        self._rot = np.array([[c, s], [-s, c]])  # world -> segment frame

    def step(self, position: np.ndarray, yaw: float, contacts: np.ndarray) -> None:
        """Record one control step's trunk ``position``, ``yaw`` and foot ``contacts``."""
        x, y = float(position[0]), float(position[1])
        self.path += math.hypot(x - self._last_xy[0], y - self._last_xy[1])
        self._last_xy = (x, y)
        self._unwrapped += wrap_angle(yaw - self._last_yaw)
        self._last_yaw = yaw
        self.max_distance = max(self.max_distance, math.hypot(x - self._start[0], y - self._start[1]))
        self.contact_steps += contacts
        self.steps += 1

    def end_segment(self, position: np.ndarray) -> None:
        """Close the segment at trunk ``position``: add its distance, drift and turn."""
        local = self._rot @ (position[:2] - self._origin)
        self.distance += float(local[0])
        self.lateral += abs(float(local[1]))
        self.heading += self._unwrapped

    def fell(self, time_s: float) -> None:
        self.falls += 1
        if self.first_fall_s is None:
            self.first_fall_s = time_s

    def result(self, robot: str, seed: int, duration_s: float, energy_j: float, mass_kg: float,
               physics_steps: int, wall_s: float, trace: object | None) -> RolloutResult:
        cot = energy_j / (mass_kg * GRAVITY_MPS2 * self.path) if self.path > 1e-6 else None
        duty = self.contact_steps / max(self.steps, 1)
        return RolloutResult(
            robot=robot,
            seed=seed,
            duration_s=duration_s,
            distance_m=self.distance,
            max_distance_m=self.max_distance,
            path_length_m=self.path,
            mean_forward_speed_mps=self.distance / duration_s,
            lateral_drift_m=self.lateral,
            heading_change_deg=float(np.degrees(self.heading)),
            falls=self.falls,
            time_to_first_fall_s=self.first_fall_s,
            cost_of_transport=cot,
            duty_factor={leg: float(d) for leg, d in zip(LEGS, duty, strict=True)},
            steps_per_second=physics_steps / max(wall_s, 1e-9),
            control_steps=self.steps,
            energy_j=energy_j,
            trace=trace,
        )
