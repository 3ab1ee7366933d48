"""Disturbances: what the world does to the robot during a rollout (pushes), applied between control steps.

A disturbance is a callable ``disturbance(body)`` with ``reset()``, called by
:func:`~spinalcpg.sim.rollout.run_rollout` after every control step; it may
change the simulation (it is the world, not the controller).
"""

from __future__ import annotations

import math

from spinalcpg.bodies.base import MujocoBody
from spinalcpg.params import check_number

#: Time between two kicks (s), as in the robustness figures.
KICK_PERIOD_S: float = 3.0
#: Largest kick accepted (m/s).
MAX_KICK_MPS: float = 10.0


class LateralKicks:
    """Sideways kicks: every ``period_s`` seconds the trunk's velocity changes by ``speed_mps``
    perpendicular to its heading, to its left first, then alternating sides (an impulse of
    ``mass x speed`` on the trunk alone: a push of about 100 N for 0.1 s is 0.7 m/s on the Go2).

    Args:
        speed_mps: the velocity change of each kick (m/s, [0, 10]).
        period_s: time between kicks (s, > 0); the first comes at ``period_s``.
    """

    def __init__(self, speed_mps: float, period_s: float = KICK_PERIOD_S) -> None:
        check_number("kick speed_mps", speed_mps, 0.0, MAX_KICK_MPS)
        check_number("kick period_s", period_s, 0.0, 1e6, open_low=True)
        self.speed_mps, self.period_s = float(speed_mps), float(period_s)
        self.reset()

    def reset(self) -> None:
        self.kicks = 0

    def __call__(self, body: MujocoBody) -> None:
        d = body.data
        if d.time + 1e-9 < (self.kicks + 1) * self.period_s:
            return
        side = 1.0 if self.kicks % 2 == 0 else -1.0  # left (+y of the heading) first
        yaw = body.state().yaw
        d.qvel[0] += -math.sin(yaw) * side * self.speed_mps  # the trunk's free joint: world-frame velocity
        d.qvel[1] += math.cos(yaw) * side * self.speed_mps
        self.kicks += 1
