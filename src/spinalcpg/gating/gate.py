"""The competence gate: how much of the motor command the CPG keeps.

    motor = cpg x w + actor x (1 - w),   w = max(w_floor, w_start - slope x competence)

With the defaults (``w_start`` 0.9, ``slope`` 0.5, ``w_floor`` 0.4) an actor of
competence 0.939 gets ``w = 0.43``, the figure the specification reports. How
competence is earned is decided elsewhere; this module only maps competence to
a weight and blends.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from spinalcpg.params import check_fields, param


@dataclass(frozen=True)
class CompetenceGate:
    """Competence (0..1) -> CPG weight, and the motor blend.

    Attributes:
        w_start: CPG weight at competence 0 [-, [0, 1]]; default 0.9.
        slope: weight lost per unit competence [-, >= 0]; default 0.5.
        w_floor: lowest CPG weight [-, [0, w_start]]; default 0.4.
    """

    w_start: float = param(0.9, "-", 0.0, 1.0, "CPG weight at competence 0")
    slope: float = param(0.5, "-", 0.0, 1e6, "weight lost per unit competence")
    w_floor: float = param(0.4, "-", 0.0, 1.0, "lowest CPG weight")

    def __post_init__(self) -> None:
        check_fields(self)
        if not self.w_floor <= self.w_start:
            raise ValueError(f"w_floor must be in [0, w_start={self.w_start}], got {self.w_floor!r}")

    def weight(self, competence: float) -> float:
        """CPG weight for an actor ``competence`` in [0, 1] (ValueError outside it or non-finite)."""
        if isinstance(competence, bool) or not isinstance(competence, (int, float, np.floating)) or not (
            math.isfinite(competence) and 0.0 <= competence <= 1.0
        ):
            raise ValueError(f"competence must be a number in [0, 1], got {competence!r}")
        return max(self.w_floor, self.w_start - self.slope * float(competence))

    @staticmethod
    def blend(cpg_command: np.ndarray, actor_command: np.ndarray, weight: float) -> np.ndarray:
        """``cpg x weight + actor x (1 - weight)``, clipped to [-1, 1].

        Raises:
            ValueError: if the shapes differ, ``weight`` is outside [0, 1], or a
                command is not finite (nothing non-finite reaches an actuator).
        """
        cpg_command = np.asarray(cpg_command, dtype=float)
        actor_command = np.asarray(actor_command, dtype=float)
        if cpg_command.shape != actor_command.shape:
            raise ValueError(
                f"actor_command must have the CPG command's shape {cpg_command.shape}, "
                f"got {actor_command.shape}"
            )
        if not (math.isfinite(weight) and 0.0 <= weight <= 1.0):
            raise ValueError(f"weight must be in [0, 1], got {weight!r}")
        if not np.all(np.isfinite(actor_command)):
            raise ValueError("actor_command must be finite")
        if not np.all(np.isfinite(cpg_command)):
            raise ValueError("cpg_command must be finite")
        return np.clip(weight * cpg_command + (1.0 - weight) * actor_command, -1.0, 1.0)
