"""spinalcpg: a spinal central pattern generator that gives simulated quadrupeds an innate gait."""

from spinalcpg.config import SpinalCPGConfig
from spinalcpg.config_io import load_cpg_config, save_cpg_config
from spinalcpg.cpg import BatchedSpinalCPG, SpinalCPG
from spinalcpg.gaits import GAITS, gait_offsets
from spinalcpg.modulation import CompetenceGate, proximity_brake

__version__ = "0.1.0"

__all__ = [
    "GAITS",
    "BatchedSpinalCPG",
    "CompetenceGate",
    "SpinalCPG",
    "SpinalCPGConfig",
    "gait_offsets",
    "load_cpg_config",
    "proximity_brake",
    "save_cpg_config",
]
