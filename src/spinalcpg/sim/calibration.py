"""Measuring what the CPG alone does on a body, for tools that compare an actor with it."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from spinalcpg.bodies.base import MujocoBody
from spinalcpg.brainstem.heading import HeadingController
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.sim.rollout import run_rollout

#: Length of the CPG-only rollout that measures the robot's CPG speed (s).
CALIBRATION_SECONDS = 10.0


def cpg_only_speed(body: MujocoBody, cpg: SpinalCPG, seed: int = 0, perturbation: float = 0.5,
                   seconds: float = CALIBRATION_SECONDS, reflexes: Sequence = ()) -> float:
    """The robot's CPG-only speed (m/s): the mean over ``seconds`` of the trunk's velocity along
    its start heading (about the measure the competence windows use), from a rollout with the
    heading held by :class:`~spinalcpg.brainstem.heading.HeadingController` and the ``reflexes``
    stages (none by default); resets body and CPG.

    Raises:
        ValueError: if the CPG alone does not walk forward (speed <= 0).
    """
    trace = run_rollout(body, cpg, seconds, seed, perturbation=perturbation, record=True,
                        descending=HeadingController(), reflexes=reflexes).trace
    speed = float(np.mean(trace.forward_speed * np.cos(trace.yaw - trace.yaw[0])))
    if not speed > 0.0:
        raise ValueError(f"the CPG alone does not walk forward on {body.name} (speed {speed:.3f} m/s)")
    return speed
