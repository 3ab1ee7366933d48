"""Scenes: the world a body walks in (floor, terrain, ball)."""
