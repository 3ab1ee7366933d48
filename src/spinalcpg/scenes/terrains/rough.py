"""Rough ground: a smooth random height field of +-H, like uneven turf or a rubble-strewn path.

White noise on a 5 cm grid is smoothed with a Gaussian of :data:`CORRELATION_M`
(0.15 m, under a Go2 stride) and scaled so that its largest deviation is H:
heights in ``[-H, +H]``, slopes mostly under 30 degrees for H = 4 cm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spinalcpg.scenes.terrains.grid import HeightGrid, check_height

#: Correlation length of the bumps (m): the Gaussian's standard deviation.
CORRELATION_M: float = 0.15
#: Grid resolution (m).
RESOLUTION_M: float = 0.05
#: Largest height accepted (m).
MAX_HEIGHT_M: float = 0.5


@dataclass(frozen=True)
class Rough:
    """``rough:H``: a smooth random surface within +-``height_m`` (m, (0, 0.5]), drawn from the rollout's seed."""

    height_m: float
    name = "rough"

    def __post_init__(self) -> None:
        object.__setattr__(self, "height_m", check_height(self.name, self.height_m, MAX_HEIGHT_M))

    def grid(self, seed: int) -> HeightGrid:
        grid, _, _ = HeightGrid.over_area(RESOLUTION_M)
        noise = np.random.default_rng(seed).standard_normal(grid.heights.shape)
        smooth = _gaussian_blur(noise, CORRELATION_M / RESOLUTION_M)
        heights = self.height_m * smooth / np.abs(smooth).max()
        return HeightGrid(heights, grid.x0, grid.y0, RESOLUTION_M).with_start_pad()

    def __str__(self) -> str:
        return f"{self.name}:{self.height_m:g}"


def _gaussian_blur(values: np.ndarray, sigma_cells: float) -> np.ndarray:
    """``values`` convolved with a Gaussian of ``sigma_cells`` grid steps (periodic, via the FFT)."""
    fy = np.fft.fftfreq(values.shape[0])[:, None]
    fx = np.fft.rfftfreq(values.shape[1])[None, :]
    kernel = np.exp(-2.0 * (np.pi * sigma_cells) ** 2 * (fx**2 + fy**2))
    return np.fft.irfft2(np.fft.rfft2(values) * kernel, s=values.shape)
