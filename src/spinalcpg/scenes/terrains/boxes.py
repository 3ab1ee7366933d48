"""Random boxes on the floor: square blocks of random height, the classic step-obstacle test.

The floor ahead of the start pad is tiled with square cells of :data:`CELL_M`
(0.4 m, about a Go2 stride); each cell holds, with probability
:data:`FILL_FRACTION`, a block of height uniform in ``(0, H]``. The grid is
4 cm fine, so block sides rise over one 4 cm grid step (56 degrees for a 6 cm
block, 68 for 10 cm): a swing foot that comes in low hits the side. (A 2 cm grid
doubles the simulation's cost; box geoms cost more still.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spinalcpg.scenes.terrains.grid import HeightGrid, cells, check_height

#: Side of one block (m).
CELL_M: float = 0.4
#: Fraction of the cells that hold a block.
FILL_FRACTION: float = 0.5
#: Grid resolution (m).
RESOLUTION_M: float = 0.04
#: Tallest block height accepted (m).
MAX_HEIGHT_M: float = 0.5


@dataclass(frozen=True)
class Boxes:
    """``boxes:H``: blocks up to ``height_m`` tall (m, (0, 0.5]), laid out by the rollout's seed."""

    height_m: float
    name = "boxes"

    def __post_init__(self) -> None:
        object.__setattr__(self, "height_m", check_height(self.name, self.height_m, MAX_HEIGHT_M))

    def grid(self, seed: int) -> HeightGrid:
        grid, _, _ = HeightGrid.over_area(RESOLUTION_M)
        rows, cols = cells(grid.heights.shape, CELL_M, RESOLUTION_M)
        rng = np.random.default_rng(seed)
        n_rows, n_cols = int(rows.max()) + 1, int(cols.max()) + 1
        blocks = rng.uniform(0.0, self.height_m, (n_rows, n_cols)) * (rng.random((n_rows, n_cols)) < FILL_FRACTION)
        heights = blocks[rows, cols]
        return HeightGrid(heights, grid.x0, grid.y0, RESOLUTION_M).with_start_pad()

    def __str__(self) -> str:
        return f"{self.name}:{self.height_m:g}"
