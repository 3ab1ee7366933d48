"""A slope: flat to :data:`RAMP_START_M` ahead of the start, then a plane rising (or falling) at DEG degrees."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from spinalcpg.params import check_number
from spinalcpg.scenes.terrains.grid import HeightGrid

#: Where the incline begins (m along +x from the start).
RAMP_START_M: float = 1.0
#: Grid resolution (m). (A plane's triangulation is exact at any resolution, but MuJoCo's contacts with
#: a height field are not the same on larger cells: the Ant climbs 15 degrees at 0.47, 0.27, 0.62 m/s on
#: 0.5 m cells and 0.57, 0.68, 0.69 on 0.1 m ones, seeds 0-2; so it stays at the other terrains'.)
RESOLUTION_M: float = 0.1
#: Half-width of the slope (m): wide enough that a robot turning across the hill in a run does not walk
#: off its side (beyond the grid the floor lies at the foot of the hill: a cliff as high as the slope has
#: risen; the dm quadruped, turning across a 15 degree climb, fell off the edge of a 10 m half-width grid).
HALF_WIDTH_M: float = 40.0
#: Steepest incline accepted (degrees).
MAX_ANGLE_DEG: float = 40.0


@dataclass(frozen=True)
class Slope:
    """``slope:DEG``: uphill along +x for DEG > 0, downhill for DEG < 0 (degrees, 0 < |DEG| <= 40)."""

    angle_deg: float
    name = "slope"

    def __post_init__(self) -> None:
        check_number("the slope terrain's angle (deg)", self.angle_deg, -MAX_ANGLE_DEG, MAX_ANGLE_DEG)
        if self.angle_deg == 0:
            raise ValueError("the slope terrain's angle (deg) must not be 0 (use the flat terrain)")
        object.__setattr__(self, "angle_deg", float(self.angle_deg))

    def grid(self, seed: int) -> HeightGrid:  # noqa: ARG002 -- the same plane for every seed
        grid, xs, _ = HeightGrid.over_area(RESOLUTION_M, HALF_WIDTH_M)
        rise = np.maximum(xs - RAMP_START_M, 0.0) * math.tan(math.radians(self.angle_deg))
        return HeightGrid(np.broadcast_to(rise, grid.heights.shape).copy(), grid.x0, grid.y0, RESOLUTION_M)

    def __str__(self) -> str:
        return f"{self.name}:{self.angle_deg:g}"
