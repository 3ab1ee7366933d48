"""Walk: a robot in the scene of stated :class:`~spinalcpg.sim.conditions.Conditions`.

:func:`walker_for` builds the shipped (or a given) config's body and CPG in the scene of the
conditions for one seed; :func:`~spinalcpg.sim.conditions.run_walk` then runs it.
``spinalcpg walk`` and ``spinalcpg robustness`` both go through them.
"""

from __future__ import annotations

from spinalcpg.bodies.base import MujocoBody
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.presets import build
from spinalcpg.sim.conditions import Conditions


def walker_for(robot: str, conditions: Conditions, seed: int, gait: str | None = None,
               config_path: str | None = None, variant: str | None = None) -> tuple[MujocoBody, SpinalCPG, str]:
    """``(body, cpg, config source)`` of ``robot`` in the scene of ``conditions`` for ``seed``."""
    return build(robot, gait, config_path, variant, scene=conditions.scene(seed))
