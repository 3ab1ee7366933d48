"""Registering the Gymnasium ids, one per registered robot, without importing MuJoCo or the envs."""

from __future__ import annotations

from spinalcpg.bodies.registry import ROBOTS

#: Episode length of the registered environments (control steps).
MAX_EPISODE_STEPS = 1000
#: Where Gymnasium finds the environment class.
ENTRY_POINT = "spinalcpg.envs.locomotion:SpinalCPGEnv"


def register_envs() -> list[str]:
    """Register every robot's id with Gymnasium (once); the ids. Nothing happens without Gymnasium."""
    try:
        import gymnasium as gym
    except ImportError:
        return []
    for entry in ROBOTS.values():
        if entry.env_id not in gym.registry:
            gym.register(id=entry.env_id, entry_point=ENTRY_POINT, kwargs={"robot": entry.name},
                         max_episode_steps=MAX_EPISODE_STEPS)
    return [entry.env_id for entry in ROBOTS.values()]
