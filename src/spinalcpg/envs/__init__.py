"""Gymnasium environments: the agent is the actor behind the competence gate.

Importing this package registers (see :mod:`spinalcpg.envs.locomotion`):

=========================== ============== ==================
id                          robot          max_episode_steps
=========================== ============== ==================
``spinalcpg/Go2-v0``        ``go2``        1000 (10 s)
``spinalcpg/DmQuadruped-v0`` ``dm-quadruped`` 1000
``spinalcpg/Ant-v0``        ``ant``        1000
=========================== ============== ==================

``gymnasium.make("spinalcpg.envs:spinalcpg/Go2-v0")`` imports and makes in one call.
"""

from __future__ import annotations

import gymnasium as gym

from spinalcpg.envs.locomotion import SpinalCPGEnv

#: Registered id -> robot.
ENV_IDS: dict[str, str] = {"spinalcpg/Go2-v0": "go2", "spinalcpg/DmQuadruped-v0": "dm-quadruped",
                           "spinalcpg/Ant-v0": "ant"}
#: Episode length of the registered environments (control steps).
MAX_EPISODE_STEPS = 1000

for _env_id, _robot in ENV_IDS.items():
    if _env_id not in gym.registry:
        gym.register(id=_env_id, entry_point="spinalcpg.envs.locomotion:SpinalCPGEnv",
                     kwargs={"robot": _robot}, max_episode_steps=MAX_EPISODE_STEPS)

__all__ = ["ENV_IDS", "MAX_EPISODE_STEPS", "SpinalCPGEnv"]
