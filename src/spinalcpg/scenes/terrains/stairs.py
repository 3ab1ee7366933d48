"""Stairs: flights of :data:`STEPS_PER_FLIGHT` steps of height H up, then as many down, repeated along +x.

Treads are :data:`TREAD_M` (0.3 m) deep and span the whole width; the first
riser stands :data:`FIRST_STEP_M` ahead of the start. Each riser rises over one
4 cm grid step (51 degrees for a 5 cm step, 68 for 10 cm).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spinalcpg.scenes.terrains.grid import HeightGrid, check_height

#: Tread depth (m).
TREAD_M: float = 0.3
#: Steps up (then down) per flight.
STEPS_PER_FLIGHT: int = 8
#: Where the first riser stands (m along +x).
FIRST_STEP_M: float = 1.0
#: Grid resolution (m).
RESOLUTION_M: float = 0.04
#: Tallest step accepted (m).
MAX_HEIGHT_M: float = 0.3


@dataclass(frozen=True)
class Stairs:
    """``stairs:H``: steps of ``height_m`` (m, (0, 0.3]) up and down."""

    height_m: float
    name = "stairs"

    def __post_init__(self) -> None:
        object.__setattr__(self, "height_m", check_height(self.name, self.height_m, MAX_HEIGHT_M))

    def grid(self, seed: int) -> HeightGrid:  # noqa: ARG002 -- the same stairs for every seed
        grid, xs, _ = HeightGrid.over_area(RESOLUTION_M)
        step = np.floor(np.maximum(xs - FIRST_STEP_M, -TREAD_M) / TREAD_M) + 1  # 0 before the first riser
        period = 2 * STEPS_PER_FLIGHT
        level = np.where(np.mod(step, period) <= STEPS_PER_FLIGHT, np.mod(step, period), period - np.mod(step, period))
        heights = self.height_m * np.broadcast_to(level, grid.heights.shape)
        return HeightGrid(heights.copy(), grid.x0, grid.y0, RESOLUTION_M)

    def __str__(self) -> str:
        return f"{self.name}:{self.height_m:g}"
