"""The proximity brake: slow down near a target so as not to overshoot it.

Biology: animals decelerate as a target looms (optic-flow regulation).
"""

from __future__ import annotations

import math

import numpy as np

#: Distance below which the brake acts (m).
BRAKE_RADIUS_M = 1.0
#: Smallest amplitude scale the brake returns (-).
BRAKE_FLOOR = 0.1
#: Amplitude scale of the linear law at distance 0 (-).
BRAKE_INTERCEPT = 0.3
#: Increase of the amplitude scale per metre of distance, divided by the radius (-).
BRAKE_SLOPE = 0.7


def proximity_brake(
    distance_m,
    radius_m: float = BRAKE_RADIUS_M,
    floor: float = BRAKE_FLOOR,
    intercept: float = BRAKE_INTERCEPT,
    slope: float = BRAKE_SLOPE,
):
    """Amplitude scale (``amp_scale``) for a target ``distance_m`` away.

    ``max(floor, intercept + slope x d / radius)`` for ``d < radius``, else 1.0.

    The defaults follow the specification's *formula*, ``max(0.1, 0.3 + 0.7 d)``,
    which gives 1.0 at 1.0 m, 0.51 at 0.3 m and 0.30 at 0 m. The spec's *table*
    (1.0 at 1.0 m, 0.3 at 0.3 m, 0.1 at 0 m) disagrees with it; that table is
    ``proximity_brake(d, intercept=0.0, slope=1.0)``, i.e. ``max(0.1, d)``.

    Args:
        distance_m: distance to the target (m), >= 0; a scalar or an array.
        radius_m: brake radius (m), > 0.
        floor: lowest scale, in [0, 1].
        intercept: scale of the linear law at d = 0, in [0, 1].
        slope: rise of the law over one radius, >= 0.

    Raises:
        ValueError: naming the argument for a negative or non-finite distance or parameter.
    """
    for name, value, low in (("radius_m", radius_m, 1e-12), ("floor", floor, 0.0),
                             ("intercept", intercept, 0.0), ("slope", slope, 0.0)):
        if not (math.isfinite(value) and value >= low):
            raise ValueError(f"{name} must be a finite number >= {low}, got {value!r}")
    for name, value in (("floor", floor), ("intercept", intercept)):
        if value > 1.0:
            raise ValueError(f"{name} must be <= 1, got {value!r}")
    d = np.asarray(distance_m, dtype=float)
    if not np.all(np.isfinite(d)) or np.any(d < 0.0):
        raise ValueError(f"distance_m must be finite and >= 0, got {distance_m!r}")
    scale = np.where(d < radius_m, np.maximum(floor, intercept + slope * d / radius_m), 1.0)
    return float(scale) if scale.ndim == 0 else scale
