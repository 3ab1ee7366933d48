"""spinalcpg: a spinal central pattern generator that gives simulated quadrupeds an innate gait."""

from spinalcpg.brainstem import proximity_brake
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.gaits import GAITS, gait_offsets
from spinalcpg.cpg.io import load_cpg_config, save_cpg_config
from spinalcpg.cpg.network import BatchedSpinalCPG, SpinalCPG
from spinalcpg.envs.registration import register_envs
from spinalcpg.gating import CompetenceGate

__version__ = "0.1.0"

register_envs()  # the Gymnasium ids (spinalcpg/Go2-v0, ...), when Gymnasium is installed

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
