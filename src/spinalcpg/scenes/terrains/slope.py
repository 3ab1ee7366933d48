"""A slope: flat to :data:`RAMP_START_M` ahead of the start, then a plane rising (or falling) at DEG degrees."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from spinalcpg.params import check_number
from spinalcpg.scenes.terrains.grid import HeightGrid

#: Where the incline begins (m along +x from the start).
RAMP_START_M: float = 1.0
#: Grid resolution (m).
RESOLUTION_M: float = 0.1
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
        grid, xs, _ = HeightGrid.over_area(RESOLUTION_M)
        rise = np.maximum(xs - RAMP_START_M, 0.0) * math.tan(math.radians(self.angle_deg))
        return HeightGrid(np.broadcast_to(rise, grid.heights.shape).copy(), grid.x0, grid.y0, RESOLUTION_M)

    def __str__(self) -> str:
        return f"{self.name}:{self.angle_deg:g}"
