"""Flat ground: the robot model's own floor plane, unchanged."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Flat:
    """The robot's own floor (height 0 everywhere). ``flat`` takes no parameter."""

    name = "flat"

    def grid(self, seed: int):  # noqa: ARG002 -- the same floor for every seed
        """No height grid: the floor plane of the model."""
        return None

    def __str__(self) -> str:
        return self.name
