"""Scenes: the world a body walks in (floor, terrain, ball), built the same way for every robot.

* :mod:`~spinalcpg.scenes.builder`: :class:`Scene`, :func:`make_scene_body`, the ball scene.
* :mod:`~spinalcpg.scenes.terrains`: flat, boxes, rough, slope, stairs (one module each).
"""

from spinalcpg.scenes.builder import BallScene, Scene, make_ball_scene, make_scene_body
from spinalcpg.scenes.terrains import TERRAINS, parse_terrain

__all__ = ["TERRAINS", "BallScene", "Scene", "make_ball_scene", "make_scene_body", "parse_terrain"]
