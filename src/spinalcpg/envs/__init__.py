"""Gymnasium environments: the agent is the actor behind the competence gate.

``import spinalcpg`` registers one id per registered robot
(:attr:`spinalcpg.bodies.registry.Robot.env_id`), each
:class:`~spinalcpg.envs.locomotion.SpinalCPGEnv` with ``max_episode_steps``
:data:`MAX_EPISODE_STEPS` (1000 control steps, 10 s at 100 Hz):

=========================== ==============
id                          robot
=========================== ==============
``spinalcpg/Go2-v0``        ``go2``
``spinalcpg/DmQuadruped-v0`` ``dm-quadruped``
=========================== ==============

``gymnasium.register_envs(spinalcpg)`` (a no-op that names the import) then
``gymnasium.make("spinalcpg/Go2-v0")``.
"""

from __future__ import annotations

from spinalcpg.envs.registration import MAX_EPISODE_STEPS, register_envs

__all__ = ["MAX_EPISODE_STEPS", "SpinalCPGEnv", "register_envs"]


def __getattr__(name: str):
    # SpinalCPGEnv imports Gymnasium and MuJoCo: only when asked for, so that registering the ids stays light.
    if name == "SpinalCPGEnv":
        from spinalcpg.envs.locomotion import SpinalCPGEnv

        return SpinalCPGEnv
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
