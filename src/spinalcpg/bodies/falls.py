"""The one definition of a fall, shared by every tool (walk, protocol, evolve, learn, fetch).

A robot is *fallen* while its trunk is lower than ``FALL_HEIGHT_FRACTION`` (0.45)
of its standing height, or its trunk's up axis has a world-z component below
``FALL_UP_Z`` (0.3, i.e. tilted more than about 72.5 degrees). A *fall* is an
entry into the fallen state: lying on the floor for ten seconds is one fall.
These are the reference project's thresholds, so that counts compare.
"""

from __future__ import annotations

from spinalcpg.bodies.base import BodyState

FALL_HEIGHT_FRACTION = 0.45
FALL_UP_Z = 0.3


def is_fallen(state: BodyState, standing_height: float) -> bool:
    """Whether the robot in ``state`` is fallen (see the module docstring)."""
    return state.height < FALL_HEIGHT_FRACTION * standing_height or state.up_z < FALL_UP_Z
