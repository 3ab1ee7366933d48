"""A terrain as a height grid: one MuJoCo height field, and the ground height under any point.

Every non-flat terrain is a grid of heights (m) over a rectangle of the floor,
compiled into one ``hfield`` geom. MuJoCo lays the grid's columns along +x and
its rows along +y and triangulates between the points, so
:meth:`HeightGrid.height_at`, a bilinear interpolation of the same grid, is the
ground height the robot's feet meet (to within the triangulation, at most a
few millimetres on these grids). The robot's own floor plane is lowered to just
under the grid's lowest point, so it shows only beyond the grid's edges.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from spinalcpg.params import check_number

#: Where every terrain grid starts and ends along x (m, world): behind the start and
#: far enough ahead for 20 s at 3 m/s.
GRID_X_RANGE_M: tuple[float, float] = (-5.0, 70.0)
#: Half-width of every terrain grid (m): the grid spans y in [-this, +this].
GRID_HALF_WIDTH_M: float = 10.0
#: Radius of the flat start pad around the origin (m): the robot is placed and settled there.
START_PAD_M: float = 0.8
#: Gap between the grid's lowest point and the lowered floor plane (m).
FLOOR_GAP_M: float = 0.01
#: Depth of the height field's solid base below its lowest point (m).
BASE_DEPTH_M: float = 0.1
#: Contact settings the terrain copies from the model's floor.
CONTACT_ATTRIBUTES: tuple[str, ...] = ("contype", "conaffinity", "condim", "friction", "solref", "solimp",
                                       "priority", "margin", "gap")
_RGBA = (0.45, 0.5, 0.45, 1.0)


@dataclass(frozen=True)
class HeightGrid:
    """Heights (m) on a regular grid: ``heights[i, j]`` at ``x = x0 + j dx``, ``y = y0 + i dx``."""

    heights: np.ndarray
    x0: float
    y0: float
    resolution_m: float

    @classmethod
    def over_area(cls, resolution_m: float, half_width_m: float = GRID_HALF_WIDTH_M
                  ) -> tuple[HeightGrid, np.ndarray, np.ndarray]:
        """An all-zero grid over the standard area (``half_width_m`` to each side, m), and its x (columns)
        and y (rows) coordinates (m)."""
        (x_lo, x_hi), w = GRID_X_RANGE_M, half_width_m
        xs = np.arange(x_lo, x_hi + 0.5 * resolution_m, resolution_m)
        ys = np.arange(-w, w + 0.5 * resolution_m, resolution_m)
        return cls(np.zeros((len(ys), len(xs))), float(xs[0]), float(ys[0]), resolution_m), xs, ys

    def with_start_pad(self) -> HeightGrid:
        """The same grid with the start pad (radius :data:`START_PAD_M` around the origin) at height 0."""
        ys, xs = np.ogrid[: self.heights.shape[0], : self.heights.shape[1]]
        x = self.x0 + xs * self.resolution_m
        y = self.y0 + ys * self.resolution_m
        heights = np.where(np.hypot(x, y) <= START_PAD_M, 0.0, self.heights)
        return HeightGrid(heights, self.x0, self.y0, self.resolution_m)

    def height_at(self, x: float, y: float) -> float:
        """Ground height (m) under the world point ``(x, y)``; the floor's beyond the grid."""
        fx = (x - self.x0) / self.resolution_m
        fy = (y - self.y0) / self.resolution_m
        nrow, ncol = self.heights.shape
        if not (0.0 <= fx <= ncol - 1 and 0.0 <= fy <= nrow - 1):
            return self.floor_z
        j, i = min(int(fx), ncol - 2), min(int(fy), nrow - 2)
        tx, ty = fx - j, fy - i
        h = self.heights
        return float((h[i, j] * (1 - tx) + h[i, j + 1] * tx) * (1 - ty)
                     + (h[i + 1, j] * (1 - tx) + h[i + 1, j + 1] * tx) * ty)

    @property
    def floor_z(self) -> float:
        """Where the robot's floor plane goes: just below the grid's lowest point (m)."""
        return min(0.0, float(self.heights.min())) - FLOOR_GAP_M

    def add_to(self, spec: mujoco.MjSpec, name: str, floor_geoms: list) -> None:
        """Add the grid to ``spec`` as height field ``name`` and lower ``floor_geoms`` under it.

        The height field takes the contact settings of the model's own floor (the first of
        ``floor_geoms``): a model's geom defaults may leave a new geom unable to touch the robot
        (Gymnasium's Ant gives every geom ``conaffinity 0`` and only its floor 1).
        """
        low, high = float(self.heights.min()), float(self.heights.max())
        span = max(high - low, 1e-6)
        nrow, ncol = self.heights.shape
        half_x = 0.5 * (ncol - 1) * self.resolution_m
        half_y = 0.5 * (nrow - 1) * self.resolution_m
        spec.add_hfield(name=name, size=[half_x, half_y, span, BASE_DEPTH_M], nrow=nrow, ncol=ncol,
                        userdata=((self.heights - low) / span).ravel().tolist())
        geom = spec.worldbody.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_HFIELD, hfieldname=name,
                                       pos=[self.x0 + half_x, self.y0 + half_y, low], rgba=list(_RGBA))
        if floor_geoms:
            like = floor_geoms[0]
            for attribute in CONTACT_ATTRIBUTES:
                setattr(geom, attribute, getattr(like, attribute))
        for geom in floor_geoms:
            geom.pos = [geom.pos[0], geom.pos[1], self.floor_z]


def cells(shape: tuple[int, int], cell_m: float, resolution_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Per grid point, the index of the square cell of side ``cell_m`` (m) it lies in, along rows and columns."""
    per = max(1, int(round(cell_m / resolution_m)))
    return np.arange(shape[0])[:, None] // per, np.arange(shape[1])[None, :] // per


def check_height(name: str, value: float, high: float) -> float:
    """``value`` as a float in (0, high] (m), or ValueError naming the terrain."""
    check_number(f"the {name} terrain's height (m)", value, 0.0, high, open_low=True)
    return float(value)
