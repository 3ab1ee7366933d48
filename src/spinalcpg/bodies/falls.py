"""The one definition of a fall, shared by every tool (walk, protocol, evolve, learn, fetch).

A robot is *fallen* while its trunk is lower than ``FALL_HEIGHT_FRACTION`` (0.45)
of its standing height, or its trunk's up axis has a world-z component below
``FALL_UP_Z`` (0.3, i.e. tilted more than about 72.5 degrees). A *fall* is an
entry into the fallen state: lying on the floor for ten seconds is one fall.
These are the reference project's thresholds, so that counts compare.

A robot started in a random orientation is *righted* when its up axis's z rises
above ``UPRIGHT_UP_Z`` (0.8) within ``RIGHTING_DEADLINE_S`` (3 s) and it is
never fallen after that (:func:`righted`).
"""

from __future__ import annotations

import numpy as np

from spinalcpg.bodies.base import BodyState

FALL_HEIGHT_FRACTION = 0.45
FALL_UP_Z = 0.3
#: Upright again within this long after a random start (s).
RIGHTING_DEADLINE_S: float = 3.0
#: Up-axis z above which the trunk counts as upright.
UPRIGHT_UP_Z: float = 0.8


def is_fallen(state: BodyState, standing_height: float) -> bool:
    """Whether the robot in ``state`` is fallen (see the module docstring)."""
    return state.height < FALL_HEIGHT_FRACTION * standing_height or state.up_z < FALL_UP_Z


def righted(time_s: np.ndarray, up_z: np.ndarray, height: np.ndarray, standing_height: float,
            deadline_s: float = RIGHTING_DEADLINE_S) -> bool:
    """Whether a run recorded as ``time_s`` (s), ``up_z`` and trunk ``height`` (m), one entry per
    control step, was upright within ``deadline_s`` (s; the figures' :data:`RIGHTING_DEADLINE_S` by
    default) and never fallen after that (module docstring)."""
    up = np.flatnonzero((up_z > UPRIGHT_UP_Z) & (time_s <= deadline_s))
    if up.size == 0:
        return False
    after = slice(int(up[0]), None)
    return bool(np.all(up_z[after] >= FALL_UP_Z) and np.all(height[after] >= FALL_HEIGHT_FRACTION * standing_height))
