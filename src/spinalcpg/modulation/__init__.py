"""Modulation of the CPG: the competence gate and the proximity brake.

Steering lives inside the pattern (see :mod:`spinalcpg.patterns`), as the
specification's reticulospinal model asks.
"""

from spinalcpg.modulation.brake import proximity_brake
from spinalcpg.modulation.gate import CompetenceGate

__all__ = ["CompetenceGate", "proximity_brake"]
